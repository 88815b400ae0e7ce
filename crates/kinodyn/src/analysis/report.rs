//! The report of `kinodyn analyze`: the [`Analysis`] of a model together with how a
//! dynamic model's control form ẋ = f(x) + g(x)u was written out, and its JSON
//! layout (the keys of `analyze --json`, docs/cli.md, in that order).
//!
//! A dynamic model's control form comes from [`control_system()`] (x = (q, q̇)): M⁻¹
//! written out for n ≤ 3, applied by Gaussian elimination on expressions beyond.
//! With drift, the JSON's `accessibility_method` says which, and how ranks are
//! decided: numerically at [`SAMPLE_COUNT`] random points with the relative tolerance
//! [`RANK_TOLERANCE`].
//!
//! Every front end (the command line, the Python package) serialises this one
//! report, so their objects agree key by key.

use super::{Analysis, AnalysisError, ConstraintAnalysis, analyze_with};
use crate::constraints::pfaffian::ConstraintSource;
use crate::derive::{DeriveError, FieldsMethod, control_system};
use crate::gaussian_control_form::RANK_TOLERANCE;
use crate::lie::accessibility::PointRank;
use crate::lie::generic_rank::SAMPLE_COUNT;
use crate::lie::linearization::Linearization;
use crate::model::Model;
use kinodyn_sym::Symbol;
use serde::ser::{Serialize, SerializeMap, Serializer};

/// The analysis of a model with the method of its control form.
#[derive(Debug, Clone)]
pub struct AnalysisReport {
    /// The analysis ([`analyze_with`]).
    pub analysis: Analysis,
    /// How f and g were written out: [`FieldsMethod::Explicit`] for the kinds that
    /// need no M⁻¹.
    pub fields_method: FieldsMethod,
}

/// Why a model could not be reported on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReportError {
    /// The control form of the dynamic model could not be derived.
    #[error(transparent)]
    Derive(#[from] DeriveError),
    /// The analysis failed (a point naming no state or input, a G that does not fit).
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// An entry of A or B of the linearisation at the point is NaN or infinite.
    #[error(
        "the linearization at the point is not finite (an entry of A or B is NaN or \
         infinite): the point is off the domain of the model's functions, or the values \
         overflow"
    )]
    NonFiniteLinearization,
}

/// The analysis of `model` (its control form derived when it is dynamic) at the
/// point `at` (states and inputs; the names left out are 0).
///
/// ```
/// use kinodyn::analysis::report::report;
/// use kinodyn::model::Model;
/// let r = report(&Model::load("unicycle").unwrap(), None).unwrap();
/// let json = serde_json::to_string(&r).unwrap();
/// assert!(json.starts_with(r#"{"kind":"kinematic","coordinates":["x","y","theta"]"#));
/// assert_eq!(r.analysis.growth_vector, vec![2, 3]);
/// ```
pub fn report(model: &Model, at: Option<&[(Symbol, f64)]>) -> Result<AnalysisReport, ReportError> {
    let control = control_system(model)?;
    let analysis = analyze_with(model, control.as_ref().map(|c| &c.0), at)?;
    if let Some(l) = analysis
        .drift
        .as_ref()
        .and_then(|d| d.linearization.as_ref())
    {
        let finite = |m: &[Vec<f64>]| m.iter().flatten().all(|x| x.is_finite());
        if !finite(&l.a) || !finite(&l.b) {
            return Err(ReportError::NonFiniteLinearization);
        }
    }
    Ok(AnalysisReport {
        analysis,
        fields_method: control.map_or(FieldsMethod::Explicit, |c| c.1),
    })
}

/// Where a constraint row comes from, as a person reads it: `("pfaffian", 1)` is the
/// first Pfaffian row (rows from 1).
pub fn source(s: ConstraintSource) -> (&'static str, usize) {
    match s {
        ConstraintSource::Pfaffian(i) => ("pfaffian", i + 1),
        ConstraintSource::Holonomic(i) => ("holonomic", i + 1),
    }
}

/// The names of the symbols, in order.
fn names(symbols: &[Symbol]) -> Vec<String> {
    symbols.iter().map(Symbol::to_string).collect()
}

/// One classified constraint row: `source`, `row`, `class`, `a`, and `h` when exact.
#[derive(serde::Serialize)]
struct ConstraintJson {
    source: &'static str,
    row: usize,
    class: &'static str,
    a: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    h: Option<String>,
}

impl ConstraintJson {
    fn new(c: &ConstraintAnalysis) -> Self {
        let (source, row) = source(c.source);
        ConstraintJson {
            source,
            row,
            class: c.class.as_str(),
            a: c.a.iter().map(ToString::to_string).collect(),
            h: c.h.as_ref().map(ToString::to_string),
        }
    }
}

/// The rank at the point beside the generic rank.
#[derive(serde::Serialize)]
struct PointRankJson {
    rank: usize,
    generic_rank: usize,
    singular: bool,
    status: &'static str,
}

impl PointRankJson {
    fn new(p: &PointRank) -> Self {
        PointRankJson {
            rank: p.rank,
            generic_rank: p.generic_rank,
            singular: p.singular(),
            status: p.status.name(),
        }
    }
}

/// δẋ = A δx + B δu at the point with its Kalman rank.
#[derive(serde::Serialize)]
struct LinearizationJson<'a> {
    #[serde(rename = "A")]
    a: &'a [Vec<f64>],
    #[serde(rename = "B")]
    b: &'a [Vec<f64>],
    rank: usize,
    controllable: bool,
    equilibrium: bool,
    residual: f64,
}

impl<'a> LinearizationJson<'a> {
    fn new(l: &'a Linearization) -> Self {
        LinearizationJson {
            a: &l.a,
            b: &l.b,
            rank: l.rank,
            controllable: l.controllable,
            equilibrium: l.equilibrium,
            residual: l.residual,
        }
    }
}

/// How the fields were written out and how ranks are decided.
#[derive(serde::Serialize)]
struct MethodJson {
    fields: &'static str,
    rank: &'static str,
    points: usize,
    rank_tolerance: f64,
}

/// The object of `kinodyn analyze --json`: `kind`, `coordinates`, `constraints`,
/// `holonomic_count`, `nonholonomic_count`, `growth_vector`, `degree_of_nonholonomy`
/// and `controllable` (null without G), `at` with a point; with drift `state`,
/// `inputs`, `accessible`, `accessibility_growth_vector`, `accessibility_at` and
/// `linearization` with a point, and `accessibility_method`.
impl Serialize for AnalysisReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let a = &self.analysis;
        let mut o = serializer.serialize_map(None)?;
        o.serialize_entry("kind", a.kind.as_str())?;
        o.serialize_entry("coordinates", &names(&a.coordinates))?;
        let constraints: Vec<ConstraintJson> =
            a.constraints.iter().map(ConstraintJson::new).collect();
        o.serialize_entry("constraints", &constraints)?;
        o.serialize_entry("holonomic_count", &a.holonomic_count)?;
        o.serialize_entry("nonholonomic_count", &a.nonholonomic_count)?;
        o.serialize_entry("growth_vector", &a.growth_vector)?;
        o.serialize_entry("degree_of_nonholonomy", &a.degree_of_nonholonomy)?;
        o.serialize_entry("controllable", &a.controllable)?;
        if let Some(p) = &a.at_point {
            o.serialize_entry("at", &PointRankJson::new(p))?;
        }
        if let Some(d) = &a.drift {
            o.serialize_entry("state", &names(&d.system.state))?;
            o.serialize_entry("inputs", &names(&d.system.inputs))?;
            o.serialize_entry("accessible", &d.accessible)?;
            o.serialize_entry(
                "accessibility_growth_vector",
                &d.accessibility.growth_vector,
            )?;
            if let Some(p) = &d.accessibility.at_point {
                o.serialize_entry("accessibility_at", &PointRankJson::new(p))?;
            }
            if let Some(l) = &d.linearization {
                o.serialize_entry("linearization", &LinearizationJson::new(l))?;
            }
            o.serialize_entry(
                "accessibility_method",
                &MethodJson {
                    fields: self.fields_method.as_str(),
                    rank: "numeric",
                    points: SAMPLE_COUNT,
                    rank_tolerance: RANK_TOLERANCE,
                },
            )?;
        }
        o.end()
    }
}

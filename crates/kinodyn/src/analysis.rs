//! The analysis of a model: its constraints, nonholonomy, controllability and
//! accessibility, everything `kinodyn analyze` reports.
//!
//! - **Constraints** ([`crate::constraints`]): each Pfaffian row (and each holonomic
//!   h, as ∇h) classified alone as exact (with h), integrable or nonholonomic.
//! - **Feasible directions** G(q): the model's (checked: AᵀG = 0, full column rank) or
//!   derived from the constraints.
//! - **Counts** for the set (Frobenius): holonomic_count = n − dim Δ̄ and
//!   nonholonomic_count = k − holonomic_count, with k = n − rank G; a model that gives
//!   only G has n − m implied constraints.
//! - **Nonholonomy and controllability** of the driftless q̇ = G(q)v ([`crate::lie`]):
//!   growth vector, degree of nonholonomy, and the rank condition (Chow) at generic
//!   points and at the point `at`: regular, singular, or not computed when the bracket
//!   search there stops at its limit ([`mod@crate::lie::accessibility`]).
//! - **With drift**: accessibility (rank of the accessibility algebra of {f, gⱼ} = n at
//!   generic points) and, at `at`, the linearisation with its Kalman rank. At an
//!   equilibrium with u = 0 the Kalman rank is a rank of brackets there
//!   (ad_f^k gⱼ(x₀) = (−A)^k gⱼ(x₀)), so it decides the accessibility rank at `at` when
//!   it reaches the generic rank. A
//!   nonholonomic dynamic model is analysed in its pseudo-acceleration form
//!   ẋ = (G(q)v, 0) + (0, I)a, x = (q, v), and so is the dynamic extension of a
//!   kinematic model (`extension = "dynamic"`), which is that form. A dynamic model (Euler-Lagrange, no
//!   constraints) needs its control form ẋ = f(x) + g(x)u from the mechanics:
//!   [`analyze_with`].
//!
//! Generic ranks are numerical at random points ([`crate::lie::generic_rank`]).

use crate::constraints::feasible_directions::{self, FeasibleDirectionsError, columns};
use crate::constraints::frobenius::{ConstraintCounts, constraint_counts};
use crate::constraints::integrability::{ConstraintClass, classify};
use crate::constraints::pfaffian::{ConstraintSource, constraint_matrix, constraint_rows};
use crate::lie::accessibility::{
    Accessibility, PointRank, accessibility, accessibility_with_known_rank,
};
use crate::lie::generic_rank::{SAMPLE_COUNT, SamplePoints};
use crate::lie::linearization::{ControlSystem, Linearization, linearize};
use crate::model::{Model, ModelKind};
use crate::nonholonomic_reduction::dynamic_extension;
use kinodyn_sym::{Expr, Symbol, UnboundSymbol};
use rustc_hash::FxHashMap;

pub mod report;

/// The seed of the random points of every generic-rank decision (fixed: the same
/// model always gives the same report).
pub const SEED: u64 = 0x6b69_6e6f;

/// One constraint row, classified alone.
#[derive(Debug, Clone)]
pub struct ConstraintAnalysis {
    /// Its row in the model file.
    pub source: ConstraintSource,
    /// a(q), n entries, in normal form.
    pub a: Vec<Expr>,
    /// Exact, integrable or nonholonomic.
    pub class: ConstraintClass,
    /// h(q) with ∇h = a, where exact and found (for a holonomic h(q) = 0: h).
    pub h: Option<Expr>,
}

/// The analysis of a system with drift ẋ = f(x) + g(x)u.
#[derive(Debug, Clone)]
pub struct DriftAnalysis {
    /// The control system analysed.
    pub system: ControlSystem,
    /// The filtration of the accessibility algebra of {f, g₁, …, g_m}.
    pub accessibility: Accessibility,
    /// The accessibility rank condition: dim = n at generic points.
    pub accessible: bool,
    /// The linearisation at `at`, if a point was given.
    pub linearization: Option<Linearization>,
}

/// Everything `kinodyn analyze` reports about a model.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// The kind of model.
    pub kind: ModelKind,
    /// The coordinates q (n).
    pub coordinates: Vec<Symbol>,
    /// One entry per constraint row of the file (Pfaffian rows, then holonomic h).
    pub constraints: Vec<ConstraintAnalysis>,
    /// G(q), n × m, given or derived; `None` for a model with neither constraints nor G.
    pub g: Option<Vec<Vec<Expr>>>,
    /// Whether G was derived from the constraints (the file gives none).
    pub g_derived: bool,
    /// The counts of the set of constraints (with G).
    pub counts: Option<ConstraintCounts>,
    /// Holonomic constraints of the set (0 without G).
    pub holonomic_count: usize,
    /// Nonholonomic constraints of the set (0 without G).
    pub nonholonomic_count: usize,
    /// The filtration of span G (the driftless q̇ = G(q)v), with the rank at `at`.
    pub kinematic: Option<Accessibility>,
    /// Its growth vector (empty without G).
    pub growth_vector: Vec<usize>,
    /// Its degree of nonholonomy (without G: `None`).
    pub degree_of_nonholonomy: Option<usize>,
    /// The rank condition (Chow) for the driftless q̇ = G(q)v: dim Δ̄ = n.
    pub controllable: Option<bool>,
    /// The rank of Δ̄ at `at`, and whether `at` is singular (driftless part).
    pub at_point: Option<PointRank>,
    /// The analysis with drift: pseudo-acceleration form, or the given control form.
    pub drift: Option<DriftAnalysis>,
}

/// Why a model could not be analysed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The point names a symbol that is neither a state nor an input.
    #[error(
        "the point names `{name}`, which is not a state or input of the model; these are: {known}"
    )]
    UnknownPointSymbol {
        /// The name given.
        name: String,
        /// The names accepted.
        known: String,
    },
    /// A value of the point is not finite.
    #[error("the point's value {name} = {value} is not finite")]
    NonFinite {
        /// The name.
        name: String,
        /// The value.
        value: f64,
    },
    /// The model's G does not fit its constraints.
    #[error("the kinematic model's G does not fit the constraints: {0}")]
    FeasibleDirections(#[from] FeasibleDirectionsError),
    /// An expression has a symbol without a value.
    #[error(transparent)]
    Unbound(#[from] UnboundSymbol),
    /// A normal form of the analysis went over the symbolic engine's size limits
    /// ([`kinodyn_sym::limits`]).
    #[error(transparent)]
    SizeLimit(#[from] kinodyn_sym::SizeLimit),
    /// A dynamic model needs its control form (from the mechanics) to analyse drift.
    #[error(
        "a dynamic model is analysed through its control form x_dot = f(x) + g(x) u; pass it to analyze_with"
    )]
    ControlFormNeeded,
}

impl Analysis {
    /// The analysis of `model` before anything is found: no constraints, no G, no
    /// drift, counts 0.
    pub fn empty(model: &Model) -> Analysis {
        Analysis {
            kind: model.kind(),
            coordinates: model.coordinate_symbols(),
            constraints: Vec::new(),
            g: None,
            g_derived: false,
            counts: None,
            holonomic_count: 0,
            nonholonomic_count: 0,
            kinematic: None,
            growth_vector: Vec::new(),
            degree_of_nonholonomy: None,
            controllable: None,
            at_point: None,
            drift: None,
        }
    }
}

/// The analysis of `model`, with the ranks and linearisation at `at` if given (`at`
/// names state and input symbols; those it leaves out are 0). For a dynamic model
/// without constraints, use [`analyze_with`] and its control form.
///
/// ```
/// use kinodyn::{analysis::analyze, model::Model};
/// let a = analyze(&Model::load("car_rwd").unwrap(), None).unwrap();
/// assert_eq!(a.growth_vector, [2, 3, 4]);
/// assert_eq!((a.holonomic_count, a.nonholonomic_count), (0, 2));
/// assert_eq!(a.controllable, Some(true));
/// ```
pub fn analyze(model: &Model, at: Option<&[(Symbol, f64)]>) -> Result<Analysis, AnalysisError> {
    analyze_with(model, None, at)
}

/// As [`analyze`], with the control form ẋ = f(x) + g(x)u of a dynamic model given
/// (from the Euler-Lagrange mechanics: x = (q, q̇)). It replaces the
/// pseudo-acceleration form of a nonholonomic dynamic model when given.
pub fn analyze_with(
    model: &Model,
    control: Option<&ControlSystem>,
    at: Option<&[(Symbol, f64)]>,
) -> Result<Analysis, AnalysisError> {
    kinodyn_sym::limits::checked_as("the analysis", || analyze_unchecked(model, control, at))?
}

/// [`analyze_with`] without its check of the size limits.
fn analyze_unchecked(
    model: &Model,
    control: Option<&ControlSystem>,
    at: Option<&[(Symbol, f64)]>,
) -> Result<Analysis, AnalysisError> {
    let q = model.coordinate_symbols();
    let params: FxHashMap<Symbol, f64> = model.parameter_values().into_iter().collect();
    let rows = constraint_rows(model);
    let constraints: Vec<ConstraintAnalysis> = rows
        .iter()
        .map(|r| {
            let (class, h) = match &r.h {
                Some(h) => (ConstraintClass::Exact, Some(h.clone())),
                None => {
                    let c = classify(&r.a, &q);
                    (c.class, c.h)
                }
            };
            ConstraintAnalysis {
                source: r.source,
                a: r.a.clone(),
                class,
                h,
            }
        })
        .collect();
    let a_rows = constraint_matrix(&rows);
    let points = SamplePoints::new(&q, &params, SAMPLE_COUNT, SEED);
    let (g, g_derived) = match model.kinematics_g() {
        Some(g) => {
            feasible_directions::check_feasible_directions(&a_rows, g, &points)?;
            (Some(g.to_vec()), false)
        }
        None if !a_rows.is_empty() => (
            Some(feasible_directions::feasible_directions(&a_rows, q.len())),
            true,
        ),
        None => (None, false),
    };
    let v: Vec<Symbol> = match (model.kinematics_inputs(), &g) {
        (Some(names), _) => names.iter().map(|s| Symbol::new(s)).collect(),
        (None, Some(g)) => (1..=g.first().map_or(0, Vec::len))
            .map(|j| Symbol::new(&format!("v{j}")))
            .collect(),
        (None, None) => Vec::new(),
    };
    let drift_system = match (model.kind(), control, &g) {
        (_, Some(c), _) => Some(c.clone()),
        (ModelKind::NonholonomicDynamic | ModelKind::DynamicExtension, None, Some(g)) => {
            Some(dynamic_extension(g, &q, &v))
        }
        (ModelKind::Dynamic, None, _) => return Err(AnalysisError::ControlFormNeeded),
        _ => None,
    };
    let (state, inputs) = match &drift_system {
        Some(s) => (s.state.clone(), s.inputs.clone()),
        None => (q.clone(), v.clone()),
    };
    let point = at
        .map(|at| point_binding(at, &state, &inputs, &params))
        .transpose()?;
    let single = point.clone().map(SamplePoints::single);

    let mut analysis = Analysis {
        constraints,
        g: g.clone(),
        g_derived,
        ..Analysis::empty(model)
    };
    if let Some(g) = &g {
        let cols = columns(g);
        let (counts, _) = constraint_counts(&cols, &q, &points)?;
        let names: Vec<String> = (1..=cols.len()).map(|j| format!("g{j}")).collect();
        let acc = accessibility(&cols, &names, &q, &points, single.as_ref())?;
        analysis.counts = Some(counts);
        analysis.holonomic_count = counts.holonomic;
        analysis.nonholonomic_count = counts.nonholonomic;
        analysis.growth_vector = acc.growth_vector.clone();
        analysis.degree_of_nonholonomy = Some(acc.degree_of_nonholonomy());
        analysis.controllable = Some(acc.full_rank());
        analysis.at_point = acc.at_point;
        analysis.kinematic = Some(acc);
    }
    if let Some(sys) = drift_system {
        analysis.drift = Some(analyze_drift(sys, &params, point.as_ref())?);
    }
    Ok(analysis)
}

/// Accessibility of ẋ = f(x) + g(x)u (generators f, g₁, …, g_m), and the
/// linearisation at `point` if given.
pub fn analyze_drift(
    system: ControlSystem,
    params: &FxHashMap<Symbol, f64>,
    point: Option<&FxHashMap<Symbol, f64>>,
) -> Result<DriftAnalysis, UnboundSymbol> {
    let mut fixed = params.clone();
    for u in &system.inputs {
        fixed.entry(*u).or_insert(0.0);
    }
    let points = SamplePoints::new(&system.state, &fixed, SAMPLE_COUNT, SEED);
    let mut generators = vec![system.f.clone()];
    generators.extend(system.input_fields());
    let mut names = vec!["f".to_string()];
    names.extend((1..=system.inputs.len()).map(|j| format!("g{j}")));
    let single = point.cloned().map(SamplePoints::single);
    let linearization = point.map(|p| linearize(&system, p)).transpose()?;
    // At an equilibrium of the drift with u = 0, ad_f^k gⱼ(x₀) = (−A)^k gⱼ(x₀) with
    // A = ∂f/∂x(x₀): the Kalman rank is the rank there of brackets of the algebra.
    let inputs_zero = point.is_some_and(|p| {
        system
            .inputs
            .iter()
            .all(|u| p.get(u).is_none_or(|v| *v == 0.0))
    });
    let known_rank = match &linearization {
        Some(l) if l.equilibrium && inputs_zero => l.rank,
        _ => 0,
    };
    let acc = accessibility_with_known_rank(
        &generators,
        &names,
        &system.state,
        &points,
        single.as_ref(),
        known_rank,
    )?;
    Ok(DriftAnalysis {
        accessible: acc.full_rank(),
        accessibility: acc,
        linearization,
        system,
    })
}

/// The binding of a point: parameters at their values, every state and input 0 unless
/// `at` gives it.
fn point_binding(
    at: &[(Symbol, f64)],
    state: &[Symbol],
    inputs: &[Symbol],
    params: &FxHashMap<Symbol, f64>,
) -> Result<FxHashMap<Symbol, f64>, AnalysisError> {
    let mut p = params.clone();
    for s in state.iter().chain(inputs) {
        p.insert(*s, 0.0);
    }
    for (s, value) in at {
        if !state.contains(s) && !inputs.contains(s) {
            let known: Vec<String> = state.iter().chain(inputs).map(|s| s.to_string()).collect();
            return Err(AnalysisError::UnknownPointSymbol {
                name: s.to_string(),
                known: known.join(", "),
            });
        }
        if !value.is_finite() {
            return Err(AnalysisError::NonFinite {
                name: s.to_string(),
                value: *value,
            });
        }
        p.insert(*s, *value);
    }
    Ok(p)
}

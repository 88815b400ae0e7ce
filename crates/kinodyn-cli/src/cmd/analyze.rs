//! `kinodyn analyze MODEL [--at NAME=VALUE,...] [--json]`: the constraints of a model
//! classified row by row, the holonomic and nonholonomic counts of the set, the growth
//! vector and degree of nonholonomy of q̇ = G(q)v with its controllability (Chow's rank
//! condition), and for a system with drift ẋ = f(x) + g(x)u its accessibility and, at
//! `--at`, the linearisation δẋ = A δx + B δu with its Kalman rank.
//!
//! The report, with its JSON, is `kinodyn::analysis::report`; this command reads the
//! arguments and lays the report out as text.

use crate::args::{ModelArgs, split_list};
use crate::input::{self, BadInput};
use clap::Args;
use kinodyn::analysis::report::{ReportError, report, source};
use kinodyn::analysis::{Analysis, AnalysisError};
use kinodyn::derive::FieldsMethod;
use kinodyn::lie::accessibility::{POINT_FIELD_LIMIT, PointRank, PointRankStatus};
use kinodyn::lie::generic_rank::SAMPLE_COUNT;
use kinodyn::model::Model;
use kinodyn_sym::Symbol;
use std::fmt::Write as _;

/// Arguments of `kinodyn analyze`.
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The point of the pointwise ranks and of the linearisation: coordinates,
    /// velocities and inputs, `--at q1=pi,q1_dot=0`; the names left out are 0.
    #[arg(long, value_name = "NAME=VALUE,...", allow_hyphen_values = true)]
    at: Vec<String>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

/// Runs `kinodyn analyze`.
pub fn run(args: AnalyzeArgs) -> anyhow::Result<()> {
    let loaded = args.model.load()?;
    let model = &loaded.model;
    if model.is_spatial() {
        return Err(BadInput(format!(
            "MODEL `{}`: its bodies are spatial bodies of a kinematic tree, evaluated numerically; the analyses work on symbolic models (`kinodyn eval` and `kinodyn simulate` take it)",
            model.name()
        ))
        .into());
    }
    let at = point(&args.at)?;
    let report = report(model, at.as_deref()).map_err(|e| match e {
        ReportError::Analysis(
            e @ (AnalysisError::UnknownPointSymbol { .. } | AnalysisError::NonFinite { .. }),
        ) => anyhow::Error::new(BadInput(format!("--at: {e}"))),
        ReportError::Analysis(e) => anyhow::Error::new(e),
        ReportError::Derive(e) => anyhow::Error::new(e),
        ReportError::NonFiniteLinearization => anyhow::anyhow!(
            "the linearization at --at {} is not finite (an entry of A or B is NaN or \
             infinite): the point is off the domain of the model's functions, or the \
             values overflow",
            args.at.join(",")
        ),
    })?;
    if args.json {
        crate::stdout::println(&serde_json::to_string(&report)?)
    } else {
        let mut text = to_text(model, &report.analysis);
        if report.analysis.drift.is_some()
            && report.fields_method == FieldsMethod::GaussianElimination
        {
            text.push_str(&format!(
                "  (f and g with M^-1 applied by Gaussian elimination, n > 3; ranks numeric at {SAMPLE_COUNT} random points)\n"
            ));
        }
        crate::stdout::print(&text)
    }
}

/// The bindings of `--at`, every list split; each value a constant expression.
fn point(at: &[String]) -> Result<Option<Vec<(Symbol, f64)>>, BadInput> {
    if at.is_empty() {
        return Ok(None);
    }
    let items: Vec<String> = at
        .iter()
        .flat_map(|a| split_list(a).into_iter().map(|(_, s)| s.trim().to_string()))
        .collect();
    let bindings = input::bindings(&items).map_err(|e| BadInput(format!("--at: {e}")))?;
    bindings
        .iter()
        .map(|b| {
            let v = input::constant(b).map_err(|e| BadInput(format!("--at: {e}")))?;
            Ok((b.name, v))
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}

/// The rank at the point `--at` as one line of text: `rank 3 (generic 3), regular`,
/// or, when the bracket search stopped at its limit, the lower bound it found.
fn point_rank_text(p: &PointRank) -> String {
    match p.status {
        PointRankStatus::NotComputed => format!(
            "rank not computed: at least {} (generic {}); the bracket search at the point \
             stopped at its limit of {POINT_FIELD_LIMIT} brackets",
            p.rank, p.generic_rank
        ),
        status => format!(
            "rank {} (generic {}), {}",
            p.rank,
            p.generic_rank,
            status.name()
        ),
    }
}

/// The names of the symbols, in order.
fn names(symbols: &[Symbol]) -> Vec<String> {
    symbols.iter().map(Symbol::to_string).collect()
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

/// `x` with 6 decimals, or in exponent form (6 decimals) from 10¹⁵ on.
fn fixed_or_exponent(x: f64) -> String {
    if x.abs() >= 1e15 {
        format!("{x:.6e}")
    } else {
        format!("{x:.6}")
    }
}

/// A numeric matrix, its columns aligned, each line indented.
fn matrix_text(out: &mut String, name: &str, m: &[Vec<f64>]) {
    let cells: Vec<Vec<String>> = m
        .iter()
        .map(|r| r.iter().map(|&x| fixed_or_exponent(x + 0.0)).collect())
        .collect();
    let width = cells.iter().flatten().map(String::len).max().unwrap_or(0);
    let _ = writeln!(out, "  {name} =");
    for r in &cells {
        let row: Vec<String> = r.iter().map(|c| format!("{c:>width$}")).collect();
        let _ = writeln!(out, "    [ {} ]", row.join("  "));
    }
}

/// The analysis laid out for a person.
fn to_text(model: &Model, a: &Analysis) -> String {
    let mut out = String::new();
    let q = names(&a.coordinates);
    let _ = writeln!(
        out,
        "model {} ({}), q = ({})",
        model.name(),
        a.kind.as_str(),
        q.join(", ")
    );
    if a.constraints.is_empty() {
        let _ = writeln!(out, "constraints: none");
    } else {
        let _ = writeln!(out, "constraints (each row alone):");
        for c in &a.constraints {
            let (from, row) = source(c.source);
            let _ = writeln!(out, "  {from} {row}: {}", c.class.as_str());
            let a: Vec<String> = c.a.iter().map(ToString::to_string).collect();
            let _ = writeln!(out, "    a = [{}]", a.join(", "));
            if let Some(h) = &c.h {
                let _ = writeln!(out, "    h = {h}");
            }
        }
    }
    if a.g.is_some() {
        let _ = writeln!(
            out,
            "holonomic constraints: {}\nnonholonomic constraints: {}",
            a.holonomic_count, a.nonholonomic_count
        );
        let growth: Vec<String> = a.growth_vector.iter().map(usize::to_string).collect();
        let _ = writeln!(out, "growth vector: [{}]", growth.join(", "));
        if let Some(d) = a.degree_of_nonholonomy {
            let _ = writeln!(out, "degree of nonholonomy: {d}");
        }
        if let Some(c) = a.controllable {
            let _ = writeln!(
                out,
                "controllable (rank condition of q_dot = G(q) v): {}",
                yes_no(c)
            );
        }
        if let Some(p) = &a.at_point {
            let _ = writeln!(out, "at the point: {}", point_rank_text(p));
        }
    }
    if let Some(d) = &a.drift {
        let (x, u) = (names(&d.system.state), names(&d.system.inputs));
        let _ = writeln!(
            out,
            "with drift: x_dot = f(x) + g(x) u, x = ({}), u = ({})",
            x.join(", "),
            u.join(", ")
        );
        let growth: Vec<String> = d
            .accessibility
            .growth_vector
            .iter()
            .map(usize::to_string)
            .collect();
        let _ = writeln!(
            out,
            "  accessible: {} (dimensions of the accessibility algebra: [{}] of {})",
            yes_no(d.accessible),
            growth.join(", "),
            x.len()
        );
        if let Some(p) = &d.accessibility.at_point {
            let _ = writeln!(out, "  accessibility at the point: {}", point_rank_text(p));
        }
        if let Some(l) = &d.linearization {
            let _ = writeln!(
                out,
                "linearization at the point ({}):",
                if l.equilibrium {
                    "an equilibrium".to_string()
                } else {
                    format!("not an equilibrium, |f + g u| = {:e}", l.residual)
                }
            );
            matrix_text(&mut out, "A", &l.a);
            matrix_text(&mut out, "B", &l.b);
            let _ = writeln!(
                out,
                "  Kalman rank: {} of {}, controllable: {}",
                l.rank,
                x.len(),
                yes_no(l.controllable)
            );
        }
    }
    out
}

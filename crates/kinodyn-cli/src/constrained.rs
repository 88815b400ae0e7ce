//! The report of a nonholonomic dynamic model K(q)q̈ + n(q, q̇) = A(q)λ + S(q)u,
//! A(q)ᵀq̇ = 0, whose state is x = (q, v) with q̇ = G(q)v (the library's
//! `kinodyn::constrained_dynamics`):
//!
//! - `M`, `b`, `B`: the reduced model M(q)v̇ + b(q, v) = B(q)u, M = GᵀKG,
//!   b = GᵀKĠv + Gᵀn, B = GᵀS;
//! - `f`, `g`: its state form ẋ = f(x) + g(x)u, f = (Gv, −M⁻¹b), g = (0, M⁻¹B)
//!   (M⁻¹ exact and symbolic: m is small); `xdot` = f + g u;
//! - `G`, `A` (n × k, one column per constraint row, holonomic rows as ∇h);
//! - `K`, `n` (n(q, q̇) − f_ext at q̇ = G(q)v, so a function of the state), `S`;
//! - `lambda`: λ(q, v, u) = (AᵀK⁻¹A)⁻¹[−Ȧᵀq̇ − AᵀK⁻¹(Su − n)] at q̇ = Gv;
//! - `tau` = M v̇ + b (= B u for the u that gives v̇), the accelerations being the
//!   pseudo-accelerations `<v>_dot`;
//! - with `--jacobians`, `dfdx` = ∂ẋ/∂x and `dfdu` = g.
//!
//! `eval` takes the state as `--q` with `--v` (v = 0 when absent), `--u` for the
//! entries that need inputs, and `--qddot` for the pseudo-accelerations v̇ of `tau`.

use crate::args::LoadedModel;
use crate::cmd::eval::{all_finite, bind, evaluate_at, parameters_note};
use crate::derivation::derive;
use crate::input::BadInput;
use crate::report::{self, Entry, Key, Report, Value};
use kinodyn::constrained_dynamics::ConstrainedDynamics;
use kinodyn::model::Model;
use kinodyn::nonholonomic_reduction::{control_form, pseudo_acceleration_symbols};
use kinodyn_sym::{Expr, Symbol, jacobian, normal};
use std::collections::HashMap;

/// The symbolic report of a nonholonomic dynamic model, with the names of its
/// pseudo-accelerations (the accelerations of `tau` and of generated code).
pub fn report(model: &Model, jacobians: bool) -> anyhow::Result<(Report<Expr>, Vec<String>)> {
    let c = ConstrainedDynamics::from_model(model)?;
    let r = &c.reduced;
    let cf = control_form(r)?;
    let mut state: Vec<String> = model
        .coordinate_names()
        .into_iter()
        .map(str::to_string)
        .collect();
    state.extend(c.v_names());
    let mut out = Report::new(
        model.name(),
        model.kind().as_str(),
        state,
        model.inputs().to_vec(),
    );
    let accel = pseudo_acceleration_symbols(&r.v);
    let mut put = |key: Key, value: Value<Expr>| out.insert(Entry { key, value });
    put(Key::MassMatrix, Value::Matrix(r.mass_matrix.clone()));
    put(Key::Bias, Value::Vector(r.bias.clone()));
    put(Key::InputMatrix, Value::Matrix(r.input_matrix.clone()));
    put(Key::Drift, Value::Vector(cf.f.clone()));
    put(Key::InputFields, Value::Matrix(cf.g.clone()));
    put(Key::Kinematics, Value::Matrix(r.g.clone()));
    if !c.a.is_empty() {
        let a: Vec<Vec<Expr>> = (0..c.n_coordinates())
            .map(|i| c.a.iter().map(|row| row[i].clone()).collect())
            .collect();
        put(Key::Pfaffian, Value::Matrix(a));
    }
    let u: Vec<Expr> = r.inputs.iter().map(|s| Expr::symbol(*s)).collect();
    let xdot: Vec<Expr> =
        cf.f.iter()
            .zip(&cf.g)
            .map(|(fi, gi)| {
                normal(&Expr::add_all(
                    gi.iter().zip(&u).map(|(g, u)| g * u).chain([fi.clone()]),
                ))
            })
            .collect();
    if jacobians {
        let dfdx = jacobian(&xdot, &cf.state)
            .into_iter()
            .map(|row| row.iter().map(normal).collect())
            .collect();
        put(Key::StateJacobian, Value::Matrix(dfdx));
        put(Key::InputJacobian, Value::Matrix(cf.g.clone()));
    }
    put(Key::StateDerivative, Value::Vector(xdot));
    put(
        Key::ConstrainedMass,
        Value::Matrix(c.eom.mass_matrix.clone()),
    );
    put(Key::ConstrainedBias, Value::Vector(c.n_on_constraints()));
    put(
        Key::ConstrainedInputMatrix,
        Value::Matrix(c.eom.input_matrix.clone()),
    );
    put(Key::Multipliers, Value::Vector(c.multipliers()?));
    let tau: Vec<Expr> = r
        .mass_matrix
        .iter()
        .zip(&r.bias)
        .map(|(row, bi)| {
            normal(&Expr::add_all(
                row.iter()
                    .zip(&accel)
                    .map(|(mij, a)| mij * Expr::symbol(*a))
                    .chain([bi.clone()]),
            ))
        })
        .collect();
    put(Key::InverseDynamics, Value::Vector(tau));
    let names = accel.iter().map(|s| s.name().to_string()).collect();
    Ok((out, names))
}

/// The point `eval` is asked for, as the flags give it.
#[derive(Debug, Clone, Copy)]
pub struct Point<'a> {
    /// `--q`.
    pub q: &'a str,
    /// `--qdot` (refused: the state is (q, v)).
    pub qdot: Option<&'a str>,
    /// `--v`.
    pub v: Option<&'a str>,
    /// `--u`.
    pub u: Option<&'a str>,
    /// `--qddot`: the pseudo-accelerations v̇.
    pub qddot: Option<&'a str>,
    /// `--jacobians`.
    pub jacobians: bool,
    /// `--json`.
    pub json: bool,
}

/// `kinodyn eval` of a nonholonomic dynamic model: the report evaluated at (q, v),
/// with u and v̇ where given; printed as text or JSON.
pub fn eval(loaded: &LoadedModel, p: &Point<'_>) -> anyhow::Result<()> {
    let values = evaluate(loaded, p)?;
    all_finite(&values)?;
    if p.json {
        crate::stdout::println(&report::json(&values, false).to_string())
    } else {
        crate::stdout::print(&report::text(&values))
    }
}

/// The report of `loaded` evaluated at the point `p`.
pub fn evaluate(loaded: &LoadedModel, p: &Point<'_>) -> anyhow::Result<Report<f64>> {
    let m = &loaded.model;
    let d = derive(loaded, p.jacobians)?;
    let n = m.coordinate_names().len();
    let v_names: Vec<String> = d.report.state[n..].to_vec();
    if p.qdot.is_some() {
        return Err(BadInput(format!(
            "--qdot: `{}` is a nonholonomic_dynamic model; its state is (q, v) with q_dot = G(q) v: give the pseudo-velocities {} with --v",
            m.name(),
            v_names.join(", ")
        ))
        .into());
    }
    let mut point: HashMap<Symbol, f64> = m.parameter_values();
    let mut notes = Vec::new();
    let coords: Vec<String> = d.report.state[..n].to_vec();
    bind(&mut point, &mut notes, "q", p.q, &coords)?;
    match p.v {
        Some(s) => bind(&mut point, &mut notes, "v", s, &v_names)?,
        None => {
            for s in &v_names {
                point.insert(Symbol::new(s), 0.0);
            }
        }
    }
    if let Some(s) = p.u {
        bind(&mut point, &mut notes, "u", s, &d.report.inputs)?;
    }
    if let Some(s) = p.qddot {
        bind(&mut point, &mut notes, "qddot", s, &d.accelerations)?;
    }
    notes.extend(parameters_note(m));
    let mut values = evaluate_at(&d.report, &point, p.u.is_some(), p.qddot.is_some())?;
    values.notes = notes;
    Ok(values)
}

//! The values of a derivation's report ([`crate::derive`]) at a point: every entry
//! whose arguments the point gives, as numbers. Numeric, so apart from the symbolic
//! derivation: it reads a [`Derivation`] and compiles what it needs.
//!
//! A dynamic model's f(x) = (q̇, −M⁻¹b), g(x) = (0, M⁻¹B), ẋ and (when derived with the
//! Jacobians) ∂ẋ/∂x, ∂ẋ/∂u come from its compiled dynamics
//! ([`crate::compiled::CompiledDynamics`]): M is factored numerically (Cholesky),
//! never inverted symbolically, and a mass matrix that is not positive definite at
//! the point is [`EvaluateError::NotPositiveDefinite`].
//!
//! A nonholonomic dynamic model's ∂ẋ/∂x and ∂ẋ/∂u, asked for by
//! [`Point::jacobians`], come from its compiled reduced form
//! ([`crate::compiled::ReducedSystem::jacobians`]: the tape differentiated in dual
//! numbers, no expression differentiated), so a closed chain whose ẋ is too large to
//! differentiate symbolically (the four-bar linkage) gets them in milliseconds; derive
//! such a model without symbolic Jacobians ([`symbolic_jacobians`]).
//!
//! A value that is NaN or infinite (a point off a function's domain, an overflow) is
//! [`EvaluateError::NotFinite`], naming the entry: the report holds numbers only.

use crate::compiled::{CompiledDynamics, NotPositiveDefinite, ReducedSystem};
use crate::constrained_dynamics::ConstrainedDynamicsError;
use crate::derive::{Depends, Derivation, Entry, Key, Report, Value, Velocities};
use crate::mechanics::MechanicsError;
use crate::model::{Model, ModelKind};
use kinodyn_sym::Symbol;
use std::collections::HashMap;

/// A point to evaluate at: values by symbol (state, inputs, accelerations;
/// parameters not given take the model's values), and which optional arguments it
/// gives.
#[derive(Debug, Clone, Default)]
pub struct Point {
    /// The values.
    pub values: HashMap<Symbol, f64>,
    /// Whether the inputs u are given: the entries of [`Depends::Inputs`] are
    /// evaluated only then.
    pub inputs: bool,
    /// Whether the accelerations are given: τ is evaluated only then.
    pub accelerations: bool,
    /// Whether ∂ẋ/∂x and ∂ẋ/∂u are wanted as numbers where the derivation holds no
    /// symbolic ones: a nonholonomic dynamic model's, from its compiled reduced
    /// form, at the point's inputs (so only with [`Point::inputs`], as the symbolic
    /// ones).
    pub jacobians: bool,
}

/// Whether [`evaluate`] needs a derivation with symbolic Jacobians to give ∂ẋ/∂x
/// and ∂ẋ/∂u of a model of this kind (kinematic models, dynamic extensions, and
/// dynamic models, whose derivation marks them for its compiled dynamics), or
/// computes them numerically from [`Point::jacobians`] alone (nonholonomic dynamic
/// models: their reduced ẋ holds M⁻¹ and a derived G, whose symbolic derivatives can
/// exceed the normal form's limits).
pub fn symbolic_jacobians(kind: ModelKind) -> bool {
    kind != ModelKind::NonholonomicDynamic
}

/// Why the report could not be evaluated at a point.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EvaluateError {
    /// An entry has a symbol the point does not give.
    #[error("`{key}` has no value for `{symbol}`")]
    Unbound {
        /// The entry's key.
        key: &'static str,
        /// The symbol.
        symbol: String,
    },
    /// An entry's value is NaN or infinite.
    #[error(
        "`{key}` is not finite at this point (element {element} is {value}): the point is off the domain of its functions, or the values overflow"
    )]
    NotFinite {
        /// The entry's key.
        key: &'static str,
        /// The element, from 1, row by row.
        element: usize,
        /// Its value.
        value: f64,
    },
    /// M(q) is not positive definite at the point.
    #[error("the mass matrix M(q) is singular or not positive definite at this state: {0}")]
    NotPositiveDefinite(NotPositiveDefinite),
    /// The dynamics could not be compiled.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
    /// The reduced form could not be compiled.
    #[error(transparent)]
    Constrained(#[from] ConstrainedDynamicsError),
}

/// The report of `d` (derived from `model`) at `at`.
pub fn evaluate(d: &Derivation, model: &Model, at: &Point) -> Result<Report<f64>, EvaluateError> {
    let mut values = model.parameter_values();
    values.extend(at.values.iter().map(|(s, v)| (*s, *v)));
    let mut out = d.report.try_map(|e| {
        let needed = match e.key.depends() {
            Depends::State => true,
            Depends::Inputs => at.inputs,
            Depends::Accelerations => at.accelerations,
        };
        if !needed {
            return Ok(None);
        }
        e.value
            .try_map(|x| kinodyn_sym::eval(x, &values))
            .map(Some)
            .map_err(|u| EvaluateError::Unbound {
                key: e.key.json(),
                symbol: u.0,
            })
    })?;
    if let (Some(_), Some(eom), Velocities::Coordinates(qdot)) =
        (&d.factored, &d.equations, &d.velocities)
    {
        let dynamics = CompiledDynamics::new(eom, &model.parameter_bindings())?;
        let value = |s: &Symbol| values.get(s).copied().unwrap_or(0.0);
        let x: Vec<f64> = d.coordinates.iter().chain(qdot).map(value).collect();
        let u: Vec<f64> = eom.inputs.iter().map(value).collect();
        control_form_values(&dynamics, &x, &u, at.inputs, d.jacobians, &mut out)?;
    }
    let numeric_jacobians = at.jacobians && at.inputs;
    if let (true, Some(c), Velocities::Pseudo(v)) =
        (numeric_jacobians, &d.constrained, &d.velocities)
    {
        if d.report.get(Key::StateJacobian).is_none() {
            let reduced = ReducedSystem::new(c, &model.parameter_bindings())?;
            let value = |s: &Symbol| values.get(s).copied().unwrap_or(0.0);
            let x: Vec<f64> = d.coordinates.iter().chain(v).map(value).collect();
            let u: Vec<f64> = c.reduced.inputs.iter().map(value).collect();
            reduced_jacobians(&reduced, &x, &u, &mut out)?;
        }
    }
    all_finite(&out)?;
    Ok(out)
}

/// f(x), g(x) and, with inputs, ẋ = f + g u, from the compiled dynamics; with
/// `jacobians`, ∂ẋ/∂x and ∂ẋ/∂u at u (0 where the point gives no inputs).
fn control_form_values(
    dynamics: &CompiledDynamics,
    x: &[f64],
    u: &[f64],
    with_inputs: bool,
    jacobians: bool,
    out: &mut Report<f64>,
) -> Result<(), EvaluateError> {
    let (n, k) = (dynamics.n_coordinates(), dynamics.n_inputs());
    let rows = |flat: &[f64], width: usize| -> Vec<Vec<f64>> {
        if width == 0 {
            return vec![Vec::new(); 2 * n];
        }
        flat.chunks(width).map(<[f64]>::to_vec).collect()
    };
    let (mut f, mut g) = (vec![0.0; 2 * n], vec![0.0; 2 * n * k]);
    dynamics
        .drift_and_input_fields(x, &mut f, &mut g)
        .map_err(EvaluateError::NotPositiveDefinite)?;
    let mut put = |key, value| out.insert(Entry { key, value });
    if with_inputs {
        let xdot: Vec<f64> = (0..2 * n)
            .map(|i| f[i] + (0..k).map(|j| g[i * k + j] * u[j]).sum::<f64>())
            .collect();
        put(Key::StateDerivative, Value::Vector(xdot));
    }
    put(Key::InputFields, Value::Matrix(rows(&g, k)));
    put(Key::Drift, Value::Vector(f));
    if jacobians {
        let (mut dfdx, mut dfdu) = (vec![0.0; 4 * n * n], vec![0.0; 2 * n * k]);
        dynamics
            .jacobians(x, u, &mut dfdx, &mut dfdu)
            .map_err(EvaluateError::NotPositiveDefinite)?;
        put(Key::StateJacobian, Value::Matrix(rows(&dfdx, 2 * n)));
        put(Key::InputJacobian, Value::Matrix(rows(&dfdu, k)));
    }
    Ok(())
}

/// ∂ẋ/∂x ((n + m) × (n + m)) and ∂ẋ/∂u ((n + m) × p) of the compiled reduced form
/// at x = (q, v) and u.
fn reduced_jacobians(
    reduced: &ReducedSystem,
    x: &[f64],
    u: &[f64],
    out: &mut Report<f64>,
) -> Result<(), EvaluateError> {
    let (w, p) = (x.len(), u.len());
    let (mut dfdx, mut dfdu) = (vec![0.0; w * w], vec![0.0; w * p]);
    reduced
        .jacobians(x, u, &mut dfdx, &mut dfdu)
        .map_err(EvaluateError::NotPositiveDefinite)?;
    let rows = |flat: &[f64], width: usize| -> Vec<Vec<f64>> {
        if width == 0 {
            return vec![Vec::new(); w];
        }
        flat.chunks(width).map(<[f64]>::to_vec).collect()
    };
    out.insert(Entry {
        key: Key::StateJacobian,
        value: Value::Matrix(rows(&dfdx, w)),
    });
    out.insert(Entry {
        key: Key::InputJacobian,
        value: Value::Matrix(rows(&dfdu, p)),
    });
    Ok(())
}

/// The first element that is NaN or infinite, as an error.
fn all_finite(values: &Report<f64>) -> Result<(), EvaluateError> {
    for e in values.entries() {
        if let Some((i, v)) = e
            .value
            .elements()
            .into_iter()
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            return Err(EvaluateError::NotFinite {
                key: e.key.json(),
                element: i + 1,
                value: *v,
            });
        }
    }
    Ok(())
}

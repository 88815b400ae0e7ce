//! The compiled models as [`System`]s, so that `sim` integrates them like any
//! hand-written Rust dynamics.
//!
//! - [`DynamicSystem`]: x = (q, q̇) ∈ ℝ²ⁿ, ẋ = (q̇, M(q)⁻¹(B(q)u − b(q, q̇))), with the
//!   energy E = T + V (J) as its diagnostic.
//! - [`KinematicSystem`]: x = q ∈ ℝⁿ, ẋ = G(q)v, the inputs being the
//!   pseudo-velocities v ∈ ℝᵐ.

use super::{CompiledDynamics, CompiledKinematics, CompiledSystemError};
use crate::mechanics::MechanicsError;
use crate::model::Model;
use crate::sim::{System, SystemError};

/// A dynamic model M(q)q̈ + b(q, q̇) = B(q)u run as ẋ = f(x) + g(x)u.
///
/// ```
/// use kinodyn::compiled::DynamicSystem;
/// use kinodyn::model::Model;
/// use kinodyn::sim::System;
/// let arm = DynamicSystem::from_model(&Model::load("planar_2link").unwrap()).unwrap();
/// assert_eq!(arm.state_names(), ["q1", "q2", "q1_dot", "q2_dot"]);
/// let mut dx = [0.0; 4];
/// arm.rhs(0.0, &[0.0, 0.0, 0.0, 0.0], &[0.0, 0.0], &mut dx).unwrap();
/// assert_eq!(dx, [0.0; 4]); // hanging at rest
/// ```
#[derive(Debug, Clone)]
pub struct DynamicSystem {
    dynamics: CompiledDynamics,
    state_names: Vec<String>,
    input_names: Vec<String>,
}

impl DynamicSystem {
    /// The model's equations of motion, compiled with its current parameter values.
    pub fn from_model(model: &Model) -> Result<DynamicSystem, MechanicsError> {
        let dynamics = CompiledDynamics::from_model(model)?;
        Ok(DynamicSystem::new(
            dynamics,
            dynamic_state_names(model),
            model.inputs().to_vec(),
        ))
    }

    /// Wraps compiled dynamics with the names of its 2n states and m inputs.
    ///
    /// # Panics
    /// If the numbers of names do not match the dynamics (programmer misuse).
    pub fn new(
        dynamics: CompiledDynamics,
        state_names: Vec<String>,
        input_names: Vec<String>,
    ) -> DynamicSystem {
        assert_eq!(
            state_names.len(),
            2 * dynamics.n_coordinates(),
            "2n state names"
        );
        assert_eq!(input_names.len(), dynamics.n_inputs(), "m input names");
        DynamicSystem {
            dynamics,
            state_names,
            input_names,
        }
    }

    /// The compiled dynamics inside.
    pub fn dynamics(&self) -> &CompiledDynamics {
        &self.dynamics
    }
}

/// The state names of a dynamic model: its coordinates, then their `_dot`
/// velocities (the CSV columns of a trajectory).
pub fn dynamic_state_names(model: &Model) -> Vec<String> {
    let q = model.coordinate_symbols();
    let qdot = model.velocity_symbols();
    q.iter()
        .chain(&qdot)
        .map(|s| s.name().to_string())
        .collect()
}

impl System for DynamicSystem {
    fn dim(&self) -> usize {
        2 * self.dynamics.n_coordinates()
    }
    fn n_inputs(&self) -> usize {
        self.dynamics.n_inputs()
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        self.dynamics
            .xdot(x, u, dx)
            .map_err(|_| SystemError::SingularMassMatrix)
    }
    fn energy(&self, x: &[f64]) -> Option<f64> {
        Some(self.dynamics.energy(x))
    }
    fn state_names(&self) -> Vec<String> {
        self.state_names.clone()
    }
    fn input_names(&self) -> Vec<String> {
        self.input_names.clone()
    }
}

/// A kinematic model q̇ = G(q)v run with the pseudo-velocities v as inputs.
///
/// ```
/// use kinodyn::compiled::KinematicSystem;
/// use kinodyn::model::Model;
/// use kinodyn::sim::System;
/// let uni = KinematicSystem::from_model(&Model::load("unicycle").unwrap()).unwrap();
/// assert_eq!(uni.input_names(), ["v", "omega"]);
/// let mut dx = [0.0; 3];
/// uni.rhs(0.0, &[0.0, 0.0, 0.0], &[2.0, 0.5], &mut dx).unwrap();
/// assert_eq!(dx, [2.0, 0.0, 0.5]);
/// ```
#[derive(Debug, Clone)]
pub struct KinematicSystem {
    kinematics: CompiledKinematics,
    n: usize,
    state_names: Vec<String>,
    input_names: Vec<String>,
}

impl KinematicSystem {
    /// The model's G(q) ([`crate::derive::kinematics()`]: the file's, or derived from
    /// its constraints) compiled with its current parameter values, its inputs the
    /// pseudo-velocities; fails for a model without one.
    pub fn from_model(model: &Model) -> Result<KinematicSystem, CompiledSystemError> {
        let k = crate::derive::kinematics(model)?;
        let compiled = CompiledKinematics::new(
            &model.coordinate_symbols(),
            &k.g,
            &model.parameter_bindings(),
        )?;
        let state_names: Vec<String> = model
            .coordinate_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        let input_names = k.inputs.iter().map(|v| v.to_string()).collect();
        Ok(KinematicSystem::new(compiled, state_names, input_names))
    }

    /// Wraps a compiled G(q) with the names of its n coordinates and m
    /// pseudo-velocities.
    pub fn new(
        kinematics: CompiledKinematics,
        state_names: Vec<String>,
        input_names: Vec<String>,
    ) -> KinematicSystem {
        KinematicSystem {
            kinematics,
            n: state_names.len(),
            state_names,
            input_names,
        }
    }

    /// The compiled kinematics inside.
    pub fn kinematics(&self) -> &CompiledKinematics {
        &self.kinematics
    }
}

impl System for KinematicSystem {
    fn dim(&self) -> usize {
        self.n
    }
    fn n_inputs(&self) -> usize {
        self.input_names.len()
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        self.kinematics.xdot(x, u, dx);
        Ok(())
    }
    fn state_names(&self) -> Vec<String> {
        self.state_names.clone()
    }
    fn input_names(&self) -> Vec<String> {
        self.input_names.clone()
    }
}

//! A model compiled in one of its forms ([`super::Form`]), as one [`System`] type:
//! what [`super::system`] returns and a [`super::SystemFamily`] hands out.

use super::{
    DynamicSystem, ExtendedSystem, KinematicSystem, MultiplierSystem, ParametricKinematicSystem,
    PseudoAccelerationSystem, ReducedSystem, TreeSystem,
};
use crate::sim::{System, SystemError};

/// A model as a simulated system, in its form.
///
/// Like the systems inside it, it is `Send` and not `Sync` (each holds its scratch
/// buffers): clone it per thread; the compiled tapes are shared by the clones.
///
/// ```
/// use kinodyn::compiled::{self, SystemSpec};
/// use kinodyn::model::Model;
/// use kinodyn::sim::System;
/// let uni = compiled::system(&Model::load("unicycle").unwrap(), &SystemSpec::default()).unwrap();
/// let mut qdot = [0.0; 3];
/// uni.rhs(0.0, &[0.0, 0.0, 0.0], &[2.0, 0.5], &mut qdot).unwrap();
/// assert_eq!(qdot, [2.0, 0.0, 0.5]); // q̇ = G(q)v
/// ```
#[derive(Debug, Clone)]
pub enum CompiledSystem {
    /// q̇ = G(q)v with the parameters folded in, state q.
    Kinematic(KinematicSystem),
    /// q̇ = G(q, p)v with the parameters p as tape inputs, state q.
    ParametricKinematic(ParametricKinematicSystem),
    /// M(q)q̈ + b(q, q̇) = B(q)u in the state (q, q̇).
    Unconstrained(DynamicSystem),
    /// A kinematic tree of spatial bodies, M q̈ + b + D q̇ = B u evaluated by the
    /// recursive algorithms, in the state (q, q̇).
    Tree(TreeSystem),
    /// The dynamic extension q̇ = G(q)v, v̇ = a of a kinematic model, state (q, v).
    DynamicExtension(ExtendedSystem),
    /// The reduced model of a constrained dynamic model, state (q, v).
    Reduced(ReducedSystem),
    /// The multiplier form of a constrained dynamic model, state (q, q̇).
    Multipliers(MultiplierSystem),
    /// The reduced model driven by its pseudo-accelerations a = v̇ (realised by
    /// u = B⁻¹(Ma + b)), state (q, v).
    PseudoAccelerations(PseudoAccelerationSystem),
    /// A system that stands for one whose parameter values the model cannot be
    /// compiled with (a value making an expression non-finite): every evaluation
    /// fails with the reason, so that a run of it ends with the status
    /// `non_finite`. (A [`super::SystemFamily`] sets its members' parameters as tape
    /// inputs and makes none.)
    InvalidDraw(InvalidDraw),
}

/// A system that cannot be evaluated, with the names of the system it stands for.
#[derive(Debug, Clone)]
pub struct InvalidDraw {
    pub(super) reason: String,
    pub(super) states: Vec<String>,
    pub(super) inputs: Vec<String>,
}

impl InvalidDraw {
    /// Why the system could not be compiled.
    pub fn reason(&self) -> &str {
        &self.reason
    }
}

impl System for InvalidDraw {
    fn dim(&self) -> usize {
        self.states.len()
    }
    fn n_inputs(&self) -> usize {
        self.inputs.len()
    }
    fn rhs(&self, _t: f64, _x: &[f64], _u: &[f64], _dx: &mut [f64]) -> Result<(), SystemError> {
        Err(SystemError::NonFinite(self.reason.clone()))
    }
    fn state_names(&self) -> Vec<String> {
        self.states.clone()
    }
    fn input_names(&self) -> Vec<String> {
        self.inputs.clone()
    }
}

impl CompiledSystem {
    /// Whether the state is (q, q̇), the coordinates and their velocities (the
    /// unconstrained and the multiplier form), so that its second half is the q̇
    /// that the constraints A(q)ᵀq̇ = 0 apply to; the other forms hold q alone, or
    /// (q, v) with q̇ = G(q)v.
    pub fn holds_coordinate_velocities(&self) -> bool {
        matches!(
            self,
            CompiledSystem::Unconstrained(_)
                | CompiledSystem::Tree(_)
                | CompiledSystem::Multipliers(_)
        )
    }

    fn inner(&self) -> &dyn System {
        match self {
            CompiledSystem::Kinematic(s) => s,
            CompiledSystem::ParametricKinematic(s) => s,
            CompiledSystem::Unconstrained(s) => s,
            CompiledSystem::Tree(s) => s,
            CompiledSystem::DynamicExtension(s) => s,
            CompiledSystem::Reduced(s) => s,
            CompiledSystem::Multipliers(s) => s,
            CompiledSystem::PseudoAccelerations(s) => s,
            CompiledSystem::InvalidDraw(s) => s,
        }
    }
}

impl System for CompiledSystem {
    fn dim(&self) -> usize {
        self.inner().dim()
    }
    fn n_inputs(&self) -> usize {
        self.inner().n_inputs()
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        self.inner().rhs(t, x, u, dx)
    }
    fn energy(&self, x: &[f64]) -> Option<f64> {
        self.inner().energy(x)
    }
    fn constraint_residual(&self, x: &[f64]) -> Option<f64> {
        self.inner().constraint_residual(x)
    }
    fn state_names(&self) -> Vec<String> {
        self.inner().state_names()
    }
    fn input_names(&self) -> Vec<String> {
        self.inner().input_names()
    }
}

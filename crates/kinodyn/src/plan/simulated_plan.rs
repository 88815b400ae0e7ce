//! A plan run through the model's own kinematics q̇ = G(q)v ([`SimulatedPlan`]), as
//! both the vehicle planners and shooting report it.

use super::steer_error::SteerError;
use super::{Plan, PlanSimulation, simulate_plan};
use crate::compiled::{self, Form, SystemSpec};
use crate::model::Model;
use crate::sim::{System, Trajectory};
use serde::Serialize;

/// A plan run through the model's own kinematics, with the names of its states and
/// inputs.
#[derive(Debug, Clone)]
pub struct SimulatedPlan {
    /// The samples, from the start to the end of the plan.
    pub trajectory: Trajectory,
    /// The model's coordinates.
    pub states: Vec<String>,
    /// The model's pseudo-velocities.
    pub inputs: Vec<String>,
    /// How it was integrated.
    pub how: PlanSimulation,
}

impl SimulatedPlan {
    /// Simulates `plan` (in the model's inputs) from `start` through the model's
    /// q̇ = G(q)v at rtol = atol = 10⁻¹²; a run that does not end successfully is an
    /// error.
    pub fn run(model: &Model, plan: &Plan, start: &[f64]) -> Result<SimulatedPlan, SteerError> {
        let system = compiled::system(model, &SystemSpec::in_form(Form::Kinematic))
            .map_err(SteerError::Compile)?;
        let how = PlanSimulation::default();
        let trajectory =
            simulate_plan(plan, &system, start, how).map_err(SteerError::Simulation)?;
        if !trajectory.status.is_success() {
            return Err(SteerError::RunStatus(trajectory.status));
        }
        Ok(SimulatedPlan {
            trajectory,
            states: system.state_names(),
            inputs: system.input_names(),
            how,
        })
    }
}

/// The `simulation` object of the report: `method`, `rtol`, `atol`, `status`,
/// `samples`.
pub(crate) fn simulation_json(s: &SimulatedPlan) -> impl Serialize + use<> {
    SimulationJson {
        method: "dopri5",
        rtol: s.how.tolerance,
        atol: s.how.tolerance,
        status: s.trajectory.status.as_str(),
        samples: s.trajectory.len(),
    }
}

/// How the plan was simulated.
#[derive(serde::Serialize)]
struct SimulationJson {
    method: &'static str,
    rtol: f64,
    atol: f64,
    status: &'static str,
    samples: usize,
}

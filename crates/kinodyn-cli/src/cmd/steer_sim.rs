//! The plan of `kinodyn steer` run through the model's own simulation (q̇ = G(q)v
//! compiled from the model file by [`kinodyn::compiled::system`]), and drawn.

use kinodyn::compiled::{self, Form, SystemSpec};
use kinodyn::model::Model;
use kinodyn::plan::{Plan, PlanSimulation, Pose, simulate_plan};
use kinodyn::plot::{self, Data, Drawing, TrajectoryOptions};
use kinodyn::sim::{System, Trajectory};

/// A simulated plan with the names of its states and inputs.
pub struct Simulated {
    /// The samples, from the start to the end of the plan.
    pub trajectory: Trajectory,
    /// The model's coordinates.
    pub states: Vec<String>,
    /// The model's pseudo-velocities.
    pub inputs: Vec<String>,
    /// How it was integrated.
    pub how: PlanSimulation,
}

/// Simulates `plan` from `start` through the model's kinematics at rtol = atol =
/// 10⁻¹².
pub fn simulate(model: &Model, plan: &Plan, start: &[f64]) -> anyhow::Result<Simulated> {
    let system = compiled::system(model, &SystemSpec::in_form(Form::Kinematic))
        .map_err(|e| anyhow::anyhow!("compiling the model's kinematics: {e}"))?;
    let how = PlanSimulation::default();
    let trajectory = simulate_plan(plan, &system, start, how)
        .map_err(|e| anyhow::anyhow!("simulating the plan: {e}"))?;
    if !trajectory.status.is_success() {
        anyhow::bail!(
            "simulating the plan: the run ended with status `{}`",
            trajectory.status
        );
    }
    Ok(Simulated {
        trajectory,
        states: system.state_names(),
        inputs: system.input_names(),
        how,
    })
}

/// The pictures of the simulated plan written to `file`: the path with the vehicle
/// the model's G matches ([`plot::model_trajectory_options`]: a car to scale of its
/// wheelbase, or an arrow), the configuration space, the states and inputs over time.
pub fn plot(
    file: &str,
    model: &Model,
    sim: &Simulated,
    goal: &Pose,
    title: String,
) -> anyhow::Result<Drawing> {
    let data = crate::plot_units::with_model_units(
        Data::from_trajectory(&sim.trajectory, &sim.states, &sim.inputs),
        model,
    );
    let opts = TrajectoryOptions {
        goal: Some(*goal),
        title: Some(title),
        ..plot::model_trajectory_options(model)
    };
    let drawing =
        plot::trajectory_svg(&data, &opts).map_err(|e| anyhow::anyhow!("drawing the plan: {e}"))?;
    std::fs::write(file, &drawing.svg)
        .map_err(|e| anyhow::anyhow!("--plot {file}: cannot write: {e}"))?;
    Ok(drawing)
}

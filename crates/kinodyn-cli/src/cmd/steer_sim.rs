//! The pictures of a plan of `kinodyn steer` run through the model's own simulation
//! ([`kinodyn::plan::steer::SimulatedPlan`]).

use kinodyn::model::Model;
use kinodyn::plan::Pose;
use kinodyn::plan::steer::SimulatedPlan;
use kinodyn::plot::{self, Data, Drawing, TrajectoryOptions};

/// The pictures of the simulated plan written to `file`: the path with the vehicle
/// the model's G matches ([`plot::model_trajectory_options`]: a car to scale of its
/// wheelbase, or an arrow), the configuration space, the states and inputs over time.
pub fn plot(
    file: &str,
    model: &Model,
    sim: &SimulatedPlan,
    goal: Option<&Pose>,
    title: String,
) -> anyhow::Result<Drawing> {
    let data = crate::plot_units::with_model_units(
        Data::from_trajectory(&sim.trajectory, &sim.states, &sim.inputs),
        model,
    );
    let opts = TrajectoryOptions {
        goal: goal.copied(),
        title: Some(title),
        ..plot::model_trajectory_options(model)
    };
    let drawing =
        plot::trajectory_svg(&data, &opts).map_err(|e| anyhow::anyhow!("drawing the plan: {e}"))?;
    std::fs::write(file, &drawing.svg)
        .map_err(|e| anyhow::anyhow!("--plot {file}: cannot write: {e}"))?;
    Ok(drawing)
}

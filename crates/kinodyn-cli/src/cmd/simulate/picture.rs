//! `--plot FILE.svg`: the pictures of a simulated run.
//!
//! The time series of the states and inputs (and the energy or constraint residual
//! where the run records one) always; where the model's G(q) (or a dynamic model's
//! input matrix B(q)) has the structure of a unicycle or a car
//! ([`kinodyn::plot::model_trajectory_options`]), the path in the plane of the
//! coordinates that play x and y, with the vehicle drawn along it (a car to scale of
//! its wheelbase, or an arrow), and the motion in configuration space (x, y, θ).

use crate::plot_units::with_model_units;
use kinodyn::model::Model;
use kinodyn::plot::{self, Data, Drawing, TrajectoryOptions};
use kinodyn::sim::Trajectory;

/// Draws `traj` of `model` (states and inputs named) into `file`.
pub fn draw(
    file: &std::path::Path,
    model: &Model,
    traj: &Trajectory,
    states: &[String],
    inputs: &[String],
) -> anyhow::Result<Drawing> {
    let data = with_model_units(Data::from_trajectory(traj, states, inputs), model);
    let opts = TrajectoryOptions {
        title: Some(format!("kinodyn simulate {}", model.name())),
        ..plot::model_trajectory_options(model)
    };
    let drawing =
        plot::trajectory_svg(&data, &opts).map_err(|e| anyhow::anyhow!("drawing the run: {e}"))?;
    std::fs::write(file, &drawing.svg)
        .map_err(|e| anyhow::anyhow!("--plot {}: cannot write: {e}", file.display()))?;
    Ok(drawing)
}

//! `--plot FILE.svg`: the pictures of a simulated run.
//!
//! The time series of the states and inputs (and the energy or constraint residual
//! where the run records one) always; where the state has `x`, `y` and `theta`, the
//! path in the plane with the vehicle drawn along it (a car to scale where the
//! model has a steering angle `phi` and a wheelbase `l`, an arrow otherwise) and the
//! motion in configuration space (x, y, θ).

use crate::plot_units::with_model_units;
use kinodyn::model::Model;
use kinodyn::plot::{self, Data, Drawing, TrajectoryOptions, Vehicle};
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
    let has = |name: &str| states.iter().any(|s| s == name);
    let vehicle = if has("x") && has("y") && has("theta") {
        let wheelbase = model
            .parameters()
            .iter()
            .find(|p| p.name == "l")
            .map(|p| p.value)
            .filter(|l| has("phi") && l.is_finite() && *l > 0.0);
        Some(wheelbase.map_or(Vehicle::Arrow, |wheelbase| Vehicle::Car { wheelbase }))
    } else {
        None
    };
    let opts = TrajectoryOptions {
        vehicle,
        title: Some(format!("kinodyn simulate {}", model.name())),
        ..Default::default()
    };
    let drawing =
        plot::trajectory_svg(&data, &opts).map_err(|e| anyhow::anyhow!("drawing the run: {e}"))?;
    std::fs::write(file, &drawing.svg)
        .map_err(|e| anyhow::anyhow!("--plot {}: cannot write: {e}", file.display()))?;
    Ok(drawing)
}

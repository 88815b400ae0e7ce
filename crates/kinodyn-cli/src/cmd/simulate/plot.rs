//! `simulate --plot FILE.svg`: the run's trajectory drawn as `kinodyn plot` draws a
//! saved one (the path and configuration space where the state has x, y, theta, and
//! time series of every column), titled with the model's name.

use super::Setup;
use kinodyn::plot::{self, Data, Drawing, TrajectoryOptions};
use kinodyn::sim::Trajectory;

/// Draws `traj` of the run `s` into `file`.
pub fn draw(file: &str, s: &Setup, traj: &Trajectory) -> anyhow::Result<Drawing> {
    let mut data = Data::from_trajectory(traj, &s.states, &s.inputs);
    for c in s.model.coordinates() {
        if let Some(u) = &c.unit {
            data = data.with_unit(&c.name, u);
        }
    }
    let opts = TrajectoryOptions {
        title: Some(format!("{}: simulate, {}", s.model.name(), s.method.name())),
        ..Default::default()
    };
    let drawing = plot::trajectory_svg(&data, &opts)
        .map_err(|e| anyhow::anyhow!("drawing the trajectory: {e}"))?;
    std::fs::write(file, &drawing.svg)
        .map_err(|e| anyhow::anyhow!("--plot {file}: cannot write: {e}"))?;
    Ok(drawing)
}

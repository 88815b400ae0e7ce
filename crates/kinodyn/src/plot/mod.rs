//! Pictures of trajectories as SVG: the path in the plane with the vehicle drawn
//! along it, the motion in configuration space (x, y, θ) as a 3-D curve, and time
//! series of states and inputs.
//!
//! The pictures take plain data, a [`Data`] of named columns (from a
//! [`Trajectory`](crate::sim::Trajectory), from the CSV the trajectory writer
//! produces, or from any columns), and return SVG text. Axes are titled with the
//! columns' names and units (`θ (rad)`, `t (s)`; the name alone where the unit is
//! unknown), ticks at 1, 2 or 5 × 10ᵏ. The output is deterministic: the same data
//! gives the same bytes.
//!
//! - [`path_svg`] ([`path`](mod@path)): the plane at equal scale, the vehicle at
//!   intervals, start and goal marked.
//! - [`configuration_svg`] ([`configuration`](mod@configuration)): the 3-D curve
//!   with its shadow on the floor.
//! - [`time_series_svg`] ([`time_series`](mod@time_series)): one stacked panel per
//!   series.
//! - [`trajectory_svg`]: the pictures that fit the data, in one document: path and
//!   configuration space side by side where the data has x, y and θ, the time
//!   series of every column under them.
//! - [`model_trajectory_options`] ([`model_vehicle`](mod@model_vehicle)): which
//!   columns of a model's trajectory are x, y, θ and φ, and the vehicle drawn, from
//!   the structure of the model's G(q).
//!
//! ```
//! use kinodyn::compiled::KinematicSystem;
//! use kinodyn::model::Model;
//! use kinodyn::plan::{rotate_drive_rotate, simulate_plan, PlanSimulation, UnicycleBounds};
//! use kinodyn::plot::{trajectory_svg, Data, TrajectoryOptions};
//! use kinodyn::sim::System;
//! let uni = KinematicSystem::from_model(&Model::load("unicycle").unwrap()).unwrap();
//! let bounds = UnicycleBounds { v_max: 1.0, omega_max: 1.0 };
//! let plan = rotate_drive_rotate(&[0.0, 0.0, 0.0], &[2.0, 1.0, 1.5], bounds).unwrap();
//! let traj = simulate_plan(&plan, &uni, &[0.0, 0.0, 0.0], PlanSimulation::default()).unwrap();
//! let data = Data::from_trajectory(&traj, &uni.state_names(), &uni.input_names());
//! let mut opts = TrajectoryOptions::default();
//! opts.goal = Some([2.0, 1.0, 1.5]);
//! let drawing = trajectory_svg(&data, &opts).unwrap();
//! assert!(drawing.svg.starts_with("<svg"));
//! assert!(drawing.svg.contains("θ (rad)") && drawing.svg.contains("t (s)"));
//! let kinds: Vec<&str> = drawing.pictures.iter().map(|p| p.kind).collect();
//! assert_eq!(kinds, ["path", "configuration", "time_series"]);
//! ```

mod axes;
pub mod configuration;
mod data;
mod error;
pub mod labels;
pub mod model_vehicle;
pub mod path;
mod svg;
pub mod time_series;

pub use data::{CsvError, Data};
pub use error::PlotError;
pub use model_vehicle::model_trajectory_options;
pub use path::{PathOptions, Vehicle};

use serde::Serialize;
use svg::{Anchor, INK, Panel, Svg};

/// The path in the plane as an SVG document.
///
/// Fails if a column named in `opts` is not in the data.
pub fn path_svg(data: &Data, opts: &PathOptions) -> Result<String, PlotError> {
    Ok(path::path_panel(data, opts)?.document())
}

/// The configuration-space curve of the columns `axes` = [x, y, θ] as an SVG
/// document.
///
/// Fails if a column is not in the data.
pub fn configuration_svg(data: &Data, axes: [&str; 3]) -> Result<String, PlotError> {
    Ok(configuration::configuration_panel(data, axes)?.document())
}

/// The time series of the `series` columns against `t`, one panel each, as an SVG
/// document 760 px wide.
///
/// Fails if a column is not in the data.
pub fn time_series_svg(data: &Data, series: &[&str]) -> Result<String, PlotError> {
    Ok(time_series::time_series_panel(data, series, 760.0)?.document())
}

/// What [`trajectory_svg`] draws. `None` picks the default.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrajectoryOptions {
    /// The path's columns [x, y]; default `x`, `y` where the data has both.
    pub xy: Option<[String; 2]>,
    /// The configuration space's columns [x, y, θ]; default `x`, `y`, `theta` where
    /// the data has all three.
    pub config: Option<[String; 3]>,
    /// The time series; default every column but `t`.
    pub series: Option<Vec<String>>,
    /// The vehicle on the path (default [`Vehicle::Arrow`]).
    pub vehicle: Option<Vehicle>,
    /// The goal pose, marked on the path.
    pub goal: Option<[f64; 3]>,
    /// A title over the whole figure.
    pub title: Option<String>,
    /// The steering-angle column (rad) for a car's front wheels on the path; default
    /// `phi` where the data has it.
    pub phi: Option<String>,
    /// Draw only the columns given: where `xy`, `config` or `phi` is `None`, leave the
    /// picture (or the wheels' angle) out instead of looking for the columns named
    /// `x`, `y`, `theta` and `phi` (default false: a CSV file's columns are taken by
    /// those names).
    pub given_columns_only: bool,
}

/// One picture of a [`Drawing`]: its kind and the columns it shows.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Picture {
    /// "path", "configuration" or "time_series".
    pub kind: &'static str,
    /// The columns drawn, in order.
    pub columns: Vec<String>,
}

/// An SVG document and the pictures in it.
#[derive(Debug, Clone, PartialEq)]
pub struct Drawing {
    /// The SVG text.
    pub svg: String,
    /// The pictures, top to bottom, left to right.
    pub pictures: Vec<Picture>,
}

/// The pictures that fit the data, as one SVG document: the path in the plane (with
/// the vehicle drawn where there is a heading `theta`, or the θ of `config`) and
/// the configuration space side by side, the time series under them.
///
/// Fails if a column named in `opts` is not in the data.
pub fn trajectory_svg(data: &Data, opts: &TrajectoryOptions) -> Result<Drawing, PlotError> {
    let has = |n: &str| data.index(n).is_some();
    let by_name = !opts.given_columns_only;
    let xy = opts
        .xy
        .clone()
        .or_else(|| (by_name && has("x") && has("y")).then(|| ["x".to_string(), "y".to_string()]));
    let config = opts.config.clone().or_else(|| {
        (by_name && has("x") && has("y") && has("theta"))
            .then(|| ["x".to_string(), "y".to_string(), "theta".to_string()])
    });
    let series = opts.series.clone().unwrap_or_else(|| {
        data.names()
            .iter()
            .filter(|n| n.as_str() != "t")
            .cloned()
            .collect()
    });
    let mut pictures = Vec::new();
    let mut top_row: Vec<Panel> = Vec::new();
    if let Some([x, y]) = &xy {
        let heading = config
            .as_ref()
            .map(|c| c[2].clone())
            .or_else(|| (by_name && has("theta")).then(|| "theta".to_string()));
        let p = PathOptions {
            x: x.clone(),
            y: y.clone(),
            phi: opts
                .phi
                .clone()
                .or_else(|| (by_name && has("phi")).then(|| "phi".to_string())),
            theta: heading,
            vehicle: opts.vehicle.unwrap_or(Vehicle::Arrow),
            goal: opts.goal,
            snapshots: 9,
        };
        top_row.push(path::path_panel(data, &p)?);
        let mut columns = vec![x.clone(), y.clone()];
        columns.extend(p.theta.iter().cloned());
        columns.extend(p.phi.iter().cloned());
        pictures.push(Picture {
            kind: "path",
            columns,
        });
    }
    if let Some(c) = &config {
        top_row.push(configuration::configuration_panel(
            data,
            [&c[0], &c[1], &c[2]],
        )?);
        pictures.push(Picture {
            kind: "configuration",
            columns: c.to_vec(),
        });
    }
    let top_width: f64 = top_row.iter().map(|p| p.width).sum();
    let width = top_width.max(760.0);
    let names: Vec<&str> = series.iter().map(String::as_str).collect();
    let ts = time_series::time_series_panel(data, &names, width)?;
    let mut columns = vec![if has("t") { "t" } else { "sample" }.to_string()];
    columns.extend(series.iter().cloned());
    pictures.push(Picture {
        kind: "time_series",
        columns,
    });

    let mut svg = Svg::new();
    let mut y = 0.0;
    if let Some(title) = &opts.title {
        svg.text_styled(16.0, 26.0, title, Anchor::Start, 17.0, INK, "bold");
        y = 36.0;
    }
    let mut x = (width - top_width) / 2.0;
    let row_h = top_row.iter().map(|p| p.height).fold(0.0, f64::max);
    for (p, pic) in top_row.iter().zip(&pictures) {
        svg.open_translated(pic.kind, x, y);
        svg.raw(&p.body);
        svg.close_group();
        x += p.width;
    }
    y += row_h;
    svg.open_translated("time_series", 0.0, y);
    svg.raw(&ts.body);
    svg.close_group();
    y += ts.height;
    Ok(Drawing {
        svg: svg::document(width, y, &svg.finish()),
        pictures,
    })
}

//! `kinodyn plot FILE.csv [--xy X,Y] [--config X,Y,THETA] [--series NAME,...] -o FILE.svg`:
//! the pictures of a saved trajectory, through [`kinodyn::plot::trajectory_svg`].
//!
//! FILE.csv is what the trajectory writer produces: a header row of column names,
//! then one row of numbers per sample. Defaults: `--xy x,y` and `--config x,y,theta`
//! where the file has those columns, `--series` every column but `t`. With
//! `--wheelbase L` the vehicle on the path is a car of wheelbase L (m) instead of an
//! arrow. `--json` prints what was drawn: `file`, `input`, `samples`, and
//! `pictures` (each `{"kind": …, "columns": […]}`).
//!
//! FILE.csv is read up to `--max-data-bytes`; a value that is not finite is bad
//! input naming the line and column. `-o` may not be FILE.csv itself, and is
//! checked to be writable before the file is read.

use crate::args::split_list;
use crate::files::{Paths, read_limited, write_bytes};
use crate::input::BadInput;
use clap::Args;
use kinodyn::plot::{self, Data, PlotError, TrajectoryOptions, Vehicle};
use serde_json::json;
use std::path::Path;

/// Arguments of `kinodyn plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// The trajectory CSV (a header row of names, then numbers).
    #[arg(value_name = "FILE.csv")]
    file: String,
    /// The columns of the path in the plane: `--xy x,y`.
    #[arg(long, value_name = "X,Y")]
    xy: Option<String>,
    /// The columns of the configuration-space curve: `--config x,y,theta`.
    #[arg(long, value_name = "X,Y,THETA")]
    config: Option<String>,
    /// The columns drawn as time series (default: all but `t`).
    #[arg(long, value_name = "NAME,...")]
    series: Option<String>,
    /// Draw the vehicle on the path as a car of this wheelbase (m).
    #[arg(long, value_name = "L", allow_hyphen_values = true)]
    wheelbase: Option<f64>,
    /// The SVG file to write.
    #[arg(short = 'o', long = "out", value_name = "FILE.svg")]
    out: String,
    /// Print one JSON object instead of plain text.
    #[arg(long)]
    json: bool,
}

/// The names of a list flag, each checked against the data.
fn columns(
    flag: &str,
    list: &str,
    count: Option<usize>,
    data: &Data,
    file: &str,
) -> Result<Vec<String>, BadInput> {
    let names: Vec<String> = split_list(list)
        .into_iter()
        .map(|(_, s)| s.trim().to_string())
        .collect();
    if let Some(n) = count {
        if names.len() != n {
            return Err(BadInput(format!(
                "--{flag} {list}: expected {n} column names, got {}",
                names.len()
            )));
        }
    }
    for n in &names {
        if data.index(n).is_none() {
            return Err(BadInput(format!(
                "--{flag}: no column `{n}` in {file}; it has {}",
                data.names().join(", ")
            )));
        }
    }
    Ok(names)
}

/// Runs `kinodyn plot`.
pub fn run(args: PlotArgs) -> anyhow::Result<()> {
    let (input, out) = (Path::new(&args.file), Path::new(&args.out));
    Paths::new()
        .input("FILE.csv", input)
        .output("-o", out)
        .check()?;
    let text = read_limited(input, crate::bounds::max_data_bytes())
        .map_err(|e| BadInput(format!("{}: {e}", args.file)))?;
    let data = Data::from_csv(&text).map_err(|e| {
        BadInput(format!(
            "{}:{}: field {}: {}",
            args.file, e.line, e.field, e.message
        ))
    })?;
    if data.is_empty() {
        return Err(BadInput(format!("{}: no samples after the header row", args.file)).into());
    }
    let mut opts = TrajectoryOptions {
        title: Some(args.file.clone()),
        ..Default::default()
    };
    if let Some(s) = &args.xy {
        let c = columns("xy", s, Some(2), &data, &args.file)?;
        opts.xy = Some([c[0].clone(), c[1].clone()]);
    }
    if let Some(s) = &args.config {
        let c = columns("config", s, Some(3), &data, &args.file)?;
        opts.config = Some([c[0].clone(), c[1].clone(), c[2].clone()]);
    }
    if let Some(s) = &args.series {
        opts.series = Some(columns("series", s, None, &data, &args.file)?);
    }
    if let Some(l) = args.wheelbase {
        if !(l.is_finite() && l > 0.0) {
            return Err(BadInput(format!("--wheelbase {l}: must be a number > 0")).into());
        }
        opts.vehicle = Some(Vehicle::Car { wheelbase: l });
    }
    let drawing = plot::trajectory_svg(&data, &opts).map_err(|e| match e {
        PlotError::UnknownColumn { role, .. } => BadInput(format!("--{role}: {e}")),
    })?;
    write_bytes("-o", out, drawing.svg.as_bytes())?;
    if args.json {
        crate::stdout::println(
            &json!({
                "file": args.out,
                "input": args.file,
                "samples": data.len(),
                "pictures": drawing.pictures,
            })
            .to_string(),
        )
    } else {
        crate::stdout::println(&summary(&args.out, &drawing.pictures))
    }
}

/// `wrote FILE: path (x, y, theta); configuration (x, y, theta); time_series (t, …)`.
pub fn summary(file: &str, pictures: &[plot::Picture]) -> String {
    let parts: Vec<String> = pictures
        .iter()
        .map(|p| format!("{} ({})", p.kind, p.columns.join(", ")))
        .collect();
    format!("wrote {file}: {}", parts.join("; "))
}

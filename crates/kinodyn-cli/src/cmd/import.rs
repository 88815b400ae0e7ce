//! `kinodyn import ROBOT.urdf [-o MODEL.toml] [--lock JOINT=VALUE …] [--gravity X,Y,Z]`:
//! a URDF robot written as a model file with spatial `[[bodies]]`
//! ([`kinodyn::urdf::model_file`]): fixed joints merged into the body they weld to,
//! joint limits kept as metadata, damping as dissipation, meshes as drawing
//! references. The file is loaded back before it is written, so what is written is a
//! model file every command reads. Without `-o`, it goes to stdout.
//!
//! A `<mimic>` joint is read only when it, or the joint it follows, is locked
//! (`--lock`): it is then welded at multiplier × value + offset. A URDF mistake is
//! reported at its line and column (exit 2).

use crate::args::{numbers, split_list};
use crate::files::{Paths, read_limited, write_bytes};
use crate::input::{self, BadInput};
use clap::Args;
use kinodyn::model::Model;
use kinodyn::urdf::UrdfOptions;
use std::path::PathBuf;

/// Arguments of `kinodyn import`.
#[derive(Debug, Args)]
pub struct ImportArgs {
    /// The URDF file.
    #[arg(value_name = "ROBOT.urdf")]
    urdf: PathBuf,
    /// Write the model file to FILE (default: stdout).
    #[arg(short = 'o', long = "out", value_name = "FILE.toml")]
    out: Option<PathBuf>,
    /// Hold a joint at a value (rad or m), welding it: `--lock finger_joint=0`,
    /// repeatable or a list.
    #[arg(long, value_name = "JOINT=VALUE", allow_hyphen_values = true)]
    lock: Vec<String>,
    /// Gravity's acceleration in the root link's frame (m/s², default 0,0,-9.81).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    gravity: Option<String>,
}

/// Runs `kinodyn import`.
pub fn run(args: ImportArgs) -> anyhow::Result<()> {
    let mut paths = Paths::new();
    paths.input("ROBOT.urdf", &args.urdf);
    if let Some(out) = &args.out {
        paths.output("--out", out);
    }
    paths.check()?;
    let mut options = UrdfOptions::default();
    if let Some(g) = &args.gravity {
        let axes = ["x", "y", "z"].map(String::from);
        let v = numbers("gravity", g, &axes)?;
        options.gravity = [v[0], v[1], v[2]].into();
    }
    options.locked = locks(&args.lock)?;
    let shown = args.urdf.display().to_string();
    let text = read_limited(&args.urdf, crate::bounds::max_file_bytes())
        .map_err(|e| BadInput(format!("ROBOT.urdf {shown}: {e}")))?;
    let model = Model::from_urdf(&text, &shown, &options)?;
    match &args.out {
        Some(out) => write_bytes("--out", out, model.text().as_bytes()),
        None => crate::stdout::print(model.text()),
    }
}

/// The `--lock` pairs, every list split.
fn locks(args: &[String]) -> Result<Vec<(String, f64)>, BadInput> {
    let items: Vec<String> = args
        .iter()
        .flat_map(|a| split_list(a).into_iter().map(|(_, s)| s.trim().to_string()))
        .collect();
    let mut out = Vec::new();
    for item in &items {
        let Some((name, value)) = item.split_once('=') else {
            return Err(BadInput(format!(
                "--lock {item}: expected JOINT=VALUE, such as `finger_joint=0`"
            )));
        };
        let expr =
            input::expression(value.trim()).map_err(|e| BadInput(format!("--lock {item}: {e}")))?;
        let v = kinodyn_sym::eval(&expr, &[])
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| BadInput(format!("--lock {item}: the value must be a finite number")))?;
        out.push((name.trim().to_string(), v));
    }
    Ok(out)
}

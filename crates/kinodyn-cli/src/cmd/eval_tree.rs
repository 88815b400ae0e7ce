//! `kinodyn eval` of a model with spatial bodies (a model file's or a URDF's), whose
//! objects are numbers from the recursive algorithms ([`kinodyn::compiled::TreeSystem`]):
//! `M` (CRBA), `b` = C q̇ + g + D q̇ and `gravity` (RNEA), `B`, `f` = (q̇, q̈(u = 0))
//! and `g` = (0, M⁻¹B), with `--u` `xdot` (ABA), with `--qddot` `tau` (RNEA).
//!
//! With `--frames`, the pose of every body frame in the world: `frames`, one entry a
//! body (`body`, `position` p in m, `rotation` R, the body's axes in the world's); with
//! `--frame-jacobians` each entry also has `jacobian`, the 6 × n J of (ṗ, ω) = J q̇ in
//! the world's axes, the linear rows first.

use crate::args::numbers;
use crate::input::BadInput;
use crate::report::{self, Element};
use kinodyn::compiled::TreeSystem;
use kinodyn::derive::report::{Entry, Key, Report, Value};
use kinodyn::model::Model;
use serde_json::{Value as Json, json};
use std::fmt::Write;

/// The rows of a matrix of numbers (a CRBA or Jacobian result).
macro_rules! rows {
    ($m:expr) => {{
        let m = $m;
        (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<f64>>())
            .collect::<Vec<Vec<f64>>>()
    }};
}

/// The entries of a vector of numbers.
macro_rules! column {
    ($v:expr) => {
        $v.iter().copied().collect::<Vec<f64>>()
    };
}

/// What `eval` was asked at one point of a tree model.
pub struct TreePoint<'a> {
    /// `--q`.
    pub q: &'a str,
    /// `--qdot`.
    pub qdot: Option<&'a str>,
    /// `--u`.
    pub u: Option<&'a str>,
    /// `--qddot`.
    pub qddot: Option<&'a str>,
    /// `--frames`.
    pub frames: bool,
    /// `--frame-jacobians`.
    pub frame_jacobians: bool,
    /// `--json`.
    pub json: bool,
}

/// Evaluates the tree model `m` at `at` and prints the result.
pub fn run(m: &Model, at: &TreePoint, mut notes: Vec<String>) -> anyhow::Result<()> {
    let system = TreeSystem::from_model(m)?;
    let names: Vec<String> = m.coordinate_names().iter().map(|s| s.to_string()).collect();
    let dots: Vec<String> = names.iter().map(|s| format!("{s}_dot")).collect();
    let n = names.len();
    let mut vector =
        |flag: &str, text: Option<&str>, names: &[String]| -> Result<Vec<f64>, BadInput> {
            match text {
                Some(t) => {
                    let v = numbers(flag, t, names)?;
                    let shown: Vec<String> = names
                        .iter()
                        .zip(&v)
                        .map(|(n, x)| format!("{n} = {}", x.text()))
                        .collect();
                    notes.push(format!("{:<7} {}", format!("{flag}:"), shown.join(", ")));
                    Ok(v)
                }
                None => Ok(vec![0.0; names.len()]),
            }
        };
    let q = vector("q", Some(at.q), &names)?;
    let qdot = vector("qdot", at.qdot, &dots)?;
    let inputs = m.inputs().to_vec();
    let u = at.u.map(|t| vector("u", Some(t), &inputs)).transpose()?;
    let accelerations: Vec<String> = names.iter().map(|s| format!("{s}_ddot")).collect();
    let qddot = at
        .qddot
        .map(|t| vector("qddot", Some(t), &accelerations))
        .transpose()?;

    let mut state = names.clone();
    state.extend(dots.iter().cloned());
    let mut r: Report<f64> = Report::new(m.name(), m.kind().as_str(), state, inputs.clone());
    r.notes = notes;
    let mass = system.mass_matrix(&q);
    let b = system.dynamics().input_matrix.clone();
    let mut put = |key: Key, value: Value<f64>| r.insert(Entry { key, value });
    put(Key::MassMatrix, Value::Matrix(rows!(&mass)));
    put(Key::Bias, Value::Vector(column!(system.bias(&q, &qdot))));
    put(Key::InputMatrix, Value::Matrix(rows!(&b)));
    put(Key::Gravity, Value::Vector(column!(system.gravity(&q))));
    let zero_u = vec![0.0; inputs.len()];
    let drift = system.acceleration(&q, &qdot, &zero_u);
    let mut f = qdot.clone();
    f.extend(drift.iter());
    put(Key::Drift, Value::Vector(f));
    // g = (0, M⁻¹B): q̈ of each input column, less the drift.
    let mut g = vec![vec![0.0; inputs.len()]; 2 * n];
    for k in 0..inputs.len() {
        let mut e = zero_u.clone();
        e[k] = 1.0;
        let with = system.acceleration(&q, &qdot, &e);
        for i in 0..n {
            g[n + i][k] = with[i] - drift[i];
        }
    }
    put(Key::InputFields, Value::Matrix(g));
    if let Some(u) = &u {
        let mut xdot = qdot.clone();
        xdot.extend(system.acceleration(&q, &qdot, u).iter());
        put(Key::StateDerivative, Value::Vector(xdot));
    }
    if let Some(a) = &qddot {
        put(
            Key::InverseDynamics,
            Value::Vector(column!(system.inverse_dynamics(&q, &qdot, a))),
        );
    }
    let frames = at
        .frames
        .then(|| frames_json(m, &system, &q, at.frame_jacobians));
    if at.json {
        let mut obj = report::json(&r, false);
        if let (Some(f), Json::Object(o)) = (frames, &mut obj) {
            o.insert("frames".into(), f);
        }
        crate::stdout::println(&obj.to_string())
    } else {
        let mut text = report::text(&r);
        if let Some(f) = &frames {
            text.push_str(&frames_text(f));
        }
        crate::stdout::print(&text)
    }
}

/// The frames of every body at q, as the JSON array of the module docs.
fn frames_json(m: &Model, system: &TreeSystem, q: &[f64], jacobians: bool) -> Json {
    let poses = system.frames(q);
    let entries: Vec<Json> = m
        .spatial_bodies()
        .iter()
        .zip(&poses)
        .enumerate()
        .map(|(i, (b, pose))| {
            let rotation: Vec<Vec<f64>> = (0..3)
                .map(|r| (0..3).map(|c| pose.rotation[(r, c)]).collect())
                .collect();
            let mut o = json!({
                "body": b.name,
                "position": pose.translation.iter().copied().collect::<Vec<f64>>(),
                "rotation": rotation,
            });
            if jacobians {
                o["jacobian"] = Json::from(rows!(&system.frame_jacobian(q, i)));
            }
            o
        })
        .collect();
    Json::from(entries)
}

/// The frames as text: each body's position, rotation and Jacobian.
fn frames_text(frames: &Json) -> String {
    let mut s =
        String::from("\nframes (position p in m, rotation R: the body's axes in the world's) =\n");
    let num = |v: &Json| v.as_f64().unwrap_or(f64::NAN);
    let grid = |m: &Json| -> String {
        let cells: Vec<Vec<String>> = m
            .as_array()
            .map(|rows| {
                rows.iter()
                    .map(|r| {
                        r.as_array()
                            .map_or_else(Vec::new, |r| r.iter().map(|x| num(x).text()).collect())
                    })
                    .collect()
            })
            .unwrap_or_default();
        let width = cells
            .iter()
            .flatten()
            .map(|c| c.chars().count())
            .max()
            .unwrap_or(0);
        cells
            .iter()
            .map(|r| {
                let padded: Vec<String> = r.iter().map(|c| format!("{c:>width$}")).collect();
                format!("    [ {} ]\n", padded.join("  "))
            })
            .collect()
    };
    for f in frames.as_array().into_iter().flatten() {
        let p: Vec<String> = f["position"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|x| num(x).text())
            .collect();
        let _ = writeln!(
            s,
            "  {}: p = [{}]",
            f["body"].as_str().unwrap_or(""),
            p.join(", ")
        );
        let _ = writeln!(s, "    R =");
        s.push_str(&grid(&f["rotation"]));
        if f.get("jacobian").is_some() {
            let _ = writeln!(s, "    J (rows vx, vy, vz, wx, wy, wz) =");
            s.push_str(&grid(&f["jacobian"]));
        }
    }
    s
}

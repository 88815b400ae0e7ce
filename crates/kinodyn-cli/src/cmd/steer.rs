//! `kinodyn steer MODEL --from x,y,theta --to x,y,theta [--method …] [--plot FILE.svg]
//! [--out FILE.csv] [--json]`: an open-loop plan from one pose to another, made by a planner of
//! [`kinodyn::plan`] and run through the model's own simulation (q̇ = G(q)v from its
//! file, Dormand–Prince 5(4) at rtol = atol = 10⁻¹², segment by segment) to report the
//! pose it reaches and whether that is the goal. The steering is
//! [`kinodyn::plan::steer`]; this command reads the arguments, writes the CSV and the
//! pictures, and lays the report out.
//!
//! The vehicle is decided by the structure of the model's G(q), never by its name
//! ([`kinodyn::plan::vehicle_match`]): a unicycle, a rear-wheel-drive car or a
//! front-wheel-drive car under any naming and order of the coordinates and a constant
//! invertible change of inputs w = T v. The planners run in the canonical (x, y, θ, φ)
//! and (v, ω); the plan printed is in the model's inputs, v = T⁻¹w.
//!
//! - unicycle: rotate-drive-rotate (default) or sinusoids;
//! - rear-wheel-drive car: Reeds–Shepp (default), Dubins or sinusoids; front-wheel
//!   drive: Reeds–Shepp (default) or Dubins. The car starts and ends with the wheel
//!   straight, φ = 0; its wheelbase is the matched ℓ at the parameters' values, its
//!   largest steering angle `--phi-max` or else the parameter named after the steering
//!   coordinate with `_max` (`phi_max` for a coordinate `phi`).
//!
//! The JSON keys: `method`, for car paths `word` and `length`, `segments`, `goal`,
//! `reached` (x, y, θ wrapped to (−π, π] at the end of the simulated plan), for cars
//! `phi` (the steering angle there), `error` = max(|Δx|, |Δy|, |wrap(Δθ)|),
//! `simulation` (`method`, `rtol`, `atol`, `status`, `samples`), with `--plot`
//! `plot` (`file`, `pictures`); then `status` (`reached` when `error` ≤ `tolerance`,
//! else `missed`, exit code 1), `tolerance`, and `vehicle` (`structure`,
//! `coordinates`: the model's coordinate playing x, y, theta, phi; `input_map`: T;
//! for a car `wheelbase`).

use crate::args::{ModelArgs, numbers};
use crate::cmd::steer_sim;
use crate::input::BadInput;
use crate::report::Element;
use clap::{Args, ValueEnum};
use kinodyn::model::Model;
use kinodyn::plan::steer::{
    SUPPORTED, SteerError, SteerMethod, SteerOptions, SteerReport, SteerStatus, SteerVehicle,
    representable,
};
use kinodyn::plan::{PlanError, Pose, SegmentInputs, VehicleStructure};
use serde_json::{Value, json};

/// The planners `steer` offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Method {
    /// The unicycle's turn in place, drive straight, turn in place.
    RotateDriveRotate,
    /// Shortest forward path of bounded curvature (car).
    Dubins,
    /// Shortest forward-and-reverse path of bounded curvature (car).
    ReedsShepp,
    /// Murray–Sastry sinusoids in chained form (unicycle, rear-wheel-drive car).
    Sinusoids,
}

impl Method {
    /// The library's planner.
    fn planner(self) -> SteerMethod {
        match self {
            Method::RotateDriveRotate => SteerMethod::RotateDriveRotate,
            Method::Dubins => SteerMethod::Dubins,
            Method::ReedsShepp => SteerMethod::ReedsShepp,
            Method::Sinusoids => SteerMethod::Sinusoids,
        }
    }
}

/// Arguments of `kinodyn steer`.
#[derive(Debug, Args)]
pub struct SteerArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The start pose x, y, theta (m, m, rad): `--from 0,0,0`.
    #[arg(long, value_name = "X,Y,THETA", allow_hyphen_values = true)]
    from: String,
    /// The goal pose x, y, theta (m, m, rad): `--to 1,2,pi/2`.
    #[arg(long, value_name = "X,Y,THETA", allow_hyphen_values = true)]
    to: String,
    /// The planner (default: rotate-drive-rotate for the unicycle, reeds-shepp for cars).
    #[arg(long, value_enum)]
    method: Option<Method>,
    /// The drive speed bound v_max (m/s, default 1).
    #[arg(long = "v-max", value_name = "V", allow_hyphen_values = true)]
    v_max: Option<String>,
    /// The turning rate (unicycle) or steering rate (car) bound omega_max (rad/s,
    /// default 1).
    #[arg(long = "omega-max", value_name = "OMEGA", allow_hyphen_values = true)]
    omega_max: Option<String>,
    /// The car's largest steering angle phi_max (rad, in (0, pi/2); default the
    /// model's parameter named after its steering coordinate with `_max`).
    #[arg(long = "phi-max", value_name = "PHI", allow_hyphen_values = true)]
    phi_max: Option<String>,
    /// The largest error = max(|dx|, |dy|, |wrap(dtheta)|) of the simulated end that
    /// counts as the goal reached (default 1e-6); a larger one exits with code 1.
    #[arg(long, value_name = "TOL", allow_hyphen_values = true)]
    tolerance: Option<String>,
    /// Draw the simulated plan (path with the vehicle, configuration space, states
    /// and inputs over time) into this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<String>,
    /// Write the simulated plan (t, the coordinates, the inputs) as CSV.
    #[arg(long, value_name = "FILE.csv")]
    out: Option<String>,
    /// Print one JSON object instead of plain text.
    #[arg(long)]
    json: bool,
}

/// Runs `kinodyn steer`.
pub fn run(args: SteerArgs) -> anyhow::Result<()> {
    let loaded = args.model.load()?;
    let m = &loaded.model;
    let model_arg = &args.model.model;
    let vehicle = SteerVehicle::of(m).map_err(|e| refusal(e, model_arg))?;
    let pose_names = ["x".to_string(), "y".to_string(), "theta".to_string()];
    let from = pose(&numbers("from", &args.from, &pose_names)?);
    let to = pose(&numbers("to", &args.to, &pose_names)?);
    let positive = |flag: &str, given: &Option<String>, default: f64| -> Result<f64, BadInput> {
        let Some(s) = given else { return Ok(default) };
        let v = numbers(flag, s, &[flag.replace('-', "_")])?[0];
        if v > 0.0 {
            Ok(v)
        } else {
            Err(BadInput(format!("--{flag} {s}: must be > 0")))
        }
    };
    let mut options = SteerOptions {
        method: args.method.map(Method::planner),
        v_max: positive("v-max", &args.v_max, 1.0)?,
        omega_max: positive("omega-max", &args.omega_max, 1.0)?,
        tolerance: positive("tolerance", &args.tolerance, 1e-6)?,
        phi_max: None,
    };
    if let (VehicleStructure::Car(_), Some(s)) = (vehicle.frame.structure, &args.phi_max) {
        options.phi_max = Some(numbers("phi-max", s, &["phi_max".to_string()])?[0]);
    }
    let report = vehicle
        .steer(m, &from, &to, &options)
        .map_err(|e| steer_error(e, m))?;
    let sim = &report.simulation;
    if let Some(file) = &args.out {
        std::fs::write(file, sim.trajectory.to_csv(&sim.states, &sim.inputs))
            .map_err(|e| anyhow::anyhow!("--out {file}: cannot write: {e}"))?;
    }
    let drawing = match &args.plot {
        Some(file) => {
            let mut title = format!("{}, {}", m.name(), report.method.name());
            if let Some(p) = &report.path {
                title += &format!(": {}", p.word(true));
            }
            Some(steer_sim::plot(file, m, sim, &to, title)?)
        }
        None => None,
    };

    if args.json {
        let Value::Object(reported) = serde_json::to_value(&report)? else {
            anyhow::bail!("the steering report is not a JSON object");
        };
        // `plot` follows `simulation`.
        let mut o = serde_json::Map::new();
        for (key, value) in reported {
            let after_simulation = key == "simulation";
            o.insert(key, value);
            if let (true, Some(file), Some(d)) = (after_simulation, &args.plot, &drawing) {
                o.insert("plot".into(), json!({"file": file, "pictures": d.pictures}));
            }
        }
        crate::stdout::println(&Value::Object(o).to_string())?;
    } else {
        let text = Report {
            model: m.name(),
            report: &report,
            inputs: &m.driven_inputs(),
        };
        let mut out = text.text();
        if let (Some(file), Some(d)) = (&args.plot, &drawing) {
            out.push_str(&crate::cmd::plot::summary(file, &d.pictures));
            out.push('\n');
        }
        crate::stdout::print(&out)?;
    }
    if report.status == SteerStatus::Missed {
        anyhow::bail!(
            "the simulated plan ends {:e} from the goal, more than the tolerance \
             {:e}: status `missed`",
            report.error,
            report.tolerance
        );
    }
    Ok(())
}

/// Why MODEL cannot be steered, as a [`BadInput`] naming MODEL and what steer
/// supports.
fn refusal(e: SteerError, model_arg: &str) -> BadInput {
    BadInput(match e {
        SteerError::NotKinematic { kind } => {
            format!("MODEL `{model_arg}` is a {kind} model; {SUPPORTED}")
        }
        SteerError::Parameters { structure, source } => format!(
            "MODEL `{model_arg}` is a {structure} at other parameter values: {source} (set \
             them with --param)"
        ),
        e => format!("MODEL `{model_arg}`: {e}"),
    })
}

/// A steering error with the flags it concerns: a bad request is a [`BadInput`], a
/// planner finding no path or a simulation that fails is a failure.
fn steer_error(e: SteerError, m: &Model) -> anyhow::Error {
    let bad = |s: String| anyhow::Error::new(BadInput(s));
    match e {
        SteerError::TooFar {
            which,
            far,
            tolerance,
        } => bad(format!(
            "--{}: at |x|, |y| = {far:e} m doubles are {:e} m apart, too coarse for the \
             tolerance {tolerance:e}; poses within {:e} m of the origin can be reached",
            if which == "start" { "from" } else { "to" },
            far * f64::EPSILON,
            representable(tolerance)
        )),
        SteerError::NotOffered { .. } => bad(format!("--method {e}")),
        SteerError::Plan {
            source: PlanError::NoPath { .. },
            ..
        } => anyhow::anyhow!("--method {e}"),
        SteerError::Plan { .. } => bad(format!("--method {e}")),
        SteerError::Limits(source) => bad(format!(
            "the car's limits (its wheelbase and largest steering angle from --param or \
             --phi-max; --v-max, --omega-max): {source}"
        )),
        SteerError::NoSteeringLimit { .. } => {
            bad(format!("MODEL `{}`: {e}; give --phi-max", m.name()))
        }
        SteerError::NotPositive { .. } => bad(e.to_string()),
        e => anyhow::anyhow!("{e}"),
    }
}

/// The first three numbers as a pose.
fn pose(v: &[f64]) -> Pose {
    [v[0], v[1], v[2]]
}

/// What the text report shows.
struct Report<'a> {
    /// The model's name.
    model: &'a str,
    /// The steering.
    report: &'a SteerReport,
    /// The model's input names.
    inputs: &'a [String],
}

impl Report<'_> {
    /// The plan for a person: a header, one line per segment, then the pose reached
    /// and the error with the status.
    fn text(&self) -> String {
        let r = self.report;
        let mut out = format!(
            "{} ({}), {}: {} segments, {} s",
            self.model,
            r.vehicle.frame.structure.name(),
            r.method.name(),
            r.plan.segments.len(),
            r.plan.duration().text()
        );
        if let Some(p) = &r.path {
            out += &format!(", path {} of length {} m", p.word(true), p.length().text());
        }
        out.push('\n');
        let name = |i: usize| {
            self.inputs
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("u{}", i + 1))
        };
        for (k, seg) in r.plan.segments.iter().enumerate() {
            let values: Vec<String> = match &seg.inputs {
                SegmentInputs::Constant(u) => u.iter().map(Element::text).collect(),
                SegmentInputs::Expressions(u) => u.clone(),
            };
            let shown: Vec<String> = values
                .iter()
                .enumerate()
                .map(|(i, v)| format!("{} = {v}", name(i)))
                .collect();
            out += &format!(
                "{:>3}. {}  for {} s\n",
                k + 1,
                shown.join(", "),
                seg.duration.text()
            );
        }
        let c = &r.vehicle.coordinates;
        let reached = &r.reached;
        out += &format!(
            "reached: {} = {}, {} = {}, {} = {}",
            c[0],
            reached[0].text(),
            c[1],
            reached[1].text(),
            c[2],
            reached[2].text()
        );
        if let (Some(phi), Some(name)) = (r.phi, c.get(3)) {
            out += &format!(", {name} = {}", phi.text());
        }
        out += &format!(
            "\nerror:   {:e}, {} (tolerance {:e})\n",
            r.error,
            r.status.as_str(),
            r.tolerance
        );
        out
    }
}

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
//! Any other kinematic model is steered by shooting
//! ([`kinodyn::plan::steer_shooting`]) between states given as all its coordinates,
//! with `--input-max` and `--coordinate-max` as its bounds; every vehicle offers
//! shooting too (`--method shooting`).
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
use kinodyn::plan::shooting::CoordinateBound;
use kinodyn::plan::steer::{
    SUPPORTED, SteerError, SteerMethod, SteerOptions, SteerReport, SteerStatus, SteerVehicle,
    representable,
};
use kinodyn::plan::steer_shooting::{
    ModelSteerOptions, ModelSteerReport, ModelSteerStatus, ShootingSummary, steer_model,
};
use kinodyn::plan::{Plan, PlanError, Pose, SegmentInputs};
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
    /// Levenberg–Marquardt shooting on Fourier inputs (any controllable driftless
    /// model; the only planner for a model that is no vehicle).
    Shooting,
}

impl Method {
    /// The library's planner.
    fn planner(self) -> SteerMethod {
        match self {
            Method::RotateDriveRotate => SteerMethod::RotateDriveRotate,
            Method::Dubins => SteerMethod::Dubins,
            Method::ReedsShepp => SteerMethod::ReedsShepp,
            Method::Sinusoids => SteerMethod::Sinusoids,
            Method::Shooting => SteerMethod::Shooting,
        }
    }
}

/// Arguments of `kinodyn steer`.
#[derive(Debug, Args)]
pub struct SteerArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The start pose x, y, theta (m, m, rad) of a vehicle: `--from 0,0,0`; for a
    /// model that is no vehicle, its coordinates in the file's order.
    #[arg(long, value_name = "X,Y,THETA", allow_hyphen_values = true)]
    from: String,
    /// The goal pose x, y, theta (m, m, rad) of a vehicle: `--to 1,2,pi/2`; for a
    /// model that is no vehicle, its coordinates in the file's order.
    #[arg(long, value_name = "X,Y,THETA", allow_hyphen_values = true)]
    to: String,
    /// The planner (default: rotate-drive-rotate for the unicycle, reeds-shepp for
    /// cars, shooting for any other kinematic model).
    #[arg(long, value_enum)]
    method: Option<Method>,
    /// Bounds on the inputs of a model that is no vehicle, one per input in the
    /// file's order (`--input-max 1,0.5`); the shooting plan is time-scaled to them.
    #[arg(
        long = "input-max",
        value_name = "U1,U2,...",
        allow_hyphen_values = true
    )]
    input_max: Option<String>,
    /// Bounds on coordinates of a model that is no vehicle along the whole plan:
    /// `--coordinate-max phi=1` keeps |phi| ≤ 1 (a steering angle away from the
    /// singularity of tan at ±pi/2); a list `a=1,b=2`.
    #[arg(
        long = "coordinate-max",
        value_name = "NAME=VALUE,...",
        allow_hyphen_values = true
    )]
    coordinate_max: Option<String>,
    /// The drive speed bound v_max (m/s, default 1).
    #[arg(long = "v-max", value_name = "V", allow_hyphen_values = true)]
    v_max: Option<String>,
    /// The turning rate (unicycle) or steering rate (car) bound omega_max (rad/s,
    /// default 1).
    #[arg(long = "omega-max", value_name = "OMEGA", allow_hyphen_values = true)]
    omega_max: Option<String>,
    /// The car's largest steering angle phi_max (rad, in (0, pi/2); default the
    /// model's parameter named after its steering coordinate with `_max`); an error
    /// for a vehicle without a steering angle (the unicycle) or a model that is no
    /// vehicle.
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
    let vehicle = match SteerVehicle::of(m) {
        Ok(v) => v,
        Err(SteerError::NoVehicle) => return run_model(&args, m),
        Err(e) => return Err(refusal(e, model_arg).into()),
    };
    for (flag, given) in [
        ("input-max", &args.input_max),
        ("coordinate-max", &args.coordinate_max),
    ] {
        if given.is_some() {
            return Err(BadInput(format!(
                "--{flag}: the {} is bounded by --v-max, --omega-max (and a car's --phi-max)",
                vehicle.frame.structure.name()
            ))
            .into());
        }
    }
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
    if let Some(s) = &args.phi_max {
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
            Some(steer_sim::plot(file, m, sim, Some(&to), title)?)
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
        SteerError::NoSteeringAngle { .. } => bad(format!("--phi-max: {e}")),
        SteerError::StateSize { which, .. } => bad(format!(
            "--{}: {e}",
            if which == "start" { "from" } else { "to" }
        )),
        SteerError::InputBoundCount { .. } => bad(format!("--input-max: {e}")),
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
        out += &segment_lines(&r.plan, self.inputs);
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
        let p = &r.peaks;
        out += &format!(
            "peaks:   |v| = {} (v_max {}), |omega| = {} (omega_max {})",
            p.v.text(),
            r.limits.v_max.text(),
            p.omega.text(),
            r.limits.omega_max.text()
        );
        if let (Some(phi), Some(max)) = (p.phi, r.limits.phi_max) {
            out += &format!(", |phi| = {} (phi_max {})", phi.text(), max.text());
        }
        out.push('\n');
        if let Some(s) = &r.shooting {
            out += &shooting_line(s);
        }
        out
    }
}

/// The shooting's iterations, attempts and convergence, as a line.
fn shooting_line(s: &ShootingSummary) -> String {
    format!(
        "shooting: {} iterations in {} attempts, {} harmonics, {} (residual {:e}){}\n",
        s.iterations,
        s.attempts,
        s.harmonics,
        if s.converged {
            "converged"
        } else {
            "not converged"
        },
        s.residual,
        if s.warm_start { ", warm-started" } else { "" }
    )
}

/// The segments of a plan, one line each, inputs by name.
fn segment_lines(plan: &Plan, inputs: &[String]) -> String {
    let name = |i: usize| {
        inputs
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("u{}", i + 1))
    };
    let mut out = String::new();
    for (k, seg) in plan.segments.iter().enumerate() {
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
    out
}

/// `kinodyn steer` for a kinematic model that is no vehicle: shooting from the state
/// `--from` to the state `--to`.
fn run_model(args: &SteerArgs, m: &Model) -> anyhow::Result<()> {
    if let Some(method) = args.method.filter(|&x| x != Method::Shooting) {
        return Err(BadInput(format!(
            "--method {}: not for MODEL `{}`, whose G(q) is no vehicle's; it offers shooting",
            method.planner().name(),
            args.model.model
        ))
        .into());
    }
    if args.phi_max.is_some() {
        return Err(BadInput(format!(
            "--phi-max: MODEL `{}` is no car, and has no steering angle to bound",
            args.model.model
        ))
        .into());
    }
    for (flag, given) in [("v-max", &args.v_max), ("omega-max", &args.omega_max)] {
        if given.is_some() {
            return Err(BadInput(format!(
                "--{flag}: MODEL `{}` is no vehicle; bound its inputs with --input-max",
                args.model.model
            ))
            .into());
        }
    }
    let names = m.coordinate_names();
    let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    let from = numbers("from", &args.from, &names)?;
    let to = numbers("to", &args.to, &names)?;
    let inputs: Vec<String> = kinodyn::derive::kinematics(m)
        .map(|k| k.inputs.iter().map(|v| v.to_string()).collect())
        .unwrap_or_default();
    let input_max = match &args.input_max {
        Some(s) => {
            let v = numbers("input-max", s, &inputs)?;
            if let Some(bad) = v.iter().find(|x| **x <= 0.0) {
                return Err(BadInput(format!("--input-max {s}: {bad} must be > 0")).into());
            }
            Some(v)
        }
        None => None,
    };
    let tolerance = match &args.tolerance {
        Some(s) => {
            let v = numbers("tolerance", s, &["tolerance".to_string()])?[0];
            if v.is_nan() || v <= 0.0 {
                return Err(BadInput(format!("--tolerance {s}: must be > 0")).into());
            }
            Some(v)
        }
        None => None,
    };
    let coordinate_max = match &args.coordinate_max {
        Some(s) => coordinate_bounds(s, &names)?,
        None => Vec::new(),
    };
    let options = ModelSteerOptions {
        input_max,
        tolerance,
        coordinate_max,
    };
    let report = steer_model(m, &from, &to, &options).map_err(|e| steer_error(e, m))?;
    let sim = &report.simulation;
    if let Some(file) = &args.out {
        std::fs::write(file, sim.trajectory.to_csv(&sim.states, &sim.inputs))
            .map_err(|e| anyhow::anyhow!("--out {file}: cannot write: {e}"))?;
    }
    let drawing = match &args.plot {
        Some(file) => Some(steer_sim::plot(
            file,
            m,
            sim,
            None,
            format!("{}, shooting", m.name()),
        )?),
        None => None,
    };
    if args.json {
        let Value::Object(reported) = serde_json::to_value(&report)? else {
            anyhow::bail!("the steering report is not a JSON object");
        };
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
        let mut out = model_text(m.name(), &report, &inputs);
        if let (Some(file), Some(d)) = (&args.plot, &drawing) {
            out.push_str(&crate::cmd::plot::summary(file, &d.pictures));
            out.push('\n');
        }
        crate::stdout::print(&out)?;
    }
    match report.status {
        ModelSteerStatus::Reached => Ok(()),
        ModelSteerStatus::Missed => anyhow::bail!(
            "the simulated plan ends {:e} from the goal, more than the tolerance {:e}: \
             status `missed` (the shooting {})",
            report.error,
            report.tolerance,
            if report.shooting.converged {
                "converged under its own integration"
            } else {
                "did not converge"
            }
        ),
        ModelSteerStatus::NotControllable => anyhow::bail!(
            "the simulated plan ends {:e} from the goal: status `not_controllable` (span G \
             fails the rank condition, so not every state can be reached)",
            report.error
        ),
    }
}

/// `--coordinate-max NAME=VALUE,...` against the model's coordinates.
fn coordinate_bounds(s: &str, names: &[String]) -> Result<Vec<CoordinateBound>, BadInput> {
    let mut out = Vec::new();
    for piece in s.split(',') {
        let Some((name, value)) = piece.split_once('=') else {
            return Err(BadInput(format!(
                "--coordinate-max {s}: `{piece}` is not NAME=VALUE"
            )));
        };
        let name = name.trim();
        let Some(coordinate) = names.iter().position(|n| n == name) else {
            return Err(BadInput(format!(
                "--coordinate-max {s}: `{name}` is not a coordinate; the coordinates are {}",
                names.join(", ")
            )));
        };
        let limit = numbers("coordinate-max", value, &[name.to_string()])?[0];
        if limit.is_nan() || limit <= 0.0 {
            return Err(BadInput(format!(
                "--coordinate-max {s}: the bound of `{name}` must be > 0"
            )));
        }
        out.push(CoordinateBound { coordinate, limit });
    }
    Ok(out)
}

/// The plan of a model that is no vehicle for a person.
fn model_text(model: &str, r: &ModelSteerReport, inputs: &[String]) -> String {
    let mut out = format!(
        "{model} (no vehicle; {}), shooting: {} segment, {} s\n",
        match r.controllable {
            Some(true) => "controllable",
            Some(false) => "not controllable",
            None => "controllability unknown",
        },
        r.plan.segments.len(),
        r.plan.duration().text()
    );
    out += &segment_lines(&r.plan, inputs);
    let reached: Vec<String> = r
        .coordinates
        .iter()
        .zip(&r.reached)
        .map(|(c, v)| format!("{c} = {}", v.text()))
        .collect();
    out += &format!("reached: {}\n", reached.join(", "));
    out += &format!(
        "error:   {:e}, {} (tolerance {:e})\n",
        r.error,
        r.status.as_str(),
        r.tolerance
    );
    let peaks: Vec<String> = inputs
        .iter()
        .zip(&r.peaks)
        .enumerate()
        .map(|(j, (name, p))| match r.input_max.as_ref().map(|b| b[j]) {
            Some(b) => format!("|{name}| = {} (max {})", p.text(), b.text()),
            None => format!("|{name}| = {}", p.text()),
        })
        .collect();
    out += &format!("peaks:   {}\n", peaks.join(", "));
    out += &shooting_line(&r.shooting);
    out
}

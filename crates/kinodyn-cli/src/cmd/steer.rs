//! `kinodyn steer MODEL --from x,y,theta --to x,y,theta [--method …] [--plot FILE.svg]
//! [--out FILE.csv] [--json]`: an open-loop plan from one pose to another, made by a planner of
//! [`kinodyn::plan`] and run through the model's own simulation (q̇ = G(q)v from its
//! file, Dormand–Prince 5(4) at rtol = atol = 10⁻¹², segment by segment) to report the
//! pose it reaches and whether that is the goal.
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
use kinodyn::model::{Model, ModelKind};
use kinodyn::plan::{
    self, CarDrive, CarLimits, CurvaturePath, Plan, PlanError, Pose, SegmentInputs,
    SinusoidOptions, UnicycleBounds, VehicleFrame, VehicleMatch, VehicleStructure,
};
use kinodyn_sym::Symbol;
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
    /// The method's name as the command line spells it.
    fn name(self) -> &'static str {
        match self {
            Method::RotateDriveRotate => "rotate-drive-rotate",
            Method::Dubins => "dubins",
            Method::ReedsShepp => "reeds-shepp",
            Method::Sinusoids => "sinusoids",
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

/// What `steer` plans for, as its refusals say.
const SUPPORTED: &str = "steer plans for kinematic models whose q̇ = G(q)v is, under any \
naming and order of the coordinates and a constant invertible change of the inputs, the \
unicycle (x, y, θ): G = [[cos θ, 0], [sin θ, 0], [0, 1]]; the rear-wheel-drive car \
(x, y, θ, φ): G = [[cos θ, 0], [sin θ, 0], [tan φ / l, 0], [0, 1]]; or the \
front-wheel-drive car: G = [[cos θ cos φ, 0], [sin θ cos φ, 0], [sin φ / l, 0], [0, 1]]";

/// The largest |coordinate| of a pose at which the doubles are spaced by at most a
/// quarter of `tolerance`: farther goals cannot be reached within it.
fn representable(tolerance: f64) -> f64 {
    tolerance / 4.0 / f64::EPSILON
}

/// A plan with what the report says about it.
struct Steered {
    method: Method,
    plan: Plan,
    path: Option<CurvaturePath>,
}

/// Runs `kinodyn steer`.
pub fn run(args: SteerArgs) -> anyhow::Result<()> {
    let loaded = args.model.load()?;
    let m = &loaded.model;
    let found = vehicle(m, &args.model.model)?;
    let frame = found.bind(&m.parameter_values()).map_err(|e| {
        BadInput(format!(
            "MODEL `{}` is a {} at other parameter values: {e} (set them with --param)",
            args.model.model,
            found.structure.name()
        ))
    })?;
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
    let v_max = positive("v-max", &args.v_max, 1.0)?;
    let omega_max = positive("omega-max", &args.omega_max, 1.0)?;
    let tolerance = positive("tolerance", &args.tolerance, 1e-6)?;
    for (flag, p) in [("from", &from), ("to", &to)] {
        let far = p[0].abs().max(p[1].abs());
        if far > representable(tolerance) {
            return Err(BadInput(format!(
                "--{flag}: at |x|, |y| = {far:e} m doubles are {:e} m apart, too coarse for \
                 the tolerance {tolerance:e}; poses within {:e} m of the origin can be reached",
                far * f64::EPSILON,
                representable(tolerance)
            ))
            .into());
        }
    }

    let steered = match frame.structure {
        VehicleStructure::Unicycle => steer_unicycle(args.method, &from, &to, v_max, omega_max)?,
        VehicleStructure::Car(drive) => {
            let wheelbase = frame.wheelbase.expect("a matched car has a wheelbase");
            let mut limits = CarLimits::new(wheelbase, phi_max(m, &frame, &args.phi_max)?);
            limits.v_max = v_max;
            limits.omega_max = omega_max;
            steer_car(args.method, drive, &limits, &from, &to)?
        }
    };
    let model_plan = frame.model_plan(&steered.plan);
    let sim = steer_sim::simulate(m, &model_plan, &frame.model_state(&from, 0.0))?;
    let (_, reached) = sim
        .trajectory
        .last()
        .ok_or_else(|| anyhow::anyhow!("simulating the plan: no samples"))?;
    let (end, phi) = frame.pose(reached);
    // θ is an angle coordinate: reported wrapped to (−π, π].
    let reached_pose = [end[0], end[1], plan::wrap_angle(end[2])];
    let error = plan::pose_error(&reached_pose, &to);
    let status = if error <= tolerance {
        "reached"
    } else {
        "missed"
    };
    if let Some(file) = &args.out {
        std::fs::write(file, sim.trajectory.to_csv(&sim.states, &sim.inputs))
            .map_err(|e| anyhow::anyhow!("--out {file}: cannot write: {e}"))?;
    }
    let drawing = match &args.plot {
        Some(file) => {
            let mut title = format!("{}, {}", m.name(), steered.method.name());
            if let Some(p) = &steered.path {
                title += &format!(": {}", p.word(true));
            }
            Some(steer_sim::plot(file, m, &sim, &to, title)?)
        }
        None => None,
    };

    let names: Vec<String> = frame
        .coordinates
        .iter()
        .map(|&i| m.coordinates()[i].name.clone())
        .collect();
    if args.json {
        let mut o = serde_json::Map::new();
        o.insert("method".into(), Value::from(steered.method.name()));
        if let Some(p) = &steered.path {
            o.insert("word".into(), Value::from(p.word(true)));
            o.insert("length".into(), json!(p.length()));
        }
        o.insert(
            "segments".into(),
            serde_json::to_value(&model_plan.segments)?,
        );
        o.insert("goal".into(), json!(to));
        o.insert("reached".into(), json!(reached_pose));
        if let Some(phi) = phi {
            o.insert("phi".into(), json!(phi));
        }
        o.insert("error".into(), json!(error));
        o.insert(
            "simulation".into(),
            json!({
                "method": "dopri5",
                "rtol": sim.how.tolerance,
                "atol": sim.how.tolerance,
                "status": sim.trajectory.status.as_str(),
                "samples": sim.trajectory.len(),
            }),
        );
        if let (Some(file), Some(d)) = (&args.plot, &drawing) {
            o.insert("plot".into(), json!({"file": file, "pictures": d.pictures}));
        }
        o.insert("status".into(), Value::from(status));
        o.insert("tolerance".into(), json!(tolerance));
        let mut v = json!({
            "structure": frame.structure.key(),
            "coordinates": frame.structure.coordinate_names().iter().zip(&names)
                .map(|(c, n)| (c.to_string(), Value::from(n.as_str())))
                .collect::<serde_json::Map<_, _>>(),
            "input_map": frame.input_map,
        });
        if let Some(l) = frame.wheelbase {
            v["wheelbase"] = json!(l);
        }
        o.insert("vehicle".into(), v);
        crate::stdout::println(&Value::Object(o).to_string())?;
    } else {
        let report = Report {
            model: m.name(),
            structure: frame.structure,
            steered: &steered,
            plan: &model_plan,
            inputs: &m.driven_inputs(),
            coordinates: &names,
        };
        let mut out = report.text(&reached_pose, phi, error, status, tolerance);
        if let (Some(file), Some(d)) = (&args.plot, &drawing) {
            out.push_str(&crate::cmd::plot::summary(file, &d.pictures));
            out.push('\n');
        }
        crate::stdout::print(&out)?;
    }
    if status == "missed" {
        anyhow::bail!(
            "the simulated plan ends {error:e} from the goal, more than the tolerance \
             {tolerance:e}: status `missed`"
        );
    }
    Ok(())
}

/// The vehicle MODEL's G(q) is, or the reason it cannot be steered (a [`BadInput`]
/// naming MODEL and what steer supports).
fn vehicle(m: &Model, model_arg: &str) -> Result<VehicleMatch, BadInput> {
    if m.kind() != ModelKind::Kinematic {
        return Err(BadInput(format!(
            "MODEL `{model_arg}` is a {} model; {SUPPORTED}",
            m.kind().as_str()
        )));
    }
    if let Err(e) = kinodyn::derive::kinematics(m) {
        return Err(BadInput(format!("MODEL `{model_arg}`: {e}; {SUPPORTED}")));
    }
    VehicleMatch::of_kinematics(m).ok_or_else(|| {
        BadInput(format!(
            "MODEL `{model_arg}`: its G(q) is none of the vehicles steer plans for; {SUPPORTED}"
        ))
    })
}

/// The car's largest steering angle: `--phi-max`, or the model's parameter named
/// after the steering coordinate with `_max`.
fn phi_max(m: &Model, frame: &VehicleFrame, given: &Option<String>) -> Result<f64, BadInput> {
    if let Some(s) = given {
        return Ok(numbers("phi-max", s, &["phi_max".to_string()])?[0]);
    }
    let steering = &m.coordinates()[frame.coordinates[3]].name;
    let name = format!("{steering}_max");
    m.parameter_values()
        .get(&Symbol::new(&name))
        .copied()
        .ok_or_else(|| {
            BadInput(format!(
                "MODEL `{}`: the car's largest steering angle: no parameter `{name}` (its \
                 steering coordinate `{steering}` with `_max`); give --phi-max",
                m.name()
            ))
        })
}

/// The first three numbers as a pose.
fn pose(v: &[f64]) -> Pose {
    [v[0], v[1], v[2]]
}

/// A planner's error: a bad request is a [`BadInput`] naming `--method`; a planner
/// finding no path is a failure.
fn plan_error(method: Method, e: PlanError) -> anyhow::Error {
    match e {
        PlanError::NoPath { .. } => anyhow::anyhow!("--method {}: {e}", method.name()),
        _ => BadInput(format!("--method {}: {e}", method.name())).into(),
    }
}

/// A method the vehicle does not offer.
fn not_offered(method: Method, vehicle: &str, offered: &str) -> anyhow::Error {
    BadInput(format!(
        "--method {}: not for the {vehicle}; it offers {offered}",
        method.name()
    ))
    .into()
}

/// The unicycle's plan.
fn steer_unicycle(
    method: Option<Method>,
    from: &Pose,
    to: &Pose,
    v_max: f64,
    omega_max: f64,
) -> anyhow::Result<Steered> {
    let method = method.unwrap_or(Method::RotateDriveRotate);
    let plan = match method {
        Method::RotateDriveRotate => {
            plan::rotate_drive_rotate(from, to, UnicycleBounds { v_max, omega_max })
        }
        Method::Sinusoids => plan::sinusoids_unicycle(from, to, SinusoidOptions::default()),
        _ => {
            return Err(not_offered(
                method,
                "unicycle",
                "rotate-drive-rotate and sinusoids",
            ));
        }
    }
    .map_err(|e| plan_error(method, e))?;
    Ok(Steered {
        method,
        plan,
        path: None,
    })
}

/// The car's plan, from and to φ = 0.
fn steer_car(
    method: Option<Method>,
    drive: CarDrive,
    limits: &CarLimits,
    from: &Pose,
    to: &Pose,
) -> anyhow::Result<Steered> {
    let method = method.unwrap_or(Method::ReedsShepp);
    let wheelbase = limits.wheelbase;
    let (vehicle, offered) = match drive {
        CarDrive::Rear => ("rear-wheel-drive car", "reeds-shepp, dubins and sinusoids"),
        CarDrive::Front => ("front-wheel-drive car", "reeds-shepp and dubins"),
    };
    let err = |e| plan_error(method, e);
    limits.validate().map_err(|e| {
        BadInput(format!(
            "the car's limits (its wheelbase and largest steering angle from --param or \
             --phi-max; --v-max, --omega-max): {e}"
        ))
    })?;
    let rho = limits.turning_radius();
    let (plan, path) = match method {
        Method::ReedsShepp | Method::Dubins => {
            let path = if method == Method::Dubins {
                plan::dubins(from, to, rho)
            } else {
                plan::reeds_shepp(from, to, rho)
            }
            .map_err(err)?;
            let plan = plan::car_plan(&path, drive, limits).map_err(err)?;
            (plan, Some(path))
        }
        Method::Sinusoids if matches!(drive, CarDrive::Rear) => {
            let plan = plan::sinusoids_car(from, to, wheelbase, SinusoidOptions::default())
                .map_err(err)?;
            (plan, None)
        }
        _ => return Err(not_offered(method, vehicle, offered)),
    };
    Ok(Steered { method, plan, path })
}

/// What the text report shows.
struct Report<'a> {
    /// The model's name.
    model: &'a str,
    /// The vehicle its G is.
    structure: VehicleStructure,
    /// The plan in the canonical inputs, with its method and path.
    steered: &'a Steered,
    /// The plan in the model's inputs.
    plan: &'a Plan,
    /// The model's input names.
    inputs: &'a [String],
    /// The model's coordinates playing x, y, θ (and φ).
    coordinates: &'a [String],
}

impl Report<'_> {
    /// The plan for a person: a header, one line per segment, then the pose reached
    /// and the error with the status.
    fn text(
        &self,
        reached: &Pose,
        phi: Option<f64>,
        error: f64,
        status: &str,
        tolerance: f64,
    ) -> String {
        let s = self.steered;
        let mut out = format!(
            "{} ({}), {}: {} segments, {} s",
            self.model,
            self.structure.name(),
            s.method.name(),
            self.plan.segments.len(),
            self.plan.duration().text()
        );
        if let Some(p) = &s.path {
            out += &format!(", path {} of length {} m", p.word(true), p.length().text());
        }
        out.push('\n');
        let name = |i: usize| {
            self.inputs
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("u{}", i + 1))
        };
        for (k, seg) in self.plan.segments.iter().enumerate() {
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
        let c = self.coordinates;
        out += &format!(
            "reached: {} = {}, {} = {}, {} = {}",
            c[0],
            reached[0].text(),
            c[1],
            reached[1].text(),
            c[2],
            reached[2].text()
        );
        if let (Some(phi), Some(name)) = (phi, c.get(3)) {
            out += &format!(", {name} = {}", phi.text());
        }
        out += &format!("\nerror:   {error:e}, {status} (tolerance {tolerance:e})\n");
        out
    }
}

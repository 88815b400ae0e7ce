//! `kinodyn steer MODEL --from x,y,theta --to x,y,theta [--method …] [--plot FILE.svg]
//! [--out FILE.csv] [--json]`: an open-loop plan from one pose to another, made by a planner of
//! [`kinodyn::plan`] and run through the model's own simulation (q̇ = G(q)v from its
//! file, Dormand–Prince 5(4) at rtol = atol = 10⁻¹², segment by segment) to report the
//! pose it reaches.
//!
//! - `unicycle`: rotate-drive-rotate (default) or sinusoids;
//! - `car_rwd`: Reeds–Shepp (default), Dubins or sinusoids; `car_fwd`: Reeds–Shepp
//!   (default) or Dubins. The car starts and ends with the wheel straight, φ = 0; its
//!   wheelbase and largest steering angle are the model's parameters `l` and `phi_max`.
//!
//! The JSON keys: `method`, for car paths `word` and `length`, `segments`, `goal`,
//! `reached` (x, y, θ wrapped to (−π, π] at the end of the simulated plan), for cars
//! `phi` (the steering angle there), `error` = max(|Δx|, |Δy|, |wrap(Δθ)|),
//! `simulation` (`method`, `rtol`, `atol`, `status`, `samples`), and with `--plot`
//! `plot` (`file`, `pictures`).

use crate::args::{ModelArgs, numbers};
use crate::cmd::show::input_names;
use crate::cmd::steer_sim;
use crate::input::BadInput;
use crate::report::Element;
use clap::{Args, ValueEnum};
use kinodyn::model::{Model, ModelKind};
use kinodyn::plan::{
    self, CarDrive, CarLimits, CurvaturePath, Plan, PlanError, Pose, SegmentInputs,
    SinusoidOptions, UnicycleBounds,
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

/// The vehicles `steer` knows, identified by the model's name.
#[derive(Debug, Clone, Copy)]
enum Vehicle {
    Unicycle,
    Car(CarDrive),
}

/// A plan with what the report says about it.
struct Steered {
    method: Method,
    plan: Plan,
    path: Option<CurvaturePath>,
    start: Vec<f64>,
}

/// Runs `kinodyn steer`.
pub fn run(args: SteerArgs) -> anyhow::Result<()> {
    let loaded = args.model.load()?;
    let m = &loaded.model;
    let vehicle = vehicle(m, &args.model.model)?;
    let pose_names = ["x".to_string(), "y".to_string(), "theta".to_string()];
    let from = pose(&numbers("from", &args.from, &pose_names)?);
    let to = pose(&numbers("to", &args.to, &pose_names)?);
    let bound = |flag: &str, given: &Option<String>| -> Result<f64, BadInput> {
        let Some(s) = given else { return Ok(1.0) };
        let v = numbers(flag, s, &[flag.replace('-', "_")])?[0];
        if v > 0.0 {
            Ok(v)
        } else {
            Err(BadInput(format!("--{flag} {s}: must be > 0")))
        }
    };
    let v_max = bound("v-max", &args.v_max)?;
    let omega_max = bound("omega-max", &args.omega_max)?;

    let steered = match vehicle {
        Vehicle::Unicycle => steer_unicycle(args.method, &from, &to, v_max, omega_max)?,
        Vehicle::Car(drive) => {
            let params = m.parameter_values();
            let param = |name: &str| {
                params.get(&Symbol::new(name)).copied().ok_or_else(|| {
                    BadInput(format!(
                        "MODEL `{}`: the car needs the parameter `{name}`",
                        args.model.model
                    ))
                })
            };
            let mut limits = CarLimits::new(param("l")?, param("phi_max")?);
            limits.v_max = v_max;
            limits.omega_max = omega_max;
            steer_car(args.method, drive, &limits, &from, &to)?
        }
    };
    let sim = steer_sim::simulate(m, &steered.plan, &steered.start)?;
    let (_, reached) = sim
        .trajectory
        .last()
        .ok_or_else(|| anyhow::anyhow!("simulating the plan: no samples"))?;
    // θ is an angle coordinate: reported wrapped to (−π, π].
    let reached_pose = [reached[0], reached[1], plan::wrap_angle(reached[2])];
    let error = plan::pose_error(&reached_pose, &to);
    let phi = reached.get(3).copied();
    if let Some(file) = &args.out {
        std::fs::write(file, sim.trajectory.to_csv(&sim.states, &sim.inputs))
            .map_err(|e| anyhow::anyhow!("--out {file}: cannot write: {e}"))?;
    }
    let drawing = match &args.plot {
        Some(file) => {
            let wheelbase = match vehicle {
                Vehicle::Car(_) => m.parameter_values().get(&Symbol::new("l")).copied(),
                Vehicle::Unicycle => None,
            };
            let mut title = format!("{}, {}", m.name(), steered.method.name());
            if let Some(p) = &steered.path {
                title += &format!(": {}", p.word(true));
            }
            Some(steer_sim::plot(file, m, &sim, &to, wheelbase, title)?)
        }
        None => None,
    };

    if args.json {
        let mut o = serde_json::Map::new();
        o.insert("method".into(), Value::from(steered.method.name()));
        if let Some(p) = &steered.path {
            o.insert("word".into(), Value::from(p.word(true)));
            o.insert("length".into(), json!(p.length()));
        }
        o.insert(
            "segments".into(),
            serde_json::to_value(&steered.plan.segments)?,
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
        crate::stdout::println(&Value::Object(o).to_string())
    } else {
        let inputs = input_names(m);
        let mut out = text(m.name(), &steered, &inputs, &reached_pose, phi, error);
        if let (Some(file), Some(d)) = (&args.plot, &drawing) {
            out.push_str(&crate::cmd::plot::summary(file, &d.pictures));
            out.push('\n');
        }
        crate::stdout::print(&out)
    }
}

/// The vehicle MODEL is, or the reason it cannot be steered (a [`BadInput`] naming
/// MODEL).
fn vehicle(m: &Model, model_arg: &str) -> Result<Vehicle, BadInput> {
    if m.kind() != ModelKind::Kinematic {
        return Err(BadInput(format!(
            "MODEL `{model_arg}` is a {} model; steer plans for the kinematic models \
             unicycle, car_rwd and car_fwd",
            m.kind().as_str()
        )));
    }
    match m.name() {
        "unicycle" => Ok(Vehicle::Unicycle),
        "car_rwd" => Ok(Vehicle::Car(CarDrive::Rear)),
        "car_fwd" => Ok(Vehicle::Car(CarDrive::Front)),
        "differential_drive" => Err(BadInput(format!(
            "MODEL `{model_arg}`: steer does not plan in wheel speeds; steer `unicycle` \
             (v = r (omega_r + omega_l) / 2, omega = r (omega_r - omega_l) / b)"
        ))),
        other => Err(BadInput(format!(
            "MODEL `{model_arg}` (`{other}`) has no planner; steer plans for unicycle, \
             car_rwd and car_fwd"
        ))),
    }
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
        start: from.to_vec(),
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
            "the car's limits (--param l, phi_max; --v-max, --omega-max): {e}"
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
    Ok(Steered {
        method,
        plan,
        path,
        start: vec![from[0], from[1], from[2], 0.0],
    })
}

/// The plan for a person: a header, one line per segment, then the pose reached and
/// the error.
fn text(
    model: &str,
    s: &Steered,
    inputs: &[String],
    reached: &Pose,
    phi: Option<f64>,
    error: f64,
) -> String {
    let mut out = format!(
        "{model}, {}: {} segments, {} s",
        s.method.name(),
        s.plan.segments.len(),
        s.plan.duration().text()
    );
    if let Some(p) = &s.path {
        out += &format!(", path {} of length {} m", p.word(true), p.length().text());
    }
    out.push('\n');
    let name = |i: usize| {
        inputs
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("u{}", i + 1))
    };
    for (k, seg) in s.plan.segments.iter().enumerate() {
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
    out += &format!(
        "reached: x = {}, y = {}, theta = {}",
        reached[0].text(),
        reached[1].text(),
        reached[2].text()
    );
    if let Some(phi) = phi {
        out += &format!(", phi = {}", phi.text());
    }
    out += &format!("\nerror:   {error:e}\n");
    out
}

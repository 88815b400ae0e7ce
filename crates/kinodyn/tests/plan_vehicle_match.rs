//! Vehicles recognised by the structure of G(q): renamed, reordered and rescaled
//! unicycles and cars are matched with the right coordinates, input map and
//! wheelbase, and steered through their own simulation (the compiled q̇ = G(q)v of
//! the model file) to seeded random goals; models of other structure are not
//! matched, whatever their names.

use kinodyn::compiled::KinematicSystem;
use kinodyn::model::Model;
use kinodyn::plan::{
    self, CarDrive, CarLimits, Plan, PlanSimulation, Pose, SinusoidOptions, UnicycleBounds,
    VehicleFrame, VehicleMatch, VehicleStructure, pose_error, simulate_plan,
};
use std::f64::consts::PI;

/// A unicycle in coordinates (py, yaw, px), inputs (turn, speed), each input scaled
/// by 2: G = G_c(px, py, yaw) · [[0, 2], [2, 0]].
const ROVER: &str = r#"
format = 1
name = "rover"
[coordinates]
py = { unit = "m" }
yaw = { kind = "angle", unit = "rad" }
px = { unit = "m" }
[constraints]
pfaffian = [["-cos(yaw)", 0, "sin(yaw)"]]
[kinematics]
inputs = ["turn", "speed"]
G = [[0, "2*sin(yaw)"], [2, 0], [0, "2*cos(yaw)"]]
"#;

/// A rear-wheel-drive car in coordinates (delta, east, north, heading), inputs
/// (steer_rate, drive) scaled by 2, wheelbase `wb`.
const BUGGY: &str = r#"
format = 1
name = "buggy"
[coordinates]
delta = { kind = "angle", unit = "rad" }
east = { unit = "m" }
north = { unit = "m" }
heading = { kind = "angle", unit = "rad" }
[parameters]
wb = { value = 1.8, unit = "m" }
delta_max = { value = 0.5, unit = "rad" }
[kinematics]
inputs = ["steer_rate", "drive"]
G = [[2, 0], [0, "2*cos(heading)"], [0, "2*sin(heading)"], [0, "2*tan(delta)/wb"]]
"#;

fn model(text: &str) -> Model {
    Model::from_str(text, "fixture.toml").expect("the fixture loads")
}

/// A model file with the given name, coordinates (x, y, theta) and G rows.
fn named(name: &str, g: &str) -> Model {
    model(&format!(
        "format = 1\nname = \"{name}\"\n[coordinates]\nx = {{}}\ny = {{}}\n\
         theta = {{ kind = \"angle\" }}\n[kinematics]\ninputs = [\"v\", \"omega\"]\nG = {g}\n"
    ))
}

/// SplitMix64: seeded uniform numbers for the random goals.
struct SplitMix(u64);

impl SplitMix {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn pose(&mut self) -> Pose {
        [
            self.uniform(-5.0, 5.0),
            self.uniform(-5.0, 5.0),
            self.uniform(-PI, PI),
        ]
    }
}

/// The canonical plan run by the model as v = T⁻¹w from `start` (φ = 0): the pose
/// reached, read through the match, and the final steering angle.
fn simulated(model: &Model, frame: &VehicleFrame, plan: &Plan, start: &Pose) -> (Pose, f64) {
    let sys = KinematicSystem::from_model(model).unwrap();
    let q0 = frame.model_state(start, 0.0);
    let traj = simulate_plan(
        &frame.model_plan(plan),
        &sys,
        &q0,
        PlanSimulation::default(),
    )
    .unwrap();
    assert!(traj.status.is_success(), "{:?}", traj.status);
    let (_, q) = traj.last().unwrap();
    let (pose, phi) = frame.pose(q);
    (pose, phi.unwrap_or(0.0))
}

#[test]
fn the_renamed_unicycle_is_matched_and_reaches_random_goals() {
    let m = model(ROVER);
    let found = VehicleMatch::of_kinematics(&m).expect("a unicycle");
    assert_eq!(found.structure, VehicleStructure::Unicycle);
    assert_eq!(found.coordinates, [2, 0, 1]);
    let frame = found.bind(&m.parameter_values()).unwrap();
    assert_eq!(frame.input_map, [[0.0, 2.0], [2.0, 0.0]]);
    assert_eq!(frame.inverse, [[0.0, 0.5], [0.5, 0.0]]);
    let mut rng = SplitMix(14);
    let bounds = UnicycleBounds {
        v_max: 1.0,
        omega_max: 1.0,
    };
    for k in 0..20 {
        let (from, to) = (rng.pose(), rng.pose());
        let plan = if k % 2 == 0 {
            plan::rotate_drive_rotate(&from, &to, bounds)
        } else {
            plan::sinusoids_unicycle(&from, &to, SinusoidOptions::default())
        }
        .unwrap();
        let (reached, _) = simulated(&m, &frame, &plan, &from);
        let e = pose_error(&reached, &to);
        assert!(
            e < 1e-6,
            "goal {k}: {from:?} → {to:?} reached {reached:?}, {e:e}"
        );
    }
}

#[test]
fn the_renamed_car_is_matched_and_reaches_random_goals() {
    let m = model(BUGGY);
    let found = VehicleMatch::of_kinematics(&m).expect("a car");
    assert_eq!(found.structure, VehicleStructure::Car(CarDrive::Rear));
    assert_eq!(found.coordinates, [1, 2, 3, 0]);
    assert_eq!(found.wheelbase.as_ref().unwrap().to_string(), "wb");
    let frame = found.bind(&m.parameter_values()).unwrap();
    assert_eq!(frame.wheelbase, Some(1.8));
    assert_eq!(frame.input_map, [[0.0, 2.0], [2.0, 0.0]]);
    let limits = CarLimits::new(1.8, 0.5);
    let rho = limits.turning_radius();
    let mut rng = SplitMix(15);
    for k in 0..20 {
        let (from, to) = (rng.pose(), rng.pose());
        let path = if k % 2 == 0 {
            plan::reeds_shepp(&from, &to, rho)
        } else {
            plan::dubins(&from, &to, rho)
        }
        .unwrap();
        let plan = plan::car_plan(&path, CarDrive::Rear, &limits).unwrap();
        let (reached, phi) = simulated(&m, &frame, &plan, &from);
        let e = pose_error(&reached, &to);
        assert!(
            e < 1e-3,
            "goal {k}: {from:?} → {to:?} reached {reached:?}, {e:e}"
        );
        assert!(phi.abs() < 1e-9, "goal {k}: φ = {phi}");
    }
}

#[test]
fn the_built_in_vehicles_are_matched_as_what_their_g_is() {
    let builtin = |name: &str| {
        let m = Model::load(name).unwrap();
        let found = VehicleMatch::of_kinematics(&m).expect(name);
        let frame = found.bind(&m.parameter_values()).unwrap();
        (found, frame)
    };
    let (u, uf) = builtin("unicycle");
    assert_eq!(u.structure, VehicleStructure::Unicycle);
    assert_eq!(u.coordinates, [0, 1, 2]);
    assert_eq!(uf.input_map, [[1.0, 0.0], [0.0, 1.0]]);
    for (name, drive) in [("car_rwd", CarDrive::Rear), ("car_fwd", CarDrive::Front)] {
        let (c, cf) = builtin(name);
        assert_eq!(c.structure, VehicleStructure::Car(drive), "{name}");
        assert_eq!(c.coordinates, [0, 1, 2, 3]);
        assert_eq!(cf.wheelbase, Some(2.5));
        assert_eq!(cf.input_map, [[1.0, 0.0], [0.0, 1.0]]);
    }
    // Wheel speeds: v = r (ω_r + ω_l)/2, ω = r (ω_r − ω_l)/b, r = 0.05, b = 0.3.
    let (d, df) = builtin("differential_drive");
    assert_eq!(d.structure, VehicleStructure::Unicycle);
    let (r, b) = (0.05, 0.3);
    for (got, want) in df
        .input_map
        .iter()
        .flatten()
        .zip([r / 2.0, r / 2.0, r / b, -r / b])
    {
        assert!((got - want).abs() < 1e-15, "{:?}", df.input_map);
    }
    // The reduced unicycle's G; the boat's thrusters push along the heading and turn.
    let ud = Model::load("unicycle_dynamic").unwrap();
    assert_eq!(
        VehicleMatch::of_kinematics(&ud).map(|f| f.structure),
        Some(VehicleStructure::Unicycle)
    );
    let boat = Model::load("boat").unwrap();
    assert!(VehicleMatch::of_kinematics(&boat).is_none());
    let thrust = VehicleMatch::of_input_matrix(&boat).expect("B(q) of the boat");
    assert_eq!(thrust.structure, VehicleStructure::Unicycle);
    for other in ["pendulum", "planar_2link", "cart_pole", "acrobot"] {
        let m = Model::load(other).unwrap();
        assert!(VehicleMatch::of_kinematics(&m).is_none(), "{other}");
        assert!(VehicleMatch::of_input_matrix(&m).is_none(), "{other}");
    }
}

#[test]
fn a_name_does_not_make_a_vehicle() {
    // Named `unicycle`, but its G is the front-wheel-drive car's (with φ = theta).
    let car = model(
        r#"
format = 1
name = "unicycle"
[coordinates]
x = {}
y = {}
psi = { kind = "angle" }
theta = { kind = "angle" }
[parameters]
l = { value = 2.0 }
[kinematics]
inputs = ["v", "omega"]
G = [["cos(psi)*cos(theta)", 0], ["sin(psi)*cos(theta)", 0], ["sin(theta)/l", 0], [0, 1]]
"#,
    );
    let found = VehicleMatch::of_kinematics(&car).unwrap();
    assert_eq!(found.structure, VehicleStructure::Car(CarDrive::Front));
    assert_eq!(found.coordinates, [0, 1, 2, 3]);
    // Named `unicycle`, with a turning rate that depends on the position.
    let odd = named(
        "unicycle",
        r#"[["cos(theta)", 0], ["sin(theta)", 0], [0, "1 + x^2"]]"#,
    );
    assert!(VehicleMatch::of_kinematics(&odd).is_none());
    // A heading measured clockwise is not a renaming of the unicycle's.
    let clockwise = named(
        "unicycle",
        r#"[["cos(theta)", 0], ["-sin(theta)", 0], [0, 1]]"#,
    );
    assert!(VehicleMatch::of_kinematics(&clockwise).is_none());
    // Both inputs drive: no turning at all (det T = 0).
    let no_turn = named(
        "unicycle",
        r#"[["cos(theta)", "cos(theta)"], ["sin(theta)", "sin(theta)"], [0, 0]]"#,
    );
    assert!(VehicleMatch::of_kinematics(&no_turn).is_none());
    // A speed that depends on the heading.
    let slow = named(
        "unicycle",
        r#"[["cos(theta)^2", 0], ["sin(theta)*cos(theta)", 0], [0, 1]]"#,
    );
    assert!(VehicleMatch::of_kinematics(&slow).is_none());
}

#[test]
fn a_singular_input_map_or_a_bad_wheelbase_is_an_error_at_the_values() {
    let m = model(
        r#"
format = 1
name = "scaled"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
phi = { kind = "angle" }
[parameters]
k = { value = 0.0 }
l = { value = -1.0 }
[kinematics]
inputs = ["v", "omega"]
G = [["k*cos(theta)", 0], ["k*sin(theta)", 0], ["k*tan(phi)/l", 0], [0, 1]]
"#,
    );
    let found = VehicleMatch::of_kinematics(&m).expect("a car for k ≠ 0");
    assert!(matches!(
        found.bind(&m.parameter_values()),
        Err(plan::PlanError::SingularInputMap { .. })
    ));
    let m = m.with_params(&[("k", 2.0)]).unwrap();
    assert!(matches!(
        found.bind(&m.parameter_values()),
        Err(plan::PlanError::Parameter {
            name: "wheelbase",
            ..
        })
    ));
}

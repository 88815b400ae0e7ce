//! Dubins and Reeds–Shepp paths: lengths against independent implementations
//! (tests/data/steering/reference.json, made by tools/steering_reference.py from OMPL
//! and rsplan), the ordering Dubins ≥ Reeds–Shepp ≥ distance, and car plans that
//! reach the goal through the car's own kinematics with |φ| ≤ φ_max, ending at φ = 0.

mod plan_support;

use kinodyn::plan::{
    CarDrive, CarLimits, CurvaturePath, Kinematics, Plan, PlanError, SegmentInputs, Steer,
    car_plan, dubins, integrate, pose_error, reeds_shepp, sample,
};
use plan_support::Rng;

struct Case {
    start: [f64; 3],
    goal: [f64; 3],
    rho: f64,
    dubins: f64,
    reeds_shepp: f64,
}

fn cases() -> Vec<Case> {
    let text = include_str!("data/steering/reference.json");
    let doc: serde_json::Value = serde_json::from_str(text).unwrap();
    assert!(
        doc["header"]
            .as_str()
            .unwrap()
            .contains("tools/steering_reference.py")
    );
    let pose = |v: &serde_json::Value| -> [f64; 3] {
        let a = v.as_array().unwrap();
        [0, 1, 2].map(|i| a[i].as_f64().unwrap())
    };
    doc["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| Case {
            start: pose(&c["start"]),
            goal: pose(&c["goal"]),
            rho: c["rho"].as_f64().unwrap(),
            dubins: c["dubins_length"].as_f64().unwrap(),
            reeds_shepp: c["reeds_shepp_length"].as_f64().unwrap(),
        })
        .collect()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1.0)
}

#[test]
fn reference_has_enough_cases() {
    assert!(cases().len() >= 200);
}

#[test]
fn dubins_lengths_match_ompl() {
    for (i, c) in cases().iter().enumerate() {
        let p = dubins(&c.start, &c.goal, c.rho).unwrap();
        assert!(
            close(p.length(), c.dubins, 1e-9),
            "case {i}: {} {} vs {}",
            p.word(false),
            p.length(),
            c.dubins
        );
        assert!(["LSL", "RSR", "LSR", "RSL", "RLR", "LRL"].contains(&p.word(false).as_str()));
        assert!(p.segments.iter().all(|s| s.length >= 0.0), "forward only");
        let end = p.endpoint(&c.start);
        assert!(
            pose_error(&end, &c.goal) < 1e-9,
            "case {i}: endpoint {end:?}"
        );
    }
}

#[test]
fn reeds_shepp_lengths_match_rsplan() {
    for (i, c) in cases().iter().enumerate() {
        let p = reeds_shepp(&c.start, &c.goal, c.rho).unwrap();
        assert!(
            close(p.length(), c.reeds_shepp, 1e-9),
            "case {i}: {} {} vs {}",
            p.word(true),
            p.length(),
            c.reeds_shepp
        );
        assert!(p.segments.len() <= 5);
        let end = p.endpoint(&c.start);
        assert!(
            pose_error(&end, &c.goal) < 1e-9,
            "case {i}: endpoint {end:?}"
        );
    }
}

#[test]
fn dubins_at_least_reeds_shepp_at_least_distance() {
    let mut rng = Rng::new(3);
    let refs = cases();
    let mut pairs: Vec<([f64; 3], [f64; 3], f64)> =
        refs.iter().map(|c| (c.start, c.goal, c.rho)).collect();
    for _ in 0..300 {
        pairs.push((rng.pose(8.0), rng.pose(8.0), rng.uniform(0.3, 4.0)));
    }
    for (start, goal, rho) in pairs {
        let d = dubins(&start, &goal, rho).unwrap().length();
        let rs = reeds_shepp(&start, &goal, rho).unwrap().length();
        let euclid = (goal[0] - start[0]).hypot(goal[1] - start[1]);
        assert!(d >= rs - 1e-9 * d.max(1.0), "{d} < {rs}");
        assert!(rs >= euclid - 1e-12, "{rs} < {euclid}");
    }
}

/// Drives the car plan of a path through the car's kinematics; checks the goal, the
/// steering bound, the final φ = 0 and the direction of each drive.
fn check_car_plan(
    path: &CurvaturePath,
    plan: &Plan,
    start: &[f64; 3],
    goal: &[f64; 3],
    kin: Kinematics,
    phi_max: f64,
) {
    let q0 = [start[0], start[1], start[2], 0.0];
    let q = integrate(plan, &kin, &q0, 0.1).unwrap();
    let err = pose_error(&[q[0], q[1], q[2]], goal);
    assert!(err < 1e-6, "{} missed by {err}", path.word(true));
    assert!(q[3].abs() < 1e-12, "ends with φ = {}", q[3]);
    for (_, s) in sample(plan, &kin, &q0, 0.5).unwrap() {
        assert!(s[3].abs() <= phi_max + 1e-12, "φ = {} beyond φ_max", s[3]);
    }
    for seg in &plan.segments {
        let SegmentInputs::Constant(u) = &seg.inputs else {
            panic!("car plans have constant inputs")
        };
        assert!(u[0] == 0.0 || u[1] == 0.0, "steers only standing still");
    }
    // The drives follow the path's directions, in order.
    let drives: Vec<f64> = plan
        .segments
        .iter()
        .filter_map(|s| match &s.inputs {
            SegmentInputs::Constant(u) if u[0] != 0.0 => Some(u[0].signum()),
            _ => None,
        })
        .collect();
    let path_dirs: Vec<f64> = path
        .segments
        .iter()
        .filter(|s| s.length != 0.0)
        .map(|s| s.length.signum())
        .collect();
    assert_eq!(drives, path_dirs);
}

#[test]
fn car_plans_reach_the_goal_rear_and_front_drive() {
    let refs = cases();
    for (i, c) in refs.iter().enumerate().step_by(2) {
        let wheelbase = 0.5 + (i % 7) as f64 * 0.4;
        // φ_max chosen so that the smallest radius ℓ / tan φ_max is the case's ρ.
        let limits = CarLimits {
            wheelbase,
            phi_max: (wheelbase / c.rho).atan(),
            v_max: 1.5,
            omega_max: 0.8,
        };
        let rho = limits.turning_radius();
        assert!(close(rho, c.rho, 1e-14));
        for (drive, kin) in [
            (CarDrive::Rear, Kinematics::CarRearDrive { wheelbase }),
            (CarDrive::Front, Kinematics::CarFrontDrive { wheelbase }),
        ] {
            let rs = reeds_shepp(&c.start, &c.goal, rho).unwrap();
            let plan = car_plan(&rs, drive, &limits).unwrap();
            check_car_plan(&rs, &plan, &c.start, &c.goal, kin, limits.phi_max);
            let du = dubins(&c.start, &c.goal, rho).unwrap();
            let plan = car_plan(&du, drive, &limits).unwrap();
            check_car_plan(&du, &plan, &c.start, &c.goal, kin, limits.phi_max);
        }
    }
}

#[test]
fn front_drive_takes_longer_on_arcs() {
    // A quarter circle left: rear drive takes s/v, front drive s/(v cos φ).
    let limits = CarLimits::new(2.0, 0.5);
    let rho = limits.turning_radius();
    let goal = [rho, rho, std::f64::consts::FRAC_PI_2];
    let path = dubins(&[0.0; 3], &goal, rho).unwrap();
    assert_eq!(path.word(false), "LSL");
    let steer = 2.0 * 0.5 / limits.omega_max;
    let arc = rho * std::f64::consts::FRAC_PI_2;
    let rear = car_plan(&path, CarDrive::Rear, &limits).unwrap();
    let front = car_plan(&path, CarDrive::Front, &limits).unwrap();
    assert!((rear.duration() - (steer + arc)).abs() < 1e-12);
    assert!((front.duration() - (steer + arc / 0.5f64.cos())).abs() < 1e-12);
    assert_eq!(path.segments[0].steer, Steer::Left);
}

#[test]
fn car_plan_refuses_a_radius_below_the_minimum() {
    let limits = CarLimits::new(2.5, 0.6);
    let path = reeds_shepp(&[0.0; 3], &[1.0, 1.0, 1.0], 0.5 * limits.turning_radius()).unwrap();
    assert!(matches!(
        car_plan(&path, CarDrive::Rear, &limits),
        Err(PlanError::Parameter { name: "rho", .. })
    ));
    let bad = CarLimits::new(2.5, 2.0);
    assert!(matches!(
        car_plan(&path, CarDrive::Rear, &bad),
        Err(PlanError::Parameter {
            name: "phi_max",
            ..
        })
    ));
    assert!(matches!(
        dubins(&[0.0; 3], &[1.0, 0.0, 0.0], -1.0),
        Err(PlanError::Parameter { name: "rho", .. })
    ));
}

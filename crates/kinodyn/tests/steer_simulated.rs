//! Plans run through the models' own simulation (the compiled q̇ = G(q)v of the model
//! files): from seeded random start and goal poses, the simulated plan of every
//! planner reaches its goal — within 10⁻⁶ for the unicycle and for the cars (the
//! tolerance the steer documentation states) — and the simulated path satisfies the
//! model's Pfaffian constraints A(q)ᵀq̇ = 0 along the way (velocities by finite
//! differences of the samples); the car's steering angle stays within ±φ_max and
//! ends at 0.

use kinodyn::compiled::KinematicSystem;
use kinodyn::model::Model;
use kinodyn::plan::{
    self, CarDrive, CarLimits, Plan, PlanSimulation, Pose, SinusoidOptions, UnicycleBounds,
    pose_error, simulate_plan,
};
use kinodyn::sim::Trajectory;
use kinodyn::sim::xoshiro::{SeedableRng, Uniform, Xoshiro256StarStar};
use kinodyn::sym::{Symbol, compile};
use std::f64::consts::PI;

/// The goal tolerance of a simulated plan (unicycle and cars alike).
const GOAL_TOL: f64 = 1e-6;

/// A random pose in [−5, 5]² × (−π, π].
fn pose(rng: &mut Xoshiro256StarStar) -> Pose {
    [
        rng.uniform(-5.0, 5.0),
        rng.uniform(-5.0, 5.0),
        rng.uniform(-PI, PI),
    ]
}

/// The largest |a_i(q)ᵀ q̇| / max(|q̇|, 1) over the sample intervals of `traj`, with
/// q̇ = Δq/Δt and A evaluated at the interval's midpoint; intervals of zero length
/// (the two samples at a switch of the inputs) are skipped.
fn pfaffian_residual(model: &Model, traj: &Trajectory) -> f64 {
    let mut inputs = model.coordinate_symbols();
    let params = model.parameter_values();
    let mut names: Vec<&Symbol> = params.keys().collect();
    names.sort_by_key(|s| s.name().to_string());
    inputs.extend(names.iter().map(|s| **s));
    let rows = model.pfaffian();
    let flat: Vec<_> = rows.iter().flatten().cloned().collect();
    let tape = compile(&flat, &inputs).expect("the Pfaffian compiles");
    let n = model.coordinates().len();
    let mut worst: f64 = 0.0;
    for k in 1..traj.len() {
        let dt = traj.t[k] - traj.t[k - 1];
        if dt < 1e-9 {
            continue;
        }
        let (a, b) = (&traj.x[k - 1], &traj.x[k]);
        let mut arg: Vec<f64> = (0..n).map(|i| (a[i] + b[i]) / 2.0).collect();
        arg.extend(names.iter().map(|s| params[*s]));
        let a_rows = tape.eval_vec(&arg);
        let qdot: Vec<f64> = (0..n).map(|i| (b[i] - a[i]) / dt).collect();
        let speed = qdot.iter().map(|v| v * v).sum::<f64>().sqrt().max(1.0);
        for row in a_rows.chunks(n) {
            let r: f64 = row.iter().zip(&qdot).map(|(a, v)| a * v).sum();
            worst = worst.max(r.abs() / speed);
        }
    }
    worst
}

/// The reached pose (θ wrapped) and the full final state.
fn reached(traj: &Trajectory) -> (Pose, Vec<f64>) {
    let (_, q) = traj.last().expect("samples");
    ([q[0], q[1], plan::wrap_angle(q[2])], q.to_vec())
}

fn run(model: &Model, plan: &Plan, start: &[f64]) -> Trajectory {
    let sys = KinematicSystem::from_model(model).unwrap();
    let how = PlanSimulation {
        samples: 4000,
        ..Default::default()
    };
    let traj = simulate_plan(plan, &sys, start, how).unwrap();
    assert!(traj.status.is_success(), "{:?}", traj.status);
    // the plan's duration is covered
    assert!((traj.t.last().unwrap() - plan.duration()).abs() < 1e-9);
    traj
}

#[test]
fn unicycle_plans_reach_their_goals_in_simulation() {
    let model = Model::load("unicycle").unwrap();
    let mut rng = Xoshiro256StarStar::seed_from_u64(20261213);
    for case in 0..12 {
        let (from, to) = (pose(&mut rng), pose(&mut rng));
        let bounds = UnicycleBounds {
            v_max: rng.uniform(0.5, 2.0),
            omega_max: rng.uniform(0.5, 2.0),
        };
        let plans = [
            (
                "rotate-drive-rotate",
                plan::rotate_drive_rotate(&from, &to, bounds).unwrap(),
            ),
            (
                "sinusoids",
                plan::sinusoids_unicycle(&from, &to, SinusoidOptions::default()).unwrap(),
            ),
        ];
        for (name, p) in plans {
            let traj = run(&model, &p, &from);
            let (q, _) = reached(&traj);
            let e = pose_error(&q, &to);
            assert!(
                e < GOAL_TOL,
                "case {case} {name}: {from:?} → {to:?}, error {e:e}"
            );
            let r = pfaffian_residual(&model, &traj);
            assert!(r < 1e-4, "case {case} {name}: constraint residual {r:e}");
        }
    }
}

#[test]
fn car_plans_reach_their_goals_in_simulation_within_the_steering_limit() {
    let mut rng = Xoshiro256StarStar::seed_from_u64(7);
    for (name, drive) in [("car_rwd", CarDrive::Rear), ("car_fwd", CarDrive::Front)] {
        let model = Model::load(name).unwrap();
        let limits = CarLimits::new(2.5, 0.6);
        let rho = limits.turning_radius();
        for case in 0..6 {
            let (from, to) = (pose(&mut rng), pose(&mut rng));
            let plans = vec![
                ("dubins", plan::dubins(&from, &to, rho).unwrap()),
                ("reeds-shepp", plan::reeds_shepp(&from, &to, rho).unwrap()),
            ]
            .into_iter()
            .map(|(m, path)| (m, plan::car_plan(&path, drive, &limits).unwrap()))
            .collect::<Vec<_>>();
            // sinusoids need headings within (−π/2, π/2)
            if drive == CarDrive::Rear {
                let a = [from[0], from[1], from[2] / 3.0];
                let b = [to[0], to[1], to[2] / 3.0];
                let p = plan::sinusoids_car(&a, &b, 2.5, SinusoidOptions::default()).unwrap();
                let traj = run(&model, &p, &[a[0], a[1], a[2], 0.0]);
                let (q, full) = reached(&traj);
                assert!(
                    pose_error(&q, &b) < GOAL_TOL,
                    "case {case} sinusoids: {q:?} vs {b:?}"
                );
                assert!(
                    full[3].abs() < GOAL_TOL,
                    "sinusoids end with φ = {}",
                    full[3]
                );
                let r = pfaffian_residual(&model, &traj);
                assert!(r < 1e-4, "case {case} sinusoids: constraint residual {r:e}");
            }
            for (method, p) in plans {
                let traj = run(&model, &p, &[from[0], from[1], from[2], 0.0]);
                let (q, full) = reached(&traj);
                let e = pose_error(&q, &to);
                assert!(e < GOAL_TOL, "{name} case {case} {method}: error {e:e}");
                assert!(
                    full[3].abs() < 1e-12,
                    "{name} {method}: φ ends at {}",
                    full[3]
                );
                let phi_max = traj.x.iter().map(|x| x[3].abs()).fold(0.0, f64::max);
                assert!(
                    phi_max <= 0.6 + 1e-9,
                    "{name} {method}: |φ| reached {phi_max}"
                );
                let r = pfaffian_residual(&model, &traj);
                assert!(
                    r < 1e-4,
                    "{name} case {case} {method}: constraint residual {r:e}"
                );
            }
        }
    }
}

#[test]
fn a_wrong_constraint_is_seen_by_the_residual() {
    // The independent check is not vacuous: a path that slides sideways violates
    // the unicycle's constraint.
    let model = Model::load("unicycle").unwrap();
    let traj = Trajectory {
        t: vec![0.0, 1.0],
        x: [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]].iter().collect(),
        u: [[0.0, 0.0]; 2].iter().collect(),
        energy: None,
        constraint_residual: None,
        status: kinodyn::sim::Status::Finished,
        stats: Default::default(),
    };
    assert!((pfaffian_residual(&model, &traj) - 1.0).abs() < 1e-12);
}

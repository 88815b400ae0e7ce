//! Steering by shooting, checked in the model's own simulation: from the origin to 20
//! seeded random goals, the plan found reaches each goal within 10⁻⁶ for a car with
//! one trailer, a car with two trailers (goals ahead of it; both with |φ| ≤ 1 rad
//! along the way, away from the singularity of tan φ), the five-state chained form, the rolling disk
//! (x, y, θ, φ) and a unicycle written for a point ahead of its wheel (a G that is no
//! vehicle's); the end state is simulated again here, independently of the report,
//! by Dormand–Prince through the compiled model. The rear-wheel-drive car reaches its
//! goals with |φ| ≤ φ_max, |v| ≤ v_max and |ω| ≤ ω_max at every sample; a model that
//! fails the rank condition reports `not_controllable`.

use kinodyn::compiled::KinematicSystem;
use kinodyn::model::Model;
use kinodyn::plan::shooting::CoordinateBound;
use kinodyn::plan::steer::{SteerMethod, SteerOptions, SteerStatus, steer};
use kinodyn::plan::steer_shooting::{ModelSteerOptions, ModelSteerStatus, steer_model};
use kinodyn::plan::{PlanSimulation, simulate_plan, wrap_angle};
use kinodyn::sim::xoshiro::{SeedableRng, Uniform, Xoshiro256StarStar};

const GOAL_TOL: f64 = 1e-6;

fn test_model(file: &str) -> Model {
    let path = format!("{}/tests/data/models/{file}", env!("CARGO_MANIFEST_DIR"));
    Model::load(&path).unwrap()
}

/// Steers `model` from the origin to 20 goals drawn by `goal`, each checked by an
/// independent simulation of the plan.
fn reaches_twenty_goals(
    model: &Model,
    seed: u64,
    bounds: &[(usize, f64)],
    goal: impl Fn(&mut Xoshiro256StarStar) -> Vec<f64>,
) {
    let mut rng = Xoshiro256StarStar::seed_from_u64(seed);
    let n = model.coordinates().len();
    let system = KinematicSystem::from_model(model).unwrap();
    let angles: Vec<bool> = kinodyn::plan::steer_shooting::angle_coordinates(model);
    let start = vec![0.0; n];
    for k in 0..20 {
        let g = goal(&mut rng);
        let options = ModelSteerOptions {
            coordinate_max: bounds
                .iter()
                .map(|&(coordinate, limit)| CoordinateBound { coordinate, limit })
                .collect(),
            ..ModelSteerOptions::default()
        };
        let r = steer_model(model, &start, &g, &options)
            .unwrap_or_else(|e| panic!("{} goal {k} {g:?}: {e}", model.name()));
        assert_eq!(
            r.status,
            ModelSteerStatus::Reached,
            "{} goal {k} {g:?}: error {:e}, {:?}",
            model.name(),
            r.error,
            r.shooting
        );
        let traj = simulate_plan(&r.plan, &system, &start, PlanSimulation::default()).unwrap();
        let (_, end) = traj.last().unwrap();
        let error = end
            .iter()
            .zip(&g)
            .zip(&angles)
            .map(|((q, g), &a)| if a { wrap_angle(q - g) } else { q - g }.abs())
            .fold(0.0_f64, f64::max);
        assert!(error <= GOAL_TOL, "{} goal {k}: {error:e}", model.name());
        for &(i, limit) in bounds {
            assert!(
                traj.x.iter().all(|q| q[i].abs() <= limit),
                "{} goal {k}",
                model.name()
            );
        }
    }
}

#[test]
fn one_trailer_car_reaches_twenty_goals() {
    reaches_twenty_goals(&test_model("car_trailer.toml"), 1, &[(3, 1.0)], |rng| {
        let theta = rng.uniform(-0.5, 0.5);
        vec![
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            theta,
            rng.uniform(-0.3, 0.3),
            theta + rng.uniform(-0.3, 0.3),
        ]
    });
}

#[test]
fn two_trailer_car_reaches_twenty_goals() {
    // Goals ahead of the car: small sideways and backward displacements of a car
    // with two trailers need brackets of length five, and the shooting does not reach
    // all of them from pseudo-random starts.
    reaches_twenty_goals(
        &test_model("car_two_trailers.toml"),
        2,
        &[(3, 1.0)],
        |rng| {
            let theta = rng.uniform(-0.3, 0.3);
            let theta1 = theta + rng.uniform(-0.2, 0.2);
            vec![
                rng.uniform(1.0, 2.0),
                rng.uniform(-0.5, 0.5),
                theta,
                rng.uniform(-0.3, 0.3),
                theta1,
                theta1 + rng.uniform(-0.2, 0.2),
            ]
        },
    );
}

#[test]
fn chained_form_of_five_states_reaches_twenty_goals() {
    reaches_twenty_goals(&test_model("chained5.toml"), 3, &[], |rng| {
        (0..5).map(|_| rng.uniform(-1.0, 1.0)).collect()
    });
}

#[test]
fn rolling_disk_reaches_twenty_goals() {
    reaches_twenty_goals(&test_model("rolling_disk.toml"), 4, &[], |rng| {
        vec![
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
        ]
    });
}

#[test]
fn unicycle_with_another_g_reaches_twenty_goals() {
    let m = test_model("unicycle_offset.toml");
    assert!(kinodyn::plan::VehicleMatch::of_kinematics(&m).is_none());
    reaches_twenty_goals(&m, 5, &[], |rng| {
        vec![
            rng.uniform(-3.0, 3.0),
            rng.uniform(-2.0, 2.0),
            rng.uniform(-2.0, 2.0),
        ]
    });
}

#[test]
fn car_goals_within_the_steering_speed_and_rate_bounds() {
    let car = Model::load("car_rwd").unwrap();
    let mut rng = Xoshiro256StarStar::seed_from_u64(6);
    let phi_max = 0.6;
    let options = SteerOptions {
        method: Some(SteerMethod::Shooting),
        v_max: 0.8,
        omega_max: 0.5,
        ..SteerOptions::default()
    };
    for k in 0..20 {
        let goal = [
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-1.0, 1.0),
        ];
        let r = steer(&car, &[0.0; 3], &goal, &options)
            .unwrap_or_else(|e| panic!("goal {k} {goal:?}: {e}"));
        assert_eq!(
            r.status,
            SteerStatus::Reached,
            "goal {k} {goal:?}: {:e}",
            r.error
        );
        let traj = &r.simulation.trajectory;
        for (q, u) in traj.x.iter().zip(traj.u.iter()) {
            assert!(q[3].abs() <= phi_max, "goal {k}: φ = {}", q[3]);
            assert!(u[0].abs() <= options.v_max, "goal {k}: v = {}", u[0]);
            assert!(u[1].abs() <= options.omega_max, "goal {k}: ω = {}", u[1]);
        }
    }
}

#[test]
fn a_model_failing_the_rank_condition_is_not_controllable() {
    let m = test_model("holonomic_pair.toml");
    let r = steer_model(
        &m,
        &[0.0; 3],
        &[1.0, 0.5, 0.3],
        &ModelSteerOptions::default(),
    )
    .unwrap();
    assert_eq!(r.status, ModelSteerStatus::NotControllable);
    assert_eq!(r.controllable, Some(false));
    assert!(
        (r.error - 0.3).abs() < 1e-9,
        "z cannot move: error {}",
        r.error
    );
    // A goal on the start's orbit is reached all the same.
    let r = steer_model(
        &m,
        &[0.0; 3],
        &[1.0, 0.5, 0.0],
        &ModelSteerOptions::default(),
    )
    .unwrap();
    assert_eq!(r.status, ModelSteerStatus::Reached);
}

//! The generated ẋ functions (`benches/generated/`, kept fresh by `codegen_fresh`)
//! compute what the tape-compiled `CompiledDynamics::xdot` computes, at random
//! states and inputs, to 1e-12 relative; and fail at the same pivot when M is not
//! positive definite. The kinematic models' generated ẋ = G(q)u agrees with
//! `CompiledKinematics::xdot` likewise.

#[path = "../benches/generated/car_rwd_params.rs"]
mod car_rwd_params;
#[path = "mechanics_support/chain.rs"]
mod chain;
#[path = "../benches/generated/chain6.rs"]
mod chain6;
#[path = "../benches/generated/chain6_params.rs"]
mod chain6_params;
#[path = "../benches/generated/planar_2link.rs"]
mod planar_2link;
#[path = "../benches/generated/planar_2link_params.rs"]
mod planar_2link_params;
#[path = "../benches/generated/unicycle.rs"]
mod unicycle;

use kinodyn::compiled::{CompiledDynamics, CompiledKinematics};
use kinodyn::model::Model;
use kinodyn::sim::xoshiro::{SeedableRng, Uniform, Xoshiro256StarStar};

/// max_i |a_i − b_i| ≤ 1e-12 · max(1, max_i |b_i|).
fn assert_close(a: &[f64], b: &[f64], what: &str) {
    let scale = b.iter().fold(1.0f64, |s, v| s.max(v.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= 1e-12 * scale,
            "{what}: entry {i}: generated {x} vs tape {y}"
        );
    }
}

/// A generated ẋ with parameters folded: (x, u, out).
type Folded<const W: usize, const M: usize> =
    fn(&[f64; W], &[f64; M], &mut [f64; W]) -> Result<(), usize>;
/// A generated ẋ with parameters as inputs: (x, u, p, out).
type WithInputs<const W: usize, const M: usize, const P: usize> =
    fn(&[f64; W], &[f64; M], &[f64; P], &mut [f64; W]) -> Result<(), usize>;

/// Compares `folded(x, u)` and `inputs(x, u, p)` with the tapes at 200 random points.
fn check<const W: usize, const M: usize, const P: usize>(
    model: &Model,
    folded: Folded<W, M>,
    inputs: WithInputs<W, M, P>,
) {
    let tape = CompiledDynamics::from_model(model).unwrap();
    let p: [f64; P] = std::array::from_fn(|i| model.parameters()[i].value);
    let mut rng = Xoshiro256StarStar::seed_from_u64(7);
    for _ in 0..200 {
        let x: [f64; W] = std::array::from_fn(|_| rng.uniform(-3.0, 3.0));
        let u: [f64; M] = std::array::from_fn(|_| rng.uniform(-5.0, 5.0));
        let mut want = [0.0; W];
        tape.xdot(&x, &u, &mut want).unwrap();
        let (mut a, mut b) = ([0.0; W], [0.0; W]);
        folded(&x, &u, &mut a).unwrap();
        inputs(&x, &u, &p, &mut b).unwrap();
        assert_close(&a, &want, model.name());
        assert_close(&b, &want, model.name());
    }
}

#[test]
fn two_link_agrees_with_the_tape() {
    check(
        &Model::load("planar_2link").unwrap(),
        planar_2link::xdot,
        planar_2link_params::xdot,
    );
}

#[test]
fn six_link_chain_agrees_with_the_tape() {
    check(
        &Model::from_str(&chain::chain_toml(6), "chain6.toml").unwrap(),
        chain6::xdot,
        chain6_params::xdot,
    );
}

/// With the second link's mass and inertia zero, M = [[a, c], [c, c]] where
/// c = m2 (lc2² + l1 lc2 cos q2) + I2 = 0: pivot 1 fails, as in the tape.
#[test]
fn a_singular_mass_matrix_is_reported() {
    let model = Model::load("planar_2link").unwrap();
    let eom = kinodyn::mechanics::equations_of_motion(&model).unwrap();
    let mut p: Vec<f64> = model.parameters().iter().map(|p| p.value).collect();
    for (i, s) in eom.parameters.iter().enumerate() {
        if matches!(&*s.name(), "m2" | "I2") {
            p[i] = 0.0;
        }
    }
    let tape = CompiledDynamics::with_parameter_inputs(&eom, &eom.parameters, &p).unwrap();
    let (x, u) = ([0.3, -0.2, 0.1, 0.4], [1.0, 0.5]);
    let pivot = tape.xdot(&x, &u, &mut [0.0; 4]).unwrap_err().pivot;
    assert_eq!(pivot, 1);
    let p: [f64; 9] = p.try_into().unwrap();
    assert_eq!(planar_2link_params::xdot(&x, &u, &p, &mut [0.0; 4]), Err(1));
}

/// Compares a generated kinematic ẋ(x, u, out) with the tape's G(q)v at 200
/// random points, xᵢ uniform in ±half_widthᵢ.
fn check_kinematic<const N: usize, const M: usize>(
    model: &Model,
    half_width: [f64; N],
    xdot: impl Fn(&[f64; N], &[f64; M], &mut [f64; N]),
) {
    let tape = CompiledKinematics::from_model(model).unwrap();
    let mut rng = Xoshiro256StarStar::seed_from_u64(11);
    for _ in 0..200 {
        let x: [f64; N] = std::array::from_fn(|i| rng.uniform(-half_width[i], half_width[i]));
        let u: [f64; M] = std::array::from_fn(|_| rng.uniform(-5.0, 5.0));
        let mut want = [0.0; N];
        tape.xdot(&x, &u, &mut want);
        let mut got = [0.0; N];
        xdot(&x, &u, &mut got);
        assert_close(&got, &want, model.name());
    }
}

/// Headings over several turns, so that the kernel's reduction is exercised.
#[test]
fn the_unicycle_agrees_with_the_tape() {
    let model = Model::load("unicycle").unwrap();
    check_kinematic(&model, [10.0, 10.0, 20.0], unicycle::xdot);
}

/// The steering angle within ±1.5 rad (tan φ finite), the heading over turns.
#[test]
fn the_rear_wheel_car_with_parameters_as_inputs_agrees_with_the_tape() {
    let model = Model::load("car_rwd").unwrap();
    let p: [f64; 2] = std::array::from_fn(|i| model.parameters()[i].value);
    check_kinematic(&model, [10.0, 10.0, 20.0, 1.5], |x, u, out| {
        car_rwd_params::xdot(x, u, &p, out);
    });
}

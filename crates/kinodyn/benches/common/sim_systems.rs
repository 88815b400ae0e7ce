//! The right-hand sides the simulation benchmarks share, as a Rust user writes
//! them: the unicycle and the 2-link arm by hand (`two_link.rs`), and both
//! through the code kinodyn generates (`kinodyn derive planar_2link --format rust
//! --fold-parameters`' `planar_2link_xdot_cholesky`, kept as `xdot` in `generated/planar_2link.rs`, and
//! `kinodyn derive unicycle --format rust`'s `unicycle_xdot_kinematic`, kept in
//! `generated/unicycle.rs`).
//!
//! The `…_states_only` systems record t, x and u only, as SciPy's `solve_ivp`
//! records t and y (the peer script computes the energy after its timed run); the
//! others record the arm's energy too, as `kinodyn simulate` does.

#![allow(dead_code)]

#[path = "../generated/planar_2link.rs"]
pub mod planar_2link;
#[path = "two_link.rs"]
pub mod two_link;
#[path = "../generated/unicycle.rs"]
pub mod unicycle_generated;

use kinodyn::sim::{FnSystem, Input, Method, Options, RhsFn, System, simulate};
use std::hint::black_box;
use std::time::Instant;
use two_link::RODS;

/// The kinematic unicycle ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω, u = (v, ω).
pub fn unicycle() -> FnSystem<impl RhsFn> {
    FnSystem::new(3, 2, |_t, x: &[f64], u: &[f64], dx: &mut [f64]| {
        let (s, c) = x[2].sin_cos();
        dx[0] = u[0] * c;
        dx[1] = u[0] * s;
        dx[2] = u[1];
    })
}

/// The unicycle through its generated ẋ = G(q)u.
pub fn generated_unicycle() -> FnSystem<impl RhsFn> {
    FnSystem::new(3, 2, |_t, x: &[f64], u: &[f64], dx: &mut [f64]| {
        let (Ok(x), Ok(u), Ok(dx)) = (
            <&[f64; 3]>::try_from(x),
            <&[f64; 2]>::try_from(u),
            <&mut [f64; 3]>::try_from(dx),
        ) else {
            unreachable!("the integrator passes n = 3, m = 2")
        };
        unicycle_generated::xdot(x, u, dx);
    })
}

/// The hand-written arm, recording its energy.
pub fn arm() -> FnSystem<impl RhsFn> {
    arm_states_only().with_energy(|x| RODS.energy(x))
}

/// The hand-written arm, recording t, x and u only.
pub fn arm_states_only() -> FnSystem<impl RhsFn> {
    FnSystem::new(4, 2, |_t, x: &[f64], u: &[f64], dx: &mut [f64]| {
        RODS.rhs(x, u, dx)
    })
}

/// The generated arm, recording its energy (by the hand-written E).
pub fn generated_arm() -> FnSystem<impl RhsFn> {
    generated_arm_states_only().with_energy(|x| RODS.energy(x))
}

/// The generated arm, recording t, x and u only.
pub fn generated_arm_states_only() -> FnSystem<impl RhsFn> {
    FnSystem::new(4, 2, |_t, x: &[f64], u: &[f64], dx: &mut [f64]| {
        let (Ok(x), Ok(u), Ok(dx)) = (
            <&[f64; 4]>::try_from(x),
            <&[f64; 2]>::try_from(u),
            <&mut [f64; 4]>::try_from(dx),
        ) else {
            unreachable!("the integrator passes n = 4, m = 2")
        };
        planar_2link::xdot(x, u, dx).expect("M is positive definite");
    })
}

/// Mean wall time (s) of `reps` runs of `sys` with `method` from x0 over [0, tf],
/// the input constant at u.
pub fn mean_run_time<S: System>(
    sys: &S,
    method: Method,
    (tf, x0, u): (f64, &[f64], &[f64]),
    reps: usize,
) -> f64 {
    let opts = Options::new(0.0, tf, method);
    let start = Instant::now();
    for _ in 0..reps {
        black_box(simulate(sys, &mut Input::constant(u), x0, &opts).unwrap());
    }
    start.elapsed().as_secs_f64() / reps as f64
}

/// The median of `v` (the upper one of an even count).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

//! Time to plan a goal: shooting (Levenberg–Marquardt on Fourier inputs, refined on
//! the model's own simulation) for a car with one trailer, and for the
//! rear-wheel-drive car side by side with its analytic planners (Reeds–Shepp, Dubins,
//! sinusoids). Each case is the whole request: plan, map to the model's inputs, and
//! the simulation of the plan that reports the reached state.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use kinodyn::model::Model;
use kinodyn::plan::shooting::CoordinateBound;
use kinodyn::plan::steer::{SteerMethod, SteerOptions, SteerStatus, steer};
use kinodyn::plan::steer_shooting::{ModelSteerOptions, ModelSteerStatus, steer_model};
use kinodyn::plan::{CarDrive, CarLimits, car_plan, reeds_shepp};

fn bench(c: &mut Criterion) {
    let trailer = Model::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/models/car_trailer.toml"
    ))
    .unwrap();
    let trailer_goal = [1.5, 0.3, 0.1, 0.0, 0.1];
    let options = ModelSteerOptions {
        coordinate_max: vec![CoordinateBound {
            coordinate: 3,
            limit: 1.0,
        }],
        ..ModelSteerOptions::default()
    };
    let r = steer_model(&trailer, &[0.0; 5], &trailer_goal, &options).unwrap();
    assert_eq!(r.status, ModelSteerStatus::Reached);
    let mut group = c.benchmark_group("steer");
    group.sample_size(10);
    group.bench_function("shooting, car with one trailer", |b| {
        b.iter(|| steer_model(&trailer, &[0.0; 5], black_box(&trailer_goal), &options).unwrap())
    });
    let car = Model::load("car_rwd").unwrap();
    let goal = [3.0, 1.0, 0.5];
    for method in [
        SteerMethod::Shooting,
        SteerMethod::ReedsShepp,
        SteerMethod::Dubins,
        SteerMethod::Sinusoids,
    ] {
        let options = SteerOptions {
            method: Some(method),
            ..SteerOptions::default()
        };
        let r = steer(&car, &[0.0; 3], &goal, &options).unwrap();
        assert_eq!(r.status, SteerStatus::Reached, "{}", method.name());
        group.bench_function(format!("{}, car_rwd", method.name()), |b| {
            b.iter(|| steer(&car, &[0.0; 3], black_box(&goal), &options).unwrap())
        });
    }
    // The analytic planner alone, without the simulation of its plan.
    let limits = CarLimits::new(2.5, 0.6);
    group.bench_function("reeds-shepp path and plan only, car_rwd", |b| {
        b.iter(|| {
            let path = reeds_shepp(&[0.0; 3], black_box(&goal), limits.turning_radius()).unwrap();
            car_plan(&path, CarDrive::Rear, &limits).unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Benchmarks of the model analysis: `analyze` of car_rwd (constraints, G checked,
//! integrability of two rows, Frobenius counts, growth vector (2, 3, 4)) and of the
//! 5-state chained form (growth vector (2, 3, 4, 5)). Target: under 5 ms each.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use kinodyn::analysis::analyze;
use kinodyn::model::Model;

const CHAINED_5: &str = r#"
name = "chained_5"
[coordinates]
x1 = {}
x2 = {}
x3 = {}
x4 = {}
x5 = {}
[kinematics]
inputs = ["u1", "u2"]
G = [[1, 0], [0, 1], ["x2", 0], ["x3", 0], ["x4", 0]]
"#;

fn bench(c: &mut Criterion) {
    let car = Model::load("car_rwd").unwrap();
    let chained = Model::from_str(CHAINED_5, "chained_5.toml").unwrap();
    assert_eq!(analyze(&car, None).unwrap().growth_vector, [2, 3, 4]);
    assert_eq!(analyze(&chained, None).unwrap().growth_vector, [2, 3, 4, 5]);
    c.bench_function("analyze car_rwd", |b| {
        b.iter(|| analyze(black_box(&car), None).unwrap())
    });
    c.bench_function("analyze chained form, 5 states", |b| {
        b.iter(|| analyze(black_box(&chained), None).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Benchmark: fractions brought to lowest terms by the multivariate gcd,
//! (a·g)/(b·g) → a/b, for common factors g of growing size.
#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kinodyn_sym::normal::convert;
use kinodyn_sym::parse;
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("gcd_lowest_terms");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(300));
    let cases = [
        ("x2y2", "(x^2+y^2)/(x^4+2*x^2*y^2+y^4)"),
        (
            "poly3",
            "((x + 2*y - z)*(x*y + z^2 + 1)^2)/((x - y + 3)*(x*y + z^2 + 1)^2)",
        ),
        (
            "fourier",
            "((m*cos(q)^2 + J*sin(q)^2)*(l + cos(q))^2)/((m + sin(q))*(l + cos(q))^2)",
        ),
    ];
    for (name, text) in cases {
        let e = parse(text).unwrap();
        group.bench_with_input(BenchmarkId::from_parameter(name), &e, |b, e| {
            b.iter(|| black_box(convert::from_expr(e)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

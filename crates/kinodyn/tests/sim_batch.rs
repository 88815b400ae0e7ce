//! Batches: reproducible from the seed, equal to sequential runs, draws inside
//! their ranges; the generator against its published reference outputs.

use kinodyn::sim::batch::{self, BatchError, BatchSpec, Nominal, Vary};
use kinodyn::sim::xoshiro::{SplitMix64, Xoshiro256StarStar};
use kinodyn::sim::{Dopri5Options, FnSystem, Input, Method, Options, Status, System, simulate};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The pendulum θ̈ = −(g/l) sin θ + u of length l.
fn pendulum(l: f64) -> impl System {
    FnSystem::new(2, 1, move |_t, x: &[f64], u: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = -(9.81 / l) * x[0].sin() + u[0];
    })
}

fn make(params: &[(String, f64)]) -> impl System + use<> {
    let l = params.iter().find(|(n, _)| n == "l").map_or(1.0, |p| p.1);
    pendulum(l)
}

fn setup() -> (BatchSpec, Nominal, Options, Input) {
    let spec = BatchSpec {
        runs: 12,
        seed: 42,
        vary: vec!["theta=-1..1".parse().unwrap(), "l=0.5..2".parse().unwrap()],
    };
    let nominal = Nominal {
        states: vec!["theta".into(), "theta_dot".into()],
        x0: vec![0.0, 0.3],
        params: vec!["l".into()],
    };
    let opts = Options::new(0.0, 2.0, Method::Dopri5(Dopri5Options::default()));
    (spec, nominal, opts, Input::constant(&[0.1]))
}

#[test]
fn batch_is_reproducible_and_equals_sequential_runs() {
    let (spec, nominal, opts, input) = setup();
    let calls = AtomicUsize::new(0);
    let last = AtomicUsize::new(0);
    let progress = |done: usize, total: usize| {
        calls.fetch_add(1, Ordering::Relaxed);
        last.fetch_max(done, Ordering::Relaxed);
        assert_eq!(total, 12);
    };
    let a = batch::run(&spec, &nominal, &opts, &input, make, &progress).unwrap();
    assert_eq!((calls.into_inner(), last.into_inner()), (12, 12));
    let b = batch::run(&spec, &nominal, &opts, &input, make, &|_, _| {}).unwrap();
    assert_eq!(a.draws, b.draws);
    assert_eq!(a.runs, b.runs);
    assert_eq!(a.runs.len(), 12);
    for (d, r) in a.draws.iter().zip(&a.runs) {
        assert!((-1.0..1.0).contains(&d.x0[0]));
        assert_eq!(d.x0[1], 0.3);
        assert_eq!(d.params.len(), 1);
        assert!((0.5..2.0).contains(&d.params[0].1));
        let seq = simulate(&make(&d.params), &mut input.clone(), &d.x0, &opts).unwrap();
        assert_eq!(&seq, r);
        assert_eq!(r.status, Status::Finished);
    }
    // the draws differ from run to run and from seed to seed
    assert!(a.draws.windows(2).all(|w| w[0] != w[1]));
    let other = BatchSpec {
        seed: 43,
        ..spec.clone()
    };
    let c = batch::draws(&other, &nominal).unwrap();
    assert!(c.iter().zip(&a.draws).all(|(x, y)| x != y));
    // the summary, recomputed from the runs
    let s = &a.summary;
    assert_eq!(s.runs, 12);
    assert_eq!(s.status.get(&Status::Finished), Some(&12));
    for i in 0..2 {
        let finals: Vec<f64> = a.runs.iter().map(|r| r.last().unwrap().1[i]).collect();
        let min = finals.iter().copied().fold(f64::INFINITY, f64::min);
        let max = finals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mean = finals.iter().sum::<f64>() / 12.0;
        assert_eq!((s.final_min[i], s.final_max[i]), (min, max));
        assert!((s.final_mean[i] - mean).abs() < 1e-14);
    }
    let json = serde_json::to_value(s).unwrap();
    assert_eq!(json["status"]["finished"], 12);
}

#[test]
fn unknown_names_and_bad_ranges_are_errors() {
    let (mut spec, nominal, opts, input) = setup();
    spec.vary.push("mass=1..2".parse().unwrap());
    assert_eq!(
        batch::run(&spec, &nominal, &opts, &input, make, &|_, _| {}).unwrap_err(),
        BatchError::UnknownName("mass".into())
    );
    for bad in [
        "theta",
        "theta=1",
        "theta=a..2",
        "=0..1",
        "theta=2..1",
        "theta=0..inf",
    ] {
        assert!(bad.parse::<Vary>().is_err(), "{bad}");
    }
    let v: Vary = " x = -2 .. 3 ".parse().unwrap();
    assert_eq!(
        v,
        Vary {
            name: "x".into(),
            lo: -2.0,
            hi: 3.0
        }
    );
}

#[test]
fn generators_match_their_reference_outputs() {
    // xoshiro256** from the state (1, 2, 3, 4): the reference implementation's outputs
    let mut x = Xoshiro256StarStar::from_state([1, 2, 3, 4]);
    let out: Vec<u64> = (0..4).map(|_| x.next_u64()).collect();
    assert_eq!(out, [11520, 0, 1509978240, 1215971899390074240]);
    // SplitMix64 from 0
    let mut s = SplitMix64::new(0);
    assert_eq!(s.next_u64(), 0xE220_A839_7B1D_CDAF);
    // uniform numbers lie in [0, 1) with mean ≈ 1/2
    let mut g = Xoshiro256StarStar::seed_from_u64(7);
    let v: Vec<f64> = (0..10_000).map(|_| g.next_f64()).collect();
    assert!(v.iter().all(|u| (0.0..1.0).contains(u)));
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    assert!((mean - 0.5).abs() < 0.01, "{mean}");
}

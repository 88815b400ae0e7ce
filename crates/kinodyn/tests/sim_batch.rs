//! Batches: reproducible from the seed, equal to sequential runs, draws inside
//! their ranges; the generator against its published reference outputs.

use kinodyn::sim::batch::{self, BatchError, BatchSpec, Nominal, Vary};
use kinodyn::sim::xoshiro::{Rng, SeedableRng, SplitMix64, Uniform, Xoshiro256StarStar};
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

/// The first outputs of xoshiro256** seeded by SplitMix64 from a few seeds,
/// recorded from the generator the batches used before (a hand-written
/// xoshiro256**) and recomputed independently in Python from the published
/// algorithms (Blackman & Vigna 2018; Steele, Lea & Flood 2014):
///
/// ```text
/// M = 2**64 - 1; rotl = lambda x, k: ((x << k) | (x >> (64 - k))) & M
/// splitmix: x = (x + 0x9E3779B97F4A7C15) & M; z = x
///           z = ((z ^ z >> 30) * 0xBF58476D1CE4E5B9) & M
///           z = ((z ^ z >> 27) * 0x94D049BB133111EB) & M; out z ^ z >> 31
/// xoshiro:  out rotl(s1 * 5 & M, 7) * 9 & M; t = s1 << 17 & M
///           s2 ^= s0; s3 ^= s1; s1 ^= s2; s0 ^= s3; s2 ^= t; s3 = rotl(s3, 45)
/// ```
///
/// Seeds must keep drawing what they drew: a batch's runs are named by its seed.
const SEEDED_STREAMS: [(u64, [u64; 4]); 4] = [
    (
        0,
        [
            11091344671253066420,
            13793997310169335082,
            1900383378846508768,
            7684712102626143532,
        ],
    ),
    (
        1,
        [
            12966619160104079557,
            9600361134598540522,
            10590380919521690900,
            7218738570589545383,
        ],
    ),
    (
        7,
        [
            12923355070828475994,
            5142052590334782674,
            15488392906492639638,
            18098058644649177664,
        ],
    ),
    (
        42,
        [
            1546998764402558742,
            6990951692964543102,
            12544586762248559009,
            17057574109182124193,
        ],
    ),
];

#[test]
fn seeds_draw_the_streams_they_always_drew() {
    for (seed, want) in SEEDED_STREAMS {
        let mut g = Xoshiro256StarStar::seed_from_u64(seed);
        let got: [u64; 4] = std::array::from_fn(|_| g.next_u64());
        assert_eq!(got, want, "seed {seed}");
    }
}

#[test]
fn batch_draws_are_those_recorded_for_their_seed() {
    // the spec of `setup`: seed 42, theta in [-1, 1), l in [0.5, 2), theta_dot = 0.3
    // held; draw k takes outputs 2k and 2k + 1: lo + (hi - lo) (out >> 11) 2^-53
    // (the same Python as above)
    let (spec, nominal, _, _) = setup();
    let d = batch::draws(&spec, &nominal).unwrap();
    let want = [
        (-0.8322740578802357, 1.0684703759940029),
        (0.36008682205627873, 1.8870394179880814),
        (0.9836078285642056, 1.6546091906513638),
    ];
    for (k, (theta, l)) in want.into_iter().enumerate() {
        assert_eq!(d[k].x0, [theta, 0.3], "run {k}");
        assert_eq!(d[k].params, [("l".to_string(), l)], "run {k}");
    }
}

/// The seed bytes of the xoshiro256** state (s₀, s₁, s₂, s₃): the words
/// little-endian, in order (how `rand_xoshiro` reads its seed).
fn state_bytes(s: [u64; 4]) -> [u8; 32] {
    let mut seed = [0; 32];
    for (chunk, w) in seed.chunks_exact_mut(8).zip(s) {
        chunk.copy_from_slice(&w.to_le_bytes());
    }
    seed
}

#[test]
fn generators_match_their_reference_outputs() {
    // xoshiro256** from the state (1, 2, 3, 4), by hand: the output rotl(5 s₁, 7) 9
    // is rotl(10, 7) 9 = 1280 · 9 = 11520; the update gives s = (7, 0, 262146,
    // rotl(6, 45)), so the next output is 0; the next update gives s₁ = 262146 ^ 7
    // = 262149, and the output rotl(5 · 262149, 7) 9 = 1310745 · 128 · 9 =
    // 1509978240. The next three by the Python of `SEEDED_STREAMS`.
    let mut x = Xoshiro256StarStar::from_seed(state_bytes([1, 2, 3, 4]));
    let out: Vec<u64> = (0..6).map(|_| x.next_u64()).collect();
    assert_eq!(
        out,
        [
            11520,
            0,
            1509978240,
            1215971899390074240,
            1216172134540287360,
            607988272756665600
        ]
    );
    // SplitMix64 from 0, and the state it seeds xoshiro256** with: its next four
    // outputs (the Python again)
    let mut s = SplitMix64::seed_from_u64(0);
    let words: [u64; 4] = std::array::from_fn(|_| s.next_u64());
    assert_eq!(
        words,
        [
            0xE220_A839_7B1D_CDAF,
            0x6E78_9E6A_A1B9_65F4,
            0x06C4_5D18_8009_454F,
            0xF88B_B8A8_724C_81EC
        ]
    );
    let (mut a, mut b) = (
        Xoshiro256StarStar::seed_from_u64(0),
        Xoshiro256StarStar::from_seed(state_bytes(words)),
    );
    assert!((0..100).all(|_| a.next_u64() == b.next_u64()));
    // uniform numbers lie in [0, 1) with mean ≈ 1/2, and are the top 53 bits of
    // the outputs
    let mut g = Xoshiro256StarStar::seed_from_u64(7);
    let v: Vec<f64> = (0..10_000).map(|_| g.next_f64()).collect();
    assert!(v.iter().all(|u| (0.0..1.0).contains(u)));
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    assert!((mean - 0.5).abs() < 0.01, "{mean}");
    let mut g = Xoshiro256StarStar::seed_from_u64(7);
    let first = SEEDED_STREAMS[2].1[0];
    assert_eq!(g.next_f64(), (first >> 11) as f64 / 2f64.powi(53));
}

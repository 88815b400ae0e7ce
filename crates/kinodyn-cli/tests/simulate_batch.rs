//! `kinodyn simulate --batch`: reproducible draws of initial states and parameters,
//! every run in the output file, for dynamic, kinematic and constrained models.

mod common;

use common::{close, kinodyn, last, matrix, numbers, pendulum_energy, temp};
use serde_json::Value;

/// The stdout and `--out` bytes of a batch run.
fn batch_bytes(seed: &str, name: &str) -> (Vec<u8>, Vec<u8>) {
    let path = temp(name);
    let out = kinodyn(&[
        "simulate",
        "pendulum",
        "--x0",
        "0.5,0",
        "--tf",
        "0.5",
        "--dt",
        "0.25",
        "--batch",
        "6",
        "--seed",
        seed,
        "--vary",
        "q=-0.5..0.5",
        "--vary",
        "l=0.5..2",
        "--json",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let file = std::fs::read(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    (out.stdout, file)
}

#[test]
fn batches_are_reproducible_from_the_seed() {
    let a = batch_bytes("7", "a.csv");
    let b = batch_bytes("7", "b.csv");
    let c = batch_bytes("8", "c.csv");
    assert_eq!(a, b, "same seed, same bytes");
    assert_ne!(a.0, c.0, "another seed, other draws");
    assert_ne!(a.1, c.1);
    let summary: Value = serde_json::from_slice(&a.0).unwrap();
    assert_eq!(summary["runs"], 6);
    assert_eq!(summary["status"]["finished"], 6);
    // the CSV: a run column, 6 runs × (t = 0, 0.25, 0.5)
    let csv = String::from_utf8(a.1).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("run,t,q,q_dot,tau,energy"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 18);
    for (i, row) in rows.iter().enumerate() {
        assert!(row.starts_with(&format!("{},", i / 3)), "{row}");
    }
}

#[test]
fn batch_draws_set_states_and_parameters() {
    let path = temp("pendulum_runs.json");
    let out = kinodyn(&[
        "simulate",
        "pendulum",
        "--x0",
        "0.5,0",
        "--tf",
        "0.5",
        "--batch",
        "5",
        "--seed",
        "1",
        "--vary",
        "q=-0.5..0.5",
        "--vary",
        "l=0.5..2",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let runs: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let _ = std::fs::remove_file(&path);
    let runs = runs.as_array().expect("an array of runs");
    assert_eq!(runs.len(), 5);
    let mut lengths = Vec::new();
    for (i, r) in runs.iter().enumerate() {
        assert_eq!(r["run"], i);
        let x0 = numbers(&r["x0"]);
        let l = r["params"]["l"].as_f64().expect("l drawn");
        assert!((-0.5..0.5).contains(&x0[0]) && x0[1] == 0.0, "{x0:?}");
        assert!((0.5..2.0).contains(&l));
        lengths.push(l);
        let x = matrix(&r["x"]);
        assert_eq!(x[0], x0);
        // the energy of each run is that of its own rod length, and is conserved
        let e = numbers(&r["energy"]);
        for (e, x) in e.iter().zip(&x) {
            assert!((e - pendulum_energy(l, x)).abs() < 1e-9, "run {i}");
        }
        assert!(r["energy_drift"].as_f64().unwrap() < 1e-7);
    }
    lengths.dedup();
    assert_eq!(lengths.len(), 5, "a draw per run");
}

#[test]
fn kinematic_batch_sets_the_wheelbase_of_each_run() {
    // constant v, φ: θ = v tan φ t / l for each run's l
    let path = temp("car_runs.json");
    let out = kinodyn(&[
        "simulate",
        "car_rwd",
        "--x0",
        "0,0,0,0.3",
        "--u",
        "2,0",
        "--tf",
        "1",
        "--batch",
        "4",
        "--vary",
        "l=1..3",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let runs: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let _ = std::fs::remove_file(&path);
    for r in runs.as_array().unwrap() {
        let l = r["params"]["l"].as_f64().unwrap();
        let x = matrix(&r["x"]);
        let theta = x.last().unwrap()[2];
        assert!((theta - 2.0 * 0.3f64.tan() / l).abs() < 1e-8, "l = {l}");
    }
}

#[test]
fn constrained_batch_sets_each_drawn_mass() {
    let out = temp("constrained_batch.json");
    let code = kinodyn(&[
        "simulate",
        "unicycle_dynamic",
        "--x0",
        "0,0,0,0,0",
        "--u",
        "1, 0",
        "--tf",
        "2",
        "--batch",
        "4",
        "--seed",
        "3",
        "--vary",
        "m=1..3",
        "--out",
        out.to_str().unwrap(),
    ])
    .status
    .code();
    assert_eq!(code, Some(0));
    let runs: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    std::fs::remove_file(&out).ok();
    let runs = runs.as_array().expect("an array of runs");
    assert_eq!(runs.len(), 4);
    for run in runs {
        let m = run["params"]["m"].as_f64().expect("the drawn m");
        assert!((1.0..=3.0).contains(&m));
        // v(2) = u1·2/m
        close(&[last(run, "v")], &[2.0 / m], 1e-9);
    }
}

/// The runs of `simulate unicycle_dynamic` from rest, u = (1, 0) for 2 s, with the
/// mass drawn from 1..3 kg, in the form of the `extra` flags.
fn unicycle_mass_batch(name: &str, extra: &[&str]) -> Vec<Value> {
    let out = temp(name);
    let mut args = vec![
        "simulate",
        "unicycle_dynamic",
        "--u",
        "1, 0",
        "--tf",
        "2",
        "--batch",
        "4",
        "--seed",
        "5",
        "--vary",
        "m=1..3",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let result = kinodyn(&args);
    assert!(
        result.status.success(),
        "{extra:?}: {}",
        String::from_utf8_lossy(&result.stderr)
    );
    let runs: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    std::fs::remove_file(&out).ok();
    let runs = runs.as_array().expect("an array of runs").clone();
    assert_eq!(runs.len(), 4);
    runs
}

#[test]
fn multiplier_and_pseudo_acceleration_batches_set_each_drawn_mass() {
    // Multipliers, x = (q, q̇): the force u1 = 1 N along the heading θ = 0 gives
    // ẍ = 1/m, so ẋ(2) = 2/m, and no side force: ẏ = 0.
    let runs = unicycle_mass_batch(
        "multipliers_batch.json",
        &["--form", "multipliers", "--x0", "0,0,0,0,0,0"],
    );
    let masses: Vec<f64> = runs
        .iter()
        .map(|r| r["params"]["m"].as_f64().unwrap())
        .collect();
    for (run, m) in runs.iter().zip(&masses) {
        assert!((1.0..=3.0).contains(m));
        close(
            &[last(run, "x_dot"), last(run, "y_dot")],
            &[2.0 / m, 0.0],
            1e-8,
        );
    }
    assert!(masses.windows(2).any(|w| w[0] != w[1]), "{masses:?}");
    // Pseudo-accelerations a = (1, 0): v(2) = 2 m/s whatever m, and the energy
    // E = ½ m v² ends at 2m J.
    let runs = unicycle_mass_batch(
        "pseudo_accelerations_batch.json",
        &["--pseudo-accelerations", "--x0", "0,0,0,0,0"],
    );
    for run in &runs {
        let m = run["params"]["m"].as_f64().unwrap();
        close(&[last(run, "v")], &[2.0], 1e-9);
        let energy = numbers(&run["energy"]);
        close(&[*energy.last().unwrap()], &[2.0 * m], 1e-8);
    }
}

#[test]
fn dynamic_extension_batch_sets_the_wheelbase_of_each_run() {
    // φ = 0.3 held, v = t: θ̇ = v tan φ / l, θ(2) = 2 tan(0.3) / l.
    let out = temp("extension_batch.json");
    let code = kinodyn(&[
        "simulate",
        "car_rwd",
        "--variant",
        "dynamic",
        "--x0",
        "0,0,0,0.3,0,0",
        "--u",
        "1, 0",
        "--tf",
        "2",
        "--batch",
        "3",
        "--vary",
        "l=1..3",
        "--out",
        out.to_str().unwrap(),
    ])
    .status
    .code();
    assert_eq!(code, Some(0));
    let runs: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    std::fs::remove_file(&out).ok();
    for run in runs.as_array().expect("runs") {
        let l = run["params"]["l"].as_f64().expect("the drawn l");
        close(&[last(run, "theta")], &[2.0 * 0.3f64.tan() / l], 1e-9);
    }
}

#[test]
fn seed_7_draws_what_it_always_drew() {
    // xoshiro256** seeded by SplitMix64 from 7; run k takes outputs 2k, 2k + 1 as
    // q = -0.5 + (out >> 11) 2^-53 and l = 0.5 + 1.5 (out >> 11) 2^-53 (recorded
    // from the batches before the generator came from rand_xoshiro, and
    // recomputed in Python from the published algorithms)
    let want = [
        (0.2005764821796896, 0.9181268442106765),
        (0.3396274618764198, 1.9716465875224025),
        (0.49086027883306826, 1.809160908117698),
    ];
    let path = temp("seed7.json");
    let csv = temp("seed7.csv");
    for out in [&path, &csv] {
        let run = kinodyn(&[
            "simulate",
            "pendulum",
            "--x0",
            "0.5,0",
            "--tf",
            "0.5",
            "--dt",
            "0.25",
            "--batch",
            "3",
            "--seed",
            "7",
            "--vary",
            "q=-0.5..0.5",
            "--vary",
            "l=0.5..2",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(run.status.success());
    }
    // the JSON's text, not serde_json's reading of it (without its
    // `float_roundtrip` feature it may read the last digit 1 ulp off)
    let json = std::fs::read_to_string(&path).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let _ = (std::fs::remove_file(&path), std::fs::remove_file(&csv));
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], "run,t,q,q_dot,tau,energy");
    for (k, (q, l)) in want.into_iter().enumerate() {
        let drawn = format!("{{\"run\":{k},\"x0\":[{q:?},0.0],\"params\":{{\"l\":{l:?}}}");
        assert!(json.contains(&drawn), "run {k}: {drawn} in {json}");
        // the CSV's first row of the run holds the same q, printed to read back
        let first: Vec<&str> = rows[1 + 3 * k].split(',').collect();
        assert_eq!(
            first[..4],
            [k.to_string().as_str(), "0", &q.to_string(), "0"]
        );
        assert_eq!(first[2].parse::<f64>(), Ok(q));
    }
}

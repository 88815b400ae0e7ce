//! kinodyn against SciPy's `solve_ivp` on the peers' two cases, measured
//! interleaved: each round times one SciPy run, then each kinodyn system on the
//! same method, and the ratio SciPy / kinodyn of the round is kept; the medians
//! over the rounds are printed. On a shared machine whose speed drifts by up to 2×
//! within minutes, only ratios taken this close together mean something. Beside
//! them the bench prints the ratio of the fastest times of each side: load only
//! ever adds time, and SciPy's interpreter suffers more from it than kinodyn's
//! straight-line code, so the fastest of each is the least disturbed estimate of
//! its cost.
//!
//! SciPy runs in one Python process fed one case per line; its right-hand sides are
//! the peers' own (`make_2link` and `unicycle` of `peers/scipy_sim.py`: scalar
//! Python, an explicit 2×2 inverse), at rtol = atol = 1e-9. The cases:
//!
//! - the unicycle, v = 1, ω = 0.5, 100 s: DOPRI5 against RK45, DOP853 against
//!   DOP853; kinodyn's hand-written ẋ, the generated code (`xdot_kinematic`) and
//!   the compiled `unicycle` model, its tape as machine code (JIT, the default)
//!   and by the interpreter;
//! - the 2-link arm of uniform rods at rest from q0 = (π/4, 0) from the horizontal
//!   there (q1 = 3π/4 from the vertical of `planar_2link`), u = 0, 10 s: the
//!   hand-written ẋ and the generated code recording t, x and u at each step as
//!   `solve_ivp` records t and y, and the compiled model (JIT and interpreter),
//!   which records its energy too.
//!
//! Run with
//! `KINODYN_PYTHON=venv/bin/python KINODYN_SCIPY_SIM=path/to/peers/scipy_sim.py
//! cargo bench -p kinodyn --bench sim_scipy`
//! (`KINODYN_PYTHON` defaults to `python3`; without `KINODYN_SCIPY_SIM` the bench
//! says how to run it and stops).

#![allow(missing_docs)]

#[path = "common/sim_systems.rs"]
mod sim_systems;

use kinodyn::compiled::{Backend, DynamicSystem, KinematicSystem, with_backend};
use kinodyn::model::Model;
use kinodyn::sim::{Dop853Options, Dopri5Options, Method, System};
use sim_systems::{
    arm_states_only, generated_arm_states_only, generated_unicycle, mean_run_time, median, unicycle,
};
use std::f64::consts::FRAC_PI_4;
use std::io::{BufRead, BufReader, Write};
use std::process::{ChildStdin, ChildStdout, Command, Stdio};

/// The Python side: one `solve_ivp` per line `case method`, answering
/// `milliseconds evaluations`.
const DRIVER: &str = r#"
import importlib.util, math, sys, time
spec = importlib.util.spec_from_file_location("scipy_sim", sys.argv[1])
peer = importlib.util.module_from_spec(spec); spec.loader.exec_module(peer)
from scipy.integrate import solve_ivp
rhs, _, _ = peer.make_2link(l1=1, lc1=.5, lc2=.5, m1=1, m2=1, I1=1/12, I2=1/12)
cases = {"unicycle": (peer.unicycle, (0, 100), [0.0, 0.0, 0.0]),
         "arm": (rhs, (0, 10), [math.pi / 4, 0.0, 0.0, 0.0])}
print("ready", flush=True)
for line in sys.stdin:
    case, method = line.split()
    f, span, y0 = cases[case]
    t0 = time.perf_counter()
    sol = solve_ivp(f, span, y0, method=method, rtol=1e-9, atol=1e-9)
    print((time.perf_counter() - t0) * 1e3, sol.nfev, flush=True)
"#;

/// The running Python process.
struct SciPy {
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl SciPy {
    fn start(python: &str, peer: &str) -> Option<SciPy> {
        let mut child = Command::new(python)
            .args(["-c", DRIVER, peer])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .ok()?;
        let mut s = SciPy {
            stdin: child.stdin.take()?,
            stdout: BufReader::new(child.stdout.take()?),
        };
        (s.read_line()?.trim() == "ready").then_some(s)
    }

    fn read_line(&mut self) -> Option<String> {
        let mut line = String::new();
        self.stdout.read_line(&mut line).ok()?;
        (!line.is_empty()).then_some(line)
    }

    /// Wall time (ms) and RHS evaluations of one run.
    fn run(&mut self, case: &str, method: &str) -> (f64, usize) {
        writeln!(self.stdin, "{case} {method}").expect("the SciPy process reads");
        let line = self.read_line().expect("the SciPy process answers");
        let mut it = line.split_whitespace();
        let ms = it
            .next()
            .and_then(|v| v.parse().ok())
            .expect("milliseconds");
        let nfev = it.next().and_then(|v| v.parse().ok()).expect("evaluations");
        (ms, nfev)
    }
}

/// Mean wall time (ms) of `reps` runs of `sys` from x0 with the constant input u,
/// after one run untimed.
fn time<S: System>(sys: &S, method: Method, case: (f64, &[f64], &[f64]), reps: usize) -> f64 {
    // one run first, untimed: the caches come back from SciPy's run
    mean_run_time(sys, method, case, 1);
    mean_run_time(sys, method, case, reps) * 1e3
}

/// One kinodyn system of a comparison, timed by `run(reps)`.
type Timed<'a> = (&'a str, Box<dyn Fn(usize) -> f64 + 'a>);

/// `rounds` rounds of one SciPy run and then each of `ours`; prints the medians of
/// the times and of the per-round ratios.
fn compare(scipy: &mut SciPy, (case, method): (&str, &str), ours: &[Timed<'_>], reps: usize) {
    let rounds = 11;
    let mut peer = Vec::new();
    let mut times = vec![Vec::new(); ours.len()];
    let mut ratios = vec![Vec::new(); ours.len()];
    let mut nfev = 0;
    for _ in 0..rounds {
        let (ms, n) = scipy.run(case, method);
        nfev = n;
        peer.push(ms);
        for (k, (_, run)) in ours.iter().enumerate() {
            let t = run(reps);
            times[k].push(t);
            ratios[k].push(ms / t);
        }
    }
    let fastest = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    println!(
        "{case}, SciPy {method}: {:.1} ms, fastest {:.1} ms ({nfev} RHS evaluations)",
        median(peer.clone()),
        fastest(&peer)
    );
    for (k, (label, _)) in ours.iter().enumerate() {
        println!(
            "    {label}: {:.3} ms, SciPy / kinodyn {:.0}× (median of {rounds} interleaved rounds; range {:.0}–{:.0}×); fastest {:.3} ms, fastest / fastest {:.0}×",
            median(times[k].clone()),
            median(ratios[k].clone()),
            fastest(&ratios[k]),
            ratios[k].iter().copied().fold(0.0, f64::max),
            fastest(&times[k]),
            fastest(&peer) / fastest(&times[k]),
        );
    }
}

fn main() {
    let python = std::env::var("KINODYN_PYTHON").unwrap_or_else(|_| "python3".into());
    let Ok(peer) = std::env::var("KINODYN_SCIPY_SIM") else {
        println!(
            "sim_scipy: set KINODYN_SCIPY_SIM to the peers' scipy_sim.py (and KINODYN_PYTHON \
             to a Python with scipy) to compare with SciPy"
        );
        return;
    };
    let Some(mut scipy) = SciPy::start(&python, &peer) else {
        println!("sim_scipy: could not start {python} with scipy and {peer}");
        return;
    };
    let uni = unicycle();
    let generated_uni = generated_unicycle();
    let compiled_uni = KinematicSystem::from_model(&Model::load("unicycle").unwrap()).unwrap();
    let interpreted_uni = with_backend(Backend::Interpreter, || {
        KinematicSystem::from_model(&Model::load("unicycle").unwrap()).unwrap()
    });
    let (arm, generated_arm) = (arm_states_only(), generated_arm_states_only());
    let compiled_arm = DynamicSystem::from_model(&Model::load("planar_2link").unwrap()).unwrap();
    let interpreted_arm = with_backend(Backend::Interpreter, || {
        DynamicSystem::from_model(&Model::load("planar_2link").unwrap()).unwrap()
    });
    let (rtol, atol) = (1e-9, 1e-9);
    let dopri5 = Method::Dopri5(Dopri5Options {
        rtol,
        atol,
        ..Default::default()
    });
    let dop853 = Method::Dop853(Dop853Options {
        rtol,
        atol,
        ..Default::default()
    });
    let uni_case: (f64, &[f64], &[f64]) = (100.0, &[0.0; 3], &[1.0, 0.5]);
    let arm_case: (f64, &[f64], &[f64]) = (10.0, &[3.0 * FRAC_PI_4, 0.0, 0.0, 0.0], &[0.0, 0.0]);
    for (ours, peer_method) in [(dopri5, "RK45"), (dop853, "DOP853")] {
        let name = if peer_method == "RK45" {
            "DOPRI5"
        } else {
            "DOP853"
        };
        let hand = format!("kinodyn {name}, hand-written ẋ");
        let generated = format!("kinodyn {name}, generated code");
        let compiled = format!("kinodyn {name}, compiled model (JIT)");
        let interpreted = format!("kinodyn {name}, compiled model (interpreter)");
        compare(
            &mut scipy,
            ("unicycle", peer_method),
            &[
                (&hand, Box::new(|r| time(&uni, ours, uni_case, r))),
                (
                    &generated,
                    Box::new(|r| time(&generated_uni, ours, uni_case, r)),
                ),
                (
                    &compiled,
                    Box::new(|r| time(&compiled_uni, ours, uni_case, r)),
                ),
                (
                    &interpreted,
                    Box::new(|r| time(&interpreted_uni, ours, uni_case, r)),
                ),
            ],
            100,
        );
        let compiled_label = format!("kinodyn {name}, compiled model (JIT, energy recorded too)");
        let interpreted_label =
            format!("kinodyn {name}, compiled model (interpreter, energy recorded too)");
        compare(
            &mut scipy,
            ("arm", peer_method),
            &[
                (&hand, Box::new(|r| time(&arm, ours, arm_case, r))),
                (
                    &generated,
                    Box::new(|r| time(&generated_arm, ours, arm_case, r)),
                ),
                (
                    &compiled_label,
                    Box::new(|r| time(&compiled_arm, ours, arm_case, r)),
                ),
                (
                    &interpreted_label,
                    Box::new(|r| time(&interpreted_arm, ours, arm_case, r)),
                ),
            ],
            20,
        );
    }
}

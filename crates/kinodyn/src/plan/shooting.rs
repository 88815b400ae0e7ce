//! Steering any driftless system q̇ = G(q)v by shooting: the inputs are truncated
//! Fourier series, and Levenberg–Marquardt moves their coefficients until the end
//! state is the goal.
//!
//! **Inputs.** Over [0, T] (T in s), with ω₀ = 2π/T and K harmonics, input j is
//! vⱼ(t) = aⱼ₀ + Σₖ₌₁ᴷ (aⱼₖ cos kω₀t + bⱼₖ sin kω₀t), linear in the P = m(2K + 1)
//! coefficients c ([`FourierInputs`]). A driftless system traces the same path
//! under v(t) and s·v(st) over [0, T/s], so bounds on the inputs are met afterwards by
//! time-scaling ([`time_scaling`](super::time_scaling)); bounds on coordinates (a
//! car's steering angle) enter the shooting itself (below).
//!
//! **End state and its Jacobian.** q(T; c) and S(t) = ∂q(t)/∂c (n × P) come from the
//! variational equations integrated with q by classical Runge–Kutta on N steps:
//! q̇ = G(q)v(t), Ṡ = (∂(G(q)v)/∂q) S + G(q) Ψ(t), where Ψ(t) (m × P) holds the basis
//! functions ψₖ(t) ∈ {1, cos kω₀t, sin kω₀t} in the block of each input; ∂(G v)/∂q and
//! G are the model's compiled Jacobians ([`CompiledKinematics::jacobians`]), not
//! differences.
//!
//! **Residual.** r = (q(T) − q_goal), angle coordinates wrapped to (−π, π], and for
//! each bound |q_b(t)| ≤ β_b (rad or m) and each step tᵢ the excess
//! max(0, |q_b(tᵢ)| − 0.98β_b) (the 2 % margin covers the samples between steps).
//! Levenberg–Marquardt: (JᵀJ + μI) δ = −Jᵀr, the step taken when it lowers |r|², μ
//! divided by 3 then, multiplied by 4 otherwise. Converged when
//! max|q(T) − q_goal| ≤ the tolerance and no bound is exceeded at a step.
//!
//! **Start and restarts.** The first attempt starts from the given coefficients (a
//! warm start, such as the chained-form sinusoids projected on the basis), or
//! pseudo-random ones of the size of the distance to go (fixed seed: generic inputs
//! make S(T) of full rank for a controllable system). An attempt that stalls (μ
//! above 10¹⁰ times the largest diagonal entry of JᵀJ, μ starting at 10⁻³ times it,
//! |r|² falling by less than 10 % over 40 iterations, or the iterations run out) is followed by another from other pseudo-random
//! coefficients: odd attempts go by continuation, through the intermediate goals
//! q₀ + (i/S)(q_goal − q₀), i = 1 … S (S = 4, 8, 16, …), each solved from the
//! inputs of the one before; every second attempt adds a harmonic.
//!
//! **Refinement.** RK4 on N steps differs from the model's own simulation by O(h⁴);
//! [`refine`] takes Newton steps δ = −Jᵀ(JJᵀ)⁻¹r with r from any other integration
//! of the same system (the model's own Dormand–Prince simulation) and J from the
//! variational equations.

use super::PlanError;
use super::segment::{Plan, Segment};
use crate::compiled::{CompiledKinematics, KinematicSystem, lu};
use crate::sim::System;
use std::f64::consts::PI;

/// Truncated Fourier series as the inputs: vⱼ(t) = aⱼ₀ + Σₖ (aⱼₖ cos kω₀t +
/// bⱼₖ sin kω₀t) over [0, T], ω₀ = 2π/T.
#[derive(Debug, Clone, PartialEq)]
pub struct FourierInputs {
    /// The duration T (s).
    pub duration: f64,
    /// K, the number of harmonics.
    pub harmonics: usize,
    /// m(2K + 1) coefficients, input after input, each as aⱼ₀, aⱼ₁, bⱼ₁, aⱼ₂, bⱼ₂, ….
    pub coefficients: Vec<f64>,
}

impl FourierInputs {
    /// Zero inputs for m inputs.
    pub fn zero(m: usize, harmonics: usize, duration: f64) -> FourierInputs {
        FourierInputs {
            duration,
            harmonics,
            coefficients: vec![0.0; m * (2 * harmonics + 1)],
        }
    }

    /// The coefficients per input, 2K + 1.
    pub fn per_input(&self) -> usize {
        2 * self.harmonics + 1
    }

    /// m, the number of inputs.
    pub fn inputs(&self) -> usize {
        self.coefficients.len() / self.per_input()
    }

    /// ω₀ = 2π/T (rad/s).
    pub fn base_frequency(&self) -> f64 {
        2.0 * PI / self.duration
    }

    /// The basis ψ(t) = (1, cos ω₀t, sin ω₀t, …, cos Kω₀t, sin Kω₀t) into `psi`.
    pub fn basis(&self, t: f64, psi: &mut [f64]) {
        let w = self.base_frequency();
        psi[0] = 1.0;
        for k in 1..=self.harmonics {
            let (s, c) = (k as f64 * w * t).sin_cos();
            psi[2 * k - 1] = c;
            psi[2 * k] = s;
        }
    }

    /// v(t) into `v` (m values).
    pub fn eval(&self, t: f64, v: &mut [f64]) {
        let p = self.per_input();
        let mut psi = vec![0.0; p];
        self.basis(t, &mut psi);
        for (j, vj) in v.iter_mut().enumerate() {
            let c = &self.coefficients[j * p..(j + 1) * p];
            *vj = c.iter().zip(&psi).map(|(a, b)| a * b).sum();
        }
    }

    /// The same path at s times the speed: v(t) → s·v(st) over [0, T/s] (s > 0).
    pub fn time_scaled(&self, s: f64) -> FourierInputs {
        FourierInputs {
            duration: self.duration / s,
            harmonics: self.harmonics,
            coefficients: self.coefficients.iter().map(|c| c * s).collect(),
        }
    }

    /// Input j as an expression in t, terms whose coefficient is 0 left out
    /// (`0.5 - 0.25*cos(0.6283185307179586*t) + …`).
    pub fn expression(&self, j: usize) -> String {
        let p = self.per_input();
        let c = &self.coefficients[j * p..(j + 1) * p];
        let w = self.base_frequency();
        let mut terms: Vec<(f64, String)> = Vec::new();
        if c[0] != 0.0 {
            terms.push((c[0], String::new()));
        }
        for k in 1..=self.harmonics {
            let arg = super::input_text::number(k as f64 * w);
            for (a, f) in [(c[2 * k - 1], "cos"), (c[2 * k], "sin")] {
                if a != 0.0 {
                    terms.push((a, format!("{f}({arg}*t)")));
                }
            }
        }
        super::input_text::linear_combination(&terms)
    }

    /// The inputs as a plan of one segment.
    pub fn plan(&self) -> Plan {
        let inputs = (0..self.inputs()).map(|j| self.expression(j)).collect();
        Plan {
            segments: vec![Segment::expressions(inputs, self.duration)],
        }
    }
}

/// A bound |q_b(t)| ≤ β on one coordinate along the whole motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoordinateBound {
    /// The index b of the coordinate.
    pub coordinate: usize,
    /// β > 0 (the coordinate's unit).
    pub limit: f64,
}

/// The fraction of a coordinate bound the shooting aims within.
pub const BOUND_MARGIN: f64 = 0.98;

/// Iterations over which an attempt must lower |r|² by the factor [`STALL_FACTOR`]
/// to go on.
pub const STALL_WINDOW: usize = 40;

/// The factor of [`STALL_WINDOW`].
pub const STALL_FACTOR: f64 = 0.9;

/// How the shooting runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingOptions {
    /// The duration T of the inputs before time-scaling (s, default 10).
    pub duration: f64,
    /// K of the first attempt (default 3).
    pub harmonics: usize,
    /// RK4 steps N over [0, T] for three harmonics, in proportion for more
    /// (default 120).
    pub steps: usize,
    /// Levenberg–Marquardt iterations per attempt (default 400); an attempt ends
    /// sooner when |r|² falls by less than 10 % over [`STALL_WINDOW`] iterations.
    pub max_iterations: usize,
    /// Attempts (default 6).
    pub attempts: usize,
    /// max|q(T) − q_goal| that counts as converged (default 10⁻¹⁰).
    pub tolerance: f64,
    /// The seed of the pseudo-random starts.
    pub seed: u64,
}

impl Default for ShootingOptions {
    fn default() -> Self {
        ShootingOptions {
            duration: 10.0,
            harmonics: 3,
            steps: 120,
            max_iterations: 400,
            attempts: 6,
            tolerance: 1e-10,
            seed: 0x5eed,
        }
    }
}

/// A steering problem for shooting.
#[derive(Debug, Clone, Copy)]
pub struct ShootingProblem<'a> {
    /// The compiled q̇ = G(q)v with its Jacobians.
    pub system: &'a KinematicSystem,
    /// q at t = 0 (n).
    pub start: &'a [f64],
    /// The goal q (n).
    pub goal: &'a [f64],
    /// Which coordinates are angles (their end error is wrapped), n entries.
    pub angles: &'a [bool],
    /// Bounds on coordinates along the motion.
    pub bounds: &'a [CoordinateBound],
}

/// The outcome of the shooting.
#[derive(Debug, Clone, PartialEq)]
pub struct Shot {
    /// The inputs found (the best of the last attempt when not converged).
    pub inputs: FourierInputs,
    /// Levenberg–Marquardt iterations over all attempts.
    pub iterations: usize,
    /// Attempts made.
    pub attempts: usize,
    /// max|q(T) − q_goal| under RK4 (angles wrapped).
    pub residual: f64,
    /// The largest excess of a bound at a step (0 when all hold).
    pub bound_excess: f64,
    /// Whether the residual and bounds were met.
    pub converged: bool,
}

/// The end state q(T), S(T) = ∂q(T)/∂c (n × P, row-major), and at each step the
/// bounded coordinates with their rows of S.
struct Flow {
    end: Vec<f64>,
    sensitivity: Vec<f64>,
    /// (value, row of S) per step and bound, step-major.
    bounded: Vec<(f64, Vec<f64>)>,
}

/// The augmented right-hand side (q̇, Ṡ) at t.
struct Variational<'a> {
    kin: &'a CompiledKinematics,
    inputs: &'a FourierInputs,
    n: usize,
    m: usize,
    dfdq: Vec<f64>,
    g: Vec<f64>,
    psi: Vec<f64>,
    v: Vec<f64>,
}

impl Variational<'_> {
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        let per = self.inputs.per_input();
        let p = m * per;
        self.inputs.basis(t, &mut self.psi);
        self.inputs.eval(t, &mut self.v);
        let (q, s) = y.split_at(n);
        let (dq, ds) = dy.split_at_mut(n);
        self.kin.jacobians(q, &self.v, &mut self.dfdq, &mut self.g);
        for (i, dqi) in dq.iter_mut().enumerate() {
            *dqi = (0..m).map(|j| self.g[i * m + j] * self.v[j]).sum();
        }
        for i in 0..n {
            let row = &mut ds[i * p..(i + 1) * p];
            for (col, out) in row.iter_mut().enumerate() {
                *out = (0..n)
                    .map(|k| self.dfdq[i * n + k] * s[k * p + col])
                    .sum::<f64>();
            }
            for j in 0..m {
                let gij = self.g[i * m + j];
                if gij != 0.0 {
                    for (k, psi) in self.psi.iter().enumerate() {
                        row[j * per + k] += gij * psi;
                    }
                }
            }
        }
    }
}

/// q and S along the inputs by RK4 on `steps` steps.
fn flow(problem: &ShootingProblem, inputs: &FourierInputs, steps: usize) -> Flow {
    let kin = problem.system.kinematics();
    let n = problem.start.len();
    let m = inputs.inputs();
    let p = inputs.coefficients.len();
    let mut var = Variational {
        kin,
        inputs,
        n,
        m,
        dfdq: vec![0.0; n * n],
        g: vec![0.0; n * m],
        psi: vec![0.0; inputs.per_input()],
        v: vec![0.0; m],
    };
    let size = n * (1 + p);
    let mut y = vec![0.0; size];
    y[..n].copy_from_slice(problem.start);
    let h = inputs.duration / steps as f64;
    let (mut k1, mut k2, mut k3, mut k4) = (
        vec![0.0; size],
        vec![0.0; size],
        vec![0.0; size],
        vec![0.0; size],
    );
    let mut tmp = vec![0.0; size];
    let mut bounded = Vec::with_capacity(steps * problem.bounds.len());
    for step in 0..steps {
        let t = step as f64 * h;
        var.rhs(t, &y, &mut k1);
        axpy(&y, 0.5 * h, &k1, &mut tmp);
        var.rhs(t + 0.5 * h, &tmp, &mut k2);
        axpy(&y, 0.5 * h, &k2, &mut tmp);
        var.rhs(t + 0.5 * h, &tmp, &mut k3);
        axpy(&y, h, &k3, &mut tmp);
        var.rhs(t + h, &tmp, &mut k4);
        for i in 0..size {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        for b in problem.bounds {
            let i = b.coordinate;
            bounded.push((y[i], y[n + i * p..n + (i + 1) * p].to_vec()));
        }
    }
    Flow {
        end: y[..n].to_vec(),
        sensitivity: y[n..].to_vec(),
        bounded,
    }
}

/// out = y + a·k.
fn axpy(y: &[f64], a: f64, k: &[f64], out: &mut [f64]) {
    for ((o, y), k) in out.iter_mut().zip(y).zip(k) {
        *o = y + a * k;
    }
}

/// The end error q(T) − q_goal, angles wrapped.
fn end_error(problem: &ShootingProblem, end: &[f64]) -> Vec<f64> {
    end.iter()
        .zip(problem.goal)
        .zip(problem.angles)
        .map(|((q, g), &angle)| {
            if angle {
                super::wrap_angle(q - g)
            } else {
                q - g
            }
        })
        .collect()
}

/// The residual r and its Jacobian J (rows × P) of the inputs, with the end error
/// and the largest excess of a bound.
struct Linearised {
    r: Vec<f64>,
    j: Vec<Vec<f64>>,
    end_error: f64,
    excess: f64,
}

impl Linearised {
    fn cost(&self) -> f64 {
        self.r.iter().map(|x| x * x).sum()
    }
}

fn linearise(problem: &ShootingProblem, inputs: &FourierInputs, steps: usize) -> Linearised {
    let f = flow(problem, inputs, steps);
    let p = inputs.coefficients.len();
    let mut r = end_error(problem, &f.end);
    let end_error = r.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    let mut j: Vec<Vec<f64>> = f.sensitivity.chunks(p).map(<[f64]>::to_vec).collect();
    let mut excess = 0.0_f64;
    for (k, (value, row)) in f.bounded.into_iter().enumerate() {
        let b = &problem.bounds[k % problem.bounds.len()];
        let over = value.abs() - BOUND_MARGIN * b.limit;
        if over > 0.0 {
            excess = excess.max(value.abs() - b.limit);
            r.push(over);
            j.push(row.iter().map(|x| x * value.signum()).collect());
        }
    }
    let all_finite = r.iter().chain(j.iter().flatten()).all(|x| x.is_finite());
    if !all_finite {
        r = vec![f64::INFINITY];
        j = vec![vec![0.0; p]];
    }
    Linearised {
        r,
        j,
        end_error: if all_finite { end_error } else { f64::INFINITY },
        excess: excess.max(0.0),
    }
}

/// A pseudo-random number in (−1, 1) from a state (SplitMix64).
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Solves (JᵀJ + μI) δ = −Jᵀr; `None` when singular.
fn lm_step(lin: &Linearised, mu: f64) -> Option<Vec<f64>> {
    let p = lin.j.first().map_or(0, Vec::len);
    let mut a = vec![0.0; p * p];
    let mut g = vec![0.0; p];
    for (row, r) in lin.j.iter().zip(&lin.r) {
        for i in 0..p {
            if row[i] == 0.0 {
                continue;
            }
            g[i] -= row[i] * r;
            for k in 0..p {
                a[i * p + k] += row[i] * row[k];
            }
        }
    }
    for i in 0..p {
        a[i * p + i] += mu;
    }
    let mut pivots = vec![0; p];
    lu::factor(&mut a, p, &mut pivots).ok()?;
    lu::solve(&a, p, &pivots, &mut g);
    g.iter().all(|x| x.is_finite()).then_some(g)
}

/// Shoots from the problem's start to its goal; `warm` is a first guess (its
/// duration and harmonics are kept).
///
/// Fails on sizes that differ (start, goal, angles against n) or options out of
/// range (T, the tolerance not finite and > 0; N, K or the attempts 0).
///
/// ```
/// use kinodyn::compiled::KinematicSystem;
/// use kinodyn::model::Model;
/// use kinodyn::plan::shooting::{ShootingOptions, ShootingProblem, shoot};
/// let kin = KinematicSystem::from_model(&Model::load("unicycle").unwrap()).unwrap();
/// let goal = [1.0, 0.5, 0.3];
/// let problem = ShootingProblem {
///     system: &kin,
///     start: &[0.0; 3],
///     goal: &goal,
///     angles: &[false, false, true],
///     bounds: &[],
/// };
/// let shot = shoot(&problem, None, &ShootingOptions::default()).unwrap();
/// assert!(shot.converged && shot.residual < 1e-10);
/// ```
pub fn shoot(
    problem: &ShootingProblem,
    warm: Option<&FourierInputs>,
    options: &ShootingOptions,
) -> Result<Shot, PlanError> {
    let n = problem.start.len();
    for (found, _) in [
        (problem.goal.len(), "goal"),
        (problem.angles.len(), "angles"),
    ] {
        if found != n {
            return Err(PlanError::StateSize { expected: n, found });
        }
    }
    super::check_positive(options.duration, "duration")?;
    super::check_positive(options.tolerance, "tolerance")?;
    for (value, name) in [
        (options.steps, "steps"),
        (options.harmonics, "harmonics"),
        (options.attempts, "attempts"),
    ] {
        if value == 0 {
            return Err(PlanError::Parameter {
                name,
                value: 0.0,
                requirement: "at least 1",
            });
        }
    }
    if !problem
        .start
        .iter()
        .chain(problem.goal)
        .all(|x| x.is_finite())
    {
        return Err(PlanError::NonFinitePose {
            which: "start or goal",
        });
    }
    let m = problem.system.n_inputs();
    let mut seed = options.seed;
    let mut iterations = 0;
    let mut best: Option<(Linearised, FourierInputs)> = None;
    for attempt in 0..options.attempts {
        // Attempts alternate between shooting at the goal and continuation through
        // intermediate goals; every second one adds a harmonic.
        let stages = if attempt % 2 == 0 {
            1
        } else {
            4 << (attempt / 2)
        };
        let c = match (attempt, warm) {
            (0, Some(w)) => w.clone(),
            _ => {
                let k = options.harmonics + attempt / 2;
                let mut c = FourierInputs::zero(m, k, options.duration);
                // Inputs of the size of the distance to go (in T): generic inputs
                // make S(T) of full rank, and the brackets' second-order motion is
                // not negligible against the goal.
                let distance = problem
                    .start
                    .iter()
                    .zip(problem.goal)
                    .fold(0.0_f64, |a, (s, g)| a.max((g - s).abs()));
                let scale = (0.5 + distance / stages as f64) / options.duration;
                c.coefficients
                    .iter_mut()
                    .for_each(|x| *x = scale * uniform(&mut seed));
                c
            }
        };
        let steps = options.steps * c.harmonics.max(3) / 3;
        let to_go = end_error(problem, problem.start);
        let mut c = c;
        let mut outcome = None;
        for stage in 1..=stages {
            let f = stage as f64 / stages as f64;
            // start + f·(goal − start), the angles' difference wrapped.
            let goal: Vec<f64> = problem
                .start
                .iter()
                .zip(&to_go)
                .map(|(s, d)| s - f * d)
                .collect();
            let goal = if stage == stages {
                problem.goal.to_vec()
            } else {
                goal
            };
            let staged = ShootingProblem {
                goal: &goal,
                ..*problem
            };
            let (lin, found, used) = solve(&staged, c, steps, options);
            iterations += used;
            c = found;
            let converged = lin.end_error <= options.tolerance && lin.excess <= 0.0;
            outcome = Some((lin, converged));
            if !converged {
                break;
            }
        }
        let (mut lin, converged) = outcome.expect("at least one stage");
        if !converged && stages > 1 {
            // Measured against the goal itself, not the stage where it stopped.
            lin = linearise(problem, &c, steps);
        }
        if converged {
            return Ok(Shot {
                residual: lin.end_error,
                bound_excess: lin.excess,
                inputs: c,
                iterations,
                attempts: attempt + 1,
                converged: true,
            });
        }
        if best.as_ref().is_none_or(|(b, _)| lin.cost() < b.cost()) {
            best = Some((lin, c));
        }
    }
    let (lin, c) = best.expect("at least one attempt");
    Ok(Shot {
        residual: lin.end_error,
        bound_excess: lin.excess,
        inputs: c,
        iterations,
        attempts: options.attempts,
        converged: false,
    })
}

/// Levenberg–Marquardt from `c`: the last linearisation, the inputs and the
/// iterations used.
fn solve(
    problem: &ShootingProblem,
    mut c: FourierInputs,
    steps: usize,
    options: &ShootingOptions,
) -> (Linearised, FourierInputs, usize) {
    let mut lin = linearise(problem, &c, steps);
    // μ relative to the largest diagonal entry of JᵀJ.
    let diagonal = (0..c.coefficients.len())
        .map(|i| lin.j.iter().map(|row| row[i] * row[i]).sum::<f64>())
        .fold(0.0_f64, f64::max);
    let mut mu = 1e-3 * diagonal.max(1e-12);
    let mut used = 0;
    let mut checkpoint = lin.cost();
    while used < options.max_iterations {
        if lin.end_error <= options.tolerance && lin.excess <= 0.0 {
            break;
        }
        if used > 0 && used % STALL_WINDOW == 0 {
            if lin.cost() > STALL_FACTOR * checkpoint {
                break;
            }
            checkpoint = lin.cost();
        }
        used += 1;
        let Some(delta) = lm_step(&lin, mu) else {
            mu *= 4.0;
            continue;
        };
        let mut trial = c.clone();
        trial
            .coefficients
            .iter_mut()
            .zip(&delta)
            .for_each(|(x, d)| *x += d);
        let next = linearise(problem, &trial, steps);
        if next.cost() < lin.cost() {
            c = trial;
            lin = next;
            mu = (mu / 3.0).max(1e-15 * diagonal.max(1.0));
        } else {
            mu *= 4.0;
            if mu > 1e10 * diagonal.max(1.0) {
                break;
            }
        }
    }
    (lin, c, used)
}

/// Newton steps on the end error measured by `end_of` (the end state of the inputs by
/// another integration of the same system): δ = −Jᵀ(JJᵀ)⁻¹r, J = S(T) from the
/// variational equations; at most `iterations` steps, stopping once the error is at
/// most `tolerance` or stops falling. Returns the inputs with the smallest error and
/// that error; `end_of` returning `None` (a failed run) ends the refinement.
pub fn refine(
    problem: &ShootingProblem,
    shot: &FourierInputs,
    steps: usize,
    tolerance: f64,
    iterations: usize,
    mut end_of: impl FnMut(&FourierInputs) -> Option<Vec<f64>>,
) -> (FourierInputs, f64) {
    let norm = |e: &[f64]| e.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    let Some(end) = end_of(shot) else {
        return (shot.clone(), f64::INFINITY);
    };
    let mut best = (shot.clone(), norm(&end_error(problem, &end)));
    let mut current = best.clone();
    let mut r = end_error(problem, &end);
    for _ in 0..iterations {
        if best.1 <= tolerance {
            break;
        }
        let f = flow(problem, &current.0, steps);
        let p = current.0.coefficients.len();
        let n = r.len();
        let j: Vec<&[f64]> = f.sensitivity.chunks(p).collect();
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for k in 0..n {
                a[i * n + k] = j[i].iter().zip(j[k]).map(|(x, y)| x * y).sum();
            }
        }
        let mut pivots = vec![0; n];
        if lu::factor(&mut a, n, &mut pivots).is_err() {
            break;
        }
        let mut y = r.clone();
        lu::solve(&a, n, &pivots, &mut y);
        let mut next = current.0.clone();
        for (col, c) in next.coefficients.iter_mut().enumerate() {
            *c -= (0..n).map(|i| j[i][col] * y[i]).sum::<f64>();
        }
        let Some(end) = end_of(&next) else { break };
        r = end_error(problem, &end);
        let e = norm(&r);
        if e.is_nan() || e >= current.1 {
            break;
        }
        current = (next, e);
        if e < best.1 {
            best = current.clone();
        }
    }
    best
}

//! Integration of a plan through a vehicle's kinematics q̇ = G(q)u.
//!
//! Segments of constant inputs are integrated in closed form where one exists: the
//! unicycle and the car with the steering held (ω = 0) move on circular arcs or
//! straight lines, the car standing still (v = 0) only turns its wheel, chained form
//! with constant inputs has polynomial solutions. Every other segment (inputs that
//! are expressions in `t`, a car steering while it drives) is integrated by the
//! classical fourth-order Runge–Kutta method with a fixed step of at most `max_step`
//! (local error O(h⁵), global O(h⁴)).

use super::segment::{Plan, SegmentInputs};
use super::{PlanError, check_positive};
use kinodyn_sym::{Symbol, Tape, compile, compile::CompileError, parse};

/// The kinematics a plan is integrated through: q̇ = G(q)u with two inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kinematics {
    /// The unicycle, q = (x, y, θ), u = (v, ω):
    /// ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω (v in m/s, ω in rad/s).
    Unicycle,
    /// The rear-wheel-drive kinematic car, q = (x, y, θ, φ), u = (v, ω), with (x, y)
    /// the rear-axle midpoint and v the rear wheel's speed:
    /// ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan φ / ℓ, φ̇ = ω.
    CarRearDrive {
        /// The wheelbase ℓ (m).
        wheelbase: f64,
    },
    /// The front-wheel-drive kinematic car, q = (x, y, θ, φ), u = (v, ω), with v the
    /// front wheel's speed: ẋ = v cos θ cos φ, ẏ = v sin θ cos φ, θ̇ = v sin φ / ℓ,
    /// φ̇ = ω.
    CarFrontDrive {
        /// The wheelbase ℓ (m).
        wheelbase: f64,
    },
    /// Chained form with n ≥ 2 states, u = (u₁, u₂):
    /// ż₁ = u₁, ż₂ = u₂, żₖ = zₖ₋₁ u₁ (k = 3 … n).
    Chained {
        /// The number of states n.
        n: usize,
    },
}

impl Kinematics {
    /// The number of coordinates n of the state.
    pub fn state_size(&self) -> usize {
        match self {
            Kinematics::Unicycle => 3,
            Kinematics::CarRearDrive { .. } | Kinematics::CarFrontDrive { .. } => 4,
            Kinematics::Chained { n } => *n,
        }
    }

    /// The number of inputs m (always 2).
    pub fn input_size(&self) -> usize {
        2
    }

    /// Checks the parameters: ℓ finite and > 0, n ≥ 2.
    pub fn validate(&self) -> Result<(), PlanError> {
        match self {
            Kinematics::Unicycle => Ok(()),
            Kinematics::CarRearDrive { wheelbase } | Kinematics::CarFrontDrive { wheelbase } => {
                check_positive(*wheelbase, "wheelbase")
            }
            Kinematics::Chained { n } if *n >= 2 => Ok(()),
            Kinematics::Chained { n } => Err(PlanError::Parameter {
                name: "n",
                value: *n as f64,
                requirement: "at least 2",
            }),
        }
    }

    /// The velocity q̇ = G(q)u at state q (size n) and inputs u (size 2), into `qdot`.
    pub fn velocity(&self, q: &[f64], u: &[f64], qdot: &mut [f64]) {
        match self {
            Kinematics::Unicycle => {
                qdot[0] = u[0] * q[2].cos();
                qdot[1] = u[0] * q[2].sin();
                qdot[2] = u[1];
            }
            Kinematics::CarRearDrive { wheelbase } => {
                qdot[0] = u[0] * q[2].cos();
                qdot[1] = u[0] * q[2].sin();
                qdot[2] = u[0] * q[3].tan() / wheelbase;
                qdot[3] = u[1];
            }
            Kinematics::CarFrontDrive { wheelbase } => {
                qdot[0] = u[0] * q[2].cos() * q[3].cos();
                qdot[1] = u[0] * q[2].sin() * q[3].cos();
                qdot[2] = u[0] * q[3].sin() / wheelbase;
                qdot[3] = u[1];
            }
            Kinematics::Chained { n } => {
                qdot[0] = u[0];
                qdot[1] = u[1];
                for k in 2..*n {
                    qdot[k] = q[k - 1] * u[0];
                }
            }
        }
    }

    /// The state after holding constant inputs u for τ seconds from q, in closed form,
    /// or `None` where none is implemented (a car steering while it drives).
    pub fn constant_input_flow(&self, q: &[f64], u: &[f64], tau: f64) -> Option<Vec<f64>> {
        match self {
            Kinematics::Unicycle => {
                let (x, y, th) = arc(q[0], q[1], q[2], u[0], u[1], tau);
                Some(vec![x, y, th])
            }
            Kinematics::CarRearDrive { wheelbase } | Kinematics::CarFrontDrive { wheelbase } => {
                let front = matches!(self, Kinematics::CarFrontDrive { .. });
                if u[0] == 0.0 {
                    Some(vec![q[0], q[1], q[2], q[3] + u[1] * tau])
                } else if u[1] == 0.0 {
                    // Steering held: speed w along the heading, turning rate r.
                    let (w, r) = if front {
                        (u[0] * q[3].cos(), u[0] * q[3].sin() / wheelbase)
                    } else {
                        (u[0], u[0] * q[3].tan() / wheelbase)
                    };
                    let (x, y, th) = arc(q[0], q[1], q[2], w, r, tau);
                    Some(vec![x, y, th, q[3]])
                } else {
                    None
                }
            }
            Kinematics::Chained { n } => Some(chained_constant_flow(*n, q, u, tau)),
        }
    }
}

/// sin(s)/s, with its limit 1 at s = 0.
fn sinc(s: f64) -> f64 {
    if s.abs() < 1e-4 {
        1.0 - s * s / 6.0 + s.powi(4) / 120.0
    } else {
        s.sin() / s
    }
}

/// The pose after moving for τ with speed w along the heading and turning rate r:
/// with a = rτ, Δθ = a, Δx = wτ cos(θ + a/2) sinc(a/2), Δy = wτ sin(θ + a/2) sinc(a/2)
/// (exact for the arc, and for the straight line a = 0).
fn arc(x: f64, y: f64, th: f64, w: f64, r: f64, tau: f64) -> (f64, f64, f64) {
    let a = r * tau;
    let d = w * tau * sinc(a / 2.0);
    let mid = th + a / 2.0;
    (x + d * mid.cos(), y + d * mid.sin(), th + a)
}

/// Chained form under constant inputs: z₁ += u₁τ, z₂ += u₂τ, and
/// zₖ(τ) = zₖ(0) + u₁ ∫₀^τ zₖ₋₁, a polynomial in τ (its coefficients by recursion).
fn chained_constant_flow(n: usize, q: &[f64], u: &[f64], tau: f64) -> Vec<f64> {
    // Coefficients of z₂(s) in powers of s.
    let mut poly = vec![q[1], u[1]];
    let mut out = vec![q[0] + u[0] * tau, q[1] + u[1] * tau];
    for k in 2..n {
        let mut next = vec![q[k]];
        next.extend(
            poly.iter()
                .enumerate()
                .map(|(j, c)| u[0] * c / (j + 1) as f64),
        );
        out.push(horner(&next, tau));
        poly = next;
    }
    out
}

fn horner(c: &[f64], s: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, ci| acc * s + ci)
}

/// A segment's inputs as a function of its time.
enum InputFn {
    Constant(Vec<f64>),
    Varying(Tape),
}

fn prepare(inputs: &SegmentInputs, segment: usize) -> Result<InputFn, PlanError> {
    match inputs {
        SegmentInputs::Constant(u) => Ok(InputFn::Constant(u.clone())),
        SegmentInputs::Expressions(src) => {
            let mut exprs = Vec::with_capacity(src.len());
            for (input, s) in src.iter().enumerate() {
                let e = parse(s).map_err(|source| PlanError::Expression {
                    segment,
                    input,
                    source,
                })?;
                exprs.push(e);
            }
            match compile(&exprs, &[Symbol::new("t")]) {
                Ok(tape) => Ok(InputFn::Varying(tape)),
                Err(CompileError::UnboundSymbol { symbol, index }) => Err(PlanError::Symbol {
                    segment,
                    input: index,
                    symbol,
                }),
                Err(CompileError::DuplicateInput(_)) => {
                    unreachable!("one input symbol cannot be listed twice")
                }
            }
        }
    }
}

/// One RK4 step of q̇ = G(q)u(t) from (t, q) with step h.
fn rk4_step(kin: &Kinematics, u: &dyn Fn(f64) -> Vec<f64>, t: f64, q: &mut [f64], h: f64) {
    let n = q.len();
    let mut k = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let mut tmp = vec![0.0; n];
    kin.velocity(q, &u(t), &mut k[0]);
    for i in 0..n {
        tmp[i] = q[i] + 0.5 * h * k[0][i];
    }
    kin.velocity(&tmp, &u(t + 0.5 * h), &mut k[1]);
    for i in 0..n {
        tmp[i] = q[i] + 0.5 * h * k[1][i];
    }
    kin.velocity(&tmp, &u(t + 0.5 * h), &mut k[2]);
    for i in 0..n {
        tmp[i] = q[i] + h * k[2][i];
    }
    kin.velocity(&tmp, &u(t + h), &mut k[3]);
    for i in 0..n {
        q[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
    }
}

/// Runs the plan, calling `record(time, state)` at the start and after each step.
/// With `dense` false, closed-form segments are taken in one step.
fn run(
    plan: &Plan,
    kin: &Kinematics,
    start: &[f64],
    max_step: f64,
    dense: bool,
    record: &mut dyn FnMut(f64, &[f64]),
) -> Result<Vec<f64>, PlanError> {
    kin.validate()?;
    check_positive(max_step, "max_step")?;
    if start.len() != kin.state_size() {
        return Err(PlanError::StateSize {
            expected: kin.state_size(),
            found: start.len(),
        });
    }
    let mut q = start.to_vec();
    let mut time = 0.0;
    record(time, &q);
    for (i, seg) in plan.segments.iter().enumerate() {
        if !(seg.duration.is_finite() && seg.duration >= 0.0) {
            return Err(PlanError::Duration {
                segment: i,
                duration: seg.duration,
            });
        }
        if seg.inputs.len() != kin.input_size() {
            return Err(PlanError::InputCount {
                segment: i,
                expected: kin.input_size(),
                found: seg.inputs.len(),
            });
        }
        let big_t = seg.duration;
        let steps = ((big_t / max_step).ceil() as usize).max(1);
        let f = prepare(&seg.inputs, i)?;
        let closed = match &f {
            InputFn::Constant(u) => kin.constant_input_flow(&q, u, 0.0).map(|_| u.clone()),
            InputFn::Varying(_) => None,
        };
        if let Some(u) = closed {
            let q0 = q.clone();
            let n = if dense { steps } else { 1 };
            for k in 1..=n {
                let tau = big_t * k as f64 / n as f64;
                q = kin
                    .constant_input_flow(&q0, &u, tau)
                    .expect("closed form exists");
                record(time + tau, &q);
            }
        } else {
            let u_of_t = |t: f64| -> Vec<f64> {
                match &f {
                    InputFn::Constant(u) => u.clone(),
                    InputFn::Varying(tape) => tape.eval_vec(&[t]),
                }
            };
            let h = big_t / steps as f64;
            for k in 0..steps {
                rk4_step(kin, &u_of_t, k as f64 * h, &mut q, h);
                record(time + (k + 1) as f64 * h, &q);
            }
        }
        time += big_t;
    }
    Ok(q)
}

/// The state reached by applying `plan` from `start` (size n) through `kin`: closed
/// form for constant-input segments that have one, RK4 with steps of at most
/// `max_step` (s) otherwise.
///
/// Fails on a start of the wrong size, a segment with the wrong number of inputs or a
/// bad duration, an input expression that does not parse or names a symbol other
/// than `t`, and a `max_step` that is not > 0.
///
/// ```
/// use kinodyn::plan::{integrate, Kinematics, Plan, Segment};
/// use std::f64::consts::PI;
/// // Half a circle of radius 1: v = 1, ω = 1 for π seconds.
/// let plan = Plan { segments: vec![Segment::constant(vec![1.0, 1.0], PI)] };
/// let q = integrate(&plan, &Kinematics::Unicycle, &[0.0, 0.0, 0.0], 1e-2).unwrap();
/// assert!(q[0].abs() < 1e-12 && (q[1] - 2.0).abs() < 1e-12 && (q[2] - PI).abs() < 1e-12);
/// ```
pub fn integrate(
    plan: &Plan,
    kin: &Kinematics,
    start: &[f64],
    max_step: f64,
) -> Result<Vec<f64>, PlanError> {
    run(plan, kin, start, max_step, false, &mut |_, _| {})
}

/// The states along `plan` from `start`, as (time, state) pairs at spacing of at most
/// `max_step` (s) within each segment, the start and every segment's end included.
///
/// Fails as [`integrate`] does.
pub fn sample(
    plan: &Plan,
    kin: &Kinematics,
    start: &[f64],
    max_step: f64,
) -> Result<Vec<(f64, Vec<f64>)>, PlanError> {
    let mut out = Vec::new();
    run(plan, kin, start, max_step, true, &mut |t, q| {
        out.push((t, q.to_vec()))
    })?;
    Ok(out)
}

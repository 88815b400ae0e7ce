//! Steering chained form by sinusoids (Murray & Sastry, 1993).
//!
//! For ż₁ = u₁, ż₂ = u₂, ż₃ = z₂u₁ (, ż₄ = z₃u₁), from z⁰ to z^f, in steps of one
//! period T each (ω = 2π/T, amplitude a of u₁):
//! 1. constant inputs u₁ = (z₁^f − z₁)/T, u₂ = (z₂^f − z₂)/T bring z₁, z₂ to the goal;
//! 2. u₁ = a sin ωt, u₂ = b cos ωt leave z₁, z₂ unchanged over the period and move z₃
//!    by Δz₃ = πab/ω², so b = (z₃^f − z₃) ω²/(πa); with four states this also moves z₄
//!    by −πa²b/ω³;
//! 3. (four states) u₁ = a sin ωt, u₂ = c cos 2ωt leave z₁, z₂, z₃ unchanged and move
//!    z₄ by Δz₄ = πa²c/(4ω³), so c = 4(z₄^f − z₄) ω³/(πa²).
//!
//! Along each step z₂(t) and z₃(t) have closed forms (step 1: z₃ = z₃⁰ + u₁(z₂⁰t +
//! u₂t²/2); step 2: z₃ = z₃⁰ + z₂⁰(a/ω)(1 − cos ωt) + (ab/ω)(t/2 − sin 2ωt/(4ω));
//! step 3: z₃ = z₃⁰ + z₂⁰(a/ω)(1 − cos ωt) + (ac/(4ω²))(sin ωt − sin 3ωt/3)), which
//! turn the chained inputs into the vehicle's own as expressions in t
//! ([`chained`](super::chained)). Steps whose inputs vanish are left out.
//!
//! The method does not bound the inputs: a far goal gives large b, c and so large
//! steering angles for the car. [`sinusoids_car_bounded`] keeps |φ| ≤ φ_max by
//! splitting the motion at N − 1 waypoints evenly spaced in chained coordinates (z₂ = 0,
//! the wheel straight, at each): each piece moves z by (z^f − z⁰)/N, and its z₂ (so
//! tan φ) swings by O(1/N); N = 1, 2, 4, …, 64 is tried until |φ| ≤ φ_max along the
//! whole plan (sampled every 0.01 s). Speeds and rates are bounded by time-scaling
//! ([`time_scaling`](mod@super::time_scaling)).

use super::chained::chained_to_car;
use super::chained::{car_inputs, car_to_chained, unicycle_inputs, unicycle_to_chained};
use super::integrate::{Kinematics, sample};
use super::segment::{Plan, Segment};
use super::{PlanError, Pose, check_pose, check_positive, wrap_angle};
use std::f64::consts::PI;

/// Period and amplitude of the sinusoidal steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SinusoidOptions {
    /// The duration T of each step (s); ω = 2π/T.
    pub period: f64,
    /// The amplitude a of u₁ = a sin ωt in the sinusoidal steps.
    pub amplitude: f64,
}

impl Default for SinusoidOptions {
    /// T = 2π s (ω = 1 rad/s), a = 1.
    fn default() -> Self {
        SinusoidOptions {
            period: 2.0 * PI,
            amplitude: 1.0,
        }
    }
}

/// One step of the algorithm.
#[derive(Debug, Clone, Copy)]
enum Step {
    /// u₁ = α, u₂ = β.
    Constant { alpha: f64, beta: f64 },
    /// u₁ = a sin ωt, u₂ = b cos kωt (k = 1 or 2).
    Sinusoid { a: f64, b: f64, k: u32 },
}

/// A step with the chained state at its start.
struct PlannedStep {
    step: Step,
    z0: Vec<f64>,
}

/// A number as an expression, parenthesized, in the shortest decimal form that
/// reads back to the same f64.
fn num(x: f64) -> String {
    format!(
        "({})",
        crate::shortest::shortest(&mut ryu::Buffer::new(), x)
    )
}

impl PlannedStep {
    /// u₁(t), u₂(t) as expressions in t.
    fn inputs(&self, w: f64) -> (String, String) {
        match self.step {
            Step::Constant { alpha, beta } => (num(alpha), num(beta)),
            Step::Sinusoid { a, b, k } => (
                format!("{}*sin({}*t)", num(a), num(w)),
                format!("{}*cos({}*t)", num(b), num(k as f64 * w)),
            ),
        }
    }

    /// z₂(t), z₃(t) as expressions in t (the closed forms of the module docs).
    fn z2_z3(&self, w: f64) -> (String, String) {
        let (z2, z3) = (self.z0[1], self.z0[2]);
        match self.step {
            Step::Constant { alpha, beta } => (
                format!("{} + {}*t", num(z2), num(beta)),
                format!(
                    "{} + {}*t + {}*t^2",
                    num(z3),
                    num(alpha * z2),
                    num(alpha * beta / 2.0)
                ),
            ),
            Step::Sinusoid { a, b, k } => {
                let kw = k as f64 * w;
                let z2_t = format!("{} + {}*sin({}*t)", num(z2), num(b / kw), num(kw));
                let common = format!("{} + {}*(1 - cos({}*t))", num(z3), num(z2 * a / w), num(w));
                let z3_t = if k == 1 {
                    format!(
                        "{common} + {}*(t/2 - sin({}*t)/{})",
                        num(a * b / w),
                        num(2.0 * w),
                        num(4.0 * w)
                    )
                } else {
                    format!(
                        "{common} + {}*(sin({}*t) - sin({}*t)/3)",
                        num(a * b / (4.0 * w * w)),
                        num(w),
                        num(3.0 * w)
                    )
                };
                (z2_t, z3_t)
            }
        }
    }
}

/// The steps from z⁰ to z^f (n = 3 or 4 states).
fn plan_steps(
    z0: &[f64],
    zf: &[f64],
    opts: SinusoidOptions,
) -> Result<Vec<PlannedStep>, PlanError> {
    check_positive(opts.period, "period")?;
    check_positive(opts.amplitude, "amplitude")?;
    let n = z0.len();
    if !(n == 3 || n == 4) {
        return Err(PlanError::Parameter {
            name: "n",
            value: n as f64,
            requirement: "3 or 4 (chained-form states)",
        });
    }
    if zf.len() != n {
        return Err(PlanError::StateSize {
            expected: n,
            found: zf.len(),
        });
    }
    if !z0.iter().chain(zf).all(|c| c.is_finite()) {
        return Err(PlanError::NonFinitePose {
            which: "start or goal",
        });
    }
    let (big_t, a) = (opts.period, opts.amplitude);
    let w = 2.0 * PI / big_t;
    let mut z = z0.to_vec();
    let mut steps = Vec::new();
    let (alpha, beta) = ((zf[0] - z[0]) / big_t, (zf[1] - z[1]) / big_t);
    if alpha != 0.0 || beta != 0.0 {
        steps.push(PlannedStep {
            step: Step::Constant { alpha, beta },
            z0: z.clone(),
        });
        z = Kinematics::Chained { n }
            .constant_input_flow(&z, &[alpha, beta], big_t)
            .expect("chained form has a closed-form flow");
        // Land exactly on the goal's z₁, z₂ (the flow reaches them up to rounding).
        z[0] = zf[0];
        z[1] = zf[1];
    }
    let b = (zf[2] - z[2]) * w * w / (PI * a);
    if b != 0.0 {
        steps.push(PlannedStep {
            step: Step::Sinusoid { a, b, k: 1 },
            z0: z.clone(),
        });
        z[2] = zf[2];
        if n == 4 {
            z[3] -= PI * a * a * b / (w * w * w);
        }
    }
    if n == 4 {
        let c = 4.0 * (zf[3] - z[3]) * w * w * w / (PI * a * a);
        if c != 0.0 {
            steps.push(PlannedStep {
                step: Step::Sinusoid { a, b: c, k: 2 },
                z0: z.clone(),
            });
        }
    }
    Ok(steps)
}

/// The sinusoidal plan in chained form itself, inputs (u₁, u₂), from z⁰ to z^f
/// (3 or 4 states; see the module docs).
///
/// Fails on n ∉ {3, 4}, sizes that differ, coordinates that are not finite, or a
/// period or amplitude that is not > 0.
///
/// ```
/// use kinodyn::plan::{integrate, Kinematics};
/// use kinodyn::plan::sinusoids::{sinusoids_chained, SinusoidOptions};
/// let zf = [1.0, -0.5, 0.7, 0.3];
/// let plan = sinusoids_chained(&[0.0; 4], &zf, SinusoidOptions::default()).unwrap();
/// let z = integrate(&plan, &Kinematics::Chained { n: 4 }, &[0.0; 4], 1e-2).unwrap();
/// assert!(z.iter().zip(zf).all(|(a, b)| (a - b).abs() < 1e-6));
/// ```
pub fn sinusoids_chained(z0: &[f64], zf: &[f64], opts: SinusoidOptions) -> Result<Plan, PlanError> {
    let w = 2.0 * PI / opts.period;
    let steps = plan_steps(z0, zf, opts)?;
    let segments = steps
        .iter()
        .map(|s| match s.step {
            Step::Constant { alpha, beta } => Segment::constant(vec![alpha, beta], opts.period),
            Step::Sinusoid { .. } => {
                let (u1, u2) = s.inputs(w);
                Segment::expressions(vec![u1, u2], opts.period)
            }
        })
        .collect();
    Ok(Plan { segments })
}

/// The unicycle steered by sinusoids in its chained form (z₁ = θ,
/// z₂ = x cos θ + y sin θ, z₃ = x sin θ − y cos θ): inputs (v, ω) as expressions in
/// each segment's time. The goal heading is taken as θ₀ + wrap(θ_f − θ₀).
///
/// Fails on a pose that is not finite, or a period or amplitude that is not > 0.
pub fn sinusoids_unicycle(
    start: &Pose,
    goal: &Pose,
    opts: SinusoidOptions,
) -> Result<Plan, PlanError> {
    check_pose(start, "start")?;
    check_pose(goal, "goal")?;
    let w = 2.0 * PI / opts.period;
    let near_goal = [goal[0], goal[1], start[2] + wrap_angle(goal[2] - start[2])];
    let steps = plan_steps(
        &unicycle_to_chained(start),
        &unicycle_to_chained(&near_goal),
        opts,
    )?;
    let segments = steps
        .iter()
        .map(|s| {
            let (u1, u2) = s.inputs(w);
            let (_, z3) = s.z2_z3(w);
            Segment::expressions(unicycle_inputs(&u1, &u2, &z3).to_vec(), opts.period)
        })
        .collect();
    Ok(Plan { segments })
}

/// The rear-wheel-drive car (wheelbase ℓ, m) steered by sinusoids in its chained
/// form (z₁ = x, z₂ = tan φ / (ℓ cos³θ), z₃ = tan θ, z₄ = y), from `start` to `goal`
/// with φ = 0 at both ends: inputs (v, ω) as expressions in each segment's time.
///
/// Fails with [`PlanError::ChainedFormSingular`] when the start or goal heading is
/// not within (−π/2, π/2) (wrapped): the chart is singular at θ = ±π/2, and the plan
/// keeps θ inside (−π/2, π/2). Fails also as [`sinusoids_chained`] does.
pub fn sinusoids_car(
    start: &Pose,
    goal: &Pose,
    wheelbase: f64,
    opts: SinusoidOptions,
) -> Result<Plan, PlanError> {
    check_pose(start, "start")?;
    check_pose(goal, "goal")?;
    check_positive(wheelbase, "wheelbase")?;
    let w = 2.0 * PI / opts.period;
    let z0 = car_to_chained(&[start[0], start[1], start[2], 0.0], wheelbase, "start")?;
    let zf = car_to_chained(&[goal[0], goal[1], goal[2], 0.0], wheelbase, "goal")?;
    let steps = plan_steps(&z0, &zf, opts)?;
    let segments = steps
        .iter()
        .map(|s| {
            let (u1, u2) = s.inputs(w);
            let (z2, z3) = s.z2_z3(w);
            Segment::expressions(
                car_inputs(&u1, &u2, &z2, &z3, wheelbase).to_vec(),
                opts.period,
            )
        })
        .collect();
    Ok(Plan { segments })
}

/// [`sinusoids_car`] with |φ| ≤ φ_max along the plan, by waypoints (module docs).
///
/// Fails as [`sinusoids_car`] does, and with [`PlanError::SteeringBound`] when even
/// 64 pieces swing the wheel beyond φ_max.
///
/// ```
/// use kinodyn::plan::sinusoids::{sinusoids_car_bounded, SinusoidOptions};
/// use kinodyn::plan::{sample, Kinematics};
/// let plan = sinusoids_car_bounded(&[0.0; 3], &[3.0, 4.0, 1.0], 2.5, 0.6,
///     SinusoidOptions::default()).unwrap();
/// let path = sample(&plan, &Kinematics::CarRearDrive { wheelbase: 2.5 }, &[0.0; 4], 0.01)
///     .unwrap();
/// assert!(path.iter().all(|(_, q)| q[3].abs() <= 0.6));
/// let (_, end) = path.last().unwrap();
/// assert!((end[0] - 3.0).abs() < 1e-6 && (end[1] - 4.0).abs() < 1e-6);
/// ```
pub fn sinusoids_car_bounded(
    start: &Pose,
    goal: &Pose,
    wheelbase: f64,
    phi_max: f64,
    opts: SinusoidOptions,
) -> Result<Plan, PlanError> {
    check_positive(phi_max, "phi_max")?;
    check_pose(start, "start")?;
    check_pose(goal, "goal")?;
    check_positive(wheelbase, "wheelbase")?;
    let z0 = car_to_chained(&[start[0], start[1], start[2], 0.0], wheelbase, "start")?;
    let zf = car_to_chained(&[goal[0], goal[1], goal[2], 0.0], wheelbase, "goal")?;
    let car = Kinematics::CarRearDrive { wheelbase };
    let begin = [start[0], start[1], start[2], 0.0];
    let mut peak = 0.0;
    let mut pieces = 1;
    while pieces <= 64 {
        let waypoint = |k: usize| -> Pose {
            if k == pieces {
                return *goal;
            }
            let f = k as f64 / pieces as f64;
            let z: [f64; 4] = std::array::from_fn(|i| z0[i] + f * (zf[i] - z0[i]));
            let q = chained_to_car(&[z[0], 0.0, z[2], z[3]], wheelbase);
            [q[0], q[1], q[2]]
        };
        let mut plan = Plan::default();
        let mut from = *start;
        for k in 1..=pieces {
            let to = waypoint(k);
            plan.segments
                .extend(sinusoids_car(&from, &to, wheelbase, opts)?.segments);
            from = to;
        }
        peak = sample(&plan, &car, &begin, 0.01)?
            .iter()
            .fold(0.0_f64, |a, (_, q)| a.max(q[3].abs()));
        if peak <= phi_max {
            return Ok(plan);
        }
        pieces *= 2;
    }
    Err(PlanError::SteeringBound {
        peak,
        phi_max,
        pieces: pieces / 2,
    })
}

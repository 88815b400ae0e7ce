//! Dormand–Prince 5(4): an explicit Runge–Kutta pair with adaptive step.
//!
//! Seven stages (the last is the first of the next step, FSAL), the fifth-order
//! solution propagated and the embedded fourth-order one used for the error
//! estimate, as in Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4–5, and their
//! code DOPRI5:
//!
//! - error norm ‖e‖ = √(1/n Σ (eᵢ / scᵢ)²), scᵢ = atol + rtol·max(|xᵢ|, |x̂ᵢ|);
//! - a step is accepted where ‖e‖ ≤ 1; the next step is h·min(10, max(0.2,
//!   0.9·‖e‖^−0.17·‖e_prev‖^0.04)) (PI control, β = 0.04, ‖e_prev‖ not below
//!   1e-4), not larger than the rejected step after a rejection; the powers
//!   come from tables for the fixed exponents (`step_factor`);
//! - the initial step from Hairer's HINIT estimate unless given;
//! - dense output: the fourth-order continuous extension (Shampine's, as in
//!   DOPRI5's CONTD5), used for output on a grid and for event location.
//!
//! The run ends with `step_underflow` where h < 10⁻¹⁴·max(|t|, |t_f − t₀|).
//! A stage that is NaN or infinite, or where the system fails (a singular mass
//! matrix), rejects the step (h /= 4): a step too long may reach where the
//! solution does not. If the step then underflows, the run ends with that
//! stage's status (`non_finite`, `singular_mass_matrix`): the solution itself
//! runs into it. It ends `non_finite` too where a step of the smallest length
//! would carry the recorded values (state, energy, constraint residual) beyond
//! the doubles. The run stops at each input breakpoint and restarts there (a
//! new first stage).

use super::lanes::Lanes;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
/// Fifth minus fourth order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
/// Dense output.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The stages of one DOPRI5 step for n states, with the step's solution, error
/// estimate and dense output (allocated once per run).
#[derive(Clone, Debug)]
pub struct Dopri5(pub(super) Stages<Vec<f64>>);

impl Dopri5 {
    /// Work space for n states.
    pub fn new(n: usize) -> Self {
        Dopri5(Stages::new(n))
    }

    /// k₁ = f(t, x), the first stage (needed before the first [`step`](Dopri5::step)
    /// and after a restart).
    pub fn first_stage<E>(
        &mut self,
        f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
    ) -> Result<(), E> {
        self.0.first_stage(f, t, x)
    }

    /// The stages k₂ … k₇ of the step h from (t, x), given k₁ = f(t, x); the
    /// fifth-order solution is then [`solution`](Dopri5::solution) and
    /// k₇ = f(t + h, solution). Fails with f's first error.
    ///
    /// ```
    /// use kinodyn::sim::Dopri5;
    /// // ẋ = x from x(0) = 1: the step's error against e^h is O(h⁶)
    /// let f = |_t: f64, x: &[f64], dx: &mut [f64]| { dx[0] = x[0]; Ok::<(), ()>(()) };
    /// let mut dp = Dopri5::new(1);
    /// dp.first_stage(f, 0.0, &[1.0]).unwrap();
    /// dp.step(f, 0.0, &[1.0], 0.1).unwrap();
    /// assert!((dp.solution()[0] - 0.1f64.exp()).abs() < 1e-8);
    /// ```
    pub fn step<E>(
        &mut self,
        f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), E> {
        self.0.step(f, t, x, h)
    }

    /// The fifth-order solution x̂ of the last step.
    pub fn solution(&self) -> &[f64] {
        &self.0.y
    }

    /// ‖e‖ = √(1/n Σ (eᵢ/scᵢ)²) of the last step h from x, with
    /// eᵢ = h Σⱼ Eⱼ kⱼ,ᵢ (fifth- minus fourth-order solution) and
    /// scᵢ = atol + rtol·max(|xᵢ|, |x̂ᵢ|). Non-finite if a value overflowed.
    pub fn error_norm(&self, x: &[f64], h: f64, rtol: f64, atol: f64) -> f64 {
        self.0.error_norm_squared(x, h, rtol, atol).sqrt()
    }

    /// Prepares the dense output of the last step h from x (call before
    /// [`dense`](Dopri5::dense), and before [`accept`](Dopri5::accept)).
    pub fn prepare_dense(&mut self, x: &[f64], h: f64) {
        self.0.prepare_dense(x, h);
    }

    /// out = x̃(t + θh), the fourth-order continuous extension of the step at
    /// θ = (s − t)/h ∈ [0, 1]: x̃ = c₀ + θ(c₁ + (1−θ)(c₂ + θ(c₃ + (1−θ)c₄))).
    pub fn dense(&self, t: f64, h: f64, s: f64, out: &mut [f64]) {
        self.0.dense(t, h, s, out);
    }

    /// Makes k₇ the next step's k₁ (first same as last).
    pub fn accept(&mut self) {
        self.0.accept();
    }
}

/// The work space of [`Dopri5`] in the storage `V` (see [`Lanes`]).
#[derive(Clone, Debug)]
pub(super) struct Stages<V> {
    k: [V; 7],
    tmp: V,
    pub(super) y: V,
    cont: [V; 5],
}

impl<V: Lanes> Stages<V> {
    /// Work space for n states.
    pub(super) fn new(n: usize) -> Self {
        Stages {
            k: std::array::from_fn(|_| V::zeros(n)),
            tmp: V::zeros(n),
            y: V::zeros(n),
            cont: std::array::from_fn(|_| V::zeros(n)),
        }
    }

    /// k₁ = f(t, x).
    #[inline]
    pub(super) fn first_stage<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
    ) -> Result<(), E> {
        f(t, x, self.k[0].as_mut())
    }

    /// k₁ of the current step.
    pub(super) fn first_slope(&self) -> &[f64] {
        self.k[0].as_ref()
    }

    /// The stages k₂ … k₇ of the step h from (t, x) (see [`Dopri5::step`]).
    #[inline]
    pub(super) fn step<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), E> {
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        let (tmp, y) = (self.tmp.as_mut(), self.y.as_mut());
        axpy_sum(tmp, x, h, [A21], [k1.as_ref()]);
        f(t + C2 * h, tmp, k2.as_mut())?;
        axpy_sum(tmp, x, h, [A31, A32], [k1.as_ref(), k2.as_ref()]);
        f(t + C3 * h, tmp, k3.as_mut())?;
        let k123 = [k1.as_ref(), k2.as_ref(), k3.as_ref()];
        axpy_sum(tmp, x, h, [A41, A42, A43], k123);
        f(t + C4 * h, tmp, k4.as_mut())?;
        let k1234 = [k1.as_ref(), k2.as_ref(), k3.as_ref(), k4.as_ref()];
        axpy_sum(tmp, x, h, [A51, A52, A53, A54], k1234);
        f(t + C5 * h, tmp, k5.as_mut())?;
        let k12345 = [
            k1.as_ref(),
            k2.as_ref(),
            k3.as_ref(),
            k4.as_ref(),
            k5.as_ref(),
        ];
        axpy_sum(tmp, x, h, [A61, A62, A63, A64, A65], k12345);
        f(t + h, tmp, k6.as_mut())?;
        let k13456 = [
            k1.as_ref(),
            k3.as_ref(),
            k4.as_ref(),
            k5.as_ref(),
            k6.as_ref(),
        ];
        axpy_sum(y, x, h, [A71, A73, A74, A75, A76], k13456);
        f(t + h, y, k7.as_mut())
    }

    /// ‖e‖² of the last step (see [`Dopri5::error_norm`]). 1/scᵢ and the sum
    /// over k₁ … k₆ do not wait for k₇, which enters last.
    #[inline]
    pub(super) fn error_norm_squared(&self, x: &[f64], h: f64, rtol: f64, atol: f64) -> f64 {
        let y = self.y.as_ref();
        let n = y.len();
        let x = &x[..n];
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let (k1, k3, k4) = (&k1.as_ref()[..n], &k3.as_ref()[..n], &k4.as_ref()[..n]);
        let (k5, k6, k7) = (&k5.as_ref()[..n], &k6.as_ref()[..n], &k7.as_ref()[..n]);
        // 1/√n folded into the weights 1/scᵢ, so that the sum is already the mean
        // (1/√n is a constant where n is)
        let root_mean = 1.0 / (n.max(1) as f64).sqrt();
        // two partial sums, so that the additions form two chains of n/2
        let mut sum = [0.0; 2];
        for i in 0..n {
            let w = root_mean / (atol + rtol * x[i].abs().max(y[i].abs()));
            let e6 = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i]);
            // k₇ enters last, by one multiply and one addition
            let r = e6 * w + (h * E7 * w) * k7[i];
            sum[i % 2] += r * r;
        }
        sum[0] + sum[1]
    }

    /// The dense output's coefficients of the last step h from x (see
    /// [`Dopri5::prepare_dense`]).
    pub(super) fn prepare_dense(&mut self, x: &[f64], h: f64) {
        let k: [&[f64]; 7] = std::array::from_fn(|j| self.k[j].as_ref());
        let y = self.y.as_ref();
        let [c0, c1, c2, c3, c4] = &mut self.cont;
        let (c0, c1, c2, c3, c4) = (
            c0.as_mut(),
            c1.as_mut(),
            c2.as_mut(),
            c3.as_mut(),
            c4.as_mut(),
        );
        for i in 0..x.len() {
            let dy = y[i] - x[i];
            let bspl = h * k[0][i] - dy;
            c0[i] = x[i];
            c1[i] = dy;
            c2[i] = bspl;
            c3[i] = dy - h * k[6][i] - bspl;
            c4[i] = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
        }
    }

    /// x̃(t + θh) (see [`Dopri5::dense`]).
    pub(super) fn dense(&self, t: f64, h: f64, s: f64, out: &mut [f64]) {
        let th = (s - t) / h;
        let th1 = 1.0 - th;
        let [c0, c1, c2, c3, c4] = &self.cont;
        let (c0, c1, c2, c3, c4) = (
            c0.as_ref(),
            c1.as_ref(),
            c2.as_ref(),
            c3.as_ref(),
            c4.as_ref(),
        );
        for i in 0..out.len() {
            out[i] = c0[i] + th * (c1[i] + th1 * (c2[i] + th * (c3[i] + th1 * c4[i])));
        }
    }

    /// Makes k₇ the next step's k₁ (first same as last).
    #[inline]
    pub(super) fn accept(&mut self) {
        self.k.swap(0, 6);
    }
}

/// out = x + h Σⱼ aⱼ kⱼ (n = out.len() values each): one stage's argument, or
/// the step's solution. The coefficients and slopes are fixed-size arrays so
/// that the sum over j unrolls, and the slices are cut to n so that the loop
/// over i runs without bounds checks (and unrolls where n is a constant).
///
/// The last slope k_J, just computed, enters last, as
/// out = (x + h Σⱼ₍<J₎ aⱼkⱼ) + (h·a_J)·k_J, so that the next stage waits one
/// multiply and one addition for it rather than four operations. With one slope,
/// h·(a₁k₁) waits for h instead (the first stage of a step, whose slope is known
/// before h).
#[inline(always)]
fn axpy_sum<const J: usize>(out: &mut [f64], x: &[f64], h: f64, a: [f64; J], k: [&[f64]; J]) {
    let n = out.len();
    let x = &x[..n];
    let k: [&[f64]; J] = std::array::from_fn(|j| &k[j][..n]);
    if J == 1 {
        for i in 0..n {
            out[i] = x[i] + h * (a[0] * k[0][i]);
        }
        return;
    }
    let h_last = h * a[J - 1];
    for i in 0..n {
        let mut s = a[0] * k[0][i];
        for j in 1..J - 1 {
            s += a[j] * k[j][i];
        }
        out[i] = (x[i] + h * s) + h_last * k[J - 1][i];
    }
}

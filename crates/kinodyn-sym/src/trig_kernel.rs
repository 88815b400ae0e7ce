//! sin x and cos x together, one argument ([`sin_cos`]) or two ([`sin_cos2`]):
//! Cody–Waite reduction by π/2 and minimax polynomials evaluated by Estrin's scheme.
//!
//! - Reduction: k = round(2x/π), r = x − k·π/2 with π/2 = P₁ + P₂ + P₃ split so
//!   that P₁ and P₂ have 33 significant bits: for |x| ≤ 10⁵ (|k| < 2¹⁶) the
//!   products k·P₁ and k·P₂ are exact, x − k·P₁ is exact (Sterbenz), and r is
//!   within about an ulp of x − kπ/2, |r| ≤ π/4 (plus an ulp).
//! - Kernels on |r| ≤ π/4, z = r²: sin r = r + r z Σⱼ₌₀⁵ Sⱼ zʲ and
//!   cos r = 1 − z/2 + z² Σⱼ₌₀⁵ Cⱼ zʲ, with coefficients minimax in the relative
//!   error (below 3.8e-18 for the sine and 6e-20 for the cosine, as rounded to
//!   f64; computed by `tools/trig_kernel_coefficients.py`). The sums are
//!   evaluated by Estrin's scheme (pairs in z, then z², then z⁴), so the
//!   dependency chain is three multiply-adds long rather than five; for one
//!   argument the sine's and the cosine's sums run in the two lanes of one
//!   evaluation. 1 − z/2 keeps its rounding error ((1 − w) − z/2 with
//!   w = 1 − z/2) as in the classic cosine kernel.
//! - sin x, cos x from (sin r, cos r) by the quadrant k mod 4:
//!   (sin r, cos r), (cos r, −sin r), (−sin r, −cos r), (−cos r, sin r).
//! - For |x| < 0.785 (< π/4) the reduction is skipped: there k = 0 and r = x
//!   exactly, so the result is the same, a third of the dependency chain sooner
//!   (the joint angles of an arm near its rest position).
//!
//! Beyond |x| = 10⁵, and for NaN and ±∞, the standard library's `sin_cos`
//! answers; below 2⁻²⁷, (x, 1). Within 1.1 ulp of the standard library on ±10⁵
//! (tested, including arguments next to multiples of π/2); about half its time.
//!
//! [`sin_cos2`] evaluates two arguments in two lanes: the same operations in the
//! same order on each lane (IEEE arithmetic is exact per lane), with the quadrant
//! chosen by bit masks instead of a branch, so that the compiler vectorizes it
//! (SSE2 `mulpd`/`addpd`, no intrinsics) and each lane is bit for bit
//! [`sin_cos`] of its argument. Where a lane leaves the reduced range
//! (NaN, ±∞, |x| > 10⁵ or |x| < 2⁻²⁷) both lanes go through [`sin_cos`].
//!
//! This file is self-contained (no paths into a crate, only `std`), so that
//! generated code can include its text as a private module.

/// 1.5 · 2⁵²: adding and subtracting it rounds to the nearest integer, and the
/// sum's low mantissa bits hold that integer (two's complement).
const ROUND: f64 = 6_755_399_441_055_744.0;
/// π/2 = P1 + P2 + P3, P1 and P2 of 33 significant bits.
const P1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// The second part of π/2.
const P2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
/// The third part of π/2.
const P3: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);
/// The reduced range: |x| ≤ 10⁵.
const LARGE: f64 = 1.0e5;
/// Below 2⁻²⁷ (about): sin x = x and cos x = 1 to rounding.
const TINY: f64 = 7.45e-9;
/// Below this (< π/4), k = round(2x/π) = 0 and r = x exactly.
const QUARTER: f64 = 0.785;
/// The sine's coefficients: sin r ≈ r + r·z·Σⱼ S[j]·zʲ, z = r², minimax in the
/// relative error on |r| ≤ π/4 (below 3.8e-18, 0.034 ulp, with the coefficients
/// as rounded here): `tools/trig_kernel_coefficients.py`.
const S: [f64; 6] = [
    -0.1666666666666663,
    0.008333333333321893,
    -0.0001984126982942911,
    2.7557313570752697e-06,
    -2.505074043378959e-08,
    1.5895832993287873e-10,
];
/// The cosine's coefficients: cos r ≈ 1 − z/2 + z²·Σⱼ C[j]·zʲ, minimax in the
/// relative error on |r| ≤ π/4 (below 6e-20 as rounded here).
const C: [f64; 6] = [
    0.041666666666666595,
    -0.0013888888888873342,
    2.48015872890021e-05,
    -2.755731421705295e-07,
    2.087570539917479e-09,
    -1.1358749467652652e-11,
];

/// (sin x, cos x), within 1.1 ulp of the standard library's.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() > LARGE {
        return x.sin_cos();
    }
    if x.abs() < TINY {
        // sin x = x and cos x = 1 to rounding (keeps the sign of −0)
        return (x, 1.0);
    }
    if x.abs() < QUARTER {
        // k = 0 and r = x exactly: the reduction would change nothing
        return kernel(x);
    }
    let kf = (x * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = ((x - kf * P1) - kf * P2) - kf * P3;
    let (s, c) = kernel(r);
    match (kf as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// (sin r, cos r) for |r| ≤ π/4 (plus an ulp) by the polynomials [`S`] and [`C`],
/// whose sums share z and run in the two lanes of one [`estrin`].
#[inline(always)]
fn kernel(r: f64) -> (f64, f64) {
    let z = r * r;
    let z2 = z * z;
    let sums = estrin(F2::splat(z), F2::splat(z2), |j| F2([S[j], C[j]]));
    let s = r + r * z * sums.0[0];
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let c = w + (((1.0 - w) - hz) + z2 * sums.0[1]);
    (s, c)
}

/// Σⱼ₌₀⁵ cⱼ·zʲ lane by lane, by Estrin's scheme: ((c₀ + c₁z) + (c₂ + c₃z)·z²) +
/// (c₄ + c₅z)·z⁴, a dependency chain of three multiply-adds rather than five.
/// `c(j)` gives the lanes' j-th coefficients; `z2` = z².
#[inline(always)]
fn estrin(z: F2, z2: F2, c: impl Fn(usize) -> F2) -> F2 {
    let z4 = z2 * z2;
    ((c(0) + c(1) * z) + (c(2) + c(3) * z) * z2) + (c(4) + c(5) * z) * z4
}

/// sin x, from [`sin_cos`].
#[inline]
pub fn sin(x: f64) -> f64 {
    sin_cos(x).0
}

/// cos x, from [`sin_cos`].
#[inline]
pub fn cos(x: f64) -> f64 {
    sin_cos(x).1
}

/// Two f64 lanes; every operation acts lane by lane.
#[derive(Clone, Copy)]
struct F2([f64; 2]);

/// Two u64 lanes: the bits of an [`F2`].
#[derive(Clone, Copy)]
struct U2([u64; 2]);

impl F2 {
    /// Both lanes `v`.
    #[inline(always)]
    fn splat(v: f64) -> F2 {
        F2([v, v])
    }

    /// The lanes' bits.
    #[inline(always)]
    fn bits(self) -> U2 {
        U2([self.0[0].to_bits(), self.0[1].to_bits()])
    }
}

impl U2 {
    /// The lanes as f64.
    #[inline(always)]
    fn float(self) -> F2 {
        F2([f64::from_bits(self.0[0]), f64::from_bits(self.0[1])])
    }

    /// Lane by lane f(k).
    #[inline(always)]
    fn map(self, f: impl Fn(u64) -> u64) -> U2 {
        U2([f(self.0[0]), f(self.0[1])])
    }

    /// Lane by lane `self ^ o`.
    #[inline(always)]
    fn xor(self, o: U2) -> U2 {
        U2([self.0[0] ^ o.0[0], self.0[1] ^ o.0[1]])
    }

    /// Lane by lane p where the mask m is all ones, q where it is zero.
    #[inline(always)]
    fn select(m: U2, p: U2, q: U2) -> U2 {
        U2([
            (p.0[0] & m.0[0]) | (q.0[0] & !m.0[0]),
            (p.0[1] & m.0[1]) | (q.0[1] & !m.0[1]),
        ])
    }
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl std::ops::$tr for F2 {
            type Output = F2;
            #[inline(always)]
            fn $f(self, o: F2) -> F2 {
                F2([self.0[0] $op o.0[0], self.0[1] $op o.0[1]])
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);

/// (sin a, sin b), (cos a, cos b) for x = (a, b): each lane bit for bit
/// [`sin_cos`] of its argument, so within 1.1 ulp of the standard library. About
/// 0.6× the instructions of two [`sin_cos`] calls (in a loop, 128 against 216 per
/// pair with reduction, 99 against 159 below 0.785), and where the calls are
/// independent about 0.8× their time.
// Always inlined: a call passes the arguments through memory, where two scalar
// stores read back as one vector stall the load (store forwarding).
#[inline(always)]
pub fn sin_cos2(x: [f64; 2]) -> ([f64; 2], [f64; 2]) {
    let a = [x[0].abs(), x[1].abs()];
    // NaN fails both comparisons; `&` rather than `&&`: no branch per lane
    let reduced = (a[0] >= TINY) & (a[0] <= LARGE) & (a[1] >= TINY) & (a[1] <= LARGE);
    if !reduced {
        return sin_cos2_by_lane(x);
    }
    if (a[0] < QUARTER) & (a[1] < QUARTER) {
        // k = 0 and r = x in both lanes, as in `sin_cos`
        let (s, c) = kernel2(F2(x));
        return (s.0, c.0);
    }
    let x = F2(x);
    let t = x * F2::splat(std::f64::consts::FRAC_2_PI) + F2::splat(ROUND);
    let kf = t - F2::splat(ROUND);
    let r = ((x - kf * F2::splat(P1)) - kf * F2::splat(P2)) - kf * F2::splat(P3);
    let (s, c) = kernel2(r);
    // k mod 4 from the low bits of t: odd k swaps sine and cosine, the sine's sign
    // flips for k mod 4 ∈ {2, 3}, the cosine's for k mod 4 ∈ {1, 2}.
    let k = t.bits();
    let odd = k.map(|k| (k & 1).wrapping_neg());
    let (sb, cb) = (s.bits(), c.bits());
    let sin = U2::select(odd, cb, sb).xor(k.map(|k| (k & 2) << 62));
    let cos = U2::select(odd, sb, cb).xor(k.map(|k| (k.wrapping_add(1) & 2) << 62));
    let (sin, cos) = (sin.float(), cos.float());
    (sin.0, cos.0)
}

/// [`kernel`] in two lanes (two arguments): the same operations in the same
/// order, so each lane is bit for bit [`kernel`] of its argument.
#[inline(always)]
fn kernel2(r: F2) -> (F2, F2) {
    let z = r * r;
    let z2 = z * z;
    let s = r + r * z * estrin(z, z2, |j| F2::splat(S[j]));
    let hz = F2::splat(0.5) * z;
    let one = F2::splat(1.0);
    let w = one - hz;
    let c = w + (((one - w) - hz) + z2 * estrin(z, z2, |j| F2::splat(C[j])));
    (s, c)
}

/// [`sin_cos2`] outside the reduced range: [`sin_cos`] lane by lane.
#[cold]
#[inline(never)]
fn sin_cos2_by_lane(x: [f64; 2]) -> ([f64; 2], [f64; 2]) {
    let (p, q) = (sin_cos(x[0]), sin_cos(x[1]));
    ([p.0, q.0], [p.1, q.1])
}

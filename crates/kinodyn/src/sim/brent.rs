//! Brent's method for a root of a scalar function bracketed by a sign change.
//!
//! Inverse quadratic interpolation and secant steps, safeguarded by bisection
//! (R. P. Brent, *Algorithms for Minimization without Derivatives*, 1973, ch. 4):
//! superlinear on smooth functions, never slower than bisection by more than a
//! factor of about two. Used to locate events on the dense output of an
//! integrator step.

/// A root s of f in [a, b] to within `tol` (|s − s*| ≤ tol + 4ε|s|), given
/// fa = f(a) and fb = f(b) of opposite signs (or one of them zero).
///
/// # Panics
/// If fa and fb are of the same sign (programmer misuse: check the bracket).
pub fn brent(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64, tol: f64) -> f64 {
    assert!(
        fa == 0.0 || fb == 0.0 || (fa > 0.0) != (fb > 0.0),
        "brent: f(a) = {fa} and f(b) = {fb} do not bracket a root"
    );
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return a;
    }
    let (mut c, mut fc) = (b, fb);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb == 0.0 {
            return b;
        }
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 {
            return b;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                // secant
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                // inverse quadratic interpolation
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
    }
    b
}

//! The trigonometric kernel: `sin_cos` against the standard library to about an
//! ulp, `sin_cos2` lane by lane bit for bit `sin_cos`, and the special values.

use kinodyn_sym::trig_kernel::{cos, sin, sin_cos, sin_cos2};

/// |a − b| in ulps of b (of the smallest normal number where b is 0).
fn ulps(a: f64, b: f64) -> f64 {
    (a - b).abs() / (b.abs().max(f64::MIN_POSITIVE) * f64::EPSILON)
}

/// xorshift64: a reproducible stream of u64.
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// An argument from one of the regimes: small, the whole reduced range, next
    /// to multiples of π/2 (where the reduction cancels), tiny.
    fn argument(&mut self, regime: usize) -> f64 {
        let u = self.unit();
        match regime % 4 {
            0 => (u - 0.5) * 20.0,
            1 => (u - 0.5) * 2.0e5,
            2 => (self.next() % 60_000) as f64 * std::f64::consts::FRAC_PI_2 + (u - 0.5) * 1e-6,
            _ => (u - 0.5) * 1e-3,
        }
    }
}

fn same(a: (f64, f64), b: (f64, f64)) -> bool {
    a.0.to_bits() == b.0.to_bits() && a.1.to_bits() == b.1.to_bits()
}

#[test]
fn sin_cos_agrees_with_the_standard_library_to_about_an_ulp() {
    let mut r = Stream(0x9e37_79b9_7f4a_7c15);
    let mut worst = 0.0f64;
    for i in 0..300_000 {
        let x = r.argument(i);
        let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
        worst = worst.max(ulps(s, s0)).max(ulps(c, c0));
        assert_eq!(sin(x).to_bits(), s.to_bits());
        assert_eq!(cos(x).to_bits(), c.to_bits());
    }
    assert!(worst <= 1.1, "worst {worst} ulp");
}

#[test]
fn sin_cos2_lanes_are_sin_cos_bit_for_bit_and_within_an_ulp_of_std() {
    let mut r = Stream(0x2545_f491_4f6c_dd1d);
    let mut worst = 0.0f64;
    for i in 0..200_000 {
        // Lanes from different regimes, so that they fall in different quadrants.
        let x = [r.argument(i), r.argument(i / 4 + 1)];
        let (s, c) = sin_cos2(x);
        for l in 0..2 {
            assert!(same((s[l], c[l]), sin_cos(x[l])), "lane {l} of {x:?}");
            let (s0, c0) = x[l].sin_cos();
            worst = worst.max(ulps(s[l], s0)).max(ulps(c[l], c0));
        }
    }
    assert!(worst <= 1.1, "worst {worst} ulp");
}

#[test]
fn sin_cos2_takes_every_quadrant_in_either_lane() {
    // k = round(2x/π) = 0, 1, 2, 3 (and negative) in lane 0 against each in lane 1.
    let xs: Vec<f64> = (-8..=8).map(|k| f64::from(k) * 0.8 + 0.1).collect();
    for &a in &xs {
        for &b in &xs {
            let (s, c) = sin_cos2([a, b]);
            assert!(same((s[0], c[0]), sin_cos(a)), "{a}");
            assert!(same((s[1], c[1]), sin_cos(b)), "{b}");
            assert!((s[0] - a.sin()).abs() < 1e-15 && (c[1] - b.cos()).abs() < 1e-15);
        }
    }
}

#[test]
fn special_values_are_the_standard_library_s() {
    assert_eq!(sin_cos(0.0), (0.0, 1.0));
    assert!(sin_cos(-0.0).0.is_sign_negative());
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan());
    }
    let big = 3.0e7;
    assert_eq!(sin_cos(big), big.sin_cos());
    assert_eq!(sin_cos(1e-300), (1e-300, 1.0));
}

#[test]
fn sin_cos2_with_a_special_lane_is_sin_cos_in_both() {
    let specials = [
        0.0,
        -0.0,
        1e-300,
        -7.0e-9,
        7.45e-9,
        1.0e5,
        -1.000_000_1e5,
        3.0e7,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    for &a in &specials {
        for b in [0.5, -2.0, a] {
            for x in [[a, b], [b, a]] {
                let (s, c) = sin_cos2(x);
                for l in 0..2 {
                    let (s1, c1) = sin_cos(x[l]);
                    if x[l].is_nan() || x[l].is_infinite() {
                        assert!(s[l].is_nan() && c[l].is_nan(), "{x:?}");
                    } else {
                        assert!(same((s[l], c[l]), (s1, c1)), "lane {l} of {x:?}");
                    }
                }
            }
        }
    }
    // −0 keeps its sign in either lane.
    let (s, c) = sin_cos2([-0.0, 1.0]);
    assert!(s[0].is_sign_negative() && c[0] == 1.0);
}

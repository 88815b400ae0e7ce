//! Numbers as data text: the shortest decimal that reads back to the same f64
//! (Ryū, by the `ryu` crate), for the CSV of trajectories and the numbers of
//! planned input expressions.

/// `x` in the shortest decimal form that parses back to exactly `x`: `0.5`,
/// `-1.25`, `1e300`, `1e-7`, `2` (an integral value without ryu's `.0`), `-0`;
/// `NaN`, `inf` and `-inf` (as Rust prints them) for the values that are not
/// finite.
pub(crate) fn shortest(buf: &mut ryu::Buffer, x: f64) -> &str {
    if x.is_nan() {
        return "NaN";
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" };
    }
    let s = buf.format_finite(x);
    s.strip_suffix(".0").unwrap_or(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_to_themselves() {
        let mut b = ryu::Buffer::new();
        for (x, want) in [
            (0.0, "0"),
            (-0.0, "-0"),
            (1.0, "1"),
            (0.5, "0.5"),
            (-1.25, "-1.25"),
            (0.1 + 0.2, "0.30000000000000004"),
            (1e300, "1e300"),
            (-1.5e-7, "-1.5e-7"),
            (1e16, "1e16"),
            (123456.0, "123456"),
            (f64::MAX, "1.7976931348623157e308"),
            (5e-324, "5e-324"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            let s = shortest(&mut b, x).to_string();
            assert_eq!(s, want);
            let back: f64 = s.parse().unwrap();
            assert!(
                back.to_bits() == x.to_bits() || x.is_nan() && back.is_nan(),
                "{s}"
            );
        }
        // finite values spread over all exponents and both signs read back exactly
        for i in 0..4096u64 {
            let bits = i.wrapping_mul(0x9E37_79B9_7F4A_7C15) % 0x7ff0_0000_0000_0000;
            for x in [f64::from_bits(bits), -f64::from_bits(bits)] {
                let back: f64 = shortest(&mut b, x).parse().unwrap();
                assert_eq!(back.to_bits(), x.to_bits(), "{x:e}");
            }
        }
    }
}

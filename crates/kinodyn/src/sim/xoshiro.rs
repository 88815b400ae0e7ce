//! xoshiro256** (Blackman & Vigna, 2018), seeded by SplitMix64: a small, fast,
//! reproducible generator for sampling batch runs (not for cryptography).

/// SplitMix64 (Steele, Lea & Flood, 2014): x += 0x9E3779B97F4A7C15, then a
/// mixing of x; used to expand one 64-bit seed into xoshiro's state.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// The generator with state `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The next 64-bit output.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// xoshiro256**: 256 bits of state, period 2²⁵⁶ − 1.
#[derive(Clone, Debug)]
pub struct Xoshiro256StarStar {
    s: [u64; 4],
}

impl Xoshiro256StarStar {
    /// The generator whose state is four outputs of SplitMix64 from `seed`.
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut sm = SplitMix64::new(seed);
        Xoshiro256StarStar {
            s: std::array::from_fn(|_| sm.next_u64()),
        }
    }

    /// The generator with the given state (not all zero).
    ///
    /// # Panics
    /// If the state is all zero (programmer misuse).
    pub fn from_state(s: [u64; 4]) -> Self {
        assert!(
            s != [0; 4],
            "xoshiro256**: the all-zero state is not allowed"
        );
        Xoshiro256StarStar { s }
    }

    /// The next 64-bit output: rotl(s₁·5, 7)·9, then the state update.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// A uniform number in [0, 1): the top 53 bits of an output, times 2⁻⁵³.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform number in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

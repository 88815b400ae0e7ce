//! The generator of batch draws: xoshiro256** (Blackman & Vigna, 2018) seeded by
//! SplitMix64 (Steele, Lea & Flood, 2014), as the `rand_xoshiro` crate implements
//! them, and the map of its outputs to uniform numbers in [lo, hi).
//!
//! A small, fast, reproducible generator (not for cryptography):
//! `Xoshiro256StarStar::seed_from_u64(seed)` takes the four next outputs of
//! SplitMix64 from `seed` as its state (s₀, s₁, s₂, s₃), and each output is
//! rotl(5·s₁, 7)·9 (mod 2⁶⁴) before the state update. A seed draws the same
//! numbers as with the xoshiro256** kinodyn implemented before, so batches keep
//! their draws.
//!
//! ```
//! use kinodyn::sim::xoshiro::{Rng, SeedableRng, Uniform, Xoshiro256StarStar};
//! let mut g = Xoshiro256StarStar::seed_from_u64(7);
//! assert_eq!(g.next_u64(), 12923355070828475994);
//! let u = g.uniform(-1.0, 1.0);
//! assert!((-1.0..1.0).contains(&u));
//! ```

pub use rand_core::{Rng, SeedableRng};
pub use rand_xoshiro::{SplitMix64, Xoshiro256StarStar};

/// Uniform numbers from the 64-bit outputs of a generator.
pub trait Uniform: Rng {
    /// A uniform number in [0, 1): the top 53 bits of an output, times 2⁻⁵³
    /// (every multiple of 2⁻⁵³ in [0, 1) equally likely).
    fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform number in [lo, hi): lo + (hi − lo)·u with u from
    /// [`next_f64`](Uniform::next_f64).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

impl<R: Rng + ?Sized> Uniform for R {}

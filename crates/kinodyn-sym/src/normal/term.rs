//! One term c · x^e · trig of a polynomial, and the orders of terms.

use super::monomial::MonoId;
use super::trig::TrigId;
use crate::rational::Rational;
use std::cmp::Ordering;

/// One term c · x^e · trig.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub struct Term {
    /// The rational coefficient, nonzero.
    pub coef: Rational,
    /// The monomial x^e.
    pub mono: MonoId,
    /// The trigonometric part (cos 0 = 1 when absent).
    pub trig: TrigId,
}

impl Term {
    /// The sort key: monomial id, then trigonometric id.
    pub fn key(&self) -> u64 {
        key(self.mono, self.trig)
    }

    /// The structural order: by the monomial's factors, then sin after cos, then the
    /// frequency vector (independent of id creation order for the same generators).
    pub fn structural_cmp(&self, other: &Term) -> Ordering {
        (self.mono.factors(), self.trig.is_sin(), self.trig.freq()).cmp(&(
            other.mono.factors(),
            other.trig.is_sin(),
            other.trig.freq(),
        ))
    }
}

/// The sort key of a term: monomial id, then trigonometric id.
pub(super) fn key(m: MonoId, t: TrigId) -> u64 {
    (u64::from(m.index()) << 32) | u64::from(t.index())
}

//! The number type the unrolled algorithms are written over.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The field operations and (sin, cos): what the recursive algorithms compute with.
/// `f64` computes; [`super::graph::Var`] records.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// (sin x, cos x).
    fn sin_cos(self) -> (Self, Self);
}

impl Real for f64 {
    fn sin_cos(self) -> (f64, f64) {
        f64::sin_cos(self)
    }
}

//! Which one-sided value of a discontinuous input is meant.

/// Which one-sided value of a discontinuous input is meant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Side {
    /// The limit from below.
    Left,
    /// The value at t (limit from above).
    Right,
}

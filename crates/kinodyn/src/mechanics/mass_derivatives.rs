//! ∂M/∂q of a symmetric mass matrix, the piece that the velocity product terms of
//! Euler-Lagrange and the Christoffel symbols share.

use super::derivative::derivative;
use kinodyn_sym::Symbol;
use kinodyn_sym::normal::Frac;

/// ∂M/∂q of a symmetric M (n × n), kept sparse: the derivatives ∂Mᵢⱼ/∂qₖ (i ≤ j)
/// that are not identically 0, each computed once. Memory grows with their number,
/// not as n³: a 400-coordinate diagonal M has 400 entries and at most 160 000
/// derivatives to try, of which a constant M keeps none.
#[derive(Debug, Clone, Default)]
pub(crate) struct MassDerivatives {
    /// (i, j, k, ∂Mᵢⱼ/∂qₖ) with i ≤ j and the derivative ≢ 0.
    pub(crate) entries: Vec<(usize, usize, usize, Frac)>,
}

/// ∂Mᵢⱼ/∂qₖ for all i ≤ j and k, skipping the entries that are 0 and the derivatives
/// that vanish.
pub(crate) fn mass_derivatives(m: &[Vec<Frac>], q: &[Symbol]) -> MassDerivatives {
    let n = m.len();
    let mut entries = Vec::new();
    for i in 0..n {
        for j in i..n {
            if m[i][j].is_zero() {
                continue;
            }
            for (k, &qk) in q.iter().enumerate() {
                let d = derivative(&m[i][j], qk);
                if !d.is_zero() {
                    entries.push((i, j, k, d));
                }
            }
        }
    }
    MassDerivatives { entries }
}

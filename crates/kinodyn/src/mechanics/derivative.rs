//! Differentiation inside the normal form.
//!
//! For a symbol x with generator id g, a term c · x^e · m · cos(k·θ) (m the other
//! generators) has
//! ∂/∂x = c e x^(e−1) m cos(k·θ) − c k_x x^e m sin(k·θ),
//! and likewise ∂/∂x sin(k·θ) = k_x cos(k·θ); the frequency vector is unchanged, so
//! the result is canonical after one merge. A quotient follows
//! ∂(N/D) = (N′D − ND′)/D². Atoms containing x (√x, |x|, exp x, …) follow the chain
//! rule through the expression tree. The work is done by [`Frac::diff`].

use kinodyn_sym::Symbol;
use kinodyn_sym::normal::Frac;

/// ∂f/∂x in normal form.
pub fn derivative(f: &Frac, x: Symbol) -> Frac {
    f.diff(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinodyn_sym::normal::convert::{from_expr, to_expr};
    use kinodyn_sym::{equivalent, parse};

    #[test]
    fn agrees_with_the_tree_derivative() {
        let x = Symbol::new("x");
        for s in [
            "x^3*sin(2*x + y)*a + cos(x - y)",
            "(x^2 + cos(x))/(1 + y*sin(x))",
            "sqrt(x)*y + abs(x)^3",
            "cos(x*y)",
        ] {
            let e = parse(s).unwrap();
            let d = to_expr(&derivative(&from_expr(&e), x));
            assert!(equivalent(&d, &kinodyn_sym::diff(&e, x)), "{s}: {d}");
        }
    }
}

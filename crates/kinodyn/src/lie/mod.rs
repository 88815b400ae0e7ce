//! Lie brackets, accessibility and linearisation of control systems.
//!
//! For a driftless system q̇ = G(q)v = Σ gⱼ(q)vⱼ, the brackets of the gⱼ span the
//! directions that can be reached; the rank condition (Chow) on the accessibility
//! distribution decides controllability. For a system with drift ẋ = f(x) + g(x)u, the
//! accessibility algebra of {f, g₁, …, g_m} decides accessibility, and the
//! linearisation at an equilibrium with Kalman's rank test decides local
//! controllability of the linear approximation.
//!
//! Ranks are generic ranks, decided numerically at random points ([`generic_rank`]).

pub mod accessibility;
pub mod generic_rank;
pub mod lie_bracket;
pub mod linearization;

pub use accessibility::{Accessibility, accessibility};
pub use lie_bracket::lie_bracket;
pub use linearization::{ControlSystem, Linearization, linearize};

//! # kinodyn: models of robotic mechanical systems
//!
//! Constraints, kinematic models q̇ = G(q)v, Euler-Lagrange dynamics
//! M(q)q̈ + b(q, q̇) = B(q)u, the control form ẋ = f(x) + g(x)u, analysis,
//! simulation and steering, built on the [`kinodyn_sym`] expression engine.

pub use kinodyn_sym as sym;
pub mod analysis;
pub mod codegen;
pub mod compiled;
pub mod constrained_dynamics;
pub mod constraints;
mod csv_rows;
pub mod derive;
pub mod dynamic_extension;
pub mod evaluation;
pub mod gaussian_control_form;
pub mod lie;
pub mod mechanics;
pub mod model;
pub mod nonholonomic_reduction;
pub mod plan;
pub mod plot;
mod shortest;
pub mod sim;
pub mod spatial;
pub mod unrolled;
pub mod urdf;

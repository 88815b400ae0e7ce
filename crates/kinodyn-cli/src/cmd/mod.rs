//! One module per subcommand of `kinodyn`.

pub mod analyze;
pub mod derive;
pub mod eval;
pub mod expr;
pub mod models;
pub mod plot;
pub mod show;
pub mod simulate;
pub mod steer;
mod steer_sim;

//! One module per subcommand of `kinodyn`.

pub mod analyze;
pub mod derive;
pub mod eval;
mod eval_tree;
pub mod expr;
pub mod import;
pub mod models;
pub mod plot;
pub mod show;
pub mod simulate;
pub mod steer;
mod steer_sim;

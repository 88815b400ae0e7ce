//! One module per subcommand of `kinodyn`.

pub mod expr;

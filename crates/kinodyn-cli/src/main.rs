//! The `kinodyn` command-line tool.

fn main() {
    println!("kinodyn {}", env!("CARGO_PKG_VERSION"));
}

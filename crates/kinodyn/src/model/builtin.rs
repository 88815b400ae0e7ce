//! The built-in models: the files of `models/`, embedded in the library.
//!
//! Each is a model file like any other; `kinodyn show NAME` prints its text.

/// A built-in model file.
#[derive(Debug, Clone, Copy)]
pub struct Builtin {
    /// The name to load it by.
    pub name: &'static str,
    /// The model file's text.
    pub text: &'static str,
}

macro_rules! builtins {
    ($($name:literal),* $(,)?) => {
        &[$(Builtin { name: $name, text: include_str!(concat!("../../../../models/", $name, ".toml")) }),*]
    };
}

/// All built-in models, in a fixed order.
pub const ALL: &[Builtin] = builtins![
    "unicycle",
    "unicycle_dynamic",
    "differential_drive",
    "car_rwd",
    "car_fwd",
    "planar_2link",
    "acrobot",
    "pendulum",
    "cart_pole",
    "boat",
];

/// The built-in model named `name`, if there is one.
pub fn get(name: &str) -> Option<Builtin> {
    ALL.iter().find(|b| b.name == name).copied()
}

/// (name, title) of every built-in model, the title read from its file.
pub fn list() -> Vec<(&'static str, String)> {
    ALL.iter().map(|b| (b.name, title(b.text))).collect()
}

fn title(text: &str) -> String {
    let table: Option<toml::Table> = toml::from_str(text).ok();
    table
        .as_ref()
        .and_then(|t| t.get("title"))
        .and_then(|v| v.as_str())
        .unwrap_or_default()
        .to_string()
}

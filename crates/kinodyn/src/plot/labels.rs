//! Axis titles: a column's name as a reader writes it (Greek letters as letters,
//! `_dot` as an overdot) and its unit.
//!
//! Units come from the data ([`Data::with_unit`](super::Data::with_unit)), else from
//! the conventions of the built-in models: `t` in s; `x`, `y`, `z` in m; `theta`,
//! `phi`, `psi`, `alpha`, `beta`, `gamma` in rad; `v` in m/s; `omega` in rad/s;
//! `energy` in J; a `NAME_dot` in the unit of NAME per second. Other columns are
//! titled by their name alone.

/// The Greek letters spelled out in model files, and their letters.
const GREEK: [(&str, &str); 24] = [
    ("alpha", "α"),
    ("beta", "β"),
    ("gamma", "γ"),
    ("delta", "δ"),
    ("epsilon", "ε"),
    ("zeta", "ζ"),
    ("eta", "η"),
    ("theta", "θ"),
    ("iota", "ι"),
    ("kappa", "κ"),
    ("lambda", "λ"),
    ("mu", "μ"),
    ("nu", "ν"),
    ("xi", "ξ"),
    ("omicron", "ο"),
    ("pi", "π"),
    ("rho", "ρ"),
    ("sigma", "σ"),
    ("tau", "τ"),
    ("upsilon", "υ"),
    ("phi", "φ"),
    ("chi", "χ"),
    ("psi", "ψ"),
    ("omega", "ω"),
];

/// The name as a reader writes it: `theta` → θ, `omega2` → ω2, `theta_dot` → θ̇,
/// `tau_1` → τ_1; other names unchanged.
pub fn display_name(name: &str) -> String {
    if let Some(base) = name.strip_suffix("_dot") {
        let b = display_name(base);
        // an overdot on a single letter; "d/dt" spelled out otherwise
        if b.chars().count() == 1 {
            return format!("{b}\u{307}");
        }
        return format!("{b}_dot");
    }
    let split = name
        .find(|c: char| c.is_ascii_digit() || c == '_')
        .unwrap_or(name.len());
    let (word, rest) = name.split_at(split);
    match GREEK.iter().find(|(w, _)| *w == word) {
        Some((_, letter)) => format!("{letter}{rest}"),
        None => name.to_string(),
    }
}

/// The unit of a column by the conventions of the built-in models, if it has one.
pub fn guess_unit(name: &str) -> Option<String> {
    if let Some(base) = name.strip_suffix("_dot") {
        return guess_unit(base).map(|u| format!("{u}/s"));
    }
    let u = match name {
        "t" => "s",
        "x" | "y" | "z" => "m",
        "theta" | "phi" | "psi" | "alpha" | "beta" | "gamma" => "rad",
        "v" => "m/s",
        "omega" => "rad/s",
        "energy" => "J",
        _ => return None,
    };
    Some(u.to_string())
}

/// The axis title: `θ (rad)`, or the name alone without a unit.
pub fn axis_title(name: &str, unit: Option<&str>) -> String {
    match unit {
        Some(u) if !u.is_empty() => format!("{} ({u})", display_name(name)),
        _ => display_name(name),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greek_names_become_letters() {
        assert_eq!(display_name("theta"), "θ");
        assert_eq!(display_name("omega2"), "ω2");
        assert_eq!(display_name("theta_dot"), "θ\u{307}");
        assert_eq!(display_name("thetas"), "thetas");
        assert_eq!(display_name("q1_dot"), "q1_dot");
    }

    #[test]
    fn units_follow_the_conventions() {
        assert_eq!(guess_unit("x_dot").as_deref(), Some("m/s"));
        assert_eq!(guess_unit("phi").as_deref(), Some("rad"));
        assert_eq!(guess_unit("constraint_residual"), None);
        assert_eq!(axis_title("omega", Some("rad/s")), "ω (rad/s)");
        assert_eq!(axis_title("u1", None), "u1");
    }
}

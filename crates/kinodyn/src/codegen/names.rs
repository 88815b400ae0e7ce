//! The names the generated code gives its inputs.
//!
//! A symbol becomes a local bound from its array (`let q1 = x[0];`) when its name is a
//! plain identifier of the target language that clashes with nothing the generated
//! code defines; otherwise every use reads the array entry itself (`x[0]`, `p[3]`).

use kinodyn_sym::Symbol;
use kinodyn_sym::print::is_local_name;

/// Prefixes of the generated code's own locals, followed by `_` and digits.
const OWN_PREFIXES: &[&str] = &[
    "m", "b", "bu", "f", "d", "l", "r", "y", "z", "s", "c", "a", "p", "g",
];

/// Names the generated code uses for its arguments and scalars.
const OWN_NAMES: &[&str] = &["x", "u", "p", "out", "tol"];

/// Is `name` one of the generated code's own locals (`m_0_1`, `y_2`, `s_3`, `tol`,
/// the angle arguments' temporaries `ta0`, …)?
fn is_own(name: &str) -> bool {
    if OWN_NAMES.contains(&name)
        || name
            .strip_prefix("ta")
            .is_some_and(|d| !d.is_empty() && d.bytes().all(|c| c.is_ascii_digit()))
    {
        return true;
    }
    OWN_PREFIXES.iter().any(|p| {
        name.strip_prefix(p)
            .and_then(|rest| rest.strip_prefix('_'))
            .is_some_and(|rest| {
                !rest.is_empty()
                    && rest
                        .split('_')
                        .all(|d| !d.is_empty() && d.bytes().all(|c| c.is_ascii_digit()))
            })
    })
}

/// How one input is written: `local` is `Some(name)` when it is bound to a local
/// from `array[index]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputName {
    /// The symbol.
    pub symbol: Symbol,
    /// The array entry it comes from, e.g. `x[2]`.
    pub entry: String,
    /// The local it is bound to, if any.
    pub local: Option<String>,
}

impl InputName {
    /// The text of a use: the local's name, or the array entry.
    pub fn text(&self) -> &str {
        self.local.as_deref().unwrap_or(&self.entry)
    }
}

/// The names of `symbols` read from `array` (entry i is `symbol[i]`), for Rust
/// (`rust = true`) or C.
pub fn input_names(rust: bool, array: &str, symbols: &[Symbol]) -> Vec<InputName> {
    symbols
        .iter()
        .enumerate()
        .map(|(i, &s)| {
            let name = s.name().to_string();
            let local = (is_local_name(rust, &name) && !is_own(&name)).then_some(name);
            InputName {
                symbol: s,
                entry: format!("{array}[{i}]"),
                local,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clashing_names_read_the_array() {
        let syms: Vec<Symbol> = [
            "q1", "m_0_1", "tol", "fn", "t3", "m_0", "mb_1", "u", "ta2", "tau",
        ]
        .iter()
        .map(|s| Symbol::new(s))
        .collect();
        let names = input_names(true, "x", &syms);
        let texts: Vec<&str> = names.iter().map(InputName::text).collect();
        assert_eq!(
            texts,
            [
                "q1", "x[1]", "x[2]", "x[3]", "x[4]", "x[5]", "mb_1", "x[7]", "x[8]", "tau"
            ]
        );
    }
}

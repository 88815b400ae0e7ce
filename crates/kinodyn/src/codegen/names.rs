//! The names the generated code gives its inputs, and the prefix of its functions.
//!
//! A symbol is bound to a local from its array (`let q1_ = x[0];`): its name followed
//! by `_` ([`kinodyn_sym::print::local_name`]), whatever the name is (`fn`, `Some`,
//! `M_PI`, `asm` become `fn_`, `Some_`, `M_PI_`, `asm_`). No keyword, library macro
//! or name the generated code gives its own values (`m_0_1`, `s_3`, `tol`, `ta0`, …)
//! ends with `_`, so nothing collides, and two symbols never share a local. A name
//! that is not an identifier (none a model file accepts) is read from its entry
//! (`x[0]`, `p[3]`) at every use.

use kinodyn_sym::Symbol;
use kinodyn_sym::print::local_name;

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

/// The names of `symbols` read from `array` (entry i is `symbol[i]`); the same in
/// Rust and C.
pub fn input_names(array: &str, symbols: &[Symbol]) -> Vec<InputName> {
    symbols
        .iter()
        .enumerate()
        .map(|(i, &s)| {
            let local = local_name(&s.name());
            InputName {
                symbol: s,
                entry: format!("{array}[{i}]"),
                local,
            }
        })
        .collect()
}

/// The prefix of a model's generated functions, from its name: each run of
/// characters other than ASCII letters and digits becomes one `_`, a leading or
/// trailing `_` is dropped, and a name that then starts with a digit gets `m_` in
/// front (`planar_2link` stays, `2-link arm` is `m_2_link_arm`, a name with no
/// letter or digit is `model`). The result is a name of
/// [`kinodyn_sym::print::is_function_name`] once `_` and a function's name follow
/// (`planar_2link_mass_matrix`), so two models link into one program.
///
/// ```
/// use kinodyn::codegen::names::function_prefix;
/// assert_eq!(function_prefix("planar_2link"), "planar_2link");
/// assert_eq!(function_prefix("x */ int f(void); /*"), "x_int_f_void");
/// assert_eq!(function_prefix("2-link arm"), "m_2_link_arm");
/// assert_eq!(function_prefix("---"), "model");
/// ```
pub fn function_prefix(model_name: &str) -> String {
    let mut prefix = String::with_capacity(model_name.len());
    for c in model_name.chars() {
        if c.is_ascii_alphanumeric() {
            prefix.push(c);
        } else if !prefix.is_empty() && !prefix.ends_with('_') {
            prefix.push('_');
        }
    }
    while prefix.ends_with('_') {
        prefix.pop();
    }
    match prefix.chars().next() {
        None => "model".to_string(),
        Some(c) if c.is_ascii_digit() => format!("m_{prefix}"),
        Some(_) => prefix,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_plain_name_becomes_a_local_and_others_read_the_array() {
        let syms: Vec<Symbol> = [
            "q1", "m_0_1", "tol", "fn", "t3", "Some", "M_PI", "u", "ta2", "sin#0",
        ]
        .iter()
        .map(|s| Symbol::new(s))
        .collect();
        let names = input_names("x", &syms);
        let texts: Vec<&str> = names.iter().map(InputName::text).collect();
        assert_eq!(
            texts,
            [
                "q1_", "m_0_1_", "tol_", "fn_", "t3_", "Some_", "M_PI_", "u_", "ta2_", "x[9]"
            ]
        );
    }

    #[test]
    fn a_prefix_makes_function_names_of_either_language() {
        for name in [
            "planar_2link",
            "x */ int injected(void) { return 0; } /*",
            "a\nb",
            "M_PI",
            "__x__",
            "9",
            "",
            "Some",
            "é",
        ] {
            let prefix = function_prefix(name);
            for f in ["b", "mass_matrix", "xdot_cholesky"] {
                let full = format!("{prefix}_{f}");
                assert!(kinodyn_sym::print::is_function_name(true, &full), "{full}");
                assert!(kinodyn_sym::print::is_function_name(false, &full), "{full}");
            }
        }
    }
}

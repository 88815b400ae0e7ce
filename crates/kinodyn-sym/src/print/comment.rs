//! Text that generated code places inside its comments, made unable to leave them.
//!
//! A model's name, title or a symbol's name is free text: pasted raw into a comment it
//! could close the comment (`*/` in C), end its line (a newline in Rust's `//`,
//! LaTeX's `%`) and so turn the rest into code. One function per language writes any
//! text so that it stays inside the comment it is placed in:
//!
//! - every character that ends or breaks a line, or does not print, becomes the
//!   visible `<U+XXXX>` (its code point in hex): the controls (U+0000–U+001F,
//!   U+007F–U+009F, so newline, carriage return, tab and NEL), the line and paragraph
//!   separators U+2028 and U+2029, and the invisible format characters (soft hyphen,
//!   zero-width spaces and joiners, the bidirectional marks, embeddings, overrides and
//!   isolates that rustc refuses in comments, the byte order mark, …);
//! - [`c_comment`] also breaks `*/` and `/*` apart with a space (the first would close
//!   the comment, the second is gcc's `-Wcomment` warning), writes `??` as `?<U+003F>`
//!   (no trigraph, so no `??/` line splice) and a final backslash as `<U+005C>`.
//!
//! Every other character, Unicode letters included, is kept as it is.

/// Does `c` end or break a line, or not print?
fn is_hidden(c: char) -> bool {
    c.is_control()
        || matches!(c,
            '\u{2028}' | '\u{2029}' // line and paragraph separators
            | '\u{00AD}' // soft hyphen
            | '\u{034F}' // combining grapheme joiner
            | '\u{0600}'..='\u{0605}' | '\u{061C}' | '\u{06DD}' | '\u{070F}'
            | '\u{08E2}' | '\u{180E}'
            | '\u{200B}'..='\u{200F}' // zero-width spaces, joiners, LRM, RLM
            | '\u{202A}'..='\u{202E}' // embeddings and overrides
            | '\u{2060}'..='\u{2064}' | '\u{2066}'..='\u{206F}' // isolates, invisible operators
            | '\u{FEFF}' // byte order mark
            | '\u{FFF9}'..='\u{FFFB}'
            | '\u{110BD}' | '\u{110CD}'
            | '\u{1BCA0}'..='\u{1BCA3}'
            | '\u{1D173}'..='\u{1D17A}'
            | '\u{E0001}' | '\u{E0020}'..='\u{E007F}'
        )
}

/// Appends `c` as `<U+XXXX>`.
fn push_code_point(out: &mut String, c: char) {
    out.push_str(&format!("<U+{:04X}>", u32::from(c)));
}

/// `text` with every hidden character written as `<U+XXXX>`.
fn visible(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if is_hidden(c) {
            push_code_point(&mut out, c);
        } else {
            out.push(c);
        }
    }
    out
}

/// `text` written to stay inside a Rust `//` or `///` comment: one line, no
/// character that rustc refuses in a comment.
///
/// ```
/// use kinodyn_sym::print::rust_comment;
/// assert_eq!(rust_comment("a\nfn f() {}"), "a<U+000A>fn f() {}");
/// assert_eq!(rust_comment("Pendel (\u{e4})"), "Pendel (\u{e4})");
/// ```
pub fn rust_comment(text: &str) -> String {
    visible(text)
}

/// `text` written to stay inside a LaTeX `%` comment: one line.
///
/// ```
/// use kinodyn_sym::print::latex_comment;
/// assert_eq!(latex_comment("m\r\n\\input{x}"), "m<U+000D><U+000A>\\input{x}");
/// ```
pub fn latex_comment(text: &str) -> String {
    visible(text)
}

/// `text` written to stay inside a C `/* … */` comment placed between spaces or
/// punctuation: one line, no `*/`, no `/*`, no trigraph, no final backslash.
///
/// ```
/// use kinodyn_sym::print::c_comment;
/// assert_eq!(c_comment("x */ int f(void); /*"), "x * / int f(void); / *");
/// assert_eq!(c_comment("a ??/"), "a ?<U+003F>/");
/// ```
pub fn c_comment(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        let last = out.chars().next_back();
        match c {
            _ if is_hidden(c) => push_code_point(&mut out, c),
            '/' if last == Some('*') => out.push_str(" /"),
            '*' if last == Some('/') => out.push_str(" *"),
            '?' if last == Some('?') => push_code_point(&mut out, c),
            _ => out.push(c),
        }
    }
    if out.ends_with('\\') {
        out.pop();
        push_code_point(&mut out, '\\');
    }
    out
}

/// `text` set inside `\mathrm{…}` in math mode, where the sym printer writes a
/// name that is not an identifier: each character that TeX reads as a command
/// (`\ { } $ & # ^ _ % ~`) written as the math command that prints it, and the
/// hidden characters as `<U+XXXX>`.
///
/// ```
/// use kinodyn_sym::print::latex_mathrm;
/// assert_eq!(latex_mathrm("a_b%}"), r"a\_b\%\}");
/// assert_eq!(latex_mathrm("x\\y^2"), r"x\backslash{}y\hat{}2");
/// ```
pub fn latex_mathrm(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\\' => out.push_str(r"\backslash{}"),
            '{' | '}' | '$' | '&' | '#' | '_' | '%' => {
                out.push('\\');
                out.push(c);
            }
            '^' => out.push_str(r"\hat{}"),
            '~' => out.push_str(r"\sim{}"),
            _ if is_hidden(c) => push_code_point(&mut out, c),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every line terminator a lexer or an editor knows.
    const BREAKS: [char; 8] = [
        '\n', '\r', '\u{0B}', '\u{0C}', '\u{85}', '\u{2028}', '\u{2029}', '\0',
    ];

    #[test]
    fn no_escaper_lets_a_line_break_through() {
        for b in BREAKS {
            let text = format!("a{b}b{b}");
            for escaped in [
                rust_comment(&text),
                c_comment(&text),
                latex_comment(&text),
                latex_mathrm(&text),
            ] {
                assert!(!escaped.contains(b), "{escaped:?}");
                assert_eq!(escaped.lines().count(), 1, "{escaped:?}");
                assert!(escaped.contains(&format!("<U+{:04X}>", u32::from(b))));
            }
        }
    }

    #[test]
    fn c_comment_cannot_be_closed_or_reopened_by_any_text() {
        for text in ["*/", "/*", "*/*/", "/*/", "**//", "a*\\", "*?\u{0}?/"] {
            let escaped = c_comment(text);
            assert!(!escaped.contains("*/"), "{text:?}: {escaped:?}");
            assert!(!escaped.contains("/*"), "{text:?}: {escaped:?}");
            assert!(!escaped.contains("??"), "{text:?}: {escaped:?}");
            assert!(!escaped.ends_with('\\'), "{text:?}: {escaped:?}");
        }
        assert_eq!(c_comment("x */ y"), "x * / y");
        assert_eq!(c_comment("???"), "?<U+003F>?");
    }

    #[test]
    fn bidirectional_overrides_and_invisible_characters_become_visible() {
        let text = "a\u{202E}b\u{2066}c\u{200B}d\u{FEFF}";
        assert_eq!(rust_comment(text), "a<U+202E>b<U+2066>c<U+200B>d<U+FEFF>");
    }

    #[test]
    fn printable_text_is_kept() {
        let text = "Zweiarm-Roboter (planar, Ø 2 m) — «q₁» `x` 'y' \"z\"";
        assert_eq!(rust_comment(text), text);
        assert_eq!(c_comment(text), text);
        assert_eq!(latex_comment(text), text);
    }

    #[test]
    fn latex_mathrm_escapes_every_special_character() {
        assert_eq!(
            latex_mathrm(r"\{}$&#^_%~"),
            r"\backslash{}\{\}\$\&\#\hat{}\_\%\sim{}"
        );
    }
}

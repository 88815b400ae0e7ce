//! A report as text for a person: a header naming the model, its state and inputs,
//! then each entry as `NAME =` and its value laid out in bracketed rows with aligned
//! columns (expressions left-aligned, numbers right-aligned).

use super::{Element, Report};
use std::fmt::Write;

/// The report as text, ending in a newline.
pub fn text<T: Element>(r: &Report<T>) -> String {
    let mut s = String::new();
    let list = |xs: &[String]| {
        if xs.is_empty() {
            "(none)".to_string()
        } else {
            xs.join(", ")
        }
    };
    let _ = writeln!(s, "model:  {} ({})", r.model, r.kind);
    let _ = writeln!(s, "state:  {}", list(&r.state));
    let _ = writeln!(s, "inputs: {}", list(&r.inputs));
    for n in &r.notes {
        let _ = writeln!(s, "{n}");
    }
    for e in r.entries() {
        s.push('\n');
        let rows = e.value.rows();
        if rows.first().is_none_or(Vec::is_empty) {
            let _ = writeln!(s, "{} = ({}, empty)", e.key.title(r.kind), e.value.shape());
            continue;
        }
        let _ = writeln!(s, "{} =", e.key.title(r.kind));
        s.push_str(&grid(&rows, T::RIGHT_ALIGNED));
    }
    s
}

/// Rows of elements as `  [ a  b ]` lines, each column as wide as its widest entry.
fn grid<T: Element>(rows: &[Vec<&T>], right: bool) -> String {
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|r| r.iter().map(|x| x.text()).collect())
        .collect();
    let cols = cells.iter().map(Vec::len).max().unwrap_or(0);
    let width: Vec<usize> = (0..cols)
        .map(|j| {
            cells
                .iter()
                .filter_map(|r| r.get(j))
                .map(|c| c.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut s = String::new();
    for r in &cells {
        let padded: Vec<String> = (0..cols)
            .map(|j| {
                let c = r.get(j).map_or("", String::as_str);
                pad(c, width[j], right)
            })
            .collect();
        let _ = writeln!(s, "  [ {} ]", padded.join("  "));
    }
    s
}

/// `c` padded with spaces to `width` characters, on the left when `right`. Padding is
/// written out rather than passed as a format width, which the formatter limits to
/// 65,535: a cell may be any length.
fn pad(c: &str, width: usize, right: bool) -> String {
    let fill = " ".repeat(width.saturating_sub(c.chars().count()));
    if right {
        fill + c
    } else {
        let mut s = String::with_capacity(c.len() + fill.len());
        s.push_str(c);
        s.push_str(&fill);
        s
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Entry, Key, Value};
    use super::*;

    #[test]
    fn columns_are_aligned() {
        let mut r = Report::new("m", "kinematic", vec!["x".into()], vec![]);
        r.insert(Entry {
            key: Key::Kinematics,
            value: Value::Matrix(vec![vec![1.5, -20.0], vec![100.0, 0.25]]),
        });
        r.insert(Entry {
            key: Key::InputMatrix,
            value: Value::Matrix(vec![vec![], vec![]]),
        });
        let t = text(&r);
        assert!(t.contains("inputs: (none)"), "{t}");
        assert!(t.contains("B(q) = (2 x 0, empty)"), "{t}");
        assert!(t.contains("  [ 1.5   -20 ]\n  [ 100  0.25 ]\n"), "{t}");
    }

    #[test]
    fn a_cell_wider_than_the_formatter_width_limit_is_laid_out() {
        // Format widths are limited to u16::MAX; a 70,000-character cell once panicked.
        let long = kinodyn_sym::Expr::symbol(kinodyn_sym::Symbol::new(&"x".repeat(70_000)));
        let (ab, y) = (
            kinodyn_sym::Expr::symbol(kinodyn_sym::Symbol::new("ab")),
            kinodyn_sym::Expr::symbol(kinodyn_sym::Symbol::new("y")),
        );
        let g = grid(&[vec![&long, &ab], vec![&y, &long]], false);
        let lines: Vec<&str> = g.lines().collect();
        assert_eq!(lines.len(), 2);
        // Both columns are 70,000 wide: the rows are as long as each other.
        assert_eq!(lines[0].chars().count(), lines[1].chars().count());
        assert_eq!(lines[0].chars().count(), 4 + 70_000 + 2 + 70_000 + 2);
        assert!(lines[1].starts_with(&format!("  [ y{}  x", " ".repeat(69_999))));
        assert_eq!(pad("ab", 5, true), "   ab");
        assert_eq!(pad("ab", 5, false), "ab   ");
        assert_eq!(pad("abcdef", 3, true), "abcdef");
    }
}

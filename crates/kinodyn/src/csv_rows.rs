//! The records of a CSV text (RFC 4180, read by the `csv` crate), each with the
//! 1-based line it starts on, for the readers of tables and trajectories.
//!
//! Fields are trimmed of surrounding whitespace and may be quoted (`"a,b"`); CR LF,
//! LF and CR end lines alike; a leading byte-order mark, empty lines and lines of
//! whitespace alone are not records. Records may differ in length: the readers
//! check the lengths against their header themselves, to name the line.

use csv::{ReaderBuilder, StringRecord, Trim};

/// A CSV text that cannot be read as records: the 1-based line and field where
/// the `csv` crate stopped, and its reason.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct RecordError {
    /// Line of the text (1-based).
    pub line: usize,
    /// Field (1-based) on that line.
    pub field: usize,
    /// What is wrong.
    pub message: String,
}

/// The records of `text` in order, each with the line it starts on (1-based, every
/// line counted, comments and empty lines too). With `comments`, a line whose first
/// byte is `#` is skipped.
///
/// The line is counted from the byte offset of the record's [`csv::Position`]:
/// that position is where the reader stood when it began the record, before the
/// empty lines and comments it skipped (its `line` counts neither comments nor a
/// CR LF's second byte), so the skipped lines are stepped over here as the reader
/// skipped them.
pub(crate) fn records(
    text: &str,
    comments: bool,
) -> impl Iterator<Item = Result<(usize, StringRecord), RecordError>> + '_ {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let reader = ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(Trim::All)
        .comment(comments.then_some(b'#'))
        .from_reader(text.as_bytes());
    let mut lines = Lines {
        text: text.as_bytes(),
        comments,
        byte: 0,
        line: 1,
    };
    reader.into_records().filter_map(move |r| match r {
        Ok(rec) if rec.iter().all(str::is_empty) => None,
        Ok(rec) => {
            let line = lines.of(rec.position());
            Some(Ok((line, rec)))
        }
        Err(e) => Some(Err(RecordError {
            line: lines.of(e.position()),
            field: 1,
            message: e.to_string(),
        })),
    })
}

/// The lines of the text up to a byte, counted incrementally (the records come in
/// order).
struct Lines<'a> {
    text: &'a [u8],
    comments: bool,
    /// A byte offset already counted, and the 1-based line it is on.
    byte: usize,
    line: usize,
}

impl Lines<'_> {
    /// The line of the record the reader began at `pos`: past the line ends and
    /// (with comments) the comment lines from there, as the reader skips them.
    fn of(&mut self, pos: Option<&csv::Position>) -> usize {
        let Some(pos) = pos else {
            return self.line;
        };
        let mut start =
            usize::try_from(pos.byte()).map_or(self.text.len(), |b| b.min(self.text.len()));
        loop {
            match self.text.get(start) {
                Some(b'\r' | b'\n') => start += 1,
                Some(b'#') if self.comments && self.at_line_start(start) => {
                    start += self.text[start..]
                        .iter()
                        .position(|&b| b == b'\n')
                        .map_or(self.text.len() - start, |i| i + 1);
                }
                _ => break,
            }
        }
        if start >= self.byte {
            self.line += self.text[self.byte..start]
                .iter()
                .filter(|&&b| b == b'\n')
                .count();
            self.byte = start;
        }
        self.line
    }

    fn at_line_start(&self, at: usize) -> bool {
        at == 0 || matches!(self.text[at - 1], b'\n' | b'\r')
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(text: &str, comments: bool) -> Vec<(usize, Vec<String>)> {
        records(text, comments)
            .map(|r| {
                let (line, rec) = r.unwrap();
                (line, rec.iter().map(String::from).collect())
            })
            .collect()
    }

    #[test]
    fn records_carry_the_line_they_start_on() {
        // line 1 a comment, 3 empty, 4 blanks alone, 5 and 6 CR LF, a quoted field
        // over lines 7-8
        let text = "# c\nt, u\n\n   \n0, 1\r\n1,2\r\n\"2\n\",3\n3 ,\"4\"\n";
        let got = lines(text, true);
        let want: Vec<(usize, Vec<String>)> = vec![
            (2, vec!["t".into(), "u".into()]),
            (5, vec!["0".into(), "1".into()]),
            (6, vec!["1".into(), "2".into()]),
            (7, vec!["2".into(), "3".into()]),
            (9, vec!["3".into(), "4".into()]),
        ];
        assert_eq!(got, want);
        // without comments the `#` line is a record of its own
        assert_eq!(lines("# c\nt\n", false)[0], (1, vec!["# c".to_string()]));
        // a byte-order mark is not part of the first name
        assert_eq!(lines("\u{feff}t,x\n", false)[0].1, ["t", "x"]);
        // comments and CR LF ends in a row, a comment at the end, no last line end
        let got = lines("#a\r\n#b\r\n\r\nt\r\n#c\n\n1\n#d", true);
        assert_eq!(got, [(4, vec!["t".into()]), (7, vec!["1".into()])]);
        // a quote inside a field is not a quoted field: kept as written
        assert_eq!(lines("a \"b\"\n", false)[0].1, ["a \"b\""]);
    }
}

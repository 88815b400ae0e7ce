//! Tabulated inputs: samples (tᵢ, uᵢ) read from CSV, interpolated in t.

use super::side::Side;

/// How a [`Table`] fills in between its times.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// u(t) = uᵢ + (t − tᵢ)/(tᵢ₊₁ − tᵢ) · (uᵢ₊₁ − uᵢ) for tᵢ ≤ t ≤ tᵢ₊₁.
    Linear,
    /// Zero-order hold: u(t) = uᵢ for tᵢ ≤ t < tᵢ₊₁ (what a sampled controller
    /// applies).
    ZeroOrderHold,
}

/// A bad input table: the message names the 1-based line and column.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{line}:{column}: {message}")]
pub struct TableError {
    /// Line of the CSV text (1-based).
    pub line: usize,
    /// Column (1-based field number) of the CSV text.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

/// Samples u(tᵢ) = uᵢ at strictly increasing times, m values each.
///
/// Outside [t₀, t_last] the end values are held.
///
/// ```
/// use kinodyn::sim::{Input, Interpolation, Table};
/// let tab = Table::from_csv("t,v\n0,0\n1,2\n", Interpolation::Linear).unwrap();
/// assert_eq!(tab.names(), ["v"]);
/// let mut u = Input::Table(tab);
/// let mut out = [0.0];
/// u.eval(0.25, &[], &mut out);
/// assert_eq!(out, [0.5]);
/// u.eval(5.0, &[], &mut out);
/// assert_eq!(out, [2.0]);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    names: Vec<String>,
    times: Vec<f64>,
    /// Row i holds uᵢ.
    values: Vec<Vec<f64>>,
    interpolation: Interpolation,
}

fn err(line: usize, column: usize, message: impl Into<String>) -> TableError {
    TableError {
        line,
        column,
        message: message.into(),
    }
}

impl Table {
    /// The table of `times` (strictly increasing, finite) and rows of values (m
    /// each), with input names.
    ///
    /// Fails if the table is empty, a time is not finite, the times do not
    /// increase, or a row has the wrong length (line = row number, 1-based).
    pub fn new(
        names: Vec<String>,
        times: Vec<f64>,
        values: Vec<Vec<f64>>,
        interpolation: Interpolation,
    ) -> Result<Self, TableError> {
        if times.is_empty() {
            return Err(err(0, 0, "the table has no rows"));
        }
        if times.len() != values.len() {
            return Err(err(0, 0, "as many rows of values as times are needed"));
        }
        for (i, row) in values.iter().enumerate() {
            if row.len() != names.len() {
                return Err(err(i + 1, 0, format!("expected {} values", names.len())));
            }
        }
        if let Some(i) = times.iter().position(|t| !t.is_finite()) {
            return Err(err(i + 1, 1, "times must be finite"));
        }
        for (i, w) in times.windows(2).enumerate() {
            if w[1] <= w[0] {
                return Err(err(i + 2, 1, "times must increase strictly"));
            }
        }
        Ok(Table {
            names,
            times,
            values,
            interpolation,
        })
    }

    /// The table of a CSV text (read by the `csv` crate): a header `t,NAME,...`
    /// and then rows of numbers, fields trimmed of whitespace and possibly quoted.
    /// Empty lines, lines whose first byte is `#`, a leading byte-order mark and
    /// CR LF line ends are skipped.
    ///
    /// Fails with the line and column of the first bad field.
    pub fn from_csv(text: &str, interpolation: Interpolation) -> Result<Self, TableError> {
        let mut records = crate::csv_rows::records(text, true)
            .map(|r| r.map_err(|e| err(e.line, e.field, e.message)));
        let (hline, header) = records
            .next()
            .transpose()?
            .ok_or_else(|| err(1, 1, "empty table"))?;
        if &header[0] != "t" {
            return Err(err(hline, 1, "the first column must be `t`"));
        }
        let names: Vec<String> = header.iter().skip(1).map(String::from).collect();
        let mut times = Vec::new();
        let mut values = Vec::new();
        let mut last_t = f64::NEG_INFINITY;
        for record in records {
            let (ln, fields) = record?;
            if fields.len() != header.len() {
                return Err(err(
                    ln,
                    fields.len().min(header.len()) + 1,
                    format!("expected {} fields, found {}", header.len(), fields.len()),
                ));
            }
            let mut row = Vec::with_capacity(names.len());
            for (c, f) in fields.iter().enumerate() {
                let v: f64 = f
                    .parse()
                    .ok()
                    .filter(|v: &f64| v.is_finite())
                    .ok_or_else(|| err(ln, c + 1, format!("`{f}` is not a finite number")))?;
                row.push(v);
            }
            let t = row.remove(0);
            if t <= last_t {
                return Err(err(ln, 1, "times must increase strictly"));
            }
            last_t = t;
            times.push(t);
            values.push(row);
        }
        if times.is_empty() {
            return Err(err(hline, 1, "the table has no rows"));
        }
        Ok(Table {
            names,
            times,
            values,
            interpolation,
        })
    }

    /// m, the number of values per row.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether m = 0.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The input names of the header.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The sample times tᵢ.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    pub(super) fn eval(&self, t: f64, u: &mut [f64], side: Side) {
        let n = self.times.len();
        // k = number of sample times ≤ t (Right) or < t (Left)
        let k = match side {
            Side::Right => self.times.partition_point(|&s| s <= t),
            Side::Left => self.times.partition_point(|&s| s < t),
        };
        if k == 0 {
            u.copy_from_slice(&self.values[0]);
            return;
        }
        if k == n {
            u.copy_from_slice(&self.values[n - 1]);
            return;
        }
        let i = k - 1;
        match self.interpolation {
            Interpolation::ZeroOrderHold => u.copy_from_slice(&self.values[i]),
            Interpolation::Linear => {
                let s = (t - self.times[i]) / (self.times[i + 1] - self.times[i]);
                for (j, uj) in u.iter_mut().enumerate() {
                    let (a, b) = (self.values[i][j], self.values[i + 1][j]);
                    *uj = a + s * (b - a);
                }
            }
        }
    }
}

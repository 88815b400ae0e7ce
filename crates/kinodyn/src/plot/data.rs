//! The data of a picture: named columns of samples, from a [`Trajectory`] or from
//! the CSV text the trajectory writer produces.

use super::labels::guess_unit;
use crate::sim::Trajectory;

/// Named columns of equal length (one value per sample), each with an optional
/// unit.
///
/// ```
/// use kinodyn::plot::Data;
/// let d = Data::from_csv("t,x\n0,1\n0.5,2\n").unwrap();
/// assert_eq!(d.column("x"), Some(&[1.0, 2.0][..]));
/// assert_eq!(d.unit("t"), Some("s"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Data {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
    units: Vec<Option<String>>,
}

/// A CSV text that is not a trajectory: where (1-based line and column, the column
/// counted in fields) and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("line {line}, field {field}: {message}")]
pub struct CsvError {
    /// The line (1-based).
    pub line: usize,
    /// The field (1-based) on that line.
    pub field: usize,
    /// What is wrong.
    pub message: String,
}

impl Data {
    /// Columns with their names; units from the naming conventions
    /// ([`guess_unit`](super::labels::guess_unit)).
    ///
    /// # Panics
    /// If the numbers of names and columns differ, or the columns differ in length
    /// (programmer misuse).
    pub fn new(names: Vec<String>, columns: Vec<Vec<f64>>) -> Data {
        assert_eq!(names.len(), columns.len(), "one name per column");
        if let Some(first) = columns.first() {
            assert!(
                columns.iter().all(|c| c.len() == first.len()),
                "columns of equal length"
            );
        }
        let units = names.iter().map(|n| guess_unit(n)).collect();
        Data {
            names,
            columns,
            units,
        }
    }

    /// The columns of [`Trajectory::to_csv`]: `t`, the states, the inputs, then
    /// `energy` and `constraint_residual` where present.
    ///
    /// # Panics
    /// If the numbers of names differ from n or m (programmer misuse).
    pub fn from_trajectory<S: AsRef<str>, T: AsRef<str>>(
        traj: &Trajectory,
        states: &[S],
        inputs: &[T],
    ) -> Data {
        let mut names = vec!["t".to_string()];
        let mut columns = vec![traj.t.clone()];
        for (i, s) in states.iter().enumerate() {
            names.push(s.as_ref().to_string());
            columns.push(traj.x.iter().map(|x| x[i]).collect());
        }
        for (i, s) in inputs.iter().enumerate() {
            names.push(s.as_ref().to_string());
            columns.push(traj.u.iter().map(|u| u[i]).collect());
        }
        if let Some(e) = &traj.energy {
            names.push("energy".into());
            columns.push(e.clone());
        }
        if let Some(r) = &traj.constraint_residual {
            names.push("constraint_residual".into());
            columns.push(r.clone());
        }
        Data::new(names, columns)
    }

    /// The columns of a CSV text (read by the `csv` crate): a header row of names,
    /// then rows of numbers (Rust's float syntax), fields trimmed of whitespace and
    /// possibly quoted. Empty lines, a leading byte-order mark and CR LF line ends
    /// are skipped.
    ///
    /// Fails on an empty text, an empty or repeated name, a row with another number
    /// of fields than the header, or a field that is not a finite number: a
    /// trajectory file with `NaN` or `inf` is refused where the value stands
    /// (`Data::new` takes such values, and the pictures break their curves there).
    pub fn from_csv(text: &str) -> Result<Data, CsvError> {
        let mut records = crate::csv_rows::records(text, false).map(|r| {
            r.map_err(|e| CsvError {
                line: e.line,
                field: e.field,
                message: e.message,
            })
        });
        let Some((hline, header)) = records.next().transpose()? else {
            return Err(CsvError {
                line: 1,
                field: 1,
                message: "empty file: expected a header row of column names".into(),
            });
        };
        let names: Vec<String> = header.iter().map(String::from).collect();
        for (i, n) in names.iter().enumerate() {
            let bad = |message: String| CsvError {
                line: hline,
                field: i + 1,
                message,
            };
            if n.is_empty() {
                return Err(bad("empty column name".into()));
            }
            if n.parse::<f64>().is_ok() {
                return Err(bad(format!(
                    "`{n}` is a number; the first row must name the columns"
                )));
            }
            if names[..i].contains(n) {
                return Err(bad(format!("column `{n}` named twice")));
            }
        }
        let mut columns = vec![Vec::new(); names.len()];
        for record in records {
            let (line, fields) = record?;
            if fields.len() != names.len() {
                return Err(CsvError {
                    line,
                    field: fields.len().min(names.len()) + 1,
                    message: format!("{} fields, the header has {}", fields.len(), names.len()),
                });
            }
            for (i, f) in fields.iter().enumerate() {
                let v: f64 = f.parse().map_err(|_| CsvError {
                    line,
                    field: i + 1,
                    message: format!("`{f}` is not a number (column `{}`)", names[i]),
                })?;
                if !v.is_finite() {
                    return Err(CsvError {
                        line,
                        field: i + 1,
                        message: format!(
                            "`{f}` is not a finite number (column `{}`); no point can be drawn \
                             for it",
                            names[i]
                        ),
                    });
                }
                columns[i].push(v);
            }
        }
        Ok(Data::new(names, columns))
    }

    /// This data with the unit of column `name` set (`""` for none).
    pub fn with_unit(mut self, name: &str, unit: &str) -> Data {
        if let Some(i) = self.index(name) {
            self.units[i] = (!unit.is_empty()).then(|| unit.to_string());
        }
        self
    }

    /// The column names, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The number of samples (rows).
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column's position.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The column's values.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.index(name).map(|i| self.columns[i].as_slice())
    }

    /// The column's unit.
    pub fn unit(&self, name: &str) -> Option<&str> {
        self.index(name).and_then(|i| self.units[i].as_deref())
    }

    /// The axis title of a column: `θ (rad)`, or the name alone.
    pub fn title(&self, name: &str) -> String {
        super::labels::axis_title(name, self.unit(name))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_errors_name_line_and_field() {
        let e = Data::from_csv("t,x\n0,1\n0.5,abc\n").unwrap_err();
        assert_eq!((e.line, e.field), (3, 2));
        let e = Data::from_csv("t,x\n0,1,2\n").unwrap_err();
        assert_eq!(e.line, 2);
        let e = Data::from_csv("t,t\n").unwrap_err();
        assert_eq!((e.line, e.field), (1, 2));
        assert!(Data::from_csv("\n\n").is_err());
        assert!(Data::from_csv("0,1\n").is_err());
        // values that are not finite cannot be drawn: refused where they stand
        for bad in ["inf", "NaN", "-inf"] {
            let e = Data::from_csv(&format!("t,x\n0,1\n0.5,{bad}\n")).unwrap_err();
            assert_eq!((e.line, e.field), (3, 2), "{bad}");
            assert!(e.message.contains("column `x`"), "{}", e.message);
        }
        // a byte-order mark and CRLF line ends (as spreadsheets save) are not data
        let d = Data::from_csv("\u{feff}t,x\r\n0,1\r\n0.5,2\r\n").unwrap();
        assert_eq!(d.column("t").unwrap(), [0.0, 0.5]);
        assert_eq!(d.column("x").unwrap(), [1.0, 2.0]);
        // quoted fields are read as CSV reads them, and lines are those of the
        // text: the empty line 2 counts
        let d = Data::from_csv("\"t\", x\n\n0,\"1\"\n").unwrap();
        assert_eq!(d.names(), ["t", "x"]);
        assert_eq!(d.column("x").unwrap(), [1.0]);
        let e = Data::from_csv("t,x\n\n0,1\n\"0.5\",oops\n").unwrap_err();
        assert_eq!((e.line, e.field), (4, 2));
    }

    #[test]
    fn csv_reads_what_the_trajectory_writer_writes() {
        use crate::sim::{FnSystem, Input, Method, Options, simulate};
        let sys = FnSystem::new(1, 1, |_t, _x: &[f64], u: &[f64], dx: &mut [f64]| {
            dx[0] = u[0];
        });
        let opts = Options::new(0.0, 1.0, Method::Rk4 { dt: 0.25 });
        let traj = simulate(&sys, &mut Input::constant(&[2.0]), &[1.0], &opts).unwrap();
        let d = Data::from_csv(&traj.to_csv(&["x"], &["v"])).unwrap();
        assert_eq!(d, Data::from_trajectory(&traj, &["x"], &["v"]));
        assert_eq!(d.column("x").unwrap(), &[1.0, 1.5, 2.0, 2.5, 3.0]);
        assert_eq!(d.title("v"), "v (m/s)");
    }
}

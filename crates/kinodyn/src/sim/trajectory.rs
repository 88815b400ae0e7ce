//! The result of a simulation: sampled states, inputs and diagnostics, and how
//! the run ended.

use super::samples::Samples;
use crate::shortest::shortest;
use serde::Serialize;
use std::io::{self, Write};

/// How a simulation ended (the `status` of the JSON output).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The final time was reached.
    Finished,
    /// The event function crossed zero; the last sample is at the located time.
    Event,
    /// The adaptive step fell below 10⁻¹⁴·max(|t|, |t_f − t₀|) (a finite-time
    /// blow-up or a discontinuity the method cannot step over).
    StepUnderflow,
    /// A state, the right-hand side, or a recorded value (the input, the energy,
    /// the constraint residual) became NaN or infinite; the last sample is the
    /// last one whose values are all finite.
    NonFinite,
    /// The system reported a singular mass matrix.
    SingularMassMatrix,
    /// The run took the most steps (accepted and rejected) its
    /// [`Budget`](super::Budget) allows before reaching t_f; the last sample is
    /// the state reached.
    StepBudget,
    /// The run recorded the most samples its [`Budget`](super::Budget) allows
    /// before reaching t_f; the last sample is the last one within the budget.
    SampleBudget,
}

impl Status {
    /// The status as the JSON and CLI spell it (`"finished"`, `"step_underflow"`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Finished => "finished",
            Status::Event => "event",
            Status::StepUnderflow => "step_underflow",
            Status::NonFinite => "non_finite",
            Status::SingularMassMatrix => "singular_mass_matrix",
            Status::StepBudget => "step_budget",
            Status::SampleBudget => "sample_budget",
        }
    }

    /// Whether the run ended normally (`finished` or `event`); the command line
    /// exits non-zero otherwise.
    pub fn is_success(self) -> bool {
        matches!(self, Status::Finished | Status::Event)
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Work counters of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Stats {
    /// Evaluations of the right-hand side f(t, x, u).
    pub rhs_evaluations: usize,
    /// Steps accepted.
    pub accepted_steps: usize,
    /// Steps rejected by the error control (or for non-finite stages).
    pub rejected_steps: usize,
}

/// A sampled trajectory: at each output time tₖ the state x(tₖ) (n values), the
/// input u(tₖ, x(tₖ)) (m values) and the diagnostics where the system has them.
///
/// The last sample is the last state reached: t_f when `finished`, the event
/// time for `event`, and the last accepted step for the failure statuses.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Trajectory {
    /// Output times (s).
    pub t: Vec<f64>,
    /// States, one row of n per output time.
    pub x: Samples,
    /// Inputs, one row of m per output time.
    pub u: Samples,
    /// Energy E(x(tₖ)) (J) where the system defines it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy: Option<Vec<f64>>,
    /// Constraint residual at x(tₖ) where the system defines it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub constraint_residual: Option<Vec<f64>>,
    /// How the run ended.
    pub status: Status,
    /// Work counters.
    pub stats: Stats,
}

impl Trajectory {
    /// An empty trajectory (no samples, status `finished`, zero work counters)
    /// with the `energy` and `constraint_residual` columns present where asked.
    ///
    /// For an integrator loop of one's own: push each sample (tₖ, xₖ, uₖ and the
    /// diagnostics) into the public fields, set `status` and `stats`, and write
    /// the result with [`to_csv`](Trajectory::to_csv) or
    /// [`to_json`](Trajectory::to_json) in the format `kinodyn simulate` writes.
    ///
    /// ```
    /// use kinodyn::sim::{Status, Trajectory};
    /// // explicit Euler for ẋ = −x, x(0) = 1, h = 0.5: xₖ = 0.5ᵏ, E = x²/2 recorded
    /// let mut traj = Trajectory::empty(true, false);
    /// let (h, mut x) = (0.5, 1.0f64);
    /// for k in 0..3 {
    ///     traj.t.push(k as f64 * h);
    ///     traj.x.push(&[x]);
    ///     traj.u.push(&[]);
    ///     traj.energy.as_mut().unwrap().push(x * x / 2.0);
    ///     x += h * -x;
    /// }
    /// traj.stats.accepted_steps = 2;
    /// assert_eq!(traj.status, Status::Finished);
    /// let csv = traj.to_csv(&["x"], &[] as &[&str]);
    /// assert_eq!(csv, "t,x,energy\n0,1,0.5\n0.5,0.5,0.125\n1,0.25,0.03125\n");
    /// ```
    pub fn empty(energy: bool, residual: bool) -> Self {
        Trajectory {
            t: Vec::new(),
            x: Samples::new(),
            u: Samples::new(),
            energy: energy.then(Vec::new),
            constraint_residual: residual.then(Vec::new),
            status: Status::Finished,
            stats: Stats::default(),
        }
    }

    /// Reserves room for `rows` more samples of n states and m inputs.
    pub fn reserve(&mut self, rows: usize, n: usize, m: usize) {
        self.t.reserve(rows);
        self.x.reserve(rows, n);
        self.u.reserve(rows, m);
        for d in [&mut self.energy, &mut self.constraint_residual]
            .into_iter()
            .flatten()
        {
            d.reserve(rows);
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The last sample (t, x), if any.
    pub fn last(&self) -> Option<(f64, &[f64])> {
        Some((*self.t.last()?, self.x.last()?))
    }

    /// The CSV text (written by the `csv` crate): a header
    /// `t,STATE...,INPUT...[,energy][,constraint_residual]` and one row per sample,
    /// each number in the shortest decimal form that reads back to the same f64
    /// (Ryū, by the `ryu` crate; `1` for 1.0, `1e300`, and `NaN`, `inf`, `-inf`)
    /// ([`write_csv`](Trajectory::write_csv) into a string).
    ///
    /// # Panics
    /// If the numbers of names differ from n or m, or the columns (`t`, `x`,
    /// `u` and the diagnostics present) have different lengths (programmer
    /// misuse).
    pub fn to_csv<S: AsRef<str>, T: AsRef<str>>(&self, states: &[S], inputs: &[T]) -> String {
        let mut out = Vec::new();
        self.write_csv(&mut out, states, inputs)
            .expect("writing to memory does not fail");
        String::from_utf8(out).expect("the CSV text is UTF-8")
    }

    /// Writes the CSV text of [`to_csv`](Trajectory::to_csv) to `w` row by row,
    /// without building it in memory.
    ///
    /// # Errors
    /// The writer's.
    ///
    /// # Panics
    /// As [`to_csv`](Trajectory::to_csv).
    pub fn write_csv<W: Write + ?Sized, S: AsRef<str>, T: AsRef<str>>(
        &self,
        w: &mut W,
        states: &[S],
        inputs: &[T],
    ) -> io::Result<()> {
        let mut out = csv::Writer::from_writer(w);
        out.write_record(self.csv_names(states, inputs))?;
        self.write_records(&mut out, &[])?;
        out.flush()
    }

    /// The CSV header row (no line break): `t`, the state names, the input
    /// names, then `energy` and `constraint_residual` where recorded (a name
    /// quoted where CSV needs it, e.g. one holding a comma).
    ///
    /// # Panics
    /// If there are samples and the numbers of names differ from n or m
    /// (programmer misuse).
    pub fn csv_header<S: AsRef<str>, T: AsRef<str>>(&self, states: &[S], inputs: &[T]) -> String {
        let mut out = csv::Writer::from_writer(Vec::new());
        out.write_record(self.csv_names(states, inputs))
            .expect("writing to memory does not fail");
        let mut row = out.into_inner().expect("writing to memory does not fail");
        row.pop(); // the line break
        String::from_utf8(row).expect("the names are UTF-8")
    }

    /// The column names of the CSV header.
    fn csv_names<'a, S: AsRef<str>, T: AsRef<str>>(
        &self,
        states: &'a [S],
        inputs: &'a [T],
    ) -> Vec<&'a str> {
        if let (Some(x), Some(u)) = (self.x.first(), self.u.first()) {
            assert_eq!(x.len(), states.len(), "to_csv: state names");
            assert_eq!(u.len(), inputs.len(), "to_csv: input names");
        }
        let mut header = vec!["t"];
        header.extend(states.iter().map(AsRef::as_ref));
        header.extend(inputs.iter().map(AsRef::as_ref));
        if self.energy.is_some() {
            header.push("energy");
        }
        if self.constraint_residual.is_some() {
            header.push("constraint_residual");
        }
        header
    }

    /// Writes the CSV rows (no header), one row of numbers per sample, each
    /// preceded by the fields `leading` (none, or a batch's run number `["7"]`).
    ///
    /// # Errors
    /// The writer's.
    ///
    /// # Panics
    /// If the columns have different lengths (programmer misuse).
    pub fn write_csv_rows<W: Write + ?Sized>(&self, w: &mut W, leading: &[&str]) -> io::Result<()> {
        let mut out = csv::Writer::from_writer(w);
        self.write_records(&mut out, leading)?;
        out.flush()
    }

    /// The rows of [`write_csv_rows`](Trajectory::write_csv_rows) into a CSV
    /// writer.
    fn write_records<W: Write>(
        &self,
        out: &mut csv::Writer<W>,
        leading: &[&str],
    ) -> csv::Result<()> {
        let rows = self.t.len();
        assert!(
            self.x.len() == rows
                && self.u.len() == rows
                && self.energy.as_ref().is_none_or(|e| e.len() == rows)
                && self
                    .constraint_residual
                    .as_ref()
                    .is_none_or(|r| r.len() == rows),
            "to_csv: columns of equal length"
        );
        let mut number = ryu::Buffer::new();
        for k in 0..rows {
            for field in leading {
                out.write_field(field)?;
            }
            out.write_field(shortest(&mut number, self.t[k]))?;
            let diagnostics = [&self.energy, &self.constraint_residual];
            let values = self.x[k]
                .iter()
                .chain(&self.u[k])
                .chain(diagnostics.into_iter().flatten().map(|d| &d[k]));
            for &v in values {
                out.write_field(shortest(&mut number, v))?;
            }
            out.write_record(None::<&[u8]>)?;
        }
        Ok(())
    }

    /// The JSON text: keys `t`, `x`, `u`, `status`, `energy` and
    /// `constraint_residual` where present, and `stats`.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a trajectory serialises")
    }

    /// Writes the JSON text of [`to_json`](Trajectory::to_json) to `w` as it is
    /// produced, without building it in memory.
    ///
    /// # Errors
    /// The writer's.
    pub fn write_json<W: Write>(&self, w: W) -> io::Result<()> {
        serde_json::to_writer(w, self).map_err(io::Error::from)
    }
}

//! Rows of equal width stored one after another in one buffer: the states or
//! inputs of a trajectory, one row per output time.
//!
//! A trajectory of N samples of n states is one `Vec<f64>` of N·n values, so
//! recording a sample appends n values (amortised, no allocation per sample)
//! and row k is the slice `[k·n, (k+1)·n)`.

use serde::ser::{Serialize, SerializeSeq, Serializer};
use std::ops::Index;

/// Appends `row`, of W values, to `data`.
#[inline(always)]
fn extend_fixed<const W: usize>(data: &mut Vec<f64>, row: &[f64]) {
    let row: &[f64; W] = row.try_into().expect("a row of W values");
    data.extend_from_slice(row);
}

/// Rows of equal width (n states or m inputs per sample), contiguous.
///
/// Indexing gives a row as a slice, so `samples[k][i]` is component i of
/// sample k; iteration yields the rows in order. The width is fixed by the
/// first row pushed.
///
/// ```
/// use kinodyn::sim::Samples;
/// let mut x = Samples::new();
/// x.push(&[1.0, 2.0]);
/// x.push(&[3.0, 4.0]);
/// assert_eq!((x.len(), x.width()), (2, 2));
/// assert_eq!(x[1], [3.0, 4.0]);
/// assert_eq!(x.iter().map(|r| r[0]).sum::<f64>(), 4.0);
/// assert_eq!(x.as_flat(), [1.0, 2.0, 3.0, 4.0]);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Samples {
    width: usize,
    rows: usize,
    data: Vec<f64>,
}

impl Samples {
    /// No rows; the width is set by the first [`push`](Samples::push).
    pub fn new() -> Self {
        Samples::default()
    }

    /// No rows of `width` values, with room for `rows` rows.
    pub fn with_capacity(width: usize, rows: usize) -> Self {
        Samples {
            width,
            rows: 0,
            data: Vec::with_capacity(width.saturating_mul(rows)),
        }
    }

    /// Reserves room for `rows` more rows of `width` values.
    pub fn reserve(&mut self, rows: usize, width: usize) {
        self.data.reserve(rows.saturating_mul(width));
    }

    /// Appends a row.
    ///
    /// # Panics
    /// If rows are already present and `row` has a different width
    /// (programmer misuse).
    #[inline(always)]
    pub fn push(&mut self, row: &[f64]) {
        if self.rows == 0 {
            self.width = row.len();
        }
        assert_eq!(row.len(), self.width, "Samples::push: row width");
        // rows of up to 8 values (most trajectories') are copied as arrays of
        // their size, which compile to a few moves instead of a call to `memcpy`
        match row.len() {
            1 => self.data.push(row[0]),
            2 => extend_fixed::<2>(&mut self.data, row),
            3 => extend_fixed::<3>(&mut self.data, row),
            4 => extend_fixed::<4>(&mut self.data, row),
            5 => extend_fixed::<5>(&mut self.data, row),
            6 => extend_fixed::<6>(&mut self.data, row),
            7 => extend_fixed::<7>(&mut self.data, row),
            8 => extend_fixed::<8>(&mut self.data, row),
            _ => self.data.extend_from_slice(row),
        }
        self.rows += 1;
    }

    /// Appends the rows of `other` (of the same width, unless one is empty).
    ///
    /// # Panics
    /// If both have rows and their widths differ (programmer misuse).
    pub fn append(&mut self, other: &Samples) {
        if other.rows == 0 {
            return;
        }
        if self.rows == 0 {
            self.width = other.width;
        }
        assert_eq!(other.width, self.width, "Samples::append: row width");
        self.data.extend_from_slice(&other.data);
        self.rows += other.rows;
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// Values per row (n or m).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Row k, if k < len.
    pub fn get(&self, k: usize) -> Option<&[f64]> {
        (k < self.rows).then(|| &self.data[k * self.width..(k + 1) * self.width])
    }

    /// The first row.
    pub fn first(&self) -> Option<&[f64]> {
        self.get(0)
    }

    /// The last row.
    pub fn last(&self) -> Option<&[f64]> {
        self.rows.checked_sub(1).and_then(|k| self.get(k))
    }

    /// The rows in order.
    pub fn iter(&self) -> Rows<'_> {
        Rows {
            samples: self,
            front: 0,
            back: self.rows,
        }
    }

    /// All values, row after row (len·width of them).
    pub fn as_flat(&self) -> &[f64] {
        &self.data
    }

    /// Keeps the first `rows` rows.
    pub fn truncate(&mut self, rows: usize) {
        if rows < self.rows {
            self.rows = rows;
            self.data.truncate(rows * self.width);
        }
    }
}

impl Index<usize> for Samples {
    type Output = [f64];

    /// Row k.
    ///
    /// # Panics
    /// If k ≥ len.
    fn index(&self, k: usize) -> &[f64] {
        assert!(k < self.rows, "Samples: row {k} of {}", self.rows);
        &self.data[k * self.width..(k + 1) * self.width]
    }
}

/// The rows of [`Samples`], in order ([`Samples::iter`]).
#[derive(Clone, Debug)]
pub struct Rows<'a> {
    samples: &'a Samples,
    front: usize,
    back: usize,
}

impl<'a> Iterator for Rows<'a> {
    type Item = &'a [f64];

    fn next(&mut self) -> Option<&'a [f64]> {
        if self.front == self.back {
            return None;
        }
        self.front += 1;
        self.samples.get(self.front - 1)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.back - self.front;
        (left, Some(left))
    }
}

impl DoubleEndedIterator for Rows<'_> {
    fn next_back(&mut self) -> Option<Self::Item> {
        if self.front == self.back {
            return None;
        }
        self.back -= 1;
        self.samples.get(self.back)
    }
}

impl ExactSizeIterator for Rows<'_> {}

impl<'a> IntoIterator for &'a Samples {
    type Item = &'a [f64];
    type IntoIter = Rows<'a>;

    fn into_iter(self) -> Rows<'a> {
        self.iter()
    }
}

impl<R: AsRef<[f64]>> FromIterator<R> for Samples {
    fn from_iter<I: IntoIterator<Item = R>>(rows: I) -> Self {
        let mut s = Samples::new();
        for r in rows {
            s.push(r.as_ref());
        }
        s
    }
}

/// Serialised as a list of rows (`[[x₀…], [x₁…], …]`), the JSON of a trajectory.
impl Serialize for Samples {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut seq = serializer.serialize_seq(Some(self.rows))?;
        for row in self.iter() {
            seq.serialize_element(row)?;
        }
        seq.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_of_width_zero_are_counted() {
        let mut u = Samples::new();
        u.push(&[]);
        u.push(&[]);
        assert_eq!(u.len(), 2);
        assert_eq!(u.iter().count(), 2);
        assert_eq!(u[1], [] as [f64; 0]);
        assert_eq!(serde_json::to_string(&u).unwrap(), "[[],[]]");
    }

    #[test]
    fn json_is_a_list_of_rows_and_truncate_keeps_the_first() {
        let mut x: Samples = [[1.0, 2.0], [3.0, 4.5], [5.0, 6.0]].iter().collect();
        assert_eq!(
            serde_json::to_string(&x).unwrap(),
            "[[1.0,2.0],[3.0,4.5],[5.0,6.0]]"
        );
        x.truncate(2);
        assert_eq!(x.last(), Some(&[3.0, 4.5][..]));
        assert_eq!(x.get(2), None);
    }

    #[test]
    #[should_panic(expected = "row width")]
    fn a_row_of_another_width_is_refused() {
        let mut x = Samples::new();
        x.push(&[1.0]);
        x.push(&[1.0, 2.0]);
    }
}

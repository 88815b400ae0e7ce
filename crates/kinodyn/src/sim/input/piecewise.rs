//! Piecewise inputs: segments of given durations, each with its own input
//! evaluated in the segment's own time τ = t − (start of the segment).

use super::{Input, Side};

/// One segment: `input` is applied for `duration` seconds, at local time τ.
#[derive(Clone, Debug)]
pub struct Segment {
    /// Length of the segment (s), > 0.
    pub duration: f64,
    /// The input during the segment, evaluated at τ ∈ [0, duration).
    pub input: Input,
}

/// Segments one after another from a start time.
///
/// Segment k covers [sₖ, sₖ + durationₖ) with s₀ = `start`. Before `start` the first
/// segment applies (at τ < 0); past the end the last segment continues (τ beyond
/// its duration).
///
/// ```
/// use kinodyn::sim::{Input, Piecewise, Segment};
/// let p = Piecewise::new(0.0, vec![
///     Segment { duration: 1.0, input: Input::constant(&[1.0]) },
///     Segment { duration: 2.0, input: Input::closure(1, |tau, _x: &[f64], u: &mut [f64]| u[0] = tau) },
/// ]);
/// let mut u = Input::Piecewise(p);
/// let mut out = [0.0];
/// u.eval(0.5, &[], &mut out);
/// assert_eq!(out, [1.0]);
/// u.eval(2.5, &[], &mut out); // τ = 1.5 in the second segment
/// assert_eq!(out, [1.5]);
/// assert_eq!(u.breakpoints(0.0, 10.0), vec![1.0]);
/// ```
#[derive(Clone, Debug)]
pub struct Piecewise {
    start: f64,
    segments: Vec<Segment>,
    /// Start time of each segment.
    starts: Vec<f64>,
}

impl Piecewise {
    /// The segments in order, the first starting at `start` (s).
    ///
    /// # Panics
    /// If there are no segments, a duration is not positive and finite, or the
    /// segments have different numbers of values (programmer misuse: check user
    /// input before).
    pub fn new(start: f64, segments: Vec<Segment>) -> Self {
        assert!(!segments.is_empty(), "piecewise input without segments");
        let m = segments[0].input.len();
        let mut starts = Vec::with_capacity(segments.len());
        let mut s = start;
        for seg in &segments {
            assert!(
                seg.duration.is_finite() && seg.duration > 0.0,
                "segment duration must be positive, got {}",
                seg.duration
            );
            assert_eq!(seg.input.len(), m, "segments of different input counts");
            starts.push(s);
            s += seg.duration;
        }
        Piecewise {
            start,
            segments,
            starts,
        }
    }

    /// m, the number of values.
    pub fn len(&self) -> usize {
        self.segments[0].input.len()
    }

    /// Whether m = 0.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The time at which the first segment starts (s).
    pub fn start(&self) -> f64 {
        self.start
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The time at which the last segment ends (s).
    pub fn end(&self) -> f64 {
        self.starts[self.starts.len() - 1] + self.segments[self.segments.len() - 1].duration
    }

    /// Index of the segment at t: the k with sₖ ≤ t < sₖ₊₁ (Right) or
    /// sₖ < t ≤ sₖ₊₁ (Left).
    fn locate(&self, t: f64, side: Side) -> usize {
        let n = match side {
            Side::Right => self.starts.partition_point(|&s| s <= t),
            Side::Left => self.starts.partition_point(|&s| s < t),
        };
        n.saturating_sub(1)
    }

    pub(super) fn eval(&mut self, t: f64, x: &[f64], u: &mut [f64], side: Side) {
        let k = self.locate(t, side);
        let tau = t - self.starts[k];
        self.segments[k].input.eval_side(tau, x, u, side);
    }

    pub(super) fn breakpoints(&self, t0: f64, tf: f64) -> Vec<f64> {
        let mut b: Vec<f64> = self.starts[1..].to_vec();
        let last = self.segments.len() - 1;
        for (k, (seg, &s)) in self.segments.iter().zip(&self.starts).enumerate() {
            // the last segment continues past its duration
            let end = if k == last {
                f64::INFINITY
            } else {
                s + seg.duration
            };
            b.extend(
                seg.input
                    .breakpoints(t0 - s, tf - s)
                    .into_iter()
                    .map(|tau| tau + s)
                    .filter(|&t| t < end),
            );
        }
        b
    }
}

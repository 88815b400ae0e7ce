//! Plans: lists of segments, each a duration with the inputs held over it.
//!
//! This is the `segments` array of the `steer` output: a segment is
//! `{"inputs": [...], "duration": T}`, its inputs numbers held constant over the
//! segment or expression strings in the segment's own time `t` ∈ [0, T].

use serde::{Deserialize, Serialize};

/// The inputs of one segment, one entry per input of the kinematics (m entries).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum SegmentInputs {
    /// u(t) = u, constant over the segment.
    Constant(Vec<f64>),
    /// u(t) given by expressions in the segment's own time `t` (s), in the
    /// expression language of model files (`"0.5*sin(6.283185307179586*t)"`).
    Expressions(Vec<String>),
}

impl SegmentInputs {
    /// The number of inputs, m.
    pub fn len(&self) -> usize {
        match self {
            SegmentInputs::Constant(u) => u.len(),
            SegmentInputs::Expressions(u) => u.len(),
        }
    }

    /// True for a segment without inputs.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One segment of a plan: inputs held for `duration` seconds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// The inputs over the segment.
    pub inputs: SegmentInputs,
    /// How long the segment lasts, T ≥ 0 (s).
    pub duration: f64,
}

impl Segment {
    /// A segment of constant inputs u held for `duration` seconds.
    pub fn constant(inputs: Vec<f64>, duration: f64) -> Segment {
        Segment {
            inputs: SegmentInputs::Constant(inputs),
            duration,
        }
    }

    /// A segment of inputs given as expressions in its own time `t`.
    pub fn expressions(inputs: Vec<String>, duration: f64) -> Segment {
        Segment {
            inputs: SegmentInputs::Expressions(inputs),
            duration,
        }
    }
}

/// An open-loop plan: segments applied one after the other.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Plan {
    /// The segments, in the order they are applied.
    pub segments: Vec<Segment>,
}

impl Plan {
    /// The plan's duration, Σ Tᵢ (s).
    pub fn duration(&self) -> f64 {
        self.segments.iter().map(|s| s.duration).sum()
    }
}

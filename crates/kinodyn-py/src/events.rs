//! Terminal events of a run: the run ends where a condition g(t, x) crosses zero,
//! located by the library (`kinodyn::sim::Event`: Brent's method on the
//! integrator's dense output, to 1e-12 s), and its last sample is at the located
//! time, with the status `"event"`.
//!
//! The condition is one expression string of `t`, the state names and the
//! parameters (`"q"`, `"y - 0.5*t"`), compiled as an expression input is, or a
//! Python callable `g(t, x)` returning one number. `direction` says which
//! crossings count: `"rising"` (g from negative to zero or positive), `"falling"`,
//! or `"either"`. A zero of g at the start of the run is not an event, and a step in
//! which g touches zero without changing sign passes it.

use crate::inputs::{Raised, callable, fixed};
use crate::model::PyModel;
use kinodyn::sim::{Direction, Event, Input};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyString;
use std::sync::Mutex;

/// The event of a run as the caller gave it, from which each run (each thread of a
/// batch) makes its own [`Event`].
#[derive(Clone)]
pub struct Condition {
    /// g(t, x), an input of one value.
    g: Input,
    direction: Direction,
}

impl Condition {
    /// A new event of g = 0: its own copy of g (a compiled expression keeps a
    /// workspace, so that a copy per run is evaluated without a shared lock).
    pub fn event(&self) -> Event {
        let g = Mutex::new(self.g.clone());
        Event::new(
            move |t, x| {
                let mut value = [f64::NAN];
                if let Ok(mut g) = g.lock() {
                    g.eval(t, x, &mut value);
                }
                value[0]
            },
            self.direction,
        )
    }

    /// Whether g is a Python callable.
    pub fn is_callable(&self) -> bool {
        matches!(self.g, Input::Closure(..))
    }
}

/// The direction named `name`.
fn direction(name: &str) -> PyResult<Direction> {
    match name {
        "rising" => Ok(Direction::Rising),
        "falling" => Ok(Direction::Falling),
        "either" => Ok(Direction::Either),
        other => Err(PyValueError::new_err(format!(
            "event_direction {other:?}: the directions are \"rising\", \"falling\" and \"either\""
        ))),
    }
}

/// The condition of `events` (None: no event): one expression string or one
/// callable `g(t, x)`. Errors of a callable during the run go to `raised`.
pub fn condition(
    model: &PyModel,
    events: Option<&Bound<'_, PyAny>>,
    event_direction: &str,
    states: &[String],
    raised: &Raised,
) -> PyResult<Option<Condition>> {
    let direction = direction(event_direction)?;
    let Some(events) = events.filter(|e| !e.is_none()) else {
        return Ok(None);
    };
    let g = if events.is_callable() {
        callable(
            events.clone().unbind(),
            "g(t, x)",
            vec!["g".to_string()],
            raised.clone(),
        )
    } else if events.is_instance_of::<PyString>() {
        fixed(model, events, "events", states, &["g".to_string()])?
    } else {
        return Err(PyValueError::new_err(
            "events: expected the condition g(t, x) of one terminal event, as an expression \
             string of t, the states and the parameters, or a callable g(t, x) returning a \
             number",
        ));
    };
    Ok(Some(Condition { g, direction }))
}

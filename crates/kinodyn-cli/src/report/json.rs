//! A report as JSON: one object, each entry under its contract key; matrices are
//! arrays of rows, vectors arrays, expressions strings of the expression language.

use super::{Element, Report, Value};
use serde_json::{Map, Value as Json};

/// The entries as a JSON object in key order; with `header`, `kind`, `state` and
/// `inputs` (lists of names) come first.
pub fn json<T: Element>(r: &Report<T>, header: bool) -> Json {
    let mut obj = Map::new();
    if header {
        obj.insert("kind".into(), Json::from(r.kind));
        obj.insert("state".into(), Json::from(r.state.clone()));
        obj.insert("inputs".into(), Json::from(r.inputs.clone()));
    }
    for e in r.entries() {
        let v = match &e.value {
            Value::Vector(xs) => Json::Array(xs.iter().map(Element::json).collect()),
            Value::Matrix(rows) => Json::Array(
                rows.iter()
                    .map(|r| Json::Array(r.iter().map(Element::json).collect()))
                    .collect(),
            ),
        };
        obj.insert(e.key.json().into(), v);
    }
    Json::Object(obj)
}

#[cfg(test)]
mod tests {
    use super::super::{Entry, Key};
    use super::*;

    #[test]
    fn matrices_are_arrays_of_rows_in_key_order() {
        let mut r = Report::new("m", "kinematic", vec!["x".into()], vec!["v".into()]);
        r.insert(Entry {
            key: Key::StateDerivative,
            value: Value::Vector(vec![f64::NAN]),
        });
        r.insert(Entry {
            key: Key::Kinematics,
            value: Value::Matrix(vec![vec![1.0, 2.0]]),
        });
        let j = json(&r, true);
        assert_eq!(
            j.to_string(),
            r#"{"kind":"kinematic","state":["x"],"inputs":["v"],"G":[[1.0,2.0]],"xdot":[null]}"#
        );
    }
}

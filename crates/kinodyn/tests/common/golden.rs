//! The reference values of `tests/data/golden/`, written by `tools/golden_models.py`
//! with SymPy (see `tools/README.md` for the keys): one file per built-in model and
//! variant, each with three cases (states) and the values kinodyn must reproduce there.

use kinodyn::model::Model;
use kinodyn_sym::Symbol;
use serde_json::{Map, Value};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// One golden file: the model it describes and its cases.
#[derive(Debug, Clone)]
pub struct Golden {
    /// The file's name, `<model>[.<variant>].json`.
    pub file: String,
    /// The model's name.
    pub model: String,
    /// The variant merged in, if any.
    pub variant: Option<String>,
    /// "dynamic", "kinematic" or "nonholonomic_dynamic".
    pub kind: String,
    /// The names of q, in file order.
    pub coordinates: Vec<String>,
    /// The names of the pseudo-velocities v (empty for a dynamic model).
    pub pseudo_velocities: Vec<String>,
    /// The names of the inputs u (the v for a kinematic model).
    pub inputs: Vec<String>,
    /// The parameters' default values, by name (sorted by name).
    pub parameters: Vec<(String, f64)>,
    /// The symbolic results as SymPy prints them (key → JSON value), for reading.
    pub symbolic: Map<String, Value>,
    /// The states and the values there.
    pub cases: Vec<Case>,
}

/// One state of a golden file, with the values computed there.
#[derive(Debug, Clone)]
pub struct Case {
    /// "generic", "wide", "rest" or "origin".
    pub label: String,
    values: Map<String, Value>,
}

/// The folder of the golden files.
pub fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/golden")
}

/// Every golden file, sorted by file name.
pub fn all() -> Vec<Golden> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir())
        .expect("tests/data/golden exists")
        .map(|e| e.expect("a readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    files.iter().map(|p| read(p)).collect()
}

/// The golden file of `model` with `variant`.
pub fn load(model: &str, variant: Option<&str>) -> Golden {
    let name = match variant {
        Some(v) => format!("{model}.{v}.json"),
        None => format!("{model}.json"),
    };
    read(&dir().join(name))
}

fn read(path: &Path) -> Golden {
    let file = path.file_name().unwrap().to_string_lossy().into_owned();
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{file}: {e}"));
    let doc: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{file}: {e}"));
    let obj = doc
        .as_object()
        .unwrap_or_else(|| panic!("{file}: not an object"));
    let text_of = |k: &str| -> String {
        obj.get(k)
            .and_then(Value::as_str)
            .unwrap_or_else(|| panic!("{file}: `{k}` is not a string"))
            .to_string()
    };
    let names = |k: &str| -> Vec<String> {
        obj.get(k)
            .and_then(Value::as_array)
            .unwrap_or_else(|| panic!("{file}: `{k}` is not an array"))
            .iter()
            .map(|v| v.as_str().expect("a name").to_string())
            .collect()
    };
    assert_eq!(text_of("generated_by"), "tools/golden_models.py", "{file}");
    // Sorted here: serde_json keeps file order when another crate of the workspace
    // enables its `preserve_order` feature, and sorted order otherwise.
    let mut parameters: Vec<(String, f64)> = obj
        .get("parameters")
        .and_then(Value::as_object)
        .unwrap_or_else(|| panic!("{file}: no parameters"))
        .iter()
        .map(|(k, v)| (k.clone(), v.as_f64().expect("a number")))
        .collect();
    parameters.sort_by(|a, b| a.0.cmp(&b.0));
    let cases = obj
        .get("cases")
        .and_then(Value::as_array)
        .unwrap_or_else(|| panic!("{file}: no cases"))
        .iter()
        .map(|c| {
            let values = c.as_object().expect("a case is an object").clone();
            let label = values["label"].as_str().expect("a label").to_string();
            Case { label, values }
        })
        .collect();
    Golden {
        model: text_of("model"),
        variant: obj
            .get("variant")
            .and_then(Value::as_str)
            .map(str::to_string),
        kind: text_of("kind"),
        coordinates: names("coordinates"),
        pseudo_velocities: names("pseudo_velocities"),
        inputs: names("inputs"),
        parameters,
        symbolic: obj
            .get("symbolic")
            .and_then(Value::as_object)
            .cloned()
            .unwrap_or_default(),
        cases,
        file,
    }
}

impl Golden {
    /// The built-in model this file describes, with its variant merged in.
    pub fn load_model(&self) -> Model {
        let m = Model::load(&self.model).unwrap_or_else(|e| panic!("{}: {e}", self.file));
        match &self.variant {
            Some(v) => m
                .with_variant(v)
                .unwrap_or_else(|e| panic!("{}: {e}", self.file)),
            None => m,
        }
    }

    /// Values for evaluation at `case`: the parameters (at the model's current values),
    /// q, and q̇ when the case gives `qdot`.
    pub fn bindings(&self, model: &Model, case: &Case) -> HashMap<Symbol, f64> {
        let mut b = model.parameter_values();
        let q = case.vector("q").expect("every case has q");
        for (c, v) in model.coordinates().iter().zip(&q) {
            b.insert(c.symbol, *v);
        }
        if let Some(qd) = case.vector("qdot") {
            for (c, v) in model.coordinates().iter().zip(&qd) {
                b.insert(c.velocity, *v);
            }
        }
        b
    }
}

impl Case {
    /// Whether the case has a value under `key`.
    pub fn has(&self, key: &str) -> bool {
        self.values.contains_key(key)
    }

    /// The number under `key`.
    pub fn scalar(&self, key: &str) -> Option<f64> {
        self.values.get(key).map(|v| number(v, key))
    }

    /// The vector under `key`.
    pub fn vector(&self, key: &str) -> Option<Vec<f64>> {
        self.values.get(key).map(|v| numbers(v, key))
    }

    /// The matrix (an array of rows) under `key`.
    pub fn matrix(&self, key: &str) -> Option<Vec<Vec<f64>>> {
        self.values.get(key).map(|v| {
            v.as_array()
                .unwrap_or_else(|| panic!("`{key}` is not an array of rows"))
                .iter()
                .map(|r| numbers(r, key))
                .collect()
        })
    }
}

fn number(v: &Value, key: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("`{key}` holds {v}, not a number"))
}

fn numbers(v: &Value, key: &str) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("`{key}` is not an array"))
        .iter()
        .map(|x| number(x, key))
        .collect()
}

/// |a − b| ≤ tol (1 + max(|a|, |b|)).
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

/// Asserts that two vectors agree entry by entry to `tol` (see [`close`]).
pub fn assert_vector_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (i, (a, b)) in got.iter().zip(want).enumerate() {
        assert!(close(*a, *b, tol), "{what}[{i}]: {a} vs golden {b}");
    }
}

/// Asserts that two matrices agree entry by entry to `tol` (see [`close`]).
pub fn assert_matrix_close(got: &[Vec<f64>], want: &[Vec<f64>], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: rows");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert_vector_close(g, w, tol, &format!("{what}[{i}]"));
    }
}

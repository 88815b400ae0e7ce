//! The raw model file: serde structures that mirror the TOML text, with spans.
//!
//! Nothing here is checked beyond TOML syntax and the set of allowed keys (every
//! table denies unknown keys); `load.rs` turns these into a validated `Model`.
//! Every value that a later check may complain about carries its byte span.

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use std::fmt;
use std::marker::PhantomData;
use std::ops::Range;
use toml::Spanned;

/// A list of spanned expressions (one row of a matrix, a gravity vector, …).
pub(crate) type Row = Spanned<Vec<Spanned<RawExpr>>>;
/// A matrix given as an array of rows.
pub(crate) type Matrix = Spanned<Vec<Row>>;
/// A list of spanned names.
pub(crate) type Names = Spanned<Vec<Spanned<String>>>;

/// A table whose keys keep the order of the file.
#[derive(Debug, Clone)]
pub(crate) struct OrderedMap<V>(pub Vec<(Spanned<String>, V)>);

impl<V> Default for OrderedMap<V> {
    fn default() -> Self {
        OrderedMap(Vec::new())
    }
}

impl<'de, V: Deserialize<'de>> Deserialize<'de> for OrderedMap<V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V2<V>(PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for V2<V> {
            type Value = OrderedMap<V>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some(k) = map.next_key::<Spanned<String>>()? {
                    out.push((k, map.next_value()?));
                }
                Ok(OrderedMap(out))
            }
        }
        d.deserialize_map(V2(PhantomData))
    }
}

/// An expression as written: a string in the expression language, or a TOML number.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum RawExpr {
    /// `"m2*l1*lc2*cos(q2)"`
    Text(String),
    /// `0`, `-1`
    Int(i64),
    /// `0.5`
    Float(f64),
}

impl<'de> Deserialize<'de> for RawExpr {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = RawExpr;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an expression (a string such as \"m*g*cos(q1)\", or a number)")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<RawExpr, E> {
                Ok(RawExpr::Text(s.to_string()))
            }
            fn visit_i64<E: de::Error>(self, n: i64) -> Result<RawExpr, E> {
                Ok(RawExpr::Int(n))
            }
            fn visit_u64<E: de::Error>(self, n: u64) -> Result<RawExpr, E> {
                i64::try_from(n)
                    .map(RawExpr::Int)
                    .map_err(|_| E::custom("integer out of range"))
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<RawExpr, E> {
                Ok(RawExpr::Float(x))
            }
        }
        d.deserialize_any(V)
    }
}

/// A parameter: `l1 = 1.0`, or `l1 = { value = 1.0, unit = "m", doc = "length of link 1" }`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RawParam {
    pub value: f64,
    pub unit: Option<String>,
    pub doc: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamTable {
    value: f64,
    unit: Option<String>,
    doc: Option<String>,
}

impl<'de> Deserialize<'de> for RawParam {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawParam;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, or a table { value = …, unit = \"…\", doc = \"…\" }")
            }
            fn visit_i64<E: de::Error>(self, n: i64) -> Result<RawParam, E> {
                self.visit_f64(n as f64)
            }
            fn visit_u64<E: de::Error>(self, n: u64) -> Result<RawParam, E> {
                self.visit_f64(n as f64)
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<RawParam, E> {
                Ok(RawParam {
                    value: x,
                    unit: None,
                    doc: None,
                })
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<RawParam, A::Error> {
                let t = ParamTable::deserialize(de::value::MapAccessDeserializer::new(map))?;
                Ok(RawParam {
                    value: t.value,
                    unit: t.unit,
                    doc: t.doc,
                })
            }
        }
        d.deserialize_any(V)
    }
}

/// The kind of a coordinate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawKind {
    Angle,
    #[default]
    Length,
}

/// `q1 = { kind = "angle", doc = "…" }`
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCoord {
    #[serde(default)]
    pub kind: RawKind,
    pub unit: Option<String>,
    pub doc: Option<String>,
}

/// `[inputs]`
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawInputs {
    pub names: Names,
}

/// `[dynamics]`
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDynamics {
    pub mass_matrix: Option<Matrix>,
    pub gravity: Option<Row>,
    pub potential: Option<Spanned<RawExpr>>,
    pub forces: Option<Row>,
    pub dissipation: Option<Spanned<RawExpr>>,
    pub input_matrix: Option<Matrix>,
}

/// One `[[bodies]]` entry: a planar body or point mass (`position`, `angle`,
/// `inertia` a number), or a spatial rigid body of a kinematic tree (`joint`,
/// `parent`, `com`, `inertia` a 3 × 3 matrix, `inertia_rpy`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawBody {
    pub name: Spanned<String>,
    pub mass: Spanned<RawExpr>,
    pub inertia: Option<Spanned<RawInertia>>,
    pub position: Option<Row>,
    pub angle: Option<Spanned<RawExpr>>,
    pub parent: Option<Spanned<String>>,
    pub joint: Option<Spanned<RawJoint>>,
    pub com: Option<Row>,
    pub inertia_rpy: Option<Row>,
    pub visual: Option<Vec<String>>,
}

/// A body's `inertia`: one expression (a planar body's moment of inertia) or the rows
/// of a 3 × 3 tensor (a spatial body's).
#[derive(Debug, Clone)]
pub(crate) enum RawInertia {
    Scalar(RawExpr),
    Tensor(Vec<Row>),
}

impl<'de> Deserialize<'de> for RawInertia {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawInertia;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an expression, or a 3 × 3 matrix of expressions (rows)")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<RawInertia, E> {
                Ok(RawInertia::Scalar(RawExpr::Text(s.to_string())))
            }
            fn visit_i64<E: de::Error>(self, n: i64) -> Result<RawInertia, E> {
                Ok(RawInertia::Scalar(RawExpr::Int(n)))
            }
            fn visit_u64<E: de::Error>(self, n: u64) -> Result<RawInertia, E> {
                i64::try_from(n)
                    .map(|n| RawInertia::Scalar(RawExpr::Int(n)))
                    .map_err(|_| E::custom("integer out of range"))
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<RawInertia, E> {
                Ok(RawInertia::Scalar(RawExpr::Float(x)))
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<RawInertia, A::Error> {
                let mut rows = Vec::new();
                while let Some(row) = seq.next_element::<Row>()? {
                    rows.push(row);
                }
                Ok(RawInertia::Tensor(rows))
            }
        }
        d.deserialize_any(V)
    }
}

/// A spatial body's `joint = { type = "revolute", coordinate = "q1", axis = [0, 0, 1],
/// xyz = [...], rpy = [...] }`, with the limits kept as metadata.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawJoint {
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    pub coordinate: Option<Spanned<String>>,
    pub axis: Option<Row>,
    pub xyz: Option<Row>,
    pub rpy: Option<Row>,
    pub damping: Option<Spanned<RawExpr>>,
    pub name: Option<String>,
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    pub effort: Option<f64>,
    pub velocity: Option<f64>,
    pub friction: Option<f64>,
}

/// `[constraints]`
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawConstraints {
    pub pfaffian: Option<Matrix>,
    pub holonomic: Option<Row>,
}

/// `[kinematics]`
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawKinematics {
    pub inputs: Option<Names>,
    #[serde(rename = "G")]
    pub g: Option<Matrix>,
}

/// `[variants.NAME]`: the sections it replaces, key by key, and a description.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawVariant {
    pub doc: Option<String>,
    pub title: Option<Spanned<String>>,
    pub extension: Option<Spanned<String>>,
    pub coordinates: Option<OrderedMap<RawCoord>>,
    pub parameters: Option<OrderedMap<RawParam>>,
    pub inputs: Option<RawInputs>,
    pub dynamics: Option<RawDynamics>,
    pub bodies: Option<Vec<RawBody>>,
    pub constraints: Option<RawConstraints>,
    pub kinematics: Option<RawKinematics>,
}

/// A whole model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawModel {
    pub format: Option<Spanned<i64>>,
    pub name: Option<Spanned<String>>,
    pub title: Option<Spanned<String>>,
    pub source: Option<Spanned<String>>,
    pub extension: Option<Spanned<String>>,
    pub coordinates: Option<OrderedMap<RawCoord>>,
    pub parameters: Option<OrderedMap<RawParam>>,
    pub inputs: Option<RawInputs>,
    pub dynamics: Option<RawDynamics>,
    pub bodies: Option<Vec<RawBody>>,
    pub constraints: Option<RawConstraints>,
    pub kinematics: Option<RawKinematics>,
    pub variants: Option<OrderedMap<RawVariant>>,
}

/// The span of the header `[name]` / `[[name]]`, or of the first line `name.…`, if any.
pub(crate) fn section_span(text: &str, name: &str) -> Option<Range<usize>> {
    let heads = [
        format!("[{name}]"),
        format!("[[{name}]]"),
        format!("{name}."),
    ];
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let t = line.trim_start();
        let start = offset + line.len() - t.len();
        if heads.iter().any(|h| t.starts_with(h.as_str())) {
            return Some(start..start + t.trim_end().len());
        }
        offset += line.len();
    }
    None
}

//! The units of a model's coordinates on the axes of the pictures that
//! `simulate --plot` and `steer --plot` draw.

use kinodyn::model::{CoordinateKind, Model};
use kinodyn::plot::Data;

/// `data` with the units of the model's coordinates: the file's `unit`, else rad
/// for an angle; their velocities `<name>_dot` in that unit per second.
pub fn with_model_units(mut data: Data, model: &Model) -> Data {
    for c in model.coordinates() {
        let unit = c.unit.clone().or_else(|| match c.kind {
            CoordinateKind::Angle => Some("rad".to_string()),
            CoordinateKind::Length => None,
        });
        if let Some(u) = unit {
            data = data.with_unit(&c.name, &u);
            data = data.with_unit(&format!("{}_dot", c.name), &format!("{u}/s"));
        }
    }
    data
}

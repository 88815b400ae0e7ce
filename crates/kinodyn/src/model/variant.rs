//! Variants: `[variants.NAME]` merged into the model, key by key (a deep merge).
//!
//! A variant holds the same sections as the model (except `format`, `name`,
//! `source`, `variants`). Within a section, each key the variant gives replaces the
//! model's key of that name and leaves the others: `dynamics.input_matrix = …`
//! replaces the input matrix only. In `[parameters]` and `[coordinates]` each entry
//! is a key (a new one is appended at the end). A value — an expression, a matrix, the
//! `[[bodies]]` array, `extension` — is replaced whole.

use super::file::{OrderedMap, RawModel, RawVariant};

/// Merges `v` into `base`.
pub(crate) fn apply(base: &mut RawModel, v: RawVariant) {
    if v.title.is_some() {
        base.title = v.title;
    }
    if v.extension.is_some() {
        base.extension = v.extension;
    }
    merge_map(&mut base.coordinates, v.coordinates);
    merge_map(&mut base.parameters, v.parameters);
    if v.inputs.is_some() {
        base.inputs = v.inputs;
    }
    if v.bodies.is_some() {
        base.bodies = v.bodies;
    }
    if let Some(d) = v.dynamics {
        let b = base.dynamics.get_or_insert_with(Default::default);
        replace(&mut b.mass_matrix, d.mass_matrix);
        replace(&mut b.gravity, d.gravity);
        replace(&mut b.potential, d.potential);
        replace(&mut b.forces, d.forces);
        replace(&mut b.dissipation, d.dissipation);
        replace(&mut b.input_matrix, d.input_matrix);
    }
    if let Some(c) = v.constraints {
        let b = base.constraints.get_or_insert_with(Default::default);
        replace(&mut b.pfaffian, c.pfaffian);
        replace(&mut b.holonomic, c.holonomic);
    }
    if let Some(k) = v.kinematics {
        let b = base.kinematics.get_or_insert_with(Default::default);
        replace(&mut b.inputs, k.inputs);
        replace(&mut b.g, k.g);
    }
}

fn replace<T>(slot: &mut Option<T>, by: Option<T>) {
    if by.is_some() {
        *slot = by;
    }
}

fn merge_map<V>(base: &mut Option<OrderedMap<V>>, by: Option<OrderedMap<V>>) {
    let Some(by) = by else { return };
    let b = base.get_or_insert_with(Default::default);
    for (k, v) in by.0 {
        match b.0.iter_mut().find(|(bk, _)| bk.get_ref() == k.get_ref()) {
            Some(slot) => slot.1 = v,
            None => b.0.push((k, v)),
        }
    }
}

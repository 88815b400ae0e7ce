//! The merged model file: the text of a model with its variant merged in and its
//! parameter overrides written into `[parameters]`, a model file of its own.
//!
//! The merge follows the rules of [`super::variant`] on the TOML document itself
//! (`toml_edit`), so that the file's comments and layout survive where the variant
//! does not replace them:
//!
//! - `title` and `extension` are replaced;
//! - in `[coordinates]` and `[parameters]` each entry the variant gives replaces the
//!   file's entry of that name, or is appended;
//! - `[inputs]` and `[[bodies]]` are replaced whole;
//! - in `[dynamics]`, `[constraints]` and `[kinematics]` each key is replaced;
//! - the `[variants]` table is dropped: the result describes one model.
//!
//! A parameter override replaces the default value, whether the file writes it as a
//! number (`l1 = 1.0`) or as a table (`l1 = { value = 1.0, unit = "m" }`).
//!
//! Loading the merged text gives the same model as loading the file and applying the
//! variant and the overrides.

use toml_edit::{DocumentMut, Item, Table, value};

/// The sections whose keys a variant replaces one by one.
const KEYED_SECTIONS: [&str; 3] = ["dynamics", "constraints", "kinematics"];
/// The sections whose entries a variant replaces or appends.
const ENTRY_SECTIONS: [&str; 2] = ["coordinates", "parameters"];
/// The keys a variant replaces whole.
const WHOLE_KEYS: [&str; 4] = ["title", "extension", "inputs", "bodies"];

/// `text` (a model file that loads) with the variant `variant` merged in and the
/// parameter values `overrides` written; `None` if `text` is not a TOML document or
/// lacks the variant, which a loaded model's text never does.
pub(crate) fn merged_text(
    text: &str,
    variant: Option<&str>,
    overrides: &[(String, f64)],
) -> Option<String> {
    let mut doc: DocumentMut = text.parse().ok()?;
    if let Some(name) = variant {
        let v = doc
            .get("variants")?
            .as_table_like()?
            .get(name)?
            .as_table_like()?;
        let v = table_of(v);
        merge(doc.as_table_mut(), &v);
    }
    doc.as_table_mut().remove("variants");
    for (name, x) in overrides {
        set_parameter(doc.as_table_mut(), name, *x);
    }
    Some(doc.to_string())
}

/// A table-like item (a `[table]` or an inline `{ … }` table, or dotted keys) as a
/// standard table.
fn table_of(t: &dyn toml_edit::TableLike) -> Table {
    let mut out = Table::new();
    for (k, item) in t.iter() {
        out.insert(k, item.clone());
    }
    out
}

/// Merges the variant `v` into the document's root table `base`.
fn merge(base: &mut Table, v: &Table) {
    for (key, item) in v.iter() {
        if WHOLE_KEYS.contains(&key) {
            base.insert(key, item.clone());
        } else if KEYED_SECTIONS.contains(&key) || ENTRY_SECTIONS.contains(&key) {
            let Some(by) = item.as_table_like() else {
                continue;
            };
            let section = base.entry(key).or_insert_with(|| Item::Table(Table::new()));
            if let Some(section) = section.as_table_like_mut() {
                for (k, x) in by.iter() {
                    section.insert(k, x.clone());
                }
            }
        }
        // `doc` describes the variant; it is no key of a model.
    }
}

/// Writes `x` as the value of the parameter `name`.
fn set_parameter(root: &mut Table, name: &str, x: f64) {
    let Some(params) = root.get_mut("parameters").and_then(Item::as_table_like_mut) else {
        return;
    };
    let Some(entry) = params.get_mut(name) else {
        return;
    };
    if let Some(t) = entry.as_table_like_mut() {
        t.insert("value", value(x));
    } else {
        let decor = entry.as_value().map(|v| v.decor().clone());
        *entry = value(x);
        if let (Some(d), Some(v)) = (decor, entry.as_value_mut()) {
            *v.decor_mut() = d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;
    use kinodyn_sym::equivalent;

    #[test]
    fn a_variant_s_input_matrix_replaces_the_file_s() {
        let m = Model::load("planar_2link")
            .unwrap()
            .with_variant("joint1_only")
            .unwrap();
        let text = merged_text(m.text(), m.variant(), &[]).unwrap();
        assert!(!text.contains("[variants"), "{text}");
        let again = Model::from_str(&text, "merged.toml").unwrap();
        let (a, b) = (m.input_matrix().unwrap(), again.input_matrix().unwrap());
        assert_eq!(a.len(), b.len());
        for (ra, rb) in a.iter().zip(b) {
            for (x, y) in ra.iter().zip(rb) {
                assert!(equivalent(x, y), "{x} vs {y}");
            }
        }
        // The file's own comments are kept.
        assert!(text.contains('#'), "{text}");
    }

    #[test]
    fn overrides_are_written_in_either_form_of_a_parameter() {
        let text = "[coordinates]\nx = {}\n[parameters]\na = 1.0 # plain\nb = { value = 2.0, unit = \"m\" }\n[kinematics]\nG = [[\"a*b\"]]\n";
        let merged = merged_text(text, None, &[("a".into(), 3.5), ("b".into(), -0.25)]).unwrap();
        let m = Model::from_str(&merged, "merged.toml").unwrap();
        let values: Vec<f64> = m.parameters().iter().map(|p| p.value).collect();
        assert_eq!(values, [3.5, -0.25]);
        assert!(merged.contains("# plain"), "{merged}");
        assert_eq!(m.parameters()[1].unit.as_deref(), Some("m"));
    }

    #[test]
    fn the_dynamic_extension_variant_merges_into_a_loadable_file() {
        for name in ["unicycle", "car_rwd", "differential_drive", "car_fwd"] {
            let m = Model::load(name).unwrap().with_variant("dynamic").unwrap();
            let text = merged_text(m.text(), m.variant(), &[]).unwrap();
            let again = Model::from_str(&text, "merged.toml").unwrap();
            assert_eq!(again.kind(), m.kind(), "{name}");
            assert_eq!(again.inputs(), m.inputs(), "{name}");
        }
    }
}

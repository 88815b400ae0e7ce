//! `kinodyn show MODEL`: the model file's text. With `--variant` or `--param`, the
//! merged model ([`Model::merged_text`]): comment lines first say which variant and
//! parameter values apply, then the file with the variant's keys in place of the file's,
//! the parameter values written in and no `[variants]` table, itself a model file that
//! loads to the same model. With `--json`, one object:
//! `name`, `title`, `source`, `kind`, `variant` (when applied), `coordinates`
//! (`name`, `kind`, `unit`, `doc`), `parameters` (`name`, `value`, `unit`, `doc`),
//! `inputs` (the pseudo-velocities of a kinematic model, else `[inputs] names`) and
//! `text` (the file as written), and `merged` (the merged model) where a variant or
//! `--param` applies. `unit` and `doc` appear where the file gives them.

use crate::args::ModelArgs;
use clap::Args;
use kinodyn::model::{CoordinateKind, Model};
use serde_json::{Map, Value, json};

/// Arguments of `kinodyn show`.
#[derive(Debug, Args)]
pub struct ShowArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Print one JSON object instead of the file.
    #[arg(long)]
    json: bool,
}

/// Runs `kinodyn show`.
pub fn run(args: ShowArgs) -> anyhow::Result<()> {
    let loaded = args.model.load()?;
    let m = &loaded.model;
    if args.json {
        return crate::stdout::println(&as_json(m).to_string());
    }
    let mut text = String::new();
    if let Some(v) = m.variant() {
        let doc = m
            .variants()
            .iter()
            .find(|(n, _)| n == v)
            .and_then(|(_, d)| d.as_deref())
            .map_or(String::new(), |d| format!(": {d}"));
        text += &format!("# variant `{v}` merged in{doc}\n");
    }
    for b in &loaded.overrides {
        if let Some(p) = m.parameters().iter().find(|p| p.symbol == b.name) {
            text += &format!(
                "# parameter {} = {} (--param {}={})\n",
                p.name, p.value, p.name, b.value
            );
        }
    }
    let body = if m.variant().is_some() || !loaded.overrides.is_empty() {
        m.merged_text()
    } else {
        m.text().to_string()
    };
    text += &body;
    if !body.ends_with('\n') {
        text.push('\n');
    }
    crate::stdout::print(&text)
}

fn as_json(m: &Model) -> Value {
    let with_extras = |mut o: Map<String, Value>, unit: &Option<String>, doc: &Option<String>| {
        if let Some(u) = unit {
            o.insert("unit".into(), Value::from(u.as_str()));
        }
        if let Some(d) = doc {
            o.insert("doc".into(), Value::from(d.as_str()));
        }
        Value::Object(o)
    };
    let coordinates: Vec<Value> = m
        .coordinates()
        .iter()
        .map(|c| {
            let kind = match c.kind {
                CoordinateKind::Angle => "angle",
                CoordinateKind::Length => "length",
            };
            let mut o = Map::new();
            o.insert("name".into(), Value::from(c.name.as_str()));
            o.insert("kind".into(), Value::from(kind));
            with_extras(o, &c.unit, &c.doc)
        })
        .collect();
    let parameters: Vec<Value> = m
        .parameters()
        .iter()
        .map(|p| {
            let mut o = Map::new();
            o.insert("name".into(), Value::from(p.name.as_str()));
            o.insert("value".into(), Value::from(p.value));
            with_extras(o, &p.unit, &p.doc)
        })
        .collect();
    let mut obj = json!({
        "name": m.name(),
        "title": m.title(),
        "source": m.source(),
        "kind": m.kind().as_str(),
    });
    if let Some(v) = m.variant() {
        obj["variant"] = Value::from(v);
    }
    obj["coordinates"] = Value::from(coordinates);
    obj["parameters"] = Value::from(parameters);
    obj["inputs"] = Value::from(m.driven_inputs());
    obj["text"] = Value::from(m.text());
    if m.variant().is_some() || !m.parameter_overrides().is_empty() {
        obj["merged"] = Value::from(m.merged_text());
    }
    obj
}

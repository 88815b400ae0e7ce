//! `kinodyn models`: the built-in models, one a line (name and title); with `--json`,
//! `{"models": [{"name", "title", "kind"}, …]}`.

use clap::Args;
use kinodyn::model::{Model, builtin};
use serde_json::json;

/// Arguments of `kinodyn models`.
#[derive(Debug, Args)]
pub struct ModelsArgs {
    /// Print one JSON object instead of plain text.
    #[arg(long)]
    json: bool,
}

/// Runs `kinodyn models`.
pub fn run(args: ModelsArgs) -> anyhow::Result<()> {
    let list = builtin::list();
    if args.json {
        let mut models = Vec::with_capacity(list.len());
        for (name, title) in &list {
            let kind = Model::load(name)?.kind().as_str();
            models.push(json!({ "name": name, "title": title, "kind": kind }));
        }
        crate::stdout::println(&json!({ "models": models }).to_string())?;
    } else {
        let width = list.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
        let mut text = String::new();
        for (name, title) in &list {
            text += &format!("{name:<width$}  {title}\n");
        }
        crate::stdout::print(&text)?;
    }
    Ok(())
}

//! One module per subcommand, and what they share: loading a `.cat` file with its
//! diagnostics printed, and finding items by name.

pub(crate) mod apply;
mod check;
pub(crate) mod db;
mod export;
mod hom;
mod import;
mod matching;
pub(crate) mod plan;
mod rewrite;
mod show;
mod spark_dsg;
mod validate;

use crate::cli::{Cli, Command};
use crate::failure::Failure;
use crate::format;
use crate::output;
use catplan_core::{CSet, Schema};
use catplan_lang::{has_errors, ItemKind, Loaded, Module};
use serde_json::json;
use std::sync::Arc;

/// Runs the chosen subcommand.
pub fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Check(a) => check::run(&a),
        Command::Show(a) => show::run(&a),
        Command::Match(a) => matching::run(&a),
        Command::Apply(a) => apply::run(&a),
        Command::Export(a) => export::run(&a),
        Command::Plan(a) => plan::run(&a),
        Command::Validate(a) => validate::run(&a),
        Command::Import(a) => import::run(&a),
        Command::Hom(a) => hom::run(&a),
        Command::Rewrite(a) => rewrite::run(&a),
        Command::Db(a) => db::run(&a),
    }
}

/// Reads a schema JSON file.
pub(crate) fn load_schema(path: &str) -> Result<Arc<Schema>, Failure> {
    let text = output::read(path)?;
    catplan_io::schema_from_json(&text).map(Arc::new).map_err(|e| Failure::in_file(path, e))
}

/// Reads a C-set JSON file over a schema.
pub(crate) fn load_acset(schema: &Arc<Schema>, path: &str) -> Result<CSet, Failure> {
    let text = output::read(path)?;
    catplan_io::acset_from_json(schema, &text).map_err(|e| Failure::in_file(path, e))
}

/// Fails with bad input (exit 1): as JSON on stdout with `--json`, else on stderr.
pub(crate) fn input_error(json: bool, message: String) -> Failure {
    if json {
        let _ = output::emit(None, &format!("{}\n", json!({"status": "error", "error": message})));
        Failure::Reported(1)
    } else {
        Failure::Input(message)
    }
}

/// Loads a `.cat` file and everything it imports. Diagnostics go to stderr (rendered) or, with
/// `--json` and errors, to stdout as the whole answer; errors fail with exit 1.
pub(crate) fn load_cat(path: &str, json: bool) -> Result<Loaded, Failure> {
    let loaded = catplan_lang::load(path).map_err(|e| input_error(json, format!("{path}: cannot read: {e}")))?;
    let errors = has_errors(&loaded.diagnostics);
    if json {
        if errors {
            let v = json!({
                "status": "error",
                "diagnostics": format::diagnostics_json(&loaded.sources, &loaded.diagnostics),
            });
            let _ = output::emit(None, &format!("{v}\n"));
            return Err(Failure::Reported(1));
        }
    } else if !loaded.diagnostics.is_empty() {
        eprint!("{}", catplan_lang::render_all(&loaded.sources, &loaded.diagnostics));
        if errors {
            let n = loaded.diagnostics.iter().filter(|d| d.is_error()).count();
            let plural = if n == 1 { "" } else { "s" };
            return Err(Failure::Reported(1)).inspect_err(|_| eprintln!("{path}: {n} error{plural}"));
        }
    }
    Ok(loaded)
}

/// Fails for an item that is not there (or not of the kind wanted), suggesting a name.
pub(crate) fn no_such_item(json: bool, file: &str, module: &Module, name: &str, want: Option<ItemKind>) -> Failure {
    let what = want.map_or("item", ItemKind::keyword);
    let message = match module.item(name) {
        Some(found) => format!(
            "{file}: `{name}` is {} {}, not {} {what}",
            article(found.kind.keyword()),
            found.kind.keyword(),
            article(what)
        ),
        None => {
            let names: Vec<&str> = match want {
                Some(k) => module.names(k),
                None => module.items.iter().map(|i| i.name.as_str()).collect(),
            };
            let hint = match catplan_lang::did_you_mean(name, &names) {
                Some(s) => format!("; did you mean `{s}`?"),
                None if names.is_empty() => format!(" (it has no {what}s)"),
                None => format!(" (its {what}s: {})", names.join(", ")),
            };
            format!("{file}: no {what} named `{name}`{hint}")
        }
    };
    input_error(json, message)
}

/// "a" or "an".
pub(crate) fn article(word: &str) -> &'static str {
    match word.chars().next() {
        Some('a' | 'e' | 'i' | 'o' | 'u' | 'A' | 'E' | 'I' | 'O' | 'U') => "an",
        _ => "a",
    }
}

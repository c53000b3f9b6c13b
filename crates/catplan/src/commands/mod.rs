//! One module per subcommand.

mod hom;
mod rewrite;

use crate::cli::{Cli, Command};
use crate::failure::Failure;
use crate::output;
use catplan_core::{CSet, Schema};
use std::sync::Arc;

/// Runs the chosen subcommand.
pub fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Hom(a) => hom::run(&a),
        Command::Rewrite(a) => rewrite::run(&a),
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

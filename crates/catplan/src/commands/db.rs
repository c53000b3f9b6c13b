//! `catplan db ...`: the world kept in a database (an SQLite file, or PostgreSQL given a URL).
//! What the subcommands share: opening a world, checking a `.cat` file's schema against the
//! world's, the file's rules, and turning the store's errors into exit codes (1 bad input,
//! 3 a step that no longer applies).

mod setup;
mod step;
mod view;

pub(crate) use step::world_for_plan;

use super::{input_error, load_cat};
use crate::cli::{DbArgs, DbCommand};
use crate::failure::Failure;
use crate::output::emit;
use catplan_core::DerivedRelations;
use catplan_db::{DbError, RuleSet, World};
use catplan_lang::Loaded;
use serde_json::json;
use std::sync::Arc;

/// Runs a `db` subcommand.
pub fn run(a: &DbArgs) -> Result<(), Failure> {
    match &a.command {
        DbCommand::Init(a) => setup::init(a),
        DbCommand::Load(a) => setup::load(a),
        DbCommand::Show(a) => view::show(a),
        DbCommand::Export(a) => view::export(a),
        DbCommand::Apply(a) => step::apply(a),
        DbCommand::Execute(a) => step::execute(a),
        DbCommand::Log(a) => view::log(a),
        DbCommand::Check(a) => view::check(a),
    }
}

/// A store error as a failure: a step that no longer applies exits 3, the rest 1.
pub(crate) fn db_failure(json: bool, e: &DbError) -> Failure {
    let message = e.to_string();
    let not_applicable = matches!(e, DbError::NotApplicable { .. });
    match (json, not_applicable) {
        (true, true) => {
            let _ = emit(None, &format!("{}\n", json!({"status": "not_applicable", "error": message})));
            Failure::Reported(3)
        }
        (false, true) => Failure::NoResult(format!("error: {message}")),
        _ => input_error(json, message),
    }
}

/// Opens a world.
pub(crate) fn open(world: &str, json: bool) -> Result<World, Failure> {
    World::open(world).map_err(|e| db_failure(json, &e))
}

/// Loads a `.cat` file and checks that it declares the world's schema, unchanged.
pub(crate) fn load_for(world: &World, file: &str, json: bool) -> Result<Loaded, Failure> {
    let loaded = load_cat(file, json)?;
    let Some(def) = loaded.module.schema(&world.schema_name) else {
        let names: Vec<&str> = loaded.module.schemas.iter().map(|s| s.name.as_str()).collect();
        return Err(input_error(
            json,
            format!(
                "{file}: declares no schema `{}`, the world's (it declares: {})",
                world.schema_name,
                if names.is_empty() { "none".to_string() } else { names.join(", ") }
            ),
        ));
    };
    world.check_schema(&def.name, &def.schema).map_err(|e| input_error(json, format!("{file}: {e}")))?;
    Ok(loaded)
}

/// The file's rules over the world's schema, with their generators' print order and the
/// schema's derived relations.
pub(crate) fn rules_of(world: &World, loaded: &Loaded) -> RuleSet {
    let defs: Vec<_> = loaded.module.rules.iter().filter(|r| r.schema == world.schema_name).collect();
    RuleSet::new(defs.iter().map(|d| d.rule.clone()).collect(), defs.iter().map(|d| d.generator_order()).collect())
        .with_derived(derived_of(world, loaded))
}

/// The derived relations of the world's schema as the file declares them (checked by
/// [`load_for`]).
pub(crate) fn derived_of(world: &World, loaded: &Loaded) -> Arc<DerivedRelations> {
    match loaded.module.schema(&world.schema_name) {
        Some(def) => def.derived.clone(),
        None => Arc::new(DerivedRelations::none(world.schema.clone())),
    }
}

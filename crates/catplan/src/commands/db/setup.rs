//! `catplan db init` (tables from a schema) and `catplan db load` (an instance into them).

use super::{db_failure, load_for, open};
use crate::cli::{DbInitArgs, DbLoadArgs};
use crate::commands::{input_error, load_cat, no_such_item};
use crate::failure::Failure;
use crate::output::emit;
use catplan_db::World;
use catplan_lang::ItemKind;
use serde_json::json;

/// `catplan db init WORLD --schema FILE.cat [--schema-name S]`.
pub fn init(a: &DbInitArgs) -> Result<(), Failure> {
    let loaded = load_cat(&a.schema, a.json)?;
    let m = &loaded.module;
    let def = match (&a.schema_name, m.schemas.as_slice()) {
        (Some(n), _) => m.schema(n).ok_or_else(|| no_such_item(a.json, &a.schema, m, n, Some(ItemKind::Schema)))?,
        (None, [only]) => only,
        (None, []) => return Err(input_error(a.json, format!("{}: declares no schema", a.schema))),
        (None, many) => {
            let names: Vec<&str> = many.iter().map(|s| s.name.as_str()).collect();
            return Err(input_error(
                a.json,
                format!(
                    "{}: declares {} schemas; choose one with --schema-name ({})",
                    a.schema,
                    many.len(),
                    names.join(", ")
                ),
            ));
        }
    };
    let w = World::init(&a.world, &def.name, def.schema.clone()).map_err(|e| db_failure(a.json, &e))?;
    let s = &w.schema;
    if a.json {
        let v = json!({"status": "ok", "world": w.name, "schema": def.name, "tables": s.obs().map(|o| s.ob_name(o)).collect::<Vec<_>>()});
        return emit(None, &format!("{v}\n"));
    }
    emit(
        None,
        &format!(
            "created world {} for schema `{}`: {} tables ({})\n",
            w.name,
            def.name,
            s.n_obs(),
            s.obs().map(|o| s.ob_name(o)).collect::<Vec<_>>().join(", ")
        ),
    )
}

/// `catplan db load WORLD FILE.cat INSTANCE`.
pub fn load(a: &DbLoadArgs) -> Result<(), Failure> {
    let mut w = open(&a.world, a.json)?;
    let loaded = load_for(&w, &a.file, a.json)?;
    let m = &loaded.module;
    let inst = m
        .instance(&a.instance)
        .ok_or_else(|| no_such_item(a.json, &a.file, m, &a.instance, Some(ItemKind::Instance)))?;
    if inst.schema != w.schema_name {
        return Err(input_error(
            a.json,
            format!(
                "{}: instance `{}` is over schema `{}`, the world's is `{}`",
                a.file, inst.name, inst.schema, w.schema_name
            ),
        ));
    }
    let derived = super::derived_of(&w, &loaded);
    let done = w.load_derived(&inst.cset, &derived).map_err(|e| db_failure(a.json, &e))?;
    let total: usize = done.rows.iter().map(|(_, n)| n).sum();
    if a.json {
        let rows: serde_json::Map<String, serde_json::Value> =
            done.rows.iter().map(|(t, n)| (t.clone(), json!(n))).collect();
        let v = json!({"status": "ok", "world": w.name, "instance": inst.name, "elements": total, "rows": rows, "log": done.seq});
        return emit(None, &format!("{v}\n"));
    }
    let per: Vec<String> = done.rows.iter().filter(|(_, n)| *n > 0).map(|(t, n)| format!("{t} {n}")).collect();
    emit(
        None,
        &format!(
            "loaded `{}` into {}: {total} elements ({}), log entry {}\n",
            inst.name,
            w.name,
            per.join(", "),
            done.seq
        ),
    )
}

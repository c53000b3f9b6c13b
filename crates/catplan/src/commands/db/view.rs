//! The `db` subcommands that only read: `show`, `export`, `log`, `check`.

use super::{db_failure, load_for, open};
use crate::cli::{DbCheckArgs, DbExportArgs, DbExportFormat, DbWorldArgs};
use crate::failure::Failure;
use crate::format;
use crate::output::emit;
use catplan_db::LogEntry;
use catplan_lang::element_names;
use serde_json::{json, Value as Json};
use std::fmt::Write;

/// `catplan db show WORLD`: the tables.
pub fn show(a: &DbWorldArgs) -> Result<(), Failure> {
    let mut w = open(&a.world, a.json)?;
    let x = w.state().map_err(|e| db_failure(a.json, &e))?.state;
    let names = element_names(&x);
    if a.json {
        let v = json!({"world": w.name, "schema": w.schema_name, "elements": x.size(), "tables": format::cset_json(&x, &names)});
        return emit(None, &format!("{v}\n"));
    }
    let mut t = format!("world {} : {} ({} elements)\n\n", w.name, w.schema_name, x.size());
    t.push_str(&format::tables(&x, &names, ""));
    emit(None, &t)
}

/// `catplan db export WORLD --to cat|json [-o OUT]`.
pub fn export(a: &DbExportArgs) -> Result<(), Failure> {
    let mut w = open(&a.world, false)?;
    let x = w.state().map_err(|e| db_failure(false, &e))?.state;
    let text = match a.to {
        DbExportFormat::Json => format!("{}\n", catplan_io::acset_to_json(&x)),
        DbExportFormat::Cat => {
            let mut t = format!("# Written by `catplan db export` from the world {}.\n", w.name);
            if let Some(file) = &a.import {
                let _ = writeln!(t, "import {}", json!(file));
            } else {
                let _ = writeln!(t, "# Schema `{}`: import the file that declares it.", w.schema_name);
            }
            t.push('\n');
            t.push_str(&catplan_lang::instance_text(&a.name, &w.schema_name, &crate::commands::apply::labelled(&x)));
            if !t.ends_with('\n') {
                t.push('\n');
            }
            t
        }
    };
    emit(a.output.as_deref(), &text)
}

/// `catplan db log WORLD`: every load and step.
pub fn log(a: &DbWorldArgs) -> Result<(), Failure> {
    let mut w = open(&a.world, a.json)?;
    let entries = w.log().map_err(|e| db_failure(a.json, &e))?;
    if a.json {
        let v = json!({"world": w.name, "entries": entries.iter().map(LogEntry::to_json).collect::<Vec<_>>()});
        return emit(None, &format!("{v}\n"));
    }
    let mut t = String::new();
    for e in &entries {
        let what = e.printed.clone().unwrap_or_else(|| e.kind.clone());
        let _ = writeln!(t, "{:>3}  {}  {what}", e.seq, e.time);
        let _ = writeln!(t, "       {}", summary(e));
    }
    if entries.is_empty() {
        t.push_str("(no entries)\n");
    }
    emit(None, &t)
}

/// `deleted ...; added ...; changed ...` of one entry (a load: rows per table).
fn summary(e: &LogEntry) -> String {
    let list = |v: &Json| -> Vec<String> {
        v.as_array().map(Vec::as_slice).unwrap_or_default().iter().map(row_name).collect()
    };
    if e.kind == "load" {
        return format!("added {} rows", list(&e.added).len());
    }
    let part = |label: &str, v: &Json| {
        let l = list(v);
        if l.is_empty() {
            format!("{label} nothing")
        } else {
            format!("{label} {}", l.join(", "))
        }
    };
    let mut s = format!("{}; {}", part("deleted", &e.deleted), part("added", &e.added));
    if !list(&e.changed).is_empty() {
        s = format!("{s}; {}", part("changed", &e.changed));
    }
    s
}

/// `InOn r2#1` of a row in the log.
fn row_name(r: &Json) -> String {
    let name = r["name"].as_str().map_or_else(|| format!("row {}", r["id"]), str::to_string);
    format!("{} {name}", r["ob"].as_str().unwrap_or("?"))
}

/// `catplan db check WORLD [FILE.cat]`.
pub fn check(a: &DbCheckArgs) -> Result<(), Failure> {
    let mut w = open(&a.world, a.json)?;
    let r = match &a.file {
        Some(file) => {
            let derived = super::derived_of(&w, &load_for(&w, file, a.json)?);
            w.check_derived(&derived)
        }
        None => w.check(),
    };
    let r = r.map_err(|e| db_failure(a.json, &e))?;
    let total: usize = r.rows.iter().map(|(_, n)| n).sum();
    if a.json {
        let v = json!({"world": w.name, "status": if r.problems.is_empty() { "ok" } else { "invalid" }, "elements": total, "problems": r.problems});
        emit(None, &format!("{v}\n"))?;
        return if r.problems.is_empty() { Ok(()) } else { Err(Failure::Reported(1)) };
    }
    if r.problems.is_empty() {
        return emit(
            None,
            &format!(
                "ok: world {} holds a valid `{}` state ({total} elements in {} tables); every foreign key, `unique` and equation holds\n",
                w.name,
                w.schema_name,
                r.rows.len()
            ),
        );
    }
    Err(Failure::Input(format!("world {} is not a valid state:\n  {}", w.name, r.problems.join("\n  "))))
}

//! `catplan db apply` (one step, one transaction), `catplan db execute` (a plan, a transaction
//! a step, stopping at the first that no longer applies) and the world `catplan plan --db`
//! starts from.

use super::{db_failure, load_for, open, rules_of};
use crate::cli::{DbApplyArgs, DbExecuteArgs};
use crate::commands::input_error;
use crate::failure::Failure;
use crate::output::{emit, read};
use catplan_db::diff::Diff;
use catplan_db::{Applied, StepRequest, World};
use catplan_lang::Loaded;
use catplan_plan::{Bindings, PlanStep, Problem};
use serde_json::{json, Value as Json};
use std::fmt::Write;

/// `catplan db apply WORLD FILE.cat --rule R [--match K | --bind g=name ...]`.
pub fn apply(a: &DbApplyArgs) -> Result<(), Failure> {
    let mut w = open(&a.world, a.json)?;
    let loaded = load_for(&w, &a.file, a.json)?;
    let rules = rules_of(&w, &loaded);
    if !rules.rules.iter().any(|r| r.name == a.rule) {
        let m = &loaded.module;
        return Err(crate::commands::no_such_item(a.json, &a.file, m, &a.rule, Some(catplan_lang::ItemKind::Rule)));
    }
    let req = if a.bind.is_empty() {
        let k = a.match_index.unwrap_or(1);
        if k == 0 {
            return Err(input_error(a.json, "--match counts from 1".into()));
        }
        StepRequest::Nth { rule: a.rule.clone(), k }
    } else {
        let bindings = a.bind.iter().map(|b| parse_bind(b, a.json)).collect::<Result<Vec<_>, _>>()?;
        StepRequest::Bindings(PlanStep { rule: a.rule.clone(), bindings: Bindings(bindings), shown: Vec::new() })
    };
    let done = w.apply(&rules, &req).map_err(|e| db_failure(a.json, &e))?;
    if a.json {
        return emit(None, &format!("{}\n", step_json(&w, &done)));
    }
    let mut t = format!("{} applied to world {} (log entry {})\n", done.step, w.name, done.seq);
    t.push_str(&diff_text(&w, &done.diff));
    emit(None, &t)
}

/// `g=name` of `--bind`.
fn parse_bind(b: &str, json: bool) -> Result<(String, String), Failure> {
    match b.split_once('=') {
        Some((g, e)) if !g.trim().is_empty() && !e.trim().is_empty() => Ok((g.trim().into(), e.trim().into())),
        _ => Err(input_error(json, format!("--bind `{b}`: write GENERATOR=ELEMENT, as `loaf=bread`"))),
    }
}

/// The lines saying what a step deleted, added and changed.
fn diff_text(w: &World, d: &Diff) -> String {
    let s = &w.schema;
    let or_nothing = |v: Vec<String>| if v.is_empty() { "nothing".to_string() } else { v.join(", ") };
    let deleted = d.deleted.iter().map(|r| format!("{} {}", s.ob_name(r.ob), r.name)).collect();
    let added = d.added.iter().map(|r| format!("{} {}", s.ob_name(r.ob), r.name.clone().unwrap_or_default())).collect();
    let mut t = String::new();
    let _ = writeln!(t, "  deleted  {}", or_nothing(deleted));
    let _ = writeln!(t, "  added    {}", or_nothing(added));
    for c in &d.changed {
        let set: Vec<String> = c.set.iter().map(|(col, v)| format!("{col} = {v:?}")).collect();
        let _ = writeln!(t, "  changed  {} {}: {}", s.ob_name(c.ob), c.name, set.join(", "));
    }
    t
}

/// A committed step as JSON.
fn step_json(w: &World, done: &Applied) -> Json {
    let (deleted, added, changed) = catplan_db::log::diff_json(&w.schema, &done.diff);
    json!({
        "status": "ok",
        "world": w.name,
        "rule": done.step.rule,
        "step": done.step.to_string(),
        "bindings": serde_json::to_value(&done.step.bindings).unwrap_or(Json::Null),
        "log": done.seq,
        "deleted": deleted,
        "added": added,
        "changed": changed,
    })
}

/// `catplan db execute WORLD FILE.cat PLAN`.
pub fn execute(a: &DbExecuteArgs) -> Result<(), Failure> {
    let mut w = open(&a.world, a.json)?;
    let loaded = load_for(&w, &a.file, a.json)?;
    let rules = rules_of(&w, &loaded);
    let text = read(&a.plan)?;
    let steps = catplan_plan::parse_plan(&text)
        .map_err(|e| input_error(a.json, format!("{}:{}: {}", a.plan, e.line, e.why)))?;
    let run = w.execute(&rules, &steps);
    let n = steps.len();
    if a.json {
        let v = json!({
            "status": if run.stopped.is_some() { "stopped" } else { "done" },
            "world": w.name,
            "steps": n,
            "applied": run.applied.iter().map(|d| step_json(&w, d)).collect::<Vec<_>>(),
            "stopped_at": run.stopped.as_ref().map(|(i, _)| i),
            "error": run.stopped.as_ref().map(|(_, e)| e.to_string()),
        });
        emit(None, &format!("{v}\n"))?;
        return match &run.stopped {
            Some((_, catplan_db::DbError::NotApplicable { .. })) => Err(Failure::Reported(3)),
            Some(_) => Err(Failure::Reported(1)),
            None => Ok(()),
        };
    }
    let mut t = String::new();
    for (i, d) in run.applied.iter().enumerate() {
        let _ = writeln!(t, "step {} of {n}: {} (log entry {})", i + 1, d.step, d.seq);
    }
    match run.stopped {
        None => {
            let _ = writeln!(t, "executed {n} step{} on world {}", if n == 1 { "" } else { "s" }, w.name);
            emit(None, &t)
        }
        Some((i, e)) => {
            emit(None, &t)?;
            eprintln!("stopped at step {i} of {n} ({} applied, nothing of step {i} written)", i - 1);
            Err(db_failure(false, &e))
        }
    }
}

/// Replaces a problem's initial state by the world as it is now (`catplan plan --db`).
pub(crate) fn world_for_plan(
    problem: &mut Problem,
    loaded: &Loaded,
    schema_name: &str,
    world: &str,
    file: &str,
    json: bool,
) -> Result<(), Failure> {
    let mut w = open(world, json)?;
    if schema_name != w.schema_name {
        return Err(input_error(
            json,
            format!(
                "{file}: the problem is over schema `{schema_name}`, the world {} over `{}`",
                w.name, w.schema_name
            ),
        ));
    }
    if let Some(def) = loaded.module.schema(schema_name) {
        w.check_schema(&def.name, &def.schema).map_err(|e| input_error(json, format!("{file}: {e}")))?;
    }
    let state = w.state().map_err(|e| db_failure(json, &e))?.state;
    problem.init = problem.derived.close(&state);
    problem.check().map_err(|e| input_error(json, format!("{file}: with the world {} as `init`: {e}", w.name)))
}

//! `catplan check FILE...`: parse and elaborate each file; print its diagnostics and a
//! one-line summary per item it declares (and per item of the files it imports).

use crate::cli::CheckArgs;
use crate::failure::Failure;
use crate::format;
use crate::output::emit;
use catplan_lang::{ItemKind, Loaded};
use serde_json::{json, Value as Json};

pub fn run(a: &CheckArgs) -> Result<(), Failure> {
    let mut any_error = false;
    let mut files = Vec::new();
    let mut text = String::new();
    for path in &a.files {
        let loaded = match catplan_lang::load(path) {
            Ok(l) => l,
            Err(e) => {
                any_error = true;
                let message = format!("{path}: cannot read: {e}");
                if a.json {
                    files.push(
                        json!({"file": path, "status": "error", "error": message, "items": [], "diagnostics": []}),
                    );
                } else {
                    eprintln!("error: {message}");
                }
                continue;
            }
        };
        let errors = loaded.diagnostics.iter().filter(|d| d.is_error()).count();
        let warnings = loaded.diagnostics.len() - errors;
        any_error |= errors > 0;
        let items = summaries(&loaded);
        if a.json {
            files.push(json!({
                "file": path,
                "status": if errors > 0 { "error" } else { "ok" },
                "items": items.iter().map(|(j, _)| j.clone()).collect::<Vec<_>>(),
                "diagnostics": format::diagnostics_json(&loaded.sources, &loaded.diagnostics),
            }));
            continue;
        }
        if !loaded.diagnostics.is_empty() {
            eprint!("{}", catplan_lang::render_all(&loaded.sources, &loaded.diagnostics));
        }
        for (_, line) in &items {
            text.push_str(line);
            text.push('\n');
        }
        if errors > 0 {
            text.push_str(&format!("{path}: {}, {}\n", count(errors, "error"), count(warnings, "warning")));
        } else if warnings > 0 {
            text.push_str(&format!("{path}: ok ({}), {}\n", count(items.len(), "item"), count(warnings, "warning")));
        } else {
            text.push_str(&format!("{path}: ok ({})\n", count(items.len(), "item")));
        }
    }
    if a.json {
        let v = json!({"status": if any_error { "error" } else { "ok" }, "files": files});
        emit(None, &format!("{v}\n"))?;
    } else {
        emit(None, &text)?;
    }
    if any_error {
        return Err(Failure::Reported(1));
    }
    Ok(())
}

/// `1 error`, `2 errors`.
fn count(n: usize, what: &str) -> String {
    format!("{n} {what}{}", if n == 1 { "" } else { "s" })
}

/// One (JSON, text line) per item that elaborated.
fn summaries(loaded: &Loaded) -> Vec<(Json, String)> {
    let m = &loaded.module;
    let mut out = Vec::new();
    for info in &m.items {
        let (file, line) = match loaded.sources.get(info.span.file) {
            Some(f) => (f.name().to_string(), f.line_col(info.span.start as usize).line),
            None => (String::new(), 0),
        };
        let (schema, summary) = match info.kind {
            ItemKind::Schema => {
                let d = m.schema(&info.name).expect("listed");
                let s = &d.schema;
                let mut t = [
                    count(s.n_obs(), "object"),
                    count(s.homs().len(), "morphism"),
                    count(s.attrtypes().len(), "attribute type"),
                    count(s.attrs().len(), "attribute"),
                    count(s.equations().len(), "equation"),
                ]
                .join(", ");
                if !s.uniques().is_empty() {
                    t.push_str(&format!(", {} unique", s.uniques().len()));
                }
                if !d.extends.is_empty() {
                    t.push_str(&format!("; extends {}", d.extends.join(", ")));
                }
                (None, t)
            }
            ItemKind::Instance => {
                let d = m.instance(&info.name).expect("listed");
                (Some(d.schema.clone()), format!("{} ({})", count(d.cset.size(), "element"), format::counts(&d.cset)))
            }
            ItemKind::Rule => {
                let d = m.rule(&info.name).expect("listed");
                let list = |v: &[String]| if v.is_empty() { "nothing".to_string() } else { v.join(", ") };
                let mut t = format!("keeps {}; deletes {}; adds {}", list(&d.keep), list(&d.delete), list(&d.add));
                if !d.forbid.is_empty() {
                    t.push_str(&format!("; {} forbid", d.forbid.len()));
                }
                if !d.rule.guards.is_empty() {
                    t.push_str(&format!("; {} where", d.rule.guards.len()));
                }
                if !d.rule.updates.is_empty() {
                    t.push_str(&format!("; {} set", d.rule.updates.len()));
                }
                if !d.rule.blocks().is_empty() {
                    t.push_str(&format!("; {} forall", d.rule.blocks().len()));
                }
                match d.cost_span.and_then(|s| loaded.sources.snippet(s)) {
                    Some(e) => t.push_str(&format!("; cost {e}")),
                    None => t.push_str(&format!("; cost {}", d.rule.cost)),
                }
                (Some(d.schema.clone()), t)
            }
            ItemKind::Problem => {
                let d = m.problem(&info.name).expect("listed");
                let mut t = format!(
                    "init {}; rules {}; goal of {}",
                    d.init,
                    if d.rules.is_empty() { "none".to_string() } else { d.rules.join(", ") },
                    count(d.goal.cset.size(), "element")
                );
                if !d.goal.pins.is_empty() {
                    let pins: Vec<String> = d.goal.pins.iter().map(|(_, _, l)| format!("@{l}")).collect();
                    t.push_str(&format!(" (pins {})", pins.join(", ")));
                }
                let blocks = |n: usize, w: &str| if n == 0 { String::new() } else { format!("; {}", count(n, w)) };
                t.push_str(&blocks(d.forbid.len(), "forbid pattern"));
                t.push_str(&blocks(d.avoid.len(), "avoid pattern"));
                if !d.guards.is_empty() {
                    t.push_str(&format!("; {} where", d.guards.len()));
                }
                (Some(d.schema.clone()), t)
            }
        };
        let typed = schema.as_ref().map_or(String::new(), |s| format!(" : {s}"));
        let line_text = format!("{file}:{line}: {} {}{typed}: {summary}", info.kind.keyword(), info.name);
        let j = json!({"kind": info.kind.keyword(), "name": info.name, "schema": schema, "file": file, "line": line, "summary": summary});
        out.push((j, line_text));
    }
    out
}

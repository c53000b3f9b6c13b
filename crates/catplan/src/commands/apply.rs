//! `catplan apply FILE --rule R --state S [--match K] [-o OUT.cat|OUT.json]`: one DPO step at
//! the K-th match (in the order `catplan match` lists them); prints what changed and the new
//! state. `OUT.cat` is an instance that imports FILE, so it can be read, matched and rewritten
//! further; `OUT.json` is Catlab JSON.

use super::matching::{bindings, explain, rule_and_state, step};
use super::{input_error, load_cat};
use crate::cli::ApplyArgs;
use crate::failure::Failure;
use crate::format;
use crate::output::emit;
use catplan_core::{CSet, ObId, Part};
use catplan_lang::{element_names, Module};
use serde_json::{json, Value as Json};
use std::collections::HashSet;
use std::fmt::Write;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

pub fn run(a: &ApplyArgs) -> Result<(), Failure> {
    let loaded = load_cat(&a.file, a.json)?;
    let (rule, state) = rule_and_state(&loaded, &a.file, &a.rule, &a.state, a.json)?;
    if a.match_index == 0 {
        return Err(input_error(a.json, "--match counts from 1".into()));
    }
    let x = &state.cset;
    let names = element_names(x);
    let ms = rule.rule.compile().matches(x, a.match_index);
    let Some(m) = ms.get(a.match_index - 1) else {
        let message = if ms.is_empty() {
            let (lines, _) = explain(&loaded, rule, state, &rule.rule.compile());
            format!("no match of `{}` in `{}`: {}", rule.name, state.name, lines.join("\n"))
        } else {
            format!(
                "`{}` has only {} match{} in `{}`",
                rule.name,
                ms.len(),
                if ms.len() == 1 { "" } else { "es" },
                state.name
            )
        };
        if a.json {
            emit(
                None,
                &format!(
                    "{}\n",
                    json!({"status": "none", "rule": rule.name, "state": state.name, "count": ms.len(), "error": message})
                ),
            )?;
            return Err(Failure::Reported(3));
        }
        return Err(Failure::NoResult(message));
    };
    let out = rule.rule.rewrite(x, m).map_err(|e| input_error(a.json, format!("{}: {e}", a.file)))?;
    let h = &out.state;
    let s = h.schema().clone();
    // Which parts of H were there before (an added duplicate of a unique relation merges).
    let mut old: HashSet<(ObId, Part)> = HashSet::new();
    for o in s.obs() {
        for p in x.parts(o) {
            if let Some(q) = out.image_of(o, p) {
                old.insert((o, q));
            }
        }
    }
    // Added elements carry the names the core gave them (`q#1`).
    let hnames = element_names(h);
    let deleted: Vec<(ObId, Part)> = out.deleted.clone();
    let added: Vec<(ObId, Part)> = out.added.iter().copied().filter(|k| !old.contains(k)).collect();
    let present: Vec<(ObId, Part)> = out.added.iter().copied().filter(|k| old.contains(k)).collect();
    let name = new_name(&loaded.module, a.output.as_deref(), &state.name, &rule.name);
    let step_text = step(rule, &names, m);
    let written = match &a.output {
        Some(path) => Some(write(a, path, &name, &state.schema, &labelled(h), &step_text)?),
        None => None,
    };
    if a.json {
        let list = |v: &[(ObId, Part)], n: &[Vec<String>]| -> Vec<Json> {
            v.iter().map(|&(o, p)| json!({"ob": s.ob_name(o), "name": n[o.idx()][p as usize], "id": p + 1})).collect()
        };
        let v = json!({
            "status": "ok",
            "rule": rule.name,
            "state": state.name,
            "match": a.match_index,
            "step": step_text,
            "bindings": Json::Object(bindings(rule, &names, m).into_iter().map(|(g, e)| (g, json!(e))).collect()),
            "deleted": list(&deleted, &names),
            "added": list(&added, &hnames),
            "already_present": list(&present, &hnames),
            "merged": out.merged.iter().map(|&(o, f, i)| json!({"ob": s.ob_name(o), "from": names[o.idx()][f as usize], "into": names[o.idx()][i as usize]})).collect::<Vec<_>>(),
            "name": name,
            "result": format::cset_json(h, &hnames),
            "written": written,
        });
        return emit(None, &format!("{v}\n"));
    }
    let mut t = format!("{step_text} applied to `{}`\n", state.name);
    let show = |v: &[(ObId, Part)], x: &CSet, n: &[Vec<String>]| -> String {
        if v.is_empty() {
            "nothing".into()
        } else {
            v.iter().map(|&(o, p)| format::part_name(x, n, o, p)).collect::<Vec<_>>().join(", ")
        }
    };
    let _ = writeln!(t, "  deleted  {}", show(&deleted, x, &names));
    let _ = writeln!(t, "  added    {}", show(&added, h, &hnames));
    if !present.is_empty() {
        let _ = writeln!(t, "  already present (unique): {}", show(&present, h, &hnames));
    }
    let merged: Vec<String> = out
        .merged
        .iter()
        .map(|&(o, f, i)| format!("{} into {}", format::part_name(x, &names, o, f), names[o.idx()][i as usize]))
        .collect();
    let _ = writeln!(t, "  merged   {}", if merged.is_empty() { "nothing".to_string() } else { merged.join(", ") });
    let _ = writeln!(t, "\ninstance {name} : {} ({} elements)\n", state.schema, h.size());
    t.push_str(&format::tables(h, &hnames, ""));
    if let Some(w) = &written {
        let _ = writeln!(t, "\nwrote {w}");
    }
    emit(None, &t)
}

/// A copy of `h` whose unlabelled elements with a name are labelled by it, made an identifier
/// (`q#1` becomes `q_1`; what it implies is written as its path), for writing the state as an
/// instance.
pub(crate) fn labelled(h: &CSet) -> CSet {
    let mut out = h.clone();
    let mut taken: HashSet<String> =
        h.schema().obs().flat_map(|o| h.parts(o).filter_map(move |p| h.label(o, p).map(str::to_string))).collect();
    for o in h.schema().obs() {
        for p in h.parts(o) {
            let Some(n) = h.name(o, p).filter(|n| h.label(o, p).is_none() && n.contains('#') && !n.contains('.'))
            else {
                continue;
            };
            let base = n.replace('#', "_");
            let (mut label, mut k) = (base.clone(), 2);
            while taken.contains(&label) {
                label = format!("{base}_{k}");
                k += 1;
            }
            taken.insert(label.clone());
            out.set_label(o, p, Some(Arc::from(label.as_str())));
        }
    }
    out
}

/// The new state's instance name: the output file's stem if it is a free name, else
/// `<state>_<rule>` (made unique).
fn new_name(module: &Module, output: Option<&str>, state: &str, rule: &str) -> String {
    let free = |n: &str| module.item(n).is_none();
    if let Some(stem) = output.and_then(|o| Path::new(o).file_stem()).map(|s| s.to_string_lossy().into_owned()) {
        let ident = stem.chars().next().is_some_and(|c| c.is_alphabetic() || c == '_')
            && stem.chars().all(|c| c.is_alphanumeric() || c == '_')
            && !["true", "false", "and", "or", "not"].contains(&stem.as_str());
        if ident && free(&stem) {
            return stem;
        }
    }
    let base = format!("{state}_{rule}");
    let mut name = base.clone();
    let mut k = 2;
    while !free(&name) {
        name = format!("{base}_{k}");
        k += 1;
    }
    name
}

/// Writes the new state to `path` as `.cat` or `.json`; returns what to report.
fn write(a: &ApplyArgs, path: &str, name: &str, schema: &str, h: &CSet, step_text: &str) -> Result<String, Failure> {
    let ext = Path::new(path).extension().map(|e| e.to_string_lossy().to_lowercase()).unwrap_or_default();
    let text = match ext.as_str() {
        "json" => format!("{}\n", catplan_io::acset_to_json(h)),
        "cat" => {
            let src = std::fs::canonicalize(&a.file).unwrap_or_else(|_| PathBuf::from(&a.file));
            let out_dir = Path::new(path).parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
            let out_dir = std::fs::canonicalize(out_dir).unwrap_or_else(|_| out_dir.to_path_buf());
            if out_dir.join(Path::new(path).file_name().unwrap_or_default()) == src {
                return Err(input_error(a.json, format!("{path}: refusing to overwrite the input file")));
            }
            let import = relative(&out_dir, &src);
            format!(
                "# Written by `catplan apply`: {step_text} applied to `{}`.\nimport {}\n\n{}",
                a.state,
                quote(&import),
                catplan_lang::instance_text(name, schema, h)
            )
        }
        _ => return Err(input_error(a.json, format!("{path}: write a `.cat` or a `.json` file"))),
    };
    emit(Some(path), &text)?;
    Ok(if ext == "cat" { format!("{path} (instance `{name}`)") } else { path.to_string() })
}

/// `target` relative to the directory `from` (both absolute), with `/` separators.
fn relative(from: &Path, target: &Path) -> String {
    let f: Vec<Component> = from.components().collect();
    let t: Vec<Component> = target.components().collect();
    let common = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
    // Sharing only the root (or nothing): an absolute path reads better than `../../..`.
    if common <= 1 {
        return target.to_string_lossy().replace('\\', "/");
    }
    let mut parts: Vec<String> = vec!["..".into(); f.len() - common];
    parts.extend(t[common..].iter().map(|c| c.as_os_str().to_string_lossy().into_owned()));
    parts.join("/")
}

/// A `.cat` string literal.
fn quote(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

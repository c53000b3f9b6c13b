//! Turning catplan's values into text and JSON for people and scripts: diagnostics, tables of
//! C-sets, schema listings; and the export formats ([`dot`], [`rdf`], [`svg`] pictures laid out
//! by [`layout`], and [`gv`] for Graphviz and PNG).

pub mod dot;
pub mod gv;
pub mod layout;
pub mod rdf;
pub mod svg;

use catplan_core::schema::PathEnd;
use catplan_core::{CSet, ObId, Part, Schema, Value};
use catplan_lang::{Diagnostic, SourceMap};
use serde_json::{json, Map, Value as Json};
use std::fmt::Write;

/// Diagnostics as JSON: code, severity, message, file, 1-based line and column of the start
/// and end, label, help, notes, and the rendered text.
pub fn diagnostics_json(sources: &SourceMap, diagnostics: &[Diagnostic]) -> Json {
    let list: Vec<Json> = diagnostics
        .iter()
        .map(|d| {
            let span = d.primary.span;
            let file = sources.get(span.file);
            let (start, end) = match file {
                Some(f) => (f.line_col(span.start as usize), f.line_col(span.end as usize)),
                None => (catplan_lang::LineCol { line: 0, col: 0 }, catplan_lang::LineCol { line: 0, col: 0 }),
            };
            json!({
                "code": d.code,
                "severity": d.severity.as_str(),
                "message": d.message,
                "file": file.map(|f| f.name()),
                "line": start.line,
                "column": start.col,
                "end_line": end.line,
                "end_column": end.col,
                "label": d.primary.text,
                "help": d.help,
                "notes": d.notes,
                "rendered": catplan_lang::render(sources, d),
            })
        })
        .collect();
    Json::Array(list)
}

/// An attribute value as shown in tables: strings quoted, variables as `?n`.
pub fn value(v: &Value) -> String {
    v.to_string()
}

/// An attribute value as JSON (`{"_var": n}` for a variable, 1-based as Catlab writes it).
pub fn value_json(v: &Value) -> Json {
    match v {
        Value::Str(s) => json!(s.as_ref()),
        Value::Int(i) => json!(i),
        Value::Float(f) => json!(f),
        Value::Bool(b) => json!(b),
        Value::Var(i) => json!({"_var": i + 1}),
    }
}

/// One table per object type (empty ones listed on a line at the end): a row per part with
/// its id, its name, its morphisms (by the names of their targets) and attributes.
pub fn tables(x: &CSet, names: &[Vec<String>], indent: &str) -> String {
    let s = x.schema();
    let mut out = String::new();
    let mut empty = Vec::new();
    for o in s.obs() {
        if x.n_parts(o) == 0 {
            empty.push(s.ob_name(o));
            continue;
        }
        let mut header = vec!["#".to_string(), "element".to_string()];
        header.extend(s.homs_out(o).iter().map(|&h| s.hom(h).name.clone()));
        header.extend(s.attrs_of(o).iter().map(|&a| s.attr(a).name.clone()));
        let mut rows = vec![header];
        for p in x.parts(o) {
            let mut row = vec![(p + 1).to_string(), names[o.idx()][p as usize].clone()];
            for &h in s.homs_out(o) {
                let c = s.hom(h).codom;
                let t = x.subpart(p, h);
                row.push(names[c.idx()].get(t as usize).cloned().unwrap_or_else(|| "?".into()));
            }
            for &a in s.attrs_of(o) {
                row.push(value(x.attr(p, a)));
            }
            rows.push(row);
        }
        if !out.is_empty() {
            out.push('\n');
        }
        let _ = writeln!(out, "{indent}{} ({})", s.ob_name(o), x.n_parts(o));
        out.push_str(&aligned(&rows, &format!("{indent}  ")));
    }
    if !empty.is_empty() {
        if !out.is_empty() {
            out.push('\n');
        }
        let _ = writeln!(out, "{indent}empty: {}", empty.join(", "));
    }
    out
}

/// Rows as columns separated by two spaces, without trailing spaces.
pub fn aligned(rows: &[Vec<String>], indent: &str) -> String {
    let n = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> =
        (0..n).map(|c| rows.iter().filter_map(|r| r.get(c)).map(|t| t.chars().count()).max().unwrap_or(0)).collect();
    let mut out = String::new();
    for r in rows {
        let mut line = indent.to_string();
        for (c, cell) in r.iter().enumerate() {
            line.push_str(cell);
            if c + 1 < r.len() {
                line.push_str(&" ".repeat(widths[c] - cell.chars().count() + 2));
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// A C-set as JSON for reports: per object type, rows with the id, the name, the morphisms
/// (targets' names) and attributes.
pub fn cset_json(x: &CSet, names: &[Vec<String>]) -> Json {
    let s = x.schema();
    let mut top = Map::new();
    for o in s.obs() {
        let rows: Vec<Json> = x
            .parts(o)
            .map(|p| {
                let mut r = Map::new();
                r.insert("_id".into(), json!(p + 1));
                r.insert("_name".into(), json!(names[o.idx()][p as usize]));
                for &h in s.homs_out(o) {
                    let c = s.hom(h).codom;
                    let t = x.subpart(p, h);
                    r.insert(s.hom(h).name.clone(), json!(names[c.idx()].get(t as usize)));
                }
                for &a in s.attrs_of(o) {
                    r.insert(s.attr(a).name.clone(), value_json(x.attr(p, a)));
                }
                Json::Object(r)
            })
            .collect();
        top.insert(s.ob_name(o).to_string(), Json::Array(rows));
    }
    Json::Object(top)
}

/// `3 Thing, 1 BreadLoaf, ...` for the non-empty tables.
pub fn counts(x: &CSet) -> String {
    let s = x.schema();
    let parts: Vec<String> =
        s.obs().filter(|&o| x.n_parts(o) > 0).map(|o| format!("{} {}", x.n_parts(o), s.ob_name(o))).collect();
    if parts.is_empty() {
        "empty".into()
    } else {
        parts.join(", ")
    }
}

/// The name of a part, with its type: `r (InOn)`.
pub fn part_name(x: &CSet, names: &[Vec<String>], o: ObId, p: Part) -> String {
    let n = names[o.idx()].get(p as usize).cloned().unwrap_or_else(|| format!("#{}", p + 1));
    format!("{n} ({})", x.schema().ob_name(o))
}

/// A listing of a schema: objects, morphisms, attribute types, attributes, equations and
/// uniqueness declarations (inherited ones included).
pub fn schema_listing(name: &str, extends: &[String], s: &Schema) -> String {
    let mut out = String::new();
    let ext = if extends.is_empty() { String::new() } else { format!(" extends {}", extends.join(", ")) };
    let _ = writeln!(out, "schema {name}{ext}");
    let obs: Vec<&str> = s.ob_names().collect();
    let _ = writeln!(out, "  objects ({}): {}", obs.len(), obs.join(", "));
    let section = |out: &mut String, title: &str, rows: Vec<Vec<String>>| {
        if rows.is_empty() {
            let _ = writeln!(out, "  {title}: none");
        } else {
            let _ = writeln!(out, "  {title} ({}):", rows.len());
            out.push_str(&aligned(&rows, "    "));
        }
    };
    let homs = s
        .homs()
        .map(|h| {
            let hom = s.hom(h);
            vec![hom.name.clone(), format!(": {} -> {}", s.ob_name(hom.dom), s.ob_name(hom.codom))]
        })
        .collect();
    section(&mut out, "morphisms", homs);
    let types = s.attrtypes().map(|t| vec![s.attrtype(t).name.clone(), format!("= {}", s.attrtype(t).ty)]).collect();
    section(&mut out, "attribute types", types);
    let attrs = s
        .attrs()
        .map(|a| {
            let at = s.attr(a);
            vec![at.name.clone(), format!(": {} -> {}", s.ob_name(at.dom), s.attrtype(at.codom).name)]
        })
        .collect();
    section(&mut out, "attributes", attrs);
    let eqs = s
        .equations()
        .iter()
        .map(|e| {
            vec![format!(
                "{}: {} = {}",
                e.name.as_deref().unwrap_or("(unnamed)"),
                s.path_to_string(&e.lhs),
                s.path_to_string(&e.rhs)
            )]
        })
        .collect();
    section(&mut out, "equations", eqs);
    let uniques = s
        .uniques()
        .iter()
        .map(|u| {
            let legs: Vec<&str> = u.homs.iter().map(|&h| s.hom(h).name.as_str()).collect();
            vec![format!("{}({})", s.ob_name(u.ob), legs.join(", "))]
        })
        .collect();
    section(&mut out, "unique", uniques);
    out
}

/// The schema as JSON for `show --json`.
pub fn schema_json(name: &str, extends: &[String], s: &Schema) -> Json {
    let end = |e: PathEnd| match e {
        PathEnd::Ob(o) => s.ob_name(o).to_string(),
        PathEnd::AttrType(t) => s.attrtype(t).name.clone(),
    };
    json!({
        "kind": "schema",
        "name": name,
        "extends": extends,
        "objects": s.ob_names().collect::<Vec<_>>(),
        "morphisms": s.homs().map(|h| { let m = s.hom(h); json!({"name": m.name, "dom": s.ob_name(m.dom), "codom": s.ob_name(m.codom)}) }).collect::<Vec<_>>(),
        "attrtypes": s.attrtypes().map(|t| json!({"name": s.attrtype(t).name, "type": s.attrtype(t).ty.to_string()})).collect::<Vec<_>>(),
        "attributes": s.attrs().map(|a| { let at = s.attr(a); json!({"name": at.name, "dom": s.ob_name(at.dom), "codom": s.attrtype(at.codom).name}) }).collect::<Vec<_>>(),
        "equations": s.equations().iter().map(|e| json!({"name": e.name, "lhs": s.path_to_string(&e.lhs), "rhs": s.path_to_string(&e.rhs), "end": end(s.path_end(&e.lhs))})).collect::<Vec<_>>(),
        "unique": s.uniques().iter().map(|u| json!({"ob": s.ob_name(u.ob), "legs": u.homs.iter().map(|&h| s.hom(h).name.clone()).collect::<Vec<_>>()})).collect::<Vec<_>>(),
    })
}

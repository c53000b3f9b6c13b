//! `catplan show FILE ITEM`: a schema (objects, morphisms, equations), an instance (one table
//! per object type, elements by name), a rule (its I, K, O and negative conditions) or a
//! problem (its initial state, rules and patterns).

use super::{load_cat, no_such_item};
use crate::cli::ShowArgs;
use crate::failure::Failure;
use crate::format;
use crate::output::emit;
use catplan_lang::names::pattern_names;
use catplan_lang::{element_names, ItemKind, Loaded, RuleDef};
use serde_json::json;
use std::fmt::Write;

pub fn run(a: &ShowArgs) -> Result<(), Failure> {
    let loaded = load_cat(&a.file, a.json)?;
    let m = &loaded.module;
    let Some(info) = m.item(&a.item) else {
        return Err(no_such_item(a.json, &a.file, m, &a.item, None));
    };
    let (text, j) = match info.kind {
        ItemKind::Schema => {
            let d = m.schema(&a.item).expect("listed");
            (
                format::schema_listing(&d.name, &d.extends, &d.schema),
                format::schema_json(&d.name, &d.extends, &d.schema),
            )
        }
        ItemKind::Instance => {
            let d = m.instance(&a.item).expect("listed");
            let names = element_names(&d.cset);
            let mut t = format!("instance {} : {} ({} elements)\n\n", d.name, d.schema, d.cset.size());
            t.push_str(&format::tables(&d.cset, &names, ""));
            let j = json!({"kind": "instance", "name": d.name, "schema": d.schema, "elements": d.cset.size(), "tables": format::cset_json(&d.cset, &names)});
            (t, j)
        }
        ItemKind::Rule => rule(&loaded, m.rule(&a.item).expect("listed")),
        ItemKind::Problem => {
            let d = m.problem(&a.item).expect("listed");
            let mut t = format!("problem {} : {}\n", d.name, d.schema);
            let _ = writeln!(t, "  init  {}", d.init);
            let _ =
                writeln!(t, "  rules {}", if d.rules.is_empty() { "(none)".to_string() } else { d.rules.join(", ") });
            if d.named {
                let _ = writeln!(t, "  named (states are told apart by the names in `{}`)", d.init);
            }
            if !d.goal.pins.is_empty() || d.forbid.iter().any(|f| !f.pattern.pins.is_empty()) {
                let _ = writeln!(t, "  (`@name` is the element of `{}` labelled `name`)", d.init);
            }
            let _ = writeln!(t, "\ngoal: a final state must contain");
            t.push_str(&format::tables(&d.goal.cset, &pattern_names(&d.goal.cset), "  "));
            for (i, f) in d.forbid.iter().enumerate() {
                let _ = writeln!(t, "\nforbid {}: ... but not extended to", i + 1);
                t.push_str(&format::tables(&f.pattern.cset, &pattern_names(&f.pattern.cset), "  "));
            }
            for (i, p) in d.avoid.iter().enumerate() {
                let _ = writeln!(t, "\navoid {}: no state along the plan may contain", i + 1);
                t.push_str(&format::tables(&p.cset, &pattern_names(&p.cset), "  "));
            }
            let pat = |x: &catplan_core::CSet| format::cset_json(x, &pattern_names(x));
            let j = json!({
                "kind": "problem", "name": d.name, "schema": d.schema, "init": d.init, "rules": d.rules,
                "named": d.named,
                "goal": pat(&d.goal.cset),
                "pins": d.goal.pins.iter().map(|(o, p, l)| json!({"ob": d.goal.cset.schema().ob_name(*o), "part": p + 1, "label": l})).collect::<Vec<_>>(),
                "forbid": d.forbid.iter().map(|f| pat(&f.pattern.cset)).collect::<Vec<_>>(),
                "avoid": d.avoid.iter().map(|p| pat(&p.cset)).collect::<Vec<_>>(),
            });
            (t, j)
        }
    };
    if a.json {
        emit(None, &format!("{j}\n"))
    } else {
        emit(None, &text)
    }
}

fn rule(loaded: &Loaded, d: &RuleDef) -> (String, serde_json::Value) {
    let r = &d.rule;
    let snippet = |s: catplan_lang::Span| loaded.sources.snippet(s).unwrap_or("").to_string();
    let list = |v: &[String]| if v.is_empty() { "(nothing)".to_string() } else { v.join(", ") };
    let cost = d.cost_span.map_or_else(|| r.cost.to_string(), snippet);
    let mut t = format!("rule {} : {} (cost {cost})\n", d.name, d.schema);
    let _ = writeln!(t, "  keep   {}", list(&d.keep));
    let _ = writeln!(t, "  delete {}", list(&d.delete));
    let _ = writeln!(t, "  add    {}", list(&d.add));
    let sides = [
        ("I = keep + delete (what a match must find)", &r.lhs()),
        ("K = keep (what stays)", &r.glue()),
        ("O = keep + add (what there is after)", &r.rhs()),
    ];
    for (title, x) in sides {
        let _ = writeln!(t, "\n{title}");
        t.push_str(&format::tables(x, &pattern_names(x), "  "));
    }
    // One NAC per forbid block as written; the others are its coincidences.
    let mut k = 0;
    let mut n_block = 0;
    while k < r.nacs().len() {
        let span = d.nac_spans[k];
        let same = d.nac_spans[k..].iter().take_while(|&&s| s == span).count();
        n_block += 1;
        let line = loaded.sources.line_col(span).map_or(0, |lc| lc.line);
        let _ = writeln!(t, "\nforbid {n_block} (line {line}): no match may extend to");
        let x = &r.nacs()[k].n;
        t.push_str(&format::tables(x, &pattern_names(x), "  "));
        if same > 1 {
            let _ = writeln!(t, "  (and {} variants where elements it only implies are matched ones)", same - 1);
        }
        k += same;
    }
    let guards: Vec<String> = d.guard_spans.iter().map(|&s| snippet(s)).collect();
    for g in &guards {
        let _ = writeln!(t, "\nwhere {g}");
    }
    if !r.updates.is_empty() {
        let _ = writeln!(t, "\n{} computed update{}", r.updates.len(), if r.updates.len() == 1 { "" } else { "s" });
    }
    if !r.shared.is_empty() || r.monic != catplan_core::ObSet::All {
        let _ = writeln!(t, "\nmatches may identify some elements (nonmonic)");
    }
    let pat = |x: &catplan_core::CSet| format::cset_json(x, &pattern_names(x));
    let j = json!({
        "kind": "rule", "name": d.name, "schema": d.schema,
        "cost": d.cost_span.map_or_else(|| json!(r.cost), |s| json!(snippet(s))),
        "keep": d.keep, "delete": d.delete, "add": d.add,
        "I": pat(r.lhs()), "K": pat(r.glue()), "O": pat(r.rhs()),
        "nacs": r.nacs().iter().zip(&d.nac_spans).map(|(n, s)| json!({"line": loaded.sources.line_col(*s).map(|lc| lc.line), "N": pat(&n.n)})).collect::<Vec<_>>(),
        "guards": guards,
    });
    (t, j)
}

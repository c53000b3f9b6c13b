//! `catplan match FILE --rule R --state S [--limit N]`: the valid matches of a rule in a state,
//! each with its bindings by name; or why there is none (exit 3): which generator found no
//! candidate, or which gluing condition, negative condition or guard rejected the candidates.

use super::{input_error, load_cat, no_such_item};
use crate::cli::MatchArgs;
use crate::failure::Failure;
use crate::output::emit;
use catplan_core::{CompiledRule, Match, Violation};
use catplan_lang::{element_names, InstanceDef, ItemKind, Loaded, RuleDef};
use serde_json::{json, Value as Json};
use std::fmt::Write;

pub fn run(a: &MatchArgs) -> Result<(), Failure> {
    let loaded = load_cat(&a.file, a.json)?;
    let (rule, state) = rule_and_state(&loaded, &a.file, &a.rule, &a.state, a.json)?;
    let x = &state.cset;
    let names = element_names(x);
    let compiled = rule.rule.compile();
    let found = compiled.matches(x, a.limit.saturating_add(1));
    let truncated = found.len() > a.limit;
    let found = &found[..found.len().min(a.limit)];
    if found.is_empty() {
        let (lines, reason) = explain(&loaded, rule, state, &compiled);
        if a.json {
            let v = json!({"status": "none", "rule": rule.name, "state": state.name, "count": 0, "matches": [], "reason": reason, "explanation": lines});
            emit(None, &format!("{v}\n"))?;
        } else {
            let mut t = format!("no match of `{}` in `{}`\n", rule.name, state.name);
            for l in &lines {
                let _ = writeln!(t, "  {l}");
            }
            emit(None, &t)?;
        }
        return Err(Failure::Reported(3));
    }
    if a.json {
        let ms: Vec<Json> = found
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let b = bindings(rule, &names, m);
                json!({
                    "index": i + 1,
                    "bindings": Json::Object(b.iter().map(|(g, e)| (g.clone(), json!(e))).collect()),
                    "morphism": catplan_io::morphism_to_json(rule.rule.lhs(), &m.morphism),
                })
            })
            .collect();
        let v = json!({"status": "ok", "rule": rule.name, "state": state.name, "count": found.len(), "truncated": truncated, "matches": ms});
        return emit(None, &format!("{v}\n"));
    }
    let plural = if found.len() == 1 { "" } else { "es" };
    let more = if truncated { format!(" (the first {}; raise --limit for more)", a.limit) } else { String::new() };
    let mut t = format!("{} match{plural} of `{}` in `{}`{more}\n", found.len(), rule.name, state.name);
    for (i, m) in found.iter().enumerate() {
        let _ = writeln!(t, "  {}: {}", i + 1, step(rule, &names, m));
    }
    emit(None, &t)
}

/// Looks up the rule and the state, checking they share a schema.
pub(crate) fn rule_and_state<'a>(
    loaded: &'a Loaded,
    file: &str,
    rule: &str,
    state: &str,
    json: bool,
) -> Result<(&'a RuleDef, &'a InstanceDef), Failure> {
    let m = &loaded.module;
    let r = m.rule(rule).ok_or_else(|| no_such_item(json, file, m, rule, Some(ItemKind::Rule)))?;
    let s = m.instance(state).ok_or_else(|| no_such_item(json, file, m, state, Some(ItemKind::Instance)))?;
    if r.schema != s.schema {
        return Err(input_error(
            json,
            format!(
                "{file}: rule `{rule}` is over schema `{}`, but instance `{state}` is over `{}`",
                r.schema, s.schema
            ),
        ));
    }
    Ok((r, s))
}

/// Each precondition generator (kept, then deleted) with the name of the element it matched.
pub(crate) fn bindings(rule: &RuleDef, names: &[Vec<String>], m: &Match) -> Vec<(String, String)> {
    rule.bindings(names, m)
}

/// `move(loaf=bread, from=counter, to=stool, r=r)`.
pub(crate) fn step(rule: &RuleDef, names: &[Vec<String>], m: &Match) -> String {
    let b: Vec<String> = bindings(rule, names, m).into_iter().map(|(g, e)| format!("{g}={e}")).collect();
    format!("{}({})", rule.name, b.join(", "))
}

/// The kind of the reasons that `explain` counts apart from gluing, NACs and guards.
fn kind_of(v: &Violation) -> &'static str {
    match v {
        Violation::MergeConflict { .. } => "merge_conflict",
        Violation::Eval { .. } => "eval",
        Violation::Cost { .. } => "cost",
        Violation::Key { .. } => "key",
        _ => "",
    }
}

/// A copy of `x` labelled with the names the CLI prints, for the core's descriptions.
fn with_names(x: &catplan_core::CSet, names: &[Vec<String>]) -> catplan_core::CSet {
    let mut y = x.clone();
    for o in x.schema().obs() {
        for p in x.parts(o) {
            y.set_label(o, p, Some(names[o.idx()][p as usize].as_str().into()));
        }
    }
    y
}

/// Why no candidate is valid: lines for people and a JSON object.
pub(crate) fn explain(
    loaded: &Loaded,
    rule: &RuleDef,
    state: &InstanceDef,
    compiled: &CompiledRule<'_>,
) -> (Vec<String>, Json) {
    let x = &state.cset;
    let s = x.schema();
    let names = element_names(x);
    let l = &rule.rule.lhs();
    let term = |o: catplan_core::ObId, p: u32| rule.lhs_terms[o.idx()][p as usize].clone();
    let rej = compiled.rejections(x);
    let mut lines = Vec::new();
    if rej.candidates == 0 {
        let Some((o, p)) = compiled.stuck_part(x) else {
            return (vec!["the precondition does not map into the state".into()], json!({"kind": "no candidate"}));
        };
        let what = term(o, p);
        let ob = s.ob_name(o);
        if x.n_parts(o) == 0 {
            lines.push(format!("`{}` has no {ob} at all, so nothing can be `{what}`", state.name));
        } else {
            let mut facts: Vec<String> = s
                .homs_out(o)
                .iter()
                .map(|&h| format!("{} = {}", s.hom(h).name, term(s.hom(h).codom, l.subpart(p, h))))
                .collect();
            facts.extend(
                s.attrs_of(o)
                    .iter()
                    .filter(|&&a| !l.attr(p, a).is_var())
                    .map(|&a| format!("{} = {}", s.attr(a).name, l.attr(p, a))),
            );
            let facts = if facts.is_empty() { String::new() } else { format!(" ({})", facts.join(", ")) };
            lines.push(format!(
                "no {ob} of `{}` can be `{what}`{facts} together with the elements chosen before it",
                state.name
            ));
        }
        return (lines, json!({"kind": "no candidate", "generator": what, "ob": ob}));
    }
    let plural = if rej.candidates == 1 { "" } else { "s" };
    lines.push(format!("{} candidate{plural}, all rejected:", rej.candidates));
    let example = |pred: &dyn Fn(&Violation) -> bool| rej.examples.iter().find(|v| pred(v)).cloned();
    let mut reasons = Vec::new();
    if rej.identification > 0 {
        let e = example(&|v| matches!(v, Violation::Identification { .. }));
        let eg = match e {
            Some(Violation::Identification { ob, parts, image }) => format!(
                ": e.g. `{}` and `{}` (at least one deleted) would both be {} {}",
                term(ob, parts.0),
                term(ob, parts.1),
                s.ob_name(ob),
                names[ob.idx()][image as usize]
            ),
            _ => String::new(),
        };
        lines.push(format!("  {} by the identification condition{eg}", rej.identification));
        reasons.push(json!({"kind": "identification", "count": rej.identification}));
    }
    if rej.dangling > 0 {
        let e = example(&|v| matches!(v, Violation::Dangling { .. }));
        let eg = match e {
            Some(Violation::Dangling { hom, part, target }) => {
                let h = s.hom(hom);
                format!(
                    ": e.g. {} {} would point along `{}` at {} {}, which the rule deletes",
                    s.ob_name(h.dom),
                    names[h.dom.idx()][part as usize],
                    h.name,
                    s.ob_name(h.codom),
                    names[h.codom.idx()][target as usize]
                )
            }
            _ => String::new(),
        };
        lines.push(format!("  {} by the dangling condition{eg}", rej.dangling));
        reasons.push(json!({"kind": "dangling", "count": rej.dangling}));
    }
    if rej.attr_conflict > 0 {
        let e = example(&|v| matches!(v, Violation::AttrConflict { .. }));
        let eg = match e {
            Some(Violation::AttrConflict { ob, parts, attr }) => {
                let rn = catplan_lang::names::pattern_names(rule.rule.rhs());
                format!(
                    ": e.g. it would make `{}` and `{}` one element with two values of `{}`",
                    rn[ob.idx()][parts.0 as usize],
                    rn[ob.idx()][parts.1 as usize],
                    s.attr(attr).name
                )
            }
            _ => String::new(),
        };
        lines.push(format!("  {} by conflicting values in the effect{eg}", rej.attr_conflict));
        reasons.push(json!({"kind": "attr_conflict", "count": rej.attr_conflict}));
    }
    let named = |v: &Violation| v.describe_in(&rule.rule, &with_names(x, &names));
    for (count, kind, what) in [
        (rej.merge_conflict, "merge_conflict", "merging elements with different values"),
        (rej.eval, "eval", "a computed value that fails"),
        (rej.cost, "cost", "a cost that fails or is negative"),
        (rej.key, "key", "a key the result would break"),
    ] {
        if count == 0 {
            continue;
        }
        let same = |v: &Violation| kind_of(v) == kind;
        let eg = example(&same).map_or_else(String::new, |v| format!(": e.g. {}", named(&v)));
        lines.push(format!("  {count} by {what}{eg}"));
        reasons.push(json!({"kind": kind, "count": count}));
    }
    // NACs, summed per forbid block.
    let mut by_block: Vec<(catplan_lang::Span, u64)> = Vec::new();
    for (i, &n) in rej.nac.iter().enumerate() {
        let span = rule.nac_spans[i];
        match by_block.iter_mut().find(|(s, _)| *s == span) {
            Some(e) => e.1 += n,
            None => by_block.push((span, n)),
        }
    }
    for (span, n) in by_block.into_iter().filter(|(_, n)| *n > 0) {
        let line = loaded.sources.line_col(span).map_or(0, |lc| lc.line);
        let text = one_line(loaded.sources.snippet(span).unwrap_or(""));
        lines.push(format!("  {n} by the forbid block at line {line}: `{text}`"));
        reasons.push(json!({"kind": "forbid", "count": n, "line": line, "text": text}));
    }
    for (i, &n) in rej.guard.iter().enumerate().filter(|(_, n)| **n > 0) {
        let span = rule.guard_spans[i];
        let line = loaded.sources.line_col(span).map_or(0, |lc| lc.line);
        let text = one_line(loaded.sources.snippet(span).unwrap_or(""));
        lines.push(format!("  {n} by the guard at line {line}: `where {text}`"));
        reasons.push(json!({"kind": "guard", "count": n, "line": line, "text": text}));
    }
    (lines, json!({"kind": "rejected", "candidates": rej.candidates, "reasons": reasons}))
}

/// Text on one line, runs of white space as one space.
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

//! The frame problem of a ground form: the problem with the attributes that some rule changes
//! taken out of the schema (their values live in a ground state's value slots instead), the
//! rules' guards that read them and all updates left out. Grounding matches this problem, so
//! the universe and its actions do not depend on the values that change; the values' part of
//! each action is checked at apply time ([`super::values`]).

use super::values::{var_sources, Source};
use crate::problem::{Forbid, Goal, Problem};
use catplan_core::{AttrId, AttrTypeId, CSet, Expr, Morphism, ObId, Part, Rule, Schema, SchemaBuilder, Value};
use std::borrow::Cow;
use std::sync::Arc;

/// What kept part `k` of a rule's glue gets for attribute `a` from `R`: `None` where the
/// rewrite leaves the value alone, else a constant or a variable of `L` (as the rewrite does:
/// `R`'s variable traced back through the glue, the last glue variable that maps onto it).
pub(super) fn given(rule: &Rule, o: ObId, k: Part, a: AttrId) -> Option<Value> {
    let t = rule.lhs().schema().attr_codom(a);
    match rule.rhs().attr(rule.r().at(o, k), a) {
        Value::Var(j) => {
            let k2 = rule.r().var_component(t).iter().rposition(|v| *v == Value::Var(*j))?;
            Some(rule.l().var_component(t)[k2].clone())
        }
        c => Some(c.clone()),
    }
}

/// Per attribute: whether some rule changes its values (an update, or `R` giving a kept
/// element a value other than the matched one).
pub(crate) fn changing_attrs(problem: &Problem) -> Vec<bool> {
    let s = &problem.schema;
    let mut changing = vec![false; s.attrs().len()];
    for rule in &problem.rules {
        for u in &rule.updates {
            changing[u.attr.idx()] = true;
        }
        for a in s.attrs() {
            let o = s.attr(a).dom;
            let overwrites = rule
                .glue()
                .parts(o)
                .any(|k| given(rule, o, k, a).is_some_and(|v| v != *rule.lhs().attr(rule.l().at(o, k), a)));
            changing[a.idx()] |= overwrites;
        }
    }
    changing
}

/// The problem without the changing attributes, and its initial state.
pub(super) struct Frame<'p> {
    pub(super) problem: Cow<'p, Problem>,
    pub(super) init: Cow<'p, CSet>,
}

/// The frame problem of `problem` from its labelled initial state `init`, or why the values
/// that change cannot live in slots.
pub(super) fn frame_problem<'p>(
    problem: &'p Problem,
    init: &'p CSet,
    changing: &[bool],
) -> Result<Frame<'p>, &'static str> {
    if !changing.contains(&true) {
        return Ok(Frame { problem: Cow::Borrowed(problem), init: Cow::Borrowed(init) });
    }
    let s = &problem.schema;
    let is_changing = |a: AttrId| changing[a.idx()];
    if s.attrs().filter(|&a| is_changing(a)).any(|a| init.parts(s.attr(a).dom).any(|p| init.attr(p, a).is_var())) {
        return Err("an attribute that rules change has an unknown initial value");
    }
    for rule in &problem.rules {
        check_rule(rule, changing)?;
    }
    for goal in std::iter::once(&problem.goal).chain(&problem.avoid) {
        let bound = var_sources(&goal.pattern, changing);
        if goal.forbid.iter().any(|f| extension_reads_changing(&f.pattern, &f.map, changing, &bound)) {
            return Err("a forbidden goal or avoided pattern reads an attribute that rules change");
        }
    }
    let fs = frame_schema(s, changing);
    let goal = |g: &Goal| -> Result<Goal, &'static str> {
        let pattern = retype(&g.pattern, &fs);
        let forbid = g
            .forbid
            .iter()
            .map(|f| {
                let fp = retype(&f.pattern, &fs);
                let map = remap(&f.map, &pattern, &fp)?;
                Ok(Forbid { pattern: fp, map, pins: f.pins.clone() })
            })
            .collect::<Result<_, &'static str>>()?;
        // Hook for goal conditions on values (`where` on a goal): the frame goal must not
        // carry them; `values::PatternValues` grounds them as it grounds rule guards.
        // (The frame has no changing values: the goal's `where` is checked on the slots.)
        Ok(Goal { pattern, pins: g.pins.clone(), forbid, guards: Vec::new() })
    };
    let rules = problem.rules.iter().map(|r| frame_rule(r, &fs, changing)).collect::<Result<_, _>>()?;
    let framed = Problem {
        schema: fs.schema.clone(),
        init: retype(&problem.init, &fs),
        rules,
        goal: goal(&problem.goal)?,
        generator_order: problem.generator_order.clone(),
        named_elements: problem.named_elements,
        avoid: problem.avoid.iter().map(goal).collect::<Result<_, _>>()?,
        derived: Arc::new(catplan_core::DerivedRelations::none(fs.schema.clone())),
    };
    Ok(Frame { problem: Cow::Owned(framed), init: Cow::Owned(retype(init, &fs)) })
}

/// Why a rule's use of changing attributes keeps its values out of slots, if it does.
fn check_rule(rule: &Rule, changing: &[bool]) -> Result<(), &'static str> {
    let s = rule.lhs().schema();
    let has_changing = |o: ObId| s.attrs_of(o).iter().any(|a| changing[a.idx()]);
    let shared = |o: ObId| rule.shared.iter().any(|&(so, ..)| so == o);
    if s.obs().any(|o| has_changing(o) && (!rule.monic.contains(o) || shared(o))) {
        return Err("a rule may match two elements whose attributes change to one");
    }
    let bound = var_sources(rule.lhs(), changing);
    if rule.nacs().iter().any(|n| extension_reads_changing(&n.n, &n.map, changing, &bound)) {
        return Err("a negative condition reads an attribute that rules change");
    }
    Ok(())
}

/// Whether an extension `map: P -> n` of a pattern (`bound`: where `P` binds its variables)
/// asks something of a changing value beyond what `P` asks: a part of `n` outside the image
/// with a constant or a shared variable on a changing attribute, or with a variable that `P`
/// binds only through changing attributes.
fn extension_reads_changing(n: &CSet, map: &Morphism, changing: &[bool], bound: &[Vec<Source>]) -> bool {
    let s = n.schema();
    let (image, image_vars) = map.image();
    let from_slot = |t: AttrTypeId, j: u32| {
        map.var_component(t)
            .iter()
            .enumerate()
            .any(|(i, v)| *v == Value::Var(j) && matches!(bound[t.idx()].get(i), Some(Source::Slot(..))))
    };
    let occurrences = |t: AttrTypeId, j: u32| {
        s.attrs()
            .filter(|&a| s.attr_codom(a) == t)
            .flat_map(|a| n.parts(s.attr(a).dom).map(move |p| (a, p)))
            .filter(|&(a, p)| *n.attr(p, a) == Value::Var(j))
            .count()
    };
    for o in s.obs() {
        for y in n.parts(o).filter(|&y| !image.contains(&(o, y))) {
            for &a in s.attrs_of(o) {
                let t = s.attr_codom(a);
                let reads = match n.attr(y, a) {
                    Value::Var(j) if changing[a.idx()] => image_vars.contains(&(t, *j)) || occurrences(t, *j) > 1,
                    Value::Var(j) => from_slot(t, *j),
                    _ => changing[a.idx()],
                };
                if reads {
                    return true;
                }
            }
        }
    }
    false
}

/// The frame schema, and per attribute that stays its id there.
struct FrameSchema {
    schema: Arc<Schema>,
    attrs: Vec<(AttrId, AttrId)>,
}

/// The schema with the same objects, morphisms and attribute types (same ids) and the
/// attributes that do not change (renumbered in order), without equations.
fn frame_schema(s: &Schema, changing: &[bool]) -> FrameSchema {
    let mut b = SchemaBuilder::new();
    let bug = "a part of a valid schema is valid";
    for o in s.obs() {
        b.add_ob(s.ob_name(o)).expect(bug);
    }
    for h in s.homs() {
        let hom = s.hom(h);
        b.add_hom(&hom.name, hom.dom, hom.codom).expect(bug);
    }
    for t in s.attrtypes() {
        b.add_attrtype(&s.attrtype(t).name, s.attrtype(t).ty).expect(bug);
    }
    let mut attrs = Vec::new();
    for a in s.attrs().filter(|a| !changing[a.idx()]) {
        attrs.push((a, b.add_attr(&s.attr(a).name, s.attr(a).dom, s.attr(a).codom).expect(bug)));
    }
    for u in s.uniques() {
        b.add_unique(u.ob, u.homs.clone()).expect(bug);
    }
    FrameSchema { schema: Arc::new(b.build()), attrs }
}

/// A copy of `x` typed by the frame schema `fs`, with the values of the attributes that stay.
fn retype(x: &CSet, fs: &FrameSchema) -> CSet {
    crate::retype::retype(x, &fs.schema, &fs.attrs)
}

/// A morphism with the same components between the retyped ends.
fn remap(m: &Morphism, dom: &CSet, codom: &CSet) -> Result<Morphism, &'static str> {
    Morphism::new(dom, codom, m.components().to_vec(), m.var_components().to_vec())
        .map_err(|_| "a rule's legs are not natural without the changing attributes")
}

/// A rule typed by the frame schema: the same span and negative conditions, the guards that
/// read only values that never change, no updates.
fn frame_rule(rule: &Rule, fs: &FrameSchema, changing: &[bool]) -> Result<Rule, &'static str> {
    let (lhs, glue, rhs) = (retype(rule.lhs(), fs), retype(rule.glue(), fs), retype(rule.rhs(), fs));
    let (l, r) = (remap(rule.l(), &glue, &lhs)?, remap(rule.r(), &glue, &rhs)?);
    let mut framed = Rule::new(&rule.name, lhs, glue, rhs, l, r)
        .map_err(|_| "a rule is not a rule without the changing attributes")?;
    framed.cost = rule.cost;
    framed.monic = rule.monic.clone();
    framed.shared = rule.shared.clone();
    let bound = var_sources(rule.lhs(), changing);
    if rule.cost_expr.as_ref().is_some_and(|c| reads_slots(c, &bound)) {
        return Err("a rule's cost reads an attribute that rules change");
    }
    framed.cost_expr = rule.cost_expr.clone();
    framed.guards = rule.guards.iter().filter(|g| !reads_slots(g, &bound)).cloned().collect();
    for n in rule.nacs() {
        let nn = retype(&n.n, fs);
        let map = remap(&n.map, framed.lhs(), &nn)?;
        framed.add_nac_with_monic(nn, map, n.monic.clone()).map_err(|_| "a negative condition does not retype")?;
    }
    Ok(if rule.checks_keys() { framed } else { framed.without_keys() })
}

/// Whether an expression reads a variable that its pattern binds only through changing
/// attributes.
pub(super) fn reads_slots(e: &Expr, bound: &[Vec<Source>]) -> bool {
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match e {
            Expr::Const(_) => {}
            Expr::Var(t, i) => {
                if matches!(bound[t.idx()].get(*i as usize), Some(Source::Slot(..))) {
                    return true;
                }
            }
            Expr::Unary(_, a) => stack.push(a),
            Expr::Binary(_, a, b) => stack.extend([&**a, &**b]),
        }
    }
    false
}

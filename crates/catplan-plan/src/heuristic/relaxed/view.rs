//! The problem the relaxation reads: the real one with what the delete relaxation cannot use
//! relaxed away, so that every real plan stays a relaxed plan.
//!
//! - A key (`unique` on some of a relation's legs) forbids a second part agreeing on those
//!   legs: a relaxed state holds both the old fact and the new, so keys are dropped (a
//!   `unique` on all legs stays: it is what identifies a fact).
//! - Where some rule changes an attribute value (`set`, or `R` overwriting a kept variable),
//!   a relaxed state's values are not the real ones: attributes are dropped altogether, and
//!   with them the attribute conditions of patterns, negative conditions (which without their
//!   attributes would forbid more) and the goal's attribute values.
//! - Guards, updates, a goal's forbidden patterns and avoided patterns are left out (each
//!   only rules states or steps out); the relaxation itself reads back the goal's forbidden
//!   patterns that only pin (`pin_forbids` in `relaxed.rs`).
//!
//! A rule that merges kept elements has no relaxation here: merging folds two facts into
//! one, so a state no longer maps into the universe. The heuristics then fall back to
//! estimates that read the state itself ([`super::super::Fallback`]).

use crate::problem::{Goal, Problem};
use catplan_core::{CSet, DerivedRelations, Morphism, ObId, Rule, Schema, SchemaBuilder};
use std::borrow::Cow;
use std::sync::Arc;

/// The problem and initial state the relaxation is built from, or why there is none.
pub(in crate::heuristic) fn relaxed_view<'p>(
    problem: &'p Problem,
    init: &'p CSet,
) -> Result<(Cow<'p, Problem>, Cow<'p, CSet>), String> {
    let flat = with_axioms(problem, conditional_effects(&problem.rules));
    let all = flat.as_deref().unwrap_or(&problem.rules);
    if let Some(r) = all.iter().find(|r| !r.r().is_monic()) {
        return Err(format!("rule `{}` merges kept elements", r.name));
    }
    let s = &problem.schema;
    let drop_attrs = s.attrs().len() > 0 && all.iter().any(changes_attributes);
    let has_keys = s.uniques().iter().any(|u| !on_all_legs(s, u));
    if !drop_attrs && !has_keys {
        return Ok(match flat {
            None => (Cow::Borrowed(problem), Cow::Borrowed(init)),
            Some(rules) => (Cow::Owned(with_rules(problem, rules)), Cow::Borrowed(init)),
        });
    }
    let rs = Arc::new(relaxed_schema(s, drop_attrs));
    let keep = !drop_attrs;
    let rules: Vec<Rule> = all.iter().map(|r| retype_rule(r, &rs, keep)).collect::<Result<_, _>>()?;
    let rules_len = rules.len();
    let goal = Goal {
        pattern: retype(&problem.goal.pattern, &rs),
        pins: problem.goal.pins.clone(),
        forbid: Vec::new(),
        guards: Vec::new(),
    };
    let view = Problem {
        schema: rs.clone(),
        init: retype(&problem.init, &rs),
        rules,
        goal,
        generator_order: generator_orders(problem, rules_len),
        named_elements: problem.named_elements,
        avoid: Vec::new(),
        derived: Arc::new(DerivedRelations::none(rs.clone())),
    };
    Ok((Cow::Owned(view), Cow::Owned(retype(init, &rs))))
}

/// Where some rule has `forall` blocks: every rule without them, then each block as an action
/// of its own at its rule's cost (its rule extended by the block's pattern and effect). In the
/// delete relaxation a block is a conditional effect, and an action per conditional effect,
/// its condition added to the precondition, is Fast Downward's reading (admissible for hmax).
/// The rules keep their indices, so real steps still map to their relaxed actions.
fn conditional_effects(rules: &[Rule]) -> Option<Vec<Rule>> {
    if rules.iter().all(|r| r.blocks().is_empty()) {
        return None;
    }
    let bases = rules.iter().map(|r| r.clone().without_blocks());
    let blocks = rules.iter().flat_map(|r| {
        r.blocks().iter().map(move |b| {
            let mut rule = b.rule().clone();
            rule.cost = r.cost;
            rule
        })
    });
    Some(bases.chain(blocks).collect())
}

/// Where the problem has derived relations: its rules (and blocks) followed by each
/// derivation as a rule of cost 0 that adds its fact, Fast Downward's relaxation of axioms.
/// A negative condition on a derived fact is relaxed by `axioms.rs` (negated axioms) where
/// negated facts are built, and left out otherwise. The view itself derives nothing.
fn with_axioms(problem: &Problem, flat: Option<Vec<Rule>>) -> Option<Vec<Rule>> {
    if problem.derived.is_empty() {
        return flat;
    }
    let mut rules = flat.unwrap_or_else(|| problem.rules.clone());
    rules.extend(problem.derived.derivations().iter().map(|d| d.rule().clone()));
    Some(rules)
}

/// Per rule of the view ([`conditional_effects`]): whether it is a block's rule that the
/// relaxation need not ground, because its rule's own action does all it does. Such a block
/// creates nothing of its own (only deletes, as a frame axiom's "forget the old value"), and
/// deletes no fact of a type some negative condition or goal `forbid` reads (whose absence a
/// deletion would achieve); its action needs all its rule's action needs and adds the same,
/// so hmax, hadd and the relaxed plans are what they were without it.
pub(in crate::heuristic) fn idle_blocks(problem: &Problem) -> Vec<bool> {
    let s = &problem.schema;
    let mut read = vec![false; s.n_obs()];
    // A negative condition or goal forbid reads the parts it adds to its pattern; a negated
    // derived fact is achieved by deleting what its derivations match.
    let mut mark = |n: &CSet, map: &Morphism| {
        for o in s.obs().filter(|&o| n.parts(o).any(|y| !map.component(o).contains(&y))) {
            read[o.idx()] = true;
        }
    };
    let derivations = problem.derived.derivations().iter().map(|d| d.rule());
    for r in problem.rules.iter().flat_map(Rule::and_blocks).chain(derivations.clone()) {
        r.nacs().iter().for_each(|n| mark(&n.n, &n.map));
    }
    problem.goal.forbid.iter().for_each(|f| mark(&f.pattern, &f.map));
    for d in derivations {
        s.obs().filter(|&o| d.lhs().n_parts(o) > 0).for_each(|o| read[o.idx()] = true);
    }
    let mut out = vec![false; problem.rules.len()];
    for r in &problem.rules {
        out.extend(r.blocks().iter().map(|b| {
            let br = b.rule();
            let n = |x: &CSet, o: ObId| i64::from(x.n_parts(o));
            let own = |x: &Rule, o: ObId| (n(x.rhs(), o) - n(x.glue(), o), n(x.lhs(), o) - n(x.glue(), o));
            s.obs().all(|o| {
                let ((made, gone), (base_made, base_gone)) = (own(br, o), own(r, o));
                made == base_made && (gone == base_gone || !read[o.idx()])
            })
        }));
    }
    out
}

/// Per rule, the index in the view of its first block's rule ([`conditional_effects`]).
pub(in crate::heuristic) fn first_blocks(rules: &[Rule]) -> Vec<usize> {
    let mut next = rules.len();
    rules
        .iter()
        .map(|r| {
            let at = next;
            next += r.blocks().len();
            at
        })
        .collect()
}

/// `problem` with other rules (each rule beyond the problem's prints in the default order).
fn with_rules(problem: &Problem, rules: Vec<Rule>) -> Problem {
    let derived = Arc::new(DerivedRelations::none(problem.schema.clone()));
    Problem { generator_order: generator_orders(problem, rules.len()), rules, derived, ..problem.clone() }
}

/// The problem's generator orders for `n` rules (the default order past its own).
fn generator_orders(problem: &Problem, n: usize) -> Vec<Vec<String>> {
    let mut g = problem.generator_order.clone();
    g.resize(n, Vec::new());
    g
}

/// Whether a rule gives some attribute a value other than the one it matched: an update, or
/// `R` overwriting a kept attribute variable with a constant (AlgebraicRewriting's semantics).
pub(crate) fn changes_attributes(rule: &Rule) -> bool {
    let (l, r) = (rule.l().var_components(), rule.r().var_components());
    !rule.updates.is_empty() || l.iter().zip(r).any(|(lv, rv)| lv.iter().zip(rv).any(|(a, b)| !b.is_var() && a != b))
}

/// Whether a `unique` declaration covers every morphism out of its object (set semantics).
pub(crate) fn on_all_legs(s: &Schema, u: &catplan_core::schema::Unique) -> bool {
    let out = s.homs_out(u.ob);
    u.homs.len() == out.len() && out.iter().all(|h| u.homs.contains(h))
}

/// The schema with the same objects and morphisms (same ids), without keys and equations,
/// and with the same attribute types and attributes unless `drop_attrs`.
fn relaxed_schema(s: &Schema, drop_attrs: bool) -> Schema {
    let mut b = SchemaBuilder::new();
    let bug = "a copy of a valid schema is valid";
    for o in s.obs() {
        b.add_ob(s.ob_name(o)).expect(bug);
    }
    for h in s.homs() {
        let hom = s.hom(h);
        b.add_hom(&hom.name, hom.dom, hom.codom).expect(bug);
    }
    for t in s.attrtypes().filter(|_| !drop_attrs) {
        b.add_attrtype(&s.attrtype(t).name, s.attrtype(t).ty).expect(bug);
    }
    for a in s.attrs().filter(|_| !drop_attrs) {
        b.add_attr(&s.attr(a).name, s.attr(a).dom, s.attr(a).codom).expect(bug);
    }
    for u in s.uniques().iter().filter(|u| on_all_legs(s, u)) {
        b.add_unique(u.ob, u.homs.clone()).expect(bug);
    }
    b.build()
}

/// A copy of `x` typed by `s` (the same objects and morphisms), with its attribute variables
/// and values where `s` has the attributes (with the same ids).
fn retype(x: &CSet, s: &Arc<Schema>) -> CSet {
    let attrs: Vec<_> = s.attrs().map(|a| (a, a)).collect();
    crate::retype::retype(x, s, &attrs)
}

/// A rule typed by `s`, without guards and updates; its negative conditions only if the
/// attributes stay (`attrs`).
fn retype_rule(rule: &Rule, s: &Arc<Schema>, attrs: bool) -> Result<Rule, String> {
    let ty = |x: &CSet| retype(x, s);
    let cannot = |e: &dyn std::fmt::Display| format!("rule `{}` cannot be relaxed: {e}", rule.name);
    let (lhs, glue, rhs) = (ty(rule.lhs()), ty(rule.glue()), ty(rule.rhs()));
    let map = |m: &Morphism, codom: &CSet| {
        if attrs {
            Ok(m.clone())
        } else {
            Morphism::new(&glue, codom, m.components().to_vec(), Vec::new()).map_err(|e| cannot(&e))
        }
    };
    let (l, r) = (map(rule.l(), &lhs)?, map(rule.r(), &rhs)?);
    let mut r = Rule::new(&rule.name, lhs, glue, rhs, l, r).map_err(|e| cannot(&e))?;
    r.cost = rule.cost;
    // Without the attributes the cost expression's variables are unbound: its lower bound.
    r.cost_expr = rule.cost_expr.clone().filter(|_| attrs);
    r.monic = rule.monic.clone();
    r.shared = rule.shared.clone();
    if attrs {
        for n in rule.nacs() {
            r.add_nac_with_monic(ty(&n.n), n.map.clone(), n.monic.clone())
                .map_err(|e| format!("rule `{}` cannot be relaxed: {e}", rule.name))?;
        }
    }
    Ok(r)
}

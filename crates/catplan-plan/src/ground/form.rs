//! When a problem has a ground form: fact types, rules that change only facts (read on the
//! frame problem, whose rules change no attribute), and a frame without symmetries (see the
//! [module documentation](super)).

use crate::heuristic::relaxed::{changes_attributes, on_all_legs};
use crate::problem::Problem;
use catplan_core::iso::{colours, is_discrete};
use catplan_core::{CSet, HomId, ObId, Rule};

/// Per object type, its legs if it is a fact type.
pub(super) type Legs = Vec<Option<Vec<HomId>>>;

/// The fact types of `problem` from its initial state `init` (labelled as states are
/// identified), or why it has no ground form.
pub(super) fn fact_legs(problem: &Problem, init: &CSet) -> Result<Legs, &'static str> {
    let legs = fact_types(init);
    if let Some(why) = problem.rules.iter().find_map(|r| rule_obstacle(r, &legs)) {
        return Err(why);
    }
    if !frame_is_rigid(init, &legs) {
        return Err("the frame has interchangeable elements");
    }
    Ok(legs)
}

/// Per object type: its legs if it is a fact type (nothing points at it, no attributes,
/// `unique` on all its morphisms and on no fewer: a key on some legs makes adding a fact
/// depend on the others, which a bit set cannot say).
fn fact_types(x: &CSet) -> Legs {
    let s = x.schema();
    s.obs()
        .map(|o| {
            let out = s.homs_out(o);
            let on_all = |u: &&catplan_core::schema::Unique| on_all_legs(s, u);
            let mut uniques = s.uniques().iter().filter(|u| u.ob == o);
            let unique_on_all = uniques.clone().any(|u| on_all(&u)) && uniques.all(|u| on_all(&u));
            let fact = !out.is_empty() && s.homs_in(o).is_empty() && s.attrs_of(o).is_empty() && unique_on_all;
            fact.then(|| out.to_vec())
        })
        .collect()
}

/// Why a rule keeps the problem out of ground form, if it does.
pub(super) fn rule_obstacle(rule: &Rule, legs: &[Option<Vec<HomId>>]) -> Option<&'static str> {
    let s = rule.lhs().schema();
    let frame_changes = s
        .obs()
        .filter(|o| legs[o.idx()].is_none())
        .any(|o| rule.lhs().n_parts(o) != rule.glue().n_parts(o) || rule.rhs().n_parts(o) != rule.glue().n_parts(o));
    if frame_changes {
        Some("a rule creates or deletes elements other than facts")
    } else if let Some(why) = rule.blocks().iter().find_map(|b| rule_obstacle(b.rule(), legs)) {
        Some(why)
    } else if !rule.updates.is_empty() {
        Some("a rule has attribute updates")
    } else if !rule.r().is_monic() {
        Some("a rule merges kept elements")
    } else if changes_attributes(rule) {
        Some("a rule changes attribute values")
    } else {
        None
    }
}

/// Whether no symmetry of the initial state's frame keeps its labels: its colour refinement
/// tells every frame part apart.
fn frame_is_rigid(init: &CSet, legs: &[Option<Vec<HomId>>]) -> bool {
    let s = init.schema().clone();
    let mut frame = CSet::new(s.clone());
    let is_frame = |o: ObId| legs[o.idx()].is_none();
    for o in s.obs().filter(|&o| is_frame(o)) {
        for p in init.parts(o) {
            let q = frame.add_part(o);
            frame.set_label(o, q, init.label_arc(o, p).cloned());
        }
    }
    for h in s.homs().filter(|&h| is_frame(s.hom(h).dom)) {
        for p in init.parts(s.hom(h).dom) {
            frame.set_subpart(p, h, init.subpart(p, h));
        }
    }
    for t in s.attrtypes() {
        frame.set_n_vars(t, init.n_vars(t));
    }
    for a in s.attrs().filter(|&a| is_frame(s.attr(a).dom)) {
        for p in init.parts(s.attr(a).dom) {
            frame.set_attr(p, a, init.attr(p, a).clone());
        }
    }
    is_discrete(&colours(&frame, true))
}

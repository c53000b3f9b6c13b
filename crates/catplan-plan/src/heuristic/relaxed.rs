//! Relaxed-plan heuristics (hmax, hadd, hFF) on the delete relaxation of the rules.
//!
//! # The relaxation
//! A relaxed rule deletes nothing and ignores negative conditions, the dangling condition and
//! guards, and it matches non-monically: a relaxed state only grows. The elements a relaxed
//! application creates are identified by the rule and the image of its glue K (applying a
//! rule again where its glue sits on the same elements creates nothing new), so the relaxed
//! closure of the initial state — the *universe* — is finite whenever no rule can create
//! elements from elements it created itself without bound (a cap reports the others).
//!
//! The universe is built once, from the initial state: every element of it is a *fact*, every
//! relaxed match of a rule a *ground action* with the facts of its precondition's top parts
//! (parts nothing else in the precondition points at; the rest are implied) as preconditions
//! and the facts it creates as effects. Each search state maps into the universe (a
//! homomorphism, tracked through each rewrite from the rule and the glue's image), so a state
//! is a set of facts and each heuristic value is a Dijkstra-like sweep over the ground actions
//! (the generalised Dijkstra of Keyder and Geffner), as in a classical planner.
//!
//! Matching non-monically keeps the relaxation sound when the identification of created
//! elements folds two real elements into one fact; so hmax is admissible and an infinite value
//! is a proven dead end. Rules that update attributes or merge kept elements have no sound
//! relaxation here and are refused.
//!
//! Only goal-relevant ground actions are built (backward relevance from the goal's pins
//! through the rules' created parts, see `relevant_bindings` for why hmax stays admissible
//! and dead ends stay proven); each rule's relaxed matches are searched from the parts a
//! relevant binding fixes, so the universe of the kitchen with 100 loaves and a goal naming
//! 3 of them grounds `move` for those 3 loaves only.
//!
//! Preferred operators: the actions of the hFF relaxed plan applicable in the state.

use crate::goal::with_pin_labels;
use crate::problem::Problem;
use crate::successor::Successors;
use catplan_core::{pushout, CSet, HomId, HomOptions, Morphism, ObId, ObSet, Part, Rule, SearchPlan, UNDEF};
use rustc_hash::{FxHashMap, FxHashSet};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::ops::ControlFlow;
use std::sync::Arc;
use thiserror::Error;

/// A fact id for a state element the universe does not know (should not happen).
pub(crate) const UNKNOWN_FACT: u32 = u32::MAX;

/// The facts of a state's elements: per object type, per part.
pub(crate) type FactCols = Vec<Arc<Vec<u32>>>;

/// Why the relaxation cannot be built.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum RelaxError {
    /// A rule the relaxation cannot treat soundly.
    #[error("rule `{rule}` {why}; relaxed-plan heuristics do not support it (use blind or goalcount)")]
    Unsupported {
        /// The rule.
        rule: String,
        /// What it does.
        why: String,
    },
    /// The relaxed closure grew past its cap.
    #[error("the delete relaxation has more than {cap} {what} even restricted to goal-relevant actions: the goal involves too many elements, or some rule creates elements from elements it created (use blind or goalcount)")]
    TooLarge {
        /// Facts or actions.
        what: &'static str,
        /// The cap.
        cap: usize,
    },
    /// A relaxed rewrite failed (a bug).
    #[error("relaxed rewrite of `{rule}` failed: {err}")]
    Rewrite {
        /// The rule.
        rule: String,
        /// The error.
        err: String,
    },
}

/// Which relaxed estimate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RelaxedKind {
    Max,
    Add,
    Ff,
}

#[derive(Clone, Debug)]
struct GroundAction {
    /// The rule (`u32::MAX` for a goal action).
    rule: u32,
    cost: f64,
    pre: Box<[u32]>,
    add: Box<[u32]>,
}

/// Per rule: what the relaxation needs to know of its shape.
#[derive(Clone, Debug)]
struct RuleParts {
    /// `L` parts that are images of the glue, `(ob, L part)`, in glue order.
    glue_in_l: Vec<(ObId, Part)>,
    /// Parts the rule creates: `(ob, R part, part of the relaxed effect L +_K R)`.
    added: Vec<(ObId, Part, Part)>,
    /// `L`'s top parts.
    tops: Vec<(ObId, Part)>,
}

/// A search with some precondition parts bound, and the images to run it from.
type BoundPlan = (Vec<(ObId, Part)>, SearchPlan, Vec<Vec<Part>>);

/// A table keyed by rule and a tuple of facts.
type FactTable<V> = FxHashMap<(u32, Box<[u32]>), V>;

/// Caps on the universe.
const MAX_FACTS: usize = 200_000;
const MAX_ACTIONS: usize = 2_000_000;

/// The relaxed universe with its ground actions, and the buffers of one evaluation.
#[derive(Debug)]
pub(crate) struct Relaxation {
    n_facts: usize,
    actions: Vec<GroundAction>,
    /// Fact → actions that have it as a precondition.
    pre_of: Vec<Vec<u32>>,
    action_index: FactTable<u32>,
    creations: FactTable<Box<[u32]>>,
    parts: Vec<RuleParts>,
    offsets: Vec<Vec<usize>>,
    init_facts: FactCols,
    goal_fact: u32,
    /// Facts present in every reachable state (left out of preconditions).
    always: Vec<bool>,
    // Evaluation buffers.
    heap: BinaryHeap<Reverse<(Key, u32)>>,
    marked: Vec<bool>,
    in_plan: Vec<bool>,
    cost: Vec<f64>,
    achiever: Vec<u32>,
    unsat: Vec<u32>,
    acc: Vec<f64>,
}

/// Ordered `f64` for the heap.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Key(f64);
impl Eq for Key {}
impl PartialOrd for Key {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Key {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

/// The parts of a pattern nothing else in it points at, plus parts on cycles no top reaches.
fn tops(x: &CSet) -> Vec<(ObId, Part)> {
    let s = x.schema().clone();
    let mut pointed: Vec<Vec<bool>> = s.obs().map(|o| vec![false; x.n_parts(o) as usize]).collect();
    for h in s.homs() {
        let (d, c) = (s.hom(h).dom, s.hom(h).codom);
        for p in x.parts(d) {
            let y = x.subpart(p, h);
            if y != UNDEF && !(d == c && y == p) {
                pointed[c.idx()][y as usize] = true;
            }
        }
    }
    let mut out: Vec<(ObId, Part)> = Vec::new();
    let mut reached: Vec<Vec<bool>> = s.obs().map(|o| vec![false; x.n_parts(o) as usize]).collect();
    let reach = |o: ObId, p: Part, reached: &mut Vec<Vec<bool>>| {
        let mut stack = vec![(o, p)];
        while let Some((o, p)) = stack.pop() {
            if !std::mem::replace(&mut reached[o.idx()][p as usize], true) {
                for &h in s.homs_out(o) {
                    stack.push((s.hom(h).codom, x.subpart(p, h)));
                }
            }
        }
    };
    for o in s.obs() {
        for p in x.parts(o) {
            if !pointed[o.idx()][p as usize] {
                out.push((o, p));
                reach(o, p, &mut reached);
            }
        }
    }
    for o in s.obs() {
        for p in x.parts(o) {
            if !reached[o.idx()][p as usize] {
                out.push((o, p));
                reach(o, p, &mut reached);
            }
        }
    }
    out
}

/// The relaxed version of a rule: keep all of `L`, add what `R` adds (`L +_K R`).
fn relaxed_rule(rule: &Rule) -> Result<(Rule, Morphism), RelaxError> {
    let err = |e: String| RelaxError::Rewrite { rule: rule.name.clone(), err: e };
    let po = pushout(&rule.glue, &rule.lhs, &rule.rhs, &rule.l, &rule.r).map_err(|e| err(e.to_string()))?;
    let (leg_l, leg_r) = (po.legs[0].clone(), po.legs[1].clone());
    let r = Rule::new(&rule.name, rule.lhs.clone(), rule.lhs.clone(), po.apex, Morphism::identity(&rule.lhs), leg_l)
        .map_err(|e| err(e.to_string()))?;
    Ok((r, leg_r))
}

impl Relaxation {
    /// Builds the universe from the (pin-labelled) initial state.
    pub(crate) fn build(problem: &Problem, init: &CSet, succ: &Successors<'_>) -> Result<Relaxation, RelaxError> {
        let s = problem.schema.clone();
        let mut relaxed = Vec::new();
        let mut parts = Vec::new();
        let mut plans = Vec::new();
        let mut offsets = Vec::new();
        for rule in &problem.rules {
            if !rule.updates.is_empty() {
                return Err(RelaxError::Unsupported { rule: rule.name.clone(), why: "updates attributes".into() });
            }
            if !rule.r.is_monic() {
                return Err(RelaxError::Unsupported { rule: rule.name.clone(), why: "merges kept elements".into() });
            }
            let (rr, leg_r) = relaxed_rule(rule)?;
            let glue_in_l = s
                .obs()
                .flat_map(|o| rule.glue.parts(o).map(move |k| (o, k)))
                .map(|(o, k)| (o, rule.l.at(o, k)))
                .collect();
            let added = s
                .obs()
                .flat_map(|o| rule.rhs.parts(o).map(move |p| (o, p)))
                .filter(|&(o, p)| !rule.glue.parts(o).any(|k| rule.r.at(o, k) == p))
                .map(|(o, p)| (o, p, leg_r.at(o, p)))
                .collect();
            parts.push(RuleParts { glue_in_l, added, tops: tops(&rule.lhs) });
            let mut off = Vec::new();
            let mut n = 0;
            for o in s.obs() {
                off.push(n);
                n += rule.lhs.n_parts(o) as usize;
            }
            offsets.push(off);
            relaxed.push(rr);
        }
        // Facts: the initial state's parts first.
        let mut u = init.clone();
        let mut gid: Vec<Vec<u32>> = Vec::new();
        let mut n_facts = 0u32;
        for o in s.obs() {
            gid.push((0..u.n_parts(o)).map(|i| n_facts + i).collect());
            n_facts += u.n_parts(o);
        }
        let init_facts: FactCols = gid.iter().map(|c| Arc::new(c.clone())).collect();
        let mut actions: Vec<GroundAction> = Vec::new();
        let mut action_index: FactTable<u32> = FxHashMap::default();
        let mut creations: FactTable<Box<[u32]>> = FxHashMap::default();
        let fact_of =
            |gid: &Vec<Vec<u32>>, rule: usize, images: &[Part], o: ObId, x: Part, offsets: &Vec<Vec<usize>>| {
                gid[o.idx()][images[offsets[rule][o.idx()] + x as usize] as usize]
            };
        // Goal relevance: only matches that agree with one of a rule's relevant bindings are
        // grounded (see [`relevant_bindings`]); each binding's search starts from its parts.
        let relevance = relevant_bindings(problem, &parts, &u);
        let relax_opts = HomOptions { monic: ObSet::None, ..Default::default() };
        for (ri, rule) in problem.rules.iter().enumerate() {
            let mut by_shape: Vec<BoundPlan> = Vec::new();
            for b in &relevance[ri] {
                let shape: Vec<(ObId, Part)> = b.iter().map(|&(o, x, _)| (o, x)).collect();
                let values: Vec<Part> = b.iter().map(|&(_, _, v)| v).collect();
                match by_shape.iter_mut().find(|(sh, _, _)| *sh == shape) {
                    Some((_, _, vs)) => vs.push(values),
                    None => {
                        let plan = SearchPlan::compile(&rule.lhs, &relax_opts, &shape);
                        by_shape.push((shape, plan, vec![values]));
                    }
                }
            }
            plans.push(by_shape);
        }
        let mut changed = true;
        while changed {
            changed = false;
            for (ri, rule) in problem.rules.iter().enumerate() {
                let mut found: Vec<Box<[Part]>> = Vec::new();
                for (_, plan, values) in &plans[ri] {
                    for vs in values {
                        let _ = plan.run(&u, vs, None, &mut |a| {
                            let mut v = Vec::with_capacity(rule.lhs.size());
                            for o in s.obs() {
                                for x in rule.lhs.parts(o) {
                                    v.push(a.get(o, x));
                                }
                            }
                            found.push(v.into_boxed_slice());
                            ControlFlow::Continue(())
                        });
                    }
                }
                for images in found {
                    let lkey: Box<[u32]> = images_to_facts(&gid, rule, &images);
                    if action_index.contains_key(&(ri as u32, lkey.clone())) {
                        continue;
                    }
                    let kkey: Box<[u32]> =
                        parts[ri].glue_in_l.iter().map(|&(o, x)| fact_of(&gid, ri, &images, o, x, &offsets)).collect();
                    let add = match creations.get(&(ri as u32, kkey.clone())) {
                        Some(a) => a.clone(),
                        None => {
                            let m = succ.unflatten(ri, &images, &u);
                            let before: Vec<u32> = s.obs().map(|o| u.n_parts(o)).collect();
                            // In place (the universe's columns are not shared): a rewrite
                            // costs what it adds, not the universe's size.
                            let catplan_core::Rewritten { state: new, rhs_images, .. } = relaxed[ri]
                                .rewrite_owned(u, &m)
                                .map_err(|e| RelaxError::Rewrite { rule: rule.name.clone(), err: e.to_string() })?;
                            for o in s.obs() {
                                for _ in before[o.idx()]..new.n_parts(o) {
                                    gid[o.idx()].push(n_facts);
                                    n_facts += 1;
                                }
                            }
                            if n_facts as usize > MAX_FACTS {
                                return Err(RelaxError::TooLarge { what: "facts", cap: MAX_FACTS });
                            }
                            u = new;
                            let add: Box<[u32]> = parts[ri]
                                .added
                                .iter()
                                .map(|&(o, _, p)| gid[o.idx()][rhs_images[o.idx()][p as usize] as usize])
                                .collect();
                            creations.insert((ri as u32, kkey), add.clone());
                            add
                        }
                    };
                    let mut pre: Vec<u32> =
                        parts[ri].tops.iter().map(|&(o, x)| fact_of(&gid, ri, &images, o, x, &offsets)).collect();
                    pre.sort_unstable();
                    pre.dedup();
                    let id = actions.len() as u32;
                    actions.push(GroundAction { rule: ri as u32, cost: rule.cost, pre: pre.into(), add });
                    action_index.insert((ri as u32, lkey), id);
                    if actions.len() > MAX_ACTIONS {
                        return Err(RelaxError::TooLarge { what: "ground actions", cap: MAX_ACTIONS });
                    }
                    changed = true;
                }
            }
        }
        // Goal actions: every relaxed match of the goal (pins respected).
        let goal_fact = n_facts;
        let gp = with_pin_labels(&problem.goal.pattern, &problem.goal.pins);
        let gplan = SearchPlan::compile(&gp, &HomOptions { labels: true, ..Default::default() }, &[]);
        let gtops = tops(&gp);
        let mut seen: FxHashSet<Box<[u32]>> = FxHashSet::default();
        let _ = gplan.run(&u, &[], None, &mut |a| {
            let mut pre: Vec<u32> = gtops.iter().map(|&(o, x)| gid[o.idx()][a.get(o, x) as usize]).collect();
            pre.sort_unstable();
            pre.dedup();
            let pre: Box<[u32]> = pre.into();
            if seen.insert(pre.clone()) {
                actions.push(GroundAction { rule: u32::MAX, cost: 0.0, pre, add: Box::new([goal_fact]) });
            }
            ControlFlow::Continue(())
        });
        // Initial facts of object types no rule deletes are in every reachable state: drop them
        // from preconditions so that no evaluation has to visit them.
        let deletes = |o: ObId| problem.rules.iter().any(|r| r.lhs.parts(o).any(|x| !r.is_kept(o, x)));
        let mut always = vec![false; n_facts as usize + 1];
        for o in s.obs().filter(|&o| !deletes(o)) {
            for &f in init_facts[o.idx()].iter() {
                always[f as usize] = true;
            }
        }
        for a in &mut actions {
            if a.pre.iter().any(|&f| always[f as usize]) {
                a.pre = a.pre.iter().copied().filter(|&f| !always[f as usize]).collect();
            }
        }
        let n_all = n_facts as usize + 1;
        let mut pre_of: Vec<Vec<u32>> = vec![Vec::new(); n_all];
        for (i, a) in actions.iter().enumerate() {
            for &f in a.pre.iter() {
                pre_of[f as usize].push(i as u32);
            }
        }
        let n_actions = actions.len();
        Ok(Relaxation {
            n_facts: n_all,
            actions,
            pre_of,
            action_index,
            creations,
            parts,
            offsets,
            init_facts,
            goal_fact,
            cost: vec![f64::INFINITY; n_all],
            always,
            heap: BinaryHeap::new(),
            marked: vec![false; n_all],
            in_plan: vec![false; n_actions],
            achiever: vec![u32::MAX; n_all],
            unsat: vec![0; n_actions],
            acc: vec![0.0; n_actions],
        })
    }

    /// The number of facts and ground actions (goal actions included).
    pub(crate) fn size(&self) -> (usize, usize) {
        (self.n_facts - 1, self.actions.len())
    }

    /// The facts of the initial state's elements.
    pub(crate) fn init_facts(&self) -> FactCols {
        self.init_facts.clone()
    }

    /// The facts of a successor: the parent's carried through the rewrite, and the facts the
    /// rule creates looked up by the rule and the image of its glue.
    pub(crate) fn child_facts(
        &self,
        parent: &FactCols,
        rule: usize,
        images: &[Part],
        rw: &catplan_core::Rewritten,
        parent_state: &CSet,
    ) -> FactCols {
        let s = parent_state.schema();
        let child = &rw.state;
        let mut touched = vec![false; s.n_obs()];
        for &(o, _) in rw.deleted.iter().chain(rw.added.iter()) {
            touched[o.idx()] = true;
        }
        for &(o, _, _) in rw.moves.iter().chain(rw.merged.iter()) {
            touched[o.idx()] = true;
        }
        let mut out = parent.clone();
        for o in s.obs().filter(|o| touched[o.idx()]) {
            let mut col = vec![UNKNOWN_FACT; child.n_parts(o) as usize];
            let moved = !rw.moves.is_empty() || !rw.merged.is_empty() || !rw.deleted.is_empty();
            for x in parent_state.parts(o) {
                let y = if moved { rw.image_of(o, x) } else { Some(x) };
                if let Some(y) = y {
                    col[y as usize] = parent[o.idx()][x as usize];
                }
            }
            out[o.idx()] = Arc::new(col);
        }
        let fact = |o: ObId, x: Part| parent[o.idx()][images[self.offsets[rule][o.idx()] + x as usize] as usize];
        let kkey: Box<[u32]> = self.parts[rule].glue_in_l.iter().map(|&(o, x)| fact(o, x)).collect();
        if let Some(add) = self.creations.get(&(rule as u32, kkey)) {
            for (&(o, p, _), &f) in self.parts[rule].added.iter().zip(add.iter()) {
                let y = rw.rhs_images[o.idx()][p as usize];
                let col = Arc::make_mut(&mut out[o.idx()]);
                if col[y as usize] == UNKNOWN_FACT {
                    col[y as usize] = f;
                }
            }
        }
        out
    }

    /// Evaluates a state given its facts. Returns the estimate (infinite for a dead end) and,
    /// if asked, the preferred ground actions.
    pub(crate) fn evaluate(&mut self, facts: &FactCols, kind: RelaxedKind, want_preferred: bool) -> (f64, Vec<u32>) {
        self.cost.iter_mut().for_each(|c| *c = f64::INFINITY);
        self.achiever.iter_mut().for_each(|a| *a = u32::MAX);
        for (u, a) in self.unsat.iter_mut().zip(&self.actions) {
            *u = a.pre.len() as u32;
        }
        self.acc.iter_mut().for_each(|a| *a = 0.0);
        let mut heap = std::mem::take(&mut self.heap);
        heap.clear();
        for col in facts {
            for &f in col.iter() {
                if f != UNKNOWN_FACT && !self.always[f as usize] && self.cost[f as usize] > 0.0 {
                    self.cost[f as usize] = 0.0;
                    heap.push(Reverse((Key(0.0), f)));
                }
            }
        }
        for i in 0..self.actions.len() {
            if self.actions[i].pre.is_empty() {
                self.fire(i as u32, &mut heap);
            }
        }
        while let Some(Reverse((Key(c), f))) = heap.pop() {
            if c > self.cost[f as usize] {
                continue;
            }
            if f == self.goal_fact {
                break;
            }
            for k in 0..self.pre_of[f as usize].len() {
                let a = self.pre_of[f as usize][k] as usize;
                self.acc[a] = match kind {
                    RelaxedKind::Max => self.acc[a].max(c),
                    _ => self.acc[a] + c,
                };
                self.unsat[a] -= 1;
                if self.unsat[a] == 0 {
                    self.fire(a as u32, &mut heap);
                }
            }
        }
        self.heap = heap;
        let hval = self.cost[self.goal_fact as usize];
        if !hval.is_finite() || (kind != RelaxedKind::Ff && !want_preferred) {
            return (hval, Vec::new());
        }
        // Extract the relaxed plan (best supporters by the sweep's costs).
        self.marked.iter_mut().for_each(|m| *m = false);
        self.in_plan.iter_mut().for_each(|m| *m = false);
        let mut stack = vec![self.goal_fact];
        let mut total = 0.0;
        let mut preferred = Vec::new();
        while let Some(f) = stack.pop() {
            if self.cost[f as usize] == 0.0 || std::mem::replace(&mut self.marked[f as usize], true) {
                continue;
            }
            let a = self.achiever[f as usize];
            if a == u32::MAX || std::mem::replace(&mut self.in_plan[a as usize], true) {
                continue;
            }
            let act = &self.actions[a as usize];
            if act.rule != u32::MAX {
                total += act.cost;
                if act.pre.iter().all(|&p| self.cost[p as usize] == 0.0) {
                    preferred.push(a);
                }
            }
            stack.extend(act.pre.iter().copied());
        }
        let h = if kind == RelaxedKind::Ff { total } else { hval };
        (h, preferred)
    }

    fn fire(&mut self, a: u32, heap: &mut BinaryHeap<Reverse<(Key, u32)>>) {
        let act = &self.actions[a as usize];
        let c = act.cost + self.acc[a as usize];
        for &g in act.add.iter() {
            if c < self.cost[g as usize] {
                self.cost[g as usize] = c;
                self.achiever[g as usize] = a;
                heap.push(Reverse((Key(c), g)));
            }
        }
    }

    /// The ground action of a real match (images in the parent state), if the universe has it.
    pub(crate) fn action_of(&self, rule: usize, images: &[Part], facts: &FactCols, lhs: &Rule) -> Option<u32> {
        let key = images_to_facts_cols(facts, lhs, images);
        self.action_index.get(&(rule as u32, key)).copied()
    }
}

/// The facts of a flat match's images (universe ids).
fn images_to_facts(gid: &[Vec<u32>], rule: &Rule, images: &[Part]) -> Box<[u32]> {
    let s = rule.lhs.schema();
    let mut out = Vec::with_capacity(images.len());
    let mut i = 0;
    for o in s.obs() {
        for _ in rule.lhs.parts(o) {
            out.push(gid[o.idx()][images[i] as usize]);
            i += 1;
        }
    }
    out.into()
}

/// As [`images_to_facts`], from a state's fact columns.
fn images_to_facts_cols(facts: &FactCols, rule: &Rule, images: &[Part]) -> Box<[u32]> {
    let s = rule.lhs.schema();
    let mut out = Vec::with_capacity(images.len());
    let mut i = 0;
    for o in s.obs() {
        for _ in rule.lhs.parts(o) {
            out.push(facts[o.idx()][images[i] as usize]);
            i += 1;
        }
    }
    out.into()
}

/// A relevant-fact template: the facts of type `.0` whose hom `h` points at the universe
/// element `x`, for each `(h, x)` in `.1` (no constraint: every fact of the type).
type Template = (ObId, Vec<(HomId, Part)>);

/// A partial match of a rule's precondition: `(object type, L part, universe element)`.
type Binding = Vec<(ObId, Part, Part)>;

/// Templates beyond this many stop the analysis; every rule is then treated as relevant
/// (correct, only slower).
const MAX_TEMPLATES: usize = 10_000;

/// Extends a partial assignment of `pattern`'s parts to universe elements along the homs
/// (`x ↦ e` forces `x.h ↦ e.h`). `None` when two paths force different elements on one part.
fn propagate(pattern: &CSet, u: &CSet, seeds: &[(ObId, Part, Part)]) -> Option<Vec<Vec<Part>>> {
    let s = pattern.schema();
    let mut det: Vec<Vec<Part>> = s.obs().map(|o| vec![UNDEF; pattern.n_parts(o) as usize]).collect();
    let mut stack = Vec::new();
    for &(o, p, e) in seeds {
        match det[o.idx()][p as usize] {
            UNDEF => {
                det[o.idx()][p as usize] = e;
                stack.push((o, p));
            }
            v if v != e => return None,
            _ => {}
        }
    }
    while let Some((o, p)) = stack.pop() {
        let e = det[o.idx()][p as usize];
        for &h in s.homs_out(o) {
            let c = s.hom(h).codom;
            let (q, v) = (pattern.subpart(p, h), u.subpart(e, h));
            if q == UNDEF || v == UNDEF {
                continue;
            }
            match det[c.idx()][q as usize] {
                UNDEF => {
                    det[c.idx()][q as usize] = v;
                    stack.push((c, q));
                }
                w if w != v => return None,
                _ => {}
            }
        }
    }
    Some(det)
}

/// The template of a pattern's top part: its type, with the homs whose targets are determined.
fn template_of(pattern: &CSet, det: &[Vec<Part>], o: ObId, p: Part) -> Template {
    let s = pattern.schema();
    let cons = s
        .homs_out(o)
        .iter()
        .filter_map(|&h| {
            let q = pattern.subpart(p, h);
            (q != UNDEF).then(|| det[s.hom(h).codom.idx()][q as usize]).filter(|&v| v != UNDEF).map(|v| (h, v))
        })
        .collect();
    (o, cons)
}

/// Goal relevance (backward, lifted): per rule, the partial matches ([`Binding`]s) that a
/// ground action must extend to be worth grounding; an empty binding admits every match, no
/// binding at all means the rule is never grounded.
///
/// Relevant facts are described by [`Template`]s. The goal's templates are its top parts
/// with every hom whose target the pins determine (a pinned part matches the one initial
/// element with its label; a determined part determines what its homs point at). A rule
/// regresses a template `(o, C)` through each part `p` of type `o` it creates: for each
/// `(h, x)` in `C` with `p.h` a kept part, that kept part must match `x`; the binding is
/// everything this determines in the precondition `L`, and the templates of `L`'s top parts
/// under it are relevant in turn. To a fixpoint.
///
/// Why this keeps the heuristics right. The sweep gives the goal fact the cost of its
/// cheapest relaxed derivation, and a derivation uses only actions that add, directly or
/// through a chain of preconditions, a precondition of the goal: the backward-relevant
/// actions. Each of those extends some binding: by induction along the chain, a relevant fact
/// matches a template (the goal's preconditions do by construction; a fact that action `a`
/// creates through part `p` has `f.h` = the image of `p.h`, which for a kept `p.h` is the
/// match's image of that part, so `a`'s match agrees with the regressed binding, and `a`'s
/// preconditions match the regressed templates since their determined homs are computed
/// from the same match). So dropping the others leaves the goal's cost, and every relaxed
/// plan of it, unchanged: hmax stays admissible, hadd and hFF are what they were, and an
/// infinite value still proves a dead end, because forward reachability within the relevant
/// actions reaches every relevant fact the full closure reaches (a relevant fact's achiever is
/// itself relevant). Facts of real states that no relevant action creates are unknown to the
/// universe and ignored, which is sound for the same reason. Templates are an
/// over-approximation (attributes and non-kept targets are not tracked), which only costs
/// speed; past [`MAX_TEMPLATES`] every rule counts as relevant.
fn relevant_bindings(problem: &Problem, parts: &[RuleParts], u: &CSet) -> Vec<Vec<Binding>> {
    let s = &problem.schema;
    let all = || problem.rules.iter().map(|_| vec![Vec::new()]).collect();
    // Goal templates from the pins.
    let gp = &problem.goal.pattern;
    let mut seeds = Vec::new();
    for pin in &problem.goal.pins {
        let mut hits = u.parts(pin.ob).filter(|&e| u.label(pin.ob, e) == Some(pin.label.as_str()));
        if let (Some(e), None) = (hits.next(), hits.next()) {
            seeds.push((pin.ob, pin.part, e));
        }
    }
    let Some(gdet) = propagate(gp, u, &seeds) else { return all() };
    let mut templates: Vec<Template> = Vec::new();
    let add_template = |templates: &mut Vec<Template>, t: Template| {
        // Skip a template that an existing one (fewer constraints, all shared) subsumes.
        if !templates.iter().any(|(o, c)| *o == t.0 && c.iter().all(|x| t.1.contains(x))) {
            templates.push(t);
        }
    };
    for (o, p) in tops(gp) {
        add_template(&mut templates, template_of(gp, &gdet, o, p));
    }
    let mut bindings: Vec<Vec<Binding>> = problem.rules.iter().map(|_| Vec::new()).collect();
    let mut i = 0;
    while i < templates.len() {
        if templates.len() > MAX_TEMPLATES {
            return all();
        }
        let (o, cons) = templates[i].clone();
        i += 1;
        for (ri, rule) in problem.rules.iter().enumerate() {
            for &(_, p, _) in parts[ri].added.iter().filter(|a| a.0 == o) {
                let mut seeds = Vec::new();
                for &(h, x) in &cons {
                    let c = s.hom(h).codom;
                    let y = rule.rhs.subpart(p, h);
                    if let Some(k) = rule.glue.parts(c).find(|&k| rule.r.at(c, k) == y) {
                        seeds.push((c, rule.l.at(c, k), x));
                    }
                }
                let Some(det) = propagate(&rule.lhs, u, &seeds) else { continue };
                let b: Binding = s
                    .obs()
                    .flat_map(|ob| rule.lhs.parts(ob).map(move |x| (ob, x)))
                    .filter(|&(ob, x)| det[ob.idx()][x as usize] != UNDEF)
                    .map(|(ob, x)| (ob, x, det[ob.idx()][x as usize]))
                    .collect();
                if bindings[ri].contains(&b) {
                    continue;
                }
                bindings[ri].push(b);
                for &(to, tp) in &parts[ri].tops {
                    add_template(&mut templates, template_of(&rule.lhs, &det, to, tp));
                }
            }
        }
    }
    // An empty binding admits every match: the others add nothing.
    for bs in &mut bindings {
        if bs.iter().any(|b| b.is_empty()) {
            *bs = vec![Vec::new()];
        }
    }
    bindings
}

//! Relaxed-plan heuristics (hmax, hadd, hFF) on the delete relaxation of the rules.
//!
//! # The relaxation
//! A relaxed rule deletes nothing and ignores the dangling condition, guards and negative
//! conditions other than the single-fact ones of [`negation`] (those become negated facts,
//! held where their fact is absent and added by the actions that delete it), and it matches
//! non-monically: a relaxed state only grows. The elements a relaxed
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
//! is a proven dead end. The relaxation reads the problem through [`view`]: keys, and where
//! attribute values change the attributes, are relaxed away first; a problem whose rules
//! merge kept elements has no relaxation (the heuristics fall back, see [`super::Fallback`]).
//!
//! Only goal-relevant ground actions are built (backward relevance from the goal's pins
//! through the rules' created parts, see `relevant_bindings` for why hmax stays admissible
//! and dead ends stay proven); each rule's relaxed matches are searched from the parts a
//! relevant binding fixes, so the universe of the kitchen with 100 loaves and a goal naming
//! 3 of them grounds `move` for those 3 loaves only.
//!
//! Preferred operators: the actions of the hFF relaxed plan applicable in the state.
//!
//! # Layout
//! The ground actions are stored flat: their preconditions, and per fact the actions it is a
//! precondition of, as compressed rows ([`Rows`]); per action, a 16-byte [`Slot`] holds what
//! a sweep counts and sums and where the action's effects start in one array of them all, so
//! reaching a precondition touches one cache line. A sweep resets the slots and takes facts
//! from a radix heap ([`Queue`]) in the order a binary heap of `(cost, fact)` would, so ties
//! fall as they always did.
//!
//! The universe is built rule by rule to a fixpoint, and a rule is searched again only after
//! a rewrite changed the universe. Most relaxed applications create only elements that exist
//! already (a new part of a relation declared `unique` is merged into its duplicate); where
//! every part a rule creates is such a relation, its applications look the duplicates up
//! ([`probe`]) and rewrite only when one is missing.

use crate::limits::Clock;
use crate::problem::Problem;
use crate::successor::Successors;
use catplan_core::{pushout, CSet, HomId, HomOptions, Morphism, ObId, ObSet, Part, Rule, SearchPlan, UNDEF};
use rustc_hash::{FxHashMap, FxHashSet};
use smallvec::SmallVec;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::ops::ControlFlow;
use std::sync::Arc;
use std::time::Instant;
use thiserror::Error;

pub(crate) use crate::rows::Rows;

mod axioms;
mod blocks;
mod goal;
mod goal_absence;
mod interval;
mod negation;
mod numeric;
mod relevance;
mod split;
mod view;

pub(crate) use numeric::Reading;
pub(crate) use view::{changes_attributes, on_all_legs};

use blocks::BlockBases;
use goal::GoalMatches;
use goal_absence::{goal_absences, GoalAbsence};
use negation::{add_negations, forbidden_facts, Forbidden, Grounded};
use numeric::{Numeric, Reach};
use relevance::{relevant_bindings, Binding};
use split::{split, SplitGrounding};

/// A goal `forbid` that only pins goal elements (`forbid { r = @hall }`): the goal parts and the
/// labels they must not all carry.
type PinForbid = Vec<(ObId, Part, Arc<str>)>;

/// The goal's `forbid` blocks that add no element, equation or value to the goal, only pins:
/// a relaxed goal match that carries all of a block's pins is forbidden as a real one is. (A
/// state maps into the universe keeping its initial elements' labels and giving created
/// elements none, so a real match away from a pin stays away from it in the universe; blocks
/// that add anything else are left out, as before.)
fn pin_forbids(goal: &crate::problem::Goal) -> Vec<PinForbid> {
    let g = &goal.pattern;
    let s = g.schema();
    let only_pins = |f: &crate::problem::Forbid| {
        let bijective = s.obs().all(|o| {
            let c = f.map.component(o);
            let mut seen = vec![false; f.pattern.n_parts(o) as usize];
            c.len() == seen.len() && c.iter().all(|&p| !std::mem::replace(&mut seen[p as usize], true))
        });
        let same_values = s
            .attrs()
            .all(|a| g.parts(s.attr(a).dom).all(|x| f.pattern.attr(f.map.at(s.attr(a).dom, x), a) == g.attr(x, a)));
        bijective && same_values
    };
    let preimage = |f: &crate::problem::Forbid, o: ObId, p: Part| f.map.component(o).iter().position(|&y| y == p);
    goal.forbid
        .iter()
        .filter(|f| only_pins(f))
        .map(|f| {
            f.pins
                .iter()
                .filter_map(|pin| Some((pin.ob, preimage(f, pin.ob, pin.part)? as Part, Arc::from(pin.label.as_str()))))
                .collect()
        })
        .collect()
}

/// A fact id for a state element the universe does not know (should not happen).
pub(crate) const UNKNOWN_FACT: u32 = u32::MAX;

/// The facts of a state's elements: per object type, per part.
pub(crate) type FactCols = Vec<Arc<Vec<u32>>>;

/// Why the relaxation cannot be built (the heuristics then fall back, see
/// [`super::Fallback`]).
#[derive(Clone, Debug, Error, PartialEq)]
pub(crate) enum RelaxError {
    /// A problem the relaxation cannot treat soundly (it merges kept elements).
    #[error("{0}")]
    Unsupported(String),
    /// The time limit ran out while the relaxation was built.
    #[error("the time limit ran out while the delete relaxation was built")]
    Deadline,
    /// The relaxed closure grew past its cap.
    #[error("the delete relaxation has more than {cap} {what} even restricted to goal-relevant actions: the goal involves too many elements, or some rule creates elements from elements it created")]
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

/// Per rule: what the relaxation needs to know of its shape.
#[derive(Clone, Debug)]
pub(super) struct RuleParts {
    /// `L` parts that are images of the glue, `(ob, L part)`, in glue order.
    glue_in_l: Vec<(ObId, Part)>,
    /// Parts the rule creates: `(ob, R part, part of the relaxed effect L +_K R)`.
    added: Vec<(ObId, Part, Part)>,
    /// `L`'s top parts.
    tops: Vec<(ObId, Part)>,
    /// All `L` parts, type by type: the order of a flat match's images.
    flat: Vec<(ObId, Part)>,
    /// The `L` parts the rule deletes.
    deleted: Vec<(ObId, Part)>,
    /// The NACs that forbid one fact each (see [`negation`]).
    forbidden: Vec<Forbidden>,
    /// Indices into `flat` of the parts whose facts key the rule's ground actions: all of
    /// them, or the head of a [`Split`].
    key: Vec<usize>,
    /// Indices into `glue_in_l` of the parts whose facts key what an application creates.
    ckey: Vec<usize>,
}

impl RuleParts {
    /// The `L` parts whose facts key what an application creates (`ckey` of `glue_in_l`).
    fn creation_key(&self) -> impl Iterator<Item = (ObId, Part)> + '_ {
        self.ckey.iter().map(|&i| self.glue_in_l[i])
    }
}

/// A search with some precondition parts bound, and the images to run it from.
type BoundPlan = (Vec<(ObId, Part)>, SearchPlan, Vec<Vec<Part>>);

/// A table keyed by a tuple of facts (one per rule).
type FactTable<V> = FxHashMap<Box<[u32]>, V>;

/// Caps on the universe.
const MAX_FACTS: usize = 200_000;
const MAX_ACTIONS: usize = 2_000_000;

/// How many times the ground actions of the plain relaxation the relaxation with negated facts
/// may have. The absences that negative conditions make relevant cost next to nothing on
/// Taskography (124,703 actions become 124,705 on v3 problem 0) but ground every move of every
/// loaf in the kitchen, whose "nothing on the loaf" makes clearing any loaf relevant (43,924
/// actions become 1.46 M for 100 loaves); past this factor the plain relaxation is used.
const NEGATION_GROWTH: usize = 2;

/// The relaxed universe with its ground actions, and the buffers of one evaluation.
#[derive(Debug)]
pub(crate) struct Relaxation {
    n_facts: usize,
    /// Per ground action: its preconditions.
    pre: Rows,
    /// Per ground action: how many preconditions it has.
    n_pre: Vec<u32>,
    /// Per ground action: the cost the heuristics count (the given one, or adapted).
    costs: ActionCosts,
    /// Per ground action: its given cost.
    given: ActionCosts,
    /// The effects of all ground actions, each action's in the range its [`Slot`] gives.
    add: Vec<u32>,
    /// The ground actions without preconditions.
    no_pre: Vec<u32>,
    /// Per fact: the actions that have it as a precondition.
    pre_of: Rows,
    /// Per rule: its ground actions by the facts of their matches.
    action_index: Vec<FactTable<u32>>,
    /// Per rule: the facts its relaxed applications create, by the facts of the glue's image.
    creations: Vec<FactTable<Box<[u32]>>>,
    /// Per rule of the problem, the relaxed rule of its first `forall` block (its conditional
    /// effects follow the problem's rules, [`view`]).
    first_block: Vec<usize>,
    /// What the block actions name as preferred operators ([`blocks`]).
    blocks: BlockBases,
    /// The view's first derivation: actions of it and the rules after it are axioms'.
    axioms_from: u32,
    parts: Vec<RuleParts>,
    offsets: Vec<Vec<usize>>,
    init_facts: FactCols,
    goal_fact: u32,
    /// The negated facts `(f, ¬f)`: `¬f` holds where `f` does not.
    negated: Vec<(u32, u32)>,
    /// Per fact: whether it is a negated fact the goal needs ([`goal_absence`]), which even
    /// an evaluation without negative conditions reads.
    goal_negation: Vec<bool>,
    /// Facts present in every reachable state (left out of preconditions).
    always: Vec<bool>,
    // Evaluation buffers.
    queue: Queue,
    marked: Vec<bool>,
    in_plan: Vec<bool>,
    /// Per relaxed action: whether the real step it names ([`blocks`]) is counted already (a
    /// step's conditional effects count once, as Fast Downward counts an operator once).
    counted: Vec<bool>,
    cost: Vec<f64>,
    achiever: Vec<u32>,
    /// Per ground action, and one more to end the last one's effects.
    slots: Vec<Slot>,
    /// The universe as a C-set, and each of its parts' fact, for looking facts up by legs.
    universe: CSet,
    universe_facts: Vec<Vec<u32>>,
    /// The auxiliary facts of split rules ([`split`]): no state holds them, so they are no
    /// landmarks.
    auxiliary: Vec<bool>,
    /// Per ground action of a rule: the rule, and the facts of the parts that key it.
    action_rule: Vec<u32>,
    action_facts: Rows,
    /// The guards and updates on numbers, where the relaxation sees them ([`numeric`]).
    numeric: Option<Box<Numeric>>,
    /// Per object type: whether its facts are derived (recomputed in every state).
    derived: Vec<bool>,
    /// Per fact of a universe element: the element (to look derived facts up by their legs).
    elem_of: Vec<Part>,
}

/// A ground action during a sweep: how many of its preconditions are not reached yet and the
/// costs of those reached, combined (summed for hadd and hFF; unused by hmax); and where its
/// effects start in `add` (they end where the next action's start). Reaching a precondition
/// touches this one slot (16 bytes, aligned not to straddle cache lines), not several arrays.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
struct Slot {
    gathered: f64,
    unsat: u32,
    add_start: u32,
}

/// The costs of the ground actions: one number when the rules all cost the same.
#[derive(Clone, Debug)]
struct ActionCosts {
    /// The goal actions (cost 0) come last, from this one on.
    first_goal: usize,
    /// The cost of every rule's actions, if the rules all cost the same.
    same: Option<f64>,
    /// Otherwise, each action's cost.
    each: Vec<f64>,
}

impl ActionCosts {
    /// The costs of ground actions costing `each` (the goal actions last, from `first_goal`).
    fn new(each: Vec<f64>, first_goal: usize) -> ActionCosts {
        let rules = &each[..first_goal];
        let same = rules.first().copied().filter(|&c| rules.iter().all(|&r| r == c));
        ActionCosts { first_goal, same, each: if same.is_some() { Vec::new() } else { each } }
    }

    /// The cost of ground action `a`.
    fn of(&self, a: usize) -> f64 {
        match self.same {
            Some(c) if a < self.first_goal => c,
            Some(_) => 0.0,
            None => self.each[a],
        }
    }
}

/// The sweep's queue of facts by cost: a radix heap, which needs every cost pushed to be at
/// least the last one popped (the sweep's costs only grow). Pops in order of cost, then of
/// fact, like a binary heap of `(cost, fact)` pairs.
#[derive(Debug)]
struct Queue {
    /// The key of the last pop.
    last: u64,
    /// The facts keyed `last`, a min-heap.
    now: BinaryHeap<Reverse<u32>>,
    /// `(key, fact)`s by the highest bit in which the key differs from `last`, plus one.
    buckets: Vec<Vec<(u64, u32)>>,
}

impl Queue {
    /// An empty queue.
    fn new() -> Queue {
        Queue { last: 0, now: BinaryHeap::new(), buckets: vec![Vec::new(); 65] }
    }

    /// Empties the queue.
    fn clear(&mut self) {
        self.last = 0;
        self.now.clear();
        self.buckets.iter_mut().for_each(Vec::clear);
    }

    /// Adds a fact at a cost.
    fn push(&mut self, c: f64, f: u32) {
        let k = Self::key(c);
        debug_assert!(k >= self.last, "the sweep's costs only grow");
        self.push_key(k, f);
    }

    /// Removes the cheapest fact (the smallest of the cheapest), with its cost.
    fn pop(&mut self) -> Option<(f64, u32)> {
        if self.now.is_empty() {
            // The cheapest bucket's smallest key is the next; its other keys now differ from
            // it in lower bits only, so they all move to lower buckets.
            let i = self.buckets.iter().position(|b| !b.is_empty())?;
            let mut items = std::mem::take(&mut self.buckets[i]);
            self.last = items.iter().map(|&(k, _)| k).min()?;
            for (k, f) in items.drain(..) {
                self.push_key(k, f);
            }
            self.buckets[i] = items;
        }
        let Reverse(f) = self.now.pop()?;
        Some((Self::cost(self.last), f))
    }

    /// [`Queue::push`] with the key already made.
    fn push_key(&mut self, k: u64, f: u32) {
        if k == self.last {
            self.now.push(Reverse(f));
        } else {
            self.buckets[(64 - (k ^ self.last).leading_zeros()) as usize].push((k, f));
        }
    }

    /// A key that orders as [`f64::total_cmp`] orders the costs.
    fn key(c: f64) -> u64 {
        let b = c.to_bits();
        if b >> 63 == 1 {
            !b
        } else {
            b | 1 << 63
        }
    }

    /// The cost of a key.
    fn cost(k: u64) -> f64 {
        f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
    }
}

/// How to see, without rewriting, what a relaxed application of a rule creates when all of
/// it exists already: per created part, the legs of its `unique` declaration, each with the
/// type and the precondition part it points at.
type Probe = Vec<Vec<(HomId, ObId, Part)>>;

/// The [`Probe`] of a rule, if it has one: every part the rule creates is of a type declared
/// `unique` exactly once, on legs that all point at kept parts, and no part of its relaxed
/// effect carries attributes. An application whose created parts all have duplicates then
/// merges them into those and leaves the universe as it was.
fn probe(rule: &Rule, relaxed: &Rule, added: &[(ObId, Part, Part)]) -> Option<Probe> {
    let s = rule.lhs().schema();
    if s.obs().any(|o| !s.attrs_of(o).is_empty() && relaxed.rhs().n_parts(o) > 0) {
        return None;
    }
    let legs = |o: ObId, p: Part| -> Option<Vec<(HomId, ObId, Part)>> {
        let mut uniques = s.uniques().iter().filter(|u| u.ob == o && !u.is_key(s));
        let (Some(u), None) = (uniques.next(), uniques.next()) else { return None };
        if u.homs.is_empty() {
            return None;
        }
        let kept = |h: HomId| {
            let (c, y) = (s.hom(h).codom, rule.rhs().subpart(p, h));
            rule.glue().parts(c).find(|&k| rule.r().at(c, k) == y).map(|k| (h, c, rule.l().at(c, k)))
        };
        u.homs.iter().map(|&h| kept(h)).collect()
    };
    added.iter().map(|&(o, p, _)| legs(o, p)).collect()
}

/// The parts of `u` that a relaxed application at `images` (flat, `offsets` per type) would
/// merge its created parts into, if each has a duplicate there; the rewrite keeps the first
/// one of its first leg's preimages, so that one is taken.
fn existing_duplicates(u: &CSet, probe: Option<&Probe>, images: &[Part], offsets: &[usize]) -> Option<Vec<Part>> {
    let target = |c: ObId, x: Part| images[offsets[c.idx()] + x as usize];
    probe?
        .iter()
        .map(|legs| {
            let (&(first, c, x), rest) = legs.split_first()?;
            u.incident(target(c, x), first)
                .iter()
                .copied()
                .find(|&y| rest.iter().all(|&(h, c, x)| u.subpart(y, h) == target(c, x)))
        })
        .collect()
}

/// The parts of `u` a relaxed application at match `m` merges its created parts into, if it
/// creates nothing (the check of [`existing_duplicates`] in debug builds).
fn created_in_place(
    relaxed: &Rule,
    u: &CSet,
    m: &catplan_core::Match,
    added: &[(ObId, Part, Part)],
) -> Option<Vec<Part>> {
    let rw = relaxed.rewrite(u, m).ok().filter(|rw| rw.added.is_empty())?;
    Some(added.iter().map(|&(o, _, p)| rw.rhs_images[o.idx()][p as usize]).collect())
}

/// Numbers the elements a relaxed rewrite added as new facts. Returns the grown universe and
/// the facts of the parts the rule creates (`added`).
fn number_new_facts(
    rw: catplan_core::Rewritten,
    gid: &mut [Vec<u32>],
    n_facts: &mut u32,
    added: &[(ObId, Part, Part)],
) -> Result<(CSet, Box<[u32]>), RelaxError> {
    let catplan_core::Rewritten { state: new, rhs_images, .. } = rw;
    for o in new.schema().obs() {
        for _ in gid[o.idx()].len() as u32..new.n_parts(o) {
            gid[o.idx()].push(*n_facts);
            *n_facts += 1;
        }
    }
    if *n_facts as usize > MAX_FACTS {
        return Err(RelaxError::TooLarge { what: "facts", cap: MAX_FACTS });
    }
    let created = added.iter().map(|&(o, _, p)| gid[o.idx()][rhs_images[o.idx()][p as usize] as usize]).collect();
    Ok((new, created))
}

/// The searches of `pattern` (a sub-pattern of a rule's `L` whose flat index `i` is part
/// `sub[i]`, `UNDEF` if absent) from each relevant binding restricted to it, grouped by the
/// parts they bind.
fn bound_plans(
    pattern: &CSet,
    flat: &[(ObId, Part)],
    sub: &[Part],
    bindings: &[Vec<(ObId, Part, Part)>],
) -> Vec<BoundPlan> {
    let opts = HomOptions { monic: ObSet::None, ..Default::default() };
    let mut by_shape: Vec<BoundPlan> = Vec::new();
    for b in bindings {
        let here = b.iter().filter_map(|&(o, x, v)| {
            let i = flat.iter().position(|&q| q == (o, x))?;
            (sub[i] != UNDEF).then_some((o, sub[i], v))
        });
        let (shape, values): (Vec<(ObId, Part)>, Vec<Part>) = here.map(|(o, x, v)| ((o, x), v)).unzip();
        match by_shape.iter_mut().find(|(sh, _, _)| *sh == shape) {
            Some((_, _, vs)) if vs.contains(&values) => {}
            Some((_, _, vs)) => vs.push(values),
            None => {
                let plan = SearchPlan::compile(pattern, &opts, &shape);
                by_shape.push((shape, plan, vec![values]));
            }
        }
    }
    by_shape
}

/// Per rule, its [`Split`] if it has one that pays, with its searches; a split rule's ground
/// actions are keyed by its head's facts (`key`, `ckey`).
fn splits_of(
    problem: &Problem,
    parts: &mut [RuleParts],
    relevance: &[Vec<Binding>],
    init: &CSet,
    probes: &[Option<Probe>],
    (from, whole): (f64, &[bool]),
    clock: &Clock,
) -> Result<Vec<Option<SplitGrounding>>, RelaxError> {
    let s = &problem.schema;
    let mut fluent = vec![false; s.n_obs()];
    for rp in parts.iter() {
        rp.added.iter().map(|a| a.0).chain(rp.deleted.iter().map(|d| d.0)).for_each(|o| fluent[o.idx()] = true);
    }
    let sizes: Vec<f64> = s.obs().map(|o| f64::from(init.n_parts(o))).collect();
    let mut out = Vec::new();
    for (ri, rule) in problem.rules.iter().enumerate() {
        if clock.expired_now() {
            return Err(RelaxError::Deadline);
        }
        let rp = &mut parts[ri];
        let bindings = &relevance[ri];
        // (A cost read from the match needs the whole match: such rules are not split.)
        // (Nor are rules with numeric conditions or effects, which read the whole match too.)
        if probes[ri].is_none()
            || !rp.forbidden.is_empty()
            || bindings.is_empty()
            || !rule.has_fixed_cost()
            || whole[ri]
        {
            out.push(None);
            continue;
        }
        let bound: Vec<bool> = rp
            .flat
            .iter()
            .map(|&(o, x)| bindings.iter().all(|b| b.iter().any(|&(bo, bx, _)| (bo, bx) == (o, x))))
            .collect();
        let Some(sp) = split(rule, rp, (&bound, &fluent, &sizes), from) else {
            out.push(None);
            continue;
        };
        let head: Vec<(ObId, Part)> = sp.head.iter().map(|&i| rp.flat[i]).collect();
        rp.key = sp.head.clone();
        rp.ckey = (0..rp.glue_in_l.len()).filter(|&c| head.contains(&rp.glue_in_l[c])).collect();
        out.push(Some(SplitGrounding::new(sp, rule, rp, bindings)));
    }
    Ok(out)
}

/// The universe and the ground actions as they grow (what a split rule's grounding adds to).
pub(crate) struct Grow<'a> {
    u: &'a mut CSet,
    gid: &'a mut Vec<Vec<u32>>,
    n_facts: &'a mut u32,
    cost_of: &'a mut Vec<f64>,
    pre: &'a mut Rows,
    add: &'a mut Rows,
    rule_of: &'a mut Vec<u32>,
    match_facts: &'a mut Rows,
    auxiliary: &'a mut Vec<u32>,
    rewrites: &'a mut usize,
}

impl Grow<'_> {
    /// Adds a ground action of rule `ri`.
    fn push(&mut self, ri: usize, cost: f64, needs: &[u32], adds: &[u32], facts: &[u32]) {
        self.cost_of.push(cost);
        self.pre.push(needs.iter().copied());
        self.add.push(adds.iter().copied());
        self.rule_of.push(ri as u32);
        self.match_facts.push(facts.iter().copied());
    }
}

/// The parts of a pattern nothing else in it points at, plus parts on cycles no top reaches.
pub(super) fn tops(x: &CSet) -> Vec<(ObId, Part)> {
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
pub(crate) fn relaxed_rule(rule: &Rule) -> Result<(Rule, Morphism), RelaxError> {
    let err = |e: String| RelaxError::Rewrite { rule: rule.name.clone(), err: e };
    let po = pushout(rule.glue(), rule.lhs(), rule.rhs(), rule.l(), rule.r()).map_err(|e| err(e.to_string()))?;
    let (leg_l, leg_r) = (po.legs[0].clone(), po.legs[1].clone());
    let r =
        Rule::new(&rule.name, rule.lhs().clone(), rule.lhs().clone(), po.apex, Morphism::identity(rule.lhs()), leg_l)
            .map_err(|e| err(e.to_string()))?
            .without_keys();
    Ok((r, leg_r))
}

impl Relaxation {
    /// Builds the universe from the (pin-labelled) initial state of the problem as the
    /// relaxation sees it ([`view`]): with the negated facts of [`negation`] where some rule
    /// has them and they grow the ground actions at most [`NEGATION_GROWTH`]-fold, else
    /// without.
    pub(crate) fn build(problem: &Problem, init: &CSet, deadline: Option<Instant>) -> Result<Relaxation, RelaxError> {
        let pinned_away = pin_forbids(&problem.goal);
        let derived: Vec<bool> = problem.schema.obs().map(|o| problem.derived.is_derived(o)).collect();
        let absences = goal_absences(&problem.goal, &derived);
        let first_block = view::first_blocks(&problem.rules);
        let idle = view::idle_blocks(problem);
        let numbers = || Numeric::new(problem, init);
        let (original, n_derivations) = (&problem.rules, problem.derived.derivations().len());
        let late = || match deadline.is_some_and(|d| Instant::now() >= d) {
            true => Err(RelaxError::Deadline),
            false => Ok(()),
        };
        late()?;
        let (problem, init) = view::relaxed_view(problem, init).map_err(RelaxError::Unsupported)?;
        let (problem, init) = (problem.as_ref(), init.as_ref());
        late()?;
        let succ = &Successors::new(&problem.rules);
        late()?;
        let build = |negation: bool, cap| {
            // Split rules keep no whole matches, which negated facts read: only plain relaxations split.
            let split_from = (!negation).then_some(split::WORTH_SPLITTING);
            let parts = (problem, init, numbers());
            // The goal's forbidden facts are negated facts: only where those are built.
            let goal = (&pinned_away[..], if negation { &absences[..] } else { &[][..] });
            let mut r = Self::build_with(parts, succ, (negation, &derived, &idle), split_from, cap, goal, deadline)?;
            r.blocks = BlockBases::new(&r, original, &first_block);
            r.axioms_from = (problem.rules.len() - n_derivations) as u32;
            r.first_block = first_block.clone();
            Ok(r)
        };
        let plain = build(false, MAX_ACTIONS)?;
        if absences.is_empty() && !problem.rules.iter().any(|r| !forbidden_facts(r).is_empty()) {
            return Ok(plain);
        }
        // Without its negative conditions a derived fact's relevance stops short (its absence
        // reaches nothing), so the plain universe says nothing of the size with them.
        let cap =
            if derived.contains(&true) { MAX_ACTIONS } else { (NEGATION_GROWTH * plain.n_pre.len()).min(MAX_ACTIONS) };
        match build(true, cap) {
            Ok(with) if with.has_negation() => Ok(with),
            Err(RelaxError::TooLarge { .. }) | Ok(_) => Ok(plain),
            Err(e) => Err(e),
        }
    }

    /// Builds the universe, with the negated facts of [`negation`] if `negation` (and the
    /// goal relevance of their absences), with rules split where it pays from `split_from` estimated matches on
    /// ([`split`]), and at most `max_actions` ground actions.
    #[allow(clippy::too_many_arguments)]
    fn build_with(
        (problem, init, mut numeric): (&Problem, &CSet, Option<Numeric>),
        succ: &Successors<'_>,
        (negation, derived, idle): (bool, &[bool], &[bool]),
        split_from: Option<f64>,
        max_actions: usize,
        (pinned_away, absences): (&[PinForbid], &[GoalAbsence]),
        deadline: Option<Instant>,
    ) -> Result<Relaxation, RelaxError> {
        let mut clock = Clock::new(deadline);
        let s = problem.schema.clone();
        let mut relaxed = Vec::new();
        let mut parts = Vec::new();
        let mut plans = Vec::new();
        let mut offsets = Vec::new();
        let mut probes = Vec::new();
        for rule in &problem.rules {
            if clock.expired_now() {
                return Err(RelaxError::Deadline);
            }
            let (rr, leg_r) = relaxed_rule(rule)?;
            let glue_in_l = s
                .obs()
                .flat_map(|o| rule.glue().parts(o).map(move |k| (o, k)))
                .map(|(o, k)| (o, rule.l().at(o, k)))
                .collect();
            let added: Vec<_> = s
                .obs()
                .flat_map(|o| rule.rhs().parts(o).map(move |p| (o, p)))
                .filter(|&(o, p)| !rule.glue().parts(o).any(|k| rule.r().at(o, k) == p))
                .map(|(o, p)| (o, p, leg_r.at(o, p)))
                .collect();
            probes.push(probe(rule, &rr, &added));
            let flat = s.obs().flat_map(|o| rule.lhs().parts(o).map(move |x| (o, x))).collect();
            let deleted =
                s.obs().flat_map(|o| rule.lhs().parts(o).map(move |x| (o, x))).filter(|&(o, x)| !rule.is_kept(o, x));
            let (deleted, forbidden) = (deleted.collect(), forbidden_facts(rule));
            let (key, ckey) = ((0..rule.lhs().size()).collect(), (0..rule.glue().size()).collect());
            parts.push(RuleParts { glue_in_l, added, tops: tops(rule.lhs()), flat, deleted, forbidden, key, ckey });
            let mut off = Vec::new();
            let mut n = 0;
            for o in s.obs() {
                off.push(n);
                n += rule.lhs().n_parts(o) as usize;
            }
            offsets.push(off);
            relaxed.push(rr);
        }
        negation::keep_exact(&mut parts, &s);
        let created = negation::created_types(&parts, &s);
        let absences: Vec<GoalAbsence> = absences.iter().filter(|a| a.is_exact(&created)).cloned().collect();
        let absences = &absences[..];
        if !negation {
            parts.iter_mut().for_each(|p| p.forbidden.clear());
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
        let n_init = n_facts as usize;
        let mut cost_of: Vec<f64> = Vec::new();
        let (mut pre, mut add) = (Rows::new(), Rows::new());
        // Per ground action: its rule and the facts of its match (for the negated facts).
        let (mut rule_of, mut match_facts) = (Vec::new(), Rows::new());
        let mut action_index: Vec<FactTable<u32>> = problem.rules.iter().map(|_| FactTable::default()).collect();
        let mut creations: Vec<FactTable<Box<[u32]>>> = problem.rules.iter().map(|_| FactTable::default()).collect();
        let fact_of =
            |gid: &Vec<Vec<u32>>, rule: usize, images: &[Part], o: ObId, x: Part, offsets: &Vec<Vec<usize>>| {
                gid[o.idx()][images[offsets[rule][o.idx()] + x as usize] as usize]
            };
        // Goal relevance: only matches that agree with one of a rule's relevant bindings are
        // grounded (see [`relevant_bindings`]); each binding's search starts from its parts.
        let writers = numeric.as_ref().map_or_else(|| vec![false; problem.rules.len()], Numeric::writers);
        let mut relevance = relevant_bindings(problem, &parts, &u, (&writers, derived), absences);
        // Blocks whose rule's action does all they do are not grounded ([`view::idle_blocks`]).
        for (ri, _) in idle.iter().enumerate().filter(|&(_, &i)| i) {
            relevance[ri].clear();
        }
        let whole = numeric.as_ref().map_or_else(|| vec![false; problem.rules.len()], |n| n.numeric_rules(problem));
        let mut splits = match split_from {
            Some(from) => splits_of(problem, &mut parts, &relevance, &u, &probes, (from, &whole), &clock)?,
            None => Vec::new(),
        };
        for (ri, rule) in problem.rules.iter().enumerate() {
            if clock.expired_now() {
                return Err(RelaxError::Deadline);
            }
            let identity: Vec<Part> = parts[ri].flat.iter().map(|&(_, x)| x).collect();
            plans.push(bound_plans(rule.lhs(), &parts[ri].flat, &identity, &relevance[ri]));
        }
        let mut auxiliary: Vec<u32> = Vec::new();
        let mut found: Vec<Part> = Vec::new();
        let (mut lkey, mut kkey): (Vec<u32>, Vec<u32>) = (Vec::new(), Vec::new());
        // The universe changes only by rewrites: a rule run again with none done since its last
        // run would find only matches it has grounded already.
        let (mut rewrites, mut seen_at) = (0usize, vec![usize::MAX; problem.rules.len()]);
        let mut changed = true;
        while changed {
            changed = false;
            for (ri, rule) in problem.rules.iter().enumerate() {
                if std::mem::replace(&mut seen_at[ri], rewrites) == rewrites {
                    continue;
                }
                if let Some(sg) = splits.get_mut(ri).and_then(Option::as_mut) {
                    let mut out = Grow {
                        u: &mut u,
                        gid: &mut gid,
                        n_facts: &mut n_facts,
                        cost_of: &mut cost_of,
                        pre: &mut pre,
                        add: &mut add,
                        rule_of: &mut rule_of,
                        match_facts: &mut match_facts,
                        auxiliary: &mut auxiliary,
                        rewrites: &mut rewrites,
                    };
                    let (index, made) = (&mut action_index[ri], &mut creations[ri]);
                    let rp = (&parts[ri], offsets[ri].as_slice(), &relaxed[ri], probes[ri].as_ref());
                    changed |= sg.ground(ri, rule, rp, index, made, succ, &mut out, &mut clock, max_actions)?;
                    continue;
                }
                // Every match, its images flat, part by part.
                found.clear();
                let mut n_found = 0;
                for (_, plan, values) in &plans[ri] {
                    for vs in values {
                        let _ = plan.run(&u, vs, None, &mut |a| {
                            found.extend(parts[ri].flat.iter().map(|&(o, x)| a.get(o, x)));
                            n_found += 1;
                            ControlFlow::Continue(())
                        });
                    }
                }
                let width = rule.lhs().size();
                for i in 0..n_found {
                    if clock.expired() {
                        return Err(RelaxError::Deadline);
                    }
                    let images = &found[i * width..(i + 1) * width];
                    lkey.clear();
                    lkey.extend(parts[ri].flat.iter().zip(images).map(|(&(o, _), &x)| gid[o.idx()][x as usize]));
                    if action_index[ri].contains_key(lkey.as_slice()) {
                        continue;
                    }
                    kkey.clear();
                    let ckey = parts[ri].creation_key();
                    kkey.extend(ckey.map(|(o, x)| fact_of(&gid, ri, images, o, x, &offsets)));
                    if !creations[ri].contains_key(kkey.as_slice()) {
                        let added = &parts[ri].added;
                        let created = match existing_duplicates(&u, probes[ri].as_ref(), images, &offsets[ri]) {
                            Some(dups) => {
                                debug_assert_eq!(
                                    Some(&dups),
                                    created_in_place(&relaxed[ri], &u, &succ.unflatten(ri, images, &u), added).as_ref(),
                                    "the probe of `{}` agrees with its rewrite",
                                    rule.name
                                );
                                dups.iter().zip(added).map(|(&y, &(o, _, _))| gid[o.idx()][y as usize]).collect()
                            }
                            None => {
                                rewrites += 1;
                                let m = succ.unflatten(ri, images, &u);
                                // In place (the universe's columns are not shared): a rewrite
                                // costs what it adds, not the universe's size.
                                let rw = relaxed[ri]
                                    .rewrite_owned(u, &m)
                                    .map_err(|e| RelaxError::Rewrite { rule: rule.name.clone(), err: e.to_string() })?;
                                let (grown, created) = number_new_facts(rw, &mut gid, &mut n_facts, added)?;
                                u = grown;
                                created
                            }
                        };
                        creations[ri].insert(kkey.as_slice().into(), created);
                    }
                    let mut needs: Vec<u32> =
                        parts[ri].tops.iter().map(|&(o, x)| fact_of(&gid, ri, images, o, x, &offsets)).collect();
                    // A cost the relaxed universe cannot evaluate (its values dropped) is
                    // the rule's lower bound, so hmax stays admissible.
                    let cost = rule.cost_or_bound(&|t, i| succ.var(ri, images, &u, t, i));
                    let mut numbers = None;
                    if let Some(n) = numeric.as_mut() {
                        let at = |o: ObId, x: Part| images[offsets[ri][o.idx()] + x as usize];
                        let (conds, effects) = n.action(ri, cost, &at, &mut n_facts);
                        needs.extend(conds);
                        numbers = effects;
                    }
                    needs.sort_unstable();
                    needs.dedup();
                    action_index[ri].insert(lkey.as_slice().into(), cost_of.len() as u32);
                    cost_of.push(cost);
                    pre.push(needs);
                    add.push(creations[ri][kkey.as_slice()].iter().copied().chain(numbers));
                    rule_of.push(ri as u32);
                    match_facts.push(lkey.iter().copied());
                    if cost_of.len() > max_actions {
                        return Err(RelaxError::TooLarge { what: "ground actions", cap: max_actions });
                    }
                    changed = true;
                }
            }
        }
        // Goal actions: every relaxed match of the goal (pins respected), with its numeric
        // conditions (numbered before the goal fact) and the facts its forbidden facts' blocks
        // forbid ([`goal_absence`]), which become negated facts.
        let matches = GoalMatches { u: &u, gid: &gid, pinned_away, absences };
        let goal_matches = matches.find(&problem.goal, numeric.as_mut(), &mut n_facts);
        let mut forbidden_by_goal: Vec<u32> = goal_matches.iter().flat_map(|(_, f)| f.iter().copied()).collect();
        forbidden_by_goal.sort_unstable();
        forbidden_by_goal.dedup();
        let grounded = Grounded { u: &u, gid: &gid, rule_of: &rule_of, match_facts: &match_facts };
        let mut negated =
            add_negations(&grounded, &parts, &offsets, &forbidden_by_goal, &mut n_facts, &mut pre, &mut add);
        if derived.contains(&true) {
            let mut derived_fact = vec![false; n_facts as usize];
            for o in s.obs().filter(|o| derived.get(o.idx()) == Some(&true)) {
                gid[o.idx()].iter().for_each(|&f| derived_fact[f as usize] = true);
            }
            let deleted = axioms::deleted_facts(&rule_of, &match_facts, &parts, &offsets, n_facts as usize);
            let fixed: Vec<bool> =
                (0..n_facts as usize).map(|f| f < n_init && !deleted[f] && !derived_fact[f]).collect();
            let out = axioms::Actions {
                pre: &mut pre,
                add: &mut add,
                cost_of: &mut cost_of,
                rule_of: &mut rule_of,
                match_facts: &mut match_facts,
            };
            let made = axioms::negate_derived(&derived_fact, &fixed, &negated, &mut n_facts, out);
            negated.extend(made);
        }
        if n_facts as usize > MAX_FACTS {
            return Err(RelaxError::TooLarge { what: "facts", cap: MAX_FACTS });
        }
        let (goal_fact, first_goal) = (n_facts, cost_of.len());
        let neg_of: FxHashMap<u32, u32> = negated.iter().copied().collect();
        let mut goal_negation = vec![false; n_facts as usize + 1];
        for (needs, forbidden) in goal_matches {
            let absent = forbidden.iter().filter_map(|f| neg_of.get(f).copied());
            let absent: Vec<u32> = absent.inspect(|&nf| goal_negation[nf as usize] = true).collect();
            cost_of.push(0.0);
            pre.push(needs.iter().copied().chain(absent));
            add.push([goal_fact]);
        }
        // Initial facts of object types no rule deletes are in every reachable state: drop them
        // from preconditions so that no evaluation has to visit them.
        let deletes = |o: ObId| {
            derived.get(o.idx()) == Some(&true)
                || problem.rules.iter().any(|r| r.lhs().parts(o).any(|x| !r.is_kept(o, x)))
        };
        let mut always = vec![false; n_facts as usize + 1];
        for o in s.obs().filter(|&o| !deletes(o)) {
            for &f in init_facts[o.idx()].iter() {
                always[f as usize] = true;
            }
        }
        let n_actions = cost_of.len();
        let mut kept = Rows::new();
        for i in 0..n_actions {
            kept.push(pre.row(i).iter().copied().filter(|&f| !always[f as usize]));
        }
        let pre = kept;
        let n_all = n_facts as usize + 1;
        let n_pre = pre.lens();
        let slots = add.start.iter().map(|&add_start| Slot { gathered: 0.0, unsat: 0, add_start }).collect();
        if let Some(n) = numeric.as_mut() {
            n.finish(n_all as u32);
            // (Conditions no action adds; effect sets stay out of the auxiliary facts, which
            // make their actions free.)
            auxiliary.extend_from_slice(n.cond_facts());
        }
        Ok(Relaxation {
            n_facts: n_all,
            pre_of: pre.transpose(n_all),
            pre,
            no_pre: (0..n_actions as u32).filter(|&a| n_pre[a as usize] == 0).collect(),
            n_pre,
            given: ActionCosts::new(cost_of.clone(), first_goal),
            costs: ActionCosts::new(cost_of, first_goal),
            add: add.items,
            slots,
            action_index,
            creations,
            first_block: Vec::new(),
            blocks: BlockBases::default(),
            axioms_from: u32::MAX,
            parts,
            offsets,
            init_facts,
            goal_fact,
            negated,
            goal_negation,
            cost: vec![f64::INFINITY; n_all],
            always,
            queue: Queue::new(),
            marked: vec![false; n_all],
            in_plan: vec![false; n_actions],
            counted: vec![false; n_actions],
            achiever: vec![u32::MAX; n_all],
            elem_of: {
                let mut e = vec![UNDEF; n_all];
                for col in &gid {
                    col.iter().enumerate().for_each(|(x, &f)| e[f as usize] = x as Part);
                }
                e
            },
            derived: derived.to_vec(),
            universe: u,
            universe_facts: gid,
            auxiliary: {
                let mut marks = vec![false; n_all];
                auxiliary.iter().for_each(|&f| marks[f as usize] = true);
                marks
            },
            action_rule: rule_of,
            action_facts: match_facts,
            numeric: numeric.map(Box::new),
        })
    }

    /// The fact of the part of type `ob` whose morphisms `homs` point at `targets` (elements of
    /// the initial state), or [`UNKNOWN_FACT`] if the universe has none.
    pub(crate) fn fact_on(&self, ob: ObId, homs: &[HomId], targets: &[Part]) -> u32 {
        self.universe
            .part_with_legs(ob, homs, targets)
            .map_or(UNKNOWN_FACT, |p| self.universe_facts[ob.idx()][p as usize])
    }

    /// The number of facts and ground actions (goal actions included).
    pub(crate) fn size(&self) -> (usize, usize) {
        (self.n_facts - 1, self.n_pre.len())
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
        self.record_creations(&mut out, rule, &|o, x| fact(o, x), &rw.rhs_images);
        // Each copy of a `forall` block creates what its conditional effect's action does.
        for c in &rw.copies {
            let at = |o: ObId, x: Part| parent[o.idx()][c.ext.at(o, x) as usize];
            self.record_creations(&mut out, self.first_block[rule] + c.block, &at, &c.rhs_images);
        }
        self.record_derived(&mut out, child);
        out
    }

    /// Gives the derived facts of a state their facts, looked up by their legs (a step
    /// derives them all again).
    fn record_derived(&self, out: &mut FactCols, child: &CSet) {
        let s = child.schema();
        for o in s.obs().filter(|o| self.derived.get(o.idx()) == Some(&true)) {
            let legs = s.homs_out(o);
            let fact = |x: Part| {
                let targets = legs.iter().map(|&h| {
                    let c = s.hom(h).codom;
                    let f = *out[c.idx()].get(child.subpart(x, h) as usize)?;
                    self.elem_of.get(f as usize).copied().filter(|&e| e != UNDEF)
                });
                targets.collect::<Option<Vec<Part>>>().map_or(UNKNOWN_FACT, |t| self.fact_on(o, legs, &t))
            };
            let col: Vec<u32> = child.parts(o).map(fact).collect();
            out[o.idx()] = Arc::new(col);
        }
    }

    /// Gives the parts that relaxed rule `rule` creates at a match (`fact` the fact of each
    /// `L` part's image) the facts its action creates, where they have none yet;
    /// `rhs_images` are the parts of the result its `R` parts became.
    fn record_creations(
        &self,
        out: &mut FactCols,
        rule: usize,
        fact: &dyn Fn(ObId, Part) -> u32,
        rhs_images: &[Vec<Part>],
    ) {
        let rp = &self.parts[rule];
        let kkey: SmallVec<[u32; 16]> = rp.creation_key().map(|(o, x)| fact(o, x)).collect();
        if let Some(add) = self.creations[rule].get(kkey.as_slice()) {
            for (&(o, p, _), &f) in self.parts[rule].added.iter().zip(add.iter()) {
                let y = rhs_images[o.idx()][p as usize];
                let col = Arc::make_mut(&mut out[o.idx()]);
                if y != UNDEF && col[y as usize] == UNKNOWN_FACT {
                    col[y as usize] = f;
                }
            }
        }
    }

    /// Counts every rule's ground action as one (LAMA's first iteration estimates with unit
    /// costs: where actions cost nothing, as elevators' boarding does, costed estimates are
    /// flat and a greedy search wanders). Auxiliary actions of split rules still cost nothing.
    pub(crate) fn use_unit_costs(&mut self) {
        self.adapt_costs(|_| 1.0);
    }

    /// Counts every rule's ground action as its given cost plus one (LAMA's plus-one costs
    /// for its anytime iterations: actions that cost nothing still count, so estimates are
    /// not flat, and costly ones count more). Auxiliary actions of split rules cost nothing.
    pub(crate) fn use_plus_one_costs(&mut self) {
        self.adapt_costs(|c| c + 1.0);
    }

    /// Sets every rule's ground action's cost to `adapt` of its given cost.
    fn adapt_costs(&mut self, adapt: impl Fn(f64) -> f64) {
        let first_goal = self.given.first_goal;
        let each = (0..self.n_pre.len())
            .map(|a| {
                let aux = self.adds(a).first().is_some_and(|&f| self.auxiliary[f as usize]);
                if a >= first_goal || aux {
                    0.0
                } else {
                    adapt(self.given.of(a))
                }
            })
            .collect();
        self.costs = ActionCosts::new(each, first_goal);
    }

    /// Whether the rules' ground actions cost different amounts (zero included). Axioms count:
    /// under the greedy searches' unit costs an axiom's application costs 1 like a step, where
    /// Fast Downward counts 0 — measured on the IPC sample, counting them solves assembly
    /// prob30 (396 expansions; 36,514 unsolved in 30 s at 0) and philosophers p26 (113 k; not in
    /// 30 s at 0), and leaves miconic-fulladl's searches as they were.
    pub(crate) fn has_varied_costs(&self) -> bool {
        self.given.same != Some(1.0) && (0..self.given.first_goal).any(|a| self.given.of(a) != 1.0)
    }

    /// Whether some negative condition is part of the relaxation ([`negation`]).
    pub(crate) fn has_negation(&self) -> bool {
        !self.negated.is_empty()
    }

    /// Evaluates a state given its facts, with the negative conditions or (`negation` false)
    /// without. Returns the estimate (infinite for a dead end) and, if asked, the preferred
    /// ground actions.
    pub(crate) fn evaluate(
        &mut self,
        facts: &FactCols,
        kind: RelaxedKind,
        want_preferred: bool,
        negation: bool,
    ) -> (f64, Vec<u32>) {
        match kind {
            RelaxedKind::Max => self.sweep::<false>(facts, negation),
            RelaxedKind::Add | RelaxedKind::Ff => self.sweep::<true>(facts, negation),
        }
        let hval = self.cost[self.goal_fact as usize];
        if !hval.is_finite() || (kind != RelaxedKind::Ff && !want_preferred) {
            return (hval, Vec::new());
        }
        // Extract the relaxed plan (best supporters by the sweep's costs).
        self.marked.fill(false);
        self.in_plan.fill(false);
        self.counted.fill(false);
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
            let pre = self.pre.row(a as usize);
            if (a as usize) < self.costs.first_goal {
                let step = self.blocks.name(a);
                if !std::mem::replace(&mut self.counted[step as usize], true) {
                    total += self.costs.of(a as usize);
                }
                if pre.iter().all(|&p| self.cost[p as usize] == 0.0) {
                    preferred.push(step);
                }
            }
            stack.extend_from_slice(pre);
        }
        let h = if kind == RelaxedKind::Ff { total } else { hval };
        (h, preferred)
    }

    /// The facts every relaxed plan from the initial state reaches on its way to the goal
    /// (Zhu and Givan's label propagation: a fact's label is itself and what every action
    /// adding it needs, intersected over those actions, until nothing changes), except the
    /// goal fact itself and negated facts. A relaxed plan exists for every real plan, so these
    /// are landmarks of the real problem too.
    pub(crate) fn landmark_facts(&self) -> Vec<u32> {
        let n = self.n_facts;
        let mut label: Vec<Option<Vec<u32>>> = vec![None; n];
        for col in &self.init_facts {
            for &f in col.iter().filter(|&&f| f != UNKNOWN_FACT) {
                label[f as usize] = Some(vec![f]);
            }
        }
        let init_has = |label: &[Option<Vec<u32>>], f: u32| label[f as usize].is_some();
        for &(f, nf) in &self.negated {
            if !init_has(&label, f) {
                label[nf as usize] = Some(vec![nf]);
            }
        }
        for &a in &self.no_pre {
            for &g in self.adds(a as usize) {
                label[g as usize] = Some(vec![g]);
            }
        }
        // A numeric condition needs no fact here (what reaches it is not followed: fewer
        // landmarks, never a wrong one).
        for &c in self.numeric.as_ref().map_or(&[][..], |n| n.cond_facts()) {
            label[c as usize] = Some(vec![c]);
        }
        let mut changed = true;
        while changed {
            changed = false;
            for a in 0..self.n_pre.len() {
                let pre = self.pre.row(a);
                if pre.is_empty() || pre.iter().any(|&p| label[p as usize].is_none()) {
                    continue;
                }
                let mut needs: Vec<u32> =
                    pre.iter().flat_map(|&p| label[p as usize].iter().flatten().copied()).collect();
                needs.sort_unstable();
                needs.dedup();
                for &g in self.adds(a) {
                    let next: Vec<u32> = match &label[g as usize] {
                        None => {
                            let mut v = needs.clone();
                            if let Err(i) = v.binary_search(&g) {
                                v.insert(i, g);
                            }
                            v
                        }
                        Some(old) => {
                            old.iter().copied().filter(|&x| x == g || needs.binary_search(&x).is_ok()).collect()
                        }
                    };
                    if label[g as usize].as_ref().map_or(true, |old| old.len() != next.len()) {
                        label[g as usize] = Some(next);
                        changed = true;
                    }
                }
            }
        }
        let mut out = label[self.goal_fact as usize].clone().unwrap_or_default();
        let countable = self.countable_facts();
        out.retain(|&f| countable[f as usize]);
        out
    }

    /// Per fact: whether a state can hold it and not every state does (so it can be a
    /// counted landmark): not the goal fact, a negated, numeric, auxiliary or always-held one.
    pub(crate) fn countable_facts(&self) -> Vec<bool> {
        let mut out: Vec<bool> = (0..self.n_facts).map(|f| !self.always[f] && !self.auxiliary[f]).collect();
        out[self.goal_fact as usize] = false;
        self.negated.iter().for_each(|&(_, nf)| out[nf as usize] = false);
        self.numeric.iter().flat_map(|n| n.own_facts()).for_each(|f| out[f as usize] = false);
        out
    }

    /// The facts a ground action needs.
    pub(crate) fn needs(&self, a: usize) -> &[u32] {
        self.pre.row(a)
    }

    /// The given cost of a ground action (before unit or plus-one costs).
    pub(crate) fn given_cost(&self, a: usize) -> f64 {
        self.given.of(a)
    }

    /// The number of the rules' ground actions (the goal's actions follow them).
    pub(crate) fn rule_actions(&self) -> usize {
        self.costs.first_goal
    }

    /// The facts a ground action adds.
    pub(crate) fn adds(&self, a: usize) -> &[u32] {
        &self.add[self.slots[a].add_start as usize..self.slots[a + 1].add_start as usize]
    }

    /// The facts that every goal action needs (the goal's facts common to all its matches).
    pub(crate) fn goal_facts(&self) -> Vec<u32> {
        let goal_actions = self.costs.first_goal..self.n_pre.len();
        let mut common: Option<Vec<u32>> = None;
        for a in goal_actions {
            let pre = self.pre.row(a);
            common = Some(match common {
                None => pre.to_vec(),
                Some(c) => c.into_iter().filter(|f| pre.contains(f)).collect(),
            });
        }
        common.unwrap_or_default()
    }

    /// The Dijkstra-like sweep from a state's facts, up to the goal: fills `cost` and
    /// `achiever`. Facts are reached in order of cost, so the last precondition an action
    /// reaches is its costliest: hmax takes that one, hadd and hFF (`ADD`) sum them all.
    /// Without `negation` every negated fact holds from the start.
    fn sweep<const ADD: bool>(&mut self, facts: &FactCols, negation: bool) {
        let Relaxation {
            cost,
            achiever,
            slots,
            queue,
            pre_of,
            costs,
            add,
            always,
            n_pre,
            negated,
            goal_negation,
            numeric,
            ..
        } = self;
        cost.fill(f64::INFINITY);
        achiever.fill(u32::MAX);
        for (s, &n) in slots.iter_mut().zip(n_pre.iter()) {
            s.unsat = n;
            s.gathered = 0.0;
        }
        queue.clear();
        for col in facts {
            for &f in col.iter() {
                if f != UNKNOWN_FACT && !always[f as usize] && cost[f as usize] > 0.0 {
                    cost[f as usize] = 0.0;
                    queue.push(0.0, f);
                }
            }
        }
        // `¬f` holds where `f` does not; an initial fact of a type no rule deletes always holds.
        // Without negation every `¬f` holds but the goal's own.
        for &(f, nf) in negated.iter() {
            let ignored = !negation && !goal_negation[nf as usize];
            if ignored || (!always[f as usize] && cost[f as usize] > 0.0) {
                cost[nf as usize] = 0.0;
                queue.push(0.0, nf);
            }
        }
        if let Some(n) = numeric.as_mut() {
            n.start(&mut Reach { cost, achiever, queue });
        }
        // An action's effects get its cost plus what it gathered from its preconditions.
        let fire = |a: usize, gathered: f64, slots: &[Slot], r: &mut Reach<'_>| {
            let c = costs.of(a) + gathered;
            for &g in &add[slots[a].add_start as usize..slots[a + 1].add_start as usize] {
                if c < r.cost[g as usize] {
                    r.cost[g as usize] = c;
                    r.achiever[g as usize] = a as u32;
                    r.queue.push(c, g);
                }
            }
        };
        for &a in &self.no_pre {
            fire(a as usize, 0.0, slots, &mut Reach { cost, achiever, queue });
        }
        while let Some((c, f)) = queue.pop() {
            if let Some(n) = numeric.as_mut().filter(|n| n.is_event(f)) {
                n.event(f, c, &mut Reach { cost, achiever, queue });
                continue;
            }
            if c > cost[f as usize] {
                continue;
            }
            if f == self.goal_fact {
                break;
            }
            let needed_by = pre_of.row(f as usize);
            if needed_by.is_empty() {
                // (A fact no action needs may be a set of numeric effects.)
                let by = achiever[f as usize];
                if let Some(n) = numeric.as_mut().filter(|_| by != u32::MAX) {
                    n.effects_reached(f, c, by, costs.of(by as usize), queue);
                }
                continue;
            }
            for &a in needed_by {
                let p = &mut slots[a as usize];
                if ADD {
                    p.gathered += c;
                }
                p.unsat -= 1;
                if p.unsat == 0 {
                    let gathered = if ADD { p.gathered } else { c };
                    fire(a as usize, gathered, slots, &mut Reach { cost, achiever, queue });
                }
            }
        }
    }

    /// Takes the values of the state the next evaluation is of: `readings` where given (the
    /// ground form's), else read off the C-set `x` through its facts.
    pub(crate) fn read_values(&mut self, x: &CSet, facts: &FactCols, readings: Option<&[Reading]>) {
        match (self.numeric.as_mut(), readings) {
            (Some(n), Some(r)) => n.set_readings(r),
            (Some(n), None) => n.read_state(x, facts),
            (None, _) => {}
        }
    }

    /// Whether the estimates read numbers ([`numeric`]), so that states must give their values.
    pub(crate) fn is_numeric(&self) -> bool {
        self.numeric.is_some()
    }

    /// The rule of ground action `a`, the `L` parts that key it (flat indices) and their
    /// facts; `None` for the goal's actions and the auxiliary actions of split rules.
    pub(crate) fn binding_of(&self, a: u32) -> Option<(usize, &[usize], &[u32])> {
        let a = a as usize;
        if a >= self.costs.first_goal || self.adds(a).first().is_some_and(|&f| self.auxiliary[f as usize]) {
            return None;
        }
        let rule = self.action_rule[a] as usize;
        Some((rule, &self.parts[rule].key, self.action_facts.row(a)))
    }

    /// The `L` part (type, part) of flat index `i` of rule `rule`'s matches.
    pub(crate) fn flat_part(&self, rule: usize, i: usize) -> (ObId, Part) {
        self.parts[rule].flat[i]
    }

    /// The ground action of a real match (images in the parent state), if the universe has it.
    pub(crate) fn action_of(&self, rule: usize, images: &[Part], facts: &FactCols, lhs: &Rule) -> Option<u32> {
        debug_assert_eq!(images.len(), lhs.lhs().size(), "a flat match of the rule");
        let rp = &self.parts[rule];
        let key: SmallVec<[u32; 16]> = rp.key.iter().map(|&i| facts[rp.flat[i].0.idx()][images[i] as usize]).collect();
        let stand_in = || self.blocks.stand_in.get(rule)?.get(key.as_slice());
        self.action_index[rule].get(key.as_slice()).or_else(stand_in).copied()
    }
}

/// What the landmark graph's construction (`heuristic/landmarks/`) reads of the relaxation.
impl Relaxation {
    /// The fact that the goal's actions add (reached where the goal holds).
    pub(crate) fn goal_fact(&self) -> u32 {
        self.goal_fact
    }

    /// The ground actions (goal actions included) that need fact `f`.
    pub(crate) fn needed_by(&self, f: u32) -> &[u32] {
        self.pre_of.row(f as usize)
    }

    /// The ground actions without preconditions.
    pub(crate) fn no_pre(&self) -> &[u32] {
        &self.no_pre
    }

    /// The negated facts that hold at the start (their fact does not).
    pub(crate) fn negated_at_start(&self) -> Vec<u32> {
        let init: FxHashSet<u32> = self.init_facts.iter().flat_map(|c| c.iter().copied()).collect();
        self.negated.iter().filter(|(f, _)| !init.contains(f)).map(|&(_, nf)| nf).collect()
    }

    /// Whether fact `f` belongs to a split rule's intermediate step (no state holds it).
    pub(crate) fn is_auxiliary(&self, f: u32) -> bool {
        self.auxiliary[f as usize]
    }

    /// The part of fact `f`'s element in [`Relaxation::universe`] (its type: `fact_types`).
    pub(crate) fn fact_part(&self, f: u32) -> Part {
        self.elem_of[f as usize]
    }

    /// The relaxed closure of the initial state, whose elements are the facts.
    pub(crate) fn universe(&self) -> &CSet {
        &self.universe
    }

    /// Per fact: the object type (for PDDL, the predicate) of its universe element, if any.
    pub(crate) fn fact_types(&self) -> Vec<Option<ObId>> {
        let mut out = vec![None; self.n_facts];
        for (o, col) in self.universe.schema().obs().zip(&self.universe_facts) {
            col.iter().for_each(|&f| out[f as usize] = Some(o));
        }
        out
    }

    /// The facts a rule's ground action deletes in the real problem (the facts of its match's
    /// deleted parts), sorted; empty where the action keeps no whole match (split rules, goal).
    pub(crate) fn deletes(&self, a: usize) -> Vec<u32> {
        let Some(&r) = self.action_rule.get(a).filter(|_| a < self.costs.first_goal) else { return Vec::new() };
        let (rp, off, facts) = (&self.parts[r as usize], &self.offsets[r as usize], self.action_facts.row(a));
        if facts.len() != rp.flat.len() {
            return Vec::new();
        }
        let mut out: Vec<u32> = rp.deleted.iter().map(|&(o, x)| facts[off[o.idx()] + x as usize]).collect();
        out.sort_unstable();
        out.dedup();
        out
    }
}

//! The ground form of a problem whose rules add and delete facts about elements that never
//! change, and may read and change attribute values of those elements — PDDL's shape, and a
//! numeric planner's, where a search on C-sets pays for generality it does not use.
//!
//! # When it applies
//! A *fact type* is an object type that nothing points at, that carries no attributes, and
//! whose parts are identified by all their morphisms together (declared `unique` on all of
//! them): a relation such as `On(above, below)`. Every other type is part of the *frame*. An
//! attribute is *changing* when some rule gives it a new value (`set`, or `R` overwriting a
//! kept value); its values live in *slots*, one per element and changing attribute
//! (`values.rs`), and the *frame problem* is the problem without the changing attributes, the
//! guards that read them and the updates (`frame.rs`). The ground form exists when no rule
//! creates, deletes or merges a frame element, the changing values start known, no match may
//! send two elements whose attributes change to one, negative conditions and forbidden or
//! avoided patterns ask nothing of changing values beyond what their match asks, and the frame
//! of the initial state without the changing attributes has no symmetry that keeps the labels
//! which identify states (its colour refinement is discrete). Then every reachable state is
//! the fixed frame plus a set of facts and a vector of values, two states are isomorphic
//! exactly when their fact sets and values are equal, and a state is a bit set followed by
//! value ids.
//!
//! # Grounding
//! The *universe* is the initial state with every fact some sequence of rule applications
//! could add (each rule matched, ignoring deletions and negative conditions, until no new fact
//! appears): the relaxed reachability of Fast Downward's translator, done by the core's match
//! search. Each match of a rule in the universe that meets the gluing conditions is a ground
//! action: the facts of its `L` are its preconditions, those `K` leaves out its deletions,
//! those `R` adds its additions. A match in a reachable state is a match in the universe
//! whose facts hold, so the ground actions applicable in a state are exactly the rule's
//! matches there. Each NAC becomes the fact sets of its extensions in the universe (the match
//! is forbidden where one of them holds entirely); the goal becomes the fact sets of its
//! matches, each with the fact sets of its forbidden extensions. Facts true initially that no
//! action deletes are left out of all of these (they always hold).
//!
//! Grounding runs on the frame problem, so the universe and its actions do not depend on the
//! changing values: a guard that reads one is unknown there. Each ground action carries its
//! value part — what its match asks of slots (literals, a variable on several changing
//! values, guards) and the new values it computes — checked at apply time; goal and avoided
//! instances carry their conditions on slots the same way.
//!
//! Plans are replayed on C-sets from the labelled initial state, so their steps and bindings
//! are those of the general search.

mod apply;
mod axioms;
mod conditional;
mod form;
pub(crate) mod frame;
mod reach;
mod replay;
mod search;
mod space;
mod table;
pub(crate) mod values;

pub(crate) use replay::replay;
pub(crate) use search::bfs;
pub(crate) use space::GroundSpace;

use crate::bits::set_bit;
use crate::goal::GoalChecker;
use crate::limits::Clock;
use crate::problem::Problem;
use crate::replay::keep_labels;
use crate::rows::Rows;
use crate::successor::Successors;
use catplan_core::{CSet, CompiledRule, HomId, ObId, Part, Rule};
use conditional::{Conditional, Growth};
use form::fact_legs;
use frame::{changing_attrs, frame_problem};
use reach::{creations, facts_of, reach, RawAction, Universe};
use std::ops::ControlFlow;
use std::time::Instant;
use values::{PatternValues, ValueLayer};

/// The facts all negative conditions' instances may hold together.
const MAX_CONDITION_FACTS: usize = 20_000_000;

/// Why `problem` has no ground form (breadth-first search then runs on C-sets), or `None`
/// when it has one.
pub fn obstacle(problem: &Problem) -> Option<&'static str> {
    let init = keep_labels(&problem.init, &problem.identifying_labels());
    GroundTask::new(problem, &init, None).err()
}

/// What grounding reads: the frame problem, its universe, the labelled initial state (for the
/// values that never change) and the fluent numbers of universe facts.
struct Grounding<'a> {
    problem: &'a Problem,
    uni: &'a Universe,
    init: &'a CSet,
    fluents: &'a dyn Fn(&[u32]) -> Vec<u32>,
}

/// A problem in ground form: fluent facts numbered `0..n_fluents` (a state is a bit set of
/// them), ground actions with their preconditions, deletions, additions and forbidden fact
/// sets, and the goal's instances.
#[derive(Debug)]
pub(crate) struct GroundTask {
    /// The facts that some action deletes or that do not hold initially.
    pub(crate) n_fluents: usize,
    /// The initial state.
    pub(crate) init: Vec<u64>,
    /// Per action: the fluents it needs.
    pub(crate) pre: Rows,
    /// Per action: the fluents it deletes.
    pub(crate) del: Rows,
    /// Per action: the fluents it adds (applied after the deletions, as in STRIPS).
    pub(crate) add: Rows,
    /// Per action: its forbidden fact sets (rows of `forbidden`).
    pub(crate) nacs: Rows,
    /// Fact sets that a negative condition or a forbidden goal pattern rules out when all hold.
    pub(crate) forbidden: Rows,
    /// Per fluent: the actions whose first tested precondition it is.
    pub(crate) by_pivot: Rows,
    /// The actions without fluent preconditions.
    pub(crate) free: Vec<u32>,
    /// Per goal instance: the fluents it needs.
    pub(crate) goal_need: Rows,
    /// Per goal instance: its forbidden fact sets (rows of `forbidden`).
    pub(crate) goal_forbid: Rows,
    /// Per instance of an avoided pattern: the fluents it needs (a state holding them all is
    /// avoided; an empty row, an instance on facts that always hold, avoids every state).
    pub(crate) avoid: Rows,
    /// Per action: its rule.
    pub(crate) rule_of: Vec<u32>,
    /// Per action: its cost (the rule's cost expression at its match, which reads only
    /// values that never change).
    pub(crate) cost: Vec<f64>,
    /// Per action: its match in the universe, flattened ([`Successors::flatten`]).
    pub(crate) images: Vec<Box<[Part]>>,
    /// Per object type: whether it is a fact type, and its legs.
    pub(crate) legs: Vec<Option<Vec<HomId>>>,
    /// The universe: the initial state with every reachable fact.
    pub(crate) universe: CSet,
    /// Per fluent: its part of the universe.
    pub(crate) fluent_parts: Vec<(ObId, Part)>,
    /// The facts that always hold, as parts of the universe.
    pub(crate) static_parts: Vec<(ObId, Part)>,
    /// The values that change: a state's slots after its fact bits, and what actions, goal
    /// instances and avoided instances ask of them.
    pub(crate) values: ValueLayer,
    /// The actions' conditional effects (their rules' `forall` blocks).
    pub(crate) conditional: Conditional,
    /// The problem's derivations, ground: evaluated after every action.
    pub(crate) axioms: axioms::Axioms,
}

impl GroundTask {
    /// The ground form of `problem` from its initial state `init` labelled as states are
    /// identified, or why it has none (also when `deadline` passes while it is built).
    pub(crate) fn new(problem: &Problem, init: &CSet, deadline: Option<Instant>) -> Result<GroundTask, &'static str> {
        let changing = changing_attrs(problem);
        let frame = frame_problem(problem, init, &changing)?;
        let (fp, finit) = (&*frame.problem, &*frame.init);
        let legs = fact_legs(fp, finit)?;
        let rule_values =
            problem.rules.iter().map(|r| PatternValues::of_rule(r, &changing)).collect::<Option<Vec<_>>>();
        let rule_values = rule_values.ok_or("a rule updates an element it creates")?;
        let mut uni = Universe::new(finit, legs.clone());
        let n_init = uni.n_facts;
        let growth = Growth::new(&fp.rules)?;
        if !growth.block_of.is_empty() && changing.contains(&true) {
            return Err("a rule with forall blocks where rules change attribute values");
        }
        let derivations = problem.derived.derivations().iter().map(|d| d.rule().clone());
        if !problem.derived.is_empty() && changing.contains(&true) {
            return Err("derived relations beside changing values");
        }
        // Reachability runs the derivations too (as rules that add their facts).
        let all_rules: Vec<Rule> = growth.rules.iter().cloned().chain(derivations).collect();
        let first_axiom = growth.rules.len() as u32;
        let mut clock = Clock::new(deadline);
        let late = |clock: &Clock| if clock.expired_now() { Err(reach::OUT_OF_TIME) } else { Ok(()) };
        late(&clock)?;
        let succ = Successors::new(&all_rules);
        late(&clock)?;
        let compiled: Vec<CompiledRule<'_>> = all_rules.iter().map(Rule::compile).collect();
        late(&clock)?;
        let raw = reach(&mut uni, &succ, &compiled, &creations(&all_rules, &legs), &mut clock)?;
        let (axiom_raw, mut raw): (Vec<RawAction>, Vec<RawAction>) =
            raw.into_iter().partition(|a| a.rule >= first_axiom);
        let n_rules = fp.rules.len() as u32;
        let effects = conditional::effects(&growth, &succ, &uni, &raw[..]);
        raw.retain(|a| a.rule < n_rules);
        if changing.contains(&true) {
            // Rule by rule, each in the order its matches were found, as a state's matches
            // come: searches with value slots take applicable actions in this order.
            raw.sort_by_key(|a| a.rule);
        }
        // Fluent numbers; static facts (true initially, never deleted) get none.
        let mut fluent = vec![u32::MAX; uni.n_facts];
        raw.iter()
            .flat_map(|a| &a.del)
            .chain(effects.iter().flat_map(|e| &e.del))
            .for_each(|&f| fluent[f as usize] = 0);
        // Derived facts come and go with what they are derived from.
        for (f, &(o, _)) in uni.parts.iter().enumerate() {
            if problem.derived.is_derived(o) {
                fluent[f] = 0;
            }
        }
        let mut n_fluents = 0u32;
        for (f, slot) in fluent.iter_mut().enumerate() {
            if f >= n_init || *slot == 0 {
                *slot = n_fluents;
                n_fluents += 1;
            }
        }
        let parts_where = |fluent_or_not: bool| {
            (0..uni.n_facts).filter(|&f| (fluent[f] != u32::MAX) == fluent_or_not).map(|f| uni.parts[f]).collect()
        };
        let values = ValueLayer::new(&problem.schema, init, changing, n_fluents as usize);
        let mut task = GroundTask {
            n_fluents: n_fluents as usize,
            init: vec![0; values.state_words()],
            pre: Rows::new(),
            del: Rows::new(),
            add: Rows::new(),
            nacs: Rows::new(),
            forbidden: Rows::new(),
            by_pivot: Rows::new(),
            free: Vec::new(),
            goal_need: Rows::new(),
            goal_forbid: Rows::new(),
            avoid: Rows::new(),
            rule_of: Vec::new(),
            cost: Vec::new(),
            images: Vec::new(),
            legs,
            universe: CSet::new(fp.schema.clone()),
            fluent_parts: parts_where(true),
            static_parts: parts_where(false),
            values,
            conditional: Conditional::default(),
            axioms: axioms::Axioms::default(),
        };
        for &f in fluent.iter().take(n_init).filter(|&&f| f != u32::MAX) {
            set_bit(&mut task.init, f);
        }
        task.values.write_init(init, &mut task.init);
        let fluents = |facts: &[u32]| -> Vec<u32> {
            let mut v: Vec<u32> = facts.iter().map(|&f| fluent[f as usize]).filter(|&f| f != u32::MAX).collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let grounding = Grounding { problem: fp, uni: &uni, init, fluents: &fluents };
        task.add_actions(&grounding, &succ, &compiled, raw, &rule_values)?;
        if !effects.is_empty() {
            let action_of = (0..task.n_actions()).map(|a| ((task.rule_of[a], task.images[a].clone()), a)).collect();
            task.conditional = Conditional::new(effects, task.n_actions(), &action_of, &fluents, &mut task.forbidden);
        }
        task.ground_axioms(&grounding, (&succ, &compiled), axiom_raw, first_axiom, problem);
        task.ground_goal(&grounding, problem);
        task.ground_avoid(&grounding, problem);
        task.index_pivots();
        task.universe = uni.u;
        Ok(task)
    }

    /// Adds the ground actions, each with its negative conditions as the fact sets of their
    /// extensions in the universe and its value part (left out: actions a negative condition
    /// or a condition on constant values always forbids).
    fn add_actions(
        &mut self,
        g: &Grounding<'_>,
        succ: &Successors<'_>,
        compiled: &[CompiledRule<'_>],
        raw: Vec<RawAction>,
        rule_values: &[PatternValues],
    ) -> Result<(), &'static str> {
        let mut condition_facts = 0usize;
        for a in raw {
            let (rule, images, u) = (a.rule as usize, &a.images, &g.uni.u);
            let at = |o, p| succ.image(rule, images, o, p);
            let var = |t, i| succ.var(rule, images, u, t, i);
            let sets = nac_sets(g, succ, compiled, rule, images);
            // A cost that fails or is negative makes the match not applicable.
            let Ok(cost) = g.problem.rules[rule].cost_at(&var) else { continue };
            if sets.iter().any(Vec::is_empty) {
                continue;
            }
            let Some(ops) = rule_values[rule].ground(&at, g.init, &self.values.slots, &mut self.values.pool) else {
                continue;
            };
            condition_facts += sets.iter().map(Vec::len).sum::<usize>();
            if condition_facts > MAX_CONDITION_FACTS {
                return Err("the negative conditions have too many ground instances");
            }
            let first = self.forbidden.len() as u32;
            sets.iter().for_each(|set| self.forbidden.push(set.iter().copied()));
            self.nacs.push(first..self.forbidden.len() as u32);
            self.pre.push((g.fluents)(&a.pre));
            self.del.push((g.fluents)(&a.del));
            self.add.push((g.fluents)(&a.add));
            self.rule_of.push(a.rule);
            self.cost.push(cost);
            self.images.push(a.images);
            if !self.values.is_empty() {
                let some = !ops.conds.is_empty() || !ops.writes.is_empty();
                self.values.actions.push(some.then(|| Box::new(ops)));
            }
        }
        Ok(())
    }

    /// The ground axioms (see [`axioms`]): each match of a derivation in the universe, with
    /// its negative conditions as fact sets; the initial state's derived fluents derived again.
    fn ground_axioms(
        &mut self,
        g: &Grounding<'_>,
        (succ, compiled): (&Successors<'_>, &[CompiledRule<'_>]),
        raw: Vec<RawAction>,
        first_axiom: u32,
        problem: &Problem,
    ) {
        let mut stratum_of = vec![0usize; problem.derived.derivations().len()];
        for (k, st) in problem.derived.strata().iter().enumerate() {
            st.iter().for_each(|&d| stratum_of[d] = k);
        }
        let mut ax = axioms::Axioms { strata: vec![Vec::new(); problem.derived.strata().len()], ..Default::default() };
        for a in raw {
            let sets = nac_sets(g, succ, compiled, a.rule as usize, &a.images);
            let head = (g.fluents)(&a.add);
            let (Some(&h), false) = (head.first(), sets.iter().any(Vec::is_empty)) else { continue };
            let first = self.forbidden.len() as u32;
            sets.iter().for_each(|set| self.forbidden.push(set.iter().copied()));
            ax.nacs.push(first..self.forbidden.len() as u32);
            ax.pre.push((g.fluents)(&a.pre));
            ax.strata[stratum_of[(a.rule - first_axiom) as usize]].push(ax.head.len() as u32);
            ax.head.push(h);
        }
        ax.derived = (0..g.uni.n_facts as u32)
            .filter(|&f| problem.derived.is_derived(g.uni.parts[f as usize].0))
            .flat_map(|f| (g.fluents)(&[f]))
            .collect();
        ax.close(&mut self.init, &self.forbidden);
        self.axioms = ax;
    }

    /// The goal's instances: each match of the goal pattern in the universe, as the fluents it
    /// needs, the fact sets its forbidden extensions would hold, and its conditions on values.
    fn ground_goal(&mut self, g: &Grounding<'_>, original: &Problem) {
        let goal = GoalChecker::new(&g.problem.goal);
        let (pattern, forbids) = (&g.problem.goal.pattern, &g.problem.goal.forbid);
        let values = PatternValues::of_pattern(&original.goal.pattern, &self.values.changing, &original.goal.guards);
        let _ = goal.for_each_instance(&g.uni.u, &mut |a, forbidden| {
            let need = (g.fluents)(&facts_of(g.uni, pattern, &|o, p| a.get(o, p)));
            let mut sets: Vec<Vec<u32>> = Vec::new();
            forbidden(&mut |fi, b| sets.push((g.fluents)(&facts_of(g.uni, &forbids[fi].pattern, &|o, p| b.get(o, p)))));
            let conds = values.ground(&|o, p| a.get(o, p), g.init, &self.values.slots, &mut self.values.pool);
            if let (false, Some(ops)) = (sets.iter().any(Vec::is_empty), conds) {
                let first = self.forbidden.len() as u32;
                sets.iter().for_each(|set| self.forbidden.push(set.iter().copied()));
                self.goal_forbid.push(first..self.forbidden.len() as u32);
                self.goal_need.push(need);
                if !self.values.is_empty() {
                    self.values.goal.push(ops.conds);
                }
            }
            ControlFlow::Continue(())
        });
    }

    /// The instances of the avoided patterns: each match in the universe as the fluents it
    /// needs and its conditions on values (avoided patterns have no forbidden extensions of
    /// their own).
    fn ground_avoid(&mut self, g: &Grounding<'_>, original: &Problem) {
        for (pattern, real) in g.problem.avoid.iter().zip(&original.avoid) {
            let checker = GoalChecker::new(pattern);
            let values = PatternValues::of_pattern(&real.pattern, &self.values.changing, &real.guards);
            let _ = checker.for_each_instance(&g.uni.u, &mut |a, _| {
                let Some(ops) = values.ground(&|o, p| a.get(o, p), g.init, &self.values.slots, &mut self.values.pool)
                else {
                    return ControlFlow::Continue(());
                };
                self.avoid.push((g.fluents)(&facts_of(g.uni, &pattern.pattern, &|o, p| a.get(o, p))));
                if !self.values.is_empty() {
                    self.values.avoid.push(ops.conds);
                }
                ControlFlow::Continue(())
            });
        }
    }

    /// Files each action under its rarest-so-far precondition, so that a state's applicable
    /// actions are found from the fluents it holds.
    fn index_pivots(&mut self) {
        let mut load = vec![0u32; self.n_fluents];
        let mut pivot = Rows::new();
        for a in 0..self.pre.len() {
            match self.pre.row(a).iter().copied().min_by_key(|&f| load[f as usize]) {
                Some(f) => {
                    load[f as usize] += 1;
                    pivot.push([f]);
                }
                None => {
                    self.free.push(a as u32);
                    pivot.push(std::iter::empty());
                }
            }
        }
        self.by_pivot = pivot.transpose(self.n_fluents);
    }

    /// What ground action `a` costs.
    pub(crate) fn cost_of(&self, a: usize) -> f64 {
        self.cost[a]
    }

    /// The number of ground actions.
    pub(crate) fn n_actions(&self) -> usize {
        self.rule_of.len()
    }
}

/// The fact sets the NACs of rule `rule` forbid at its match `images` in the universe (one per
/// extension; an empty set: the match is always forbidden).
fn nac_sets(
    g: &Grounding<'_>,
    succ: &Successors<'_>,
    compiled: &[CompiledRule<'_>],
    rule: usize,
    images: &[Part],
) -> Vec<Vec<u32>> {
    let u = &g.uni.u;
    let at = |o, p| succ.image(rule, images, o, p);
    let var = |t, i| succ.var(rule, images, u, t, i);
    let mut sets = Vec::new();
    for (index, nac) in compiled[rule].rule.nacs().iter().enumerate() {
        let _ = compiled[rule].for_each_nac_extension(u, &at, &var, index, &mut |e| {
            sets.push((g.fluents)(&facts_of(g.uni, &nac.n, &|o, p| e.get(o, p))));
            ControlFlow::Continue(())
        });
    }
    sets
}

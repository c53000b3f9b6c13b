//! The ground form of a problem whose rules only add and delete facts about elements that
//! never change — PDDL's shape, where a search on C-sets pays for generality it does not use.
//!
//! # When it applies
//! A *fact type* is an object type that nothing points at, that carries no attributes, and
//! whose parts are identified by all their morphisms together (declared `unique` on all of
//! them): a relation such as `On(above, below)`. Every other type is part of the *frame*. The
//! ground form exists when no rule creates, deletes or changes a frame element (its `L`, `K`
//! and `R` have the same frame parts and it gives no attribute a new value), no rule has
//! guards or attribute updates, and the frame of the initial state has no symmetry that keeps the labels
//! which identify states (its colour refinement is discrete). Then every reachable state is
//! the fixed frame plus a set of facts, two states are isomorphic exactly when their fact sets
//! are equal, and a state is a bit set.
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
//! Plans are replayed on C-sets from the labelled initial state, so their steps and bindings
//! are those of the general search.

mod apply;
mod replay;
mod search;
mod space;
mod table;

pub(crate) use replay::replay;
pub(crate) use search::bfs;
pub(crate) use space::GroundSpace;

use crate::goal::GoalChecker;
use crate::problem::Problem;
use crate::replay::keep_labels;
use crate::rows::Rows;
use crate::successor::Successors;
use catplan_core::hom::Assignment;
use catplan_core::iso::colours;
use catplan_core::{CSet, CompiledRule, HomId, ObId, Part, Rule, SearchPlan};
use hashbrown::HashTable;
use rustc_hash::FxHasher;
use std::hash::{Hash, Hasher};
use std::ops::ControlFlow;

/// Caps on the ground form; past them the search runs on C-sets.
const MAX_ACTIONS: usize = 1_000_000;
const MAX_FACTS: usize = 1 << 22;
/// The facts all negative conditions' instances may hold together.
const MAX_CONDITION_FACTS: usize = 20_000_000;

/// Why `problem` has no ground form (breadth-first search then runs on C-sets), or `None`
/// when it has one.
pub fn obstacle(problem: &Problem) -> Option<&'static str> {
    let init = keep_labels(&problem.init, &problem.identifying_labels());
    GroundTask::new(problem, &init).err()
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
    /// Per action: its rule.
    pub(crate) rule_of: Vec<u32>,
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
}

/// The universe being grown: a C-set, and a number for each of its facts.
struct Universe {
    u: CSet,
    legs: Vec<Option<Vec<HomId>>>,
    /// Per fact type, per part: its fact number.
    ids: Vec<Vec<u32>>,
    /// Per fact number: its type and part.
    parts: Vec<(ObId, Part)>,
    n_facts: usize,
}

impl Universe {
    /// The fact number of a part of a fact type.
    fn fact(&self, o: ObId, p: Part) -> u32 {
        self.ids[o.idx()][p as usize]
    }

    /// The fact of type `o` on these leg targets, added if missing.
    fn find_or_add(&mut self, o: ObId, targets: &[Part]) -> u32 {
        let legs = self.legs[o.idx()].as_ref().expect("a fact type");
        if let Some(p) = self.u.part_with_legs(o, legs, targets) {
            return self.fact(o, p);
        }
        let p = self.u.add_part(o);
        for (&h, &t) in legs.iter().zip(targets) {
            self.u.set_subpart(p, h, t);
        }
        self.ids[o.idx()].push(self.n_facts as u32);
        self.parts.push((o, p));
        self.n_facts += 1;
        self.n_facts as u32 - 1
    }
}

/// Per object type: its legs if it is a fact type (nothing points at it, no attributes,
/// `unique` on all its morphisms).
fn fact_types(x: &CSet) -> Vec<Option<Vec<HomId>>> {
    let s = x.schema();
    s.obs()
        .map(|o| {
            let out = s.homs_out(o);
            let unique_on_all = s
                .uniques()
                .iter()
                .any(|u| u.ob == o && u.homs.len() == out.len() && out.iter().all(|h| u.homs.contains(h)));
            let fact = !out.is_empty() && s.homs_in(o).is_empty() && s.attrs_of(o).is_empty() && unique_on_all;
            fact.then(|| out.to_vec())
        })
        .collect()
}

/// Why a rule keeps the problem out of ground form, if it does.
fn rule_obstacle(rule: &Rule, legs: &[Option<Vec<HomId>>]) -> Option<&'static str> {
    let s = rule.lhs.schema();
    let frame_changes = s
        .obs()
        .filter(|o| legs[o.idx()].is_none())
        .any(|o| rule.lhs.n_parts(o) != rule.glue.n_parts(o) || rule.rhs.n_parts(o) != rule.glue.n_parts(o));
    if frame_changes {
        Some("a rule creates or deletes elements other than facts")
    } else if !rule.guards.is_empty() || !rule.updates.is_empty() {
        Some("a rule has guards or attribute updates")
    } else if !rule.r.is_monic() {
        Some("a rule merges kept elements")
    } else if changes_attributes(rule) {
        Some("a rule changes attribute values")
    } else {
        None
    }
}

/// Whether a rule gives a kept attribute variable a value (AlgebraicRewriting's overwrite) other
/// than the one it matched; facts carry no attributes, so only frame values could change.
fn changes_attributes(rule: &Rule) -> bool {
    let (l, r) = (&rule.l.var_components, &rule.r.var_components);
    l.iter().zip(r).any(|(lv, rv)| lv.iter().zip(rv).any(|(a, b)| !b.is_var() && a != b))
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
    colours(&frame, true).iter().all(|c| {
        let mut sorted = c.clone();
        sorted.sort_unstable();
        sorted.windows(2).all(|w| w[0] != w[1])
    })
}

/// Per rule, per fact `R` adds: its type and, per leg, the `L` part its target is kept from.
type Creations = Vec<Vec<(ObId, Vec<(ObId, Part)>)>>;

fn creations(rules: &[Rule], legs: &[Option<Vec<HomId>>]) -> Creations {
    rules
        .iter()
        .map(|r| {
            let s = r.lhs.schema();
            let mut out = Vec::new();
            for o in s.obs() {
                let Some(hs) = &legs[o.idx()] else { continue };
                for p in r.rhs.parts(o).filter(|&p| r.glue.parts(o).all(|k| r.r.at(o, k) != p)) {
                    let kept_from = |h: &HomId| {
                        let (c, y) = (s.hom(*h).codom, r.rhs.subpart(p, *h));
                        let k = r.glue.parts(c).find(|&k| r.r.at(c, k) == y).expect("frame parts are kept");
                        (c, r.l.at(c, k))
                    };
                    out.push((o, hs.iter().map(kept_from).collect()));
                }
            }
            out
        })
        .collect()
}

/// A ground action before its facts are split into fluent and static ones.
struct RawAction {
    rule: u32,
    images: Box<[Part]>,
    pre: Vec<u32>,
    del: Vec<u32>,
    add: Vec<u32>,
}

impl GroundTask {
    /// The ground form of `problem` from its initial state `init` labelled as states are
    /// identified, or why it has none.
    pub(crate) fn new(problem: &Problem, init: &CSet) -> Result<GroundTask, &'static str> {
        let s = problem.schema.clone();
        let legs = fact_types(init);
        if let Some(why) = problem.rules.iter().find_map(|r| rule_obstacle(r, &legs)) {
            return Err(why);
        }
        if !frame_is_rigid(init, &legs) {
            return Err("the frame has interchangeable elements");
        }
        let mut uni = Universe { u: init.clone(), legs: legs.clone(), ids: Vec::new(), parts: Vec::new(), n_facts: 0 };
        for o in s.obs() {
            let n = if legs[o.idx()].is_some() { init.n_parts(o) } else { 0 };
            uni.ids.push((uni.n_facts as u32..uni.n_facts as u32 + n).collect());
            uni.parts.extend((0..n).map(|p| (o, p)));
            uni.n_facts += n as usize;
        }
        let n_init = uni.n_facts;
        let succ = Successors::new(&problem.rules);
        let compiled: Vec<CompiledRule<'_>> = problem.rules.iter().map(Rule::compile).collect();
        let creations = creations(&problem.rules, &legs);
        let raw = reach(&mut uni, &succ, &compiled, &creations)?;
        let mut deleted = vec![false; uni.n_facts];
        raw.iter().flat_map(|a| &a.del).for_each(|&f| deleted[f as usize] = true);
        // Fluent numbers; static facts (true initially, never deleted) get none.
        let mut fluent = vec![u32::MAX; uni.n_facts];
        let mut n_fluents = 0u32;
        for (f, slot) in fluent.iter_mut().enumerate() {
            if f >= n_init || deleted[f] {
                *slot = n_fluents;
                n_fluents += 1;
            }
        }
        let fact_parts = &uni.parts;
        let fluent_parts = (0..uni.n_facts).filter(|&f| fluent[f] != u32::MAX).map(|f| fact_parts[f]).collect();
        let static_parts = (0..uni.n_facts).filter(|&f| fluent[f] == u32::MAX).map(|f| fact_parts[f]).collect();
        let mut task = GroundTask {
            n_fluents: n_fluents as usize,
            init: vec![0; (n_fluents as usize).div_ceil(64)],
            pre: Rows::new(),
            del: Rows::new(),
            add: Rows::new(),
            nacs: Rows::new(),
            forbidden: Rows::new(),
            by_pivot: Rows::new(),
            free: Vec::new(),
            goal_need: Rows::new(),
            goal_forbid: Rows::new(),
            rule_of: Vec::new(),
            images: Vec::new(),
            legs,
            universe: CSet::new(s.clone()),
            fluent_parts,
            static_parts,
        };
        for &f in fluent.iter().take(n_init).filter(|&&f| f != u32::MAX) {
            set_bit(&mut task.init, f);
        }
        let fluents = |facts: &[u32]| -> Vec<u32> {
            let mut v: Vec<u32> = facts.iter().map(|&f| fluent[f as usize]).filter(|&f| f != u32::MAX).collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let mut condition_facts = 0usize;
        for a in raw {
            let (rule, images, u) = (a.rule as usize, &a.images, &uni.u);
            let at = |o, p| succ.image(rule, images, o, p);
            let var = |t, i| succ.var(rule, images, u, t, i);
            let mut sets = Vec::new();
            for index in 0..problem.rules[rule].nacs.len() {
                let _ = compiled[rule].for_each_nac_extension(u, &at, &var, index, &mut |e| {
                    let n = &problem.rules[a.rule as usize].nacs[index].n;
                    sets.push(fluents(&facts_of(&uni, n, &|o, p| e.get(o, p))));
                    ControlFlow::Continue(())
                });
            }
            if sets.iter().any(Vec::is_empty) {
                continue; // a negative condition that always holds: never applicable
            }
            condition_facts += sets.iter().map(Vec::len).sum::<usize>();
            if condition_facts > MAX_CONDITION_FACTS {
                return Err("the negative conditions have too many ground instances");
            }
            let first = task.forbidden.len() as u32;
            sets.iter().for_each(|set| task.forbidden.push(set.iter().copied()));
            task.nacs.push(first..task.forbidden.len() as u32);
            task.pre.push(fluents(&a.pre));
            task.del.push(fluents(&a.del));
            task.add.push(fluents(&a.add));
            task.rule_of.push(a.rule);
            task.images.push(a.images);
        }
        task.ground_goal(problem, &uni, &fluents);
        task.index_pivots();
        task.universe = uni.u;
        Ok(task)
    }

    /// The goal's instances: each match of the goal pattern in the universe, as the fluents it
    /// needs and the fact sets its forbidden extensions would hold.
    fn ground_goal(&mut self, problem: &Problem, uni: &Universe, fluents: &dyn Fn(&[u32]) -> Vec<u32>) {
        let goal = GoalChecker::new(&problem.goal);
        let (pattern, forbids) = (&problem.goal.pattern, &problem.goal.forbid);
        let _ = goal.for_each_instance(&uni.u, &mut |a, forbidden| {
            let need = fluents(&facts_of(uni, pattern, &|o, p| a.get(o, p)));
            let mut sets: Vec<Vec<u32>> = Vec::new();
            forbidden(&mut |fi, b| sets.push(fluents(&facts_of(uni, &forbids[fi].pattern, &|o, p| b.get(o, p)))));
            if !sets.iter().any(Vec::is_empty) {
                let first = self.forbidden.len() as u32;
                sets.iter().for_each(|set| self.forbidden.push(set.iter().copied()));
                self.goal_forbid.push(first..self.forbidden.len() as u32);
                self.goal_need.push(need);
            }
            ControlFlow::Continue(())
        });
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

    /// The number of ground actions.
    pub(crate) fn n_actions(&self) -> usize {
        self.rule_of.len()
    }
}

/// The universe fact numbers of the fact-type parts of `pattern` under a map into it.
fn facts_of(uni: &Universe, pattern: &CSet, at: &dyn Fn(ObId, Part) -> Part) -> Vec<u32> {
    let s = pattern.schema();
    s.obs()
        .filter(|o| uni.legs[o.idx()].is_some())
        .flat_map(|o| pattern.parts(o).map(move |p| uni.fact(o, at(o, p))))
        .collect()
}

/// Per rule, per fact part of its `L`: the match search with that part's image given.
type Seeded = Vec<Vec<(ObId, Part, SearchPlan)>>;

fn seeded_searches(rules: &[Rule], legs: &[Option<Vec<HomId>>]) -> Seeded {
    rules
        .iter()
        .map(|r| {
            let s = r.lhs.schema();
            let opts = r.hom_options();
            let facts = s.obs().filter(|o| legs[o.idx()].is_some()).flat_map(|o| r.lhs.parts(o).map(move |x| (o, x)));
            facts.map(|(o, x)| (o, x, SearchPlan::compile(&r.lhs, &opts, &[(o, x)]))).collect()
        })
        .collect()
}

/// Grows the universe to the relaxed fixpoint and returns every ground action found in it.
/// Each rule is searched in full once; after that only for matches that use a fact added
/// since its last search (semi-naive evaluation), from each of its fact parts in turn.
fn reach(
    uni: &mut Universe,
    succ: &Successors<'_>,
    compiled: &[CompiledRule<'_>],
    creations: &Creations,
) -> Result<Vec<RawAction>, &'static str> {
    let rules = succ.rules();
    let seeded = seeded_searches(rules, &uni.legs);
    // The ground actions found, and a table of their indices by rule and images.
    let mut found: Vec<(u32, Box<[Part]>)> = Vec::new();
    let mut seen: HashTable<u32> = HashTable::new();
    let hash = |key: &(u32, Box<[Part]>)| {
        let mut h = FxHasher::default();
        key.hash(&mut h);
        h.finish()
    };
    let mut searched_up_to: Vec<Option<usize>> = vec![None; rules.len()];
    loop {
        let before = uni.n_facts;
        for (i, c) in compiled.iter().enumerate() {
            let start = found.len();
            let mut keep = |a: &Assignment<'_>| {
                let key = (i as u32, succ.flatten_found(i, a));
                let h = hash(&key);
                if seen.find(h, |&j| found[j as usize] == key).is_none() {
                    seen.insert_unique(h, found.len() as u32, |&j| hash(&found[j as usize]));
                    found.push(key);
                }
                if found.len() > MAX_ACTIONS {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            };
            let from = searched_up_to[i].replace(uni.n_facts);
            let flow = match from {
                None => c.for_each_match_ignoring_nacs(&uni.u, &mut keep),
                Some(k) => {
                    let (u, rule) = (&uni.u, &rules[i]);
                    let seeds = uni.parts[k..].iter().flat_map(|&(o, p)| {
                        seeded[i].iter().filter(move |(so, ..)| *so == o).map(move |(.., plan)| (plan, p))
                    });
                    seeds
                        .map(|(plan, p)| {
                            plan.run(u, &[p], None, &mut |a| match valid(rule, u, a) {
                                true => keep(a),
                                false => ControlFlow::Continue(()),
                            })
                        })
                        .find(|f| f.is_break())
                        .unwrap_or(ControlFlow::Continue(()))
                }
            };
            if flow.is_break() {
                return Err("more ground actions than the cap");
            }
            for (_, images) in &found[start..] {
                for (o, kept) in &creations[i] {
                    let targets: Vec<Part> = kept.iter().map(|&(c, x)| succ.image(i, images, c, x)).collect();
                    uni.find_or_add(*o, &targets);
                }
            }
            if uni.n_facts > MAX_FACTS {
                return Err("more ground facts than the cap");
            }
        }
        if uni.n_facts == before {
            break;
        }
    }
    Ok(found
        .into_iter()
        .map(|(rule, images)| {
            let (r, i) = (&rules[rule as usize], rule as usize);
            let s = r.lhs.schema();
            let (mut pre, mut del) = (Vec::new(), Vec::new());
            for o in s.obs().filter(|o| uni.legs[o.idx()].is_some()) {
                for x in r.lhs.parts(o) {
                    let f = uni.fact(o, succ.image(i, &images, o, x));
                    pre.push(f);
                    if !r.is_kept(o, x) {
                        del.push(f);
                    }
                }
            }
            let add = creations[i]
                .iter()
                .map(|(o, kept)| {
                    let targets: Vec<Part> = kept.iter().map(|&(c, x)| succ.image(i, &images, c, x)).collect();
                    uni.find_or_add(*o, &targets)
                })
                .collect();
            RawAction { rule, images, pre, del, add }
        })
        .collect())
}

/// Whether a homomorphism `L -> u` meets the gluing conditions and glues no attribute values
/// apart (the rule has no guards: [`rule_obstacle`]).
fn valid(rule: &Rule, u: &CSet, a: &Assignment<'_>) -> bool {
    let at = |o, p| a.get(o, p);
    rule.gluing_violations(u, &at).is_empty() && rule.attr_conflict(&at, &|t, i| a.var(t, i).cloned()).is_none()
}

/// Sets bit `i`.
pub(crate) fn set_bit(bits: &mut [u64], i: u32) {
    bits[(i / 64) as usize] |= 1 << (i % 64);
}

/// Whether bit `i` is set.
pub(crate) fn has_bit(bits: &[u64], i: u32) -> bool {
    bits[(i / 64) as usize] >> (i % 64) & 1 == 1
}

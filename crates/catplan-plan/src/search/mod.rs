//! The searches: breadth-first, uniform-cost, A*, weighted A*, greedy best-first (eager, and
//! lazy with deferred evaluation) and the depth-first baseline of AlgebraicPlanning.jl.
//!
//! All but the baseline share an `Engine`: the compiled rules and goal, the state store
//! (states identified up to isomorphism, see [`crate::store`]), one record per stored state
//! (its cheapest known parent and the match that led to it), the heuristic, the limits and the
//! statistics. A plan is read off the parent records and replayed from the labelled initial
//! state, carrying each stored match over to the replayed state by an isomorphism where the
//! stored state was reached along another path.

mod anytime;
mod best_first;
mod bfs;
mod dfs;
mod directed;
mod lazy;

use crate::avoid::Avoid;
use crate::goal::GoalChecker;
use crate::ground::{GroundSpace, GroundTask};
use crate::heuristic::landmarks::{Landmarks, Reached};
use crate::heuristic::relaxed::FactCols;
use crate::heuristic::{Evaluation, Heuristic, HeuristicKind};
use crate::limits::{Budget, LimitKind};
use crate::plan::Plan;
use crate::problem::Problem;
use crate::replay::{keep_labels, step_of};
use crate::stats::Stats;
use crate::store::{same_tables, Dedupe, Lookup, StateId, StateStore};
use crate::successor::Successors;
use catplan_core::{CSet, Morphism, Part, Rewritten};
use rustc_hash::FxHashSet;
use std::borrow::Cow;
use std::sync::Arc;

pub use crate::config::{Algorithm, SearchConfig, ANYTIME_WEIGHTS, LANDMARKS_AFTER};
pub(crate) use crate::outcome::fill_times;
pub use crate::outcome::{PlanError, Progress, SearchResult, Status};

/// Searches for a plan.
///
/// # Errors
/// [`PlanError`] when the problem is malformed; running out of a limit is not an error (the
/// result says `limit`), and every heuristic accepts every problem.
pub fn plan(problem: &Problem, config: &SearchConfig) -> Result<SearchResult, PlanError> {
    plan_with_progress(problem, config, &mut |_| {})
}

/// Searches for a plan, calling `progress` every [`SearchConfig::progress_every`] expansions.
///
/// # Errors
/// As [`plan`].
pub fn plan_with_progress(
    problem: &Problem,
    config: &SearchConfig,
    progress: &mut dyn FnMut(&Progress),
) -> Result<SearchResult, PlanError> {
    plan_anytime(problem, config, progress, &mut |_, _| {})
}

/// Searches for a plan as [`plan_with_progress`], calling `improved` with each plan found
/// and the seconds since the start: the first, and with [`SearchConfig::anytime`] each
/// cheaper one after it. The result holds the cheapest.
///
/// # Errors
/// As [`plan`].
pub fn plan_anytime(
    problem: &Problem,
    config: &SearchConfig,
    progress: &mut dyn FnMut(&Progress),
    improved: &mut dyn FnMut(&Plan, f64),
) -> Result<SearchResult, PlanError> {
    let mut result = search(problem, config, progress, improved)?;
    // A plan of no steps (the goal holds at the start) is optimal whatever the search.
    let proven = result.steps.is_empty() || result.optimal || config.proves_optimal(problem);
    result.optimal = result.solved() && proven;
    Ok(result)
}

/// [`plan_anytime`] without the optimality claim of the searches that prove it by design.
fn search(
    problem: &Problem,
    config: &SearchConfig,
    progress: &mut dyn FnMut(&Progress),
    improved: &mut dyn FnMut(&Plan, f64),
) -> Result<SearchResult, PlanError> {
    problem.check()?;
    if config.algorithm == Algorithm::Dfs {
        return reported(dfs::search(problem, config, progress), improved);
    }
    let heuristic = match config.algorithm {
        Algorithm::Bfs | Algorithm::Ucs => HeuristicKind::Blind,
        _ => config.heuristic,
    };
    let budget = Budget::new(&config.limits);
    let deadline = budget.deadline();
    if heuristic == HeuristicKind::Blind {
        let mut ground = ground_task(problem, config, heuristic, deadline);
        if let (Some(task), Algorithm::Bfs) = (&ground, config.algorithm) {
            return reported(crate::ground::bfs(problem, config, task, budget, progress), improved);
        }
        let engine = Engine::new(problem, config, heuristic, &mut || ground.take(), budget, progress)?;
        return run(engine, improved);
    }
    // Ground the problem on a second thread while the relaxation is built on this one.
    std::thread::scope(|scope| {
        let worker =
            std::thread::Builder::new().spawn_scoped(scope, || ground_task(problem, config, heuristic, deadline));
        // (If no thread can be started, the grounding runs here, after the relaxation.)
        let mut worker = Some(worker);
        let mut join = || match worker.take() {
            Some(Ok(handle)) => handle.join().ok().flatten(),
            _ => ground_task(problem, config, heuristic, deadline),
        };
        let engine = Engine::new(problem, config, heuristic, &mut join, budget, progress)?;
        run(engine, improved)
    })
}

/// Calls `improved` with a search's plan, if it found one.
fn reported(
    result: Result<SearchResult, PlanError>,
    improved: &mut dyn FnMut(&Plan, f64),
) -> Result<SearchResult, PlanError> {
    if let Ok(r) = &result {
        if let Some(plan) = r.plan() {
            improved(&plan, r.stats.time_secs);
        }
    }
    result
}

/// Drops `garbage` on a thread of its own: freeing millions of stored states or queued
/// successors takes a noticeable share of a search's time (seconds past a time limit), and
/// nobody waits for it (a program that exits right away does not free them at all). If no
/// thread can be started, it is dropped right here.
pub(crate) fn free_later<T: Send + 'static>(garbage: T) {
    let _ = std::thread::Builder::new().name("catplan-free".into()).spawn(move || drop(garbage));
}

/// Runs the search the engine was made for (then, with [`SearchConfig::anytime`], improves
/// its plan) and turns its outcome into a result.
fn run(mut engine: Engine<'_, '_>, improved: &mut dyn FnMut(&Plan, f64)) -> Result<SearchResult, PlanError> {
    let config = engine.config;
    if engine.init_avoided() {
        engine.stats.dead_ends += 1;
        return engine.finish(Outcome::Unsolvable);
    }
    let outcome = match config.algorithm {
        Algorithm::Bfs => bfs::search(&mut engine),
        Algorithm::LazyGbfs | Algorithm::Lama => lazy::search(&mut engine, None),
        a => best_first::search(&mut engine, a),
    };
    let Outcome::Solved(id) = outcome else { return engine.finish(outcome) };
    let first = engine.extract(id)?;
    improved(&first, engine.budget.elapsed().as_secs_f64());
    if !config.anytime || config.proves_optimal(engine.problem) {
        return engine.finish_with(Status::Solved, None, Some(first), false);
    }
    let done = anytime::improve(&mut engine, first, improved)?;
    engine.finish_with(Status::Solved, done.limit, Some(done.best), done.proven)
}

/// The problem's ground form, where the search can run on it: asked for, states identified
/// up to isomorphism, and a heuristic that reads facts (goal counting matches C-sets).
fn ground_task(
    problem: &Problem,
    config: &SearchConfig,
    heuristic: HeuristicKind,
    deadline: Option<std::time::Instant>,
) -> Option<GroundTask> {
    if !config.ground || config.dedupe != Dedupe::Isomorphism || heuristic == HeuristicKind::GoalCount {
        return None;
    }
    let init = keep_labels(&problem.init, &problem.identifying_labels());
    GroundTask::new(problem, &init, deadline).ok()
}

/// How the search loop ended.
pub(crate) enum Outcome {
    Solved(StateId),
    Unsolvable,
    Limit(LimitKind),
}

/// What the search knows of a stored state.
#[derive(Clone, Debug)]
pub(crate) struct NodeInfo {
    pub(crate) parent: StateId,
    pub(crate) rule: u32,
    pub(crate) images: Box<[Part]>,
    pub(crate) g: f64,
    pub(crate) depth: u32,
    pub(crate) h: f64,
    pub(crate) closed: bool,
}

pub(crate) const NO_PARENT: StateId = StateId::MAX;

/// A generated successor before it is stored. On the ground form its images are the one
/// ground action.
pub(crate) struct Child {
    pub(crate) rule: usize,
    pub(crate) images: Box<[Part]>,
    pub(crate) state: ChildState,
}

/// A successor state: a rewritten C-set, or a bit set of the ground form. (Not boxed: a
/// child lives only until it is stored, and a search makes one kind.)
#[allow(clippy::large_enum_variant)]
pub(crate) enum ChildState {
    Rewritten(Rewritten),
    Ground(Box<[u64]>),
}

/// Shared machinery of the searches.
pub(crate) struct Engine<'p, 'c> {
    pub(crate) problem: &'p Problem,
    pub(crate) config: &'c SearchConfig,
    pub(crate) succ: Successors<'p>,
    pub(crate) goal: GoalChecker,
    pub(crate) store: StateStore,
    pub(crate) nodes: Vec<NodeInfo>,
    pub(crate) facts: Vec<Option<FactCols>>,
    pub(crate) heuristic: Heuristic,
    pub(crate) stats: Stats,
    pub(crate) budget: Budget,
    progress: &'c mut dyn FnMut(&Progress),
    /// The labels that identify states ([`Problem::identifying_labels`]).
    pinned: FxHashSet<Arc<str>>,
    /// The ground form, when the states live there instead of in `store`.
    ground: Option<GroundSpace>,
    /// The problem's landmarks, once the search counts them, and per stored state those its
    /// path reached (once evaluated with them).
    landmarks: Option<Landmarks>,
    reached: Vec<Option<Reached>>,
    /// The avoided patterns: successors that contain one are dropped.
    avoid: Avoid,
    /// The cheapest rule's cost (0 without rules): what a state off the goal needs at least.
    min_cost: f64,
    /// A limit reached in the middle of an expansion.
    pending_limit: Option<LimitKind>,
    /// The searches of directed successors by rule and bound parts ([`directed`]).
    directed: directed::Plans,
    /// Paths that cost this much or more are not followed (the anytime search's best plan).
    pub(crate) bound: f64,
}

impl<'p, 'c> Engine<'p, 'c> {
    pub(crate) fn new(
        problem: &'p Problem,
        config: &'c SearchConfig,
        heuristic: HeuristicKind,
        ground: &mut dyn FnMut() -> Option<GroundTask>,
        budget: Budget,
        progress: &'c mut dyn FnMut(&Progress),
    ) -> Result<Engine<'p, 'c>, PlanError> {
        let succ = Successors::for_problem(problem);
        let goal = GoalChecker::new(&problem.goal);
        let pinned = problem.identifying_labels();
        let init = keep_labels(&problem.init, &pinned);
        let mut heuristic = Heuristic::new(heuristic, problem, &init, budget.deadline());
        if matches!(config.algorithm, Algorithm::Gbfs | Algorithm::LazyGbfs | Algorithm::Lama) {
            heuristic.use_unit_costs();
        }
        let mut store = StateStore::new(config.dedupe).with_rigid_seed(&init, &problem.rules_and_derivations());
        let Lookup::New(root) = store.insert(init) else { unreachable!("the store starts empty") };
        let facts = vec![heuristic.relaxation().map(|r| r.init_facts())];
        let nodes = vec![NodeInfo {
            parent: NO_PARENT,
            rule: 0,
            images: Box::new([]),
            g: 0.0,
            depth: 0,
            h: f64::NAN,
            closed: false,
        }];
        debug_assert_eq!(root, 0);
        // (Join the grounding either way, so that its thread ends before the search starts.)
        let ground = ground().filter(|_| !heuristic.reads_states());
        let ground = ground.map(|task| GroundSpace::new(task, heuristic.relaxation(), &problem.rules));
        let stats = Stats {
            relaxed_size: heuristic.relaxation().map(|r| r.size()),
            ground_actions: ground.as_ref().map(|g| g.task.n_actions() as u64),
            ..Stats::default()
        };
        Ok(Engine {
            problem,
            config,
            succ,
            goal,
            store,
            nodes,
            facts,
            heuristic,
            stats,
            budget,
            progress,
            pinned,
            ground,
            landmarks: None,
            reached: vec![None],
            avoid: Avoid::new(problem),
            min_cost: problem.min_cost(),
            pending_limit: None,
            directed: directed::Plans::default(),
            bound: f64::INFINITY,
        })
    }

    /// Forgets every state but the initial one, for a search that starts over following only
    /// paths cheaper than `bound`.
    pub(crate) fn restart(&mut self, bound: f64) {
        let init = self.store.get(0).clone();
        let mut store = StateStore::new(self.config.dedupe).with_rigid_seed(&init, &self.problem.rules);
        store.insert(init);
        let old = std::mem::replace(&mut self.store, store);
        self.nodes.truncate(1);
        self.nodes[0].h = f64::NAN;
        self.nodes[0].closed = false;
        self.facts.truncate(1);
        self.reached = vec![None];
        if let Some(g) = &mut self.ground {
            g.restart();
        }
        self.pending_limit = None;
        self.bound = bound;
        // (Freeing the states of the last search takes time nobody waits for.)
        free_later(old);
    }

    /// Whether the initial state contains an avoided pattern (no plan can start there).
    pub(crate) fn init_avoided(&self) -> bool {
        match &self.ground {
            Some(g) => g.is_avoided(&g.task.init),
            None => self.avoid.contains(self.store.get(0)),
        }
    }

    /// Whether a successor contains an avoided pattern (then it is a dead end, and dropped).
    fn avoided(&mut self, child: &Child) -> bool {
        if self.avoid.is_empty() {
            return false;
        }
        let hit = match (&child.state, &self.ground) {
            (ChildState::Rewritten(rw), _) => self.avoid.contains(&rw.state),
            (ChildState::Ground(bits), Some(g)) => g.is_avoided(bits),
            (ChildState::Ground(_), None) => unreachable!("ground successors come from the ground form"),
        };
        self.stats.dead_ends += u64::from(hit);
        hit
    }

    /// The number of stored states.
    fn n_stored(&self) -> usize {
        self.ground.as_ref().map_or(self.store.len(), GroundSpace::len)
    }

    /// A rough count of the bytes the stored states hold.
    fn stored_bytes(&self) -> usize {
        self.ground.as_ref().map_or_else(|| self.store.approx_bytes(), GroundSpace::bytes)
    }

    /// Checks the limits (and reports one that ended an expansion early).
    pub(crate) fn limit_hit(&mut self) -> Option<LimitKind> {
        if let Some(k) = self.pending_limit {
            return Some(k);
        }
        // (The byte count is an estimate, read only where resident memory cannot be.)
        let n = self.n_stored() as u64;
        let (store, ground) = (&self.store, self.ground.as_ref());
        self.budget.check(n, || ground.map_or_else(|| store.approx_bytes(), GroundSpace::bytes) as u64)
    }

    /// Reports progress every so many expansions.
    pub(crate) fn tick(&mut self, id: StateId, open: usize) {
        let every = self.config.progress_every;
        if every > 0 && self.stats.expanded % every == 0 {
            let n = &self.nodes[id as usize];
            let p = Progress {
                expanded: self.stats.expanded,
                generated: self.stats.generated,
                stored: self.n_stored() as u64,
                open,
                g: n.g,
                h: n.h,
                elapsed_secs: self.budget.elapsed().as_secs_f64(),
            };
            (self.progress)(&p);
        }
    }

    /// Whether the goal holds in a stored state.
    pub(crate) fn is_goal(&self, id: StateId) -> bool {
        match &self.ground {
            Some(g) => g.is_goal(id),
            None => self.goal.holds(self.store.get(id)),
        }
    }

    /// The valid matches of every rule in a stored state, flattened (on the ground form, the
    /// applicable ground actions).
    pub(crate) fn matches(&mut self, id: StateId) -> Vec<(usize, Box<[Part]>)> {
        let ms = match &self.ground {
            Some(g) => {
                let rule_of = &g.task.rule_of;
                g.applicable(id).into_iter().map(|a| (rule_of[a as usize] as usize, Box::from([a as Part]))).collect()
            }
            None => self.succ.all_matches(self.store.get(id)),
        };
        self.stats.matches += ms.len() as u64;
        ms
    }

    /// Applies one match to a stored state; `None` if the rewrite fails (the match is then not
    /// applicable) or the successor contains an avoided pattern.
    pub(crate) fn apply(&mut self, id: StateId, rule: usize, images: Box<[Part]>) -> Option<Child> {
        self.stats.generated += 1;
        let child = if let Some(g) = &mut self.ground {
            Child { rule, state: ChildState::Ground(g.successor(id, images[0])?), images }
        } else {
            let x = self.store.get(id);
            let m = self.succ.unflatten(rule, &images, x);
            let rw = self.succ.apply(x, rule, &m).ok()?;
            Child { rule, images, state: ChildState::Rewritten(rw) }
        };
        (!self.avoided(&child)).then_some(child)
    }

    /// Every successor of a stored state that contains no avoided pattern. A limit reached
    /// while they are made (huge states, huge branching) ends the expansion early, and the
    /// search at its next [`Engine::limit_hit`].
    pub(crate) fn successors(&mut self, id: StateId) -> Vec<Child> {
        let n = self.n_stored() as u64;
        if self.ground.is_some() {
            let mut out = Vec::new();
            for (rule, images) in self.matches(id) {
                if let Some(k) = self.budget.check(n, || 0) {
                    self.pending_limit = Some(k);
                    break;
                }
                out.extend(self.apply(id, rule, images));
            }
            return out;
        }
        let (budget, mut limit) = (&mut self.budget, None);
        let children = self.succ.successors_until(self.store.get(id), &mut || {
            limit = budget.check(n, || 0);
            limit.is_some()
        });
        self.pending_limit = limit;
        self.stats.matches += children.len() as u64;
        self.stats.generated += children.len() as u64;
        let children =
            children.into_iter().map(|(rule, images, rw)| Child { rule, images, state: ChildState::Rewritten(rw) });
        children.filter(|c| !self.avoided(c)).collect()
    }

    /// Stores a successor of `parent`. New states get a record; for duplicates the caller
    /// decides whether the new path is better ([`Engine::relink`]).
    pub(crate) fn insert(&mut self, parent: StateId, child: Child) -> (Lookup, f64, Box<[Part]>, usize) {
        let facts = match (self.heuristic.relaxation(), &self.facts[parent as usize], &child.state) {
            (Some(r), Some(pf), ChildState::Rewritten(rw)) => {
                Some(r.child_facts(pf, child.rule, &child.images, rw, self.store.get(parent)))
            }
            _ => None,
        };
        let cost = match (&child.state, &self.ground) {
            (ChildState::Rewritten(rw), _) => rw.cost,
            (ChildState::Ground(_), Some(g)) => g.task.cost_of(child.images[0] as usize),
            (ChildState::Ground(_), None) => unreachable!("ground successors come from the ground form"),
        };
        let g = self.nodes[parent as usize].g + cost;
        let depth = self.nodes[parent as usize].depth + 1;
        let (rule, images) = (child.rule, child.images);
        let lookup = match (child.state, &mut self.ground) {
            (ChildState::Rewritten(rw), _) => self.store.insert_child(rw.state, parent),
            (ChildState::Ground(bits), Some(g)) => g.insert(&bits),
            (ChildState::Ground(_), None) => unreachable!("ground successors come from the ground form"),
        };
        match lookup {
            Lookup::New(id) => {
                debug_assert_eq!(id as usize, self.nodes.len());
                self.nodes.push(NodeInfo {
                    parent,
                    rule: rule as u32,
                    images: images.clone(),
                    g,
                    depth,
                    h: f64::NAN,
                    closed: false,
                });
                self.facts.push(facts);
                self.reached.push(None);
                self.stats.max_depth = self.stats.max_depth.max(depth);
            }
            Lookup::Duplicate { exact, .. } => {
                self.stats.duplicates += 1;
                if !exact {
                    self.stats.iso_duplicates += 1;
                }
            }
        }
        (lookup, g, images, rule)
    }

    /// Makes `parent` (with match `images` of `rule`, reaching cost `g`) the best path to `id`.
    pub(crate) fn relink(&mut self, id: StateId, parent: StateId, rule: usize, images: Box<[Part]>, g: f64) {
        let depth = self.nodes[parent as usize].depth + 1;
        let n = &mut self.nodes[id as usize];
        n.parent = parent;
        n.rule = rule as u32;
        n.images = images;
        n.g = g;
        n.depth = depth;
    }

    /// Evaluates the heuristic at a stored state (cached).
    pub(crate) fn evaluate(&mut self, id: StateId, want_preferred: bool) -> Evaluation {
        let n = &self.nodes[id as usize];
        if !n.h.is_nan() && !want_preferred {
            return Evaluation { h: n.h, preferred: Vec::new() };
        }
        let (x, facts) = state_and_facts(&self.store, &self.facts, self.ground.as_ref(), id);
        let readings = self.ground.as_ref().and_then(|g| g.readings(id));
        let mut e = self.heuristic.evaluate(&self.goal, x, facts.as_deref(), readings.as_deref(), want_preferred, true);
        self.off_goal(id, &mut e);
        self.stats.evaluated += 1;
        self.nodes[id as usize].h = e.h;
        // (The first search's: the anytime iterations estimate the start again.)
        if id == 0 && self.stats.initial_h.is_none() {
            self.stats.initial_h = Some(e.h);
        }
        e
    }

    /// Evaluates the heuristic at a stored state without negative conditions (not cached;
    /// see [`Heuristic::has_plain`]).
    pub(crate) fn evaluate_plain(&mut self, id: StateId, want_preferred: bool) -> Evaluation {
        let (x, facts) = state_and_facts(&self.store, &self.facts, self.ground.as_ref(), id);
        let readings = self.ground.as_ref().and_then(|g| g.readings(id));
        let mut e =
            self.heuristic.evaluate(&self.goal, x, facts.as_deref(), readings.as_deref(), want_preferred, false);
        self.off_goal(id, &mut e);
        e
    }

    /// A state where the goal does not hold needs one more step at least: an estimate of 0
    /// there (a relaxation blind to the goal's `forbid` blocks and `where` conditions, a goal
    /// that matches only non-monically in the relaxation) becomes the cheapest rule's cost.
    /// Admissible, and it keeps the greedy searches from taking such states for goals.
    fn off_goal(&self, id: StateId, e: &mut Evaluation) {
        let blind = matches!(self.heuristic, Heuristic::Blind);
        if e.h == 0.0 && !blind && self.min_cost > 0.0 && !self.is_goal(id) {
            e.h = self.min_cost;
        }
    }

    /// Starts counting landmarks (once): finds them in the relaxation. Whether there are any.
    pub(crate) fn start_landmarks(&mut self) -> bool {
        if self.landmarks.is_none() {
            let ordered = self.config.algorithm == Algorithm::Lama;
            let deadline = self.budget.deadline();
            self.landmarks = self.heuristic.relaxation().and_then(|r| Landmarks::new(r, ordered, deadline));
            self.stats.landmarks = self.landmarks.as_ref().map(|l| l.len() as u64);
        }
        self.landmarks.is_some()
    }

    /// Estimates with plus-one costs where the rules' costs differ (LAMA's anytime
    /// iterations): the relaxed plan, and each landmark at its cheapest achiever's cost.
    pub(crate) fn use_plus_one_costs(&mut self) {
        self.heuristic.use_plus_one_costs();
        if let (Some(lm), Some(relax)) = (&mut self.landmarks, self.heuristic.relaxation()) {
            lm.use_plus_one_costs(relax);
        }
    }

    /// The landmark count at a stored state (0 before [`Engine::start_landmarks`]); records
    /// the landmarks its path reached: its parent's, if counted, and those it holds.
    pub(crate) fn evaluate_landmarks(&mut self, id: StateId) -> f64 {
        let Some(lm) = &self.landmarks else { return 0.0 };
        let (_, facts) = state_and_facts(&self.store, &self.facts, self.ground.as_ref(), id);
        let Some(facts) = facts else { return 0.0 };
        let parent = self.nodes[id as usize].parent;
        let from = self.reached.get(parent as usize).and_then(|r| r.as_deref());
        let (reached, h) = lm.evaluate(from, &facts);
        self.reached[id as usize] = Some(reached);
        h
    }

    /// Whether a successor's ground action adds a landmark its parent's path has not reached.
    pub(crate) fn reaches_new_landmark(&self, parent: StateId, rule: usize, images: &[Part]) -> bool {
        let (Some(lm), Some(relax), Some(reached)) =
            (&self.landmarks, self.heuristic.relaxation(), &self.reached[parent as usize])
        else {
            return false;
        };
        self.action_of(parent, rule, images).is_some_and(|a| lm.reaches_new(relax, a, reached))
    }

    /// What a match costs where that is known before the rewrite: its ground action's cost,
    /// its rule's fixed cost; 0 for a cost computed from the match.
    pub(crate) fn step_cost(&self, rule: usize, images: &[Part]) -> f64 {
        match &self.ground {
            Some(g) => g.task.cost_of(images[0] as usize),
            None => Some(&self.problem.rules[rule]).filter(|r| r.has_fixed_cost()).map_or(0.0, |r| r.cost),
        }
    }

    /// The ground action of a successor, for preferred operators.
    pub(crate) fn action_of(&self, parent: StateId, rule: usize, images: &[Part]) -> Option<u32> {
        if let Some(g) = &self.ground {
            return g.relaxed_action(images[0]);
        }
        self.heuristic.action_of(rule, images, self.facts[parent as usize].as_ref(), self.problem)
    }

    /// The outcome as it stands: a queue that ran empty after an expansion a limit cut short
    /// has not shown that no plan exists (the successors not made may lead to one).
    pub(crate) fn settled(&self, outcome: Outcome) -> Outcome {
        match (outcome, self.pending_limit) {
            (Outcome::Unsolvable, Some(k)) => Outcome::Limit(k),
            (o, _) => o,
        }
    }

    /// Turns the loop's outcome into a result: extracts and replays the plan, fills the stats.
    fn finish(self, outcome: Outcome) -> Result<SearchResult, PlanError> {
        let (status, limit, plan) = match self.settled(outcome) {
            Outcome::Solved(id) => (Status::Solved, None, Some(self.extract(id)?)),
            Outcome::Unsolvable => (Status::Unsolvable, None, None),
            Outcome::Limit(k) => (Status::Limit, Some(k), None),
        };
        self.finish_with(status, limit, plan, false)
    }

    /// The result of a search that ended with `status` (and `limit`), `plan` when solved,
    /// `proven` if the search proved it optimal; fills the stats.
    fn finish_with(
        mut self,
        status: Status,
        limit: Option<LimitKind>,
        plan: Option<Plan>,
        proven: bool,
    ) -> Result<SearchResult, PlanError> {
        self.stats.stored = self.n_stored() as u64;
        let c = self.store.counters();
        self.stats.iso_tests = c.iso_tests;
        self.stats.hash_collisions = c.collisions;
        let bytes = self.stored_bytes() as u64;
        self.budget.sample_memory(|| bytes);
        fill_times(&mut self.stats, &self.budget);
        free_later((self.store, self.nodes, self.facts, self.ground, self.reached));
        let mut result = SearchResult::new(status, limit, plan, self.stats);
        result.optimal = proven;
        Ok(result)
    }

    /// Reads the plan off the parent records and replays it from the labelled initial state.
    fn extract(&self, goal: StateId) -> Result<Plan, PlanError> {
        let mut chain = vec![goal];
        while self.nodes[*chain.last().expect("nonempty") as usize].parent != NO_PARENT {
            chain.push(self.nodes[*chain.last().expect("nonempty") as usize].parent);
        }
        chain.reverse();
        if let Some(g) = &self.ground {
            let actions: Vec<u32> = chain[1..].iter().map(|&id| self.nodes[id as usize].images[0]).collect();
            return crate::ground::replay(self.problem, &g.task, &actions);
        }
        let mut hops = Vec::new();
        for w in chain.windows(2) {
            let n = &self.nodes[w[1] as usize];
            hops.push(Hop {
                rule: n.rule as usize,
                images: n.images.clone(),
                from: self.store.get(w[0]),
                to: Some(self.store.get(w[1])),
            });
        }
        replay_hops(self.problem, &self.succ, &self.pinned, &hops)
    }
}

/// A stored state and its relaxed facts, for the heuristic: on the ground form the facts
/// read off its bits and the initial C-set, which only goal counting would read and which
/// never runs there.
fn state_and_facts<'a>(
    store: &'a StateStore,
    facts: &'a [Option<FactCols>],
    ground: Option<&GroundSpace>,
    id: StateId,
) -> (&'a CSet, Option<Cow<'a, FactCols>>) {
    match ground {
        Some(g) => (store.get(0), g.facts(id).map(Cow::Owned)),
        None => (store.get(id), facts[id as usize].as_ref().map(Cow::Borrowed)),
    }
}

/// One step of a path found by a search: the rule, the match in the state it was found in,
/// and the state it led to (if stored, for carrying matches across isomorphic states).
pub(crate) struct Hop<'a> {
    pub(crate) rule: usize,
    pub(crate) images: Box<[Part]>,
    pub(crate) from: &'a CSet,
    pub(crate) to: Option<&'a CSet>,
}

/// Replays a path from the labelled initial state, mapping each stored match onto the replayed
/// state (the identity where ids agree, an isomorphism where the stored state was first reached
/// along another path). The replayed state is compared with the stored one through a copy
/// rewritten alongside it from the initial state with only the identifying labels, as the
/// search rewrote: a merge keeps the label of the element merged into, so stripping the labels
/// of the fully labelled state could lose a pinned label the search kept.
pub(crate) fn replay_hops(
    problem: &Problem,
    succ: &Successors<'_>,
    pinned: &FxHashSet<Arc<str>>,
    hops: &[Hop<'_>],
) -> Result<Plan, PlanError> {
    let mut full = problem.init.clone();
    let mut strip = keep_labels(&full, pinned);
    let mut phi: Option<Morphism> = None;
    let mut steps = Vec::new();
    let mut cost = 0.0;
    for (i, hop) in hops.iter().enumerate() {
        let images = match &phi {
            Some(p) => succ.map_images(hop.rule, &hop.images, p),
            None => hop.images.clone(),
        };
        let m = succ.unflatten(hop.rule, &images, &full);
        steps.push(step_of(problem, hop.rule, &m, &full));
        let rule = &problem.rules[hop.rule];
        let rw =
            rule.rewrite(&full, &m).map_err(|e| PlanError::Internal(format!("step {} does not replay: {e}", i + 1)))?;
        full = rw.state;
        succ.close(&mut full);
        cost += rw.cost;
        strip = rule
            .rewrite(&strip, &m)
            .map_err(|e| PlanError::Internal(format!("step {} does not replay: {e}", i + 1)))?
            .state;
        succ.close(&mut strip);
        if let Some(to) = hop.to {
            phi = if same_tables(to, &strip) {
                None
            } else {
                Some(catplan_core::isomorphism(to, &strip, true).ok_or_else(|| {
                    PlanError::Internal(format!("step {} leads to a state not isomorphic to the stored one", i + 1))
                })?)
            };
        }
        let _ = hop.from;
    }
    Ok(Plan { cost, steps })
}

//! PDDL in and out: a STRIPS domain and problem (with typing, `either`, negative
//! preconditions, equality, constants, `exists` in preconditions and goals, `or`, `imply` and
//! `forall` in preconditions and in the conditions of conditional effects, and action costs
//! from numbers and static functions) become a catplan
//! [`Problem`]: types are object types with is-a morphisms to their parents, each predicate a
//! relation object declared unique (its facts are its elements), each action one or more DPO
//! rules, the goal a pattern pinned to the goal's objects. Plans come back as IPC plan files
//! that VAL's `Validate` accepts. The other way, [`export`] writes a catplan problem as PDDL.
//!
//! The translation is described in `crates/catplan-io/PDDL.md`.
//!
//! # Example
//! ```
//! use catplan_io::pddl::load;
//! use catplan_plan::{plan, Algorithm, HeuristicKind, SearchConfig};
//!
//! let domain = "(define (domain switches) (:requirements :strips :typing :negative-preconditions)
//!   (:types switch)
//!   (:predicates (on ?s - switch))
//!   (:action turn-on :parameters (?s - switch)
//!     :precondition (not (on ?s)) :effect (on ?s)))";
//! let problem = "(define (problem two) (:domain switches)
//!   (:objects a b - switch) (:init (on a)) (:goal (and (on a) (on b))))";
//! let task = load(domain, problem).unwrap();
//! let result = plan(&task.problem, &SearchConfig::new(Algorithm::Bfs, HeuristicKind::Blind)).unwrap();
//! assert_eq!(task.ipc_plan(&result.steps), "(turn-on b)\n; cost = 1 (unit cost)\n");
//! ```

mod axioms;
mod blocks;
mod cat;
mod condition;
mod disjunction;
mod error;
mod export;
mod forall;
mod functions;
mod lower;
pub(crate) mod names;
mod normalize;
mod rename;
mod translate;
mod variants;
mod when;

pub use error::{PddlError, PddlErrorKind, PddlFile};
pub use export::export;

use catplan_plan::{PlanStep, Problem};
use lower::GoalProto;
use normalize::{NAtom, NTask};
use translate::{Layout, RuleInfo};

/// A PDDL task translated to catplan, with what is needed to print plans with PDDL names.
#[derive(Clone, Debug)]
pub struct PddlTask {
    /// The planning problem: schema, initial state, rules, goal.
    pub problem: Problem,
    /// The domain's name, as written.
    pub domain_name: String,
    /// The problem's name, as written.
    pub problem_name: String,
    task: NTask,
    layout: Layout,
    rules: Vec<RuleInfo>,
    /// The derived predicates' rules (the problem's derivations, in order).
    axioms: Vec<RuleInfo>,
    /// The lowered goal (`None`: it never holds).
    goal: Option<GoalProto>,
}

/// Reads a PDDL domain and problem and translates them into a catplan problem.
///
/// # Errors
/// A [`PddlError`] at its place in one of the two texts: syntax errors, constructs outside the
/// supported fragment (`forall` effects, nested conditional effects, disjunctive goals, numeric
/// fluents, derived predicates, durative actions, ...), undeclared names and ill-typed arguments.
pub fn load(domain_src: &str, problem_src: &str) -> Result<PddlTask, PddlError> {
    load_with(domain_src, problem_src, &LoadOptions::default())
}

/// How [`load_with`] translates.
#[derive(Clone, Debug)]
pub struct LoadOptions {
    /// Identify states by the names of all objects (default), as PDDL does: two states are
    /// one only if they have the same facts. Off, the planner identifies states up to
    /// renamings of the objects the goal does not name (a symmetry reduction, sound but
    /// costly on large states: its isomorphism tests dominate the search).
    pub identify_objects: bool,
}

impl Default for LoadOptions {
    fn default() -> LoadOptions {
        LoadOptions { identify_objects: true }
    }
}

/// As [`load`], with options.
///
/// # Errors
/// As [`load`].
pub fn load_with(domain_src: &str, problem_src: &str, options: &LoadOptions) -> Result<PddlTask, PddlError> {
    let d = catplan_pddl::parse_domain(domain_src).map_err(|e| PddlError::syntax(PddlFile::Domain, e))?;
    let p = catplan_pddl::parse_problem(problem_src).map_err(|e| PddlError::syntax(PddlFile::Problem, e))?;
    let (d, p) = axioms::lift_universals(&d, &p);
    let d = when::split(&d, &normalize::Ctx { file: PddlFile::Domain, src: domain_src })?;
    let task = normalize::normalize(&d, domain_src, &p, problem_src)?;
    let compat = lower::Compat::new(&task);
    let protos = variants::all_protos(&task, &compat, domain_src)?;
    let goal = lower::goal_proto(&task, &compat, problem_src)?;
    let blocks = blocks::lower_all(&task, &compat, &protos, domain_src)?;
    let t = translate::translate(&task, protos, blocks, goal.as_ref(), options.identify_objects).map_err(|e| {
        let span = d.derived.first().map_or(d.span, |r| r.span);
        PddlError::at(PddlErrorKind::Unsupported, PddlFile::Domain, domain_src, span, e.to_string())
    })?;
    Ok(PddlTask {
        problem: t.problem,
        domain_name: task.domain_name.clone(),
        problem_name: task.problem_name.clone(),
        task,
        layout: t.layout,
        rules: t.rules,
        axioms: t.axioms,
        goal,
    })
}

impl PddlTask {
    /// Whether the domain gives actions costs (`(increase (total-cost) N)`); otherwise every
    /// action costs 1.
    pub fn has_action_costs(&self) -> bool {
        self.task.action_costs
    }

    /// The PDDL action a rule of [`PddlTask::problem`] stands for (several rules may stand
    /// for one action), by rule name.
    pub fn action_of_rule(&self, rule: &str) -> Option<&str> {
        self.rules.iter().find(|r| r.name == rule).map(|r| self.task.actions[r.proto.action].name.as_str())
    }

    /// The ground PDDL actions of a catplan plan of this task, `(name arg ...)` each, in order.
    /// A step whose rule is not one of this task's, or that leaves a parameter unbound, is
    /// `None`.
    pub fn ground_actions(&self, steps: &[PlanStep]) -> Vec<Option<catplan_pddl::PlanStep>> {
        steps
            .iter()
            .map(|st| {
                let info = self.rules.iter().find(|r| r.name == st.rule)?;
                let action = &self.task.actions[info.proto.action];
                let mut args = Vec::new();
                for &v in &info.proto.param_vars {
                    let var = &info.proto.cond.vars[v];
                    match var.constant {
                        Some(c) => args.push(self.task.objects[c].name.clone()),
                        None => args.push(st.bindings.get(&info.gens[v])?.to_string()),
                    }
                }
                Some(catplan_pddl::PlanStep::new(&action.name, &args))
            })
            .collect()
    }

    /// Reads an IPC plan file of this task (as Fast Downward writes it, or pyperplan) into
    /// catplan plan steps, finding for each ground action the one of its rules that applies
    /// in the state reached so far, with objects for its `exists` variables (an IPC line
    /// names only the parameters). The steps can be checked with [`catplan_plan::validate()`].
    ///
    /// # Errors
    /// A syntax error of the plan file, or a step (at its place) whose action is unknown,
    /// whose arguments do not fit, or that does not apply.
    pub fn steps_from_ipc(&self, plan_src: &str) -> Result<Vec<PlanStep>, PddlError> {
        let plan = catplan_pddl::parse_plan(plan_src).map_err(|e| PddlError::syntax(PddlFile::Plan, e))?;
        let compiled: Vec<catplan_core::CompiledRule<'_>> = self.problem.rules.iter().map(|r| r.compile()).collect();
        let mut replay = catplan_plan::Replayer::new(&self.problem);
        let mut out = Vec::new();
        for (i, st) in plan.steps.iter().enumerate() {
            let bad = |msg: String| PddlError::at(PddlErrorKind::InvalidPlan, PddlFile::Plan, plan_src, st.span, msg);
            let mut why = format!("no action `{}` with {} arguments", st.action, st.args.len());
            let mut done = None;
            for (ri, info) in self.rules.iter().enumerate().filter(|(_, r)| {
                let a = &self.task.actions[r.proto.action];
                a.name.to_lowercase() == st.action.as_str() && a.arity == st.args.len()
            }) {
                let Some(wanted) =
                    self.bindings_of(info, st).map_err(|o| bad(format!("step {}: no object `{o}`", i + 1)))?
                else {
                    continue;
                };
                let step = PlanStep { rule: info.name.clone(), bindings: wanted, shown: Vec::new() };
                match find_match(&compiled[ri], &replay, ri, &step) {
                    Some(m) => match replay.apply(ri, &m) {
                        Ok(full) => {
                            done = Some(full);
                            break;
                        }
                        Err(e) => why = e.to_string(),
                    },
                    // Why not, as the replay says it (it checks negative conditions injectively,
                    // so it may see no reason).
                    None => match replay.clone().apply_step(&step) {
                        Err(e) => why = e.to_string(),
                        Ok(_) => why = format!("a negative condition of `{}` holds", info.name),
                    },
                }
            }
            match done {
                Some(full) => out.push(full),
                None => return Err(bad(format!("step {} does not apply: {why}", i + 1))),
            }
        }
        Ok(out)
    }

    /// The bindings an IPC step gives the parameters of a rule (constants are matched through
    /// their markers); `Ok(None)` if its arguments do not fit the rule, `Err` naming an
    /// argument that is no object.
    fn bindings_of(
        &self,
        info: &RuleInfo,
        st: &catplan_pddl::PlanStep,
    ) -> Result<Option<catplan_plan::Bindings>, String> {
        let p = &info.proto;
        let mut chosen: Vec<Option<usize>> = vec![None; p.cond.vars.len()];
        for (k, arg) in st.args.iter().enumerate() {
            let o = self
                .task
                .objects
                .iter()
                .position(|o| o.name.to_lowercase() == arg.as_str())
                .ok_or_else(|| arg.to_string())?;
            let v = p.param_vars[k];
            if p.cond.vars[v].constant.is_some_and(|c| c != o) || chosen[v].is_some_and(|c| c != o) {
                return Ok(None);
            }
            chosen[v] = Some(o);
        }
        let bindings = p
            .cond
            .vars
            .iter()
            .enumerate()
            .filter(|(_, var)| var.constant.is_none())
            .filter_map(|(v, _)| chosen[v].map(|o| (info.gens[v].clone(), self.task.objects[o].name.clone())))
            .collect();
        Ok(Some(catplan_plan::Bindings(bindings)))
    }

    /// The plan as an IPC plan file: one ground action a line, `(pick-up a)`, then
    /// `; cost = N (unit cost)` (or `(general cost)` with action costs), as VAL's `Validate`
    /// and Fast Downward read and write it. A step that is not of this task is written as a
    /// comment line.
    pub fn ipc_plan(&self, steps: &[PlanStep]) -> String {
        let mut out = String::new();
        let mut cost = 0.0;
        for (st, g) in steps.iter().zip(self.ground_actions(steps)) {
            match g {
                Some(g) => {
                    out.push_str(&catplan_pddl::write_plan(&catplan_pddl::Plan { steps: vec![g], cost: None }));
                }
                None => out.push_str(&format!("; not a step of this task: {st}\n")),
            }
            cost += self.step_cost(st);
        }
        if self.task.action_costs {
            out.push_str(&format!("; cost = {cost} (general cost)\n"));
        } else {
            out.push_str(&format!("; cost = {} (unit cost)\n", steps.len()));
        }
        out
    }
}

impl PddlTask {
    /// What a step costs: its action's constant cost, or the value of its cost function at
    /// the step's objects (0 for a step that is not of this task).
    fn step_cost(&self, st: &PlanStep) -> f64 {
        let Some(info) = self.rules.iter().find(|r| r.name == st.rule) else { return 0.0 };
        let Some(f) = self.task.actions[info.proto.action].cost_fn else { return info.proto.cost };
        let p = &info.proto;
        let object = |v: usize| match p.cond.vars[v].constant {
            Some(c) => Some(c),
            None => {
                let name = st.bindings.get(&info.gens[v])?;
                self.task.objects.iter().position(|o| o.name == name)
            }
        };
        let atom = p.cond.pre.iter().find(|a| a.pred == f);
        let ground = atom.and_then(|a| a.args.iter().map(|&v| object(v)).collect::<Option<Vec<usize>>>());
        ground.and_then(|args| self.task.functions.values.get(&NAtom { pred: f, args }).copied()).unwrap_or(0.0)
    }
}

/// A valid match of a rule in the replay's state that binds the step's generators as it says
/// (the rule's own matcher, which checks negative conditions for every binding of their
/// variables).
fn find_match(
    rule: &catplan_core::CompiledRule<'_>,
    replay: &catplan_plan::Replayer<'_>,
    index: usize,
    step: &PlanStep,
) -> Option<catplan_core::Match> {
    let mut found = None;
    let _ = rule.for_each_match(replay.state(), &mut |m| {
        let full = replay.step_for(index, m);
        if step.bindings.0.iter().all(|(g, o)| full.bindings.get(g) == Some(o.as_str())) {
            found = Some(m.clone());
            std::ops::ControlFlow::Break(())
        } else {
            std::ops::ControlFlow::Continue(())
        }
    });
    found
}

/// Writes the task as a `.cat` file (schema, initial instance, rules, problem) that
/// `catplan_lang` reads back to the same problem, for `catplan import`. PDDL.md lists the
/// things the language cannot say exactly (the file notes them where they arise).
pub fn to_cat(task: &PddlTask) -> String {
    cat::write(task)
}

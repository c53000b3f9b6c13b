//! Plan validation: replay a plan (rule names and bindings by label) from the initial state,
//! checking that each step's bindings identify a valid match — a homomorphism that extends
//! them and satisfies the gluing conditions, the guards and every negative application
//! condition — and that the goal holds at the end. Failures name the step and the reason.

use crate::avoid::Avoid;
use crate::goal::GoalChecker;
use crate::plan::{Plan, PlanStep};
use crate::problem::Problem;
use crate::replay::{element_name, keep_labels, params, resolve_element, step_of};
use catplan_core::{
    AttrTypeId, CSet, HomOptions, Match, Morphism, ObId, Part, Rule, SearchPlan, Value, Violation, UNDEF,
};
use std::ops::ControlFlow;
use thiserror::Error;

/// Why a plan does not solve its problem. Steps are numbered from 1.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ValidationError {
    /// The step names a rule the problem does not have.
    #[error("step {step}: no rule is named `{rule}`")]
    UnknownRule {
        /// The step.
        step: usize,
        /// The name.
        rule: String,
    },
    /// A binding names a generator the rule's precondition does not have.
    #[error("step {step}: rule `{rule}` has no kept or deleted generator `{generator}` (it has: {known})")]
    UnknownGenerator {
        /// The step.
        step: usize,
        /// The rule.
        rule: String,
        /// The name.
        generator: String,
        /// The generators it has.
        known: String,
    },
    /// A binding names an element the state does not have.
    #[error("step {step}: `{generator}={element}`: the state has no {ob} named `{element}`")]
    UnknownElement {
        /// The step.
        step: usize,
        /// The generator.
        generator: String,
        /// The element name.
        element: String,
        /// The generator's object type.
        ob: String,
    },
    /// No homomorphism of the precondition extends the bindings.
    #[error("step {step}: `{rule}` does not match with these bindings: {why}")]
    NoMatch {
        /// The step.
        step: usize,
        /// The rule.
        rule: String,
        /// Which part has no consistent image.
        why: String,
    },
    /// Matches extend the bindings, but none may be used.
    #[error("step {step}: `{rule}` matches, but the match is not applicable: {}", .reasons.join("; "))]
    NotApplicable {
        /// The step.
        step: usize,
        /// The rule.
        rule: String,
        /// The violated conditions of the first candidate (gluing, guards, negative conditions).
        reasons: Vec<String>,
    },
    /// The rewrite failed (attribute conflicts and the like).
    #[error("step {step}: rewriting with `{rule}` failed: {why}")]
    Rewrite {
        /// The step.
        step: usize,
        /// The rule.
        rule: String,
        /// The error.
        why: String,
    },
    /// A state along the plan contains an avoided pattern ([`Problem::avoid`]); step 0 is the
    /// initial state.
    #[error("{}, which contains avoided pattern {pattern} (an `avoid` block: no state along a plan may contain it)", if *.step == 0 { "the initial state".to_string() } else { format!("step {} leads to a state", .step) })]
    Avoided {
        /// The step after which the state holds the pattern (0: the initial state).
        step: usize,
        /// The avoided pattern (1-based, in the problem's order).
        pattern: usize,
    },
    /// The plan runs, but the goal does not hold at its end.
    #[error("the goal does not hold after the last step: {why}")]
    GoalNotReached {
        /// What fails.
        why: String,
    },
}

/// A plan that validated: its cost, its steps with every binding spelled out, the states it
/// passes through (labelled as plans name elements) and the goal's match at the end.
#[derive(Clone, Debug)]
pub struct Validation {
    /// The plan with complete bindings.
    pub plan: Plan,
    /// The states after each step (the initial state first, the final state last).
    pub states: Vec<CSet>,
    /// A match of the goal in the final state.
    pub goal_match: Morphism,
}

impl Validation {
    /// The state the plan ends in.
    pub fn final_state(&self) -> &CSet {
        self.states.last().expect("the initial state is always there")
    }
}

/// Applies rules step by step from the initial state, naming elements as plans do: the
/// labelled initial state, fresh labels `g_i` for what step `i` creates.
#[derive(Clone, Debug)]
pub struct Replayer<'p> {
    problem: &'p Problem,
    state: CSet,
    /// The same state with only the labels that identify states: what the goal and the
    /// avoided patterns are checked on, as in the search (where a merge of two labelled
    /// elements keeps the label a pin names).
    identified: CSet,
    steps: Vec<PlanStep>,
    cost: f64,
}

impl<'p> Replayer<'p> {
    /// Starts at the problem's initial state.
    pub fn new(problem: &'p Problem) -> Replayer<'p> {
        let identified = keep_labels(&problem.init, &problem.identifying_labels());
        Replayer { problem, state: problem.init.clone(), identified, steps: Vec::new(), cost: 0.0 }
    }
    /// The current state.
    pub fn state(&self) -> &CSet {
        &self.state
    }
    /// The current state with only the labels that identify states (the goal's and the
    /// avoided patterns' pins): where goals and avoided patterns are checked.
    pub fn identified_state(&self) -> &CSet {
        &self.identified
    }
    /// The steps applied so far, with complete bindings.
    pub fn plan(&self) -> Plan {
        Plan { cost: self.cost, steps: self.steps.clone() }
    }
    /// Every valid match of every rule in the current state, `(rule index, match)`.
    pub fn matches(&self) -> Vec<(usize, Match)> {
        let mut out = Vec::new();
        for (i, r) in self.problem.rules.iter().enumerate() {
            for m in r.compile().matches(&self.state, usize::MAX) {
                out.push((i, m));
            }
        }
        out
    }
    /// The step that applies rule `rule` at `m` here.
    pub fn step_for(&self, rule: usize, m: &Match) -> PlanStep {
        step_of(self.problem, rule, m, &self.state)
    }
    /// Applies rule `rule` at a valid match `m`; returns the step.
    ///
    /// # Errors
    /// [`ValidationError::NotApplicable`] or [`ValidationError::Rewrite`].
    pub fn apply(&mut self, rule: usize, m: &Match) -> Result<PlanStep, ValidationError> {
        let step = self.steps.len() + 1;
        let r = &self.problem.rules[rule];
        let reasons = violations(r, &self.state, m);
        if !reasons.is_empty() {
            return Err(ValidationError::NotApplicable { step, rule: r.name.clone(), reasons });
        }
        let st = step_of(self.problem, rule, m, &self.state);
        let rw = r.rewrite(&self.state, m).map_err(|e| ValidationError::Rewrite {
            step,
            rule: r.name.clone(),
            why: e.to_string(),
        })?;
        self.state = self.problem.derived.close(&rw.state);
        self.cost += rw.cost;
        // Labels do not change matches or part ids: the same match rewrites the identified copy.
        let identified = r
            .rewrite(&self.identified, m)
            .map_err(|e| ValidationError::Rewrite { step, rule: r.name.clone(), why: e.to_string() })?
            .state;
        self.identified = self.problem.derived.close(&identified);
        self.steps.push(st.clone());
        Ok(st)
    }
    /// Applies a step given by rule name and bindings (complete or printed form).
    ///
    /// # Errors
    /// [`ValidationError`] naming the step and why it cannot be applied.
    pub fn apply_step(&mut self, st: &PlanStep) -> Result<PlanStep, ValidationError> {
        let step = self.steps.len() + 1;
        let rule = self
            .problem
            .rule_index(&st.rule)
            .ok_or_else(|| ValidationError::UnknownRule { step, rule: st.rule.clone() })?;
        let m = resolve_match(self.problem, rule, st, &self.state, step)?;
        self.apply(rule, &m)
    }
}

/// Replays `steps` from the problem's initial state (without checking the goal); returns the
/// states passed through, the initial state first. Every one of them must avoid the
/// problem's avoided patterns.
///
/// # Errors
/// [`ValidationError`] naming the first failing step and why.
pub fn replay(problem: &Problem, steps: &[PlanStep]) -> Result<(Plan, Vec<CSet>), ValidationError> {
    replay_identified(problem, steps).map(|(plan, states, _)| (plan, states))
}

/// [`replay`], and the final state with only the labels that identify states.
fn replay_identified(problem: &Problem, steps: &[PlanStep]) -> Result<(Plan, Vec<CSet>, CSet), ValidationError> {
    let avoid = Avoid::new(problem);
    let check = |step: usize, x: &CSet| match avoid.first_in(x) {
        Some(i) => Err(ValidationError::Avoided { step, pattern: i + 1 }),
        None => Ok(()),
    };
    let mut r = Replayer::new(problem);
    check(0, r.identified_state())?;
    let mut states = vec![r.state().clone()];
    for (i, st) in steps.iter().enumerate() {
        r.apply_step(st)?;
        check(i + 1, r.identified_state())?;
        states.push(r.state().clone());
    }
    Ok((r.plan(), states, r.identified))
}

/// Replays `steps` from the problem's initial state and checks the goal.
///
/// # Errors
/// [`ValidationError`] naming the first failing step and why, or that the goal does not hold.
pub fn validate(problem: &Problem, steps: &[PlanStep]) -> Result<Validation, ValidationError> {
    let (plan, states, identified) = replay_identified(problem, steps)?;
    let x = &identified;
    let goal = GoalChecker::new(&problem.goal);
    match goal.find(x) {
        Some(goal_match) => Ok(Validation { plan, states, goal_match }),
        None => {
            let why = if !goal.guards_met(x) && goal.pattern_embeds(x) {
                "no match of the goal pattern meets the goal's `where` conditions".to_string()
            } else if goal.pattern_embeds(x) {
                "every match of the goal pattern extends to a forbidden pattern".to_string()
            } else {
                let n = goal.unsatisfied_atoms(x);
                format!(
                    "the goal pattern does not embed ({n} of its {} atoms do not embed on their own)",
                    goal.n_atoms()
                )
            };
            Err(ValidationError::GoalNotReached { why })
        }
    }
}

/// Finds the valid match a step's bindings identify.
fn resolve_match(
    problem: &Problem,
    rule: usize,
    st: &PlanStep,
    x: &CSet,
    step: usize,
) -> Result<Match, ValidationError> {
    let r = &problem.rules[rule];
    let ps = params(problem, rule);
    let mut bound: Vec<(ObId, Part)> = Vec::new();
    let mut values: Vec<Part> = Vec::new();
    for (g, e) in &st.bindings.0 {
        let p = ps.iter().find(|p| p.name == *g).ok_or_else(|| ValidationError::UnknownGenerator {
            step,
            rule: r.name.clone(),
            generator: g.clone(),
            known: ps.iter().map(|p| p.name.as_str()).collect::<Vec<_>>().join(", "),
        })?;
        let y = resolve_element(x, p.ob, e).ok_or_else(|| ValidationError::UnknownElement {
            step,
            generator: g.clone(),
            element: e.clone(),
            ob: x.schema().ob_name(p.ob).into(),
        })?;
        if !bound.contains(&(p.ob, p.part)) {
            bound.push((p.ob, p.part));
            values.push(y);
        }
    }
    let plan = SearchPlan::compile(r.lhs(), &r.hom_options(), &bound);
    let mut found: Option<Match> = None;
    let mut first_reasons: Option<Vec<String>> = None;
    let _ = plan.run(x, &values, None, &mut |a| {
        let m = Match { morphism: a.to_morphism() };
        let reasons = violations(r, x, &m);
        if reasons.is_empty() {
            found = Some(m);
            ControlFlow::Break(())
        } else {
            first_reasons.get_or_insert(reasons);
            ControlFlow::Continue(())
        }
    });
    if let Some(m) = found {
        return Ok(m);
    }
    if let Some(reasons) = first_reasons {
        return Err(ValidationError::NotApplicable { step, rule: r.name.clone(), reasons });
    }
    let why = match plan.first_stuck_part(x, &values) {
        Some((o, p)) => {
            let what = match r.lhs().label(o, p) {
                Some(l) => format!("generator `{l}`"),
                None => format!("an implied {} of the precondition", x.schema().ob_name(o)),
            };
            format!("{what} has no image consistent with the bindings and the rule's matching conditions (monic, morphisms, attributes)")
        }
        None => "no homomorphism extends the bindings".into(),
    };
    Err(ValidationError::NoMatch { step, rule: r.name.clone(), why })
}

/// Every reason a homomorphism `L -> x` is not a usable match, described.
pub(crate) fn violations(r: &Rule, x: &CSet, m: &Match) -> Vec<String> {
    let mut out: Vec<String> = r.gluing_violations(x, &|o, p| m.at(o, p)).iter().map(|v| describe(r, x, v)).collect();
    let var = |t: AttrTypeId, i: u32| m.var(t, i);
    for (i, g) in r.guards.iter().enumerate() {
        if !g.holds(&var) {
            out.push(Violation::Guard { index: i }.describe(x));
        }
    }
    if out.is_empty() {
        // Merged values, computed values and keys, once the match is otherwise usable.
        out.extend(r.effect_violations(x, m).iter().map(|v| v.describe_in(r, x)));
    }
    for i in 0..r.nacs().len() {
        if nac_holds(r, i, x, m) {
            out.push(format!("negative application condition {} holds (the forbidden pattern is present)", i + 1));
        }
    }
    out
}

/// Describes a gluing violation with element names.
fn describe(r: &Rule, x: &CSet, v: &Violation) -> String {
    let s = x.schema();
    match v {
        Violation::Dangling { hom, part, target } => {
            let h = s.hom(*hom);
            format!(
                "dangling condition: {} `{}` would point along `{}` at the deleted {} `{}`",
                s.ob_name(h.dom),
                element_name(x, h.dom, *part),
                h.name,
                s.ob_name(h.codom),
                element_name(x, h.codom, *target)
            )
        }
        Violation::Identification { ob, parts, image } => {
            let name = |p: Part| r.lhs().label(*ob, p).map_or_else(|| format!("#{}", p + 1), str::to_string);
            format!(
                "identification condition: `{}` and `{}` (at least one deleted) both match {} `{}`",
                name(parts.0),
                name(parts.1),
                s.ob_name(*ob),
                element_name(x, *ob, *image)
            )
        }
        other => other.describe(x),
    }
}

/// Whether the match extends to the rule's `i`-th negative condition (injectively on the
/// object types the condition says, as the core's matcher does).
pub(crate) fn nac_holds(r: &Rule, i: usize, x: &CSet, m: &Match) -> bool {
    let nac = &r.nacs()[i];
    let s = r.lhs().schema();
    let mut bound = Vec::new();
    let mut values = Vec::new();
    for o in s.obs() {
        for y in nac.n.parts(o) {
            let mut img = UNDEF;
            for xl in r.lhs().parts(o).filter(|&xl| nac.map.at(o, xl) == y) {
                let v = m.at(o, xl);
                if img != UNDEF && img != v {
                    return false;
                }
                img = v;
            }
            if img != UNDEF {
                bound.push((o, y));
                values.push(img);
            }
        }
    }
    let mut bound_vars = Vec::new();
    let mut vars = Vec::new();
    for t in s.attrtypes() {
        for (li, v) in nac.map.var_component(t).iter().enumerate() {
            if let Value::Var(j) = v {
                if !bound_vars.contains(&(t, *j)) {
                    bound_vars.push((t, *j));
                    vars.push(m.var(t, li as u32).unwrap_or(Value::Var(u32::MAX)));
                }
            }
        }
    }
    let opts = HomOptions { monic: nac.monic.clone(), ..Default::default() };
    let plan = SearchPlan::compile_with_vars(&nac.n, &opts, &bound, &bound_vars);
    plan.run_with_vars(x, &values, &vars, None, &mut |_| ControlFlow::Break(())).is_break()
}

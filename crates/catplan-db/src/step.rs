//! One DPO step as one transaction: the rows the step needs read inside it (`local.rs`; the
//! whole world where that read cannot answer, or where the step fails on the rows read, so
//! that a refusal always speaks for the whole world), the match found (or the given bindings
//! checked) by the core's rule search, the rewrite done by the core, and only the difference
//! written — deletes, inserts, changed values — with a log entry. Where the schema has
//! derived relations the step reads the whole world (a derived fact may rest on any row),
//! starts from the derived facts recomputed and recomputes them after the rewrite, as the
//! planner does; the derived rows that changed, stale ones included, are written with the
//! rest. If the match no longer holds, nothing is written and the error says which element or
//! fact is gone; a result that would break one of the schema's path equations is refused the
//! same way.

use crate::backend::{Backend, SqlValue};
use crate::ddl::META;
use crate::diff::{diff_with, Diff};
use crate::error::DbError;
use crate::explain::missing_fact;
use crate::local::read_local;
use crate::log;
use crate::read::{read, Snapshot};
use crate::world::{Ctx, World};
use crate::write::write_diff;
use catplan_core::{CSet, DerivedRelations, ObId, Rule};
use catplan_plan::{Goal, PlanStep, Problem, Replayer, ValidationError};
use std::sync::Arc;

/// The rules a world's steps may use, with the order their generators print in, and the
/// schema's derived relations, recomputed after every step.
#[derive(Clone, Debug)]
pub struct RuleSet {
    /// The rules.
    pub rules: Vec<Rule>,
    /// Per rule, its generators in print order (may be empty).
    pub orders: Vec<Vec<String>>,
    /// The derived relations (`derived R { ... }` of the schema), if any.
    pub derived: Option<Arc<DerivedRelations>>,
}

impl RuleSet {
    /// Rules with their generators' print order, and no derived relations.
    pub fn new(rules: Vec<Rule>, orders: Vec<Vec<String>>) -> RuleSet {
        RuleSet { rules, orders, derived: None }
    }

    /// The same rules over a schema with these derived relations.
    pub fn with_derived(mut self, derived: Arc<DerivedRelations>) -> RuleSet {
        self.derived = (!derived.is_empty()).then_some(derived);
        self
    }
}

/// Which step to take.
#[derive(Clone, Debug)]
pub enum StepRequest {
    /// A rule and bindings of (some of) its generators to element names, as a plan step.
    Bindings(PlanStep),
    /// The `k`-th match (from 1) of a rule, in the order `catplan match` lists them.
    Nth {
        /// The rule.
        rule: String,
        /// Which match.
        k: usize,
    },
}

/// A step that was committed.
#[derive(Clone, Debug)]
pub struct Applied {
    /// The step with every binding spelled out.
    pub step: PlanStep,
    /// Its number in the event log.
    pub seq: i64,
    /// The rows it wrote.
    pub diff: Diff,
    /// The rows the step read, after it: the whole world when it read the whole world.
    pub after: CSet,
    /// How much of the world the step read.
    pub read: ReadScope,
}

/// How much of the world a step read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ReadScope {
    /// Only the rows it needs: how many.
    Local(usize),
    /// The whole world, and why.
    Whole(String),
}

/// Which read a step starts from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReadMode {
    /// The rows the step needs, the whole world where they cannot answer (the default).
    Local,
    /// The whole world (the reference the local read is tested against).
    Whole,
}

impl World {
    /// Applies one step in one transaction (see the module docs).
    pub fn apply(&mut self, rules: &RuleSet, req: &StepRequest) -> Result<Applied, DbError> {
        self.apply_with(rules, req, ReadMode::Local)
    }

    /// [`World::apply`], starting from the given read.
    pub fn apply_with(&mut self, rules: &RuleSet, req: &StepRequest, mode: ReadMode) -> Result<Applied, DbError> {
        self.write(|db, ctx| apply_in(db, ctx, rules, req, mode))
    }
}

/// The planner's problem whose initial state is `state` (no goal): what the core's replay needs,
/// and `state` named as the problem names it (the rows as read, before their derived facts are
/// recomputed). With `named`, the state's implied elements are named already (see `local.rs`)
/// and the problem keeps it as it is. With derived relations the problem's initial state is
/// closed: the replay starts from the facts the planner would hold, whatever the rows said.
pub fn problem_at(ctx: &Ctx, state: CSet, rules: &RuleSet, named: bool) -> Result<(Problem, CSet), DbError> {
    let invalid = |e: String| DbError::InvalidWorld { world: ctx.name.to_string(), why: e };
    let schema = ctx.schema.clone();
    let given = named.then(|| state.clone());
    let mut p = Problem::new(schema.clone(), state, rules.rules.clone(), Goal::never(schema))
        .map_err(|e| invalid(e.to_string()))?;
    if let Some(x) = given {
        p.init = x;
    }
    for (i, order) in rules.orders.iter().enumerate().filter(|(_, o)| !o.is_empty()) {
        p = p.with_generator_order(i, order.clone()).map_err(|e| DbError::Input(e.to_string()))?;
    }
    let read = p.init.clone();
    if let Some(d) = &rules.derived {
        p = p.with_derived((**d).clone()).map_err(|e| DbError::Input(e.to_string()))?;
    }
    Ok((p, read))
}

fn apply_in(
    db: &mut dyn Backend,
    ctx: &Ctx,
    rules: &RuleSet,
    req: &StepRequest,
    mode: ReadMode,
) -> Result<Applied, DbError> {
    let mut t = Phases::start();
    let mut why = "asked for".to_string();
    if rules.derived.is_some() {
        why = "the schema has derived relations, recomputed from the whole world".to_string();
    } else if mode == ReadMode::Local {
        match read_local(db, ctx, rules, req)? {
            Ok(snap) => {
                let n = snap.ids.iter().map(Vec::len).sum();
                t.lap(&format!("local read ({n} rows)"));
                match take_step(ctx, rules, req, snap, &mut t) {
                    Ok(done) => return commit(db, ctx, done, ReadScope::Local(n), &mut t),
                    Err(e) => why = format!("the step does not apply to the rows read: {e}"),
                }
            }
            Err(w) => why = w,
        }
    }
    let snap = read(db, ctx)?;
    t.lap(&format!("whole-world read ({why})"));
    let done = take_step(ctx, rules, req, snap, &mut t)?;
    commit(db, ctx, done, ReadScope::Whole(why), &mut t)
}

/// A step taken on a snapshot, not yet written.
struct Taken {
    step: PlanStep,
    diff: Diff,
    after: CSet,
}

/// Finds the match and rewrites on the snapshot; computes the rows to write.
fn take_step(ctx: &Ctx, rules: &RuleSet, req: &StepRequest, snap: Snapshot, t: &mut Phases) -> Result<Taken, DbError> {
    let (problem, read) = problem_at(ctx, snap.state, rules, snap.named)?;
    let mut rp = Replayer::new(&problem);
    let step = take(&mut rp, &problem, ctx, req)?;
    let after = rp.state().clone();
    if !ctx.schema.equations().is_empty() {
        after.validate().map_err(|e| DbError::NotApplicable {
            world: ctx.name.to_string(),
            step: step.to_string(),
            why: format!("the step would break the schema's equations: {e}"),
        })?;
    }
    t.lap("match+rewrite");
    let derived: Vec<ObId> = ctx.schema.obs().filter(|&o| problem.derived.is_derived(o)).collect();
    let diff = diff_with(&read, &snap.ids, &snap.next_ids, &after, &derived)?;
    t.lap("diff");
    Ok(Taken { step, diff, after })
}

/// Writes a taken step's rows, the creation counter and the log entry.
fn commit(db: &mut dyn Backend, ctx: &Ctx, done: Taken, read: ReadScope, t: &mut Phases) -> Result<Applied, DbError> {
    write_diff(db, ctx.name, ctx.schema, &done.diff)?;
    let sql = format!("UPDATE {META} SET creations = {}", db.placeholder(1));
    db.exec(&sql, &[SqlValue::Int(i64::from(done.after.creations()))])?;
    let seq = log::append(db, ctx.schema, "step", Some(&done.step), &done.diff)?;
    t.lap("write");
    Ok(Applied { step: done.step, seq, diff: done.diff, after: done.after, read })
}

/// The environment variable that makes a step print how long each phase took (stderr).
pub const TIMING_VAR: &str = "CATPLAN_DB_TIMING";

/// Phase timings of a step, printed when [`TIMING_VAR`] is set.
struct Phases(Option<std::time::Instant>);

impl Phases {
    fn start() -> Phases {
        Phases(std::env::var_os(TIMING_VAR).map(|_| std::time::Instant::now()))
    }
    fn lap(&mut self, what: &str) {
        if let Some(t) = self.0 {
            eprintln!("catplan-db: {what}: {:.1} ms", t.elapsed().as_secs_f64() * 1000.0);
            self.0 = Some(std::time::Instant::now());
        }
    }
}

/// Takes the step in the replayer, or says why it does not apply.
fn take(rp: &mut Replayer, problem: &Problem, ctx: &Ctx, req: &StepRequest) -> Result<PlanStep, DbError> {
    let gone = |step: String, e: ValidationError| DbError::NotApplicable {
        world: ctx.name.to_string(),
        step,
        why: strip_step(&e.to_string()),
    };
    match req {
        StepRequest::Bindings(st) => {
            let i = problem.rule_index(&st.rule).ok_or_else(|| unknown_rule(problem, &st.rule))?;
            rp.apply_step(st).map_err(|e| match (&e, missing_fact(&problem.rules[i], st, rp.state())) {
                (ValidationError::NoMatch { .. }, Some(why)) => {
                    DbError::NotApplicable { world: ctx.name.to_string(), step: st.to_string(), why }
                }
                _ => gone(st.to_string(), e),
            })
        }
        StepRequest::Nth { rule, k } => {
            let i = problem.rule_index(rule).ok_or_else(|| unknown_rule(problem, rule))?;
            let ms = problem.rules[i].compile().matches(rp.state(), *k);
            let Some(m) = k.checked_sub(1).and_then(|j| ms.get(j)) else {
                let n = ms.len();
                return Err(DbError::NotApplicable {
                    world: ctx.name.to_string(),
                    step: format!("match {k} of `{rule}`"),
                    why: format!("the rule has {n} match{} in the world now", if n == 1 { "" } else { "es" }),
                });
            };
            let st = rp.step_for(i, m);
            rp.apply(i, m).map_err(|e| gone(st.to_string(), e))
        }
    }
}

fn unknown_rule(problem: &Problem, rule: &str) -> DbError {
    let names: Vec<&str> = problem.rules.iter().map(|r| r.name.as_str()).collect();
    DbError::Input(format!("no rule named `{rule}` (the rules: {})", names.join(", ")))
}

/// A replay error without its `step N: ` prefix (a world step is not numbered).
fn strip_step(s: &str) -> String {
    match s.split_once(": ") {
        Some((head, rest)) if head.starts_with("step ") => rest.to_string(),
        _ => s.to_string(),
    }
}

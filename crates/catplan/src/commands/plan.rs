//! `catplan plan`: search a `.cat` problem for a plan and print it with its statistics.

use super::{input_error, load_cat, no_such_item};
use crate::cli::PlanArgs;
use crate::failure::Failure;
use crate::output::emit;
use catplan_lang::{to_plan_problem, ItemKind, Loaded, ProblemDecl};
use catplan_plan::{Dedupe, LimitKind, Limits, Plan, Problem, SearchConfig, SearchResult, Status};
use serde_json::json;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

pub fn run(a: &PlanArgs) -> Result<(), Failure> {
    let started = Instant::now();
    if let Some(files) = &a.pddl {
        return run_pddl(a, &files[0], &files[1], started);
    }
    let file = a.file.as_deref().expect("clap requires FILE without --pddl");
    let loaded = load_cat(file, a.json)?;
    let decl = find_problem(&loaded, file, a.problem.as_deref(), a.json)?;
    let mut problem = to_plan_problem(&loaded.module, decl).map_err(|e| input_error(a.json, format!("{file}: {e}")))?;
    if let Some(world) = &a.db {
        super::db::world_for_plan(&mut problem, &loaded, &decl.schema, world, file, a.json)?;
    }
    let config = search_config(a, started)?;
    let mut found = Improvements::new(a, &plan_text);
    let result = search(&problem, &config, &mut |p, t| found.add(p, t))
        .map_err(|e| input_error(a.json, format!("{file}: {e}")))?;
    if let Some(path) = &a.report {
        emit(Some(path), &crate::report::render_html(&loaded.module, decl, &problem, &result))?;
    }
    let text = result.plan().map(|p| plan_text(&p));
    report(a, &config, &problem, &result, text, found.finish()?)
}

/// Plans a PDDL task; the plan prints (and `--plan-out` writes) in IPC form with PDDL names.
fn run_pddl(a: &PlanArgs, domain: &str, problem_file: &str, started: Instant) -> Result<(), Failure> {
    if a.report.is_some() {
        return Err(input_error(a.json, "--report needs a .cat problem (try `catplan import` first)".into()));
    }
    let task = load_pddl(domain, problem_file, a.json)?;
    let config = search_config(a, started)?;
    let ipc = |p: &Plan| task.ipc_plan(&p.steps);
    let mut found = Improvements::new(a, &ipc);
    let result = search(&task.problem, &config, &mut |p, t| found.add(p, t))
        .map_err(|e| input_error(a.json, format!("{problem_file}: {e}")))?;
    let text = result.solved().then(|| task.ipc_plan(&result.steps));
    let reported = report(a, &config, &task.problem, &result, text, found.finish()?);
    // The process ends here: a task of millions of parts is left to the operating system
    // rather than freed for seconds past the time limit.
    std::mem::forget(task);
    reported
}

/// The plans `--anytime` finds, each reported as it comes: a comment line on stdout (not
/// with `--json`) and `--plan-out` rewritten with it; kept for the JSON's `plans`.
struct Improvements<'a> {
    args: &'a PlanArgs,
    text: &'a dyn Fn(&Plan) -> String,
    plans: Vec<serde_json::Value>,
    error: Option<Failure>,
}

impl<'a> Improvements<'a> {
    fn new(args: &'a PlanArgs, text: &'a dyn Fn(&Plan) -> String) -> Improvements<'a> {
        Improvements { args, text, plans: Vec::new(), error: None }
    }

    /// Reports a plan found `secs` seconds into the search (only with `--anytime`).
    fn add(&mut self, plan: &Plan, secs: f64) {
        if !self.args.anytime {
            return;
        }
        let text = (self.text)(plan);
        let n = plan.steps.len();
        if !self.args.json {
            emit(None, &format!("; plan {}: cost {}, {n} steps, {secs:.2} s\n", self.plans.len() + 1, plan.cost)).ok();
        }
        if let Some(path) = &self.args.plan_out {
            if let Err(e) = emit(Some(path), &text) {
                self.error.get_or_insert(e);
            }
        }
        self.plans.push(json!({"cost": plan.cost, "steps": n, "secs": secs, "plan": text}));
    }

    /// The plans found, or the first error writing one.
    fn finish(self) -> Result<Vec<serde_json::Value>, Failure> {
        self.error.map_or(Ok(self.plans), Err)
    }
}

/// Reads and translates a PDDL domain and problem, rendering errors at their place.
pub(crate) fn load_pddl(domain: &str, problem: &str, json: bool) -> Result<catplan_io::pddl::PddlTask, Failure> {
    let (d, p) = (crate::output::read(domain)?, crate::output::read(problem)?);
    catplan_io::pddl::load(&d, &p).map_err(|e| {
        let (name, src) = match e.file {
            catplan_io::pddl::PddlFile::Domain => (domain, &d),
            _ => (problem, &p),
        };
        input_error(json, e.render(name, src))
    })
}

/// The problem named on the command line, or the file's only one.
pub(crate) fn find_problem<'a>(
    loaded: &'a Loaded,
    file: &str,
    name: Option<&str>,
    json: bool,
) -> Result<&'a ProblemDecl, Failure> {
    let m = &loaded.module;
    match name {
        Some(n) => m.problem(n).ok_or_else(|| no_such_item(json, file, m, n, Some(ItemKind::Problem))),
        None => match m.problems.as_slice() {
            [only] => Ok(only),
            [] => Err(input_error(json, format!("{file}: has no problem to solve"))),
            many => {
                let names: Vec<&str> = many.iter().map(|p| p.name.as_str()).collect();
                Err(input_error(
                    json,
                    format!("{file}: has {} problems; choose one with --problem ({})", many.len(), names.join(", ")),
                ))
            }
        },
    }
}

/// The search configuration the options ask for; `--max-time` counts from `started` (the
/// command's start), so reading and translating the input spend the same budget.
fn search_config(a: &PlanArgs, started: Instant) -> Result<SearchConfig, Failure> {
    let mut c =
        SearchConfig::choose_named(a.search.as_deref(), a.heuristic.as_deref(), a.optimal).map_err(Failure::Input)?;
    c.weight = a.weight;
    c.depth_bound = a.depth_bound;
    c.preferred_operators = !a.no_preferred;
    c.alternate = !a.no_alternate;
    c.ground = !a.no_ground;
    c.landmarks_after = (!a.no_landmarks).then_some(a.landmarks_after);
    c.dedupe = if a.no_iso { Dedupe::Exact } else { Dedupe::Isomorphism };
    c.anytime = a.anytime;
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    // Ctrl-C asks the search to stop; it then returns its statistics like any other limit.
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    c.limits = Limits {
        max_time: a.max_time.and_then(|l| l.0).map(|t| t.saturating_sub(started.elapsed())),
        max_states: a.max_states.and_then(|l| l.0),
        // Without --max-memory, a ceiling of four fifths of the machine's memory keeps a
        // runaway search from taking the machine down (`--max-memory inf` lifts it).
        max_memory_mb: a.max_memory.map_or_else(catplan_plan::default_memory_ceiling_mb, |l| l.0),
        cancel: Some(cancel),
    };
    Ok(c)
}

/// Runs the search, with a progress line on stderr when it is a terminal, calling `improved`
/// with each plan found.
pub(crate) fn search(
    problem: &Problem,
    config: &SearchConfig,
    improved: &mut dyn FnMut(&Plan, f64),
) -> Result<SearchResult, catplan_plan::PlanError> {
    if !std::io::stderr().is_terminal() {
        return catplan_plan::plan_anytime(problem, config, &mut |_| {}, improved);
    }
    // At most ten lines a second: the ground form expands millions of states a second.
    let mut last = f64::NEG_INFINITY;
    let result = catplan_plan::plan_anytime(
        problem,
        config,
        &mut |p| {
            if p.elapsed_secs - last < 0.1 {
                return;
            }
            last = p.elapsed_secs;
            eprint!(
                "\r{:.1}s: expanded {}, generated {}, stored {}, open {}, g {} h {}   ",
                p.elapsed_secs, p.expanded, p.generated, p.stored, p.open, p.g, p.h
            );
        },
        improved,
    );
    eprint!("\r\x1b[K");
    result
}

/// Prints the plan `text` (stdout) and a summary (stderr), or the JSON result; writes
/// `--plan-out`.
fn report(
    a: &PlanArgs,
    config: &SearchConfig,
    problem: &Problem,
    r: &SearchResult,
    text: Option<String>,
    plans: Vec<serde_json::Value>,
) -> Result<(), Failure> {
    if let (Some(path), Some(text)) = (&a.plan_out, &text) {
        emit(Some(path), text)?;
    }
    if a.json {
        let mut v = serde_json::to_value(r).map_err(|e| Failure::Input(e.to_string()))?;
        v["search"] = json!({"algorithm": config.algorithm.name(), "heuristic": config.heuristic.name()});
        if a.pddl.is_some() {
            v["ipc"] = json!(text);
        }
        if a.anytime {
            v["plans"] = json!(plans);
        }
        emit(None, &format!("{v}\n"))?;
    } else {
        if let Some(text) = &text {
            emit(None, text)?;
        }
        if let (true, Some(plan)) = (a.show_states, r.plan()) {
            show_states(problem, &plan)?;
        }
        eprintln!("{}", summary(config, r));
    }
    match r.status {
        Status::Solved => Ok(()),
        _ => Err(Failure::Reported(3)),
    }
}

/// One step a line.
pub(crate) fn plan_text(plan: &catplan_plan::Plan) -> String {
    plan.steps.iter().map(|s| format!("{s}\n")).collect()
}

/// The one-paragraph account of how the search went.
fn summary(config: &SearchConfig, r: &SearchResult) -> String {
    let s = &r.stats;
    let head = match r.status {
        Status::Solved => {
            let n = r.steps.len();
            let proof = if r.optimal { "optimal" } else { "not proven optimal" };
            format!("solved: cost {}, {n} step{}, {proof}", r.cost.unwrap_or(0.0), if n == 1 { "" } else { "s" })
        }
        Status::Unsolvable => "unsolvable: the reachable states are exhausted and none satisfies the goal".into(),
        Status::Limit => {
            let memory = config.limits.max_memory_mb.filter(|_| r.limit == Some(LimitKind::Memory));
            format!(
                "stopped: the {}{} limit was reached before a plan was found",
                r.limit.map_or("search".to_string(), |l| format!("{l:?}").to_lowercase()),
                memory.map_or(String::new(), |m| format!(" ({m} MB)"))
            )
        }
    };
    let ground = s.ground_actions.map_or(String::new(), |n| format!(", on the ground form ({n} ground actions)"));
    format!(
        "{head}\n{} / {}: expanded {}, generated {}, stored {}, duplicates pruned {} ({} up to isomorphism), {:.0} states/s, peak memory {:.1} MB, {:.3} s{ground}",
        config.algorithm.name(), config.heuristic.name(), s.expanded, s.generated, s.stored, s.duplicates, s.iso_duplicates, s.states_per_second, s.peak_memory_mb, s.time_secs
    )
}

/// Prints the state after each step (`--show-states`).
fn show_states(problem: &Problem, plan: &catplan_plan::Plan) -> Result<(), Failure> {
    let v = catplan_plan::validate(problem, &plan.steps)
        .map_err(|e| Failure::Input(format!("internal: the plan does not replay: {e}")))?;
    let mut out = String::new();
    for (i, x) in v.states.iter().enumerate() {
        let title = if i == 0 { "initial state".to_string() } else { format!("after step {i}: {}", plan.steps[i - 1]) };
        out.push_str(&format!("\n# {title}\n"));
        out.push_str(&crate::format::tables(x, &catplan_lang::element_names(x), "  "));
    }
    emit(None, &out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::{Cli, Command};
    use clap::Parser;
    use std::time::Duration;

    /// `--max-time` is the whole command's budget: what reading the input took is not given
    /// to the search again (a 260,000-line PDDL domain takes seconds to translate).
    #[test]
    fn the_time_limit_counts_from_the_command_start() {
        let cli = Cli::try_parse_from(["catplan", "plan", "--pddl", "d.pddl", "p.pddl", "--max-time", "5"]).unwrap();
        let Command::Plan(a) = cli.command else { panic!("not a plan command") };
        let started = Instant::now() - Duration::from_secs(3);
        let left = search_config(&a, started).unwrap().limits.max_time.unwrap();
        assert!(left <= Duration::from_secs(2), "{left:?} left of 5 s after 3 s of reading");
        let late = Instant::now() - Duration::from_secs(9);
        assert_eq!(search_config(&a, late).unwrap().limits.max_time, Some(Duration::ZERO));
    }
}

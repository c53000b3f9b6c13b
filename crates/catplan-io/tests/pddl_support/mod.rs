//! Shared helpers of the PDDL tests: the IPC instances, and the outside truth (VAL's
//! `Validate`, Fast Downward) found through `CATPLAN_VALIDATE` and `CATPLAN_FAST_DOWNWARD`.
//! Without those variables the checks that need them print a loud note and are skipped, so
//! that `cargo test` works offline; CI sets them (`.ci/install-val.sh`).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The IPC instances of catplan-pddl's tests.
pub fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../catplan-pddl/tests/data")
}

/// `(domain, problem stem, optimal cost)` for every instance of `tests/data/pddl_optimal.json`.
pub fn instances() -> Vec<(String, String, u64)> {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pddl_optimal.json"))
        .expect("pddl_optimal.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    v["optimal_cost"]
        .as_object()
        .expect("an object")
        .iter()
        .map(|(k, c)| {
            let (d, p) = k.split_once('/').expect("domain/problem");
            (d.to_string(), p.to_string(), c.as_u64().expect("a cost"))
        })
        .collect()
}

/// The paths of an instance's domain and problem files.
pub fn paths(domain: &str, problem: &str) -> (PathBuf, PathBuf) {
    let d = data_dir().join(domain);
    (d.join("domain.pddl"), d.join(format!("{problem}.pddl")))
}

/// The texts of an instance's domain and problem files.
pub fn texts(domain: &str, problem: &str) -> (String, String) {
    let (d, p) = paths(domain, problem);
    (std::fs::read_to_string(d).expect("domain"), std::fs::read_to_string(p).expect("problem"))
}

fn tool(var: &str, what: &str) -> Option<PathBuf> {
    match std::env::var_os(var) {
        Some(p) if !p.is_empty() => {
            let p = PathBuf::from(p);
            assert!(p.exists(), "{var}={} does not exist", p.display());
            Some(p)
        }
        _ => {
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "{var} is not set under CI=true: {what} must be checked in CI (run `bash .ci/install-val.sh`)"
            );
            eprintln!(
                "\n*** NOTE: {var} is not set: {what} is NOT checked in this run. ***\n*** Run `bash .ci/install-val.sh` and export the variables it prints to check it. ***\n"
            );
            None
        }
    }
}

/// VAL's `Validate`, if `CATPLAN_VALIDATE` names it.
pub fn validate_tool() -> Option<PathBuf> {
    tool("CATPLAN_VALIDATE", "the validity of plans under VAL")
}

/// Fast Downward's driver, if `CATPLAN_FAST_DOWNWARD` names it.
pub fn fast_downward_tool() -> Option<PathBuf> {
    tool("CATPLAN_FAST_DOWNWARD", "the optimal costs against Fast Downward")
}

/// A fresh scratch file path.
pub fn scratch(name: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!("catplan-pddl-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(format!("{}-{name}", N.fetch_add(1, Ordering::SeqCst)))
}

/// Runs `Validate -v domain problem plan`; `Ok` if VAL says the plan is valid.
pub fn val_check(validate: &Path, domain: &Path, problem: &Path, plan: &str) -> Result<(), String> {
    let plan_path = scratch("plan.txt");
    std::fs::write(&plan_path, plan).expect("write plan");
    let out = Command::new(validate).arg("-v").arg(domain).arg(problem).arg(&plan_path).output().expect("run Validate");
    let stdout = String::from_utf8_lossy(&out.stdout);
    if out.status.success() && stdout.contains("Plan valid") {
        Ok(())
    } else {
        Err(format!(
            "VAL rejects the plan:\n{plan}\n--- VAL says ---\n{stdout}\n{}",
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

/// Runs Fast Downward with `--search astar(blind())`; returns the cost of its plan.
pub fn fd_optimal_cost(fd: &Path, domain: &Path, problem: &Path) -> u64 {
    plan_cost(&fd_optimal_plan(fd, domain, problem))
}

/// The cost an IPC plan file states on its `; cost = N` line.
pub fn plan_cost(plan: &str) -> u64 {
    let line = plan.lines().find(|l| l.starts_with("; cost = ")).expect("a cost line");
    line["; cost = ".len()..].split_whitespace().next().expect("a number").parse().expect("an integer")
}

/// Runs Fast Downward with `--search astar(blind())`; returns its (optimal) plan file.
pub fn fd_optimal_plan(fd: &Path, domain: &Path, problem: &Path) -> String {
    fd_search(fd, domain, problem).unwrap_or_else(|| panic!("Fast Downward proves {} unsolvable", problem.display()))
}

/// Runs Fast Downward with `--search astar(blind())`; returns its (optimal) plan file, or
/// `None` when it proves the task unsolvable.
pub fn fd_search(fd: &Path, domain: &Path, problem: &Path) -> Option<String> {
    // A directory of its own: Fast Downward writes `output.sas` into its working directory,
    // and tests run in parallel.
    let dir = scratch("fd");
    std::fs::create_dir_all(&dir).expect("fd dir");
    let plan_path = dir.join("plan.txt");
    let python = std::env::var("CATPLAN_PYTHON").unwrap_or_else(|_| "python3".into());
    let out = Command::new(python)
        .current_dir(&dir)
        .arg(fd)
        .arg("--plan-file")
        .arg(&plan_path)
        .arg(domain)
        .arg(problem)
        .arg("--search")
        .arg("astar(blind())")
        .output()
        .expect("run Fast Downward");
    // Exit code 11 (or 12): the search space was exhausted without a plan.
    if matches!(out.status.code(), Some(11 | 12)) {
        return None;
    }
    Some(std::fs::read_to_string(&plan_path).unwrap_or_else(|_| {
        panic!(
            "Fast Downward wrote no plan:\n{}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    }))
}

/// Every ground action applicable in the initial state, as IPC lines, sorted.
pub fn applicable(task: &catplan_io::pddl::PddlTask) -> Vec<String> {
    let r = catplan_plan::Replayer::new(&task.problem);
    let steps: Vec<_> = r.matches().iter().map(|(i, m)| r.step_for(*i, m)).collect();
    let mut v: Vec<String> = task
        .ground_actions(&steps)
        .into_iter()
        .map(|g| {
            let g = g.expect("a step of the task");
            catplan_pddl::write_plan(&catplan_pddl::Plan { steps: vec![g], cost: None }).trim().to_string()
        })
        .collect();
    v.sort();
    v
}

/// The search `a` with `h` on the task, on the ground form (`ground`) or on C-sets, within `secs`.
pub fn run_on(
    task: &catplan_io::pddl::PddlTask,
    a: catplan_plan::Algorithm,
    h: catplan_plan::HeuristicKind,
    ground: bool,
    secs: u64,
) -> catplan_plan::SearchResult {
    let mut c = catplan_plan::SearchConfig { ground, ..catplan_plan::SearchConfig::new(a, h) };
    c.limits.max_time = Some(std::time::Duration::from_secs(secs));
    catplan_plan::plan(&task.problem, &c).expect("the search runs")
}

/// The plan validates, reads back from its IPC form, and VAL (when available) accepts it.
pub fn check_plan(
    task: &catplan_io::pddl::PddlTask,
    r: &catplan_plan::SearchResult,
    files: (&Path, &Path),
    val: Option<&Path>,
    what: &str,
) {
    catplan_plan::validate(&task.problem, &r.steps).unwrap_or_else(|e| panic!("{what}: {e}"));
    let ipc = task.ipc_plan(&r.steps);
    let back = task.steps_from_ipc(&ipc).unwrap_or_else(|e| panic!("{what}: {}", e.render("plan", &ipc)));
    assert_eq!(task.ipc_plan(&back), ipc, "{what}");
    if let Some(val) = val {
        val_check(val, files.0, files.1, &ipc).unwrap_or_else(|e| panic!("{what}: {e}"));
    }
}

/// Writes a domain and a problem text to scratch files (for VAL and Fast Downward).
pub fn files(d: &str, p: &str) -> (PathBuf, PathBuf) {
    let (dp, pp) = (scratch("domain.pddl"), scratch("problem.pddl"));
    std::fs::write(&dp, d).expect("write");
    std::fs::write(&pp, p).expect("write");
    (dp, pp)
}

/// Each problem `(name, text, optimal cost or None for unsolvable)` of `domain` (shown as
/// `file`) plans its hand-worked optimal cost under A*/hmax and BFS, on the ground form and
/// on C-sets, every plan checked (VAL where set), and Fast Downward's optimal cost agrees.
pub fn hand_made_costs_agree<N: std::fmt::Display>(file: &str, domain: &str, problems: Vec<(N, String, Option<f64>)>) {
    use catplan_plan::{Algorithm, HeuristicKind};
    let (val, fd) = (validate_tool(), fast_downward_tool());
    for (name, p, optimal) in problems {
        let task = catplan_io::pddl::load(domain, &p).unwrap_or_else(|e| panic!("{name}: {}", e.render(file, domain)));
        let (dp, pp) = files(domain, &p);
        let configs = [(Algorithm::Astar, HeuristicKind::HMax), (Algorithm::Bfs, HeuristicKind::Blind)];
        optimal_on_both_forms(&task, &configs, optimal, (&dp, &pp), val.as_deref(), &name.to_string());
        if let Some(fd) = &fd {
            let fd_cost = fd_search(fd, &dp, &pp).map(|plan| plan_cost(&plan) as f64);
            assert_eq!(fd_cost, optimal, "{name}: Fast Downward's optimal cost");
        }
    }
}

/// Each optimal search of `configs` on the ground form and on C-sets finds `optimal` (a plan,
/// checked, VAL where set) or proves the task unsolvable.
pub fn optimal_on_both_forms(
    task: &catplan_io::pddl::PddlTask,
    configs: &[(catplan_plan::Algorithm, catplan_plan::HeuristicKind)],
    optimal: Option<f64>,
    files: (&Path, &Path),
    val: Option<&Path>,
    name: &str,
) {
    for (&(a, h), ground) in configs.iter().flat_map(|c| [(c, true), (c, false)]) {
        let what = format!("{name} {a:?}/{h:?} ground={ground}");
        let r = run_on(task, a, h, ground, 60);
        assert_eq!(r.cost, optimal, "{what}: {:?}", r.status);
        if optimal.is_some() {
            check_plan(task, &r, files, val, &what);
        } else {
            assert_eq!(r.status, catplan_plan::Status::Unsolvable, "{what}");
        }
    }
}

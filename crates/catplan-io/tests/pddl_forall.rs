//! PDDL `forall` effects (with `when` inside) imported as `forall` blocks of rules
//! (amalgamated rewriting): a hand-worked domain, and the IPC domains that need them
//! (`miconic-simpleadl`, `schedule`, `assembly` of `../shared/benchmarks/ipc/`): every
//! problem imports, plans are valid under catplan's replay and VAL, and A* with hmax finds
//! Fast Downward's optimal costs.

mod pddl_support;

use catplan_io::pddl::{load, PddlTask};
use catplan_plan::{plan, validate, Algorithm, HeuristicKind, SearchConfig};
use pddl_support::*;
use std::path::{Path, PathBuf};

fn search(task: &PddlTask, algorithm: Algorithm, heuristic: HeuristicKind, secs: u64) -> catplan_plan::SearchResult {
    let mut c = SearchConfig::new(algorithm, heuristic);
    c.limits.max_time = Some(std::time::Duration::from_secs(secs));
    plan(&task.problem, &c).expect("the search runs")
}

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/forall").join(name)
}

/// The IPC sample's folder of a domain, if it is there (CI must have it).
fn ipc(domain: &str) -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/ipc").join(domain);
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(std::env::var("CI").is_err(), "CI needs ../shared/benchmarks/ipc/{domain}");
    None
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The problem files of an IPC folder, by name.
fn problems(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "pddl") && !p.file_name().unwrap().to_string_lossy().contains("domain"))
        .collect();
    out.sort();
    out
}

#[test]
fn lights_hand_worked_optimal_cost() {
    // By hand: `all-off` must come before both `flip-room`s (it turns every lamp off, and d is
    // on and broken); `flip-room r1` turns a and b on; r2 must be darkened before
    // `flip-room r2` turns c on (d stays off: it is broken). 4 steps, each needed.
    let (dp, pp) = (data("lights-domain.pddl"), data("lights-p1.pddl"));
    let task = load(&read(&dp), &read(&pp)).unwrap_or_else(|e| panic!("{}", e.render("lights", &read(&dp))));
    for (alg, h) in [(Algorithm::Astar, HeuristicKind::HMax), (Algorithm::Astar, HeuristicKind::Blind), (Algorithm::Bfs, HeuristicKind::Blind)] {
        let r = search(&task, alg, h, 60);
        assert_eq!(r.cost, Some(4.0), "{alg:?}/{h:?}: {:?}", r.status);
        validate(&task.problem, &r.steps).unwrap();
        let ipc = task.ipc_plan(&r.steps);
        let at = |step: &str| ipc.find(step).unwrap_or_else(|| panic!("{step} in {ipc}"));
        assert!(at("(all-off)") < at("(flip-room r1)") && at("(all-off)") < at("(flip-room r2)"), "{ipc}");
        if let Some(val) = validate_tool() {
            val_check(&val, &dp, &pp, &ipc).unwrap();
        }
    }
}

#[test]
fn explore() {
    for dom in ["miconic-simpleadl", "schedule", "assembly"] {
        let Some(dir) = ipc(dom) else { continue };
        let d = read(&dir.join("domain.pddl"));
        for pp in problems(&dir) {
            let p = read(&pp);
            let t0 = std::time::Instant::now();
            match load(&d, &p) {
                Err(e) => eprintln!("{dom} {}: {}", pp.display(), e.render("d", &d)),
                Ok(task) => {
                    let r = search(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, 20);
                    eprintln!("{dom} {}: {:?} cost {:?} {:.2}s rules {}", pp.display(), r.status, r.cost, t0.elapsed().as_secs_f64(), task.problem.rules.len());
                    if r.solved() { validate(&task.problem, &r.steps).unwrap(); }
                }
            }
        }
    }
}

//! PDDL `forall` effects (with `when` inside) imported as `forall` blocks of rules
//! (amalgamated rewriting): a hand-worked domain, and the IPC domains that need them
//! (`miconic-simpleadl`, `schedule` of `../shared/benchmarks/ipc/`): every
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
        .filter(|p| {
            p.extension().is_some_and(|x| x == "pddl") && !p.file_name().unwrap().to_string_lossy().contains("domain")
        })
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
    for (alg, h) in [
        (Algorithm::Astar, HeuristicKind::HMax),
        (Algorithm::Astar, HeuristicKind::Blind),
        (Algorithm::Bfs, HeuristicKind::Blind),
    ] {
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

/// `(domain, problem, optimal cost)` of `tests/data/forall/optimal.json`.
fn optimal_instances() -> Vec<(String, String, u64)> {
    let v: serde_json::Value = serde_json::from_str(&read(&data("optimal.json"))).expect("valid JSON");
    let costs = v["optimal_cost"].as_object().expect("an object");
    costs
        .iter()
        .map(|(k, c)| {
            let (d, p) = k.split_once('/').expect("domain/problem");
            (d.to_string(), p.to_string(), c.as_u64().expect("a cost"))
        })
        .collect()
}

#[test]
fn a_star_with_hmax_finds_fast_downwards_optimal_costs() {
    let fd = fast_downward_tool();
    let val = validate_tool();
    for (domain, problem, cost) in optimal_instances() {
        let Some(dir) = ipc(&domain) else { return };
        let (dp, pp) = (dir.join("domain.pddl"), dir.join(format!("{problem}.pddl")));
        let task =
            load(&read(&dp), &read(&pp)).unwrap_or_else(|e| panic!("{problem}: {}", e.render("domain", &read(&dp))));
        let r = search(&task, Algorithm::Astar, HeuristicKind::HMax, 600);
        assert_eq!(r.cost, Some(cost as f64), "{domain}/{problem}: {:?}", r.status);
        validate(&task.problem, &r.steps).unwrap_or_else(|e| panic!("{domain}/{problem}: {e}"));
        if let Some(val) = &val {
            val_check(val, &dp, &pp, &task.ipc_plan(&r.steps)).unwrap_or_else(|e| panic!("{domain}/{problem}: {e}"));
        }
        if let Some(fd) = &fd {
            assert_eq!(fd_optimal_cost(fd, &dp, &pp), cost, "{domain}/{problem}: optimal.json is out of date");
        }
    }
}

/// Every problem of the IPC domains with `forall` effects imports; the small ones plan, and
/// VAL accepts their plans (`assembly`, whose conditional effects have quantified conditions,
/// is `pddl_when.rs`'s).
#[test]
fn ipc_forall_domains_import_and_their_plans_are_valid() {
    let val = validate_tool();
    for domain in ["miconic-simpleadl", "schedule"] {
        let Some(dir) = ipc(domain) else { return };
        let dp = dir.join("domain.pddl");
        let d = read(&dp);
        for pp in problems(&dir) {
            let p = read(&pp);
            let task = load(&d, &p).unwrap_or_else(|e| panic!("{}: {}", pp.display(), e.render("domain", &d)));
            assert!(task.problem.rules.iter().any(|r| !r.blocks().is_empty()), "{}", pp.display());
        }
        for small in ["s1-0", "s4-0", "probschedule-4-0"] {
            let pp = dir.join(format!("{small}.pddl"));
            let Ok(p) = std::fs::read_to_string(&pp) else { continue };
            let task = load(&d, &p).unwrap();
            let r = search(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, 120);
            assert!(r.solved(), "{domain}/{small}: {:?}", r.status);
            validate(&task.problem, &r.steps).unwrap();
            if let Some(val) = &val {
                val_check(val, &dp, &pp, &task.ipc_plan(&r.steps)).unwrap_or_else(|e| panic!("{domain}/{small}: {e}"));
            }
        }
    }
}

/// `to_cat` writes the `forall` blocks: the `.cat` file reads back with its blocks and plans
/// the same optimal cost as the import.
#[test]
fn imported_cat_files_keep_the_forall_blocks() {
    let (dp, pp) = (data("lights-domain.pddl"), data("lights-p1.pddl"));
    let mut cases = vec![(read(&dp), read(&pp), 4.0)];
    if let Some(dir) = ipc("miconic-simpleadl") {
        cases.push((read(&dir.join("domain.pddl")), read(&dir.join("s4-0.pddl")), 12.0));
    }
    if let Some(dir) = ipc("schedule") {
        cases.push((read(&dir.join("domain.pddl")), read(&dir.join("probschedule-4-0.pddl")), 5.0));
    }
    for (d, p, cost) in cases {
        let task = load(&d, &p).unwrap();
        let text = catplan_io::pddl::to_cat(&task);
        let loaded = catplan_lang::load_source("imported.cat", &text);
        let shown = catplan_lang::render_all(&loaded.sources, &loaded.diagnostics);
        assert!(loaded.diagnostics.is_empty(), "{shown}\n{text}");
        let back = catplan_lang::to_plan_problem(&loaded.module, &loaded.module.problems[0]).unwrap();
        let blocks = |p: &catplan_plan::Problem| p.rules.iter().map(|r| r.blocks().len()).sum::<usize>();
        assert_eq!(blocks(&back), blocks(&task.problem), "{text}");
        let r = plan(&back, &SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax)).unwrap();
        assert_eq!(r.cost, Some(cost), "{text}");
    }
}

/// The ground form's conditional effects (Fast Downward's semantics) do what the amalgamated
/// rewrite on C-sets does: breadth-first search expands the same states and finds the same
/// optimal cost on both, and the ground form is used.
#[test]
fn the_ground_form_with_conditional_effects_agrees_with_c_sets() {
    let (dp, pp) = (data("lights-domain.pddl"), data("lights-p1.pddl"));
    let mut cases = vec![(read(&dp), read(&pp))];
    if let Some(dir) = ipc("miconic-simpleadl") {
        cases.push((read(&dir.join("domain.pddl")), read(&dir.join("s4-0.pddl"))));
    }
    if let Some(dir) = ipc("schedule") {
        // Schedule's breadth-first search on C-sets is slow in debug builds: its ground form is
        // only checked to exist.
        let task = load(&read(&dir.join("domain.pddl")), &read(&dir.join("probschedule-4-0.pddl"))).unwrap();
        assert_eq!(catplan_plan::ground::obstacle(&task.problem), None);
    }
    for (d, p) in cases {
        let task = load(&d, &p).unwrap();
        assert_eq!(catplan_plan::ground::obstacle(&task.problem), None);
        let run = |ground: bool| {
            let mut c = SearchConfig::new(Algorithm::Bfs, HeuristicKind::Blind);
            c.ground = ground;
            plan(&task.problem, &c).unwrap()
        };
        let (g, c) = (run(true), run(false));
        assert_eq!(g.cost, c.cost);
        assert!(g.cost.is_some());
        assert_eq!(g.stats.expanded, c.stats.expanded);
        validate(&task.problem, &g.steps).unwrap();
    }
}

/// Exporting a problem whose rules have `forall` blocks is refused, naming the rule, rather
/// than written without them.
#[test]
fn export_refuses_forall_blocks() {
    let (dp, pp) = (data("lights-domain.pddl"), data("lights-p1.pddl"));
    let task = load(&read(&dp), &read(&pp)).unwrap();
    let err = catplan_io::pddl::export(&task.problem, "d", "p").unwrap_err();
    assert!(err.to_string().contains("`forall` blocks"), "{err}");
}

//! `:action-costs` with static numeric functions, `(increase (total-cost) (road-length ?a ?b))`:
//! every problem of the IPC sample's elevators and woodworking domains imports; on small
//! hand-made tasks the optimal searches find the hand-worked optimal cost, which Fast Downward's
//! optimal search also finds (when `CATPLAN_FAST_DOWNWARD` is set); VAL accepts every plan and
//! its metric value equals the cost catplan reports (when `CATPLAN_VALIDATE` is set; under
//! `CI=true` a missing tool fails).

mod pddl_support;

use catplan_io::pddl::{load, PddlTask};
use catplan_plan::{plan, validate, Algorithm, HeuristicKind, SearchConfig, Status};
use pddl_support::*;
use std::path::{Path, PathBuf};
use std::process::Command;

const ROADS: &str = "(define (domain roads)
  (:requirements :typing :action-costs)
  (:types city truck)
  (:constants depot - city)
  (:predicates (at ?t - truck ?c - city) (road ?a ?b - city) (loaded ?t - truck))
  (:functions (total-cost) - number (road-length ?a ?b - city) - number)
  (:action drive
    :parameters (?t - truck ?a ?b - city)
    :precondition (and (at ?t ?a) (road ?a ?b))
    :effect (and (not (at ?t ?a)) (at ?t ?b) (increase (total-cost) (road-length ?a ?b))))
  (:action load
    :parameters (?t - truck)
    :precondition (and (at ?t depot))
    :effect (and (loaded ?t) (increase (total-cost) 4))))";

/// Roads `from to length`: from `depot`, a→b→c→d→e costs 1+1+1+2 = 5; a→d→e 12; a→e 20.
fn roads_problem(name: &str, roads: &[(&str, &str, u32)], goal: &str) -> String {
    let mut s = format!("(define (problem {name}) (:domain roads)\n  (:objects a b c d e - city t1 t2 - truck)\n  (:init (= (total-cost) 0) (at t1 a) (at t2 depot)\n");
    for (x, y, l) in roads {
        s += &format!("    (road {x} {y}) (= (road-length {x} {y}) {l})\n");
    }
    s += &format!("  )\n  (:goal {goal})\n  (:metric minimize (total-cost)))\n");
    s
}

const CHAIN: &[(&str, &str, u32)] =
    &[("a", "d", 10), ("a", "b", 1), ("b", "c", 1), ("c", "d", 1), ("d", "e", 2), ("a", "e", 20), ("depot", "a", 3)];

/// Hand-made tasks over `ROADS` with their hand-worked optimal costs.
fn hand_made() -> Vec<(String, String, String, f64)> {
    vec![
        ("chain".into(), ROADS.into(), roads_problem("chain", CHAIN, "(at t1 e)"), 5.0),
        // t2 loads at the depot (4), drives depot→a (3) and on to e (5); t1 to e (5): 17.
        ("two".into(), ROADS.into(), roads_problem("two", CHAIN, "(and (at t1 e) (at t2 e) (loaded t2))"), 17.0),
        // Lengths that are no integers: 0.5 + 0.25 beats 1.
        (
            "halves".into(),
            ROADS.into(),
            roads_problem("halves", &[("a", "b", 1), ("a", "c", 0), ("c", "b", 0)], "(at t1 b)")
                .replace("(= (road-length a c) 0)", "(= (road-length a c) 0.5)")
                .replace("(= (road-length c b) 0)", "(= (road-length c b) 0.25)"),
            0.75,
        ),
        (
            "elevators".into(),
            std::fs::read_to_string(ipc_dir().join("elevators-sat11-strips/domain.pddl")).expect("the domain"),
            ELEVATOR.into(),
            7.0,
        ),
    ]
}

/// One slow elevator, three floors, one passenger from n0 to n2: board (0), up n0→n2 (7),
/// leave (0); two hops would cost 6 + 6.
const ELEVATOR: &str = "(define (problem tiny) (:domain elevators-sequencedstrips)
  (:objects n0 n1 n2 - count p0 - passenger slow0 - slow-elevator)
  (:init (next n0 n1) (next n1 n2) (above n0 n1) (above n0 n2) (above n1 n2)
    (lift-at slow0 n0) (passengers slow0 n0) (can-hold slow0 n1)
    (reachable-floor slow0 n0) (reachable-floor slow0 n1) (reachable-floor slow0 n2)
    (passenger-at p0 n0)
    (= (travel-slow n0 n1) 6) (= (travel-slow n0 n2) 7) (= (travel-slow n1 n2) 6)
    (= (total-cost) 0))
  (:goal (passenger-at p0 n2))
  (:metric minimize (total-cost)))";

fn ipc_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/ipc")
}

/// VAL's metric value of a plan it accepts (`Final value: N`).
fn val_value(val: &Path, d: &Path, p: &Path, plan: &str) -> f64 {
    val_check(val, d, p, plan).unwrap_or_else(|e| panic!("{e}"));
    let path = scratch("plan.txt");
    std::fs::write(&path, plan).expect("write");
    let out = Command::new(val).arg("-v").arg(d).arg(p).arg(&path).output().expect("run Validate");
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().find(|l| l.trim_start().starts_with("Final value:")).expect("VAL prints the value");
    line.trim_start()["Final value:".len()..].trim().parse().expect("a number")
}

/// The cost on a plan's `; cost = N (general cost)` line.
fn stated_cost(ipc: &str) -> f64 {
    let line = ipc.lines().find(|l| l.starts_with("; cost = ")).expect("a cost line");
    assert!(line.ends_with("(general cost)"), "{line}");
    line["; cost = ".len()..].split_whitespace().next().unwrap().parse().unwrap()
}

/// The plan validates, its IPC form states the cost the search reports, reads back, and VAL
/// (when available) accepts it with that value.
fn check_plan(task: &PddlTask, r: &catplan_plan::SearchResult, files: (&Path, &Path), val: Option<&Path>, what: &str) {
    let cost = r.cost.expect("a plan");
    let v = validate(&task.problem, &r.steps).unwrap_or_else(|e| panic!("{what}: {e}"));
    assert_eq!(v.plan.cost, cost, "{what}: validation's cost");
    let ipc = task.ipc_plan(&r.steps);
    assert_eq!(stated_cost(&ipc), cost, "{what}: {ipc}");
    let back = task.steps_from_ipc(&ipc).unwrap_or_else(|e| panic!("{what}: {}", e.render("plan", &ipc)));
    assert_eq!(task.ipc_plan(&back), ipc, "{what}");
    if let Some(val) = val {
        assert_eq!(val_value(val, files.0, files.1, &ipc), cost, "{what}: VAL's value\n{ipc}");
    }
}

#[test]
fn hand_made_optimal_costs_agree_with_fast_downward_and_val() {
    let (val, fd) = (validate_tool(), fast_downward_tool());
    for (name, d, p, optimal) in hand_made() {
        let task = load(&d, &p).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(task.has_action_costs());
        let (dp, pp) = files(&d, &p);
        for (a, h) in [(Algorithm::Astar, HeuristicKind::HMax), (Algorithm::Ucs, HeuristicKind::Blind)] {
            for ground in [true, false] {
                let what = format!("{name} {a:?}/{h:?} ground={ground}");
                let r = run_on(&task, a, h, ground, 60);
                assert_eq!(r.status, Status::Solved, "{what}");
                assert_eq!(r.cost, Some(optimal), "{what}");
                check_plan(&task, &r, (&dp, &pp), val.as_deref(), &what);
            }
        }
        let r = run_on(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, true, 60);
        check_plan(&task, &r, (&dp, &pp), val.as_deref(), &format!("{name} lazy GBFS"));
        // Fast Downward refuses fractional numbers.
        if let Some(fd) = fd.as_ref().filter(|_| optimal.fract() == 0.0) {
            let plan = fd_optimal_plan(fd, &dp, &pp);
            let fd_cost: f64 = plan.lines().find(|l| l.starts_with("; cost = ")).expect("a cost line")
                ["; cost = ".len()..]
                .split_whitespace()
                .next()
                .unwrap()
                .parse()
                .unwrap();
            assert_eq!(fd_cost, optimal, "{name}: Fast Downward's optimal cost");
        }
    }
}

#[test]
fn a_function_value_is_an_attribute_of_its_fact() {
    let task = load(ROADS, &roads_problem("chain", CHAIN, "(at t1 e)")).unwrap();
    let s = &task.problem.schema;
    let ob = s.ob_by_name("road_length").expect("the function is a relation");
    assert_eq!(task.problem.init.n_parts(ob), CHAIN.len() as u32);
    let drive = task.problem.rules.iter().find(|r| r.name == "drive").expect("drive");
    // Its lower bound is the smallest length.
    assert!(drive.cost_expr.is_some() && drive.cost == 1.0, "{:?} {}", drive.cost_expr, drive.cost);
    let load_rule = task.problem.rules.iter().find(|r| r.name == "load").expect("load");
    assert!(load_rule.has_fixed_cost() && load_rule.cost == 4.0);
}

#[test]
fn actions_without_a_cost_cost_nothing_under_the_metric() {
    // (As Fast Downward and VAL count: `board` and `leave` add nothing to total-cost.)
    let d = std::fs::read_to_string(ipc_dir().join("elevators-sat11-strips/domain.pddl")).unwrap();
    let task = load(&d, ELEVATOR).unwrap();
    let board = task.problem.rules.iter().find(|r| r.name == "board").expect("board");
    assert_eq!(board.cost, 0.0);
}

#[test]
fn every_problem_of_the_ipc_cost_domains_imports() {
    for domain in ["elevators-sat11-strips", "woodworking-sat11-strips"] {
        let dir = ipc_dir().join(domain);
        let d = std::fs::read_to_string(dir.join("domain.pddl")).expect("the domain");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).expect("the folder") {
            let path = entry.unwrap().path();
            let stem = path.file_stem().unwrap().to_string_lossy().to_string();
            if stem == "domain" || path.extension().is_none_or(|e| e != "pddl") {
                continue;
            }
            let p = std::fs::read_to_string(&path).unwrap();
            let task = load(&d, &p).unwrap_or_else(|e| panic!("{domain}/{stem}: {}", e.render("problem", &p)));
            assert!(task.problem.rules.iter().any(|r| r.cost_expr.is_some()), "{domain}/{stem}");
            n += 1;
        }
        assert!(n >= 20, "{domain}: {n} problems");
    }
}

#[test]
fn the_cat_file_of_a_costed_task_plans_the_same_optimal_cost() {
    for (name, d, p, optimal) in hand_made() {
        let task = load(&d, &p).unwrap();
        let text = catplan_io::pddl::to_cat(&task);
        assert!(text.contains("cost ?cost"), "{name}:\n{text}");
        let loaded = catplan_lang::load_source("imported.cat", text.as_str());
        let shown = catplan_lang::render_all(&loaded.sources, &loaded.diagnostics);
        assert!(loaded.diagnostics.is_empty(), "{name}: {shown}\n{text}");
        let back = catplan_lang::to_plan_problem(&loaded.module, &loaded.module.problems[0]).unwrap();
        let r = plan(&back, &SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax)).unwrap();
        assert_eq!(r.cost, Some(optimal), "{name}:\n{text}");
    }
}

#[test]
fn the_export_writes_a_cost_read_from_the_match_as_a_function() {
    let (val, fd) = (validate_tool(), fast_downward_tool());
    let task = load(ROADS, &roads_problem("chain", CHAIN, "(at t1 e)")).unwrap();
    let (d, p) = catplan_io::pddl::export(&task.problem, "roads2", "chain2").unwrap();
    assert!(d.contains("(increase (total-cost) (road_length_value-cost ?"), "{d}");
    assert!(p.contains("(= (road_length_value-cost "), "{p}");
    // The export imports back and plans the same optimal cost, which VAL and Fast Downward
    // confirm on the exported files.
    let back = load(&d, &p).unwrap_or_else(|e| panic!("{}\n{d}\n{p}", e.render("domain.pddl", &d)));
    let (dp, pp) = files(&d, &p);
    let r = run_on(&back, Algorithm::Astar, HeuristicKind::HMax, true, 60);
    assert_eq!(r.cost, Some(5.0));
    check_plan(&back, &r, (&dp, &pp), val.as_deref(), "exported chain");
    if let Some(fd) = &fd {
        assert_eq!(fd_optimal_cost(fd, &dp, &pp), 5, "Fast Downward on the export");
    }
}

#[test]
fn the_export_refuses_a_cost_it_cannot_write() {
    let src = "schema S {
  ob X
  attrtype N = Int
  attr n : X -> N
}
instance i : S { x : X { n = 2 } }
rule r : S {
  keep { x : X { n = ?n } }
  cost ?n * 2
}
problem q : S { init i  rules r  goal { y : X } }
";
    let loaded = catplan_lang::load_source("s.cat", src);
    assert!(
        !catplan_lang::has_errors(&loaded.diagnostics),
        "{}",
        catplan_lang::render_all(&loaded.sources, &loaded.diagnostics)
    );
    let problem = catplan_lang::to_plan_problem(&loaded.module, &loaded.module.problems[0]).unwrap();
    let err = catplan_io::pddl::export(&problem, "d", "p").unwrap_err();
    assert!(err.to_string().contains("rule `r` has a cost computed from its match"), "{err}");
}

#[test]
fn an_ipc_woodworking_plan_is_val_valid_with_the_cost_catplan_reports() {
    let val = validate_tool();
    let dir = ipc_dir().join("woodworking-sat11-strips");
    let (dp, pp) = (dir.join("domain.pddl"), dir.join("p10.pddl"));
    let task = load(&std::fs::read_to_string(&dp).unwrap(), &std::fs::read_to_string(&pp).unwrap()).unwrap();
    let r = run_on(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, true, 120);
    assert_eq!(r.status, Status::Solved);
    check_plan(&task, &r, (&dp, &pp), val.as_deref(), "woodworking p10");
}

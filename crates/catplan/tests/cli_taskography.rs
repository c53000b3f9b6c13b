//! `catplan import --from taskography`: Taskography v2 problems as instances of
//! examples/taskography/taskography.cat, checked, planned, and the plans translated back to the
//! PDDL actions and checked by VAL's `Validate` (when `CATPLAN_VALIDATE` names it; under
//! CI=true it must) and against the PDDL route's optimal length.
use std::process::Command;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
const DATA: &str = "tests/data/taskography";

fn catplan(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_catplan")).current_dir(ROOT).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

fn tmp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("catplan-cli-taskography-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).to_string_lossy().into_owned()
}

/// `rule(k=v, ...)` lines as PDDL actions `(rule v ...)`.
fn pddl_plan(plan: &str) -> String {
    let mut out = String::new();
    for line in plan.lines().filter(|l| !l.trim().is_empty()) {
        let (rule, rest) = line.split_once('(').expect("a plan step");
        let binding: Vec<(&str, &str)> =
            rest.trim_end_matches(')').split(", ").map(|kv| kv.split_once('=').expect("k=v")).collect();
        out.push_str(&catplan_io::taskography::pddl_action(rule, &binding).expect("a Taskography rule"));
        out.push('\n');
    }
    out
}

fn val_check(problem: &str, plan: &str) {
    let domain = if problem.starts_with("tiny10_") { "tiny10_domain.pddl" } else { "domain.pddl" };
    let Ok(validate) = std::env::var("CATPLAN_VALIDATE") else {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CATPLAN_VALIDATE is not set under CI=true: VAL must check the Taskography plans in CI"
        );
        eprintln!("NOTE: CATPLAN_VALIDATE is not set; VAL's check of the {problem} plan is skipped");
        return;
    };
    let file = tmp(&format!("{problem}.plan"));
    std::fs::write(&file, plan).unwrap();
    let root = std::path::Path::new(ROOT);
    let out = Command::new(validate)
        .arg(root.join(DATA).join(domain))
        .arg(root.join(DATA).join(format!("{problem}.pddl")))
        .arg(&file)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && text.contains("Plan valid"), "VAL refuses the {problem} plan:\n{plan}\n{text}");
}

/// Imports, checks and plans one problem; returns the plan as PDDL actions.
fn import_and_plan(problem: &str) -> String {
    import_and_plan_with(problem, &[])
}

fn import_and_plan_with(problem: &str, options: &[&str]) -> String {
    let cat = tmp(&format!("{problem}.cat"));
    let (code, _, err) = catplan(&["import", "--from", "taskography", &format!("{DATA}/{problem}.pddl"), "-o", &cat]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = catplan(&["check", &cat]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("warning"), "{err}");
    let (code, plan, err) = catplan(&[&["plan", cat.as_str()], options].concat());
    assert_eq!(code, 0, "{err}");
    pddl_plan(&plan)
}

#[test]
fn problem0_imports_plans_and_val_accepts_the_plan() {
    let plan = import_and_plan("problem0");
    assert!(plan.contains("(putiteminreceptacle robot item38_potted_plant_largeitem receptacle12_chair "), "{plan}");
    val_check("problem0", &plan);
}

/// Both routes' optimal plans have one length: the ontology changes how the scene is stored,
/// not which plans exist.
#[test]
fn problem0_optimal_plan_is_as_long_as_the_optimal_pddl_plan() {
    let plan = import_and_plan_with("problem0", &["--search", "astar", "--heuristic", "hmax"]);
    let (code, pddl, err) = catplan(&[
        "plan",
        "--pddl",
        &format!("{DATA}/domain.pddl"),
        &format!("{DATA}/problem0.pddl"),
        "--search",
        "astar",
        "--heuristic",
        "hmax",
    ]);
    assert_eq!(code, 0, "{err}");
    let steps = |p: &str| p.lines().filter(|l| l.starts_with('(')).count();
    assert_eq!(plan.lines().count(), steps(&pddl), "categorical:\n{plan}\nPDDL:\n{pddl}");
}

#[test]
fn problem1_imports_plans_and_val_accepts_the_plan() {
    let plan = import_and_plan("problem1");
    val_check("problem1", &plan);
}

/// Ten items, some in a receptacle at another location of its place; the plan must never pick
/// up while holding or from a closed receptacle (VAL refused such a plan when the pick-up rules
/// used `nonmonic`, whose matches ignored the `forbid` blocks).
#[test]
fn tiny10_problem2_plan_is_valid() {
    let plan = import_and_plan_with("tiny10_problem2", &["--search", "lazy-gbfs", "--heuristic", "hff"]);
    val_check("tiny10_problem2", &plan);
}

/// The states the default search expands, read off `--json`.
fn expanded(args: &[&str]) -> u64 {
    let (code, out, err) = catplan(&[&["plan", "--json"], args].concat());
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    v["stats"]["expanded"].as_u64().expect("stats.expanded")
}

/// The categorical route searches no more than twice as many states as the PDDL route (the
/// issue's "at most 2x"; expansions, unlike times, do not depend on the machine). Before the
/// ontology stored `HandFull` and `Stowed`, the relaxation could not see that the hand must be
/// emptied before the next pick-up and the default search expanded 10,274 states, the PDDL
/// route 378.
#[test]
fn tiny10_problem2_searches_no_more_than_twice_the_pddl_route() {
    let cat = tmp("tiny10_problem2_expanded.cat");
    let (code, _, err) =
        catplan(&["import", "--from", "taskography", &format!("{DATA}/tiny10_problem2.pddl"), "-o", &cat]);
    assert_eq!(code, 0, "{err}");
    let categorical = expanded(&[&cat]);
    let pddl = expanded(&["--pddl", &format!("{DATA}/tiny10_domain.pddl"), &format!("{DATA}/tiny10_problem2.pddl")]);
    assert!(categorical <= 2 * pddl, "categorical {categorical} expansions, PDDL {pddl}");
}

/// A courier problem (v3: ten bag slots) from the shared benchmark imports with the bag rules
/// and plans. Before the ontology had bag slots the import refused it (`bagslot1`: an unknown
/// type).
#[test]
fn a_v3_courier_problem_imports_and_plans() {
    let dir =
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/benchmarks/taskography/taskographyv3tiny10bagslots10");
    if !std::path::Path::new(dir).is_dir() {
        assert!(std::env::var("CI").as_deref() != Ok("true"), "{dir} is missing under CI=true");
        eprintln!("NOTE: the Taskography benchmark is not at {dir}: not checked");
        return;
    }
    let cat = tmp("v3_problem2.cat");
    let (code, _, err) = catplan(&["import", "--from", "taskography", &format!("{dir}/problem2.pddl"), "-o", &cat]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&cat).unwrap();
    assert!(text.contains("stowinbagthreeslot") && text.contains(" : Bagslot"), "no bag in the import");
    let (code, _, err) = catplan(&["check", &cat]);
    assert!(code == 0 && !err.contains("warning"), "{err}");
    let (code, _, err) = catplan(&["plan", &cat]);
    assert_eq!(code, 0, "{err}");
}

/// The bag's rules: a medium item fills two distinct slots, a small one a third; the optimal
/// plan picks up and stows each (4 steps).
#[test]
fn items_fill_bag_slots_by_their_size() {
    let problem = "(define (problem bag) (:domain taskographyv3tiny10bagslots10)
 (:objects robot - agent room1 - room place1 - place loc1 - location receptacle1_table - receptacle
  item1_cup_smallitem item2_vase_mediumitem - item bagslot1 bagslot2 bagslot3 - bagslot)
 (:init (placeinroom place1 room1) (locationinplace loc1 place1) (roomplace place1 room1)
  (placelocation loc1 place1) (receptacleatlocation receptacle1_table loc1) (atlocation robot loc1)
  (inroom robot room1) (inplace robot place1) (itematlocation item1_cup_smallitem loc1)
  (itematlocation item2_vase_mediumitem loc1) (smallitem item1_cup_smallitem) (mediumitem item2_vase_mediumitem))
 (:goal (and (inslot item2_vase_mediumitem bagslot1) (inslot item1_cup_smallitem bagslot3))))";
    let (input, cat) = (tmp("bag.pddl"), tmp("bag.cat"));
    std::fs::write(&input, problem).unwrap();
    let (code, _, err) = catplan(&["import", "--from", "taskography", &input, "-o", &cat]);
    assert_eq!(code, 0, "{err}");
    let (code, plan, err) = catplan(&["plan", &cat, "--optimal"]);
    assert_eq!(code, 0, "{err}");
    let mut steps: Vec<String> = pddl_plan(&plan).lines().map(str::to_string).collect();
    assert_eq!(steps.len(), 4, "{steps:?}");
    steps.sort();
    assert_eq!(steps[0], "(pickupitemnoreceptacle robot item1_cup_smallitem loc1)");
    assert_eq!(steps[2], "(stowinbagoneslot robot item1_cup_smallitem bagslot3)");
    assert!(
        [
            "(stowinbagtwoslot robot item2_vase_mediumitem bagslot1 bagslot2)",
            "(stowinbagtwoslot robot item2_vase_mediumitem bagslot2 bagslot1)"
        ]
        .contains(&steps[3].as_str()),
        "{steps:?}"
    );
}

#[test]
fn the_shipped_ontology_checks_without_warnings() {
    let (code, _, err) = catplan(&["check", "examples/taskography/taskography.cat"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("warning"), "{err}");
}

/// A bad problem: located error, exit 1, no output file.
fn refused(text: &str, expect: &str) {
    let input = tmp("bad.pddl");
    std::fs::write(&input, text).unwrap();
    let out = tmp("bad.cat");
    let _ = std::fs::remove_file(&out);
    let (code, _, err) = catplan(&["import", "--from", "taskography", &input, "-o", &out]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains(&format!("{input}:{expect}")), "{err}");
    assert!(!std::path::Path::new(&out).exists());
}

#[test]
fn bad_problems_are_refused_with_file_line_col_and_no_output() {
    let head =
        "(define (problem p) (:domain taskographyv2tiny1)\n (:objects r - room p - place l - location a - agent)\n";
    refused(&format!("{head} (:init (placeinroom p r) (locationinplace l p)\n"), "3:48: ");
    refused(&format!("{head} (:init (placeinroom p r) (locationinplace l p) (flies a))\n (:goal (and)))"), "3:50: ");
    refused(&format!("{head} (:init (placeinroom p r) (locationinplace r p))\n (:goal (and)))"), "3:44: ");
    refused(&format!("{head} (:init (placeinroom p r))\n (:goal (and (atlocation a l))))"), "2:31: ");
    refused(&format!("{head} (:init (placeinroom p r) (locationinplace l p))\n (:goal (inroom a r)))"), "4:9: ");
    // `holdsany` without `holds`: the two facts go together.
    refused(&format!("{head} (:init (placeinroom p r) (locationinplace l p) (holdsany a))\n (:goal (and)))"), "2:44: ");
}

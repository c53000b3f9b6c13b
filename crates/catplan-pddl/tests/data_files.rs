//! Parses the real PDDL files: the small IPC instances in `tests/data/` and, when the folder
//! exists, the Taskography benchmark in `shared/benchmarks/`. Every file must parse, and
//! writing then parsing it again must give the same tree up to spans.

use std::fs;
use std::path::{Path, PathBuf};

use catplan_pddl::{
    parse_domain, parse_plan, parse_problem, write_domain, write_plan, write_problem, Condition, CostKind, Domain,
    Problem,
};

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

/// Returns the `.pddl` files of `dir`, sorted, split into the domain and the problems.
fn pddl_files(dir: &Path) -> (PathBuf, Vec<PathBuf>) {
    let mut problems: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "pddl"))
        .filter(|p| p.file_name().unwrap() != "domain.pddl")
        .collect();
    problems.sort();
    (dir.join("domain.pddl"), problems)
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Parses a domain, checks the round trip, and returns it.
fn check_domain(path: &Path) -> Domain {
    let domain = parse_domain(&read(path)).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let text = write_domain(&domain);
    let again = parse_domain(&text).unwrap_or_else(|e| panic!("{} written back: {e}\n{text}", path.display()));
    assert_eq!(domain.without_spans(), again.without_spans(), "{}", path.display());
    domain
}

/// Parses a problem, checks the round trip and that it is for `domain`, and returns it.
fn check_problem(path: &Path, domain: &Domain) -> Problem {
    let problem = parse_problem(&read(path)).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let text = write_problem(&problem);
    let again = parse_problem(&text).unwrap_or_else(|e| panic!("{} written back: {e}\n{text}", path.display()));
    assert_eq!(problem.without_spans(), again.without_spans(), "{}", path.display());
    assert_eq!(problem.domain.as_str(), domain.name.as_str(), "{}", path.display());
    assert!(problem.goal.is_some(), "{}", path.display());
    problem
}

/// Checks one IPC folder: the domain's name and action names, and the problems' sizes.
fn check_ipc(folder: &str, domain_name: &str, actions: &[&str], n_problems: usize) {
    let (domain_path, problem_paths) = pddl_files(&data_dir().join(folder));
    let domain = check_domain(&domain_path);
    assert_eq!(domain.name.as_str(), domain_name);
    let names: Vec<_> = domain.actions.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, actions);
    assert!(domain.unsupported.is_empty());
    assert_eq!(problem_paths.len(), n_problems, "{folder}");
    for path in &problem_paths {
        let problem = check_problem(path, &domain);
        assert!(!problem.objects.is_empty());
        assert!(!problem.init.is_empty());
        check_plan(&path.with_extension("plan"), &domain, &problem);
    }
}

/// Checks the plan stored beside a problem: it parses, its trailer states unit cost equal to
/// its length, every step names an action of the domain with the right number of arguments,
/// and every argument is an object or constant; writing it gives the file back.
fn check_plan(path: &Path, domain: &Domain, problem: &Problem) {
    let src = read(path);
    let plan = parse_plan(&src).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(!plan.steps.is_empty(), "{}", path.display());
    let cost = plan.cost.unwrap();
    assert_eq!(cost.kind, CostKind::Unit);
    assert_eq!(cost.value, plan.steps.len() as u64);
    for step in &plan.steps {
        let action = domain
            .action(step.action.as_str())
            .unwrap_or_else(|| panic!("{}: no action {}", path.display(), step.action));
        assert_eq!(step.args.len(), action.parameters.len(), "{}", path.display());
        for arg in &step.args {
            assert!(
                problem.objects.iter().chain(&domain.constants).any(|o| o.name.as_str() == arg.as_str()),
                "{}: unknown object {arg}",
                path.display()
            );
        }
    }
    assert_eq!(write_plan(&plan), src);
}

#[test]
fn blocksworld() {
    check_ipc("blocksworld", "blocks", &["pick-up", "put-down", "stack", "unstack"], 3);
}

#[test]
fn gripper() {
    check_ipc("gripper", "gripper-strips", &["move", "pick", "drop"], 3);
}

#[test]
fn logistics() {
    check_ipc(
        "logistics",
        "logistics-strips",
        &["load-truck", "load-airplane", "unload-truck", "unload-airplane", "drive-truck", "fly-airplane"],
        2,
    );
}

#[test]
fn depots() {
    check_ipc("depots", "depot", &["drive", "lift", "drop", "load", "unload"], 2);
}

/// The IPC depots domain writes `(clear ?x)(place ?x)` with no space between the atoms, which
/// the `pddl` crate fails on.
#[test]
fn depots_atoms_without_space_between_them() {
    let src = read(&data_dir().join("depots/domain.pddl"));
    assert!(src.contains("(clear ?x)(place ?x)"));
    let domain = parse_domain(&src).unwrap();
    let names: Vec<_> = domain.predicates.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "at",
            "on",
            "in",
            "lifting",
            "available",
            "clear",
            "place",
            "locatable",
            "depot",
            "distributor",
            "truck",
            "hoist",
            "surface",
            "pallet",
            "crate"
        ]
    );
}

#[test]
fn miconic() {
    check_ipc("miconic", "miconic", &["board", "depart", "up", "down"], 3);
}

#[test]
fn visitall() {
    check_ipc("visitall", "grid-visit-all", &["move"], 2);
    let (domain_path, _) = pddl_files(&data_dir().join("visitall"));
    let domain = parse_domain(&read(&domain_path)).unwrap();
    assert_eq!(domain.types[0].name.as_str(), "place");
    assert_eq!(domain.types[0].ty.names()[0].as_str(), "object");
}

/// The hand-written files in `syntax/` use every construct the AST represents.
#[test]
fn syntax_features() {
    let dir = data_dir().join("syntax");
    let domain = check_domain(&dir.join("features-domain.pddl"));
    assert_eq!(domain.unsupported.len(), 1);
    assert_eq!(domain.derived.len(), 1);
    let problem = check_problem(&dir.join("features-problem.pddl"), &domain);
    assert_eq!(problem.unsupported.len(), 1);
    assert!(problem.metric.is_some());
    let Some(Condition::And { parts, .. }) = &problem.goal else { panic!("goal is not a conjunction") };
    assert!(matches!(parts[1], Condition::Unsupported(_)));
}

/// Every domain and problem of the Taskography benchmark parses and round-trips.
#[test]
fn taskography() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/taskography");
    if !root.is_dir() {
        assert!(std::env::var("CI").as_deref() != Ok("true"), "{} is missing under CI=true", root.display());
        println!("note: skipping the Taskography files: {} does not exist", root.display());
        return;
    }
    let mut folders: Vec<PathBuf> =
        fs::read_dir(&root).unwrap().map(|e| e.unwrap().path()).filter(|p| p.join("domain.pddl").is_file()).collect();
    folders.sort();
    assert!(!folders.is_empty());
    let mut n_problems = 0;
    for folder in &folders {
        let (domain_path, problem_paths) = pddl_files(folder);
        let domain = check_domain(&domain_path);
        assert!(domain.has_requirement("typing"), "{}", domain_path.display());
        assert!(!domain.actions.is_empty());
        for path in &problem_paths {
            let problem = check_problem(path, &domain);
            assert!(problem.objects.len() > 50, "{}", path.display());
            n_problems += 1;
        }
    }
    println!("parsed {} Taskography domains and {n_problems} problems", folders.len());
    assert!(n_problems >= folders.len() * 40);
}

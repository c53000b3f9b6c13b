//! `catplan plan --anytime`: a line per better plan on stdout, every plan with its cost in the
//! JSON's `plans`, `--plan-out` holding the best, and the summary saying whether it is proven
//! optimal.
use std::process::Command;

/// Flights: direct home 30 (the greedy plan), three hops 3 + 4 + 5 = 12 (the optimum).
const DOMAIN: &str = "(define (domain flights) (:requirements :typing :action-costs) (:types city)
  (:predicates (at ?c - city) (flight ?a ?b - city))
  (:functions (total-cost) - number (price ?a ?b - city) - number)
  (:action fly :parameters (?a ?b - city) :precondition (and (at ?a) (flight ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (price ?a ?b)))))";
const PROBLEM: &str = "(define (problem trip) (:domain flights) (:objects s x y home - city)
  (:init (= (total-cost) 0) (at s) (flight s home) (= (price s home) 30)
    (flight s x) (= (price s x) 3) (flight x y) (= (price x y) 4) (flight y home) (= (price y home) 5))
  (:goal (at home)) (:metric minimize (total-cost)))";

/// A file in a folder of the test's own: the tests run in parallel, and one rewriting the
/// task files while another's planner reads them made that one read a half-written file.
fn tmp(test: &str, name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("catplan-cli-anytime-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).to_string_lossy().into_owned()
}

fn catplan(test: &str, args: &[&str]) -> (i32, String, String) {
    let (d, p) = (tmp(test, "domain.pddl"), tmp(test, "problem.pddl"));
    std::fs::write(&d, DOMAIN).unwrap();
    std::fs::write(&p, PROBLEM).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_catplan")).args(["plan", "--pddl", &d, &p]).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

#[test]
fn anytime_prints_each_better_plan_and_proves_the_last_optimal() {
    let test = "prints";
    let (code, out, err) = catplan(test, &["--max-time", "30"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("(fly s home)") && !out.contains("; plan"), "greedy alone: the direct flight\n{out}");
    let plan = tmp(test, "best.ipc");
    let (code, out, err) = catplan(test, &["--anytime", "--max-time", "30", "--plan-out", &plan]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().filter(|l| l.starts_with("; plan ")).collect();
    assert!(lines.len() >= 2 && lines[0].contains("cost 30,"), "{out}");
    assert!(lines.last().unwrap().contains("cost 12,"), "{out}");
    assert!(out.contains("(fly s x)\n(fly x y)\n(fly y home)\n"), "the best plan follows\n{out}");
    assert!(err.contains("solved: cost 12, 3 steps, optimal"), "{err}");
    let written = std::fs::read_to_string(&plan).unwrap();
    assert!(written.starts_with("(fly s x)\n") && written.contains("; cost = 12"), "{written}");
}

#[test]
fn anytime_json_lists_the_plans_with_falling_costs() {
    let (code, out, err) = catplan("json", &["--anytime", "--max-time", "30", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let costs: Vec<f64> = v["plans"].as_array().unwrap().iter().map(|p| p["cost"].as_f64().unwrap()).collect();
    assert_eq!(costs.first(), Some(&30.0), "{out}");
    assert!(costs.windows(2).all(|w| w[1] < w[0]), "{costs:?}");
    assert_eq!(v["cost"], 12.0);
    assert_eq!(v["optimal"], true);
    let last = v["plans"].as_array().unwrap().last().unwrap();
    assert!(last["plan"].as_str().unwrap().contains("(fly y home)"), "{last}");
}

#[test]
fn anytime_conflicts_with_optimal() {
    let (code, _, err) = catplan("conflicts", &["--anytime", "--optimal"]);
    assert_eq!(code, 2, "a usage error: {err}");
}

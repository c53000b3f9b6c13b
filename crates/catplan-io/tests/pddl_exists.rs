//! `exists` and `not (exists ...)` in preconditions and goals, checked against outside truth
//! (Fast Downward's optimal costs and plans, VAL's `Validate`) and in their corner cases: an
//! `exists` variable may be the same object as a parameter, positively (it matches it) and
//! negatively (the negative condition forbids that binding too, unless an inequality excludes
//! it); catplan problems with negative conditions exported to PDDL import back to the same task.

mod pddl_support;

use catplan_io::pddl::{export, load, to_cat, PddlErrorKind, PddlFile, PddlTask};
use catplan_lang::{load_source, render_all, to_plan_problem};
use catplan_plan::{plan, validate, Algorithm, HeuristicKind, Problem, SearchConfig, Status};
use pddl_support::*;

/// The optimal cost catplan finds with A* (blind, then h^max), both the same.
fn optimal(problem: &Problem) -> (Option<f64>, catplan_plan::SearchResult) {
    let blind = plan(problem, &SearchConfig::new(Algorithm::Astar, HeuristicKind::Blind)).expect("search runs");
    let hmax = plan(problem, &SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax)).expect("search runs");
    assert_eq!(blind.cost, hmax.cost, "A* with blind and h^max disagree");
    (hmax.cost, hmax)
}

/// Loads a task, plans it optimally and checks the result against outside truth: Fast
/// Downward's optimal cost (or its proof that there is no plan), its plan replayed in the
/// translation, and catplan's plan under VAL. Returns the task and catplan's optimal cost.
fn check(name: &str, domain: &str, problem: &str) -> (PddlTask, Option<f64>) {
    let task = load(domain, problem).unwrap_or_else(|e| {
        let src = if e.file == PddlFile::Domain { domain } else { problem };
        panic!("{name}: {}", e.render(name, src))
    });
    let (cost, r) = optimal(&task.problem);
    let (dp, pp) = (scratch("domain.pddl"), scratch("problem.pddl"));
    std::fs::write(&dp, domain).unwrap();
    std::fs::write(&pp, problem).unwrap();
    if let Some(fd) = fast_downward_tool() {
        let fd_plan = fd_search(&fd, &dp, &pp);
        assert_eq!(fd_plan.as_deref().map(|p| plan_cost(p) as f64), cost, "{name}: Fast Downward's optimal cost");
        if let Some(fd_plan) = fd_plan {
            // An IPC line names only the parameters: the replay finds the `exists` variables.
            let steps =
                task.steps_from_ipc(&fd_plan).unwrap_or_else(|e| panic!("{name}: {}", e.render("plan", &fd_plan)));
            validate(&task.problem, &steps).unwrap_or_else(|e| panic!("{name}: Fast Downward's plan: {e}"));
        }
    }
    if cost.is_some() {
        validate(&task.problem, &r.steps).unwrap_or_else(|e| panic!("{name}: {e}"));
        let ipc = task.ipc_plan(&r.steps);
        if let Some(val) = validate_tool() {
            val_check(&val, &dp, &pp, &ipc).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        let back = task.steps_from_ipc(&ipc).unwrap_or_else(|e| panic!("{name}: {}", e.render("plan", &ipc)));
        assert_eq!(task.ipc_plan(&back), ipc, "{name}");
    } else {
        assert_eq!(r.status, Status::Unsolvable, "{name}");
    }
    (task, cost)
}

/// Every ground action applicable in the initial state, as IPC lines, sorted, each once (an
/// action with several `exists` witnesses has one match per witness).
fn applicable(task: &PddlTask) -> Vec<String> {
    let mut v = pddl_support::applicable(task);
    v.dedup();
    v
}

/// The `.cat` file of a task reads back and, with `cost`, plans that optimal cost. (The
/// language matches `forbid` blocks injectively: where the variables of a rule, or a goal
/// variable and an object only a negative goal condition names, are one object, the file
/// checks less than the import; PDDL.md.)
fn cat_round_trip(name: &str, task: &PddlTask, cost: Option<Option<f64>>) {
    let text = to_cat(task);
    let loaded = load_source("imported.cat", &text);
    assert!(loaded.diagnostics.is_empty(), "{name}: {}\n{text}", render_all(&loaded.sources, &loaded.diagnostics));
    let back = to_plan_problem(&loaded.module, &loaded.module.problems[0]).unwrap();
    if let Some(cost) = cost {
        assert_eq!(optimal(&back).0, cost, "{name}: the `.cat` file\n{text}");
    }
}

const KEYS: &str = "(define (domain keys) (:requirements :strips :typing :existential-preconditions)
  (:types room opener - thing key card - opener)
  (:predicates (at ?r - room) (door ?a ?b - room) (has ?t - thing) (in ?t - thing ?r - room)
    (opens ?t - thing ?r - room))
  (:action move :parameters (?from ?to - room)
    :precondition (and (at ?from) (door ?from ?to)
      (exists (?k - opener) (and (has ?k) (opens ?k ?to))))
    :effect (and (at ?to) (not (at ?from))))
  (:action take :parameters (?t - thing ?r - room)
    :precondition (and (at ?r) (in ?t ?r))
    :effect (and (has ?t) (not (in ?t ?r)))))";

#[test]
fn positive_exists_in_preconditions_against_fast_downward() {
    let p = "(define (problem four) (:domain keys)
      (:objects r1 r2 r3 r4 - room k1 k2 - key c1 - card)
      (:init (at r1) (door r1 r2) (door r2 r3) (door r3 r4) (door r2 r4) (door r2 r1)
        (in k1 r1) (in c1 r2) (in k2 r3) (opens k1 r2) (opens c1 r3) (opens k2 r4) (opens k1 r1))
      (:goal (at r4)))";
    let (task, cost) = check("keys", KEYS, p);
    assert_eq!(cost, Some(6.0));
    // Plan lines name the parameters only.
    let (_, r) = optimal(&task.problem);
    assert!(task.ipc_plan(&r.steps).contains("(move r1 r2)\n"), "{}", task.ipc_plan(&r.steps));
    cat_round_trip("keys", &task, Some(cost));
    // An `either` variable gives one rule per type (Fast Downward reads no `either`).
    let either = load(&KEYS.replace("(?k - opener)", "(?k - (either key card))"), p).unwrap();
    assert_eq!(either.problem.rules.iter().filter(|r| either.action_of_rule(&r.name) == Some("move")).count(), 2);
    assert_eq!(optimal(&either.problem).0, cost);
}

const PARKING: &str = "(define (domain parking)
  (:requirements :strips :typing :negative-preconditions :equality :existential-preconditions)
  (:types car spot)
  (:predicates (at ?c - car ?s - spot) (road ?a ?b - spot) (shared ?s - spot))
  (:action drive :parameters (?c - car ?a ?b - spot)
    :precondition (and (at ?c ?a) (road ?a ?b) (not (exists (?d - car) (at ?d ?b))))
    :effect (and (at ?c ?b) (not (at ?c ?a))))
  (:action squeeze :parameters (?c - car ?a ?b - spot)
    :precondition (and (at ?c ?a) (road ?a ?b) (shared ?b)
      (not (exists (?d ?e - car) (and (at ?d ?b) (at ?e ?b) (not (= ?d ?e))))))
    :effect (and (at ?c ?b) (not (at ?c ?a)))))";

#[test]
fn negative_exists_in_preconditions_and_goals_against_fast_downward() {
    let problem = |goal: &str| {
        format!(
            "(define (problem line) (:domain parking)
              (:objects c1 c2 c3 - car s1 s2 s3 s4 s5 - spot)
              (:init (at c1 s1) (at c2 s2) (at c3 s4) (shared s3)
                (road s1 s2) (road s2 s3) (road s3 s4) (road s4 s5) (road s2 s1) (road s3 s2) (road s4 s3) (road s5 s4))
              (:goal {goal}))"
        )
    };
    for (goal, want) in [
        // Two cars share s3 (squeeze), and nobody is left on s1 and s2.
        ("(and (exists (?x ?y - car) (and (at ?x s3) (at ?y s3) (not (= ?x ?y)))) (not (exists (?z - car) (at ?z s1))) (not (exists (?z - car) (at ?z s2))))", Some(3.0)),
        ("(and (at c1 s5) (not (exists (?z - car) (at ?z s4))))", Some(7.0)),
        ("(exists (?x - car) (and (at ?x s5) (not (exists (?y - car) (and (at ?y s3) (not (= ?x ?y)))))))", Some(1.0)),
    ] {
        let p = problem(goal);
        let (task, cost) = check(goal, PARKING, &p);
        assert_eq!(cost, want, "{goal}");
        cat_round_trip(goal, &task, Some(cost));
    }
}

/// A domain whose actions test `exists` variables against their parameter `?x`.
fn links(pre: &str) -> String {
    format!(
        "(define (domain links) (:requirements :strips :negative-preconditions :equality :existential-preconditions)
          (:predicates (linked ?x ?y) (done ?x))
          (:action act :parameters (?x ?z) :precondition {pre} :effect (done ?x))
          (:action unlink :parameters (?x ?y) :precondition (linked ?x ?y) :effect (not (linked ?x ?y))))"
    )
}

const LINKS_P: &str = "(define (problem p) (:domain links) (:objects a b c)
  (:init (linked a a) (linked b a) (linked b b)) (:goal (and (done a) (done b) (done c))))";

/// The applicable `act` steps of `links(pre)` in `LINKS_P`'s initial state.
fn acts(pre: &str) -> Vec<String> {
    let task = load(&links(pre), LINKS_P).unwrap_or_else(|e| panic!("{pre}: {e}"));
    applicable(&task).into_iter().filter(|l| l.starts_with("(act")).collect()
}

#[test]
fn an_exists_variable_may_be_the_parameter() {
    // Positively: `?y` may be `?x` (`(linked a a)`).
    assert_eq!(acts("(exists (?y) (and (linked ?x ?y) (linked ?y ?z)))"), ["(act a a)", "(act b a)", "(act b b)"]);
    // Negatively: the binding `?y = ?x` is forbidden too: `a` is linked (to itself).
    let none = "(not (exists (?y) (linked ?x ?y)))";
    assert_eq!(acts(none), ["(act c a)", "(act c b)", "(act c c)"]);
    // With an inequality, only the other objects count: "every link of ?x goes to ?z".
    let only_z = "(not (exists (?y) (and (linked ?x ?y) (not (= ?y ?z)))))";
    assert_eq!(acts(only_z), ["(act a a)", "(act c a)", "(act c b)", "(act c c)"]);
    // ... and `?z = ?x` is no special case: "no link of ?x but to itself".
    let self_only = "(not (exists (?y) (and (linked ?x ?y) (not (= ?y ?x)))))";
    assert_eq!(acts(self_only), ["(act a a)", "(act a b)", "(act a c)", "(act c a)", "(act c b)", "(act c c)"]);
    // Two own variables that may be one object, or must differ.
    let two = "(not (exists (?u ?v) (and (linked ?x ?u) (linked ?x ?v) (not (= ?u ?v)))))";
    assert_eq!(acts(two), ["(act a a)", "(act a b)", "(act a c)", "(act c a)", "(act c b)", "(act c c)"]);
    // The replay of an IPC plan checks the negative condition for every binding as well.
    let task = load(&links(none), LINKS_P).unwrap();
    let e = task.steps_from_ipc("(act a b)\n").unwrap_err();
    assert_eq!(e.kind, PddlErrorKind::InvalidPlan);
    assert!(e.message.starts_with("step 1 does not apply"), "{e}");
    assert_eq!(task.steps_from_ipc("(act c b)\n").unwrap().len(), 1);
    // Against Fast Downward and VAL.
    for pre in [none, only_z, self_only, two, "(exists (?y) (and (linked ?x ?y) (linked ?y ?z)))"] {
        let (task, _) = check(pre, &links(pre), LINKS_P);
        cat_round_trip(pre, &task, None);
    }
}

#[test]
fn an_exists_variable_may_be_a_deleted_parameter() {
    // `(p ?y)` is kept; with `?y = ?x` it is the deleted `(p ?x)`: the rule with the two merged
    // deletes it once (the identification condition would refuse the match otherwise).
    let d = "(define (domain d) (:requirements :existential-preconditions) (:predicates (p ?x) (q ?x))
      (:action consume :parameters (?x) :precondition (exists (?y) (p ?y)) :effect (and (not (p ?x)) (q ?x))))";
    let p = "(define (problem q) (:domain d) (:objects a b) (:init (p a)) (:goal (and (q a) (q b) (not (p a)))))";
    let (task, cost) = check("consume", d, p);
    assert_eq!(cost, Some(2.0));
    assert_eq!(applicable(&task), ["(consume a)", "(consume b)"]);
}

#[test]
fn goal_variables_and_negative_goals() {
    let d = links("(linked ?x ?z)");
    let goal = |g: &str| {
        format!("(define (problem p) (:domain links) (:objects a b c) (:init (linked b b) (linked a b) (done b)) (:goal {g}))")
    };
    for (g, want) in [
        // `?y` of the negative condition may be `b`, the object it names: `(linked b b)` counts.
        ("(not (exists (?y) (linked ?y b)))", Some(2.0)),
        ("(not (exists (?y) (and (linked ?y b) (not (= ?y b)))))", Some(1.0)),
        // The goal variable `?y` may be `b`, which only the negative condition names.
        ("(exists (?y) (and (done ?y) (not (linked ?y b))))", Some(1.0)),
        ("(exists (?y ?w) (and (linked ?y ?w) (not (= ?y ?w)) (not (done ?y))))", Some(0.0)),
        ("(exists (?y) (and (linked ?y b) (not (= ?y b)) (not (linked ?y ?y))))", Some(0.0)),
        ("(and (done a) (not (and (linked a b) (linked b b))))", Some(2.0)),
    ] {
        let (task, cost) = check(g, &d, &goal(g));
        assert_eq!(cost, want, "{g}");
        cat_round_trip(g, &task, None);
    }
    // The goal is matched injectively: a goal variable that may be another term of the
    // pattern must be said to differ from it.
    let text = goal("(exists (?y) (and (linked ?y b) (done ?y)))");
    let e = load(&d, &text).unwrap_err();
    assert_eq!((e.kind, e.file), (PddlErrorKind::Unsupported, PddlFile::Problem), "{e}");
    assert!(e.message.contains("goal variable `?y` may be the same object as `b`"), "{e}");
    assert!(e.message.contains("(not (= ?y b))"), "{e}");
    assert!(e.render("p.pddl", &text).lines().nth(1).unwrap().contains("(exists (?y)"));
}

#[test]
fn negated_conjunctions_and_nested_quantifiers() {
    let d = "(define (domain d) (:requirements :negative-preconditions :existential-preconditions)
      (:predicates (p ?x) (q ?x) (r ?x ?y) (done ?x))
      (:action a1 :parameters (?x) :precondition (not (and (p ?x) (q ?x))) :effect (done ?x))
      (:action a2 :parameters (?x)
        :precondition (exists (?y) (and (r ?x ?y) (not (q ?y)) (not (exists (?z) (and (r ?y ?z) (p ?z))))))
        :effect (done ?x)))";
    let p = "(define (problem q) (:domain d) (:objects a b c e)
      (:init (p a) (q a) (p b) (r a b) (r b c) (r c e) (q c) (r e e)) (:goal (and)))";
    let task = load(d, p).unwrap();
    // a1: not both p and q: all but `a`. a2: some ?y with (r ?x ?y), not (q ?y), and no
    // (r ?y ?z) with (p ?z): ?x = a (?y = b? b->c, c not p: yes); ?x = c (?y = e, e->e, e not p).
    assert_eq!(applicable(&task), ["(a1 b)", "(a1 c)", "(a1 e)", "(a2 a)", "(a2 c)", "(a2 e)"]);
    let goal = p.replace("(:goal (and))", "(:goal (and (done a) (done b) (done c) (done e)))");
    let (task, cost) = check("nested", d, &goal);
    assert_eq!(cost, Some(4.0));
    cat_round_trip("nested", &task, Some(cost));
}

#[test]
fn what_stays_unsupported_is_refused_at_its_place() {
    let d = |pre: &str| {
        format!(
            "(define (domain d) (:requirements :adl)\n  (:predicates (p ?x) (q ?x))\n  (:action a :parameters (?x) :precondition {pre} :effect (q ?x)))"
        )
    };
    let p = "(define (problem q) (:domain d) (:objects a) (:init) (:goal (and)))";
    for (pre, what) in [
        ("(not (exists (?y) (and (p ?y) (= ?y ?x))))", "equalities inside a negated `and` or `exists`"),
        (
            "(not (and (p ?x) (not (= ?x ?x))))",
            "inequalities inside a negated `and` or `exists` that name none of its variables",
        ),
    ] {
        let text = d(pre);
        let e = load(&text, p).expect_err(pre);
        assert_eq!((e.kind, e.file, e.line), (PddlErrorKind::Unsupported, PddlFile::Domain, 3), "{pre}: {e}");
        assert!(e.message.starts_with(what), "{pre}: {e}");
    }
    let goal = |g: &str| format!("(define (problem q) (:domain d) (:objects a b)\n  (:init) (:goal {g}))");
    for (g, what) in [
        ("(or (p a) (q a))", "disjunctive goals"),
        ("(exists (?y - (either t u)) (p ?y))", "`either` types of goal variables"),
    ] {
        let dom = "(define (domain d) (:requirements :adl :typing) (:types t u) (:predicates (p ?x) (q ?x)))";
        let text = goal(g);
        let e = load(dom, &text).expect_err(g);
        assert_eq!((e.kind, e.file, e.line), (PddlErrorKind::Unsupported, PddlFile::Problem, 2), "{g}: {e}");
        assert!(e.message.starts_with(what), "{g}: {e}");
    }
}

#[test]
fn universal_conditions_that_nest_negations_become_derived_predicates() {
    // What a single negative condition cannot say becomes an auxiliary derived predicate, as
    // Fast Downward's translator makes one: in preconditions and in goals.
    let dom = |pre: &str| {
        format!(
            "(define (domain d) (:requirements :adl)\n  (:predicates (p ?x) (q ?x))\n  (:action a :parameters (?x) :precondition {pre} :effect (q ?x)))"
        )
    };
    // Every p-object is q: true with `(q a)`, so `b` can be made q; false without it.
    for (pre, init, cost) in [
        ("(forall (?y) (p ?y))", "(p a) (p b)", Some(1.0)),
        ("(forall (?y) (p ?y))", "(p a)", None),
        ("(not (exists (?y) (and (p ?y) (not (q ?y)))))", "(p a) (q a)", Some(1.0)),
        ("(not (exists (?y) (and (p ?y) (not (q ?y)))))", "(p a)", None),
    ] {
        let p = format!("(define (problem q) (:domain d) (:objects a b) (:init {init}) (:goal (q b)))");
        let task = load(&dom(pre), &p).unwrap_or_else(|e| panic!("{pre}: {e}"));
        assert!(!task.problem.derived.is_empty(), "{pre}");
        let r = catplan_plan::plan(&task.problem, &SearchConfig::new(Algorithm::Bfs, HeuristicKind::Blind)).unwrap();
        assert_eq!(r.cost, cost, "{pre} from {init}");
    }
    for g in ["(forall (?y) (q ?y))", "(not (exists (?y) (and (p ?y) (not (q ?y)))))"] {
        let p = format!("(define (problem q) (:domain d) (:objects a b) (:init (p a) (p b)) (:goal {g}))");
        let task = load(&dom("(p ?x)"), &p).unwrap_or_else(|e| panic!("{g}: {e}"));
        assert!(!task.problem.derived.is_empty(), "{g}");
        let r = catplan_plan::plan(&task.problem, &SearchConfig::new(Algorithm::Bfs, HeuristicKind::Blind)).unwrap();
        assert_eq!(r.cost, Some(2.0), "{g}");
    }
}

/// The problem of an example `.cat` file.
fn example(file: &str) -> Vec<Problem> {
    let text = std::fs::read_to_string(format!("{}/../../examples/{file}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let loaded = load_source(file, &text);
    assert!(loaded.diagnostics.is_empty(), "{file}");
    loaded.module.problems.iter().map(|p| to_plan_problem(&loaded.module, p).unwrap()).collect()
}

#[test]
fn exported_negative_conditions_import_back_to_the_same_task() {
    // The kitchen's `forbid { x : InOn { below = loaf } }` exports as `(not (exists (?thing4 -
    // thing) (and (InOn ?thing4 ?loaf) (not (= ?from ?thing4)) ...)))` and its goal as
    // `(exists (?loaf - breadloaf ?s - stool) ...)`.
    let mut n = 0;
    for file in ["kitchen/kitchen.cat", "kitchen/kitchen_table.cat", "hanoi/hanoi.cat", "blocksworld/blocksworld.cat"] {
        for original in example(file) {
            let (d, p) = export(&original, "d", "p").unwrap();
            n += usize::from(d.contains("(not (exists"));
            let (task, cost) = check(file, &d, &p);
            assert!(cost.is_some(), "{file}");
            assert_eq!(cost, optimal(&original).0, "{file}: the import of the export\n{d}\n{p}");
            cat_round_trip(file, &task, Some(cost));
        }
    }
    assert!(n >= 3, "the examples have negative conditions with new objects");
}

/// `(linked x y)` per pair of the objects `a`, `b`, `c` (indices 0, 1, 2).
type Links = [[bool; 3]; 3];

/// Every state of `links` over `a`, `b`, `c` (no `done` facts), as a problem with `goal`.
fn every_links_state(goal: &str) -> impl Iterator<Item = (Links, String)> + '_ {
    every_state("links", "linked", ["a", "b", "c"], "a b c", goal)
}

/// Every state of a domain with one binary predicate `pred` over three objects (`objects`
/// declares them), as a problem with `goal`.
fn every_state<'a>(
    domain: &'a str,
    pred: &'a str,
    names: [&'a str; 3],
    objects: &'a str,
    goal: &'a str,
) -> impl Iterator<Item = (Links, String)> + 'a {
    (0u32..512).map(move |bits| {
        let mut l = [[false; 3]; 3];
        let mut init = String::new();
        for (i, row) in l.iter_mut().enumerate() {
            for (j, cell) in row.iter_mut().enumerate() {
                *cell = bits & (1 << (3 * i + j)) != 0;
                if *cell {
                    init.push_str(&format!(" ({pred} {} {})", names[i], names[j]));
                }
            }
        }
        (l, format!("(define (problem p) (:domain {domain}) (:objects {objects}) (:init{init}) (:goal {goal}))"))
    })
}

/// Checks that `act`'s applicable steps in every state are those `holds` says, and that it
/// holds somewhere and fails somewhere.
fn check_acts(
    d: &str,
    states: impl Iterator<Item = (Links, String)>,
    names: [&str; 3],
    pre: &str,
    holds: &dyn Fn(&Links, usize, usize) -> bool,
) {
    let (mut some_true, mut some_false) = (false, false);
    for (l, p) in states {
        let task = load(d, &p).unwrap_or_else(|e| panic!("{pre}: {e}"));
        let got: Vec<String> = applicable(&task).into_iter().filter(|s| s.starts_with("(act")).collect();
        let mut want = Vec::new();
        for x in 0..3 {
            for z in 0..3 {
                let h = holds(&l, x, z);
                some_true |= h;
                some_false |= !h;
                if h {
                    want.push(format!("(act {} {})", names[x], names[z]));
                }
            }
        }
        assert_eq!(got, want, "{pre} in {p}");
    }
    assert!(some_true && some_false, "{pre} is trivial");
}

/// Checks that the goal holds in the initial state of every problem exactly where `holds`
/// says, and that it holds somewhere and fails somewhere.
fn check_goal(d: &str, states: impl Iterator<Item = (Links, String)>, goal: &str, holds: &dyn Fn(&Links) -> bool) {
    let (mut some_true, mut some_false) = (false, false);
    for (l, p) in states {
        let task = load(d, &p).unwrap_or_else(|e| panic!("{goal}: {e}"));
        let h = holds(&l);
        some_true |= h;
        some_false |= !h;
        let checker = catplan_plan::GoalChecker::new(&task.problem.goal);
        assert_eq!(checker.holds(&task.problem.init), h, "{goal} in {p}");
    }
    assert!(some_true && some_false, "{goal} is trivial");
}

#[test]
fn negative_conditions_forbid_every_binding_in_every_state() {
    let some = |f: &dyn Fn(usize) -> bool| (0..3).any(f);
    #[allow(clippy::type_complexity)]
    let cases: Vec<(&str, Box<dyn Fn(&Links, usize, usize) -> bool>)> = vec![
        ("(not (exists (?y) (linked ?x ?y)))", Box::new(move |l, x, _| !some(&|y| l[x][y]))),
        ("(not (exists (?y) (and (linked ?x ?y) (not (= ?y ?z)))))", Box::new(move |l, x, z| !some(&|y| l[x][y] && y != z))),
        (
            "(not (exists (?u ?v) (and (linked ?u ?v) (linked ?v ?x) (not (= ?u ?z)))))",
            Box::new(move |l, x, z| !some(&|u| some(&|v| l[u][v] && l[v][x] && u != z))),
        ),
        ("(exists (?y) (and (linked ?x ?y) (not (linked ?y ?z))))", Box::new(move |l, x, z| some(&|y| l[x][y] && !l[y][z]))),
        (
            "(and (not (= ?x ?z)) (not (exists (?y) (and (linked ?y ?x) (linked ?y ?z) (not (= ?y ?x))))))",
            Box::new(move |l, x, z| x != z && !some(&|y| l[y][x] && l[y][z] && y != x)),
        ),
        (
            "(exists (?y) (and (linked ?y ?y) (not (exists (?w) (and (linked ?w ?y) (not (= ?w ?x)))))))",
            Box::new(move |l, x, _| some(&|y| l[y][y] && !some(&|w| l[w][y] && w != x))),
        ),
        ("(not (and (linked ?x ?z) (linked ?z ?x)))", Box::new(move |l, x, z| !(l[x][z] && l[z][x]))),
        (
            "(not (exists (?u ?v) (and (linked ?u ?v) (linked ?v ?u) (not (= ?u ?x)) (not (= ?v ?z)))))",
            Box::new(move |l, x, z| !some(&|u| some(&|v| l[u][v] && l[v][u] && u != x && v != z))),
        ),
        (
            "(exists (?y ?w) (and (linked ?y ?w) (not (exists (?v) (and (linked ?w ?v) (not (= ?v ?y)) (not (= ?v ?z)))))))",
            Box::new(move |l, _, z| some(&|y| some(&|w| l[y][w] && !some(&|v| l[w][v] && v != y && v != z)))),
        ),
    ];
    for (pre, holds) in &cases {
        check_acts(&links(pre), every_links_state("(and)"), ["a", "b", "c"], pre, holds);
    }
}

#[test]
fn goals_with_quantifiers_hold_exactly_where_pddl_says_in_every_state() {
    let some = |f: &dyn Fn(usize) -> bool| (0..3).any(f);
    let (a, b) = (0, 1);
    #[allow(clippy::type_complexity)]
    let cases: Vec<(&str, Box<dyn Fn(&Links) -> bool>)> = vec![
        ("(not (exists (?y) (linked ?y b)))", Box::new(move |l| !some(&|y| l[y][b]))),
        ("(exists (?y) (and (linked ?y ?y) (not (linked ?y b))))", Box::new(move |l| some(&|y| l[y][y] && !l[y][b]))),
        (
            "(exists (?y ?w) (and (linked ?y ?w) (not (= ?y ?w)) (not (linked ?w ?y))))",
            Box::new(move |l| some(&|y| some(&|w| l[y][w] && y != w && !l[w][y]))),
        ),
        (
            "(and (linked a b) (not (exists (?y) (and (linked b ?y) (not (= ?y a))))))",
            Box::new(move |l| l[a][b] && !some(&|y| l[b][y] && y != a)),
        ),
        (
            "(exists (?y) (and (linked ?y a) (not (= ?y a)) (not (exists (?w) (and (linked ?w ?y) (not (= ?w b)))))))",
            Box::new(move |l| some(&|y| l[y][a] && y != a && !some(&|w| l[w][y] && w != b))),
        ),
        (
            "(not (exists (?u ?v) (and (linked ?u ?v) (linked ?v ?u))))",
            Box::new(move |l| !some(&|u| some(&|v| l[u][v] && l[v][u]))),
        ),
        (
            "(exists (?y) (and (linked ?y ?y) (not (exists (?w) (and (linked ?y ?w) (linked ?w a) (not (= ?w ?y)))))))",
            Box::new(move |l| some(&|y| l[y][y] && !some(&|w| l[y][w] && l[w][a] && w != y))),
        ),
    ];
    let d = links("(linked ?x ?z)");
    for (goal, holds) in &cases {
        check_goal(&d, every_links_state(goal), goal, holds);
    }
}

/// A typed domain: `?x` and `?z` are vehicles, which the `exists` variables (trucks, a
/// subtype) may be.
fn fleet(pre: &str) -> String {
    format!(
        "(define (domain fleet) (:requirements :typing :negative-preconditions :equality :existential-preconditions)
          (:types truck - vehicle)
          (:predicates (near ?a ?b - vehicle) (done ?a - vehicle))
          (:action act :parameters (?x ?z - vehicle) :precondition {pre} :effect (done ?x)))"
    )
}

#[test]
fn typed_exists_variables_may_be_parameters_of_a_supertype() {
    let names = ["t1", "t2", "v1"];
    let states = |goal| every_state("fleet", "near", names, "t1 t2 - truck v1 - vehicle", goal);
    let truck = |i: usize| i < 2;
    let some = |f: &dyn Fn(usize) -> bool| (0..3).any(f);
    #[allow(clippy::type_complexity)]
    let cases: Vec<(&str, Box<dyn Fn(&Links, usize, usize) -> bool>)> = vec![
        (
            "(not (exists (?y - truck) (and (near ?x ?y) (not (= ?y ?z)))))",
            Box::new(move |l, x, z| !some(&|y| truck(y) && l[x][y] && y != z)),
        ),
        (
            "(not (exists (?y - truck) (and (near ?y ?y) (near ?y ?x))))",
            Box::new(move |l, x, _| !some(&|y| truck(y) && l[y][y] && l[y][x])),
        ),
        (
            "(exists (?y - truck) (and (near ?x ?y) (not (exists (?w - truck) (and (near ?y ?w) (not (= ?w ?z)))))))",
            Box::new(move |l, x, z| some(&|y| truck(y) && l[x][y] && !some(&|w| truck(w) && l[y][w] && w != z))),
        ),
    ];
    for (pre, holds) in &cases {
        check_acts(&fleet(pre), states("(and)"), names, pre, holds);
        // The `.cat` file says a truck that is a vehicle parameter with a generator of its own.
        let (_, p) = states("(and)").last().unwrap();
        cat_round_trip(pre, &load(&fleet(pre), &p).unwrap(), None);
    }
    #[allow(clippy::type_complexity)]
    let goals: Vec<(&str, Box<dyn Fn(&Links) -> bool>)> = vec![
        (
            "(exists (?y - vehicle) (and (near ?y ?y) (not (exists (?w - truck) (and (near ?y ?w) (not (= ?w t1)))))))",
            Box::new(move |l| some(&|y| l[y][y] && !some(&|w| truck(w) && l[y][w] && w != 0))),
        ),
        (
            "(exists (?y - truck) (and (near v1 ?y) (not (near ?y v1))))",
            Box::new(move |l| some(&|y| truck(y) && l[2][y] && !l[y][2])),
        ),
        ("(not (exists (?w - truck) (near ?w t2)))", Box::new(move |l| !some(&|w| truck(w) && l[w][1]))),
    ];
    for (goal, holds) in &goals {
        check_goal(&fleet("(and)"), states(goal), goal, holds);
    }
}

//! LAMA's landmarks (Richter, Helmert and Westphal's, with reasonable orderings): the graph
//! against hand-worked ones and Fast Downward's numbers (its `lm_rhw` log, `Discovered N
//! landmarks, of which M are disjunctive`), and two laws on random STRIPS problems checked by a
//! model of their own here: every landmark is one (leaving out all its achievers makes the
//! goal relaxed-unreachable) and every ordering but the reasonable ones holds on the plans found.

use catplan_io::pddl::load;
use catplan_plan::heuristic::landmarks::{landmark_report, LandmarkReport, Order};
use catplan_plan::{plan, validate, Algorithm, HeuristicKind, SearchConfig};
use proptest::prelude::*;
use std::collections::BTreeSet;
use std::path::Path;

fn data(name: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/rhw").join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn report(domain: &str, problem: &str) -> LandmarkReport {
    let task = load(domain, problem).expect("the task loads");
    landmark_report(&task.problem, true).expect("the task has a relaxation")
}

fn sorted(r: &LandmarkReport) -> Vec<Vec<String>> {
    let mut out: Vec<Vec<String>> = r.landmarks.clone();
    out.iter_mut().for_each(|l| l.sort());
    out.sort();
    out
}

/// Two trucks at `l1` and a package to carry to `l2`: unloading at `l2` needs the package in
/// one of the trucks and that truck at `l2`, so the landmarks are the goal, the package at
/// `l1` (before it is loaded), and two disjunctions (`in p t1 ∨ in p t2`, `at t1 l2 ∨ at t2
/// l2`). Fast Downward's lama-first: "Discovered 4 landmarks, of which 2 are disjunctive".
#[test]
fn two_trucks_have_two_disjunctive_landmarks() {
    let r = report(&data("trucks-domain.pddl"), &data("trucks-two.pddl"));
    let want: Vec<Vec<&str>> =
        vec![vec!["at(p, l1)"], vec!["at(p, l2)"], vec!["at(t1, l2)", "at(t2, l2)"], vec!["in(p, t1)", "in(p, t2)"]];
    assert_eq!(sorted(&r), want, "{r:?}");
    assert_eq!(r.disjunctive(), 2);
    let name = |i: usize| r.landmarks[i].join("|");
    let mut gn: Vec<(String, String)> =
        r.orderings.iter().filter(|o| o.2 == Order::GreedyNecessary).map(|&(a, b, _)| (name(a), name(b))).collect();
    gn.sort();
    let pair = |a: &str, b: &str| (a.to_string(), b.to_string());
    assert_eq!(
        gn,
        vec![
            pair("at(p, l1)", "in(p, t1)|in(p, t2)"),
            pair("at(t1, l2)|at(t2, l2)", "at(p, l2)"),
            pair("in(p, t1)|in(p, t2)", "at(p, l2)"),
        ]
    );
    let goal: Vec<String> = (0..r.landmarks.len()).filter(|&i| r.goal[i]).map(name).collect();
    assert_eq!(goal, vec!["at(p, l2)".to_string()]);
}

#[test]
fn lama_solves_two_trucks_with_them() {
    let task = load(&data("trucks-domain.pddl"), &data("trucks-two.pddl")).unwrap();
    let r = plan(&task.problem, &SearchConfig::new(Algorithm::Lama, HeuristicKind::HFF)).unwrap();
    assert_eq!(r.cost, Some(3.0), "{:?}", r.status);
    assert_eq!(r.stats.landmarks, Some(4));
    validate(&task.problem, &r.steps).unwrap();
}

/// A propositional STRIPS problem: atoms `p0 … pn` of one object `c`; actions by their
/// preconditions, adds and deletes.
#[derive(Clone, Debug)]
struct Strips {
    atoms: usize,
    actions: Vec<(BTreeSet<usize>, BTreeSet<usize>, BTreeSet<usize>)>,
    init: BTreeSet<usize>,
    goal: BTreeSet<usize>,
}

impl Strips {
    fn pddl(&self) -> (String, String) {
        let lits = |s: &BTreeSet<usize>, neg: bool| {
            s.iter().map(|p| if neg { format!("(not (p{p} ?x))") } else { format!("(p{p} ?x)") }).collect::<String>()
        };
        let preds: String = (0..self.atoms).map(|p| format!("(p{p} ?x)")).collect();
        let actions: String = self
            .actions
            .iter()
            .enumerate()
            .map(|(i, (pre, add, del))| {
                format!(
                    "(:action a{i} :parameters (?x) :precondition (and {}) :effect (and {} {}))\n",
                    lits(pre, false),
                    lits(add, false),
                    lits(del, true)
                )
            })
            .collect();
        let d = format!("(define (domain rnd) (:requirements :strips) (:predicates {preds})\n{actions})");
        let atoms = |s: &BTreeSet<usize>| s.iter().map(|p| format!("(p{p} c)")).collect::<String>();
        let p = format!(
            "(define (problem r) (:domain rnd) (:objects c) (:init {}) (:goal (and {})))",
            atoms(&self.init),
            atoms(&self.goal)
        );
        (d, p)
    }

    /// Whether the goal is relaxed-reachable with the actions adding an atom of `left_out`
    /// left out.
    fn relaxed_reaches_goal(&self, left_out: &BTreeSet<usize>) -> bool {
        let mut have = self.init.clone();
        loop {
            let before = have.len();
            for (pre, add, _) in &self.actions {
                if add.is_disjoint(left_out) && pre.is_subset(&have) {
                    have.extend(add.iter().copied());
                }
            }
            if have.len() == before {
                return self.goal.is_subset(&have);
            }
        }
    }

    /// The states along a plan of action names (`(a3 c)`).
    fn states(&self, ipc_plan: &str) -> Vec<BTreeSet<usize>> {
        let mut s = self.init.clone();
        let mut out = vec![s.clone()];
        for line in ipc_plan.lines().filter(|l| l.starts_with('(')) {
            let name = line.trim_start_matches('(').split_whitespace().next().unwrap();
            let (pre, add, del) = &self.actions[name.trim_start_matches('a').parse::<usize>().unwrap()];
            assert!(pre.is_subset(&s), "{line} applies");
            s.retain(|p| !del.contains(p));
            s.extend(add.iter().copied());
            out.push(s.clone());
        }
        out
    }
}

/// The atom numbers of a landmark's facts (`p3(c)`).
fn atoms_of(facts: &[String]) -> BTreeSet<usize> {
    facts
        .iter()
        .map(|f| {
            let n = f.trim_start_matches('p').split('(').next().unwrap();
            n.parse().unwrap_or_else(|_| panic!("a fact of an atom: {f}"))
        })
        .collect()
}

fn strips() -> impl Strategy<Value = Strips> {
    (3usize..8).prop_flat_map(|atoms| {
        let set = move |lo, hi| proptest::collection::btree_set(0..atoms, lo..hi);
        let action =
            (set(0, 3), set(1, 3), set(0, 3)).prop_map(|(pre, add, del): (BTreeSet<usize>, _, BTreeSet<usize>)| {
                let del = del.difference(&add).copied().collect();
                (pre, add, del)
            });
        (proptest::collection::vec(action, 2..9), set(1, 3), set(1, 4)).prop_map(move |(actions, init, goal)| Strips {
            atoms,
            actions,
            init,
            goal,
        })
    })
}

/// Whether landmark `facts` holds in `s` (one of its atoms does).
fn holds(facts: &BTreeSet<usize>, s: &BTreeSet<usize>) -> bool {
    !facts.is_disjoint(s)
}

/// Checks the orderings that are not reasonable on the states of a plan: `a` natural before
/// `b`: `a` holds at or before the first state where `b` holds; greedy-necessary: in the state
/// just before it.
fn check_orderings(r: &LandmarkReport, states: &[BTreeSet<usize>]) -> Result<(), TestCaseError> {
    let first = |l: &BTreeSet<usize>| states.iter().position(|s| holds(l, s));
    for &(a, b, kind) in r.orderings.iter().filter(|o| o.2 != Order::Reasonable) {
        let (la, lb) = (atoms_of(&r.landmarks[a]), atoms_of(&r.landmarks[b]));
        let Some(tb) = first(&lb) else { continue };
        prop_assert!(tb > 0, "{:?} ordered after {:?} holds at the start", lb, la);
        match kind {
            Order::GreedyNecessary => prop_assert!(holds(&la, &states[tb - 1]), "{la:?} holds just before {lb:?}"),
            _ => prop_assert!(first(&la).is_some_and(|ta| ta < tb), "{la:?} holds before {lb:?}"),
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// Every landmark is one, and the orderings hold on the plans LAMA's search and
    /// breadth-first search find.
    #[test]
    fn landmarks_are_landmarks_and_orderings_hold(t in strips()) {
        let (d, p) = t.pddl();
        let task = load(&d, &p).expect("the random task loads");
        let Some(r) = landmark_report(&task.problem, true) else { return Ok(()) };
        for l in &r.landmarks {
            let atoms = atoms_of(l);
            prop_assert!(
                holds(&atoms, &t.init) || !t.relaxed_reaches_goal(&atoms),
                "{l:?} is no landmark: the goal is reached without its achievers\n{d}\n{p}"
            );
        }
        for algorithm in [Algorithm::Lama, Algorithm::Bfs] {
            let res = plan(&task.problem, &SearchConfig::new(algorithm, HeuristicKind::HFF)).unwrap();
            if res.solved() {
                let states = t.states(&task.ipc_plan(&res.steps));
                check_orderings(&r, &states).map_err(|e| TestCaseError::fail(format!("{e}\n{d}\n{p}")))?;
            }
        }
    }
}

/// A landmark as one line: its facts `pred(a, b)`, lowercase, `-` as `_`, `()` for nullary
/// ones, sorted, joined by ` | ` (the form of Fast Downward's dump with `Atom ` dropped).
fn line(facts: &[String]) -> String {
    let mut v: Vec<String> = facts.iter().map(|f| f.to_lowercase().replace('-', "_").replace("(_)", "()")).collect();
    v.sort();
    v.join(" | ")
}

/// Fast Downward's RHW landmarks (its `lm_rhw(verbosity=debug)` dump of `lazy_greedy` with
/// `landmark_sum`, in `tests/data/rhw/fd/`) without those only its SAS+ encoding has
/// (`NegatedAtom`, "none of those" values) are all ours, and each of ours it lacks holds at
/// the start (an atom of the problem's `:init`). On childsnack the sets are equal.
#[test]
fn fast_downwards_landmarks_are_ours() {
    let ipc = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/ipc");
    for (d, dom, p, equal) in [
        ("childsnack-sat14-strips", "domain.pddl", "child-snack_pfile05", true),
        ("childsnack-sat14-strips", "domain.pddl", "child-snack_pfile11-2", true),
        ("termes-sat18-strips", "domain.pddl", "p01", false),
        ("parcprinter-sat11-strips", "p01-domain.pddl", "p01", false),
        ("woodworking-sat11-strips", "domain.pddl", "p01", false),
    ] {
        let read = |f: &Path| std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let problem = read(&ipc.join(d).join(format!("{p}.pddl")));
        let r = report(&read(&ipc.join(d).join(dom)), &problem);
        let ours: BTreeSet<String> = r.landmarks.iter().map(|l| line(l)).collect();
        let fd: BTreeSet<String> = data(&format!("fd/{d}_{p}.txt"))
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                line(&l.split(" | ").map(|f| f.trim().trim_start_matches("Atom ").to_string()).collect::<Vec<_>>())
            })
            .collect();
        let missing: Vec<&String> = fd.difference(&ours).collect();
        assert!(missing.is_empty(), "{d}/{p}: Fast Downward's landmarks we lack: {missing:?}");
        let init = problem.to_lowercase().replace('-', "_");
        for extra in ours.difference(&fd) {
            let atom = extra.replace(['(', ')', ','], " ");
            let atom = format!("({})", atom.split_whitespace().collect::<Vec<_>>().join(" "));
            assert!(!equal && init.contains(&atom), "{d}/{p}: {extra} is ours alone and not initial");
        }
        assert_eq!(ours.len(), r.landmarks.len(), "{d}/{p}: no landmark twice");
    }
}

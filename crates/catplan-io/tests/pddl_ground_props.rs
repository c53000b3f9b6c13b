//! A law of the ground form, on random PDDL domains: breadth-first search on bit sets of facts
//! and on C-sets visits the same reachable states (counted with a goal that never holds) and
//! finds plans of the same length to a random goal. The domains mix positive and negative
//! preconditions, deletes that are not preconditions, and conditional effects, over three
//! objects (so every variant of the translation shows up).

use catplan_io::pddl::load;
use catplan_plan::{plan, Algorithm, Goal, HeuristicKind, Problem, SearchConfig, SearchResult};
use proptest::prelude::*;

/// A literal `(p ?x)`, `(q ?x ?y)` or `(r)` over the action's parameters, maybe negated.
#[derive(Clone, Debug)]
struct Lit {
    pred: usize,
    args: [usize; 2],
    positive: bool,
}

const PREDS: [(&str, usize); 3] = [("p", 1), ("q", 2), ("r", 0)];

impl Lit {
    fn atom(&self, params: usize) -> String {
        let (name, arity) = PREDS[self.pred];
        let args: Vec<String> = self.args[..arity].iter().map(|&a| format!(" ?x{}", a % params)).collect();
        format!("({name}{})", args.concat())
    }
    fn text(&self, params: usize) -> String {
        if self.positive {
            self.atom(params)
        } else {
            format!("(not {})", self.atom(params))
        }
    }
}

fn lit() -> impl Strategy<Value = Lit> {
    (0..3usize, [0..2usize, 0..2usize], any::<bool>()).prop_map(|(pred, args, positive)| Lit { pred, args, positive })
}

/// An action: its parameters, precondition literals, effect literals and one conditional
/// effect (condition literals, effect literals).
#[derive(Clone, Debug)]
struct Act {
    params: usize,
    pre: Vec<Lit>,
    eff: Vec<Lit>,
    when: Option<(Vec<Lit>, Vec<Lit>)>,
}

fn act() -> impl Strategy<Value = Act> {
    let lits = |n| proptest::collection::vec(lit(), 0..n);
    (1..3usize, lits(3), proptest::collection::vec(lit(), 1..3), proptest::option::of((lits(2), lits(3))))
        .prop_map(|(params, pre, eff, when)| Act { params, pre, eff, when })
}

fn domain(acts: &[Act]) -> String {
    let mut d =
        String::from("(define (domain d) (:requirements :strips :negative-preconditions :conditional-effects)\n");
    d.push_str("  (:predicates (p ?a) (q ?a ?b) (r))\n");
    for (i, a) in acts.iter().enumerate() {
        let params: Vec<String> = (0..a.params).map(|k| format!("?x{k}")).collect();
        let pre: Vec<String> = a.pre.iter().map(|l| l.text(a.params)).collect();
        let mut eff: Vec<String> = a.eff.iter().map(|l| l.text(a.params)).collect();
        if let Some((c, e)) = &a.when {
            let c: Vec<String> = c.iter().map(|l| l.text(a.params)).collect();
            let e: Vec<String> = e.iter().map(|l| l.text(a.params)).collect();
            eff.push(format!("(when (and {}) (and {}))", c.join(" "), e.join(" ")));
        }
        d.push_str(&format!(
            "  (:action a{i} :parameters ({}) :precondition (and {}) :effect (and {}))\n",
            params.join(" "),
            pre.join(" "),
            eff.join(" ")
        ));
    }
    d.push(')');
    d
}

/// The ground atoms over objects `a b c`, in a fixed order.
fn ground_atoms() -> Vec<String> {
    let objs = ["a", "b", "c"];
    let mut out: Vec<String> = objs.iter().map(|o| format!("(p {o})")).collect();
    out.extend(objs.iter().flat_map(|x| objs.iter().map(move |y| format!("(q {x} {y})"))));
    out.push("(r)".into());
    out
}

fn problem(init: &[bool], goal: &[bool]) -> String {
    let atoms = ground_atoms();
    let init: Vec<&str> = atoms.iter().zip(init).filter(|(_, &b)| b).map(|(a, _)| a.as_str()).collect();
    let goal: Vec<&str> = atoms.iter().zip(goal).filter(|(_, &b)| b).map(|(a, _)| a.as_str()).collect();
    format!(
        "(define (problem x) (:domain d) (:objects a b c) (:init {}) (:goal (and {})))",
        init.join(" "),
        goal.join(" ")
    )
}

fn bfs(p: &Problem, ground: bool) -> SearchResult {
    let config = SearchConfig { ground, ..SearchConfig::new(Algorithm::Bfs, HeuristicKind::Blind) };
    plan(p, &config).expect("the search runs")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn the_ground_form_has_the_states_and_plan_lengths_of_the_csets(
        acts in proptest::collection::vec(act(), 1..4),
        init in proptest::collection::vec(any::<bool>(), 13),
        goal in proptest::collection::vec(proptest::bool::weighted(0.15), 13),
    ) {
        let d = domain(&acts);
        let task = match load(&d, &problem(&init, &goal)) {
            Ok(t) => t,
            // A generated domain outside the fragment (an action with more variants than the
            // cap) tells nothing about the ground form.
            Err(e) => return Err(TestCaseError::reject(e.to_string())),
        };
        prop_assert_eq!(catplan_plan::ground::obstacle(&task.problem), None);
        let (g, c) = (bfs(&task.problem, true), bfs(&task.problem, false));
        prop_assert_eq!(g.cost, c.cost, "{}", d);
        let mut never = task.problem.clone();
        never.goal = Goal::never(never.schema.clone());
        let (g, c) = (bfs(&never, true), bfs(&never, false));
        prop_assert_eq!(g.stats.stored, c.stats.stored, "{}", d);
        prop_assert_eq!(g.stats.generated, c.stats.generated, "{}", d);
    }
}

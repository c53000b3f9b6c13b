//! Property tests: random walks replay to the states they reached; every plan any search
//! finds validates.
mod common;
use catplan_core::is_isomorphic;
use catplan_plan::{replay, Algorithm, HeuristicKind, Replayer, Status};
use common::*;
use proptest::prelude::*;

fn problems() -> Vec<catplan_plan::Problem> {
    vec![kitchen(2, 2, 2, 1), sussman(false), sussman(true), hanoi(3), triangle(3)]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_plans_replay_to_the_states_they_reached(which in 0usize..5, choices in prop::collection::vec(any::<u32>(), 0..12)) {
        let p = &problems()[which];
        let mut walker = Replayer::new(p);
        let mut states = vec![walker.state().clone()];
        let mut steps = Vec::new();
        for c in choices {
            let ms = walker.matches();
            if ms.is_empty() { break; }
            let (rule, m) = ms[c as usize % ms.len()].clone();
            steps.push(walker.apply(rule, &m).unwrap());
            walker.state().validate().unwrap();
            states.push(walker.state().clone());
        }
        // Replaying the printed form gives the same states (same ids, same labels).
        let printed = catplan_plan::parse_plan(&walker.plan().to_string()).unwrap();
        let (plan, replayed) = replay(p, &printed).unwrap();
        prop_assert_eq!(plan.len(), steps.len());
        for (a, b) in states.iter().zip(&replayed) {
            prop_assert!(is_isomorphic(a, b, true));
        }
        let (_, replayed) = replay(p, &steps).unwrap();
        prop_assert!(states.iter().zip(&replayed).all(|(a, b)| a == b));
    }

    #[test]
    fn every_found_plan_validates(which in 0usize..5, search in 0usize..15) {
        let p = &problems()[which];
        let (a, h) = all_configs()[search];
        let mut c = cfg(a, h);
        c.depth_bound = 7;
        let r = solve(p, &c);
        if a != Algorithm::Dfs {
            prop_assert_eq!(r.status, Status::Solved);
        }
        if a.optimal() && (h.admissible() || a == Algorithm::Ucs) {
            let best = solve(p, &cfg(Algorithm::Ucs, HeuristicKind::Blind));
            prop_assert_eq!(r.cost, best.cost);
        }
    }
}

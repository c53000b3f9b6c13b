//! Search behaviour: isomorphism dedupe, unsolvable problems, limits, the depth-first
//! baseline, progress reports and the JSON shape of results.
mod common;
use catplan_plan::builder::{Block, GoalBuilder};
use catplan_plan::{
    plan, plan_with_progress, Algorithm, Dedupe, HeuristicKind, LimitKind, Problem, SearchConfig, Status,
};
use common::*;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

#[test]
fn isomorphic_duplicates_are_pruned() {
    // Edges created in different orders get different ids: only isomorphism sees one state.
    let p = triangle(3);
    let mut iso = cfg(Algorithm::Bfs, HeuristicKind::Blind);
    iso.dedupe = Dedupe::Isomorphism;
    let mut exact = iso.clone();
    exact.dedupe = Dedupe::Exact;
    let a = solve(&p, &iso);
    let b = solve(&p, &exact);
    assert_eq!(a.cost, Some(3.0));
    assert_eq!(b.cost, Some(3.0));
    assert!(a.stats.iso_duplicates > 0, "{:?}", a.stats);
    assert_eq!(b.stats.iso_duplicates, 0);
    assert!(a.stats.stored < b.stats.stored, "iso {} vs exact {}", a.stats.stored, b.stats.stored);
    eprintln!(
        "stored: iso {} exact {}; expanded: iso {} exact {}",
        a.stats.stored, b.stats.stored, a.stats.expanded, b.stats.expanded
    );
}

#[test]
fn the_whole_space_up_to_isomorphism_is_counted_exactly() {
    // With the goal unreachable (a triangle over 4 nodes where n3 is pinned but never linked
    // is still reachable, so use a goal that needs a self-loop, which link cannot make).
    let p = triangle(3);
    let s = p.schema.clone();
    let g = GoalBuilder::new(&s, Block::new().gen("n0", "Node").gen("e", "Edge").eq("e.src", "n0").eq("e.tgt", "n0"))
        .pin_same(&["n0"]);
    let q = Problem::new(s, p.init.clone(), p.rules.clone(), g.build().unwrap()).unwrap();
    let r = solve(&q, &cfg(Algorithm::Bfs, HeuristicKind::Blind));
    assert_eq!(r.status, Status::Unsolvable);
    // Nodes n1 and n2 are not pinned: edge sets equal up to swapping them are one state.
    // 64 edge sets over 3 nodes; swapping n1 and n2 pairs up the 6 possible edges into 3
    // orbits, so it fixes 2^3 sets: (64 + 8) / 2 = 36 states up to isomorphism (Burnside).
    assert_eq!(r.stats.stored, 36, "{:?}", r.stats);
    let mut exact = cfg(Algorithm::Bfs, HeuristicKind::Blind);
    exact.dedupe = Dedupe::Exact;
    let e = solve(&q, &exact);
    assert_eq!(e.status, Status::Unsolvable);
    assert!(e.stats.stored > 64, "{}", e.stats.stored);
}

#[test]
fn unreachable_goals_are_unsolvable_after_exhausting() {
    // A block on itself: stack matches monically, so it never happens.
    let p = sussman(false);
    let s = p.schema.clone();
    let g = GoalBuilder::new(&s, Block::new().gen("a", "Block").gen("o", "On").eq("o.top", "a").eq("o.bottom", "a"))
        .pin_same(&["a"]);
    let q = Problem::new(s, p.init.clone(), p.rules.clone(), g.build().unwrap()).unwrap();
    for (a, h) in all_configs() {
        let mut c = cfg(a, h);
        c.depth_bound = 8;
        let r = solve(&q, &c);
        if a == Algorithm::Dfs {
            assert_eq!((r.status, r.limit), (Status::Limit, Some(LimitKind::Depth)), "{a:?}");
        } else {
            assert_eq!(r.status, Status::Unsolvable, "{a:?}/{h:?}");
            assert!(r.steps.is_empty());
        }
    }
    // Only `a` is pinned: states equal up to swapping b and c are one. Of blocksworld's 22
    // states (13 arrangements, 9 with a block in hand) that leaves 7 + 5 = 12.
    let r = solve(&q, &cfg(Algorithm::Bfs, HeuristicKind::Blind));
    assert_eq!(r.stats.stored, 12);
    assert_eq!(r.stats.expanded, 12);
    // Pin b and c too (isolated blocks in the goal): all 22.
    let s = q.schema.clone();
    let g = GoalBuilder::new(
        &s,
        Block::new().gens(&["a", "b", "c"], "Block").gen("o", "On").eq("o.top", "a").eq("o.bottom", "a"),
    )
    .pin_same(&["a", "b", "c"]);
    let q = Problem::new(s, q.init.clone(), q.rules.clone(), g.build().unwrap()).unwrap();
    let r = solve(&q, &cfg(Algorithm::Bfs, HeuristicKind::Blind));
    assert_eq!(r.stats.stored, 22);
}

#[test]
fn kitchen_goal_on_an_absent_stool_is_unsolvable() {
    let p = kitchen(2, 0, 1, 2);
    let r = solve(&p, &cfg(Algorithm::Astar, HeuristicKind::HMax));
    assert_eq!(r.status, Status::Unsolvable);
    assert_eq!(r.stats.initial_h, Some(f64::INFINITY), "no stool: the relaxation proves it");
    let r = solve(&p, &cfg(Algorithm::Bfs, HeuristicKind::Blind));
    assert_eq!(r.status, Status::Unsolvable);
    // The loaf can be on either counter.
    assert_eq!(r.stats.stored, 2);
}

#[test]
fn limits_stop_the_search_with_their_status() {
    let p = hanoi(4);
    let mut c = cfg(Algorithm::Bfs, HeuristicKind::Blind);
    c.limits.max_states = Some(10);
    let r = plan(&p, &c).unwrap();
    assert_eq!((r.status, r.limit), (Status::Limit, Some(LimitKind::States)));
    assert!(r.stats.stored >= 10 && r.stats.expanded > 0);

    let mut c = cfg(Algorithm::Astar, HeuristicKind::Blind);
    c.limits.max_time = Some(Duration::ZERO);
    let r = plan(&p, &c).unwrap();
    assert_eq!((r.status, r.limit), (Status::Limit, Some(LimitKind::Time)));

    let mut c = cfg(Algorithm::Gbfs, HeuristicKind::HFF);
    c.limits.max_memory_mb = Some(1);
    let r = plan(&p, &c).unwrap();
    assert_eq!((r.status, r.limit), (Status::Limit, Some(LimitKind::Memory)));
    assert!(r.stats.peak_memory_mb > 1.0);

    let flag = Arc::new(AtomicBool::new(true));
    for a in [Algorithm::Bfs, Algorithm::Ucs, Algorithm::LazyGbfs, Algorithm::Dfs] {
        let mut c = cfg(a, HeuristicKind::GoalCount);
        c.limits.cancel = Some(flag.clone());
        let r = plan(&p, &c).unwrap();
        assert_eq!((r.status, r.limit), (Status::Limit, Some(LimitKind::Cancelled)), "{a:?}");
    }
}

/// A limit that cuts the first expansion short leaves the queue empty: that is a limit, not a
/// proof that no plan exists (it was reported `unsolvable`, seen under load when the time
/// limit fell inside the root's expansion). Here the cancel flag is raised by the progress
/// report that comes just before the root's successors are made.
#[test]
fn a_limit_inside_the_first_expansion_is_no_proof_of_unsolvability() {
    let p = hanoi(4);
    let configs = [
        (Algorithm::Astar, HeuristicKind::Blind),
        (Algorithm::Ucs, HeuristicKind::Blind),
        (Algorithm::Gbfs, HeuristicKind::HFF),
        (Algorithm::Astar, HeuristicKind::HMax),
        (Algorithm::LazyGbfs, HeuristicKind::HFF),
    ];
    for ground in [true, false] {
        for (a, h) in configs {
            let flag = Arc::new(AtomicBool::new(false));
            let mut c = cfg(a, h);
            c.ground = ground;
            c.progress_every = 1;
            c.limits.cancel = Some(flag.clone());
            let r = plan_with_progress(&p, &c, &mut |_| flag.store(true, std::sync::atomic::Ordering::SeqCst)).unwrap();
            assert_eq!((r.status, r.limit), (Status::Limit, Some(LimitKind::Cancelled)), "{a:?}/{h:?} ground={ground}");
        }
    }
}

#[test]
fn depth_first_baseline_has_no_repeated_state_detection() {
    let p = sussman(false);
    let mut c = cfg(Algorithm::Dfs, HeuristicKind::Blind);
    c.depth_bound = 6;
    let r = solve(&p, &c);
    assert_eq!(r.status, Status::Solved);
    assert_eq!(r.cost, Some(6.0));
    // It regenerates states that BFS prunes.
    let bfs = solve(&p, &cfg(Algorithm::Bfs, HeuristicKind::Blind));
    assert!(r.stats.generated > bfs.stats.stored * 2, "dfs {} vs bfs {}", r.stats.generated, bfs.stats.stored);
    assert_eq!(r.stats.duplicates, 0);
    c.depth_bound = 5;
    let r = solve(&p, &c);
    assert_eq!((r.status, r.limit), (Status::Limit, Some(LimitKind::Depth)));
}

#[test]
fn progress_is_reported_every_n_expansions() {
    let p = hanoi(3);
    let mut c = cfg(Algorithm::Bfs, HeuristicKind::Blind);
    c.progress_every = 5;
    let mut seen = Vec::new();
    let r = plan_with_progress(&p, &c, &mut |pr| seen.push(pr.expanded)).unwrap();
    assert!(!seen.is_empty());
    assert!(seen.iter().all(|e| e % 5 == 0));
    assert_eq!(seen.len() as u64, r.stats.expanded / 5);
}

#[test]
fn results_serialize_as_the_cli_prints_them() {
    let p = kitchen(1, 1, 1, 3);
    let r = plan(&p, &SearchConfig::default()).unwrap();
    let v: serde_json::Value = serde_json::to_value(&r).unwrap();
    assert_eq!(v["status"], "solved");
    assert_eq!(v["cost"], 1.0);
    assert_eq!(v["steps"][0]["rule"], "move");
    let b = v["steps"][0]["bindings"].as_object().unwrap();
    let keys: Vec<&str> = b.keys().map(String::as_str).collect();
    assert_eq!(keys, ["loaf", "from", "to", "r"]);
    assert_eq!(b["to"], "stool");
    assert!(v["stats"]["expanded"].as_u64().unwrap() >= 1);
    assert!(v["stats"].get("states_per_second").is_some());
    assert!(v.get("limit").is_none());
    let back: catplan_plan::SearchResult = serde_json::from_value(v).unwrap();
    assert_eq!(back.steps[0].bindings, r.steps[0].bindings);

    let mut c = SearchConfig::default();
    c.limits.max_states = Some(1);
    let r = plan(&hanoi(3), &c).unwrap();
    let v = serde_json::to_value(&r).unwrap();
    assert_eq!(v["status"], "limit");
    assert_eq!(v["limit"], "states");
    assert!(v["cost"].is_null());
}

#[test]
fn relaxed_heuristics_relax_attribute_updates() {
    let mut p = kitchen(1, 1, 1, 1);
    p.rules[0].updates.push(catplan_core::Update {
        ob: catplan_core::ObId(0),
        part: 0,
        attr: catplan_core::AttrId(0),
        expr: catplan_core::Expr::Const(catplan_core::Value::str("x")),
    });
    let blind = plan(&p, &cfg(Algorithm::Astar, HeuristicKind::Blind)).unwrap();
    for h in [HeuristicKind::HMax, HeuristicKind::HAdd, HeuristicKind::HFF] {
        let r = plan(&p, &cfg(Algorithm::Gbfs, h)).unwrap();
        assert_eq!(r.status, blind.status, "{h:?}");
        let r = plan(&p, &cfg(Algorithm::Astar, HeuristicKind::HMax)).unwrap();
        assert_eq!(r.cost, blind.cost);
    }
}

#[test]
fn names_parse_from_the_command_line() {
    for a in ["bfs", "ucs", "astar", "gbfs", "lazy-gbfs", "wastar", "dfs"] {
        assert_eq!(a.parse::<Algorithm>().unwrap().name(), a);
    }
    for h in ["blind", "goalcount", "hmax", "hadd", "hff"] {
        assert_eq!(h.parse::<HeuristicKind>().unwrap().name(), h);
    }
    assert!("nope".parse::<Algorithm>().is_err());
}

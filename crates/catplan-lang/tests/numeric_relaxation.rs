//! The relaxed heuristics read guards, updates and goal `where` conditions on numbers (the
//! interval relaxation, `heuristic/relaxed/numeric.rs`). On random small battery grids an
//! independent Dijkstra over (room, battery) is the oracle: hmax never exceeds the optimum at
//! the start, A* with hmax finds exactly the optimum (on the ground form and on C-sets), the
//! satisficing searches with hadd and hFF find valid plans exactly where one exists, and a
//! state from which the numbers make the goal unreachable is a dead end where the intervals
//! say so.

use catplan_lang::{has_errors, load_source, render_all, to_plan_problem};
use catplan_plan::{plan, validate, Algorithm, HeuristicKind, Problem, SearchConfig, SearchResult, Status};
use proptest::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A battery robot on a grid of rooms.
#[derive(Clone, Debug)]
struct Grid {
    rows: usize,
    cols: usize,
    /// Doors `(from, to)` between neighbouring rooms (one way each).
    doors: Vec<(usize, usize)>,
    docks: Vec<usize>,
    capacity: i64,
    battery: i64,
    start: usize,
    target: usize,
    /// The goal also asks for this much battery left.
    goal_battery: Option<i64>,
    move_cost: u32,
    recharge_cost: u32,
}

impl Grid {
    fn rooms(&self) -> usize {
        self.rows * self.cols
    }

    /// The problem as `.cat` text.
    fn text(&self) -> String {
        let mut out = String::from(
            "schema Nav {\n  ob Robot, Room, At, Door, Dock\n  hom who : At -> Robot\n  hom loc : At -> Room\n  \
             hom door_from, door_to : Door -> Room\n  hom dock_at : Dock -> Room\n  attrtype N = Int\n  \
             attr battery : Robot -> N\n  unique At(who, loc)\n}\ninstance grid : Nav {\n",
        );
        out += &format!("  bot : Robot {{ battery = {} }}\n", self.battery);
        for r in 0..self.rooms() {
            out += &format!("  r{r} : Room\n");
        }
        out += &format!("  p : At {{ who = bot, loc = r{} }}\n", self.start);
        for (i, (a, b)) in self.doors.iter().enumerate() {
            out += &format!("  d{i} : Door {{ door_from = r{a}, door_to = r{b} }}\n");
        }
        for (i, k) in self.docks.iter().enumerate() {
            out += &format!("  k{i} : Dock {{ dock_at = r{k} }}\n");
        }
        out += "}\n";
        out += "rule move {\n  keep { r : Robot { battery = ?b }; d : Door; x, y : Room; d.door_from = x; d.door_to = y }\n";
        out += "  delete { p : At { who = r, loc = x } }\n  add { q : At { who = r, loc = y } }\n";
        out += &format!("  where ?b >= 1\n  set r.battery = ?b - 1\n  cost {}\n}}\n", self.move_cost);
        out += "rule recharge {\n  keep { r : Robot { battery = ?b }; k : Dock; x : Room; k.dock_at = x; \
                p : At { who = r, loc = x } }\n";
        out +=
            &format!("  where ?b < {c}\n  set r.battery = {c}\n  cost {}\n}}\n", self.recharge_cost, c = self.capacity);
        out += "problem p : Nav {\n  init grid\n  named\n  rules move, recharge\n";
        out += &format!("  goal {{ g : At {{ who = @bot, loc = @r{} }}", self.target);
        match self.goal_battery {
            Some(k) => out += &format!("; @bot.battery = ?e }}\n  where ?e >= {k}\n}}\n"),
            None => out += " }\n}\n",
        }
        out
    }

    /// The optimal cost by Dijkstra over (room, battery), if the goal is reachable.
    fn optimum(&self) -> Option<u32> {
        let cap = self.capacity.max(self.battery) as usize;
        let index = |room: usize, b: i64| room * (cap + 1) + b as usize;
        let mut dist = vec![u32::MAX; self.rooms() * (cap + 1)];
        let mut heap = BinaryHeap::new();
        dist[index(self.start, self.battery)] = 0;
        heap.push(Reverse((0u32, self.start, self.battery)));
        while let Some(Reverse((d, room, b))) = heap.pop() {
            if d > dist[index(room, b)] {
                continue;
            }
            if room == self.target && !matches!(self.goal_battery, Some(k) if b < k) {
                return Some(d);
            }
            let mut next = Vec::new();
            if b >= 1 {
                let exits = self.doors.iter().filter(|&&(a, _)| a == room);
                next.extend(exits.map(|&(_, to)| (d + self.move_cost, to, b - 1)));
            }
            if b < self.capacity && self.docks.contains(&room) {
                next.push((d + self.recharge_cost, room, self.capacity));
            }
            for (nd, nr, nb) in next {
                if nd < dist[index(nr, nb)] {
                    dist[index(nr, nb)] = nd;
                    heap.push(Reverse((nd, nr, nb)));
                }
            }
        }
        None
    }
}

fn grid() -> impl Strategy<Value = Grid> {
    (1usize..4, 1usize..4).prop_flat_map(|(rows, cols)| {
        let n = rows * cols;
        let mut edges = Vec::new();
        for i in 0..n {
            if (i + 1) % cols != 0 {
                edges.extend([(i, i + 1), (i + 1, i)]);
            }
            if i + cols < n {
                edges.extend([(i, i + cols), (i + cols, i)]);
            }
        }
        let m = edges.len();
        (
            (Just(rows), Just(cols), proptest::sample::subsequence(edges, (m * 2 / 3)..=m)),
            (proptest::collection::vec(0..n, 0..3), 1i64..5, 0i64..5, 0..n, 0..n),
            (proptest::option::of(0i64..6), 1u32..3, 1u32..4),
        )
            .prop_map(
                |((rows, cols, doors), (docks, capacity, battery, start, target), (goal_battery, mc, rc))| Grid {
                    rows,
                    cols,
                    doors,
                    docks,
                    capacity,
                    battery: battery.min(capacity),
                    start,
                    target,
                    goal_battery,
                    move_cost: mc,
                    recharge_cost: rc,
                },
            )
    })
}

fn problem(src: &str) -> Problem {
    let loaded = load_source("grid.cat", src.to_string());
    assert!(!has_errors(&loaded.diagnostics), "{src}\n{}", render_all(&loaded.sources, &loaded.diagnostics));
    to_plan_problem(&loaded.module, loaded.module.problem("p").expect("the problem")).expect("plannable")
}

fn run(p: &Problem, a: Algorithm, h: HeuristicKind, ground: bool) -> SearchResult {
    let mut c = SearchConfig { ground, ..SearchConfig::new(a, h) };
    c.limits.max_states = Some(20_000);
    plan(p, &c).expect("the search runs")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn hmax_is_admissible_and_astar_optimal_on_battery_grids(g in grid()) {
        let src = g.text();
        let p = problem(&src);
        let best = g.optimum();
        for ground in [true, false] {
            let r = run(&p, Algorithm::Astar, HeuristicKind::HMax, ground);
            let h0 = r.stats.initial_h.expect("the start is evaluated");
            match best {
                Some(c) => {
                    prop_assert!(h0 <= f64::from(c), "h = {} > optimum {}\n{}", h0, c, src);
                    prop_assert_eq!(r.status, Status::Solved, "{}", src);
                    prop_assert_eq!(r.cost, Some(f64::from(c)), "ground {}\n{}", ground, src);
                }
                None => prop_assert_eq!(r.status, Status::Unsolvable, "{}", src),
            }
            for h in [HeuristicKind::HAdd, HeuristicKind::HFF] {
                let r = run(&p, Algorithm::LazyGbfs, h, ground);
                prop_assert_eq!(r.status == Status::Solved, best.is_some(), "{:?}\n{}", h, src);
                if let Some(plan) = r.plan() {
                    validate(&p, &plan.steps).map_err(|e| TestCaseError::fail(format!("{src}\n{h:?}: {e}")))?;
                }
            }
        }
    }
}

/// A corridor r0 - r1 - r2 - r3 with a dock at r0 and the robot at r2 (battery 2 of 6).
fn corridor(goal_battery: i64) -> Grid {
    Grid {
        rows: 1,
        cols: 4,
        doors: vec![(0, 1), (1, 0), (1, 2), (2, 1), (2, 3), (3, 2)],
        docks: vec![0],
        capacity: 6,
        battery: 2,
        start: 2,
        target: 3,
        goal_battery: Some(goal_battery),
        move_cost: 1,
        recharge_cost: 1,
    }
}

#[test]
fn hmax_counts_the_recharge_a_numeric_goal_needs() {
    // 3 battery at r3 needs a recharge: back to the dock (2), recharge (1), forward (3).
    let g = corridor(3);
    assert_eq!(g.optimum(), Some(6));
    let p = problem(&g.text());
    for ground in [true, false] {
        let r = run(&p, Algorithm::Astar, HeuristicKind::HMax, ground);
        // The goal's condition is reached by the recharge, which needs the dock (2 moves):
        // hmax = 2 + 1; without the numbers it would be the one move to r3.
        assert_eq!(r.stats.initial_h, Some(3.0), "ground {ground}");
        assert_eq!(r.cost, Some(6.0));
    }
}

#[test]
fn a_battery_goal_beyond_the_capacity_is_a_dead_end_at_the_start() {
    let p = problem(&corridor(7).text());
    for ground in [true, false] {
        for (a, h) in [(Algorithm::Astar, HeuristicKind::HMax), (Algorithm::LazyGbfs, HeuristicKind::HFF)] {
            let r = run(&p, a, h, ground);
            assert_eq!(r.status, Status::Unsolvable, "{a:?} ground {ground}");
            assert_eq!(r.stats.initial_h, Some(f64::INFINITY), "{a:?} ground {ground}");
            assert_eq!(r.stats.expanded, 0, "{a:?} ground {ground}");
        }
    }
}

#[test]
fn a_flat_battery_away_from_the_docks_is_a_dead_end() {
    let mut g = corridor(0);
    (g.battery, g.goal_battery) = (0, None);
    let r = run(&problem(&g.text()), Algorithm::Astar, HeuristicKind::HMax, true);
    assert_eq!(r.status, Status::Unsolvable);
    assert_eq!((r.stats.initial_h, r.stats.expanded), (Some(f64::INFINITY), 0));
}

/// A counter raised by `step` (+1, cost 1) and, with `jump`, by `leap` (+3, cost 2); the goal
/// asks for at least `want`.
fn counter(want: i64, jump: bool) -> Problem {
    let mut src = String::from(
        "schema C {\n  ob Counter\n  attrtype N = Int\n  attr n : Counter -> N\n}\n\
         instance zero : C {\n  c : Counter { n = 0 }\n}\n\
         rule step {\n  keep { c : Counter { n = ?n } }\n  set c.n = ?n + 1\n  cost 1\n}\n\
         rule leap {\n  keep { c : Counter { n = ?n } }\n  set c.n = ?n + 3\n  cost 2\n}\n",
    );
    let rules = if jump { "step, leap" } else { "step" };
    src += &format!(
        "problem p : C {{\n  init zero\n  named\n  rules {rules}\n  goal {{ @c.n = ?e }}\n  where ?e >= {want}\n}}\n"
    );
    problem(&src)
}

#[test]
fn hmax_counts_the_repetitions_an_increment_needs() {
    for ground in [true, false] {
        // Four steps of +1 at cost 1: hmax counts all four.
        let r = run(&counter(4, false), Algorithm::Astar, HeuristicKind::HMax, ground);
        assert_eq!((r.stats.initial_h, r.cost), (Some(4.0), Some(4.0)), "ground {ground}");
        // With +3 at cost 2 as well the bound takes the largest step at the cheapest cost:
        // two repetitions (at most the optimum, +3 +1 at cost 3).
        let r = run(&counter(4, true), Algorithm::Astar, HeuristicKind::HMax, ground);
        assert_eq!((r.stats.initial_h, r.cost), (Some(2.0), Some(3.0)), "ground {ground}");
    }
}

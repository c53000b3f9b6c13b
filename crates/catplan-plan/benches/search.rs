//! Benchmarks: whole searches on blocksworld and Hanoi instances of growing size, the
//! depth-first baseline against the real searches, and the cost of one expansion on growing
//! kitchens. Run with `cargo bench -p catplan-plan`; before the timings it prints, for each
//! search configuration, the states it expanded (divide by the median time for states/s).
#[path = "../tests/common/mod.rs"]
#[allow(missing_docs)]
mod common;

use catplan_plan::{plan, Algorithm, Dedupe, HeuristicKind, Problem, SearchConfig, StateStore, Successors};
use common::*;
use divan::Bencher;

fn run(p: &Problem, a: Algorithm, h: HeuristicKind, depth: u32) -> catplan_plan::SearchResult {
    let mut c = SearchConfig::new(a, h);
    c.depth_bound = depth;
    c.progress_every = 0;
    plan(p, &c).unwrap()
}

const CONFIGS: [(Algorithm, HeuristicKind); 5] = [
    (Algorithm::Bfs, HeuristicKind::Blind),
    (Algorithm::Astar, HeuristicKind::Blind),
    (Algorithm::Astar, HeuristicKind::HMax),
    (Algorithm::Gbfs, HeuristicKind::HFF),
    (Algorithm::LazyGbfs, HeuristicKind::HFF),
];

fn config_name(i: usize) -> String {
    let (a, h) = CONFIGS[i];
    format!("{}-{}", a.name(), h.name())
}

fn main() {
    eprintln!("problem\tsearch\tstatus\tcost\texpanded\tgenerated\tstored\tiso_dups\ttime_s\tstates/s");
    let show = |name: &str, p: &Problem, a: Algorithm, h: HeuristicKind, depth: u32| {
        let r = run(p, a, h, depth);
        let s = &r.stats;
        eprintln!(
            "{name}\t{}-{}\t{:?}\t{:?}\t{}\t{}\t{}\t{}\t{:.4}\t{:.0}",
            a.name(),
            h.name(),
            r.status,
            r.cost,
            s.expanded,
            s.generated,
            s.stored,
            s.iso_duplicates,
            s.time_secs,
            s.states_per_second
        );
    };
    for n in [3, 4, 5, 6] {
        for (a, h) in CONFIGS {
            show(&format!("blocks-reverse-{n}"), &reverse_tower(n, false), a, h, 0);
        }
    }
    for n in [3, 4, 5] {
        for (a, h) in CONFIGS {
            show(&format!("hanoi-{n}"), &hanoi(n), a, h, 0);
        }
    }
    show("sussman", &sussman(false), Algorithm::Dfs, HeuristicKind::Blind, 6);
    show("sussman", &sussman(false), Algorithm::Bfs, HeuristicKind::Blind, 0);
    show("hanoi-3", &hanoi(3), Algorithm::Dfs, HeuristicKind::Blind, 7);
    show("blocks-reverse-3", &reverse_tower(3, false), Algorithm::Dfs, HeuristicKind::Blind, 6);
    eprintln!("kitchen\tparts\tsuccessors of the initial state");
    for (i, k) in KITCHENS.iter().enumerate() {
        let p = kitchen_of(i);
        let succ = Successors::new(&p.rules);
        eprintln!("{i} {k:?}\t{}\t{}", p.init.size(), succ.all_matches(&p.init).len());
    }
    divan::main();
}

#[divan::bench(args = [3, 4, 5], consts = [0, 1, 2, 3, 4], sample_count = 10)]
fn blocks_reverse<const C: usize>(b: Bencher, n: usize) {
    let p = reverse_tower(n, false);
    let _ = config_name(C);
    let (a, h) = CONFIGS[C];
    b.bench(|| run(&p, a, h, 0));
}

#[divan::bench(args = [3, 4, 5], consts = [0, 1, 2, 3, 4], sample_count = 10)]
fn hanoi_discs<const C: usize>(b: Bencher, n: usize) {
    let p = hanoi(n);
    let (a, h) = CONFIGS[C];
    b.bench(|| run(&p, a, h, 0));
}

/// The authors' baseline against BFS on the same problems (depth bound = optimal length).
#[divan::bench(args = ["sussman-dfs", "sussman-bfs", "hanoi3-dfs", "hanoi3-bfs", "reverse3-dfs", "reverse3-bfs"], sample_count = 10)]
fn baseline(b: Bencher, which: &str) {
    let (p, depth) = match &which[..which.len() - 4] {
        "sussman" => (sussman(false), 6),
        "hanoi3" => (hanoi(3), 7),
        _ => (reverse_tower(3, false), 6),
    };
    let a = if which.ends_with("dfs") { Algorithm::Dfs } else { Algorithm::Bfs };
    b.bench(|| run(&p, a, HeuristicKind::Blind, depth));
}

/// Kitchens of growing size: `n` counters, `n` stools, `n` loaves of `slices` slices.
const KITCHENS: [(usize, usize); 6] = [(1, 3), (2, 10), (4, 10), (8, 10), (8, 100), (16, 10)];

fn kitchen_of(i: usize) -> Problem {
    let (n, slices) = KITCHENS[i];
    kitchen(n, n, n, slices)
}

/// One expansion of the initial kitchen: match every rule, rewrite each match, store each
/// successor (isomorphism dedupe). Divide by the number of successors for one successor.
#[divan::bench(args = [0, 1, 2, 3, 4, 5], sample_count = 10)]
fn kitchen_expansion(b: Bencher, i: usize) {
    let p = kitchen_of(i);
    let succ = Successors::new(&p.rules);
    b.bench(|| {
        let mut store = StateStore::new(Dedupe::Isomorphism);
        store.insert(p.init.clone());
        for (r, im) in succ.all_matches(&p.init) {
            let m = succ.unflatten(r, &im, &p.init);
            store.insert(succ.apply(&p.init, r, &m).unwrap().state);
        }
        store.len()
    });
}

/// The parts of one expansion: matching alone.
#[divan::bench(args = [0, 1, 2, 3, 4, 5], sample_count = 10)]
fn kitchen_matching(b: Bencher, i: usize) {
    let p = kitchen_of(i);
    let succ = Successors::new(&p.rules);
    b.bench(|| succ.all_matches(&p.init).len());
}

/// The parts of one expansion: one rewrite (the first match).
#[divan::bench(args = [0, 1, 2, 3, 4, 5], sample_count = 10)]
fn kitchen_one_rewrite(b: Bencher, i: usize) {
    let p = kitchen_of(i);
    let succ = Successors::new(&p.rules);
    let (r, im) = succ.all_matches(&p.init).swap_remove(0);
    let m = succ.unflatten(r, &im, &p.init);
    b.bench(|| succ.apply(&p.init, r, &m).unwrap().state.size());
}

/// The parts of one expansion: storing one successor (invariant hash and, as here, the
/// isomorphism test against an equal state).
#[divan::bench(args = [0, 1, 2, 3, 4, 5], sample_count = 10)]
fn kitchen_one_store(b: Bencher, i: usize) {
    let p = kitchen_of(i);
    let succ = Successors::new(&p.rules);
    let (r, im) = succ.all_matches(&p.init).swap_remove(0);
    let m = succ.unflatten(r, &im, &p.init);
    let x = succ.apply(&p.init, r, &m).unwrap().state;
    let store = std::sync::Mutex::new(StateStore::new(Dedupe::Isomorphism));
    store.lock().unwrap().insert(x.clone());
    b.bench(|| store.lock().unwrap().insert(x.clone()));
}

/// The size of the kitchens, for the notes.
#[divan::bench(args = [0, 1, 2, 3, 4, 5], sample_count = 2)]
fn kitchen_sizes(i: usize) -> (usize, usize) {
    let p = kitchen_of(i);
    let succ = Successors::new(&p.rules);
    (p.init.size(), succ.all_matches(&p.init).len())
}

/// The kitchen of `bench/kitchen_scale.py`: `loaves` loaves of 8 slices on `loaves / 5`
/// counters (at least 2), one stool; the goal: the loaves `loaf0`, `loaf1`, `loaf2` on the
/// stool (pinned by name).
fn kitchen_scale(loaves: usize) -> Problem {
    use catplan_plan::builder::{Block, GoalBuilder};
    let s = kitchen_schema();
    let counters = (loaves / 5).max(2);
    let mut b = Block::new().gen("stool", "Stool");
    for c in 0..counters {
        b = b.gen(&format!("c{c}"), "Countertop");
    }
    for l in 0..loaves {
        let n = format!("loaf{l}");
        b = b.gen(&n, "BreadLoaf");
        for k in 0..8 {
            let sn = format!("s{l}_{k}");
            b = b.gen(&sn, "BreadSlice").eq(&format!("{sn}.slice_of"), &n);
        }
        let r = format!("on{l}");
        b = b.gen(&r, "InOn").eq(&format!("{r}.above"), &n).eq(&format!("{r}.below"), &format!("c{}", l % counters));
    }
    let mut g = Block::new().gen("st", "Stool");
    for i in 0..3.min(loaves) {
        g = g.gen(&format!("l{i}"), "BreadLoaf").gen(&format!("r{i}"), "InOn");
        g = g.eq(&format!("r{i}.above"), &format!("l{i}")).eq(&format!("r{i}.below"), "st");
    }
    let mut goal = GoalBuilder::new(&s, g).pin("st", "stool");
    for i in 0..3.min(loaves) {
        goal = goal.pin(&format!("l{i}"), &format!("loaf{i}"));
    }
    problem(&s, b, vec![kitchen_move(&s)], goal)
}

/// Whole greedy searches on big scene graphs (`bench/kitchen_scale.py`): 100 loaves (1,143
/// elements) and 300 loaves (3,423 elements), lazy GBFS with hFF (1,000 loaves does not
/// finish in seconds yet, and greedy search on hmax plateaus: see BENCH_NOTES.md).
#[divan::bench(args = [100, 300], sample_count = 3)]
fn kitchen_scale_lazy(b: Bencher, loaves: usize) {
    let p = kitchen_scale(loaves);
    b.bench(|| {
        let r = run(&p, Algorithm::LazyGbfs, HeuristicKind::HFF, 0);
        assert!(r.solved());
        r.stats.expanded
    });
}

//! The runner `bench/pddl_compare.py` calls (an ignored test, so `cargo test` skips it): plans
//! one PDDL problem named by environment variables and prints one line
//! `CATPLAN_BENCH {json}` with the outcome, the statistics and the load and search times;
//! writes the IPC plan to `CATPLAN_BENCH_PLAN` if set.
//!
//! ```text
//! CATPLAN_BENCH_DOMAIN=d.pddl CATPLAN_BENCH_PROBLEM=p.pddl CATPLAN_BENCH_SEARCH=lazy-gbfs \
//! CATPLAN_BENCH_HEURISTIC=hff CATPLAN_BENCH_TIME=60 target/release/deps/pddl_bench-... \
//!   --ignored --exact run_one --nocapture
//! ```

use catplan_io::pddl::load;
use catplan_plan::{plan, SearchConfig};
use std::time::{Duration, Instant};

#[test]
#[ignore = "run by bench/pddl_compare.py"]
fn run_one() {
    let var = |k: &str| std::env::var(k).ok();
    let (Some(dpath), Some(ppath)) = (var("CATPLAN_BENCH_DOMAIN"), var("CATPLAN_BENCH_PROBLEM")) else {
        eprintln!("set CATPLAN_BENCH_DOMAIN and CATPLAN_BENCH_PROBLEM");
        return;
    };
    let start = Instant::now();
    let d = std::fs::read_to_string(&dpath).expect("domain");
    let p = std::fs::read_to_string(&ppath).expect("problem");
    let task = match load(&d, &p) {
        Ok(t) => t,
        Err(e) => {
            let msg = e.render(&dpath, if e.file == catplan_io::pddl::PddlFile::Problem { &p } else { &d });
            println!("CATPLAN_BENCH {}", serde_json::json!({"status": "error", "error": msg}));
            return;
        }
    };
    let load_secs = start.elapsed().as_secs_f64();
    let algorithm = var("CATPLAN_BENCH_SEARCH").unwrap_or_else(|| "lazy-gbfs".into()).parse().expect("a search");
    let heuristic = var("CATPLAN_BENCH_HEURISTIC").unwrap_or_else(|| "hff".into()).parse().expect("a heuristic");
    let mut config = SearchConfig::new(algorithm, heuristic);
    let secs: f64 = var("CATPLAN_BENCH_TIME").and_then(|t| t.parse().ok()).unwrap_or(60.0);
    config.limits.max_time = Some(Duration::from_secs_f64((secs - load_secs).max(0.1)));
    config.limits.max_memory_mb = var("CATPLAN_BENCH_MEMORY_MB").and_then(|t| t.parse().ok());
    let r = match plan(&task.problem, &config) {
        Ok(r) => r,
        Err(e) => {
            println!("CATPLAN_BENCH {}", serde_json::json!({"status": "error", "error": e.to_string()}));
            return;
        }
    };
    if let (Some(path), true) = (var("CATPLAN_BENCH_PLAN"), r.solved()) {
        std::fs::write(path, task.ipc_plan(&r.steps)).expect("write the plan");
    }
    let v = serde_json::json!({
        "status": r.status,
        "cost": r.cost,
        "length": r.steps.len(),
        "expanded": r.stats.expanded,
        "generated": r.stats.generated,
        "evaluated": r.stats.evaluated,
        "rules": task.problem.rules.len(),
        "relaxed_size": r.stats.relaxed_size,
        "load_secs": load_secs,
        "search_secs": r.stats.time_secs,
        "total_secs": start.elapsed().as_secs_f64(),
    });
    println!("CATPLAN_BENCH {v}");
}

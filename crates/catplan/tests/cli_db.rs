//! `catplan db`: the world in SQLite and (when configured) PostgreSQL, driven as a robot's
//! processes would drive it. Faults and concurrency: two processes racing for one loaf, 100
//! random concurrent steps that the event log replays to the same world, SIGKILL in the middle
//! of `apply` and `execute`, and perception writing between planning and execution.

use catplan_db::test_support::fresh_worlds;
use serde_json::Value as Json;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};

fn kitchen() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/kitchen/kitchen.cat").display().to_string()
}

fn scratch() -> PathBuf {
    let d = std::env::temp_dir().join(format!("catplan-cli-db-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A kitchen with four loaves, two counters and two stools, and a problem that moves two loaves.
fn many_loaves() -> String {
    let mut t = format!("import {:?}\n\ninstance many : Kitchen {{\n", kitchen());
    t.push_str("  b0, b1, b2, b3 : BreadLoaf\n  c0, c1 : Countertop\n  t0, t1 : Stool\n");
    for b in ["b0", "b1", "b2", "b3"] {
        t.push_str(&format!("  {b}.loaf_is.name = \"{b}\"\n"));
    }
    for (c, h) in [("c0", "counter_is"), ("c1", "counter_is"), ("t0", "stool_is"), ("t1", "stool_is")] {
        t.push_str(&format!("  {c}.{h}.name = \"{c}\"\n"));
    }
    for (i, (b, c)) in [("b0", "c0"), ("b1", "c0"), ("b2", "c1"), ("b3", "c1")].iter().enumerate() {
        t.push_str(&format!("  r{i} : InOn {{ above = {b}, below = {c} }}\n"));
    }
    t.push_str("}\n\nproblem both : Kitchen {\n  init many\n  rules move\n  goal {\n");
    t.push_str("    x : BreadLoaf { loaf_is.name = \"b0\" }\n    y : BreadLoaf { loaf_is.name = \"b2\" }\n");
    t.push_str("    s : Stool { stool_is.name = \"t0\" }\n    u : Stool { stool_is.name = \"t1\" }\n");
    t.push_str("    p : InOn { above = x, below = s }\n    q : InOn { above = y, below = u }\n  }\n}\n");
    let path = scratch().join("many.cat");
    std::fs::write(&path, t).unwrap();
    path.display().to_string()
}

fn catplan(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_catplan"));
    c.args(args).current_dir(scratch());
    c
}

fn run(args: &[&str]) -> Output {
    catplan(args).output().unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "`catplan {}` failed: {}", args.join(" "), text(&o));
    String::from_utf8(o.stdout).unwrap()
}

/// The world's tables, as `db show --json` prints them.
fn tables(world: &str) -> Json {
    let v: Json = serde_json::from_str(&ok(&["db", "show", world, "--json"])).unwrap();
    v["tables"].clone()
}

fn new_world(world: &str, file: &str, instance: &str) {
    ok(&["db", "init", world, "--schema", file]);
    ok(&["db", "load", world, file, instance]);
}

/// Starts a catplan that pauses before a commit, and waits until it says it is pausing.
fn paused(args: &[&str], pause: &str) -> Child {
    let mut child =
        catplan(args).env(catplan_db::PAUSE_VAR, pause).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut line = String::new();
    loop {
        line.clear();
        assert!(err.read_line(&mut line).unwrap() > 0, "the process ended before pausing");
        if line.contains("pausing") {
            break;
        }
    }
    // Keep draining stderr so the child never blocks on it.
    std::thread::spawn(move || std::io::copy(&mut err, &mut std::io::sink()));
    child
}

#[test]
fn two_processes_race_for_one_loaf() {
    let k = kitchen();
    for world in fresh_worlds("cli_race") {
        new_world(&world, &k, "start");
        let step = ["db", "apply", &world, &k, "--rule", "move", "--bind", "loaf=bread", "--bind", "from=counter"];
        let first = paused(&step, "1500");
        // The second starts while the first holds its transaction open, before it commits.
        let second = run(&step);
        let first = first.wait_with_output().unwrap();
        assert!(first.status.success(), "{world}: the first step failed");
        assert_eq!(second.status.code(), Some(3), "{world}: {}", text(&second));
        assert!(text(&second).contains("no InOn with above = bread, below = counter"), "{}", text(&second));
        let log: Json = serde_json::from_str(&ok(&["db", "log", &world, "--json"])).unwrap();
        assert_eq!(log["entries"].as_array().unwrap().len(), 2, "{world}: one load and one step");
    }
}

#[test]
fn concurrent_random_steps_equal_the_logged_serial_order() {
    let file = many_loaves();
    for world in fresh_worlds("cli_random") {
        new_world(&world, &file, "many");
        let places = ["c0", "c1", "t0", "t1"];
        let workers: Vec<_> = (0..4u64)
            .map(|w| {
                let (world, file) = (world.clone(), file.clone());
                std::thread::spawn(move || {
                    let mut seed = 0x9e37_79b9_7f4a_7c15u64 ^ (w + 1);
                    let mut next = |n: u64| {
                        seed ^= seed << 13;
                        seed ^= seed >> 7;
                        seed ^= seed << 17;
                        (seed % n) as usize
                    };
                    let mut codes = Vec::new();
                    for _ in 0..25 {
                        let (b, f, t) = (format!("loaf=b{}", next(4)), places[next(4)], places[next(4)]);
                        let (f, t) = (format!("from={f}"), format!("to={t}"));
                        let o = run(&[
                            "db", "apply", &world, &file, "--rule", "move", "--bind", &b, "--bind", &f, "--bind", &t,
                        ]);
                        codes.push((o.status.code(), text(&o)));
                    }
                    codes
                })
            })
            .collect();
        let codes: Vec<(Option<i32>, String)> = workers.into_iter().flat_map(|h| h.join().unwrap()).collect();
        assert_eq!(codes.len(), 100);
        for (c, t) in &codes {
            assert!(matches!(c, Some(0 | 3)), "{world}: exit {c:?}: {t}");
        }
        let applied = codes.iter().filter(|(c, _)| *c == Some(0)).count();
        assert!(applied > 0 && applied < 100, "{world}: {applied} applied");
        ok(&["db", "check", &world]);
        // Replaying the log's steps one by one on a fresh world gives the same world.
        let log: Json = serde_json::from_str(&ok(&["db", "log", &world, "--json"])).unwrap();
        let steps: Vec<&Json> = log["entries"].as_array().unwrap().iter().filter(|e| e["kind"] == "step").collect();
        assert_eq!(steps.len(), applied, "{world}: one log entry per step applied");
        let replay = format!("{world}_replay");
        let replay = if world.contains("://") {
            catplan_db::test_support::fresh_postgres("cli_random_replay").unwrap()
        } else {
            replay
        };
        new_world(&replay, &file, "many");
        for e in steps {
            let mut args: Vec<String> = ["db", "apply", &replay, &file, "--rule", "move"].map(String::from).to_vec();
            for (g, v) in e["bindings"].as_object().unwrap() {
                args.push("--bind".into());
                args.push(format!("{g}={}", v.as_str().unwrap()));
            }
            ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
        }
        assert_eq!(tables(&replay), tables(&world), "{world}: the log's serial order gives another world");
    }
}

#[test]
fn a_killed_apply_leaves_the_world_as_it_was() {
    let k = kitchen();
    for world in fresh_worlds("cli_kill_apply") {
        new_world(&world, &k, "start");
        let before = tables(&world);
        let mut child = paused(&["db", "apply", &world, &k, "--rule", "move"], "30000");
        child.kill().unwrap(); // SIGKILL
        let _ = child.wait();
        assert_eq!(tables(&world), before, "{world}");
        assert!(ok(&["db", "check", &world]).starts_with("ok:"));
        // The world still takes steps.
        ok(&["db", "apply", &world, &k, "--rule", "move"]);
        assert_ne!(tables(&world), before);
    }
}

#[test]
fn a_killed_execute_stops_between_steps() {
    let file = many_loaves();
    let plan = scratch().join("two.txt");
    std::fs::write(&plan, "move(loaf=b0, from=c0, to=t0)\nmove(loaf=b2, from=c1, to=t1)\n").unwrap();
    let plan = plan.display().to_string();
    for world in fresh_worlds("cli_kill_execute") {
        new_world(&world, &file, "many");
        let mut child = paused(&["db", "execute", &world, &file, &plan], "30000@2");
        child.kill().unwrap();
        let _ = child.wait();
        ok(&["db", "check", &world]);
        let log: Json = serde_json::from_str(&ok(&["db", "log", &world, "--json"])).unwrap();
        let entries = log["entries"].as_array().unwrap();
        assert_eq!(entries.len(), 2, "{world}: the load and step 1 only: {entries:?}");
        assert_eq!(entries[1]["step"], "move(loaf=b0, from=c0, to=t0)");
        assert_eq!(entries[1]["bindings"]["r"], "r0");
        // Executing the plan again: step 1 no longer applies (it was done), and says so.
        let again = run(&["db", "execute", &world, &file, &plan]);
        assert_eq!(again.status.code(), Some(3), "{}", text(&again));
        assert!(text(&again).contains("no InOn with above = b0, below = c0"), "{}", text(&again));
    }
}

#[test]
fn execute_stops_at_the_first_step_perception_invalidated() {
    let file = many_loaves();
    for world in fresh_worlds("cli_perception") {
        new_world(&world, &file, "many");
        let plan_path = scratch().join(format!("plan-{}.txt", world.contains("://")));
        let plan_path = plan_path.display().to_string();
        let printed = ok(&["plan", "--db", &world, &file, "--problem", "both", "--plan-out", &plan_path]);
        let steps: Vec<&str> = printed.lines().collect();
        assert_eq!(steps.len(), 2, "{printed}");
        // Perception: someone puts loaf b3 onto the loaf that step 2 moves.
        let second_loaf = if steps[1].contains("loaf=b0") { "b0" } else { "b2" };
        ok(&[
            "db",
            "apply",
            &world,
            &file,
            "--rule",
            "move",
            "--bind",
            "loaf=b3",
            "--bind",
            &format!("to={second_loaf}"),
        ]);
        let o = run(&["db", "execute", &world, &file, &plan_path]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(3), "{world}: {t}");
        assert!(t.contains("step 1 of 2: "), "{t}");
        assert!(t.contains("stopped at step 2 of 2"), "{t}");
        assert!(t.contains("negative application condition 1 holds"), "{t}");
        let log: Json = serde_json::from_str(&ok(&["db", "log", &world, "--json"])).unwrap();
        assert_eq!(log["entries"].as_array().unwrap().len(), 3, "{world}: load, perception, step 1");
    }
}

#[test]
fn bad_input_exits_1_naming_what_is_wrong() {
    let k = kitchen();
    let dir = scratch();
    let world = dir.join("errors.db").display().to_string();
    let _ = std::fs::remove_file(&world);
    let o = run(&["db", "show", &world]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("no such file"), "{}", text(&o));
    let bad = dir.join("bad.cat");
    std::fs::write(&bad, "schema S {\n  ob A\n  hom f : A -> B\n}\n").unwrap();
    let o = run(&["db", "init", &world, "--schema", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("bad.cat:3:16"), "{}", text(&o));
    new_world(&world, &k, "start");
    let o = run(&["db", "apply", &world, &k, "--rule", "mvoe"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("no rule named `mvoe`; did you mean `move`?"), "{}", text(&o));
    let o = run(&["db", "apply", &world, &k, "--rule", "move", "--bind", "loaf"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("--bind `loaf`"), "{}", text(&o));
    let o = run(&["db", "load", &world, &k, "start", "--json"]);
    assert_eq!(o.status.code(), Some(1));
    let v: Json = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["error"].as_str().unwrap().contains("already holds elements"), "{v}");
    let other = dir.join("other.cat");
    std::fs::write(&other, "schema Kitchen {\n  ob Thing\n}\nrule move {\n  keep { t : Thing }\n}\n").unwrap();
    let o = run(&["db", "apply", &world, other.to_str().unwrap(), "--rule", "move"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("schema `Kitchen` is another: it lacks `ob BreadLoaf`"), "{}", text(&o));
    let plan = dir.join("garbage.txt");
    std::fs::write(&plan, "move(loaf=bread\n").unwrap();
    let o = run(&["db", "execute", &world, &k, plan.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("garbage.txt:1:"), "{}", text(&o));
}

#[test]
fn export_writes_an_instance_catplan_reads_back() {
    let k = kitchen();
    let dir = scratch();
    let world = dir.join("export.db").display().to_string();
    let _ = std::fs::remove_file(&world);
    new_world(&world, &k, "start");
    ok(&["db", "apply", &world, &k, "--rule", "move"]);
    let out = dir.join("now.cat").display().to_string();
    ok(&["db", "export", &world, "--to", "cat", "--import", &k, "--name", "now", "-o", &out]);
    let shown = ok(&["show", &out, "now"]);
    assert!(shown.contains("r2_1     bread  stool"), "{shown}");
    let json = ok(&["db", "export", &world, "--to", "json"]);
    let v: Json = serde_json::from_str(&json).unwrap();
    assert_eq!(v["InOn"].as_array().unwrap().len(), 1, "{v}");
}

/// Power along wires (a derived relation and a negation above it), lamps lit where power is.
const GRID: &str = concat!(
    include_str!("../../../examples/grid/grid.cat"),
    r#"
instance start : Grid {
  s, a, b, c : Node
  src : Source { source = s }
  w1 : Wire { from = s, to = a }
}

rule wire : Grid {
  keep { x, y : Node }
  forbid { w : Wire { from = x, to = y } }
  add { w : Wire { from = x, to = y } }
}

rule light : Grid {
  keep { n : Node; p : Powered { powered = n } }
  forbid { l : Lit { lit = n } }
  add { l : Lit { lit = n } }
}

problem three : Grid {
  init start
  rules wire, light
  goal { x, y, z : Node; l1 : Lit { lit = x }; l2 : Lit { lit = y }; l3 : Lit { lit = z } }
}

problem powered : Grid {
  init start
  rules wire, light
  goal { x, y, z : Node; p1 : Powered { powered = x }; p2 : Powered { powered = y }; p3 : Powered { powered = z } }
}
"#
);

#[test]
fn derived_relations_are_loaded_recomputed_by_steps_and_checked() {
    let file = scratch().join("grid.cat");
    std::fs::write(&file, GRID).unwrap();
    let file = file.display().to_string();
    for world in fresh_worlds("cli_db_derived") {
        new_world(&world, &file, "start");
        let shown = ok(&["db", "show", &world]);
        assert!(shown.contains("Powered (2)") && shown.contains("Dark (2)"), "{world}: {shown}");
        // A plan that lights a node only a step's new wire powers: each `light` needs the
        // Powered rows the steps before it derive.
        let plan_path = scratch().join("grid-plan.txt").display().to_string();
        ok(&["plan", "--db", &world, &file, "--problem", "three", "--plan-out", &plan_path]);
        ok(&["db", "execute", &world, &file, &plan_path]);
        let shown = ok(&["db", "show", &world]);
        assert!(
            shown.contains("Lit (3)") && shown.contains("Powered (3)") && shown.contains("Dark (1)"),
            "{world}: {shown}"
        );
        assert!(ok(&["db", "check", &world, &file]).starts_with("ok:"), "{world}");
        // Rows written by hand: the file's derivations say they are stale; the schema alone cannot.
        let mut db = catplan_db::backend::connect(&world, false).unwrap();
        db.exec(r#"DELETE FROM "Powered""#, &[]).unwrap();
        drop(db);
        assert!(ok(&["db", "check", &world]).starts_with("ok:"), "{world}");
        let o = run(&["db", "check", &world, &file]);
        assert_eq!(o.status.code(), Some(1), "{world}: {}", text(&o));
        assert!(text(&o).contains("derived relation `Powered` is stale"), "{world}: {}", text(&o));
        // Planning from the world recomputes them: three nodes are powered now, no step needed.
        ok(&["plan", "--db", &world, &file, "--problem", "powered", "--plan-out", &plan_path]);
        let plan = std::fs::read_to_string(&plan_path).unwrap();
        assert!(plan.lines().all(|l| l.trim().is_empty() || l.starts_with(';')), "{world}: {plan}");
    }
}

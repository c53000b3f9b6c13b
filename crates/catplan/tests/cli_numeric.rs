//! A numeric goal the battery can never meet, from the command line: `catplan plan` proves it
//! unsolvable from the start (exit 3, status `unsolvable`, nothing expanded) with the default
//! search and with A* and hmax, on the ground form and on C-sets, because the relaxation's
//! interval of the battery never reaches the goal's bound.
use serde_json::Value as Json;
use std::process::Command;

/// A corridor of three rooms with a dock at the first; the battery holds at most 4.
const CORRIDOR: &str = "schema Nav {
  ob Robot, Room, At, Door, Dock
  hom who : At -> Robot
  hom loc : At -> Room
  hom door_from, door_to : Door -> Room
  hom dock_at : Dock -> Room
  attrtype N = Int
  attr battery : Robot -> N
  unique At(who, loc)
}
instance line : Nav {
  bot : Robot { battery = 2 }
  r0, r1, r2 : Room
  p : At { who = bot, loc = r1 }
  d0 : Door { door_from = r0, door_to = r1 }
  d1 : Door { door_from = r1, door_to = r0 }
  d2 : Door { door_from = r1, door_to = r2 }
  d3 : Door { door_from = r2, door_to = r1 }
  k : Dock { dock_at = r0 }
}
rule move {
  keep   { r : Robot { battery = ?b }; d : Door; x, y : Room; d.door_from = x; d.door_to = y }
  delete { p : At { who = r, loc = x } }
  add    { q : At { who = r, loc = y } }
  where ?b >= 1
  set r.battery = ?b - 1
}
rule recharge {
  keep { r : Robot { battery = ?b }; k : Dock; x : Room; k.dock_at = x; p : At { who = r, loc = x } }
  where ?b < 4
  set r.battery = 4
}
problem reach : Nav {
  init line
  named
  rules move, recharge
  goal { g : At { who = @bot, loc = @r2 }; @bot.battery = ?e }
  where ?e >= BOUND
}
";

fn catplan(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_catplan")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

/// The corridor asking for `bound` battery at r2, written to a scratch file.
fn corridor(bound: u32) -> String {
    let d = std::env::temp_dir().join(format!("catplan-cli-numeric-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let file = d.join(format!("corridor{bound}.cat"));
    std::fs::write(&file, CORRIDOR.replace("BOUND", &bound.to_string())).unwrap();
    file.to_string_lossy().into_owned()
}

fn plan_json(file: &str, extra: &[&str]) -> (i32, Json) {
    let mut args = vec!["plan", file, "--json"];
    args.extend_from_slice(extra);
    let (code, out, err) = catplan(&args);
    let v = serde_json::from_str(&out).unwrap_or_else(|e| panic!("not JSON ({e}): {out}\n{err}"));
    (code, v)
}

#[test]
fn a_battery_goal_beyond_the_capacity_is_proven_unsolvable_at_once() {
    let file = corridor(5);
    for extra in
        [&[][..], &["--no-ground"], &["--search", "astar", "--heuristic", "hmax"], &["--optimal", "--no-ground"]]
    {
        let (code, v) = plan_json(&file, extra);
        assert_eq!((code, v["status"].as_str()), (3, Some("unsolvable")), "{extra:?}: {v}");
        assert_eq!(v["stats"]["expanded"].as_u64(), Some(0), "{extra:?}: {v}");
    }
}

#[test]
fn a_battery_goal_within_the_capacity_plans() {
    // r1 -> r0 (1 left), recharge (4), r0 -> r1 -> r2 (2 left).
    let (code, v) = plan_json(&corridor(2), &["--optimal"]);
    assert_eq!((code, v["status"].as_str()), (0, Some("solved")), "{v}");
    assert_eq!(v["cost"].as_f64(), Some(4.0), "{v}");
}

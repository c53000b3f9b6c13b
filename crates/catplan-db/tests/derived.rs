//! Derived relations in a world: `load` writes the loaded state's derived facts, every step
//! leaves the derived rows the planner's replay has after it (recomputed from the whole world,
//! stale rows corrected), rules match the derived facts, and `check` notices stale rows.

use catplan_core::{CSet, DerivedRelations};
use catplan_db::backend::{connect, Backend};
use catplan_db::test_support::fresh_worlds;
use catplan_db::{ReadScope, RuleSet, StepRequest, World};
use catplan_lang::Loaded;
use catplan_plan::{replay, Bindings, Goal, PlanStep, Problem};
use common::{load_text, rules};

mod common;

/// Power flows from a source along wires; a node no power reaches is dark (a negation in the
/// stratum above). `light` reads a derived fact, `wire` and `cut` change what it is derived from.
const GRID: &str = concat!(
    include_str!("../../../examples/grid/grid.cat"),
    r#"
instance start : Grid {
  s, a, b, c : Node
  src : Source { source = s }
  w1 : Wire { from = s, to = a }
  w3 : Wire { from = b, to = c }
}

rule wire : Grid {
  keep { x, y : Node }
  forbid { w : Wire { from = x, to = y } }
  add { w : Wire { from = x, to = y } }
}

rule cut : Grid {
  keep { x, y : Node }
  delete { w : Wire { from = x, to = y } }
}

rule light : Grid {
  keep { n : Node; p : Powered { powered = n } }
  forbid { l : Lit { lit = n } }
  add { l : Lit { lit = n } }
}
"#
);

fn step(rule: &str, b: &[(&str, &str)]) -> PlanStep {
    let bindings = Bindings(b.iter().map(|(g, e)| (g.to_string(), e.to_string())).collect());
    PlanStep { rule: rule.into(), bindings, shown: Vec::new() }
}

fn grid() -> (Loaded, DerivedRelations, RuleSet) {
    let l = load_text("derived_grid", GRID);
    let d = (*l.module.schema("Grid").unwrap().derived).clone();
    let rs = rules(&l);
    (l, d, rs)
}

/// Every element as `Type name: legs`, the derived facts (which carry no name of their own)
/// by their legs only, sorted: equal for states that hold the same world.
fn facts(x: &CSet, d: &DerivedRelations) -> Vec<String> {
    let s = x.schema();
    let mut out = Vec::new();
    for o in s.obs() {
        for p in x.parts(o) {
            let name = if d.is_derived(o) { String::new() } else { x.name(o, p).unwrap_or_default() };
            let mut line = format!("{} {name}:", s.ob_name(o));
            for &h in s.homs_out(o) {
                let c = s.hom(h).codom;
                line.push_str(&format!(" {}={}", s.hom(h).name, x.name(c, x.subpart(p, h)).unwrap_or_default()));
            }
            out.push(line);
        }
    }
    out.sort();
    out
}

/// The states the planner passes through replaying `steps` from `start`, derived facts closed.
fn planner_states(l: &Loaded, d: &DerivedRelations, steps: &[PlanStep]) -> Vec<CSet> {
    let s = l.module.schema("Grid").unwrap().schema.clone();
    let rules = l.module.rules.iter().map(|r| r.rule.clone()).collect();
    let p = Problem::new(s.clone(), l.module.instance("start").unwrap().cset.clone(), rules, Goal::never(s))
        .unwrap()
        .with_derived(d.clone())
        .unwrap();
    replay(&p, steps).unwrap().1
}

fn grid_world(target: &str, l: &Loaded, d: &DerivedRelations) -> World {
    let mut w = World::init(target, "Grid", l.module.schema("Grid").unwrap().schema.clone()).unwrap();
    w.load_derived(&l.module.instance("start").unwrap().cset, d).unwrap();
    w
}

#[test]
fn load_and_steps_keep_the_derived_rows_the_planner_has() {
    let (l, d, rs) = grid();
    let plan = [
        step("light", &[("n", "a")]),
        step("wire", &[("x", "a"), ("y", "b")]),
        step("light", &[("n", "c")]),
        step("cut", &[("x", "s"), ("y", "a")]),
    ];
    let expected = planner_states(&l, &d, &plan);
    for target in fresh_worlds("derived_steps") {
        let mut w = grid_world(&target, &l, &d);
        let now = |w: &mut World| facts(&w.state().unwrap().state, &d);
        assert_eq!(now(&mut w), facts(&expected[0], &d), "{target}: after load");
        assert!(now(&mut w).contains(&"Dark : dark=b".to_string()), "{target}: {:?}", now(&mut w));
        for (i, st) in plan.iter().enumerate() {
            let done =
                w.apply(&rs, &StepRequest::Bindings(st.clone())).unwrap_or_else(|e| panic!("{target}: {st}: {e}"));
            assert!(
                matches!(done.read, ReadScope::Whole(ref why) if why.contains("derived")),
                "{target}: {:?}",
                done.read
            );
            assert_eq!(now(&mut w), facts(&expected[i + 1], &d), "{target}: after step {} ({st})", i + 1);
        }
        // Cutting s -> a leaves only s powered: a, b and c dark, and only what changed written.
        let last = w.log().unwrap().pop().unwrap();
        let added: Vec<&str> = last.added.as_array().unwrap().iter().filter_map(|r| r["ob"].as_str()).collect();
        assert_eq!(added, ["Dark", "Dark", "Dark"], "{target}: {:?}", last.added);
        let deleted: Vec<&str> = last.deleted.as_array().unwrap().iter().filter_map(|r| r["ob"].as_str()).collect();
        assert_eq!(deleted.iter().filter(|o| **o == "Powered").count(), 3, "{target}: {:?}", last.deleted);
        assert!(w.check_derived(&d).unwrap().problems.is_empty(), "{target}");
    }
}

#[test]
fn a_step_corrects_stale_derived_rows_and_check_names_them() {
    let (l, d, rs) = grid();
    for target in fresh_worlds("derived_stale") {
        let mut w = grid_world(&target, &l, &d);
        // Perception (or an older catplan) writes the rows by hand: a's power is gone, b is
        // said to be powered.
        let mut db: Box<dyn Backend> = connect(&target, false).unwrap();
        db.exec(r#"DELETE FROM "Powered" WHERE "powered" = (SELECT "_id" FROM "Node" WHERE "_label" = 'a')"#, &[])
            .unwrap();
        db.exec(r#"INSERT INTO "Powered" ("_id", "powered") SELECT 99, "_id" FROM "Node" WHERE "_label" = 'b'"#, &[])
            .unwrap();
        drop(db);
        let report = w.check_derived(&d).unwrap();
        assert!(report.problems.iter().any(|p| p.contains("Powered") && p.contains("stale")), "{target}: {:?}", report);
        assert!(w.check().unwrap().problems.is_empty(), "{target}: without the relations the rows are valid");
        // Stale rows do not decide the match: a is powered, b is not.
        let done = w.apply(&rs, &StepRequest::Bindings(step("light", &[("n", "a")]))).unwrap();
        let err = w.apply(&rs, &StepRequest::Bindings(step("light", &[("n", "b")]))).unwrap_err();
        assert!(err.to_string().contains("Powered"), "{target}: {err}");
        let expected = planner_states(&l, &d, &[done.step]);
        assert_eq!(facts(&w.state().unwrap().state, &d), facts(&expected[1], &d), "{target}");
        assert!(w.check_derived(&d).unwrap().problems.is_empty(), "{target}");
    }
}

//! A step that reads only the rows it needs leaves the world exactly as a step that reads the
//! whole world: the same result or the same refusal, the same rows, the same log. Random
//! worlds (with rows written by "perception" outside catplan: unnamed rows, labels that clash
//! with the names the planner gives, a second box on one thing so that `box_is` names nothing)
//! and random steps of rules that delete what others point at (dangling), forbid patterns
//! (NACs), add to relations with keys and set semantics, quantify (`forall`), update values,
//! merge elements others point at, and match parts the bindings do not reach; on SQLite and, when configured, PostgreSQL.

use catplan_db::backend::{connect, Backend};
use catplan_db::test_support::{fresh_postgres, fresh_sqlite};
use catplan_db::{ReadMode, ReadScope, RuleSet, StepRequest, World};
use catplan_lang::Loaded;
use catplan_plan::{Bindings, PlanStep};
use common::{load_text, rows, rules};
use proptest::prelude::*;

mod common;

const SCHEMA: &str = r#"
schema W {
  ob Thing, Box, Item, On, Tag, Place
  hom box_is : Box -> Thing
  hom item_of : Item -> Box
  hom above, below : On -> Thing
  hom tag_of : Tag -> Item
  hom place_item : Place -> Item
  hom place_at : Place -> Thing
  attrtype Name = String
  attrtype N = Int
  attr name : Thing -> Name
  attr weight : Item -> N
  unique On(above, below)
  unique Place(place_item)
}

rule move : W {
  keep   { x, from, to : Thing }
  delete { r : On { above = x, below = from } }
  add    { r2 : On { above = x, below = to } }
  forbid { z : On { below = x } }
}

rule drop_box : W {
  delete { b : Box }
}

rule drop_item : W {
  delete { i : Item }
  forall { delete { g : Tag { tag_of = i } } }
}

rule fuse : W {
  keep { a, c : Box }
  add  { a = c }
  nonmonic Thing
}

rule tag_box : W {
  keep { b : Box }
  forall {
    keep { i : Item { item_of = b } }
    add  { g : Tag { tag_of = i } }
  }
}

rule heavier : W {
  keep  { i : Item { weight = ?w } }
  where ?w < 3
  set   i.weight = ?w + 1
}

rule place : W {
  keep { i : Item; t : Thing }
  add  { p : Place { place_item = i, place_at = t } }
}

rule stack : W {
  keep { x, y : Thing }
  add  { s : On { above = x, below = y } }
}

rule tag_other : W {
  keep   { i, j : Item }
  add    { g : Tag { tag_of = j } }
  forbid { h : Tag { tag_of = i } }
}
"#;

/// A small deterministic generator (the case's seed drives everything).
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % n.max(1) as u64) as usize
    }
    fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }
}

/// A random instance `start` of `W` as `.cat` text.
fn instance(rng: &mut Rng) -> String {
    let (boxes, plain, items) = (1 + rng.below(5), rng.below(4), rng.below(8));
    let mut out = vec!["instance start : W {".to_string()];
    let mut things: Vec<String> = Vec::new();
    for t in 0..plain {
        out.push(format!("  t{t} : Thing\n  t{t}.name = \"plain {t}\""));
        things.push(format!("t{t}"));
    }
    for b in 0..boxes {
        if plain > 0 && rng.chance(25) {
            out.push(format!("  b{b} : Box {{ box_is = t{} }}", rng.below(plain)));
        } else {
            out.push(format!("  b{b} : Box\n  b{b}.box_is.name = \"box {b}\""));
            things.push(format!("b{b}"));
        }
    }
    for i in 0..items {
        out.push(format!("  i{i} : Item {{ item_of = b{}, weight = {} }}", rng.below(boxes), rng.below(4)));
    }
    let mut pairs = Vec::new();
    for k in 0..rng.below(2 * things.len() + 1) {
        let (a, b) = (rng.below(things.len()), rng.below(things.len()));
        if a != b && !pairs.contains(&(a, b)) {
            pairs.push((a, b));
            out.push(format!("  o{k} : On {{ above = {}, below = {} }}", things[a], things[b]));
        }
    }
    if items > 0 {
        for k in 0..rng.below(4) {
            out.push(format!("  g{k} : Tag {{ tag_of = i{} }}", rng.below(items)));
        }
        let mut placed = Vec::new();
        for k in 0..rng.below(3) {
            let i = rng.below(items);
            if !placed.contains(&i) && !things.is_empty() {
                placed.push(i);
                out.push(format!(
                    "  p{k} : Place {{ place_item = i{i}, place_at = {} }}",
                    things[rng.below(things.len())]
                ));
            }
        }
    }
    out.push("}".into());
    out.join("\n")
}

/// Rows written outside catplan, the same in every world: things with no name or with a
/// label the planner would give another element, and now and then a second box on a thing.
fn perception(rng: &mut Rng) -> Vec<String> {
    let next = |t: &str| format!("(SELECT coalesce(max(\"_id\"), 0) + 1 FROM \"{t}\")");
    let mut sql = Vec::new();
    for k in 0..rng.below(3) {
        let label = ["NULL", "'b0'", "'pb'", "'t0'", "'i0'"][rng.below(5)];
        let name = if rng.chance(50) { "NULL".to_string() } else { format!("'seen {k}'") };
        sql.push(format!(
            "INSERT INTO \"Thing\" (\"_id\", \"_label\", \"_name\", \"name\") VALUES ({}, {label}, {name}, 'seen')",
            next("Thing")
        ));
    }
    // A box on the newest thing (which then may take the box's label), or a second box on
    // the oldest (so that `box_is` names nothing).
    for (chance, label, which) in [(50, ["NULL", "'pb'", "'b1'"][rng.below(3)], "max"), (30, "NULL", "min")] {
        if rng.chance(chance) {
            sql.push(format!(
                "INSERT INTO \"Box\" (\"_id\", \"_label\", \"_name\", \"box_is\") VALUES ({}, {label}, NULL, (SELECT {which}(\"_id\") FROM \"Thing\"))",
                next("Box")
            ));
        }
    }
    if rng.chance(50) {
        sql.push(
            "INSERT INTO \"On\" (\"_id\", \"_label\", \"_name\", \"above\", \"below\") SELECT (SELECT coalesce(max(\"_id\"), 0) + 1 FROM \"On\"), NULL, NULL, min(\"_id\"), max(\"_id\") FROM \"Thing\" HAVING count(*) > 1 AND NOT EXISTS (SELECT 1 FROM \"On\" WHERE \"above\" = (SELECT min(\"_id\") FROM \"Thing\") AND \"below\" = (SELECT max(\"_id\") FROM \"Thing\"))".into(),
        );
    }
    sql
}

/// A random step: a rule with some of its generators bound to names that may or may not be
/// there, or the k-th match.
fn request(rng: &mut Rng, rs: &RuleSet, names: &[String]) -> StepRequest {
    let r = &rs.rules[rng.below(rs.rules.len())];
    if rng.chance(20) {
        return StepRequest::Nth { rule: r.name.clone(), k: 1 + rng.below(3) };
    }
    let l = r.lhs();
    let mut bindings = Vec::new();
    for o in l.schema().obs() {
        for p in l.parts(o) {
            if let Some(g) = l.label(o, p) {
                if rng.chance(70) {
                    bindings.push((g.to_string(), names[rng.below(names.len())].clone()));
                }
            }
        }
    }
    StepRequest::Bindings(PlanStep { rule: r.name.clone(), bindings: Bindings(bindings), shown: Vec::new() })
}

/// A world at `target` holding `start`, with the perception rows written.
fn world(target: &str, l: &Loaded, sql: &[String]) -> World {
    let def = l.module.schema("W").unwrap();
    let mut w = World::init(target, "W", def.schema.clone()).unwrap();
    w.load(&l.module.instance("start").unwrap().cset).unwrap();
    let mut db: Box<dyn Backend> = connect(target, false).unwrap();
    for s in sql {
        db.exec(s, &[]).unwrap_or_else(|e| panic!("{s}: {e}"));
    }
    w
}

/// The outcome of a step on world `w` as text: what it did, or why it was refused.
fn outcome(r: &Result<catplan_db::Applied, catplan_db::DbError>, w: &World) -> String {
    match r {
        Ok(a) => format!("{} {:?} {:?}", a.step, a.step.bindings, a.diff),
        Err(e) => format!("refused: {}", e.to_string().replace(&w.name, "WORLD")),
    }
}

/// The log without its times.
fn log(w: &mut World) -> Vec<String> {
    w.log()
        .unwrap()
        .iter()
        .map(|e| format!("{} {:?} {} {} {}", e.kind, e.printed, e.deleted, e.added, e.changed))
        .collect()
}

/// Runs one random case on worlds `local` and `whole`; returns how many steps read locally.
fn case(seed: u64, local: &str, whole: &str) -> Result<usize, TestCaseError> {
    let mut rng = Rng(seed | 1);
    let text = format!("{SCHEMA}\n{}\n", instance(&mut rng));
    let l = load_text(&format!("local_read_{seed}"), &text);
    let rs = rules(&l);
    let sql = perception(&mut rng);
    let (mut a, mut b) = (world(local, &l, &sql), world(whole, &l, &sql));
    let x = a.state().unwrap().state;
    let x = &x;
    let mut names: Vec<String> = x.schema().obs().flat_map(|o| x.parts(o).filter_map(move |p| x.name(o, p))).collect();
    names.extend(["nosuch", "#Thing1", "b0", "i1", "pb"].map(String::from));
    let mut locally = 0;
    for _ in 0..8 {
        let req = request(&mut rng, &rs, &names);
        let (ra, rb) = (a.apply_with(&rs, &req, ReadMode::Local), b.apply_with(&rs, &req, ReadMode::Whole));
        prop_assert_eq!(outcome(&ra, &a), outcome(&rb, &b), "{:?}\n{}\n{:?}", req, text, sql);
        if let Ok(done) = &ra {
            locally += usize::from(matches!(done.read, ReadScope::Local(_)));
            names.extend(done.diff.added.iter().filter_map(|r| r.name.clone()));
        }
    }
    prop_assert_eq!(rows(&a.state().unwrap().state), rows(&b.state().unwrap().state), "{}", text);
    prop_assert_eq!(log(&mut a), log(&mut b));
    Ok(locally)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn a_local_step_equals_a_whole_world_step_on_sqlite(seed in any::<u64>()) {
        case(seed, &fresh_sqlite("local_a"), &fresh_sqlite("local_b"))?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]
    #[test]
    fn a_local_step_equals_a_whole_world_step_on_postgres(seed in any::<u64>()) {
        if let (Some(a), Some(b)) = (fresh_postgres("local_a"), fresh_postgres("local_b")) {
            case(seed, &a, &b)?;
        }
    }
}

/// A thing reached by the step that a box's label would name, while a row the step does not
/// reach carries that label already: the whole world withholds the name, so the step reads it
/// whole (and prints `from=Thing3`, not `from=pb`).
#[test]
fn a_name_taken_by_a_row_not_read_sends_the_step_to_the_whole_world() {
    let text = format!("{SCHEMA}\ninstance start : W {{\n  t0, t1 : Thing\n  t0.name = \"a\"\n  t1.name = \"b\"\n}}\n");
    let l = load_text("taken_elsewhere", &text);
    let rs = rules(&l);
    let sql = [
        "INSERT INTO \"Thing\" VALUES (3, NULL, NULL, 'x')",
        "INSERT INTO \"Thing\" VALUES (4, 'pb', NULL, 'y')",
        "INSERT INTO \"Box\" VALUES (1, 'pb', NULL, 3)",
        "INSERT INTO \"On\" VALUES (1, NULL, NULL, 1, 3)",
    ]
    .map(String::from);
    let (mut a, mut b) = (world(&fresh_sqlite("taken_a"), &l, &sql), world(&fresh_sqlite("taken_b"), &l, &sql));
    let st = PlanStep {
        rule: "move".into(),
        bindings: Bindings(vec![("x".into(), "t0".into()), ("to".into(), "t1".into())]),
        shown: Vec::new(),
    };
    let req = StepRequest::Bindings(st);
    let (ra, rb) =
        (a.apply_with(&rs, &req, ReadMode::Local).unwrap(), b.apply_with(&rs, &req, ReadMode::Whole).unwrap());
    assert_eq!(ra.step.to_string(), "move(x=t0, from=Thing3, to=t1)");
    assert_eq!(ra.step.to_string(), rb.step.to_string());
    assert!(matches!(&ra.read, ReadScope::Whole(why) if why.contains("Thing row 4")), "{:?}", ra.read);
}

/// A merge re-points every row that points at the element merged away, read or not by the
/// pattern: the items of the second box move to the first.
#[test]
fn a_merge_reads_every_row_pointing_at_what_it_merges() {
    let text = format!(
        "{SCHEMA}\ninstance start : W {{\n  t0 : Thing\n  t0.name = \"a\"\n  b0, b1 : Box {{ box_is = t0 }}\n  i0, i1 : Item {{ item_of = b1, weight = 1 }}\n}}\n"
    );
    let l = load_text("merge_reads", &text);
    let rs = rules(&l);
    let (mut a, mut b) = (world(&fresh_sqlite("merge_a"), &l, &[]), world(&fresh_sqlite("merge_b"), &l, &[]));
    let st = PlanStep {
        rule: "fuse".into(),
        bindings: Bindings(vec![("a".into(), "b0".into()), ("c".into(), "b1".into())]),
        shown: Vec::new(),
    };
    let req = StepRequest::Bindings(st);
    let ra = a.apply_with(&rs, &req, ReadMode::Local);
    let rb = b.apply_with(&rs, &req, ReadMode::Whole);
    assert_eq!(outcome(&ra, &a), outcome(&rb, &b));
    assert!(matches!(ra.as_ref().map(|d| &d.read), Ok(ReadScope::Local(_))), "{}", outcome(&ra, &a));
    assert_eq!(ra.unwrap().diff.changed.len(), 2, "both items re-pointed");
    assert_eq!(rows(&a.state().unwrap().state), rows(&b.state().unwrap().state));
}

/// The property is not vacuous: most committed steps of a fixed run read locally.
#[test]
fn most_steps_read_locally() {
    let (mut local, mut steps) = (0, 0);
    for seed in 1..40 {
        let n = case(seed, &fresh_sqlite("count_a"), &fresh_sqlite("count_b")).unwrap();
        local += n;
        steps += 1;
    }
    eprintln!("{local} local steps in {steps} cases");
    assert!(local >= steps, "{local} local steps in {steps} cases");
}

//! The world store on SQLite and (when configured) PostgreSQL: tables from a schema, load and
//! read back, a step as a transaction that writes only its difference, refusals that write
//! nothing, the log, and names that are SQL words or hold quotes.

use catplan_db::test_support::{fresh_sqlite, fresh_worlds};
use catplan_db::{DbError, StepRequest, World};
use catplan_lang::Loaded;
use catplan_plan::{Bindings, PlanStep};
use common::{load_text, rows, rules};
use std::path::Path;

mod common;

fn kitchen() -> Loaded {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/kitchen/kitchen.cat");
    catplan_lang::load(path.to_str().unwrap()).unwrap()
}

fn step(rule: &str, b: &[(&str, &str)]) -> PlanStep {
    PlanStep {
        rule: rule.into(),
        bindings: Bindings(b.iter().map(|(g, e)| (g.to_string(), e.to_string())).collect()),
        shown: Vec::new(),
    }
}

fn kitchen_world(target: &str, l: &Loaded) -> World {
    let def = l.module.schema("Kitchen").unwrap();
    let mut w = World::init(target, "Kitchen", def.schema.clone()).unwrap();
    w.load(&l.module.instance("start").unwrap().cset).unwrap();
    w
}

#[test]
fn load_reads_back_the_instance() {
    let l = kitchen();
    for target in fresh_worlds("load_reads_back") {
        let mut w = kitchen_world(&target, &l);
        let x = w.state().unwrap().state;
        assert_eq!(rows(&x), rows(&l.module.instance("start").unwrap().cset), "{target}");
        let report = w.check().unwrap();
        assert!(report.problems.is_empty(), "{target}: {:?}", report.problems);
        // Reopened: the stored schema is the file's.
        let w2 = World::open(&target).unwrap();
        assert!(w2.check_schema("Kitchen", &l.module.schema("Kitchen").unwrap().schema).is_ok());
    }
}

#[test]
fn a_step_writes_its_difference_and_a_gone_fact_is_named() {
    let l = kitchen();
    let rs = rules(&l);
    for target in fresh_worlds("step_difference") {
        let mut w = kitchen_world(&target, &l);
        let mv = step("move", &[("loaf", "bread"), ("from", "counter"), ("to", "stool")]);
        let done = w.apply(&rs, &StepRequest::Bindings(mv.clone())).unwrap();
        let names = |v: Vec<String>| v.join(",");
        assert_eq!(names(done.diff.deleted.iter().map(|r| r.name.clone()).collect()), "r", "{target}");
        assert_eq!(names(done.diff.added.iter().map(|r| r.name.clone().unwrap()).collect()), "r2#1", "{target}");
        assert!(done.diff.changed.is_empty(), "{target}: {:?}", done.diff.changed);
        let after = w.state().unwrap().state;
        assert!(rows(&after).contains(&"InOn r2#1: above=bread below=stool".to_string()), "{:?}", rows(&after));
        // The same step again: the fact it deletes is gone, and nothing is written.
        let err = w.apply(&rs, &StepRequest::Bindings(mv)).unwrap_err();
        assert!(matches!(err, DbError::NotApplicable { .. }), "{target}: {err}");
        assert!(err.to_string().contains("no InOn with above = bread, below = counter"), "{target}: {err}");
        assert_eq!(rows(&w.state().unwrap().state), rows(&after), "{target}");
        let log = w.log().unwrap();
        assert_eq!(log.len(), 2, "{target}");
        assert_eq!(log[1].step.as_ref().unwrap().bindings.get("r"), Some("r"), "{target}");
        // A bound element that is not there is named.
        let err = w.apply(&rs, &StepRequest::Bindings(step("move", &[("loaf", "toast")]))).unwrap_err();
        assert!(err.to_string().contains("no BreadLoaf named `toast`"), "{target}: {err}");
        // By match number: the loaf goes back.
        let back = w.apply(&rs, &StepRequest::Nth { rule: "move".into(), k: 1 }).unwrap();
        assert_eq!(back.step.bindings.get("from"), Some("stool"), "{target}");
        assert_eq!(back.diff.added[0].name.as_deref(), Some("r2#2"), "{target}: a fresh name after a reopen");
    }
}

#[test]
fn another_schema_is_refused() {
    let l = kitchen();
    let other =
        load_text("other", "schema Kitchen {\n  ob Thing\n  attrtype Name = String\n  attr name : Thing -> Name\n}\n");
    for target in fresh_worlds("other_schema") {
        let _ = kitchen_world(&target, &l);
        let w = World::open(&target).unwrap();
        let err = w.check_schema("Kitchen", &other.module.schema("Kitchen").unwrap().schema).unwrap_err();
        let text = err.to_string();
        assert!(matches!(err, DbError::SchemaMismatch { .. }), "{text}");
        assert!(text.contains("it lacks `ob BreadLoaf`"), "{text}");
        let again = World::init(&target, "Kitchen", l.module.schema("Kitchen").unwrap().schema.clone());
        assert!(again.err().unwrap().to_string().contains("already holds a catplan world"));
    }
}

const SQL_WORDS: &str = r#"
schema Weird {
  ob Select, Order, Group
  hom from : Order -> Select
  hom where : Group -> Order
  attrtype Text = String
  attrtype Count = Int
  attr table : Select -> Text
  attr limit : Order -> Count
}
instance start : Weird {
  s : Select { table = "it's \"quoted\"; DROP TABLE Select; --" }
  o : Order { from = s, limit = 3 }
  g : Group { where = o }
}
rule bump {
  keep { o : Order { limit = ?n } }
  set o.limit = ?n + 1
}
"#;

#[test]
fn sql_words_and_quotes_are_only_names() {
    let l = load_text("weird", SQL_WORDS);
    let rs = rules(&l);
    for target in fresh_worlds("sql_words") {
        let mut w = World::init(&target, "Weird", l.module.schema("Weird").unwrap().schema.clone()).unwrap();
        w.load(&l.module.instance("start").unwrap().cset).unwrap();
        let x = w.state().unwrap().state;
        assert_eq!(rows(&x), rows(&l.module.instance("start").unwrap().cset), "{target}");
        let done = w.apply(&rs, &StepRequest::Nth { rule: "bump".into(), k: 1 }).unwrap();
        assert_eq!(done.diff.changed.len(), 1, "{target}: {:?}", done.diff);
        assert_eq!(done.diff.changed[0].set[0].0, "limit");
        assert!(rows(&w.state().unwrap().state).iter().any(|r| r.contains("limit=4")), "{target}");
    }
}

#[test]
fn check_finds_a_row_pointing_nowhere() {
    let l = kitchen();
    let target = fresh_sqlite("check_dangling");
    let _ = kitchen_world(&target, &l);
    // A writer outside catplan, without foreign keys switched on, deletes a referenced row.
    let conn = rusqlite::Connection::open(&target).unwrap();
    conn.execute_batch("PRAGMA foreign_keys = OFF").unwrap();
    conn.execute("DELETE FROM \"Thing\" WHERE \"_label\" IS NULL AND \"name\" = 'stool'", []).unwrap();
    drop(conn);
    let mut w = World::open(&target).unwrap();
    let report = w.check().unwrap();
    assert!(report.problems.iter().any(|p| p.contains("`Stool`")), "{:?}", report.problems);
}

#[test]
fn an_added_fact_already_there_writes_nothing() {
    // `unique InOn(above, below)` is set semantics: adding the fact that holds merges into it.
    let k = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/kitchen/kitchen.cat");
    let text = format!(
        "import {:?}\nrule again {{\n  keep {{ loaf : BreadLoaf; on : Thing; r : InOn {{ above = loaf, below = on }} }}\n  add {{ r3 : InOn {{ above = loaf, below = on }} }}\n}}\n",
        k.display().to_string()
    );
    let l = load_text("again", &text);
    let rs = rules(&l);
    for target in fresh_worlds("set_semantics") {
        let mut w = kitchen_world(&target, &l);
        let before = rows(&w.state().unwrap().state);
        let done = w.apply(&rs, &StepRequest::Nth { rule: "again".into(), k: 1 }).unwrap();
        assert!(done.diff.is_empty(), "{target}: {:?}", done.diff);
        assert_eq!(rows(&w.state().unwrap().state), before, "{target}");
        assert_eq!(w.log().unwrap().len(), 2, "{target}: the step is logged all the same");
    }
}

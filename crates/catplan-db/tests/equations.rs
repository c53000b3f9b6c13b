//! A step that would break one of the schema's path equations is refused inside its
//! transaction (nothing written), whether it reads the rows it needs or the whole world; the
//! rows an equation reaches the step's rows from (a tag of a heavier item) are read too.

use catplan_db::test_support::fresh_worlds;
use catplan_db::{DbError, ReadMode, StepRequest, World};
use catplan_plan::{Bindings, PlanStep};
use common::{load_text, rows, rules};

mod common;

const TEXT: &str = r#"
schema E {
  ob Box, Item, Tag
  hom item_of : Item -> Box
  hom tag_of : Tag -> Item
  attrtype N = Int
  attr weight : Item -> N
  attr mark : Tag -> N
  eq Marked: Tag: tag_of.weight = mark      # a tag records its item's weight
}

instance start : E {
  b : Box
  i0 : Item { item_of = b, weight = 1 }
  i1 : Item { item_of = b, weight = 1 }
  g0, g1 : Tag { tag_of = i0, mark = 1 }
}

rule heavier : E {
  keep { i : Item { weight = ?w } }
  set  i.weight = ?w + 1
}
"#;

fn heavier(item: &str) -> StepRequest {
    StepRequest::Bindings(PlanStep {
        rule: "heavier".into(),
        bindings: Bindings(vec![("i".into(), item.into())]),
        shown: Vec::new(),
    })
}

#[test]
fn a_step_that_breaks_an_equation_is_refused() {
    let l = load_text("equations", TEXT);
    let rs = rules(&l);
    for mode in [ReadMode::Local, ReadMode::Whole] {
        for target in fresh_worlds(&format!("equations_{mode:?}")) {
            let mut w = World::init(&target, "E", l.module.schema("E").unwrap().schema.clone()).unwrap();
            w.load(&l.module.instance("start").unwrap().cset).unwrap();
            let before = rows(&w.state().unwrap().state);
            // i1 has no tag: it may get heavier.
            w.apply_with(&rs, &heavier("i1"), mode).unwrap();
            let after = rows(&w.state().unwrap().state);
            // i0's tags record its weight: the step would break `Marked` at g0 and g1 (two tags, so
            // `tag_of` names nothing and only the equation leads the read to them).
            let err = w.apply_with(&rs, &heavier("i0"), mode).unwrap_err();
            assert!(matches!(err, DbError::NotApplicable { .. }), "{target} {mode:?}: {err}");
            assert!(err.to_string().contains("Marked"), "{target} {mode:?}: {err}");
            assert_eq!(rows(&w.state().unwrap().state), after, "{target} {mode:?}: nothing written");
            assert_ne!(before, after);
            assert!(w.check().unwrap().problems.is_empty(), "{target} {mode:?}");
        }
    }
}

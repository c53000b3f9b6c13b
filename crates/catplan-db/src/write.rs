//! Writing a diff inside the step's transaction: inserts (codomains first), updates, then
//! deletes (domains first), so every foreign key holds after each statement; where the
//! morphisms form a cycle the keys are deferred to the commit instead.

use crate::backend::Backend;
use crate::ddl::insert_order;
use crate::diff::Diff;
use crate::error::DbError;
use crate::rows;
use catplan_core::Schema;

/// Writes the rows of `d`.
pub fn write_diff(db: &mut dyn Backend, world: &str, s: &Schema, d: &Diff) -> Result<(), DbError> {
    let order = insert_order(s);
    for &o in &order {
        let mine: Vec<&rows::NewRow> = d.added.iter().filter(|r| r.ob == o).collect();
        if !mine.is_empty() {
            rows::insert(db, s, o, &mine)?;
        }
    }
    for c in &d.changed {
        rows::update(db, world, s.ob_name(c.ob), c.id, &c.set)?;
    }
    for &o in order.iter().rev() {
        for r in d.deleted.iter().filter(|r| r.ob == o) {
            rows::delete(db, world, s.ob_name(o), r.id)?;
        }
    }
    Ok(())
}

//! Loading an instance into an empty world: every element a row (keys from 1 per table) with
//! its label and display name, in one transaction with an entry in the log.

use crate::backend::{Backend, Kind, SqlValue};
use crate::ddl::{quote, META};
use crate::diff::diff;
use crate::error::DbError;
use crate::log;
use crate::world::{Ctx, World};
use crate::write::write_diff;
use catplan_core::{CSet, DerivedRelations};

/// What a load wrote.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Loaded {
    /// Rows written per table, in the schema's order.
    pub rows: Vec<(String, usize)>,
    /// The log entry's number.
    pub seq: i64,
}

impl World {
    /// Loads `x` (over the world's schema) into the world, which must hold no elements yet.
    pub fn load(&mut self, x: &CSet) -> Result<Loaded, DbError> {
        x.validate().map_err(|e| DbError::Input(format!("{}: the instance is not a valid state: {e}", self.name)))?;
        self.write(|db, ctx| load_in(db, ctx, x))
    }

    /// [`World::load`] with the derived facts of `x` recomputed first (those `x` states
    /// are replaced, as the planner replaces them).
    pub fn load_derived(&mut self, x: &CSet, derived: &DerivedRelations) -> Result<Loaded, DbError> {
        self.load(&derived.close(x))
    }
}

fn load_in(db: &mut dyn Backend, ctx: &Ctx, x: &CSet) -> Result<Loaded, DbError> {
    let s = ctx.schema.clone();
    for o in s.obs() {
        let n = db.query(&format!("SELECT count(*) FROM {}", quote(s.ob_name(o))), &[], &[Kind::Int])?;
        let n = n.first().and_then(|r| r[0].as_int()).unwrap_or(0);
        if n > 0 {
            return Err(DbError::Input(format!(
                "{}: the world already holds elements ({n} in table `{}`); load into a new world (`catplan db init`)",
                ctx.name,
                s.ob_name(o)
            )));
        }
    }
    let empty = CSet::new(s.clone());
    let ids: Vec<Vec<i64>> = s.obs().map(|_| Vec::new()).collect();
    let d = diff(&empty, &ids, &vec![1; s.n_obs()], x)?;
    write_diff(db, ctx.name, &s, &d)?;
    let sql = format!("UPDATE {META} SET creations = {}", db.placeholder(1));
    db.exec(&sql, &[SqlValue::Int(i64::from(x.creations()))])?;
    let seq = log::append(db, &s, "load", None, &d)?;
    let rows = s.obs().map(|o| (s.ob_name(o).to_string(), x.n_parts(o) as usize)).collect();
    Ok(Loaded { rows, seq })
}

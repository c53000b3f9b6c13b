//! Reading a world's rows back into a C-set: parts in key order, each with its label or
//! display name, and the key of each part kept beside it so a step can write back what changed.
//! The whole world ([`read`]) or the rows a step fetched ([`to_snapshot`], see `local.rs`).

use crate::backend::{Backend, Kind, SqlValue};
use crate::ddl::{quote, ID, META};
use crate::error::DbError;
use crate::fetch::RowStore;
use crate::world::Ctx;
use catplan_core::{CSet, ObId, Part, Value};
use std::sync::Arc;

/// A world as read: the C-set, and the row key of every part.
#[derive(Clone, Debug)]
pub struct Snapshot {
    /// The state.
    pub state: CSet,
    /// `ids[ob][part]`: the row key (`_id`) of a part, increasing with the part.
    pub ids: Vec<Vec<i64>>,
    /// `next_ids[ob]`: the first key past every row of the table (where new rows start).
    pub next_ids: Vec<i64>,
    /// Whether the implied elements are already named as the whole world names them (a
    /// local read); otherwise the problem names them from this state.
    pub named: bool,
}

impl Snapshot {
    /// The part whose row key is `id`.
    pub fn part(&self, ob: ObId, id: i64) -> Option<Part> {
        self.ids[ob.idx()].binary_search(&id).ok().map(|p| p as Part)
    }
}

/// Reads the whole world (inside a transaction, the state as of its snapshot).
pub fn read(db: &mut dyn Backend, ctx: &Ctx) -> Result<Snapshot, DbError> {
    let s = ctx.schema.clone();
    let mut store = RowStore::new(&s);
    for o in s.obs() {
        store.all(db, &s, o)?;
    }
    let mut snap = to_snapshot(ctx, &store)?;
    set_creations(db, &mut snap.state)?;
    snap.next_ids = snap.ids.iter().map(|k| k.last().copied().unwrap_or(0) + 1).collect();
    Ok(snap)
}

/// The fetched rows as a C-set (which they must close: every key a row points at fetched).
pub fn to_snapshot(ctx: &Ctx, store: &RowStore) -> Result<Snapshot, DbError> {
    let s = ctx.schema.clone();
    let mut x = CSet::new(s.clone());
    for o in s.obs() {
        for (&id, row) in &store.rows[o.idx()] {
            let p = x.add_part(o);
            match (&row.label, &row.name) {
                (Some(l), _) => x.set_label(o, p, Some(Arc::from(l.as_str()))),
                (_, Some(n)) => x.set_name(o, p, n),
                _ => x.set_name(o, p, &format!("{}{id}", s.ob_name(o))),
            }
            for (k, &a) in s.attrs_of(o).iter().enumerate() {
                x.set_attr(p, a, value(&row.attrs[k]));
            }
        }
    }
    let ids: Vec<Vec<i64>> = store.rows.iter().map(|t| t.keys().copied().collect()).collect();
    for o in s.obs() {
        for (p, (&id, row)) in store.rows[o.idx()].iter().enumerate() {
            for (k, &h) in s.homs_out(o).iter().enumerate() {
                let c = s.hom(h).codom;
                let q = ids[c.idx()].binary_search(&row.homs[k]).map_err(|_| DbError::InvalidWorld {
                    world: ctx.name.to_string(),
                    why: format!(
                        "row {id} of table `{}` points along `{}` at {} row {}, which does not exist",
                        s.ob_name(o),
                        s.hom(h).name,
                        s.ob_name(c),
                        row.homs[k]
                    ),
                })?;
                x.set_subpart(p as Part, h, q as Part);
            }
        }
    }
    for t in s.attrtypes() {
        x.set_n_vars(t, 0);
    }
    Ok(Snapshot { state: x, ids, next_ids: Vec::new(), named: false })
}

/// The world's creation counter (which names what steps create), set on a state.
pub fn set_creations(db: &mut dyn Backend, x: &mut CSet) -> Result<(), DbError> {
    let creations = db.query(&format!("SELECT creations FROM {META}"), &[], &[Kind::Int])?;
    x.set_creations(creations.first().and_then(|r| r[0].as_int()).unwrap_or(0).max(0) as u32);
    Ok(())
}

/// The first free key of every table, as the database has them (one statement, an indexed
/// `max` per table).
pub fn next_ids(db: &mut dyn Backend, ctx: &Ctx) -> Result<Vec<i64>, DbError> {
    let s = ctx.schema;
    let cols: Vec<String> =
        s.obs().map(|o| format!("(SELECT coalesce(max({}), 0) + 1 FROM {})", quote(ID), quote(s.ob_name(o)))).collect();
    let r = db.query(&format!("SELECT {}", cols.join(", ")), &[], &vec![Kind::Int; s.n_obs()])?;
    Ok(s.obs().map(|o| r.first().and_then(|r| r[o.idx()].as_int()).unwrap_or(1)).collect())
}

/// A column value as an attribute value.
fn value(v: &SqlValue) -> Value {
    match v {
        SqlValue::Int(i) => Value::Int(*i),
        SqlValue::Float(f) => Value::Float(*f),
        SqlValue::Text(t) => Value::str(t),
        SqlValue::Bool(b) => Value::Bool(*b),
        SqlValue::Null => Value::Var(0),
    }
}

/// An attribute value as a column value (attribute variables cannot be stored).
pub(crate) fn sql_value(v: &Value) -> Option<SqlValue> {
    Some(match v {
        Value::Int(i) => SqlValue::Int(*i),
        Value::Float(f) => SqlValue::Float(*f),
        Value::Str(s) => SqlValue::Text(s.to_string()),
        Value::Bool(b) => SqlValue::Bool(*b),
        Value::Var(_) => return None,
    })
}

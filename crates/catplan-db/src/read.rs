//! Reading a world's rows back into a C-set: parts in key order, each with its label or
//! display name, and the key of each part kept beside it so a step can write back what changed.

use crate::backend::{Backend, Kind, SqlValue};
use crate::ddl::{kind_of, quote, ID, LABEL, META, NAME};
use crate::error::DbError;
use crate::world::Ctx;
use catplan_core::{CSet, ObId, Part, Schema, Value};
use std::sync::Arc;

/// A world as read: the C-set, and the row key of every part.
#[derive(Clone, Debug)]
pub struct Snapshot {
    /// The state.
    pub state: CSet,
    /// `ids[ob][part]`: the row key (`_id`) of a part, increasing with the part.
    pub ids: Vec<Vec<i64>>,
}

impl Snapshot {
    /// The part whose row key is `id`.
    pub fn part(&self, ob: ObId, id: i64) -> Option<Part> {
        self.ids[ob.idx()].binary_search(&id).ok().map(|p| p as Part)
    }
}

/// The `SELECT` of one object table: key, label, name, morphisms, attributes.
pub(crate) fn select_sql(s: &Schema, o: ObId) -> (String, Vec<Kind>) {
    let mut cols = vec![quote(ID), quote(LABEL), quote(NAME)];
    let mut kinds = vec![Kind::Int, Kind::Text, Kind::Text];
    for &h in s.homs_out(o) {
        cols.push(quote(&s.hom(h).name));
        kinds.push(Kind::Int);
    }
    for &a in s.attrs_of(o) {
        cols.push(quote(&s.attr(a).name));
        kinds.push(kind_of(s.attrtype(s.attr_codom(a)).ty));
    }
    (format!("SELECT {} FROM {} ORDER BY {}", cols.join(", "), quote(s.ob_name(o)), quote(ID)), kinds)
}

/// Reads the whole world (inside a transaction, the state as of its snapshot).
pub fn read(db: &mut dyn Backend, ctx: &Ctx) -> Result<Snapshot, DbError> {
    let s = ctx.schema.clone();
    let mut x = CSet::new(s.clone());
    let mut ids: Vec<Vec<i64>> = vec![Vec::new(); s.n_obs()];
    let mut targets: Vec<(ObId, Vec<Vec<i64>>)> = Vec::new();
    for o in s.obs() {
        let (sql, kinds) = select_sql(&s, o);
        let rows = db.query(&sql, &[], &kinds)?;
        let homs = s.homs_out(o).len();
        let mut keys = Vec::with_capacity(rows.len());
        for row in &rows {
            let id = row[0].as_int().unwrap_or_default();
            let p = x.add_part(o);
            match (&row[1], &row[2]) {
                (SqlValue::Text(l), _) => x.set_label(o, p, Some(Arc::from(l.as_str()))),
                (_, SqlValue::Text(n)) => x.set_name(o, p, n),
                _ => x.set_name(o, p, &format!("{}{id}", s.ob_name(o))),
            }
            for (k, &a) in s.attrs_of(o).iter().enumerate() {
                x.set_attr(p, a, value(&row[3 + homs + k]));
            }
            ids[o.idx()].push(id);
            keys.push(row[3..3 + homs].iter().map(|v| v.as_int().unwrap_or(-1)).collect());
        }
        targets.push((o, keys));
    }
    let snap_ids = ids;
    for (o, keys) in targets {
        for (p, row) in keys.iter().enumerate() {
            for (k, &h) in s.homs_out(o).iter().enumerate() {
                let c = s.hom(h).codom;
                let q = snap_ids[c.idx()].binary_search(&row[k]).map_err(|_| DbError::InvalidWorld {
                    world: ctx.name.to_string(),
                    why: format!(
                        "row {} of table `{}` points along `{}` at {} row {}, which does not exist",
                        snap_ids[o.idx()][p],
                        s.ob_name(o),
                        s.hom(h).name,
                        s.ob_name(c),
                        row[k]
                    ),
                })?;
                x.set_subpart(p as Part, h, q as Part);
            }
        }
    }
    for t in s.attrtypes() {
        x.set_n_vars(t, 0);
    }
    let creations = db.query(&format!("SELECT creations FROM {META}"), &[], &[Kind::Int])?;
    x.set_creations(creations.first().and_then(|r| r[0].as_int()).unwrap_or(0).max(0) as u32);
    Ok(Snapshot { state: x, ids: snap_ids })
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

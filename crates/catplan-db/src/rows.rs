//! Writing rows: inserts in batches (codomains first, so keys are valid at each statement),
//! updates and deletes by key, each checked to touch exactly the row it names.

use crate::backend::{Backend, SqlValue};
use crate::ddl::{quote, ID, LABEL, NAME};
use crate::error::DbError;
use catplan_core::{ObId, Schema};

/// A row to insert.
#[derive(Clone, Debug, PartialEq)]
pub struct NewRow {
    /// Its table.
    pub ob: ObId,
    /// Its key.
    pub id: i64,
    /// Its label, if it has one.
    pub label: Option<String>,
    /// Its display name, if it has one.
    pub name: Option<String>,
    /// The keys its morphisms point at, in the schema's order.
    pub homs: Vec<i64>,
    /// Its attribute values, in the schema's order.
    pub attrs: Vec<SqlValue>,
}

/// The most parameters one statement binds (SQLite's default limit is 32,766).
const MAX_PARAMS: usize = 30_000;

/// The column names of a table, key first.
fn columns(s: &Schema, o: ObId) -> Vec<String> {
    let mut cols = vec![quote(ID), quote(LABEL), quote(NAME)];
    cols.extend(s.homs_out(o).iter().map(|&h| quote(&s.hom(h).name)));
    cols.extend(s.attrs_of(o).iter().map(|&a| quote(&s.attr(a).name)));
    cols
}

fn text(v: &Option<String>) -> SqlValue {
    v.as_ref().map_or(SqlValue::Null, |s| SqlValue::Text(s.clone()))
}

/// Inserts rows of one table, as few statements as the parameter limit allows.
pub fn insert(db: &mut dyn Backend, s: &Schema, o: ObId, rows: &[&NewRow]) -> Result<(), DbError> {
    let cols = columns(s, o);
    let per_row = cols.len();
    let chunk = (MAX_PARAMS / per_row).clamp(1, 500);
    for part in rows.chunks(chunk) {
        let mut values = Vec::with_capacity(part.len() * per_row);
        let mut tuples = Vec::with_capacity(part.len());
        for r in part {
            let start = values.len();
            values.push(SqlValue::Int(r.id));
            values.push(text(&r.label));
            values.push(text(&r.name));
            values.extend(r.homs.iter().map(|&k| SqlValue::Int(k)));
            values.extend(r.attrs.iter().cloned());
            let ph: Vec<String> = (start + 1..=values.len()).map(|i| db.placeholder(i)).collect();
            tuples.push(format!("({})", ph.join(", ")));
        }
        let sql = format!("INSERT INTO {} ({}) VALUES {}", quote(s.ob_name(o)), cols.join(", "), tuples.join(", "));
        db.exec(&sql, &values)?;
    }
    Ok(())
}

/// Sets columns of the row with key `id`; fails if that row is gone.
pub fn update(
    db: &mut dyn Backend,
    world: &str,
    table: &str,
    id: i64,
    set: &[(String, SqlValue)],
) -> Result<(), DbError> {
    if set.is_empty() {
        return Ok(());
    }
    let assigns: Vec<String> =
        set.iter().enumerate().map(|(i, (c, _))| format!("{} = {}", quote(c), db.placeholder(i + 1))).collect();
    let sql = format!(
        "UPDATE {} SET {} WHERE {} = {}",
        quote(table),
        assigns.join(", "),
        quote(ID),
        db.placeholder(set.len() + 1)
    );
    let mut values: Vec<SqlValue> = set.iter().map(|(_, v)| v.clone()).collect();
    values.push(SqlValue::Int(id));
    one_row(db.exec(&sql, &values)?, world, table, id)
}

/// Deletes the row with key `id`; fails if it is gone.
pub fn delete(db: &mut dyn Backend, world: &str, table: &str, id: i64) -> Result<(), DbError> {
    let sql = format!("DELETE FROM {} WHERE {} = {}", quote(table), quote(ID), db.placeholder(1));
    one_row(db.exec(&sql, &[SqlValue::Int(id)])?, world, table, id)
}

fn one_row(n: u64, world: &str, table: &str, id: i64) -> Result<(), DbError> {
    if n == 1 {
        Ok(())
    } else {
        Err(DbError::Sql {
            world: world.to_string(),
            message: format!(
                "row {id} of table `{table}` changed under the step (another writer); nothing was written"
            ),
            retry: true,
        })
    }
}

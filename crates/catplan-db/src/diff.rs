//! What a step changed, as rows: the state before (read from the world) and after (the core's
//! rewrite) are matched by element name — a label or the name the core gave, unique per
//! type and kept by every rewrite — so kept elements keep their keys and only the rows that
//! differ are written.

use crate::backend::SqlValue;
use crate::error::DbError;
use crate::read::sql_value;
use crate::rows::NewRow;
use catplan_core::{CSet, ObId, Part};
use std::collections::HashMap;

/// A row to delete.
#[derive(Clone, Debug, PartialEq)]
pub struct Deleted {
    /// Its table.
    pub ob: ObId,
    /// Its key.
    pub id: i64,
    /// The element's name.
    pub name: String,
}

/// A kept row whose columns change.
#[derive(Clone, Debug, PartialEq)]
pub struct Changed {
    /// Its table.
    pub ob: ObId,
    /// Its key.
    pub id: i64,
    /// The element's name (after the step).
    pub name: String,
    /// The columns and their new values.
    pub set: Vec<(String, SqlValue)>,
}

/// The rows a step deletes, inserts and changes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Diff {
    /// Rows deleted.
    pub deleted: Vec<Deleted>,
    /// Rows inserted.
    pub added: Vec<NewRow>,
    /// Rows changed.
    pub changed: Vec<Changed>,
}

impl Diff {
    /// Whether the step changed nothing.
    pub fn is_empty(&self) -> bool {
        self.deleted.is_empty() && self.added.is_empty() && self.changed.is_empty()
    }
}

/// The rows that turn `before` (whose part `p` of `ob` has key `ids[ob][p]`) into `after`.
pub fn diff(before: &CSet, ids: &[Vec<i64>], after: &CSet) -> Result<Diff, DbError> {
    let s = before.schema().clone();
    let mut out = Diff::default();
    let mut new_ids: Vec<Vec<i64>> = Vec::with_capacity(s.n_obs());
    let mut kept_of: Vec<Vec<Option<Part>>> = Vec::with_capacity(s.n_obs());
    for o in s.obs() {
        let by_name: HashMap<String, Part> =
            before.parts(o).filter_map(|p| before.name(o, p).map(|n| (n, p))).collect();
        let mut next = ids[o.idx()].last().copied().unwrap_or(0) + 1;
        let mut used = vec![false; before.n_parts(o) as usize];
        let (mut keys, mut kept) = (Vec::new(), Vec::new());
        for p in after.parts(o) {
            let old = after.name(o, p).and_then(|n| by_name.get(&n).copied()).filter(|&q| !used[q as usize]);
            if let Some(q) = old {
                used[q as usize] = true;
                keys.push(ids[o.idx()][q as usize]);
            } else {
                keys.push(next);
                next += 1;
            }
            kept.push(old);
        }
        for q in before.parts(o).filter(|&q| !used[q as usize]) {
            let name = before.name(o, q).unwrap_or_default();
            out.deleted.push(Deleted { ob: o, id: ids[o.idx()][q as usize], name });
        }
        new_ids.push(keys);
        kept_of.push(kept);
    }
    for o in s.obs() {
        for p in after.parts(o) {
            let row = row_of(after, &new_ids, o, p)?;
            match kept_of[o.idx()][p as usize] {
                None => out.added.push(row),
                Some(q) => {
                    let was = row_of(before, ids, o, q)?;
                    let set = changes(after, o, &was, &row);
                    if !set.is_empty() {
                        let name = row.name.clone().unwrap_or_default();
                        out.changed.push(Changed { ob: o, id: row.id, name, set });
                    }
                }
            }
        }
    }
    Ok(out)
}

/// The row of part `p` of `ob` in `x`, keys taken from `ids`.
fn row_of(x: &CSet, ids: &[Vec<i64>], o: ObId, p: Part) -> Result<NewRow, DbError> {
    let s = x.schema();
    let name = x.name(o, p);
    let homs = s.homs_out(o).iter().map(|&h| ids[s.hom(h).codom.idx()][x.subpart(p, h) as usize]).collect();
    let attrs = s
        .attrs_of(o)
        .iter()
        .map(|&a| {
            sql_value(x.attr(p, a)).ok_or_else(|| {
                DbError::Input(format!(
                    "{} `{}`: attribute `{}` has no value (a variable), which a column cannot hold",
                    s.ob_name(o),
                    name.clone().unwrap_or_else(|| format!("#{}", p + 1)),
                    s.attr(a).name
                ))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(NewRow { ob: o, id: ids[o.idx()][p as usize], label: x.label(o, p).map(str::to_string), name, homs, attrs })
}

/// The columns in which a kept row differs.
fn changes(x: &CSet, o: ObId, was: &NewRow, now: &NewRow) -> Vec<(String, SqlValue)> {
    let s = x.schema();
    // Labels and names are not rewritten: a kept element keeps them (the planner's naming of
    // implied elements, `counter` for `counter.counter_is`, is made afresh on every read).
    let mut set = Vec::new();
    for (k, &h) in s.homs_out(o).iter().enumerate() {
        if was.homs[k] != now.homs[k] {
            set.push((s.hom(h).name.clone(), SqlValue::Int(now.homs[k])));
        }
    }
    for (k, &a) in s.attrs_of(o).iter().enumerate() {
        if was.attrs[k] != now.attrs[k] {
            set.push((s.attr(a).name.clone(), now.attrs[k].clone()));
        }
    }
    set
}

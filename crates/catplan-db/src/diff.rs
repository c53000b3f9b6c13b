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

/// The rows that turn `before` (whose part `p` of `ob` has key `ids[ob][p]`) into `after`;
/// new rows of `ob` get keys from `next[ob]` on.
pub fn diff(before: &CSet, ids: &[Vec<i64>], next: &[i64], after: &CSet) -> Result<Diff, DbError> {
    diff_with(before, ids, next, after, &[])
}

/// [`diff`], the facts of the types in `by_legs` (derived relations, recomputed by every step
/// and named by nothing) paired by the rows their legs point at instead of by name; nothing
/// may point at them.
pub fn diff_with(
    before: &CSet,
    ids: &[Vec<i64>],
    next: &[i64],
    after: &CSet,
    by_legs: &[ObId],
) -> Result<Diff, DbError> {
    let s = before.schema().clone();
    let mut out = Diff::default();
    let mut new_ids: Vec<Vec<i64>> = vec![Vec::new(); s.n_obs()];
    let mut kept_of: Vec<Vec<Option<Part>>> = vec![Vec::new(); s.n_obs()];
    for o in s.obs().filter(|o| !by_legs.contains(o)).chain(by_legs.iter().copied()) {
        let kept = if by_legs.contains(&o) {
            pair_by_legs(before, ids, after, &new_ids, o)
        } else {
            pair_parts(before, after, o)
        };
        let mut next = next[o.idx()];
        let mut used = vec![false; before.n_parts(o) as usize];
        let keys = kept
            .iter()
            .map(|k| match k {
                Some(q) => {
                    used[*q as usize] = true;
                    ids[o.idx()][*q as usize]
                }
                None => {
                    next += 1;
                    next - 1
                }
            })
            .collect();
        for q in before.parts(o).filter(|&q| !used[q as usize]) {
            let name = before.name(o, q).unwrap_or_default();
            out.deleted.push(Deleted { ob: o, id: ids[o.idx()][q as usize], name });
        }
        new_ids[o.idx()] = keys;
        kept_of[o.idx()] = kept;
    }
    for o in s.obs() {
        for p in after.parts(o) {
            match kept_of[o.idx()][p as usize] {
                None => out.added.push(row_of(after, &new_ids, o, p)?),
                Some(q) => {
                    let set = changes(before, ids, q, after, &new_ids, p, o)?;
                    if !set.is_empty() {
                        let name = after.name(o, p).unwrap_or_default();
                        out.changed.push(Changed { ob: o, id: new_ids[o.idx()][p as usize], name, set });
                    }
                }
            }
        }
    }
    Ok(out)
}

/// For each part of `ob` in `after`, the part of `before` that is the same element (same
/// label or name), if any. A part that kept its id is found without a lookup.
fn pair_parts(before: &CSet, after: &CSet, o: ObId) -> Vec<Option<Part>> {
    let same_at = |p: Part| {
        p < before.n_parts(o)
            && match (before.label(o, p), after.label(o, p)) {
                (Some(a), Some(b)) => a == b,
                (None, None) => before.name(o, p).is_some_and(|n| after.name(o, p).as_deref() == Some(n.as_str())),
                _ => false,
            }
    };
    let mut by_name: Option<HashMap<String, Part>> = None;
    let mut taken = vec![false; before.n_parts(o) as usize];
    let mut out = Vec::with_capacity(after.n_parts(o) as usize);
    for p in after.parts(o) {
        let found = if same_at(p) {
            Some(p)
        } else {
            let map = by_name
                .get_or_insert_with(|| before.parts(o).filter_map(|q| before.name(o, q).map(|n| (n, q))).collect());
            after.name(o, p).and_then(|n| map.get(&n).copied())
        };
        let found = found.filter(|&q| !taken[q as usize]);
        if let Some(q) = found {
            taken[q as usize] = true;
        }
        out.push(found);
    }
    out
}

/// For each fact of `ob` in `after`, the fact of `before` whose legs point at the same rows
/// (`before`'s keys `ids`, `after`'s `new_ids`), if any.
fn pair_by_legs(before: &CSet, ids: &[Vec<i64>], after: &CSet, new_ids: &[Vec<i64>], o: ObId) -> Vec<Option<Part>> {
    let s = before.schema();
    let keys = |x: &CSet, ids: &[Vec<i64>], p: Part| -> Vec<i64> {
        s.homs_out(o).iter().map(|&h| ids[s.hom(h).codom.idx()][x.subpart(p, h) as usize]).collect()
    };
    let mut old: HashMap<Vec<i64>, Vec<Part>> = HashMap::new();
    for q in before.parts(o).rev() {
        old.entry(keys(before, ids, q)).or_default().push(q);
    }
    after.parts(o).map(|p| old.get_mut(&keys(after, new_ids, p)).and_then(Vec::pop)).collect()
}

/// The row of part `p` of `ob` in `x`, keys taken from `ids`.
fn row_of(x: &CSet, ids: &[Vec<i64>], o: ObId, p: Part) -> Result<NewRow, DbError> {
    let s = x.schema();
    let name = x.name(o, p);
    let homs = s.homs_out(o).iter().map(|&h| ids[s.hom(h).codom.idx()][x.subpart(p, h) as usize]).collect();
    let attrs = s.attrs_of(o).iter().map(|&a| column(x, o, p, a)).collect::<Result<Vec<_>, _>>()?;
    Ok(NewRow { ob: o, id: ids[o.idx()][p as usize], label: x.label(o, p).map(str::to_string), name, homs, attrs })
}

/// The columns in which a kept row differs: part `q` of `before` against part `p` of `after`.
fn changes(
    before: &CSet,
    ids: &[Vec<i64>],
    q: Part,
    after: &CSet,
    new_ids: &[Vec<i64>],
    p: Part,
    o: ObId,
) -> Result<Vec<(String, SqlValue)>, DbError> {
    // Labels and names are not rewritten: a kept element keeps them (the planner's naming of
    // implied elements, `counter` for `counter.counter_is`, is made afresh on every read).
    let s = before.schema();
    let mut set = Vec::new();
    for &h in s.homs_out(o) {
        let c = s.hom(h).codom.idx();
        let (was, now) = (ids[c][before.subpart(q, h) as usize], new_ids[c][after.subpart(p, h) as usize]);
        if was != now {
            set.push((s.hom(h).name.clone(), SqlValue::Int(now)));
        }
    }
    for &a in s.attrs_of(o) {
        if before.attr(q, a) != after.attr(p, a) {
            let v = column(after, o, p, a)?;
            set.push((s.attr(a).name.clone(), v));
        }
    }
    Ok(set)
}

/// The column value of attribute `a` of part `p` (an attribute variable cannot be stored).
fn column(x: &CSet, o: ObId, p: Part, a: catplan_core::AttrId) -> Result<SqlValue, DbError> {
    let s = x.schema();
    sql_value(x.attr(p, a)).ok_or_else(|| {
        DbError::Input(format!(
            "{} `{}`: attribute `{}` has no value (a variable), which a column cannot hold",
            s.ob_name(o),
            x.name(o, p).unwrap_or_else(|| format!("#{}", p + 1)),
            s.attr(a).name
        ))
    })
}

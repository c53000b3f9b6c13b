//! Rows fetched by indexed queries and kept by key: a whole table, the rows with given keys,
//! the rows whose foreign key points at given rows (a morphism's preimages), the rows with a
//! label or name. Each row is fetched once; what was asked is remembered, so asking again
//! costs no query.

use crate::backend::{Backend, Kind, SqlValue};
use crate::ddl::{kind_of, quote, ID, LABEL, NAME};
use crate::error::DbError;
use catplan_core::{HomId, ObId, Schema};
use std::collections::{BTreeMap, HashSet};

/// One row of an object table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The `_label` column.
    pub label: Option<String>,
    /// The `_name` column.
    pub name: Option<String>,
    /// The keys its morphisms point at, in the schema's order.
    pub homs: Vec<i64>,
    /// Its attribute columns, in the schema's order.
    pub attrs: Vec<SqlValue>,
}

/// The most keys one `IN (...)` list binds.
const CHUNK: usize = 500;

/// The rows fetched so far, per table in key order.
pub struct RowStore {
    /// `rows[ob]`: the fetched rows of a table by key.
    pub rows: Vec<BTreeMap<i64, Row>>,
    whole: Vec<bool>,
    asked: HashSet<(HomId, i64)>,
}

impl RowStore {
    /// No rows yet.
    pub fn new(s: &Schema) -> RowStore {
        RowStore { rows: vec![BTreeMap::new(); s.n_obs()], whole: vec![false; s.n_obs()], asked: HashSet::new() }
    }

    /// How many rows were fetched.
    pub fn len(&self) -> usize {
        self.rows.iter().map(BTreeMap::len).sum()
    }

    /// Whether no row was fetched.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every row of table `o`; returns their keys.
    pub fn all(&mut self, db: &mut dyn Backend, s: &Schema, o: ObId) -> Result<Vec<i64>, DbError> {
        if !self.whole[o.idx()] {
            let (sql, kinds) = select_sql(s, o);
            let rows = db.query(&format!("{sql} ORDER BY {}", quote(ID)), &[], &kinds)?;
            self.keep(s, o, &rows);
            self.whole[o.idx()] = true;
        }
        Ok(self.rows[o.idx()].keys().copied().collect())
    }

    /// Fetches the rows of `o` with these keys that are not fetched yet.
    pub fn by_key(&mut self, db: &mut dyn Backend, s: &Schema, o: ObId, keys: &[i64]) -> Result<(), DbError> {
        if self.whole[o.idx()] {
            return Ok(());
        }
        let missing: Vec<i64> = keys.iter().copied().filter(|k| !self.rows[o.idx()].contains_key(k)).collect();
        self.fetch_in(db, s, o, ID, &missing).map(|_| ())
    }

    /// The keys of the rows of `h`'s domain that point along `h` at one of `targets`.
    pub fn preimages(
        &mut self,
        db: &mut dyn Backend,
        s: &Schema,
        h: HomId,
        targets: &[i64],
    ) -> Result<Vec<i64>, DbError> {
        let d = s.hom(h).dom;
        let new: Vec<i64> = targets.iter().copied().filter(|&t| !self.asked.contains(&(h, t))).collect();
        if !self.whole[d.idx()] && !new.is_empty() {
            self.fetch_in(db, s, d, &s.hom(h).name, &new)?;
        }
        self.asked.extend(new.iter().map(|&t| (h, t)));
        let k = s.homs_out(d).iter().position(|&g| g == h).unwrap_or(0);
        let wanted: HashSet<i64> = targets.iter().copied().collect();
        Ok(self.rows[d.idx()].iter().filter(|(_, r)| wanted.contains(&r.homs[k])).map(|(&id, _)| id).collect())
    }

    /// The rows (table, key) whose text column (`_label` or `_name`) is one of `values`, over
    /// the given tables and columns, in one statement per chunk of values (nothing fetched).
    pub fn keys_with_text(
        db: &mut dyn Backend,
        s: &Schema,
        where_: &[(ObId, &str)],
        values: &[String],
    ) -> Result<Vec<(ObId, i64)>, DbError> {
        let mut out = Vec::new();
        for part in values.chunks(CHUNK) {
            let ph: Vec<String> = (1..=part.len()).map(|i| db.placeholder(i)).collect();
            let branches: Vec<String> = where_
                .iter()
                .map(|(o, col)| {
                    let (t, c) = (quote(s.ob_name(*o)), quote(col));
                    format!(
                        "SELECT CAST({} AS BIGINT), {} FROM {t} WHERE {c} IN ({})",
                        o.idx(),
                        quote(ID),
                        ph.join(", ")
                    )
                })
                .collect();
            let params: Vec<SqlValue> = part.iter().map(|v| SqlValue::Text(v.clone())).collect();
            for r in db.query(&branches.join(" UNION ALL "), &params, &[Kind::Int, Kind::Int])? {
                let (t, k) = (r[0].as_int().unwrap_or_default(), r[1].as_int().unwrap_or_default());
                out.extend(s.obs().find(|o| o.idx() as i64 == t).map(|o| (o, k)));
            }
        }
        Ok(out)
    }

    /// Fetches the rows of `o` whose integer column `column` is one of `values`.
    fn fetch_in(
        &mut self,
        db: &mut dyn Backend,
        s: &Schema,
        o: ObId,
        column: &str,
        values: &[i64],
    ) -> Result<(), DbError> {
        let (sql, kinds) = select_sql(s, o);
        for part in values.chunks(CHUNK) {
            let ph: Vec<String> = (1..=part.len()).map(|i| db.placeholder(i)).collect();
            let sql = format!("{sql} WHERE {} IN ({})", quote(column), ph.join(", "));
            let params: Vec<SqlValue> = part.iter().map(|&v| SqlValue::Int(v)).collect();
            let rows = db.query(&sql, &params, &kinds)?;
            self.keep(s, o, &rows);
        }
        Ok(())
    }

    /// Keeps rows as read by [`select_sql`]; returns their keys.
    fn keep(&mut self, s: &Schema, o: ObId, rows: &[Vec<SqlValue>]) -> Vec<i64> {
        let homs = s.homs_out(o).len();
        let text = |v: &SqlValue| v.as_text().map(str::to_string);
        let mut keys = Vec::with_capacity(rows.len());
        for r in rows {
            let id = r[0].as_int().unwrap_or_default();
            let row = Row {
                label: text(&r[1]),
                name: text(&r[2]),
                homs: r[3..3 + homs].iter().map(|v| v.as_int().unwrap_or(-1)).collect(),
                attrs: r[3 + homs..].to_vec(),
            };
            self.rows[o.idx()].insert(id, row);
            keys.push(id);
        }
        keys
    }
}

/// The `SELECT` of one object table (no `WHERE`, no order): key, label, name, morphisms,
/// attributes, and the kinds they are read as.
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
    (format!("SELECT {} FROM {}", cols.join(", "), quote(s.ob_name(o))), kinds)
}

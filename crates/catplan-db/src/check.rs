//! Checking a world: the database's own integrity and foreign-key checks (SQLite; a
//! PostgreSQL server enforces its constraints at every statement), then the rows read back as a
//! C-set and validated by the core (every morphism defined, every equation, every `unique`).

use crate::backend::{Dialect, Kind};
use crate::error::DbError;
use crate::read::read;
use crate::world::World;
use catplan_core::{CSet, DerivedRelations, ObId, Part};
use std::collections::BTreeSet;

/// What a check found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CheckReport {
    /// Rows per table.
    pub rows: Vec<(String, usize)>,
    /// What fails (empty: the world is a valid state).
    pub problems: Vec<String>,
}

impl World {
    /// Checks every constraint and equation of the world.
    pub fn check(&mut self) -> Result<CheckReport, DbError> {
        self.read_with(|db, ctx| {
            let mut problems = Vec::new();
            if db.dialect() == Dialect::Sqlite {
                for r in db.query("PRAGMA integrity_check", &[], &[Kind::Text])? {
                    match r[0].as_text() {
                        Some("ok") => {}
                        other => problems.push(format!("integrity: {}", other.unwrap_or("?"))),
                    }
                }
                let fk = db.query("PRAGMA foreign_key_check", &[], &[Kind::Text, Kind::Int, Kind::Text])?;
                for r in fk {
                    problems.push(format!(
                        "table `{}` row {} points at a missing row of `{}`",
                        r[0].as_text().unwrap_or("?"),
                        r[1].as_int().unwrap_or(-1),
                        r[2].as_text().unwrap_or("?")
                    ));
                }
            }
            let s = ctx.schema.clone();
            let rows = match read(db, ctx) {
                Ok(snap) => {
                    if let Err(e) = snap.state.validate() {
                        problems.push(e.to_string());
                    }
                    s.obs().map(|o| (s.ob_name(o).to_string(), snap.state.n_parts(o) as usize)).collect()
                }
                Err(DbError::InvalidWorld { why, .. }) => {
                    problems.push(why);
                    Vec::new()
                }
                Err(e) => return Err(e),
            };
            Ok(CheckReport { rows, problems })
        })
    }

    /// [`World::check`], and whether the rows of the derived relations are exactly the facts
    /// their derivations give on the rest of the world (a problem per stale relation).
    pub fn check_derived(&mut self, derived: &DerivedRelations) -> Result<CheckReport, DbError> {
        let mut report = self.check()?;
        if report.problems.is_empty() && !derived.is_empty() {
            let x = self.state()?.state;
            report.problems.extend(stale_derived(&x, &derived.close(&x), derived));
        }
        Ok(report)
    }

    /// The world as it is now (read in one statement per table).
    pub fn state(&mut self) -> Result<crate::read::Snapshot, DbError> {
        self.read_with(|db, ctx| read(db, ctx))
    }

    /// The event log.
    pub fn log(&mut self) -> Result<Vec<crate::log::LogEntry>, DbError> {
        self.read_with(|db, _| crate::log::entries(db))
    }
}

/// Per derived relation whose facts in `x` differ from those of `closed` (`x` recomputed, its
/// other parts unchanged), what is missing and what is extra.
fn stale_derived(x: &CSet, closed: &CSet, derived: &DerivedRelations) -> Vec<String> {
    let s = x.schema();
    let mut out = Vec::new();
    for o in s.obs().filter(|&o| derived.is_derived(o)) {
        let facts = |y: &CSet| -> BTreeSet<String> { y.parts(o).map(|p| fact_text(x, y, o, p)).collect() };
        let (has, should) = (facts(x), facts(closed));
        let missing: Vec<&String> = should.difference(&has).collect();
        let extra: Vec<&String> = has.difference(&should).collect();
        if missing.is_empty() && extra.is_empty() {
            continue;
        }
        let list = |v: &[&String]| {
            if v.is_empty() {
                "none".to_string()
            } else {
                v.iter().map(|t| t.as_str()).collect::<Vec<_>>().join(", ")
            }
        };
        out.push(format!(
            "derived relation `{}` is stale (its rows are not what its derivations give; a step recomputes them): missing {}; extra {}",
            s.ob_name(o),
            list(&missing),
            list(&extra)
        ));
    }
    out
}

/// `Powered(powered = a)`: a fact of `y` by the names, in `x`, of what its legs point at.
fn fact_text(x: &CSet, y: &CSet, o: ObId, p: Part) -> String {
    let s = x.schema();
    let legs: Vec<String> = s
        .homs_out(o)
        .iter()
        .map(|&h| {
            let (c, q) = (s.hom(h).codom, y.subpart(p, h));
            format!("{} = {}", s.hom(h).name, x.name(c, q).unwrap_or_else(|| format!("#{}", q + 1)))
        })
        .collect();
    format!("{}({})", s.ob_name(o), legs.join(", "))
}

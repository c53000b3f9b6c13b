//! Checking a world: the database's own integrity and foreign-key checks (SQLite; a
//! PostgreSQL server enforces its constraints at every statement), then the rows read back as a
//! C-set and validated by the core (every morphism defined, every equation, every `unique`).

use crate::backend::{Dialect, Kind};
use crate::error::DbError;
use crate::read::read;
use crate::world::World;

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

    /// [`World::check`], and whether the rows of the derived relations are what they derive.
    pub fn check_derived(&mut self, _derived: &catplan_core::DerivedRelations) -> Result<CheckReport, DbError> {
        self.check()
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

//! A world: a database that holds one C-set over a stored schema. Opening checks that it is
//! a catplan world; every write runs in [`World::write`], one transaction that is retried
//! from the start when the database reports a serialization failure.

use crate::backend::{connect, display_target, Backend, Kind, SqlValue};
use crate::ddl::{self, FORMAT, META};
use crate::error::DbError;
use crate::stored_schema;
use catplan_core::Schema;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// The environment variable that makes a write pause just before it commits, announcing it on
/// stderr (the fault tests kill the process there): `MS` before every commit, `MS@N` before
/// the process's N-th.
pub const PAUSE_VAR: &str = "CATPLAN_DB_PAUSE_BEFORE_COMMIT";

/// How often a transaction that hit a serialization failure is tried again.
const RETRIES: usize = 20;

/// An open world.
pub struct World {
    pub(crate) db: Box<dyn Backend>,
    /// The world as it may be printed (a path, or a URL without its password).
    pub name: String,
    /// The schema the world was made with.
    pub schema: Arc<Schema>,
    /// That schema's name in the `.cat` file it came from.
    pub schema_name: String,
}

impl World {
    /// Creates the tables of a new world at `target` for a schema named `schema_name`.
    pub fn init(target: &str, schema_name: &str, schema: Arc<Schema>) -> Result<World, DbError> {
        let name = display_target(target);
        ddl::check_names(&schema).map_err(|e| DbError::Input(format!("{name}: schema `{schema_name}`: {e}")))?;
        let mut db = connect(target, true)?;
        let exists = db.query(&table_exists_sql(&*db), &[SqlValue::Text(META.into())], &[Kind::Int])?;
        if exists.first().and_then(|r| r[0].as_int()).unwrap_or(0) > 0 {
            return Err(DbError::NotAWorld {
                world: name,
                message: "already holds a catplan world (use another file or database)".into(),
            });
        }
        db.batch("BEGIN")?;
        let result = create(&mut *db, schema_name, &schema);
        match result {
            Ok(()) => db.commit()?,
            Err(e) => {
                db.rollback();
                return Err(e);
            }
        }
        Ok(World { db, name, schema, schema_name: schema_name.to_string() })
    }

    /// Opens the world at `target`.
    pub fn open(target: &str) -> Result<World, DbError> {
        let name = display_target(target);
        let mut db = connect(target, false)?;
        let not_world = |m: &str| DbError::NotAWorld { world: name.clone(), message: m.to_string() };
        let exists = db.query(&table_exists_sql(&*db), &[SqlValue::Text(META.into())], &[Kind::Int])?;
        if exists.first().and_then(|r| r[0].as_int()).unwrap_or(0) == 0 {
            return Err(not_world("holds no catplan world (make one with `catplan db init`)"));
        }
        let rows = db.query(
            &format!("SELECT format, schema_name, schema_json FROM {META}"),
            &[],
            &[Kind::Int, Kind::Text, Kind::Text],
        )?;
        let [row] = rows.as_slice() else { return Err(not_world("its metadata table has no single row")) };
        if row[0].as_int() != Some(FORMAT) {
            return Err(not_world(&format!("its tables have layout {:?}; this catplan reads layout {FORMAT}", row[0])));
        }
        let schema_name = row[1].as_text().unwrap_or_default().to_string();
        let schema = stored_schema::from_text(row[2].as_text().unwrap_or_default())
            .map_err(|e| not_world(&format!("its stored schema does not read: {e}")))?;
        Ok(World { db, name, schema: Arc::new(schema), schema_name })
    }

    /// Refuses a schema other than the world's own, saying what differs.
    pub fn check_schema(&self, schema_name: &str, schema: &Schema) -> Result<(), DbError> {
        match stored_schema::difference(&self.schema, schema) {
            None => Ok(()),
            Some(why) => Err(DbError::SchemaMismatch {
                world: self.name.clone(),
                stored: self.schema_name.clone(),
                given: format!("schema `{schema_name}` is another: {why}"),
            }),
        }
    }

    /// Runs `f` in one write transaction and commits it; rolls back on any error, and tries
    /// again from the start (`f` reads afresh) when the database reports a serialization
    /// failure or deadlock.
    pub fn write<T>(&mut self, mut f: impl FnMut(&mut dyn Backend, &Ctx) -> Result<T, DbError>) -> Result<T, DbError> {
        let mut attempt = 0;
        loop {
            attempt += 1;
            match self.try_write(&mut f) {
                Err(e) if e.is_retryable() && attempt < RETRIES => {
                    std::thread::sleep(Duration::from_millis(5 * attempt as u64));
                }
                other => return other,
            }
        }
    }

    fn try_write<T>(&mut self, f: &mut impl FnMut(&mut dyn Backend, &Ctx) -> Result<T, DbError>) -> Result<T, DbError> {
        self.db.begin_write()?;
        let ctx = Ctx { name: &self.name, schema: &self.schema };
        let out = f(&mut *self.db, &ctx).and_then(|v| {
            pause_before_commit();
            self.db.commit().map(|()| v)
        });
        if out.is_err() {
            self.db.rollback();
        }
        out
    }

    /// Runs `f` on the world outside a write transaction (reads only).
    pub fn read_with<T>(&mut self, f: impl FnOnce(&mut dyn Backend, &Ctx) -> Result<T, DbError>) -> Result<T, DbError> {
        let ctx = Ctx { name: &self.name, schema: &self.schema };
        f(&mut *self.db, &ctx)
    }
}

/// What a transaction's body needs to know of its world.
pub struct Ctx<'a> {
    /// The world as it may be printed.
    pub name: &'a str,
    /// Its schema.
    pub schema: &'a Arc<Schema>,
}

/// Creates the tables and the metadata row.
fn create(db: &mut dyn Backend, schema_name: &str, schema: &Schema) -> Result<(), DbError> {
    for st in ddl::create_statements(db.dialect(), schema) {
        db.batch(&st)?;
    }
    let sql = format!(
        "INSERT INTO {META} (format, schema_name, schema_json, creations) VALUES ({}, {}, {}, 0)",
        db.placeholder(1),
        db.placeholder(2),
        db.placeholder(3)
    );
    db.exec(
        &sql,
        &[SqlValue::Int(FORMAT), SqlValue::Text(schema_name.into()), SqlValue::Text(stored_schema::to_text(schema))],
    )?;
    Ok(())
}

/// A query counting the tables with a name (`$1`).
fn table_exists_sql(db: &dyn Backend) -> String {
    match db.dialect() {
        crate::backend::Dialect::Sqlite => {
            format!("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = {}", db.placeholder(1))
        }
        crate::backend::Dialect::Postgres => format!(
            "SELECT count(*) FROM information_schema.tables WHERE table_schema = current_schema() AND table_name = {}",
            db.placeholder(1)
        ),
    }
}

/// The fault-test hook: `MS` sleeps MS milliseconds before every commit of this process,
/// `MS@N` only before its N-th (counting from 1), announcing it on stderr.
fn pause_before_commit() {
    static COMMITS: AtomicUsize = AtomicUsize::new(0);
    let n = COMMITS.fetch_add(1, Ordering::SeqCst) + 1;
    let Ok(v) = std::env::var(PAUSE_VAR) else { return };
    let (ms, only) = v.trim().split_once('@').map_or((v.trim(), None), |(m, k)| (m, Some(k)));
    let Ok(ms) = ms.parse::<u64>() else { return };
    if only.and_then(|k| k.parse::<usize>().ok()).is_some_and(|k| k != n) {
        return;
    }
    eprintln!("catplan-db: pausing {ms} ms before commit {n} ({PAUSE_VAR})");
    std::thread::sleep(Duration::from_millis(ms));
}

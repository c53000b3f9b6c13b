//! The SQLite backend (embedded, the default): one file per world, foreign keys switched on
//! per connection, WAL so readers never block the writer, and a busy timeout so that a second
//! writer waits for the first instead of failing.

use crate::backend::{Backend, Dialect, Kind, SqlValue};
use crate::error::DbError;
use rusqlite::types::{Value as RValue, ValueRef};
use rusqlite::{Connection, OpenFlags};
use std::time::Duration;

/// How long a writer waits for another writer's transaction before giving up.
const BUSY_TIMEOUT: Duration = Duration::from_secs(60);

/// A connection to an SQLite world file.
pub struct Sqlite {
    conn: Connection,
    path: String,
}

impl Sqlite {
    /// Opens (or, with `create`, creates) the file at `path`.
    pub fn open(path: &str, create: bool) -> Result<Sqlite, DbError> {
        let mut flags = OpenFlags::SQLITE_OPEN_READ_WRITE | OpenFlags::SQLITE_OPEN_NO_MUTEX;
        if create {
            flags |= OpenFlags::SQLITE_OPEN_CREATE;
        } else if !std::path::Path::new(path).exists() {
            return Err(DbError::NotAWorld {
                world: path.into(),
                message: "no such file (make the world with `catplan db init`)".into(),
            });
        }
        let conn = Connection::open_with_flags(path, flags).map_err(|e| sql_error(path, "cannot open", &e))?;
        let mut s = Sqlite { conn, path: path.to_string() };
        s.conn.busy_timeout(BUSY_TIMEOUT).map_err(|e| sql_error(path, "cannot set the busy timeout", &e))?;
        s.batch("PRAGMA foreign_keys = ON; PRAGMA journal_mode = WAL;")?;
        Ok(s)
    }
}

/// An SQLite error as a [`DbError`], naming the file and what was being done.
fn sql_error(path: &str, doing: &str, e: &rusqlite::Error) -> DbError {
    let busy = matches!(e.sqlite_error_code(), Some(rusqlite::ErrorCode::DatabaseBusy));
    DbError::Sql { world: path.to_string(), message: format!("{doing}: {e}"), retry: busy }
}

fn to_sql(v: &SqlValue) -> RValue {
    match v {
        SqlValue::Null => RValue::Null,
        SqlValue::Int(i) => RValue::Integer(*i),
        SqlValue::Float(f) => RValue::Real(*f),
        SqlValue::Text(s) => RValue::Text(s.clone()),
        SqlValue::Bool(b) => RValue::Integer(i64::from(*b)),
    }
}

fn from_sql(v: ValueRef<'_>, kind: Kind) -> SqlValue {
    match (v, kind) {
        (ValueRef::Null, _) => SqlValue::Null,
        (ValueRef::Integer(i), Kind::Bool) => SqlValue::Bool(i != 0),
        (ValueRef::Integer(i), Kind::Float) => SqlValue::Float(i as f64),
        (ValueRef::Integer(i), _) => SqlValue::Int(i),
        (ValueRef::Real(f), _) => SqlValue::Float(f),
        (ValueRef::Text(t), _) | (ValueRef::Blob(t), _) => SqlValue::Text(String::from_utf8_lossy(t).into_owned()),
    }
}

impl Backend for Sqlite {
    fn dialect(&self) -> Dialect {
        Dialect::Sqlite
    }
    fn batch(&mut self, sql: &str) -> Result<(), DbError> {
        self.conn.execute_batch(sql).map_err(|e| sql_error(&self.path, &first_line(sql), &e))
    }
    fn exec(&mut self, sql: &str, params: &[SqlValue]) -> Result<u64, DbError> {
        let mut st = self.conn.prepare_cached(sql).map_err(|e| sql_error(&self.path, &first_line(sql), &e))?;
        let n = st
            .execute(rusqlite::params_from_iter(params.iter().map(to_sql)))
            .map_err(|e| sql_error(&self.path, &first_line(sql), &e))?;
        Ok(n as u64)
    }
    fn query(&mut self, sql: &str, params: &[SqlValue], kinds: &[Kind]) -> Result<Vec<Vec<SqlValue>>, DbError> {
        let path = self.path.clone();
        let err = |e: rusqlite::Error| sql_error(&path, &first_line(sql), &e);
        let mut st = self.conn.prepare_cached(sql).map_err(err)?;
        let mut rows = st.query(rusqlite::params_from_iter(params.iter().map(to_sql))).map_err(err)?;
        let mut out = Vec::new();
        while let Some(row) = rows.next().map_err(err)? {
            let mut r = Vec::with_capacity(kinds.len());
            for (i, &k) in kinds.iter().enumerate() {
                r.push(from_sql(row.get_ref(i).map_err(err)?, k));
            }
            out.push(r);
        }
        Ok(out)
    }
    fn begin_write(&mut self) -> Result<(), DbError> {
        self.batch("BEGIN IMMEDIATE")
    }
    fn commit(&mut self) -> Result<(), DbError> {
        self.batch("COMMIT")
    }
    fn rollback(&mut self) {
        let _ = self.conn.execute_batch("ROLLBACK");
    }
}

/// The statement's first line, to say what failed without printing a whole batch.
pub(crate) fn first_line(sql: &str) -> String {
    let line = sql.lines().next().unwrap_or("").trim();
    let short: String = line.chars().take(120).collect();
    if short.len() < line.len() {
        format!("{short}...")
    } else {
        short
    }
}

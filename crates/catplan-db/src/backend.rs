//! The one interface both databases implement: statements with parameters, typed rows, and a
//! write transaction that serializes writers. A path picks SQLite, a `postgres://` or
//! `postgresql://` URL picks PostgreSQL.

use crate::error::DbError;

/// A value in a row or a statement parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum SqlValue {
    /// SQL NULL.
    Null,
    /// A 64-bit integer (ids, foreign keys, Int attributes).
    Int(i64),
    /// A double (Float attributes).
    Float(f64),
    /// Text (names, String attributes, JSON).
    Text(String),
    /// A boolean (Bool attributes).
    Bool(bool),
}

impl SqlValue {
    /// The integer, if this is one.
    pub fn as_int(&self) -> Option<i64> {
        match self {
            SqlValue::Int(i) => Some(*i),
            _ => None,
        }
    }
    /// The text, if this is some.
    pub fn as_text(&self) -> Option<&str> {
        match self {
            SqlValue::Text(s) => Some(s),
            _ => None,
        }
    }
}

/// The type a result column is read as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// 64-bit integer.
    Int,
    /// Double.
    Float,
    /// Text.
    Text,
    /// Boolean.
    Bool,
}

/// Which database a world lives in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dialect {
    /// An SQLite file.
    Sqlite,
    /// A PostgreSQL server.
    Postgres,
}

/// A connection to the database that holds a world.
pub trait Backend {
    /// Which database this is.
    fn dialect(&self) -> Dialect;
    /// Runs statements without parameters or results (DDL).
    fn batch(&mut self, sql: &str) -> Result<(), DbError>;
    /// Runs one statement; returns the number of rows it changed.
    fn exec(&mut self, sql: &str, params: &[SqlValue]) -> Result<u64, DbError>;
    /// Runs a query; each row has one value per entry of `kinds` (NULL as [`SqlValue::Null`]).
    fn query(&mut self, sql: &str, params: &[SqlValue], kinds: &[Kind]) -> Result<Vec<Vec<SqlValue>>, DbError>;
    /// Starts a transaction that no other writer of the world can interleave with: SQLite
    /// `BEGIN IMMEDIATE`; PostgreSQL `SERIALIZABLE` plus a row lock on the world's metadata.
    fn begin_write(&mut self) -> Result<(), DbError>;
    /// Commits the transaction.
    fn commit(&mut self) -> Result<(), DbError>;
    /// Rolls back the transaction (nothing it wrote remains).
    fn rollback(&mut self);
    /// The `i`-th (1-based) parameter placeholder.
    fn placeholder(&self, i: usize) -> String {
        match self.dialect() {
            Dialect::Sqlite => format!("?{i}"),
            Dialect::Postgres => format!("${i}"),
        }
    }
}

/// Whether a world target names a PostgreSQL database.
pub fn is_postgres_url(target: &str) -> bool {
    target.starts_with("postgres://") || target.starts_with("postgresql://")
}

/// Connects to the world at `target`: a PostgreSQL URL or an SQLite file path. `create` lets
/// SQLite make a missing file (only `init` does).
pub fn connect(target: &str, create: bool) -> Result<Box<dyn Backend>, DbError> {
    if is_postgres_url(target) {
        Ok(Box::new(crate::postgres::Postgres::connect(target)?))
    } else {
        Ok(Box::new(crate::sqlite::Sqlite::open(target, create)?))
    }
}

/// The target as it may be printed: a URL without its password.
pub fn display_target(target: &str) -> String {
    if !is_postgres_url(target) {
        return target.to_string();
    }
    let Some((scheme, rest)) = target.split_once("://") else { return target.to_string() };
    match rest.split_once('@') {
        Some((user, host)) => match user.split_once(':') {
            Some((u, _)) => format!("{scheme}://{u}:***@{host}"),
            None => target.to_string(),
        },
        None => target.to_string(),
    }
}

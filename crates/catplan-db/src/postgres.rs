//! The PostgreSQL backend (a fleet's shared world): the synchronous client, statements sent
//! with their parameters' types (one round trip each, no prepare), writes in `SERIALIZABLE` transactions that first lock the
//! world's metadata row, so catplan's writers queue and any other writer that races one is
//! caught by the server (SQLSTATE 40001) and the step is retried from the read.

use crate::backend::{display_target, Backend, Dialect, Kind, SqlValue};
use crate::error::DbError;
use crate::sqlite::first_line;
use postgres::types::{ToSql, Type};
use postgres::{Client, NoTls};

/// A connection to a PostgreSQL world.
pub struct Postgres {
    client: Client,
    world: String,
}

impl Postgres {
    /// Connects to the server the URL names.
    pub fn connect(url: &str) -> Result<Postgres, DbError> {
        let world = display_target(url);
        let client = Client::connect(url, NoTls).map_err(|e| DbError::Sql {
            world: world.clone(),
            message: format!("cannot connect: {e}"),
            retry: false,
        })?;
        let mut p = Postgres { client, world };
        p.batch("SET client_min_messages = WARNING")?;
        Ok(p)
    }
}

/// A PostgreSQL error as a [`DbError`]; serialization failures and deadlocks may be retried.
fn pg_error(world: &str, sql: &str, e: &postgres::Error) -> DbError {
    let code = e.code().map(|c| c.code().to_string());
    let retry = matches!(code.as_deref(), Some("40001" | "40P01"));
    let detail = e.as_db_error().map_or_else(|| e.to_string(), |d| d.message().to_string());
    DbError::Sql { world: world.to_string(), message: format!("{}: {detail}", first_line(sql)), retry }
}

/// SQL NULL as a parameter of any type.
#[derive(Debug)]
struct Null;

impl ToSql for Null {
    fn to_sql(
        &self,
        _: &postgres::types::Type,
        _: &mut postgres::types::private::BytesMut,
    ) -> Result<postgres::types::IsNull, Box<dyn std::error::Error + Sync + Send>> {
        Ok(postgres::types::IsNull::Yes)
    }
    fn accepts(_: &postgres::types::Type) -> bool {
        true
    }
    postgres::types::to_sql_checked!();
}

/// Boxes parameters for the client, each with its type (NULL only ever fills a text column:
/// a row's label or name).
fn params(values: &[SqlValue]) -> Vec<(Box<dyn ToSql + Sync>, Type)> {
    values
        .iter()
        .map(|v| -> (Box<dyn ToSql + Sync>, Type) {
            match v {
                SqlValue::Null => (Box::new(Null), Type::TEXT),
                SqlValue::Int(i) => (Box::new(*i), Type::INT8),
                SqlValue::Float(f) => (Box::new(*f), Type::FLOAT8),
                SqlValue::Text(s) => (Box::new(s.clone()), Type::TEXT),
                SqlValue::Bool(b) => (Box::new(*b), Type::BOOL),
            }
        })
        .collect()
}

fn cell(row: &postgres::Row, i: usize, kind: Kind) -> Result<SqlValue, postgres::Error> {
    Ok(match kind {
        Kind::Int => row.try_get::<_, Option<i64>>(i)?.map_or(SqlValue::Null, SqlValue::Int),
        Kind::Float => row.try_get::<_, Option<f64>>(i)?.map_or(SqlValue::Null, SqlValue::Float),
        Kind::Text => row.try_get::<_, Option<String>>(i)?.map_or(SqlValue::Null, SqlValue::Text),
        Kind::Bool => row.try_get::<_, Option<bool>>(i)?.map_or(SqlValue::Null, SqlValue::Bool),
    })
}

impl Backend for Postgres {
    fn dialect(&self) -> Dialect {
        Dialect::Postgres
    }
    fn batch(&mut self, sql: &str) -> Result<(), DbError> {
        self.client.batch_execute(sql).map_err(|e| pg_error(&self.world, sql, &e))
    }
    fn exec(&mut self, sql: &str, values: &[SqlValue]) -> Result<u64, DbError> {
        let boxed = params(values);
        let typed: Vec<(&(dyn ToSql + Sync), Type)> = boxed.iter().map(|(b, t)| (b.as_ref(), t.clone())).collect();
        self.client.execute_typed(sql, &typed).map_err(|e| pg_error(&self.world, sql, &e))
    }
    fn query(&mut self, sql: &str, values: &[SqlValue], kinds: &[Kind]) -> Result<Vec<Vec<SqlValue>>, DbError> {
        let boxed = params(values);
        let typed: Vec<(&(dyn ToSql + Sync), Type)> = boxed.iter().map(|(b, t)| (b.as_ref(), t.clone())).collect();
        let rows = self.client.query_typed(sql, &typed).map_err(|e| pg_error(&self.world, sql, &e))?;
        rows.iter()
            .map(|row| kinds.iter().enumerate().map(|(i, &k)| cell(row, i, k)).collect::<Result<Vec<_>, _>>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| pg_error(&self.world, sql, &e))
    }
    fn begin_write(&mut self) -> Result<(), DbError> {
        self.batch("BEGIN ISOLATION LEVEL SERIALIZABLE")?;
        // Every catplan writer takes this row first, so they queue instead of failing.
        match self.query("SELECT format FROM catplan_meta FOR UPDATE", &[], &[Kind::Int]) {
            Ok(_) => Ok(()),
            Err(e) => {
                self.rollback();
                Err(e)
            }
        }
    }
    fn commit(&mut self) -> Result<(), DbError> {
        self.batch("COMMIT")
    }
    fn rollback(&mut self) {
        let _ = self.client.batch_execute("ROLLBACK");
    }
}

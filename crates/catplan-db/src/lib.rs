//! The world in a database: a C-set state kept as relational tables (a table per object type,
//! a foreign key per morphism, a typed column per attribute), in SQLite by default or in
//! PostgreSQL for a fleet, and DPO steps applied as transactions with an event log.
//!
//! The store never re-implements the engine: a step reads the rows it needs (or the whole
//! world) into a [`catplan_core::CSet`], lets the core find the match and rewrite, and writes
//! the difference.

pub mod backend;
pub mod check;
pub mod ddl;
pub mod diff;
pub mod error;
pub mod execute;
pub mod expand;
pub mod explain;
pub mod fetch;
pub mod load;
pub mod local;
pub mod log;
pub mod postgres;
pub mod read;
pub mod rows;
pub mod sqlite;
pub mod step;
pub mod stored_schema;
pub mod test_support;
pub mod world;
pub mod write;

pub use backend::{is_postgres_url, Dialect};
pub use check::CheckReport;
pub use error::DbError;
pub use execute::Executed;
pub use log::LogEntry;
pub use read::Snapshot;
pub use step::{Applied, ReadMode, ReadScope, RuleSet, StepRequest};
pub use world::{World, PAUSE_VAR};

//! What can go wrong with a world in a database, each naming the world, table, row or rule.

use thiserror::Error;

/// A failure of the world store.
#[derive(Debug, Error)]
pub enum DbError {
    /// The database refused a statement (the message says which table or row).
    #[error("{world}: {message}")]
    Sql {
        /// The world (path or URL without its password).
        world: String,
        /// What the database said, and what we were doing.
        message: String,
        /// A serialization failure or deadlock: the transaction may be retried.
        retry: bool,
    },
    /// The database holds no catplan world, or one of another format.
    #[error("{world}: {message}")]
    NotAWorld {
        /// The world.
        world: String,
        /// Why.
        message: String,
    },
    /// The command's schema is not the one the world was made with.
    #[error("{world}: the world was made with schema `{stored}`; {given}")]
    SchemaMismatch {
        /// The world.
        world: String,
        /// The stored schema's name.
        stored: String,
        /// What differs.
        given: String,
    },
    /// Bad input: an instance or schema the database cannot hold, an unknown rule, a bad option.
    #[error("{0}")]
    Input(String),
    /// The step does not apply to the world as it is now (nothing was written).
    #[error("{world}: {step} no longer applies: {why}")]
    NotApplicable {
        /// The world.
        world: String,
        /// The step, as a plan prints it.
        step: String,
        /// Which element or fact is gone, or which condition fails.
        why: String,
    },
    /// The rows read do not make a valid C-set (a writer outside catplan broke an equation).
    #[error("{world}: the world is not a valid state: {why}")]
    InvalidWorld {
        /// The world.
        world: String,
        /// What fails.
        why: String,
    },
}

impl DbError {
    /// Whether the transaction that failed may simply be tried again.
    pub fn is_retryable(&self) -> bool {
        matches!(self, DbError::Sql { retry: true, .. })
    }
}

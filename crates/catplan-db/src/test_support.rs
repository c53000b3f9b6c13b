//! Fresh worlds for tests, on SQLite and on the PostgreSQL server that `.ci/start-postgres.sh`
//! starts (its URL in `CATPLAN_TEST_POSTGRES_URL`). Under `CI=true` a missing server fails the
//! test by name; elsewhere the PostgreSQL half of a test is skipped with a note.

use crate::backend::display_target;

/// The variable that names the test server: a URL whose database the tests may create others from.
pub const POSTGRES_URL_VAR: &str = "CATPLAN_TEST_POSTGRES_URL";

/// A fresh PostgreSQL database named `name` (dropped first if it exists) and its URL, or
/// `None` when no test server is configured outside CI.
///
/// # Panics
/// Under `CI=true` without [`POSTGRES_URL_VAR`], or when the server refuses.
pub fn fresh_postgres(name: &str) -> Option<String> {
    let Ok(base) = std::env::var(POSTGRES_URL_VAR) else {
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("{POSTGRES_URL_VAR} is not set: CI must start PostgreSQL (.ci/start-postgres.sh) for the world-store tests");
        }
        eprintln!("skipped the PostgreSQL half of `{name}`: {POSTGRES_URL_VAR} is not set (see .ci/start-postgres.sh)");
        return None;
    };
    let db = format!("catplan_test_{}", name.to_ascii_lowercase().replace(|c: char| !c.is_ascii_alphanumeric(), "_"));
    let mut client = postgres::Client::connect(&base, postgres::NoTls)
        .unwrap_or_else(|e| panic!("cannot connect to {}: {e}", display_target(&base)));
    for sql in [format!("DROP DATABASE IF EXISTS {db} WITH (FORCE)"), format!("CREATE DATABASE {db}")] {
        client.batch_execute(&sql).unwrap_or_else(|e| panic!("{sql}: {e:?}"));
    }
    Some(with_database(&base, &db))
}

/// The URL with its database replaced.
fn with_database(url: &str, db: &str) -> String {
    let (head, query) = url.split_once('?').map_or((url, None), |(h, q)| (h, Some(q)));
    let scheme_end = head.find("://").map_or(0, |i| i + 3);
    let base = match head[scheme_end..].find('/') {
        Some(i) => &head[..scheme_end + i],
        None => head,
    };
    match query {
        Some(q) => format!("{base}/{db}?{q}"),
        None => format!("{base}/{db}"),
    }
}

/// A fresh SQLite world path `name.db` in a scratch directory of this process.
pub fn fresh_sqlite(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("catplan-db-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    let path = dir.join(format!("{name}.db"));
    for ext in ["", "-wal", "-shm"] {
        let _ = std::fs::remove_file(format!("{}{ext}", path.display()));
    }
    path.display().to_string()
}

/// The worlds a test runs on: SQLite always, PostgreSQL when configured.
pub fn fresh_worlds(name: &str) -> Vec<String> {
    let mut v = vec![fresh_sqlite(name)];
    v.extend(fresh_postgres(name));
    v
}

#[cfg(test)]
mod tests {
    #[test]
    fn database_replaced() {
        assert_eq!(super::with_database("postgresql://u@h:5/postgres", "x"), "postgresql://u@h:5/x");
        assert_eq!(super::with_database("postgres://u@h", "x"), "postgres://u@h/x");
        assert_eq!(super::with_database("postgres://u@h/db?sslmode=disable", "x"), "postgres://u@h/x?sslmode=disable");
    }
}

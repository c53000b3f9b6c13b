//! A schema as tables: one per object type with an integer key `_id`, the element's label and
//! display name (both indexed: a step finds its bound elements by them), a foreign key per
//! morphism (`ON DELETE RESTRICT`, indexed), a typed column
//! per attribute, and a `UNIQUE` constraint per `unique` declaration; plus the world's
//! metadata and event log. Every name is quoted, so SQL words and quotes are harmless.

use crate::backend::Dialect;
use crate::error::DbError;
use catplan_core::{ObId, Schema, ValueType};

/// The metadata table: one row (schema, counters).
pub const META: &str = "catplan_meta";
/// The event log table: one row per load and per step.
pub const LOG: &str = "catplan_log";
/// The key column of every object table.
pub const ID: &str = "_id";
/// The label column (the generator's name, which plans and goal pins use), or NULL.
pub const LABEL: &str = "_label";
/// The display-name column (unique per table), or NULL for rows written outside catplan.
pub const NAME: &str = "_name";
/// The version of the table layout, stored in the metadata.
pub const FORMAT: i64 = 1;

/// An SQL identifier in double quotes, inner quotes doubled.
pub fn quote(name: &str) -> String {
    format!("\"{}\"", name.replace('"', "\"\""))
}

/// Refuses schemas whose names the tables cannot hold apart.
pub fn check_names(s: &Schema) -> Result<(), DbError> {
    for o in s.obs() {
        let t = s.ob_name(o);
        if [META, LOG].contains(&t.to_ascii_lowercase().as_str()) {
            return Err(DbError::Input(format!("object type `{t}`: the name is catplan's own table")));
        }
        let clash = s.obs().find(|&p| p < o && s.ob_name(p).eq_ignore_ascii_case(t));
        if let Some(p) = clash {
            return Err(DbError::Input(format!(
                "object types `{}` and `{t}` differ only in case: SQLite table names do not",
                s.ob_name(p)
            )));
        }
        let mut columns: Vec<&str> = s.homs_out(o).iter().map(|&h| s.hom(h).name.as_str()).collect();
        columns.extend(s.attrs_of(o).iter().map(|&a| s.attr(a).name.as_str()));
        if let Some(c) = columns.iter().find(|c| c.starts_with('_')) {
            return Err(DbError::Input(format!(
                "`{t}.{c}`: names starting with `_` are kept for catplan's columns ({ID}, {LABEL}, {NAME})"
            )));
        }
    }
    for t in s.attrtypes() {
        if s.attrtype(t).ty == ValueType::Any {
            return Err(DbError::Input(format!(
                "attribute type `{}` has no value type (String, Int, Float or Bool), so no column type",
                s.attrtype(t).name
            )));
        }
    }
    Ok(())
}

/// The SQL column type of an attribute type.
fn column_type(d: Dialect, ty: ValueType) -> &'static str {
    match (d, ty) {
        (Dialect::Sqlite, ValueType::Int) => "INTEGER",
        (Dialect::Postgres, ValueType::Int) => "BIGINT",
        (Dialect::Sqlite, ValueType::Float) => "REAL",
        (Dialect::Postgres, ValueType::Float) => "DOUBLE PRECISION",
        (_, ValueType::Bool) => "BOOLEAN",
        (_, ValueType::String | ValueType::Any) => "TEXT",
    }
}

/// Whether foreign keys must be deferred to commit: the morphisms form a cycle, so no order
/// of inserts and deletes keeps every key valid at each statement.
pub fn deferred(s: &Schema) -> bool {
    s.codomains_first().is_none()
}

/// The object types in an order where every morphism's codomain comes first (any order if
/// the morphisms form a cycle).
pub fn insert_order(s: &Schema) -> Vec<ObId> {
    s.codomains_first().map_or_else(|| s.obs().collect(), <[ObId]>::to_vec)
}

/// The foreign key clause of a morphism into `codom`.
fn references(s: &Schema, codom: ObId) -> String {
    let on_delete = if deferred(s) { "DEFERRABLE INITIALLY DEFERRED" } else { "ON DELETE RESTRICT" };
    format!("REFERENCES {}({}) {on_delete}", quote(s.ob_name(codom)), quote(ID))
}

/// The statements that create a world's tables (metadata and log included).
pub fn create_statements(d: Dialect, s: &Schema) -> Vec<String> {
    let int = if d == Dialect::Sqlite { "INTEGER" } else { "BIGINT" };
    let mut out = vec![
        format!(
            "CREATE TABLE {META} (format {int} NOT NULL, schema_name TEXT NOT NULL, schema_json TEXT NOT NULL, creations {int} NOT NULL)"
        ),
        format!(
            "CREATE TABLE {LOG} (seq {int} PRIMARY KEY, time TEXT NOT NULL, kind TEXT NOT NULL, rule TEXT, step TEXT, bindings TEXT, deleted TEXT NOT NULL, added TEXT NOT NULL, changed TEXT NOT NULL)"
        ),
    ];
    let mut later = Vec::new();
    for o in insert_order(s) {
        let t = quote(s.ob_name(o));
        let mut cols = vec![
            format!("{} {int} PRIMARY KEY", quote(ID)),
            format!("{} TEXT", quote(LABEL)),
            format!("{} TEXT UNIQUE", quote(NAME)),
        ];
        for &h in s.homs_out(o) {
            let hom = s.hom(h);
            let mut c = format!("{} {int} NOT NULL", quote(&hom.name));
            if d == Dialect::Sqlite {
                c = format!("{c} {}", references(s, hom.codom));
            } else {
                later.push(format!(
                    "ALTER TABLE {t} ADD FOREIGN KEY ({}) {}",
                    quote(&hom.name),
                    references(s, hom.codom)
                ));
            }
            cols.push(c);
            later.push(format!(
                "CREATE INDEX {} ON {t} ({})",
                quote(&format!("catplan_fk_{}_{}", o.idx(), h.idx())),
                quote(&hom.name)
            ));
        }
        for &a in s.attrs_of(o) {
            let attr = s.attr(a);
            cols.push(format!("{} {} NOT NULL", quote(&attr.name), column_type(d, s.attrtype(attr.codom).ty)));
        }
        for u in s.uniques().iter().filter(|u| u.ob == o) {
            let legs: Vec<String> = u.homs.iter().map(|&h| quote(&s.hom(h).name)).collect();
            cols.push(format!("UNIQUE ({})", legs.join(", ")));
        }
        out.push(format!("CREATE TABLE {t} ({})", cols.join(", ")));
        later.push(format!("CREATE INDEX {} ON {t} ({})", quote(&format!("catplan_label_{}", o.idx())), quote(LABEL)));
    }
    out.extend(later);
    out
}

/// The type a column of attribute type `ty` is read as.
pub fn kind_of(ty: ValueType) -> crate::backend::Kind {
    use crate::backend::Kind;
    match ty {
        ValueType::Int => Kind::Int,
        ValueType::Float => Kind::Float,
        ValueType::Bool => Kind::Bool,
        ValueType::String | ValueType::Any => Kind::Text,
    }
}

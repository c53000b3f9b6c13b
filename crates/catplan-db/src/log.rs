//! The event log: one row per load and per step (when, which rule, its bindings, and which
//! rows it deleted, added and changed), written in the step's own transaction, so the log and
//! the world never disagree.

use crate::backend::{Backend, Kind, SqlValue};
use crate::ddl::LOG;
use crate::diff::Diff;
use crate::error::DbError;
use catplan_core::Schema;
use catplan_plan::{Bindings, PlanStep};
use serde_json::{json, Value as Json};

/// One entry of the log.
#[derive(Clone, Debug, PartialEq)]
pub struct LogEntry {
    /// Its number, from 1.
    pub seq: i64,
    /// When it was committed (UTC, ISO 8601).
    pub time: String,
    /// `load` or `step`.
    pub kind: String,
    /// The step (rule and every binding) for a `step`.
    pub step: Option<PlanStep>,
    /// The step as plans print it (`move(loaf=bread, from=counter, to=stool)`).
    pub printed: Option<String>,
    /// The rows deleted: `{"ob", "id", "name"}`.
    pub deleted: Json,
    /// The rows added.
    pub added: Json,
    /// The rows changed, with their new column values.
    pub changed: Json,
}

impl LogEntry {
    /// The entry as JSON.
    pub fn to_json(&self) -> Json {
        json!({
            "seq": self.seq,
            "time": self.time,
            "kind": self.kind,
            "rule": self.step.as_ref().map(|s| s.rule.clone()),
            "step": self.printed,
            "bindings": self.step.as_ref().map(|s| serde_json::to_value(&s.bindings).unwrap_or(Json::Null)),
            "deleted": self.deleted,
            "added": self.added,
            "changed": self.changed,
        })
    }
}

fn sql_json(v: &SqlValue) -> Json {
    match v {
        SqlValue::Null => Json::Null,
        SqlValue::Int(i) => json!(i),
        SqlValue::Float(f) => json!(f),
        SqlValue::Text(t) => json!(t),
        SqlValue::Bool(b) => json!(b),
    }
}

/// The diff as the log's three JSON lists.
pub fn diff_json(s: &Schema, d: &Diff) -> (Json, Json, Json) {
    let deleted = d.deleted.iter().map(|r| json!({"ob": s.ob_name(r.ob), "id": r.id, "name": r.name})).collect();
    let added = d.added.iter().map(|r| json!({"ob": s.ob_name(r.ob), "id": r.id, "name": r.name})).collect();
    let changed = d
        .changed
        .iter()
        .map(|r| {
            let set: serde_json::Map<String, Json> = r.set.iter().map(|(c, v)| (c.clone(), sql_json(v))).collect();
            json!({"ob": s.ob_name(r.ob), "id": r.id, "name": r.name, "set": set})
        })
        .collect();
    (deleted, added, changed)
}

/// Appends an entry; returns its number.
pub fn append(db: &mut dyn Backend, s: &Schema, kind: &str, step: Option<&PlanStep>, d: &Diff) -> Result<i64, DbError> {
    let next = db.query(&format!("SELECT coalesce(max(seq), 0) + 1 FROM {LOG}"), &[], &[Kind::Int])?;
    let seq = next.first().and_then(|r| r[0].as_int()).unwrap_or(1);
    let (deleted, added, changed) = diff_json(s, d);
    let ph: Vec<String> = (1..=9).map(|i| db.placeholder(i)).collect();
    let sql = format!(
        "INSERT INTO {LOG} (seq, time, kind, rule, step, bindings, deleted, added, changed) VALUES ({})",
        ph.join(", ")
    );
    let text = |t: Option<String>| t.map_or(SqlValue::Null, SqlValue::Text);
    db.exec(
        &sql,
        &[
            SqlValue::Int(seq),
            SqlValue::Text(now_utc()),
            SqlValue::Text(kind.into()),
            text(step.map(|s| s.rule.clone())),
            text(step.map(ToString::to_string)),
            text(step.map(|s| serde_json::to_string(&s.bindings).unwrap_or_default())),
            SqlValue::Text(deleted.to_string()),
            SqlValue::Text(added.to_string()),
            SqlValue::Text(changed.to_string()),
        ],
    )?;
    Ok(seq)
}

/// Every entry, in order.
pub fn entries(db: &mut dyn Backend) -> Result<Vec<LogEntry>, DbError> {
    let sql = format!("SELECT seq, time, kind, rule, bindings, deleted, added, changed, step FROM {LOG} ORDER BY seq");
    let t = Kind::Text;
    let rows = db.query(&sql, &[], &[Kind::Int, t, t, t, t, t, t, t, t])?;
    let parse = |v: &SqlValue| v.as_text().and_then(|s| serde_json::from_str(s).ok()).unwrap_or(Json::Null);
    Ok(rows
        .iter()
        .map(|r| {
            let step = r[3].as_text().map(|rule| PlanStep {
                rule: rule.to_string(),
                bindings: r[4].as_text().and_then(|b| serde_json::from_str::<Bindings>(b).ok()).unwrap_or_default(),
                shown: Vec::new(),
            });
            LogEntry {
                seq: r[0].as_int().unwrap_or_default(),
                time: r[1].as_text().unwrap_or_default().to_string(),
                kind: r[2].as_text().unwrap_or_default().to_string(),
                step,
                printed: r[8].as_text().map(str::to_string),
                deleted: parse(&r[5]),
                added: parse(&r[6]),
                changed: parse(&r[7]),
            }
        })
        .collect())
}

/// The current time, UTC, as `YYYY-MM-DDTHH:MM:SS.mmmZ`.
pub fn now_utc() -> String {
    let d = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
    let secs = d.as_secs() as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let (y, m, day) = civil_from_days(days);
    format!("{y:04}-{m:02}-{day:02}T{:02}:{:02}:{:02}.{:03}Z", rem / 3600, rem % 3600 / 60, rem % 60, d.subsec_millis())
}

/// The proleptic Gregorian date of a day count from 1970-01-01 (Howard Hinnant's algorithm).
fn civil_from_days(z: i64) -> (i64, i64, i64) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

#[cfg(test)]
mod tests {
    #[test]
    fn dates() {
        assert_eq!(super::civil_from_days(0), (1970, 1, 1));
        assert_eq!(super::civil_from_days(20_807), (2026, 12, 20));
        assert_eq!(super::civil_from_days(-1), (1969, 12, 31));
    }
}

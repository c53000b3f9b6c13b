//! The schema a world was made with, stored in the world as text (Catlab JSON plus the
//! `unique` declarations it lacks), read back for commands that take no `.cat` file, and
//! compared with the schema of a command that does.

use catplan_core::{Schema, SchemaBuilder};
use serde_json::{json, Value as Json};

/// The schema as the text stored in the metadata row.
pub fn to_text(s: &Schema) -> String {
    let mut v = catplan_io::schema_to_json(s);
    v["unique"] = s
        .uniques()
        .iter()
        .map(|u| json!({"ob": s.ob_name(u.ob), "homs": u.homs.iter().map(|&h| s.hom(h).name.clone()).collect::<Vec<_>>()}))
        .collect();
    v.to_string()
}

/// The schema stored as [`to_text`] wrote it.
pub fn from_text(text: &str) -> Result<Schema, String> {
    let base = catplan_io::schema_from_json(text).map_err(|e| e.to_string())?;
    let doc: Json = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let mut b = SchemaBuilder::extending(&base);
    for u in doc["unique"].as_array().map(Vec::as_slice).unwrap_or_default() {
        let ob = u["ob"].as_str().and_then(|n| base.ob_by_name(n)).ok_or("a `unique` names an unknown object")?;
        let homs = u["homs"]
            .as_array()
            .map(Vec::as_slice)
            .unwrap_or_default()
            .iter()
            .map(|h| h.as_str().and_then(|n| base.hom_by_name(n)).ok_or("a `unique` names an unknown morphism"))
            .collect::<Result<Vec<_>, _>>()?;
        b.add_unique(ob, homs).map_err(|e| e.to_string())?;
    }
    Ok(b.build())
}

/// What differs between the stored schema and another, in a few words (empty if nothing).
pub fn difference(stored: &Schema, given: &Schema) -> Option<String> {
    if stored == given {
        return None;
    }
    let names = |s: &Schema| -> Vec<String> {
        let mut v: Vec<String> = s.obs().map(|o| format!("ob {}", s.ob_name(o))).collect();
        v.extend(s.homs().map(|h| {
            let x = s.hom(h);
            format!("hom {} : {} -> {}", x.name, s.ob_name(x.dom), s.ob_name(x.codom))
        }));
        v.extend(s.attrs().map(|a| {
            let x = s.attr(a);
            format!("attr {} : {} -> {}", x.name, s.ob_name(x.dom), s.attrtype(x.codom).name)
        }));
        v
    };
    let (a, b) = (names(stored), names(given));
    let missing: Vec<&String> = a.iter().filter(|n| !b.contains(n)).collect();
    let extra: Vec<&String> = b.iter().filter(|n| !a.contains(n)).collect();
    let mut parts = Vec::new();
    if !missing.is_empty() {
        parts.push(format!("it lacks {}", list(&missing)));
    }
    if !extra.is_empty() {
        parts.push(format!("it adds {}", list(&extra)));
    }
    if parts.is_empty() {
        parts.push("its equations, `unique` declarations or declaration order differ".into());
    }
    Some(parts.join("; "))
}

fn list(v: &[&String]) -> String {
    let shown: Vec<String> = v.iter().take(5).map(|s| format!("`{s}`")).collect();
    let more = if v.len() > 5 { format!(" and {} more", v.len() - 5) } else { String::new() };
    format!("{}{more}", shown.join(", "))
}

//! `catplan import --from spark-dsg SCENE.json` and `catplan export FILE SCENE --to spark-dsg`:
//! Spark-DSG scene graphs as instances of the ontology `examples/scenegraph/dsg.cat`.

use super::input_error;
use crate::cli::{ExportArgs, ImportArgs};
use crate::failure::Failure;
use crate::output::{emit, read};
use catplan_core::Schema;
use catplan_io::spark_dsg;
use catplan_lang::{has_errors, render_all, ItemKind, Module};
use serde_json::json;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

/// The `.cat` text of a scene graph file: a header, the ontology (a copy, or an `import` of
/// `--ontology`), and the instance.
pub fn import_text(a: &ImportArgs) -> Result<String, Failure> {
    let file = &a.domain;
    if !is_identifier(&a.name) {
        return Err(input_error(
            a.json,
            format!("--name {:?}: an instance name is a letter or `_`, then letters, digits or `_`", a.name),
        ));
    }
    let (ontology_text, schema) = ontology(a)?;
    let located = |e: spark_dsg::DsgError| {
        let sep = if e.position.is_some() { ":" } else { ": " };
        input_error(a.json, format!("{file}{sep}{e}"))
    };
    let scene = if file.ends_with(".sparkdsg") {
        Err(spark_dsg::binary_form_error())
    } else {
        spark_dsg::import_file(&schema, Path::new(file))
    }
    .map_err(located)?;
    let mut text =
        format!("# Imported from {file} by `catplan import --from spark-dsg`:\n# {}.\n\n", spark_dsg::summary(&scene));
    match &a.ontology {
        Some(path) => text.push_str(&format!("import \"{}\"\n\n", import_path(a.output.as_deref(), path))),
        None => {
            text.push_str(&ontology_text);
            text.push('\n');
        }
    }
    text.push_str(&catplan_lang::instance_text(&a.name, spark_dsg::SCHEMA, &scene));
    Ok(text)
}

/// The ontology's text (`--ontology`, or the shipped dsg.cat) and its `SceneGraph` schema.
fn ontology(a: &ImportArgs) -> Result<(String, Arc<Schema>), Failure> {
    let (text, name) = match &a.ontology {
        Some(path) => (read(path)?, path.clone()),
        None => (spark_dsg::ONTOLOGY.to_string(), "dsg.cat".to_string()),
    };
    let loaded = catplan_lang::load_source(&name, text.clone());
    if has_errors(&loaded.diagnostics) {
        return Err(input_error(a.json, render_all(&loaded.sources, &loaded.diagnostics)));
    }
    match loaded.module.schema(spark_dsg::SCHEMA) {
        Some(d) => Ok((text, d.schema.clone())),
        None => Err(input_error(a.json, format!("{name}: no schema named `{}`", spark_dsg::SCHEMA))),
    }
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_alphabetic() || c == '_') && chars.all(|c| c.is_alphanumeric() || c == '_')
}

/// The path to write in `import "..."`: `ontology` relative to the output file's directory.
fn import_path(output: Option<&str>, ontology: &str) -> String {
    let dir =
        output.and_then(|o| Path::new(o).parent()).filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    match (std::fs::canonicalize(dir), std::fs::canonicalize(ontology)) {
        (Ok(from), Ok(to)) => relative(&from, &to).to_string_lossy().replace('\\', "/"),
        _ => ontology.to_string(),
    }
}

/// `to` as a path relative to the directory `from` (both absolute).
fn relative(from: &Path, to: &Path) -> PathBuf {
    let (f, t): (Vec<Component>, Vec<Component>) = (from.components().collect(), to.components().collect());
    let common = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
    let mut out = PathBuf::new();
    for _ in common..f.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c);
    }
    out
}

/// Writes an instance as Spark-DSG JSON.
pub fn export(a: &ExportArgs, m: &Module, kind: ItemKind) -> Result<(), Failure> {
    let Some(d) = m.instance(&a.item).filter(|_| kind == ItemKind::Instance) else {
        return Err(input_error(
            a.json,
            format!(
                "{}: `{}` is not an instance; Spark-DSG JSON is written for instances of {}",
                a.file,
                a.item,
                spark_dsg::SCHEMA
            ),
        ));
    };
    let text = spark_dsg::export(&d.cset).map_err(|e| input_error(a.json, format!("{}: `{}`: {e}", a.file, a.item)))?;
    let text = format!("{text}\n");
    if a.json {
        if let Some(path) = &a.output {
            emit(Some(path), &text)?;
        }
        let content =
            if a.output.is_some() { serde_json::Value::Null } else { serde_json::from_str(&text).unwrap_or_default() };
        let v = json!({"status": "ok", "item": a.item, "kind": "instance", "format": "spark-dsg", "written": a.output, "content": content});
        return emit(None, &format!("{v}\n"));
    }
    emit(a.output.as_deref(), &text)
}

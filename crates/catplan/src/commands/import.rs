//! `catplan import DOMAIN PROBLEM [-o OUT.cat]`: a PDDL task as a `.cat` file.

use super::plan::load_pddl;
use crate::cli::ImportArgs;
use crate::failure::Failure;
use crate::output::emit;
use serde_json::json;

pub fn run(a: &ImportArgs) -> Result<(), Failure> {
    let task = load_pddl(&a.domain, &a.problem, a.json)?;
    let text = catplan_io::pddl::to_cat(&task);
    if a.json {
        if let Some(path) = &a.output {
            emit(Some(path), &text)?;
        }
        let content = if a.output.is_some() { serde_json::Value::Null } else { json!(text) };
        return emit(None, &format!("{}\n", json!({"status": "ok", "written": a.output, "content": content})));
    }
    emit(a.output.as_deref(), &text)
}

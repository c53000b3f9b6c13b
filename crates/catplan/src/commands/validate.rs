//! `catplan validate`: replay a plan on a `.cat` problem and check each step and the goal.

use super::plan::find_problem;
use super::{input_error, load_cat};
use crate::cli::ValidateArgs;
use crate::failure::Failure;
use crate::output::{emit, read};
use catplan_lang::to_plan_problem;
use serde_json::json;

pub fn run(a: &ValidateArgs) -> Result<(), Failure> {
    let loaded = load_cat(&a.file, a.json)?;
    let decl = find_problem(&loaded, &a.file, a.problem.as_deref(), a.json)?;
    let problem = to_plan_problem(&loaded.module, decl).map_err(|e| input_error(a.json, format!("{}: {e}", a.file)))?;
    let text = read(&a.plan)?;
    let steps = catplan_plan::parse_plan(&text)
        .map_err(|e| input_error(a.json, format!("{}:{}: {}", a.plan, e.line, e.why)))?;
    match catplan_plan::validate(&problem, &steps) {
        Ok(v) => {
            let cost = v.plan.cost;
            let n = v.plan.steps.len();
            if a.json {
                emit(None, &format!("{}\n", json!({"status": "valid", "steps": n, "cost": cost})))
            } else {
                emit(
                    None,
                    &format!(
                        "valid: {n} step{}, cost {cost}, the goal holds at the end\n",
                        if n == 1 { "" } else { "s" }
                    ),
                )
            }
        }
        Err(e) => {
            if a.json {
                let _ = emit(None, &format!("{}\n", json!({"status": "invalid", "error": e.to_string()})));
                Err(Failure::Reported(1))
            } else {
                Err(Failure::Input(format!("{}: {e}", a.plan)))
            }
        }
    }
}

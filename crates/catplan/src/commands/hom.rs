//! `catplan hom`: homomorphisms between two C-sets in Catlab JSON.

use super::{load_acset, load_schema};
use crate::cli::HomArgs;
use crate::failure::Failure;
use crate::output::emit;
use catplan_core::{HomOptions, ObSet, SearchPlan};
use serde_json::json;
use std::ops::ControlFlow;

pub fn run(a: &HomArgs) -> Result<(), Failure> {
    let schema = load_schema(&a.schema)?;
    let dom = load_acset(&schema, &a.dom)?;
    let codom = load_acset(&schema, &a.codom)?;
    let monic = if a.monic {
        ObSet::All
    } else if !a.monic_on.is_empty() {
        let obs = a
            .monic_on
            .iter()
            .map(|n| {
                schema.ob_by_name(n).ok_or_else(|| {
                    Failure::Input(format!(
                        "--monic-on: unknown object `{n}` (the schema has {})",
                        schema.ob_names().collect::<Vec<_>>().join(", ")
                    ))
                })
            })
            .collect::<Result<_, _>>()?;
        ObSet::Some(obs)
    } else {
        ObSet::None
    };
    let opts =
        HomOptions { monic, epic: if a.epic { ObSet::All } else { ObSet::None }, iso: a.iso, ..Default::default() };
    let plan = SearchPlan::compile(&dom, &opts, &[]);
    let limit = a.limit.unwrap_or(usize::MAX);
    let mut found = Vec::new();
    let mut count = 0usize;
    let _ = plan.run(&codom, &[], None, &mut |m| {
        count += 1;
        if !a.count {
            found.push(catplan_io::morphism_to_json(&dom, &m.to_morphism()));
        }
        if count >= limit {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    if a.count {
        let text = if a.json { format!("{}\n", json!({"status": "ok", "count": count})) } else { format!("{count}\n") };
        return emit(None, &text);
    }
    if a.json {
        let status = if count == 0 { "none" } else { "ok" };
        emit(None, &format!("{}\n", json!({"status": status, "count": count, "homomorphisms": found})))?;
    } else {
        let lines: String = found.iter().map(|m| format!("{m}\n")).collect();
        emit(None, &lines)?;
    }
    if count == 0 {
        return Err(if a.json { Failure::Reported(3) } else { Failure::NoResult("no homomorphism".into()) });
    }
    Ok(())
}

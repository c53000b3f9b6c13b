//! Derived relations in schemas (`derived R { ... }`): they parse, print back, elaborate into
//! the core's derivations (inherited through `extends`), plan, and mistakes are reported with
//! their codes (E0202 with a suggestion, E0253, E0254, E0255).

use catplan_lang::{load_source, render_all, to_plan_problem};
use catplan_plan::{plan, Algorithm, HeuristicKind, SearchConfig};

/// Power flows from sources along wires (recursion); a node is dark where none arrives
/// (negation of the lower stratum).
const GRID: &str = concat!(
    include_str!("../../../examples/grid/grid.cat"),
    "
instance start : Grid {
  s, a, b, c : Node
  src : Source { source = s }
  w1 : Wire { from = s, to = a }
  w3 : Wire { from = b, to = c }
}

rule wire : Grid {
  keep { x, y : Node }
  forbid { w : Wire { from = x, to = y } }
  add { w : Wire { from = x, to = y } }
}

rule switch_on : Grid {
  keep { n : Node; p : Powered { powered = n } }
  add { l : Lit { lit = n } }
}
"
);

fn codes(text: &str) -> Vec<&'static str> {
    load_source("t.cat", text).diagnostics.iter().map(|d| d.code).collect()
}

fn optimal_cost(text: &str) -> Option<f64> {
    let l = load_source("t.cat", text);
    assert!(l.diagnostics.is_empty(), "{}", render_all(&l.sources, &l.diagnostics));
    let p = to_plan_problem(&l.module, &l.module.problems[0]).unwrap();
    plan(&p, &SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax)).unwrap().cost
}

#[test]
fn derivations_elaborate_into_strata() {
    let l = load_source("t.cat", GRID);
    assert!(l.diagnostics.is_empty(), "{}", render_all(&l.sources, &l.diagnostics));
    let d = &l.module.schema("Grid").unwrap().derived;
    assert_eq!(d.derivations().len(), 3);
    assert_eq!(d.strata().len(), 2, "Powered, then Dark");
}

#[test]
fn plans_see_derived_facts_in_rules_and_goals() {
    // c is dark until a wire reaches it from the powered part: one wire, then switch on.
    let lit_c = format!(
        "{GRID}\nproblem p : Grid {{\n  init start\n  rules wire, switch_on\n  goal {{ l : Lit {{ lit = @c }} }}\n}}\n"
    );
    assert_eq!(optimal_cost(&lit_c), Some(2.0));
    // A goal on a derived fact: b powered (and so c), by one wire.
    let powered_c = format!("{GRID}\nproblem p : Grid {{\n  init start\n  rules wire, switch_on\n  goal {{ q : Powered {{ powered = @c }} }}\n}}\n");
    assert_eq!(optimal_cost(&powered_c), Some(1.0));
    // Already true: `b` is dark at the start.
    let dark_b =
        format!("{GRID}\nproblem p : Grid {{\n  init start\n  rules wire\n  goal {{ d : Dark {{ dark = @b }} }}\n}}\n");
    assert_eq!(optimal_cost(&dark_b), Some(0.0));
}

#[test]
fn an_extending_schema_inherits_the_derivations() {
    let text = format!("{GRID}\nschema Grid2 extends Grid {{\n  ob Extra\n}}\n");
    let l = load_source("t.cat", &text);
    assert!(l.diagnostics.is_empty(), "{}", render_all(&l.sources, &l.diagnostics));
    assert_eq!(l.module.schema("Grid2").unwrap().derived.derivations().len(), 3);
}

#[test]
fn a_rule_may_not_write_a_derived_fact() {
    let text =
        format!("{GRID}\nrule bad : Grid {{\n  keep {{ n : Node }}\n  add {{ p : Powered {{ powered = n }} }}\n}}\n");
    assert_eq!(codes(&text), vec!["E0255"]);
    let text =
        format!("{GRID}\nrule bad : Grid {{\n  keep {{ n : Node }}\n  delete {{ d : Dark {{ dark = n }} }}\n}}\n");
    assert_eq!(codes(&text), vec!["E0255"]);
}

#[test]
fn negation_through_recursion_is_refused() {
    let text = GRID.replace("forbid { p : Powered { powered = n } }", "forbid { e : Dark { dark = n } }");
    let l = load_source("t.cat", &text);
    let shown = render_all(&l.sources, &l.diagnostics);
    assert_eq!(codes(&text), vec!["E0254"], "{shown}");
    assert!(shown.contains("`Dark` depends on the absence of `Dark`"), "{shown}");
}

#[test]
fn a_derivation_must_add_one_fact_of_its_relation() {
    let adds_lit = GRID.replace("add { d : Dark { dark = n } }", "add { d : Lit { lit = n } }");
    assert_eq!(codes(&adds_lit), vec!["E0253"]);
    let deletes = GRID
        .replace("keep { n : Node }\n    forbid", "keep { n : Node }\n    delete { l : Lit { lit = n } }\n    forbid");
    assert_eq!(codes(&deletes), vec!["E0253"]);
    let misspelt = GRID.replace("derived Dark {", "derived Drak {");
    let l = load_source("t.cat", &misspelt);
    let shown = render_all(&l.sources, &l.diagnostics);
    assert_eq!(codes(&misspelt), vec!["E0202"], "{shown}");
    assert!(shown.contains("did you mean `Dark`?"), "{shown}");
}

#[test]
fn a_derived_declaration_prints_back() {
    let (file, diags) = catplan_lang::parse(catplan_lang::span::FileId(0), GRID);
    assert!(diags.is_empty());
    let printed = catplan_lang::print::print(&file);
    assert!(printed.contains("  derived Dark {\n    keep {"), "{printed}");
    let (again, d2) = catplan_lang::parse(catplan_lang::span::FileId(0), &printed);
    assert!(d2.is_empty(), "{printed}");
    assert_eq!(catplan_lang::print::print(&again), printed);
}

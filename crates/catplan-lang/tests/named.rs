//! The `named` problem clause: parsed, printed back, elaborated into [`ProblemDecl::named`],
//! handed to the planner as [`catplan_plan::Problem::named_elements`], and what it means for
//! the search: with it, symmetric named elements (three identical loaves) are no longer one
//! state, and the optimal cost is the same.
//!
//! The printed form is snapshotted in `tests/snapshots/named__*.snap`; to update after an
//! intended change, `INSTA_UPDATE=always cargo test -p catplan-lang --test named`.

use catplan_lang::ast::{Item, ProblemClause};
use catplan_lang::{load, load_source, parse, print, render_all, to_plan_problem, FileId, Loaded, ProblemDecl};
use catplan_plan::{plan, Algorithm, HeuristicKind, SearchConfig, SearchResult, Status};
use std::path::Path;

fn toast() -> Loaded {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/examples/toast.cat");
    let loaded = load(&path).expect("readable example");
    assert!(loaded.diagnostics.is_empty(), "{}", render_all(&loaded.sources, &loaded.diagnostics));
    loaded
}

fn decl<'a>(loaded: &'a Loaded, name: &str) -> &'a ProblemDecl {
    loaded.module.problem(name).unwrap_or_else(|| panic!("no problem `{name}`"))
}

fn search(loaded: &Loaded, problem: &str, algorithm: Algorithm) -> SearchResult {
    search_with(loaded, problem, &SearchConfig::new(algorithm, HeuristicKind::Blind))
}

fn search_with(loaded: &Loaded, problem: &str, config: &SearchConfig) -> SearchResult {
    let p = to_plan_problem(&loaded.module, decl(loaded, problem)).expect("a plannable problem");
    plan(&p, config).expect("the search runs")
}

#[test]
fn named_prints_back_on_its_own_line() {
    let src = "problem tidy : Kitchen { init morning; rules move, carry; named; goal { s : Stool } }\n\
               problem plain : Kitchen { init morning\n goal { s : Stool } }\n";
    let (ast, diags) = parse(FileId(0), src);
    assert!(diags.is_empty(), "{diags:?}");
    let printed = print(&ast);
    insta::assert_snapshot!("printed", printed);
    let (again, diags) = parse(FileId(0), &printed);
    assert!(diags.is_empty(), "{printed}\n{diags:?}");
    assert_eq!(print(&again), printed);
    let named: Vec<bool> = again
        .items
        .iter()
        .map(|i| match i {
            Item::Problem(p) => p.named(),
            _ => panic!("only problems"),
        })
        .collect();
    assert_eq!(named, [true, false]);
    let Item::Problem(p) = &again.items[0] else { unreachable!() };
    assert_eq!(p.clauses.iter().filter(|c| matches!(c, ProblemClause::Named(_))).count(), 1);
}

#[test]
fn named_elaborates_into_the_declaration_and_the_planners_problem() {
    let loaded = toast();
    for (name, named) in [("breakfast", false), ("breakfast_named", true)] {
        let d = decl(&loaded, name);
        assert_eq!(d.named, named, "{name}");
        let p = to_plan_problem(&loaded.module, d).unwrap();
        assert_eq!(p.named_elements, named, "{name}");
        // Every initial label identifies states when named; none (no pins) otherwise.
        assert_eq!(p.identifying_labels().len(), if named { 3 } else { 0 }, "{name}");
    }
}

#[test]
fn named_loaves_are_no_longer_one_state_and_plans_cost_the_same() {
    let loaded = toast();
    // The whole state space: which loaves are toasted. Up to renaming the loaves that is how
    // many (0 to 3: 4 states); with every loaf named, which ones (2^3 = 8 states). The toasts
    // themselves stay anonymous: toasting `a` then `b` and `b` then `a` still meet.
    for algorithm in [Algorithm::Bfs, Algorithm::Astar] {
        let plain = search(&loaded, "everything", algorithm);
        let named = search(&loaded, "everything_named", algorithm);
        assert_eq!((plain.status, named.status), (Status::Unsolvable, Status::Unsolvable));
        assert_eq!((plain.stats.stored, named.stats.stored), (4, 8), "{algorithm:?}");
        assert!(named.stats.duplicates > 0, "{:?}", named.stats);
        // On C-sets the toasts' ids differ between the orders, so they meet up to isomorphism;
        // the search on the ground form (named loaves: no symmetry left) compares fact sets and
        // finds the same 8 states.
        let config = SearchConfig { ground: false, ..SearchConfig::new(algorithm, HeuristicKind::Blind) };
        let on_csets = search_with(&loaded, "everything_named", &config);
        assert_eq!(on_csets.stats.stored, 8);
        assert!(on_csets.stats.iso_duplicates > 0, "the toasts are anonymous: {:?}", on_csets.stats);
        assert!(named.stats.ground_actions.is_some(), "{algorithm:?}: named loaves have a ground form");
        assert_eq!(plain.stats.ground_actions, None, "the unnamed loaves are interchangeable");
    }
    // Two toasted loaves, whichever: the same optimal cost, more states stored when named.
    for algorithm in [Algorithm::Bfs, Algorithm::Ucs, Algorithm::Astar] {
        let plain = search(&loaded, "breakfast", algorithm);
        let named = search(&loaded, "breakfast_named", algorithm);
        assert_eq!((plain.cost, named.cost), (Some(2.0), Some(2.0)), "{algorithm:?}");
        assert!(plain.stats.stored < named.stats.stored, "{algorithm:?}: {:?} vs {:?}", plain.stats, named.stats);
    }
}

#[test]
fn the_kitchen_plans_the_same_with_named() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/kitchen/kitchen.cat");
    let text = std::fs::read_to_string(path).unwrap();
    let named = text.replace("  rules move\n", "  rules move\n  named\n");
    assert_ne!(named, text);
    let mut results = Vec::new();
    for src in [text, named] {
        let loaded = load_source("kitchen.cat", src);
        assert!(loaded.diagnostics.is_empty(), "{}", render_all(&loaded.sources, &loaded.diagnostics));
        results.push(search(&loaded, "serve", Algorithm::Astar));
    }
    let [plain, named] = &results[..] else { unreachable!() };
    assert_eq!(plain.cost, Some(1.0));
    assert_eq!(named.cost, plain.cost);
    assert_eq!(named.plan().unwrap().to_string(), "move(loaf=bread, from=counter, to=stool)\n");
    assert_eq!(named.plan().unwrap().to_string(), plain.plan().unwrap().to_string());
}

//! The valid example files (the repository's `examples/` and this crate's `tests/examples/`)
//! parse and elaborate without diagnostics, and print back stably.

mod common;

use catplan_lang::{load, parse, print, render_all, FileId, SourceMap};
use common::example_files;
use std::path::PathBuf;

fn check_clean(path: &PathBuf) -> catplan_lang::ast::File {
    let src = std::fs::read_to_string(path).expect("readable example");
    let mut sources = SourceMap::new();
    let file = sources.add(path.file_name().unwrap().to_string_lossy(), src.clone());
    let (ast, diags) = parse(file, &src);
    assert!(diags.is_empty(), "{}", render_all(&sources, &diags));
    ast
}

#[test]
fn examples_parse_cleanly() {
    let files = example_files();
    assert!(files.len() >= 5, "expected at least five examples, found {files:?}");
    for path in &files {
        check_clean(path);
    }
}

#[test]
fn examples_print_stably() {
    for path in &example_files() {
        let printed = print(&check_clean(path));
        let (again, diags) = parse(FileId(0), &printed);
        assert!(diags.is_empty(), "{}:\n{printed}\n{diags:?}", path.display());
        assert_eq!(print(&again), printed, "{}", path.display());
    }
}

#[test]
fn examples_elaborate_cleanly() {
    for path in &example_files() {
        let loaded = load(path).expect("readable example");
        assert!(loaded.diagnostics.is_empty(), "{}", render_all(&loaded.sources, &loaded.diagnostics));
        assert!(!loaded.module.items.is_empty(), "{} declares nothing", path.display());
        // Every example with a problem has its instance, rules and a goal.
        for p in &loaded.module.problems {
            assert!(loaded.module.instance(&p.init).is_some());
            assert!(p.rules.iter().all(|r| loaded.module.rule(r).is_some()));
        }
    }
}

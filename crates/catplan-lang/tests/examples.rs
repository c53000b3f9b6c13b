//! The valid example files parse without diagnostics, and print back stably.

use catplan_lang::{parse, print, render_all, FileId, SourceMap};
use std::path::PathBuf;

fn example_files() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/examples");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("tests/examples exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "cat"))
        .collect();
    files.sort();
    files
}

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

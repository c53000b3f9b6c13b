//! Snapshot tests of elaboration errors: each `tests/elab/NAME.cat` is semantically wrong
//! (it parses), and `tests/elab/snapshots/elab__NAME.snap` holds exactly what
//! `catplan_lang::render_all` prints for it: file, line and column, the source line with the
//! span underlined, what is wrong and a hint. `kitchen_schema.cat` is a correct schema the
//! others import.
//!
//! To update after an intended change: `INSTA_UPDATE=always cargo test -p catplan-lang --test
//! elab`, then read every changed snapshot.

use catplan_lang::{has_errors, load_source, parse, render_all, SourceMap};
use std::path::PathBuf;

/// Files that are meant to be correct (imported by the others).
const HELPERS: [&str; 1] = ["kitchen_schema"];

#[test]
fn elaboration_errors_render_as_snapshotted() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/elab");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/elab exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "cat"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 30, "the corpus shrank: {paths:?}");
    for path in paths {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let src = std::fs::read_to_string(&path).expect("readable file");
        // Every file parses: these are mistakes of meaning, not of syntax.
        let mut sources = SourceMap::new();
        let file = sources.add(format!("{name}.cat"), src.clone());
        let (_, parse_diags) = parse(file, &src);
        assert!(parse_diags.is_empty(), "{name}.cat does not parse:\n{}", render_all(&sources, &parse_diags));
        // Named relative to the crate (the tests' working directory), so imports resolve and
        // the snapshots do not depend on where the repository is.
        let loaded = load_source(format!("tests/elab/{name}.cat"), src);
        if HELPERS.contains(&name.as_str()) {
            assert!(loaded.diagnostics.is_empty(), "{}", render_all(&loaded.sources, &loaded.diagnostics));
            continue;
        }
        assert!(has_errors(&loaded.diagnostics), "{name}.cat elaborated without complaint");
        let rendered = render_all(&loaded.sources, &loaded.diagnostics);
        insta::with_settings!({ snapshot_path => "elab/snapshots", prepend_module_to_snapshot => true, omit_expression => true }, {
            insta::assert_snapshot!(name, rendered);
        });
    }
}

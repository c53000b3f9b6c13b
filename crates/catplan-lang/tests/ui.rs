//! Snapshot tests of rendered diagnostics: `tests/ui/NAME.cat` holds one mistake (except
//! `recovery.cat`, which holds several), and `tests/ui/snapshots/ui__NAME.snap` holds exactly
//! what `catplan_lang::render_all` prints for it.
//!
//! To update after an intended change, run
//! `INSTA_UPDATE=always cargo test -p catplan-lang --test ui` (or `cargo insta review`) and read
//! every changed snapshot: line and column right, caret under the right token, wording helpful.

use catplan_lang::{parse, render_all, SourceMap};
use std::path::PathBuf;

#[test]
fn ui_files_render_as_snapshotted() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/ui");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/ui exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "cat"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 12, "the corpus shrank: {paths:?}");
    for path in paths {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let src = std::fs::read_to_string(&path).expect("readable ui file");
        let mut sources = SourceMap::new();
        let file = sources.add(format!("{name}.cat"), src.clone());
        let (_, diagnostics) = parse(file, &src);
        assert!(!diagnostics.is_empty(), "{name}.cat parsed without complaint");
        let rendered = render_all(&sources, &diagnostics);
        insta::with_settings!({ snapshot_path => "ui/snapshots", prepend_module_to_snapshot => true, omit_expression => true }, {
            insta::assert_snapshot!(name, rendered);
        });
    }
}

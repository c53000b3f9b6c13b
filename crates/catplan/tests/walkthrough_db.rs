//! `docs/walkthrough-db.md` is true: every `$ catplan ...` line of its `console` blocks is run
//! in order, from a scratch directory with the kitchen example, and must print the lines that
//! follow it (stdout, then stderr), up to the log's timestamps and the search's timings. A
//! command whose expected output says `no longer applies` must exit 3, every other one 0.

mod console;

use std::path::Path;
use std::process::Command;

/// The text with timestamps as `<time>` and the search summary's figures dropped.
fn normalize(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with("lazy-gbfs / ") {
            out.push_str(line.split(':').next().unwrap_or(line));
        } else {
            out.push_str(&mask_times(line));
        }
        out.push('\n');
    }
    out
}

/// `2026-12-20T04:57:56.433Z` as `<time>`.
fn mask_times(line: &str) -> String {
    let shape = "dddd-dd-ddTdd:dd:dd.dddZ";
    let chars: Vec<char> = line.chars().collect();
    let fits = |at: usize| {
        shape
            .chars()
            .enumerate()
            .all(|(i, s)| chars.get(at + i).is_some_and(|&c| if s == 'd' { c.is_ascii_digit() } else { c == s }))
    };
    let (mut out, mut i) = (String::new(), 0);
    while i < chars.len() {
        if fits(i) {
            out.push_str("<time>");
            i += shape.len();
        } else {
            out.push(chars[i]);
            i += 1;
        }
    }
    out
}

#[test]
fn the_database_walkthrough_prints_what_it_says() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let doc = std::fs::read_to_string(repo.join("docs/walkthrough-db.md")).unwrap();
    let mut console_text = String::new();
    let mut inside = false;
    for line in doc.lines() {
        if line.starts_with("```") {
            inside = line.trim() == "```console";
        } else if inside {
            console_text.push_str(line);
            console_text.push('\n');
        }
    }
    let steps = console::sessions(&console_text);
    assert!(steps.len() >= 10, "the walkthrough lost its commands: {steps:?}");
    let dir = std::env::temp_dir().join(format!("catplan-walkthrough-db-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("examples/kitchen")).unwrap();
    std::fs::copy(repo.join("examples/kitchen/kitchen.cat"), dir.join("examples/kitchen/kitchen.cat")).unwrap();
    for (cmd, expected) in &steps {
        let mut words = cmd.split_whitespace();
        assert_eq!(words.next(), Some("catplan"), "{cmd}");
        let out = Command::new(env!("CARGO_BIN_EXE_catplan")).current_dir(&dir).args(words).output().unwrap();
        let printed = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
        let code = if expected.contains("no longer applies") { 3 } else { 0 };
        assert_eq!(out.status.code(), Some(code), "`{cmd}` exited otherwise: {printed}");
        assert_eq!(normalize(&printed), normalize(expected), "`{cmd}` printed something else");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn times_are_masked() {
    assert_eq!(mask_times("  2  2026-12-20T04:57:56.623Z  move"), "  2  <time>  move");
    assert_eq!(mask_times("no time 2026-12-20"), "no time 2026-12-20");
}

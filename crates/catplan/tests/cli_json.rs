//! The JSON subcommands `hom` and `rewrite`, run as a user would, checked against Catlab and
//! AlgebraicRewriting facts.
use std::process::Command;

fn catplan(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_catplan"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures"))
        .args(args)
        .output()
        .unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

#[test]
fn hom_lists_path3_into_path4_in_order() {
    let (code, out, _) = catplan(&["hom", "--schema", "graph.json", "path3.json", "path4.json"]);
    assert_eq!(code, 0);
    assert_eq!(out, "{\"V\":[1,2,3],\"E\":[1,2]}\n{\"V\":[2,3,4],\"E\":[2,3]}\n");
    let (_, out, _) = catplan(&["hom", "--schema", "graph.json", "--count", "path4.json", "path4.json"]);
    assert_eq!(out, "1\n");
    let (code, out, _) = catplan(&["hom", "--schema", "graph.json", "--iso", "--json", "path3.json", "path4.json"]);
    assert_eq!(code, 3);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "none");
}

#[test]
fn rewrite_adds_a_reverse_arrow() {
    let (code, out, err) = catplan(&[
        "rewrite",
        "--schema",
        "graph.json",
        "--rule",
        "reverse_rule.json",
        "span.json",
        "--match",
        "reverse_match.json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["V"].as_array().unwrap().len(), 3);
    let edges: Vec<(u64, u64)> =
        v["E"].as_array().unwrap().iter().map(|e| (e["src"].as_u64().unwrap(), e["tgt"].as_u64().unwrap())).collect();
    // Result is the span plus an arrow 1 -> 2 back (V=3, src=[1,1,2], tgt=[2,3,1] up to iso).
    assert_eq!(edges.len(), 3);
    assert!(edges.contains(&(2, 1)) && edges.contains(&(2, 3)) && edges.contains(&(1, 2)), "{edges:?}");
}

#[test]
fn rewrite_refuses_a_dangling_match() {
    let (code, _, err) = catplan(&[
        "rewrite",
        "--schema",
        "graph.json",
        "--rule",
        "delete_vertex_rule.json",
        "path3.json",
        "--match",
        "vertex1_match.json",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("dangling condition") && err.contains("`src`"), "{err}");
    // Without a match: every vertex of path3 has an edge, so no valid match exists.
    let (code, _, err) =
        catplan(&["rewrite", "--schema", "graph.json", "--rule", "delete_vertex_rule.json", "path3.json"]);
    assert_eq!(code, 3, "{err}");
}

#[test]
fn bad_input_names_the_file_and_place() {
    let (code, _, err) = catplan(&["hom", "--schema", "graph.json", "path3.json", "graph.json"]);
    assert_eq!(code, 1);
    assert!(err.contains("graph.json: at $.Ob: unknown table `Ob`"), "{err}");
    let (code, _, err) = catplan(&["hom", "--schema", "missing.json", "path3.json", "path4.json"]);
    assert_eq!(code, 1);
    assert!(err.contains("missing.json: cannot read"), "{err}");
    let (code, _, _) = catplan(&["hom", "--bogus"]);
    assert_eq!(code, 2);
}

//! Graphviz DOT: a schema as a graph (object types as boxes, attribute types as dashed
//! ellipses, morphisms and attributes as labelled arrows), and a state as its category of
//! elements (one box per element, named and typed, with its attribute values; one arrow per
//! element and morphism). A rule shows its I, K and O side by side.

use catplan_core::{CSet, Schema};
use catplan_lang::element_names;
use catplan_lang::names::pattern_names;
use std::fmt::Write;

/// Escapes a string for a DOT `"..."` string.
fn q(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => {}
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

const HEAD: &str = "  node [shape=box, fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\", fontsize=10];\n";

/// The schema as a graph.
pub fn schema(name: &str, s: &Schema) -> String {
    let mut out = format!("digraph {} {{\n  rankdir=BT;\n{HEAD}", q(name));
    for o in s.obs() {
        let _ = writeln!(out, "  {};", q(s.ob_name(o)));
    }
    for t in s.attrtypes() {
        let at = s.attrtype(t);
        let _ = writeln!(
            out,
            "  {} [shape=ellipse, style=dashed, label={}];",
            q(&format!("attrtype:{}", at.name)),
            q(&format!("{} ({})", at.name, at.ty))
        );
    }
    for h in s.homs() {
        let hom = s.hom(h);
        let _ = writeln!(out, "  {} -> {} [label={}];", q(s.ob_name(hom.dom)), q(s.ob_name(hom.codom)), q(&hom.name));
    }
    for a in s.attrs() {
        let at = s.attr(a);
        let t = &s.attrtype(at.codom).name;
        let _ = writeln!(
            out,
            "  {} -> {} [label={}, style=dashed];",
            q(s.ob_name(at.dom)),
            q(&format!("attrtype:{t}")),
            q(&at.name)
        );
    }
    out.push_str("}\n");
    out
}

/// The category of elements of a state.
pub fn state(name: &str, x: &CSet) -> String {
    let mut out = format!("digraph {} {{\n  rankdir=BT;\n{HEAD}", q(name));
    elements(&mut out, x, &element_names(x), "", "  ");
    out.push_str("}\n");
    out
}

/// A rule's I, K and O side by side, one cluster each (its negative conditions are left out).
pub fn rule(name: &str, lhs: &CSet, glue: &CSet, rhs: &CSet) -> String {
    let mut out = format!("digraph {} {{\n  rankdir=BT;\n  compound=true;\n{HEAD}", q(name));
    for (tag, title, x) in [("I", "I = keep + delete", lhs), ("K", "K = keep", glue), ("O", "O = keep + add", rhs)] {
        let _ = writeln!(out, "  subgraph {} {{\n    label={};", q(&format!("cluster_{tag}")), q(title));
        elements(&mut out, x, &pattern_names(x), &format!("{tag}:"), "    ");
        out.push_str("  }\n");
    }
    out.push_str("}\n");
    out
}

fn elements(out: &mut String, x: &CSet, names: &[Vec<String>], prefix: &str, indent: &str) {
    let s = x.schema();
    let id = |o: catplan_core::ObId, p: u32| q(&format!("{prefix}{}/{}", s.ob_name(o), p + 1));
    for o in s.obs() {
        for p in x.parts(o) {
            let mut label = format!("{} : {}", names[o.idx()][p as usize], s.ob_name(o));
            for &a in s.attrs_of(o) {
                let _ = write!(label, "\n{} = {}", s.attr(a).name, x.attr(p, a));
            }
            let _ = writeln!(out, "{indent}{} [label={}];", id(o, p), q(&label));
        }
    }
    for o in s.obs() {
        for p in x.parts(o) {
            for &h in s.homs_out(o) {
                let t = x.subpart(p, h);
                if t != catplan_core::UNDEF {
                    let _ = writeln!(
                        out,
                        "{indent}{} -> {} [label={}];",
                        id(o, p),
                        id(s.hom(h).codom, t),
                        q(&s.hom(h).name)
                    );
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn quotes() {
        assert_eq!(super::q("a \"b\"\\\nc"), "\"a \\\"b\\\"\\\\\\nc\"");
    }
}

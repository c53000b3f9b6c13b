//! Graphviz DOT: a schema as a graph (object types as boxes, attribute types as dashed
//! ellipses, morphisms and attributes as labelled arrows), and a state as its category of
//! elements (one box per element, named and typed, with its attribute values; one arrow per
//! element and morphism). A rule shows its I, K and O side by side.
//!
//! Also the DOT writing that [`gv`](super::gv)'s styled pictures share: quoting, the graph's
//! frame, element ids and labels, and the arrows of the morphisms.

use catplan_core::{CSet, ObId, Schema};
use catplan_lang::element_names;
use catplan_lang::names::pattern_names;
use std::fmt::Write;

/// Quotes and escapes a string as a DOT `"..."` string.
pub(crate) fn q(s: &str) -> String {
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

/// A bottom-to-top `digraph` named `name`: `rankdir=BT;`, then the statements `head`, then
/// what `body` writes.
pub(crate) fn digraph(name: &str, head: &str, body: impl FnOnce(&mut String)) -> String {
    let mut out = format!("digraph {} {{\n  rankdir=BT;\n{head}", q(name));
    body(&mut out);
    out.push_str("}\n");
    out
}

/// One labelled arrow for each morphism of a schema, between its object types' nodes.
pub(crate) fn schema_homs(out: &mut String, s: &Schema) {
    for h in s.homs() {
        let hom = s.hom(h);
        let _ = writeln!(out, "  {} -> {} [label={}];", q(s.ob_name(hom.dom)), q(s.ob_name(hom.codom)), q(&hom.name));
    }
}

/// The DOT id of part `p` of type `o`: `"{prefix}{type}/{p + 1}"`.
pub(crate) fn element_id(s: &Schema, prefix: &str, o: ObId, p: u32) -> String {
    q(&format!("{prefix}{}/{}", s.ob_name(o), p + 1))
}

/// `title`, then a line `attr = value` for each attribute of part `p` of type `o`.
pub(crate) fn element_label(x: &CSet, o: ObId, p: u32, title: String) -> String {
    let s = x.schema();
    let mut label = title;
    for &a in s.attrs_of(o) {
        let _ = write!(label, "\n{} = {}", s.attr(a).name, x.attr(p, a));
    }
    label
}

/// One labelled arrow, at `indent`, for each part and each morphism defined on it.
pub(crate) fn hom_edges(out: &mut String, x: &CSet, prefix: &str, indent: &str) {
    let s = x.schema();
    for o in s.obs() {
        for p in x.parts(o) {
            for &h in s.homs_out(o) {
                let t = x.subpart(p, h);
                if t != catplan_core::UNDEF {
                    let _ = writeln!(
                        out,
                        "{indent}{} -> {} [label={}];",
                        element_id(s, prefix, o, p),
                        element_id(s, prefix, s.hom(h).codom, t),
                        q(&s.hom(h).name)
                    );
                }
            }
        }
    }
}

const HEAD: &str = "  node [shape=box, fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\", fontsize=10];\n";

/// The schema as a graph.
pub fn schema(name: &str, s: &Schema) -> String {
    digraph(name, HEAD, |out| schema_body(out, s))
}

fn schema_body(out: &mut String, s: &Schema) {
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
    schema_homs(out, s);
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
}

/// The category of elements of a state.
pub fn state(name: &str, x: &CSet) -> String {
    digraph(name, HEAD, |out| elements(out, x, &element_names(x), "", "  "))
}

/// A rule's I, K and O side by side, one cluster each (its negative conditions are left out).
pub fn rule(name: &str, lhs: &CSet, glue: &CSet, rhs: &CSet) -> String {
    digraph(name, &format!("  compound=true;\n{HEAD}"), |out| {
        for (tag, title, x) in [("I", "I = keep + delete", lhs), ("K", "K = keep", glue), ("O", "O = keep + add", rhs)]
        {
            let _ = writeln!(out, "  subgraph {} {{\n    label={};", q(&format!("cluster_{tag}")), q(title));
            elements(out, x, &pattern_names(x), &format!("{tag}:"), "    ");
            out.push_str("  }\n");
        }
    })
}

fn elements(out: &mut String, x: &CSet, names: &[Vec<String>], prefix: &str, indent: &str) {
    let s = x.schema();
    for o in s.obs() {
        for p in x.parts(o) {
            let label = element_label(x, o, p, format!("{} : {}", names[o.idx()][p as usize], s.ob_name(o)));
            let _ = writeln!(out, "{indent}{} [label={}];", element_id(s, prefix, o, p), q(&label));
        }
    }
    hom_edges(out, x, prefix, indent);
}

#[cfg(test)]
mod tests {
    #[test]
    fn quotes() {
        assert_eq!(super::q("a \"b\"\\\nc"), "\"a \\\"b\\\"\\\\\\nc\"");
    }
}

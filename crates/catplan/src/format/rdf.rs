//! RDF of the category of elements of a state (one node per element, one triple per element
//! and morphism or attribute), and of a schema (its vocabulary), as N-Triples or Turtle,
//! written by hand with the escapes both formats require.
//!
//! # IRIs
//! - an element: `urn:catplan:<instance>/<Ob>/<name>`, where `<name>` is its label or the
//!   name it takes from a labelled element through an is-a morphism (`counter` for the `Thing`
//!   of `counter : Countertop`), else its 1-based id in its table;
//! - an object type, morphism or attribute: `urn:catplan:schema/<Schema>#<name>`;
//! - an element's type is `rdf:type` of its object type; its label, if it has one,
//!   `rdfs:label`; a morphism's triple points at the target element; an attribute's holds a
//!   literal (`xsd:string`, `xsd:integer`, `xsd:double`, `xsd:boolean`), or a blank node
//!   `_:<AttrType>_v<n>` for the attribute variable `n` (1-based) when the value is unknown.
//!
//! Characters outside `A-Z a-z 0-9 _ - . ~` in names are percent-encoded (UTF-8).

use catplan_core::{CSet, ObId, Schema, Value, ValueType};
use catplan_lang::element_names;
use std::fmt::Write;

const RDF: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
const RDFS: &str = "http://www.w3.org/2000/01/rdf-schema#";
const XSD: &str = "http://www.w3.org/2001/XMLSchema#";

/// The object of a triple.
#[derive(Clone, Debug, PartialEq)]
enum Obj {
    Iri(String),
    Blank(String),
    Lit(String, String),
}

/// One triple: subject IRI, predicate IRI, object.
type Triple = (String, String, Obj);

/// The IRI of an element of instance `instance`.
pub fn element_iri(instance: &str, ob: &str, name: &str) -> String {
    format!("urn:catplan:{}/{}/{}", encode(instance), encode(ob), encode(name))
}

/// The IRI of a name of schema `schema`.
pub fn schema_iri(schema: &str, name: &str) -> String {
    format!("urn:catplan:schema/{}#{}", encode(schema), encode(name))
}

/// Percent-encodes everything but unreserved characters.
fn encode(s: &str) -> String {
    let mut out = String::new();
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"_-.~".contains(&b) {
            out.push(b as char);
        } else {
            let _ = write!(out, "%{b:02X}");
        }
    }
    out
}

fn instance_triples(instance: &str, schema: &str, x: &CSet) -> Vec<Triple> {
    let s = x.schema();
    let names = element_names(x);
    // Names must be unique within a table to serve in IRIs; otherwise use the id.
    let local: Vec<Vec<String>> = s
        .obs()
        .map(|o| {
            let col = &names[o.idx()];
            col.iter()
                .enumerate()
                .map(|(p, n)| {
                    let unique = col.iter().filter(|m| *m == n).count() == 1;
                    if n.starts_with('#') || !unique {
                        (p + 1).to_string()
                    } else {
                        n.clone()
                    }
                })
                .collect()
        })
        .collect();
    let iri = |o: catplan_core::ObId, p: u32| element_iri(instance, s.ob_name(o), &local[o.idx()][p as usize]);
    let mut out = Vec::new();
    for o in s.obs() {
        for p in x.parts(o) {
            let subj = iri(o, p);
            out.push((subj.clone(), format!("{RDF}type"), Obj::Iri(schema_iri(schema, s.ob_name(o)))));
            if let Some(l) = x.label(o, p) {
                out.push((subj.clone(), format!("{RDFS}label"), Obj::Lit(l.to_string(), format!("{XSD}string"))));
            }
            for &h in s.homs_out(o) {
                let t = x.subpart(p, h);
                if t == catplan_core::UNDEF {
                    continue;
                }
                out.push((subj.clone(), schema_iri(schema, &s.hom(h).name), Obj::Iri(iri(s.hom(h).codom, t))));
            }
            for &a in s.attrs_of(o) {
                let t = s.attr_codom(a);
                let obj = match x.attr(p, a) {
                    Value::Var(i) => Obj::Blank(format!("{}_v{}", blank_name(&s.attrtype(t).name), i + 1)),
                    v => literal(v),
                };
                out.push((subj.clone(), schema_iri(schema, &s.attr(a).name), obj));
            }
        }
    }
    out
}

fn schema_triples(schema: &str, s: &Schema) -> Vec<Triple> {
    let mut out = Vec::new();
    let ty = |n: &str| (schema_iri(schema, n), format!("{RDF}type"));
    let label =
        |n: &str| (schema_iri(schema, n), format!("{RDFS}label"), Obj::Lit(n.to_string(), format!("{XSD}string")));
    for o in s.obs() {
        let n = s.ob_name(o);
        let (a, b) = ty(n);
        out.push((a, b, Obj::Iri(format!("{RDFS}Class"))));
        out.push(label(n));
    }
    // A morphism or an attribute: a property with its domain and range.
    let property = |name: &str, dom: ObId, range: String| {
        let (a, b) = ty(name);
        [
            (a.clone(), b, Obj::Iri(format!("{RDF}Property"))),
            label(name),
            (a.clone(), format!("{RDFS}domain"), Obj::Iri(schema_iri(schema, s.ob_name(dom)))),
            (a, format!("{RDFS}range"), Obj::Iri(range)),
        ]
    };
    for h in s.homs() {
        let hom = s.hom(h);
        out.extend(property(&hom.name, hom.dom, schema_iri(schema, s.ob_name(hom.codom))));
    }
    for at in s.attrs() {
        let attr = s.attr(at);
        let range = match s.attrtype(attr.codom).ty {
            ValueType::String => format!("{XSD}string"),
            ValueType::Int => format!("{XSD}integer"),
            ValueType::Float => format!("{XSD}double"),
            ValueType::Bool => format!("{XSD}boolean"),
            ValueType::Any => format!("{RDFS}Literal"),
        };
        out.extend(property(&attr.name, attr.dom, range));
    }
    out
}

fn blank_name(s: &str) -> String {
    s.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect()
}

fn literal(v: &Value) -> Obj {
    match v {
        Value::Str(s) => Obj::Lit(s.to_string(), format!("{XSD}string")),
        Value::Int(i) => Obj::Lit(i.to_string(), format!("{XSD}integer")),
        Value::Float(f) => {
            let lex = if f.is_nan() {
                "NaN".to_string()
            } else if f.is_infinite() {
                if *f > 0.0 { "INF" } else { "-INF" }.to_string()
            } else {
                format!("{f:?}")
            };
            Obj::Lit(lex, format!("{XSD}double"))
        }
        Value::Bool(b) => Obj::Lit(b.to_string(), format!("{XSD}boolean")),
        Value::Var(i) => Obj::Blank(format!("v{}", i + 1)),
    }
}

/// Escapes a string for an N-Triples or Turtle `"..."` literal.
fn escape(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\u{8}' => out.push_str("\\b"),
            '\u{c}' => out.push_str("\\f"),
            c if (c as u32) < 0x20 || c == '\u{7f}' => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out
}

fn nt_object(o: &Obj) -> String {
    match o {
        Obj::Iri(i) => format!("<{i}>"),
        Obj::Blank(b) => format!("_:{b}"),
        Obj::Lit(l, dt) if dt == &format!("{XSD}string") => format!("\"{}\"", escape(l)),
        Obj::Lit(l, dt) => format!("\"{}\"^^<{dt}>", escape(l)),
    }
}

fn ntriples(triples: &[Triple]) -> String {
    let mut out = String::new();
    for (s, p, o) in triples {
        let _ = writeln!(out, "<{s}> <{p}> {} .", nt_object(o));
    }
    out
}

/// A Turtle term for an IRI: a prefixed name where the local part allows it.
fn ttl_iri(i: &str, prefixes: &[(&str, String)]) -> String {
    if i == format!("{RDF}type") {
        return "a".into();
    }
    for (p, ns) in prefixes {
        if let Some(local) = i.strip_prefix(ns.as_str()) {
            let ok = !local.is_empty()
                && local.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                && !local.starts_with('_');
            if ok {
                return format!("{p}:{local}");
            }
        }
    }
    format!("<{i}>")
}

fn turtle(triples: &[Triple], schema: &str) -> String {
    let prefixes: Vec<(&str, String)> = vec![
        ("rdf", RDF.to_string()),
        ("rdfs", RDFS.to_string()),
        ("xsd", XSD.to_string()),
        ("s", format!("urn:catplan:schema/{}#", encode(schema))),
    ];
    let mut out = String::new();
    for (p, ns) in &prefixes {
        let _ = writeln!(out, "@prefix {p}: <{ns}> .");
    }
    let mut i = 0;
    while i < triples.len() {
        let subj = &triples[i].0;
        let group: Vec<&Triple> = triples[i..].iter().take_while(|t| &t.0 == subj).collect();
        let _ = writeln!(out, "\n{}", ttl_iri(subj, &prefixes));
        for (k, (_, p, o)) in group.iter().enumerate() {
            let obj = match o {
                Obj::Iri(x) => ttl_iri(x, &prefixes),
                Obj::Blank(b) => format!("_:{b}"),
                Obj::Lit(l, dt) if dt == &format!("{XSD}string") => format!("\"{}\"", escape(l)),
                Obj::Lit(l, dt) => format!("\"{}\"^^{}", escape(l), ttl_iri(dt, &prefixes)),
            };
            let end = if k + 1 == group.len() { " ." } else { " ;" };
            let _ = writeln!(out, "    {} {obj}{end}", ttl_iri(p, &prefixes));
        }
        i += group.len();
    }
    out
}

/// The category of elements of `x` (an instance named `instance` of schema `schema`) as
/// N-Triples, one triple a line.
pub fn instance_ntriples(instance: &str, schema: &str, x: &CSet) -> String {
    ntriples(&instance_triples(instance, schema, x))
}

/// The same triples as Turtle, grouped by subject.
pub fn instance_turtle(instance: &str, schema: &str, x: &CSet) -> String {
    turtle(&instance_triples(instance, schema, x), schema)
}

/// A schema's vocabulary (classes and properties with domains and ranges) as N-Triples.
pub fn schema_ntriples(schema: &str, s: &Schema) -> String {
    ntriples(&schema_triples(schema, s))
}

/// A schema's vocabulary as Turtle.
pub fn schema_turtle(schema: &str, s: &Schema) -> String {
    turtle(&schema_triples(schema, s), schema)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes() {
        assert_eq!(escape("a\"b\\c\nd\u{1}é"), "a\\\"b\\\\c\\nd\\u0001é");
        assert_eq!(encode("Thing 1/é"), "Thing%201%2F%C3%A9");
        assert_eq!(element_iri("start", "Thing", "bread"), "urn:catplan:start/Thing/bread");
        assert_eq!(schema_iri("Kitchen", "loaf_is"), "urn:catplan:schema/Kitchen#loaf_is");
    }
}

//! The category of elements of a C-set: one node per part, one arrow per (part, morphism),
//! and, for attributes, one edge to a value — the knowledge-graph (RDF) view of a state.

use crate::cset::{CSet, Part};
use crate::morphism::Morphism;
use crate::schema::{AttrId, HomId, ObId};
use crate::value::Value;

/// What a triple says about its subject.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Predicate {
    /// The subject is a part of this object type (`rdf:type`).
    Type(ObId),
    /// The subject maps along this morphism to the object.
    Hom(HomId),
    /// The subject has this attribute value.
    Attr(AttrId),
}

/// The object of a triple: a part or a value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Node {
    /// A part.
    Part(ObId, Part),
    /// A data value (or attribute variable).
    Value(Value),
    /// An object type (for type triples).
    Type(ObId),
}

/// One (subject, predicate, object) statement.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Triple {
    /// The part the statement is about.
    pub subject: (ObId, Part),
    /// What is said.
    pub predicate: Predicate,
    /// The other end.
    pub object: Node,
}

/// The category of elements: its objects (every part) and generating arrows (one per part
/// and morphism out of its type, `(hom, source part, target part)`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Elements {
    /// The elements, by object type in schema order.
    pub objects: Vec<(ObId, Part)>,
    /// The generating arrows.
    pub arrows: Vec<(HomId, Part, Part)>,
}

/// Returns the category of elements of `x`.
pub fn elements(x: &CSet) -> Elements {
    let s = x.schema();
    let objects = s.obs().flat_map(|o| x.parts(o).map(move |p| (o, p))).collect();
    let arrows =
        s.homs().flat_map(|h| x.hom_column(h).iter().enumerate().map(move |(p, &y)| (h, p as Part, y))).collect();
    Elements { objects, arrows }
}

/// A homomorphism's map of categories of elements: where each element and each generating
/// arrow of the domain goes, as indices into the codomain's [`Elements`] lists.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ElementsMap {
    /// Per element of the domain (in [`Elements::objects`] order), its image's index.
    pub objects: Vec<usize>,
    /// Per arrow of the domain (in [`Elements::arrows`] order), its image's index.
    pub arrows: Vec<usize>,
}

/// Returns the map of categories of elements induced by a homomorphism `f : dom -> codom`
/// (Catlab's `elements(f)`): part `x` goes to `f(x)`, the arrow `(h, x)` to `(h, f(x))`.
pub fn elements_of_morphism(dom: &CSet, codom: &CSet, f: &Morphism) -> ElementsMap {
    let s = dom.schema();
    let mut ob_offset = Vec::new();
    let mut n = 0;
    for o in s.obs() {
        ob_offset.push(n);
        n += codom.n_parts(o) as usize;
    }
    let mut hom_offset = Vec::new();
    let mut n = 0;
    for h in s.homs() {
        hom_offset.push(n);
        n += codom.n_parts(s.hom(h).dom) as usize;
    }
    ElementsMap {
        objects: s
            .obs()
            .flat_map(|o| dom.parts(o).map(move |x| (o, x)))
            .map(|(o, x)| ob_offset[o.idx()] + f.at(o, x) as usize)
            .collect(),
        arrows: s
            .homs()
            .flat_map(|h| dom.parts(s.hom(h).dom).map(move |x| (h, x)))
            .map(|(h, x)| hom_offset[h.idx()] + f.at(s.hom(h).dom, x) as usize)
            .collect(),
    }
}

/// Returns the triples of `x`: a type triple per part, a triple per morphism arrow and one per
/// attribute value, in a fixed order (part by part).
pub fn triples(x: &CSet) -> Vec<Triple> {
    let s = x.schema();
    let mut out = Vec::new();
    for o in s.obs() {
        for p in x.parts(o) {
            out.push(Triple { subject: (o, p), predicate: Predicate::Type(o), object: Node::Type(o) });
            for &h in s.homs_out(o) {
                out.push(Triple {
                    subject: (o, p),
                    predicate: Predicate::Hom(h),
                    object: Node::Part(s.hom(h).codom, x.subpart(p, h)),
                });
            }
            for &a in s.attrs_of(o) {
                out.push(Triple {
                    subject: (o, p),
                    predicate: Predicate::Attr(a),
                    object: Node::Value(x.attr(p, a).clone()),
                });
            }
        }
    }
    out
}

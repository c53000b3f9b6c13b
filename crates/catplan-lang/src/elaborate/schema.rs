//! Schemas: `schema NAME [extends A, B] { ob, hom, attrtype, attr, eq, unique }` to a
//! [`catplan_core::Schema`], checking names, types and equations. Declarations may come in any
//! order; extended schemas are elaborated first, wherever they are declared.

use super::context::{article, quoted_list, Cx};
use super::module::{ItemKind, Items, Module, SchemaDef};
use crate::ast::{self, Item, PrimType, SchemaDecl};
use crate::diagnostic::{codes, Diagnostic};
use crate::span::Span;
use crate::suggest::did_you_mean;
use catplan_core::schema::PathEnd;
use catplan_core::{AttrId, ObId, Path, Schema, SchemaBuilder, SchemaError, ValueType};
use std::collections::HashMap;
use std::sync::Arc;

/// Elaborates every schema among `items` into `module.schemas`, in source order.
pub(crate) fn elaborate_all(cx: &mut Cx<'_>, items: &mut Items<'_>, all: &[&Item], module: &mut Module) {
    let asts: Vec<&ast::Schema> =
        all.iter().filter_map(|i| if let Item::Schema(s) = i { Some(s) } else { None }).collect();
    let mut pass = Pass { items, state: HashMap::new(), done: Vec::new() };
    for s in &asts {
        pass.get(cx, s);
    }
    let Pass { done, .. } = pass;
    let mut done = done;
    // Source order, not dependency order.
    let pos: HashMap<&str, usize> = asts.iter().enumerate().map(|(i, s)| (s.name.text.as_str(), i)).collect();
    done.sort_by_key(|d| pos.get(d.name.as_str()).copied().unwrap_or(usize::MAX));
    module.schemas = done;
}

enum State {
    InProgress,
    Done(Arc<Schema>),
    Failed,
}

struct Pass<'i, 'a> {
    items: &'i mut Items<'a>,
    state: HashMap<String, State>,
    done: Vec<SchemaDef>,
}

impl Pass<'_, '_> {
    /// Elaborates `s` if not yet done; `None` if it failed (reported) or is in a cycle.
    fn get(&mut self, cx: &mut Cx<'_>, s: &ast::Schema) -> Option<Arc<Schema>> {
        match self.state.get(&s.name.text) {
            Some(State::Done(a)) => return Some(a.clone()),
            Some(State::Failed | State::InProgress) => return None,
            None => {}
        }
        self.state.insert(s.name.text.clone(), State::InProgress);
        let result = self.elaborate(cx, s);
        match &result {
            Some(schema) => {
                self.state.insert(s.name.text.clone(), State::Done(schema.clone()));
                self.done.push(SchemaDef {
                    name: s.name.text.clone(),
                    extends: s.extends.iter().map(|e| e.text.clone()).collect(),
                    schema: schema.clone(),
                    derived: Arc::new(catplan_core::DerivedRelations::none(schema.clone())),
                    span: s.name.span,
                });
            }
            None => {
                self.state.insert(s.name.text.clone(), State::Failed);
                self.items.failed.insert(s.name.text.clone());
            }
        }
        result
    }

    fn elaborate(&mut self, cx: &mut Cx<'_>, s: &ast::Schema) -> Option<Arc<Schema>> {
        let mut bases = Vec::new();
        let mut ok = true;
        for ext in &s.extends {
            match self.base(cx, s, ext) {
                Some(b) => bases.push((ext, b)),
                None => ok = false,
            }
        }
        if !ok {
            return None;
        }
        let incomplete = s.decls.iter().any(|d| matches!(d, SchemaDecl::Error(_)))
            || s.extends.iter().any(|e| self.items.incomplete.contains(&e.text));
        if incomplete {
            self.items.incomplete.insert(s.name.text.clone());
        }
        let mut b = Body { builder: SchemaBuilder::new(), declared: HashMap::new(), quiet: incomplete, ok: true };
        for (ext, base) in &bases {
            if let Err(SchemaError::Duplicate { kind, name }) = b.builder.include(base) {
                let others: Vec<&str> = s.extends.iter().map(|e| e.text.as_str()).filter(|n| *n != ext.text).collect();
                let d = Diagnostic::error(
                    codes::EXTENDS_CONFLICT,
                    format!("`{}` declares the {kind} `{name}` differently from {}", ext.text, quoted_list(&others)),
                    ext.span,
                    format!("conflicts over `{name}`"),
                )
                .with_note("a name declared by several extended schemas must mean the same in each");
                cx.report(d);
                b.ok = false;
            }
        }
        for decl in &s.decls {
            if let SchemaDecl::Ob(o) = decl {
                for name in &o.names {
                    let r = b.builder.add_ob(&name.text);
                    b.declared_or_dup(cx, name, r.map(|_| ()));
                }
            }
        }
        for decl in &s.decls {
            if let SchemaDecl::AttrType(t) = decl {
                let ty = match t.prim {
                    PrimType::String => ValueType::String,
                    PrimType::Int => ValueType::Int,
                    PrimType::Float => ValueType::Float,
                    PrimType::Bool => ValueType::Bool,
                };
                let r = b.builder.add_attrtype(&t.name.text, ty);
                b.declared_or_dup(cx, &t.name, r.map(|_| ()));
            }
        }
        for decl in &s.decls {
            match decl {
                SchemaDecl::Hom(h) => b.hom(cx, h),
                SchemaDecl::Attr(a) => b.attr(cx, a),
                _ => {}
            }
        }
        for decl in &s.decls {
            match decl {
                SchemaDecl::Eq(e) => b.equation(cx, e),
                SchemaDecl::Unique(u) => b.unique(cx, u),
                _ => {}
            }
        }
        b.ok.then(|| Arc::new(b.builder.build()))
    }

    /// The schema `ext` that `s` extends, reporting unknown names and cycles.
    fn base(&mut self, cx: &mut Cx<'_>, s: &ast::Schema, ext: &ast::Ident) -> Option<Arc<Schema>> {
        let target = match self.items.by_name.get(ext.text.as_str()) {
            Some((ItemKind::Schema, Item::Schema(t))) => t,
            _ => {
                self.items.report_unknown(cx, ext, ItemKind::Schema, codes::UNKNOWN_SCHEMA);
                return None;
            }
        };
        if matches!(self.state.get(&ext.text), Some(State::InProgress)) {
            let d = Diagnostic::error(
                codes::EXTENDS_CYCLE,
                format!("schema `{}` extends itself through `{}`", s.name.text, ext.text),
                ext.span,
                "this closes the cycle",
            )
            .with_help("a schema can only extend schemas that do not extend it");
            cx.report(d);
            return None;
        }
        self.get(cx, target)
    }
}

/// A schema body being built.
struct Body {
    builder: SchemaBuilder,
    /// Where each name of this body was declared.
    declared: HashMap<String, Span>,
    /// Leave unknown names unreported (some declaration did not parse).
    quiet: bool,
    ok: bool,
}

impl Body {
    fn s(&self) -> &Schema {
        self.builder.current()
    }

    /// Records a declaration, or reports the name as taken.
    fn declared_or_dup(&mut self, cx: &mut Cx<'_>, name: &ast::Ident, r: Result<(), SchemaError>) {
        if r.is_ok() {
            self.declared.insert(name.text.clone(), name.span);
            return;
        }
        self.ok = false;
        let mut d = Diagnostic::error(
            codes::DUPLICATE_DECL,
            format!("`{}` is declared twice", name.text),
            name.span,
            "declared again here",
        );
        d = match self.declared.get(&name.text) {
            Some(&first) => d.with_secondary(first, "first declared here"),
            None => d.with_note("an extended schema already declares it"),
        };
        cx.report(d.with_help("object types, morphisms, attribute types and attributes share one namespace"));
    }

    fn ob(&mut self, cx: &mut Cx<'_>, name: &ast::Ident, role: &str) -> Option<ObId> {
        if let Some(o) = self.s().ob_by_name(&name.text) {
            return Some(o);
        }
        self.ok = false;
        if self.quiet {
            return None;
        }
        let mut d = Diagnostic::error(
            codes::UNKNOWN_OBJECT,
            format!("unknown object type `{}`", name.text),
            name.span,
            format!("not an object type ({role})"),
        );
        if self.s().attrtype_by_name(&name.text).is_some() {
            d = d
                .with_help(format!("`{}` is an attribute type; a column of values is declared with `attr`", name.text));
        } else if let Some(sug) = did_you_mean(&name.text, self.s().ob_names()) {
            d = d.with_help(format!("did you mean `{sug}`?"));
        } else {
            d = d.with_help(format!("declare it with `ob {}`", name.text));
        }
        cx.report(d);
        None
    }

    fn hom(&mut self, cx: &mut Cx<'_>, h: &ast::HomDecl) {
        if self.s().ob_by_name(&h.codom.text).is_none() && self.s().attrtype_by_name(&h.codom.text).is_some() {
            self.ok = false;
            let d = Diagnostic::error(
                codes::UNKNOWN_OBJECT,
                format!("`{}` is an attribute type, not an object type", h.codom.text),
                h.codom.span,
                "a morphism must point at an object type",
            )
            .with_help(format!(
                "declare a column of values with `attr {} : {} -> {}`",
                names(&h.names),
                h.dom.text,
                h.codom.text
            ));
            cx.report(d);
            return;
        }
        let dom = self.ob(cx, &h.dom, "the domain");
        let codom = self.ob(cx, &h.codom, "the codomain");
        let (Some(dom), Some(codom)) = (dom, codom) else { return };
        for name in &h.names {
            let r = self.builder.add_hom(&name.text, dom, codom);
            self.declared_or_dup(cx, name, r.map(|_| ()));
        }
    }

    fn attr(&mut self, cx: &mut Cx<'_>, a: &ast::AttrDecl) {
        let dom = self.ob(cx, &a.dom, "the domain");
        let codom = match self.s().attrtype_by_name(&a.codom.text) {
            Some(t) => Some(t),
            None => {
                self.ok = false;
                if !self.quiet {
                    let mut d = Diagnostic::error(
                        codes::UNKNOWN_ATTRTYPE,
                        format!("unknown attribute type `{}`", a.codom.text),
                        a.codom.span,
                        "not an attribute type",
                    );
                    if self.s().ob_by_name(&a.codom.text).is_some() {
                        d = d.with_help(format!(
                            "`{}` is an object type; a morphism to it is declared with `hom {} : {} -> {}`",
                            a.codom.text,
                            names(&a.names),
                            a.dom.text,
                            a.codom.text
                        ));
                    } else if let Some(sug) =
                        did_you_mean(&a.codom.text, self.s().attrtypes().map(|t| self.s().attrtype(t).name.clone()))
                    {
                        d = d.with_help(format!("did you mean `{sug}`?"));
                    } else {
                        d = d.with_help(format!(
                            "declare it with `attrtype {} = String` (or Int, Float, Bool)",
                            a.codom.text
                        ));
                    }
                    cx.report(d);
                }
                None
            }
        };
        let (Some(dom), Some(codom)) = (dom, codom) else { return };
        for name in &a.names {
            let r = self.builder.add_attr(&name.text, dom, codom);
            self.declared_or_dup(cx, name, r.map(|_| ()));
        }
    }

    fn unique(&mut self, cx: &mut Cx<'_>, u: &ast::UniqueDecl) {
        let Some(ob) = self.ob(cx, &u.ob, "the relation") else { return };
        let mut legs = Vec::new();
        for leg in &u.legs {
            match self.s().hom_by_name(&leg.text) {
                Some(h) if self.s().hom(h).dom == ob => legs.push(h),
                found => {
                    self.ok = false;
                    if self.quiet && found.is_none() {
                        continue;
                    }
                    let s = self.s();
                    let outs: Vec<&str> = s.homs_out(ob).iter().map(|&h| s.hom(h).name.as_str()).collect();
                    let mut d = Diagnostic::error(
                        codes::BAD_UNIQUE,
                        format!("`{}` is not a morphism out of `{}`", leg.text, u.ob.text),
                        leg.span,
                        "not a leg of this relation",
                    );
                    d = match did_you_mean(&leg.text, &outs) {
                        Some(sug) => d.with_help(format!("did you mean `{sug}`?")),
                        None if outs.is_empty() => d.with_note(format!("`{}` has no morphisms out of it", u.ob.text)),
                        None => d.with_note(format!("the morphisms out of `{}` are {}", u.ob.text, quoted_list(&outs))),
                    };
                    cx.report(d);
                }
            }
        }
        if legs.len() == u.legs.len() {
            let _ = self.builder.add_unique(ob, legs);
        }
    }

    fn equation(&mut self, cx: &mut Cx<'_>, e: &ast::EqDecl) {
        let start = match &e.domain {
            Some(d) => self.ob(cx, d, "the equation's domain"),
            None => self.first_dom(&e.lhs).or_else(|| self.first_dom(&e.rhs)),
        };
        let Some(start) = start else {
            self.ok = false;
            if !self.quiet {
                let d = Diagnostic::error(
                    codes::BAD_SCHEMA_EQUATION,
                    format!("cannot tell where equation `{}` starts", e.name.text),
                    e.lhs.span.to(e.rhs.span),
                    "neither side starts with a declared morphism",
                )
                .with_help(format!(
                    "name the domain: `eq {}: Object: {} = {}`",
                    e.name.text,
                    cx.text(e.lhs.span),
                    cx.text(e.rhs.span)
                ));
                cx.report(d);
            }
            return;
        };
        let lhs = self.path(cx, &e.lhs, start);
        let rhs = self.path(cx, &e.rhs, start);
        let (Some(lhs), Some(rhs)) = (lhs, rhs) else {
            self.ok = false;
            return;
        };
        let (le, re) = (self.s().path_end(&lhs), self.s().path_end(&rhs));
        if le != re {
            self.ok = false;
            let s = self.s();
            let d = Diagnostic::error(
                codes::BAD_SCHEMA_EQUATION,
                format!("the sides of equation `{}` end at different places", e.name.text),
                e.rhs.span,
                format!("ends at `{}`", end_name(s, re)),
            )
            .with_secondary(e.lhs.span, format!("ends at `{}`", end_name(s, le)))
            .with_note("both sides of a path equation start at one object and end at one object or attribute type");
            cx.report(d);
            return;
        }
        let _ = self.builder.add_equation(Some(&e.name.text), lhs, rhs);
    }

    /// The domain of a path's first morphism or attribute, if it names one.
    fn first_dom(&self, p: &ast::Path) -> Option<ObId> {
        let first = &p.segments.first()?.text;
        let s = self.s();
        s.hom_by_name(first).map(|h| s.hom(h).dom).or_else(|| s.attr_by_name(first).map(|a| s.attr(a).dom))
    }

    /// Resolves a side of a schema equation starting at `start`; `id` is the empty path.
    fn path(&mut self, cx: &mut Cx<'_>, p: &ast::Path, start: ObId) -> Option<Path> {
        let s = self.builder.current();
        let mut path = Path { start, homs: Vec::new(), attr: None };
        if p.segments.len() == 1 && p.segments[0].text == "id" && s.hom_by_name("id").is_none() {
            return Some(path);
        }
        let mut at = start;
        for (i, seg) in p.segments.iter().enumerate() {
            if let Some(a) = path.attr {
                cx.report(after_attribute(s, a, seg.span));
                return None;
            }
            let (dom, next) = if let Some(h) = s.hom_by_name(&seg.text) {
                (s.hom(h).dom, Some(h))
            } else if let Some(a) = s.attr_by_name(&seg.text) {
                path.attr = Some(a);
                (s.attr(a).dom, None)
            } else {
                if !self.quiet {
                    let mut d = Diagnostic::error(
                        codes::UNKNOWN_ARROW,
                        format!("unknown morphism or attribute `{}`", seg.text),
                        seg.span,
                        "not declared",
                    );
                    let local = arrows_from(s, at);
                    let all: Vec<String> = s.arrow_names().map(String::from).collect();
                    if s.ob_by_name(&seg.text).is_some() {
                        d = d.with_help(format!(
                            "`{0}` is an object type; the identity path is written `id`, with the domain named: `eq Name: {0}: ... = id`",
                            seg.text
                        ));
                    } else if let Some(sug) = did_you_mean(&seg.text, local.iter().chain(&all)) {
                        d = d.with_help(format!("did you mean `{sug}`?"));
                    }
                    cx.report(d);
                }
                return None;
            };
            if dom != at {
                let what = if i == 0 { "the equation's domain".to_string() } else { format!("`{}`", prefix(p, i)) };
                let d = Diagnostic::error(
                    codes::BAD_SCHEMA_EQUATION,
                    format!("`{}` starts at `{}`, but {what} is `{}`", seg.text, s.ob_name(dom), s.ob_name(at)),
                    seg.span,
                    format!("starts at `{}`", s.ob_name(dom)),
                )
                .with_note("both sides of a path equation start at the same object, and each morphism starts where the one before it ends");
                cx.report(d);
                return None;
            }
            if let Some(h) = next {
                path.homs.push(h);
                at = s.hom(h).codom;
            }
        }
        Some(path)
    }
}

fn prefix(p: &ast::Path, upto: usize) -> String {
    p.segments[..upto].iter().map(|s| s.text.as_str()).collect::<Vec<_>>().join(".")
}

fn names(idents: &[ast::Ident]) -> String {
    idents.iter().map(|i| i.text.as_str()).collect::<Vec<_>>().join(", ")
}

/// The name of where a path ends.
pub(crate) fn end_name(s: &Schema, e: PathEnd) -> String {
    match e {
        PathEnd::Ob(o) => s.ob_name(o).to_string(),
        PathEnd::AttrType(t) => s.attrtype(t).name.clone(),
    }
}

/// The names of the morphisms, then the attributes, that start at `o`.
pub(crate) fn arrows_from(s: &Schema, o: ObId) -> Vec<String> {
    let homs = s.homs_out(o).iter().map(|&h| s.hom(h).name.clone());
    homs.chain(s.attrs_of(o).iter().map(|&a| s.attr(a).name.clone())).collect()
}

/// The error for a path that goes on after its attribute `a`, at `span`.
pub(crate) fn after_attribute(s: &Schema, a: AttrId, span: Span) -> Diagnostic {
    Diagnostic::error(
        codes::ILL_TYPED_PATH,
        format!("nothing can follow the attribute `{}`", s.attr(a).name),
        span,
        "after an attribute",
    )
    .with_note("an attribute ends a path: its values are data, not elements")
}

/// `a Thing`, `an InOn`.
pub(crate) fn a_ob(s: &Schema, o: ObId) -> String {
    let n = s.ob_name(o);
    format!("{} `{n}`", article(n))
}

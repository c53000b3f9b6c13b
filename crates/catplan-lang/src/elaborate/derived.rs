//! Derived relations (`derived R { ... }` in a schema): each declaration is elaborated as a
//! rule over its schema that keeps what it matches and adds one `R`, then read as a
//! derivation ([`catplan_core::Derivation::from_rule`]). A schema's derivations, with those of
//! the schemas it extends, are stratified together (E0254 where negation goes through
//! recursion); a rule that adds or deletes a derived fact is refused (E0255).

use super::context::Cx;
use super::module::{Items, Module, RuleDef};
use crate::ast::{self, Item, SchemaDecl};
use crate::diagnostic::{codes, Diagnostic};
use crate::suggest::did_you_mean;
use catplan_core::{Derivation, DerivedError, DerivedRelations};
use std::collections::HashSet;
use std::sync::Arc;

/// Elaborates the derived relations of every elaborated schema into its [`super::SchemaDef`].
pub(crate) fn elaborate_all(cx: &mut Cx<'_>, items: &Items<'_>, all: &[&Item], module: &mut Module) {
    let asts: Vec<&ast::Schema> =
        all.iter().filter_map(|i| if let Item::Schema(s) = i { Some(s) } else { None }).collect();
    for s in &asts {
        let Some(at) = module.schemas.iter().position(|d| d.name == s.name.text) else { continue };
        let decls = declarations(&asts, s);
        if decls.is_empty() {
            continue;
        }
        let mut derivations = Vec::new();
        for d in &decls {
            if let Some(derivation) = derivation(cx, items, module, s, d) {
                derivations.push((derivation, d.span));
            }
        }
        if derivations.len() < decls.len() {
            continue;
        }
        let schema = module.schemas[at].schema.clone();
        let spans: Vec<_> = derivations.iter().map(|(d, sp)| (d.ob(), *sp)).collect();
        match DerivedRelations::new(schema.clone(), derivations.into_iter().map(|(d, _)| d).collect()) {
            Ok(rel) => module.schemas[at].derived = Arc::new(rel),
            Err(e) => {
                let ob = |name: &str| schema.ob_by_name(name);
                let span = match &e {
                    DerivedError::Unstratified { ob: o, .. } => {
                        spans.iter().find(|(x, _)| Some(*x) == ob(o)).map_or(s.name.span, |(_, sp)| *sp)
                    }
                    _ => s.name.span,
                };
                let d = Diagnostic::error(codes::UNSTRATIFIED, e.to_string(), span, "negation through recursion")
                    .with_help(
                        "a derived relation may read the absence (`forbid`) only of relations it does not depend on",
                    );
                cx.report(d);
            }
        }
    }
}

/// The `derived` declarations of `s` and of every schema it extends (each once).
fn declarations<'a>(asts: &[&'a ast::Schema], s: &'a ast::Schema) -> Vec<&'a ast::DerivedDecl> {
    let mut out = Vec::new();
    let mut seen: HashSet<&str> = HashSet::new();
    let mut stack = vec![s];
    while let Some(x) = stack.pop() {
        if !seen.insert(x.name.text.as_str()) {
            continue;
        }
        out.extend(x.decls.iter().filter_map(|d| if let SchemaDecl::Derived(dd) = d { Some(dd) } else { None }));
        for e in &x.extends {
            stack.extend(asts.iter().find(|a| a.name.text == e.text));
        }
    }
    out
}

/// One declaration as a derivation of its relation; `None` if anything was reported.
fn derivation(
    cx: &mut Cx<'_>,
    items: &Items<'_>,
    module: &Module,
    s: &ast::Schema,
    d: &ast::DerivedDecl,
) -> Option<Derivation> {
    let schema = &module.schema(&s.name.text)?.schema;
    let Some(ob) = schema.ob_by_name(&d.relation.text) else {
        let obs: Vec<&str> = schema.obs().map(|o| schema.ob_name(o)).collect();
        let mut diag = Diagnostic::error(
            codes::UNKNOWN_OBJECT,
            format!("unknown object type `{}` in schema `{}`", d.relation.text, s.name.text),
            d.relation.span,
            "not an object type of the schema",
        );
        if let Some(m) = did_you_mean(&d.relation.text, obs.iter().copied()) {
            diag = diag.with_help(format!("did you mean `{m}`?"));
        }
        cx.report(diag);
        return None;
    };
    let name = ast::Ident { text: d.relation.text.clone(), span: d.relation.span };
    let schema_name = ast::Ident { text: s.name.text.clone(), span: d.relation.span };
    let rule = ast::Rule { name, schema: Some(schema_name), clauses: d.clauses.clone(), span: d.span };
    let def = super::rule::elaborate(cx, items, module, &rule, &[])?;
    let bad = |cx: &mut Cx<'_>, why: String| {
        let help = "a derivation keeps what it matches (`keep`, `forbid`, `where`) and adds one fact of its relation";
        cx.report(Diagnostic::error(codes::BAD_DERIVATION, why, d.relation.span, "this derivation").with_help(help));
    };
    match Derivation::from_rule(&def.rule) {
        Ok(x) if x.ob() == ob => Some(x),
        Ok(x) => {
            let why = format!(
                "`derived {}` adds a `{}`, not a `{}`",
                d.relation.text,
                schema.ob_name(x.ob()),
                d.relation.text
            );
            bad(cx, why);
            None
        }
        Err(e) => {
            bad(cx, format!("`derived {}`: {e}", d.relation.text).replace(&format!("rule `{}` ", d.relation.text), ""));
            None
        }
    }
}

/// Reports (E0255) and returns `true` if a rule adds or deletes a fact its schema derives.
pub(crate) fn rule_writes_derived(cx: &mut Cx<'_>, module: &Module, def: &RuleDef) -> bool {
    let Some(s) = module.schema(&def.schema) else { return false };
    let Err(e) = s.derived.check_rule(&def.rule) else { return false };
    let d = Diagnostic::error(codes::WRITES_DERIVED, e.to_string(), def.span, "writes a derived fact")
        .with_help("derived facts are recomputed after every step; change the facts they are derived from instead");
    cx.report(d);
    true
}

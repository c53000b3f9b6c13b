//! Rules: `rule NAME [: Schema] { keep, delete, add, forbid, where, set, nonmonic, cost }` to a
//! [`catplan_core::Rule`].
//!
//! I = keep ∪ delete, K = keep, O = keep ∪ add, each elaborated as a presentation; `l : K -> I`
//! and `r : K -> O` are the maps the inclusions of presentations induce. Each `forbid` block is
//! a negative application condition `N = I ∪ forbid` with the induced `I -> N`. The rule is
//! checked for being well formed here, where its text is at hand: a deleted generator may not
//! be kept (or pointed at by a kept element), `delete` may not identify kept elements, and
//! `add` may not overwrite a kept attribute (that is what `set` is for).

use super::context::{quoted_list, Cx};
use super::expr::{self, Env};
use super::module::{schema_ref, ItemKind, Items, Module, RuleDef, SchemaDef};
use super::presentation::{induced, part_terms, Block, Built, Rhs, Scope};
use super::{apart, condition, cost, forall, invent, vacuous};
use crate::ast::{self, BlockKind, Stmt};
use crate::diagnostic::{codes, Diagnostic};
use crate::span::Span;
use crate::suggest::did_you_mean;
use catplan_core::hom::ObSet;
use catplan_core::{Elaborated, ObId, Part, PathValue, Rule, Update};
use std::collections::HashSet;

pub(crate) const KEEP: usize = 0;
pub(crate) const DELETE: usize = 1;
pub(crate) const ADD: usize = 2;
/// The pseudo-block of `where` guards and `set` values: sees keep and delete.
pub(crate) const EXPR: usize = 3;
/// The pseudo-block of `set` targets: sees keep and add.
pub(crate) const SET: usize = 4;
/// The first `forbid` block.
pub(crate) const FORBID: usize = 5;

fn blocks(n_forbid: usize) -> Vec<Block> {
    let with =
        |name: &str, visible: Vec<usize>, note: &str| Block { note: Some(note.into()), ..Block::new(name, visible) };
    let mut v = vec![
        with("keep", vec![KEEP], "K = keep: kept generators can only be related to one another; say how deleted ones relate to them in the `delete` block"),
        with("delete", vec![KEEP, DELETE], "I = keep ∪ delete: the precondition knows nothing of what the rule adds"),
        with("add", vec![KEEP, ADD], "O = keep ∪ add: what the rule deletes is gone from the effect"),
        with("where", vec![KEEP, DELETE], "guards and computed values read the match, that is the `keep` and `delete` generators"),
        with("set", vec![KEEP, ADD], "`set` gives a new value to an attribute of a kept or added element"),
    ];
    for _ in 0..n_forbid {
        v.push(with(
            "forbid",
            vec![KEEP, DELETE],
            "a `forbid` block extends the precondition (keep and delete); each is a condition of its own",
        ));
    }
    for (i, b) in v.iter_mut().enumerate().skip(FORBID) {
        b.visible.push(i);
    }
    v
}

/// Elaborates one rule with its `forall` blocks; `None` if anything was reported.
pub(crate) fn elaborate(
    cx: &mut Cx<'_>,
    items: &Items<'_>,
    module: &Module,
    r: &ast::Rule,
    problems: &[&ast::Problem],
) -> Option<RuleDef> {
    if r.foralls().next().is_none() {
        return elaborate_one(cx, items, module, r, problems);
    }
    let base = forall::base(r);
    let mut def = elaborate_one(cx, items, module, &base, problems)?;
    let mut ok = true;
    for f in r.foralls() {
        match elaborate_one(cx, items, module, &forall::extended(&base, f), problems) {
            Some(block) => ok &= forall::attach(cx, &mut def.rule, block.rule, f),
            None => ok = false,
        }
    }
    ok.then_some(def)
}

/// Elaborates one rule without `forall` blocks; `None` if anything was reported.
fn elaborate_one(
    cx: &mut Cx<'_>,
    items: &Items<'_>,
    module: &Module,
    r: &ast::Rule,
    problems: &[&ast::Problem],
) -> Option<RuleDef> {
    let sdef = rule_schema(cx, items, module, r, problems)?;
    let forbids: Vec<&ast::Block> = r.blocks(BlockKind::Forbid).collect();
    let mut scope = Scope::new(&sdef.name, &sdef.schema, blocks(forbids.len()), vec![KEEP, DELETE, ADD]);
    scope.quiet = items.incomplete.contains(&sdef.name);
    let kinds = [(BlockKind::Keep, KEEP), (BlockKind::Delete, DELETE), (BlockKind::Add, ADD)];
    for (kind, b) in kinds {
        for block in r.blocks(kind) {
            scope.declare(cx, b, &block.body);
        }
    }
    for (i, block) in forbids.iter().enumerate() {
        scope.declare(cx, FORBID + i, &block.body);
    }
    for (kind, b) in kinds {
        for block in r.blocks(kind) {
            scope.equations(cx, b, &block.body);
        }
    }
    for (i, block) in forbids.iter().enumerate() {
        scope.equations(cx, FORBID + i, &block.body);
    }
    // Elaborate every side even after a mistake, to report what else is wrong (a clash of
    // values); what was not resolved is left out, so what is reported is real.
    let k = scope.elaborate(cx, &[KEEP]);
    let i = scope.elaborate(cx, &[KEEP, DELETE]);
    let o = scope.elaborate(cx, &[KEEP, ADD]);
    let nacs: Vec<_> = (0..forbids.len()).map(|f| scope.elaborate(cx, &[KEEP, DELETE, FORBID + f])).collect();
    if scope.failed {
        return None;
    }
    let ((k, kb), (i, ib), (o, ob)) = (k?, i?, o?);
    let nacs: Vec<_> = nacs.into_iter().collect::<Option<_>>()?;
    let keep_map: Vec<usize> = (0..kb.gens.len()).collect();
    let (l, rmap) = match (induced(&k, &i, &keep_map), induced(&k, &o, &keep_map)) {
        (Ok(l), Ok(rmap)) => (l, rmap),
        (Err(e), _) | (_, Err(e)) => {
            let msg = format!("rule `{}` is malformed: {e}", r.name.text);
            cx.report(Diagnostic::error(codes::INVALID_RULE, msg, r.name.span, "here"));
            return None;
        }
    };
    let names_of =
        |scope: &Scope<'_>, b: &Built| -> Vec<String> { b.gens.iter().map(|&g| scope.gens[g].name.clone()).collect() };
    let k_terms = part_terms(&k, &names_of(&scope, &kb));
    let mut ok = check_deletions(cx, &scope, r, &k, &i, &ib, &l, &k_terms);
    ok &= check_add(cx, &scope, &k, &o, &ob, &rmap, &k_terms);
    if !ok {
        return None;
    }
    let mut rule = match Rule::new(&r.name.text, i.cset.clone(), k.cset.clone(), o.cset.clone(), l, rmap) {
        Ok(rule) => rule,
        Err(e) => {
            cx.report(Diagnostic::error(
                codes::INVALID_RULE,
                format!("rule `{}` is malformed: {e}", r.name.text),
                r.name.span,
                "here",
            ));
            return None;
        }
    };
    let mut nac_spans = Vec::new();
    let mut facts = Vec::new();
    for (f, (n, nb)) in nacs.iter().enumerate() {
        let own: Vec<usize> =
            nb.gens.iter().enumerate().filter(|(_, &g)| scope.gens[g].block == FORBID + f).map(|(j, _)| j).collect();
        let (patterns, truncated) = condition::variants(&sdef.schema, &i, ib.gens.len(), n, nb, &own);
        if truncated {
            cx.report(too_large(forbids[f].keyword_span));
        }
        facts.push(vacuous::Facts::of(&scope, (n, nb), &patterns, forbids[f]));
        for (q, map) in patterns {
            if let Err(e) = rule.add_nac(q.cset, map) {
                cx.report(Diagnostic::error(
                    codes::INVALID_RULE,
                    format!("rule `{}` is malformed: {e}", r.name.text),
                    r.name.span,
                    "here",
                ));
                return None;
            }
            nac_spans.push(forbids[f].span);
        }
    }
    let mut failed = false;
    let env = Env { i: &i, ib: &ib, o: &o, ob: &ob, block: EXPR, owner: expr::Owner::Rule };
    for w in r.clauses.iter().filter_map(|c| if let ast::RuleClause::Where(w) = c { Some(w) } else { None }) {
        match expr::guard(cx, &mut scope, &env, &w.expr) {
            Some(g) => rule.guards.push(g),
            None => failed = true,
        }
    }
    for s in r.sets() {
        match set_update(cx, &mut scope, &env, s) {
            Some(u) => rule.updates.push(u),
            None => failed = true,
        }
    }
    failed |= !nonmonic(cx, &scope, r, &i, &ib, &mut rule);
    if !failed {
        invent::warn(cx, &scope, &r.name.text, (&o, &ob), rule.r());
        let monic = |o: ObId| rule.monic.contains(o);
        let no_pins = HashSet::new();
        apart::warn(cx, &scope, (&i, &ib), &monic, &rule.shared, &no_pins, apart::Owner::Rule(&r.name.text));
        let lhs_terms = part_terms(&i, &names_of(&scope, &ib));
        let merge_ok = |o: ObId, p: Part, q: Part| {
            !rule.monic.contains(o)
                || rule.shared.iter().any(|&(so, a, b)| so == o && ((a, b) == (p, q) || (b, a) == (p, q)))
        };
        let names = |o: ObId, p: Part| lhs_terms[o.idx()][p as usize].clone();
        for (f, facts) in facts.iter().enumerate() {
            if let Some(facts) = facts {
                let owner = vacuous::Owner::Rule(&r.name.text);
                vacuous::warn(cx, facts, forbids[f].keyword_span, owner, &merge_ok, &names);
            }
        }
    }
    if let Some(c) = r.cost() {
        failed |= !cost::elaborate(cx, &mut scope, &env, c, &mut rule);
    }
    if failed || scope.failed {
        return None;
    }
    let i_names = names_of(&scope, &ib);
    let cost_span = r.cost().filter(|_| rule.cost_expr.is_some()).map(|c| c.span());
    Some(RuleDef {
        name: r.name.text.clone(),
        schema: sdef.name.clone(),
        lhs_terms: part_terms(&i, &i_names),
        rule,
        keep: scope.names_of(KEEP),
        delete: scope.names_of(DELETE),
        add: scope.names_of(ADD),
        forbid: (0..forbids.len()).map(|f| scope.names_of(FORBID + f)).collect(),
        nac_spans,
        guard_spans: r.guards().map(|g| g.span()).collect(),
        cost_span,
        span: r.name.span,
    })
}

/// The rule's schema: written, or the only one, or the one every problem using the rule has,
/// or the only one that has all of the rule's object types.
fn rule_schema<'m>(
    cx: &mut Cx<'_>,
    items: &Items<'_>,
    module: &'m Module,
    r: &ast::Rule,
    problems: &[&ast::Problem],
) -> Option<&'m SchemaDef> {
    if r.schema.is_some() {
        return schema_ref(cx, items, module, r.schema.as_ref());
    }
    let some_failed = items.names_of(ItemKind::Schema).iter().any(|n| items.failed.contains(*n));
    if module.schemas.len() == 1 && !some_failed {
        return module.schemas.first();
    }
    let mut used: Vec<&str> = problems
        .iter()
        .filter(|p| p.rules().any(|n| n.text == r.name.text))
        .filter_map(|p| p.schema.as_ref().map(|s| s.text.as_str()))
        .collect();
    used.sort_unstable();
    used.dedup();
    if let [only] = used.as_slice() {
        if let Some(s) = module.schema(only) {
            return Some(s);
        }
    }
    let types: Vec<&str> = r
        .clauses
        .iter()
        .filter_map(|c| if let ast::RuleClause::Block(b) = c { Some(b) } else { None })
        .flat_map(|b| b.body.stmts.iter())
        .filter_map(|s| if let Stmt::Gen(g) = s { Some(g.ty.text.as_str()) } else { None })
        .collect();
    let fits: Vec<&SchemaDef> =
        module.schemas.iter().filter(|s| types.iter().all(|t| s.schema.ob_by_name(t).is_some())).collect();
    if let [only] = fits.as_slice() {
        return Some(only);
    }
    if some_failed {
        return None;
    }
    let names: Vec<&str> = module.schemas.iter().map(|s| s.name.as_str()).collect();
    let first = names.first().copied().unwrap_or("Schema");
    let d = Diagnostic::error(
        codes::SCHEMA_NOT_INFERRED,
        format!("cannot tell which schema rule `{}` is over", r.name.text),
        r.name.span,
        "no `: Schema` here",
    )
    .with_help(format!("write it: `rule {} : {first} {{ ... }}`", r.name.text));
    let d = if names.is_empty() {
        d.with_note("no schema is declared here or in an imported file")
    } else {
        d.with_note(format!(
            "{} of the schemas {} have all of its object types, and no single problem's schema settles it",
            if fits.is_empty() { "none".to_string() } else { format!("{}", fits.len()) },
            quoted_list(&names)
        ))
    };
    cx.report(d);
    None
}

/// Reports deleted generators that are kept after all: equated with a kept element, or the
/// image of one (so deleting it would leave the kept element dangling); and kept elements
/// that `delete` identifies.
#[allow(clippy::too_many_arguments)]
fn check_deletions(
    cx: &mut Cx<'_>,
    scope: &Scope<'_>,
    r: &ast::Rule,
    k: &Elaborated,
    i: &Elaborated,
    ib: &Built,
    l: &catplan_core::Morphism,
    k_terms: &[Vec<String>],
) -> bool {
    let s = k.cset.schema();
    let mut ok = true;
    let kept_of = |ob: ObId, p: Part| -> Vec<Part> { k.cset.parts(ob).filter(|&q| l.at(ob, q) == p).collect() };
    for (local, &g) in ib.gens.iter().enumerate() {
        let gen = &scope.gens[g];
        if gen.block != DELETE {
            continue;
        }
        let (ob, p) = i.generators[local];
        let kept = kept_of(ob, p);
        let Some(&kp) = kept.first() else { continue };
        let (kg, path) = &k.witnesses[ob.idx()][kp as usize];
        let kept_gen = &scope.gens[scope.gens_of(KEEP)[*kg]];
        let term = &k_terms[ob.idx()][kp as usize];
        let d = if path.is_empty() {
            Diagnostic::error(
                codes::DANGLING_DELETE,
                format!("`{}` cannot be deleted: it is the kept `{}`", gen.name, kept_gen.name),
                gen.span,
                "deleted here",
            )
            .with_secondary(kept_gen.span, "kept here")
            .with_help("an element is either kept or deleted; remove the equation that makes them one, or delete it instead of keeping it")
        } else {
            let last = s.hom(*path.last().expect("non-empty")).name.clone();
            Diagnostic::error(
                codes::DANGLING_DELETE,
                format!("deleting `{}` would leave the kept `{}` dangling", gen.name, kept_gen.name),
                gen.span,
                "deleted here",
            )
            .with_secondary(kept_gen.span, format!("kept here; its `{term}` is `{}`", gen.name))
            .with_note(format!(
                "after the rewrite `{}` would still point along `{last}` at an element that is gone",
                kept_gen.name
            ))
            .with_help(format!("delete `{}` too, or keep `{}`", kept_gen.name, gen.name))
        };
        cx.report(d);
        ok = false;
    }
    if ok {
        for ob in s.obs() {
            for p in i.cset.parts(ob) {
                let kept = kept_of(ob, p);
                if kept.len() < 2 {
                    continue;
                }
                let names: Vec<String> = kept.iter().map(|&q| k_terms[ob.idx()][q as usize].clone()).collect();
                let span = r.blocks(BlockKind::Delete).next().map_or(r.name.span, |b| b.keyword_span);
                let d = Diagnostic::error(
                    codes::DELETE_IDENTIFIES_KEPT,
                    format!("the `delete` block makes the kept {} one element", quoted_list(&names)),
                    span,
                    "identifies kept elements",
                )
                .with_note("K must sit inside I as it is (l : K -> I is monic): the precondition cannot merge what the rule keeps")
                .with_help("to match only where they coincide, keep one generator; to merge them, equate them in `add`");
                cx.report(d);
                ok = false;
            }
        }
    }
    ok
}

/// Reports `add` equations that give a kept element's attribute a value it did not have.
fn check_add(
    cx: &mut Cx<'_>,
    scope: &Scope<'_>,
    k: &Elaborated,
    o: &Elaborated,
    ob: &Built,
    rmap: &catplan_core::Morphism,
    k_terms: &[Vec<String>],
) -> bool {
    let s = k.cset.schema();
    let mut ok = true;
    for a in s.attrs() {
        let dom = s.attr(a).dom;
        for kp in k.cset.parts(dom) {
            let op = rmap.at(dom, kp);
            if !k.cset.attr(kp, a).is_var() || o.cset.attr(op, a).is_var() {
                continue;
            }
            // Find the `add` equation that fixed it.
            let span = scope
                .eqs
                .iter()
                .filter(|e| e.block == ADD && e.lhs.attr == Some(a) && matches!(e.rhs, Rhs::Value(_)))
                .find(|e| {
                    let Some(local) = ob.local(e.lhs.gen) else { return false };
                    let (sob, sp) = o.generators[local];
                    let path = catplan_core::Path { start: sob, homs: e.lhs.homs.clone(), attr: None };
                    o.cset.eval_path(sp, &path) == PathValue::Part(op)
                })
                .map(|e| e.span);
            let Some(span) = span else { continue };
            let term = format!("{}.{}", k_terms[dom.idx()][kp as usize], s.attr(a).name);
            let d = Diagnostic::error(
                codes::ADD_CHANGES_KEPT,
                format!("the `add` block cannot change `{term}` of a kept element"),
                span,
                "a new value for a kept attribute",
            )
            .with_help(format!("write `set {term} = {}` to update it", o.cset.attr(op, a)))
            .with_note("kept elements keep their values through the rewrite; `set` computes new ones");
            cx.report(d);
            ok = false;
        }
    }
    ok
}

/// `set x.attr = expr` to an update of an O part.
fn set_update(cx: &mut Cx<'_>, scope: &mut Scope<'_>, env: &Env<'_>, s: &ast::SetClause) -> Option<Update> {
    let (t, _) = scope.path_term(cx, SET, &s.target)?;
    let Some(attr) = t.attr else {
        let d = Diagnostic::error(
            codes::BAD_SET_TARGET,
            format!("`{}` is an element, not an attribute", t.text),
            s.target.span,
            "set needs an attribute",
        )
        .with_help("name the attribute to update, as in `set r.battery = ?b - 1`");
        cx.report(d);
        return None;
    };
    let local = env.ob.local(t.gen)?;
    let (sob, sp) = env.o.generators[local];
    let path = catplan_core::Path { start: sob, homs: t.homs.clone(), attr: None };
    let PathValue::Part(part) = env.o.cset.eval_path(sp, &path) else { return None };
    let schema = env.o.cset.schema();
    let want = schema.attrtype(schema.attr_codom(attr)).ty;
    let expr = expr::value(cx, scope, env, &s.value, want, &t.text)?;
    Some(Update { ob: schema.attr(attr).dom, part, attr, expr })
}

/// `nonmonic x, y` (generators that may share an image) and `nonmonic Ob` (an object type on
/// which matches need not be injective).
fn nonmonic(cx: &mut Cx<'_>, scope: &Scope<'_>, r: &ast::Rule, i: &Elaborated, ib: &Built, rule: &mut Rule) -> bool {
    let s = i.cset.schema();
    let mut ok = true;
    let mut loose_obs: Vec<ObId> = Vec::new();
    for clause in r.clauses.iter().filter_map(|c| if let ast::RuleClause::Nonmonic(n) = c { Some(n) } else { None }) {
        let mut gens: Vec<(ObId, Part, Span)> = Vec::new();
        for name in &clause.names {
            let local = ib.gens.iter().position(|&g| scope.gens[g].name == name.text);
            if let Some(local) = local {
                let (o, p) = i.generators[local];
                gens.push((o, p, name.span));
            } else if let Some(o) = s.ob_by_name(&name.text) {
                loose_obs.push(o);
            } else {
                let cands: Vec<String> =
                    ib.gens.iter().map(|&g| scope.gens[g].name.clone()).chain(s.ob_names().map(String::from)).collect();
                let mut d = Diagnostic::error(
                    codes::BAD_NONMONIC,
                    format!("`{}` is neither a generator of the precondition nor an object type", name.text),
                    name.span,
                    "unknown",
                );
                if let Some(sug) = did_you_mean(&name.text, &cands) {
                    d = d.with_help(format!("did you mean `{sug}`?"));
                } else if scope.gens.iter().any(|g| g.name == name.text) {
                    d = d.with_note("only kept and deleted generators are matched; added ones are created");
                }
                cx.report(d);
                ok = false;
            }
        }
        let pairs: Vec<((ObId, Part), (ObId, Part))> = if gens.len() == 1 {
            let (o, p, _) = gens[0];
            i.cset.parts(o).filter(|&q| q != p).map(|q| ((o, p), (o, q))).collect()
        } else {
            let mut v = Vec::new();
            for (x, &(oa, pa, _)) in gens.iter().enumerate() {
                for &(ob2, pb, span) in &gens[x + 1..] {
                    if oa != ob2 {
                        let d = Diagnostic::error(
                            codes::BAD_NONMONIC,
                            format!(
                                "`{}` and `{}` have different types and can never share an image",
                                cx.text(gens[x].2),
                                cx.text(span)
                            ),
                            span,
                            format!("{} `{}`", super::context::article(s.ob_name(ob2)), s.ob_name(ob2)),
                        );
                        cx.report(d);
                        ok = false;
                        continue;
                    }
                    v.push(((oa, pa), (ob2, pb)));
                }
            }
            v
        };
        for ((o, a), (_, b)) in pairs {
            add_shared(i, o, a, b, &mut rule.shared);
        }
    }
    if !loose_obs.is_empty() {
        rule.monic = ObSet::Some(s.obs().filter(|o| !loose_obs.contains(o)).collect());
    }
    ok
}

/// Lets parts `a` and `b` of `ob` share an image, and with them everything they reach along
/// the same paths (two loaves that may coincide have things that may coincide).
fn add_shared(i: &Elaborated, ob: ObId, a: Part, b: Part, shared: &mut Vec<(ObId, Part, Part)>) {
    let x = &i.cset;
    let s = x.schema();
    let mut todo = vec![(ob, a, b)];
    while let Some((o, a, b)) = todo.pop() {
        if a == b || shared.contains(&(o, a, b)) || shared.contains(&(o, b, a)) {
            continue;
        }
        shared.push((o, a, b));
        for &h in s.homs_out(o) {
            let c = s.hom(h).codom;
            todo.push((c, x.subpart(a, h), x.subpart(b, h)));
        }
    }
}

/// The warning for a `forbid` block whose implied elements have too many ways to coincide.
pub(crate) fn too_large(span: Span) -> Diagnostic {
    Diagnostic::warning(
        codes::FORBID_TOO_LARGE,
        "this `forbid` block implies too many elements to check every way they may coincide",
        span,
        "checked only in part",
    )
    .with_note(format!(
        "the pattern is checked as written and in at most {} of the ways its implied elements may coincide with the match",
        condition::LIMIT
    ))
    .with_help("declare the elements it is about as generators of the block")
}

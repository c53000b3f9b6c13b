//! Amalgamated rewriting: a rule with quantified sub-patterns (`forall` blocks, GROOVE's nested
//! rules, what PDDL's `forall` effects mean).
//!
//! A block extends the base rule `L <- K -> R` to `L_b <- K_b -> R_b` (the base embedded in
//! each side, the squares commuting). For a match `m : L -> X` of the base, every extension
//! `e : L_b -> X` of `m` (the block's guards and NACs respected) is found in `X`; the base and
//! one copy of the block per extension, glued along the base, form the amalgamated rule, which
//! rewrites `X` with the amalgamated match. All extensions are read in `X`, before the step.
//!
//! The amalgamated rule is built through its match's image: each element of `X` that the base
//! match or an extension reaches is one element of its left side. So two extensions that reach
//! one element delete it once, and a deletion by one copy wins over another copy keeping it
//! (PDDL's semantics); the gluing conditions, merges, attribute values and keys are then checked
//! on the whole by the ordinary DPO step. With no extension, the base rule rewrites alone.

use crate::cset::{CSet, Part, UNDEF};
use crate::extension::initial_values;
use crate::hom::{Assignment, SearchPlan};
use crate::morphism::Morphism;
use crate::rewrite::{BlockCopy, CompiledRule, Match, RewriteError, Rewritten, Rule, RuleError, Violation};
use crate::schema::{AttrId, AttrTypeId, ObId};
use crate::unionfind::UnionFind;
use crate::value::Value;
use rustc_hash::FxHashMap;
use std::ops::ControlFlow;
use std::sync::Arc;

/// A quantified sub-pattern of a rule (`forall { ... }`): for every way the match extends to
/// the block's larger precondition, the block's deletions and additions happen too.
///
/// # Invariants
/// `embed_l : L -> L_b`, `embed_k : K -> K_b` and `embed_r : R -> R_b` are monic homomorphisms
/// from the base rule's span into the block's, and the two squares commute (checked by
/// [`Rule::add_forall`]).
#[derive(Clone, Debug)]
pub struct ForallBlock {
    rule: Rule,
    embed_l: Morphism,
    embed_k: Morphism,
    embed_r: Morphism,
}

impl ForallBlock {
    /// Checks that `rule` extends `base` along the three embeddings.
    pub(crate) fn new(
        base: &Rule,
        rule: Rule,
        embed_l: Morphism,
        embed_k: Morphism,
        embed_r: Morphism,
    ) -> Result<ForallBlock, RuleError> {
        let bad = |what: &str, err: crate::error::MorphismError| RuleError::BadBlock(format!("{what}: {err}"));
        embed_l.check(base.lhs(), rule.lhs()).map_err(|e| bad("L -> L_b", e))?;
        embed_k.check(base.glue(), rule.glue()).map_err(|e| bad("K -> K_b", e))?;
        embed_r.check(base.rhs(), rule.rhs()).map_err(|e| bad("R -> R_b", e))?;
        if !(embed_l.is_monic() && embed_k.is_monic() && embed_r.is_monic()) {
            return Err(RuleError::BadBlock("the base rule must embed in the block (monic maps)".into()));
        }
        if !rule.blocks().is_empty() {
            return Err(RuleError::BadBlock("a block may not hold blocks of its own".into()));
        }
        let s = base.lhs().schema();
        let same = |f: &Morphism, g: &Morphism| s.obs().all(|o| f.component(o) == g.component(o));
        if !same(&embed_k.compose(rule.l()), &base.l().compose(&embed_l)) {
            return Err(RuleError::BadBlock("the block does not keep what the base keeps (K square)".into()));
        }
        if !same(&embed_k.compose(rule.r()), &base.r().compose(&embed_r)) {
            return Err(RuleError::BadBlock("the block's effect does not extend the base's (R square)".into()));
        }
        Ok(ForallBlock { rule, embed_l, embed_k, embed_r })
    }

    /// The block's own rule `L_b <- K_b -> R_b`, with its NACs and guards: the base rule
    /// extended by the quantified pattern (for relaxations: one conditional effect).
    pub fn rule(&self) -> &Rule {
        &self.rule
    }
    /// How the base's precondition sits in the block's, `L -> L_b`.
    pub fn embed_l(&self) -> &Morphism {
        &self.embed_l
    }
    /// How the base's glue sits in the block's, `K -> K_b`.
    pub fn embed_k(&self) -> &Morphism {
        &self.embed_k
    }
    /// How the base's effect sits in the block's, `R -> R_b`.
    pub fn embed_r(&self) -> &Morphism {
        &self.embed_r
    }
}

/// A block with its extension search compiled.
#[derive(Clone, Debug)]
pub(crate) struct CompiledBlock<'a> {
    block: &'a ForallBlock,
    /// The block rule compiled, for its NACs.
    inner: Box<CompiledRule<'a>>,
    plan: SearchPlan,
    bound: Vec<(ObId, Part)>,
    bound_vars: Vec<(AttrTypeId, u32)>,
}

impl<'a> CompiledBlock<'a> {
    /// Compiles the search for extensions of a base match to the block's precondition.
    pub(crate) fn new(block: &'a ForallBlock) -> CompiledBlock<'a> {
        let (bound, bound_vars) = block.embed_l.image();
        let plan = SearchPlan::compile_with_vars(block.rule.lhs(), &block.rule.hom_options(), &bound, &bound_vars);
        CompiledBlock { block, inner: Box::new(block.rule.compile()), plan, bound, bound_vars }
    }

    /// Every extension of the base match `m` to the block's precondition in `x` that meets the
    /// block's guards and NACs, in the search's fixed order.
    fn extensions(&self, base: &Rule, x: &CSet, m: &Match) -> Vec<Morphism> {
        let (get, var) = (|o, p| m.at(o, p), |t, i| m.var(t, i));
        let init = initial_values(base.lhs(), &self.block.embed_l, &self.bound, &self.bound_vars, &get, &var);
        let Some((values, vars)) = init else { return Vec::new() };
        let mut out = Vec::new();
        let _ = self.plan.run_with_vars(x, &values, &vars, None, &mut |a: &Assignment<'_>| {
            if self.admits(x, a) {
                out.push(a.to_morphism());
            }
            ControlFlow::Continue(())
        });
        out
    }

    /// Whether an extension meets the block's guards and avoids its NACs.
    fn admits(&self, x: &CSet, a: &Assignment<'_>) -> bool {
        let (get, var) = (|o, p| a.get(o, p), |t, i| a.var(t, i).cloned());
        let rule = &self.block.rule;
        rule.guards.iter().all(|g| g.holds(&var))
            && (0..rule.nacs().len()).all(|i| {
                self.inner.for_each_nac_extension(x, &get, &var, i, &mut |_| ControlFlow::Break(())).is_continue()
            })
    }
}

/// Rewrites `x` by `rule` and its blocks at a base match `m` that meets the base's gluing
/// conditions: the amalgamated rewrite.
pub(crate) fn rewrite(
    rule: &Rule,
    blocks: &[CompiledBlock<'_>],
    x: CSet,
    m: &Match,
) -> Result<Rewritten, RewriteError> {
    let exts: Vec<(usize, Morphism)> = blocks
        .iter()
        .enumerate()
        .flat_map(|(b, cb)| cb.extensions(rule, &x, m).into_iter().map(move |e| (b, e)))
        .collect();
    if exts.is_empty() {
        return crate::dpo::apply(rule, x, m);
    }
    let copies: Vec<Copy<'_>> = exts.iter().map(|(b, e)| Copy { index: *b, block: blocks[*b].block, ext: e }).collect();
    // The step costs what the base rule costs at its match (the amalgamated rule has no cost
    // of its own).
    let cost = crate::dpo::step_cost(rule, &x, m)?;
    let star = Amalgam::build(rule, &copies, &x, m)?;
    let mut out = star.rule.rewrite_owned(x, &star.at)?;
    out.cost = cost;
    out.copies = exts
        .iter()
        .zip(&star.copy_r)
        .map(|((b, e), map)| BlockCopy { block: *b, ext: e.clone(), rhs_images: images_of(map, &out.rhs_images) })
        .collect();
    out.rhs_images = images_of(&star.base_r, &out.rhs_images);
    Ok(out)
}

/// One copy of a block in the amalgamated rule: the block and its extension `L_b -> X`.
struct Copy<'a> {
    /// The block's index in the rule.
    index: usize,
    block: &'a ForallBlock,
    ext: &'a Morphism,
}

/// The amalgamated rule through the image of its match, and that match (an inclusion).
struct Amalgam {
    rule: Rule,
    at: Match,
    /// Per object type, per base `R` part: its part of the amalgamated `R`.
    base_r: Vec<Vec<Part>>,
    /// The same for each copy's `R_b`.
    copy_r: Vec<Vec<Vec<Part>>>,
}

/// Per object type, per `R` part of a rule: the first `K` part `r` sends there.
fn r_preimages(rule: &Rule) -> Vec<Vec<Option<Part>>> {
    let s = rule.lhs().schema();
    s.obs()
        .map(|o| {
            let mut pre = vec![None; rule.rhs().n_parts(o) as usize];
            for k in rule.glue().parts(o).rev() {
                pre[rule.r().at(o, k) as usize] = Some(k);
            }
            pre
        })
        .collect()
}

/// The left side of the amalgamated rule: the state elements reached, which of them are
/// deleted, and where each sits.
struct Reached {
    /// Per object type, the state ids reached, increasing.
    ids: Vec<Vec<Part>>,
    /// Per object type, per reached element: whether some copy deletes it.
    deleted: Vec<Vec<bool>>,
}

impl Reached {
    fn collect(rule: &Rule, copies: &[Copy<'_>], x: &CSet, m: &Match) -> Reached {
        let s = x.schema();
        let mut hits: Vec<Vec<(Part, bool)>> = s.obs().map(|_| Vec::new()).collect();
        let mut visit = |r: &Rule, at: &dyn Fn(ObId, Part) -> Part| {
            for o in s.obs() {
                hits[o.idx()].extend(r.lhs().parts(o).map(|p| (at(o, p), !r.is_kept(o, p))));
            }
        };
        visit(rule, &|o, p| m.at(o, p));
        for c in copies {
            visit(&c.block.rule, &|o, p| c.ext.at(o, p));
        }
        let mut ids = Vec::new();
        let mut deleted = Vec::new();
        for mut h in hits {
            h.sort_unstable();
            let (mut i, mut d): (Vec<Part>, Vec<bool>) = (Vec::new(), Vec::new());
            for (y, del) in h {
                if i.last() == Some(&y) {
                    *d.last_mut().expect("parallel") |= del;
                } else {
                    i.push(y);
                    d.push(del);
                }
            }
            ids.push(i);
            deleted.push(d);
        }
        Reached { ids, deleted }
    }

    /// The index of state element `y` among the reached elements of its type.
    fn pos(&self, o: ObId, y: Part) -> Option<Part> {
        self.ids[o.idx()].binary_search(&y).ok().map(|i| i as Part)
    }
}

/// Why the amalgamated rule could not be built (an inconsistency of its copies).
fn amalgam_error(reason: String) -> RewriteError {
    RewriteError::Amalgamation { reason }
}

impl Amalgam {
    fn build(rule: &Rule, copies: &[Copy<'_>], x: &CSet, m: &Match) -> Result<Amalgam, RewriteError> {
        let reached = Reached::collect(rule, copies, x, m);
        let (lstar, at) = left_side(&reached, x)?;
        let (kstar, kpos, lmap) = glue_side(&reached, &lstar, x)?;
        let mut sides = Sides::new(x, &reached, &kpos, &kstar);
        sides.merge(rule, &|o, p| m.at(o, p))?;
        for c in copies {
            sides.merge(&c.block.rule, &|o, p| c.ext.at(o, p))?;
        }
        sides.classes();
        let base_new = sides.created(rule, &|_, _| false);
        let copy_new: Vec<Vec<Vec<Option<Part>>>> = copies
            .iter()
            .map(|c| {
                let inner = inverse(c.block.embed_r.components(), c.block.rule.rhs());
                sides.created(&c.block.rule, &|o, q| inner[o.idx()][q as usize].is_some())
            })
            .collect();
        let base_r = sides.resolve_all(rule, &|o, p| m.at(o, p), &base_new, None);
        let copy_r: Vec<Vec<Vec<Part>>> = copies
            .iter()
            .zip(&copy_new)
            .map(|(c, new)| sides.resolve_all(&c.block.rule, &|o, p| c.ext.at(o, p), new, Some((c.block, &base_r))))
            .collect();
        let mut rstar = sides.effect_side(rule, &base_r, copies, &copy_r)?;
        let mut values = Values::default();
        values.give_rule(rule, x, m, &base_r, &|_, _| false)?;
        for (c, r) in copies.iter().zip(&copy_r) {
            let em = Match { morphism: c.ext.clone() };
            let inner = inverse(c.block.embed_r.components(), c.block.rule.rhs());
            values.give_rule(&c.block.rule, x, &em, r, &|o, q| inner[o.idx()][q as usize].is_some())?;
        }
        values.write(&mut rstar);
        let rmap = sides.r_map(&kstar, &rstar);
        let star = Rule::new(&rule.name, lstar, kstar, rstar, lmap, rmap).map_err(|e| amalgam_error(e.to_string()))?;
        let star = if rule.checks_keys() { star } else { star.without_keys() };
        Ok(Amalgam { rule: star, at, base_r, copy_r })
    }
}

/// The images in the result of a rule's `R` parts (`map` to the amalgamated `R`), from those
/// of the amalgamated `R`'s parts.
fn images_of(map: &[Vec<Part>], images: &[Vec<Part>]) -> Vec<Vec<Part>> {
    let image = |o: usize, q: Part| if q == UNDEF { UNDEF } else { images[o][q as usize] };
    map.iter().enumerate().map(|(o, col)| col.iter().map(|&q| image(o, q)).collect()).collect()
}

/// Per object type, per part of `codom`: the part of the domain a monic `components` sends there.
fn inverse(components: &[Vec<Part>], codom: &CSet) -> Vec<Vec<Option<Part>>> {
    codom
        .schema()
        .obs()
        .map(|o| {
            let mut inv = vec![None; codom.n_parts(o) as usize];
            for (p, &q) in components[o.idx()].iter().enumerate() {
                inv[q as usize] = Some(p as Part);
            }
            inv
        })
        .collect()
}

/// The amalgamated left side `L*` (the reached elements, every attribute a variable) and its
/// inclusion into `x`.
fn left_side(reached: &Reached, x: &CSet) -> Result<(CSet, Match), RewriteError> {
    let s = x.schema().clone();
    let mut l = CSet::new(s.clone());
    for o in s.obs() {
        l.add_parts(o, reached.ids[o.idx()].len() as u32);
    }
    for o in s.obs() {
        for &h in s.homs_out(o) {
            let c = s.hom(h).codom;
            for (i, &y) in reached.ids[o.idx()].iter().enumerate() {
                let z = reached
                    .pos(c, x.subpart(y, h))
                    .ok_or_else(|| amalgam_error(format!("a matched {} points outside the match", s.ob_name(o))))?;
                l.set_subpart(i as Part, h, z);
            }
        }
    }
    let mut vars: Vec<Vec<Value>> = s.attrtypes().map(|t| vec![Value::Var(0); l.n_vars(t) as usize]).collect();
    for a in s.attrs() {
        let (o, t) = (s.attr(a).dom, s.attr_codom(a));
        for (i, &y) in reached.ids[o.idx()].iter().enumerate() {
            if let Value::Var(v) = l.attr(i as Part, a) {
                vars[t.idx()][*v as usize] = x.attr(y, a).clone();
            }
        }
    }
    let at = Match { morphism: Morphism::natural_by_construction(reached.ids.clone(), vars) };
    Ok((l, at))
}

/// Per object type, per `L*` part: its `K*` part, if kept.
type KeptIndex = Vec<Vec<Option<Part>>>;

/// The amalgamated glue `K*` (the reached elements no copy deletes) and `l* : K* -> L*`; a kept
/// element that points at a deleted one is a dangling violation inside the match.
fn glue_side(reached: &Reached, l: &CSet, x: &CSet) -> Result<(CSet, KeptIndex, Morphism), RewriteError> {
    let s = x.schema().clone();
    let mut k = CSet::new(s.clone());
    let mut kpos: KeptIndex = Vec::new();
    let mut comps: Vec<Vec<Part>> = Vec::new();
    for o in s.obs() {
        let mut pos = vec![None; reached.ids[o.idx()].len()];
        let mut comp = Vec::new();
        for (i, &del) in reached.deleted[o.idx()].iter().enumerate() {
            if !del {
                pos[i] = Some(k.add_part(o));
                comp.push(i as Part);
            }
        }
        kpos.push(pos);
        comps.push(comp);
    }
    let mut violations = Vec::new();
    for o in s.obs() {
        for &h in s.homs_out(o) {
            let c = s.hom(h).codom;
            for (kp, &lp) in comps[o.idx()].iter().enumerate() {
                let target = l.subpart(lp, h);
                match kpos[c.idx()][target as usize] {
                    Some(t) => k.set_subpart(kp as Part, h, t),
                    None => violations.push(Violation::Dangling {
                        hom: h,
                        part: reached.ids[o.idx()][lp as usize],
                        target: reached.ids[c.idx()][target as usize],
                    }),
                }
            }
        }
    }
    if !violations.is_empty() {
        let descriptions = violations.iter().map(|v| v.describe(x)).collect();
        return Err(RewriteError::Gluing { violations, descriptions });
    }
    let mut vars: Vec<Vec<Value>> = s.attrtypes().map(|t| vec![Value::Var(0); k.n_vars(t) as usize]).collect();
    for a in s.attrs() {
        let (o, t) = (s.attr(a).dom, s.attr_codom(a));
        for (kp, &lp) in comps[o.idx()].iter().enumerate() {
            if let Value::Var(v) = k.attr(kp as Part, a) {
                vars[t.idx()][*v as usize] = l.attr(lp, a).clone();
            }
        }
    }
    Ok((k, kpos, Morphism::natural_by_construction(comps, vars)))
}

/// The effect side `R*` under construction: the kept elements up to the merges the copies
/// make, then the elements each copy creates.
struct Sides<'a> {
    x: &'a CSet,
    reached: &'a Reached,
    kpos: &'a KeptIndex,
    /// Per object type, the merges of `K*` parts.
    uf: Vec<UnionFind>,
    /// Per object type, per `K*` part: its `R*` part (after [`Sides::classes`]).
    class: Vec<Vec<Part>>,
    /// Per object type, how many `R*` parts so far.
    n: Vec<Part>,
    /// Per object type, how many merge classes (the first `R*` parts; the rest are created).
    n_classes: Vec<Part>,
}

impl<'a> Sides<'a> {
    fn new(x: &'a CSet, reached: &'a Reached, kpos: &'a KeptIndex, k: &CSet) -> Sides<'a> {
        let s = x.schema();
        let uf = s.obs().map(|o| UnionFind::new(k.n_parts(o) as usize)).collect();
        Sides { x, reached, kpos, uf, class: Vec::new(), n: Vec::new(), n_classes: Vec::new() }
    }

    /// The `K*` part of the state element a rule's `L` part `p` matches, if kept.
    fn kept(&self, o: ObId, y: Part) -> Option<Part> {
        self.reached.pos(o, y).and_then(|i| self.kpos[o.idx()][i as usize])
    }

    /// Records the merges `rule` makes at a match (`R` parts with several `K` preimages).
    fn merge(&mut self, rule: &Rule, at: &dyn Fn(ObId, Part) -> Part) -> Result<(), RewriteError> {
        let s = self.x.schema().clone();
        for o in s.obs() {
            for p in rule.rhs().parts(o) {
                let mut first: Option<Part> = None;
                let pre: Vec<Part> = rule.glue().parts(o).filter(|&k| rule.r().at(o, k) == p).collect();
                for &k in pre.iter().filter(|_| pre.len() > 1) {
                    let kp = self.kept(o, at(o, rule.l().at(o, k))).ok_or_else(|| {
                        amalgam_error(format!("one copy merges a {} that another deletes", s.ob_name(o)))
                    })?;
                    match first {
                        None => first = Some(kp),
                        Some(f) => {
                            self.uf[o.idx()].union(f, kp);
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Numbers the merge classes: they are the first `R*` parts, in order of their first member.
    fn classes(&mut self) {
        for uf in &mut self.uf {
            let mut ids: FxHashMap<u32, Part> = FxHashMap::default();
            let mut class = Vec::with_capacity(uf.len());
            for k in 0..uf.len() as u32 {
                let root = uf.find(k);
                let next = ids.len() as Part;
                class.push(*ids.entry(root).or_insert(next));
            }
            self.n.push(ids.len() as Part);
            self.n_classes.push(ids.len() as Part);
            self.class.push(class);
        }
    }

    /// New `R*` parts for what `rule` creates (its `R` parts with no `K` preimage), except
    /// those `skip` names (a block's copy of the base's effect).
    fn created(&mut self, rule: &Rule, skip: &dyn Fn(ObId, Part) -> bool) -> Vec<Vec<Option<Part>>> {
        let pre = r_preimages(rule);
        let s = self.x.schema();
        s.obs()
            .map(|o| {
                rule.rhs()
                    .parts(o)
                    .map(|p| {
                        (pre[o.idx()][p as usize].is_none() && !skip(o, p)).then(|| {
                            self.n[o.idx()] += 1;
                            self.n[o.idx()] - 1
                        })
                    })
                    .collect()
            })
            .collect()
    }

    /// Per object type, per `R` part of `rule` at a match: its `R*` part (a kept one's merge
    /// class, a created one's new part, for a block's copy of the base's effect the base's).
    fn resolve_all(
        &self,
        rule: &Rule,
        at: &dyn Fn(ObId, Part) -> Part,
        new: &[Vec<Option<Part>>],
        base: Option<(&ForallBlock, &Vec<Vec<Part>>)>,
    ) -> Vec<Vec<Part>> {
        let pre = r_preimages(rule);
        let s = self.x.schema();
        let inner = base.map(|(b, _)| inverse(b.embed_r.components(), b.rule.rhs()));
        let mut out = Vec::new();
        for o in s.obs() {
            let mut col = Vec::new();
            for p in rule.rhs().parts(o) {
                let q = if let Some(k) = pre[o.idx()][p as usize] {
                    // Kept here, deleted by another copy: deletion wins (UNDEF: gone).
                    self.kept(o, at(o, rule.l().at(o, k))).map_or(UNDEF, |kp| self.class[o.idx()][kp as usize])
                } else if let Some(q) = new[o.idx()][p as usize] {
                    q
                } else {
                    let (inv, (_, base_r)) = (inner.as_ref().zip(base)).expect("only a block skips parts");
                    let bp = inv[o.idx()][p as usize].expect("skipped parts are the base's");
                    base_r[o.idx()][bp as usize]
                };
                col.push(q);
            }
            out.push(col);
        }
        out
    }

    /// `R*`: one part per merge class and created part, their morphisms from the rules' `R`s,
    /// created parts labelled as the rules label them (so the result names them).
    fn effect_side(
        &self,
        rule: &Rule,
        base_r: &[Vec<Part>],
        copies: &[Copy<'_>],
        copy_r: &[Vec<Vec<Part>>],
    ) -> Result<CSet, RewriteError> {
        let s = self.x.schema().clone();
        let mut r = CSet::new(s.clone());
        for o in s.obs() {
            r.add_parts(o, self.n[o.idx()]);
        }
        // A copy's created parts are named after the block's generators and the copy's number
        // among the copies of its block (`s[2]`), so that no two share a name.
        let set = |rr: &Rule, map: &[Vec<Part>], copy: Option<usize>, r: &mut CSet| -> Result<(), RewriteError> {
            for o in s.obs() {
                for p in rr.rhs().parts(o).filter(|&p| map[o.idx()][p as usize] != UNDEF) {
                    let q = map[o.idx()][p as usize];
                    for &h in s.homs_out(o) {
                        let c = s.hom(h).codom;
                        let t = map[c.idx()][rr.rhs().subpart(p, h) as usize];
                        if t == UNDEF {
                            let what = format!(
                                "the effect's {} points at a {} another copy deletes",
                                s.ob_name(o),
                                s.ob_name(c)
                            );
                            return Err(amalgam_error(what));
                        }
                        r.set_subpart(q, h, t);
                    }
                    match (rr.rhs().label_arc(o, p), copy) {
                        (Some(label), None) if q >= self.n_classes[o.idx()] => r.set_label(o, q, Some(label.clone())),
                        (Some(label), Some(k)) if q >= self.n_classes[o.idx()] => {
                            r.set_label(o, q, Some(Arc::from(format!("{label}[{k}]"))))
                        }
                        _ => {}
                    }
                }
            }
            Ok(())
        };
        set(rule, base_r, None, &mut r)?;
        let mut numbers: FxHashMap<usize, usize> = FxHashMap::default();
        for (c, map) in copies.iter().zip(copy_r) {
            let k = numbers.entry(c.index).or_insert(0);
            *k += 1;
            set(&c.block.rule, map, Some(*k), &mut r)?;
        }
        Ok(r)
    }

    /// `r* : K* -> R*`, sending each kept part to its class and each of its variables to what
    /// `R*` holds there.
    fn r_map(&self, k: &CSet, r: &CSet) -> Morphism {
        let s = self.x.schema();
        let mut vars: Vec<Vec<Value>> = s.attrtypes().map(|t| vec![Value::Var(0); k.n_vars(t) as usize]).collect();
        for a in s.attrs() {
            let (o, t) = (s.attr(a).dom, s.attr_codom(a));
            for kp in k.parts(o) {
                if let Value::Var(v) = k.attr(kp, a) {
                    vars[t.idx()][*v as usize] = r.attr(self.class[o.idx()][kp as usize], a).clone();
                }
            }
        }
        Morphism::natural_by_construction(self.class.clone(), vars)
    }
}

/// The attribute values the copies give `R*` parts: constants, values the matches bind,
/// computed updates; two copies that give one attribute different values conflict.
#[derive(Default)]
struct Values {
    given: FxHashMap<(AttrId, Part), Value>,
}

impl Values {
    fn give(&mut self, s: &crate::schema::Schema, a: AttrId, q: Part, v: Value) -> Result<(), RewriteError> {
        match self.given.insert((a, q), v.clone()) {
            Some(prev) if prev != v => {
                Err(RewriteError::AttrConflict { attr: s.attr(a).name.clone(), a: prev.to_string(), b: v.to_string() })
            }
            _ => Ok(()),
        }
    }

    /// The values one rule at its match gives (`skip`: a block's copy of the base's effect,
    /// given by the base): created parts' values, kept parts' values that change, updates.
    fn give_rule(
        &mut self,
        rule: &Rule,
        x: &CSet,
        m: &Match,
        map: &[Vec<Part>],
        skip: &dyn Fn(ObId, Part) -> bool,
    ) -> Result<(), RewriteError> {
        let s = x.schema().clone();
        let pre = r_preimages(rule);
        let var = |t: AttrTypeId, i: u32| m.var(t, i);
        for a in s.attrs() {
            let o = s.attr(a).dom;
            for p in rule.rhs().parts(o).filter(|&p| !skip(o, p)) {
                let Some(v) = rule.rhs_value(p, a, &var) else { continue };
                let current = pre[o.idx()][p as usize].map(|k| x.attr(m.at(o, rule.l().at(o, k)), a));
                if current != Some(&v) && map[o.idx()][p as usize] != UNDEF {
                    self.give(&s, a, map[o.idx()][p as usize], v)?;
                }
            }
        }
        for u in &rule.updates {
            let v = u.expr.eval(&var).map_err(|err| RewriteError::Eval { attr: s.attr(u.attr).name.clone(), err })?;
            let q = map[u.ob.idx()][u.part as usize];
            if q != UNDEF {
                self.give(&s, u.attr, q, v)?;
            }
        }
        Ok(())
    }

    fn write(self, r: &mut CSet) {
        for ((a, q), v) in self.given {
            r.set_attr(q, a, v);
        }
    }
}

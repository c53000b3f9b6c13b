//! The `forall` blocks of a rule, from its action's universal effects ([`NForall`]): each
//! block extends the rule's span by its own variables' elements, the constants it names, its
//! condition atoms (kept, or deleted where it deletes them), its added atoms, and a negative
//! condition per negated atom and per inequality with a constant (PDDL.md, "Universal
//! effects"). Blocks are matched freely (any objects, the parameters' included), as PDDL
//! quantifies.

use super::error::{PddlError, PddlErrorKind, PddlFile};
use super::forall::NForall;
use super::lower::{could_coincide, Compat, Var};
use super::normalize::{NAtom, NParam, NTask, NTerm};
use super::translate::{add_fact, add_object, add_object_over, prefix_map, Layout};
use super::variants::{Proto, MAX_VARIANTS};
use catplan_core::{homomorphism_extending, CSet, HomOptions, Morphism, ObId, ObSet, Part, Rule, UNDEF};
use std::sync::Arc;

/// A block over a rule's variables (`0..n`) and its own terms (`n + k` for `own[k]`).
#[derive(Clone, Debug)]
pub(crate) struct BlockProto {
    /// Its own terms: the `forall` variables (each with one type), then the constants the rule
    /// has no variable for.
    pub(crate) own: Vec<Var>,
    pub(crate) pos: Vec<NAtom<usize>>,
    pub(crate) neg: Vec<NAtom<usize>>,
    /// Pairs of terms that must be different objects, the second one of the block's own.
    pub(crate) neq: Vec<(usize, usize)>,
    pub(crate) add: Vec<NAtom<usize>>,
    pub(crate) del: Vec<NAtom<usize>>,
}

impl BlockProto {
    /// Every atom the block names (for what the schema must hold).
    pub(crate) fn atoms(&self) -> impl Iterator<Item = &NAtom<usize>> {
        self.pos.iter().chain(&self.neg).chain(&self.add).chain(&self.del)
    }
}

/// The blocks of each rule, in the order of `protos`.
pub(crate) fn lower_all(
    task: &NTask,
    compat: &Compat,
    protos: &[Proto],
    dsrc: &str,
) -> Result<Vec<Vec<BlockProto>>, PddlError> {
    protos
        .iter()
        .map(|p| {
            let a = &task.actions[p.action];
            let err = |msg: String| PddlError::at(PddlErrorKind::Unsupported, PddlFile::Domain, dsrc, a.span, msg);
            let mut out = Vec::new();
            for f in &a.forall {
                out.extend(lower(task, compat, p, f).map_err(err)?);
                if out.len() > MAX_VARIANTS {
                    return Err(err(format!("action `{}` needs more than {MAX_VARIANTS} forall blocks", a.name)));
                }
            }
            Ok(out)
        })
        .collect()
}

/// One block per choice of type for each `either` variable of `f`, over the rule `p`; the
/// variables its equalities make other terms are those terms, and its equalities and
/// inequalities of the rule's terms are decided by the rule (none where one fails).
fn lower(task: &NTask, compat: &Compat, p: &Proto, f: &NForall) -> Result<Vec<BlockProto>, String> {
    let n = p.cond.vars.len();
    let Some(subst) = equalities(task, compat, p, f)? else { return Ok(Vec::new()) };
    let mut own_neq = Vec::new();
    for &(l, r) in &f.neq {
        let (l, r) = (subst_of(&subst, l), subst_of(&subst, r));
        if matches!(l, NTerm::Own(_)) || matches!(r, NTerm::Own(_)) {
            own_neq.push((l, r));
            continue;
        }
        match one_object(task, compat, p, l, r) {
            Some(false) => {}
            Some(true) => return Ok(Vec::new()),
            None => return Err(UNDECIDED.into()),
        }
    }
    let vars: Vec<&NParam> = f.vars.iter().zip(&subst).filter(|(_, s)| s.is_none()).map(|(v, _)| v).collect();
    let index: Vec<usize> = subst
        .iter()
        .scan(0, |next, s| {
            Some(if s.is_none() {
                *next += 1;
                *next - 1
            } else {
                0
            })
        })
        .collect();
    let mut consts: Vec<usize> = Vec::new();
    let mut term = |t: NTerm| match subst_of(&subst, t) {
        NTerm::Param(i) => p.param_vars[i],
        NTerm::Own(k) => n + index[k],
        NTerm::Obj(o) => match p.cond.vars.iter().position(|v| v.constant == Some(o)) {
            Some(v) => v,
            None => {
                let j = consts.iter().position(|&c| c == o).unwrap_or_else(|| {
                    consts.push(o);
                    consts.len() - 1
                });
                n + vars.len() + j
            }
        },
    };
    let mut atoms = |list: &[NAtom<NTerm>]| -> Vec<NAtom<usize>> {
        list.iter().map(|a| NAtom { pred: a.pred, args: a.args.iter().map(|&t| term(t)).collect() }).collect()
    };
    let (pos, neg, add, del) = (atoms(&f.pos), atoms(&f.neg), atoms(&f.add), atoms(&f.del));
    let mut neq = Vec::new();
    for &(l, r) in &own_neq {
        let (a, b) = (term(l), term(r));
        neq.push((a.min(b), a.max(b)));
    }
    let mut choices: Vec<Vec<usize>> = vec![Vec::new()];
    for v in &vars {
        choices = choices
            .iter()
            .flat_map(|c| {
                v.types.iter().map(move |&t| {
                    let mut c = c.clone();
                    c.push(t);
                    c
                })
            })
            .collect();
    }
    let constant = |o: usize| {
        let obj = &task.objects[o];
        Var { name: obj.name.clone(), types: obj.types.clone(), constant: Some(o), span: Default::default() }
    };
    let mut out = Vec::new();
    for choice in choices {
        let mut own: Vec<Var> = vars
            .iter()
            .zip(&choice)
            .map(|(v, &t)| Var { name: v.name.clone(), types: vec![t], constant: None, span: v.span })
            .collect();
        own.extend(consts.iter().map(|&o| constant(o)));
        out.push(BlockProto {
            own,
            pos: pos.clone(),
            neg: neg.clone(),
            neq: neq.clone(),
            add: add.clone(),
            del: del.clone(),
        });
    }
    Ok(out)
}

/// The term `t` stands for: the term an equality makes it, if it is a variable of the block
/// that one makes another term.
fn subst_of(subst: &[Option<NTerm>], t: NTerm) -> NTerm {
    match t {
        NTerm::Own(k) => subst[k].unwrap_or(t),
        other => other,
    }
}

/// Why a block cannot be lowered: a condition on the rule's terms that its cases leave open.
const UNDECIDED: &str =
    "an equality or inequality inside `forall` of terms that are not its variables, which the action's cases do not decide";

/// Whether the terms `l` and `r` of rule `p` (neither a block's variable) are one object in
/// every match of `p` (`Some(true)`), in none (`Some(false)`), or may be either (`None`).
fn one_object(task: &NTask, compat: &Compat, p: &Proto, l: NTerm, r: NTerm) -> Option<bool> {
    let var = |t: NTerm| match t {
        NTerm::Param(i) => Some(p.param_vars[i]),
        NTerm::Obj(o) => p.cond.vars.iter().position(|v| v.constant == Some(o)),
        NTerm::Own(_) => None,
    };
    let (a, b) = (var(l)?, var(r)?);
    let (va, vb) = (&p.cond.vars[a], &p.cond.vars[b]);
    if a == b {
        Some(true)
    } else if !could_coincide(task, compat, va, vb) || p.cond.neq.contains(&(a.min(b), a.max(b))) {
        Some(false)
    } else {
        None
    }
}

/// Per variable of `f`, the term its equalities make it (`None`: it stays a variable of the
/// block), each a term that stays; `None` where an equality of the rule's terms fails.
///
/// # Errors
/// An equality of the rule's terms that the rule leaves open, or one that makes a variable a
/// term that may have another type.
fn equalities(task: &NTask, compat: &Compat, p: &Proto, f: &NForall) -> Result<Option<Vec<Option<NTerm>>>, String> {
    let mut subst: Vec<Option<NTerm>> = vec![None; f.vars.len()];
    for &(l, r) in &f.eq {
        let (l, r) = (resolve(&subst, l), resolve(&subst, r));
        let (k, t) = match (l, r) {
            _ if l == r => continue,
            (NTerm::Own(a), NTerm::Own(b)) if fits(task, p, f, NTerm::Own(b), &f.vars[a].types) => (a, NTerm::Own(b)),
            (NTerm::Own(k), t) | (t, NTerm::Own(k)) => (k, t),
            _ => match one_object(task, compat, p, l, r) {
                Some(true) => continue,
                Some(false) => return Ok(None),
                None => return Err(UNDECIDED.into()),
            },
        };
        if !fits(task, p, f, t, &f.vars[k].types) {
            let v = &f.vars[k].name;
            return Err(format!("an equality inside `forall` makes `?{v}` a term that may not have its type"));
        }
        subst[k] = Some(t);
    }
    Ok(Some((0..subst.len()).map(|k| subst[k].map(|t| resolve(&subst, t))).collect()))
}

/// `t` with the substitutions `subst` followed to a term that stays.
fn resolve(subst: &[Option<NTerm>], mut t: NTerm) -> NTerm {
    while let NTerm::Own(k) = t {
        match subst[k] {
            Some(u) => t = u,
            None => break,
        }
    }
    t
}

/// Whether every object the term `t` may be has one of the types `want`.
fn fits(task: &NTask, p: &Proto, f: &NForall, t: NTerm, want: &[usize]) -> bool {
    let sub = |have: &[usize]| have.iter().all(|&h| want.iter().any(|&w| task.is_subtype(h, w)));
    match t {
        NTerm::Param(i) => sub(&p.cond.vars[p.param_vars[i]].types),
        NTerm::Own(j) => sub(&f.vars[j].types),
        NTerm::Obj(o) => {
            let has = task.closure(&task.objects[o].types);
            want.iter().any(|&w| has[w])
        }
    }
}

/// Adds the blocks to `rule`, whose variables have the elements `elems` (in its `K`, hence
/// in `L` and `R`) and whose unit element is `unit` (`UNDEF` if it has none).
pub(crate) fn add_blocks(
    task: &NTask,
    layout: &Layout,
    blocks: &[BlockProto],
    elems: &[Vec<Part>],
    unit: Part,
    rule: &mut Rule,
) {
    for b in blocks {
        let (block, el, ek, er) = block_rule(task, layout, b, elems, unit, rule);
        rule.add_forall(block, el, ek, er).expect("a block extends its rule");
    }
}

/// What a block adds to each side of its rule before the side's own atoms: its own terms'
/// elements (with markers for constants), a unit element if it needs one the rule lacks, and
/// its kept condition atoms. Returns the elements of every term and the unit element.
fn add_common(
    task: &NTask,
    layout: &Layout,
    (b, same): (&BlockProto, Option<(usize, usize)>),
    elems: &[Vec<Part>],
    unit: Part,
    x: &mut CSet,
) -> (Vec<Vec<Part>>, Part) {
    let mut all = elems.to_vec();
    for v in &b.own {
        let e = match same {
            Some((lo, hi)) if hi == all.len() => add_object_over(task, layout, x, &v.types, &all[lo], None),
            _ => add_object(task, layout, x, &v.types, None),
        };
        if let Some(t) = layout.main_type(task, &v.types) {
            x.set_label(layout.type_ob[t].expect("kept"), e[t], Some(Arc::from(v.name.as_str())));
        }
        if let Some(c) = v.constant {
            let (mob, h, mt) = layout.marker[c].expect("constants of blocks have markers");
            let m = x.add_part(mob);
            x.set_subpart(m, h, e[mt]);
        }
        all.push(e);
    }
    let unit = match (unit, layout.unit) {
        (UNDEF, Some(u)) if b.atoms().any(|a| a.args.is_empty()) => x.add_part(u),
        _ => unit,
    };
    for a in b.pos.iter().filter(|a| !b.del.contains(a)) {
        add_fact(layout, x, a, &all, unit);
    }
    (all, unit)
}

/// The block's rule `L_b <- K_b -> R_b` and the embeddings of the rule's span into it.
fn block_rule(
    task: &NTask,
    layout: &Layout,
    b: &BlockProto,
    elems: &[Vec<Part>],
    unit: Part,
    rule: &Rule,
) -> (Rule, Morphism, Morphism, Morphism) {
    let (mut k, mut r) = (rule.glue().clone(), rule.rhs().clone());
    add_common(task, layout, (b, None), elems, unit, &mut k);
    let (l, all, lunit) = block_lhs(task, layout, (b, None), elems, unit, rule);
    let (rall, runit) = add_common(task, layout, (b, None), elems, unit, &mut r);
    for a in &b.add {
        add_fact(layout, &mut r, a, &rall, runit);
    }
    let lb = leg(rule.glue(), &k, rule.l(), rule.lhs(), &l);
    let rb = leg(rule.glue(), &k, rule.r(), rule.rhs(), &r);
    let (el, ek, er) = (prefix_map(rule.lhs(), &l), prefix_map(rule.glue(), &k), prefix_map(rule.rhs(), &r));
    let mut block =
        Rule::new(&rule.name, l.clone(), k, r, lb, rb).expect("the translation builds natural, monic spans");
    block.monic = ObSet::None;
    for a in &b.neg {
        let mut n = l.clone();
        add_fact(layout, &mut n, a, &all, lunit);
        block.add_nac_with_monic(n.clone(), prefix_map(&l, &n), ObSet::None).expect("the inclusion is natural");
    }
    for &(lo, hi) in &b.neq {
        // The two terms one object: the block's pattern with them identified, if it exists.
        let (n, nall, _) = block_lhs(task, layout, (b, Some((lo, hi))), elems, unit, rule);
        let s = l.schema();
        let fixed: Vec<(ObId, Part, Part)> = s
            .obs()
            .flat_map(|o| rule.lhs().parts(o).map(move |x| (o, x, x)))
            .chain(all.iter().zip(&nall).skip(elems.len()).flat_map(|(e, f)| {
                layout
                    .kept_order
                    .iter()
                    .filter(|&&t| e[t] != UNDEF)
                    .map(|&t| (layout.type_ob[t].expect("kept"), e[t], f[t]))
            }))
            .collect();
        let free = HomOptions { monic: ObSet::None, ..Default::default() };
        if let Some(map) = homomorphism_extending(&l, &n, &free, &fixed) {
            block.add_nac_with_monic(n, map, ObSet::None).expect("a homomorphism");
        }
    }
    (block, el, ek, er)
}

/// The block's `L_b`: the rule's `L`, the common parts, the deleted atoms (with `same`, the
/// two terms one object); with the elements of every term and the unit element.
fn block_lhs(
    task: &NTask,
    layout: &Layout,
    (b, same): (&BlockProto, Option<(usize, usize)>),
    elems: &[Vec<Part>],
    unit: Part,
    rule: &Rule,
) -> (CSet, Vec<Vec<Part>>, Part) {
    let mut l = rule.lhs().clone();
    let (all, lunit) = add_common(task, layout, (b, same), elems, unit, &mut l);
    for a in &b.del {
        add_fact(layout, &mut l, a, &all, lunit);
    }
    (l, all, lunit)
}

/// A leg `K_b -> X_b` of the block: the rule's leg `K -> X` on the rule's part of `K_b`, and
/// the block's common parts (added after `K`'s to `K_b` and after `X`'s to `X_b`) in order.
fn leg(k: &CSet, kb: &CSet, f: &Morphism, x: &CSet, xb: &CSet) -> Morphism {
    let s = k.schema();
    let components = s
        .obs()
        .map(|o| {
            let base = f.component(o).iter().copied();
            let extra = (0..kb.n_parts(o) - k.n_parts(o)).map(|j| x.n_parts(o) + j);
            base.chain(extra).collect()
        })
        .collect();
    let vars = s.attrtypes().map(|_| Vec::new()).collect();
    Morphism::new(kb, xb, components, vars).expect("the block's legs are natural")
}

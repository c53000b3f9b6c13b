//! The `forall` blocks of a rule, from its action's universal effects ([`NForall`]): each
//! block extends the rule's span by its own variables' elements, the constants it names, its
//! condition atoms (kept, or deleted where it deletes them), its added atoms, and a negative
//! condition per negated atom and per inequality with a constant (PDDL.md, "Universal
//! effects"). Blocks are matched freely (any objects, the parameters' included), as PDDL
//! quantifies.

use super::error::{PddlError, PddlErrorKind, PddlFile};
use super::forall::NForall;
use super::lower::{minimal_types, Var};
use super::normalize::{NAtom, NTask, NTerm};
use super::translate::{add_fact, add_object, prefix_map, Layout};
use super::variants::{Proto, MAX_VARIANTS};
use catplan_core::{CSet, Morphism, ObSet, Part, Rule, UNDEF};
use std::sync::Arc;

/// A block over a rule's variables (`0..n`) and its own terms (`n + k` for `own[k]`).
#[derive(Clone, Debug)]
pub(crate) struct BlockProto {
    /// Its own terms: the `forall` variables (each with one type), then the constants the rule
    /// has no variable for.
    pub(crate) own: Vec<Var>,
    pub(crate) pos: Vec<NAtom<usize>>,
    pub(crate) neg: Vec<NAtom<usize>>,
    /// Pairs (term, object): the term is not that constant.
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
pub(crate) fn lower_all(task: &NTask, protos: &[Proto], dsrc: &str) -> Result<Vec<Vec<BlockProto>>, PddlError> {
    protos
        .iter()
        .map(|p| {
            let a = &task.actions[p.action];
            let err = |msg: String| PddlError::at(PddlErrorKind::Unsupported, PddlFile::Domain, dsrc, a.span, msg);
            let mut out = Vec::new();
            for f in &a.forall {
                out.extend(lower(task, p, f).map_err(err)?);
                if out.len() > MAX_VARIANTS {
                    return Err(err(format!("action `{}` needs more than {MAX_VARIANTS} forall blocks", a.name)));
                }
            }
            Ok(out)
        })
        .collect()
}

/// One block per choice of type for each `either` variable of `f`, over the rule `p`.
fn lower(task: &NTask, p: &Proto, f: &NForall) -> Result<Vec<BlockProto>, String> {
    let n = p.cond.vars.len();
    let mut consts: Vec<usize> = Vec::new();
    let mut term = |t: NTerm| match t {
        NTerm::Param(i) => p.param_vars[i],
        NTerm::Own(k) => n + k,
        NTerm::Obj(o) => match p.cond.vars.iter().position(|v| v.constant == Some(o)) {
            Some(v) => v,
            None => {
                let j = consts.iter().position(|&c| c == o).unwrap_or_else(|| {
                    consts.push(o);
                    consts.len() - 1
                });
                n + f.vars.len() + j
            }
        },
    };
    let mut atoms = |list: &[NAtom<NTerm>]| -> Vec<NAtom<usize>> {
        list.iter().map(|a| NAtom { pred: a.pred, args: a.args.iter().map(|&t| term(t)).collect() }).collect()
    };
    let (pos, neg, add, del) = (atoms(&f.pos), atoms(&f.neg), atoms(&f.add), atoms(&f.del));
    let mut neq = Vec::new();
    for &(l, r) in &f.neq {
        let (t, o) = match (l, r) {
            (NTerm::Obj(o), t) | (t, NTerm::Obj(o)) => (t, o),
            _ => return Err("inequalities between variables inside `forall` are not supported".into()),
        };
        neq.push((term(t), o));
    }
    let mut choices: Vec<Vec<usize>> = vec![Vec::new()];
    for v in &f.vars {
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
        let mut own: Vec<Var> = f
            .vars
            .iter()
            .zip(&choice)
            .map(|(v, &t)| Var { name: v.name.clone(), types: vec![t], constant: None, span: v.span })
            .collect();
        own.extend(consts.iter().map(|&o| constant(o)));
        let b = BlockProto { own, pos: pos.clone(), neg: neg.clone(), neq: neq.clone(), add: add.clone(), del: del.clone() };
        check_neq(task, p, &b)?;
        out.push(b);
    }
    Ok(out)
}

/// Each inequality's term has an element where its constant's marker points.
fn check_neq(task: &NTask, p: &Proto, b: &BlockProto) -> Result<(), String> {
    for &(t, o) in &b.neq {
        let var = if t < p.cond.vars.len() { &p.cond.vars[t] } else { &b.own[t - p.cond.vars.len()] };
        let mt = minimal_types(task, &task.objects[o].types)[0];
        if !task.closure(&var.types)[mt] {
            return Err(format!(
                "`(not (= ?{} {}))` inside `forall`: the variable's type is more general than the constant's",
                var.name, task.objects[o].name
            ));
        }
    }
    Ok(())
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
    b: &BlockProto,
    elems: &[Vec<Part>],
    unit: Part,
    x: &mut CSet,
) -> (Vec<Vec<Part>>, Part) {
    let mut all = elems.to_vec();
    for v in &b.own {
        let e = add_object(task, layout, x, &v.types, None);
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
    let (mut k, mut l, mut r) = (rule.glue().clone(), rule.lhs().clone(), rule.rhs().clone());
    add_common(task, layout, b, elems, unit, &mut k);
    let (all, lunit) = add_common(task, layout, b, elems, unit, &mut l);
    for a in &b.del {
        add_fact(layout, &mut l, a, &all, lunit);
    }
    let (rall, runit) = add_common(task, layout, b, elems, unit, &mut r);
    for a in &b.add {
        add_fact(layout, &mut r, a, &rall, runit);
    }
    let lb = leg(rule.glue(), &k, rule.l(), rule.lhs(), &l);
    let rb = leg(rule.glue(), &k, rule.r(), rule.rhs(), &r);
    let (el, ek, er) = (prefix_map(rule.lhs(), &l), prefix_map(rule.glue(), &k), prefix_map(rule.rhs(), &r));
    let mut block = Rule::new(&rule.name, l.clone(), k, r, lb, rb).expect("the translation builds natural, monic spans");
    block.monic = ObSet::None;
    for a in &b.neg {
        let mut n = l.clone();
        add_fact(layout, &mut n, a, &all, lunit);
        block.add_nac_with_monic(n.clone(), prefix_map(&l, &n), ObSet::None).expect("the inclusion is natural");
    }
    for &(t, o) in &b.neq {
        let mut n = l.clone();
        let (mob, h, mt) = layout.marker[o].expect("constants of blocks have markers");
        let m = n.add_part(mob);
        n.set_subpart(m, h, all[t][mt]);
        block.add_nac_with_monic(n.clone(), prefix_map(&l, &n), ObSet::None).expect("the inclusion is natural");
    }
    (block, el, ek, er)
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

//! From a STRIPS action schema to the DPO rules that together apply exactly where it applies
//! and do exactly what it does (PDDL.md, "PDDL translation").
//!
//! A DPO match may send two parameters to one object (the rules are not monic on objects),
//! but it cannot delete a fact that another part of the precondition also matches (the
//! identification condition), and it cannot delete a fact it does not match. So an action
//! becomes several rules:
//!
//! - one per choice of type for each `(either ...)` parameter;
//! - one per subset of the deleted atoms that are not preconditions, present (matched and
//!   deleted) or absent (a negative condition, nothing to delete);
//! - one per way of identifying parameters that makes two precondition atoms, one of them
//!   deleted, the same atom (the rule with the parameters merged deletes it once).
//!
//! Every ground action of the PDDL task is then a match of exactly one rule. Positive
//! equalities merge parameters; `(not (= ?x ?y))` becomes an injectivity constraint.

use super::error::{PddlError, PddlErrorKind, PddlFile};
use super::normalize::{NAtom, NTask, NTerm};
use std::collections::HashSet;

/// At most this many rules per action.
pub(crate) const MAX_VARIANTS: usize = 256;

/// A variable of a rule: what a parameter (or several equal ones, or a constant) stands for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Var {
    /// The generator name stem (the first parameter's name, or the constant's).
    pub(crate) name: String,
    /// The types the object must have (all of them; no one an ancestor of another).
    pub(crate) types: Vec<usize>,
    /// The object it must be, for a constant.
    pub(crate) constant: Option<usize>,
}

/// One rule of an action, over its variables.
#[derive(Clone, Debug)]
pub(crate) struct Proto {
    /// The action (index into [`NTask::actions`]).
    pub(crate) action: usize,
    pub(crate) vars: Vec<Var>,
    /// Per PDDL parameter, its variable.
    pub(crate) param_vars: Vec<usize>,
    /// Precondition atoms (kept unless also in `del`).
    pub(crate) pre: Vec<NAtom<usize>>,
    /// Deleted atoms, all among `pre`.
    pub(crate) del: Vec<NAtom<usize>>,
    /// Added atoms, none among the kept preconditions.
    pub(crate) add: Vec<NAtom<usize>>,
    /// Atoms that must be absent.
    pub(crate) neg: Vec<NAtom<usize>>,
    /// Variables that must stand for different objects.
    pub(crate) neq: Vec<(usize, usize)>,
    pub(crate) cost: f64,
}

/// Every rule of every action, statically impossible ones left out.
pub(crate) fn all_protos(task: &NTask, dsrc: &str) -> Result<Vec<Proto>, PddlError> {
    let compat = Compat::new(task);
    let mut out = Vec::new();
    for (ai, _) in task.actions.iter().enumerate() {
        out.extend(action_protos(task, &compat, ai, dsrc)?);
    }
    Ok(prune_static(task, out))
}

/// Which sets of types some object has all of.
struct Compat {
    closures: Vec<Vec<bool>>,
}

impl Compat {
    fn new(task: &NTask) -> Compat {
        let mut seen = HashSet::new();
        let closures = task.objects.iter().map(|o| task.closure(&o.types)).filter(|c| seen.insert(c.clone())).collect();
        Compat { closures }
    }
    /// Whether some object has every type in `types`.
    fn possible(&self, types: &[usize]) -> bool {
        self.closures.iter().any(|c| types.iter().all(|&t| c[t]))
    }
}

fn too_large(task: &NTask, ai: usize, dsrc: &str) -> PddlError {
    let a = &task.actions[ai];
    PddlError::at(
        PddlErrorKind::TooLarge,
        PddlFile::Domain,
        dsrc,
        a.span,
        format!("action `{}` needs more than {MAX_VARIANTS} rules (either-typed parameters, deletes of atoms that are not preconditions, or deleted preconditions that may coincide)", a.name),
    )
}

/// The rules of one action.
fn action_protos(task: &NTask, compat: &Compat, ai: usize, dsrc: &str) -> Result<Vec<Proto>, PddlError> {
    let a = &task.actions[ai];
    // One choice of type per `either` parameter.
    let mut choices: Vec<Vec<usize>> = vec![Vec::new()];
    for p in &a.params {
        let mut next = Vec::new();
        for c in &choices {
            for &t in &p.types {
                let mut c = c.clone();
                c.push(t);
                next.push(c);
            }
        }
        choices = next;
        if choices.len() > MAX_VARIANTS {
            return Err(too_large(task, ai, dsrc));
        }
    }
    let mut out = Vec::new();
    for choice in choices {
        // Variables: the parameters, then each constant named.
        let mut vars: Vec<Var> = a
            .params
            .iter()
            .zip(&choice)
            .map(|(p, &t)| Var { name: p.name.clone(), types: vec![t], constant: None })
            .collect();
        let mut var_of_obj: Vec<(usize, usize)> = Vec::new();
        let mut var_of = |t: NTerm, vars: &mut Vec<Var>| -> usize {
            match t {
                NTerm::Param(i) => i,
                NTerm::Obj(o) => match var_of_obj.iter().find(|(ob, _)| *ob == o) {
                    Some(&(_, v)) => v,
                    None => {
                        vars.push(Var {
                            name: task.objects[o].name.clone(),
                            types: task.objects[o].types.clone(),
                            constant: Some(o),
                        });
                        var_of_obj.push((o, vars.len() - 1));
                        vars.len() - 1
                    }
                },
            }
        };
        let mut atoms = |list: &[NAtom<NTerm>], vars: &mut Vec<Var>| -> Vec<NAtom<usize>> {
            list.iter()
                .map(|at| NAtom { pred: at.pred, args: at.args.iter().map(|&t| var_of(t, vars)).collect() })
                .collect()
        };
        let pre = atoms(&a.pre, &mut vars);
        let del = atoms(&a.del, &mut vars);
        let add = atoms(&a.add, &mut vars);
        let neg = atoms(&a.neg, &mut vars);
        let mut pairs = |list: &[(NTerm, NTerm)], vars: &mut Vec<Var>| -> Vec<(usize, usize)> {
            list.iter().map(|&(l, r)| (var_of(l, vars), var_of(r, vars))).collect()
        };
        let eq = pairs(&a.eq, &mut vars);
        let neq = pairs(&a.neq, &mut vars);
        let base = Proto {
            action: ai,
            param_vars: (0..a.params.len()).collect(),
            vars,
            pre,
            del,
            add,
            neg,
            neq,
            cost: a.cost,
        };
        // Positive equalities merge variables.
        let Some(base) = merge(task, compat, &base, &eq) else { continue };
        // Deletes of atoms that are not preconditions: present (deleted) or absent.
        let extra: Vec<NAtom<usize>> = base.del.iter().filter(|d| !base.pre.contains(d)).cloned().collect();
        if extra.len() > 8 {
            return Err(too_large(task, ai, dsrc));
        }
        for mask in 0..(1u32 << extra.len()) {
            let mut p = base.clone();
            for (k, d) in extra.iter().enumerate() {
                if mask & (1 << k) != 0 {
                    p.pre.push(d.clone());
                } else {
                    p.del.retain(|x| x != d);
                    p.neg.push(d.clone());
                }
            }
            let Some(p) = clean(task, compat, p) else { continue };
            collapse(task, compat, p, &mut out);
            if out.len() > MAX_VARIANTS {
                return Err(too_large(task, ai, dsrc));
            }
        }
    }
    Ok(out)
}

/// Adds `p` and every rule made from it by merging the variables of two precondition atoms,
/// one of them deleted, that could be the same atom.
fn collapse(task: &NTask, compat: &Compat, p: Proto, out: &mut Vec<Proto>) {
    let n = p.vars.len();
    let mut seen: HashSet<Vec<usize>> = HashSet::new();
    // Work items: the rule, and the class of each original variable in it.
    let mut queue: Vec<(Proto, Vec<usize>)> = vec![(p, (0..n).collect())];
    seen.insert((0..n).collect());
    while let Some((q, classes)) = queue.pop() {
        for i in 0..q.pre.len() {
            for j in i + 1..q.pre.len() {
                let (a, b) = (&q.pre[i], &q.pre[j]);
                if a.pred != b.pred || !(q.del.contains(a) || q.del.contains(b)) {
                    continue;
                }
                let pairs: Vec<(usize, usize)> =
                    a.args.iter().zip(&b.args).filter(|(x, y)| x != y).map(|(&x, &y)| (x, y)).collect();
                let Some(merged) = merge_tracked(task, compat, &q, &pairs) else { continue };
                let (r, map) = merged;
                let key = canonical(&classes.iter().map(|&c| map[c]).collect::<Vec<_>>());
                if seen.insert(key.clone()) {
                    queue.push((r, key));
                }
            }
        }
        out.push(q);
        if out.len() > MAX_VARIANTS {
            return;
        }
    }
}

/// Renumbers classes by first occurrence, so equal partitions have equal keys.
fn canonical(classes: &[usize]) -> Vec<usize> {
    let mut names: Vec<(usize, usize)> = Vec::new();
    classes
        .iter()
        .map(|&c| match names.iter().find(|(k, _)| *k == c) {
            Some(&(_, v)) => v,
            None => {
                names.push((c, names.len()));
                names.len() - 1
            }
        })
        .collect()
}

/// `p` with the variables of each pair merged, or `None` if that can never apply.
fn merge(task: &NTask, compat: &Compat, p: &Proto, pairs: &[(usize, usize)]) -> Option<Proto> {
    merge_tracked(task, compat, p, pairs).map(|(q, _)| q)
}

/// As [`merge`], also returning the new index of each old variable.
fn merge_tracked(task: &NTask, compat: &Compat, p: &Proto, pairs: &[(usize, usize)]) -> Option<(Proto, Vec<usize>)> {
    let n = p.vars.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], x: usize) -> usize {
        let mut r = x;
        while parent[r] != r {
            r = parent[r];
        }
        let mut y = x;
        while parent[y] != r {
            let next = parent[y];
            parent[y] = r;
            y = next;
        }
        r
    }
    for &(a, b) in pairs {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        if ra != rb {
            // The smaller index stays the representative (so a parameter names the class).
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            parent[hi] = lo;
        }
    }
    let mut map = vec![usize::MAX; n];
    let mut vars: Vec<Var> = Vec::new();
    for v in 0..n {
        let r = find(&mut parent, v);
        if map[r] == usize::MAX {
            map[r] = vars.len();
            vars.push(p.vars[r].clone());
        }
        map[v] = map[r];
        if r != v {
            let merged = &mut vars[map[r]];
            let other = &p.vars[v];
            match (merged.constant, other.constant) {
                (Some(a), Some(b)) if a != b => return None,
                (None, Some(b)) => {
                    merged.constant = Some(b);
                    merged.name = other.name.clone();
                }
                _ => {}
            }
            for &t in &other.types {
                merged.types.push(t);
            }
        }
    }
    for v in &mut vars {
        v.types = minimal_types(task, &v.types);
        match v.constant {
            Some(c) => {
                let have = task.closure(&task.objects[c].types);
                if !v.types.iter().all(|&t| have[t]) {
                    return None;
                }
                v.types = minimal_types(task, &task.objects[c].types);
            }
            None => {
                if !compat.possible(&v.types) {
                    return None;
                }
            }
        }
    }
    let remap = |list: &[NAtom<usize>]| -> Vec<NAtom<usize>> {
        list.iter().map(|a| NAtom { pred: a.pred, args: a.args.iter().map(|&x| map[x]).collect() }).collect()
    };
    let q = Proto {
        action: p.action,
        param_vars: p.param_vars.iter().map(|&x| map[x]).collect(),
        pre: remap(&p.pre),
        del: remap(&p.del),
        add: remap(&p.add),
        neg: remap(&p.neg),
        neq: p.neq.iter().map(|&(a, b)| (map[a], map[b])).collect(),
        vars,
        cost: p.cost,
    };
    clean(task, compat, q).map(|q| (q, map))
}

/// The most specific of `types` (drops every type that is an ancestor of another), in order.
pub(crate) fn minimal_types(task: &NTask, types: &[usize]) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    for &t in types {
        if out.contains(&t) {
            continue;
        }
        if types.iter().any(|&u| u != t && task.is_subtype(u, t)) {
            continue;
        }
        out.push(t);
    }
    out
}

/// Brings the lists to their normal form: no repeats, no atom both deleted and added (it
/// stays), no added atom among the kept preconditions (adding it changes nothing), no
/// inequality that always holds. `None` if the rule can never apply (an atom both required
/// and forbidden, a variable unequal to itself).
fn clean(task: &NTask, compat: &Compat, mut p: Proto) -> Option<Proto> {
    let _ = compat;
    dedupe(&mut p.pre);
    dedupe(&mut p.del);
    dedupe(&mut p.add);
    dedupe(&mut p.neg);
    let add = p.add.clone();
    p.del.retain(|d| !add.contains(d));
    let kept: Vec<NAtom<usize>> = p.pre.iter().filter(|a| !p.del.contains(a)).cloned().collect();
    p.add.retain(|a| !kept.contains(a));
    if p.neg.iter().any(|n| p.pre.contains(n)) {
        return None;
    }
    let mut neq = Vec::new();
    for &(a, b) in &p.neq {
        if a == b {
            return None;
        }
        let (va, vb) = (&p.vars[a], &p.vars[b]);
        if va.constant.is_some() && vb.constant.is_some() {
            continue; // two different constants
        }
        let mut both = va.types.clone();
        both.extend(vb.types.iter().copied());
        let possible = task.objects.iter().any(|o| {
            let c = task.closure(&o.types);
            both.iter().all(|&t| c[t])
        });
        if !possible {
            continue; // no object is of both types
        }
        let key = (a.min(b), a.max(b));
        if !neq.contains(&key) {
            neq.push(key);
        }
    }
    p.neq = neq;
    Some(p)
}

fn dedupe<T: PartialEq>(v: &mut Vec<T>) {
    let mut i = 0;
    while i < v.len() {
        if v[..i].contains(&v[i]) {
            v.remove(i);
        } else {
            i += 1;
        }
    }
}

/// Leaves out rules that can never apply: a precondition atom of a predicate that is never
/// true (not initially, added by no rule), a static precondition on constants that does not
/// hold, a variable that no object satisfies the static unary preconditions of, a negative
/// static condition on constants that holds. Repeated until nothing changes.
fn prune_static(task: &NTask, mut protos: Vec<Proto>) -> Vec<Proto> {
    let n_preds = task.preds.len();
    let mut init_of: Vec<Vec<&NAtom<usize>>> = vec![Vec::new(); n_preds];
    for a in &task.init {
        init_of[a.pred].push(a);
    }
    loop {
        let mut changes = vec![false; n_preds];
        for p in &protos {
            for a in p.add.iter().chain(&p.del) {
                changes[a.pred] = true;
            }
        }
        let before = protos.len();
        protos.retain(|p| {
            let ground =
                |a: &NAtom<usize>| -> Option<Vec<usize>> { a.args.iter().map(|&v| p.vars[v].constant).collect() };
            for a in &p.pre {
                if !changes[a.pred] {
                    if init_of[a.pred].is_empty() {
                        return false;
                    }
                    if let Some(g) = ground(a) {
                        if !init_of[a.pred].iter().any(|i| i.args == g) {
                            return false;
                        }
                    }
                }
            }
            for a in &p.neg {
                if !changes[a.pred] {
                    if let Some(g) = ground(a) {
                        if init_of[a.pred].iter().any(|i| i.args == g) {
                            return false;
                        }
                    }
                }
            }
            // Static unary preconditions: some object must satisfy all of a variable's.
            for (v, var) in p.vars.iter().enumerate() {
                let unary: Vec<usize> = p
                    .pre
                    .iter()
                    .filter(|a| !changes[a.pred] && a.args.len() == 1 && a.args[0] == v)
                    .map(|a| a.pred)
                    .collect();
                if unary.is_empty() {
                    continue;
                }
                let candidates = |o: usize| {
                    let c = task.closure(&task.objects[o].types);
                    var.types.iter().all(|&t| c[t])
                        && var.constant.is_none_or(|k| k == o)
                        && unary.iter().all(|&q| init_of[q].iter().any(|i| i.args[0] == o))
                };
                if !(0..task.objects.len()).any(candidates) {
                    return false;
                }
            }
            true
        });
        if protos.len() == before {
            return protos;
        }
    }
}

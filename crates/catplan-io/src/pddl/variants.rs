//! From an action schema to the DPO rules that together apply exactly where it applies and
//! do exactly what it does (PDDL.md, "PDDL translation").
//!
//! A DPO match may send two parameters to one object (the rules are not monic on objects),
//! but it cannot delete a fact that another part of the precondition also matches (the
//! identification condition), and it cannot delete a fact it does not match. So an action
//! becomes several rules:
//!
//! - one per choice of type for each `(either ...)` variable;
//! - one per way the conditions of its conditional effects hold or fail (disjoint cases);
//! - one per subset of the deleted atoms that are not preconditions, present (matched and
//!   deleted) or absent (a negative condition, nothing to delete);
//! - one per way of identifying variables that makes two precondition atoms, one of them
//!   deleted, the same atom (the rule with the variables merged deletes it once);
//! - where a negative condition has inequalities, one per way its variables that may be one
//!   object are one object or different (its patterns are then injective where they say so).
//!
//! Every ground action of the PDDL task, with objects for its `exists` variables, is then a
//! match of exactly one rule. Positive equalities merge variables; `(not (= ?x ?y))` becomes
//! an injectivity constraint.

use super::error::{PddlError, PddlErrorKind, PddlFile};
use super::lower::{clean_cond, could_coincide, dedupe, merge_cond, rule_nacs, Compat, Cond, Lowering, Nac, Neg};
use super::normalize::{NAtom, NTask};
use std::collections::HashSet;

/// At most this many rules per action.
pub(crate) const MAX_VARIANTS: usize = 1024;

/// One rule of an action, over its variables.
#[derive(Clone, Debug)]
pub(crate) struct Proto {
    /// The action (index into [`NTask::actions`]).
    pub(crate) action: usize,
    /// The precondition: its atoms are kept unless also in `del`.
    pub(crate) cond: Cond,
    /// Per PDDL parameter, its variable (the other variables are `exists` variables and
    /// constants).
    pub(crate) param_vars: Vec<usize>,
    /// Deleted atoms, all among the precondition's.
    pub(crate) del: Vec<NAtom<usize>>,
    /// Added atoms, none among the kept preconditions.
    pub(crate) add: Vec<NAtom<usize>>,
    pub(crate) cost: f64,
    /// The negative application conditions that say `cond.neg` (filled last).
    pub(crate) nacs: Vec<Nac>,
}

/// Every rule of every action, statically impossible ones left out.
pub(crate) fn all_protos(task: &NTask, compat: &Compat, dsrc: &str) -> Result<Vec<Proto>, PddlError> {
    let mut out = Vec::new();
    for (ai, _) in task.actions.iter().enumerate() {
        let mut protos = action_protos(task, compat, ai, dsrc)?;
        for p in &mut protos {
            p.nacs = rule_nacs(task, compat, &p.cond, MAX_VARIANTS).ok_or_else(|| too_large(task, ai, dsrc))?;
        }
        out.extend(protos);
    }
    Ok(prune_static(task, out))
}

fn too_large(task: &NTask, ai: usize, dsrc: &str) -> PddlError {
    let a = &task.actions[ai];
    PddlError::at(
        PddlErrorKind::TooLarge,
        PddlFile::Domain,
        dsrc,
        a.span,
        format!("action `{}` needs more than {MAX_VARIANTS} rules (either-typed variables, deletes of atoms that are not preconditions, deleted preconditions that may coincide, or negative conditions with inequalities)", a.name),
    )
}

/// One choice of type per `either` variable of action `ai`.
fn type_choices(task: &NTask, ai: usize, dsrc: &str) -> Result<Vec<Vec<usize>>, PddlError> {
    let mut choices: Vec<Vec<usize>> = vec![Vec::new()];
    for p in &task.actions[ai].cond.vars {
        choices = choices
            .iter()
            .flat_map(|c| {
                p.types.iter().map(move |&t| {
                    let mut c = c.clone();
                    c.push(t);
                    c
                })
            })
            .collect();
        if choices.len() > MAX_VARIANTS {
            return Err(too_large(task, ai, dsrc));
        }
    }
    Ok(choices)
}

/// A literal of a conditional effect's condition, and whether it is positive.
#[derive(Clone, Copy)]
enum Literal<'a> {
    Atom(&'a NAtom<usize>, bool),
    Same((usize, usize), bool),
}

/// A rule of an action before its variables are merged, and the pairs of variables to merge.
type Case = (Proto, Vec<(usize, usize)>);

/// The rule of action `ai` with the given type choice, before the variants of its deletes,
/// the pairs of its variables that are equal, and its conditional effects.
fn base_proto(task: &NTask, ai: usize, choice: &[usize]) -> (Case, Vec<WhenLists>) {
    let a = &task.actions[ai];
    let mut low = Lowering::new(task, &a.cond.vars, choice);
    let pre = low.atoms(&a.cond.pre);
    let del = low.atoms(&a.del);
    let add = low.atoms(&a.add);
    let eq = low.pairs(&a.cond.eq);
    let neq = low.pairs(&a.cond.neq);
    let neg = low.negs(&a.cond.neg, false);
    let when = a
        .when
        .iter()
        .map(|w| WhenLists {
            pos: low.atoms(&w.pos),
            neg: low.atoms(&w.neg),
            eq: low.pairs(&w.eq),
            neq: low.pairs(&w.neq),
            add: low.atoms(&w.add),
            del: low.atoms(&w.del),
        })
        .collect();
    let cond = Cond { vars: low.vars, pre, neg, neq };
    let p = Proto { action: ai, cond, param_vars: (0..a.arity).collect(), del, add, cost: a.cost, nacs: Vec::new() };
    ((p, eq), when)
}

/// A conditional effect over the rule's variables: its condition's atoms, negated atoms,
/// equalities and inequalities, and what it adds and deletes.
struct WhenLists {
    pos: Vec<NAtom<usize>>,
    neg: Vec<NAtom<usize>>,
    eq: Vec<(usize, usize)>,
    neq: Vec<(usize, usize)>,
    add: Vec<NAtom<usize>>,
    del: Vec<NAtom<usize>>,
}

impl WhenLists {
    fn literals(&self) -> Vec<Literal<'_>> {
        let atoms =
            self.pos.iter().map(|a| Literal::Atom(a, true)).chain(self.neg.iter().map(|a| Literal::Atom(a, false)));
        let pairs =
            self.eq.iter().map(|&p| Literal::Same(p, true)).chain(self.neq.iter().map(|&p| Literal::Same(p, false)));
        atoms.chain(pairs).collect()
    }
}

/// `case` with `literal` holding (`positive`) or failing.
fn hold((q, eq): &mut Case, literal: Literal<'_>, positive: bool) {
    match literal {
        Literal::Atom(atom, p) if p == positive => q.cond.pre.push(atom.clone()),
        Literal::Atom(atom, _) => q.cond.neg.push(Neg::atom(atom.clone())),
        Literal::Same(pair, p) if p == positive => eq.push(pair),
        Literal::Same(pair, _) => q.cond.neq.push(pair),
    }
}

/// The rules of a rule with conditional effects: one per way each effect's condition holds or
/// fails, the ways disjoint (for a condition `l1 ∧ … ∧ lk`: all hold, or `l1 … l(i-1)` hold and
/// `li` fails, for each `i`), each with the effects whose conditions hold. Every state where
/// the action applies is then the state of exactly one of them.
fn condition_cases(p: Case, when: &[WhenLists]) -> Vec<Case> {
    let mut out = vec![p];
    for w in when {
        let literals = w.literals();
        let mut next = Vec::new();
        for q in out {
            let mut all = q.clone();
            literals.iter().for_each(|&l| hold(&mut all, l, true));
            all.0.add.extend(w.add.iter().cloned());
            all.0.del.extend(w.del.iter().cloned());
            next.push(all);
            for (i, &l) in literals.iter().enumerate() {
                let mut fails = q.clone();
                literals[..i].iter().for_each(|&m| hold(&mut fails, m, true));
                hold(&mut fails, l, false);
                next.push(fails);
            }
        }
        out = next;
        if out.len() > MAX_VARIANTS {
            break;
        }
    }
    out
}

/// The rules of one action.
fn action_protos(task: &NTask, compat: &Compat, ai: usize, dsrc: &str) -> Result<Vec<Proto>, PddlError> {
    let mut out = Vec::new();
    let cases = type_choices(task, ai, dsrc)?.into_iter().flat_map(|choice| {
        let (base, when) = base_proto(task, ai, &choice);
        condition_cases(base, &when)
    });
    for (case, eq) in cases {
        // Positive equalities merge variables.
        let Some(base) = merge(task, compat, &case, &eq) else { continue };
        // Deletes of atoms that are not preconditions: present (deleted) or absent.
        let extra: Vec<NAtom<usize>> = base.del.iter().filter(|d| !base.cond.pre.contains(d)).cloned().collect();
        if (1usize << extra.len().min(usize::BITS as usize - 1)) > MAX_VARIANTS {
            return Err(too_large(task, ai, dsrc));
        }
        for mask in 0..(1u32 << extra.len()) {
            let mut p = base.clone();
            for (k, d) in extra.iter().enumerate() {
                if mask & (1 << k) != 0 {
                    p.cond.pre.push(d.clone());
                } else {
                    p.del.retain(|x| x != d);
                    p.cond.neg.push(Neg::atom(d.clone()));
                }
            }
            let Some(p) = clean(task, compat, p) else { continue };
            let mut separated = Vec::new();
            separate(task, compat, p, &mut separated);
            for q in separated {
                collapse(task, compat, q, &mut out);
            }
            if out.len() > MAX_VARIANTS {
                return Err(too_large(task, ai, dsrc));
            }
        }
    }
    Ok(out)
}

/// Adds to `out` the rules made from `p`, if a negative condition of it has inequalities, by
/// deciding for every two of its variables that may be one object whether they are (merged)
/// or not (an inequality): its negative application conditions may then be injective. A
/// depth-first walk of the decisions with an explicit stack (merged first, as a recursion
/// would), so many variables cannot overflow the call stack.
fn separate(task: &NTask, compat: &Compat, p: Proto, out: &mut Vec<Proto>) {
    let mut stack = vec![p];
    while let Some(p) = stack.pop() {
        if out.len() > MAX_VARIANTS {
            return;
        }
        let c = &p.cond;
        let n = c.vars.len();
        let open = c.neg.iter().any(|g| !g.neq.is_empty()).then(|| {
            (0..n)
                .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
                .find(|&(i, j)| !c.neq.contains(&(i, j)) && could_coincide(task, compat, &c.vars[i], &c.vars[j]))
        });
        let Some((i, j)) = open.flatten() else {
            out.push(p);
            continue;
        };
        let merged = merge(task, compat, &p, &[(i, j)]);
        let mut q = p;
        q.cond.neq.push((i, j));
        // The stack is last in, first out: the merged rule's decisions come first.
        stack.extend(clean(task, compat, q));
        stack.extend(merged);
    }
}

/// Adds `p` and every rule made from it by merging the variables of two precondition atoms,
/// one of them deleted, that could be the same atom.
fn collapse(task: &NTask, compat: &Compat, p: Proto, out: &mut Vec<Proto>) {
    let n = p.cond.vars.len();
    let mut seen: HashSet<Vec<usize>> = HashSet::new();
    // Work items: the rule, and the class of each original variable in it.
    let mut queue: Vec<(Proto, Vec<usize>)> = vec![(p, (0..n).collect())];
    seen.insert((0..n).collect());
    while let Some((q, classes)) = queue.pop() {
        for i in 0..q.cond.pre.len() {
            for j in i + 1..q.cond.pre.len() {
                let (a, b) = (&q.cond.pre[i], &q.cond.pre[j]);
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
    let (cond, map) = merge_cond(task, compat, &p.cond, pairs)?;
    let remap = |list: &[NAtom<usize>]| -> Vec<NAtom<usize>> {
        list.iter().map(|a| NAtom { pred: a.pred, args: a.args.iter().map(|&x| map[x]).collect() }).collect()
    };
    let q = Proto {
        action: p.action,
        param_vars: p.param_vars.iter().map(|&x| map[x]).collect(),
        del: remap(&p.del),
        add: remap(&p.add),
        cond,
        cost: p.cost,
        nacs: Vec::new(),
    };
    clean(task, compat, q).map(|q| (q, map))
}

/// Brings the lists to their normal form: no repeats, no atom both deleted and added (it
/// stays), no added atom among the kept preconditions (adding it changes nothing), and the
/// precondition's normal form ([`clean_cond`]). `None` if the rule can never apply.
fn clean(task: &NTask, compat: &Compat, mut p: Proto) -> Option<Proto> {
    dedupe(&mut p.del);
    dedupe(&mut p.add);
    let add = p.add.clone();
    p.del.retain(|d| !add.contains(d));
    let kept: Vec<NAtom<usize>> = p.cond.pre.iter().filter(|a| !p.del.contains(a)).cloned().collect();
    p.add.retain(|a| !kept.contains(a));
    p.cond = clean_cond(task, compat, p.cond)?;
    Some(p)
}

/// Leaves out rules that can never apply: a precondition atom of a predicate that is never
/// true (not initially, added by no rule nor by its `forall` effects), a static precondition on constants that does not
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
            // Its action's `forall` effects (conditional ones) add and delete too.
            for f in &task.actions[p.action].forall {
                f.add.iter().chain(&f.del).for_each(|a| changes[a.pred] = true);
            }
        }
        let before = protos.len();
        protos.retain(|p| {
            let c = &p.cond;
            let ground =
                |a: &NAtom<usize>| -> Option<Vec<usize>> { a.args.iter().map(|&v| c.vars.get(v)?.constant).collect() };
            let holds = |a: &NAtom<usize>| ground(a).is_some_and(|g| init_of[a.pred].iter().any(|i| i.args == g));
            for a in &c.pre {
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
            let static_true = |g: &Neg| g.atoms.iter().all(|a| !changes[a.pred] && holds(a));
            if c.neg.iter().any(|g| g.own.is_empty() && g.neq.is_empty() && static_true(g)) {
                return false;
            }
            // Static unary preconditions: some object must satisfy all of a variable's.
            for (v, var) in c.vars.iter().enumerate() {
                let unary: Vec<usize> = c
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

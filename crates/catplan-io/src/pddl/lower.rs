//! Conditions over variables: a checked condition ([`NCond`](super::normalize::NCond))
//! lowered to variables (its own, then one per object it names), negative conditions over
//! them, merging variables, the normal form, and the ways the own variables of a negative
//! condition may be the same objects as others (PDDL.md, "Quantifiers").
//!
//! A negative condition forbids every binding of its own variables, those that coincide with
//! the condition's variables or with each other included. Without inequalities a negative
//! application condition matched freely (not injectively) says exactly that. Where a match
//! must be injective (forbidden extensions of the goal; a negative condition with inequalities,
//! whose extension is injective on the tables the inequalities need), the condition becomes
//! one pattern per *identification*: each own term is a new object, distinct from all others,
//! or the same object as a term before it.

use super::error::{PddlError, PddlErrorKind, PddlFile};
use super::normalize::{NAtom, NNeg, NParam, NTask, NTerm};
use super::variants::MAX_VARIANTS;
use catplan_pddl::Span;
use std::collections::HashSet;

/// A variable of a rule or the goal: what a parameter (or several equal ones, or a constant)
/// stands for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Var {
    /// The generator name stem (the first parameter's name, or the constant's).
    pub(crate) name: String,
    /// The types the object must have (all of them; no one an ancestor of another).
    pub(crate) types: Vec<usize>,
    /// The object it must be, for a constant.
    pub(crate) constant: Option<usize>,
    /// Where it is declared (nowhere, for a constant).
    pub(crate) span: Span,
}

/// A negative condition over the variables of a condition (indices below their number `n`)
/// and its own terms (index `n + k` for `own[k]`). It holds when no objects for its own
/// terms (any objects, those of the condition's variables included) make all its atoms true
/// and its inequalities hold.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Neg {
    /// Its own terms: the variables of its `exists`; in the goal, first the objects that only
    /// it names (with `constant` set).
    pub(crate) own: Vec<Var>,
    pub(crate) atoms: Vec<NAtom<usize>>,
    /// Terms that must stand for different objects, at least one of each pair its own.
    pub(crate) neq: Vec<(usize, usize)>,
}

impl Neg {
    /// The condition that atom `a` is absent.
    pub(crate) fn atom(a: NAtom<usize>) -> Neg {
        Neg { own: Vec::new(), atoms: vec![a], neq: Vec::new() }
    }

    /// Renumbered for the condition's variables merged as `map` says (into `n_new` variables).
    fn renumbered(&self, map: &[usize], n_new: usize) -> Neg {
        let f = |x: usize| if x < map.len() { map[x] } else { n_new + x - map.len() };
        Neg {
            own: self.own.clone(),
            atoms: self
                .atoms
                .iter()
                .map(|a| NAtom { pred: a.pred, args: a.args.iter().map(|&x| f(x)).collect() })
                .collect(),
            neq: self.neq.iter().map(|&(a, b)| (f(a), f(b))).collect(),
        }
    }
}

/// A condition over variables: the precondition of a rule, or the goal.
#[derive(Clone, Debug, Default)]
pub(crate) struct Cond {
    pub(crate) vars: Vec<Var>,
    /// Atoms that must hold.
    pub(crate) pre: Vec<NAtom<usize>>,
    /// Negative conditions.
    pub(crate) neg: Vec<Neg>,
    /// Variables that must stand for different objects.
    pub(crate) neq: Vec<(usize, usize)>,
}

impl Cond {
    /// The variable or own term `x` of negative condition `neg`.
    pub(crate) fn term<'a>(&'a self, neg: &'a Neg, x: usize) -> &'a Var {
        let n = self.vars.len();
        if x < n {
            &self.vars[x]
        } else {
            &neg.own[x - n]
        }
    }
}

/// One pattern of a negative condition: the condition's pattern extended by the own terms and
/// the atoms, each own term a new object or (`same`) the same object as an earlier term.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Nac {
    pub(crate) own: Vec<Var>,
    /// Per own term, the term it is the same object as: a variable of the condition or an
    /// earlier own term that is new (its elements are that term's, plus one for each type
    /// that term does not have); `None` for a new object.
    pub(crate) same: Vec<Option<usize>>,
    pub(crate) atoms: Vec<NAtom<usize>>,
    /// The types on whose tables the extension must be injective (none: matched freely).
    pub(crate) injective: Vec<usize>,
}

/// The goal, lowered: the pattern's condition and its forbidden extensions.
#[derive(Clone, Debug)]
pub(crate) struct GoalProto {
    /// Every variable is in the pattern; its negative conditions are said by `forbids`.
    pub(crate) cond: Cond,
    /// The forbidden extensions, each matched injectively.
    pub(crate) forbids: Vec<Nac>,
}

/// Which sets of types some object has all of.
pub(crate) struct Compat {
    closures: Vec<Vec<bool>>,
}

impl Compat {
    /// The type closures of the task's objects.
    pub(crate) fn new(task: &NTask) -> Compat {
        let mut seen = HashSet::new();
        let closures = task.objects.iter().map(|o| task.closure(&o.types)).filter(|c| seen.insert(c.clone())).collect();
        Compat { closures }
    }
    /// Whether some object has every type in `types`.
    pub(crate) fn possible(&self, types: &[usize]) -> bool {
        self.closures.iter().any(|c| types.iter().all(|&t| c[t]))
    }
}

/// The variable that stands for object `o`.
fn constant_var(task: &NTask, o: usize) -> Var {
    let obj = &task.objects[o];
    Var { name: obj.name.clone(), types: obj.types.clone(), constant: Some(o), span: Span::default() }
}

/// Whether object `o` has every type in `types`.
fn has_types(task: &NTask, o: usize, types: &[usize]) -> bool {
    let c = task.closure(&task.objects[o].types);
    types.iter().all(|&t| c[t])
}

/// Whether two variables may stand for one object.
pub(crate) fn could_coincide(task: &NTask, compat: &Compat, a: &Var, b: &Var) -> bool {
    match (a.constant, b.constant) {
        (Some(x), Some(y)) => x == y,
        (Some(x), None) => has_types(task, x, &b.types),
        (None, Some(y)) => has_types(task, y, &a.types),
        (None, None) => compat.possible(&[a.types.as_slice(), b.types.as_slice()].concat()),
    }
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

/// The most specific type that objects of both type sets have, if any.
pub(crate) fn common_type(task: &NTask, a: &[usize], b: &[usize]) -> Option<usize> {
    let (ca, cb) = (task.closure(a), task.closure(b));
    (0..task.types.len())
        .filter(|&t| ca[t] && cb[t])
        .max_by_key(|&t| (task.ancestors[t].iter().filter(|&&x| x).count(), std::cmp::Reverse(t)))
}

/// Drops the repeats of a list, keeping the first of each.
pub(crate) fn dedupe<T: PartialEq>(v: &mut Vec<T>) {
    let mut i = 0;
    while i < v.len() {
        if v[..i].contains(&v[i]) {
            v.remove(i);
        } else {
            i += 1;
        }
    }
}

/// Lowers the terms of a checked condition to variables: its own (each with the type chosen
/// for it), then one per object named.
pub(crate) struct Lowering<'a> {
    task: &'a NTask,
    pub(crate) vars: Vec<Var>,
    /// `(object, variable)` for each object named.
    objects: Vec<(usize, usize)>,
}

impl<'a> Lowering<'a> {
    /// Starts with the condition's variables, `choice[i]` the type of the `i`-th.
    pub(crate) fn new(task: &'a NTask, vars: &[NParam], choice: &[usize]) -> Lowering<'a> {
        let vars = vars
            .iter()
            .zip(choice)
            .map(|(p, &t)| Var { name: p.name.clone(), types: vec![t], constant: None, span: p.span })
            .collect();
        Lowering { task, vars, objects: Vec::new() }
    }

    /// The variable of a term (not an own variable of a negative condition).
    fn var(&mut self, t: NTerm) -> usize {
        match t {
            NTerm::Param(i) => i,
            NTerm::Obj(o) => match self.objects.iter().find(|(ob, _)| *ob == o) {
                Some(&(_, v)) => v,
                None => {
                    self.vars.push(constant_var(self.task, o));
                    self.objects.push((o, self.vars.len() - 1));
                    self.vars.len() - 1
                }
            },
            NTerm::Own(_) => unreachable!("own variables are lowered with their negative condition"),
        }
    }

    /// Atoms over the variables.
    pub(crate) fn atoms(&mut self, list: &[NAtom<NTerm>]) -> Vec<NAtom<usize>> {
        list.iter().map(|at| NAtom { pred: at.pred, args: at.args.iter().map(|&t| self.var(t)).collect() }).collect()
    }

    /// Pairs of variables (of equalities or inequalities).
    pub(crate) fn pairs(&mut self, list: &[(NTerm, NTerm)]) -> Vec<(usize, usize)> {
        list.iter().map(|&(l, r)| (self.var(l), self.var(r))).collect()
    }

    /// The negative conditions, one per choice of type for each `either` own variable; after
    /// every other term is lowered. With `objects_own` (the goal), an object that no other
    /// part names becomes an own term of each negative condition naming it, not a variable.
    pub(crate) fn negs(&mut self, list: &[NNeg], objects_own: bool) -> Vec<Neg> {
        let terms = |n: &NNeg| -> Vec<NTerm> {
            n.atoms.iter().flat_map(|a| a.args.iter().copied()).chain(n.neq.iter().flat_map(|&(a, b)| [a, b])).collect()
        };
        for t in list.iter().flat_map(terms) {
            match t {
                NTerm::Own(_) => {}
                NTerm::Obj(_) if objects_own => {}
                _ => {
                    self.var(t);
                }
            }
        }
        let mut out = Vec::new();
        for n in list {
            let mut objs: Vec<usize> = terms(n)
                .into_iter()
                .filter_map(|t| match t {
                    NTerm::Obj(o) if !self.objects.iter().any(|(ob, _)| *ob == o) => Some(o),
                    _ => None,
                })
                .collect();
            dedupe(&mut objs);
            out.extend(self.neg(n, &objs));
        }
        out
    }

    /// One negative condition per choice of type for its own variables; `objs` are the
    /// objects that become its own terms.
    fn neg(&self, n: &NNeg, objs: &[usize]) -> Vec<Neg> {
        let base = self.vars.len();
        let map = |t: NTerm| match t {
            NTerm::Param(i) => i,
            NTerm::Obj(o) => match self.objects.iter().find(|(ob, _)| *ob == o) {
                Some(&(_, v)) => v,
                None => base + objs.iter().position(|&x| x == o).expect("an own object"),
            },
            NTerm::Own(k) => base + objs.len() + k,
        };
        let atoms: Vec<NAtom<usize>> =
            n.atoms.iter().map(|a| NAtom { pred: a.pred, args: a.args.iter().map(|&t| map(t)).collect() }).collect();
        let neq: Vec<(usize, usize)> = n.neq.iter().map(|&(a, b)| (map(a), map(b))).collect();
        let mut owns: Vec<Vec<Var>> = vec![objs.iter().map(|&o| constant_var(self.task, o)).collect()];
        for v in &n.vars {
            owns = owns
                .iter()
                .flat_map(|own| {
                    v.types.iter().map(move |&t| {
                        let mut own = own.clone();
                        own.push(Var { name: v.name.clone(), types: vec![t], constant: None, span: v.span });
                        own
                    })
                })
                .collect();
        }
        owns.into_iter().map(|own| Neg { own, atoms: atoms.clone(), neq: neq.clone() }).collect()
    }
}

/// `c` with the variables of each pair merged, and the new index of each old variable;
/// `None` if no object can be what a merged variable stands for. Not in normal form.
pub(crate) fn merge_cond(
    task: &NTask,
    compat: &Compat,
    c: &Cond,
    pairs: &[(usize, usize)],
) -> Option<(Cond, Vec<usize>)> {
    let (vars, map) = merged_vars(task, compat, &c.vars, &classes(c.vars.len(), pairs))?;
    let remap = |list: &[NAtom<usize>]| -> Vec<NAtom<usize>> {
        list.iter().map(|a| NAtom { pred: a.pred, args: a.args.iter().map(|&x| map[x]).collect() }).collect()
    };
    let n_new = vars.len();
    let merged = Cond {
        pre: remap(&c.pre),
        neg: c.neg.iter().map(|g| g.renumbered(&map, n_new)).collect(),
        neq: c.neq.iter().map(|&(a, b)| (map[a], map[b])).collect(),
        vars,
    };
    Some((merged, map))
}

/// Per variable of `n`, the smallest variable of its class when those of each pair are one.
fn classes(n: usize, pairs: &[(usize, usize)]) -> Vec<usize> {
    fn find(parent: &mut [usize], x: usize) -> usize {
        let mut r = x;
        while parent[r] != r {
            r = parent[r];
        }
        parent[x] = r;
        r
    }
    let mut parent: Vec<usize> = (0..n).collect();
    for &(a, b) in pairs {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        // The smaller index stays the representative (so a parameter names the class).
        parent[ra.max(rb)] = ra.min(rb);
    }
    (0..n).map(|v| find(&mut parent, v)).collect()
}

/// The variables of the classes (`class[v]` is the smallest of `v`'s), and the new index of
/// each old variable; `None` if no object can be what a merged variable stands for.
fn merged_vars(task: &NTask, compat: &Compat, old: &[Var], class: &[usize]) -> Option<(Vec<Var>, Vec<usize>)> {
    let mut map = vec![usize::MAX; old.len()];
    let mut vars: Vec<Var> = Vec::new();
    for (v, &r) in class.iter().enumerate() {
        if r == v {
            map[v] = vars.len();
            vars.push(old[v].clone());
            continue;
        }
        map[v] = map[r];
        let (merged, other) = (&mut vars[map[r]], &old[v]);
        match (merged.constant, other.constant) {
            (Some(a), Some(b)) if a != b => return None,
            (None, Some(b)) => {
                merged.constant = Some(b);
                merged.name = other.name.clone();
            }
            _ => {}
        }
        merged.types.extend(other.types.iter().copied());
    }
    for v in &mut vars {
        v.types = minimal_types(task, &v.types);
        match v.constant {
            Some(o) if !has_types(task, o, &v.types) => return None,
            Some(o) => v.types = minimal_types(task, &task.objects[o].types),
            None if !compat.possible(&v.types) => return None,
            None => {}
        }
    }
    Some((vars, map))
}

/// Brings a condition to its normal form: no repeats; no inequality, in it or in a negative
/// condition, between terms that can never be one object; no negative condition that can
/// never hold (an own term no object can be, an inequality of a term with itself). `None` if
/// the condition can never hold (a negative condition without own terms or inequalities whose
/// atoms it requires, a variable unequal to itself).
pub(crate) fn clean_cond(task: &NTask, compat: &Compat, mut c: Cond) -> Option<Cond> {
    dedupe(&mut c.pre);
    let negs = std::mem::take(&mut c.neg);
    for g in negs {
        let Some(g) = clean_neg(task, compat, &c, g) else { continue };
        if g.own.is_empty() && g.neq.is_empty() && g.atoms.iter().all(|a| c.pre.contains(a)) {
            return None;
        }
        c.neg.push(g);
    }
    dedupe(&mut c.neg);
    let mut neq = Vec::new();
    for &(a, b) in &c.neq {
        if a == b {
            return None;
        }
        let (va, vb) = (&c.vars[a], &c.vars[b]);
        if va.constant.is_some() && vb.constant.is_some() {
            continue; // two different constants
        }
        let mut both = va.types.clone();
        both.extend(vb.types.iter().copied());
        if !compat.possible(&both) {
            continue; // no object is of both types
        }
        let key = (a.min(b), a.max(b));
        if !neq.contains(&key) {
            neq.push(key);
        }
    }
    c.neq = neq;
    Some(c)
}

/// A negative condition of `c` in normal form; `None` if it can never hold.
fn clean_neg(task: &NTask, compat: &Compat, c: &Cond, mut g: Neg) -> Option<Neg> {
    dedupe(&mut g.atoms);
    if g.own.iter().any(|v| v.constant.is_none() && !compat.possible(&v.types)) || g.neq.iter().any(|&(a, b)| a == b) {
        return None;
    }
    let neq: Vec<(usize, usize)> = g
        .neq
        .iter()
        .filter(|&&(a, b)| could_coincide(task, compat, c.term(&g, a), c.term(&g, b)))
        .map(|&(a, b)| (a.min(b), a.max(b)))
        .collect();
    g.neq = neq;
    dedupe(&mut g.neq);
    Some(g)
}

/// The identifications of the own terms of `neg`: per own term, `None` (a new object) or the
/// term it is the same object as, a variable of `c` or an earlier new own term that it may
/// be and is not declared different from. `None` if there are more than `limit`.
pub(crate) fn identifications(
    task: &NTask,
    compat: &Compat,
    c: &Cond,
    neg: &Neg,
    limit: usize,
) -> Option<Vec<Vec<Option<usize>>>> {
    let n = c.vars.len();
    let differ = |a: usize, b: usize| neg.neq.contains(&(a.min(b), a.max(b)));
    let mut subs: Vec<Vec<Option<usize>>> = vec![Vec::new()];
    for (k, v) in neg.own.iter().enumerate() {
        let mut next = Vec::new();
        for s in &subs {
            let earlier = (0..k).filter(|&j| s[j].is_none()).map(|j| n + j);
            for target in (0..n).chain(earlier) {
                if !differ(n + k, target) && could_coincide(task, compat, v, c.term(neg, target)) {
                    let mut t = s.clone();
                    t.push(Some(target));
                    next.push(t);
                }
            }
            let mut t = s.clone();
            t.push(None);
            next.push(t);
        }
        if next.len() > limit {
            return None;
        }
        subs = next;
    }
    Some(subs)
}

/// The pattern of `neg` under identification `same`, its atoms taken once (and not at all if
/// `c` requires them) where they are about the same objects; `None` if `same` makes two
/// terms one that must differ. The extension must be injective on the tables of the
/// inequalities that involve a new own term (the others hold: the condition's variables that
/// may be one object are declared different).
pub(crate) fn nac_of(task: &NTask, c: &Cond, neg: &Neg, same: &[Option<usize>]) -> Option<Nac> {
    let n = c.vars.len();
    let root = |x: usize| if x < n { x } else { same[x - n].unwrap_or(x) };
    let mut injective = Vec::new();
    for &(a, b) in &neg.neq {
        let (ra, rb) = (root(a), root(b));
        if ra == rb {
            return None;
        }
        if ra >= n || rb >= n {
            if let Some(t) = common_type(task, &c.term(neg, a).types, &c.term(neg, b).types) {
                injective.push(t);
            }
        }
    }
    dedupe(&mut injective);
    let by_roots = |a: &NAtom<usize>| NAtom { pred: a.pred, args: a.args.iter().map(|&x| root(x)).collect() };
    let mut seen: Vec<NAtom<usize>> = c.pre.clone();
    let mut atoms = Vec::new();
    for a in &neg.atoms {
        let r = by_roots(a);
        if !seen.contains(&r) {
            seen.push(r);
            atoms.push(a.clone());
        }
    }
    Some(Nac { own: neg.own.clone(), same: same.to_vec(), atoms, injective })
}

/// The pattern of a negative condition matched freely: every own term new.
pub(crate) fn free_nac(neg: &Neg) -> Nac {
    Nac { own: neg.own.clone(), same: vec![None; neg.own.len()], atoms: neg.atoms.clone(), injective: Vec::new() }
}

/// The patterns that say the negative conditions of a rule's precondition `c`: one matched
/// freely for each without inequalities, one per identification for the others (the rule's
/// variables that may be one object must be declared different). `None` if more than `limit`.
pub(crate) fn rule_nacs(task: &NTask, compat: &Compat, c: &Cond, limit: usize) -> Option<Vec<Nac>> {
    let mut out = Vec::new();
    for neg in &c.neg {
        if neg.neq.is_empty() {
            out.push(free_nac(neg));
            continue;
        }
        for same in identifications(task, compat, c, neg, limit)? {
            out.extend(nac_of(task, c, neg, &same));
        }
        if out.len() > limit {
            return None;
        }
    }
    Some(out)
}

/// Lowers the goal: `None` if it can never hold.
///
/// # Errors
/// An `exists` variable with an `either` type, or one that may be the same object as another
/// term of the goal's pattern without an inequality saying it is not (the goal pattern is
/// matched injectively); too many forbidden extensions.
pub(crate) fn goal_proto(task: &NTask, compat: &Compat, psrc: &str) -> Result<Option<GoalProto>, PddlError> {
    let g = &task.goal;
    if let Some(v) = g.vars.iter().find(|v| v.types.len() > 1) {
        let msg = "`either` types of goal variables are not supported (the goal is one pattern)";
        return Err(PddlError::at(PddlErrorKind::Unsupported, PddlFile::Problem, psrc, v.span, msg));
    }
    let choice: Vec<usize> = g.vars.iter().map(|v| v.types[0]).collect();
    let mut low = Lowering::new(task, &g.vars, &choice);
    let pre = low.atoms(&g.pre);
    let neq = low.pairs(&g.neq);
    let eq = low.pairs(&g.eq);
    let neg = low.negs(&g.neg, true);
    let cond = Cond { vars: low.vars, pre, neg, neq };
    let Some(cond) = merge_cond(task, compat, &cond, &eq).and_then(|(c, _)| clean_cond(task, compat, c)) else {
        return Ok(None);
    };
    check_injective(task, compat, &cond, psrc)?;
    let too_many = || {
        let msg = format!("the goal's negative conditions need more than {MAX_VARIANTS} forbidden patterns");
        PddlError::unplaced(PddlErrorKind::TooLarge, PddlFile::Problem, msg)
    };
    let mut forbids = Vec::new();
    for neg in &cond.neg {
        for same in identifications(task, compat, &cond, neg, MAX_VARIANTS).ok_or_else(too_many)? {
            forbids.extend(nac_of(task, &cond, neg, &same));
        }
        if forbids.len() > MAX_VARIANTS {
            return Err(too_many());
        }
    }
    Ok(Some(GoalProto { cond, forbids }))
}

/// Refuses a goal whose pattern, matched injectively, would miss matches: two of its
/// variables (one free) that may be one object and are not declared different.
fn check_injective(task: &NTask, compat: &Compat, cond: &Cond, psrc: &str) -> Result<(), PddlError> {
    for (i, a) in cond.vars.iter().enumerate() {
        for (j, b) in cond.vars.iter().enumerate().skip(i + 1) {
            let (free, other) = if a.constant.is_none() { (a, b) } else { (b, a) };
            if free.constant.is_some() || !could_coincide(task, compat, a, b) || cond.neq.contains(&(i, j)) {
                continue;
            }
            let other = match other.constant {
                Some(_) => other.name.clone(),
                None => format!("?{}", other.name),
            };
            let msg = format!(
                "goal variable `?{v}` may be the same object as `{other}`, but catplan matches the goal injectively: add `(not (= ?{v} {other}))` if they must differ",
                v = free.name
            );
            return Err(PddlError::at(PddlErrorKind::Unsupported, PddlFile::Problem, psrc, free.span, msg));
        }
    }
    Ok(())
}

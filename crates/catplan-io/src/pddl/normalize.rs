//! From the PDDL syntax tree to a checked STRIPS task: types with their parents, objects with
//! their types, predicates with their argument types, actions as lists of literals, the
//! initial state and the goal as ground atoms. Every construct outside the supported fragment
//! (STRIPS, typing with `either`, negative preconditions, equality, constants, constant action
//! costs) is refused here with its place.

use super::error::{PddlError, PddlErrorKind, PddlFile};
use catplan_pddl::{Atom, Condition, Domain, Effect, InitElement, Name, NumExpr, Problem, Span, Term, Type, TypedName};
use std::collections::HashMap;

/// A type; index 0 is `object`.
#[derive(Clone, Debug)]
pub(crate) struct NType {
    /// As first written.
    pub(crate) name: String,
    /// Its parent types (several for `(either ...)` parents).
    pub(crate) parents: Vec<usize>,
}

/// An object (a domain constant or a problem object).
#[derive(Clone, Debug)]
pub(crate) struct NObject {
    /// As written.
    pub(crate) name: String,
    /// Its declared types (several for `(either ...)`: it has each of them).
    pub(crate) types: Vec<usize>,
}

/// A predicate.
#[derive(Clone, Debug)]
pub(crate) struct NPred {
    /// As written.
    pub(crate) name: String,
    /// Per argument, the types it accepts (several for `(either ...)`).
    pub(crate) args: Vec<Vec<usize>>,
}

/// A term of an action: one of its parameters or an object (a constant).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum NTerm {
    /// The parameter with this index.
    Param(usize),
    /// The object with this index.
    Obj(usize),
}

/// An atom over terms.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct NAtom<T> {
    pub(crate) pred: usize,
    pub(crate) args: Vec<T>,
}

/// A parameter of an action.
#[derive(Clone, Debug)]
pub(crate) struct NParam {
    /// As written, without `?`.
    pub(crate) name: String,
    /// The types it may have (several for `(either ...)`: any one of them).
    pub(crate) types: Vec<usize>,
}

/// An action schema as lists of literals.
#[derive(Clone, Debug)]
pub(crate) struct NAction {
    /// As written.
    pub(crate) name: String,
    pub(crate) params: Vec<NParam>,
    pub(crate) pre: Vec<NAtom<NTerm>>,
    pub(crate) neg: Vec<NAtom<NTerm>>,
    pub(crate) add: Vec<NAtom<NTerm>>,
    pub(crate) del: Vec<NAtom<NTerm>>,
    pub(crate) eq: Vec<(NTerm, NTerm)>,
    pub(crate) neq: Vec<(NTerm, NTerm)>,
    /// The constant `(increase (total-cost) N)` of its effect, or 1.
    pub(crate) cost: f64,
    pub(crate) span: Span,
}

/// A checked STRIPS task.
#[derive(Clone, Debug)]
pub(crate) struct NTask {
    pub(crate) domain_name: String,
    pub(crate) problem_name: String,
    pub(crate) types: Vec<NType>,
    /// Domain constants first, then problem objects.
    pub(crate) objects: Vec<NObject>,
    pub(crate) preds: Vec<NPred>,
    pub(crate) actions: Vec<NAction>,
    /// Ground atoms of the initial state, without repeats.
    pub(crate) init: Vec<NAtom<usize>>,
    pub(crate) goal_pos: Vec<NAtom<usize>>,
    pub(crate) goal_neg: Vec<NAtom<usize>>,
    /// The goal contains an equality between two different objects: it can never hold.
    pub(crate) goal_false: bool,
    /// Whether some action has an `(increase (total-cost) N)` effect.
    pub(crate) action_costs: bool,
    /// Per type, its ancestors including itself.
    pub(crate) ancestors: Vec<Vec<bool>>,
}

impl NTask {
    /// Whether `t` is `u` or a subtype of it.
    pub(crate) fn is_subtype(&self, t: usize, u: usize) -> bool {
        self.ancestors[t][u]
    }

    /// The types (with ancestors) an object with the declared types `types` has.
    pub(crate) fn closure(&self, types: &[usize]) -> Vec<bool> {
        let mut out = vec![false; self.types.len()];
        for &t in types {
            for (u, &a) in self.ancestors[t].iter().enumerate() {
                out[u] |= a;
            }
        }
        out
    }
}

/// The place errors point into.
struct Ctx<'a> {
    file: PddlFile,
    src: &'a str,
}

impl Ctx<'_> {
    fn err(&self, kind: PddlErrorKind, span: Span, msg: impl Into<String>) -> PddlError {
        PddlError::at(kind, self.file, self.src, span, msg)
    }
    fn unsupported(&self, span: Span, what: &str) -> PddlError {
        self.err(
            PddlErrorKind::Unsupported,
            span,
            format!(
                "{what} are not supported (catplan imports STRIPS with typing, negative preconditions, equality, constants and constant action costs)"
            ),
        )
    }
}

/// Checks a domain and a problem and lowers them to a STRIPS task.
pub(crate) fn normalize(d: &Domain, dsrc: &str, p: &Problem, psrc: &str) -> Result<NTask, PddlError> {
    let dc = Ctx { file: PddlFile::Domain, src: dsrc };
    let pc = Ctx { file: PddlFile::Problem, src: psrc };
    if let Some(u) = d.unsupported.first() {
        return Err(dc.unsupported(u.span, u.kind.description()));
    }
    if let Some(u) = p.unsupported.iter().find(|u| u.kind != catplan_pddl::UnsupportedKind::Length) {
        return Err(pc.unsupported(u.span, u.kind.description()));
    }
    // Types.
    let mut types = vec![NType { name: "object".into(), parents: Vec::new() }];
    let mut type_index: HashMap<String, usize> = HashMap::from([("object".to_string(), 0)]);
    let mut declared: Vec<bool> = vec![true];
    let mut intern = |types: &mut Vec<NType>, declared: &mut Vec<bool>, n: &Name| -> usize {
        *type_index.entry(n.as_str().to_string()).or_insert_with(|| {
            types.push(NType { name: n.original().to_string(), parents: Vec::new() });
            declared.push(false);
            types.len() - 1
        })
    };
    for tn in &d.types {
        let t = intern(&mut types, &mut declared, &tn.name);
        if t == 0 {
            continue;
        }
        declared[t] = true;
        for parent in tn.ty.names() {
            let p = intern(&mut types, &mut declared, parent);
            if !types[t].parents.contains(&p) && p != t {
                types[t].parents.push(p);
            }
        }
    }
    for t in types.iter_mut().skip(1) {
        if t.parents.is_empty() {
            t.parents.push(0);
        }
    }
    let ancestors = ancestors(&types).map_err(|t| {
        let span = d.types.iter().find(|tn| tn.name.as_str() == types[t].name.to_lowercase()).map(|tn| tn.name.span());
        dc.err(
            PddlErrorKind::Type,
            span.unwrap_or_default(),
            format!("type `{}` is its own ancestor (a cycle in `:types`)", types[t].name),
        )
    })?;
    let type_of = |c: &Ctx<'_>, ty: &Type| -> Result<Vec<usize>, PddlError> {
        let mut out = Vec::new();
        for n in ty.names() {
            let t = *type_index
                .get(n.as_str())
                .ok_or_else(|| c.err(PddlErrorKind::Undeclared, n.span(), format!("type `{n}` is not declared")))?;
            if !out.contains(&t) {
                out.push(t);
            }
        }
        Ok(out)
    };
    // Objects.
    let mut objects: Vec<NObject> = Vec::new();
    let mut obj_index: HashMap<String, usize> = HashMap::new();
    let mut add_objects = |c: &Ctx<'_>, list: &[TypedName], objects: &mut Vec<NObject>| -> Result<(), PddlError> {
        for tn in list {
            let types = type_of(c, &tn.ty)?;
            if obj_index.contains_key(tn.name.as_str()) {
                return Err(c.err(
                    PddlErrorKind::Duplicate,
                    tn.name.span(),
                    format!("object `{}` is declared twice", tn.name),
                ));
            }
            obj_index.insert(tn.name.as_str().to_string(), objects.len());
            objects.push(NObject { name: tn.name.original().to_string(), types });
        }
        Ok(())
    };
    add_objects(&dc, &d.constants, &mut objects)?;
    let n_constants = objects.len();
    add_objects(&pc, &p.objects, &mut objects)?;
    // Predicates.
    let mut preds = Vec::new();
    let mut pred_index: HashMap<String, usize> = HashMap::new();
    for pd in &d.predicates {
        if pred_index.insert(pd.name.as_str().to_string(), preds.len()).is_some() {
            return Err(dc.err(
                PddlErrorKind::Duplicate,
                pd.name.span(),
                format!("predicate `{}` is declared twice", pd.name),
            ));
        }
        let args = pd.parameters.iter().map(|tn| type_of(&dc, &tn.ty)).collect::<Result<_, _>>()?;
        preds.push(NPred { name: pd.name.original().to_string(), args });
    }
    let task_types = TypeCheck { ancestors: &ancestors };
    let atom_pred = |c: &Ctx<'_>, a: &Atom| -> Result<usize, PddlError> {
        let i = *pred_index.get(a.predicate.as_str()).ok_or_else(|| {
            c.err(PddlErrorKind::Undeclared, a.predicate.span(), format!("predicate `{}` is not declared", a.predicate))
        })?;
        if preds[i].args.len() != a.args.len() {
            return Err(c.err(
                PddlErrorKind::Type,
                a.span,
                format!(
                    "predicate `{}` takes {} argument{}, given {}",
                    a.predicate,
                    preds[i].args.len(),
                    if preds[i].args.len() == 1 { "" } else { "s" },
                    a.args.len()
                ),
            ));
        }
        Ok(i)
    };
    // Actions.
    let mut actions = Vec::new();
    let mut action_names: HashMap<String, ()> = HashMap::new();
    let mut action_costs = false;
    for a in &d.actions {
        if action_names.insert(a.name.as_str().to_string(), ()).is_some() {
            return Err(dc.err(
                PddlErrorKind::Duplicate,
                a.name.span(),
                format!("action `{}` is declared twice", a.name),
            ));
        }
        let mut params = Vec::new();
        let mut param_index: HashMap<String, usize> = HashMap::new();
        for tn in &a.parameters {
            if param_index.insert(tn.name.as_str().to_string(), params.len()).is_some() {
                return Err(dc.err(
                    PddlErrorKind::Duplicate,
                    tn.name.span(),
                    format!("parameter `?{}` of `{}` is declared twice", tn.name, a.name),
                ));
            }
            params.push(NParam { name: tn.name.original().to_string(), types: type_of(&dc, &tn.ty)? });
        }
        let term = |t: &Term| -> Result<NTerm, PddlError> {
            match t {
                Term::Variable(n) => param_index.get(n.as_str()).map(|&i| NTerm::Param(i)).ok_or_else(|| {
                    dc.err(PddlErrorKind::Undeclared, n.span(), format!("`?{n}` is not a parameter of `{}`", a.name))
                }),
                Term::Name(n) => match obj_index.get(n.as_str()) {
                    Some(&o) if o < n_constants => Ok(NTerm::Obj(o)),
                    _ => Err(dc.err(PddlErrorKind::Undeclared, n.span(), format!("constant `{n}` is not declared"))),
                },
            }
        };
        let term_types = |t: NTerm| -> &[usize] {
            match t {
                NTerm::Param(i) => &params[i].types,
                NTerm::Obj(o) => &objects[o].types,
            }
        };
        let atom = |at: &Atom| -> Result<NAtom<NTerm>, PddlError> {
            let pred = atom_pred(&dc, at)?;
            let mut args = Vec::new();
            for (k, t) in at.args.iter().enumerate() {
                let nt = term(t)?;
                let have = term_types(nt);
                let ok = match nt {
                    // Every type a parameter may have must fit.
                    NTerm::Param(_) => have.iter().all(|&h| task_types.fits(&[h], &preds[pred].args[k])),
                    NTerm::Obj(_) => task_types.fits(have, &preds[pred].args[k]),
                };
                if !ok {
                    return Err(type_mismatch(&dc, t, have, &preds[pred], k, &types));
                }
                args.push(nt);
            }
            Ok(NAtom { pred, args })
        };
        let mut na = NAction {
            name: a.name.original().to_string(),
            params: params.clone(),
            pre: Vec::new(),
            neg: Vec::new(),
            add: Vec::new(),
            del: Vec::new(),
            eq: Vec::new(),
            neq: Vec::new(),
            cost: 1.0,
            span: a.span,
        };
        if let Some(c) = &a.precondition {
            let mut lits = Vec::new();
            flatten_condition(&dc, c, false, &mut lits)?;
            for lit in lits {
                match lit {
                    Lit::Atom(at, positive) => {
                        let x = atom(at)?;
                        if positive {
                            na.pre.push(x)
                        } else {
                            na.neg.push(x)
                        }
                    }
                    Lit::Eq(l, r, positive) => {
                        let pair = (term(l)?, term(r)?);
                        if positive {
                            na.eq.push(pair)
                        } else {
                            na.neq.push(pair)
                        }
                    }
                }
            }
        }
        if let Some(e) = &a.effect {
            let mut effs = Vec::new();
            let mut cost = None;
            flatten_effect(&dc, e, &mut effs, &mut cost)?;
            for (at, positive) in effs {
                let x = atom(at)?;
                if positive {
                    na.add.push(x)
                } else {
                    na.del.push(x)
                }
            }
            if let Some(c) = cost {
                action_costs = true;
                na.cost = c;
            }
        }
        actions.push(na);
    }
    // The initial state.
    let ground = |c: &Ctx<'_>, at: &Atom| -> Result<NAtom<usize>, PddlError> {
        let pred = atom_pred(c, at)?;
        let mut args = Vec::new();
        for (k, t) in at.args.iter().enumerate() {
            let o = match t {
                Term::Name(n) => *obj_index.get(n.as_str()).ok_or_else(|| {
                    c.err(PddlErrorKind::Undeclared, n.span(), format!("object `{n}` is not declared"))
                })?,
                Term::Variable(n) => {
                    return Err(c.err(
                        PddlErrorKind::Undeclared,
                        n.span(),
                        format!("`?{n}` is a variable; the initial state and the goal are ground"),
                    ))
                }
            };
            if !task_types.fits(&objects[o].types, &preds[pred].args[k]) {
                return Err(type_mismatch(c, t, &objects[o].types, &preds[pred], k, &types));
            }
            args.push(o);
        }
        Ok(NAtom { pred, args })
    };
    let mut init = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for el in &p.init {
        match el {
            InitElement::Atom(at) => {
                let g = ground(&pc, at)?;
                if seen.insert(g.clone()) {
                    init.push(g);
                }
            }
            // Redundant under the closed world; an initial function value (`total-cost`, or
            // a function no supported construct can read) changes nothing.
            InitElement::Not { .. } | InitElement::FunctionValue { .. } => {}
            InitElement::Unsupported(u) => return Err(pc.unsupported(u.span, u.kind.description())),
        }
    }
    if let Some(m) = &p.metric {
        let total_cost =
            matches!(&m.expr, NumExpr::Function(f) if f.name.as_str() == "total-cost" && f.args.is_empty());
        if m.optimization != catplan_pddl::Optimization::Minimize || !total_cost {
            return Err(pc.unsupported(m.span, "metrics other than `(:metric minimize (total-cost))`"));
        }
    }
    // The goal.
    let mut goal_pos = Vec::new();
    let mut goal_neg = Vec::new();
    let mut goal_false = false;
    if let Some(g) = &p.goal {
        let mut lits = Vec::new();
        flatten_condition(&pc, g, true, &mut lits)?;
        for lit in lits {
            match lit {
                Lit::Atom(at, positive) => {
                    let x = ground(&pc, at)?;
                    let list = if positive { &mut goal_pos } else { &mut goal_neg };
                    if !list.contains(&x) {
                        list.push(x);
                    }
                }
                Lit::Eq(l, r, positive) => {
                    let o = |t: &Term| match t {
                        Term::Name(n) => obj_index.get(n.as_str()).copied().ok_or_else(|| {
                            pc.err(PddlErrorKind::Undeclared, n.span(), format!("object `{n}` is not declared"))
                        }),
                        Term::Variable(n) => Err(pc.err(
                            PddlErrorKind::Undeclared,
                            n.span(),
                            format!("`?{n}` is a variable; the goal is ground"),
                        )),
                    };
                    if (o(l)? == o(r)?) != positive {
                        goal_false = true;
                    }
                }
            }
        }
    }
    if let Some(x) = goal_pos.iter().find(|x| goal_neg.contains(x)) {
        let _ = x;
        goal_false = true;
    }
    Ok(NTask {
        domain_name: d.name.original().to_string(),
        problem_name: p.name.original().to_string(),
        types,
        objects,
        preds,
        actions,
        init,
        goal_pos,
        goal_neg,
        goal_false,
        action_costs,
        ancestors,
    })
}

/// Type-hierarchy look-ups during checking.
struct TypeCheck<'a> {
    ancestors: &'a [Vec<bool>],
}

impl TypeCheck<'_> {
    fn fits(&self, have: &[usize], want: &[usize]) -> bool {
        have.iter().any(|&t| want.iter().any(|&u| self.ancestors[t][u]))
    }
}

fn type_mismatch(c: &Ctx<'_>, t: &Term, have: &[usize], pred: &NPred, k: usize, types: &[NType]) -> PddlError {
    let show = |ts: &[usize]| {
        let names: Vec<&str> = ts.iter().map(|&t| types[t].name.as_str()).collect();
        if names.len() == 1 {
            format!("`{}`", names[0])
        } else {
            format!("`(either {})`", names.join(" "))
        }
    };
    let what = match t {
        Term::Variable(n) => format!("`?{n}`"),
        Term::Name(n) => format!("`{n}`"),
    };
    c.err(
        PddlErrorKind::Type,
        t.span(),
        format!(
            "{what} has type {}, but argument {} of `{}` must be of type {}",
            show(have),
            k + 1,
            pred.name,
            show(&pred.args[k])
        ),
    )
}

/// Per type, its ancestors (itself included); `Err(t)` if `t` is on a cycle.
fn ancestors(types: &[NType]) -> Result<Vec<Vec<bool>>, usize> {
    let n = types.len();
    let mut out: Vec<Option<Vec<bool>>> = vec![None; n];
    fn visit(t: usize, types: &[NType], out: &mut Vec<Option<Vec<bool>>>, on: &mut Vec<bool>) -> Result<(), usize> {
        if out[t].is_some() {
            return Ok(());
        }
        if on[t] {
            return Err(t);
        }
        on[t] = true;
        let mut a = vec![false; types.len()];
        a[t] = true;
        for &p in &types[t].parents {
            visit(p, types, out, on)?;
            for (u, &x) in out[p].as_ref().expect("visited").iter().enumerate() {
                a[u] |= x;
            }
        }
        on[t] = false;
        out[t] = Some(a);
        Ok(())
    }
    let mut on = vec![false; n];
    for t in 0..n {
        visit(t, types, &mut out, &mut on)?;
    }
    Ok(out.into_iter().map(|a| a.expect("visited")).collect())
}

/// A literal of a flattened condition.
enum Lit<'a> {
    Atom(&'a Atom, bool),
    Eq(&'a Term, &'a Term, bool),
}

/// Flattens a conjunction of literals; refuses everything else with its place.
fn flatten_condition<'a>(
    c: &Ctx<'_>,
    cond: &'a Condition,
    goal: bool,
    out: &mut Vec<Lit<'a>>,
) -> Result<(), PddlError> {
    let what = if goal { "goals" } else { "preconditions" };
    match cond {
        Condition::And { parts, .. } => {
            for p in parts {
                flatten_condition(c, p, goal, out)?;
            }
            Ok(())
        }
        Condition::Atom(a) => {
            out.push(Lit::Atom(a, true));
            Ok(())
        }
        Condition::Equality { left, right, .. } => {
            out.push(Lit::Eq(left, right, true));
            Ok(())
        }
        Condition::Not { condition, span } => match &**condition {
            Condition::Atom(a) => {
                out.push(Lit::Atom(a, false));
                Ok(())
            }
            Condition::Equality { left, right, .. } => {
                out.push(Lit::Eq(left, right, false));
                Ok(())
            }
            Condition::Comparison { span, .. } => Err(c.unsupported(*span, "numeric conditions (numeric fluents)")),
            Condition::Unsupported(u) => Err(c.unsupported(u.span, u.kind.description())),
            _ => Err(c.unsupported(*span, &format!("negated compound {what} (`not` of anything but an atom or `=`)"))),
        },
        Condition::Or { span, .. } => Err(c.unsupported(*span, &format!("disjunctive {what} (`or`)"))),
        Condition::Imply { span, .. } => Err(c.unsupported(*span, &format!("implications in {what} (`imply`)"))),
        Condition::Exists { span, .. } => Err(c.unsupported(*span, &format!("existential {what} (`exists`)"))),
        Condition::Forall { span, .. } => Err(c.unsupported(*span, &format!("universal {what} (`forall`)"))),
        Condition::Comparison { span, .. } => Err(c.unsupported(*span, "numeric conditions (numeric fluents)")),
        Condition::Unsupported(u) => Err(c.unsupported(u.span, u.kind.description())),
    }
}

/// Flattens a conjunction of add and delete effects and one constant `total-cost` increase.
fn flatten_effect<'a>(
    c: &Ctx<'_>,
    e: &'a Effect,
    out: &mut Vec<(&'a Atom, bool)>,
    cost: &mut Option<f64>,
) -> Result<(), PddlError> {
    match e {
        Effect::And { parts, .. } => {
            for p in parts {
                flatten_effect(c, p, out, cost)?;
            }
            Ok(())
        }
        Effect::Add(a) => {
            out.push((a, true));
            Ok(())
        }
        Effect::Delete { atom, .. } => {
            out.push((atom, false));
            Ok(())
        }
        Effect::When { span, .. } => Err(c.unsupported(*span, "conditional effects (`when`)")),
        Effect::Forall { span, .. } => Err(c.unsupported(*span, "universally quantified effects (`forall`)")),
        Effect::Numeric { op, target, value, span } => {
            let total = target.name.as_str() == "total-cost" && target.args.is_empty();
            let constant = match value {
                NumExpr::Number(n) if n.value() >= 0.0 => Some(n.value()),
                _ => None,
            };
            match (op, total, constant) {
                (catplan_pddl::NumericOp::Increase, true, Some(v)) if cost.is_none() => {
                    *cost = Some(v);
                    Ok(())
                }
                (catplan_pddl::NumericOp::Increase, true, Some(_)) => {
                    Err(c.err(PddlErrorKind::Unsupported, *span, "an action may increase `total-cost` only once"))
                }
                (catplan_pddl::NumericOp::Increase, true, None) => {
                    Err(c.unsupported(value.span(), "action costs that are not constant numbers (numeric fluents)"))
                }
                _ => Err(c.unsupported(*span, "numeric effects (numeric fluents)")),
            }
        }
    }
}

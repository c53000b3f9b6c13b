//! From the PDDL syntax tree to a checked task: types with their parents, objects with
//! their types, predicates with their argument types, actions as conditions (atoms, negative
//! conditions, equalities, `exists` variables) and effects (with conditional effects over
//! literals), the initial state as ground atoms and the goal as a condition. Every construct
//! outside the supported fragment (STRIPS, typing with `either`, negative preconditions,
//! equality, constants, existential preconditions and goals, `or`, `imply` and `forall` in
//! preconditions (`disjunction.rs`), conditional effects, action costs from numbers and static
//! functions (`functions.rs`)) is refused here with its place.

use super::condition::{type_of, Decls, Reader};
use super::disjunction;
use super::error::{PddlError, PddlErrorKind, PddlFile};
use super::functions::{self, CostTerm, Functions};
use catplan_pddl::{Atom, Condition, Domain, Effect, InitElement, Name, NumExpr, Problem, Span};
use std::collections::{HashMap, HashSet};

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

/// A term of a condition or an effect.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum NTerm {
    /// The variable with this index of the condition ([`NCond::vars`]): an action's
    /// parameter or an `exists` variable.
    Param(usize),
    /// The object with this index.
    Obj(usize),
    /// The variable with this index of the negative condition the term is in ([`NNeg::vars`]).
    Own(usize),
}

/// An atom over terms.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct NAtom<T> {
    pub(crate) pred: usize,
    pub(crate) args: Vec<T>,
}

/// A variable: a parameter of an action or a variable of an `exists`.
#[derive(Clone, Debug)]
pub(crate) struct NParam {
    /// As written, without `?`.
    pub(crate) name: String,
    /// The types it may have (several for `(either ...)`: any one of them).
    pub(crate) types: Vec<usize>,
    /// Where it is declared.
    pub(crate) span: Span,
}

/// A negative condition: `(not atom)`, `(not (and ...))` or `(not (exists (?v ...) ...))`.
/// It holds when no objects for its own variables (any objects, those of the condition's
/// variables included) make all its atoms true and its inequalities hold.
#[derive(Clone, Debug, Default)]
pub(crate) struct NNeg {
    /// Its own variables (those of its `exists`).
    pub(crate) vars: Vec<NParam>,
    /// Positive atoms.
    pub(crate) atoms: Vec<NAtom<NTerm>>,
    /// Inequalities, each involving one of its own variables.
    pub(crate) neq: Vec<(NTerm, NTerm)>,
}

/// A condition (an action's precondition, or the goal) as lists of literals.
#[derive(Clone, Debug, Default)]
pub(crate) struct NCond {
    /// Its variables: an action's parameters, then the variables of its positive `exists`.
    pub(crate) vars: Vec<NParam>,
    /// Atoms that must hold.
    pub(crate) pre: Vec<NAtom<NTerm>>,
    /// Negative conditions.
    pub(crate) neg: Vec<NNeg>,
    pub(crate) eq: Vec<(NTerm, NTerm)>,
    pub(crate) neq: Vec<(NTerm, NTerm)>,
}

/// An action schema: its precondition and its effect as lists of atoms.
#[derive(Clone, Debug)]
pub(crate) struct NAction {
    /// As written.
    pub(crate) name: String,
    /// How many of the precondition's variables are `:parameters` (the first ones).
    pub(crate) arity: usize,
    pub(crate) cond: NCond,
    /// Added atoms, over the parameters and constants.
    pub(crate) add: Vec<NAtom<NTerm>>,
    /// Deleted atoms, over the parameters and constants.
    pub(crate) del: Vec<NAtom<NTerm>>,
    /// Its conditional effects, `(when c e)`.
    pub(crate) when: Vec<NWhen>,
    /// Its universally quantified effects, `(forall (?v ...) e)`, as blocks.
    pub(crate) forall: Vec<super::forall::NForall>,
    /// The constant `(increase (total-cost) N)` of its effect; without one, 1, or 0 under
    /// `(:metric minimize (total-cost))` where some action has costs; 0 with `cost_fn`.
    pub(crate) cost: f64,
    /// The static function whose value the action costs, `(increase (total-cost) (f ...))`
    /// (a predicate of [`NTask::functions`]; its atom is one of the precondition's).
    pub(crate) cost_fn: Option<usize>,
    /// Whether this is a rule of a derived predicate (`:derived`), whose one added atom is
    /// the derived fact: it becomes a derivation, not a rule of the problem.
    pub(crate) axiom: bool,
    pub(crate) span: Span,
}

/// A conditional effect `(when c e)`: where the literals of `c` hold in the state the action
/// is applied in, it adds and deletes the atoms of `e` too. All over the parameters and
/// constants.
#[derive(Clone, Debug, Default)]
pub(crate) struct NWhen {
    /// Atoms of the condition.
    pub(crate) pos: Vec<NAtom<NTerm>>,
    /// Negated atoms of the condition.
    pub(crate) neg: Vec<NAtom<NTerm>>,
    /// Added atoms.
    pub(crate) add: Vec<NAtom<NTerm>>,
    /// Deleted atoms.
    pub(crate) del: Vec<NAtom<NTerm>>,
    /// Equalities of the condition.
    pub(crate) eq: Vec<(NTerm, NTerm)>,
    /// Inequalities of the condition.
    pub(crate) neq: Vec<(NTerm, NTerm)>,
}

/// A checked task.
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
    /// The goal, over objects and its `exists` variables.
    pub(crate) goal: NCond,
    /// Whether some action has an `(increase (total-cost) N)` effect.
    pub(crate) action_costs: bool,
    /// The static numeric functions (predicates after the domain's) and their values.
    pub(crate) functions: Functions,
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
pub(crate) struct Ctx<'a> {
    pub(crate) file: PddlFile,
    pub(crate) src: &'a str,
}

impl Ctx<'_> {
    /// An error at `span`.
    pub(crate) fn err(&self, kind: PddlErrorKind, span: Span, msg: impl Into<String>) -> PddlError {
        PddlError::at(kind, self.file, self.src, span, msg)
    }
    /// The error for a construct outside the fragment: "`what` are not supported ...".
    pub(crate) fn unsupported(&self, span: Span, what: &str) -> PddlError {
        self.err(
            PddlErrorKind::Unsupported,
            span,
            format!(
                "{what} are not supported (catplan imports STRIPS with typing, negative preconditions, equality, constants, existential, disjunctive and universal preconditions and goals, conditional effects, and action costs from numbers and static functions)"
            ),
        )
    }
}

/// Checks a domain and a problem and lowers them to a task.
pub(crate) fn normalize(d: &Domain, dsrc: &str, p: &Problem, psrc: &str) -> Result<NTask, PddlError> {
    let dc = Ctx { file: PddlFile::Domain, src: dsrc };
    let pc = Ctx { file: PddlFile::Problem, src: psrc };
    if let Some(u) = d.unsupported.first() {
        return Err(dc.unsupported(u.span, u.kind.description()));
    }
    if let Some(u) = p.unsupported.iter().find(|u| u.kind != catplan_pddl::UnsupportedKind::Length) {
        return Err(pc.unsupported(u.span, u.kind.description()));
    }
    let (types, type_index, ancestors) = read_types(d, &dc)?;
    // Objects.
    let mut objects: Vec<NObject> = Vec::new();
    let mut obj_index: HashMap<String, usize> = HashMap::new();
    let mut add_objects = |c: &Ctx<'_>, list: &[catplan_pddl::TypedName]| -> Result<(), PddlError> {
        for tn in list {
            let types = type_of(c, &type_index, &tn.ty)?;
            if obj_index.contains_key(tn.name.as_str()) {
                let msg = format!("object `{}` is declared twice", tn.name);
                return Err(c.err(PddlErrorKind::Duplicate, tn.name.span(), msg));
            }
            obj_index.insert(tn.name.as_str().to_string(), objects.len());
            objects.push(NObject { name: tn.name.original().to_string(), types });
        }
        Ok(())
    };
    add_objects(&dc, &d.constants)?;
    let n_constants = d.constants.len();
    add_objects(&pc, &p.objects)?;
    // Predicates.
    let mut preds = Vec::new();
    let mut pred_index: HashMap<String, usize> = HashMap::new();
    for pd in &d.predicates {
        if pred_index.insert(pd.name.as_str().to_string(), preds.len()).is_some() {
            let msg = format!("predicate `{}` is declared twice", pd.name);
            return Err(dc.err(PddlErrorKind::Duplicate, pd.name.span(), msg));
        }
        let args = pd.parameters.iter().map(|tn| type_of(&dc, &type_index, &tn.ty)).collect::<Result<_, _>>()?;
        preds.push(NPred { name: pd.name.original().to_string(), args });
    }
    let is_function = functions::declare(&dc, d, &type_index, &mut preds, &mut pred_index)?;
    let decls = Decls {
        types: &types,
        type_index: &type_index,
        ancestors: &ancestors,
        objects: &objects,
        obj_index: &obj_index,
        preds: &preds,
        pred_index: &pred_index,
    };
    // Actions.
    let mut actions: Vec<NAction> = Vec::new();
    let mut action_costs = false;
    let mut uncosted = Vec::new();
    // (A set, not a scan of the actions so far: domains of 10,000 actions exist.)
    let mut declared: HashSet<&str> = HashSet::new();
    for a in &d.actions {
        if !declared.insert(a.name.as_str()) {
            let msg = format!("action `{}` is declared twice", a.name);
            return Err(dc.err(PddlErrorKind::Duplicate, a.name.span(), msg));
        }
        let (copies, costed) = read_action(&decls, &dc, a, n_constants, &is_function)?;
        uncosted.extend(copies.iter().map(|_| !costed));
        actions.extend(copies);
        action_costs |= costed;
    }
    let mut init = read_init(&decls, &pc, p)?;
    let values = functions::read_values(&decls, &pc, p, &is_function, &mut init)?;
    if let Some(m) = &p.metric {
        let total_cost =
            matches!(&m.expr, NumExpr::Function(f) if f.name.as_str() == "total-cost" && f.args.is_empty());
        if m.optimization != catplan_pddl::Optimization::Minimize || !total_cost {
            return Err(pc.unsupported(m.span, "metrics other than `(:metric minimize (total-cost))`"));
        }
        // Under the metric, an action that does not increase `total-cost` adds nothing to it
        // (as Fast Downward and VAL count).
        for (a, _) in actions.iter_mut().zip(&uncosted).filter(|(_, &u)| u && action_costs) {
            a.cost = 0.0;
        }
    }
    let derived = read_derived(&decls, &dc, d)?;
    check_derived_unwritten(&dc, &actions, &derived, &preds)?;
    if let Some(a) = init.iter().find(|a| derived[a.pred]) {
        let msg =
            format!("derived predicate `{}` is in the initial state: only its rules make it hold", preds[a.pred].name);
        return Err(pc.err(PddlErrorKind::Type, p.span, msg));
    }
    for r in &d.derived {
        actions.extend(derived_rule(&decls, &dc, r, n_constants, &is_function)?);
    }
    let mut goal = Reader::goal(&decls, &pc);
    if let Some(g) = &p.goal {
        // Universal goals are negative conditions; a goal is one pattern, so one disjunct.
        match disjunction::disjuncts(&pc, g, "the goal")?.as_slice() {
            [one] => goal.read(one)?,
            _ => return Err(pc.unsupported(g.span(), "disjunctive goals (`or`, or an `imply` that is one)")),
        }
    }
    let goal = goal.cond;
    Ok(NTask {
        domain_name: d.name.original().to_string(),
        problem_name: p.name.original().to_string(),
        types,
        objects,
        preds,
        actions,
        init,
        goal,
        action_costs,
        functions: Functions { is_function, values },
        ancestors,
    })
}

/// Per predicate, whether it is derived; checks that each rule's head is a declared predicate
/// with as many parameters.
fn read_derived(decls: &Decls<'_>, dc: &Ctx<'_>, d: &Domain) -> Result<Vec<bool>, PddlError> {
    let mut derived = vec![false; decls.preds.len()];
    for r in &d.derived {
        let name = &r.head.name;
        let Some(&p) = decls.pred_index.get(name.as_str()) else {
            let msg = format!("derived predicate `{name}` is not declared in `(:predicates`");
            return Err(dc.err(PddlErrorKind::Undeclared, name.span(), msg));
        };
        let want = decls.preds[p].args.len();
        if r.head.parameters.len() != want {
            let msg = format!(
                "derived predicate `{name}` has {want} parameters, this rule gives {}",
                r.head.parameters.len()
            );
            return Err(dc.err(PddlErrorKind::Type, r.head.span, msg));
        }
        derived[p] = true;
    }
    Ok(derived)
}

/// Refuses an action that adds or deletes a derived predicate (only its rules make it hold).
fn check_derived_unwritten(
    dc: &Ctx<'_>,
    actions: &[NAction],
    derived: &[bool],
    preds: &[NPred],
) -> Result<(), PddlError> {
    for a in actions {
        let whens = a.when.iter().flat_map(|w| w.add.iter().chain(&w.del));
        let blocks = a.forall.iter().flat_map(|f| f.add.iter().chain(&f.del));
        if let Some(x) = a.add.iter().chain(&a.del).chain(whens).chain(blocks).find(|x| derived[x.pred]) {
            let msg = format!(
                "action `{}` changes derived predicate `{}`: only its rules make it hold",
                a.name, preds[x.pred].name
            );
            return Err(dc.err(PddlErrorKind::Unsupported, a.span, msg));
        }
    }
    Ok(())
}

/// The rules of one `(:derived (p ?x ...) condition)`: read as an action with the head's
/// parameters, the condition as its precondition and the head atom as its one effect, one
/// per disjunct of the condition; marked as axioms, of no cost.
fn derived_rule(
    decls: &Decls<'_>,
    dc: &Ctx<'_>,
    r: &catplan_pddl::DerivedRule,
    n_constants: usize,
    is_function: &[bool],
) -> Result<Vec<NAction>, PddlError> {
    let args = r.head.parameters.iter().map(|p| catplan_pddl::Term::Variable(p.name.clone())).collect();
    let head = Atom { predicate: r.head.name.clone(), args, span: r.head.span };
    let action = catplan_pddl::Action {
        name: r.head.name.clone(),
        parameters: r.head.parameters.clone(),
        precondition: Some(r.condition.clone()),
        effect: Some(Effect::Add(head)),
        span: r.span,
    };
    let (copies, _) = read_action(decls, dc, &action, n_constants, is_function)?;
    Ok(copies.into_iter().map(|a| NAction { axiom: true, cost: 0.0, ..a }).collect())
}

/// The types with their parents, the index of their names, and their ancestors.
#[allow(clippy::type_complexity)]
fn read_types(d: &Domain, dc: &Ctx<'_>) -> Result<(Vec<NType>, HashMap<String, usize>, Vec<Vec<bool>>), PddlError> {
    let mut types = vec![NType { name: "object".into(), parents: Vec::new() }];
    let mut type_index: HashMap<String, usize> = HashMap::from([("object".to_string(), 0)]);
    let mut intern = |types: &mut Vec<NType>, n: &Name| -> usize {
        *type_index.entry(n.as_str().to_string()).or_insert_with(|| {
            types.push(NType { name: n.original().to_string(), parents: Vec::new() });
            types.len() - 1
        })
    };
    for tn in &d.types {
        let t = intern(&mut types, &tn.name);
        if t == 0 {
            continue;
        }
        for parent in tn.ty.names() {
            let p = intern(&mut types, parent);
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
    Ok((types, type_index, ancestors))
}

/// Checks an action: its parameters, precondition and effect; and whether its effect
/// increases `total-cost`.
fn read_action(
    decls: &Decls<'_>,
    dc: &Ctx<'_>,
    a: &catplan_pddl::Action,
    n_constants: usize,
    is_function: &[bool],
) -> Result<(Vec<NAction>, bool), PddlError> {
    let mut params: Vec<NParam> = Vec::new();
    for tn in &a.parameters {
        if params.iter().any(|p| p.name.to_lowercase() == tn.name.as_str()) {
            let msg = format!("parameter `?{}` of `{}` is declared twice", tn.name, a.name);
            return Err(dc.err(PddlErrorKind::Duplicate, tn.name.span(), msg));
        }
        let types = decls.type_of(dc, &tn.ty)?;
        params.push(NParam { name: tn.name.original().to_string(), types, span: tn.name.span() });
    }
    let arity = params.len();
    // One condition per disjunct of the precondition (one rule each).
    let mut conds = Vec::new();
    let what = format!("the precondition of `{}`", a.name);
    let disjuncts = a.precondition.as_ref().map(|c| disjunction::disjuncts(dc, c, &what)).transpose()?;
    for d in disjuncts.unwrap_or_else(|| vec![Condition::And { parts: Vec::new(), span: a.span }]) {
        let mut r = Reader::action(decls, dc, a.name.original(), n_constants, params.clone());
        r.read(&d)?;
        conds.push(r.cond);
    }
    let mut reader = Reader::action(decls, dc, a.name.original(), n_constants, params);
    let (mut add, mut del, mut cost, mut when, mut forall) = (Vec::new(), Vec::new(), None, Vec::new(), Vec::new());
    // The effect without its `forall`s lives as long as the costs read from it.
    let split = a.effect.as_ref().map(super::forall::split);
    if let Some((e, foralls)) = &split {
        forall = super::forall::read_all(dc, &mut reader, foralls)?;
        // Rule cases for the equalities of rule terms in blocks' conditions.
        when.extend(
            super::forall::rule_pairs(&forall).into_iter().map(|pair| NWhen { eq: vec![pair], ..NWhen::default() }),
        );
        let (mut effs, mut whens) = (Vec::new(), Vec::new());
        flatten_effect(dc, e, &mut effs, &mut cost, Some(&mut whens))?;
        (add, del) = effect_atoms(&reader, &effs)?;
        for (c, e, span) in whens {
            let mut w = NWhen::default();
            when_literals(dc, &reader, c, &mut w)?;
            let (mut effs, mut when_cost) = (Vec::new(), None);
            flatten_effect(dc, e, &mut effs, &mut when_cost, None)?;
            if when_cost.is_some() {
                return Err(dc.unsupported(span, "action costs inside conditional effects"));
            }
            (w.add, w.del) = effect_atoms(&reader, &effs)?;
            when.push(w);
        }
    }
    let (costed, cost_atom) = (cost.is_some(), cost_function(decls, dc, &reader, cost, is_function)?);
    let cost_fn = cost_atom.as_ref().map(|c| c.pred);
    let cost = match cost {
        Some(CostTerm::Number(v)) => Some(v),
        Some(CostTerm::Function(_)) => Some(0.0),
        None => None,
    };
    let actions = conds
        .into_iter()
        .map(|mut cond| {
            cond.pre.extend(cost_atom.clone());
            NAction {
                name: a.name.original().to_string(),
                arity,
                cond,
                add: add.clone(),
                del: del.clone(),
                when: when.clone(),
                forall: forall.clone(),
                cost: cost.unwrap_or(1.0),
                cost_fn,
                axiom: false,
                span: a.span,
            }
        })
        .collect();
    Ok((actions, costed))
}

/// The atom of the static function an action costs, for its precondition (`None` for a
/// constant cost).
fn cost_function(
    decls: &Decls<'_>,
    dc: &Ctx<'_>,
    reader: &Reader<'_>,
    cost: Option<CostTerm<'_>>,
    is_function: &[bool],
) -> Result<Option<NAtom<NTerm>>, PddlError> {
    let Some(CostTerm::Function(f)) = cost else { return Ok(None) };
    let known = decls.pred_index.get(f.name.as_str()).is_some_and(|&i| is_function.get(i) == Some(&true));
    if !known {
        return Err(dc.unsupported(f.span, "action costs that are not numbers or static functions (numeric fluents)"));
    }
    reader.atom(&functions::atom_of(f), &[]).map(Some)
}

/// The added and the deleted atoms of flattened effects.
type AddDel = (Vec<NAtom<NTerm>>, Vec<NAtom<NTerm>>);

fn effect_atoms(reader: &Reader<'_>, effs: &[(&Atom, bool)]) -> Result<AddDel, PddlError> {
    let (mut add, mut del) = (Vec::new(), Vec::new());
    for &(at, positive) in effs {
        let x = reader.atom(at, &[])?;
        if positive {
            add.push(x)
        } else {
            del.push(x)
        }
    }
    Ok((add, del))
}

/// Reads the condition of a conditional effect: a conjunction of atoms, equalities and their
/// negations (`when.rs` brought every other condition to those).
fn when_literals(c: &Ctx<'_>, reader: &Reader<'_>, cond: &Condition, w: &mut NWhen) -> Result<(), PddlError> {
    match cond {
        Condition::And { parts, .. } => parts.iter().try_for_each(|p| when_literals(c, reader, p, w)),
        Condition::Atom(a) => {
            w.pos.push(reader.atom(a, &[])?);
            Ok(())
        }
        Condition::Equality { left, right, .. } => {
            w.eq.push((reader.term(left)?, reader.term(right)?));
            Ok(())
        }
        Condition::Not { condition, span } => match condition.as_ref() {
            Condition::Atom(a) => {
                w.neg.push(reader.atom(a, &[])?);
                Ok(())
            }
            Condition::Equality { left, right, .. } => {
                w.neq.push((reader.term(left)?, reader.term(right)?));
                Ok(())
            }
            _ => Err(c.unsupported(*span, "conditions of conditional effects other than conjunctions of literals")),
        },
        other => {
            Err(c.unsupported(other.span(), "conditions of conditional effects other than conjunctions of literals"))
        }
    }
}

/// The initial state's ground atoms, without repeats.
fn read_init(decls: &Decls<'_>, pc: &Ctx<'_>, p: &Problem) -> Result<Vec<NAtom<usize>>, PddlError> {
    let mut init = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for el in &p.init {
        match el {
            InitElement::Atom(at) => {
                let g = decls.ground(pc, at)?;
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
    Ok(init)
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

/// The conditional effects of an effect, `(when c e)` as `(c, e, where)`.
type Whens<'a> = Vec<(&'a Condition, &'a Effect, Span)>;

/// Flattens a conjunction of add and delete effects, one constant `total-cost` increase and,
/// where `whens` is given (not inside a conditional effect), conditional effects.
fn flatten_effect<'a>(
    c: &Ctx<'_>,
    e: &'a Effect,
    out: &mut Vec<(&'a Atom, bool)>,
    cost: &mut Option<CostTerm<'a>>,
    mut whens: Option<&mut Whens<'a>>,
) -> Result<(), PddlError> {
    match e {
        Effect::And { parts, .. } => {
            for p in parts {
                flatten_effect(c, p, out, cost, whens.as_deref_mut())?;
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
        Effect::When { condition, effect, span } => match whens {
            Some(w) => {
                w.push((condition, effect, *span));
                Ok(())
            }
            None => Err(c.unsupported(*span, "nested conditional effects (`when` inside `when`)")),
        },
        Effect::Forall { span, .. } => Err(c.unsupported(*span, "universally quantified effects (`forall`)")),
        Effect::Numeric { op, target, value, span } => {
            let total = target.name.as_str() == "total-cost" && target.args.is_empty();
            let term = match value {
                NumExpr::Number(n) if n.value() >= 0.0 => Some(CostTerm::Number(n.value())),
                NumExpr::Function(f) => Some(CostTerm::Function(f)),
                _ => None,
            };
            match (op, total, term) {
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

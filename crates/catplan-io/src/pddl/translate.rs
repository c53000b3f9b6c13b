//! From a checked STRIPS task and its rule prototypes to catplan values: the schema (types as
//! objects with is-a morphisms to their parents, each predicate a unique relation object with
//! one leg per argument), the initial C-set, the DPO rules and the goal.

use super::blocks::{add_blocks, BlockProto};
use super::lower::{minimal_types, GoalProto, Nac, Var};
use super::names::{capitalised, cat_ident, Names};
use super::normalize::{NAtom, NTask};
use super::variants::Proto;
use catplan_core::{
    AttrId, CSet, Expr, HomId, Morphism, ObId, ObSet, Part, Rule, Schema, SchemaBuilder, Value, ValueType, UNDEF,
};
use catplan_core::{Derivation, DerivedError, DerivedRelations};
use catplan_plan::{Forbid, Goal, Pin, Problem};
use std::sync::Arc;

/// Where each PDDL thing went in the schema.
#[derive(Clone, Debug)]
pub(crate) struct Layout {
    /// Per PDDL type, its object type if kept.
    pub(crate) type_ob: Vec<Option<ObId>>,
    /// Per kept type, its kept parents and the is-a morphism to each.
    pub(crate) isa: Vec<Vec<(usize, HomId)>>,
    /// Kept types, subtypes before their ancestors.
    pub(crate) kept_order: Vec<usize>,
    /// Per predicate, its relation object if used.
    pub(crate) pred_ob: Vec<Option<ObId>>,
    /// Per predicate, its legs (one per argument).
    pub(crate) legs: Vec<Vec<HomId>>,
    /// Per predicate, per argument, the type the leg points at.
    pub(crate) leg_type: Vec<Vec<usize>>,
    /// Per object, its marker (object type, leg, type the leg points at) if a rule names it.
    pub(crate) marker: Vec<Option<(ObId, HomId, usize)>>,
    /// The one-element object type that the facts of nullary predicates point at (so that
    /// their uniqueness has a leg to be unique on), if a nullary predicate is used.
    pub(crate) unit: Option<ObId>,
    /// Per predicate that is a static function, the attribute holding its value.
    pub(crate) value_attr: Vec<Option<AttrId>>,
}

impl Layout {
    /// The type of an object's main element (the one its label names first: its most
    /// specific kept type, first in schema order).
    pub(crate) fn main_type(&self, task: &NTask, types: &[usize]) -> Option<usize> {
        let has = task.closure(types);
        self.kept_order.iter().copied().find(|&t| has[t])
    }

    /// The most specific kept types of an object (one element each that no is-a reaches), the
    /// main one first.
    pub(crate) fn bottoms(&self, task: &NTask, types: &[usize]) -> Vec<usize> {
        let has = task.closure(types);
        let e: Vec<usize> = self.kept_order.iter().copied().filter(|&t| has[t]).collect();
        e.iter().copied().filter(|&t| !e.iter().any(|&u| u != t && task.is_subtype(u, t))).collect()
    }
}

/// A path of is-a morphisms from kept type `from` up to kept type `to`, if `to` is above:
/// the first one a depth-first search finds, with an explicit stack (type hierarchies of any
/// depth cannot overflow the call stack).
pub(crate) fn isa_path(task: &NTask, isa: &[Vec<(usize, HomId)>], from: usize, to: usize) -> Option<Vec<HomId>> {
    // Each entry: a type on the path and the index of its next is-a to try.
    let mut stack: Vec<(usize, usize)> = vec![(from, 0)];
    let mut path: Vec<HomId> = Vec::new();
    while let Some(&mut (t, ref mut next)) = stack.last_mut() {
        if t == to {
            return Some(path);
        }
        match isa[t].get(*next) {
            Some(&(q, h)) => {
                *next += 1;
                if task.is_subtype(q, to) {
                    stack.push((q, 0));
                    path.push(h);
                }
            }
            None => {
                stack.pop();
                path.pop();
            }
        }
    }
    None
}

/// One rule with what printing a plan needs.
#[derive(Clone, Debug)]
pub(crate) struct RuleInfo {
    /// The rule's prototype.
    pub(crate) proto: Proto,
    /// The rule's name.
    pub(crate) name: String,
    /// Per variable, its generator name in the rule.
    pub(crate) gens: Vec<String>,
    /// Its `forall` blocks.
    pub(crate) blocks: Vec<BlockProto>,
}

/// The translated task.
pub(crate) struct Translated {
    pub(crate) problem: Problem,
    pub(crate) layout: Layout,
    pub(crate) rules: Vec<RuleInfo>,
    /// The derivations of the derived predicates, as the rules they were built from.
    pub(crate) axioms: Vec<RuleInfo>,
}

/// Marks the predicates of a pattern's atoms, the types of its free variables and the
/// types its injective tables need as used.
fn mark_used(pred_used: &mut [bool], type_used: &mut [bool], atoms: &[NAtom<usize>], vars: &[Var], nacs: &[Nac]) {
    let nac_atoms = nacs.iter().flat_map(|n| &n.atoms);
    for a in atoms.iter().chain(nac_atoms) {
        pred_used[a.pred] = true;
    }
    let own = nacs.iter().flat_map(|n| &n.own);
    for v in vars.iter().chain(own).filter(|v| v.constant.is_none()) {
        for &t in &v.types {
            type_used[t] = true;
        }
    }
    for &t in nacs.iter().flat_map(|n| &n.injective) {
        type_used[t] = true;
    }
}

/// Builds the schema, the initial state, the rules and the goal (`None`: it never holds).
pub(crate) fn translate(
    task: &NTask,
    protos: Vec<Proto>,
    blocks: Vec<Vec<BlockProto>>,
    goal: Option<&GoalProto>,
    identify_objects: bool,
) -> Result<Translated, DerivedError> {
    let n_types = task.types.len();
    let n_preds = task.preds.len();
    // What is used: predicates of rules and the goal, types of variables and legs.
    let mut pred_used = vec![false; n_preds];
    let mut type_used = vec![false; n_types];
    let mut marked = vec![false; task.objects.len()];
    for p in &protos {
        let atoms: Vec<NAtom<usize>> = p.cond.pre.iter().chain(&p.add).cloned().collect();
        mark_used(&mut pred_used, &mut type_used, &atoms, &p.cond.vars, &p.nacs);
        for v in &p.cond.vars {
            for &t in &v.types {
                type_used[t] = true;
            }
            if let Some(c) = v.constant {
                marked[c] = true;
            }
        }
    }
    for b in blocks.iter().flatten() {
        let atoms: Vec<NAtom<usize>> = b.atoms().cloned().collect();
        mark_used(&mut pred_used, &mut type_used, &atoms, &b.own, &[]);
        for v in &b.own {
            v.types.iter().for_each(|&t| type_used[t] = true);
            if let Some(c) = v.constant {
                marked[c] = true;
            }
        }
    }
    if let Some(g) = goal {
        mark_used(&mut pred_used, &mut type_used, &g.cond.pre, &g.cond.vars, &g.forbids);
    }
    let leg_type: Vec<Vec<usize>> =
        task.preds.iter().map(|p| p.args.iter().map(|alts| common_ancestor(task, alts)).collect()).collect();
    for (p, used) in pred_used.iter().enumerate() {
        if *used {
            for &t in &leg_type[p] {
                type_used[t] = true;
            }
        }
    }
    // An inequality needs a table both variables have an element in.
    let mut kept = type_used.clone();
    for p in &protos {
        for &(a, b) in &p.cond.neq {
            if common_kept(task, &kept, &p.cond.vars[a].types, &p.cond.vars[b].types).is_none() {
                kept[0] = true;
            }
        }
    }
    // Subtypes first (more ancestors first).
    let mut kept_order: Vec<usize> = (0..n_types).filter(|&t| kept[t]).collect();
    kept_order.sort_by_key(|&t| std::cmp::Reverse(task.ancestors[t].iter().filter(|&&x| x).count()));
    // Relation objects, fewest initial facts first (the match search breaks ties by order).
    let mut init_count = vec![0usize; n_preds];
    for a in &task.init {
        init_count[a.pred] += 1;
    }
    let mut pred_order: Vec<usize> = (0..n_preds).filter(|&p| pred_used[p]).collect();
    pred_order.sort_by_key(|&p| init_count[p]);

    let mut names = Names::new();
    let mut b = SchemaBuilder::new();
    let mut type_ob = vec![None; n_types];
    for &t in &kept_order {
        let name = names.fresh(&cat_ident(&capitalised(&task.types[t].name.to_lowercase())));
        type_ob[t] = Some(b.add_ob(&name).expect("fresh name"));
    }
    let mut marker_ob = vec![None; task.objects.len()];
    for (o, m) in marked.iter().enumerate() {
        if *m {
            let name = names.fresh(&format!("Is_{}", cat_ident(&task.objects[o].name.to_lowercase())));
            marker_ob[o] = Some(b.add_ob(&name).expect("fresh name"));
        }
    }
    let mut pred_ob = vec![None; n_preds];
    for &p in &pred_order {
        let name = names.fresh(&cat_ident(&task.preds[p].name.to_lowercase()));
        pred_ob[p] = Some(b.add_ob(&name).expect("fresh name"));
    }
    let unit = pred_order
        .iter()
        .any(|&p| task.preds[p].args.is_empty())
        .then(|| b.add_ob(&names.fresh("Unit")).expect("fresh name"));
    let mut isa: Vec<Vec<(usize, HomId)>> = vec![Vec::new(); n_types];
    for &t in &kept_order {
        for q in kept_parents(task, &kept, t) {
            let name = names.fresh(&format!(
                "{}_is_{}",
                cat_ident(&task.types[t].name.to_lowercase()),
                cat_ident(&task.types[q].name.to_lowercase())
            ));
            let h = b.add_hom(&name, type_ob[t].expect("kept"), type_ob[q].expect("kept")).expect("fresh name");
            isa[t].push((q, h));
        }
    }
    // Where a type has several parents that meet again above, the paths up agree.
    for &t in &kept_order {
        let parents: Vec<(usize, HomId)> = isa[t].clone();
        for (i, &(p1, h1)) in parents.iter().enumerate() {
            for &(p2, h2) in &parents[i + 1..] {
                let common: Vec<usize> =
                    kept_order.iter().copied().filter(|&u| task.is_subtype(p1, u) && task.is_subtype(p2, u)).collect();
                for &u in common.iter().filter(|&&u| !common.iter().any(|&v| v != u && task.is_subtype(v, u))) {
                    let up = |from: usize, first: HomId| {
                        let mut homs = vec![first];
                        homs.extend(isa_path(task, &isa, from, u).expect("an ancestor is reachable"));
                        catplan_core::Path { start: type_ob[t].expect("kept"), homs, attr: None }
                    };
                    b.add_equation(None, up(p1, h1), up(p2, h2)).expect("both paths go from t to u");
                }
            }
        }
    }
    let mut marker: Vec<Option<(ObId, HomId, usize)>> = vec![None; task.objects.len()];
    for o in 0..task.objects.len() {
        if let Some(ob) = marker_ob[o] {
            let t = minimal_types(task, &task.objects[o].types)[0];
            let name = names.fresh(&format!("is_{}", cat_ident(&task.objects[o].name.to_lowercase())));
            let h = b.add_hom(&name, ob, type_ob[t].expect("a constant's type is kept")).expect("fresh name");
            b.add_unique(ob, vec![h]).expect("leg of the marker");
            marker[o] = Some((ob, h, t));
        }
    }
    let mut legs: Vec<Vec<HomId>> = vec![Vec::new(); n_preds];
    for &p in &pred_order {
        let pname = cat_ident(&task.preds[p].name.to_lowercase());
        let ob = pred_ob[p].expect("used");
        for (k, &t) in leg_type[p].iter().enumerate() {
            let name = names.fresh(&format!("{pname}_{}", k + 1));
            legs[p].push(b.add_hom(&name, ob, type_ob[t].expect("leg types are kept")).expect("fresh name"));
        }
        if let (true, Some(u)) = (legs[p].is_empty(), unit) {
            legs[p].push(b.add_hom(&names.fresh(&format!("{pname}_unit")), ob, u).expect("fresh name"));
        }
        b.add_unique(ob, legs[p].clone()).expect("legs of the relation");
    }
    let value_attr = function_values(task, &pred_order, &pred_ob, &mut b, &mut names);
    let schema = Arc::new(b.build());
    let layout = Layout { type_ob, isa, kept_order, pred_ob, legs, leg_type, marker, unit, value_attr };

    // The initial state: every object with an element per kept type it has.
    let mut init = CSet::new(schema.clone());
    let unit_part = layout.unit.map_or(UNDEF, |u| init.add_part(u));
    let mut elems: Vec<Vec<Part>> = Vec::with_capacity(task.objects.len());
    for (o, obj) in task.objects.iter().enumerate() {
        let e = add_object(task, &layout, &mut init, &obj.types, Some(&obj.name));
        if let Some((mob, h, t)) = layout.marker[o] {
            let m = init.add_part(mob);
            init.set_subpart(m, h, e[t]);
        }
        elems.push(e);
    }
    for a in &task.init {
        if let Some(ob) = layout.pred_ob[a.pred] {
            let f = init.add_part(ob);
            for (k, &arg) in a.args.iter().enumerate() {
                init.set_subpart(f, layout.legs[a.pred][k], elems[arg][layout.leg_type[a.pred][k]]);
            }
            if a.args.is_empty() {
                init.set_subpart(f, layout.legs[a.pred][0], unit_part);
            }
            if let Some(attr) = layout.value_attr[a.pred] {
                init.set_attr(f, attr, cost_value(task, task.functions.values.get(a).copied().unwrap_or(0.0)));
            }
        }
    }
    for t in schema.attrtypes() {
        init.set_n_vars(t, 0);
    }

    // Rules.
    let mut rule_names = Names::new();
    let mut rules = Vec::new();
    let mut infos = Vec::new();
    let mut derivations = Vec::new();
    let mut axioms = Vec::new();
    for (proto, blocks) in protos.into_iter().zip(blocks) {
        let base = cat_ident(&task.actions[proto.action].name.to_lowercase());
        let name = rule_names.fresh(&base);
        let mut gen_names = Names::new();
        for o in schema.obs() {
            gen_names.reserve(schema.ob_name(o));
        }
        let gens: Vec<String> = proto.cond.vars.iter().map(|v| gen_names.fresh(&cat_ident(&v.name))).collect();
        let rule = build_rule(task, &layout, &schema, (&proto, &blocks), &name, &gens);
        if task.actions[proto.action].axiom {
            derivations.push(Derivation::from_rule(&rule)?);
            axioms.push(RuleInfo { proto, name, gens, blocks });
            continue;
        }
        rules.push(rule);
        infos.push(RuleInfo { proto, name, gens, blocks });
    }

    // The goal: its objects (pinned to their labels) and atoms; each negative atom a
    // forbidden extension.
    let goal = build_goal(task, &layout, &schema, goal);
    let derived = DerivedRelations::new(schema.clone(), derivations)?;
    let mut problem = Problem::new(schema, init, rules, goal)
        .and_then(|p| p.with_derived(derived))
        .expect("the translation builds a valid problem");
    if identify_objects {
        // States are sets of facts about named objects, as in PDDL (PDDL.md, "Identity of states").
        problem = problem.with_named_elements();
    }
    for (i, info) in infos.iter().enumerate() {
        let mut order: Vec<String> = Vec::new();
        for v in info.proto.param_vars.iter().copied().chain(0..info.proto.cond.vars.len()) {
            if !order.contains(&info.gens[v]) {
                order.push(info.gens[v].clone());
            }
        }
        problem = problem.with_generator_order(i, order).expect("generators are labelled");
    }
    Ok(Translated { problem, layout, rules: infos, axioms })
}

/// The most specific type that is an ancestor of every alternative (`object` at worst).
fn common_ancestor(task: &NTask, alts: &[usize]) -> usize {
    if let [t] = alts {
        return *t;
    }
    let n = task.types.len();
    let cands: Vec<usize> = (0..n).filter(|&u| alts.iter().all(|&a| task.is_subtype(a, u))).collect();
    cands.iter().copied().find(|&u| !cands.iter().any(|&v| v != u && task.is_subtype(v, u))).unwrap_or(0)
}

/// The most specific kept type that objects of both type sets have, if any.
pub(crate) fn common_kept(task: &NTask, kept: &[bool], a: &[usize], b: &[usize]) -> Option<usize> {
    let (ca, cb) = (task.closure(a), task.closure(b));
    (0..task.types.len())
        .filter(|&t| kept[t] && ca[t] && cb[t])
        .max_by_key(|&t| (task.ancestors[t].iter().filter(|&&x| x).count(), std::cmp::Reverse(t)))
}

/// The kept parents of a kept type: its nearest kept strict ancestors.
fn kept_parents(task: &NTask, kept: &[bool], t: usize) -> Vec<usize> {
    let anc: Vec<usize> = (0..task.types.len()).filter(|&u| u != t && kept[u] && task.is_subtype(t, u)).collect();
    anc.iter().copied().filter(|&u| !anc.iter().any(|&v| v != u && task.is_subtype(v, u))).collect()
}

/// Adds the elements of an object (or pattern variable) of the given types: one per kept type
/// it has, joined by the is-a morphisms; returns the element per type (`UNDEF` elsewhere).
pub(crate) fn add_object(
    task: &NTask,
    layout: &Layout,
    x: &mut CSet,
    types: &[usize],
    label: Option<&str>,
) -> Vec<Part> {
    let has = task.closure(types);
    let mut e = vec![UNDEF; task.types.len()];
    for &t in &layout.kept_order {
        if has[t] {
            let ob = layout.type_ob[t].expect("kept");
            e[t] = x.add_part(ob);
            if let Some(l) = label {
                x.set_label(ob, e[t], Some(Arc::from(l)));
            }
        }
    }
    for &t in &layout.kept_order {
        if has[t] {
            for &(q, h) in &layout.isa[t] {
                x.set_subpart(e[t], h, e[q]);
            }
        }
    }
    e
}

/// Adds the elements of an own term that is the same object as a term whose elements are
/// `base`: those elements, and a new one (joined to them by the is-a morphisms) for each kept
/// type it has that they lack.
pub(crate) fn add_object_over(
    task: &NTask,
    layout: &Layout,
    x: &mut CSet,
    types: &[usize],
    base: &[Part],
    label: Option<&str>,
) -> Vec<Part> {
    let has = task.closure(types);
    let mut e = base.to_vec();
    let mut new = Vec::new();
    for &t in &layout.kept_order {
        if has[t] && e[t] == UNDEF {
            let ob = layout.type_ob[t].expect("kept");
            e[t] = x.add_part(ob);
            if let Some(l) = label {
                x.set_label(ob, e[t], Some(Arc::from(l)));
            }
            new.push(t);
        }
    }
    for &t in &new {
        for &(q, h) in &layout.isa[t] {
            x.set_subpart(e[t], h, e[q]);
        }
    }
    e
}

/// `base` (a pattern whose variables have the elements `elems`) extended by the own terms and
/// atoms of `nac`; each own term that is a constant is labelled with its object's name and,
/// with `pins`, pinned there.
fn extend(
    task: &NTask,
    layout: &Layout,
    base: &CSet,
    elems: &[Vec<Part>],
    nac: &Nac,
    unit: Part,
    mut pins: Option<&mut Vec<Pin>>,
) -> CSet {
    let mut x = base.clone();
    let mut all = elems.to_vec();
    for (k, own) in nac.own.iter().enumerate() {
        let label = own.constant.map(|o| task.objects[o].name.as_str());
        let types = term_types(layout, own, elems.len() + k, &nac.atoms);
        let e = match nac.same[k] {
            None => add_object(task, layout, &mut x, &types, label),
            Some(t) => add_object_over(task, layout, &mut x, &types, &all[t], label),
        };
        if let (Some(pins), Some(l)) = (pins.as_deref_mut(), label) {
            pins.extend(pin_all(layout, &e, l));
        }
        all.push(e);
    }
    for a in &nac.atoms {
        add_fact(layout, &mut x, a, &all, unit);
    }
    x
}

/// The types a goal term needs elements for: a constant only those its atoms' legs point at
/// (it is pinned), a variable all of its own.
fn term_types(layout: &Layout, var: &Var, x: usize, atoms: &[NAtom<usize>]) -> Vec<usize> {
    let legs: Vec<usize> = atoms
        .iter()
        .flat_map(|a| a.args.iter().enumerate().filter(|&(_, &y)| y == x).map(|(k, _)| layout.leg_type[a.pred][k]))
        .collect();
    if var.constant.is_some() && !legs.is_empty() {
        legs
    } else {
        var.types.clone()
    }
}

/// Pins for every element of an object.
fn pin_all(layout: &Layout, e: &[Part], label: &str) -> Vec<Pin> {
    layout
        .kept_order
        .iter()
        .filter(|&&t| e[t] != UNDEF)
        .map(|&t| Pin { ob: layout.type_ob[t].expect("kept"), part: e[t], label: label.to_string() })
        .collect()
}

/// The attribute type and per static function its value attribute, added to the schema.
fn function_values(
    task: &NTask,
    pred_order: &[usize],
    pred_ob: &[Option<ObId>],
    b: &mut SchemaBuilder,
    names: &mut Names,
) -> Vec<Option<AttrId>> {
    let mut out = vec![None; task.preds.len()];
    let used: Vec<usize> = pred_order.iter().copied().filter(|&p| task.functions.is(p)).collect();
    if used.is_empty() {
        return out;
    }
    let ty = if task.functions.integral() { ValueType::Int } else { ValueType::Float };
    let t = b.add_attrtype(&names.fresh("Cost"), ty).expect("fresh name");
    for p in used {
        let name = names.fresh(&format!("{}_value", cat_ident(&task.preds[p].name.to_lowercase())));
        out[p] = Some(b.add_attr(&name, pred_ob[p].expect("used"), t).expect("fresh name"));
    }
    out
}

/// A function's value as the schema holds it (an integer where all values are).
fn cost_value(task: &NTask, v: f64) -> Value {
    if task.functions.integral() {
        Value::Int(v as i64)
    } else {
        Value::Float(v)
    }
}

/// Adds a fact `a` over variables whose elements are `elems` (`unit` is the unit element,
/// for a nullary predicate); returns it.
pub(crate) fn add_fact(layout: &Layout, x: &mut CSet, a: &NAtom<usize>, elems: &[Vec<Part>], unit: Part) -> Part {
    let f = x.add_part(layout.pred_ob[a.pred].expect("used predicate"));
    for (k, &v) in a.args.iter().enumerate() {
        x.set_subpart(f, layout.legs[a.pred][k], elems[v][layout.leg_type[a.pred][k]]);
    }
    if a.args.is_empty() {
        x.set_subpart(f, layout.legs[a.pred][0], unit);
    }
    f
}

/// The inclusion of `small` into `big`, where `big` was built by adding parts after `small`'s.
pub(crate) fn prefix_map(small: &CSet, big: &CSet) -> Morphism {
    let s = small.schema();
    let components = s.obs().map(|o| small.parts(o).collect()).collect();
    let var_components = s.attrtypes().map(|t| (0..small.n_vars(t)).map(Value::Var).collect()).collect();
    Morphism::new(small, big, components, var_components).expect("the translation only adds parts after small's")
}

/// One rule: `I` = variables, markers, kept then deleted facts; `K` = `I` without the
/// deleted facts; `O` = `K` plus the added facts; one negative application condition per
/// pattern of its negative conditions.
fn build_rule(
    task: &NTask,
    layout: &Layout,
    schema: &Arc<Schema>,
    (p, blocks): (&Proto, &[BlockProto]),
    name: &str,
    gens: &[String],
) -> Rule {
    let mut k = CSet::new(schema.clone());
    let nac_atoms = p.nacs.iter().flat_map(|n| &n.atoms);
    let nullary = p.cond.pre.iter().chain(&p.add).chain(nac_atoms).any(|a| a.args.is_empty());
    let unit = match (nullary, layout.unit) {
        (true, Some(u)) => k.add_part(u),
        _ => UNDEF,
    };
    let mut elems: Vec<Vec<Part>> = Vec::new();
    for (v, var) in p.cond.vars.iter().enumerate() {
        let e = add_object(task, layout, &mut k, &var.types, None);
        let t = layout.main_type(task, &var.types).expect("variable types are kept");
        let ob = layout.type_ob[t].expect("kept");
        k.set_label(ob, e[t], Some(Arc::from(gens[v].as_str())));
        if let Some(c) = var.constant {
            let (mob, h, mt) = layout.marker[c].expect("constants of rules have markers");
            let m = k.add_part(mob);
            k.set_subpart(m, h, e[mt]);
        }
        elems.push(e);
    }
    let kept: Vec<&NAtom<usize>> = p.cond.pre.iter().filter(|a| !p.del.contains(a)).collect();
    let cost_fn = task.actions[p.action].cost_fn;
    let mut cost_var = None;
    for a in &kept {
        let f = add_fact(layout, &mut k, a, &elems, unit);
        if let (Some(attr), true) = (layout.value_attr[a.pred], cost_fn == Some(a.pred)) {
            cost_var = Some((schema.attr_codom(attr), k.attr(f, attr).clone()));
        }
    }
    let mut lhs = k.clone();
    for a in &p.del {
        add_fact(layout, &mut lhs, a, &elems, unit);
    }
    let mut rhs = k.clone();
    for a in &p.add {
        add_fact(layout, &mut rhs, a, &elems, unit);
    }
    let l = prefix_map(&k, &lhs);
    let r = prefix_map(&k, &rhs);
    let mut rule = Rule::new(name, lhs.clone(), k, rhs, l, r).expect("the translation builds natural, monic spans");
    rule.cost = p.cost;
    if let (Some(f), Some((t, Value::Var(v)))) = (cost_fn, cost_var) {
        // The action costs the value of its function's fact; `cost` is its lower bound.
        rule.cost_expr = Some(Expr::Var(t, v));
        rule.cost = task.functions.min_value(f);
    }
    set_injectivity(task, layout, p, &elems, &lhs, &mut rule);
    for nac in &p.nacs {
        let n = extend(task, layout, &lhs, &elems, nac, unit, None);
        let monic = match nac.injective.as_slice() {
            [] => ObSet::None,
            ts => ObSet::Some(ts.iter().map(|&t| layout.type_ob[t].expect("injective tables are kept")).collect()),
        };
        let map = prefix_map(&lhs, &n);
        rule.add_nac_with_monic(n, map, monic).expect("the inclusion is natural");
    }
    add_blocks(task, layout, blocks, &elems, unit, &mut rule);
    rule
}

/// Objects may coincide; facts may too, where the identification condition allows; each
/// inequality makes the match injective on the table its two variables share, except for
/// every other pair of that table's elements.
fn set_injectivity(task: &NTask, layout: &Layout, p: &Proto, elems: &[Vec<Part>], lhs: &CSet, rule: &mut Rule) {
    rule.monic = ObSet::None;
    let mut monic: Vec<ObId> = Vec::new();
    let mut forbidden: Vec<(ObId, Part, Part)> = Vec::new();
    let kept_types: Vec<bool> = layout.type_ob.iter().map(Option::is_some).collect();
    for &(a, b) in &p.cond.neq {
        let (va, vb) = (&p.cond.vars[a], &p.cond.vars[b]);
        let t = common_kept(task, &kept_types, &va.types, &vb.types).expect("a common table is kept");
        let ob = layout.type_ob[t].expect("kept");
        if !monic.contains(&ob) {
            monic.push(ob);
        }
        forbidden.push((ob, elems[a][t], elems[b][t]));
    }
    if monic.is_empty() {
        return;
    }
    for &ob in &monic {
        let n = lhs.n_parts(ob);
        for x in 0..n {
            for y in x + 1..n {
                if !forbidden.iter().any(|&(o, a, b)| o == ob && ((a, b) == (x, y) || (a, b) == (y, x))) {
                    rule.shared.push((ob, x, y));
                }
            }
        }
    }
    rule.monic = ObSet::Some(monic);
}

/// The goal pattern: each goal object's elements (those its atoms' legs need), pinned to its
/// name, each `exists` variable's elements, and the positive atoms; each pattern of a
/// negative condition a forbidden extension. `None`: a goal that never holds.
fn build_goal(task: &NTask, layout: &Layout, schema: &Arc<Schema>, goal: Option<&GoalProto>) -> Goal {
    let Some(gp) = goal else {
        // Every match of the (empty) goal extends to itself: the goal never holds.
        let g = CSet::new(schema.clone());
        let forbid = vec![Forbid { map: prefix_map(&g, &g), pattern: g.clone(), pins: Vec::new() }];
        return Goal { pattern: g, pins: Vec::new(), forbid, guards: Vec::new() };
    };
    let c = &gp.cond;
    let mut g = CSet::new(schema.clone());
    let forbid_atoms = gp.forbids.iter().flat_map(|n| &n.atoms);
    let nullary = c.pre.iter().chain(forbid_atoms).any(|a| a.args.is_empty());
    let unit = match (nullary, layout.unit) {
        (true, Some(u)) => g.add_part(u),
        _ => UNDEF,
    };
    let mut pins = Vec::new();
    let mut elems = Vec::new();
    for (v, var) in c.vars.iter().enumerate() {
        let label = var.constant.map(|o| task.objects[o].name.as_str());
        let e = add_object(task, layout, &mut g, &term_types(layout, var, v, &c.pre), label);
        if let Some(l) = label {
            pins.extend(pin_all(layout, &e, l));
        }
        elems.push(e);
    }
    for a in &c.pre {
        add_fact(layout, &mut g, a, &elems, unit);
    }
    let forbid = gp
        .forbids
        .iter()
        .map(|nac| {
            let mut fpins = pins.clone();
            let pattern = extend(task, layout, &g, &elems, nac, unit, Some(&mut fpins));
            Forbid { map: prefix_map(&g, &pattern), pattern, pins: fpins }
        })
        .collect();
    Goal { pattern: g, pins, forbid, guards: Vec::new() }
}

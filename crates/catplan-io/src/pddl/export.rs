//! Writing a catplan problem as a classical PDDL domain and problem.
//!
//! The classical reading of a C-set: a *relation object* (nothing points at it, it has no
//! attributes, and it is declared unique on its legs or rules add or delete its elements) is a
//! predicate whose facts are its elements; every other object type is a PDDL type whose
//! elements are objects. An is-a morphism `h : A -> B` (the only morphism from `A` to `B`,
//! injective, and no element of `B` reached by two is-a morphisms) makes `A` a subtype of `B`
//! and an `A` element and its image one object; every other morphism between object types,
//! and every attribute, is a static predicate. So the facts that paths imply (that `loaf` is
//! the `Thing` it `loaf_is`, what a slice is part of, a name) are written out as explicit
//! facts, and each pattern (a rule's precondition, a negative condition, the goal) becomes
//! parameters, one per object it matches, with the atoms its morphisms and relation elements
//! say. Rules may add and delete facts only: creating, deleting or merging objects, guards and
//! computed attributes have no classical reading and are refused.

use super::error::{PddlError, PddlErrorKind, PddlFile};
use super::names::{pddl_ident, Names};
use catplan_core::{AttrId, CSet, Expr, HomId, Morphism, ObId, ObSet, Part, Schema, Value};
use catplan_plan::Problem;
use std::collections::{BTreeMap, HashMap};
use std::fmt::Write;

fn refuse(msg: impl Into<String>) -> PddlError {
    PddlError::unplaced(PddlErrorKind::NotClassical, PddlFile::Domain, msg)
}

/// The classical reading of a schema.
struct Reading {
    relation: Vec<bool>,
    /// Per morphism: whether it is an is-a (subtype) arrow.
    isa: Vec<bool>,
    type_name: Vec<String>,
    /// Per object type: its parent type's name.
    parent: Vec<Option<ObId>>,
    pred_of_ob: Vec<String>,
    pred_of_hom: Vec<String>,
    pred_of_attr: Vec<String>,
    value_type: Vec<String>,
    /// Attribute values as PDDL objects, by type and value (sorted, so the output is stable).
    values: BTreeMap<(u32, String), String>,
    value_names: Names,
    requirements: Vec<&'static str>,
}

/// Writes a catplan problem as PDDL: returns the domain text and the problem text.
///
/// `domain_name` and `problem_name` name the two (made into PDDL names).
///
/// # Errors
/// [`PddlErrorKind::NotClassical`] naming the rule or item that has no classical reading: a
/// rule that creates, deletes or merges elements of an object type that is not a relation, a
/// rule with guards or computed attributes, attribute variables shared between parts of a
/// negative condition or the goal.
pub fn export(problem: &Problem, domain_name: &str, problem_name: &str) -> Result<(String, String), PddlError> {
    let s = problem.schema.clone();
    let r = read_schema(problem)?;
    // Objects of the initial state: classes of elements joined by is-a morphisms.
    let init = &problem.init;
    let classes = Classes::of(&s, &r, init);
    let mut obj_names = Names::case_insensitive();
    let mut obj_name: Vec<String> = Vec::new();
    for (ob, part) in &classes.bottom {
        let label = classes.label(init, *ob, *part);
        let base = match label {
            Some(l) => pddl_ident(&l),
            None => pddl_ident(&format!("{}{}", s.ob_name(*ob).to_lowercase(), part + 1)),
        };
        obj_name.push(obj_names.fresh(&base));
    }
    let mut r = r;
    r.value_names = obj_names.clone();
    // Actions.
    let mut actions = String::new();
    let mut action_names = Names::case_insensitive();
    let any_cost = problem.rules.iter().any(|x| x.cost != 1.0 || x.cost_expr.is_some());
    // Attributes that rule costs read become static PDDL functions.
    let mut cost_fns = CostFunctions::new(&s);
    for rule in &problem.rules {
        if !rule.guards.is_empty() || !rule.updates.is_empty() {
            return Err(refuse(format!(
                "rule `{}` has guards or computed attributes, which PDDL cannot say",
                rule.name
            )));
        }
        if !rule.r().is_monic() {
            return Err(refuse(format!("rule `{}` merges elements, which PDDL cannot say", rule.name)));
        }
        if !rule.blocks().is_empty() {
            return Err(refuse(format!(
                "rule `{}` has `forall` blocks, which the export does not write yet",
                rule.name
            )));
        }
        for o in s.obs().filter(|&o| !r.relation[o.idx()]) {
            let deletes = rule.lhs().parts(o).any(|x| !rule.is_kept(o, x));
            let creates = rule.rhs().n_parts(o) > rule.glue().n_parts(o);
            if deletes || creates {
                return Err(refuse(format!(
                    "rule `{}` {} elements of `{}`, which is not a relation: PDDL cannot create or delete objects",
                    rule.name,
                    if deletes { "deletes" } else { "creates" },
                    s.ob_name(o)
                )));
            }
        }
        if rule.cost.fract() != 0.0 {
            return Err(refuse(format!(
                "rule `{}` costs {}; PDDL action costs are whole numbers",
                rule.name, rule.cost
            )));
        }
        let name = action_names.fresh(&pddl_ident(&rule.name));
        let pat = Pattern::new(&s, &r, rule.lhs(), None);
        let params = pat.params.clone();
        let mut pre: Vec<String> = pat.atoms(&mut r, &s, rule.lhs(), None)?;
        // Injectivity where the rule asks for it.
        for o in s.obs().filter(|&o| rule.monic.contains(o)) {
            let parts: Vec<Part> = rule.lhs().parts(o).collect();
            for (i, &a) in parts.iter().enumerate() {
                for &b in &parts[i + 1..] {
                    let shared =
                        rule.shared.iter().any(|&(so, x, y)| so == o && ((x, y) == (a, b) || (x, y) == (b, a)));
                    if shared || r.relation[o.idx()] {
                        continue;
                    }
                    let (ca, cb) = (pat.class_of(o, a), pat.class_of(o, b));
                    if ca != cb {
                        pre.push(format!("(not (= {} {}))", pat.var(ca), pat.var(cb)));
                        r.requirements.push(":equality");
                    }
                }
            }
        }
        // Negative conditions.
        for nac in rule.nacs() {
            if let Some(cond) = negation(&s, &mut r, rule.lhs(), &pat, &nac.n, &nac.map, &nac.monic, &rule.name, None)?
            {
                pre.push(cond);
            }
        }
        // Effects: deleted and added facts.
        let mut eff: Vec<String> = Vec::new();
        for o in s.obs().filter(|&o| r.relation[o.idx()]) {
            for x in rule.lhs().parts(o).filter(|&x| !rule.is_kept(o, x)) {
                eff.push(format!("(not {})", pat.fact(&r, &s, rule.lhs(), o, x)));
            }
            let kept_r: Vec<Part> = rule.glue().parts(o).map(|k| rule.r().at(o, k)).collect();
            for y in rule.rhs().parts(o).filter(|y| !kept_r.contains(y)) {
                // Its legs point at R elements that are images of K elements.
                let args: Vec<String> = s
                    .homs_out(o)
                    .iter()
                    .map(|&h| {
                        let c = s.hom(h).codom;
                        let target = rule.rhs().subpart(y, h);
                        let k = rule
                            .glue()
                            .parts(c)
                            .find(|&k| rule.r().at(c, k) == target)
                            .expect("added facts point at kept parts");
                        pat.var(pat.class_of(c, rule.l().at(c, k))).to_string()
                    })
                    .collect();
                eff.push(atom(&r.pred_of_ob[o.idx()], &args));
            }
        }
        match &rule.cost_expr {
            Some(e) => {
                let (o, x, a) = cost_source(problem, rule, e)?;
                let f = cost_fns.name(&r, a);
                eff.push(format!("(increase (total-cost) ({f} {}))", pat.var(pat.class_of(o, x))));
            }
            None if any_cost => eff.push(format!("(increase (total-cost) {})", rule.cost as i64)),
            None => {}
        }
        let _ = writeln!(actions, "  (:action {name}");
        let plist: Vec<String> = params.iter().map(|(v, t)| format!("{v} - {t}")).collect();
        let _ = writeln!(actions, "    :parameters ({})", plist.join(" "));
        let _ = writeln!(actions, "    :precondition (and {})", pre.join(" "));
        let _ = writeln!(actions, "    :effect (and {}))", eff.join(" "));
        pat.done();
    }
    if any_cost {
        r.requirements.push(":action-costs");
    }
    // The goal.
    let goal = &problem.goal;
    let pin_name = |ob: ObId, part: Part, pins: &[catplan_plan::Pin]| -> Option<String> {
        let pin = pins.iter().find(|p| p.ob == ob && p.part == part)?;
        let y = init.parts(pin.ob).find(|&y| init.label(pin.ob, y) == Some(pin.label.as_str()))?;
        Some(obj_name[classes.class_of(pin.ob, y)].clone())
    };
    let gpat = Pattern::new(&s, &r, &goal.pattern, Some(&|o, x| pin_name(o, x, &goal.pins)));
    let mut gconds = gpat.atoms(&mut r, &s, &goal.pattern, None)?;
    // Goal matches are injective.
    for o in s.obs().filter(|&o| !r.relation[o.idx()]) {
        let parts: Vec<Part> = goal.pattern.parts(o).collect();
        for (i, &a) in parts.iter().enumerate() {
            for &b in &parts[i + 1..] {
                let (ca, cb) = (gpat.class_of(o, a), gpat.class_of(o, b));
                if ca != cb && !(gpat.is_const(ca) && gpat.is_const(cb)) {
                    gconds.push(format!("(not (= {} {}))", gpat.var(ca), gpat.var(cb)));
                    r.requirements.push(":equality");
                }
            }
        }
    }
    for f in &goal.forbid {
        let fpat = |o: ObId, x: Part| pin_name(o, x, &f.pins);
        if let Some(c) =
            negation(&s, &mut r, &goal.pattern, &gpat, &f.pattern, &f.map, &ObSet::All, "the goal", Some(&fpat))?
        {
            gconds.push(c);
        }
    }
    let free: Vec<String> = gpat.params.iter().map(|(v, t)| format!("{v} - {t}")).collect();
    let goal_text = if free.is_empty() {
        format!("(and {})", gconds.join(" "))
    } else {
        r.requirements.push(":existential-preconditions");
        format!("(exists ({}) (and {}))", free.join(" "), gconds.join(" "))
    };
    // The domain text.
    let mut dom = String::new();
    let dname = pddl_ident(domain_name);
    let _ = writeln!(dom, "; Exported by catplan: relation objects are predicates, other object types are types.");
    let _ = writeln!(dom, "(define (domain {dname})");
    let mut reqs = vec![":strips", ":typing"];
    for q in &r.requirements {
        if !reqs.contains(q) {
            reqs.push(q);
        }
    }
    let _ = writeln!(dom, "  (:requirements {})", reqs.join(" "));
    let mut types = Vec::new();
    for o in s.obs().filter(|&o| !r.relation[o.idx()]) {
        if r.type_name[o.idx()] == "object" {
            continue;
        }
        let parent = r.parent[o.idx()].map_or("object".to_string(), |p| r.type_name[p.idx()].clone());
        types.push(format!("{} - {parent}", r.type_name[o.idx()]));
    }
    for t in r.value_type.iter().filter(|t| !t.is_empty()) {
        if !types.iter().any(|x| x.starts_with(&format!("{t} "))) {
            types.push(format!("{t} - object"));
        }
    }
    let _ = writeln!(dom, "  (:types {})", types.join(" "));
    let consts: Vec<String> =
        r.values.iter().map(|((t, _), n)| format!("{n} - {}", r.value_type[*t as usize])).collect();
    let mut consts = consts;
    consts.sort();
    if !consts.is_empty() {
        let _ = writeln!(dom, "  (:constants {})", consts.join(" "));
    }
    let mut preds = Vec::new();
    for o in s.obs().filter(|&o| r.relation[o.idx()]) {
        let args: Vec<String> = s
            .homs_out(o)
            .iter()
            .enumerate()
            .map(|(k, &h)| format!("?x{} - {}", k + 1, r.type_name[s.hom(h).codom.idx()]))
            .collect();
        preds.push(format!("({}{}{})", r.pred_of_ob[o.idx()], if args.is_empty() { "" } else { " " }, args.join(" ")));
    }
    for h in s.homs().filter(|&h| !r.isa[h.idx()] && !r.relation[s.hom(h).dom.idx()]) {
        let hm = s.hom(h);
        preds.push(format!(
            "({} ?x - {} ?y - {})",
            r.pred_of_hom[h.idx()],
            r.type_name[hm.dom.idx()],
            r.type_name[hm.codom.idx()]
        ));
    }
    for a in s.attrs().filter(|&a| !r.relation[s.attr(a).dom.idx()]) {
        let at = s.attr(a);
        preds.push(format!(
            "({} ?x - {} ?v - {})",
            r.pred_of_attr[a.idx()],
            r.type_name[at.dom.idx()],
            r.value_type[at.codom.idx()]
        ));
    }
    let _ = writeln!(dom, "  (:predicates {})", preds.join(" "));
    if any_cost {
        let _ = writeln!(dom, "  (:functions (total-cost) - number{})", cost_fns.declarations(&s, &r));
    }
    dom.push_str(&actions);
    dom.push_str(")\n");
    // The problem text.
    let mut facts: Vec<String> = Vec::new();
    for o in s.obs() {
        if r.relation[o.idx()] {
            for x in init.parts(o) {
                let args: Vec<String> = s
                    .homs_out(o)
                    .iter()
                    .map(|&h| obj_name[classes.class_of(s.hom(h).codom, init.subpart(x, h))].clone())
                    .collect();
                facts.push(atom(&r.pred_of_ob[o.idx()], &args));
            }
            continue;
        }
        for &h in s.homs_out(o).iter().filter(|&&h| !r.isa[h.idx()]) {
            for x in init.parts(o) {
                let c = s.hom(h).codom;
                let args = [
                    obj_name[classes.class_of(o, x)].clone(),
                    obj_name[classes.class_of(c, init.subpart(x, h))].clone(),
                ];
                facts.push(atom(&r.pred_of_hom[h.idx()], &args));
            }
        }
        for &a in s.attrs_of(o) {
            for x in init.parts(o) {
                if let Some(v) = r.value(&s, a, init.attr(x, a)) {
                    facts.push(atom(&r.pred_of_attr[a.idx()], &[obj_name[classes.class_of(o, x)].clone(), v]));
                }
            }
        }
    }
    facts.sort();
    facts.dedup();
    facts.extend(cost_fns.values(&s, init, &|o, x| obj_name[classes.class_of(o, x)].clone())?);
    let mut objects: Vec<String> = classes
        .bottom
        .iter()
        .enumerate()
        .map(|(i, (ob, _))| format!("{} - {}", obj_name[i], r.type_name[ob.idx()]))
        .collect();
    for ((t, _), n) in &r.values {
        let decl = format!("{n} - {}", r.value_type[*t as usize]);
        if !consts.contains(&decl) {
            objects.push(decl);
        }
    }
    let mut prob = String::new();
    let _ = writeln!(prob, "(define (problem {}) (:domain {dname})", pddl_ident(problem_name));
    let _ = writeln!(prob, "  (:objects {})", objects.join(" "));
    let _ = writeln!(prob, "  (:init {}{})", facts.join(" "), if any_cost { " (= (total-cost) 0)" } else { "" });
    let _ = writeln!(prob, "  (:goal {goal_text})");
    if any_cost {
        let _ = writeln!(prob, "  (:metric minimize (total-cost))");
    }
    prob.push_str(")\n");
    Ok((dom, prob))
}

/// The attributes whose values rule costs are (`cost ?d`), as PDDL functions of their objects.
struct CostFunctions {
    /// Per attribute: its function's name, once a cost reads it.
    names: Vec<Option<String>>,
    used: Names,
}

impl CostFunctions {
    fn new(s: &Schema) -> CostFunctions {
        CostFunctions { names: vec![None; s.attrs().len()], used: Names::case_insensitive() }
    }

    /// The function of attribute `a`.
    fn name(&mut self, r: &Reading, a: AttrId) -> String {
        let used = &mut self.used;
        self.names[a.idx()]
            .get_or_insert_with(|| used.fresh(&pddl_ident(&format!("{}-cost", r.pred_of_attr[a.idx()]))))
            .clone()
    }

    /// ` (f ?x - type) ...` for the `(:functions ...)` list.
    fn declarations(&self, s: &Schema, r: &Reading) -> String {
        let decl = |(a, n): (usize, &Option<String>)| {
            let n = n.as_ref()?;
            let dom = s.attr(s.attrs().nth(a).expect("an attribute")).dom;
            Some(format!(" ({n} ?x - {}) - number", r.type_name[dom.idx()]))
        };
        self.names.iter().enumerate().filter_map(decl).collect()
    }

    /// `(= (f obj) v)` for every element of the initial state, by object name.
    fn values(&self, s: &Schema, init: &CSet, obj: &dyn Fn(ObId, Part) -> String) -> Result<Vec<String>, PddlError> {
        let mut out = Vec::new();
        for (a, n) in s.attrs().zip(&self.names).filter_map(|(a, n)| Some((a, n.as_ref()?))) {
            let o = s.attr(a).dom;
            for x in init.parts(o) {
                let v = match init.attr(x, a) {
                    Value::Int(i) if *i >= 0 => *i as f64,
                    Value::Float(f) if f.fract() == 0.0 && *f >= 0.0 => *f,
                    v => {
                        return Err(refuse(format!(
                            "`{}` of {} is {v}, which a rule's cost reads: PDDL action costs are whole numbers, zero or more",
                            s.attr(a).name,
                            obj(o, x)
                        )))
                    }
                };
                out.push(format!("(= ({n} {}) {})", obj(o, x), v as i64));
            }
        }
        Ok(out)
    }
}

/// The part of `L` and the attribute whose value a rule's cost is: only `cost ?d` has a
/// classical reading, and only where no rule changes that attribute.
fn cost_source(problem: &Problem, rule: &catplan_core::Rule, e: &Expr) -> Result<(ObId, Part, AttrId), PddlError> {
    let not_one = || {
        refuse(format!(
            "rule `{}` has a cost computed from its match; PDDL can say only a cost that is one attribute value (`cost ?d`) of an object",
            rule.name
        ))
    };
    let Expr::Var(t, i) = e else { return Err(not_one()) };
    let s = rule.lhs().schema();
    let (o, x, a) = s
        .attrs()
        .filter(|&a| s.attr_codom(a) == *t)
        .find_map(|a| {
            let o = s.attr(a).dom;
            rule.lhs().parts(o).find(|&x| *rule.lhs().attr(x, a) == Value::Var(*i)).map(|x| (o, x, a))
        })
        .ok_or_else(not_one)?;
    let changes = |r: &catplan_core::Rule| {
        r.updates.iter().any(|u| u.attr == a)
            || r.glue().parts(o).any(|k| {
                let (lv, rv) = (r.lhs().attr(r.l().at(o, k), a), r.rhs().attr(r.r().at(o, k), a));
                !rv.is_var() && lv != rv
            })
    };
    if let Some(r) = problem.rules.iter().find(|r| changes(r)) {
        return Err(refuse(format!(
            "rule `{}` costs `{}`, which rule `{}` changes: PDDL action costs read static functions",
            rule.name,
            s.attr(a).name,
            r.name
        )));
    }
    Ok((o, x, a))
}

fn atom(pred: &str, args: &[String]) -> String {
    if args.is_empty() {
        format!("({pred})")
    } else {
        format!("({pred} {})", args.join(" "))
    }
}

fn read_schema(problem: &Problem) -> Result<Reading, PddlError> {
    let s = &problem.schema;
    let changed = |o: ObId| {
        problem
            .rules
            .iter()
            .any(|r| r.lhs().parts(o).any(|x| !r.is_kept(o, x)) || r.rhs().n_parts(o) > r.glue().n_parts(o))
    };
    let relation: Vec<bool> = s
        .obs()
        .map(|o| {
            let unique = s.uniques().iter().any(|u| u.ob == o && s.homs_out(o).iter().all(|h| u.homs.contains(h)));
            s.homs_in(o).is_empty() && s.attrs_of(o).is_empty() && (unique || changed(o))
        })
        .collect();
    for o in s.obs().filter(|&o| relation[o.idx()]) {
        let unique = s.uniques().iter().any(|u| u.ob == o && s.homs_out(o).iter().all(|h| u.homs.contains(h)));
        if !unique {
            if let Some(r) = problem.rules.iter().find(|r| r.rhs().n_parts(o) > r.glue().n_parts(o)) {
                return Err(refuse(format!(
                    "rule `{}` adds `{}` elements, but `{}` is not declared unique on its legs: PDDL facts are a set (declare `unique {}(...)`)",
                    r.name,
                    s.ob_name(o),
                    s.ob_name(o),
                    s.ob_name(o)
                )));
            }
        }
        if let Some((a, b)) = problem.init.unique_violation(o, s.homs_out(o)) {
            return Err(refuse(format!(
                "the initial state has two `{}` with the same legs (#{} and #{}); PDDL facts are a set",
                s.ob_name(o),
                a + 1,
                b + 1
            )));
        }
    }
    // Is-a arrows.
    let init = &problem.init;
    let mut isa = vec![false; s.homs().len()];
    for o in s.obs().filter(|&o| !relation[o.idx()]) {
        let cands: Vec<HomId> = s
            .homs_out(o)
            .iter()
            .copied()
            .filter(|&h| {
                let c = s.hom(h).codom;
                !relation[c.idx()]
                    && c != o
                    && s.homs_out(o).iter().filter(|&&g| s.hom(g).codom == c).count() == 1
                    && init.parts(c).all(|y| init.incident(y, h).len() <= 1)
            })
            .collect();
        if cands.len() == 1 {
            isa[cands[0].idx()] = true;
        }
    }
    // No element reached by two is-a arrows, and no cycles of them.
    for c in s.obs() {
        let into: Vec<HomId> = s.homs_in(c).iter().copied().filter(|h| isa[h.idx()]).collect();
        if into.len() > 1
            && init.parts(c).any(|y| into.iter().filter(|&&h| !init.incident(y, h).is_empty()).count() > 1)
        {
            for h in into {
                isa[h.idx()] = false;
            }
        }
    }
    let mut parent: Vec<Option<ObId>> = vec![None; s.n_obs()];
    for h in s.homs().filter(|h| isa[h.idx()]) {
        parent[s.hom(h).dom.idx()] = Some(s.hom(h).codom);
    }
    for o in s.obs() {
        let mut seen = vec![o];
        let mut at = o;
        while let Some(p) = parent[at.idx()] {
            if seen.contains(&p) {
                for h in s.homs_out(at).iter().filter(|&&h| s.hom(h).codom == p) {
                    isa[h.idx()] = false;
                }
                parent[at.idx()] = None;
                break;
            }
            seen.push(p);
            at = p;
        }
    }
    // Names.
    let mut types = Names::case_insensitive();
    let mut type_name = vec![String::new(); s.n_obs()];
    for o in s.obs().filter(|&o| !relation[o.idx()]) {
        let n = s.ob_name(o).to_lowercase();
        type_name[o.idx()] =
            if n == "object" && parent[o.idx()].is_none() { "object".into() } else { types.fresh(&pddl_ident(&n)) };
    }
    let value_type: Vec<String> =
        s.attrtypes().map(|t| types.fresh(&pddl_ident(&s.attrtype(t).name.to_lowercase()))).collect();
    let mut preds = Names::case_insensitive();
    let pred_of_ob = s
        .obs()
        .map(|o| if relation[o.idx()] { preds.fresh(&pddl_ident(s.ob_name(o))) } else { String::new() })
        .collect();
    let pred_of_hom =
        s.homs().map(|h| if isa[h.idx()] { String::new() } else { preds.fresh(&pddl_ident(&s.hom(h).name)) }).collect();
    let pred_of_attr = s.attrs().map(|a| preds.fresh(&pddl_ident(&s.attr(a).name))).collect();
    Ok(Reading {
        relation,
        isa,
        type_name,
        parent,
        pred_of_ob,
        pred_of_hom,
        pred_of_attr,
        value_type,
        values: BTreeMap::new(),
        value_names: Names::case_insensitive(),
        requirements: Vec::new(),
    })
}

impl Reading {
    /// The object naming a constant attribute value (made on first use); `None` for variables.
    fn value(&mut self, s: &Schema, a: AttrId, v: &Value) -> Option<String> {
        if v.is_var() {
            return None;
        }
        let t = s.attr_codom(a);
        let text = v.to_string().trim_matches('"').to_string();
        let key = (t.0, text.clone());
        if let Some(n) = self.values.get(&key) {
            return Some(n.clone());
        }
        let n = self.value_names.fresh(&pddl_ident(&format!("v_{text}")));
        self.values.insert(key, n.clone());
        Some(n)
    }
}

/// Elements of a C-set joined into objects along is-a morphisms.
struct Classes {
    /// Per object type, per part: its class.
    of: Vec<Vec<usize>>,
    /// Per class: its most specific element.
    bottom: Vec<(ObId, Part)>,
}

impl Classes {
    fn of(s: &Schema, r: &Reading, x: &CSet) -> Classes {
        let mut of: Vec<Vec<usize>> = s.obs().map(|o| vec![usize::MAX; x.n_parts(o) as usize]).collect();
        let mut bottom = Vec::new();
        for o in s.obs().filter(|&o| !r.relation[o.idx()]) {
            for p in x.parts(o) {
                let is_bottom = !s.homs_in(o).iter().any(|&h| r.isa[h.idx()] && !x.incident(p, h).is_empty());
                if !is_bottom {
                    continue;
                }
                let c = bottom.len();
                bottom.push((o, p));
                let (mut at, mut q) = (o, p);
                loop {
                    of[at.idx()][q as usize] = c;
                    match s.homs_out(at).iter().find(|&&h| r.isa[h.idx()]) {
                        Some(&h) => {
                            q = x.subpart(q, h);
                            at = s.hom(h).codom;
                        }
                        None => break,
                    }
                }
            }
        }
        Classes { of, bottom }
    }
    fn class_of(&self, ob: ObId, part: Part) -> usize {
        self.of[ob.idx()][part as usize]
    }
    /// A label of the class's elements, the most specific first.
    fn label(&self, x: &CSet, ob: ObId, part: Part) -> Option<String> {
        let c = self.class_of(ob, part);
        let s = x.schema();
        s.obs()
            .flat_map(|o| x.parts(o).map(move |p| (o, p)))
            .filter(|&(o, p)| self.of[o.idx()].get(p as usize) == Some(&c))
            .find_map(|(o, p)| x.label(o, p).map(str::to_string))
    }
}

/// A pattern's objects as PDDL terms: parameters (`?name - type`) or, pinned, object names.
struct Pattern {
    classes: Classes,
    terms: Vec<String>,
    constant: Vec<bool>,
    params: Vec<(String, String)>,
    names: Names,
}

impl Pattern {
    fn new(s: &Schema, r: &Reading, x: &CSet, pinned: Option<&dyn Fn(ObId, Part) -> Option<String>>) -> Pattern {
        let classes = Classes::of(s, r, x);
        let mut names = Names::case_insensitive();
        let mut terms = Vec::new();
        let mut constant = Vec::new();
        let mut params = Vec::new();
        for (c, &(ob, part)) in classes.bottom.iter().enumerate() {
            let pin = pinned.and_then(|f| {
                s.obs()
                    .flat_map(|o| x.parts(o).map(move |p| (o, p)))
                    .filter(|&(o, p)| classes.of[o.idx()].get(p as usize) == Some(&c))
                    .find_map(|(o, p)| f(o, p))
            });
            match pin {
                Some(n) => {
                    terms.push(n);
                    constant.push(true);
                }
                None => {
                    let base = classes
                        .label(x, ob, part)
                        .unwrap_or_else(|| format!("{}{}", s.ob_name(ob).to_lowercase(), part + 1));
                    let v = format!("?{}", names.fresh(&pddl_ident(&base)));
                    params.push((v.clone(), r.type_name[ob.idx()].clone()));
                    terms.push(v);
                    constant.push(false);
                }
            }
        }
        Pattern { classes, terms, constant, params, names }
    }
    fn class_of(&self, ob: ObId, part: Part) -> usize {
        self.classes.class_of(ob, part)
    }
    fn var(&self, c: usize) -> &str {
        &self.terms[c]
    }
    fn is_const(&self, c: usize) -> bool {
        self.constant[c]
    }
    fn done(self) {}

    /// The atom of relation element `x` of `ob`.
    fn fact(&self, r: &Reading, s: &Schema, p: &CSet, ob: ObId, x: Part) -> String {
        let args: Vec<String> = s
            .homs_out(ob)
            .iter()
            .map(|&h| self.terms[self.class_of(s.hom(h).codom, p.subpart(x, h))].clone())
            .collect();
        atom(&r.pred_of_ob[ob.idx()], &args)
    }

    /// The atoms a pattern says: its relation elements, its other morphisms between objects,
    /// its constant attributes (and its shared attribute variables, as parameters). With
    /// `only`, just the parts it marks (the new parts of an extension).
    fn atoms(
        &self,
        r: &mut Reading,
        s: &Schema,
        p: &CSet,
        only: Option<&dyn Fn(ObId, Part) -> bool>,
    ) -> Result<Vec<String>, PddlError> {
        let keep = |o: ObId, x: Part| only.is_none_or(|f| f(o, x));
        let mut out = Vec::new();
        let mut var_uses: HashMap<(u32, u32), Vec<(AttrId, usize)>> = HashMap::new();
        for o in s.obs() {
            if r.relation[o.idx()] {
                for x in p.parts(o).filter(|&x| keep(o, x)) {
                    out.push(self.fact(r, s, p, o, x));
                }
                continue;
            }
            for &h in s.homs_out(o).iter().filter(|&&h| !r.isa[h.idx()]) {
                for x in p.parts(o).filter(|&x| keep(o, x)) {
                    let c = s.hom(h).codom;
                    let args = [
                        self.terms[self.class_of(o, x)].clone(),
                        self.terms[self.class_of(c, p.subpart(x, h))].clone(),
                    ];
                    out.push(atom(&r.pred_of_hom[h.idx()], &args));
                }
            }
            for &a in s.attrs_of(o) {
                for x in p.parts(o).filter(|&x| keep(o, x)) {
                    match p.attr(x, a) {
                        Value::Var(i) => {
                            var_uses.entry((s.attr_codom(a).0, *i)).or_default().push((a, self.class_of(o, x)))
                        }
                        v => {
                            let n = r.value(s, a, v).expect("a constant");
                            out.push(atom(&r.pred_of_attr[a.idx()], &[self.terms[self.class_of(o, x)].clone(), n]));
                        }
                    }
                }
            }
        }
        if var_uses.values().any(|u| u.len() > 1) {
            return Err(refuse(
                "an attribute variable shared between parts of a pattern has no classical reading here",
            ));
        }
        Ok(out)
    }
}

/// `(not ...)` of an extension `map : P -> N` of a pattern whose objects `pat` names (`pinned`
/// names the objects pins fix); `None` when the extension can never exist (it would need two
/// of its objects to be distinct and the same), so that the condition always holds.
#[allow(clippy::too_many_arguments)]
fn negation(
    s: &Schema,
    r: &mut Reading,
    p: &CSet,
    pat: &Pattern,
    n: &CSet,
    map: &Morphism,
    monic: &ObSet,
    what: &str,
    pinned: Option<&dyn Fn(ObId, Part) -> Option<String>>,
) -> Result<Option<String>, PddlError> {
    let ncl = Classes::of(s, r, n);
    // N's classes that P's classes land on, and the new ones.
    let mut term: Vec<Option<String>> = vec![None; ncl.bottom.len()];
    let mut eqs = Vec::new();
    for o in s.obs().filter(|&o| !r.relation[o.idx()]) {
        for x in p.parts(o) {
            let nc = ncl.class_of(o, map.at(o, x));
            let t = pat.var(pat.class_of(o, x)).to_string();
            match &term[nc] {
                None => term[nc] = Some(t),
                Some(u) if *u != t => eqs.push(format!("(= {u} {t})")),
                Some(_) => {}
            }
        }
    }
    let mut names = pat.names.clone();
    let mut vars = Vec::new();
    for (c, &(ob, part)) in ncl.bottom.iter().enumerate() {
        if term[c].is_none() {
            let pin = pinned.and_then(|f| {
                s.obs()
                    .flat_map(|o| n.parts(o).map(move |q| (o, q)))
                    .filter(|&(o, q)| ncl.of[o.idx()].get(q as usize) == Some(&c))
                    .find_map(|(o, q)| f(o, q))
            });
            if let Some(name) = pin {
                term[c] = Some(name);
                continue;
            }
            let base =
                ncl.label(n, ob, part).unwrap_or_else(|| format!("{}{}", s.ob_name(ob).to_lowercase(), part + 1));
            let v = format!("?{}", names.fresh(&pddl_ident(&base)));
            vars.push(format!("{v} - {}", r.type_name[ob.idx()]));
            term[c] = Some(v);
        }
    }
    let npat = Pattern {
        classes: ncl,
        terms: term.into_iter().map(|t| t.expect("named")).collect(),
        constant: Vec::new(),
        params: Vec::new(),
        names,
    };
    let image: Vec<Vec<bool>> = s
        .obs()
        .map(|o| {
            let mut v = vec![false; n.n_parts(o) as usize];
            for x in p.parts(o) {
                v[map.at(o, x) as usize] = true;
            }
            v
        })
        .collect();
    let new = |o: ObId, x: Part| !image[o.idx()][x as usize];
    let mut conds = npat.atoms(r, s, n, Some(&new)).map_err(|e| refuse(format!("{what}: {}", e.message)))?;
    conds.extend(eqs);
    // New objects are distinct from the matched ones and each other where injective.
    for o in s.obs().filter(|&o| !r.relation[o.idx()] && monic.contains(o)) {
        let parts: Vec<Part> = n.parts(o).collect();
        for (i, &a) in parts.iter().enumerate() {
            for &b in &parts[i + 1..] {
                if !new(o, a) && !new(o, b) {
                    continue;
                }
                let (ca, cb) = (npat.class_of(o, a), npat.class_of(o, b));
                let (ta, tb) = (npat.var(ca), npat.var(cb));
                if ca != cb && ta == tb {
                    return Ok(None); // two distinct objects pinned to one: never
                }
                if ta != tb {
                    conds.push(format!("(not (= {ta} {tb}))"));
                }
            }
        }
    }
    if conds.iter().any(|c| c.contains("(= ")) {
        r.requirements.push(":equality");
    }
    r.requirements.push(":negative-preconditions");
    Ok(Some(match (vars.is_empty(), conds.len()) {
        (true, 1) => format!("(not {})", conds[0]),
        (true, _) => {
            r.requirements.push(":disjunctive-preconditions");
            format!("(not (and {}))", conds.join(" "))
        }
        (false, _) => {
            r.requirements.push(":existential-preconditions");
            format!("(not (exists ({}) (and {})))", vars.join(" "), conds.join(" "))
        }
    }))
}

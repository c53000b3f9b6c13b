//! Writing a translated PDDL task as a `.cat` file: the schema, the initial instance, one
//! rule per translated rule and the problem, so that `catplan import` gives a file that
//! `catplan check` and `catplan plan` read back to the same task.
//!
//! A `forbid` block's own generators are new objects, distinct from the match and from each
//! other; the translation's negative conditions forbid every binding of their variables. So
//! each negative condition is written as one block per way its variables may be the same
//! objects as others (each a rule or goal variable, or an earlier variable of the block).
//!
//! Three things the language says differently from the translation, noted in the file where
//! they arise:
//! - a `forbid` block matches injectively, the rule's variables and facts included, while the
//!   translation's negative conditions are matched freely: where two variables of a rule are
//!   one object, or a negative atom is one of the rule's precondition facts, the file checks
//!   less than the import;
//! - a goal variable cannot be pinned inside a `forbid` block, so where a goal variable may
//!   be an object that only a negative goal condition names, that case is left out; nor can a
//!   block say that its elements differ from an object it names in no fact;
//! - `nonmonic x, y` names generators, so an inequality between variables whose shared table
//!   also holds elements implied by other variables cannot be said exactly.
//!
//! The problem says `named` when the translation identifies states by the names of all objects
//! ([`super::LoadOptions::identify_objects`], the default), so the file's search stores the
//! same states as the PDDL's.

use super::blocks::BlockProto;
use super::lower::{free_nac, identifications, nac_of, Compat, Cond, Nac, Var};
use super::names::{cat_ident, Names};
use super::normalize::NAtom;
use super::translate::{isa_path, RuleInfo};
use super::variants::{Proto, MAX_VARIANTS};
use super::PddlTask;
use catplan_core::{HomId, ObSet};
use std::fmt::Write;

/// How the `.cat` text names one object or variable: its generators (one per most specific
/// type, the first carrying the name) and their types.
#[derive(Clone)]
struct Gens {
    /// `(generator, type)` per most specific type.
    bottoms: Vec<(String, usize)>,
}

impl Gens {
    /// Whether it has an element of type `t`.
    fn reaches(&self, w: &Writer<'_>, t: usize) -> bool {
        self.bottoms.iter().any(|(_, b)| isa_path(&w.t.task, &w.t.layout.isa, *b, t).is_some())
    }

    /// The path to the element of type `t`.
    fn path(&self, w: &Writer<'_>, t: usize) -> String {
        for (g, b) in &self.bottoms {
            if let Some(homs) = isa_path(&w.t.task, &w.t.layout.isa, *b, t) {
                return w.path(g, &homs);
            }
        }
        self.bottoms[0].0.clone()
    }
}

struct Writer<'a> {
    t: &'a PddlTask,
    compat: Compat,
    /// Whether the goal is being written (its facts are named `g`, `g_2`, ...).
    in_goal: bool,
    /// Levels of indentation added to every line (1 inside the schema).
    indent: usize,
    out: String,
}

/// Returns the `.cat` text of a translated task.
pub(crate) fn write(t: &PddlTask) -> String {
    let mut w = Writer { t, compat: Compat::new(&t.task), in_goal: false, indent: 0, out: String::new() };
    w.all();
    w.out
}

impl<'a> Writer<'a> {
    fn hom(&self, h: HomId) -> &str {
        &self.t.problem.schema.hom(h).name
    }

    fn path(&self, start: &str, homs: &[HomId]) -> String {
        let mut s = start.to_string();
        for &h in homs {
            s.push('.');
            s.push_str(self.hom(h));
        }
        s
    }

    fn line(&mut self, indent: usize, text: &str) {
        for _ in 0..indent + self.indent {
            self.out.push_str("  ");
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    fn all(&mut self) {
        let task = &self.t.task;
        let schema = self.t.problem.schema.clone();
        let mut items = Names::new();
        for o in schema.obs() {
            items.reserve(schema.ob_name(o));
        }
        for r in &self.t.rules {
            items.reserve(&r.name);
        }
        let sname = items.fresh(&cat_ident(&task.domain_name));
        let iname = items.fresh("initial");
        let pname = items.fresh(&cat_ident(&task.problem_name));
        let _ = writeln!(
            self.out,
            "# Imported from PDDL: domain `{}`, problem `{}` (see catplan-io's PDDL.md).\n# Types are object types with is-a morphisms to their parents; each predicate is a\n# relation object, unique on its legs, whose elements are its facts.\n",
            task.domain_name, task.problem_name
        );
        // The schema.
        self.line(0, &format!("schema {sname} {{"));
        let obs: Vec<&str> = schema.obs().map(|o| schema.ob_name(o)).collect();
        for chunk in obs.chunks(8) {
            self.line(1, &format!("ob {}", chunk.join(", ")));
        }
        for h in schema.homs() {
            let hom = schema.hom(h);
            let line = format!("hom {} : {} -> {}", hom.name, schema.ob_name(hom.dom), schema.ob_name(hom.codom));
            self.line(1, &line);
        }
        for t in schema.attrtypes() {
            let ty = schema.attrtype(t);
            self.line(1, &format!("attrtype {} = {}", ty.name, ty.ty));
        }
        for a in schema.attrs() {
            let attr = schema.attr(a);
            let line =
                format!("attr {} : {} -> {}", attr.name, schema.ob_name(attr.dom), schema.attrtype(attr.codom).name);
            self.line(1, &line);
        }
        for (i, e) in schema.equations().iter().enumerate() {
            let show = |p: &catplan_core::Path| {
                p.homs.iter().map(|&h| schema.hom(h).name.as_str()).collect::<Vec<_>>().join(".")
            };
            let line = format!("eq diamond{}: {} = {}", i + 1, show(&e.lhs), show(&e.rhs));
            self.line(1, &line);
        }
        for u in schema.uniques() {
            let legs: Vec<&str> = u.homs.iter().map(|&h| schema.hom(h).name.as_str()).collect();
            self.line(1, &format!("unique {}({})", schema.ob_name(u.ob), legs.join(", ")));
        }
        self.indent = 1;
        for r in &self.t.axioms {
            self.derivation(&sname, r);
        }
        self.indent = 0;
        self.line(0, "}");
        self.out.push('\n');
        // The initial instance.
        let mut names = Names::new();
        let objs: Vec<Option<Gens>> = (0..task.objects.len())
            .map(|o| {
                let bottoms = self.t.layout.bottoms(task, &task.objects[o].types);
                if bottoms.is_empty() {
                    return None;
                }
                let base = names.fresh(&cat_ident(&task.objects[o].name));
                let bottoms = bottoms
                    .iter()
                    .enumerate()
                    .map(|(k, &b)| (if k == 0 { base.clone() } else { names.fresh(&format!("{base}__{}", k + 1)) }, b))
                    .collect();
                Some(Gens { bottoms })
            })
            .collect();
        let unit = self.t.layout.unit.map(|_| names.fresh("unit"));
        self.line(0, &format!("instance {iname} : {sname} {{"));
        // Objects, grouped by the type of their main element.
        for &t in &self.t.layout.kept_order {
            let group: Vec<&str> = objs
                .iter()
                .filter_map(|g| g.as_ref())
                .filter(|g| g.bottoms[0].1 == t)
                .map(|g| g.bottoms[0].0.as_str())
                .collect();
            let ob = schema.ob_name(self.t.layout.type_ob[t].expect("kept")).to_string();
            for chunk in group.chunks(8) {
                self.line(1, &format!("{} : {ob}", chunk.join(", ")));
            }
        }
        for g in objs.iter().flatten() {
            self.extra_bottoms(1, g);
        }
        if let (Some(u), Some(uob)) = (&unit, self.t.layout.unit) {
            self.line(1, &format!("{u} : {}", schema.ob_name(uob)));
        }
        for (o, g) in objs.iter().enumerate() {
            if let (Some((mob, h, mt)), Some(g)) = (self.t.layout.marker[o], g) {
                let m = names.fresh(&format!("is_{}", g.bottoms[0].0));
                let line = format!("{m} : {} {{ {} = {} }}", schema.ob_name(mob), self.hom(h), g.path(self, mt));
                self.line(1, &line);
            }
        }
        let mut fact_names = names.clone();
        for a in &task.init {
            if self.t.layout.pred_ob[a.pred].is_none() {
                continue;
            }
            let args: Vec<&Gens> =
                a.args.iter().map(|&o| objs[o].as_ref().expect("facts' objects have elements")).collect();
            let f = fact_names.fresh("f");
            let mut line = self.fact(&f, a.pred, &args, unit.as_deref());
            if let Some(attr) = self.t.layout.value_attr[a.pred] {
                let v = task.functions.values.get(a).copied().unwrap_or(0.0);
                let v = if task.functions.integral() { format!("{}", v as i64) } else { format!("{v:?}") };
                line = with_field(&line, &format!("{} = {v}", schema.attr(attr).name));
            }
            self.line(1, &line);
        }
        self.line(0, "}");
        // The rules.
        for r in &self.t.rules {
            self.out.push('\n');
            self.rule(&sname, r);
        }
        // The problem.
        self.out.push('\n');
        let named = self.t.problem.named_elements;
        if !named {
            self.line(0, "# States are identified up to renamings of the objects the goal does not name.");
        }
        self.line(0, &format!("problem {pname} : {sname} {{"));
        self.line(1, &format!("init {iname}"));
        let rules: Vec<&str> = self.t.rules.iter().map(|r| r.name.as_str()).collect();
        self.line(1, &format!("rules {}", rules.join(", ")));
        if named {
            self.line(1, "named  # states are told apart by the objects' names, as in PDDL");
        }
        self.in_goal = true;
        self.goal(&objs, unit.as_deref());
        self.line(0, "}");
    }

    /// The goal block and a `forbid` block per forbidden extension; `objs` are the objects'
    /// generators in the instance.
    fn goal(&mut self, objs: &[Option<Gens>], unit: Option<&str>) {
        let label_gens = |o: usize| -> Gens {
            let g = objs[o].as_ref().expect("goal objects have elements");
            Gens { bottoms: g.bottoms.iter().map(|(n, t)| (format!("@{n}"), *t)).collect() }
        };
        let unit_label = unit.map(|u| format!("@{u}"));
        let mut names = Names::new();
        let Some(gp) = &self.t.goal else {
            self.line(1, "goal {");
            self.line(1, "}");
            self.line(1, "# The goal can never hold (it asks for two different objects to be one, or for a fact and its negation).");
            self.line(1, "forbid {");
            self.line(1, "}");
            return;
        };
        let c = &gp.cond;
        let vars: Vec<Gens> = c
            .vars
            .iter()
            .map(|v| match v.constant {
                Some(o) => label_gens(o),
                None => self.new_gens(v, &mut names),
            })
            .collect();
        self.line(1, "goal {");
        for (v, g) in c.vars.iter().zip(&vars) {
            if v.constant.is_none() {
                self.declare(2, g);
            }
        }
        let pre: Vec<&NAtom<usize>> = c.pre.iter().collect();
        for l in self.facts(&pre, &vars, &mut names, unit_label.as_deref()) {
            self.line(2, &l);
        }
        self.line(1, "}");
        for nac in &gp.forbids {
            let pinned = nac.own.iter().zip(&nac.same).find(|(o, s)| o.constant.is_some() && s.is_some());
            if let Some((o, _)) = pinned {
                let line = format!("# note: the import also forbids this where a goal variable is `{}`, which a `forbid` block cannot say", o.name);
                self.line(1, &line);
                continue;
            }
            let n = c.vars.len();
            let unsaid = nac
                .own
                .iter()
                .enumerate()
                .find(|&(k, o)| o.constant.is_some() && !nac.atoms.iter().any(|a| a.args.contains(&(n + k))));
            if let Some((_, o)) = unsaid {
                let line =
                    format!("# note: this block cannot say that its elements differ from the object `{}`", o.name);
                self.line(1, &line);
            }
            self.forbid(nac, &vars, &mut names, unit_label.as_deref(), &label_gens);
        }
    }

    /// Fresh generators for a variable of a rule or the goal, one per most specific type.
    fn new_gens(&self, v: &Var, names: &mut Names) -> Gens {
        let base = names.fresh(&cat_ident(&v.name));
        self.gens_named(&v.types, base, names)
    }

    /// Generators for something of the given types, the first named `base`, the others fresh.
    fn gens_named(&self, types: &[usize], base: String, names: &mut Names) -> Gens {
        let bottoms = self.t.layout.bottoms(&self.t.task, types);
        let bottoms = bottoms
            .iter()
            .enumerate()
            .map(|(k, &b)| (if k == 0 { base.clone() } else { names.fresh(&format!("{base}__{}", k + 1)) }, b))
            .collect();
        Gens { bottoms }
    }

    /// The generators of the own term `k` of `nac`, a free variable: new ones, or, the same
    /// object as an earlier term, that term's and a new one for each most specific type of its
    /// own that they lack; `all` holds the generators of the terms before it.
    fn own_gens(&self, nac: &Nac, k: usize, v: &Var, all: &[Gens], names: &mut Names) -> Gens {
        let Some(t) = nac.same[k] else { return self.new_gens(v, names) };
        let task = &self.t.task;
        let target = &all[t];
        let mut bottoms = target.bottoms.clone();
        for b in self.t.layout.bottoms(task, &v.types) {
            if !target.bottoms.iter().any(|&(_, tb)| task.is_subtype(tb, b)) {
                bottoms.push((names.fresh(&format!("{}__{}", cat_ident(&v.name), bottoms.len() + 1)), b));
            }
        }
        Gens { bottoms }
    }

    /// Declares a term's generators and ties them together.
    fn declare(&mut self, indent: usize, g: &Gens) {
        let (name, b) = &g.bottoms[0];
        let ob = self.t.problem.schema.ob_name(self.t.layout.type_ob[*b].expect("kept")).to_string();
        self.line(indent, &format!("{name} : {ob}"));
        self.extra_bottoms(indent, g);
    }

    /// `name : pred { leg = path, ... }` for each atom, with fresh names (`f`, `f_2`, ...; in
    /// the goal, `g`, `g_2`, ...).
    fn facts(&self, list: &[&NAtom<usize>], terms: &[Gens], names: &mut Names, unit: Option<&str>) -> Vec<String> {
        let base = if self.in_goal { "g" } else { "f" };
        list.iter()
            .map(|a| {
                let args: Vec<&Gens> = a.args.iter().map(|&v| &terms[v]).collect();
                let f = names.fresh(base);
                self.fact(&f, a.pred, &args, unit)
            })
            .collect()
    }

    /// A `forbid` block for `nac` over the terms `outer` (it declares the own terms it makes
    /// new); `constant` gives the generators of an object, for the goal's own objects.
    fn forbid(
        &mut self,
        nac: &Nac,
        outer: &[Gens],
        names: &mut Names,
        unit: Option<&str>,
        constant: &dyn Fn(usize) -> Gens,
    ) {
        let mut all: Vec<Gens> = outer.to_vec();
        let mut declared = Vec::new();
        for (k, v) in nac.own.iter().enumerate() {
            let g = match v.constant {
                Some(o) => constant(o),
                None => self.own_gens(nac, k, v, &all, names),
            };
            let known = nac.same[k].map_or(0, |t| all[t].bottoms.len());
            if v.constant.is_none() {
                declared.push((known, g.clone()));
            }
            all.push(g);
        }
        self.line(1, "forbid {");
        for (known, g) in &declared {
            if *known == 0 {
                self.declare(2, g);
            } else {
                self.tie(2, &g.bottoms[0], &g.bottoms[*known..]);
            }
        }
        let atoms: Vec<&NAtom<usize>> = nac.atoms.iter().collect();
        for l in self.facts(&atoms, &all, names, unit) {
            self.line(2, &l);
        }
        self.line(1, "}");
    }

    /// Declares an object's other most specific elements and ties them to the main one.
    fn extra_bottoms(&mut self, indent: usize, g: &Gens) {
        self.tie(indent, &g.bottoms[0], &g.bottoms[1..]);
    }

    /// Declares the elements `extra` and ties each to `main` along the is-a morphisms, where
    /// their types meet.
    fn tie(&mut self, indent: usize, main: &(String, usize), extra: &[(String, usize)]) {
        let task = &self.t.task;
        for (name, b) in extra {
            let ob = self.t.problem.schema.ob_name(self.t.layout.type_ob[*b].expect("kept")).to_string();
            self.line(indent, &format!("{name} : {ob}"));
            let common: Vec<usize> = self
                .t
                .layout
                .kept_order
                .iter()
                .copied()
                .filter(|&u| task.is_subtype(*b, u) && task.is_subtype(main.1, u))
                .collect();
            for &u in common.iter().filter(|&&u| !common.iter().any(|&v| v != u && task.is_subtype(v, u))) {
                let (Some(p1), Some(p2)) =
                    (isa_path(task, &self.t.layout.isa, *b, u), isa_path(task, &self.t.layout.isa, main.1, u))
                else {
                    continue;
                };
                let line = format!("{} = {}", self.path(name, &p1), self.path(&main.0, &p2));
                self.line(indent, &line);
            }
        }
    }

    /// `name : pred { leg = path, ... }`.
    fn fact(&self, name: &str, pred: usize, args: &[&Gens], unit: Option<&str>) -> String {
        let layout = &self.t.layout;
        let ob = self.t.problem.schema.ob_name(layout.pred_ob[pred].expect("used"));
        let fields: Vec<String> = if args.is_empty() {
            vec![format!("{} = {}", self.hom(layout.legs[pred][0]), unit.unwrap_or("unit"))]
        } else {
            args.iter()
                .enumerate()
                .map(|(k, g)| {
                    format!("{} = {}", self.hom(layout.legs[pred][k]), g.path(self, layout.leg_type[pred][k]))
                })
                .collect()
        };
        format!("{name} : {ob} {{ {} }}", fields.join(", "))
    }

    fn rule(&mut self, sname: &str, r: &RuleInfo) {
        let p = &r.proto;
        let action = &self.t.task.actions[p.action];
        let params: Vec<&str> = p.param_vars.iter().map(|&v| r.gens[v].as_str()).collect();
        self.line(0, &format!("# PDDL action `{}` ({})", action.name, params.join(", ")));
        self.line(0, &format!("rule {} : {sname} {{", r.name));
        self.rule_body(r);
        let cost = if p.cost.fract() == 0.0 { format!("{}", p.cost as i64) } else { format!("{}", p.cost) };
        match action.cost_fn {
            Some(_) => self.line(1, &format!("cost ?{COST_VAR}")),
            None => self.line(1, &format!("cost {cost}")),
        }
        self.line(0, "}");
    }

    /// A derived predicate's rule as a `derived` declaration of the schema (the one fact it
    /// adds is of the predicate's relation).
    fn derivation(&mut self, _sname: &str, r: &RuleInfo) {
        let p = &r.proto;
        let action = &self.t.task.actions[p.action];
        let params: Vec<&str> = p.param_vars.iter().map(|&v| r.gens[v].as_str()).collect();
        let ob = p.add.first().and_then(|a| self.t.layout.pred_ob[a.pred]).expect("a derivation adds its fact");
        self.line(0, &format!("# PDDL derived predicate `{}` ({})", action.name, params.join(", ")));
        self.line(0, &format!("derived {} {{", self.t.problem.schema.ob_name(ob)));
        self.rule_body(r);
        self.line(0, "}");
    }

    /// A rule's clauses but its cost.
    fn rule_body(&mut self, r: &RuleInfo) {
        let schema = self.t.problem.schema.clone();
        let p = &r.proto;
        let mut names = Names::new();
        for g in &r.gens {
            names.reserve(g);
        }
        for o in schema.obs() {
            names.reserve(schema.ob_name(o));
        }
        let vars: Vec<Gens> = p
            .cond
            .vars
            .iter()
            .zip(&r.gens)
            .map(|(var, g)| self.gens_named(&var.types, g.clone(), &mut names))
            .collect();
        let neg_atoms = p.cond.neg.iter().flat_map(|g| &g.atoms);
        let nullary = p.cond.pre.iter().chain(&p.add).chain(neg_atoms).any(|a| a.args.is_empty());
        let unit = nullary.then(|| names.fresh("unit"));
        self.keep_block(p, &vars, &mut names, unit.as_deref());
        for (what, list) in [("delete", &p.del), ("add", &p.add)] {
            if list.is_empty() {
                continue;
            }
            self.line(1, &format!("{what} {{"));
            let atoms: Vec<&NAtom<usize>> = list.iter().collect();
            for l in self.facts(&atoms, &vars, &mut names, unit.as_deref()) {
                self.line(2, &l);
            }
            self.line(1, "}");
        }
        self.rule_forbids(&p.cond, &vars, &mut names, unit.as_deref());
        let monic = self.monic_obs(r);
        for b in &r.blocks {
            self.forall(b, &vars, &mut names, unit.as_deref());
            let layout = &self.t.layout;
            let apart = b.own.iter().any(|v| {
                v.constant.is_none() && v.types.iter().any(|&t| layout.type_ob[t].is_some_and(|o| monic.contains(&o)))
            });
            if apart {
                self.line(1, "# note: this block's generators are distinct from the rule's on the tables the rule is monic on; the import lets them coincide");
            }
        }
        self.matching(r);
    }

    /// A `forall` block: its own variables and constants (with markers) and kept condition
    /// facts, its deleted and added facts, a `forbid` per negated atom and per inequality (with
    /// a constant: its marker on the variable; of two variables: the equation between them).
    fn forall(&mut self, b: &BlockProto, vars: &[Gens], names: &mut Names, unit: Option<&str>) {
        let layout = &self.t.layout;
        let schema = self.t.problem.schema.clone();
        self.line(1, "forall {");
        self.line(2, "keep {");
        let mut all = vars.to_vec();
        for v in &b.own {
            let g = self.new_gens(v, names);
            self.declare(3, &g);
            if let Some(c) = v.constant {
                let (mob, h, mt) = layout.marker[c].expect("constants of blocks have markers");
                let m = names.fresh(&format!("is_{}", g.bottoms[0].0));
                let line = format!("{m} : {} {{ {} = {} }}", schema.ob_name(mob), self.hom(h), g.path(self, mt));
                self.line(3, &line);
            }
            all.push(g);
        }
        let own_unit = match (unit, layout.unit) {
            (None, Some(uob)) if b.atoms().any(|a| a.args.is_empty()) => {
                let u = names.fresh("unit");
                self.line(3, &format!("{u} : {}", schema.ob_name(uob)));
                Some(u)
            }
            _ => None,
        };
        let unit = unit.or(own_unit.as_deref());
        let kept: Vec<&NAtom<usize>> = b.pos.iter().filter(|a| !b.del.contains(a)).collect();
        for l in self.facts(&kept, &all, names, unit) {
            self.line(3, &l);
        }
        self.line(2, "}");
        for (what, list) in [("delete", &b.del), ("add", &b.add)] {
            if list.is_empty() {
                continue;
            }
            self.line(2, &format!("{what} {{"));
            let atoms: Vec<&NAtom<usize>> = list.iter().collect();
            for l in self.facts(&atoms, &all, names, unit) {
                self.line(3, &l);
            }
            self.line(2, "}");
        }
        for a in &b.neg {
            let l = self.facts(&[a], &all, names, unit);
            self.line(2, &format!("forbid {{ {} }}", l[0]));
        }
        let n = vars.len();
        let constant_of = |t: usize| if t < n { None } else { b.own[t - n].constant };
        for &(lo, hi) in &b.neq {
            let (term, c) = match (constant_of(lo), constant_of(hi)) {
                (_, Some(c)) => (lo, c),
                (Some(c), None) => (hi, c),
                (None, None) => {
                    match self.same(&all[lo], &all[hi]) {
                        Some((l, r)) => self.line(2, &format!("forbid {{ {l} = {r} }}")),
                        None => self.line(2, "# note: an inequality between two variables of this block is not written (the import checks it)"),
                    }
                    continue;
                }
            };
            let (mob, h, mt) = layout.marker[c].expect("constants of blocks have markers");
            let m = names.fresh("is");
            let line = format!(
                "forbid {{ {m} : {} {{ {} = {} }} }}",
                schema.ob_name(mob),
                self.hom(h),
                all[term].path(self, mt)
            );
            self.line(2, &line);
        }
        self.line(1, "}");
    }

    /// The two sides of an equation that makes the variables `a` and `b` one object: their
    /// paths to a table both have an element in (`None` if there is none).
    fn same(&self, a: &Gens, b: &Gens) -> Option<(String, String)> {
        let t = self.t.layout.kept_order.iter().copied().find(|&t| a.reaches(self, t) && b.reaches(self, t))?;
        Some((a.path(self, t), b.path(self, t)))
    }

    /// The `keep` block: the variables (with the markers of constants) and the kept facts.
    fn keep_block(&mut self, p: &Proto, vars: &[Gens], names: &mut Names, unit: Option<&str>) {
        let layout = &self.t.layout;
        let schema = self.t.problem.schema.clone();
        self.line(1, "keep {");
        for (var, g) in p.cond.vars.iter().zip(vars) {
            self.declare(2, g);
            if let Some(c) = var.constant {
                let (mob, h, mt) = layout.marker[c].expect("constants of rules have markers");
                let m = names.fresh(&format!("is_{}", g.bottoms[0].0));
                let line = format!("{m} : {} {{ {} = {} }}", schema.ob_name(mob), self.hom(h), g.path(self, mt));
                self.line(2, &line);
            }
        }
        if let (Some(u), Some(uob)) = (unit, layout.unit) {
            self.line(2, &format!("{u} : {}", schema.ob_name(uob)));
        }
        let kept: Vec<&NAtom<usize>> = p.cond.pre.iter().filter(|a| !p.del.contains(a)).collect();
        let cost_fn = self.t.task.actions[p.action].cost_fn;
        for (a, l) in kept.iter().zip(self.facts(&kept, vars, names, unit)) {
            match layout.value_attr[a.pred].filter(|_| cost_fn == Some(a.pred)) {
                // The fact of the function the action costs: its value is the rule's cost.
                Some(attr) => self.line(2, &with_field(&l, &format!("{} = ?{COST_VAR}", schema.attr(attr).name))),
                None => self.line(2, &l),
            }
        }
        self.line(1, "}");
    }

    /// One `forbid` block per identification of each negative condition's own variables (a
    /// block's own generators are new and distinct from the match and each other).
    fn rule_forbids(&mut self, c: &Cond, vars: &[Gens], names: &mut Names, unit: Option<&str>) {
        for neg in &c.neg {
            let no_constants =
                |_: usize| -> Gens { unreachable!("the negative conditions of rules name no objects of their own") };
            let Some(ids) = identifications(&self.t.task, &self.compat, c, neg, MAX_VARIANTS) else {
                self.line(1, "# note: a negative condition whose variables may coincide in too many ways is written once, its variables new and distinct");
                self.forbid(&free_nac(neg), vars, names, unit, &no_constants);
                continue;
            };
            for same in ids {
                let Some(nac) = nac_of(&self.t.task, c, neg, &same) else { continue };
                if nac.atoms.iter().any(|a| c.pre.iter().any(|q| q.pred == a.pred)) {
                    self.line(1, "# note: this block matches injectively; the import's condition also catches a precondition fact, should one coincide with it");
                }
                self.forbid(&nac, vars, names, unit, &no_constants);
            }
        }
    }

    /// Matches need not be injective, except where an inequality says so.
    /// The core rule `r` was translated into.
    fn core_rule(&self, r: &RuleInfo) -> &'a catplan_core::Rule {
        let axioms = self.t.problem.derived.derivations().iter().map(|d| d.rule());
        self.t.problem.rules.iter().chain(axioms).find(|x| x.name == r.name).expect("a rule of the problem")
    }

    /// The object types rule `r` matches injectively.
    fn monic_obs(&self, r: &RuleInfo) -> Vec<catplan_core::ObId> {
        match &self.core_rule(r).monic {
            ObSet::Some(v) => v.clone(),
            ObSet::All => self.t.problem.schema.obs().collect(),
            ObSet::None => Vec::new(),
        }
    }

    fn matching(&mut self, r: &RuleInfo) {
        let schema = self.t.problem.schema.clone();
        let rule = self.core_rule(r);
        let monic = self.monic_obs(r);
        let loose: Vec<&str> = schema.obs().filter(|o| !monic.contains(o)).map(|o| schema.ob_name(o)).collect();
        for chunk in loose.chunks(8) {
            self.line(1, &format!("nonmonic {}", chunk.join(", ")));
        }
        let gen_of = |ob: catplan_core::ObId, part: u32| -> Option<&str> { rule.lhs().label(ob, part) };
        let mut inexact = false;
        for &(ob, a, b) in &rule.shared {
            match (gen_of(ob, a), gen_of(ob, b)) {
                (Some(x), Some(y)) => self.line(1, &format!("nonmonic {x}, {y}")),
                _ => inexact = true,
            }
        }
        if inexact {
            self.line(1, "# note: an inequality's table also holds elements that other variables imply; the import lets those coincide with either side, which `nonmonic` cannot say");
        }
    }
}

/// The variable that holds the value of the function an action costs.
const COST_VAR: &str = "cost";

/// A `name : T { ... }` line with one more field.
fn with_field(line: &str, field: &str) -> String {
    match line.strip_suffix(" }") {
        Some(head) => format!("{head}, {field} }}"),
        None => format!("{line} {{ {field} }}"),
    }
}

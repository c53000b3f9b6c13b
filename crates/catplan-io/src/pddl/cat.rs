//! Writing a translated PDDL task as a `.cat` file: the schema, the initial instance, one
//! rule per translated rule and the problem, so that `catplan import` gives a file that
//! `catplan check` and `catplan plan` read back to the same task.
//!
//! Two things the language says differently from the translation, both noted in the file
//! where they arise:
//! - a `forbid` block matches injectively, while the translation's negative conditions may
//!   land on a matched fact; this differs only for a rule whose negative atom can coincide
//!   with one of its positive preconditions under some identification of its parameters;
//! - `nonmonic x, y` names generators, so an inequality between variables whose shared table
//!   also holds elements implied by other variables cannot be said exactly.
//!
//! And one thing it does not say at all: the translation identifies states by the names of
//! all objects ([`super::LoadOptions::identify_objects`]); a `.cat` problem identifies them up
//! to renamings of the objects its goal does not name, which plans the same costs, slower.

use super::names::{cat_ident, Names};
use super::normalize::NAtom;
use super::translate::{isa_path, RuleInfo};
use super::PddlTask;
use catplan_core::{HomId, ObSet};
use std::fmt::Write;

/// How the `.cat` text names one object or variable: its generators (one per most specific
/// type, the first carrying the name) and their types.
struct Gens {
    /// `(generator, type)` per most specific type.
    bottoms: Vec<(String, usize)>,
}

impl Gens {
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
    out: String,
}

/// Returns the `.cat` text of a translated task.
pub(crate) fn write(t: &PddlTask) -> String {
    let mut w = Writer { t, out: String::new() };
    w.all();
    w.out
}

impl Writer<'_> {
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
        for _ in 0..indent {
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
            let line = self.fact(&f, a.pred, &args, unit.as_deref());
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
        self.line(0, "# States are identified up to renamings of the objects the goal does not name.");
        self.line(0, &format!("problem {pname} : {sname} {{"));
        self.line(1, &format!("init {iname}"));
        let rules: Vec<&str> = self.t.rules.iter().map(|r| r.name.as_str()).collect();
        self.line(1, &format!("rules {}", rules.join(", ")));
        let label_gens = |o: usize| -> Gens {
            let g = objs[o].as_ref().expect("goal objects have elements");
            Gens { bottoms: g.bottoms.iter().map(|(n, t)| (format!("@{n}"), *t)).collect() }
        };
        let mut gnames = Names::new();
        let unit_label = unit.as_ref().map(|u| format!("@{u}"));
        self.line(1, "goal {");
        for a in &task.goal_pos {
            let gens: Vec<Gens> = a.args.iter().map(|&o| label_gens(o)).collect();
            let refs: Vec<&Gens> = gens.iter().collect();
            let g = gnames.fresh("g");
            let line = self.fact(&g, a.pred, &refs, unit_label.as_deref());
            self.line(2, &line);
        }
        self.line(1, "}");
        for a in &task.goal_neg {
            let gens: Vec<Gens> = a.args.iter().map(|&o| label_gens(o)).collect();
            let refs: Vec<&Gens> = gens.iter().collect();
            let g = gnames.fresh("g");
            let line = self.fact(&g, a.pred, &refs, unit_label.as_deref());
            self.line(1, "forbid {");
            self.line(2, &line);
            self.line(1, "}");
        }
        if task.goal_false {
            self.line(1, "# The goal compares two different objects with `=`: it can never hold.");
            self.line(1, "forbid {");
            self.line(1, "}");
        }
        self.line(0, "}");
    }

    /// Declares an object's other most specific elements and ties them to the main one.
    fn extra_bottoms(&mut self, indent: usize, g: &Gens) {
        let task = &self.t.task;
        for (name, b) in g.bottoms.iter().skip(1) {
            let ob = self.t.problem.schema.ob_name(self.t.layout.type_ob[*b].expect("kept")).to_string();
            self.line(indent, &format!("{name} : {ob}"));
            let main = &g.bottoms[0];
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
        let task = &self.t.task;
        let layout = &self.t.layout;
        let schema = self.t.problem.schema.clone();
        let rule = self.t.problem.rules.iter().find(|x| x.name == r.name).expect("a rule of the problem");
        let p = &r.proto;
        let action = &task.actions[p.action];
        let params: Vec<&str> = p.param_vars.iter().map(|&v| r.gens[v].as_str()).collect();
        self.line(0, &format!("# PDDL action `{}` ({})", action.name, params.join(", ")));
        self.line(0, &format!("rule {} : {sname} {{", r.name));
        let mut names = Names::new();
        for g in &r.gens {
            names.reserve(g);
        }
        for o in schema.obs() {
            names.reserve(schema.ob_name(o));
        }
        let vars: Vec<Gens> = p
            .vars
            .iter()
            .enumerate()
            .map(|(v, var)| {
                let bottoms = layout.bottoms(task, &var.types);
                Gens {
                    bottoms: bottoms
                        .iter()
                        .enumerate()
                        .map(|(k, &b)| {
                            (
                                if k == 0 {
                                    r.gens[v].clone()
                                } else {
                                    names.fresh(&format!("{}__{}", r.gens[v], k + 1))
                                },
                                b,
                            )
                        })
                        .collect(),
                }
            })
            .collect();
        let nullary = p.pre.iter().chain(&p.add).chain(&p.neg).any(|a| a.args.is_empty());
        let unit = nullary.then(|| names.fresh("unit"));
        let facts = |list: &[&NAtom<usize>], names: &mut Names, w: &Writer<'_>| -> Vec<String> {
            list.iter()
                .map(|a| {
                    let args: Vec<&Gens> = a.args.iter().map(|&v| &vars[v]).collect();
                    let f = names.fresh("f");
                    w.fact(&f, a.pred, &args, unit.as_deref())
                })
                .collect()
        };
        self.line(1, "keep {");
        for (v, var) in p.vars.iter().enumerate() {
            let (g, b) = &vars[v].bottoms[0];
            let ob = schema.ob_name(layout.type_ob[*b].expect("kept")).to_string();
            self.line(2, &format!("{g} : {ob}"));
            self.extra_bottoms(2, &vars[v]);
            if let Some(c) = var.constant {
                let (mob, h, mt) = layout.marker[c].expect("constants of rules have markers");
                let m = names.fresh(&format!("is_{g}"));
                let line = format!("{m} : {} {{ {} = {} }}", schema.ob_name(mob), self.hom(h), vars[v].path(self, mt));
                self.line(2, &line);
            }
        }
        if let (Some(u), Some(uob)) = (&unit, layout.unit) {
            self.line(2, &format!("{u} : {}", schema.ob_name(uob)));
        }
        let kept: Vec<&NAtom<usize>> = p.pre.iter().filter(|a| !p.del.contains(a)).collect();
        for l in facts(&kept, &mut names, self) {
            self.line(2, &l);
        }
        self.line(1, "}");
        let del: Vec<&NAtom<usize>> = p.del.iter().collect();
        if !del.is_empty() {
            self.line(1, "delete {");
            for l in facts(&del, &mut names, self) {
                self.line(2, &l);
            }
            self.line(1, "}");
        }
        let add: Vec<&NAtom<usize>> = p.add.iter().collect();
        if !add.is_empty() {
            self.line(1, "add {");
            for l in facts(&add, &mut names, self) {
                self.line(2, &l);
            }
            self.line(1, "}");
        }
        for a in &p.neg {
            if p.pre.iter().any(|q| q.pred == a.pred) {
                self.line(1, "# note: this block matches injectively; the import's condition also catches a precondition fact, should one coincide with it");
            }
            self.line(1, "forbid {");
            for l in facts(&[a], &mut names, self) {
                self.line(2, &l);
            }
            self.line(1, "}");
        }
        // Matches need not be injective, except where an inequality says so.
        let monic: Vec<catplan_core::ObId> = match &rule.monic {
            ObSet::Some(v) => v.clone(),
            ObSet::All => schema.obs().collect(),
            ObSet::None => Vec::new(),
        };
        let loose: Vec<&str> = schema.obs().filter(|o| !monic.contains(o)).map(|o| schema.ob_name(o)).collect();
        for chunk in loose.chunks(8) {
            self.line(1, &format!("nonmonic {}", chunk.join(", ")));
        }
        let gen_of = |ob: catplan_core::ObId, part: u32| -> Option<&str> { rule.lhs.label(ob, part) };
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
        let cost = if p.cost.fract() == 0.0 { format!("{}", p.cost as i64) } else { format!("{}", p.cost) };
        self.line(1, &format!("cost {cost}"));
        self.line(0, "}");
    }
}

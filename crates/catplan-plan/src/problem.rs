//! Planning problems: a schema, an initial state, rewrite rules with costs, and a goal pattern
//! (with pins to labelled initial elements and forbidden extensions).

use catplan_core::{CSet, CSetError, DerivedError, DerivedRelations, Expr, Morphism, ObId, Part, Rule, Schema};
use rustc_hash::FxHashSet;
use std::sync::Arc;
use thiserror::Error;

/// A pin of a goal part to the initial element with a label (`@bread`): a partial initial
/// assignment of the goal's match. Kept elements keep their labels through rewrites, so the
/// pinned goal part must land on that very element.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pin {
    /// The object type of the pinned pattern part.
    pub ob: ObId,
    /// The pinned part of the pattern.
    pub part: Part,
    /// The label of the initial element it must match.
    pub label: String,
}

/// A forbidden extension of the goal: the goal holds at a match `g : G -> X` only if `g` does
/// not extend along `map` to a monic `pattern -> X` (like a negative application condition).
/// A pattern that names nothing of the goal forbids its own presence anywhere beside the goal.
#[derive(Clone, Debug)]
pub struct Forbid {
    /// The forbidden pattern `F`.
    pub pattern: CSet,
    /// How the goal pattern sits inside it, `G -> F`.
    pub map: Morphism,
    /// Pins of `F`'s parts to labelled initial elements.
    pub pins: Vec<Pin>,
}

/// A goal: the pattern must embed monically (respecting pins), and no forbidden extension may.
#[derive(Clone, Debug)]
pub struct Goal {
    /// The goal pattern `G`.
    pub pattern: CSet,
    /// Pins of goal parts to labelled initial elements.
    pub pins: Vec<Pin>,
    /// Forbidden extensions.
    pub forbid: Vec<Forbid>,
    /// Conditions on the attribute values a goal match binds (`where ?e >= 1`): a match
    /// counts only where every one holds.
    pub guards: Vec<Expr>,
}

impl Goal {
    /// A goal with no pins and no forbidden patterns.
    pub fn pattern(pattern: CSet) -> Goal {
        Goal { pattern, pins: Vec::new(), forbid: Vec::new(), guards: Vec::new() }
    }

    /// A goal that holds in no state (the empty pattern, itself forbidden): a search for it
    /// visits every reachable state, to count them or to show that none is wanted.
    pub fn never(schema: Arc<Schema>) -> Goal {
        let empty = CSet::new(schema);
        let map = Morphism::identity(&empty);
        Goal {
            pattern: empty.clone(),
            pins: Vec::new(),
            forbid: vec![Forbid { pattern: empty, map, pins: Vec::new() }],
            guards: Vec::new(),
        }
    }

    /// Every label the goal refers to (its pins and its forbidden patterns' pins).
    pub fn pinned_labels(&self) -> FxHashSet<Arc<str>> {
        self.pins
            .iter()
            .chain(self.forbid.iter().flat_map(|f| f.pins.iter()))
            .map(|p| Arc::from(p.label.as_str()))
            .collect()
    }
}

/// A planning problem.
///
/// Construct with [`Problem::new`], which checks it and names the implied parts of the
/// initial state (see [`name_implied_parts`]).
#[derive(Clone, Debug)]
pub struct Problem {
    /// The schema every C-set here is typed by.
    pub schema: Arc<Schema>,
    /// The initial state; generator parts carry their names as labels.
    pub init: CSet,
    /// The actions; each has a cost (`Rule::cost`, default 1).
    pub rules: Vec<Rule>,
    /// The goal.
    pub goal: Goal,
    /// Per rule, the names of its precondition generators (kept, then deleted) in the order a
    /// plan prints them; empty means "kept then deleted, each by object type and id".
    pub generator_order: Vec<Vec<String>>,
    /// Whether the labels of the initial state name their elements for good (PDDL's objects),
    /// so that states with the same facts about differently named elements are different;
    /// otherwise only the labels the goal pins tell states apart. Only elements of types no
    /// rule deletes count: a fact that comes and goes is known by what it relates, not by the
    /// name its first copy had.
    pub named_elements: bool,
    /// Patterns no state along a plan may contain, the initial and the final state included
    /// (PDDL3's `always (not ...)`): each is matched as a goal is (monic, pins respected, its
    /// own forbidden extensions excepted); set with [`Problem::with_avoid`].
    pub avoid: Vec<Goal>,
    /// Relations computed from the rest of each state after every step (PDDL's axioms): every
    /// state holds their least fixpoint and no rule writes them; set with
    /// [`Problem::with_derived`].
    pub derived: Arc<DerivedRelations>,
}

/// Why a problem is malformed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ProblemError {
    /// A C-set is typed by a different schema.
    #[error("{what} is typed by a different schema than the problem")]
    SchemaMismatch {
        /// Which C-set.
        what: String,
    },
    /// The initial state is not a valid C-set.
    #[error("the initial state is invalid: {0}")]
    InvalidInit(Box<catplan_core::CSetError>),
    /// The goal pattern is not a valid C-set.
    #[error("the goal pattern is invalid: {0}")]
    InvalidGoal(Box<catplan_core::CSetError>),
    /// Two rules share a name.
    #[error("two rules are named `{0}`")]
    DuplicateRule(String),
    /// A rule cost that is negative or not finite.
    #[error("rule `{rule}` has cost {cost}; costs must be finite and non-negative")]
    BadCost {
        /// The rule.
        rule: String,
        /// Its cost.
        cost: f64,
    },
    /// A pin names a label no initial element of that type carries.
    #[error("the goal pins a {ob} to `@{label}`, but no {ob} of the initial state is labelled `{label}`")]
    UnknownPin {
        /// The object type.
        ob: String,
        /// The label.
        label: String,
    },
    /// A pin names a part outside the pattern.
    #[error("a pin names {ob} #{part}, which the pattern does not have")]
    PinOutOfRange {
        /// The object type.
        ob: String,
        /// The part (1-based).
        part: u32,
    },
    /// A forbidden pattern's map from the goal is not a homomorphism.
    #[error("forbidden pattern {index}: {err}")]
    BadForbid {
        /// Which (1-based).
        index: usize,
        /// What fails.
        err: Box<catplan_core::MorphismError>,
    },
    /// A derived relation is malformed, or a rule writes one.
    #[error("{0}")]
    Derived(Box<DerivedError>),
    /// A generator order names something the rule does not have.
    #[error("rule `{rule}`: `{name}` is not a kept or deleted generator")]
    BadGeneratorOrder {
        /// The rule.
        rule: String,
        /// The name.
        name: String,
    },
}

impl Problem {
    /// The cheapest rule's cost (0 without rules): what any step costs at least.
    pub fn min_cost(&self) -> f64 {
        let c = self.rules.iter().map(|r| r.cost).fold(f64::INFINITY, f64::min);
        if c.is_finite() {
            c
        } else {
            0.0
        }
    }

    /// Checks the parts of a problem and assembles it; names the implied parts of the initial
    /// state after their generators ([`name_implied_parts`]).
    ///
    /// # Errors
    /// [`ProblemError`] naming the first fault.
    pub fn new(schema: Arc<Schema>, mut init: CSet, rules: Vec<Rule>, goal: Goal) -> Result<Problem, ProblemError> {
        name_implied_parts(&mut init);
        let generator_order = vec![Vec::new(); rules.len()];
        let derived = Arc::new(DerivedRelations::none(schema.clone()));
        let p =
            Problem { schema, init, rules, goal, generator_order, named_elements: false, avoid: Vec::new(), derived };
        p.check()?;
        Ok(p)
    }

    /// Sets the order in which a rule's generators are printed in plans.
    ///
    /// # Errors
    /// [`ProblemError::BadGeneratorOrder`] if a name is not a kept or deleted generator.
    pub fn with_generator_order(mut self, rule: usize, names: Vec<String>) -> Result<Problem, ProblemError> {
        let r = &self.rules[rule];
        for n in &names {
            if r.lhs().find_label(n).is_none() {
                return Err(ProblemError::BadGeneratorOrder { rule: r.name.clone(), name: n.clone() });
            }
        }
        if self.generator_order.len() < self.rules.len() {
            self.generator_order.resize(self.rules.len(), Vec::new());
        }
        self.generator_order[rule] = names;
        Ok(self)
    }

    /// Adds patterns no state along a plan may contain ([`Problem::avoid`]). A pattern that
    /// breaks a `unique` relation embeds in no valid state, so it avoids nothing and is dropped
    /// (the language warns of it, E0248).
    ///
    /// # Errors
    /// [`ProblemError`] if a pattern is typed by another schema, is otherwise invalid, or pins a
    /// label no initial element has.
    pub fn with_avoid(mut self, avoid: Vec<Goal>) -> Result<Problem, ProblemError> {
        let breaks_unique = |g: &Goal| matches!(g.pattern.validate(), Err(CSetError::NotUnique { .. }));
        self.avoid.extend(avoid.into_iter().filter(|g| !breaks_unique(g)));
        self.check()?;
        Ok(self)
    }

    /// Adds derived relations: checks that no rule writes them and gives the initial state its
    /// derived facts.
    ///
    /// # Errors
    /// [`ProblemError::Derived`] if a rule adds or deletes a derived fact, or the relations are
    /// typed by another schema.
    pub fn with_derived(mut self, derived: DerivedRelations) -> Result<Problem, ProblemError> {
        let err = |e| ProblemError::Derived(Box::new(e));
        if **derived.schema() != *self.schema {
            return Err(ProblemError::SchemaMismatch { what: "the derived relations".into() });
        }
        for r in &self.rules {
            derived.check_rule(r).map_err(err)?;
        }
        self.init = derived.close(&self.init);
        self.derived = Arc::new(derived);
        Ok(self)
    }

    /// The rules followed by one rule per derivation (cost 0, adding its fact): what a
    /// relaxation reads, since it reaches derived facts by axiom actions of no cost.
    pub fn rules_and_derivations(&self) -> Vec<Rule> {
        let d = self.derived.derivations().iter().map(|d| d.rule().clone());
        self.rules.iter().cloned().chain(d).collect()
    }

    /// Makes every initial label identify its element ([`Problem::named_elements`]).
    pub fn with_named_elements(mut self) -> Problem {
        self.named_elements = true;
        self
    }

    /// The labels that tell states apart: those the goal pins and, if elements are named, the
    /// initial labels of every type no rule deletes from ([`Problem::named_elements`]).
    pub fn identifying_labels(&self) -> FxHashSet<Arc<str>> {
        let mut labels = self.goal.pinned_labels();
        labels.extend(self.avoid.iter().flat_map(Goal::pinned_labels));
        if self.named_elements {
            let deleted = |o: ObId| {
                self.rules.iter().flat_map(Rule::and_blocks).any(|r| r.lhs().n_parts(o) > r.glue().n_parts(o))
            };
            let lasting = self.schema.obs().filter(|&o| !deleted(o));
            labels.extend(
                lasting.flat_map(|o| self.init.parts(o).filter_map(move |p| self.init.label_arc(o, p))).cloned(),
            );
        }
        labels
    }

    /// The index of the rule with a name.
    pub fn rule_index(&self, name: &str) -> Option<usize> {
        self.rules.iter().position(|r| r.name == name)
    }

    /// Checks the problem: one schema, a valid initial state and goal, distinct rule names,
    /// sane costs, pins that name labelled initial elements.
    ///
    /// # Errors
    /// [`ProblemError`] naming the first fault.
    pub fn check(&self) -> Result<(), ProblemError> {
        let same = |x: &CSet, what: &str| {
            if Arc::ptr_eq(x.schema(), &self.schema) || **x.schema() == *self.schema {
                Ok(())
            } else {
                Err(ProblemError::SchemaMismatch { what: what.into() })
            }
        };
        same(&self.init, "the initial state")?;
        self.init.validate().map_err(|e| ProblemError::InvalidInit(Box::new(e)))?;
        let mut names = FxHashSet::default();
        for r in &self.rules {
            same(r.lhs(), &format!("rule `{}`", r.name))?;
            if !names.insert(r.name.as_str()) {
                return Err(ProblemError::DuplicateRule(r.name.clone()));
            }
            if !r.cost.is_finite() || r.cost < 0.0 {
                return Err(ProblemError::BadCost { rule: r.name.clone(), cost: r.cost });
            }
        }
        let check_pins = |pattern: &CSet, pins: &[Pin]| -> Result<(), ProblemError> {
            for p in pins {
                let ob = self.schema.ob_name(p.ob).to_string();
                if p.part >= pattern.n_parts(p.ob) {
                    return Err(ProblemError::PinOutOfRange { ob, part: p.part + 1 });
                }
                if !self.init.parts(p.ob).any(|x| self.init.label(p.ob, x) == Some(p.label.as_str())) {
                    return Err(ProblemError::UnknownPin { ob, label: p.label.clone() });
                }
            }
            Ok(())
        };
        let check_goal = |goal: &Goal, what: &str| -> Result<(), ProblemError> {
            same(&goal.pattern, what)?;
            goal.pattern.validate().map_err(|e| ProblemError::InvalidGoal(Box::new(e)))?;
            check_pins(&goal.pattern, &goal.pins)?;
            for (i, f) in goal.forbid.iter().enumerate() {
                same(&f.pattern, &format!("forbidden pattern {}", i + 1))?;
                f.map
                    .check(&goal.pattern, &f.pattern)
                    .map_err(|err| ProblemError::BadForbid { index: i + 1, err: Box::new(err) })?;
                check_pins(&f.pattern, &f.pins)?;
            }
            Ok(())
        };
        check_goal(&self.goal, "the goal pattern")?;
        for (i, a) in self.avoid.iter().enumerate() {
            check_goal(a, &format!("avoided pattern {}", i + 1))?;
        }
        Ok(())
    }
}

/// Names the anonymous parts of a state after the labelled parts they stand for: an unlabelled
/// part inherits a label when the labelled parts pointing at it, along morphisms `h : A -> B`
/// that are the only morphism from `A` to `B` and are injective in this state (is-a arrows such
/// as `counter_is`, not the legs of a reified relation such as `above`/`below`), carry exactly
/// one label, and no other part of its type has that label yet. Repeated until nothing changes,
/// so chains of is-a arrows are followed.
///
/// This is what lets a plan say `from=counter` for the `Thing` that `counter : Countertop`
/// implies.
pub fn name_implied_parts(x: &mut CSet) {
    let naming: Vec<catplan_core::HomId> = naming_hom_candidates(x.schema())
        .into_iter()
        .filter(|&h| x.parts(x.schema().hom(h).codom).all(|y| x.incident(y, h).len() <= 1))
        .collect();
    name_implied_parts_along(x, &naming);
}

/// The morphisms that may name parts ([`name_implied_parts`]): each the only morphism from its
/// domain to its codomain. One names parts in a state where it is also injective.
pub fn naming_hom_candidates(s: &catplan_core::Schema) -> Vec<catplan_core::HomId> {
    s.homs()
        .filter(|&h| {
            let hom = s.hom(h);
            s.homs_out(hom.dom).iter().filter(|&&g| s.hom(g).codom == hom.codom).count() == 1
        })
        .collect()
}

/// [`name_implied_parts`] along the given naming morphisms (a caller that sees only part of a
/// state, such as a database step, decides which morphisms are injective in the whole).
pub fn name_implied_parts_along(x: &mut CSet, naming: &[catplan_core::HomId]) {
    let s = x.schema().clone();
    loop {
        let mut changed = false;
        for o in s.obs() {
            let used: FxHashSet<Arc<str>> = x.parts(o).filter_map(|p| x.label_arc(o, p).cloned()).collect();
            let mut taken = used.clone();
            for y in x.parts(o) {
                if x.label(o, y).is_some() {
                    continue;
                }
                let mut cands: Vec<Arc<str>> = Vec::new();
                for &h in s.homs_in(o) {
                    if !naming.contains(&h) {
                        continue;
                    }
                    let d = s.hom(h).dom;
                    for &z in x.incident(y, h) {
                        if let Some(l) = x.label_arc(d, z) {
                            if !cands.contains(l) {
                                cands.push(l.clone());
                            }
                        }
                    }
                }
                if cands.len() == 1 && !taken.contains(&cands[0]) {
                    taken.insert(cands[0].clone());
                    x.set_label(o, y, Some(cands[0].clone()));
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
}

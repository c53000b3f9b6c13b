//! Derived relations: fact types whose parts no rule writes, recomputed from the rest of a
//! state after every step as the least fixpoint of their derivations (Datalog rules, PDDL's
//! axioms). A derivation is a pattern (its body) whose every match adds one fact; alternative
//! derivations of one relation are a disjunction, a derivation's body may hold derived facts
//! (recursion: the least fixpoint) and negative conditions (`forbid`, negation as failure),
//! which must be stratified: a relation never depends on its own absence.
//!
//! Evaluation ([`Closure::close`]) drops every derived fact and recomputes them stratum by
//! stratum, lowest first, each stratum semi-naively: after a first round over whole states,
//! a recursive derivation is matched only through the facts the last round added.

use crate::cset::{CSet, Part};
use crate::error::MorphismError;
use crate::hom::{ObSet, SearchPlan};
use crate::morphism::Morphism;
use crate::rewrite::{CompiledRule, Match, Rule, RuleError};
use crate::schema::{HomId, ObId, Schema};
use rustc_hash::FxHashSet;
use smallvec::SmallVec;
use std::ops::ControlFlow;
use std::sync::Arc;
use thiserror::Error;

/// The leg targets of one derived fact, in [`Schema::homs_out`] order.
type Tuple = SmallVec<[Part; 4]>;

/// Why a derived relation or a set of them is malformed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum DerivedError {
    /// The derived type is not a plain fact: it has attributes or something points at it.
    #[error("derived relation `{ob}` must be a fact type: {why}")]
    NotAFact {
        /// The object type.
        ob: String,
        /// What is wrong with it.
        why: String,
    },
    /// The head names a wrong number of parts.
    #[error("a derivation of `{ob}` names {found} head parts, but `{ob}` has {expected} legs")]
    HeadArity {
        /// The derived type.
        ob: String,
        /// Its number of legs.
        expected: usize,
        /// The number given.
        found: usize,
    },
    /// A head part is not in the body or has the wrong type.
    #[error("a derivation of `{ob}`: leg `{leg}` needs a {expected} of the body, part #{part} is not one")]
    HeadPart {
        /// The derived type.
        ob: String,
        /// The leg.
        leg: String,
        /// The type the leg points at.
        expected: String,
        /// The part given (0-based).
        part: Part,
    },
    /// A negative condition does not extend the body.
    #[error("a derivation of `{ob}`: its negative condition is not an extension of its body: {err}")]
    BadNegation {
        /// The derived type.
        ob: String,
        /// What fails.
        err: Box<MorphismError>,
    },
    /// The derivations are typed by different schemas.
    #[error("a derivation of `{ob}` is typed by a different schema")]
    SchemaMismatch {
        /// The derived type.
        ob: String,
    },
    /// A relation depends on its own absence (negation through recursion).
    #[error("derived relation `{ob}` depends on the absence of `{through}`, which depends on `{ob}`: negation must be stratified")]
    Unstratified {
        /// The relation.
        ob: String,
        /// The relation whose absence it reads.
        through: String,
    },
    /// A rule given as a derivation does more than add one fact.
    #[error("rule `{rule}` is no derivation: {why}")]
    NotADerivation {
        /// The rule.
        rule: String,
        /// What else it does.
        why: String,
    },
    /// A rule adds or deletes a derived fact.
    #[error("rule `{rule}` {verb} a `{ob}`, which is derived: only its derivations make one")]
    RuleWrites {
        /// The rule.
        rule: String,
        /// The derived type.
        ob: String,
        /// `adds` or `deletes`.
        verb: &'static str,
    },
}

/// One way to derive facts of a relation: every match of the body (respecting its negative
/// conditions and guards) derives the fact whose legs point at the images of the head parts.
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The derived type.
    ob: ObId,
    /// Per leg of `ob`, the body part it points at.
    head: Vec<Part>,
    /// The body as a rule that keeps it and adds the fact (cost 0): its NACs are the negative
    /// conditions; relaxations and the ground form read derivations as such rules.
    rule: Rule,
}

impl Derivation {
    /// A derivation of `ob` facts from the matches of `body`, the fact's legs pointing at the
    /// `head` parts (one per leg, in [`Schema::homs_out`] order). Matches are monic by
    /// default, as a rule's are.
    ///
    /// # Errors
    /// [`DerivedError`] if `ob` is not a fact type or the head does not fit its legs.
    pub fn new(name: &str, ob: ObId, body: CSet, head: Vec<Part>) -> Result<Derivation, DerivedError> {
        let s = body.schema().clone();
        check_fact_type(&s, ob)?;
        let legs = s.homs_out(ob);
        if legs.len() != head.len() {
            let ob = s.ob_name(ob).to_string();
            return Err(DerivedError::HeadArity { ob, expected: legs.len(), found: head.len() });
        }
        for (&h, &p) in legs.iter().zip(&head) {
            let target = s.hom(h).codom;
            if p >= body.n_parts(target) {
                return Err(DerivedError::HeadPart {
                    ob: s.ob_name(ob).to_string(),
                    leg: s.hom(h).name.clone(),
                    expected: s.ob_name(target).to_string(),
                    part: p,
                });
            }
        }
        let rule = adding_rule(name, ob, &body, &head);
        Ok(Derivation { ob, head, rule })
    }

    /// The derivation a rule states when it keeps all it matches and adds exactly one fact of
    /// a fact type (and nothing else): its left side is the body, its NACs the negative
    /// conditions, its match options and guards those of the derivation.
    ///
    /// # Errors
    /// [`DerivedError::NotADerivation`] naming what else the rule does; [`DerivedError`] as
    /// [`Derivation::new`] for the fact type.
    pub fn from_rule(rule: &Rule) -> Result<Derivation, DerivedError> {
        let s = rule.lhs().schema().clone();
        let not = |why: &str| DerivedError::NotADerivation { rule: rule.name.clone(), why: why.to_string() };
        if !rule.blocks().is_empty() || !rule.updates.is_empty() {
            return Err(not("it has forall blocks or updates"));
        }
        if s.obs().any(|o| rule.lhs().n_parts(o) != rule.glue().n_parts(o)) {
            return Err(not("it deletes"));
        }
        if !rule.r().is_monic() {
            return Err(not("it merges"));
        }
        let mut added = s.obs().flat_map(|o| {
            let kept: FxHashSet<Part> = rule.glue().parts(o).map(|k| rule.r().at(o, k)).collect();
            rule.rhs().parts(o).filter(move |p| !kept.contains(p)).map(move |p| (o, p))
        });
        let (Some((ob, fact)), None) = (added.next(), added.next()) else {
            return Err(not("it does not add exactly one part"));
        };
        check_fact_type(&s, ob)?;
        let head = s
            .homs_out(ob)
            .iter()
            .map(|&h| {
                let (t, y) = (s.hom(h).codom, rule.rhs().subpart(fact, h));
                let k = rule.glue().parts(t).find(|&k| rule.r().at(t, k) == y).expect("a new fact's legs are kept");
                rule.l().at(t, k)
            })
            .collect();
        let mut rule = rule.clone().without_keys();
        rule.cost = 0.0;
        rule.cost_expr = None;
        Ok(Derivation { ob, head, rule })
    }

    /// The derivation with matches injective only on the object types in `monic` (PDDL's
    /// variables may coincide).
    pub fn with_monic(mut self, monic: ObSet) -> Derivation {
        self.rule.monic = monic;
        self
    }

    /// Adds a negative condition: a match of the body derives nothing where it extends along
    /// `map` to `n` (injectively on `monic`).
    ///
    /// # Errors
    /// [`DerivedError::BadNegation`] if `map` is not a homomorphism from the body to `n`.
    pub fn add_negation(&mut self, n: CSet, map: Morphism, monic: ObSet) -> Result<(), DerivedError> {
        self.rule.add_nac_with_monic(n, map, monic).map_err(|e| match e {
            RuleError::BadNac { err, .. } => DerivedError::BadNegation {
                ob: self.rule.lhs().schema().ob_name(self.ob).to_string(),
                err: Box::new(err),
            },
            other => unreachable!("add_nac reports only BadNac: {other}"),
        })
    }

    /// The derived type.
    pub fn ob(&self) -> ObId {
        self.ob
    }

    /// The body parts the new fact's legs point at.
    pub fn head(&self) -> &[Part] {
        &self.head
    }

    /// The body.
    pub fn body(&self) -> &CSet {
        self.rule.lhs()
    }

    /// The derivation as a rule of cost 0 that keeps the body and adds the fact (how a
    /// relaxation or grounder sees an axiom: an action of no cost).
    pub fn rule(&self) -> &Rule {
        &self.rule
    }
}

/// Whether `ob` can be derived: no attributes, nothing points at it.
fn check_fact_type(s: &Schema, ob: ObId) -> Result<(), DerivedError> {
    let why = if !s.attrs_of(ob).is_empty() {
        "it has attributes"
    } else if !s.homs_in(ob).is_empty() {
        "a morphism points at it"
    } else {
        return Ok(());
    };
    Err(DerivedError::NotAFact { ob: s.ob_name(ob).to_string(), why: why.to_string() })
}

/// The rule `body <- body -> body + fact`.
fn adding_rule(name: &str, ob: ObId, body: &CSet, head: &[Part]) -> Rule {
    let s = body.schema().clone();
    let mut rhs = body.clone();
    let fact = rhs.add_part(ob);
    for (&h, &p) in s.homs_out(ob).iter().zip(head) {
        rhs.set_subpart(fact, h, p);
    }
    let id = Morphism::identity(body);
    let incl = Morphism::new(body, &rhs, id.components().to_vec(), id.var_components().to_vec())
        .expect("a C-set includes into itself with one part more");
    let mut rule = Rule::new(name, body.clone(), body.clone(), rhs, id, incl)
        .expect("an identity and an inclusion are a valid span")
        .without_keys();
    rule.cost = 0.0;
    rule
}

/// A set of derived relations over one schema, stratified.
#[derive(Clone, Debug)]
pub struct DerivedRelations {
    schema: Arc<Schema>,
    derivations: Vec<Derivation>,
    /// Per object type: whether it is derived.
    derived: Vec<bool>,
    /// The strata, lowest first: derivation indices.
    strata: Vec<Vec<usize>>,
}

impl DerivedRelations {
    /// Collects derivations (several of one type are alternatives) and stratifies them.
    ///
    /// # Errors
    /// [`DerivedError::Unstratified`] where a relation depends on its own absence;
    /// [`DerivedError::SchemaMismatch`] if a derivation has another schema.
    pub fn new(schema: Arc<Schema>, derivations: Vec<Derivation>) -> Result<DerivedRelations, DerivedError> {
        let mut derived = vec![false; schema.obs().len()];
        for d in &derivations {
            if !Arc::ptr_eq(d.body().schema(), &schema) && **d.body().schema() != *schema {
                return Err(DerivedError::SchemaMismatch { ob: schema.ob_name(d.ob).to_string() });
            }
            derived[d.ob.idx()] = true;
        }
        let level = stratify(&schema, &derivations, &derived)?;
        let n = level.iter().copied().max().map_or(0, |m| m + 1);
        let mut strata = vec![Vec::new(); n];
        for (i, d) in derivations.iter().enumerate() {
            strata[level[d.ob.idx()]].push(i);
        }
        Ok(DerivedRelations { schema, derivations, derived, strata })
    }

    /// No derived relations.
    pub fn none(schema: Arc<Schema>) -> DerivedRelations {
        let derived = vec![false; schema.obs().len()];
        DerivedRelations { schema, derivations: Vec::new(), derived, strata: Vec::new() }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.derivations.is_empty()
    }

    /// Whether facts of `ob` are derived.
    pub fn is_derived(&self, ob: ObId) -> bool {
        self.derived.get(ob.idx()).copied().unwrap_or(false)
    }

    /// Every derivation.
    pub fn derivations(&self) -> &[Derivation] {
        &self.derivations
    }

    /// The strata, lowest first, as indices into [`DerivedRelations::derivations`].
    pub fn strata(&self) -> &[Vec<usize>] {
        &self.strata
    }

    /// The schema.
    pub fn schema(&self) -> &Arc<Schema> {
        &self.schema
    }

    /// Checks that a rule neither adds nor deletes a derived fact (it may match and forbid them).
    ///
    /// # Errors
    /// [`DerivedError::RuleWrites`] naming the first derived type written.
    pub fn check_rule(&self, rule: &Rule) -> Result<(), DerivedError> {
        for b in std::iter::once(rule).chain(rule.and_blocks()) {
            for o in self.schema.obs().filter(|&o| self.is_derived(o)) {
                let kept = b.glue().n_parts(o);
                let verb = if b.lhs().n_parts(o) > kept {
                    "deletes"
                } else if b.rhs().n_parts(o) > kept {
                    "adds"
                } else {
                    continue;
                };
                let ob = self.schema.ob_name(o).to_string();
                return Err(DerivedError::RuleWrites { rule: rule.name.clone(), ob, verb });
            }
        }
        Ok(())
    }

    /// Compiles every derivation's search for reuse across states.
    pub fn compile(&self) -> Closure<'_> {
        let derivations = self.derivations.iter().map(|d| CompiledDerivation::new(d, &self.derived)).collect();
        Closure { relations: self, derivations }
    }

    /// `x` with its derived facts recomputed (compiling the searches once per call; use
    /// [`DerivedRelations::compile`] for many states).
    pub fn close(&self, x: &CSet) -> CSet {
        let mut y = x.clone();
        self.compile().close(&mut y);
        y
    }
}

/// The stratum of each object type: at least each positive dependency's, above each negative
/// one's. Iterates to the fixpoint; past as many rounds as there are relations some level is
/// on a cycle through a negation.
fn stratify(s: &Schema, derivations: &[Derivation], derived: &[bool]) -> Result<Vec<usize>, DerivedError> {
    let deps: Vec<(ObId, ObId, bool)> = derivations
        .iter()
        .flat_map(|d| dependencies(d, derived).into_iter().map(move |(on, neg)| (d.ob, on, neg)))
        .collect();
    let n_rel = derived.iter().filter(|&&b| b).count();
    let mut level = vec![0usize; derived.len()];
    loop {
        let mut changed = false;
        for &(of, on, neg) in &deps {
            let need = level[on.idx()] + usize::from(neg);
            if level[of.idx()] < need {
                level[of.idx()] = need;
                changed = true;
                if need > n_rel {
                    return Err(unstratified(s, &deps, of));
                }
            }
        }
        if !changed {
            return Ok(level);
        }
    }
}

/// The derived types a derivation reads: positively in its body, negatively in a NAC.
fn dependencies(d: &Derivation, derived: &[bool]) -> Vec<(ObId, bool)> {
    let s = d.body().schema();
    let mut out = Vec::new();
    for o in s.obs().filter(|o| derived[o.idx()]) {
        if d.body().n_parts(o) > 0 {
            out.push((o, false));
        }
        if d.rule.nacs().iter().any(|nac| nac.n.n_parts(o) > d.body().n_parts(o)) {
            out.push((o, true));
        }
    }
    out
}

/// The error for a relation on a negative cycle: a negative dependency of some relation that
/// reaches back to it.
fn unstratified(s: &Schema, deps: &[(ObId, ObId, bool)], start: ObId) -> DerivedError {
    let reaches = |from: ObId, to: ObId| {
        let mut seen = FxHashSet::default();
        let mut stack = vec![from];
        while let Some(o) = stack.pop() {
            if o == to {
                return true;
            }
            if seen.insert(o) {
                stack.extend(deps.iter().filter(|d| d.0 == o).map(|d| d.1));
            }
        }
        false
    };
    let (of, on) = deps
        .iter()
        .find(|&&(of, on, neg)| neg && reaches(on, of) && reaches(start, of))
        .or_else(|| deps.iter().find(|&&(of, on, neg)| neg && reaches(on, of)))
        .map_or((start, start), |&(of, on, _)| (of, on));
    DerivedError::Unstratified { ob: s.ob_name(of).to_string(), through: s.ob_name(on).to_string() }
}

/// A derivation compiled: its whole search, and one search per body part of a derived type
/// (bound to a fact of the last round).
struct CompiledDerivation<'a> {
    derivation: &'a Derivation,
    rule: CompiledRule<'a>,
    through: Vec<(ObId, SearchPlan)>,
}

impl<'a> CompiledDerivation<'a> {
    fn new(d: &'a Derivation, derived: &[bool]) -> CompiledDerivation<'a> {
        let body = d.body();
        let opts = d.rule.hom_options();
        let through = body
            .schema()
            .obs()
            .filter(|o| derived[o.idx()])
            .flat_map(|o| body.parts(o).map(move |p| (o, p)))
            .map(|(o, p)| (o, SearchPlan::compile(body, &opts, &[(o, p)])))
            .collect();
        CompiledDerivation { derivation: d, rule: d.rule.compile(), through }
    }

    /// The fact a match derives.
    fn tuple(&self, m: &Match) -> Tuple {
        let s = self.derivation.body().schema();
        let legs = s.homs_out(self.derivation.ob);
        legs.iter().zip(&self.derivation.head).map(|(&h, &p)| m.at(s.hom(h).codom, p)).collect()
    }
}

/// Derived relations compiled, to recompute the derived facts of many states.
pub struct Closure<'a> {
    relations: &'a DerivedRelations,
    derivations: Vec<CompiledDerivation<'a>>,
}

impl<'a> Closure<'a> {
    /// The relations this closure computes.
    pub fn relations(&self) -> &'a DerivedRelations {
        self.relations
    }

    /// Replaces the derived facts of `x` by the least fixpoint of the derivations on the rest
    /// of `x`, stratum by stratum.
    pub fn close(&self, x: &mut CSet) {
        let s = self.relations.schema.clone();
        for o in s.obs().filter(|&o| self.relations.is_derived(o)) {
            for p in x.parts(o).rev() {
                x.remove_part(o, p);
            }
        }
        for stratum in &self.relations.strata {
            self.close_stratum(x, stratum);
        }
    }

    /// Semi-naive evaluation of one stratum: every match once, then the matches through the
    /// facts of the last round, until a round adds nothing.
    fn close_stratum(&self, x: &mut CSet, stratum: &[usize]) {
        let mut found = Vec::new();
        for &i in stratum {
            let d = &self.derivations[i];
            let _ = d.rule.for_each_match(x, &mut |m| {
                found.push((d.derivation.ob, d.tuple(m)));
                ControlFlow::Continue(())
            });
        }
        let mut delta = add_facts(x, found);
        while !delta.is_empty() {
            let mut found = Vec::new();
            for &i in stratum {
                self.through_delta(x, &self.derivations[i], &delta, &mut found);
            }
            delta = add_facts(x, found);
        }
    }

    /// The facts `d` derives from matches that send one of its derived body parts to a fact
    /// of `delta`.
    fn through_delta(
        &self,
        x: &CSet,
        d: &CompiledDerivation<'_>,
        delta: &[(ObId, Part)],
        found: &mut Vec<(ObId, Tuple)>,
    ) {
        for (o, plan) in &d.through {
            for &(_, f) in delta.iter().filter(|(fo, _)| fo == o) {
                let _ = d.rule.for_each_match_from(plan, x, &[f], &mut |m| {
                    found.push((d.derivation.ob, d.tuple(m)));
                    ControlFlow::Continue(())
                });
            }
        }
    }
}

/// Adds the facts not yet in `x`; returns the new parts.
fn add_facts(x: &mut CSet, found: Vec<(ObId, Tuple)>) -> Vec<(ObId, Part)> {
    let s = x.schema().clone();
    let mut seen: FxHashSet<(ObId, Tuple)> = FxHashSet::default();
    let mut added = Vec::new();
    for (o, t) in found {
        let legs: &[HomId] = s.homs_out(o);
        if x.part_with_legs(o, legs, &t).is_some() || !seen.insert((o, t.clone())) {
            continue;
        }
        let p = x.add_part(o);
        for (&h, &y) in legs.iter().zip(&t) {
            x.set_subpart(p, h, y);
        }
        added.push((o, p));
    }
    added
}

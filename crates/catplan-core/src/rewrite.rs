//! Double-pushout (DPO) rewriting of C-sets, as AlgebraicRewriting's `rewrite_match`:
//!
//! ```text
//!      L <--l-- K --r--> R
//!      |m       |        |
//!      v        v        v
//!      X <----- D -----> H
//! ```
//!
//! A rule is a span `L <-l- K -r-> R` (precondition, glue, effect). A match `m : L -> X` that
//! satisfies the gluing conditions has a pushout complement `D` (X minus what L deletes), and
//! the result `H` is the pushout of `D <- K -> R` (D plus what R adds, glued along K).
//! Negative application conditions (NACs) reject matches that extend to a forbidden pattern.

use crate::amalgam::{CompiledBlock, ForallBlock};
use crate::applicable::EffectChecks;
use crate::cset::{CSet, Part};
use crate::expr::{EvalError, Expr};
use crate::extension::initial_values;
use crate::hom::{Assignment, HomOptions, ObSet, SearchPlan};
use crate::morphism::Morphism;
use crate::schema::{AttrId, AttrTypeId, HomId, ObId};
use crate::value::Value;
use std::ops::ControlFlow;
use std::sync::Arc;
use thiserror::Error;

/// A negative application condition: a pattern `N` extending `L` along `map : L -> N`; a
/// match is rejected when it extends to `N` by a map that is injective on the object types
/// in `monic` (all of them for [`Rule::add_nac`]; none by default in AlgebraicRewriting).
#[derive(Clone, Debug)]
pub struct Nac {
    /// The forbidden pattern.
    pub n: CSet,
    /// How the rule's left-hand side sits inside it.
    pub map: Morphism,
    /// Object types on which the extension `N -> X` must be injective.
    pub monic: ObSet,
}

/// An attribute of an effect part computed from the match: `set x.attr = expr`.
#[derive(Clone, Debug)]
pub struct Update {
    /// The part of `R`.
    pub ob: ObId,
    /// Its id in `R`.
    pub part: Part,
    /// The attribute.
    pub attr: AttrId,
    /// The value, over the variables of `L`.
    pub expr: Expr,
}

/// A DPO rewrite rule `L <-l- K -r-> R` with its application conditions.
///
/// # Invariants
/// `l` is monic and natural, `r` is natural (checked by [`Rule::new`]), every NAC's map is
/// natural (checked by [`Rule::add_nac`]); the span and the NACs are private, so no rule
/// breaks them.
#[derive(Clone, Debug)]
pub struct Rule {
    /// The rule's name.
    pub name: String,
    lhs: CSet,
    glue: CSet,
    rhs: CSet,
    l: Morphism,
    r: Morphism,
    nacs: Vec<Nac>,
    /// Object types on which matches must be injective (default: all).
    pub monic: ObSet,
    /// Pairs of `L` parts that may share an image (`nonmonic x, y`).
    pub shared: Vec<(ObId, Part, Part)>,
    /// Guards over `L`'s variables; all must hold.
    pub guards: Vec<Expr>,
    /// Computed attributes of `R` parts.
    pub updates: Vec<Update>,
    /// The cost of one application (default 1); with [`Rule::cost_expr`], a lower bound of it.
    pub cost: f64,
    /// The cost as an expression over `L`'s variables, evaluated per match (`cost ?d`).
    pub cost_expr: Option<Expr>,
    /// Per object type, per `L` part: whether `l` hits it (kept) or not (deleted).
    kept: Vec<Vec<bool>>,
    /// Whether a rewrite must respect the schema's keys (see [`Rule::without_keys`]).
    keys: bool,
    /// Per object type, per `R` part the rule creates: the base of its name (`q`, or
    /// `q.part_is` for what `q` implies), if it has one.
    created_names: Vec<Vec<Option<Arc<str>>>>,
    /// Quantified sub-patterns (`forall` blocks), rewritten with the base by amalgamation.
    blocks: Vec<ForallBlock>,
}

/// Why a rule is malformed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum RuleError {
    /// `l` or `r` is not a homomorphism.
    #[error("{which} is not a homomorphism: {err}")]
    NotNatural {
        /// Which leg.
        which: &'static str,
        /// What fails.
        err: crate::error::MorphismError,
    },
    /// `l` identifies two kept parts.
    #[error("l : K -> L must be monic (the glue may not identify parts of the precondition)")]
    LeftNotMonic,
    /// A NAC's map is not a homomorphism `L -> N`.
    #[error("negative condition {index}: {err}")]
    BadNac {
        /// Which NAC (0-based).
        index: usize,
        /// What fails.
        err: crate::error::MorphismError,
    },
    /// A `forall` block does not extend the rule (see [`Rule::add_forall`]).
    #[error("forall block: {0}")]
    BadBlock(String),
}

/// A part that a [`Violation`] names: one of the state, or one the rule's effect adds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Element {
    /// A part of the state (of the type the violation says).
    State(Part),
    /// A part of the rule's effect `R` that the rewrite would add.
    Effect(Part),
}

/// A reason a match cannot be used: a violated gluing condition, a pushout that would glue two
/// different attribute values, a computed value that fails, a broken key, a NAC or a guard.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Violation {
    /// Two parts of `L`, at least one deleted, land on one part of the state.
    Identification {
        /// Their object type.
        ob: ObId,
        /// The two parts of `L`.
        parts: (Part, Part),
        /// The shared image.
        image: Part,
    },
    /// A part that survives would point at a deleted part.
    Dangling {
        /// The morphism along which it points.
        hom: HomId,
        /// The surviving part of the state (of `hom`'s domain).
        part: Part,
        /// The deleted part of the state it points at.
        target: Part,
    },
    /// The match glues two parts of `R` that give an attribute different values, so the
    /// pushout does not exist.
    AttrConflict {
        /// Their object type.
        ob: ObId,
        /// The two parts of `R`.
        parts: (Part, Part),
        /// The attribute.
        attr: AttrId,
    },
    /// The rule merges two parts of the state whose attribute has two different values, so the
    /// pushout does not exist.
    MergeConflict {
        /// Their object type.
        ob: ObId,
        /// The two parts of the state.
        parts: (Part, Part),
        /// The attribute.
        attr: AttrId,
    },
    /// A computed attribute (`set x.a = expr`) has no value at this match.
    Eval {
        /// Which update (0-based, in [`Rule::updates`]).
        index: usize,
        /// Why (division by zero, overflow, a type error).
        message: String,
    },
    /// The rule's cost (`cost ?d`) has no value at this match, or a negative one.
    Cost {
        /// Why.
        message: String,
    },
    /// The result would have two parts agreeing on every leg of a uniqueness declaration that
    /// is a key (or, for one on all legs, two existing parts that a merge makes equal).
    Key {
        /// Which declaration (0-based, in the schema's [`crate::Schema::uniques`]).
        unique: usize,
        /// The part added or merged, and the part it would agree with.
        parts: (Element, Element),
    },
    /// The match extends to a forbidden pattern.
    Nac {
        /// Which NAC (0-based).
        index: usize,
    },
    /// A guard does not hold.
    Guard {
        /// Which guard (0-based).
        index: usize,
    },
}

impl Violation {
    /// Describes the violation with the schema's names (the effect's parts by number).
    pub fn describe(&self, x: &CSet) -> String {
        self.text(None, x)
    }

    /// Describes the violation with the schema's names and the rule's generators.
    pub fn describe_in(&self, rule: &Rule, x: &CSet) -> String {
        self.text(Some(rule), x)
    }

    fn text(&self, rule: Option<&Rule>, x: &CSet) -> String {
        let s = x.schema();
        match self {
            Violation::Identification { ob, parts, image } => format!(
                "identification condition: {} #{} and #{} of the pattern (at least one deleted) both match {} #{}",
                s.ob_name(*ob),
                parts.0 + 1,
                parts.1 + 1,
                s.ob_name(*ob),
                image + 1
            ),
            Violation::Dangling { hom, part, target } => {
                let h = s.hom(*hom);
                format!(
                    "dangling condition: {} #{} would point along `{}` at the deleted {} #{}",
                    s.ob_name(h.dom),
                    part + 1,
                    h.name,
                    s.ob_name(h.codom),
                    target + 1
                )
            }
            Violation::AttrConflict { ob, parts, attr } => format!(
                "the match glues {} #{} and #{} of the effect, which give `{}` different values",
                s.ob_name(*ob),
                parts.0 + 1,
                parts.1 + 1,
                s.attr(*attr).name
            ),
            Violation::MergeConflict { ob, parts, attr } => format!(
                "merging {} {} ({} = {}) and {} ({} = {}) would give `{}` two values",
                s.ob_name(*ob),
                state_name(x, *ob, parts.0),
                s.attr(*attr).name,
                x.attr(parts.0, *attr),
                state_name(x, *ob, parts.1),
                s.attr(*attr).name,
                x.attr(parts.1, *attr),
                s.attr(*attr).name
            ),
            Violation::Eval { index, message } => match rule.and_then(|r| r.updates.get(*index)) {
                Some(u) => format!("computing `{}`: {message}", s.attr(u.attr).name),
                None => format!("computing update {}: {message}", index + 1),
            },
            Violation::Cost { message } => format!("computing the cost: {message}"),
            Violation::Key { unique, parts } => key_text(rule, x, *unique, *parts),
            Violation::Nac { index } => format!("negative application condition {} holds", index + 1),
            Violation::Guard { index } => format!("guard {} does not hold", index + 1),
        }
    }
}

/// Per object type, per part of `rhs` not in the image of `r`: its label or its path from a
/// labelled part.
fn created_names(glue: &CSet, rhs: &CSet, r: &Morphism) -> Vec<Vec<Option<Arc<str>>>> {
    let paths = crate::names::pattern_paths(rhs);
    rhs.schema()
        .obs()
        .map(|o| {
            rhs.parts(o)
                .map(|p| {
                    let kept = glue.parts(o).any(|k| r.at(o, k) == p);
                    paths[o.idx()][p as usize].as_deref().filter(|_| !kept).map(Arc::from)
                })
                .collect()
        })
        .collect()
}

/// A state part in messages: `` `name` `` ([`CSet::name`]) or `#id`.
fn state_name(x: &CSet, ob: ObId, p: Part) -> String {
    match x.name(ob, p) {
        Some(l) => format!("`{l}`"),
        None => format!("#{}", p + 1),
    }
}

/// "adding `q` : At would give who = `bot` a second At; `unique At(who)` is a key".
fn key_text(rule: Option<&Rule>, x: &CSet, unique: usize, parts: (Element, Element)) -> String {
    let s = x.schema();
    let u = &s.uniques()[unique];
    let ob = s.ob_name(u.ob);
    let legs: Vec<&str> = u.homs.iter().map(|&h| s.hom(h).name.as_str()).collect();
    let decl = format!("`unique {ob}({})`", legs.join(", "));
    let why = if u.is_key(s) {
        format!("{decl} is a key")
    } else {
        format!("{decl} allows one {ob} per {}", legs.join(", "))
    };
    let effect = |p: Part| match rule.and_then(|r| r.rhs.label(u.ob, p)) {
        Some(l) => format!("`{l}`"),
        None => format!("#{} of the effect", p + 1),
    };
    let values = |y: Part| -> String {
        let v: Vec<String> = u
            .homs
            .iter()
            .map(|&h| format!("{} = {}", s.hom(h).name, state_name(x, s.hom(h).codom, x.subpart(y, h))))
            .collect();
        v.join(", ")
    };
    match parts {
        (Element::Effect(p), Element::State(y)) => {
            format!("adding {} : {ob} would give {} a second {ob}; {why}", effect(p), values(y))
        }
        (Element::Effect(p), Element::Effect(q)) => {
            format!("adding {} and {} : {ob} would give them the same {}; {why}", effect(p), effect(q), legs.join(", "))
        }
        (a, b) => {
            let name = |e: Element| match e {
                Element::State(y) => state_name(x, u.ob, y),
                Element::Effect(p) => effect(p),
            };
            format!("the merge would make {ob} {} and {} agree on {}; {why}", name(a), name(b), legs.join(", "))
        }
    }
}

/// Why a rewrite could not be carried out.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum RewriteError {
    /// The match is not a homomorphism `L -> X`.
    #[error("the match is not a homomorphism: {0}")]
    BadMatch(crate::error::MorphismError),
    /// The match violates a gluing condition (all violations listed).
    #[error("the match violates the gluing conditions: {}", .descriptions.join("; "))]
    Gluing {
        /// The violations.
        violations: Vec<Violation>,
        /// Their descriptions.
        descriptions: Vec<String>,
    },
    /// The pushout exists but is not applicable: it merges two different attribute values, a
    /// computed value fails, or the result breaks a key (all reasons listed).
    #[error("the match is not applicable: {}", .descriptions.join("; "))]
    NotApplicable {
        /// The reasons.
        violations: Vec<Violation>,
        /// Their descriptions.
        descriptions: Vec<String>,
    },
    /// Gluing forces two different values of an attribute together.
    #[error("`{attr}` would be both {a} and {b}")]
    AttrConflict {
        /// The attribute.
        attr: String,
        /// One value.
        a: String,
        /// The other.
        b: String,
    },
    /// The result would have two parts agreeing on a key.
    #[error("the result would have two {ob} agreeing on {legs}, which `unique {ob}({legs})` forbids")]
    BrokenKey {
        /// The relation object.
        ob: String,
        /// The key's legs.
        legs: String,
    },
    /// A computed attribute has no value.
    #[error("computing `{attr}`: {err}")]
    Eval {
        /// The attribute.
        attr: String,
        /// Why.
        err: EvalError,
    },
    /// The copies of a rule's `forall` blocks disagree (one merges or keeps into its effect
    /// what another deletes), so the amalgamated rule does not exist.
    #[error("the forall blocks disagree: {reason}")]
    Amalgamation {
        /// What disagrees.
        reason: String,
    },
}

/// A match of a rule's left-hand side in a state: the image of every part and variable.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Match {
    /// The morphism `L -> X`.
    pub morphism: Morphism,
}

impl Match {
    /// The image of a part of `L`.
    pub fn at(&self, ob: ObId, x: Part) -> Part {
        self.morphism.at(ob, x)
    }
    /// The value a variable of `L` is bound to.
    pub fn var(&self, t: AttrTypeId, i: u32) -> Option<Value> {
        self.morphism.var_components().get(t.idx()).and_then(|c| c.get(i as usize)).cloned()
    }
}

/// The outcome of a rewrite: the new state and how the old one maps into it.
#[derive(Clone, Debug)]
pub struct Rewritten {
    /// The new state `H`.
    pub state: CSet,
    /// Parts of `X` that were deleted (ids in `X`).
    pub deleted: Vec<(ObId, Part)>,
    /// Parts of `H` that the rule created (ids in `H`).
    pub added: Vec<(ObId, Part)>,
    /// Parts of `X` identified into another (`from`, `into`, ids in `X`).
    pub merged: Vec<(ObId, Part, Part)>,
    /// The image in `H` of every part of `R`.
    pub rhs_images: Vec<Vec<Part>>,
    /// Renumberings done by removals, in order: part `from` of `ob` now has id `to`.
    pub moves: Vec<(ObId, Part, Part)>,
    /// What this step costs ([`Rule::cost_at`] the match).
    pub cost: f64,
    /// With `forall` blocks: each copy of a block the amalgamated rewrite applied.
    pub copies: Vec<BlockCopy>,
}

/// One copy of a `forall` block in an amalgamated rewrite: which block, where its pattern
/// matched, and where its effect's parts are in the result.
#[derive(Clone, Debug)]
pub struct BlockCopy {
    /// The block (index in [`Rule::blocks`]).
    pub block: usize,
    /// The extension `L_b -> X` of the match.
    pub ext: Morphism,
    /// The image in `H` of every part of the block's `R_b` (`UNDEF` for one another copy
    /// deleted).
    pub rhs_images: Vec<Vec<Part>>,
}

impl Rewritten {
    /// The id in `H` of a part of `X`, or `None` if it was deleted or merged away.
    pub fn image_of(&self, ob: ObId, x: Part) -> Option<Part> {
        if self.deleted.contains(&(ob, x)) || self.merged.iter().any(|&(o, f, _)| o == ob && f == x) {
            return None;
        }
        let mut at = x;
        for &(o, from, to) in &self.moves {
            if o == ob && from == at {
                at = to;
            }
        }
        Some(at)
    }
}

impl Rule {
    /// Makes a rule from its span, checking that `l` is monic and both legs are natural.
    ///
    /// # Errors
    /// [`RuleError`] naming the leg and the failing square.
    pub fn new(name: &str, lhs: CSet, glue: CSet, rhs: CSet, l: Morphism, r: Morphism) -> Result<Rule, RuleError> {
        l.check(&glue, &lhs).map_err(|err| RuleError::NotNatural { which: "l : K -> L", err })?;
        r.check(&glue, &rhs).map_err(|err| RuleError::NotNatural { which: "r : K -> R", err })?;
        if !l.components().iter().all(|c| {
            let mut v = c.clone();
            v.sort_unstable();
            v.windows(2).all(|w| w[0] != w[1])
        }) {
            return Err(RuleError::LeftNotMonic);
        }
        let s = lhs.schema().clone();
        let kept = s
            .obs()
            .map(|o| {
                let mut k = vec![false; lhs.n_parts(o) as usize];
                for &x in l.component(o) {
                    k[x as usize] = true;
                }
                k
            })
            .collect();
        let created_names = created_names(&glue, &rhs, &r);
        Ok(Rule {
            name: name.into(),
            lhs,
            glue,
            rhs,
            l,
            r,
            nacs: Vec::new(),
            monic: ObSet::All,
            shared: Vec::new(),
            guards: Vec::new(),
            updates: Vec::new(),
            cost: 1.0,
            cost_expr: None,
            kept,
            keys: true,
            created_names,
            blocks: Vec::new(),
        })
    }

    /// The cost of one application at a match (`var` gives the value the match binds to each
    /// variable of `L`): [`Rule::cost`], or the value of [`Rule::cost_expr`].
    ///
    /// # Errors
    /// The cost expression has no value, is not a number, or is negative or not finite.
    pub fn cost_at(&self, var: &dyn Fn(AttrTypeId, u32) -> Option<Value>) -> Result<f64, String> {
        let Some(e) = &self.cost_expr else { return Ok(self.cost) };
        let c = match e.eval(var).map_err(|err| err.to_string())? {
            Value::Int(i) => i as f64,
            Value::Float(f) => f,
            v => return Err(format!("the cost is {v}, not a number")),
        };
        if c.is_finite() && c >= 0.0 {
            Ok(c)
        } else {
            Err(format!("the cost is {c}; costs must be finite and non-negative"))
        }
    }

    /// The cost at a match where it evaluates, else its lower bound [`Rule::cost`] (for
    /// relaxations, whose matches may not know every value).
    pub fn cost_or_bound(&self, var: &dyn Fn(AttrTypeId, u32) -> Option<Value>) -> f64 {
        self.cost_at(var).unwrap_or(self.cost).max(self.cost)
    }

    /// Whether every application costs the same, [`Rule::cost`] (no cost expression).
    pub fn has_fixed_cost(&self) -> bool {
        self.cost_expr.is_none()
    }

    /// Why the cost fails at a match, if it does.
    fn cost_violation(&self, var: &dyn Fn(AttrTypeId, u32) -> Option<Value>) -> Option<Violation> {
        self.cost_expr.as_ref()?;
        self.cost_at(var).err().map(|message| Violation::Cost { message })
    }

    /// The base of the name of a part `R` creates (`q`, `q.part_is`), if it has one: the
    /// rewrite names the created element `q#k` ([`CSet::name`]).
    pub fn created_name(&self, ob: ObId, p: Part) -> Option<&Arc<str>> {
        self.created_names.get(ob.idx())?.get(p as usize)?.as_ref()
    }

    /// The rule with keys unchecked: its rewrites may add a part that agrees with another on
    /// a key. For relaxations, whose states hold more than any real state (all places a robot
    /// has been), not for planning.
    pub fn without_keys(mut self) -> Rule {
        self.keys = false;
        self
    }

    /// Whether rewrites respect the schema's keys (true unless [`Rule::without_keys`]).
    pub fn checks_keys(&self) -> bool {
        self.keys
    }

    /// Adds a negative application condition.
    ///
    /// # Errors
    /// [`RuleError::BadNac`] if `map` is not a homomorphism `L -> N`.
    pub fn add_nac(&mut self, n: CSet, map: Morphism) -> Result<(), RuleError> {
        self.add_nac_with_monic(n, map, ObSet::All)
    }

    /// Adds a negative application condition whose extension `N -> X` need only be injective
    /// on the object types in `monic` (AlgebraicRewriting's `NAC(f; monic)`; with
    /// [`ObSet::None`] the match is rejected when it extends to `N` by any homomorphism).
    ///
    /// # Errors
    /// [`RuleError::BadNac`] if `map` is not a homomorphism `L -> N`.
    pub fn add_nac_with_monic(&mut self, n: CSet, map: Morphism, monic: ObSet) -> Result<(), RuleError> {
        map.check(&self.lhs, &n).map_err(|err| RuleError::BadNac { index: self.nacs.len(), err })?;
        self.nacs.push(Nac { n, map, monic });
        Ok(())
    }

    /// Adds a quantified sub-pattern (`forall` block): `block` is the rule extended by the
    /// block's pattern, `embed_l`, `embed_k`, `embed_r` how this rule's `L`, `K`, `R` sit in
    /// its. A rewrite then also applies one copy of the block per extension of the match.
    ///
    /// # Errors
    /// [`RuleError::BadBlock`] if the maps are not monic homomorphisms whose squares commute,
    /// or the block holds blocks itself.
    pub fn add_forall(
        &mut self,
        block: Rule,
        embed_l: Morphism,
        embed_k: Morphism,
        embed_r: Morphism,
    ) -> Result<(), RuleError> {
        let b = ForallBlock::new(self, block, embed_l, embed_k, embed_r)?;
        self.blocks.push(b);
        Ok(())
    }

    /// The rule without its `forall` blocks (the base alone).
    pub fn without_blocks(mut self) -> Rule {
        self.blocks.clear();
        self
    }

    /// This rule, then each of its blocks' rules: together, all a rewrite by it may match,
    /// delete, add or change.
    pub fn and_blocks(&self) -> impl Iterator<Item = &Rule> + '_ {
        std::iter::once(self).chain(self.blocks.iter().map(ForallBlock::rule))
    }

    /// The rule's `forall` blocks.
    pub fn blocks(&self) -> &[ForallBlock] {
        &self.blocks
    }

    /// The precondition pattern `L`.
    pub fn lhs(&self) -> &CSet {
        &self.lhs
    }
    /// The glue `K`: what the rule keeps.
    pub fn glue(&self) -> &CSet {
        &self.glue
    }
    /// The effect pattern `R`.
    pub fn rhs(&self) -> &CSet {
        &self.rhs
    }
    /// `l : K -> L`.
    pub fn l(&self) -> &Morphism {
        &self.l
    }
    /// `r : K -> R`.
    pub fn r(&self) -> &Morphism {
        &self.r
    }
    /// The negative application conditions.
    pub fn nacs(&self) -> &[Nac] {
        &self.nacs
    }

    /// Whether part `x` of `L` is kept (in the image of `l`).
    pub fn is_kept(&self, ob: ObId, x: Part) -> bool {
        self.kept[ob.idx()][x as usize]
    }

    /// The pairs of a NAC's parts that may share an image because the match may identify the
    /// `L` parts they extend (a `nonmonic` type or pair): a forbid must still hold on such a
    /// match, whose extension cannot then be injective on them.
    fn nac_shared(&self, nac: &Nac) -> Vec<(ObId, Part, Part)> {
        let s = self.lhs.schema();
        let mut out = Vec::new();
        for o in s.obs() {
            let n = self.lhs.n_parts(o);
            for a in 0..n {
                for b in a + 1..n {
                    let may_share =
                        !self.monic.contains(o) || self.shared.iter().any(|&sh| sh == (o, a, b) || sh == (o, b, a));
                    if may_share {
                        let (x, y) = (nac.map.at(o, a), nac.map.at(o, b));
                        out.extend([(o, x, y), (o, y, x)]);
                    }
                }
            }
        }
        out
    }

    /// The search options for matches of this rule.
    pub fn hom_options(&self) -> HomOptions {
        HomOptions { monic: self.monic.clone(), shared: self.shared.clone(), ..Default::default() }
    }

    /// Compiles the rule's searches (its match and its NACs) for reuse across states.
    pub fn compile(&self) -> CompiledRule<'_> {
        let plan = SearchPlan::compile(&self.lhs, &self.hom_options(), &[]);
        let nacs = self
            .nacs
            .iter()
            .map(|nac| {
                let (bound, bound_vars) = nac.map.image();
                let opts = HomOptions { monic: nac.monic.clone(), shared: self.nac_shared(nac), ..Default::default() };
                let plan = SearchPlan::compile_with_vars(&nac.n, &opts, &bound, &bound_vars);
                NacPlan { plan, bound, bound_vars }
            })
            .collect();
        // A match injective on an object type cannot glue two of its K parts.
        let s = self.lhs.schema();
        let may_glue = |o: ObId| !self.monic.contains(o) || self.shared.iter().any(|sh| sh.0 == o);
        let may_conflict = s.obs().any(|o| !s.attrs_of(o).is_empty() && may_glue(o));
        let blocks = self.blocks.iter().map(CompiledBlock::new).collect();
        CompiledRule { rule: self, plan, nacs, may_conflict, effects: EffectChecks::new(self), blocks }
    }

    /// All gluing-condition violations of a match (none means the rewrite exists).
    pub fn gluing_violations(&self, x: &CSet, m: &dyn Fn(ObId, Part) -> Part) -> Vec<Violation> {
        let mut out = Vec::new();
        let _ = self.check_gluing(x, m, &mut |v| {
            out.push(v);
            ControlFlow::Continue(())
        });
        out
    }

    /// Reports gluing violations to `f` until it breaks.
    fn check_gluing(
        &self,
        x: &CSet,
        m: &dyn Fn(ObId, Part) -> Part,
        f: &mut dyn FnMut(Violation) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let s = self.lhs.schema();
        for o in s.obs() {
            let n = self.lhs.n_parts(o);
            for a in 0..n {
                for b in a + 1..n {
                    if m(o, a) == m(o, b) && !(self.is_kept(o, a) && self.is_kept(o, b)) {
                        f(Violation::Identification { ob: o, parts: (a, b), image: m(o, a) })?;
                    }
                }
            }
        }
        for o in s.obs() {
            for d in self.lhs.parts(o).filter(|&d| !self.is_kept(o, d)) {
                let y = m(o, d);
                for &h in s.homs_in(o) {
                    let c = s.hom(h).dom;
                    for &z in x.incident(y, h) {
                        let deleted_too = self.lhs.parts(c).any(|w| !self.is_kept(c, w) && m(c, w) == z);
                        if !deleted_too {
                            f(Violation::Dangling { hom: h, part: z, target: y })?;
                        }
                    }
                }
            }
        }
        ControlFlow::Continue(())
    }

    /// The first pair of `R` parts that the match glues (two parts of `K` with one image in
    /// the state) although they give an attribute different values: the pushout does not
    /// exist. `var` gives the value the match binds to each variable of `L`.
    pub fn attr_conflict(
        &self,
        m: &dyn Fn(ObId, Part) -> Part,
        var: &dyn Fn(AttrTypeId, u32) -> Option<Value>,
    ) -> Option<Violation> {
        let s = self.lhs.schema();
        for o in s.obs().filter(|&o| !s.attrs_of(o).is_empty()) {
            let n = self.glue.n_parts(o);
            for k1 in 0..n {
                for k2 in k1 + 1..n {
                    let (p, q) = (self.r.at(o, k1), self.r.at(o, k2));
                    if p == q || m(o, self.l.at(o, k1)) != m(o, self.l.at(o, k2)) {
                        continue;
                    }
                    for &a in s.attrs_of(o) {
                        let (u, w) = (self.rhs_value(p, a, var), self.rhs_value(q, a, var));
                        if matches!((&u, &w), (Some(u), Some(w)) if u != w) {
                            return Some(Violation::AttrConflict { ob: o, parts: (p, q), attr: a });
                        }
                    }
                }
            }
        }
        None
    }

    /// The concrete value that part `p` of `R` gives attribute `a` at a match, if any: a
    /// constant of `R`, or the value bound to the `L` variable behind an `R` variable.
    pub(crate) fn rhs_value(
        &self,
        p: Part,
        a: AttrId,
        var: &dyn Fn(AttrTypeId, u32) -> Option<Value>,
    ) -> Option<Value> {
        let t = self.lhs.schema().attr_codom(a);
        let v = match self.rhs.attr(p, a) {
            Value::Var(j) => {
                let k = self.r.var_component(t).iter().position(|v| *v == Value::Var(*j))?;
                match &self.l.var_component(t)[k] {
                    Value::Var(i) => var(t, *i)?,
                    c => c.clone(),
                }
            }
            c => c.clone(),
        };
        (!v.is_var()).then_some(v)
    }

    /// Carries out the rewrite at a match that satisfies the gluing conditions.
    ///
    /// # Errors
    /// [`RewriteError::Gluing`] listing every violation; attribute conflicts; failed
    /// computations of updated attributes.
    pub fn rewrite(&self, x: &CSet, m: &Match) -> Result<Rewritten, RewriteError> {
        self.check_match(x, m)?;
        self.apply_checked(x.clone(), m)
    }

    /// The rewrite at a match known to meet the gluing conditions: with `forall` blocks the
    /// amalgamated one.
    fn apply_checked(&self, x: CSet, m: &Match) -> Result<Rewritten, RewriteError> {
        if self.blocks.is_empty() {
            return crate::dpo::apply(self, x, m);
        }
        let blocks: Vec<CompiledBlock<'_>> = self.blocks.iter().map(CompiledBlock::new).collect();
        crate::amalgam::rewrite(self, &blocks, x, m)
    }

    /// Like [`Rule::rewrite`], consuming the state: columns not shared with another state are
    /// changed in place, so a sequence of rewrites costs what the rules change.
    ///
    /// # Errors
    /// As [`Rule::rewrite`] (the state is dropped on error).
    pub fn rewrite_owned(&self, x: CSet, m: &Match) -> Result<Rewritten, RewriteError> {
        self.check_match(&x, m)?;
        self.apply_checked(x, m)
    }

    /// Like [`Rule::rewrite`] for a match that [`CompiledRule`] found in `x`, which holds by
    /// construction: skips checking it again (checked in debug builds).
    ///
    /// # Errors
    /// An attribute conflict or a failed computed update, as [`Rule::rewrite`].
    pub fn rewrite_found(&self, x: &CSet, m: &Match) -> Result<Rewritten, RewriteError> {
        debug_assert!(self.check_match(x, m).is_ok(), "a found match is valid");
        self.apply_checked(x.clone(), m)
    }

    /// Checks that `m` is a homomorphism `L -> x` satisfying the gluing conditions.
    fn check_match(&self, x: &CSet, m: &Match) -> Result<(), RewriteError> {
        m.morphism.check(&self.lhs, x).map_err(RewriteError::BadMatch)?;
        let violations = self.gluing_violations(x, &|o, p| m.at(o, p));
        if !violations.is_empty() {
            let descriptions = violations.iter().map(|v| v.describe_in(self, x)).collect();
            return Err(RewriteError::Gluing { violations, descriptions });
        }
        let violations = self.effect_violations(x, m);
        if !violations.is_empty() {
            let descriptions = violations.iter().map(|v| v.describe_in(self, x)).collect();
            return Err(RewriteError::NotApplicable { violations, descriptions });
        }
        Ok(())
    }

    /// Every reason the rewrite at a match that meets the gluing conditions would not exist or
    /// would break a key: effect parts glued with different values, merges of different values,
    /// computed values that fail, keys (guards and NACs not checked).
    pub fn effect_violations(&self, x: &CSet, m: &Match) -> Vec<Violation> {
        let checks = EffectChecks::new(self);
        let (get, var) = (|o, p| m.at(o, p), |t, i| m.var(t, i));
        [
            self.attr_conflict(&get, &var),
            checks.merge_violation(x, &get),
            EffectChecks::eval_violation(self, &var),
            self.cost_violation(&var),
            checks.key_violation(self, x, &get),
        ]
        .into_iter()
        .flatten()
        .collect()
    }
}

/// A NAC's compiled search, with the parts and variables fixed by the match.
#[derive(Clone, Debug)]
struct NacPlan {
    plan: SearchPlan,
    bound: Vec<(ObId, Part)>,
    bound_vars: Vec<(AttrTypeId, u32)>,
}

/// A rule with its searches compiled: finds valid matches (gluing conditions, attribute
/// conflicts, guards and NACs checked inside the search) in any number of states.
#[derive(Clone, Debug)]
pub struct CompiledRule<'a> {
    /// The rule.
    pub rule: &'a Rule,
    plan: SearchPlan,
    nacs: Vec<NacPlan>,
    /// Whether a match may glue two parts of `K` that carry attributes.
    may_conflict: bool,
    /// The checks of merges and keys the effect needs.
    effects: EffectChecks,
    /// The `forall` blocks' extension searches.
    blocks: Vec<CompiledBlock<'a>>,
}

/// Counts of candidate matches rejected, by reason (for "why is there no match?").
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Rejections {
    /// Homomorphisms found before any condition.
    pub candidates: u64,
    /// Rejected by the identification condition.
    pub identification: u64,
    /// Rejected by the dangling condition.
    pub dangling: u64,
    /// Rejected because the pushout would need two different attribute values to agree.
    pub attr_conflict: u64,
    /// Rejected because the rule merges two elements with different attribute values.
    pub merge_conflict: u64,
    /// Rejected because a computed value fails (division by zero, overflow).
    pub eval: u64,
    /// Rejected because the cost expression fails or is negative.
    pub cost: u64,
    /// Rejected because the result would break a key.
    pub key: u64,
    /// Rejected by each NAC.
    pub nac: Vec<u64>,
    /// Rejected by each guard.
    pub guard: Vec<u64>,
    /// One example violation per reason seen.
    pub examples: Vec<Violation>,
}

impl CompiledRule<'_> {
    /// Rewrites `x` at a match this search found in `x` (the amalgamated rewrite where the
    /// rule has `forall` blocks, with their searches compiled here).
    ///
    /// # Errors
    /// As [`Rule::rewrite_found`]; with blocks also gluing violations and conflicts of the
    /// amalgamated rule.
    pub fn rewrite(&self, x: &CSet, m: &Match) -> Result<Rewritten, RewriteError> {
        if self.blocks.is_empty() {
            return self.rule.rewrite_found(x, m);
        }
        crate::amalgam::rewrite(self.rule, &self.blocks, x.clone(), m)
    }

    /// Calls `f` with each valid match in `x`, in a fixed order, until it breaks.
    pub fn for_each_match(&self, x: &CSet, f: &mut dyn FnMut(&Match) -> ControlFlow<()>) -> ControlFlow<()> {
        self.search(x, &mut None, f)
    }

    /// Calls `f` with each valid match in `x` that sends the `L` parts `plan` binds to
    /// `initial`, until it breaks: the matches through given elements (a planner's preferred
    /// actions), without enumerating the others. `plan` is a search of this rule's `L` with
    /// [`Rule::hom_options`], compiled with the bound parts.
    pub fn for_each_match_from(
        &self,
        plan: &SearchPlan,
        x: &CSet,
        initial: &[Part],
        f: &mut dyn FnMut(&Match) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        self.search_with(plan, initial, x, &mut None, f)
    }

    /// Returns up to `limit` valid matches.
    pub fn matches(&self, x: &CSet, limit: usize) -> Vec<Match> {
        let mut out = Vec::new();
        if limit == 0 {
            return out;
        }
        let _ = self.for_each_match(x, &mut |m| {
            out.push(m.clone());
            if out.len() >= limit {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
        out
    }

    /// Returns the first valid match, if any.
    pub fn first_match(&self, x: &CSet) -> Option<Match> {
        self.matches(x, 1).into_iter().next()
    }

    /// Counts every candidate homomorphism and why each invalid one was rejected.
    pub fn rejections(&self, x: &CSet) -> Rejections {
        let mut r = Some(Rejections {
            nac: vec![0; self.nacs.len()],
            guard: vec![0; self.rule.guards.len()],
            ..Default::default()
        });
        let _ = self.search(x, &mut r, &mut |_| ControlFlow::Continue(()));
        r.unwrap_or_default()
    }

    /// The first part of `L` (in search order) with no consistent image, when `L` has no
    /// homomorphism into `x` at all.
    pub fn stuck_part(&self, x: &CSet) -> Option<(ObId, Part)> {
        self.plan.first_stuck_part(x, &[])
    }

    /// Calls `f` with each match of `L` in `x` that meets the gluing conditions, attribute
    /// conflicts and guards, NACs not checked (a grounder checks them per state itself, from
    /// [`CompiledRule::for_each_nac_extension`]), until it breaks.
    pub fn for_each_match_ignoring_nacs(
        &self,
        x: &CSet,
        f: &mut dyn FnMut(&Assignment<'_>) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        self.plan.run(x, &[], None, &mut |a: &Assignment<'_>| match self.is_match_but_nacs(x, a) {
            true => f(a),
            false => ControlFlow::Continue(()),
        })
    }

    /// Whether a homomorphism `a: L -> x` meets the gluing conditions, attribute conflicts and
    /// guards (NACs not checked).
    pub fn is_match_but_nacs(&self, x: &CSet, a: &Assignment<'_>) -> bool {
        self.first_violation_but_nacs(x, a).is_none()
    }

    fn search(
        &self,
        x: &CSet,
        stats: &mut Option<Rejections>,
        f: &mut dyn FnMut(&Match) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        self.search_with(&self.plan, &[], x, stats, f)
    }

    /// [`CompiledRule::search`] by `plan` from `initial`.
    fn search_with(
        &self,
        plan: &SearchPlan,
        initial: &[Part],
        x: &CSet,
        stats: &mut Option<Rejections>,
        f: &mut dyn FnMut(&Match) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        plan.run(x, initial, None, &mut |a: &Assignment<'_>| {
            if let Some(s) = stats.as_mut() {
                s.candidates += 1;
            }
            match self.first_violation(x, a) {
                None => f(&Match { morphism: a.to_morphism() }),
                Some(v) => {
                    if let Some(s) = stats.as_mut() {
                        match &v {
                            Violation::Identification { .. } => s.identification += 1,
                            Violation::Dangling { .. } => s.dangling += 1,
                            Violation::AttrConflict { .. } => s.attr_conflict += 1,
                            Violation::MergeConflict { .. } => s.merge_conflict += 1,
                            Violation::Eval { .. } => s.eval += 1,
                            Violation::Cost { .. } => s.cost += 1,
                            Violation::Key { .. } => s.key += 1,
                            Violation::Nac { index } => s.nac[*index] += 1,
                            Violation::Guard { index } => s.guard[*index] += 1,
                        }
                        if !s.examples.iter().any(|e| std::mem::discriminant(e) == std::mem::discriminant(&v)) {
                            s.examples.push(v);
                        }
                    }
                    ControlFlow::Continue(())
                }
            }
        })
    }

    /// The first reason the candidate `a` is not a valid match, if any.
    fn first_violation(&self, x: &CSet, a: &Assignment<'_>) -> Option<Violation> {
        if let Some(v) = self.first_violation_but_nacs(x, a) {
            return Some(v);
        }
        let (get, var) = (|o, p| a.get(o, p), |t, i| a.var(t, i).cloned());
        (0..self.nacs.len())
            .find(|&index| {
                self.for_each_nac_extension(x, &get, &var, index, &mut |_| ControlFlow::Break(())).is_break()
            })
            .map(|index| Violation::Nac { index })
    }

    /// The first reason other than a NAC that the candidate `a` is not a valid match, if any.
    fn first_violation_but_nacs(&self, x: &CSet, a: &Assignment<'_>) -> Option<Violation> {
        let rule = self.rule;
        let mut found = None;
        let _ = rule.check_gluing(x, &|o, p| a.get(o, p), &mut |v| {
            found = Some(v);
            ControlFlow::Break(())
        });
        if found.is_some() {
            return found;
        }
        let var = |t: AttrTypeId, i: u32| a.var(t, i).cloned();
        let get = |o, p| a.get(o, p);
        if let Some(v) = self.may_conflict.then(|| rule.attr_conflict(&get, &var)).flatten() {
            return Some(v);
        }
        if let Some(v) = self.effects.merge_violation(x, &get) {
            return Some(v);
        }
        if let Some(index) = rule.guards.iter().position(|g| !g.holds(&var)) {
            return Some(Violation::Guard { index });
        }
        EffectChecks::eval_violation(rule, &var)
            .or_else(|| rule.cost_violation(&var))
            .or_else(|| self.effects.key_violation(rule, x, &get))
    }

    /// Calls `f` with each extension of a match of `L` in `x` (`get` gives each `L` part's
    /// image, `var` each variable's value) to the pattern of NAC `index`: each map `N -> x`
    /// that agrees with the match along the NAC's map `L -> N`, until `f` breaks. A NAC
    /// forbids a match exactly when it has an extension.
    pub fn for_each_nac_extension(
        &self,
        x: &CSet,
        get: &dyn Fn(ObId, Part) -> Part,
        var: &dyn Fn(AttrTypeId, u32) -> Option<Value>,
        index: usize,
        f: &mut dyn FnMut(&Assignment<'_>) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let (nac, map) = (&self.nacs[index], &self.rule.nacs[index].map);
        // L parts sent to one N part must have one image, or the NAC cannot apply.
        match initial_values(&self.rule.lhs, map, &nac.bound, &nac.bound_vars, get, var) {
            Some((values, vars)) => nac.plan.run_with_vars(x, &values, &vars, None, f),
            None => ControlFlow::Continue(()),
        }
    }
}

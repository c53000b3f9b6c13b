//! Successor generation: every rule compiled once (its match search and its negative
//! conditions, from the core), run against each expanded state; matches are kept as flat
//! arrays of part ids so a search node costs a few words, and turned back into [`Match`]es
//! (variables read off the state) when a rewrite needs them.

use crate::problem::Problem;
use catplan_core::hom::Assignment;
use catplan_core::Closure;
use catplan_core::{
    AttrId, AttrTypeId, CSet, CompiledRule, Match, Morphism, ObId, Part, RewriteError, Rewritten, Rule, Value,
};
use std::ops::ControlFlow;

/// Where each variable of a rule's left-hand side can be read from: an attribute of a part.
#[derive(Clone, Debug)]
struct RuleShape {
    /// Offset of each object type's parts in the flat image array.
    offsets: Vec<usize>,
    /// Per attribute type, per variable: an `L` part and attribute holding it.
    var_sources: Vec<Vec<Option<(ObId, Part, AttrId)>>>,
}

/// One successor of a state: the rule, its match flattened ([`Successors::flatten`]), the
/// rewrite.
pub type Successor = (usize, Box<[Part]>, Rewritten);

/// The rules of a problem, compiled for matching.
pub struct Successors<'p> {
    rules: &'p [Rule],
    /// The problem's derived relations, recomputed in every successor.
    closure: Option<Closure<'p>>,
    compiled: Vec<CompiledRule<'p>>,
    shapes: Vec<RuleShape>,
}

impl<'p> Successors<'p> {
    /// Compiles every rule's searches.
    pub fn new(rules: &'p [Rule]) -> Successors<'p> {
        let compiled = rules.iter().map(|r| r.compile()).collect();
        let shapes = rules
            .iter()
            .map(|r| {
                let s = r.lhs().schema();
                let mut offsets = Vec::new();
                let mut n = 0;
                for o in s.obs() {
                    offsets.push(n);
                    n += r.lhs().n_parts(o) as usize;
                }
                let mut var_sources: Vec<Vec<Option<(ObId, Part, AttrId)>>> =
                    s.attrtypes().map(|t| vec![None; r.lhs().n_vars(t) as usize]).collect();
                for a in s.attrs() {
                    let (o, t) = (s.attr(a).dom, s.attr_codom(a));
                    for x in r.lhs().parts(o) {
                        if let Value::Var(i) = r.lhs().attr(x, a) {
                            var_sources[t.idx()][*i as usize].get_or_insert((o, x, a));
                        }
                    }
                }
                RuleShape { offsets, var_sources }
            })
            .collect();
        Successors { rules, closure: None, compiled, shapes }
    }

    /// Compiles a problem's rules, and its derived relations, recomputed after every step.
    pub fn for_problem(problem: &'p Problem) -> Successors<'p> {
        let mut s = Successors::new(&problem.rules);
        s.closure = (!problem.derived.is_empty()).then(|| problem.derived.compile());
        s
    }

    /// Recomputes the derived facts of `x` (nothing without derived relations).
    pub fn close(&self, x: &mut CSet) {
        if let Some(c) = &self.closure {
            c.close(x);
        }
    }

    /// The rules.
    pub fn rules(&self) -> &'p [Rule] {
        self.rules
    }

    /// Rule `rule` compiled.
    pub fn compiled(&self, rule: usize) -> &CompiledRule<'p> {
        &self.compiled[rule]
    }

    /// Calls `f(rule index, match)` for every valid match of every rule in `x`, rules in order,
    /// until `f` breaks.
    pub fn for_each_match(&self, x: &CSet, f: &mut dyn FnMut(usize, &Match) -> ControlFlow<()>) -> ControlFlow<()> {
        for (i, c) in self.compiled.iter().enumerate() {
            c.for_each_match(x, &mut |m| f(i, m))?;
        }
        ControlFlow::Continue(())
    }

    /// Every valid match of every rule in `x`, flattened.
    pub fn all_matches(&self, x: &CSet) -> Vec<(usize, Box<[Part]>)> {
        let mut out = Vec::new();
        let _ = self.for_each_match(x, &mut |i, m| {
            out.push((i, self.flatten(i, m)));
            ControlFlow::Continue(())
        });
        out
    }

    /// The images of a match's parts, object type by object type.
    pub fn flatten(&self, rule: usize, m: &Match) -> Box<[Part]> {
        let _ = rule;
        m.morphism.components().iter().flat_map(|c| c.iter().copied()).collect()
    }

    /// The images of a homomorphism `L -> X` found by a search, flattened as [`Successors::flatten`].
    pub fn flatten_found(&self, rule: usize, a: &Assignment<'_>) -> Box<[Part]> {
        let lhs = &self.rules[rule].lhs();
        lhs.schema().obs().flat_map(|o| lhs.parts(o).map(move |x| a.get(o, x))).collect()
    }

    /// The image of one `L` part in a flat match.
    pub fn image(&self, rule: usize, images: &[Part], ob: ObId, x: Part) -> Part {
        images[self.shapes[rule].offsets[ob.idx()] + x as usize]
    }

    /// The value a flat match binds to variable `i` of attribute type `t` of the rule's `L`,
    /// read off the state `x` it lives in (`None` if no attribute of `L` holds it).
    pub fn var(&self, rule: usize, images: &[Part], x: &CSet, t: AttrTypeId, i: u32) -> Option<Value> {
        let (o, p, a) = self.shapes[rule].var_sources[t.idx()][i as usize]?;
        Some(x.attr(self.image(rule, images, o, p), a).clone())
    }

    /// Rebuilds a match from its flat images, reading variable bindings off `x`, and checks it
    /// (a few comparisons per part of `L`, nothing next to the rewrite that follows).
    ///
    /// # Panics
    /// If `images` are not [`Successors::flatten`] of a match of the rule in `x` (or
    /// [`Successors::map_images`] of one, carried along an isomorphism onto `x`): a caller's bug.
    pub fn unflatten(&self, rule: usize, images: &[Part], x: &CSet) -> Match {
        let r = &self.rules[rule];
        let shape = &self.shapes[rule];
        let s = r.lhs().schema();
        let components: Vec<Vec<Part>> = s
            .obs()
            .map(|o| {
                let off = shape.offsets[o.idx()];
                images[off..off + r.lhs().n_parts(o) as usize].to_vec()
            })
            .collect();
        let var_components = shape
            .var_sources
            .iter()
            .map(|vs| {
                vs.iter()
                    .enumerate()
                    .map(|(i, src)| match src {
                        Some((o, p, a)) => x.attr(components[o.idx()][*p as usize], *a).clone(),
                        None => Value::Var(i as u32),
                    })
                    .collect()
            })
            .collect();
        match Morphism::new(r.lhs(), x, components, var_components) {
            Ok(morphism) => Match { morphism },
            Err(e) => panic!("rule `{}`: images that are not a match in this state were unflattened: {e}", r.name),
        }
    }

    /// Rewrites `x` by a rule at a match that [`Successors::for_each_match`] found in `x`.
    ///
    /// # Errors
    /// As [`Rule::rewrite_found`] (only rules that compute attributes or have `forall`
    /// blocks can fail).
    pub fn apply(&self, x: &CSet, rule: usize, m: &Match) -> Result<Rewritten, RewriteError> {
        let mut rw = self.compiled[rule].rewrite(x, m)?;
        if let Some(c) = &self.closure {
            crate::derived::close_step(c, x, &mut rw);
        }
        Ok(rw)
    }

    /// Every successor of `x`: each valid match of each rule, flattened, with the rewrite. A
    /// match whose rewrite fails is not applicable and gives no successor (the match search
    /// rejects those it can foresee: merges of different values, failed computations, keys).
    pub fn all_successors(&self, x: &CSet) -> Vec<Successor> {
        self.successors_until(x, &mut || false)
    }

    /// [`Successors::all_successors`], asking `stop` before each match is rewritten: once it
    /// says yes, the successors made so far (a limit reached inside a huge expansion).
    pub fn successors_until(&self, x: &CSet, stop: &mut dyn FnMut() -> bool) -> Vec<Successor> {
        let mut out = Vec::new();
        let _ = self.for_each_match(x, &mut |i, m| {
            if stop() {
                return ControlFlow::Break(());
            }
            if let Ok(rw) = self.apply(x, i, m) {
                out.push((i, self.flatten(i, m), rw));
            }
            ControlFlow::Continue(())
        });
        out
    }
}

impl Successors<'_> {
    /// A flat match's images carried along a map of states (`phi` sends the state the match
    /// lives in to another).
    pub fn map_images(&self, rule: usize, images: &[Part], phi: &Morphism) -> Box<[Part]> {
        let r = &self.rules[rule];
        let shape = &self.shapes[rule];
        let mut out = images.to_vec();
        for o in r.lhs().schema().obs() {
            let off = shape.offsets[o.idx()];
            for x in 0..r.lhs().n_parts(o) as usize {
                out[off + x] = phi.at(o, images[off + x]);
            }
        }
        out.into_boxed_slice()
    }
}

//! Conditional effects of ground actions: the `forall` blocks of a rule, ground (Fast
//! Downward's semantics). Each block's extension of a ground action's match in the universe is
//! an effect with its own conditions (the block's facts, and fact sets its negative conditions
//! forbid), deletions and additions; all conditions are read in the state the action is
//! applied in, then every deletion is done before every addition, as the amalgamated rewrite
//! does (`catplan_core::amalgam`).
//!
//! Grounding grows the universe with a rule per block that keeps the block's whole pattern and
//! adds what the block adds (so that a block's extension is found even where its deletions
//! would break a gluing condition on their own: the amalgamated rule is checked as a whole).

use super::reach::{facts_of, RawAction, Universe};
use crate::bits::{clear_bit, has_bit, set_bit};
use crate::heuristic::relaxed::relaxed_rule;
use crate::rows::Rows;
use crate::successor::Successors;
use catplan_core::{CompiledRule, ObId, Part, Rule};
use std::ops::ControlFlow;

/// Where a ground task's rules have `forall` blocks: the rules grounding searches (the
/// problem's, then one growth rule per block) and which block each growth rule stands for.
pub(super) struct Growth {
    /// The problem's rules, then the growth rules.
    pub(super) rules: Vec<Rule>,
    /// Per growth rule: its rule and block.
    pub(super) block_of: Vec<(usize, usize)>,
}

impl Growth {
    /// The growth rules of `rules`' blocks (none if no rule has blocks).
    pub(super) fn new(rules: &[Rule]) -> Result<Growth, &'static str> {
        let mut out = Growth { rules: rules.to_vec(), block_of: Vec::new() };
        for (ri, r) in rules.iter().enumerate() {
            for (b, block) in r.blocks().iter().enumerate() {
                let br = block.rule();
                let (mut grow, _) =
                    relaxed_rule(br).map_err(|_| "a forall block's effect cannot be glued to its pattern")?;
                grow.monic = br.monic.clone();
                grow.shared = br.shared.clone();
                grow.guards = br.guards.clone();
                out.rules.push(grow);
                out.block_of.push((ri, b));
            }
        }
        Ok(out)
    }
}

/// The conditional effects of every ground action.
#[derive(Debug, Default)]
pub(crate) struct Conditional {
    /// Per action: its effects (indices of the rows below).
    pub(crate) of_action: Rows,
    /// Per effect: the fluents its condition needs.
    pub(crate) pre: Rows,
    /// Per effect: its forbidden fact sets (rows of the task's `forbidden`).
    pub(crate) nacs: Rows,
    /// Per effect: the fluents it deletes.
    pub(crate) del: Rows,
    /// Per effect: the fluents it adds.
    pub(crate) add: Rows,
}

/// One ground effect before it is filed under its action (the rule's ground action with these
/// flat images), in universe facts.
pub(super) struct Effect {
    pub(super) base: (u32, Box<[Part]>),
    pub(super) pre: Vec<u32>,
    pub(super) del: Vec<u32>,
    pub(super) add: Vec<u32>,
    pub(super) forbidden: Vec<Vec<u32>>,
}

/// The ground effects of the growth rules' actions `raw`: each with the ground action of its
/// rule whose match it extends, its deletions and the fact sets of its block's negative
/// conditions in the universe.
pub(super) fn effects(growth: &Growth, succ: &Successors<'_>, uni: &Universe, raw: &[RawAction]) -> Vec<Effect> {
    let n = growth.rules.len() - growth.block_of.len();
    let blocks: Vec<&Rule> = growth.block_of.iter().map(|&(ri, b)| growth.rules[ri].blocks()[b].rule()).collect();
    let compiled: Vec<CompiledRule<'_>> = blocks.iter().map(|r| r.compile()).collect();
    let mut out = Vec::new();
    for a in raw.iter().filter(|a| a.rule as usize >= n) {
        let vi = a.rule as usize - n;
        let (ri, b) = growth.block_of[vi];
        let base = &growth.rules[ri];
        let embed = base.blocks()[b].embed_l();
        let at = |o: ObId, p: Part| succ.image(a.rule as usize, &a.images, o, p);
        let s = base.lhs().schema();
        let images: Box<[Part]> =
            s.obs().flat_map(|o| base.lhs().parts(o).map(move |x| at(o, embed.at(o, x)))).collect();
        let block = blocks[vi];
        let del = s
            .obs()
            .filter(|o| uni.legs[o.idx()].is_some())
            .flat_map(|o| {
                block.lhs().parts(o).filter(move |&x| !block.is_kept(o, x)).map(move |x| uni.fact(o, at(o, x)))
            })
            .collect();
        let var = |t, i| succ.var(a.rule as usize, &a.images, &uni.u, t, i);
        let mut forbidden = Vec::new();
        for (index, nac) in block.nacs().iter().enumerate() {
            let _ = compiled[vi].for_each_nac_extension(&uni.u, &at, &var, index, &mut |e| {
                forbidden.push(facts_of(uni, &nac.n, &|o, p| e.get(o, p)));
                ControlFlow::Continue(())
            });
        }
        out.push(Effect { base: (ri as u32, images), pre: a.pre.clone(), del, add: a.add.clone(), forbidden });
    }
    out
}

impl Conditional {
    /// Files the effects under the actions `action_of` finds (by rule and flat images), with
    /// `fluents` turning universe facts into fluents and `forbidden` the task's fact sets (to
    /// which their negative conditions' sets are added); an effect whose negative condition
    /// always holds is left out.
    pub(super) fn new(
        effects: Vec<Effect>,
        n_actions: usize,
        action_of: &rustc_hash::FxHashMap<(u32, Box<[Part]>), usize>,
        fluents: &dyn Fn(&[u32]) -> Vec<u32>,
        forbidden: &mut Rows,
    ) -> Conditional {
        let mut c = Conditional::default();
        let mut by_action: Vec<Vec<u32>> = vec![Vec::new(); n_actions];
        for e in effects {
            let Some(&a) = action_of.get(&e.base) else { continue };
            let sets: Vec<Vec<u32>> = e.forbidden.iter().map(|f| fluents(f)).collect();
            if sets.iter().any(Vec::is_empty) {
                continue;
            }
            let first = forbidden.len() as u32;
            sets.iter().for_each(|set| forbidden.push(set.iter().copied()));
            c.nacs.push(first..forbidden.len() as u32);
            by_action[a].push(c.pre.len() as u32);
            c.pre.push(fluents(&e.pre));
            c.del.push(fluents(&e.del));
            c.add.push(fluents(&e.add));
        }
        for row in by_action {
            c.of_action.push(row);
        }
        c
    }

    /// Whether no action has conditional effects.
    pub(crate) fn is_empty(&self) -> bool {
        self.pre.len() == 0
    }

    /// The effects of action `a` whose conditions hold in `state`: their deletions go into
    /// `del` and additions into `add`; `forbids` says whether one of a row of fact sets holds.
    pub(crate) fn fire(
        &self,
        state: &[u64],
        a: usize,
        forbids: &dyn Fn(&[u32]) -> bool,
        del: &mut Vec<u32>,
        add: &mut Vec<u32>,
    ) {
        for &e in self.of_action.row(a) {
            let e = e as usize;
            if self.pre.row(e).iter().all(|&f| has_bit(state, f)) && !forbids(self.nacs.row(e)) {
                del.extend_from_slice(self.del.row(e));
                add.extend_from_slice(self.add.row(e));
            }
        }
    }
}

/// Deletes, then adds (an atom both deleted and added stays, as in STRIPS and PDDL).
pub(super) fn write(out: &mut [u64], del: &[u32], add: &[u32]) {
    for &f in del {
        clear_bit(out, f);
    }
    for &f in add {
        set_bit(out, f);
    }
}

//! The real steps of `forall` blocks' relaxed actions, for preferred operators.
//!
//! In the relaxation each block is an action of its own ([`super::view`]): its rule extended
//! by the block's pattern. A relaxed plan that uses only a block's action (a conditional
//! effect) still names a real step: the block rule's match restricted along the block's
//! `L -> L_b` is a match of the block's rule, whose real step is the one to prefer. Each block
//! action therefore names its base rule's relaxed action at that restriction; where the
//! relaxation did not ground that one (goal relevance leaves out a base that adds nothing
//! relevant itself), the first block action at the restriction stands for it, and the base
//! rule's real matches are looked up there too.

use super::{FactTable, Relaxation};
use catplan_core::Rule;
use smallvec::SmallVec;

/// Per relaxed action, what it names as a preferred operator; per rule of the problem, the
/// block action standing for a base action the relaxation has not.
#[derive(Debug, Default)]
pub(super) struct BlockBases {
    /// Per relaxed action: the action naming its real step (`u32::MAX`: itself).
    pub(super) named: Vec<u32>,
    /// Per rule of the problem: by the facts keying a base action, the block action standing
    /// for it.
    pub(super) stand_in: Vec<FactTable<u32>>,
}

impl BlockBases {
    /// The base actions of `relax`'s block actions, `rules` the problem's rules (with their
    /// blocks) and `first_block` the view's index of each rule's first block.
    pub(super) fn new(relax: &Relaxation, rules: &[Rule], first_block: &[usize]) -> BlockBases {
        let mut out =
            BlockBases { named: vec![u32::MAX; relax.n_pre.len()], stand_in: vec![FactTable::default(); rules.len()] };
        let mut block_of: Vec<Option<(usize, usize)>> = Vec::new();
        for (ri, r) in rules.iter().enumerate() {
            for b in 0..r.blocks().len() {
                let v = first_block[ri] + b;
                block_of.resize(block_of.len().max(v + 1), None);
                block_of[v] = Some((ri, b));
            }
        }
        for a in 0..relax.costs.first_goal {
            let v = relax.action_rule[a] as usize;
            let Some(&Some((ri, b))) = block_of.get(v) else { continue };
            let (bp, facts) = (&relax.parts[v], relax.action_facts.row(a));
            // Split block rules keep no whole match.
            if bp.key.len() != bp.flat.len() || facts.len() != bp.flat.len() {
                continue;
            }
            let embed = rules[ri].blocks()[b].embed_l();
            let base = &relax.parts[ri];
            let key: SmallVec<[u32; 16]> = base
                .key
                .iter()
                .map(|&i| {
                    let (o, x) = base.flat[i];
                    facts[relax.offsets[v][o.idx()] + embed.at(o, x) as usize]
                })
                .collect();
            let named = match relax.action_index[ri].get(key.as_slice()) {
                Some(&base_action) => base_action,
                None => *out.stand_in[ri].entry(key.as_slice().into()).or_insert(a as u32),
            };
            out.named[a] = named;
        }
        out
    }

    /// What relaxed action `a` names as a preferred operator.
    pub(super) fn name(&self, a: u32) -> u32 {
        match self.named.get(a as usize) {
            Some(&n) if n != u32::MAX => n,
            _ => a,
        }
    }
}

//! The relaxed goal's matches: every match of the goal pattern in the universe (pins
//! respected, pinned-away matches left out), each with the facts it needs and the facts its
//! forbidden-fact blocks forbid ([`super::goal_absence`]).

use super::goal_absence::GoalAbsence;
use super::numeric::Numeric;
use super::{tops, PinForbid};
use crate::goal::with_pin_labels;
use crate::problem::Goal;
use catplan_core::{CSet, HomOptions, SearchPlan};
use rustc_hash::FxHashSet;
use std::ops::ControlFlow;

/// A relaxed goal match: the facts it needs (sorted) and the facts it forbids (sorted).
pub(super) type GoalMatch = (Box<[u32]>, Vec<u32>);

/// What the goal's matches are read from: the universe, its facts, and the goal's `forbid`
/// blocks the relaxation reads.
pub(super) struct GoalMatches<'a> {
    pub(super) u: &'a CSet,
    pub(super) gid: &'a [Vec<u32>],
    pub(super) pinned_away: &'a [PinForbid],
    pub(super) absences: &'a [GoalAbsence],
}

impl GoalMatches<'_> {
    /// The distinct matches of `goal`, with their numeric conditions from `numeric` (numbered
    /// from `n_facts` on).
    pub(super) fn find(&self, goal: &Goal, mut numeric: Option<&mut Numeric>, n_facts: &mut u32) -> Vec<GoalMatch> {
        let (u, gid) = (self.u, self.gid);
        let gp = with_pin_labels(&goal.pattern, &goal.pins);
        let gplan = SearchPlan::compile(&gp, &HomOptions { labels: true, ..Default::default() }, &[]);
        let gtops = tops(&gp);
        let mut seen: FxHashSet<GoalMatch> = FxHashSet::default();
        let mut out = Vec::new();
        let _ = gplan.run(u, &[], None, &mut |a| {
            let away = |f: &PinForbid| f.iter().all(|(o, x, l)| u.label(*o, a.get(*o, *x)) == Some(&**l));
            if self.pinned_away.iter().any(away) {
                return ControlFlow::Continue(());
            }
            let mut needs: Vec<u32> = gtops.iter().map(|&(o, x)| gid[o.idx()][a.get(o, x) as usize]).collect();
            if let Some(n) = numeric.as_deref_mut() {
                needs.extend(n.goal(&|o, x| a.get(o, x), n_facts));
            }
            needs.sort_unstable();
            needs.dedup();
            let at = |o, x| a.get(o, x);
            let mut forbids: Vec<u32> = self
                .absences
                .iter()
                .filter_map(|b| Some(gid[b.ob().idx()][b.fact_at(u, &gp, &at)? as usize]))
                .collect();
            forbids.sort_unstable();
            forbids.dedup();
            let m = (needs.into(), forbids);
            if seen.insert(m.clone()) {
                out.push(m);
            }
            ControlFlow::Continue(())
        });
        out
    }
}

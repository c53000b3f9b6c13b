//! Relaxed reachability without some facts' achievers: what the relaxation reaches from the
//! start when no action may add a given landmark (the possible first achievers of a
//! landmark are the achievers whose preconditions this reaches).

use crate::heuristic::relaxed::{Relaxation, Rows, UNKNOWN_FACT};

/// Reusable buffers for reachability sweeps over one relaxation, and each fact's achievers.
pub(crate) struct Reach<'a> {
    relax: &'a Relaxation,
    /// Per fact: the ground actions that add it.
    achievers: Rows,
    /// The facts holding at the start (negated facts whose fact does not hold included).
    start: Vec<u32>,
    reached: Vec<bool>,
    unsat: Vec<u32>,
    blocked: Vec<bool>,
    stack: Vec<u32>,
}

impl<'a> Reach<'a> {
    /// Sweeps over `relax`.
    pub(crate) fn new(relax: &'a Relaxation) -> Reach<'a> {
        let (n_facts, n_actions) = (relax.size().0 + 1, relax.size().1);
        let mut adds = Rows::new();
        (0..n_actions).for_each(|a| adds.push(relax.adds(a).iter().copied()));
        let mut start: Vec<u32> =
            relax.init_facts().iter().flat_map(|c| c.iter().copied()).filter(|&f| f != UNKNOWN_FACT).collect();
        start.extend(relax.negated_at_start());
        start.sort_unstable();
        start.dedup();
        Reach {
            relax,
            achievers: adds.transpose(n_facts),
            start,
            reached: vec![false; n_facts],
            unsat: vec![0; n_actions],
            blocked: vec![false; n_actions],
            stack: Vec::new(),
        }
    }

    /// The ground actions that add fact `f`.
    pub(crate) fn achievers(&self, f: u32) -> &[u32] {
        self.achievers.row(f as usize)
    }

    /// Whether fact `f` holds at the start.
    pub(crate) fn at_start(&self, f: u32) -> bool {
        self.start.binary_search(&f).is_ok()
    }

    /// The facts the relaxation reaches from the start with every achiever of `facts`
    /// left out (those facts themselves unreached unless they hold at the start).
    pub(crate) fn without(&mut self, facts: &[u32]) -> &[bool] {
        let relax = self.relax;
        for &f in facts {
            self.achievers.row(f as usize).iter().for_each(|&a| self.blocked[a as usize] = true);
        }
        self.reached.fill(false);
        for (a, u) in self.unsat.iter_mut().enumerate() {
            *u = relax.needs(a).len() as u32;
        }
        self.stack.clear();
        for i in 0..self.start.len() {
            self.mark(self.start[i]);
        }
        for &a in relax.no_pre() {
            self.fire(a);
        }
        while let Some(f) = self.stack.pop() {
            for &a in relax.needed_by(f) {
                self.unsat[a as usize] -= 1;
                if self.unsat[a as usize] == 0 {
                    self.fire(a);
                }
            }
        }
        for &f in facts {
            self.achievers.row(f as usize).iter().for_each(|&a| self.blocked[a as usize] = false);
        }
        &self.reached
    }

    /// Adds an action's effects, unless it is left out.
    fn fire(&mut self, a: u32) {
        if !self.blocked[a as usize] {
            for &g in self.relax.adds(a as usize) {
                self.mark(g);
            }
        }
    }

    /// Marks a fact reached, to be swept from.
    fn mark(&mut self, f: u32) {
        if !std::mem::replace(&mut self.reached[f as usize], true) {
            self.stack.push(f);
        }
    }
}

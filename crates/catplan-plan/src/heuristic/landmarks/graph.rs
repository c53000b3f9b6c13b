//! The landmark graph: landmarks (a fact, or a disjunction of facts of which every plan
//! reaches one) and orderings between them, as Fast Downward's landmark factories build it.

use rustc_hash::FxHashMap;

/// How strongly one landmark is ordered before another (weakest first, as Fast Downward
/// ranks them).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Order {
    /// Reaching the second before the first would force undoing it (Hoffmann, Porteous and
    /// Sebastia's reasonable orderings): a hint, not a law of every plan.
    Reasonable,
    /// Every plan reaches the first before the second.
    Natural,
    /// The first holds just before the second is first reached.
    GreedyNecessary,
}

/// Landmarks and their orderings.
#[derive(Clone, Debug, Default)]
pub(crate) struct Graph {
    /// Per landmark: its facts, sorted (one for a fact landmark); empty once removed.
    facts: Vec<Box<[u32]>>,
    /// Per landmark: whether the goal needs it where it stops holding.
    goal: Vec<bool>,
    /// Per landmark: the landmarks ordered before it, and how.
    parents: Vec<FxHashMap<u32, Order>>,
    /// Per landmark: the landmarks ordered after it, and how.
    children: Vec<FxHashMap<u32, Order>>,
    /// Per fact: its fact landmark.
    simple: FxHashMap<u32, u32>,
    /// Per fact: the disjunctive landmark it is in.
    disjunct: FxHashMap<u32, u32>,
}

impl Graph {
    /// The number of landmark slots (removed ones included).
    pub(crate) fn slots(&self) -> usize {
        self.facts.len()
    }

    /// Landmark `i`'s facts (empty if removed).
    pub(crate) fn facts(&self, i: u32) -> &[u32] {
        &self.facts[i as usize]
    }

    /// Whether landmark `i` is a disjunction of several facts.
    pub(crate) fn is_disjunctive(&self, i: u32) -> bool {
        self.facts[i as usize].len() > 1
    }

    /// Whether landmark `i` was removed.
    pub(crate) fn is_removed(&self, i: u32) -> bool {
        self.facts[i as usize].is_empty()
    }

    /// Whether the goal needs landmark `i`.
    pub(crate) fn is_goal(&self, i: u32) -> bool {
        self.goal[i as usize]
    }

    /// Marks landmark `i` as needed by the goal.
    pub(crate) fn set_goal(&mut self, i: u32) {
        self.goal[i as usize] = true;
    }

    /// The landmarks ordered before `i`.
    pub(crate) fn parents(&self, i: u32) -> &FxHashMap<u32, Order> {
        &self.parents[i as usize]
    }

    /// The landmarks ordered after `i`.
    pub(crate) fn children(&self, i: u32) -> &FxHashMap<u32, Order> {
        &self.children[i as usize]
    }

    /// The fact landmark of `f`, if there is one.
    pub(crate) fn simple(&self, f: u32) -> Option<u32> {
        self.simple.get(&f).copied()
    }

    /// The disjunctive landmark that holds `f`, if there is one.
    pub(crate) fn disjunctive_of(&self, f: u32) -> Option<u32> {
        self.disjunct.get(&f).copied()
    }

    /// Adds a landmark of `facts` (sorted, none in another landmark) and returns its number.
    pub(crate) fn add(&mut self, facts: Box<[u32]>) -> u32 {
        let i = self.facts.len() as u32;
        let index = if facts.len() == 1 { &mut self.simple } else { &mut self.disjunct };
        for &f in facts.iter() {
            index.insert(f, i);
        }
        self.facts.push(facts);
        self.goal.push(false);
        self.parents.push(FxHashMap::default());
        self.children.push(FxHashMap::default());
        i
    }

    /// Removes landmark `i` with its orderings.
    pub(crate) fn remove(&mut self, i: u32) {
        for f in std::mem::take(&mut self.facts[i as usize]).iter() {
            self.simple.remove(f).filter(|&j| j != i).map(|j| self.simple.insert(*f, j));
            self.disjunct.remove(f).filter(|&j| j != i).map(|j| self.disjunct.insert(*f, j));
        }
        for (p, _) in std::mem::take(&mut self.parents[i as usize]) {
            self.children[p as usize].remove(&i);
        }
        for (c, _) in std::mem::take(&mut self.children[i as usize]) {
            self.parents[c as usize].remove(&i);
        }
    }

    /// Orders `from` before `to`, keeping the stronger of this and an ordering already
    /// there; a reasonable ordering against an existing one the other way is left out.
    pub(crate) fn order(&mut self, from: u32, to: u32, kind: Order) {
        if from == to || (kind == Order::Reasonable && self.parents[from as usize].contains_key(&to)) {
            return;
        }
        let old = self.children[from as usize].get(&to).copied();
        if old.is_some_and(|o| o >= kind) {
            return;
        }
        self.children[from as usize].insert(to, kind);
        self.parents[to as usize].insert(from, kind);
    }

    /// The orderings, as (before, after, kind).
    pub(crate) fn orderings(&self) -> impl Iterator<Item = (u32, u32, Order)> + '_ {
        self.children.iter().enumerate().flat_map(|(i, c)| c.iter().map(move |(&j, &k)| (i as u32, j, k)))
    }

    /// The graph without the landmarks `drop` names (an ordering through a dropped one
    /// becomes a natural ordering of its neighbours), the others renumbered in order.
    pub(crate) fn without(mut self, drop: impl Fn(u32) -> bool) -> Graph {
        let gone: Vec<u32> = (0..self.slots() as u32).filter(|&i| !self.is_removed(i) && drop(i)).collect();
        for &i in &gone {
            let before: Vec<u32> = self.parents[i as usize].keys().copied().collect();
            let after: Vec<u32> = self.children[i as usize].keys().copied().collect();
            for &p in &before {
                for &c in &after {
                    self.order(p, c, Order::Natural);
                }
            }
            self.remove(i);
        }
        let mut out = Graph::default();
        let mut new_id = vec![u32::MAX; self.slots()];
        for i in (0..self.slots() as u32).filter(|&i| !self.is_removed(i)) {
            new_id[i as usize] = out.add(self.facts[i as usize].clone());
            out.goal[new_id[i as usize] as usize] = self.goal[i as usize];
        }
        for (a, b, k) in self.orderings() {
            out.order(new_id[a as usize], new_id[b as usize], k);
        }
        out
    }
}

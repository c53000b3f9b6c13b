//! The values of a ground state that change: one slot per element and attribute that some rule
//! changes, holding the id of its value in a pool of distinct values (so that states compare
//! and hash exactly, as C-sets do: `Int`, `Float` by its bits, strings). A ground action's
//! value part is what its rule's match asks of changing values (constants, one variable on
//! several of them, guards) and what its rewrite writes (values `R` gives, updates), with the
//! variables replaced by slots and by the constants of the frame; checked and computed at
//! apply time with the core's evaluator, so a computation that fails makes the action not
//! applicable, as on C-sets.

use super::frame::{given, reads_slots};
use catplan_core::{AttrId, AttrTypeId, CSet, Expr, ObId, Part, Rule, Schema, Value};
use hashbrown::HashTable;
use rustc_hash::FxHasher;
use std::hash::{Hash, Hasher};

/// The slot number a variable without a source reads (it has no value, as on C-sets).
const UNBOUND: u32 = u32::MAX;

/// Where a pattern's variable gets its value: an attribute that never changes (read once when
/// grounding), one that changes (a slot), or nothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Source {
    Const(ObId, Part, AttrId),
    Slot(ObId, Part, AttrId),
    Unbound,
}

/// Per attribute type, per variable of `pattern`: its source, an attribute that never changes
/// where there is one.
pub(crate) fn var_sources(pattern: &CSet, changing: &[bool]) -> Vec<Vec<Source>> {
    let s = pattern.schema();
    let mut sources: Vec<Vec<Source>> =
        s.attrtypes().map(|t| vec![Source::Unbound; pattern.n_vars(t) as usize]).collect();
    for a in s.attrs() {
        let (o, t) = (s.attr(a).dom, s.attr_codom(a));
        for p in pattern.parts(o) {
            let Value::Var(i) = pattern.attr(p, a) else { continue };
            let Some(cur) = sources[t.idx()].get_mut(*i as usize) else { continue };
            match (*cur, changing[a.idx()]) {
                (Source::Unbound, true) => *cur = Source::Slot(o, p, a),
                (Source::Unbound | Source::Slot(..), false) => *cur = Source::Const(o, p, a),
                _ => {}
            }
        }
    }
    sources
}

/// The slots: per changing attribute, one per element of its object type.
#[derive(Clone, Debug, Default)]
pub(crate) struct Slots {
    /// Per attribute: its first slot, `u32::MAX` if it never changes.
    first: Vec<u32>,
    /// Per slot: its attribute and element.
    pub(crate) of: Vec<(AttrId, Part)>,
}

impl Slots {
    /// The slots of the changing attributes of the elements of `init`.
    pub(crate) fn new(s: &Schema, init: &CSet, changing: &[bool]) -> Slots {
        let mut slots = Slots { first: vec![u32::MAX; s.attrs().len()], of: Vec::new() };
        for a in s.attrs().filter(|a| changing[a.idx()]) {
            slots.first[a.idx()] = slots.of.len() as u32;
            slots.of.extend(init.parts(s.attr(a).dom).map(|p| (a, p)));
        }
        slots
    }

    /// The slot of attribute `a` of element `p`.
    pub(crate) fn slot(&self, a: AttrId, p: Part) -> u32 {
        self.first[a.idx()] + p
    }

    /// The number of slots.
    pub(crate) fn len(&self) -> usize {
        self.of.len()
    }
}

/// Distinct values, each with an id.
#[derive(Clone, Debug, Default)]
pub(crate) struct Pool {
    values: Vec<Value>,
    table: HashTable<u32>,
}

fn hash_value(v: &Value) -> u64 {
    let mut h = FxHasher::default();
    v.hash(&mut h);
    h.finish()
}

impl Pool {
    /// The id of `v`, added if new.
    pub(crate) fn intern(&mut self, v: Value) -> u32 {
        let h = hash_value(&v);
        if let Some(&id) = self.table.find(h, |&id| self.values[id as usize] == v) {
            return id;
        }
        let id = self.values.len() as u32;
        self.values.push(v);
        let values = &self.values;
        self.table.insert_unique(h, id, |&id| hash_value(&values[id as usize]));
        id
    }

    /// The value with an id.
    pub(crate) fn get(&self, id: u32) -> &Value {
        &self.values[id as usize]
    }

    /// The bytes the pool takes (roughly).
    pub(crate) fn bytes(&self) -> usize {
        self.values.capacity() * std::mem::size_of::<Value>() + self.table.capacity() * 5
    }
}

/// A condition on a state's values.
#[derive(Clone, Debug)]
pub(crate) enum Cond {
    /// A guard over slots (`Expr::Var(_, slot)`) and constants holds.
    Holds(Expr),
    /// A slot holds the value with this id.
    Is(u32, u32),
    /// Two slots hold one value.
    Same(u32, u32),
}

/// The value part of a ground action (or, without writes, of a goal instance).
#[derive(Clone, Debug, Default)]
pub(crate) struct ValueOps {
    pub(crate) conds: Vec<Cond>,
    /// New values of slots, computed from the old values, written in order.
    pub(crate) writes: Vec<(u32, Expr)>,
}

/// What a rule or goal pattern asks of and does to changing values, before grounding.
#[derive(Debug)]
pub(crate) struct PatternValues {
    sources: Vec<Vec<Source>>,
    /// Changing values the pattern asks for beyond binding its variables: element, attribute,
    /// and a constant or a variable (one bound elsewhere).
    checks: Vec<(ObId, Part, AttrId, Value)>,
    guards: Vec<Expr>,
    /// Per written value: the pattern element, its attribute, the new value over the pattern's
    /// variables.
    writes: Vec<(ObId, Part, AttrId, Expr)>,
}

impl PatternValues {
    /// A pattern's checks of changing values, with `guards` over its variables.
    pub(crate) fn of_pattern(pattern: &CSet, changing: &[bool], guards: &[Expr]) -> PatternValues {
        let s = pattern.schema();
        let sources = var_sources(pattern, changing);
        let mut checks = Vec::new();
        for a in s.attrs().filter(|a| changing[a.idx()]) {
            let (o, t) = (s.attr(a).dom, s.attr_codom(a));
            for p in pattern.parts(o) {
                let v = pattern.attr(p, a);
                let own =
                    matches!(v, Value::Var(i) if sources[t.idx()].get(*i as usize) == Some(&Source::Slot(o, p, a)));
                if !own {
                    checks.push((o, p, a, v.clone()));
                }
            }
        }
        PatternValues { sources, checks, guards: guards.to_vec(), writes: Vec::new() }
    }

    /// A rule's value part: its match's checks, the guards that read changing values, the
    /// values `R` gives kept elements and the updates; `None` if an update writes an element
    /// the rule creates (no ground form).
    pub(crate) fn of_rule(rule: &Rule, changing: &[bool]) -> Option<PatternValues> {
        let mut pv = PatternValues::of_pattern(rule.lhs(), changing, &rule.guards);
        pv.guards.retain(|g| reads_slots(g, &pv.sources));
        let s = rule.lhs().schema();
        for a in s.attrs().filter(|a| changing[a.idx()]) {
            let (o, t) = (s.attr(a).dom, s.attr_codom(a));
            for k in rule.glue().parts(o) {
                let value = match given(rule, o, k, a) {
                    None => continue,
                    Some(Value::Var(i)) if pv.source(t, i) == Source::Unbound => continue,
                    Some(Value::Var(i)) => Expr::Var(t, i),
                    Some(c) => Expr::Const(c),
                };
                pv.writes.push((o, rule.l().at(o, k), a, value));
            }
        }
        for u in &rule.updates {
            let k = rule.glue().parts(u.ob).find(|&k| rule.r().at(u.ob, k) == u.part)?;
            pv.writes.push((u.ob, rule.l().at(u.ob, k), u.attr, u.expr.clone()));
        }
        Some(pv)
    }

    /// The attributes the pattern's rule writes.
    pub(crate) fn written(&self) -> impl Iterator<Item = AttrId> + '_ {
        self.writes.iter().map(|w| w.2)
    }

    fn source(&self, t: AttrTypeId, i: u32) -> Source {
        self.sources[t.idx()].get(i as usize).copied().unwrap_or(Source::Unbound)
    }

    /// The ground value part at a match (`at`: the image of each pattern element; `init`: the
    /// frame's constant values), or `None` where it can never hold.
    pub(crate) fn ground(
        &self,
        at: &dyn Fn(ObId, Part) -> Part,
        init: &CSet,
        slots: &Slots,
        pool: &mut Pool,
    ) -> Option<ValueOps> {
        let var = |t: AttrTypeId, i: u32| match self.source(t, i) {
            Source::Const(o, x, a) => Expr::Const(init.attr(at(o, x), a).clone()),
            Source::Slot(o, x, a) => Expr::Var(t, slots.slot(a, at(o, x))),
            Source::Unbound => Expr::Var(t, UNBOUND),
        };
        let mut ops = ValueOps::default();
        for &(o, x, a, ref want) in &self.checks {
            let slot = slots.slot(a, at(o, x));
            let want = match want {
                Value::Var(i) => var(init.schema().attr_codom(a), *i),
                c => Expr::Const(c.clone()),
            };
            match want {
                Expr::Const(c) => ops.conds.push(Cond::Is(slot, pool.intern(c))),
                Expr::Var(_, other) if other != slot => ops.conds.push(Cond::Same(slot, other)),
                _ => {}
            }
        }
        for g in &self.guards {
            let e = substitute(g, &var);
            if has_vars(&e) {
                ops.conds.push(Cond::Holds(e));
            } else if !e.holds(&|_, _| None) {
                return None;
            }
        }
        for (o, x, a, e) in &self.writes {
            let slot = slots.slot(*a, at(*o, *x));
            let e = substitute(e, &var);
            let e = if has_vars(&e) { e } else { Expr::Const(e.eval(&|_, _| None).ok()?) };
            if !matches!(e, Expr::Var(_, s) if s == slot) {
                ops.writes.push((slot, e));
            }
        }
        Some(ops)
    }
}

/// Whether an expression has variables.
fn has_vars(e: &Expr) -> bool {
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match e {
            Expr::Const(_) => {}
            Expr::Var(..) => return true,
            Expr::Unary(_, a) => stack.push(a),
            Expr::Binary(_, a, b) => stack.extend([&**a, &**b]),
        }
    }
    false
}

/// `e` with each variable replaced (expressions are as deep as the parser lets them be).
fn substitute(e: &Expr, var: &dyn Fn(AttrTypeId, u32) -> Expr) -> Expr {
    match e {
        Expr::Const(c) => Expr::Const(c.clone()),
        Expr::Var(t, i) => var(*t, *i),
        Expr::Unary(op, a) => Expr::Unary(*op, Box::new(substitute(a, var))),
        Expr::Binary(op, a, b) => Expr::Binary(*op, Box::new(substitute(a, var)), Box::new(substitute(b, var))),
    }
}

/// The value slots of a ground task: where they sit in a state, their initial values, and
/// the value parts of its actions, goal instances and avoided instances.
#[derive(Debug, Default)]
pub(crate) struct ValueLayer {
    pub(crate) slots: Slots,
    /// The values of the initial state and of the conditions (searches add to a copy).
    pub(crate) pool: Pool,
    /// The number of words of fact bits before the slots (two slots a word).
    pub(crate) bit_words: usize,
    /// Per action (empty without slots): its value part, if it has one.
    pub(crate) actions: Vec<Option<Box<ValueOps>>>,
    /// Per goal instance (empty without slots): its conditions.
    pub(crate) goal: Vec<Vec<Cond>>,
    /// Per avoided instance (empty without slots): its conditions.
    pub(crate) avoid: Vec<Vec<Cond>>,
    /// Per attribute: whether it changes.
    pub(crate) changing: Vec<bool>,
}

impl ValueLayer {
    /// The slots of the changing attributes of `init`'s elements, after `n_fluents` fact bits.
    pub(super) fn new(s: &Schema, init: &CSet, changing: Vec<bool>, n_fluents: usize) -> ValueLayer {
        let slots = Slots::new(s, init, &changing);
        ValueLayer { slots, bit_words: n_fluents.div_ceil(64), changing, ..ValueLayer::default() }
    }

    /// Whether there are slots.
    pub(crate) fn is_empty(&self) -> bool {
        self.slots.len() == 0
    }

    /// The words a state takes: its fact bits, then its slots.
    pub(crate) fn state_words(&self) -> usize {
        self.bit_words + self.slots.len().div_ceil(2)
    }

    /// The initial values written into `state`.
    pub(super) fn write_init(&mut self, init: &CSet, state: &mut [u64]) {
        for k in 0..self.slots.len() {
            let (a, p) = self.slots.of[k];
            let id = self.pool.intern(init.attr(p, a).clone());
            self.set_id(state, k as u32, id);
        }
    }

    /// The value id in slot `k` of `state`.
    pub(crate) fn id(&self, state: &[u64], k: u32) -> u32 {
        (state[self.bit_words + k as usize / 2] >> (32 * (k % 2))) as u32
    }

    fn set_id(&self, state: &mut [u64], k: u32, id: u32) {
        let (w, shift) = (self.bit_words + k as usize / 2, 32 * (k % 2));
        state[w] = (state[w] & !(0xffff_ffff << shift)) | (u64::from(id) << shift);
    }

    /// The value of slot `k` in `state` (none for a variable without a source).
    fn value(&self, state: &[u64], pool: &Pool, k: u32) -> Option<Value> {
        (k != UNBOUND).then(|| pool.get(self.id(state, k)).clone())
    }

    /// Whether every condition holds in `state`.
    pub(crate) fn hold(&self, state: &[u64], pool: &Pool, conds: &[Cond]) -> bool {
        conds.iter().all(|c| match c {
            Cond::Holds(e) => e.holds(&|_, k| self.value(state, pool, k)),
            Cond::Is(k, id) => self.id(state, *k) == *id,
            Cond::Same(k, j) => self.id(state, *k) == self.id(state, *j),
        })
    }

    /// Whether every write of `ops` computes in `state`.
    pub(crate) fn computes(&self, state: &[u64], pool: &Pool, ops: &ValueOps) -> bool {
        ops.writes.iter().all(|(_, e)| e.eval(&|_, k| self.value(state, pool, k)).is_ok())
    }

    /// Writes the values `ops` computes from `state` into `out` (a copy of `state` so far);
    /// false if one fails to compute.
    pub(crate) fn write(&self, state: &[u64], pool: &mut Pool, ops: &ValueOps, out: &mut [u64]) -> bool {
        for (k, e) in &ops.writes {
            let Ok(v) = e.eval(&|_, j| self.value(state, pool, j)) else { return false };
            let id = pool.intern(v);
            self.set_id(out, *k, id);
        }
        true
    }
}

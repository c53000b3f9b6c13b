//! The numeric part of the relaxation: guards and updates on numbers seen by the estimates.
//!
//! The delete relaxation drops every attribute some rule changes ([`super::view`]). Where
//! those are numbers (`Int`, `Float`) of elements no rule creates, this module gives them
//! back as in the numeric-planning literature (Hoffmann's Metric-FF; Scala, Haslum, Thiébaux
//! and Ramirez's interval relaxation and numeric hmax): each *slot* (element × changing
//! number) holds an interval of values that only widens as the sweep goes on.
//!
//! - A guard or a goal `where` that reads a slot becomes a *condition*, a fact of its own
//!   that ground actions (and goal actions) need. A condition is reached, at the sweep's
//!   current cost, as soon as it may hold on the intervals ([`super::interval`]).
//! - An update becomes a numeric effect. `x := c` widens the interval to `c` at the action's
//!   effect cost. `x := x ± d` may be repeated: from the cost `e` at which an incrementing
//!   action is first applicable, `k` repetitions are counted reached at `e + k·w` with the
//!   interval's bound moved by `k·d`, taking the cheapest `w` and the largest `d` over the
//!   slot's incrementing actions (what numeric hmax counts for one action; with several it
//!   only reaches more, earlier). Anything else (`x := 2 * y`, strings) widens the slot to
//!   every value. Numbers of other kinds (strings, `Bool`) stay dropped: a condition reading
//!   them may always hold.
//!
//! Why hmax stays admissible: by induction along any real plan, every value a slot takes
//! after a prefix of cost `c` lies in the interval the sweep holds at cost `c` (an assigned
//! value is added at the assigning action's cost; `k` increments by actions each first
//! applicable from `e` on cost at least `k·w_min`, and each adds at most `d_max`), so every
//! guard the plan passes is reached no later than the real step, as facts are. An
//! infinite estimate is therefore still a proof that no plan exists: a goal `where ?e >= 9`
//! for a battery that never holds more than 8 is a dead end everywhere.
//!
//! Each distinct set of numeric effects (at one cost) is a fact its ground actions add: the
//! sweep reaches it at the cheapest of them and applies the set then, so numbers cost the
//! sweep nothing per action. Rules that write a tracked number are grounded at every match
//! (`relevance.rs`): any condition may need them.
//!
//! The numeric part is built only where every element type with attributes is one no rule
//! creates, and no rule has `forall` blocks (elsewhere the numbers stay dropped, as before).

use super::interval::{may_hold, Range};
use super::{FactCols, Queue, UNKNOWN_FACT};
use crate::ground::frame::changing_attrs;
use crate::ground::values::{Cond, PatternValues, Pool, Slots};
use crate::problem::Problem;
use catplan_core::{AttrId, BinOp, CSet, Expr, ObId, Part, Value, ValueType};
use rustc_hash::FxHashMap;

/// A state's value of a tracked number: the attribute, the element (its part in the initial
/// state) and the value.
pub(crate) type Reading = (AttrId, Part, f64);

/// Repetitions of one slot's increments past this many per sweep count as unbounded (sound:
/// the interval only grows).
const MAX_TICKS: f64 = 4096.0;

/// What a ground action does to a slot.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Effect {
    /// `x := c`.
    Assign(f64),
    /// `x := x + d`.
    Inc(f64),
    /// Anything else: every value.
    Any,
}

/// A slot's repeated increments in one direction during a sweep.
#[derive(Clone, Copy, Debug)]
struct Rate {
    /// The cost from which some incrementing action is applicable.
    from: f64,
    /// The cheapest such action's cost.
    step: f64,
    /// The largest amount one application moves the bound by.
    amount: f64,
    /// The action that supplies the repetitions (for relaxed plans).
    by: u32,
    /// Repetitions counted so far.
    k: f64,
    /// The cost of the next repetition, if one is queued.
    next: f64,
}

impl Rate {
    const IDLE: Rate =
        Rate { from: f64::INFINITY, step: f64::INFINITY, amount: 0.0, by: u32::MAX, k: 0.0, next: f64::INFINITY };
}

/// Something that happens to a slot at a cost, queued with the facts.
#[derive(Clone, Copy, Debug)]
enum Event {
    /// The interval grows to take in `[lo, hi]` (an empty one for one side only).
    Widen { slot: u32, lo: f64, hi: f64, by: u32 },
    /// The next repetition of the increments (`up`) or decrements.
    Tick { slot: u32, up: bool },
}

/// Where the sweep keeps what facts cost and which action reached them.
pub(super) struct Reach<'a> {
    pub(super) cost: &'a mut [f64],
    pub(super) achiever: &'a mut [u32],
    pub(super) queue: &'a mut Queue,
}

/// The numeric relaxation of a problem: its slots, conditions and numeric effects, and the
/// intervals of one sweep.
#[derive(Debug)]
pub(crate) struct Numeric {
    slots: Slots,
    pool: Pool,
    /// Per rule: what its matches ask of and write to changing values.
    rules: Vec<PatternValues>,
    goal: PatternValues,
    /// The initial state with its values (for the attributes that never change).
    init: CSet,
    /// Per attribute: whether its values are tracked (a changing number).
    tracked: Vec<bool>,
    /// Per type: the fact of its first initial element (the others follow in part order).
    fact_base: Vec<u32>,
    /// The conditions, each a fact of the relaxation.
    conds: Vec<Cond>,
    cond_fact: Vec<u32>,
    cond_slots: Vec<Vec<u32>>,
    cond_index: FxHashMap<String, u32>,
    /// Per slot: the conditions that read it.
    readers: Vec<Vec<u32>>,
    /// The distinct sets of numeric effects `(slot, effect)` of ground actions at one cost
    /// (few: every move drains the one battery), with an index by their text. Each set is a
    /// fact its actions add (the sweep reaches it at the cheapest of them and then applies
    /// the set, [`Numeric::effects_reached`]), so the sweep pays nothing per action for them.
    effect_sets: Vec<Box<[(u32, Effect)]>>,
    effect_index: FxHashMap<String, u32>,
    set_fact: Vec<u32>,
    /// From [`Numeric::finish`] on, per fact: its effect set (`u32::MAX`: none).
    fact_set: Vec<u32>,
    /// The first queue id of an event (ids below are facts).
    event_base: u32,
    // One sweep.
    readings: Vec<Reading>,
    base: Vec<(f64, f64)>,
    up: Vec<Rate>,
    down: Vec<Rate>,
    events: Vec<Event>,
    reached: Vec<bool>,
}

/// A number's value as a float, if it is one.
fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Int(i) => Some(*i as f64),
        Value::Float(f) => Some(*f),
        _ => None,
    }
}

impl Numeric {
    /// The numeric relaxation of `problem` from its initial state `init` (with values), or
    /// `None` where no rule changes a number or the problem is outside what it treats (see the
    /// module's doc).
    pub(crate) fn new(problem: &Problem, init: &CSet) -> Option<Numeric> {
        let s = &problem.schema;
        let changing = changing_attrs(problem);
        let number_type = |a: AttrId| matches!(s.attrtype(s.attr_codom(a)).ty, ValueType::Int | ValueType::Float);
        let tracked: Vec<bool> = s.attrs().map(|a| changing[a.idx()] && number_type(a)).collect();
        if !tracked.contains(&true) || problem.rules.iter().any(|r| !r.blocks().is_empty()) {
            return None;
        }
        let creates = |o: ObId| {
            problem.rules.iter().any(|r| r.rhs().parts(o).any(|p| !r.glue().parts(o).any(|k| r.r().at(o, k) == p)))
        };
        if s.obs().any(|o| !s.attrs_of(o).is_empty() && creates(o)) {
            return None;
        }
        let rules = problem.rules.iter().map(|r| PatternValues::of_rule(r, &changing)).collect::<Option<Vec<_>>>()?;
        let goal = PatternValues::of_pattern(&problem.goal.pattern, &changing, &problem.goal.guards);
        let slots = Slots::new(s, init, &changing);
        let mut fact_base = Vec::new();
        let mut n = 0;
        for o in s.obs() {
            fact_base.push(n);
            n += init.n_parts(o);
        }
        let n_slots = slots.len();
        Some(Numeric {
            slots,
            pool: Pool::default(),
            rules,
            goal,
            init: init.clone(),
            tracked,
            fact_base,
            conds: Vec::new(),
            cond_fact: Vec::new(),
            cond_slots: Vec::new(),
            cond_index: FxHashMap::default(),
            readers: vec![Vec::new(); n_slots],
            effect_sets: Vec::new(),
            effect_index: FxHashMap::default(),
            set_fact: Vec::new(),
            fact_set: Vec::new(),
            event_base: u32::MAX,
            readings: Vec::new(),
            base: vec![(0.0, 0.0); n_slots],
            up: vec![Rate::IDLE; n_slots],
            down: vec![Rate::IDLE; n_slots],
            events: Vec::new(),
            reached: Vec::new(),
        })
    }

    /// Per rule: whether it writes a tracked number (all its matches are then grounded: a
    /// condition anywhere may need them).
    pub(crate) fn writers(&self) -> Vec<bool> {
        self.rules.iter().map(|pv| pv.written().any(|a| self.tracked[a.idx()])).collect()
    }

    /// Per rule: whether its matches have a numeric part (such rules are not split).
    pub(crate) fn numeric_rules(&self, problem: &Problem) -> Vec<bool> {
        let writers = self.writers();
        problem.rules.iter().zip(writers).map(|(r, w)| w || !r.guards.is_empty()).collect()
    }

    /// Whether slot `k` is tracked.
    fn is_tracked(&self, k: u32) -> bool {
        (k as usize) < self.slots.len() && self.tracked[self.slots.of[k as usize].0.idx()]
    }

    /// The conditions of a ground action of rule `rule` costing `cost` at a match (`at`: the
    /// image of each `L` part), as facts, and the fact of its numeric effects if it has any
    /// (new facts numbered from `n_facts`).
    pub(crate) fn action(
        &mut self,
        rule: usize,
        cost: f64,
        at: &dyn Fn(ObId, Part) -> Part,
        n_facts: &mut u32,
    ) -> (Vec<u32>, Option<u32>) {
        let Some(ops) = self.rules[rule].ground(at, &self.init, &self.slots, &mut self.pool) else {
            return (vec![self.intern(Cond::Holds(Expr::Const(Value::Bool(false))), n_facts)], None);
        };
        let effects: Vec<(u32, Effect)> = ops
            .writes
            .iter()
            .filter(|(k, _)| self.is_tracked(*k))
            .filter_map(|(k, e)| Some((*k, effect(*k, e)?)))
            .collect();
        let set_fact = (!effects.is_empty()).then(|| {
            let key = format!("{effects:?} at {cost}");
            let next = self.effect_sets.len() as u32;
            let set = *self.effect_index.entry(key).or_insert(next);
            if set == next {
                self.effect_sets.push(effects.into());
                self.set_fact.push(*n_facts);
                *n_facts += 1;
            }
            self.set_fact[set as usize]
        });
        (ops.conds.into_iter().filter_map(|c| self.condition(c, n_facts)).collect(), set_fact)
    }

    /// The conditions of a goal match (`at`: the image of each goal part), as facts.
    pub(crate) fn goal(&mut self, at: &dyn Fn(ObId, Part) -> Part, n_facts: &mut u32) -> Vec<u32> {
        let Some(ops) = self.goal.ground(at, &self.init, &self.slots, &mut self.pool) else {
            return vec![self.intern(Cond::Holds(Expr::Const(Value::Bool(false))), n_facts)];
        };
        ops.conds.into_iter().filter_map(|c| self.condition(c, n_facts)).collect()
    }

    /// The fact of a condition that reads some tracked slot (the others may always hold).
    fn condition(&mut self, c: Cond, n_facts: &mut u32) -> Option<u32> {
        let reads: Vec<u32> = cond_slots(&c).into_iter().filter(|&k| self.is_tracked(k)).collect();
        (!reads.is_empty()).then(|| self.intern(c, n_facts))
    }

    /// The fact of a condition, numbered from `n_facts` if new.
    fn intern(&mut self, c: Cond, n_facts: &mut u32) -> u32 {
        let key = format!("{c:?}");
        if let Some(&i) = self.cond_index.get(&key) {
            return self.cond_fact[i as usize];
        }
        let i = self.conds.len() as u32;
        let reads: Vec<u32> = cond_slots(&c).into_iter().filter(|&k| self.is_tracked(k)).collect();
        for &k in &reads {
            if !self.readers[k as usize].contains(&i) {
                self.readers[k as usize].push(i);
            }
        }
        self.cond_index.insert(key, i);
        self.conds.push(c);
        self.cond_slots.push(reads);
        self.cond_fact.push(*n_facts);
        *n_facts += 1;
        *n_facts - 1
    }

    /// The facts of the conditions and effect sets (no state holds them: they are no landmarks).
    pub(crate) fn own_facts(&self) -> impl Iterator<Item = u32> + '_ {
        self.cond_fact.iter().chain(&self.set_fact).copied()
    }

    /// The facts of the conditions.
    pub(crate) fn cond_facts(&self) -> &[u32] {
        &self.cond_fact
    }

    /// Ends building: queue ids from `event_base` on (the number of facts) are events.
    pub(crate) fn finish(&mut self, event_base: u32) {
        self.event_base = event_base;
        self.fact_set = vec![u32::MAX; event_base as usize];
        for (set, &f) in self.set_fact.iter().enumerate() {
            self.fact_set[f as usize] = set as u32;
        }
        self.reached = vec![false; self.conds.len()];
    }

    /// Whether a queue id is an event.
    pub(super) fn is_event(&self, id: u32) -> bool {
        id >= self.event_base
    }

    /// The values of the next sweep's state.
    pub(crate) fn set_readings(&mut self, readings: &[Reading]) {
        self.readings.clear();
        self.readings.extend_from_slice(readings);
    }

    /// Reads the next sweep's values off a C-set state and its facts.
    pub(crate) fn read_state(&mut self, x: &CSet, facts: &FactCols) {
        self.readings.clear();
        let s = x.schema();
        for a in s.attrs().filter(|a| self.tracked[a.idx()]) {
            let o = s.attr(a).dom;
            let (base, n) = (self.fact_base[o.idx()], self.init.n_parts(o));
            for p in x.parts(o) {
                let f = facts[o.idx()].get(p as usize).copied().unwrap_or(UNKNOWN_FACT);
                if f >= base && f - base < n {
                    if let Some(v) = number(x.attr(p, a)) {
                        self.readings.push((a, f - base, v));
                    }
                }
            }
        }
    }

    /// Starts a sweep from the values read: the intervals are the values (every value where a
    /// slot has none), and the conditions that may hold are reached at cost 0.
    pub(super) fn start(&mut self, r: &mut Reach<'_>) {
        self.base.fill((f64::INFINITY, f64::NEG_INFINITY));
        for &(a, p, v) in &self.readings {
            if !self.tracked.get(a.idx()).is_some_and(|&t| t) || p >= self.init.n_parts(self.init.schema().attr(a).dom)
            {
                continue;
            }
            let k = self.slots.slot(a, p) as usize;
            let (lo, hi) = self.base[k];
            self.base[k] = (lo.min(v), hi.max(v));
        }
        for b in &mut self.base {
            if b.0 > b.1 {
                *b = (f64::NEG_INFINITY, f64::INFINITY);
            }
        }
        self.up.fill(Rate::IDLE);
        self.down.fill(Rate::IDLE);
        self.events.clear();
        self.reached.fill(false);
        for c in 0..self.conds.len() {
            if self.holds(c, None) {
                self.reach(c, 0.0, u32::MAX, r);
            }
        }
    }

    /// The sweep reached fact `f` at cost `c` through action `by` costing `w`: if it is an
    /// effect set, its effects start, from the cost `c - w` at which `by` was applicable.
    pub(super) fn effects_reached(&mut self, f: u32, c: f64, by: u32, w: f64, queue: &mut Queue) {
        let set = self.fact_set[f as usize];
        if set == u32::MAX {
            return;
        }
        let from = c - w;
        for i in 0..self.effect_sets[set as usize].len() {
            let (slot, e) = self.effect_sets[set as usize][i];
            let widen = |lo, hi| Event::Widen { slot, lo, hi, by };
            match e {
                Effect::Assign(v) => self.push(c, widen(v, v), queue),
                Effect::Any => self.push(c, widen(f64::NEG_INFINITY, f64::INFINITY), queue),
                Effect::Inc(d) if w <= 0.0 => {
                    let end = if d > 0.0 { f64::INFINITY } else { f64::NEG_INFINITY };
                    self.push(c, widen(end, end), queue);
                }
                Effect::Inc(d) => {
                    let rate = if d > 0.0 { &mut self.up[slot as usize] } else { &mut self.down[slot as usize] };
                    // Only better repetitions change anything (the one queued may then come
                    // too late).
                    if from < rate.from || w < rate.step || d.abs() > rate.amount {
                        rate.by = by;
                        rate.next = f64::INFINITY;
                        rate.from = rate.from.min(from);
                        rate.step = rate.step.min(w);
                        rate.amount = rate.amount.max(d.abs());
                        self.arm(slot, d > 0.0, c, queue);
                    }
                }
            }
        }
    }

    /// Handles the event queued as `id` at cost `c`.
    pub(super) fn event(&mut self, id: u32, c: f64, r: &mut Reach<'_>) {
        let (slot, by) = match self.events[(id - self.event_base) as usize] {
            Event::Widen { slot, lo, hi, by } => {
                let b = &mut self.base[slot as usize];
                *b = (b.0.min(lo), b.1.max(hi));
                (slot, by)
            }
            Event::Tick { slot, up } => {
                let rate = if up { &mut self.up[slot as usize] } else { &mut self.down[slot as usize] };
                if rate.next != c {
                    return;
                }
                rate.next = f64::INFINITY;
                rate.k = (rate.k + 1.0).max(((c - rate.from) / rate.step + 1e-9).floor());
                if rate.k >= MAX_TICKS {
                    rate.k = f64::INFINITY;
                }
                (slot, rate.by)
            }
        };
        self.check(slot, c, by, r);
    }

    /// Reaches the conditions on `slot` that may now hold (at cost `c`, credited to `by`), and
    /// queues the repetitions that may still help its unreached conditions.
    fn check(&mut self, slot: u32, c: f64, by: u32, r: &mut Reach<'_>) {
        for i in 0..self.readers[slot as usize].len() {
            let cond = self.readers[slot as usize][i] as usize;
            if !self.reached[cond] && self.holds(cond, None) {
                self.reach(cond, c, by, r);
            }
        }
        for i in 0..self.readers[slot as usize].len() {
            let cond = self.readers[slot as usize][i] as usize;
            if self.reached[cond] {
                continue;
            }
            for j in 0..self.cond_slots[cond].len() {
                let k = self.cond_slots[cond][j];
                self.arm(k, true, c, r.queue);
                self.arm(k, false, c, r.queue);
            }
        }
    }

    /// Queues the next repetition on `slot` in one direction, if there are repetitions, none
    /// is queued, and a bound without limit there would let an unreached condition hold.
    fn arm(&mut self, slot: u32, up: bool, now: f64, queue: &mut Queue) {
        let rate = if up { self.up[slot as usize] } else { self.down[slot as usize] };
        if !rate.from.is_finite() || rate.next.is_finite() || rate.k.is_infinite() {
            return;
        }
        let open = (slot, up);
        let useful = self.readers[slot as usize]
            .iter()
            .any(|&c| !self.reached[c as usize] && self.holds(c as usize, Some(open)));
        if !useful {
            return;
        }
        let next = (rate.from + (rate.k + 1.0) * rate.step).max(now);
        if up {
            self.up[slot as usize].next = next;
        } else {
            self.down[slot as usize].next = next;
        }
        self.push(next, Event::Tick { slot, up }, queue);
    }

    /// Queues an event at cost `c`.
    fn push(&mut self, c: f64, e: Event, queue: &mut Queue) {
        queue.push(c, self.event_base + self.events.len() as u32);
        self.events.push(e);
    }

    /// Marks condition `c` reached at cost `at` by action `by`.
    fn reach(&mut self, c: usize, at: f64, by: u32, r: &mut Reach<'_>) {
        self.reached[c] = true;
        let f = self.cond_fact[c] as usize;
        if at < r.cost[f] {
            r.cost[f] = at;
            r.achiever[f] = by;
            r.queue.push(at, f as u32);
        }
    }

    /// The interval of slot `k` now (`open`: one side of one slot taken without limit).
    fn range(&self, k: u32, open: Option<(u32, bool)>) -> Range {
        if !self.is_tracked(k) {
            return Range::Any;
        }
        let (b, up, down) = (self.base[k as usize], self.up[k as usize], self.down[k as usize]);
        let moved = |r: Rate| if r.k == 0.0 { 0.0 } else { r.amount * r.k };
        let mut lo = b.0 - moved(down);
        let mut hi = b.1 + moved(up);
        match open {
            Some((s, true)) if s == k => hi = f64::INFINITY,
            Some((s, false)) if s == k => lo = f64::NEG_INFINITY,
            _ => {}
        }
        Range::Num(lo, hi)
    }

    /// Whether condition `c` may hold on the intervals.
    fn holds(&self, c: usize, open: Option<(u32, bool)>) -> bool {
        let range = |k: u32| self.range(k, open);
        let overlap = |a: Range, b: Range| match (a, b) {
            (Range::Num(al, ah), Range::Num(bl, bh)) => al <= bh && bl <= ah,
            _ => true,
        };
        match &self.conds[c] {
            Cond::Holds(e) => may_hold(e, &range),
            Cond::Is(k, id) => match number(self.pool.get(*id)) {
                Some(v) => overlap(range(*k), Range::Num(v, v)),
                None => true,
            },
            Cond::Same(a, b) => overlap(range(*a), range(*b)),
        }
    }
}

/// The slots a condition reads.
fn cond_slots(c: &Cond) -> Vec<u32> {
    match c {
        Cond::Holds(e) => {
            let mut out = Vec::new();
            let mut stack = vec![e];
            while let Some(e) = stack.pop() {
                match e {
                    Expr::Const(_) => {}
                    Expr::Var(_, k) => out.push(*k),
                    Expr::Unary(_, a) => stack.push(a),
                    Expr::Binary(_, a, b) => stack.extend([&**a, &**b]),
                }
            }
            out
        }
        Cond::Is(k, _) => vec![*k],
        Cond::Same(a, b) => vec![*a, *b],
    }
}

/// What writing `e` (over slots) to slot `k` does; `None` where it changes nothing.
fn effect(k: u32, e: &Expr) -> Option<Effect> {
    let own = |x: &Expr| matches!(x, Expr::Var(_, s) if *s == k);
    // (A sub-expression without variables, `2.5 * 2`, is a constant.)
    let constant = |x: &Expr| x.eval(&|_, _| None).ok().as_ref().and_then(number);
    let inc = match e {
        Expr::Const(v) => return Some(number(v).map_or(Effect::Any, Effect::Assign)),
        Expr::Binary(BinOp::Add, a, b) if own(a) => constant(b),
        Expr::Binary(BinOp::Add, a, b) if own(b) => constant(a),
        Expr::Binary(BinOp::Sub, a, b) if own(a) => constant(b).map(|d| -d),
        _ => None,
    };
    match inc {
        Some(0.0) => None,
        Some(d) if d.is_finite() => Some(Effect::Inc(d)),
        _ => Some(Effect::Any),
    }
}

//! The ground form as the state space of the searches other than breadth-first: the engine
//! stores bit sets (and value slots) here instead of C-sets, a match is a ground action, and the relaxed
//! heuristics read a state's facts off its bits (the relaxation's fact for each fluent, found
//! once by its legs in the relaxation's universe).

use super::table::StateTable;
use super::values::Pool;
use super::GroundTask;
use crate::bits::ones;
use crate::heuristic::relaxed::{FactCols, Reading, Relaxation, UNKNOWN_FACT};
use crate::store::{Lookup, StateId};
use catplan_core::{ObId, Part, Rule, Value};
use std::sync::Arc;

/// The relaxation's numbers for the ground form's facts and actions.
#[derive(Debug)]
struct RelaxedFacts {
    /// The relaxed facts of the frame (the initial state's), by type.
    frame: FactCols,
    /// The relaxed facts of the facts that always hold, then room for a state's fluents.
    always: Vec<u32>,
    /// Per fluent: its relaxed fact ([`UNKNOWN_FACT`] where the relaxation left it out).
    fluent: Vec<u32>,
    /// Per ground action: its relaxed action, if the relaxation has it.
    action: Vec<Option<u32>>,
    /// Where the relaxation reads numbers: per value slot, whether states give its value
    /// ([`GroundSpace::readings`]: slots of elements that are not facts); else empty.
    read_slot: Vec<bool>,
}

/// The ground task, its stored states, and what a relaxed heuristic needs of them.
#[derive(Debug)]
pub(crate) struct GroundSpace {
    pub(crate) task: GroundTask,
    states: StateTable,
    /// The values the states' slots hold.
    pool: Pool,
    relaxed: Option<RelaxedFacts>,
}

impl GroundSpace {
    /// The space of `task` with its initial state stored (id 0).
    pub(crate) fn new(task: GroundTask, relaxation: Option<&Relaxation>, rules: &[Rule]) -> GroundSpace {
        let mut states = StateTable::new(task.init.len());
        states.insert(&task.init);
        let relaxed = relaxation.map(|r| relaxed_facts(&task, r, rules));
        let pool = task.values.pool.clone();
        GroundSpace { task, states, pool, relaxed }
    }

    /// Forgets every stored state but the initial one (id 0), for a search that starts over.
    pub(crate) fn restart(&mut self) {
        self.states = StateTable::new(self.task.init.len());
        self.states.insert(&self.task.init);
        self.pool = self.task.values.pool.clone();
    }

    /// The number of stored states.
    pub(crate) fn len(&self) -> usize {
        self.states.len()
    }

    /// The bytes the stored states take.
    pub(crate) fn bytes(&self) -> usize {
        self.states.bytes() + self.pool.bytes()
    }

    /// Stores a state unless it is stored.
    pub(crate) fn insert(&mut self, state: &[u64]) -> Lookup {
        match self.states.insert(state) {
            (id, true) => Lookup::New(id),
            (id, false) => Lookup::Duplicate { id, exact: true },
        }
    }

    /// Whether the goal holds in a stored state.
    pub(crate) fn is_goal(&self, id: StateId) -> bool {
        self.task.is_goal(self.states.get(id), &self.pool)
    }

    /// Whether a state (stored or not) contains an avoided pattern.
    pub(crate) fn is_avoided(&self, state: &[u64]) -> bool {
        self.task.is_avoided(state, &self.pool)
    }

    /// The ground actions applicable in a stored state (with value slots in action order, rule
    /// by rule, as a C-set's matches come).
    pub(crate) fn applicable(&self, id: StateId) -> Vec<u32> {
        let (state, pool) = (self.states.get(id), &self.pool);
        let mut out = Vec::new();
        self.task.for_each_applicable(state, pool, &mut |a| {
            if self.task.computes(state, a, pool) {
                out.push(a as u32);
            }
            false
        });
        out
    }

    /// The successor of a stored state by a ground action (`None` if a new value fails to
    /// compute).
    pub(crate) fn successor(&mut self, id: StateId, action: u32) -> Option<Box<[u64]>> {
        let state = self.states.get(id);
        let mut out = vec![0; state.len()].into_boxed_slice();
        self.task.apply(state, action as usize, &mut out, &mut self.pool).then_some(out)
    }

    /// A stored state's relaxed facts: the frame's by type, then one column with the facts
    /// that always hold and the fluents it holds.
    pub(crate) fn facts(&self, id: StateId) -> Option<FactCols> {
        let r = self.relaxed.as_ref()?;
        let mut col = r.always.clone();
        col.extend(ones(&self.states.get(id)[..self.task.values.bit_words]).map(|f| r.fluent[f]));
        let mut facts = r.frame.clone();
        facts.push(Arc::new(col));
        Some(facts)
    }

    /// A stored state's numbers for a relaxation that reads them: the values of its slots on
    /// elements that are not facts (their parts are the initial state's).
    pub(crate) fn readings(&self, id: StateId) -> Option<Vec<Reading>> {
        let read = &self.relaxed.as_ref()?.read_slot;
        if read.is_empty() {
            return None;
        }
        let (state, values) = (self.states.get(id), &self.task.values);
        let numbers =
            values.slots.of.iter().enumerate().filter(|&(k, _)| read[k]).filter_map(|(k, &(a, p))| {
                match self.pool.get(values.id(state, k as u32)) {
                    Value::Int(i) => Some((a, p, *i as f64)),
                    Value::Float(f) => Some((a, p, *f)),
                    _ => None,
                }
            });
        Some(numbers.collect())
    }

    /// The relaxed action of a ground action, if the relaxation has it (for preferred operators).
    pub(crate) fn relaxed_action(&self, action: u32) -> Option<u32> {
        self.relaxed.as_ref()?.action[action as usize]
    }
}

/// The relaxation's facts and actions for the ground form's.
fn relaxed_facts(task: &GroundTask, relax: &Relaxation, rules: &[Rule]) -> RelaxedFacts {
    let u = &task.universe;
    let fact = |&(o, p): &(ObId, Part)| {
        let legs = task.legs[o.idx()].as_ref().expect("a fact type");
        let targets: Vec<Part> = legs.iter().map(|&h| u.subpart(p, h)).collect();
        relax.fact_on(o, legs, &targets)
    };
    let init = relax.init_facts();
    // Every part of the universe with its relaxed fact, to look ground actions up by match.
    let universe_facts: FactCols = u
        .schema()
        .obs()
        .map(|o| match task.legs[o.idx()] {
            None => init[o.idx()].clone(),
            Some(_) => Arc::new(u.parts(o).map(|p| fact(&(o, p))).collect()),
        })
        .collect();
    let action = (0..task.n_actions())
        .map(|a| {
            let rule = task.rule_of[a] as usize;
            relax.action_of(rule, &task.images[a], &universe_facts, &rules[rule])
        })
        .collect();
    let frame = init
        .iter()
        .enumerate()
        .map(|(o, col)| if task.legs[o].is_some() { Arc::new(Vec::new()) } else { col.clone() })
        .collect();
    let known = |f: &u32| *f != UNKNOWN_FACT;
    RelaxedFacts {
        frame,
        always: task.static_parts.iter().map(fact).filter(known).collect(),
        fluent: task.fluent_parts.iter().map(fact).collect(),
        action,
        read_slot: match rules.first().filter(|_| relax.is_numeric()) {
            Some(r) => {
                let s = r.lhs().schema();
                task.values.slots.of.iter().map(|&(a, _)| task.legs[s.attr(a).dom.idx()].is_none()).collect()
            }
            None => Vec::new(),
        },
    }
}

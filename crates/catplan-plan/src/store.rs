//! The state store: every distinct state the search has seen, identified up to isomorphism
//! (DESIGN §2.8). A new state is hashed with an isomorphism-invariant hash (colour refinement
//! over the category of elements, seeded by the labels that matter and by attribute values);
//! states with the same hash are compared by an exact isomorphism test that respects labels.
//! When the refined colours are all distinct (the usual case once labels pin things down) the
//! test is a linear check of the one candidate bijection; otherwise the core's backtracking
//! isomorphism search decides. States whose parts are told apart by their labels and what
//! they point to (named objects and the facts about them, as in PDDL) skip the refinement: one
//! pass codomains first colours them discretely ([`catplan_core::iso::key_colours`]). A child
//! ([`StateStore::insert_child`]) takes its key colours from its parent's, recolouring only the
//! types the step touched ([`TypeColours::update`]), so storing a successor costs what the step
//! changed rather than the size of the world.

use catplan_core::iso::{colours, invariant_hash_of, moving_colours, Colours, FlatColours, RigidSeed, TypeColours};
use catplan_core::{CSet, ObId, Part, Rule};
use rustc_hash::{FxHashMap, FxHasher};

mod compare;
use compare::Verdict;
use serde::{Deserialize, Serialize};
use smallvec::SmallVec;
use std::hash::{Hash, Hasher};

/// How states are identified.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Dedupe {
    /// Up to isomorphism respecting labels (the default): states that differ only in the ids
    /// of anonymous elements are one state.
    #[default]
    Isomorphism,
    /// Only states with identical tables (same ids) are one state.
    Exact,
    /// Every generated state is new (a tree search; duplicates are never pruned).
    Off,
}

/// The id of a stored state.
pub type StateId = u32;

/// What [`StateStore::insert`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lookup {
    /// The state is new and now stored under this id.
    New(StateId),
    /// The state was already stored; `exact` when the tables were identical (no renaming of
    /// anonymous elements was needed to see it).
    Duplicate {
        /// The stored state's id.
        id: StateId,
        /// Whether the tables were identical.
        exact: bool,
    },
}

/// Counters of the store's work.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StoreCounters {
    /// Exact isomorphism tests run.
    pub iso_tests: u64,
    /// Tests that found the states different (hash collisions).
    pub collisions: u64,
    /// Tests settled by the linear check of a discrete colouring.
    pub fast_tests: u64,
}

/// Distinct states, with an index from invariant hash to the states that have it.
#[derive(Clone, Debug)]
pub struct StateStore {
    mode: Dedupe,
    states: Vec<CSet>,
    hashes: Vec<u64>,
    /// Per state, its key colours by type (where the schema has no cycle of morphisms), from
    /// which a child's are derived type by type.
    keys: Vec<Option<TypeColours>>,
    buckets: FxHashMap<u64, SmallVec<[StateId; 1]>>,
    counters: StoreCounters,
    /// The running total of [`StateStore::approx_bytes`].
    bytes: usize,
    /// The stable colours of the types no rule changes: states whose keys are not discrete
    /// colour only the other types ([`StateStore::with_rigid_seed`]).
    seed: Option<RigidSeed>,
    /// Buffers reused by every insertion.
    scratch: Scratch,
}

/// Buffers for colouring and comparing states, kept between insertions.
#[derive(Clone, Debug, Default)]
struct Scratch {
    /// The new state's refined colours, where its keys are not discrete and there is no seed.
    cx: FlatColours,
    /// The new state's colours of the types the seed leaves out, where there is a seed.
    moving: Colours,
    pairs: Vec<(u64, Part)>,
    /// The candidate bijection, parts numbered type by type.
    perm: Vec<Part>,
    hit: Vec<bool>,
}

impl StateStore {
    /// An empty store.
    pub fn new(mode: Dedupe) -> StateStore {
        StateStore {
            mode,
            states: Vec::new(),
            hashes: Vec::new(),
            keys: Vec::new(),
            buckets: FxHashMap::default(),
            counters: StoreCounters::default(),
            bytes: 0,
            seed: None,
            scratch: Scratch::default(),
        }
    }

    /// Colours, once, the object types of `init` that none of `rules` creates, deletes, merges
    /// or changes (types without attributes whose morphisms stay among such types), by their
    /// stable colours: where a state's keys are not discrete, only the other types are coloured
    /// and the isomorphism test tries the identity on the rigid ones first, so the rooms and
    /// doors a robot moves through cost nothing per state. Every state stored must then be
    /// reached from `init` by these rules. Verdicts do not change: the seed is invariant under
    /// the isomorphisms of such states, and the isomorphism test stays exact.
    pub fn with_rigid_seed(mut self, init: &CSet, rules: &[Rule]) -> StateStore {
        let s = init.schema();
        let rigid: Vec<bool> = s
            .obs()
            .map(|o| s.attrs_of(o).is_empty() && rules.iter().flat_map(Rule::and_blocks).all(|r| untouched(r, o)))
            .collect();
        self.seed = RigidSeed::new(init, true, &rigid);
        self
    }

    /// The number of stored states.
    pub fn len(&self) -> usize {
        self.states.len()
    }
    /// Whether nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }
    /// A stored state.
    pub fn get(&self, id: StateId) -> &CSet {
        &self.states[id as usize]
    }
    /// The hash a state was stored under.
    pub fn hash_of(&self, id: StateId) -> u64 {
        self.hashes[id as usize]
    }
    /// The store's counters.
    pub fn counters(&self) -> StoreCounters {
        self.counters
    }
    /// How states are identified.
    pub fn mode(&self) -> Dedupe {
        self.mode
    }

    /// Stores `x` unless an equal (per the mode) state is stored.
    pub fn insert(&mut self, x: CSet) -> Lookup {
        self.insert_from(x, None)
    }

    /// Stores `x`, a rewrite of the stored state `parent`, unless an equal state is stored: its
    /// colours are derived from the parent's, recolouring only the types the step touched.
    pub fn insert_child(&mut self, x: CSet, parent: StateId) -> Lookup {
        self.insert_from(x, Some(parent))
    }

    fn insert_from(&mut self, x: CSet, parent: Option<StateId>) -> Lookup {
        let (hash, keys) = match self.mode {
            Dedupe::Isomorphism => self.iso_hash(&x, parent),
            Dedupe::Exact => (exact_hash(&x), None),
            Dedupe::Off => (0, None),
        };
        if let Some(id) = self.find(&x, hash, keys.as_ref()) {
            return id;
        }
        let id = self.states.len() as StateId;
        self.bytes += x.size() * 16 + 64;
        self.states.push(x);
        self.hashes.push(hash);
        self.keys.push(keys);
        if self.mode != Dedupe::Off {
            self.buckets.entry(hash).or_default().push(id);
        }
        Lookup::New(id)
    }

    /// The stored state equal to `x` (hashed `hash`, keyed `kx`), if any.
    fn find(&mut self, x: &CSet, hash: u64, kx: Option<&TypeColours>) -> Option<Lookup> {
        if self.mode == Dedupe::Off {
            return None;
        }
        for &id in self.buckets.get(&hash)? {
            let y = &self.states[id as usize];
            if self.mode == Dedupe::Exact {
                if same_tables(x, y) {
                    return Some(Lookup::Duplicate { id, exact: true });
                }
                continue;
            }
            self.counters.iso_tests += 1;
            let ky = self.keys[id as usize].as_ref();
            let verdict = match (kx.filter(|k| k.is_discrete()), ky.filter(|k| k.is_discrete())) {
                (Some(kx), Some(ky)) => compare::keyed(x, kx, y, ky, &mut self.scratch),
                (None, None) => match &self.seed {
                    Some(seed) => compare::around_seed(x, y, seed, &mut self.scratch),
                    None => compare::refined(x, y, &mut self.scratch),
                },
                _ => Verdict::Different { fast: true },
            };
            match verdict {
                Verdict::Same { exact, fast } => {
                    self.counters.fast_tests += u64::from(fast);
                    return Some(Lookup::Duplicate { id, exact });
                }
                Verdict::Different { fast } => {
                    self.counters.fast_tests += u64::from(fast);
                    self.counters.collisions += 1;
                }
            }
        }
        None
    }

    /// The invariant hash of `x` and its key colours: the sum of its key colours where they
    /// are discrete, else the refinement's hash (whether keys are discrete is itself invariant,
    /// so isomorphic states take the same branch). Keys are derived from the parent's.
    fn iso_hash(&mut self, x: &CSet, parent: Option<StateId>) -> (u64, Option<TypeColours>) {
        let from = parent.and_then(|p| Some((&self.states[p as usize], self.keys[p as usize].as_ref()?)));
        let keys = match from {
            Some((p, pk)) => TypeColours::update(x, p, pk),
            None => TypeColours::compute(x, true),
        };
        if let Some(k) = keys.as_ref().filter(|k| k.is_discrete()) {
            return (k.hash(x), keys);
        }
        if let Some(seed) = &self.seed {
            self.scratch.moving = moving_colours(x, true, seed);
            return (invariant_hash_of(x, &self.scratch.moving), keys);
        }
        let nested = colours(x, true);
        self.scratch.cx.set_from(&nested);
        (invariant_hash_of(x, &nested), keys)
    }

    /// A rough count of the bytes the stored states hold (columns shared between states are
    /// counted once per state, so this over-counts; RSS is the real measure). Kept as a running
    /// total: a limit check each expansion costs nothing.
    pub fn approx_bytes(&self) -> usize {
        self.bytes
    }
}

/// Whether a rule leaves every part of a type as it is: it deletes, creates and merges none
/// (its `L`, `K` and `R` have as many parts of the type, and `r` is one-to-one on it).
fn untouched(rule: &Rule, o: ObId) -> bool {
    let n = rule.glue().n_parts(o);
    let r = rule.r();
    let mut seen = vec![false; rule.rhs().n_parts(o) as usize];
    rule.lhs().n_parts(o) == n
        && rule.rhs().n_parts(o) == n
        && rule.glue().parts(o).all(|k| !std::mem::replace(&mut seen[r.at(o, k) as usize], true))
}

/// Identical tables and labels (ids included).
pub fn same_tables(a: &CSet, b: &CSet) -> bool {
    if a != b {
        return false;
    }
    let s = a.schema();
    s.obs().all(|o| a.shares_labels(b, o) || a.parts(o).all(|p| a.label(o, p) == b.label(o, p)))
}

/// A hash of the tables as stored (ids matter).
fn exact_hash(x: &CSet) -> u64 {
    let mut h = FxHasher::default();
    let s = x.schema();
    for o in s.obs() {
        x.n_parts(o).hash(&mut h);
        for p in x.parts(o) {
            x.label(o, p).hash(&mut h);
        }
    }
    for hm in s.homs() {
        x.hom_column(hm).hash(&mut h);
    }
    for a in s.attrs() {
        x.attr_column(a).hash(&mut h);
    }
    h.finish()
}

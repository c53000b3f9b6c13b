//! The state store: every distinct state the search has seen, identified up to isomorphism
//! (DESIGN §2.8). A new state is hashed with an isomorphism-invariant hash (colour refinement
//! over the category of elements, seeded by the labels that matter and by attribute values);
//! states with the same hash are compared by an exact isomorphism test that respects labels.
//! When the refined colours are all distinct (the usual case once labels pin things down) the
//! test is a linear check of the one candidate bijection; otherwise the core's backtracking
//! isomorphism search decides. States whose parts are told apart by their labels and what
//! they point to (named objects and the facts about them, as in PDDL) skip the refinement: one
//! pass codomains first colours them discretely ([`key_colours`]).

use catplan_core::iso::{colour_sum_hash, colours, invariant_hash_of, key_colours, Colours};
use catplan_core::{CSet, Part, Value};
use rustc_hash::{FxHashMap, FxHasher};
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
    buckets: FxHashMap<u64, SmallVec<[StateId; 1]>>,
    counters: StoreCounters,
}

impl StateStore {
    /// An empty store.
    pub fn new(mode: Dedupe) -> StateStore {
        StateStore {
            mode,
            states: Vec::new(),
            hashes: Vec::new(),
            buckets: FxHashMap::default(),
            counters: StoreCounters::default(),
        }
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
        let (hash, col) = match self.mode {
            Dedupe::Isomorphism => {
                let col = Colouring::of(&x);
                (col.hash(&x), Some(col))
            }
            Dedupe::Exact => (exact_hash(&x), None),
            Dedupe::Off => (0, None),
        };
        if self.mode != Dedupe::Off {
            if let Some(ids) = self.buckets.get(&hash) {
                for &id in ids {
                    let y = &self.states[id as usize];
                    if same_tables(&x, y) {
                        return Lookup::Duplicate { id, exact: true };
                    }
                    if let Some(cx) = &col {
                        self.counters.iso_tests += 1;
                        let (iso, fast) = isomorphic(&x, cx, y);
                        self.counters.fast_tests += u64::from(fast);
                        if iso {
                            return Lookup::Duplicate { id, exact: false };
                        }
                        self.counters.collisions += 1;
                    }
                }
            }
        }
        let id = self.states.len() as StateId;
        self.states.push(x);
        self.hashes.push(hash);
        if self.mode != Dedupe::Off {
            self.buckets.entry(hash).or_default().push(id);
        }
        Lookup::New(id)
    }

    /// A rough count of the bytes the stored states hold (columns shared between states are
    /// counted once per state, so this over-counts; RSS is the real measure).
    pub fn approx_bytes(&self) -> usize {
        self.states.iter().map(|x| x.size() * 16 + 64).sum()
    }
}

/// Identical tables and labels (ids included).
pub fn same_tables(a: &CSet, b: &CSet) -> bool {
    if a != b {
        return false;
    }
    let s = a.schema();
    s.obs().all(|o| a.parts(o).all(|p| a.label(o, p) == b.label(o, p)))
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

/// A state's colours, from the one-pass keys where they tell all parts apart, else from
/// refinement.
#[derive(Clone, Debug)]
struct Colouring {
    colours: Colours,
    /// Whether the colours are [`key_colours`].
    keyed: bool,
}

impl Colouring {
    fn of(x: &CSet) -> Colouring {
        match key_colours(x, true) {
            Some(colours) => Colouring { colours, keyed: true },
            None => Colouring { colours: colours(x, true), keyed: false },
        }
    }

    /// The invariant hash (whether a state's keys are discrete is itself invariant, so
    /// isomorphic states take the same branch).
    fn hash(&self, x: &CSet) -> u64 {
        if self.keyed {
            colour_sum_hash(x, &self.colours)
        } else {
            invariant_hash_of(x, &self.colours)
        }
    }
}

/// Whether `x` (with colours `cx`) and `y` are isomorphic respecting labels; the second value
/// says whether the linear check of a discrete colouring decided it.
fn isomorphic(x: &CSet, cx: &Colouring, y: &CSet) -> (bool, bool) {
    let s = x.schema();
    if s.obs().any(|o| x.n_parts(o) != y.n_parts(o)) || s.attrtypes().any(|t| x.n_vars(t) != y.n_vars(t)) {
        return (false, true);
    }
    let cy = if cx.keyed {
        match key_colours(y, true) {
            Some(c) => c,
            None => return (false, true),
        }
    } else {
        colours(y, true)
    };
    let cx = &cx.colours;
    // Colour classes must agree as multisets.
    let mut discrete = true;
    let mut perm: Vec<Vec<Part>> = Vec::with_capacity(s.n_obs());
    for o in s.obs() {
        let mut by_colour: FxHashMap<u64, Part> = FxHashMap::default();
        for q in y.parts(o) {
            if by_colour.insert(cy[o.idx()][q as usize], q).is_some() {
                discrete = false;
            }
        }
        if !discrete {
            break;
        }
        let mut map = Vec::with_capacity(x.n_parts(o) as usize);
        for p in x.parts(o) {
            match by_colour.get(&cx[o.idx()][p as usize]) {
                Some(&q) => map.push(q),
                None => return (false, true),
            }
        }
        perm.push(map);
    }
    if !discrete {
        return (catplan_core::isomorphism(x, y, true).is_some(), false);
    }
    // The one candidate: check it is a label-preserving isomorphism.
    for o in s.obs() {
        let m = &perm[o.idx()];
        let mut hit = vec![false; m.len()];
        for &q in m {
            if std::mem::replace(&mut hit[q as usize], true) {
                return (false, true);
            }
        }
        for p in x.parts(o) {
            if x.label(o, p) != y.label(o, m[p as usize]) {
                return (false, true);
            }
        }
    }
    for h in s.homs() {
        let (d, c) = (s.hom(h).dom, s.hom(h).codom);
        for p in x.parts(d) {
            if perm[c.idx()][x.subpart(p, h) as usize] != y.subpart(perm[d.idx()][p as usize], h) {
                return (false, true);
            }
        }
    }
    let mut var_map: Vec<FxHashMap<u32, u32>> = s.attrtypes().map(|_| FxHashMap::default()).collect();
    let mut var_back: Vec<FxHashMap<u32, u32>> = s.attrtypes().map(|_| FxHashMap::default()).collect();
    for a in s.attrs() {
        let (d, t) = (s.attr(a).dom, s.attr_codom(a));
        for p in x.parts(d) {
            let (u, v) = (x.attr(p, a), y.attr(perm[d.idx()][p as usize], a));
            match (u, v) {
                (Value::Var(i), Value::Var(j)) => {
                    if *var_map[t.idx()].entry(*i).or_insert(*j) != *j
                        || *var_back[t.idx()].entry(*j).or_insert(*i) != *i
                    {
                        return (false, true);
                    }
                }
                (u, v) if u == v => {}
                _ => return (false, true),
            }
        }
    }
    (true, true)
}

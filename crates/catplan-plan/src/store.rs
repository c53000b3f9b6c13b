//! The state store: every distinct state the search has seen, identified up to isomorphism
//! (DESIGN §2.8). A new state is hashed with an isomorphism-invariant hash (colour refinement
//! over the category of elements, seeded by the labels that matter and by attribute values);
//! states with the same hash are compared by an exact isomorphism test that respects labels.
//! When the refined colours are all distinct (the usual case once labels pin things down) the
//! test is a linear check of the one candidate bijection; otherwise the core's backtracking
//! isomorphism search decides. States whose parts are told apart by their labels and what
//! they point to (named objects and the facts about them, as in PDDL) skip the refinement: one
//! pass codomains first colours them discretely ([`catplan_core::iso::key_colours`]).

use catplan_core::iso::{colour_sum_hash, colours, invariant_hash_of, key_colours_into, Colours, FlatColours};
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
    /// Buffers reused by every insertion.
    scratch: Scratch,
}

/// Buffers for colouring and comparing states, kept between insertions.
#[derive(Clone, Debug, Default)]
struct Scratch {
    /// The new state's colours.
    cx: Colouring,
    /// A stored state's colours.
    cy: Colouring,
    sort: Vec<u64>,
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
            buckets: FxHashMap::default(),
            counters: StoreCounters::default(),
            scratch: Scratch::default(),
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
        let hash = match self.mode {
            Dedupe::Isomorphism => {
                let sc = &mut self.scratch;
                sc.cx.colour_and_hash(&x, &mut sc.sort)
            }
            Dedupe::Exact => exact_hash(&x),
            Dedupe::Off => 0,
        };
        if self.mode != Dedupe::Off {
            if let Some(ids) = self.buckets.get(&hash) {
                for &id in ids {
                    let y = &self.states[id as usize];
                    if self.mode == Dedupe::Exact {
                        if same_tables(&x, y) {
                            return Lookup::Duplicate { id, exact: true };
                        }
                        continue;
                    }
                    self.counters.iso_tests += 1;
                    match isomorphic(&x, y, &mut self.scratch) {
                        Verdict::Same { exact, fast } => {
                            self.counters.fast_tests += u64::from(fast);
                            return Lookup::Duplicate { id, exact };
                        }
                        Verdict::Different { fast } => {
                            self.counters.fast_tests += u64::from(fast);
                            self.counters.collisions += 1;
                        }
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
#[derive(Clone, Debug, Default)]
struct Colouring {
    colours: FlatColours,
    /// Whether the colours are one-pass keys ([`key_colours_into`]).
    keyed: bool,
}

impl Colouring {
    /// Colours `x` (keys if they are discrete, else refinement); returns the refinement's
    /// colours by type when it was needed.
    fn colour(&mut self, x: &CSet, sort: &mut Vec<u64>) -> Option<Colours> {
        self.keyed = key_colours_into(x, true, &mut self.colours, sort);
        if self.keyed {
            return None;
        }
        let nested = colours(x, true);
        self.colours.set_from(&nested);
        Some(nested)
    }

    /// Colours `x` and returns its invariant hash (whether a state's keys are discrete is
    /// itself invariant, so isomorphic states take the same branch).
    fn colour_and_hash(&mut self, x: &CSet, sort: &mut Vec<u64>) -> u64 {
        match self.colour(x, sort) {
            None => colour_sum_hash(x, &self.colours),
            Some(nested) => invariant_hash_of(x, &nested),
        }
    }
}

/// What comparing two states found; `fast` when the linear check of a discrete colouring
/// decided it, `exact` when the states have identical tables and labels.
enum Verdict {
    Same { exact: bool, fast: bool },
    Different { fast: bool },
}

/// Whether `x` (coloured in `sc.cx`) and `y` are isomorphic respecting labels.
fn isomorphic(x: &CSet, y: &CSet, sc: &mut Scratch) -> Verdict {
    let s = x.schema();
    let different = Verdict::Different { fast: true };
    if s.obs().any(|o| x.n_parts(o) != y.n_parts(o)) || s.attrtypes().any(|t| x.n_vars(t) != y.n_vars(t)) {
        return different;
    }
    if !sc.cx.keyed && same_tables(x, y) {
        return Verdict::Same { exact: true, fast: true };
    }
    sc.cy.colour(y, &mut sc.sort);
    if sc.cy.keyed != sc.cx.keyed {
        return different;
    }
    // The candidate bijection: each part of x to the part of y of its colour.
    let mut start = Vec::with_capacity(s.n_obs() + 1);
    start.push(0);
    sc.perm.clear();
    for o in s.obs() {
        sc.pairs.clear();
        sc.pairs.extend(sc.cy.colours.of_type(o).iter().enumerate().map(|(q, &c)| (c, q as Part)));
        sc.pairs.sort_unstable();
        if sc.pairs.windows(2).any(|w| w[0].0 == w[1].0) {
            // Not discrete: only the backtracking search can decide.
            let iso = catplan_core::isomorphism(x, y, true).is_some();
            return if iso { Verdict::Same { exact: false, fast: false } } else { Verdict::Different { fast: false } };
        }
        for &c in sc.cx.colours.of_type(o) {
            match sc.pairs.binary_search_by_key(&c, |&(k, _)| k) {
                Ok(i) => sc.perm.push(sc.pairs[i].1),
                Err(_) => return different,
            }
        }
        start.push(sc.perm.len());
    }
    let perm = |o: catplan_core::ObId, p: Part| sc.perm[start[o.idx()] + p as usize];
    if !bijection_is_isomorphism(x, y, &perm, &mut sc.hit) {
        return different;
    }
    let exact = sc.perm.iter().enumerate().all(|(i, &q)| {
        let o = start.partition_point(|&b| b <= i) - 1;
        i - start[o] == q as usize
    });
    Verdict::Same { exact, fast: true }
}

/// Whether the map `perm` (one-to-one per type) is a label-preserving isomorphism `x -> y`.
fn bijection_is_isomorphism(
    x: &CSet,
    y: &CSet,
    perm: &dyn Fn(catplan_core::ObId, Part) -> Part,
    hit: &mut Vec<bool>,
) -> bool {
    let s = x.schema();
    for o in s.obs() {
        hit.clear();
        hit.resize(x.n_parts(o) as usize, false);
        for p in x.parts(o) {
            let q = perm(o, p);
            if std::mem::replace(&mut hit[q as usize], true) || x.label(o, p) != y.label(o, q) {
                return false;
            }
        }
    }
    for h in s.homs() {
        let (d, c) = (s.hom(h).dom, s.hom(h).codom);
        if x.parts(d).any(|p| perm(c, x.subpart(p, h)) != y.subpart(perm(d, p), h)) {
            return false;
        }
    }
    let mut var_map: Vec<FxHashMap<u32, u32>> = s.attrtypes().map(|_| FxHashMap::default()).collect();
    let mut var_back: Vec<FxHashMap<u32, u32>> = s.attrtypes().map(|_| FxHashMap::default()).collect();
    for a in s.attrs() {
        let (d, t) = (s.attr(a).dom, s.attr_codom(a));
        for p in x.parts(d) {
            match (x.attr(p, a), y.attr(perm(d, p), a)) {
                (Value::Var(i), Value::Var(j)) => {
                    if *var_map[t.idx()].entry(*i).or_insert(*j) != *j
                        || *var_back[t.idx()].entry(*j).or_insert(*i) != *i
                    {
                        return false;
                    }
                }
                (u, v) if u == v => {}
                _ => return false,
            }
        }
    }
    true
}

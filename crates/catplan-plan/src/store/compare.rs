//! The exact isomorphism test between a new state and a stored one with the same hash. With
//! discrete key colours on both sides the only candidate is the bijection that keeps colours;
//! types whose colour columns the states share map by the identity, and their untouched
//! columns are not compared again, so the test costs what the states' histories changed.

use super::{same_tables, Scratch};
use catplan_core::iso::Colours;
use catplan_core::iso::{colours, moving_colours, RigidSeed, TypeColours};
use catplan_core::{CSet, ObId, Part, Value};
use rustc_hash::FxHashMap;

/// What comparing two states found; `fast` when the linear check of a discrete colouring
/// decided it, `exact` when the states have identical tables and labels.
pub(super) enum Verdict {
    Same { exact: bool, fast: bool },
    Different { fast: bool },
}

/// The candidate bijection: per type either the identity (`None`) or where its parts go,
/// starting at an offset into the scratch permutation.
struct Candidate<'a> {
    start: Vec<Option<usize>>,
    perm: &'a [Part],
    /// The types the candidate maps by an automorphism of the world's rigid part: their labels
    /// and the morphisms among them hold without a check.
    symmetric: Option<&'a RigidSeed>,
}

impl Candidate<'_> {
    fn at(&self, o: ObId, p: Part) -> Part {
        match self.start[o.idx()] {
            None => p,
            Some(s) => self.perm[s + p as usize],
        }
    }
    fn identity(&self, o: ObId) -> bool {
        self.start[o.idx()].is_none()
    }
    fn by_symmetry(&self, o: ObId) -> bool {
        self.symmetric.is_some_and(|sd| sd.is_rigid(o))
    }
}

/// Whether `x` and `y`, both with discrete key colours `kx` and `ky`, are isomorphic
/// respecting labels.
pub(super) fn keyed(x: &CSet, kx: &TypeColours, y: &CSet, ky: &TypeColours, sc: &mut Scratch) -> Verdict {
    let s = x.schema();
    let different = Verdict::Different { fast: true };
    if !comparable(x, y) {
        return different;
    }
    let mut start = vec![None; s.n_obs()];
    sc.perm.clear();
    for o in s.obs() {
        if kx.same_column(ky, o) {
            continue;
        }
        start[o.idx()] = Some(sc.perm.len());
        if !push_by_colour(kx.of_type(o), ky.of_type(o), sc) {
            return different;
        }
    }
    let cand = Candidate { start, perm: &sc.perm, symmetric: None };
    if !is_isomorphism(x, y, &cand, &mut sc.hit) {
        return different;
    }
    let exact = s.obs().all(|o| cand.identity(o) || x.parts(o).all(|p| cand.at(o, p) == p));
    Verdict::Same { exact, fast: true }
}

/// Appends to `sc.perm` the part of `y` with each colour of `cx` (both discrete); false when a
/// colour of `x` is missing from `y`.
fn push_by_colour(cx: &[u64], cy: &[u64], sc: &mut Scratch) -> bool {
    sc.pairs.clear();
    sc.pairs.extend(cy.iter().enumerate().map(|(q, &c)| (c, q as Part)));
    sc.pairs.sort_unstable();
    for &c in cx {
        match sc.pairs.binary_search_by_key(&c, |&(k, _)| k) {
            Ok(i) => sc.perm.push(sc.pairs[i].1),
            Err(_) => return false,
        }
    }
    true
}

/// Whether `x` (its colours of the types `seed` leaves out in `sc.moving`) and `y`, both
/// reached from the seed's world, are isomorphic respecting labels: first the identity on the
/// rigid types with the bijection the other colours give (where they are discrete), which
/// decides every state the search reached twice by the same moves, then each symmetry of the
/// rigid part (a state and its mirror image); the exact test on colours refined over the whole
/// world only where the rigid part has too many symmetries or the other colours are not
/// discrete.
pub(super) fn around_seed(x: &CSet, y: &CSet, seed: &RigidSeed, sc: &mut Scratch) -> Verdict {
    if !comparable(x, y) {
        return Verdict::Different { fast: true };
    }
    let cy = moving_colours(y, true, seed);
    let cx = std::mem::take(&mut sc.moving);
    let verdict = fixing_rigid(x, &cx, y, &cy, seed, sc).unwrap_or_else(|| {
        if same_tables(x, y) {
            return Verdict::Same { exact: true, fast: true };
        }
        // (Refined to the end, the colours carry the changing parts into the rigid ones, which
        // keeps the search narrow where the rigid part alone has many symmetries.)
        match catplan_core::isomorphism(x, y, true) {
            Some(_) => Verdict::Same { exact: false, fast: false },
            None => Verdict::Different { fast: false },
        }
    });
    sc.moving = cx;
    verdict
}

/// The verdict of the candidates that send the other parts by their colours `cx` -> `cy` and
/// the rigid types by the identity or by one of the seed's symmetries: `Some(Same)` if one is
/// an isomorphism, `Some(Different)` if the colours tell the states apart or every symmetry
/// was tried, `None` if only the search can decide.
fn fixing_rigid(x: &CSet, cx: &Colours, y: &CSet, cy: &Colours, seed: &RigidSeed, sc: &mut Scratch) -> Option<Verdict> {
    let s = x.schema();
    let mut start = vec![None; s.n_obs()];
    sc.perm.clear();
    for o in s.obs().filter(|&o| !seed.is_rigid(o)) {
        let mut sorted = cy[o.idx()].clone();
        sorted.sort_unstable();
        if sorted.windows(2).any(|w| w[0] == w[1]) {
            return None;
        }
        start[o.idx()] = Some(sc.perm.len());
        if !push_by_colour(&cx[o.idx()], &cy[o.idx()], sc) {
            return Some(Verdict::Different { fast: true });
        }
    }
    let moving = sc.perm.len();
    if is_isomorphism(x, y, &Candidate { start: start.clone(), perm: &sc.perm, symmetric: None }, &mut sc.hit) {
        let cand = Candidate { start, perm: &sc.perm, symmetric: None };
        let exact = s.obs().all(|o| cand.identity(o) || x.parts(o).all(|p| cand.at(o, p) == p));
        return Some(Verdict::Same { exact, fast: true });
    }
    let symmetries = seed.symmetries()?;
    for sigma in symmetries {
        sc.perm.truncate(moving);
        for o in s.obs().filter(|&o| seed.is_rigid(o)) {
            start[o.idx()] = Some(sc.perm.len());
            sc.perm.extend_from_slice(&sigma[o.idx()]);
        }
        if is_isomorphism(x, y, &Candidate { start: start.clone(), perm: &sc.perm, symmetric: Some(seed) }, &mut sc.hit)
        {
            return Some(Verdict::Same { exact: false, fast: true });
        }
    }
    Some(Verdict::Different { fast: true })
}

/// Whether two states have as many parts of each type and variables of each attribute type.
fn comparable(x: &CSet, y: &CSet) -> bool {
    let s = x.schema();
    s.obs().all(|o| x.n_parts(o) == y.n_parts(o)) && s.attrtypes().all(|t| x.n_vars(t) == y.n_vars(t))
}

/// Whether `x` (its refined colours in `sc.cx`) and `y` are isomorphic respecting labels.
pub(super) fn refined(x: &CSet, y: &CSet, sc: &mut Scratch) -> Verdict {
    let s = x.schema();
    let different = Verdict::Different { fast: true };
    if !comparable(x, y) {
        return different;
    }
    if same_tables(x, y) {
        return Verdict::Same { exact: true, fast: true };
    }
    let cy = colours(y, true);
    let mut start = vec![None; s.n_obs()];
    sc.perm.clear();
    for o in s.obs() {
        let mut sorted = cy[o.idx()].clone();
        sorted.sort_unstable();
        if sorted.windows(2).any(|w| w[0] == w[1]) {
            // Not discrete: only the backtracking search can decide.
            let iso = catplan_core::isomorphism(x, y, true).is_some();
            return if iso { Verdict::Same { exact: false, fast: false } } else { Verdict::Different { fast: false } };
        }
        start[o.idx()] = Some(sc.perm.len());
        let cx = sc.cx.of_type(o).to_vec();
        if !push_by_colour(&cx, &cy[o.idx()], sc) {
            return different;
        }
    }
    let cand = Candidate { start, perm: &sc.perm, symmetric: None };
    if !is_isomorphism(x, y, &cand, &mut sc.hit) {
        return different;
    }
    let exact = s.obs().all(|o| x.parts(o).all(|p| cand.at(o, p) == p));
    Verdict::Same { exact, fast: true }
}

/// Whether the candidate (one-to-one per type) is a label-preserving isomorphism `x -> y`.
/// Columns the two states share on types the candidate fixes hold by construction.
fn is_isomorphism(x: &CSet, y: &CSet, cand: &Candidate<'_>, hit: &mut Vec<bool>) -> bool {
    let s = x.schema();
    for o in s.obs() {
        if (cand.identity(o) && x.shares_labels(y, o)) || cand.by_symmetry(o) {
            continue;
        }
        hit.clear();
        hit.resize(x.n_parts(o) as usize, false);
        for p in x.parts(o) {
            let q = cand.at(o, p);
            if std::mem::replace(&mut hit[q as usize], true) || x.label(o, p) != y.label(o, q) {
                return false;
            }
        }
    }
    for h in s.homs() {
        let (d, c) = (s.hom(h).dom, s.hom(h).codom);
        if (cand.identity(d) && cand.identity(c) && x.same_hom_column(y, h)) || cand.by_symmetry(d) {
            continue;
        }
        if x.parts(d).any(|p| cand.at(c, x.subpart(p, h)) != y.subpart(cand.at(d, p), h)) {
            return false;
        }
    }
    same_values(x, y, cand)
}

/// Whether the candidate keeps attribute values, sending variables one-to-one to variables.
fn same_values(x: &CSet, y: &CSet, cand: &Candidate<'_>) -> bool {
    let s = x.schema();
    let mut var_map: Vec<FxHashMap<u32, u32>> = s.attrtypes().map(|_| FxHashMap::default()).collect();
    let mut var_back: Vec<FxHashMap<u32, u32>> = s.attrtypes().map(|_| FxHashMap::default()).collect();
    for a in s.attrs() {
        let (d, t) = (s.attr(a).dom, s.attr_codom(a));
        // A shared column on a fixed type holds no variables to pair when the type has none.
        if cand.identity(d) && x.n_vars(t) == 0 && x.shares_attr_column(y, a) {
            continue;
        }
        for p in x.parts(d) {
            match (x.attr(p, a), y.attr(cand.at(d, p), a)) {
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

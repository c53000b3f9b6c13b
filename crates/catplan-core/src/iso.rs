//! Isomorphism of C-sets: an isomorphism-invariant hash by colour refinement over the
//! category of elements, and an exact isomorphism test that searches only among parts of the
//! same colour. The planner uses both to identify states that differ only in anonymous ids.

use crate::cset::{CSet, Part};
use crate::hom::{Candidates, HomOptions, SearchPlan};
use crate::morphism::Morphism;
use crate::schema::ObId;
use crate::value::Value;
use rustc_hash::{FxHashMap, FxHasher};
use std::hash::{Hash, Hasher};
use std::ops::ControlFlow;

mod keys;
pub use keys::TypeColours;

/// Per object type, per part: a colour that isomorphisms preserve.
pub type Colours = Vec<Vec<u64>>;

fn hash_of(f: impl FnOnce(&mut FxHasher)) -> u64 {
    let mut h = FxHasher::default();
    f(&mut h);
    h.finish()
}

/// Hashes what a part carries itself: its type, its label (if `labels`) and its attribute
/// values (variables all look alike), the start of both colourings.
fn hash_own(h: &mut FxHasher, x: &CSet, o: ObId, p: Part, labels: bool) {
    o.hash(h);
    if labels {
        x.label(o, p).hash(h);
    }
    for &a in x.schema().attrs_of(o) {
        match x.attr(p, a) {
            Value::Var(_) => 0u8.hash(h),
            v => v.hash(h),
        }
    }
}

/// Colours parts by refinement: start from type, label (if `labels`) and attribute values
/// (variables all look alike), then repeatedly mix in the colours of each part's images and
/// preimages, until the partition stops splitting.
pub fn colours(x: &CSet, labels: bool) -> Colours {
    refine(x, labels, None)
}

/// The stable colours of the parts of some object types, refined among those types only.
/// Where no rule creates, deletes, merges or changes parts of these types (and their
/// morphisms stay among them), every reachable state holds them as the initial state does, and
/// any isomorphism of two such states restricts to an automorphism of them: their colours are
/// then invariant, and only the other parts need colouring in each state ([`moving_colours`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RigidSeed {
    /// Per object type, its parts' colours (empty for the types not in the seed).
    col: Colours,
    rigid: Vec<bool>,
    /// Every automorphism of the rigid part but the identity, where there are at most
    /// [`MAX_SYMMETRIES`] (a grid mirrored along its diagonal has one); `None` where more.
    symmetries: Option<Vec<PartMap>>,
}

/// Per object type, where each part goes (empty for the types a map leaves out).
pub type PartMap = Vec<Vec<Part>>;

/// The most automorphisms of a world's rigid part kept to test states by: past this many, the
/// backtracking search tells mirror-image states apart.
pub const MAX_SYMMETRIES: usize = 16;

impl RigidSeed {
    /// Refines the parts of the `rigid` types of `x` among themselves (`None` if no type is
    /// rigid or a rigid type has a morphism to one that is not).
    pub fn new(x: &CSet, labels: bool, rigid: &[bool]) -> Option<RigidSeed> {
        let s = x.schema();
        let closed = s.homs().all(|h| !rigid[s.hom(h).dom.idx()] || rigid[s.hom(h).codom.idx()]);
        if !closed || !rigid.contains(&true) {
            return None;
        }
        let col = refine(x, labels, Some(rigid));
        let classes: Vec<_> = col.iter().map(|c| by_colour(c.iter().copied())).collect();
        let symmetries = rigid_symmetries(x, labels, rigid, &col, &classes);
        Some(RigidSeed { col, rigid: rigid.to_vec(), symmetries })
    }

    /// Every automorphism of the rigid part but the identity (`None` where there are more
    /// than [`MAX_SYMMETRIES`]). An isomorphism of two states restricts to one of these or
    /// to the identity.
    pub fn symmetries(&self) -> Option<&[PartMap]> {
        self.symmetries.as_deref()
    }

    /// Whether no rule changes the parts of a type (the seed colours them).
    pub fn is_rigid(&self, o: ObId) -> bool {
        self.rigid[o.idx()]
    }
}

/// The automorphisms of the rigid types' parts of `x` (with their labels and morphisms among
/// them) but the identity, if there are at most [`MAX_SYMMETRIES`]; searched among parts of
/// equal stable colour `col` (parts by colour: `classes`).
fn rigid_symmetries(
    x: &CSet,
    labels: bool,
    rigid: &[bool],
    col: &Colours,
    classes: &[FxHashMap<u64, Vec<Part>>],
) -> Option<Vec<PartMap>> {
    let s = x.schema();
    let mut sub = CSet::new(s.clone());
    for o in s.obs().filter(|o| rigid[o.idx()]) {
        sub.add_parts(o, x.n_parts(o));
        for p in x.parts(o) {
            sub.set_label(o, p, x.label_arc(o, p).cloned());
        }
    }
    for h in s.homs().filter(|&h| rigid[s.hom(h).dom.idx()]) {
        for p in x.parts(s.hom(h).dom) {
            sub.set_subpart(p, h, x.subpart(p, h));
        }
    }
    let cands = |o: ObId, p: Part| classes[o.idx()].get(&col[o.idx()][p as usize]).map(|v| v.as_slice());
    let mut all = Vec::new();
    search_isomorphisms(&sub, &sub, labels, MAX_SYMMETRIES + 2, &cands, &mut all);
    if all.len() > MAX_SYMMETRIES + 1 {
        return None;
    }
    let moves = |m: &Morphism| s.obs().any(|o| m.component(o).iter().enumerate().any(|(p, &q)| p as Part != q));
    let restrict = |m: &Morphism| -> PartMap {
        s.obs().map(|o| if rigid[o.idx()] { m.component(o).to_vec() } else { Vec::new() }).collect()
    };
    Some(all.iter().filter(|m| moves(m)).map(restrict).collect())
}

/// Parts by colour, from a colour column.
fn by_colour(col: impl Iterator<Item = u64>) -> FxHashMap<u64, Vec<Part>> {
    let mut m: FxHashMap<u64, Vec<Part>> = FxHashMap::default();
    for (p, c) in col.enumerate() {
        m.entry(c).or_default().push(p as Part);
    }
    m
}

/// Rounds of the refinement of the changing parts ([`moving_colours`]). The colours after a
/// fixed number of rounds are as invariant as the stable ones (only coarser; the exact test
/// decides), and a few rounds carry what a fact says to the facts about it.
const MOVING_ROUNDS: usize = 4;

/// Colours of the parts of the types a [`RigidSeed`] leaves out (what rules change), refined
/// among themselves from their own data, the colours of what they point to (rigid parts with
/// the seed's colours) and of the changing parts pointing at them. The rigid types' columns are
/// left empty: their colours are the seed's in every state. Invariant under the isomorphisms
/// of states reached from the seed's world, and it costs the changing part of the world only:
/// a robot moving through 4,000 doors colours the robot and where it is, not the doors.
pub fn moving_colours(x: &CSet, labels: bool, seed: &RigidSeed) -> Colours {
    refine_within(x, labels, &|o| !seed.rigid[o.idx()], Some(&seed.col), MOVING_ROUNDS)
}

/// Refinement over the types `only` allows (all if `None`), to the end.
fn refine(x: &CSet, labels: bool, only: Option<&[bool]>) -> Colours {
    refine_within(x, labels, &|o| only.is_none_or(|k| k[o.idx()]), None, x.size().max(1))
}

/// Refinement of the parts of the types `inside` allows, for at most `rounds` rounds or until
/// the partition stops splitting: each round mixes into a part's colour those of its images
/// (where an image's type is outside, its colour in `outside`, the seed's) and of its
/// preimages inside. The other types' columns are left empty.
fn refine_within(
    x: &CSet,
    labels: bool,
    inside: &dyn Fn(ObId) -> bool,
    outside: Option<&Colours>,
    rounds: usize,
) -> Colours {
    let s = x.schema();
    let own = |o: ObId, p: Part| hash_of(|h| hash_own(h, x, o, p, labels));
    let mut col: Colours =
        s.obs().map(|o| if inside(o) { x.parts(o).map(|p| own(o, p)).collect() } else { Vec::new() }).collect();
    let mut classes = count_classes(&col);
    let mut inc: Vec<u64> = Vec::new();
    for _ in 0..rounds {
        let image = |col: &Colours, c: ObId, q: usize| match outside {
            Some(out) if !inside(c) => out[c.idx()][q],
            _ => col[c.idx()].get(q).copied().unwrap_or(0),
        };
        let next: Colours = s
            .obs()
            .map(|o| {
                if !inside(o) {
                    return Vec::new();
                }
                x.parts(o)
                    .map(|p| {
                        hash_of(|h| {
                            col[o.idx()][p as usize].hash(h);
                            for &hm in s.homs_out(o) {
                                image(&col, s.hom(hm).codom, x.subpart(p, hm) as usize).hash(h);
                            }
                            for &hm in s.homs_in(o).iter().filter(|&&hm| inside(s.hom(hm).dom)) {
                                let d = s.hom(hm).dom;
                                inc.clear();
                                inc.extend(x.incident(p, hm).iter().map(|&z| col[d.idx()][z as usize]));
                                inc.sort_unstable();
                                inc.hash(h);
                            }
                        })
                    })
                    .collect()
            })
            .collect();
        let n = count_classes(&next);
        col = next;
        if n == classes {
            break;
        }
        classes = n;
    }
    col
}

/// Colours of all parts in one array, object type by object type (no allocation per type).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FlatColours {
    start: Vec<usize>,
    col: Vec<u64>,
}

impl FlatColours {
    /// The colours of one object type's parts.
    pub fn of_type(&self, ob: ObId) -> &[u64] {
        &self.col[self.start[ob.idx()]..self.start[ob.idx() + 1]]
    }

    /// Copies nested colours (as [`colours`] gives them) into `self`.
    pub fn set_from(&mut self, nested: &Colours) {
        self.start.clear();
        self.col.clear();
        self.start.push(0);
        for c in nested {
            self.col.extend_from_slice(c);
            self.start.push(self.col.len());
        }
    }
}

/// Colours parts in one pass from what identifies them without looking back: type, label (if
/// `labels`), attribute values (variables all look alike) and the colours of the parts they
/// point to, types visited codomains first. Returns `None` when the schema's morphisms form a
/// cycle or two parts of one type get one colour; then [`colours`]' refinement is needed.
/// Where it succeeds (states whose objects are named and whose facts are relations between
/// them) it is cheaper than refinement and gives the same verdicts: the colouring is
/// discrete, so at most one bijection can be an isomorphism.
pub fn key_colours(x: &CSet, labels: bool) -> Option<FlatColours> {
    let mut out = FlatColours::default();
    key_colours_into(x, labels, &mut out, &mut Vec::new()).then_some(out)
}

/// [`key_colours`] into reused buffers; returns whether the colouring is discrete (`out` is
/// meaningful only then).
pub fn key_colours_into(x: &CSet, labels: bool, out: &mut FlatColours, scratch: &mut Vec<u64>) -> bool {
    let s = x.schema();
    let Some(order) = s.codomains_first() else { return false };
    out.start.clear();
    out.start.push(0);
    for o in s.obs() {
        out.start.push(out.start[o.idx()] + x.n_parts(o) as usize);
    }
    out.col.clear();
    out.col.resize(out.start[s.n_obs()], 0);
    for &o in order {
        let base = out.start[o.idx()];
        for p in x.parts(o) {
            let c = hash_of(|h| {
                hash_own(h, x, o, p, labels);
                for &hm in s.homs_out(o) {
                    out.col[out.start[s.hom(hm).codom.idx()] + x.subpart(p, hm) as usize].hash(h);
                }
            });
            out.col[base + p as usize] = c;
        }
        scratch.clear();
        scratch.extend_from_slice(out.of_type(o));
        scratch.sort_unstable();
        if scratch.windows(2).any(|w| w[0] == w[1]) {
            return false;
        }
    }
    true
}

/// A hash of a colouring that ignores the order of parts (a sum of well-mixed colours per type),
/// so it is the same for isomorphic C-sets.
pub fn colour_sum_hash(x: &CSet, col: &FlatColours) -> u64 {
    hash_of(|h| {
        for o in x.schema().obs() {
            col.of_type(o).iter().fold(0u64, |acc, &v| acc.wrapping_add(mix(v))).hash(h);
        }
        for t in x.schema().attrtypes() {
            x.n_vars(t).hash(h);
        }
    })
}

/// The splitmix64 finaliser: spreads every input bit over the output.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d049bb133111eb);
    z ^ (z >> 31)
}

/// Whether a colouring tells every part of each type apart (then no symmetry keeps it).
pub fn is_discrete(col: &Colours) -> bool {
    count_classes(col) == col.iter().map(Vec::len).sum::<usize>()
}

fn count_classes(col: &Colours) -> usize {
    col.iter()
        .map(|c| {
            let mut v = c.clone();
            v.sort_unstable();
            v.dedup();
            v.len()
        })
        .sum()
}

/// A hash equal for isomorphic C-sets (and, with `labels`, for label-preserving ones).
pub fn invariant_hash(x: &CSet, labels: bool) -> u64 {
    invariant_hash_of(x, &colours(x, labels))
}

/// The invariant hash from precomputed colours.
pub fn invariant_hash_of(x: &CSet, col: &Colours) -> u64 {
    hash_of(|h| {
        for (o, c) in col.iter().enumerate() {
            let mut v = c.clone();
            v.sort_unstable();
            o.hash(h);
            v.hash(h);
        }
        for t in x.schema().attrtypes() {
            x.n_vars(t).hash(h);
        }
    })
}

/// Returns every isomorphism `a -> b` (label-preserving if `labels`), searching only among
/// parts of equal colour; stops after `limit`.
pub fn isomorphisms(a: &CSet, b: &CSet, labels: bool, limit: usize) -> Vec<Morphism> {
    let mut out = Vec::new();
    if !same_sizes(a, b) {
        // Different sizes need no colour refinement (whose rounds grow with long paths).
        return out;
    }
    let (ca, cb) = (refine(a, labels, None), refine(b, labels, None));
    if !same_colour_counts(&ca, &cb) {
        return out;
    }
    let classes: Vec<_> = cb.iter().map(|c| by_colour(c.iter().copied())).collect();
    let cands = |o: ObId, p: Part| classes[o.idx()].get(&ca[o.idx()][p as usize]).map(|v| v.as_slice());
    search_isomorphisms(a, b, labels, limit, &cands, &mut out);
    out
}

/// Whether two C-sets have as many parts of every type and variables of every attribute type.
fn same_sizes(a: &CSet, b: &CSet) -> bool {
    let s = a.schema();
    s.obs().all(|o| a.n_parts(o) == b.n_parts(o)) && s.attrtypes().all(|t| a.n_vars(t) == b.n_vars(t))
}

/// Whether two colourings hold each colour equally often, type by type.
fn same_colour_counts(ca: &Colours, cb: &Colours) -> bool {
    ca.iter().zip(cb).all(|(x, y)| {
        let (mut x, mut y) = (x.clone(), y.clone());
        x.sort_unstable();
        y.sort_unstable();
        x == y
    })
}

/// Up to `limit` isomorphisms `a -> b` sending each part among its `cands`, into `out`.
fn search_isomorphisms(a: &CSet, b: &CSet, labels: bool, limit: usize, cands: Candidates<'_>, out: &mut Vec<Morphism>) {
    let opts = HomOptions { labels, ..HomOptions::iso() };
    let plan = SearchPlan::compile(a, &opts, &[]);
    let _ = plan.run(b, &[], Some(cands), &mut |m| {
        out.push(m.to_morphism());
        if out.len() >= limit {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
}

/// Returns an isomorphism `a -> b`, if they are isomorphic.
pub fn isomorphism(a: &CSet, b: &CSet, labels: bool) -> Option<Morphism> {
    isomorphisms(a, b, labels, 1).into_iter().next()
}

/// Whether `a` and `b` are isomorphic.
pub fn is_isomorphic(a: &CSet, b: &CSet, labels: bool) -> bool {
    isomorphism(a, b, labels).is_some()
}

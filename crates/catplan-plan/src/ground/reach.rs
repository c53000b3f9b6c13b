//! The universe of a ground form: the initial state grown by every fact some sequence of rule
//! applications could add (relaxed reachability through the core's match search, semi-naive),
//! and the ground actions found on the way.

use super::form::Legs;
use crate::limits::Clock;
use crate::successor::Successors;
use catplan_core::hom::Assignment;
use catplan_core::{CSet, CompiledRule, HomId, ObId, Part, Rule, SearchPlan};
use hashbrown::HashTable;
use rustc_hash::{FxHashMap, FxHasher};
use std::hash::{Hash, Hasher};
use std::ops::ControlFlow;

/// Caps on the ground form; past them the search runs on C-sets.
/// Why grounding stopped when the time limit ran out.
pub(super) const OUT_OF_TIME: &str = "the time limit ran out while grounding";
const MAX_ACTIONS: usize = 1_000_000;
const MAX_FACTS: usize = 1 << 22;

/// The universe being grown: a C-set, and a number for each of its facts.
pub(super) struct Universe {
    pub(super) u: CSet,
    pub(super) legs: Legs,
    /// Per fact type, per part: its fact number.
    pub(super) ids: Vec<Vec<u32>>,
    /// Per fact number: its type and part.
    pub(super) parts: Vec<(ObId, Part)>,
    pub(super) n_facts: usize,
    /// Per fact type and leg targets: the fact number (a part's legs scanned through one
    /// leg's preimage would take as long as the facts sharing it, a robot's positions).
    by_legs: FxHashMap<(ObId, Box<[Part]>), u32>,
}

impl Universe {
    /// The initial state as the start of the universe: its facts numbered type by type.
    pub(super) fn new(init: &CSet, legs: Legs) -> Universe {
        let (ids, parts, by_legs) = (Vec::new(), Vec::new(), FxHashMap::default());
        let mut uni = Universe { u: init.clone(), legs, ids, parts, n_facts: 0, by_legs };
        for o in init.schema().obs() {
            let n = if uni.legs[o.idx()].is_some() { init.n_parts(o) } else { 0 };
            uni.ids.push((uni.n_facts as u32..uni.n_facts as u32 + n).collect());
            for p in 0..n {
                let targets = uni.targets(o, p);
                // (Two initial parts with one fact's legs: the first stands for both.)
                uni.by_legs.entry((o, targets)).or_insert(uni.n_facts as u32 + p);
            }
            uni.parts.extend((0..n).map(|p| (o, p)));
            uni.n_facts += n as usize;
        }
        uni
    }

    /// The leg targets of a part of a fact type.
    fn targets(&self, o: ObId, p: Part) -> Box<[Part]> {
        let legs = self.legs[o.idx()].as_ref().expect("a fact type");
        legs.iter().map(|&h| self.u.subpart(p, h)).collect()
    }

    /// The fact number of a part of a fact type.
    pub(super) fn fact(&self, o: ObId, p: Part) -> u32 {
        self.ids[o.idx()][p as usize]
    }

    /// The fact of type `o` on these leg targets, added if missing.
    fn find_or_add(&mut self, o: ObId, targets: &[Part]) -> u32 {
        let legs = self.legs[o.idx()].as_ref().expect("a fact type");
        if let Some(&f) = self.by_legs.get(&(o, Box::from(targets))) {
            return f;
        }
        let p = self.u.add_part(o);
        for (&h, &t) in legs.iter().zip(targets) {
            self.u.set_subpart(p, h, t);
        }
        self.ids[o.idx()].push(self.n_facts as u32);
        self.by_legs.insert((o, Box::from(targets)), self.n_facts as u32);
        self.parts.push((o, p));
        self.n_facts += 1;
        self.n_facts as u32 - 1
    }
}

/// Per rule, per fact `R` adds: its type and, per leg, the `L` part its target is kept from.
pub(super) type Creations = Vec<Vec<(ObId, Vec<(ObId, Part)>)>>;

pub(super) fn creations(rules: &[Rule], legs: &[Option<Vec<HomId>>]) -> Creations {
    rules
        .iter()
        .map(|r| {
            let s = r.lhs().schema();
            let mut out = Vec::new();
            for o in s.obs() {
                let Some(hs) = &legs[o.idx()] else { continue };
                for p in r.rhs().parts(o).filter(|&p| r.glue().parts(o).all(|k| r.r().at(o, k) != p)) {
                    let kept_from = |h: &HomId| {
                        let (c, y) = (s.hom(*h).codom, r.rhs().subpart(p, *h));
                        let k = r.glue().parts(c).find(|&k| r.r().at(c, k) == y).expect("frame parts are kept");
                        (c, r.l().at(c, k))
                    };
                    out.push((o, hs.iter().map(kept_from).collect()));
                }
            }
            out
        })
        .collect()
}

/// A ground action before its facts are split into fluent and static ones.
pub(super) struct RawAction {
    pub(super) rule: u32,
    pub(super) images: Box<[Part]>,
    pub(super) pre: Vec<u32>,
    pub(super) del: Vec<u32>,
    pub(super) add: Vec<u32>,
}

/// The universe fact numbers of the fact-type parts of `pattern` under a map into it.
pub(super) fn facts_of(uni: &Universe, pattern: &CSet, at: &dyn Fn(ObId, Part) -> Part) -> Vec<u32> {
    let s = pattern.schema();
    s.obs()
        .filter(|o| uni.legs[o.idx()].is_some())
        .flat_map(|o| pattern.parts(o).map(move |p| uni.fact(o, at(o, p))))
        .collect()
}

/// Per rule, per fact part of its `L`: the match search with that part's image given.
type Seeded = Vec<Vec<(ObId, Part, SearchPlan)>>;

fn seeded_searches(rules: &[Rule], legs: &[Option<Vec<HomId>>], clock: &Clock) -> Result<Seeded, &'static str> {
    rules
        .iter()
        .map(|r| {
            if clock.expired_now() {
                return Err(OUT_OF_TIME);
            }
            let s = r.lhs().schema();
            let opts = r.hom_options();
            let facts = s.obs().filter(|o| legs[o.idx()].is_some()).flat_map(|o| r.lhs().parts(o).map(move |x| (o, x)));
            Ok(facts.map(|(o, x)| (o, x, SearchPlan::compile(r.lhs(), &opts, &[(o, x)]))).collect())
        })
        .collect()
}

/// Grows the universe to the relaxed fixpoint and returns every ground action found in it.
/// Each rule is searched in full once; after that only for matches that use a fact added
/// since its last search (semi-naive evaluation), from each of its fact parts in turn.
pub(super) fn reach(
    uni: &mut Universe,
    succ: &Successors<'_>,
    compiled: &[CompiledRule<'_>],
    creations: &Creations,
    clock: &mut Clock,
) -> Result<Vec<RawAction>, &'static str> {
    let rules = succ.rules();
    let seeded = seeded_searches(rules, &uni.legs, clock)?;
    // The ground actions found, and a table of their indices by rule and images.
    let mut found: Vec<(u32, Box<[Part]>)> = Vec::new();
    let mut seen: HashTable<u32> = HashTable::new();
    let hash = |key: &(u32, Box<[Part]>)| {
        let mut h = FxHasher::default();
        key.hash(&mut h);
        h.finish()
    };
    let mut searched_up_to: Vec<Option<usize>> = vec![None; rules.len()];
    loop {
        if clock.expired() {
            return Err(OUT_OF_TIME);
        }
        let before = uni.n_facts;
        for (i, c) in compiled.iter().enumerate() {
            let start = found.len();
            let mut keep = |a: &Assignment<'_>| {
                let key = (i as u32, succ.flatten_found(i, a));
                let h = hash(&key);
                if seen.find(h, |&j| found[j as usize] == key).is_none() {
                    seen.insert_unique(h, found.len() as u32, |&j| hash(&found[j as usize]));
                    found.push(key);
                }
                if found.len() > MAX_ACTIONS || clock.expired() {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            };
            let from = searched_up_to[i].replace(uni.n_facts);
            let flow = match from {
                None => c.for_each_match_ignoring_nacs(&uni.u, &mut keep),
                Some(k) => {
                    let u = &uni.u;
                    let seeds = uni.parts[k..].iter().flat_map(|&(o, p)| {
                        seeded[i].iter().filter(move |(so, ..)| *so == o).map(move |(.., plan)| (plan, p))
                    });
                    seeds
                        .map(|(plan, p)| {
                            plan.run(u, &[p], None, &mut |a| match c.is_match_but_nacs(u, a) {
                                true => keep(a),
                                false => ControlFlow::Continue(()),
                            })
                        })
                        .find(|f| f.is_break())
                        .unwrap_or(ControlFlow::Continue(()))
                }
            };
            if flow.is_break() {
                return Err(if found.len() > MAX_ACTIONS { "more ground actions than the cap" } else { OUT_OF_TIME });
            }
            for (_, images) in &found[start..] {
                add_created(uni, succ, i, images, &creations[i]);
            }
            if uni.n_facts > MAX_FACTS {
                return Err("more ground facts than the cap");
            }
        }
        if uni.n_facts == before {
            break;
        }
    }
    Ok(found
        .into_iter()
        .map(|(rule, images)| {
            let (r, i) = (&rules[rule as usize], rule as usize);
            let s = r.lhs().schema();
            let (mut pre, mut del) = (Vec::new(), Vec::new());
            for o in s.obs().filter(|o| uni.legs[o.idx()].is_some()) {
                for x in r.lhs().parts(o) {
                    let f = uni.fact(o, succ.image(i, &images, o, x));
                    pre.push(f);
                    if !r.is_kept(o, x) {
                        del.push(f);
                    }
                }
            }
            let add = add_created(uni, succ, i, &images, &creations[i]);
            RawAction { rule, images, pre, del, add }
        })
        .collect())
}

/// The facts ground action `images` of rule `i` adds (`creations`: the rule's), added to the
/// universe where missing.
fn add_created(
    uni: &mut Universe,
    succ: &Successors<'_>,
    i: usize,
    images: &[Part],
    creations: &[(ObId, Vec<(ObId, Part)>)],
) -> Vec<u32> {
    creations
        .iter()
        .map(|(o, kept)| {
            let targets: Vec<Part> = kept.iter().map(|&(c, x)| succ.image(i, images, c, x)).collect();
            uni.find_or_add(*o, &targets)
        })
        .collect()
}

//! Where a pattern can land, found by indexed queries: starting from the rows some of its parts
//! are known to land on, each other part's candidate rows are the targets of a known part's
//! morphism (from the fetched rows, no query) or the rows pointing at a known part's candidates
//! (a morphism's preimages, one indexed query); a part that no morphism connects to a known one
//! (an unbound component) takes every row of its table. Every homomorphism of the pattern into
//! the world that extends the known parts lands in the candidates, and their rows are fetched.

use crate::backend::Backend;
use crate::error::DbError;
use crate::fetch::RowStore;
use catplan_core::{CSet, HomId, Morphism, ObId, Part, Schema};

/// Candidate rows per pattern part (`cands[ob][part]`, keys in increasing order), `None`
/// where not known yet.
pub type Cands = Vec<Vec<Option<Vec<i64>>>>;

/// No part of `p` known.
pub fn unknown(p: &CSet) -> Cands {
    p.schema().obs().map(|o| vec![None; p.n_parts(o) as usize]).collect()
}

/// The candidates of a larger pattern `q` that `f : p -> q` extends: each part of `q` that `f`
/// hits gets the candidates of the parts mapped to it (their union).
pub fn along(f: &Morphism, p: &CSet, cp: &Cands, q: &CSet) -> Cands {
    let mut out = unknown(q);
    for o in p.schema().obs() {
        for x in p.parts(o) {
            let Some(c) = &cp[o.idx()][x as usize] else { continue };
            let slot = &mut out[o.idx()][f.at(o, x) as usize];
            let mut all = slot.take().unwrap_or_default();
            all.extend(c.iter().copied());
            all.sort_unstable();
            all.dedup();
            *slot = Some(all);
        }
    }
    out
}

/// Fills in every part's candidates (see the module docs), fetching their rows.
pub fn expand(db: &mut dyn Backend, s: &Schema, store: &mut RowStore, p: &CSet, c: &mut Cands) -> Result<(), DbError> {
    loop {
        forward(db, s, store, p, c)?;
        if let Some((o, x, h, t)) = smallest_preimage(s, p, c) {
            let targets = c[s.hom(h).codom.idx()][t as usize].clone().unwrap_or_default();
            c[o.idx()][x as usize] = Some(store.preimages(db, s, h, &targets)?);
        } else if let Some((o, x)) = first_unknown(s, p, c) {
            c[o.idx()][x as usize] = Some(store.all(db, s, o)?);
        } else {
            return Ok(());
        }
    }
}

/// Follows morphisms out of known parts to unknown ones until none is left.
fn forward(db: &mut dyn Backend, s: &Schema, store: &mut RowStore, p: &CSet, c: &mut Cands) -> Result<(), DbError> {
    loop {
        let mut changed = false;
        for o in s.obs() {
            for x in p.parts(o) {
                for (k, &h) in s.homs_out(o).iter().enumerate() {
                    let (cod, t) = (s.hom(h).codom, p.subpart(x, h));
                    if c[cod.idx()][t as usize].is_some() {
                        continue;
                    }
                    let Some(from) = &c[o.idx()][x as usize] else { continue };
                    let mut targets: Vec<i64> =
                        from.iter().filter_map(|id| store.rows[o.idx()].get(id).map(|r| r.homs[k])).collect();
                    targets.sort_unstable();
                    targets.dedup();
                    store.by_key(db, s, cod, &targets)?;
                    targets.retain(|id| store.rows[cod.idx()].contains_key(id));
                    c[cod.idx()][t as usize] = Some(targets);
                    changed = true;
                }
            }
        }
        if !changed {
            return Ok(());
        }
    }
}

/// The unknown part reachable backwards along a morphism from the known part with the fewest
/// candidates: `(its type, it, the morphism, the known part)`.
fn smallest_preimage(s: &Schema, p: &CSet, c: &Cands) -> Option<(ObId, Part, HomId, Part)> {
    let mut best: Option<(usize, (ObId, Part, HomId, Part))> = None;
    for o in s.obs() {
        for x in p.parts(o).filter(|&x| c[o.idx()][x as usize].is_none()) {
            for &h in s.homs_out(o) {
                let t = p.subpart(x, h);
                if let Some(k) = &c[s.hom(h).codom.idx()][t as usize] {
                    if best.as_ref().is_none_or(|(n, _)| k.len() < *n) {
                        best = Some((k.len(), (o, x, h, t)));
                    }
                }
            }
        }
    }
    best.map(|(_, b)| b)
}

fn first_unknown(s: &Schema, p: &CSet, c: &Cands) -> Option<(ObId, Part)> {
    s.obs().find_map(|o| p.parts(o).find(|&x| c[o.idx()][x as usize].is_none()).map(|x| (o, x)))
}

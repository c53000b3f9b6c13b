//! Limits of C-sets (product, pullback, equalizer), computed part by part: tuples of parts
//! that agree where the diagram says they must, and on every attribute value.

use crate::cset::{CSet, Part};
use crate::error::ColimitError;
use crate::morphism::Morphism;
use crate::schema::ObId;
use rustc_hash::FxHashMap;

/// A limit: the apex C-set and its projections.
#[derive(Clone, Debug)]
pub struct Limit {
    /// The C-set of compatible tuples.
    pub apex: CSet,
    /// The projections onto the diagram's objects.
    pub legs: Vec<Morphism>,
}

/// The product `A × B` with its two projections.
///
/// A pair of parts survives only if the two agree on every attribute and its morphism images
/// survive too (a product of attributed C-sets with strict attributes).
///
/// # Errors
/// [`ColimitError::Unsupported`] if either has attribute variables.
pub fn product(a: &CSet, b: &CSet) -> Result<Limit, ColimitError> {
    pairs_limit(a, b, &|_, _, _| true)
}

/// The pullback of the cospan `A -f-> C <-g- B`: pairs `(x, y)` with `f(x) = g(y)`.
///
/// # Errors
/// As [`product`].
pub fn pullback(a: &CSet, b: &CSet, f: &Morphism, g: &Morphism) -> Result<Limit, ColimitError> {
    pairs_limit(a, b, &|ob, x, y| f.at(ob, x) == g.at(ob, y))
}

/// The equalizer of `f, g : X -> Y`: the parts of `X` where `f` and `g` agree, with its
/// inclusion into `X`.
pub fn equalizer(x: &CSet, f: &Morphism, g: &Morphism) -> Limit {
    let keep = |ob: ObId, p: Part| f.at(ob, p) == g.at(ob, p);
    let s = x.schema().clone();
    let mut apex = CSet::new(s.clone());
    let mut new_id: Vec<Vec<Part>> = Vec::new();
    let mut incl: Vec<Vec<Part>> = Vec::new();
    for ob in s.obs() {
        let mut ids = vec![Part::MAX; x.n_parts(ob) as usize];
        let mut inc = Vec::new();
        for p in x.parts(ob).filter(|&p| keep(ob, p)) {
            ids[p as usize] = apex.add_part(ob);
            inc.push(p);
        }
        new_id.push(ids);
        incl.push(inc);
    }
    // The equalizer of natural maps is closed under morphisms.
    for h in s.homs() {
        let (d, c) = (s.hom(h).dom, s.hom(h).codom);
        for (q, &p) in incl[d.idx()].iter().enumerate() {
            apex.set_subpart(q as Part, h, new_id[c.idx()][x.subpart(p, h) as usize]);
        }
    }
    for a in s.attrs() {
        let d = s.attr(a).dom;
        for (q, &p) in incl[d.idx()].iter().enumerate() {
            apex.set_attr(q as Part, a, x.attr(p, a).clone());
        }
    }
    for t in s.attrtypes() {
        apex.set_n_vars(t, x.n_vars(t));
    }
    let leg = Morphism {
        components: incl,
        var_components: s.attrtypes().map(|t| (0..x.n_vars(t)).map(crate::Value::Var).collect()).collect(),
    };
    Limit { apex, legs: vec![leg] }
}

/// Pairs `(x, y)` with `ok(ob, x, y)`, equal attributes, and surviving morphism images.
fn pairs_limit(a: &CSet, b: &CSet, ok: &dyn Fn(ObId, Part, Part) -> bool) -> Result<Limit, ColimitError> {
    let s = a.schema().clone();
    if s.attrtypes().any(|t| a.n_vars(t) > 0 || b.n_vars(t) > 0) {
        return Err(ColimitError::Unsupported("limits of C-sets with attribute variables".into()));
    }
    // Candidate pairs, then remove those whose attributes disagree or whose images are gone.
    let mut alive: Vec<FxHashMap<(Part, Part), bool>> = s
        .obs()
        .map(|ob| {
            let mut m = FxHashMap::default();
            for x in a.parts(ob) {
                for y in b.parts(ob) {
                    if ok(ob, x, y) && s.attrs_of(ob).iter().all(|&at| a.attr(x, at) == b.attr(y, at)) {
                        m.insert((x, y), true);
                    }
                }
            }
            m
        })
        .collect();
    loop {
        let mut changed = false;
        for h in s.homs() {
            let (d, c) = (s.hom(h).dom, s.hom(h).codom);
            let dead: Vec<(Part, Part)> = alive[d.idx()]
                .keys()
                .filter(|&&(x, y)| !alive[c.idx()].contains_key(&(a.subpart(x, h), b.subpart(y, h))))
                .copied()
                .collect();
            changed |= !dead.is_empty();
            for k in dead {
                alive[d.idx()].remove(&k);
            }
        }
        if !changed {
            break;
        }
    }
    let mut apex = CSet::new(s.clone());
    let mut ids: Vec<FxHashMap<(Part, Part), Part>> = Vec::new();
    let mut legs = [Vec::new(), Vec::new()];
    for ob in s.obs() {
        let mut keys: Vec<(Part, Part)> = alive[ob.idx()].keys().copied().collect();
        keys.sort_unstable();
        let mut m = FxHashMap::default();
        let (mut pa, mut pb) = (Vec::new(), Vec::new());
        for k in keys {
            m.insert(k, apex.add_part(ob));
            pa.push(k.0);
            pb.push(k.1);
        }
        ids.push(m);
        legs[0].push(pa);
        legs[1].push(pb);
    }
    for h in s.homs() {
        let (d, c) = (s.hom(h).dom, s.hom(h).codom);
        for (&(x, y), &p) in &ids[d.idx()] {
            apex.set_subpart(p, h, ids[c.idx()][&(a.subpart(x, h), b.subpart(y, h))]);
        }
    }
    for at in s.attrs() {
        let d = s.attr(at).dom;
        for (&(x, _), &p) in &ids[d.idx()] {
            apex.set_attr(p, at, a.attr(x, at).clone());
        }
    }
    for t in s.attrtypes() {
        apex.set_n_vars(t, 0);
    }
    let no_vars: Vec<Vec<crate::Value>> = s.attrtypes().map(|_| Vec::new()).collect();
    let [la, lb] = legs;
    Ok(Limit {
        apex,
        legs: vec![
            Morphism { components: la, var_components: no_vars.clone() },
            Morphism { components: lb, var_components: no_vars },
        ],
    })
}

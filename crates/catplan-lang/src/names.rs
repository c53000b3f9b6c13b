//! Names for the elements of a state, for people: its label if it has one (generators are
//! labelled with their names), else the name of the one labelled element that points at it
//! along an is-a-like morphism (the `Thing` of `counter : Countertop` is `counter`), else
//! `#Ob<id>` with its 1-based id (`#Thing3`). This is the convention of catplan's plans.

use catplan_core::{CSet, HomId, Part};
use std::collections::HashSet;

/// Per object type, per part: the name to show for it.
///
/// A morphism `h : D -> C` names its targets when it is the only morphism from `D` to `C` and
/// no part of `C` has two preimages under it; an unlabelled part takes the label of its only
/// labelled preimage under such morphisms, if no other part of its type has that name yet.
/// Repeated until nothing changes, so chains of is-a morphisms are followed.
pub fn element_names(x: &CSet) -> Vec<Vec<String>> {
    let s = x.schema();
    let naming: Vec<HomId> = s
        .homs()
        .filter(|&h| {
            let hom = s.hom(h);
            let only = s.homs_out(hom.dom).iter().filter(|&&g| s.hom(g).codom == hom.codom).count() == 1;
            only && x.parts(hom.codom).all(|y| x.incident(y, h).len() <= 1)
        })
        .collect();
    let mut names: Vec<Vec<Option<String>>> =
        s.obs().map(|o| x.parts(o).map(|p| x.label(o, p).map(str::to_string)).collect()).collect();
    loop {
        let mut changed = false;
        for o in s.obs() {
            let mut taken: HashSet<String> = names[o.idx()].iter().flatten().cloned().collect();
            for y in x.parts(o) {
                if names[o.idx()][y as usize].is_some() {
                    continue;
                }
                let mut cands: Vec<String> = Vec::new();
                for &h in s.homs_in(o) {
                    if !naming.contains(&h) {
                        continue;
                    }
                    let d = s.hom(h).dom;
                    for &z in x.incident(y, h) {
                        if let Some(l) = &names[d.idx()][z as usize] {
                            if !cands.contains(l) {
                                cands.push(l.clone());
                            }
                        }
                    }
                }
                if cands.len() == 1 && !taken.contains(&cands[0]) {
                    taken.insert(cands[0].clone());
                    names[o.idx()][y as usize] = Some(cands.remove(0));
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    s.obs()
        .map(|o| {
            names[o.idx()]
                .iter()
                .enumerate()
                .map(|(p, n)| n.clone().unwrap_or_else(|| unnamed(x, o, p as Part)))
                .collect()
        })
        .collect()
}

/// `#Ob<id>`, the name of an element that has none.
pub fn unnamed(x: &CSet, ob: catplan_core::ObId, part: Part) -> String {
    format!("#{}{}", x.schema().ob_name(ob), part + 1)
}

/// Per object type, per part of a pattern (a rule side, a goal): its label, else the shortest
/// path from a labelled part that reaches it (`loaf.loaf_is`), else `#Ob<id>`.
pub fn pattern_names(x: &CSet) -> Vec<Vec<String>> {
    let s = x.schema();
    let mut names: Vec<Vec<Option<String>>> =
        s.obs().map(|o| x.parts(o).map(|p| x.label(o, p).map(str::to_string)).collect()).collect();
    let mut queue: std::collections::VecDeque<(catplan_core::ObId, Part)> =
        s.obs().flat_map(|o| x.parts(o).map(move |p| (o, p))).filter(|&(o, p)| x.label(o, p).is_some()).collect();
    while let Some((o, p)) = queue.pop_front() {
        for &h in s.homs_out(o) {
            let (c, q) = (s.hom(h).codom, x.subpart(p, h));
            if q == catplan_core::UNDEF || names[c.idx()][q as usize].is_some() {
                continue;
            }
            let t = format!("{}.{}", names[o.idx()][p as usize].as_deref().unwrap_or(""), s.hom(h).name);
            names[c.idx()][q as usize] = Some(t);
            queue.push_back((c, q));
        }
    }
    s.obs()
        .map(|o| {
            names[o.idx()]
                .iter()
                .enumerate()
                .map(|(p, n)| n.clone().unwrap_or_else(|| unnamed(x, o, p as Part)))
                .collect()
        })
        .collect()
}

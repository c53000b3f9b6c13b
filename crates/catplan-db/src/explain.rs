//! Saying which fact is gone when a step's bindings no longer match: the parts of the rule's
//! precondition that the bound elements determine (following morphisms) are placed in the
//! world, and a generator whose every morphism lands on a placed part but that no element of
//! the world matches is the missing fact (`no InOn with above = bread, below = counter`).

use catplan_core::{CSet, ObId, Part, Rule, UNDEF};
use catplan_plan::PlanStep;

/// The first generator of `rule`'s precondition that the step's bindings pin down and the
/// world `x` lacks, described; `None` if every such generator is there.
pub fn missing_fact(rule: &Rule, step: &PlanStep, x: &CSet) -> Option<String> {
    let l = rule.lhs();
    let s = l.schema();
    let mut img: Vec<Vec<Part>> = s.obs().map(|o| vec![UNDEF; l.n_parts(o) as usize]).collect();
    for (g, e) in &step.bindings.0 {
        let Some((o, p)) = l.find_label(g) else { continue };
        if let Some(q) = x.find_name(o, e) {
            img[o.idx()][p as usize] = q;
        }
    }
    propagate(l, x, &mut img);
    for o in s.obs() {
        for p in l.parts(o) {
            if img[o.idx()][p as usize] != UNDEF || s.homs_out(o).is_empty() {
                continue;
            }
            let legs: Vec<(usize, Part)> =
                s.homs_out(o).iter().map(|&h| (h.idx(), img[s.hom(h).codom.idx()][l.subpart(p, h) as usize])).collect();
            if legs.iter().any(|&(_, t)| t == UNDEF) {
                continue;
            }
            let found = x.parts(o).any(|q| s.homs_out(o).iter().zip(&legs).all(|(&h, &(_, t))| x.subpart(q, h) == t));
            if !found {
                return Some(describe(l, x, o, p, &legs));
            }
        }
    }
    None
}

/// Places every part reachable from a placed one along morphisms.
fn propagate(l: &CSet, x: &CSet, img: &mut [Vec<Part>]) {
    let s = l.schema();
    loop {
        let mut changed = false;
        for o in s.obs() {
            for p in l.parts(o) {
                let at = img[o.idx()][p as usize];
                if at == UNDEF {
                    continue;
                }
                for &h in s.homs_out(o) {
                    let c = s.hom(h).codom;
                    let t = l.subpart(p, h) as usize;
                    if img[c.idx()][t] == UNDEF {
                        img[c.idx()][t] = x.subpart(at, h);
                        changed = true;
                    }
                }
            }
        }
        if !changed {
            return;
        }
    }
}

fn describe(l: &CSet, x: &CSet, o: ObId, p: Part, legs: &[(usize, Part)]) -> String {
    let s = l.schema();
    let fields: Vec<String> = s
        .homs_out(o)
        .iter()
        .zip(legs)
        .map(|(&h, &(_, t))| {
            let c = s.hom(h).codom;
            format!("{} = {}", s.hom(h).name, x.name(c, t).unwrap_or_else(|| format!("#{}{}", s.ob_name(c), t + 1)))
        })
        .collect();
    let who = l.label(o, p).map_or_else(String::new, |g| format!(" (`{g}` of the rule)"));
    format!("the world has no {} with {}{who}: that fact is gone", s.ob_name(o), fields.join(", "))
}

//! The two pushouts of a DPO step, done in place on a copy of the state: remove what `L`
//! deletes (the pushout complement `D`), then add and glue what `R` adds (the pushout `H`).
//! Columns are shared with the old state until touched, so the cost follows the change.

use crate::cset::{CSet, Part, UNDEF};
use crate::rewrite::{Match, RewriteError, Rewritten, Rule};
use crate::schema::{AttrId, AttrTypeId, ObId};
use crate::value::Value;

/// Parts whose ids we follow through pop-and-swap removals.
#[derive(Default)]
struct Tracker {
    slots: Vec<(ObId, Part)>,
    moves: Vec<(ObId, Part, Part)>,
}

impl Tracker {
    fn track(&mut self, ob: ObId, x: Part) -> usize {
        self.slots.push((ob, x));
        self.slots.len() - 1
    }
    fn get(&self, slot: usize) -> Part {
        self.slots[slot].1
    }
    /// Removes part `x` of `ob` from `h`, following the part that moves into its place.
    fn remove(&mut self, h: &mut CSet, ob: ObId, x: Part) {
        for s in self.slots.iter_mut().filter(|s| **s == (ob, x)) {
            s.1 = UNDEF;
        }
        if let Some(last) = h.remove_part(ob, x) {
            self.moved(ob, last, x);
        }
    }
    /// Identifies part `from` with `into` in `h`.
    fn merge(&mut self, h: &mut CSet, ob: ObId, from: Part, into: Part) {
        for s in self.slots.iter_mut().filter(|s| **s == (ob, from)) {
            s.1 = into;
        }
        if let Some(last) = h.merge_part(ob, from, into) {
            self.moved(ob, last, from);
        }
    }
    fn moved(&mut self, ob: ObId, from: Part, to: Part) {
        for s in self.slots.iter_mut().filter(|s| **s == (ob, from)) {
            s.1 = to;
        }
        self.moves.push((ob, from, to));
    }
}

/// Prefix sums of a C-set's table sizes: where each object type's parts start when all parts
/// are numbered in one sequence, type by type.
fn offsets(x: &CSet) -> Vec<usize> {
    let mut n = 0;
    x.schema()
        .obs()
        .map(|o| {
            let at = n;
            n += x.n_parts(o) as usize;
            at
        })
        .collect()
}

/// What one application of `rule` at `m` in `x` costs, or why the match is not applicable.
pub(crate) fn step_cost(rule: &Rule, x: &CSet, m: &Match) -> Result<f64, RewriteError> {
    rule.cost_at(&|t, i| m.var(t, i)).map_err(|message| {
        let violations = vec![crate::rewrite::Violation::Cost { message }];
        let descriptions = violations.iter().map(|v| v.describe_in(rule, x)).collect();
        RewriteError::NotApplicable { violations, descriptions }
    })
}

/// Rewrites `x` at `m` (the gluing conditions must already hold).
pub(crate) fn apply(rule: &Rule, x: CSet, m: &Match) -> Result<Rewritten, RewriteError> {
    let cost = step_cost(rule, &x, m)?;
    let schema = x.schema().clone();
    let s = &*schema;
    let mut h = x;
    let mut tr = Tracker::default();
    // Follow the images of the glue K through the removals: K part `k` of `o` is slot
    // `k_off[o] + k`.
    let k_off = offsets(rule.glue());
    for o in s.obs() {
        for k in rule.glue().parts(o) {
            tr.track(o, m.at(o, rule.l().at(o, k)));
        }
    }
    // The pushout complement: delete m(L \ l(K)), detaching first, then largest id first
    // (types in reverse order).
    let mut deleted: Vec<(ObId, Part)> = s
        .obs()
        .flat_map(|o| rule.lhs().parts(o).filter(move |&p| !rule.is_kept(o, p)).map(move |p| (o, m.at(o, p))))
        .collect();
    deleted.sort_unstable();
    deleted.dedup();
    for &(o, d) in &deleted {
        for &hm in s.homs_out(o) {
            h.set_subpart(d, hm, UNDEF);
        }
    }
    for &(o, d) in deleted.iter().rev() {
        tr.remove(&mut h, o, d);
    }
    // The pushout: each R part is the glued image of its K preimages, or new.
    let r_off = offsets(rule.rhs());
    let mut r_slots: Vec<Option<usize>> = vec![None; rule.rhs().size()];
    let mut merged = Vec::new();
    for o in s.obs() {
        for p in rule.rhs().parts(o) {
            let mut pre = rule.glue().parts(o).filter(|&k| rule.r().at(o, k) == p).map(|k| k_off[o.idx()] + k as usize);
            let Some(first) = pre.next() else { continue };
            r_slots[r_off[o.idx()] + p as usize] = Some(first);
            for other in pre {
                let (into, from) = (tr.get(first), tr.get(other));
                if from != into {
                    merge_attrs(&mut h, o, from, into)?;
                    let k_id = |slot: usize| x_id(rule, m, o, slot - k_off[o.idx()]);
                    merged.push((o, k_id(other), k_id(first)));
                    tr.merge(&mut h, o, from, into);
                }
            }
        }
    }
    let mut added_slots = Vec::new();
    let n_vars: Vec<u32> = s.attrtypes().map(|t| h.n_vars(t)).collect();
    for o in s.obs() {
        for p in rule.rhs().parts(o) {
            let r = &mut r_slots[r_off[o.idx()] + p as usize];
            if r.is_none() {
                let id = h.add_part(o);
                let slot = tr.track(o, id);
                *r = Some(slot);
                added_slots.push((slot, p));
            }
        }
    }
    // `add_part` gave the new parts' attributes fresh variables; `fill_attributes` sets every
    // one of them, making only the variables the result needs.
    for t in s.attrtypes() {
        h.set_n_vars(t, n_vars[t.idx()]);
    }
    let r_slot = |o: ObId, p: Part| r_slots[r_off[o.idx()] + p as usize].expect("every R part placed");
    for &(slot, p) in &added_slots {
        let (o, _) = tr.slots[slot];
        for &hm in s.homs_out(o) {
            let c = s.hom(hm).codom;
            let y = tr.get(r_slot(c, rule.rhs().subpart(p, hm)));
            h.set_subpart(tr.get(slot), hm, y);
        }
    }
    fill_attributes(rule, m, &mut h, &tr, &r_slot)?;
    let created = added_slots.clone();
    let added_slots: Vec<usize> = added_slots.into_iter().map(|(slot, _)| slot).collect();
    let merged_away = merge_duplicates(&mut h, &mut tr, &added_slots);
    name_created(rule, &mut h, &tr, &created, &merged_away);
    if rule.checks_keys() {
        check_keys(&h, &tr, &added_slots)?;
    }
    let rhs_images = s.obs().map(|o| rule.rhs().parts(o).map(|p| tr.get(r_slot(o, p))).collect()).collect();
    // A part merged into an existing duplicate was not created.
    let added = added_slots
        .iter()
        .filter(|sl| !merged_away.contains(sl))
        .map(|&sl| tr.slots[sl])
        .filter(|&(_, id)| id != UNDEF)
        .collect();
    Ok(Rewritten { state: h, deleted, added, merged, rhs_images, moves: tr.moves, cost, copies: Vec::new() })
}

/// Names what the rewrite created after the effect's generators and a serial new in this
/// state's history (`q#3`).
fn name_created(rule: &Rule, h: &mut CSet, tr: &Tracker, created: &[(usize, Part)], merged_away: &[usize]) {
    if !h.is_naming() {
        return;
    }
    let named: Vec<(ObId, Part, &std::sync::Arc<str>)> = created
        .iter()
        .filter(|(slot, _)| !merged_away.contains(slot))
        .filter_map(|&(slot, p)| {
            let (o, id) = tr.slots[slot];
            rule.created_name(o, p).filter(|_| id != UNDEF).map(|base| (o, id, base))
        })
        .collect();
    if named.is_empty() {
        return;
    }
    let serial = h.next_creation();
    for (o, id, base) in named {
        h.set_name_tag(o, id, base, serial);
    }
}

/// The id in `x` of the match's image of K part `k` (for reporting merges).
fn x_id(rule: &Rule, m: &Match, o: ObId, k: usize) -> Part {
    m.at(o, rule.l().at(o, k as Part))
}

/// Checks that two parts being identified agree on their attributes; a variable gives way
/// to a value.
fn merge_attrs(h: &mut CSet, o: ObId, from: Part, into: Part) -> Result<(), RewriteError> {
    let schema = h.schema().clone();
    for &a in schema.attrs_of(o) {
        let (vf, vi) = (h.attr(from, a).clone(), h.attr(into, a).clone());
        match (vf.is_var(), vi.is_var()) {
            (false, false) if vf != vi => {
                return Err(RewriteError::AttrConflict {
                    attr: schema.attr(a).name.clone(),
                    a: vi.to_string(),
                    b: vf.to_string(),
                })
            }
            (false, true) => h.set_attr(into, a, vf),
            _ => {}
        }
    }
    Ok(())
}

/// Sets the attributes of added parts from `R` (constants, or the values the match bound to
/// the glue's variables), then applies the rule's computed updates.
fn fill_attributes(
    rule: &Rule,
    m: &Match,
    h: &mut CSet,
    tr: &Tracker,
    r_slot: &dyn Fn(ObId, Part) -> usize,
) -> Result<(), RewriteError> {
    let schema = h.schema().clone();
    let s = &*schema;
    let lookup = |t: AttrTypeId, i: u32| m.var(t, i);
    // What each variable of R stands for in H.
    let mut r_var: Vec<Vec<Option<Value>>> = s.attrtypes().map(|t| vec![None; rule.rhs().n_vars(t) as usize]).collect();
    for t in s.attrtypes() {
        for (k, rv) in rule.r().var_component(t).iter().enumerate() {
            if let Value::Var(j) = rv {
                let lv = &rule.l().var_component(t)[k];
                let v = match lv {
                    Value::Var(i) => lookup(t, *i),
                    c => Some(c.clone()),
                };
                r_var[t.idx()][*j as usize] = v;
            }
        }
    }
    let added = |o: ObId, p: Part| !rule.glue().parts(o).any(|k| rule.r().at(o, k) == p);
    // The value each part of H has been given by some part of R: two R parts glued by the
    // match must agree, or the pushout does not exist.
    let mut given: rustc_hash::FxHashMap<(AttrId, Part), Value> = rustc_hash::FxHashMap::default();
    for a in s.attrs() {
        let (o, t) = (s.attr(a).dom, s.attr_codom(a));
        for p in rule.rhs().parts(o) {
            let id = tr.get(r_slot(o, p));
            let v = match rule.rhs().attr(p, a) {
                Value::Var(j) => match r_var[t.idx()][*j as usize].clone() {
                    Some(v) => v,
                    None if added(o, p) => {
                        let fresh = Value::Var(h.add_var(t));
                        r_var[t.idx()][*j as usize] = Some(fresh.clone());
                        fresh
                    }
                    None => continue,
                },
                c => c.clone(),
            };
            if !v.is_var() {
                if let Some(prev) = given.insert((a, id), v.clone()).filter(|prev| *prev != v) {
                    return Err(RewriteError::AttrConflict {
                        attr: s.attr(a).name.clone(),
                        a: prev.to_string(),
                        b: v.to_string(),
                    });
                }
            }
            // As AlgebraicRewriting: where K leaves a kept attribute variable and R gives it a
            // value, the value overwrites the matched one; R's variables from K keep theirs.
            if added(o, p) || !v.is_var() {
                h.set_attr(id, a, v);
            }
        }
    }
    for u in &rule.updates {
        let v = u.expr.eval(&lookup).map_err(|err| RewriteError::Eval { attr: s.attr(u.attr).name.clone(), err })?;
        let id = tr.get(r_slot(u.ob, u.part));
        h.set_attr(id, u.attr, v);
    }
    Ok(())
}

/// Set semantics for relations declared `unique` on all their legs: an added part that
/// duplicates an existing one is identified with it (adding a present fact changes nothing).
/// Returns the slots of the added parts so merged away.
fn merge_duplicates(h: &mut CSet, tr: &mut Tracker, added_slots: &[usize]) -> Vec<usize> {
    let schema = h.schema().clone();
    let mut merged_away = Vec::new();
    for u in schema.uniques().iter().filter(|u| !u.is_key(&schema)) {
        for &slot in added_slots {
            let (o, id) = tr.slots[slot];
            if o != u.ob || id == UNDEF {
                continue;
            }
            if let Some(existing) = h.duplicate_of(o, id, &u.homs) {
                tr.merge(h, o, id, existing);
                merged_away.push(slot);
            }
        }
    }
    merged_away
}

/// The last line of defence for keys (the match search rejects matches that break one): an
/// added part that agrees with another part on the legs of a key.
fn check_keys(h: &CSet, tr: &Tracker, added_slots: &[usize]) -> Result<(), RewriteError> {
    let s = h.schema();
    for u in s.uniques().iter().filter(|u| u.is_key(s)) {
        for &slot in added_slots {
            let (o, id) = tr.slots[slot];
            if o == u.ob && id != UNDEF && h.duplicate_of(o, id, &u.homs).is_some() {
                let legs: Vec<&str> = u.homs.iter().map(|&g| s.hom(g).name.as_str()).collect();
                return Err(RewriteError::BrokenKey { ob: s.ob_name(o).into(), legs: legs.join(", ") });
            }
        }
    }
    Ok(())
}

//! Reading only the rows a step needs, so a step costs what it touches and not the size of the
//! world. From the elements the bindings name, the rule's left side is followed through the
//! foreign keys in both directions by indexed queries (`expand.rs`), and so are its negative
//! conditions and `forall` blocks; then the rows the gluing conditions look at: every row that
//! points at a row the step may delete or merge (the dangling condition), the rows that share a
//! key with a row it adds (`unique`), and the rows whose path equations pass through a row it
//! keeps (so the equations can be checked after the step). The rows fetched are closed under
//! foreign keys (a valid C-set) and under the morphisms that name implied elements, and named as
//! the whole world would name them. Every match the whole world has then lies in these rows, in
//! the same order, with the same gluing verdicts, so the step found here is the step the whole
//! world gives. A generator no binding reaches takes every row of its table.
//!
//! What this read cannot answer soundly returns the reason instead, and the step reads the
//! whole world: a binding by position (`#Thing3`), an unknown rule, generator or element, a
//! label that the naming gives here but that rows not read also carry. A step whose rule set
//! carries derived relations never comes here: a derived fact may rest on any row, so it reads
//! the whole world (`step.rs`).

use crate::backend::{Backend, Kind};
use crate::ddl::{quote, LABEL, NAME};
use crate::error::DbError;
use crate::expand::{along, expand, unknown, Cands};
use crate::fetch::RowStore;
use crate::read::{next_ids, set_creations, to_snapshot, Snapshot};
use crate::step::{RuleSet, StepRequest};
use crate::world::Ctx;
use catplan_core::{CSet, HomId, ObId, Rule, Schema};
use catplan_plan::{name_implied_parts_along, naming_hom_candidates};

/// The rows a step needs as a snapshot, or why they cannot be told apart from the whole world
/// (the step then reads it whole).
pub fn read_local(
    db: &mut dyn Backend,
    ctx: &Ctx,
    rules: &RuleSet,
    req: &StepRequest,
) -> Result<Result<Snapshot, String>, DbError> {
    let s: &Schema = ctx.schema;
    let rule_name = match req {
        StepRequest::Bindings(st) => &st.rule,
        StepRequest::Nth { rule, .. } => rule,
    };
    let Some(rule) = rules.rules.iter().find(|r| r.name == *rule_name) else {
        return Ok(Err(format!("no rule named `{rule_name}`")));
    };
    let naming = naming_homs(db, s)?;
    let mut store = RowStore::new(s);
    let mut cands = unknown(rule.lhs());
    if let StepRequest::Bindings(st) = req {
        for (g, e) in &st.bindings.0 {
            match bound_row(db, ctx, &mut store, &naming, rule, g, e)? {
                Ok((o, p, id)) => cands[o.idx()][p as usize].get_or_insert_with(Vec::new).push(id),
                Err(why) => return Ok(Err(why)),
            }
        }
    }
    for c in cands.iter_mut().flatten().flatten() {
        c.sort_unstable();
        c.dedup();
    }
    reach(db, s, &mut store, rule, cands)?;
    close(db, s, &mut store, &naming)?;
    let Ok(mut snap) = to_snapshot(ctx, &store) else {
        return Ok(Err("the rows read do not form a valid state".into()));
    };
    set_creations(db, &mut snap.state)?;
    let implied = name_all(&mut snap.state, &naming);
    if let Some(row) = label_elsewhere(db, s, &store, &implied)? {
        return Ok(Err(format!("{row}, not read, carries a label the naming gives an element read")));
    }
    snap.next_ids = next_ids(db, ctx)?;
    snap.named = true;
    Ok(Ok(snap))
}

/// The morphisms that name implied elements in the whole world: the schema's candidates that
/// no two rows share a value of (one statement, an indexed `GROUP BY` per candidate).
fn naming_homs(db: &mut dyn Backend, s: &Schema) -> Result<Vec<HomId>, DbError> {
    let cands = naming_hom_candidates(s);
    if cands.is_empty() {
        return Ok(cands);
    }
    let shared: Vec<String> = cands
        .iter()
        .map(|&h| {
            let (col, table) = (quote(&s.hom(h).name), quote(s.ob_name(s.hom(h).dom)));
            format!(
                "(SELECT count(*) FROM (SELECT {col} FROM {table} GROUP BY {col} HAVING count(*) > 1 LIMIT 1) AS d)"
            )
        })
        .collect();
    let r = db.query(&format!("SELECT {}", shared.join(", ")), &[], &vec![Kind::Int; cands.len()])?;
    let row = r.first().cloned().unwrap_or_default();
    Ok(cands
        .into_iter()
        .enumerate()
        .filter(|(i, _)| row.get(*i).and_then(|v| v.as_int()) == Some(0))
        .map(|(_, h)| h)
        .collect())
}

/// The row a binding `g=e` names, found as the whole world would find it: every row that may
/// carry the name `e` (a stored label or name, or a label the naming passes on from a row
/// labelled `e`) is fetched with what names it, and the first of its type named `e` is taken.
fn bound_row(
    db: &mut dyn Backend,
    ctx: &Ctx,
    store: &mut RowStore,
    naming: &[HomId],
    rule: &Rule,
    g: &str,
    e: &str,
) -> Result<Result<(ObId, u32, i64), String>, DbError> {
    let s: &Schema = ctx.schema;
    if e.starts_with('#') {
        return Ok(Err(format!("`{g}={e}` names an element by its position in the whole world")));
    }
    let Some((o, p)) = rule.lhs().find_label(g) else {
        return Ok(Err(format!("rule `{}` has no generator `{g}`", rule.name)));
    };
    let mut columns: Vec<(ObId, &str)> = s.obs().map(|t| (t, LABEL)).collect();
    columns.push((o, NAME));
    for (t, k) in RowStore::keys_with_text(db, s, &columns, &[e.to_string()])? {
        store.by_key(db, s, t, &[k])?;
    }
    close(db, s, store, naming)?;
    let Ok(mut snap) = to_snapshot(ctx, store) else {
        return Ok(Err("the rows read do not form a valid state".into()));
    };
    name_all(&mut snap.state, naming);
    Ok(match snap.state.find_name(o, e) {
        Some(q) => Ok((o, p, snap.ids[o.idx()][q as usize])),
        None => Err(format!("no {} named `{e}` among the rows read", s.ob_name(o))),
    })
}

/// Fetches the rows the rule's match, negative conditions, `forall` blocks and gluing
/// conditions can reach from the candidates of its left side.
fn reach(db: &mut dyn Backend, s: &Schema, store: &mut RowStore, rule: &Rule, mut cands: Cands) -> Result<(), DbError> {
    expand(db, s, store, rule.lhs(), &mut cands)?;
    neighbourhood(db, s, store, rule, &cands)?;
    equation_rows(db, s, store, rule, &cands)?;
    for b in rule.blocks() {
        let mut cb = along(b.embed_l(), rule.lhs(), &cands, b.rule().lhs());
        expand(db, s, store, b.rule().lhs(), &mut cb)?;
        neighbourhood(db, s, store, b.rule(), &cb)?;
        equation_rows(db, s, store, b.rule(), &cb)?;
    }
    Ok(())
}

/// The rows whose path equations pass through a row the step keeps (and so may change: an
/// attribute set, a merge): each equation's paths walked backwards from the kept parts'
/// candidates, one indexed query a step of the path. With them read, checking the equations
/// on the rows read after the step checks every row the step can affect.
fn equation_rows(
    db: &mut dyn Backend,
    s: &Schema,
    store: &mut RowStore,
    rule: &Rule,
    cands: &Cands,
) -> Result<(), DbError> {
    let l = rule.lhs();
    for eq in s.equations() {
        for path in [&eq.lhs, &eq.rhs] {
            for (j, &h) in path.homs.iter().enumerate() {
                let t = s.hom(h).codom;
                for x in l.parts(t).filter(|&x| rule.is_kept(t, x)) {
                    let mut targets = cands[t.idx()][x as usize].clone().unwrap_or_default();
                    for &g in path.homs[..=j].iter().rev() {
                        targets = store.preimages(db, s, g, &targets)?;
                    }
                }
            }
        }
    }
    Ok(())
}

/// The rows a rule's negative conditions and gluing conditions look at, given its left side's
/// candidates: the extensions of each NAC; every row pointing at a candidate of a deleted or
/// merged part; the rows sharing the legs of a key with a part the rule adds.
fn neighbourhood(
    db: &mut dyn Backend,
    s: &Schema,
    store: &mut RowStore,
    rule: &Rule,
    cands: &Cands,
) -> Result<(), DbError> {
    for nac in rule.nacs() {
        let mut cn = along(&nac.map, rule.lhs(), cands, &nac.n);
        expand(db, s, store, &nac.n, &mut cn)?;
    }
    let l = rule.lhs();
    for o in s.obs() {
        for x in l.parts(o).filter(|&x| !rule.is_kept(o, x) || merged(rule, o, x)) {
            let targets = cands[o.idx()][x as usize].clone().unwrap_or_default();
            for &h in s.homs_in(o) {
                store.preimages(db, s, h, &targets)?;
            }
        }
    }
    for (h, x) in key_legs(rule) {
        let targets = cands[s.hom(h).codom.idx()][x as usize].clone().unwrap_or_default();
        store.preimages(db, s, h, &targets)?;
    }
    Ok(())
}

/// Whether `L` part `x` is kept and merged with another kept part by the effect.
fn merged(rule: &Rule, o: ObId, x: u32) -> bool {
    let (k, r) = (rule.glue(), rule.r());
    let Some(kx) = k.parts(o).find(|&kp| rule.l().at(o, kp) == x) else { return false };
    k.parts(o).any(|kp| kp != kx && r.at(o, kp) == r.at(o, kx))
}

/// For each part the rule adds to a type with a key, one leg of the key that lands on a kept
/// part: `(the leg, the L part it lands on)`. Rows sharing the key with the added part point
/// along that leg at that part's image. (A key whose legs all land on added parts meets no
/// existing row.)
fn key_legs(rule: &Rule) -> Vec<(HomId, u32)> {
    let (s, rhs, k) = (rule.lhs().schema(), rule.rhs(), rule.glue());
    let mut out = Vec::new();
    for u in s.uniques() {
        let o = u.ob;
        for y in rhs.parts(o).filter(|&y| !k.parts(o).any(|kp| rule.r().at(o, kp) == y)) {
            let kept_leg = u.homs.iter().find_map(|&h| {
                let (c, t) = (s.hom(h).codom, rhs.subpart(y, h));
                k.parts(c).find(|&kp| rule.r().at(c, kp) == t).map(|kp| (h, rule.l().at(c, kp)))
            });
            out.extend(kept_leg);
        }
    }
    out
}

/// Fetches what the fetched rows point at, and the rows that pass a name on to them (along a
/// naming morphism, at most one each), until nothing is missing.
fn close(db: &mut dyn Backend, s: &Schema, store: &mut RowStore, naming: &[HomId]) -> Result<(), DbError> {
    loop {
        let before = store.len();
        for o in s.obs() {
            for (k, &h) in s.homs_out(o).iter().enumerate() {
                let targets: Vec<i64> = store.rows[o.idx()].values().map(|r| r.homs[k]).collect();
                store.by_key(db, s, s.hom(h).codom, &targets)?;
            }
        }
        for &h in naming {
            let targets: Vec<i64> = store.rows[s.hom(h).codom.idx()].keys().copied().collect();
            store.preimages(db, s, h, &targets)?;
        }
        if store.len() == before {
            return Ok(());
        }
    }
}

/// Names the implied elements along the whole world's naming morphisms; returns the labels
/// the naming gave.
fn name_all(x: &mut CSet, naming: &[HomId]) -> Vec<String> {
    let s = x.schema().clone();
    let had: Vec<Vec<bool>> = s.obs().map(|o| x.parts(o).map(|p| x.label(o, p).is_some()).collect()).collect();
    name_implied_parts_along(x, naming);
    let mut implied: Vec<String> = s
        .obs()
        .flat_map(|o| {
            x.parts(o)
                .filter(|&p| !had[o.idx()][p as usize])
                .filter_map(|p| x.label(o, p).map(str::to_string))
                .collect::<Vec<_>>()
        })
        .collect();
    implied.sort();
    implied.dedup();
    implied
}

/// A row not fetched that carries a label the naming gave (one statement over every table's
/// label index): there the whole world might have withheld the label (already taken), so
/// this read cannot tell.
fn label_elsewhere(
    db: &mut dyn Backend,
    s: &Schema,
    store: &RowStore,
    labels: &[String],
) -> Result<Option<String>, DbError> {
    if labels.is_empty() {
        return Ok(None);
    }
    let columns: Vec<(ObId, &str)> = s.obs().map(|t| (t, LABEL)).collect();
    let found = RowStore::keys_with_text(db, s, &columns, labels)?;
    Ok(found
        .into_iter()
        .find(|(o, k)| !store.rows[o.idx()].contains_key(k))
        .map(|(o, k)| format!("{} row {k}", s.ob_name(o))))
}

//! Display names of a C-set's parts, kept apart from labels: they are for people (`screw.part_is`,
//! `q#3`) and never take part in identifying states.

use crate::cset::Part;
use crate::schema::ObId;
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// A part's display name, packed: 0 for none, else `(base index + 1) << 32 | serial`, where
/// serial 0 is the base itself and serial `k` the base as created by the `k`-th creating
/// rewrite (`q#k`).
type NameTag = u64;

/// The display names of a C-set: per object type a column of tags (empty until a part of the
/// type is named), and the interned bases they point into, with their index by text (a state
/// read back from a database names every part with a base of its own).
#[derive(Clone, Debug, Default)]
pub(crate) struct DisplayNames {
    cols: Vec<Arc<Vec<NameTag>>>,
    bases: Vec<Arc<str>>,
    base_index: FxHashMap<Arc<str>, usize>,
}

impl DisplayNames {
    /// The name of part `x` of `ob`, if it has one.
    pub(crate) fn get(&self, ob: ObId, x: Part) -> Option<String> {
        let tag = *self.cols.get(ob.idx())?.get(x as usize)?;
        let base = self.bases.get(((tag >> 32) as usize).checked_sub(1)?)?;
        Some(match tag as u32 {
            0 => base.to_string(),
            k => match base.split_once('.') {
                Some((g, path)) => format!("{g}#{k}.{path}"),
                None => format!("{base}#{k}"),
            },
        })
    }

    /// Names part `x` of `ob` (one of `n_parts`) after `base`, as created by rewrite `serial`.
    pub(crate) fn set(&mut self, ob: ObId, x: Part, n_parts: usize, base: &Arc<str>, serial: u32) {
        let i = match self.base_index.get(base) {
            Some(&i) => i,
            None => {
                self.bases.push(base.clone());
                self.base_index.insert(base.clone(), self.bases.len() - 1);
                self.bases.len() - 1
            }
        };
        if self.cols.len() <= ob.idx() {
            self.cols.resize_with(ob.idx() + 1, Default::default);
        }
        let col = Arc::make_mut(&mut self.cols[ob.idx()]);
        if col.len() < n_parts {
            col.resize(n_parts, 0);
        }
        col[x as usize] = ((i as u64 + 1) << 32) | u64::from(serial);
    }

    /// Whether some part of `ob` is named (its column is kept in step with the table).
    fn tracks(&self, ob: ObId) -> bool {
        self.cols.get(ob.idx()).is_some_and(|c| !c.is_empty())
    }

    /// A part of `ob` was added: no name.
    pub(crate) fn added(&mut self, ob: ObId) {
        if self.tracks(ob) {
            Arc::make_mut(&mut self.cols[ob.idx()]).push(0);
        }
    }

    /// Part `x` of `ob` was removed and the last one, `last`, moved into its place.
    pub(crate) fn removed(&mut self, ob: ObId, x: Part, last: Part) {
        if self.tracks(ob) {
            let col = Arc::make_mut(&mut self.cols[ob.idx()]);
            col.swap(x as usize, last as usize);
            col.pop();
        }
    }

    /// Part `from` of `ob` is being merged into `into`: `into` keeps its name, or takes `from`'s.
    pub(crate) fn merged(&mut self, ob: ObId, from: Part, into: Part) {
        if !self.tracks(ob) {
            return;
        }
        let col = &self.cols[ob.idx()];
        if col[into as usize] == 0 && col[from as usize] != 0 {
            let t = col[from as usize];
            Arc::make_mut(&mut self.cols[ob.idx()])[into as usize] = t;
        }
    }
}

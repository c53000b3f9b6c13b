//! Attributed C-sets: a world state stored as one table per object type, one foreign-key
//! column per morphism and one data column per attribute (Catlab's `ACSet`).

use crate::chunked::Chunked;
use crate::display::DisplayNames;
use crate::error::CSetError;
use crate::schema::{AttrId, AttrTypeId, HomId, ObId, Path, Schema};
use crate::value::Value;
use smallvec::SmallVec;
use std::sync::Arc;

/// The id of a part (a row) within its table; 0-based here, 1-based in Catlab JSON.
pub type Part = u32;

/// The marker for a morphism value not yet set.
pub const UNDEF: Part = u32::MAX;

/// One preimage list: the parts that a morphism sends to one part, in increasing order.
pub type Preimage = SmallVec<[Part; 4]>;

/// An attributed C-set: a functor from the schema to finite sets, with data attributes.
///
/// Columns are shared between clones (copy-on-write), so cloning a state is cheap and a change
/// copies only the columns it touches. Every morphism has a preimage index, kept in step.
///
/// # Invariants
/// `homs[h].len() == n_parts[dom h]`; `index[h][y]` lists exactly the `x` with `homs[h][x] == y`,
/// sorted; `labels[ob]` is empty or has one entry a part, and so is each column of `names`.
/// Values may be [`UNDEF`] while a C-set is being built;
/// [`CSet::validate`] reports them.
///
/// Labels name generators and take part in identifying states (isomorphisms respect them);
/// names ([`CSet::name`]) are for display only and never do.
#[derive(Clone, Debug)]
pub struct CSet {
    schema: Arc<Schema>,
    n_parts: Vec<u32>,
    homs: Vec<Arc<Vec<Part>>>,
    index: Vec<Arc<Chunked<Preimage>>>,
    attrs: Vec<Arc<Vec<Value>>>,
    n_vars: Vec<u32>,
    labels: Vec<Arc<Vec<Option<Arc<str>>>>>,
    /// Display names (`None` until a part has one: a state without costs one pointer).
    names: Option<Arc<DisplayNames>>,
    creations: u32,
    naming: bool,
}

/// What a path evaluates to on a part.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PathValue {
    /// A part of the path's end object.
    Part(Part),
    /// An attribute value.
    Value(Value),
    /// Some morphism along the path is not set.
    Undefined,
}

impl CSet {
    /// The empty C-set on a schema.
    pub fn new(schema: Arc<Schema>) -> CSet {
        let n_obs = schema.n_obs();
        let n_types = schema.attrtypes().len();
        CSet {
            n_parts: vec![0; n_obs],
            homs: schema.homs().map(|_| Arc::new(Vec::new())).collect(),
            index: schema.homs().map(|_| Arc::new(Chunked::default())).collect(),
            attrs: schema.attrs().map(|_| Arc::new(Vec::new())).collect(),
            n_vars: vec![0; n_types],
            labels: (0..n_obs).map(|_| Arc::new(Vec::new())).collect(),
            names: None,
            creations: 0,
            naming: true,
            schema,
        }
    }

    /// The schema this C-set is typed by.
    pub fn schema(&self) -> &Arc<Schema> {
        &self.schema
    }
    /// The number of parts of an object type.
    pub fn n_parts(&self, ob: ObId) -> u32 {
        self.n_parts[ob.idx()]
    }
    /// The parts of an object type.
    pub fn parts(&self, ob: ObId) -> std::ops::Range<Part> {
        0..self.n_parts[ob.idx()]
    }
    /// The total number of parts over all object types.
    pub fn size(&self) -> usize {
        self.n_parts.iter().map(|&n| n as usize).sum()
    }
    /// The number of attribute variables of an attribute type.
    pub fn n_vars(&self, t: AttrTypeId) -> u32 {
        self.n_vars[t.idx()]
    }
    /// The image of a part under a morphism ([`UNDEF`] if not set).
    pub fn subpart(&self, x: Part, h: HomId) -> Part {
        self.homs[h.idx()][x as usize]
    }
    /// The whole column of a morphism.
    pub fn hom_column(&self, h: HomId) -> &[Part] {
        &self.homs[h.idx()]
    }
    /// The parts that `h` sends to `y` (the preimage), in increasing order.
    pub fn incident(&self, y: Part, h: HomId) -> &[Part] {
        self.index[h.idx()].get(y as usize).map_or(&[], |v| v.as_slice())
    }
    /// The value of an attribute on a part.
    pub fn attr(&self, x: Part, a: AttrId) -> &Value {
        &self.attrs[a.idx()][x as usize]
    }
    /// The whole column of an attribute.
    pub fn attr_column(&self, a: AttrId) -> &[Value] {
        &self.attrs[a.idx()]
    }
    /// The label (the generator's name) of a part, if it has one.
    pub fn label(&self, ob: ObId, x: Part) -> Option<&str> {
        self.labels[ob.idx()].get(x as usize).and_then(|l| l.as_deref())
    }
    /// The label as a shared string, for copying to another C-set cheaply.
    pub fn label_arc(&self, ob: ObId, x: Part) -> Option<&Arc<str>> {
        self.labels[ob.idx()].get(x as usize).and_then(|l| l.as_ref())
    }
    /// Whether any part carries a label.
    pub fn has_labels(&self) -> bool {
        self.labels.iter().any(|l| l.iter().any(Option::is_some))
    }
    /// Finds the part with a given label.
    pub fn find_label(&self, name: &str) -> Option<(ObId, Part)> {
        self.schema.obs().find_map(|ob| {
            self.labels[ob.idx()].iter().position(|l| l.as_deref() == Some(name)).map(|i| (ob, i as Part))
        })
    }

    /// The display name of a part: its label, else the name it was given ([`CSet::set_name`])
    /// or created with (`q#3`: by generator `q` of the third rewrite that created something),
    /// if any. Names never take part in identifying states.
    pub fn name(&self, ob: ObId, x: Part) -> Option<String> {
        if let Some(l) = self.label(ob, x) {
            return Some(l.to_string());
        }
        self.names.as_ref()?.get(ob, x)
    }

    /// The part of `ob` whose [`CSet::name`] is `name`, if any.
    pub fn find_name(&self, ob: ObId, name: &str) -> Option<Part> {
        self.parts(ob).find(|&p| self.name(ob, p).as_deref() == Some(name))
    }

    /// Gives a part a display name (as elaboration names an implied element by its path from
    /// its generator, `screw.part_is`).
    pub fn set_name(&mut self, ob: ObId, x: Part, name: &str) {
        let base = Arc::from(name);
        self.set_name_tag(ob, x, &base, 0);
    }

    /// Forgets every display name and stops naming what rewrites create (for the states a
    /// search stores, which nobody reads names off: plans are replayed from a named state).
    pub fn drop_names(&mut self) {
        self.names = None;
        self.naming = false;
    }

    /// Whether rewrites of this state name what they create (see [`CSet::drop_names`]).
    pub fn is_naming(&self) -> bool {
        self.naming
    }

    /// How many rewrites in this state's history created parts (the serial of the last).
    pub fn creations(&self) -> u32 {
        self.creations
    }

    /// Sets how many creating rewrites this state's history holds, for a state stored and read
    /// back (a world in a database), so that what the next rewrite creates gets a fresh name.
    pub fn set_creations(&mut self, n: u32) {
        self.creations = n;
    }

    /// Counts one more creating rewrite; returns its serial.
    pub(crate) fn next_creation(&mut self) -> u32 {
        self.creations += 1;
        self.creations
    }

    /// Names part `x` after `base`, as created by rewrite `serial` (0: `base` itself).
    pub(crate) fn set_name_tag(&mut self, ob: ObId, x: Part, base: &Arc<str>, serial: u32) {
        let n = self.n_parts(ob) as usize;
        Arc::make_mut(self.names.get_or_insert_with(Default::default)).set(ob, x, n, base, serial);
    }

    /// Adds a part with unset morphisms and fresh variables for its attributes.
    pub fn add_part(&mut self, ob: ObId) -> Part {
        let x = self.n_parts[ob.idx()];
        self.n_parts[ob.idx()] += 1;
        for &h in self.schema.clone().homs_out(ob) {
            Arc::make_mut(&mut self.homs[h.idx()]).push(UNDEF);
        }
        for &h in self.schema.clone().homs_in(ob) {
            Arc::make_mut(&mut self.index[h.idx()]).push(Preimage::new());
        }
        for &a in self.schema.clone().attrs_of(ob) {
            let v = self.add_var(self.schema.attr_codom(a));
            Arc::make_mut(&mut self.attrs[a.idx()]).push(Value::Var(v));
        }
        if !self.labels[ob.idx()].is_empty() {
            Arc::make_mut(&mut self.labels[ob.idx()]).push(None);
        }
        if let Some(n) = &mut self.names {
            Arc::make_mut(n).added(ob);
        }
        x
    }

    /// Adds `n` parts; returns their ids.
    pub fn add_parts(&mut self, ob: ObId, n: u32) -> std::ops::Range<Part> {
        let start = self.n_parts(ob);
        for _ in 0..n {
            self.add_part(ob);
        }
        start..start + n
    }

    /// Adds a fresh attribute variable of a type; returns its index.
    pub fn add_var(&mut self, t: AttrTypeId) -> u32 {
        self.n_vars[t.idx()] += 1;
        self.n_vars[t.idx()] - 1
    }

    /// Sets the number of variables of a type (they must all be unused past `n`).
    pub fn set_n_vars(&mut self, t: AttrTypeId, n: u32) {
        self.n_vars[t.idx()] = n;
    }

    /// Sets the image of `x` under `h`, keeping the preimage index in step.
    pub fn set_subpart(&mut self, x: Part, h: HomId, y: Part) {
        let old = self.homs[h.idx()][x as usize];
        if old == y {
            return;
        }
        let index = Arc::make_mut(&mut self.index[h.idx()]);
        if old != UNDEF {
            let list = index.get_mut(old as usize);
            if let Ok(i) = list.binary_search(&x) {
                list.remove(i);
            }
        }
        if y != UNDEF {
            let list = index.get_mut(y as usize);
            if let Err(i) = list.binary_search(&x) {
                list.insert(i, x);
            }
        }
        Arc::make_mut(&mut self.homs[h.idx()])[x as usize] = y;
    }

    /// Sets an attribute value.
    pub fn set_attr(&mut self, x: Part, a: AttrId, v: Value) {
        Arc::make_mut(&mut self.attrs[a.idx()])[x as usize] = v;
    }

    /// Labels a part (names it, as the generator `bread` names its loaf).
    pub fn set_label(&mut self, ob: ObId, x: Part, label: Option<Arc<str>>) {
        let n = self.n_parts(ob) as usize;
        let col = Arc::make_mut(&mut self.labels[ob.idx()]);
        if col.len() < n {
            col.resize(n, None);
        }
        col[x as usize] = label;
    }

    /// Removes a part by moving the last part into its place (Catlab's pop-and-swap
    /// `rem_part!`). Does not cascade: nothing may still point at `x`.
    ///
    /// Returns the old id of the part that now has id `x`, if one moved.
    pub fn remove_part(&mut self, ob: ObId, x: Part) -> Option<Part> {
        let schema = self.schema.clone();
        debug_assert!(schema.homs_in(ob).iter().all(|&h| self.incident(x, h).is_empty()));
        let last = self.n_parts(ob) - 1;
        for &h in schema.homs_out(ob) {
            self.set_subpart(x, h, UNDEF);
        }
        if x != last {
            for &h in schema.homs_out(ob) {
                let y = self.subpart(last, h);
                self.set_subpart(last, h, UNDEF);
                self.set_subpart(x, h, y);
            }
            for &h in schema.homs_in(ob) {
                let moved = std::mem::take(Arc::make_mut(&mut self.index[h.idx()]).get_mut(last as usize));
                let col = Arc::make_mut(&mut self.homs[h.idx()]);
                for &z in &moved {
                    col[z as usize] = x;
                }
                *Arc::make_mut(&mut self.index[h.idx()]).get_mut(x as usize) = moved;
            }
            for &a in schema.attrs_of(ob) {
                let col = Arc::make_mut(&mut self.attrs[a.idx()]);
                col.swap(x as usize, last as usize);
            }
            if !self.labels[ob.idx()].is_empty() {
                let col = Arc::make_mut(&mut self.labels[ob.idx()]);
                col.swap(x as usize, last as usize);
            }
        }
        for &h in schema.homs_out(ob) {
            Arc::make_mut(&mut self.homs[h.idx()]).pop();
        }
        for &h in schema.homs_in(ob) {
            Arc::make_mut(&mut self.index[h.idx()]).pop();
        }
        for &a in schema.attrs_of(ob) {
            Arc::make_mut(&mut self.attrs[a.idx()]).pop();
        }
        if !self.labels[ob.idx()].is_empty() {
            Arc::make_mut(&mut self.labels[ob.idx()]).pop();
        }
        if let Some(n) = &mut self.names {
            Arc::make_mut(n).removed(ob, x, last);
        }
        self.n_parts[ob.idx()] -= 1;
        (x != last).then_some(last)
    }

    /// Redirects everything that points at `from` to `into`, then removes `from`
    /// (identifying two parts). Returns the old id of the part that moved into `from`'s place.
    pub fn merge_part(&mut self, ob: ObId, from: Part, into: Part) -> Option<Part> {
        let schema = self.schema.clone();
        for &h in schema.homs_in(ob) {
            let pointing: Vec<Part> = self.incident(from, h).to_vec();
            for z in pointing {
                self.set_subpart(z, h, into);
            }
        }
        if self.label(ob, into).is_none() {
            if let Some(l) = self.label_arc(ob, from).cloned() {
                self.set_label(ob, into, Some(l));
            }
        }
        if let Some(n) = &mut self.names {
            Arc::make_mut(n).merged(ob, from, into);
        }
        self.remove_part(ob, from)
    }

    /// Evaluates a path on a part of its start object.
    pub fn eval_path(&self, x: Part, p: &Path) -> PathValue {
        let mut at = x;
        for &h in &p.homs {
            at = self.subpart(at, h);
            if at == UNDEF {
                return PathValue::Undefined;
            }
        }
        match p.attr {
            Some(a) => PathValue::Value(self.attr(at, a).clone()),
            None => PathValue::Part(at),
        }
    }

    /// Checks that this is a valid attributed C-set: every morphism total and in range, every
    /// variable in range, every value of its declared type, every equation and uniqueness
    /// declaration satisfied.
    ///
    /// # Errors
    /// The first violation found, naming the part and the morphism or equation.
    pub fn validate(&self) -> Result<(), CSetError> {
        let s = &*self.schema;
        for h in s.homs() {
            let hom = s.hom(h);
            let n = self.n_parts(hom.codom);
            for (x, &y) in self.hom_column(h).iter().enumerate() {
                if y == UNDEF {
                    return Err(CSetError::Undefined {
                        hom: hom.name.clone(),
                        ob: s.ob_name(hom.dom).into(),
                        part: x as u32 + 1,
                    });
                }
                if y >= n {
                    return Err(CSetError::OutOfRange {
                        hom: hom.name.clone(),
                        ob: s.ob_name(hom.dom).into(),
                        part: x as u32 + 1,
                        value: y + 1,
                        codom: s.ob_name(hom.codom).into(),
                        n,
                    });
                }
            }
        }
        for a in s.attrs() {
            let attr = s.attr(a);
            let t = s.attrtype(attr.codom);
            for (x, v) in self.attr_column(a).iter().enumerate() {
                let bad_var = matches!(v, Value::Var(i) if *i >= self.n_vars(attr.codom));
                if bad_var {
                    return Err(CSetError::VarOutOfRange {
                        attr: attr.name.clone(),
                        ob: s.ob_name(attr.dom).into(),
                        part: x as u32 + 1,
                        var: if let Value::Var(i) = v { i + 1 } else { 0 },
                        attrtype: t.name.clone(),
                        n: self.n_vars(attr.codom),
                    });
                }
                if !v.fits(t.ty) {
                    return Err(CSetError::WrongType {
                        attr: attr.name.clone(),
                        ob: s.ob_name(attr.dom).into(),
                        part: x as u32 + 1,
                        value: v.to_string(),
                        expected: t.ty.to_string(),
                    });
                }
            }
        }
        self.validate_equations()?;
        self.validate_uniques()
    }

    fn validate_equations(&self) -> Result<(), CSetError> {
        let s = &*self.schema;
        for eq in s.equations() {
            for x in self.parts(eq.lhs.start) {
                let (l, r) = (self.eval_path(x, &eq.lhs), self.eval_path(x, &eq.rhs));
                if l != r {
                    let show = |v: &PathValue| match v {
                        PathValue::Part(p) => format!("#{}", p + 1),
                        PathValue::Value(v) => v.to_string(),
                        PathValue::Undefined => "nothing".into(),
                    };
                    return Err(CSetError::EquationFails {
                        equation: eq.name.clone().unwrap_or_else(|| "(unnamed)".into()),
                        ob: s.ob_name(eq.lhs.start).into(),
                        part: x + 1,
                        lhs: s.path_to_string(&eq.lhs),
                        lhs_value: show(&l),
                        rhs: s.path_to_string(&eq.rhs),
                        rhs_value: show(&r),
                    });
                }
            }
        }
        Ok(())
    }

    fn validate_uniques(&self) -> Result<(), CSetError> {
        for u in self.schema.uniques() {
            if let Some((a, b)) = self.unique_violation(u.ob, &u.homs) {
                return Err(CSetError::NotUnique { ob: self.schema.ob_name(u.ob).into(), a: a + 1, b: b + 1 });
            }
        }
        Ok(())
    }

    /// Finds two parts of `ob` that agree on all of `homs`, if any.
    pub fn unique_violation(&self, ob: ObId, homs: &[HomId]) -> Option<(Part, Part)> {
        let mut seen = rustc_hash::FxHashMap::default();
        for x in self.parts(ob) {
            let key: SmallVec<[Part; 4]> = homs.iter().map(|&h| self.subpart(x, h)).collect();
            if let Some(&y) = seen.get(&key) {
                return Some((y, x));
            }
            seen.insert(key, x);
        }
        None
    }

    /// The first part of `ob` whose morphisms `homs` point at `targets` (one each), if any; with
    /// no morphisms, the first part of `ob`.
    pub fn part_with_legs(&self, ob: ObId, homs: &[HomId], targets: &[Part]) -> Option<Part> {
        let Some((&first, rest)) = homs.split_first() else {
            return self.parts(ob).next();
        };
        self.incident(targets[0], first)
            .iter()
            .copied()
            .find(|&p| rest.iter().zip(&targets[1..]).all(|(&h, &t)| self.subpart(p, h) == t))
    }

    /// Whether `self` holds `other`'s very columns for a type (its parts, labels, attributes
    /// and morphisms out, shared copy-on-write and untouched since): then the type's tables
    /// are equal without comparing them.
    pub fn shares_type_columns(&self, other: &CSet, ob: ObId) -> bool {
        let s = &self.schema;
        self.n_parts[ob.idx()] == other.n_parts[ob.idx()]
            && Arc::ptr_eq(&self.labels[ob.idx()], &other.labels[ob.idx()])
            && s.homs_out(ob).iter().all(|&h| Arc::ptr_eq(&self.homs[h.idx()], &other.homs[h.idx()]))
            && s.attrs_of(ob).iter().all(|&a| Arc::ptr_eq(&self.attrs[a.idx()], &other.attrs[a.idx()]))
    }

    /// Whether two C-sets hold the same column for a morphism (shared, or equal).
    pub fn same_hom_column(&self, other: &CSet, h: HomId) -> bool {
        Arc::ptr_eq(&self.homs[h.idx()], &other.homs[h.idx()]) || self.homs[h.idx()] == other.homs[h.idx()]
    }

    /// Whether two C-sets hold the very same column for an attribute (shared copy-on-write).
    pub fn shares_attr_column(&self, other: &CSet, a: AttrId) -> bool {
        Arc::ptr_eq(&self.attrs[a.idx()], &other.attrs[a.idx()])
    }

    /// Whether two C-sets hold the very same label column for a type (shared copy-on-write).
    pub fn shares_labels(&self, other: &CSet, ob: ObId) -> bool {
        Arc::ptr_eq(&self.labels[ob.idx()], &other.labels[ob.idx()])
    }

    /// Finds a part of `ob` other than `x` that agrees with `x` on all of `homs` (with no
    /// legs, every other part of `ob` does, as [`CSet::validate`] sees it).
    pub fn duplicate_of(&self, ob: ObId, x: Part, homs: &[HomId]) -> Option<Part> {
        let Some((&first, rest)) = homs.split_first() else {
            return self.parts(ob).find(|&y| y != x);
        };
        self.incident(self.subpart(x, first), first)
            .iter()
            .copied()
            .find(|&y| y != x && rest.iter().all(|&h| self.subpart(y, h) == self.subpart(x, h)))
    }
}

impl PartialEq for CSet {
    /// Equality of the tables as stored (same ids), not isomorphism; labels are ignored.
    fn eq(&self, other: &CSet) -> bool {
        (Arc::ptr_eq(&self.schema, &other.schema) || *self.schema == *other.schema)
            && self.n_parts == other.n_parts
            && self.n_vars == other.n_vars
            && self.homs == other.homs
            && self.attrs == other.attrs
    }
}

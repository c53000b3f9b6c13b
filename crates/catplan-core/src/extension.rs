//! Extensions of a match along a map `L -> N` (a NAC's pattern, a `forall` block's
//! precondition): the images and variable values the match fixes for the search of `N`.

use crate::cset::{CSet, Part, UNDEF};
use crate::morphism::Morphism;
use crate::schema::{AttrTypeId, ObId};
use crate::value::Value;

/// The images of the `N` parts `bound` and the values of the `N` variables `bound_vars` (as
/// `map.image()` lists them) that a match of `lhs` (`get` each part's image, `var` each
/// variable's value) fixes; `None` when two `L` parts that `map` sends to one `N` part have
/// different images, so no extension exists.
pub(crate) fn initial_values(
    lhs: &CSet,
    map: &Morphism,
    bound: &[(ObId, Part)],
    bound_vars: &[(AttrTypeId, u32)],
    get: &dyn Fn(ObId, Part) -> Part,
    var: &dyn Fn(AttrTypeId, u32) -> Option<Value>,
) -> Option<(Vec<Part>, Vec<Value>)> {
    let mut values = Vec::with_capacity(bound.len());
    for &(o, y) in bound {
        let mut img = UNDEF;
        for xl in lhs.parts(o).filter(|&xl| map.at(o, xl) == y) {
            let v = get(o, xl);
            if img != UNDEF && img != v {
                return None;
            }
            img = v;
        }
        values.push(img);
    }
    let mut vars = Vec::with_capacity(bound_vars.len());
    for &(t, j) in bound_vars {
        let src = map.var_component(t).iter().position(|v| *v == Value::Var(j));
        vars.push(src.and_then(|i| var(t, i as u32)).unwrap_or(Value::Var(u32::MAX)));
    }
    Some((values, vars))
}

//! Static numeric functions (`:action-costs`): every function of `(:functions ...)` but
//! `total-cost` is read as a relation over its arguments, whose facts are the initial state's
//! `(= (road-length a b) 7)` entries, each with its value. No effect may change such a function
//! (numeric effects other than `total-cost` increases are refused), so an action whose cost is
//! `(increase (total-cost) (road-length ?a ?b))` matches the fact `(road-length ?a ?b)` as a
//! static precondition and costs its value (PDDL.md, "Action costs").

use super::condition::{type_of, Decls};
use super::error::{PddlError, PddlErrorKind};
use super::normalize::{Ctx, NAtom, NPred};
use catplan_pddl::{Atom, Domain, FunctionTerm, InitElement, Problem, Type};
use std::collections::HashMap;

/// What an action's effect adds to `total-cost`: a number, or a function term.
#[derive(Clone, Copy, Debug)]
pub(crate) enum CostTerm<'a> {
    /// `(increase (total-cost) 3)`.
    Number(f64),
    /// `(increase (total-cost) (road-length ?a ?b))`.
    Function(&'a FunctionTerm),
}

/// The static functions, as predicates after the domain's own.
#[derive(Clone, Debug, Default)]
pub(crate) struct Functions {
    /// Per predicate of the task: whether it is a function.
    pub(crate) is_function: Vec<bool>,
    /// The value of each ground function term the initial state gives.
    pub(crate) values: HashMap<NAtom<usize>, f64>,
}

impl Functions {
    /// Whether predicate `p` is a function.
    pub(crate) fn is(&self, p: usize) -> bool {
        self.is_function.get(p).copied().unwrap_or(false)
    }

    /// Whether every value is an integer (the values are then written as integers).
    pub(crate) fn integral(&self) -> bool {
        self.values.values().all(|v| v.fract() == 0.0)
    }

    /// The smallest value of function `p` (0 if it has none): a lower bound of what an action
    /// costing `p` costs.
    pub(crate) fn min_value(&self, p: usize) -> f64 {
        let min = self.values.iter().filter(|(a, _)| a.pred == p).map(|(_, &v)| v).fold(f64::INFINITY, f64::min);
        if min.is_finite() {
            min.max(0.0)
        } else {
            0.0
        }
    }
}

/// Declares the domain's functions (but `total-cost`) as predicates after `preds`.
///
/// # Errors
/// A function whose value is not a number, a name given to a predicate and a function, or an
/// undeclared argument type.
pub(crate) fn declare(
    dc: &Ctx<'_>,
    d: &Domain,
    type_index: &HashMap<String, usize>,
    preds: &mut Vec<NPred>,
    pred_index: &mut HashMap<String, usize>,
) -> Result<Vec<bool>, PddlError> {
    let mut is_function = vec![false; preds.len()];
    for f in d.functions.iter().filter(|f| f.name.as_str() != "total-cost") {
        if !matches!(&f.ty, Type::Name(n) if n.as_str() == "number") {
            return Err(dc.unsupported(f.name.span(), "functions whose values are not numbers (object fluents)"));
        }
        if pred_index.insert(f.name.as_str().to_string(), preds.len()).is_some() {
            let msg = format!("`{}` is declared twice (as a predicate or a function)", f.name);
            return Err(dc.err(PddlErrorKind::Duplicate, f.name.span(), msg));
        }
        let args = f.parameters.iter().map(|tn| type_of(dc, type_index, &tn.ty)).collect::<Result<_, _>>()?;
        preds.push(NPred { name: f.name.original().to_string(), args });
        is_function.push(true);
    }
    Ok(is_function)
}

/// The atom `(f t1 ...)` a function term stands for.
pub(crate) fn atom_of(f: &FunctionTerm) -> Atom {
    Atom { predicate: f.name.clone(), args: f.args.clone(), span: f.span }
}

/// The initial values of the functions: each `(= (f a ...) v)` as a fact of `f` (appended to
/// `init`) with its value.
///
/// # Errors
/// An ill-typed or undeclared argument, a negative value, two values for one term.
pub(crate) fn read_values(
    decls: &Decls<'_>,
    pc: &Ctx<'_>,
    p: &Problem,
    is_function: &[bool],
    init: &mut Vec<NAtom<usize>>,
) -> Result<HashMap<NAtom<usize>, f64>, PddlError> {
    let mut values = HashMap::new();
    for el in &p.init {
        let InitElement::FunctionValue { function, value, span } = el else { continue };
        match decls.pred_index.get(function.name.as_str()) {
            Some(&i) if is_function.get(i).copied().unwrap_or(false) => {}
            _ => continue,
        }
        let g = decls.ground(pc, &atom_of(function))?;
        let v = value.value();
        if !v.is_finite() || v < 0.0 {
            let msg = format!("`{}` is {v}; action costs must be finite and non-negative", function.name);
            return Err(pc.err(PddlErrorKind::Unsupported, *span, msg));
        }
        match values.insert(g.clone(), v) {
            Some(w) if w != v => {
                let msg = format!("`{}` is given two values ({w} and {v})", function.name);
                return Err(pc.err(PddlErrorKind::Duplicate, *span, msg));
            }
            Some(_) => {}
            None => init.push(g),
        }
    }
    Ok(values)
}

//! Reading preconditions and goals into [`NCond`]s: conjunctions of atoms, equalities and
//! negative literals; positive `exists`, whose variables join the condition's (typed, and
//! matched like parameters); and negative conditions, `(not (exists (?v ...) body))` and
//! `(not (and ...))`, whose body is a conjunction of positive atoms, nested `exists` and
//! inequalities that involve its own variables. Everything else is refused at its place.

use super::error::{PddlError, PddlErrorKind};
use super::normalize::{Ctx, NAtom, NCond, NNeg, NObject, NParam, NPred, NTerm, NType};
use catplan_pddl::{Atom, Condition, Term, Type, TypedName};
use std::collections::HashMap;

/// The declarations of a domain and problem that conditions are checked against.
pub(crate) struct Decls<'a> {
    pub(crate) types: &'a [NType],
    /// Each type's index, by lowercase name.
    pub(crate) type_index: &'a HashMap<String, usize>,
    /// Per type, its ancestors including itself.
    pub(crate) ancestors: &'a [Vec<bool>],
    /// The domain's constants, then the problem's objects.
    pub(crate) objects: &'a [NObject],
    /// Each object's index, by lowercase name.
    pub(crate) obj_index: &'a HashMap<String, usize>,
    pub(crate) preds: &'a [NPred],
    /// Each predicate's index, by lowercase name.
    pub(crate) pred_index: &'a HashMap<String, usize>,
}

impl Decls<'_> {
    /// The types a declaration names (several for `(either ...)`).
    pub(crate) fn type_of(&self, c: &Ctx<'_>, ty: &Type) -> Result<Vec<usize>, PddlError> {
        type_of(c, self.type_index, ty)
    }

    /// Whether something with one of the types `have` fits one of the types `want`.
    pub(crate) fn fits(&self, have: &[usize], want: &[usize]) -> bool {
        have.iter().any(|&t| want.iter().any(|&u| self.ancestors[t][u]))
    }

    /// The predicate of an atom, checked to be declared and given the right number of arguments.
    pub(crate) fn pred(&self, c: &Ctx<'_>, a: &Atom) -> Result<usize, PddlError> {
        let i = *self.pred_index.get(a.predicate.as_str()).ok_or_else(|| {
            c.err(PddlErrorKind::Undeclared, a.predicate.span(), format!("predicate `{}` is not declared", a.predicate))
        })?;
        let want = self.preds[i].args.len();
        if want != a.args.len() {
            let s = if want == 1 { "" } else { "s" };
            let msg = format!("predicate `{}` takes {want} argument{s}, given {}", a.predicate, a.args.len());
            return Err(c.err(PddlErrorKind::Type, a.span, msg));
        }
        Ok(i)
    }

    /// A ground atom of the initial state, its objects checked against the predicate's types.
    pub(crate) fn ground(&self, c: &Ctx<'_>, at: &Atom) -> Result<NAtom<usize>, PddlError> {
        let pred = self.pred(c, at)?;
        let mut args = Vec::new();
        for (k, t) in at.args.iter().enumerate() {
            let o = match t {
                Term::Name(n) => *self.obj_index.get(n.as_str()).ok_or_else(|| {
                    c.err(PddlErrorKind::Undeclared, n.span(), format!("object `{n}` is not declared"))
                })?,
                Term::Variable(n) => {
                    let msg = format!("`?{n}` is a variable; the initial state is ground");
                    return Err(c.err(PddlErrorKind::Undeclared, n.span(), msg));
                }
            };
            if !self.fits(&self.objects[o].types, &self.preds[pred].args[k]) {
                return Err(self.type_mismatch(c, t, &self.objects[o].types, pred, k));
            }
            args.push(o);
        }
        Ok(NAtom { pred, args })
    }

    /// The error for argument `k` of predicate `pred` given a term of the types `have`.
    fn type_mismatch(&self, c: &Ctx<'_>, t: &Term, have: &[usize], pred: usize, k: usize) -> PddlError {
        let show = |ts: &[usize]| {
            let names: Vec<&str> = ts.iter().map(|&t| self.types[t].name.as_str()).collect();
            if names.len() == 1 {
                format!("`{}`", names[0])
            } else {
                format!("`(either {})`", names.join(" "))
            }
        };
        let what = match t {
            Term::Variable(n) => format!("`?{n}`"),
            Term::Name(n) => format!("`{n}`"),
        };
        let p = &self.preds[pred];
        let msg = format!(
            "{what} has type {}, but argument {} of `{}` must be of type {}",
            show(have),
            k + 1,
            p.name,
            show(&p.args[k])
        );
        c.err(PddlErrorKind::Type, t.span(), msg)
    }
}

/// The types a declaration names, looked up in `index`.
pub(crate) fn type_of(c: &Ctx<'_>, index: &HashMap<String, usize>, ty: &Type) -> Result<Vec<usize>, PddlError> {
    let mut out = Vec::new();
    for n in ty.names() {
        let t = *index
            .get(n.as_str())
            .ok_or_else(|| c.err(PddlErrorKind::Undeclared, n.span(), format!("type `{n}` is not declared")))?;
        if !out.contains(&t) {
            out.push(t);
        }
    }
    Ok(out)
}

/// Reads the conditions of one action (its parameters in scope, the domain's constants
/// nameable) or of the goal (every object nameable), and the atoms of an action's effect.
pub(crate) struct Reader<'a> {
    d: &'a Decls<'a>,
    c: &'a Ctx<'a>,
    /// The action's name; `None` in the goal.
    action: Option<&'a str>,
    /// Objects with a smaller index may be named.
    visible: usize,
    /// The variables in scope, innermost last.
    scope: Vec<(String, NTerm)>,
    /// The condition read so far.
    pub(crate) cond: NCond,
}

impl<'a> Reader<'a> {
    /// A reader for action `name`, whose parameters are `params`.
    pub(crate) fn action(d: &'a Decls<'a>, c: &'a Ctx<'a>, name: &'a str, visible: usize, params: Vec<NParam>) -> Self {
        let scope = params.iter().enumerate().map(|(i, p)| (p.name.to_lowercase(), NTerm::Param(i))).collect();
        Reader { d, c, action: Some(name), visible, scope, cond: NCond { vars: params, ..NCond::default() } }
    }

    /// A reader for the goal.
    pub(crate) fn goal(d: &'a Decls<'a>, c: &'a Ctx<'a>) -> Self {
        Reader { d, c, action: None, visible: d.objects.len(), scope: Vec::new(), cond: NCond::default() }
    }

    /// What the conditions read are, for messages.
    fn what(&self) -> &'static str {
        if self.action.is_some() {
            "preconditions"
        } else {
            "goals"
        }
    }

    /// Reads a condition into [`Reader::cond`].
    pub(crate) fn read(&mut self, cond: &Condition) -> Result<(), PddlError> {
        match cond {
            Condition::And { parts, .. } => parts.iter().try_for_each(|p| self.read(p)),
            Condition::Atom(a) => {
                let x = self.atom(a, &[])?;
                self.cond.pre.push(x);
                Ok(())
            }
            Condition::Equality { left, right, .. } => {
                let pair = (self.term(left)?, self.term(right)?);
                self.cond.eq.push(pair);
                Ok(())
            }
            Condition::Exists { variables, body, .. } => {
                let depth = self.scope.len();
                let vars = self.declare(variables, self.cond.vars.len(), NTerm::Param)?;
                self.cond.vars.extend(vars);
                self.read(body)?;
                self.scope.truncate(depth);
                Ok(())
            }
            Condition::Not { condition, span } => self.read_not(condition, *span),
            other => Err(self.refuse(other)),
        }
    }

    /// Reads `(not inner)`: a negative literal, an inequality or a negative condition.
    fn read_not(&mut self, inner: &Condition, span: catplan_pddl::Span) -> Result<(), PddlError> {
        match inner {
            Condition::Atom(a) => {
                let x = self.atom(a, &[])?;
                self.cond.neg.push(NNeg { atoms: vec![x], ..NNeg::default() });
                Ok(())
            }
            Condition::Equality { left, right, .. } => {
                let pair = (self.term(left)?, self.term(right)?);
                self.cond.neq.push(pair);
                Ok(())
            }
            Condition::And { .. } | Condition::Exists { .. } => {
                let depth = self.scope.len();
                let mut neg = NNeg::default();
                self.neg_part(inner, &mut neg)?;
                self.scope.truncate(depth);
                self.cond.neg.push(neg);
                Ok(())
            }
            Condition::Comparison { span, .. } => {
                Err(self.c.unsupported(*span, "numeric conditions (numeric fluents)"))
            }
            Condition::Unsupported(u) => Err(self.c.unsupported(u.span, u.kind.description())),
            _ => {
                let what =
                    format!("negated compound {} (`not` of anything but an atom, `=`, `and` or `exists`)", self.what());
                Err(self.c.unsupported(span, &what))
            }
        }
    }

    /// Reads the body of a negative condition into `neg`: positive atoms, nested `exists`
    /// (more variables of its own) and inequalities that involve its variables.
    fn neg_part(&mut self, cond: &Condition, neg: &mut NNeg) -> Result<(), PddlError> {
        let inside = "inside a negated `and` or `exists`";
        match cond {
            Condition::And { parts, .. } => parts.iter().try_for_each(|p| self.neg_part(p, neg)),
            Condition::Atom(a) => {
                let x = self.atom(a, &neg.vars)?;
                neg.atoms.push(x);
                Ok(())
            }
            Condition::Exists { variables, body, .. } => {
                let vars = self.declare(variables, neg.vars.len(), NTerm::Own)?;
                neg.vars.extend(vars);
                self.neg_part(body, neg)
            }
            Condition::Not { condition, span } => match &**condition {
                Condition::Equality { left, right, span } => {
                    let (l, r) = (self.term(left)?, self.term(right)?);
                    if !matches!(l, NTerm::Own(_)) && !matches!(r, NTerm::Own(_)) {
                        let what = format!("inequalities {inside} that name none of its variables");
                        return Err(self.c.unsupported(*span, &what));
                    }
                    neg.neq.push((l, r));
                    Ok(())
                }
                _ => Err(self
                    .c
                    .unsupported(*span, &format!("nested negations (`not` {inside}, other than `(not (= ...))`)"))),
            },
            Condition::Equality { span, .. } => Err(self.c.unsupported(*span, &format!("equalities {inside}"))),
            other => Err(self.refuse(other)),
        }
    }

    /// The error for a construct no condition may hold.
    fn refuse(&self, cond: &Condition) -> PddlError {
        let what = self.what();
        match cond {
            Condition::Or { span, .. } => self.c.unsupported(*span, &format!("disjunctive {what} (`or`)")),
            Condition::Imply { span, .. } => self.c.unsupported(*span, &format!("implications in {what} (`imply`)")),
            Condition::Forall { span, .. } => self.c.unsupported(*span, &format!("universal {what} (`forall`)")),
            Condition::Unsupported(u) => self.c.unsupported(u.span, u.kind.description()),
            other => self.c.unsupported(other.span(), "numeric conditions (numeric fluents)"),
        }
    }

    /// Declares quantified variables, numbered from `next`: puts each into scope as
    /// `term(index)` and returns them.
    fn declare(
        &mut self,
        variables: &[TypedName],
        next: usize,
        term: fn(usize) -> NTerm,
    ) -> Result<Vec<NParam>, PddlError> {
        let first = self.scope.len();
        let mut vars = Vec::new();
        for tn in variables {
            let name = tn.name.as_str().to_string();
            if self.scope[first..].iter().any(|(n, _)| *n == name) {
                let msg = format!("variable `?{}` is declared twice in one quantifier", tn.name);
                return Err(self.c.err(PddlErrorKind::Duplicate, tn.name.span(), msg));
            }
            let types = self.d.type_of(self.c, &tn.ty)?;
            self.scope.push((name, term(next + vars.len())));
            vars.push(NParam { name: tn.name.original().to_string(), types, span: tn.name.span() });
        }
        Ok(vars)
    }

    /// How many variables are in scope (to [`Reader::truncate`] back to).
    pub(crate) fn depth(&self) -> usize {
        self.scope.len()
    }

    /// Drops the variables declared since the scope had `depth` of them.
    pub(crate) fn truncate(&mut self, depth: usize) {
        self.scope.truncate(depth);
    }

    /// Declares the variables of a `forall` effect as own variables numbered after `outer`
    /// (the enclosing `forall`s' variables) and returns them.
    pub(crate) fn declare_own(&mut self, variables: &[TypedName], outer: &[NParam]) -> Result<Vec<NParam>, PddlError> {
        self.declare(variables, outer.len(), NTerm::Own)
    }

    /// A term: a variable in scope, or an object that may be named here.
    pub(crate) fn term(&self, t: &Term) -> Result<NTerm, PddlError> {
        match t {
            Term::Variable(n) => {
                self.scope.iter().rev().find(|(s, _)| s == n.as_str()).map(|&(_, t)| t).ok_or_else(|| {
                    let msg = match self.action {
                        Some(a) => format!("`?{n}` is not a parameter of `{a}`"),
                        None => format!("`?{n}` is not declared (the goal's variables are those of its `exists`)"),
                    };
                    self.c.err(PddlErrorKind::Undeclared, n.span(), msg)
                })
            }
            Term::Name(n) => match self.d.obj_index.get(n.as_str()) {
                Some(&o) if o < self.visible => Ok(NTerm::Obj(o)),
                _ => {
                    let what = if self.action.is_some() { "constant" } else { "object" };
                    Err(self.c.err(PddlErrorKind::Undeclared, n.span(), format!("{what} `{n}` is not declared")))
                }
            },
        }
    }

    /// The types a term may have; `own` are the variables of the negative condition it is in.
    fn types_of<'b>(&'b self, t: NTerm, own: &'b [NParam]) -> &'b [usize] {
        match t {
            NTerm::Param(i) => &self.cond.vars[i].types,
            NTerm::Own(i) => &own[i].types,
            NTerm::Obj(o) => &self.d.objects[o].types,
        }
    }

    /// An atom over terms in scope, its arguments checked against the predicate's types
    /// (every type a variable may have must fit); `own` as for [`Reader::types_of`].
    pub(crate) fn atom(&self, at: &Atom, own: &[NParam]) -> Result<NAtom<NTerm>, PddlError> {
        let pred = self.d.pred(self.c, at)?;
        let mut args = Vec::new();
        for (k, t) in at.args.iter().enumerate() {
            let nt = self.term(t)?;
            let have = self.types_of(nt, own);
            let want = &self.d.preds[pred].args[k];
            let ok = match nt {
                NTerm::Obj(_) => self.d.fits(have, want),
                _ => have.iter().all(|&h| self.d.fits(&[h], want)),
            };
            if !ok {
                return Err(self.d.type_mismatch(self.c, t, have, pred, k));
            }
            args.push(nt);
        }
        Ok(NAtom { pred, args })
    }
}

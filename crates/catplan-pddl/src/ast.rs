//! The typed syntax tree of PDDL domains and problems.
//!
//! The tree follows the PDDL 3.1 grammar closely and keeps every construct the parser
//! recognises, including those a STRIPS translator will refuse (`or`, `forall`, `when`,
//! numeric effects, `:derived`, ...), so that the refusal can point at the construct's
//! [`Span`]. Every node carries the span it was parsed from; [`Domain::without_spans`] and
//! [`Problem::without_spans`] give a copy with all spans zeroed, for comparing trees.
//!
//! Names are case-insensitive in PDDL: a [`Name`] keeps the spelling as written and a
//! lowercase form that comparisons should use.

use std::fmt;

use crate::span::Span;

/// A name (of a type, object, predicate, action, requirement or variable) with its span.
///
/// The text of a variable `?x` is `x` and that of a requirement `:strips` is `strips`; the
/// span covers the `?` or `:` as well.
///
/// # Invariants
///
/// [`Name::as_str`] is the lowercase form of [`Name::original`].
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Name {
    lower: String,
    original: String,
    span: Span,
}

impl Name {
    /// Returns the name spelled `original`, found at `span`.
    pub fn new(original: impl Into<String>, span: Span) -> Name {
        let original = original.into();
        Name { lower: original.to_lowercase(), original, span }
    }

    /// Returns the lowercase name, which is what PDDL compares.
    pub fn as_str(&self) -> &str {
        &self.lower
    }

    /// Returns the name as written in the source.
    pub fn original(&self) -> &str {
        &self.original
    }

    /// Returns where the name was written.
    pub fn span(&self) -> Span {
        self.span
    }

    pub(crate) fn clear_span(&mut self) {
        self.span = Span::default();
    }
}

impl fmt::Display for Name {
    /// Writes the original spelling.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.original)
    }
}

/// A PDDL domain file: `(define (domain NAME) ...)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Domain {
    /// The domain's name.
    pub name: Name,
    /// The requirement flags, without their leading `:` (e.g. `strips`, `typing`).
    pub requirements: Vec<Name>,
    /// The type declarations of `(:types ...)`; an undeclared parent is `object`.
    pub types: Vec<TypedName>,
    /// The constants of `(:constants ...)`, typed `object` unless stated.
    pub constants: Vec<TypedName>,
    /// The predicate declarations of `(:predicates ...)`.
    pub predicates: Vec<PredicateDecl>,
    /// The function declarations of `(:functions ...)` (`:action-costs`, `:numeric-fluents`).
    pub functions: Vec<FunctionDecl>,
    /// The actions, in file order.
    pub actions: Vec<Action>,
    /// The derived predicates' rules (`(:derived (p ?x - t) condition)`), in file order.
    pub derived: Vec<DerivedRule>,
    /// Sections that are recognised but not represented (`:derived`, `:durative-action`, ...).
    pub unsupported: Vec<Unsupported>,
    /// From `(define` to its `)`.
    pub span: Span,
}

/// A PDDL problem file: `(define (problem NAME) (:domain NAME) ...)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// The problem's name.
    pub name: Name,
    /// The name of the domain it is for.
    pub domain: Name,
    /// The requirement flags, without their leading `:`.
    pub requirements: Vec<Name>,
    /// The objects of `(:objects ...)`, typed `object` unless stated.
    pub objects: Vec<TypedName>,
    /// The initial state: ground atoms and initial function values.
    pub init: Vec<InitElement>,
    /// The goal, if given.
    pub goal: Option<Condition>,
    /// The metric, if given.
    pub metric: Option<Metric>,
    /// Sections that are recognised but not represented (`:constraints`, `:length`).
    pub unsupported: Vec<Unsupported>,
    /// From `(define` to its `)`.
    pub span: Span,
}

/// A parsed PDDL file, which is either a domain or a problem.
// One value per file, so the size difference between the variants does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PddlFile {
    /// A domain file.
    Domain(Domain),
    /// A problem file.
    Problem(Problem),
}

/// An entry of a typed list: `a - t`, `?x - (either t u)` or an untyped `a`.
///
/// Used for type declarations (the type is the parent), constants, objects, and parameters
/// (the name is a variable, without its `?`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TypedName {
    /// The declared name.
    pub name: Name,
    /// Its type; `object` (or `number` for functions) when none was written.
    pub ty: Type,
}

/// A type: a type name or `(either t1 t2 ...)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Type {
    /// A single type name. An omitted type is `object` with an empty span after the name it
    /// types.
    Name(Name),
    /// `(either t1 t2 ...)`: any of the listed types.
    Either {
        /// The alternatives.
        types: Vec<Name>,
        /// From `(either` to its `)`.
        span: Span,
    },
}

/// A predicate declaration `(p ?x - t ?y)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PredicateDecl {
    /// The predicate's name.
    pub name: Name,
    /// The typed parameters (variables).
    pub parameters: Vec<TypedName>,
    /// From `(` to `)`.
    pub span: Span,
}

/// A function declaration `(total-cost) - number` or `(road-length ?a ?b - place)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FunctionDecl {
    /// The function's name.
    pub name: Name,
    /// The typed parameters (variables).
    pub parameters: Vec<TypedName>,
    /// The result type; `number` when none was written.
    pub ty: Type,
    /// From `(` to `)` of the function skeleton.
    pub span: Span,
}

/// An action schema `(:action NAME :parameters (...) :precondition GD :effect EFFECT)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Action {
    /// The action's name.
    pub name: Name,
    /// The typed parameters (variables); empty if `:parameters` is left out.
    pub parameters: Vec<TypedName>,
    /// The precondition, if given (`()` parses as an empty `and`).
    pub precondition: Option<Condition>,
    /// The effect, if given (`()` parses as an empty `and`).
    pub effect: Option<Effect>,
    /// From `(:action` to its `)`.
    pub span: Span,
}

/// A rule of a derived predicate, `(:derived (p ?x - t ...) condition)`: `p` holds of the
/// objects for which the condition holds (several rules of one predicate are alternatives).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DerivedRule {
    /// The derived predicate and its typed parameters.
    pub head: PredicateDecl,
    /// The condition over the parameters.
    pub condition: Condition,
    /// From `(:derived` to its `)`.
    pub span: Span,
}

/// A term: an object or constant name, or a variable.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Term {
    /// An object or constant name.
    Name(Name),
    /// A variable (the name is without its `?`).
    Variable(Name),
}

/// An atom `(p t1 t2 ...)`: a predicate applied to terms.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Atom {
    /// The predicate's name.
    pub predicate: Name,
    /// The arguments.
    pub args: Vec<Term>,
    /// From `(` to `)`.
    pub span: Span,
}

/// A goal description (a precondition or a goal).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Condition {
    /// `(and c1 c2 ...)`; an empty list `()` is an empty conjunction.
    And {
        /// The conjuncts.
        parts: Vec<Condition>,
        /// From `(and` to its `)`.
        span: Span,
    },
    /// `(or c1 c2 ...)`.
    Or {
        /// The disjuncts.
        parts: Vec<Condition>,
        /// From `(or` to its `)`.
        span: Span,
    },
    /// `(not c)`.
    Not {
        /// The negated condition.
        condition: Box<Condition>,
        /// From `(not` to its `)`.
        span: Span,
    },
    /// `(imply a b)`.
    Imply {
        /// The antecedent `a`.
        antecedent: Box<Condition>,
        /// The consequent `b`.
        consequent: Box<Condition>,
        /// From `(imply` to its `)`.
        span: Span,
    },
    /// `(exists (?x - t ...) c)`.
    Exists {
        /// The bound variables.
        variables: Vec<TypedName>,
        /// The quantified condition.
        body: Box<Condition>,
        /// From `(exists` to its `)`.
        span: Span,
    },
    /// `(forall (?x - t ...) c)`.
    Forall {
        /// The bound variables.
        variables: Vec<TypedName>,
        /// The quantified condition.
        body: Box<Condition>,
        /// From `(forall` to its `)`.
        span: Span,
    },
    /// An atom `(p t1 ...)`.
    Atom(Atom),
    /// `(= t1 t2)` between two terms (`:equality`).
    Equality {
        /// The left term.
        left: Term,
        /// The right term.
        right: Term,
        /// From `(=` to its `)`.
        span: Span,
    },
    /// A numeric comparison such as `(< (fuel ?t) 10)` (`:numeric-fluents`).
    Comparison {
        /// The comparison operator.
        op: Comparison,
        /// The left operand.
        left: NumExpr,
        /// The right operand.
        right: NumExpr,
        /// From `(` to `)`.
        span: Span,
    },
    /// A recognised construct that is not represented, e.g. `(preference ...)`.
    Unsupported(Unsupported),
}

/// A numeric comparison operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Comparison {
    /// `=`
    Equal,
    /// `<`
    Less,
    /// `<=`
    LessEqual,
    /// `>`
    Greater,
    /// `>=`
    GreaterEqual,
}

/// An effect.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Effect {
    /// `(and e1 e2 ...)`; an empty list `()` is an empty conjunction.
    And {
        /// The conjuncts.
        parts: Vec<Effect>,
        /// From `(and` to its `)`.
        span: Span,
    },
    /// An atom made true (add effect).
    Add(Atom),
    /// `(not atom)`: an atom made false (delete effect).
    Delete {
        /// The deleted atom.
        atom: Atom,
        /// From `(not` to its `)`.
        span: Span,
    },
    /// `(forall (?x - t ...) e)`: a universally quantified effect.
    Forall {
        /// The bound variables.
        variables: Vec<TypedName>,
        /// The quantified effect.
        body: Box<Effect>,
        /// From `(forall` to its `)`.
        span: Span,
    },
    /// `(when c e)`: a conditional effect.
    When {
        /// The condition.
        condition: Condition,
        /// The effect applied when the condition holds.
        effect: Box<Effect>,
        /// From `(when` to its `)`.
        span: Span,
    },
    /// A numeric effect such as `(increase (total-cost) 1)`.
    Numeric {
        /// The assignment operator.
        op: NumericOp,
        /// The function value that changes.
        target: FunctionTerm,
        /// The operand.
        value: NumExpr,
        /// From `(` to `)`.
        span: Span,
    },
}

/// A numeric assignment operator of an effect.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NumericOp {
    /// `assign`
    Assign,
    /// `increase`
    Increase,
    /// `decrease`
    Decrease,
    /// `scale-up`
    ScaleUp,
    /// `scale-down`
    ScaleDown,
}

/// A function application `(f t1 ...)`; a bare `f` parses as `(f)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FunctionTerm {
    /// The function's name.
    pub name: Name,
    /// The arguments.
    pub args: Vec<Term>,
    /// From `(` to `)`, or the bare name.
    pub span: Span,
}

/// A decimal number as written, e.g. `1` or `2.5`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Number {
    text: String,
    span: Span,
}

impl Number {
    /// Returns the number written `text` at `span`, or `None` if `text` is not of the form
    /// `-?[0-9]+(.[0-9]*)?`.
    pub fn new(text: impl Into<String>, span: Span) -> Option<Number> {
        let text = text.into();
        crate::lexer::is_number(&text).then_some(Number { text, span })
    }

    /// Returns the number as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Returns the value.
    pub fn value(&self) -> f64 {
        // The invariant guarantees that this parses.
        self.text.parse().unwrap_or(f64::NAN)
    }

    /// Returns the value if it is a whole number that fits in an `i64`.
    pub fn as_integer(&self) -> Option<i64> {
        let digits = self.text.strip_suffix('.').unwrap_or(&self.text);
        let digits = match digits.split_once('.') {
            Some((int, frac)) if frac.bytes().all(|b| b == b'0') => int,
            Some(_) => return None,
            None => digits,
        };
        digits.parse().ok()
    }

    /// Returns where the number was written.
    pub fn span(&self) -> Span {
        self.span
    }

    pub(crate) fn clear_span(&mut self) {
        self.span = Span::default();
    }
}

/// A numeric expression.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum NumExpr {
    /// A number.
    Number(Number),
    /// A function value `(f t1 ...)`.
    Function(FunctionTerm),
    /// An arithmetic operation `(+ a b ...)`, `(- a b)`, `(- a)`, `(* a b ...)`, `(/ a b)`.
    Arithmetic {
        /// The operator.
        op: ArithmeticOp,
        /// The operands (one for negation).
        args: Vec<NumExpr>,
        /// From `(` to `)`.
        span: Span,
    },
}

/// An arithmetic operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ArithmeticOp {
    /// `+`
    Add,
    /// `-` (with one operand: negation)
    Subtract,
    /// `*`
    Multiply,
    /// `/`
    Divide,
}

/// An element of `(:init ...)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InitElement {
    /// A ground atom that holds initially.
    Atom(Atom),
    /// `(not atom)`: a ground atom stated not to hold (redundant under the closed world).
    Not {
        /// The atom.
        atom: Atom,
        /// From `(not` to its `)`.
        span: Span,
    },
    /// `(= (f a ...) 5)`: the initial value of a function.
    FunctionValue {
        /// The function and its ground arguments.
        function: FunctionTerm,
        /// The value.
        value: Number,
        /// From `(=` to its `)`.
        span: Span,
    },
    /// A recognised element that is not represented: a timed initial literal `(at 10 (p))`.
    Unsupported(Unsupported),
}

/// `(:metric minimize EXPR)` or `(:metric maximize EXPR)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Metric {
    /// Whether the expression is minimised or maximised.
    pub optimization: Optimization,
    /// The expression, e.g. `(total-cost)`.
    pub expr: NumExpr,
    /// From `(:metric` to its `)`.
    pub span: Span,
}

/// The direction of a [`Metric`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Optimization {
    /// `minimize`
    Minimize,
    /// `maximize`
    Maximize,
}

/// A construct that the parser recognises but does not represent.
///
/// The translator reports it with its [`UnsupportedKind::description`] and the line and
/// column of its span.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unsupported {
    /// What the construct is.
    pub kind: UnsupportedKind,
    /// The source text of the construct, from `(` to `)`, which the writer copies verbatim.
    pub text: String,
    /// Where the construct is.
    pub span: Span,
}

/// The kinds of [`Unsupported`] constructs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum UnsupportedKind {
    /// `(:derived ...)` in a domain.
    DerivedPredicate,
    /// `(:durative-action ...)` in a domain.
    DurativeAction,
    /// `(:process ...)` in a domain (PDDL+).
    Process,
    /// `(:event ...)` in a domain (PDDL+).
    Event,
    /// `(:constraints ...)` in a domain or problem (PDDL 3).
    Constraints,
    /// `(preference ...)` in a goal or precondition (PDDL 3).
    Preference,
    /// `(at NUMBER atom)` in `:init`.
    TimedInitialLiteral,
    /// `(:length ...)` in a problem (PDDL 1).
    Length,
}

impl UnsupportedKind {
    /// Returns a short description for messages, e.g. ``derived predicates (`:derived`)``.
    pub fn description(self) -> &'static str {
        match self {
            UnsupportedKind::DerivedPredicate => "derived predicates (`:derived`)",
            UnsupportedKind::DurativeAction => "durative actions (`:durative-action`)",
            UnsupportedKind::Process => "processes (`:process`)",
            UnsupportedKind::Event => "events (`:event`)",
            UnsupportedKind::Constraints => "state trajectory constraints (`:constraints`)",
            UnsupportedKind::Preference => "preferences (`preference`)",
            UnsupportedKind::TimedInitialLiteral => "timed initial literals (`at` in `:init`)",
            UnsupportedKind::Length => "plan length bounds (`:length`)",
        }
    }
}

impl Term {
    /// Returns the name (without `?` for a variable).
    pub fn name(&self) -> &Name {
        match self {
            Term::Name(n) | Term::Variable(n) => n,
        }
    }

    /// Returns where the term was written.
    pub fn span(&self) -> Span {
        self.name().span()
    }

    /// Returns true for a variable.
    pub fn is_variable(&self) -> bool {
        matches!(self, Term::Variable(_))
    }
}

impl Type {
    /// Returns the names of the type: one, or the alternatives of `either`.
    pub fn names(&self) -> &[Name] {
        match self {
            Type::Name(n) => std::slice::from_ref(n),
            Type::Either { types, .. } => types,
        }
    }

    /// Returns where the type was written (empty after the typed name if it was omitted).
    pub fn span(&self) -> Span {
        match self {
            Type::Name(n) => n.span(),
            Type::Either { span, .. } => *span,
        }
    }
}

impl Condition {
    /// Returns where the condition was written.
    pub fn span(&self) -> Span {
        match self {
            Condition::And { span, .. }
            | Condition::Or { span, .. }
            | Condition::Not { span, .. }
            | Condition::Imply { span, .. }
            | Condition::Exists { span, .. }
            | Condition::Forall { span, .. }
            | Condition::Equality { span, .. }
            | Condition::Comparison { span, .. } => *span,
            Condition::Atom(a) => a.span,
            Condition::Unsupported(u) => u.span,
        }
    }
}

impl Effect {
    /// Returns where the effect was written.
    pub fn span(&self) -> Span {
        match self {
            Effect::And { span, .. }
            | Effect::Delete { span, .. }
            | Effect::Forall { span, .. }
            | Effect::When { span, .. }
            | Effect::Numeric { span, .. } => *span,
            Effect::Add(a) => a.span,
        }
    }
}

impl NumExpr {
    /// Returns where the expression was written.
    pub fn span(&self) -> Span {
        match self {
            NumExpr::Number(n) => n.span(),
            NumExpr::Function(f) => f.span,
            NumExpr::Arithmetic { span, .. } => *span,
        }
    }
}

impl InitElement {
    /// Returns where the element was written.
    pub fn span(&self) -> Span {
        match self {
            InitElement::Atom(a) => a.span,
            InitElement::Not { span, .. } | InitElement::FunctionValue { span, .. } => *span,
            InitElement::Unsupported(u) => u.span,
        }
    }
}

impl Comparison {
    /// Returns the operator as PDDL writes it.
    pub fn symbol(self) -> &'static str {
        match self {
            Comparison::Equal => "=",
            Comparison::Less => "<",
            Comparison::LessEqual => "<=",
            Comparison::Greater => ">",
            Comparison::GreaterEqual => ">=",
        }
    }
}

impl NumericOp {
    /// Returns the operator as PDDL writes it.
    pub fn symbol(self) -> &'static str {
        match self {
            NumericOp::Assign => "assign",
            NumericOp::Increase => "increase",
            NumericOp::Decrease => "decrease",
            NumericOp::ScaleUp => "scale-up",
            NumericOp::ScaleDown => "scale-down",
        }
    }
}

impl ArithmeticOp {
    /// Returns the operator as PDDL writes it.
    pub fn symbol(self) -> &'static str {
        match self {
            ArithmeticOp::Add => "+",
            ArithmeticOp::Subtract => "-",
            ArithmeticOp::Multiply => "*",
            ArithmeticOp::Divide => "/",
        }
    }
}

impl Optimization {
    /// Returns the keyword as PDDL writes it.
    pub fn symbol(self) -> &'static str {
        match self {
            Optimization::Minimize => "minimize",
            Optimization::Maximize => "maximize",
        }
    }
}

impl Domain {
    /// Returns a copy with every span set to `0..0`, for comparing trees parsed from
    /// different texts.
    pub fn without_spans(&self) -> Domain {
        let mut d = self.clone();
        d.clear_spans();
        d
    }

    /// Returns the action called `name` (compared in lowercase).
    pub fn action(&self, name: &str) -> Option<&Action> {
        let name = name.to_lowercase();
        self.actions.iter().find(|a| a.name.as_str() == name)
    }

    /// Returns the declaration of the predicate called `name` (compared in lowercase).
    pub fn predicate(&self, name: &str) -> Option<&PredicateDecl> {
        let name = name.to_lowercase();
        self.predicates.iter().find(|p| p.name.as_str() == name)
    }

    /// Returns true if the requirement `name` (without `:`, compared in lowercase) is listed.
    pub fn has_requirement(&self, name: &str) -> bool {
        let name = name.trim_start_matches(':').to_lowercase();
        self.requirements.iter().any(|r| r.as_str() == name)
    }
}

impl Problem {
    /// Returns a copy with every span set to `0..0`, for comparing trees parsed from
    /// different texts.
    pub fn without_spans(&self) -> Problem {
        let mut p = self.clone();
        p.clear_spans();
        p
    }
}

/// Zeroes every span in a tree.
trait ClearSpans {
    fn clear_spans(&mut self);
}

impl<T: ClearSpans> ClearSpans for Vec<T> {
    fn clear_spans(&mut self) {
        self.iter_mut().for_each(T::clear_spans);
    }
}

impl<T: ClearSpans> ClearSpans for Option<T> {
    fn clear_spans(&mut self) {
        if let Some(x) = self {
            x.clear_spans();
        }
    }
}

impl<T: ClearSpans> ClearSpans for Box<T> {
    fn clear_spans(&mut self) {
        (**self).clear_spans();
    }
}

impl ClearSpans for Span {
    fn clear_spans(&mut self) {
        *self = Span::default();
    }
}

impl ClearSpans for Name {
    fn clear_spans(&mut self) {
        self.clear_span();
    }
}

impl ClearSpans for Number {
    fn clear_spans(&mut self) {
        self.clear_span();
    }
}

impl ClearSpans for DerivedRule {
    fn clear_spans(&mut self) {
        self.head.clear_spans();
        self.condition.clear_spans();
        self.span.clear_spans();
    }
}

impl ClearSpans for Domain {
    fn clear_spans(&mut self) {
        self.name.clear_spans();
        self.requirements.clear_spans();
        self.types.clear_spans();
        self.constants.clear_spans();
        self.predicates.clear_spans();
        self.functions.clear_spans();
        self.actions.clear_spans();
        self.derived.clear_spans();
        self.unsupported.clear_spans();
        self.span.clear_spans();
    }
}

impl ClearSpans for Problem {
    fn clear_spans(&mut self) {
        self.name.clear_spans();
        self.domain.clear_spans();
        self.requirements.clear_spans();
        self.objects.clear_spans();
        self.init.clear_spans();
        self.goal.clear_spans();
        self.metric.clear_spans();
        self.unsupported.clear_spans();
        self.span.clear_spans();
    }
}

impl ClearSpans for TypedName {
    fn clear_spans(&mut self) {
        self.name.clear_spans();
        self.ty.clear_spans();
    }
}

impl ClearSpans for Type {
    fn clear_spans(&mut self) {
        match self {
            Type::Name(n) => n.clear_spans(),
            Type::Either { types, span } => {
                types.clear_spans();
                span.clear_spans();
            }
        }
    }
}

impl ClearSpans for PredicateDecl {
    fn clear_spans(&mut self) {
        self.name.clear_spans();
        self.parameters.clear_spans();
        self.span.clear_spans();
    }
}

impl ClearSpans for FunctionDecl {
    fn clear_spans(&mut self) {
        self.name.clear_spans();
        self.parameters.clear_spans();
        self.ty.clear_spans();
        self.span.clear_spans();
    }
}

impl ClearSpans for Action {
    fn clear_spans(&mut self) {
        self.name.clear_spans();
        self.parameters.clear_spans();
        self.precondition.clear_spans();
        self.effect.clear_spans();
        self.span.clear_spans();
    }
}

impl ClearSpans for Term {
    fn clear_spans(&mut self) {
        match self {
            Term::Name(n) | Term::Variable(n) => n.clear_spans(),
        }
    }
}

impl ClearSpans for Atom {
    fn clear_spans(&mut self) {
        self.predicate.clear_spans();
        self.args.clear_spans();
        self.span.clear_spans();
    }
}

impl ClearSpans for Condition {
    fn clear_spans(&mut self) {
        match self {
            Condition::And { parts, span } | Condition::Or { parts, span } => {
                parts.clear_spans();
                span.clear_spans();
            }
            Condition::Not { condition, span } => {
                condition.clear_spans();
                span.clear_spans();
            }
            Condition::Imply { antecedent, consequent, span } => {
                antecedent.clear_spans();
                consequent.clear_spans();
                span.clear_spans();
            }
            Condition::Exists { variables, body, span } | Condition::Forall { variables, body, span } => {
                variables.clear_spans();
                body.clear_spans();
                span.clear_spans();
            }
            Condition::Atom(a) => a.clear_spans(),
            Condition::Equality { left, right, span } => {
                left.clear_spans();
                right.clear_spans();
                span.clear_spans();
            }
            Condition::Comparison { left, right, span, .. } => {
                left.clear_spans();
                right.clear_spans();
                span.clear_spans();
            }
            Condition::Unsupported(u) => u.clear_spans(),
        }
    }
}

impl ClearSpans for Effect {
    fn clear_spans(&mut self) {
        match self {
            Effect::And { parts, span } => {
                parts.clear_spans();
                span.clear_spans();
            }
            Effect::Add(a) => a.clear_spans(),
            Effect::Delete { atom, span } => {
                atom.clear_spans();
                span.clear_spans();
            }
            Effect::Forall { variables, body, span } => {
                variables.clear_spans();
                body.clear_spans();
                span.clear_spans();
            }
            Effect::When { condition, effect, span } => {
                condition.clear_spans();
                effect.clear_spans();
                span.clear_spans();
            }
            Effect::Numeric { target, value, span, .. } => {
                target.clear_spans();
                value.clear_spans();
                span.clear_spans();
            }
        }
    }
}

impl ClearSpans for FunctionTerm {
    fn clear_spans(&mut self) {
        self.name.clear_spans();
        self.args.clear_spans();
        self.span.clear_spans();
    }
}

impl ClearSpans for NumExpr {
    fn clear_spans(&mut self) {
        match self {
            NumExpr::Number(n) => n.clear_spans(),
            NumExpr::Function(f) => f.clear_spans(),
            NumExpr::Arithmetic { args, span, .. } => {
                args.clear_spans();
                span.clear_spans();
            }
        }
    }
}

impl ClearSpans for InitElement {
    fn clear_spans(&mut self) {
        match self {
            InitElement::Atom(a) => a.clear_spans(),
            InitElement::Not { atom, span } => {
                atom.clear_spans();
                span.clear_spans();
            }
            InitElement::FunctionValue { function, value, span } => {
                function.clear_spans();
                value.clear_spans();
                span.clear_spans();
            }
            InitElement::Unsupported(u) => u.clear_spans(),
        }
    }
}

impl ClearSpans for Metric {
    fn clear_spans(&mut self) {
        self.expr.clear_spans();
        self.span.clear_spans();
    }
}

impl ClearSpans for Unsupported {
    fn clear_spans(&mut self) {
        self.span.clear_spans();
    }
}

//! The abstract syntax tree of a `.cat` file, exactly as written (nothing resolved yet).
//!
//! Every node carries the [`Span`] of the text it came from, and every name is an [`Ident`]
//! with its own span, so that later stages can point at the precise place. Where the parser
//! met a mistake it leaves an `Error` node (a diagnostic has then been reported) and goes on.

use crate::span::Span;

/// A name as written, with where it was written.
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    /// The name itself.
    pub text: String,
    /// Where it stands in the source.
    pub span: Span,
}

/// A whole `.cat` file: its items in order.
#[derive(Clone, Debug, PartialEq)]
pub struct File {
    /// The top-level items, in source order.
    pub items: Vec<Item>,
    /// The whole file.
    pub span: Span,
}

/// One top-level item.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// `import "file.cat"`
    Import(Import),
    /// `schema NAME [extends A, B] { ... }`
    Schema(Schema),
    /// `instance NAME : Schema { ... }`
    Instance(Instance),
    /// `rule NAME [: Schema] { ... }`
    Rule(Rule),
    /// `problem NAME : Schema { ... }`
    Problem(Problem),
    /// Text that could not be parsed as an item (already reported).
    Error(Span),
}

impl Item {
    /// Returns the span of the whole item.
    pub fn span(&self) -> Span {
        match self {
            Item::Import(i) => i.span,
            Item::Schema(s) => s.span,
            Item::Instance(i) => i.span,
            Item::Rule(r) => r.span,
            Item::Problem(p) => p.span,
            Item::Error(span) => *span,
        }
    }

    /// Returns the item's name, if it has one (imports and errors do not).
    pub fn name(&self) -> Option<&Ident> {
        match self {
            Item::Schema(s) => Some(&s.name),
            Item::Instance(i) => Some(&i.name),
            Item::Rule(r) => Some(&r.name),
            Item::Problem(p) => Some(&p.name),
            Item::Import(_) | Item::Error(_) => None,
        }
    }
}

/// `import "file.cat"`: brings in the items of another file.
#[derive(Clone, Debug, PartialEq)]
pub struct Import {
    /// The path as written (escapes resolved), relative to the importing file.
    pub path: StringLit,
    /// The whole item.
    pub span: Span,
}

/// A string literal with escapes resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct StringLit {
    /// The string's value.
    pub value: String,
    /// The literal including its quotes.
    pub span: Span,
}

// ---------------------------------------------------------------------------------------------
// Schemas
// ---------------------------------------------------------------------------------------------

/// `schema NAME [extends A, B] { decls }`: a finitely presented category with attributes.
#[derive(Clone, Debug, PartialEq)]
pub struct Schema {
    /// The schema's name.
    pub name: Ident,
    /// The schemas this one extends, in order.
    pub extends: Vec<Ident>,
    /// The declarations of the body, in order.
    pub decls: Vec<SchemaDecl>,
    /// The whole item.
    pub span: Span,
}

/// One declaration in a schema body.
#[derive(Clone, Debug, PartialEq)]
pub enum SchemaDecl {
    /// `ob A, B, C`
    Ob(ObDecl),
    /// `hom f, g : A -> B`
    Hom(HomDecl),
    /// `attrtype Name = String`
    AttrType(AttrTypeDecl),
    /// `attr a, b : Ob -> AttrType`
    Attr(AttrDecl),
    /// `eq NAME: path = path` or `eq NAME: Ob: path = path`
    Eq(EqDecl),
    /// `unique Ob(leg1, leg2)`
    Unique(UniqueDecl),
    /// `derived R { keep { } add { } forbid { } where ... nonmonic ... }`: one derivation of
    /// the derived relation `R`.
    Derived(DerivedDecl),
    /// A declaration that could not be parsed (already reported).
    Error(Span),
}

/// `derived R { ... }`: every match of the `keep` pattern (its `forbid` blocks and `where`
/// guards respected) derives the one `R` its `add` block declares. `R`'s facts are never
/// stored or written by rules; every state holds the least fixpoint of its derivations.
#[derive(Clone, Debug, PartialEq)]
pub struct DerivedDecl {
    /// The derived relation (an object type of the schema).
    pub relation: Ident,
    /// The derivation's clauses, as a rule's (`keep`, `add`, `forbid`, `where`, `nonmonic`).
    pub clauses: Vec<RuleClause>,
    /// The whole declaration.
    pub span: Span,
}

/// `ob A, B, C`: object types (tables).
#[derive(Clone, Debug, PartialEq)]
pub struct ObDecl {
    /// The declared objects.
    pub names: Vec<Ident>,
    /// The whole declaration.
    pub span: Span,
}

/// `hom f, g : A -> B`: morphisms (foreign-key columns) between object types.
#[derive(Clone, Debug, PartialEq)]
pub struct HomDecl {
    /// The declared morphisms, all with the same domain and codomain.
    pub names: Vec<Ident>,
    /// The domain object.
    pub dom: Ident,
    /// The codomain object.
    pub codom: Ident,
    /// The whole declaration.
    pub span: Span,
}

/// The built-in value types an attribute type can stand for.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum PrimType {
    /// `String`
    String,
    /// `Int` (64-bit signed)
    Int,
    /// `Float` (64-bit)
    Float,
    /// `Bool`
    Bool,
}

impl PrimType {
    /// Every primitive type, in the order the docs list them.
    pub const ALL: [PrimType; 4] = [PrimType::String, PrimType::Int, PrimType::Float, PrimType::Bool];

    /// Returns the type's name as written in `.cat` files.
    pub fn name(self) -> &'static str {
        match self {
            PrimType::String => "String",
            PrimType::Int => "Int",
            PrimType::Float => "Float",
            PrimType::Bool => "Bool",
        }
    }

    /// Returns the type written `name`, if there is one.
    pub fn from_name(name: &str) -> Option<PrimType> {
        PrimType::ALL.into_iter().find(|p| p.name() == name)
    }
}

/// `attrtype Name = String`: an attribute type and the values it holds.
#[derive(Clone, Debug, PartialEq)]
pub struct AttrTypeDecl {
    /// The attribute type's name.
    pub name: Ident,
    /// The value type it stands for.
    pub prim: PrimType,
    /// Where the value type was written.
    pub prim_span: Span,
    /// The whole declaration.
    pub span: Span,
}

/// `attr a, b : Ob -> AttrType`: attributes (value columns) of an object type.
#[derive(Clone, Debug, PartialEq)]
pub struct AttrDecl {
    /// The declared attributes.
    pub names: Vec<Ident>,
    /// The object type they belong to.
    pub dom: Ident,
    /// The attribute type of their values.
    pub codom: Ident,
    /// The whole declaration.
    pub span: Span,
}

/// `eq NAME: lhs = rhs`: a path equation of the schema.
///
/// Each side is a dot-separated path of morphism names (`left.src`), read left to right as
/// composition in diagrammatic order. `domain`, when written (`eq NAME: A: f.g = h`), names the
/// object both paths start from; otherwise it is the domain of their first morphisms.
#[derive(Clone, Debug, PartialEq)]
pub struct EqDecl {
    /// The equation's name.
    pub name: Ident,
    /// The object both sides start from, if written.
    pub domain: Option<Ident>,
    /// The left-hand path.
    pub lhs: Path,
    /// The right-hand path.
    pub rhs: Path,
    /// The whole declaration.
    pub span: Span,
}

/// `unique Ob(leg1, leg2)`: no two parts of `Ob` agree on all of the legs.
#[derive(Clone, Debug, PartialEq)]
pub struct UniqueDecl {
    /// The relation object.
    pub ob: Ident,
    /// The legs (morphisms out of `ob`) that together identify a part.
    pub legs: Vec<Ident>,
    /// The whole declaration.
    pub span: Span,
}

/// A non-empty dot-separated sequence of names: `f`, `loaf_is.name`, `left.src`.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// The names in order; never empty.
    pub segments: Vec<Ident>,
    /// The whole path.
    pub span: Span,
}

// ---------------------------------------------------------------------------------------------
// Presentations: instance bodies, rule blocks, goals
// ---------------------------------------------------------------------------------------------

/// `instance NAME : Schema { body }`: a C-set given by a presentation.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    /// The instance's name.
    pub name: Ident,
    /// The schema it is an instance of; `None` only when it was missing (and reported).
    pub schema: Option<Ident>,
    /// The generators and equations.
    pub body: Body,
    /// The whole item.
    pub span: Span,
}

/// The inside of `{ ... }` in an instance, a rule block, a goal, `avoid` or `forbid`.
///
/// Statements are separated by line breaks or `;`.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// The statements in order.
    pub stmts: Vec<Stmt>,
    /// From `{` to `}` inclusive.
    pub span: Span,
}

/// One statement of a presentation.
#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// `x, y : Type` with optional `{ field = value, ... }`
    Gen(GenDecl),
    /// `lhs = rhs`
    Eq(Equation),
    /// A statement that could not be parsed (already reported).
    Error(Span),
}

/// `x, y : Type { field = value, ... }`: generators of an object type.
#[derive(Clone, Debug, PartialEq)]
pub struct GenDecl {
    /// The generators declared.
    pub names: Vec<Ident>,
    /// Their object type.
    pub ty: Ident,
    /// Equations `name.field = value` that hold for every name in `names`.
    pub fields: Vec<FieldEq>,
    /// The whole statement.
    pub span: Span,
}

/// `field.path = value` inside a generator's braces: the path starts at the generator.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldEq {
    /// The morphisms or attribute, relative to the generator (`slice_of`, `loaf_is.name`).
    pub path: Path,
    /// What the path must equal.
    pub value: Term,
    /// The whole field equation.
    pub span: Span,
}

/// `lhs = rhs`: an equation between two terms.
#[derive(Clone, Debug, PartialEq)]
pub struct Equation {
    /// The left-hand side.
    pub lhs: Term,
    /// The right-hand side.
    pub rhs: Term,
    /// The whole statement.
    pub span: Span,
}

/// A term of a presentation: an element, an attribute value, a variable or a literal.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    /// `x`, `x.f.g`, `@bread.loaf_is.name`
    Path(PathTerm),
    /// `?b`
    Var(AttrVar),
    /// `"bread"`, `3`, `-1.5`, `true`
    Lit(Literal),
    /// A term that could not be parsed (already reported).
    Error(Span),
}

impl Term {
    /// Returns the span of the term.
    pub fn span(&self) -> Span {
        match self {
            Term::Path(p) => p.span,
            Term::Var(v) => v.span,
            Term::Lit(l) => l.span,
            Term::Error(span) => *span,
        }
    }
}

/// A start (a generator or an `@label`) followed by zero or more morphism/attribute names.
#[derive(Clone, Debug, PartialEq)]
pub struct PathTerm {
    /// Where the path starts.
    pub start: PathStart,
    /// The morphisms and at most one final attribute, applied left to right.
    pub homs: Vec<Ident>,
    /// The whole term.
    pub span: Span,
}

/// Where a [`PathTerm`] starts.
#[derive(Clone, Debug, PartialEq)]
pub enum PathStart {
    /// A generator of the enclosing presentation (or, in a rule, of any of its blocks).
    Gen(Ident),
    /// `@name`: the element labelled `name` in the initial state. The ident excludes the `@`.
    Label(Ident),
}

impl PathStart {
    /// Returns the name, without any `@`.
    pub fn ident(&self) -> &Ident {
        match self {
            PathStart::Gen(i) | PathStart::Label(i) => i,
        }
    }
}

/// `?name`: an attribute variable, bound by matching.
#[derive(Clone, Debug, PartialEq)]
pub struct AttrVar {
    /// The variable's name, without the `?` (its span excludes the `?` too).
    pub name: Ident,
    /// The whole variable, `?` included.
    pub span: Span,
}

/// A literal value.
#[derive(Clone, Debug, PartialEq)]
pub struct Literal {
    /// The value.
    pub value: LitValue,
    /// The literal as written (including a leading minus sign).
    pub span: Span,
}

/// The value of a [`Literal`].
#[derive(Clone, Debug, PartialEq)]
pub enum LitValue {
    /// A string.
    Str(String),
    /// A 64-bit signed integer.
    Int(i64),
    /// A finite 64-bit float.
    Float(f64),
    /// `true` or `false`.
    Bool(bool),
}

// ---------------------------------------------------------------------------------------------
// Rules
// ---------------------------------------------------------------------------------------------

/// `rule NAME [: Schema] { clauses }`: a DPO rewrite rule.
///
/// I = keep ∪ delete, K = keep, O = keep ∪ add; several blocks of one kind are concatenated,
/// except `forbid`, each of which is its own negative application condition.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    /// The rule's name.
    pub name: Ident,
    /// The schema, if written; otherwise it must be inferred.
    pub schema: Option<Ident>,
    /// The clauses in source order.
    pub clauses: Vec<RuleClause>,
    /// The whole item.
    pub span: Span,
}

impl Rule {
    /// Returns the statements of every block of `kind`, in order.
    pub fn stmts(&self, kind: BlockKind) -> impl Iterator<Item = &Stmt> + '_ {
        self.blocks(kind).flat_map(|b| b.body.stmts.iter())
    }

    /// Returns the `forall` blocks, in order.
    pub fn foralls(&self) -> impl Iterator<Item = &ForallClause> + '_ {
        self.clauses.iter().filter_map(|c| match c {
            RuleClause::Forall(f) => Some(f),
            _ => None,
        })
    }

    /// Returns every block of `kind` (each `forbid` block is one condition).
    pub fn blocks(&self, kind: BlockKind) -> impl Iterator<Item = &Block> + '_ {
        self.clauses.iter().filter_map(move |c| match c {
            RuleClause::Block(b) if b.kind == kind => Some(b),
            _ => None,
        })
    }

    /// Returns the `where` guards, in order.
    pub fn guards(&self) -> impl Iterator<Item = &Expr> + '_ {
        self.clauses.iter().filter_map(|c| match c {
            RuleClause::Where(w) => Some(&w.expr),
            _ => None,
        })
    }

    /// Returns the `set` updates, in order.
    pub fn sets(&self) -> impl Iterator<Item = &SetClause> + '_ {
        self.clauses.iter().filter_map(|c| match c {
            RuleClause::Set(s) => Some(s),
            _ => None,
        })
    }

    /// Returns every name listed in `nonmonic` clauses.
    pub fn nonmonic(&self) -> impl Iterator<Item = &Ident> + '_ {
        self.clauses.iter().flat_map(|c| match c {
            RuleClause::Nonmonic(n) => n.names.as_slice(),
            _ => &[],
        })
    }

    /// Returns the cost, if given (the parser reports a second one).
    pub fn cost(&self) -> Option<&Expr> {
        self.clauses.iter().find_map(|c| match c {
            RuleClause::Cost(c) => Some(&c.value),
            _ => None,
        })
    }
}

/// One clause of a rule body.
#[derive(Clone, Debug, PartialEq)]
pub enum RuleClause {
    /// `keep { }`, `delete { }`, `add { }` or `forbid { }`
    Block(Block),
    /// `where EXPR`
    Where(WhereClause),
    /// `set x.attr = EXPR`
    Set(SetClause),
    /// `nonmonic x, y`
    Nonmonic(NonmonicClause),
    /// `cost EXPR`
    Cost(CostClause),
    /// `forall { ... }`: a quantified sub-pattern, rewritten for every extension of the match.
    Forall(ForallClause),
    /// A clause that could not be parsed (already reported).
    Error(Span),
}

/// `forall { keep { } delete { } add { } forbid { } where ... set ... }`: for every way the
/// match extends to the block's `keep` and `delete` generators (its `forbid` blocks and `where`
/// guards respected), the block's deletions, additions and updates happen too.
#[derive(Clone, Debug, PartialEq)]
pub struct ForallClause {
    /// The keyword as written.
    pub keyword_span: Span,
    /// The block's clauses in source order (blocks, `where`, `set`).
    pub clauses: Vec<RuleClause>,
    /// The keyword and the braces.
    pub span: Span,
}

/// Which part of a rule (or problem) a pattern block is.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum BlockKind {
    /// `keep`: matched and preserved (K).
    Keep,
    /// `delete`: matched and removed (I minus K).
    Delete,
    /// `add`: created (O minus K); may also merge kept elements.
    Add,
    /// `forbid`: in a rule, a negative application condition; in a problem, a pattern the
    /// final state must not contain (DESIGN §2.7's "optional forbidden patterns").
    Forbid,
    /// `goal`: the pattern a final state must contain (problems only).
    Goal,
    /// `avoid`: a pattern that no state along the plan may contain (problems only; the
    /// planner fixes the exact meaning).
    Avoid,
}

impl BlockKind {
    /// Returns the keyword that introduces the block.
    pub fn keyword(self) -> &'static str {
        match self {
            BlockKind::Keep => "keep",
            BlockKind::Delete => "delete",
            BlockKind::Add => "add",
            BlockKind::Forbid => "forbid",
            BlockKind::Goal => "goal",
            BlockKind::Avoid => "avoid",
        }
    }
}

/// `keep { ... }` and its kin: a keyword and a presentation.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    /// Which block.
    pub kind: BlockKind,
    /// The keyword as written.
    pub keyword_span: Span,
    /// The presentation.
    pub body: Body,
    /// The keyword and the body.
    pub span: Span,
}

/// `where EXPR`: a guard over attribute variables.
#[derive(Clone, Debug, PartialEq)]
pub struct WhereClause {
    /// The condition; must be boolean.
    pub expr: Expr,
    /// The whole clause.
    pub span: Span,
}

/// `set x.attr = EXPR`: a new value for an attribute of a kept or added element.
#[derive(Clone, Debug, PartialEq)]
pub struct SetClause {
    /// The attribute to update (a path ending in an attribute).
    pub target: PathTerm,
    /// The new value.
    pub value: Expr,
    /// The whole clause.
    pub span: Span,
}

/// `nonmonic x, y`: these generators (or object types) may share an image in a match.
#[derive(Clone, Debug, PartialEq)]
pub struct NonmonicClause {
    /// The names listed.
    pub names: Vec<Ident>,
    /// The whole clause.
    pub span: Span,
}

/// `cost EXPR`: the cost of applying the rule, a number or an expression over the match's
/// values (`cost ?d`).
#[derive(Clone, Debug, PartialEq)]
pub struct CostClause {
    /// The cost.
    pub value: Expr,
    /// The whole clause.
    pub span: Span,
}

/// An expression over attribute values, in `where` and `set`.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// `?b`
    Var(AttrVar),
    /// `3`, `-1.5`, `"x"`, `true` (a minus sign directly before a number is folded in)
    Lit(Literal),
    /// An attribute read through a path, `x.battery`
    Path(PathTerm),
    /// `-e` or `not e`
    Unary(UnaryExpr),
    /// `a + b`, `a and b`, `a >= b`, ...
    Binary(BinaryExpr),
    /// An expression that could not be parsed (already reported).
    Error(Span),
}

impl Expr {
    /// Returns the span of the expression (parentheses around it excluded).
    pub fn span(&self) -> Span {
        match self {
            Expr::Var(v) => v.span,
            Expr::Lit(l) => l.span,
            Expr::Path(p) => p.span,
            Expr::Unary(u) => u.span,
            Expr::Binary(b) => b.span,
            Expr::Error(span) => *span,
        }
    }
}

/// A unary operation.
#[derive(Clone, Debug, PartialEq)]
pub struct UnaryExpr {
    /// The operator.
    pub op: UnaryOp,
    /// The operand.
    pub operand: Box<Expr>,
    /// Operator and operand.
    pub span: Span,
}

/// A unary operator.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum UnaryOp {
    /// `-` (numbers)
    Neg,
    /// `not` (booleans)
    Not,
}

/// A binary operation.
#[derive(Clone, Debug, PartialEq)]
pub struct BinaryExpr {
    /// The operator.
    pub op: BinaryOp,
    /// The left operand.
    pub lhs: Box<Expr>,
    /// The right operand.
    pub rhs: Box<Expr>,
    /// Both operands and the operator.
    pub span: Span,
}

/// A binary operator, loosest-binding first: `or`, `and`, comparisons, `+ -`, `* /`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum BinaryOp {
    /// `or`
    Or,
    /// `and`
    And,
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
}

impl BinaryOp {
    /// Returns the operator as written.
    pub fn symbol(self) -> &'static str {
        use BinaryOp::*;
        match self {
            Or => "or",
            And => "and",
            Eq => "==",
            Ne => "!=",
            Lt => "<",
            Le => "<=",
            Gt => ">",
            Ge => ">=",
            Add => "+",
            Sub => "-",
            Mul => "*",
            Div => "/",
        }
    }

    /// Returns the binding strength: higher binds tighter (`or` is 1, `*` is 5).
    pub fn precedence(self) -> u8 {
        use BinaryOp::*;
        match self {
            Or => 1,
            And => 2,
            Eq | Ne | Lt | Le | Gt | Ge => 3,
            Add | Sub => 4,
            Mul | Div => 5,
        }
    }

    /// Returns true for the comparisons, which do not chain.
    pub fn is_comparison(self) -> bool {
        self.precedence() == 3
    }
}

// ---------------------------------------------------------------------------------------------
// Problems
// ---------------------------------------------------------------------------------------------

/// `problem NAME : Schema { clauses }`: an initial state, the rules, and a goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The problem's name.
    pub name: Ident,
    /// The schema; `None` only when it was missing (and reported).
    pub schema: Option<Ident>,
    /// The clauses in source order.
    pub clauses: Vec<ProblemClause>,
    /// The whole item.
    pub span: Span,
}

impl Problem {
    /// Returns the initial instance's name, if given.
    pub fn init(&self) -> Option<&Ident> {
        self.clauses.iter().find_map(|c| match c {
            ProblemClause::Init(i) => Some(&i.instance),
            _ => None,
        })
    }

    /// Returns every rule named in `rules` clauses, in order.
    pub fn rules(&self) -> impl Iterator<Item = &Ident> + '_ {
        self.clauses.iter().flat_map(|c| match c {
            ProblemClause::Rules(r) => r.names.as_slice(),
            _ => &[],
        })
    }

    /// Returns every block of `kind` (`Goal`, `Avoid` or `Forbid`), in order.
    pub fn blocks(&self, kind: BlockKind) -> impl Iterator<Item = &Block> + '_ {
        self.clauses.iter().filter_map(move |c| match c {
            ProblemClause::Block(b) if b.kind == kind => Some(b),
            _ => None,
        })
    }

    /// Returns the goal block, if given (the parser reports a second one).
    pub fn goal(&self) -> Option<&Block> {
        self.blocks(BlockKind::Goal).next()
    }

    /// Returns the `where` conditions on the goal, in order.
    pub fn guards(&self) -> impl Iterator<Item = &WhereClause> + '_ {
        self.clauses.iter().filter_map(|c| match c {
            ProblemClause::Where(w) => Some(w),
            _ => None,
        })
    }

    /// Returns true when the problem has a `named` clause: the labels of the initial state
    /// identify their elements.
    pub fn named(&self) -> bool {
        self.clauses.iter().any(|c| matches!(c, ProblemClause::Named(_)))
    }
}

/// One clause of a problem body.
#[derive(Clone, Debug, PartialEq)]
pub enum ProblemClause {
    /// `init INSTANCE`
    Init(InitClause),
    /// `rules a, b, c`
    Rules(RulesClause),
    /// `goal { }`, `avoid { }` or `forbid { }`
    Block(Block),
    /// `named`
    Named(NamedClause),
    /// `where EXPR`: a condition on the goal's attribute values.
    Where(WhereClause),
    /// A clause that could not be parsed (already reported).
    Error(Span),
}

/// `init INSTANCE`: the initial state.
#[derive(Clone, Debug, PartialEq)]
pub struct InitClause {
    /// The instance's name.
    pub instance: Ident,
    /// The whole clause.
    pub span: Span,
}

/// `named`: the labels of the initial state (each generator's name, and the names that
/// implied parts take from it) identify their elements, so the planner tells states apart by
/// the facts about each named element, as PDDL does with its objects. Without it, only the
/// labels the goal pins (`@bread`) tell states apart, and states are identified up to
/// isomorphism of everything else. Only elements of types no rule deletes count; facts that
/// come and go, and elements rules create, are identified up to isomorphism either way.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedClause {
    /// The keyword.
    pub span: Span,
}

/// `rules a, b, c`: the rules the planner may apply.
#[derive(Clone, Debug, PartialEq)]
pub struct RulesClause {
    /// The rules' names.
    pub names: Vec<Ident>,
    /// The whole clause.
    pub span: Span,
}

//! Typed errors of the core: each names the parts, morphisms and equations involved.

use thiserror::Error;

/// A problem with a schema declaration.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum SchemaError {
    /// A name is declared twice.
    #[error("duplicate {kind} `{name}`")]
    Duplicate {
        /// What kind of declaration (ob, hom, attrtype, attr).
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A name that the schema does not declare.
    #[error("unknown {kind} `{name}`")]
    Unknown {
        /// What kind of name was expected.
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A path whose morphisms do not compose.
    #[error("path `{path}` does not compose: `{hom}` starts at `{found}`, not at `{expected}`")]
    IllTypedPath {
        /// The path.
        path: String,
        /// The morphism that does not fit.
        hom: String,
        /// Where the path had arrived.
        expected: String,
        /// Where the morphism starts.
        found: String,
    },
    /// An equation whose sides start or end at different places.
    #[error("equation `{name}`: `{lhs}` and `{rhs}` do not have the same start and end")]
    IllTypedEquation {
        /// The equation's name.
        name: String,
        /// The left side.
        lhs: String,
        /// The right side.
        rhs: String,
    },
    /// A uniqueness declaration with a leg that is not a morphism out of its object.
    #[error("unique {ob}: `{hom}` is not a morphism out of `{ob}`")]
    IllTypedUnique {
        /// The relation object.
        ob: String,
        /// The offending leg.
        hom: String,
    },
    /// A representable functor that would be infinite.
    #[error("the representable of `{ob}` is infinite: the loop {loop_path} is not bounded by any equation")]
    InfiniteRepresentable {
        /// The object whose representable was needed.
        ob: String,
        /// The loop, as `A.f.g`.
        loop_path: String,
    },
}

/// A C-set that is not a valid functor (a morphism column not total or out of range, or an
/// equation that fails on some part).
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum CSetError {
    /// A morphism has no value on a part.
    #[error("`{hom}` is undefined on {ob} #{part}")]
    Undefined {
        /// The morphism.
        hom: String,
        /// Its domain object.
        ob: String,
        /// The part (1-based).
        part: u32,
    },
    /// A morphism points past the end of its codomain table.
    #[error("`{hom}` sends {ob} #{part} to #{value}, but {codom} has only {n} parts")]
    OutOfRange {
        /// The morphism.
        hom: String,
        /// Its domain object.
        ob: String,
        /// The part (1-based).
        part: u32,
        /// The value (1-based).
        value: u32,
        /// The codomain object.
        codom: String,
        /// The size of the codomain table.
        n: u32,
    },
    /// An attribute variable beyond the variables of its type.
    #[error("`{attr}` of {ob} #{part} is variable ?{var}, but {attrtype} has only {n} variables")]
    VarOutOfRange {
        /// The attribute.
        attr: String,
        /// Its object.
        ob: String,
        /// The part (1-based).
        part: u32,
        /// The variable (1-based).
        var: u32,
        /// The attribute type.
        attrtype: String,
        /// How many variables the type has.
        n: u32,
    },
    /// A value of the wrong primitive type.
    #[error("`{attr}` of {ob} #{part} is {value}, which is not a {expected}")]
    WrongType {
        /// The attribute.
        attr: String,
        /// Its object.
        ob: String,
        /// The part (1-based).
        part: u32,
        /// The value.
        value: String,
        /// The declared type.
        expected: String,
    },
    /// A path equation that fails on a part.
    #[error("equation `{equation}` fails on {ob} #{part}: `{lhs}` gives {lhs_value}, `{rhs}` gives {rhs_value}")]
    EquationFails {
        /// The equation's name.
        equation: String,
        /// The start object.
        ob: String,
        /// The part (1-based).
        part: u32,
        /// The left path.
        lhs: String,
        /// What it gives.
        lhs_value: String,
        /// The right path.
        rhs: String,
        /// What it gives.
        rhs_value: String,
    },
    /// Two parts of a relation declared unique agree on all its legs.
    #[error("{ob} #{a} and #{b} agree on every leg of a unique relation")]
    NotUnique {
        /// The relation object.
        ob: String,
        /// The first part (1-based).
        a: u32,
        /// The second part (1-based).
        b: u32,
    },
}

/// A family of maps that is not a homomorphism of C-sets.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum MorphismError {
    /// A component has the wrong length or points out of range.
    #[error("component {ob}: {what}")]
    BadComponent {
        /// The object (or attribute type).
        ob: String,
        /// What is wrong.
        what: String,
    },
    /// A naturality square fails.
    #[error("not natural at `{hom}` on {ob} #{part}: going along `{hom}` then mapping gives #{via_hom}, mapping then `{hom}` gives #{via_map}")]
    NotNatural {
        /// The morphism of the schema.
        hom: String,
        /// Its domain object.
        ob: String,
        /// The part (1-based).
        part: u32,
        /// One way round (1-based, or a value).
        via_hom: String,
        /// The other way round.
        via_map: String,
    },
    /// The morphisms cannot be composed or compared (their objects differ).
    #[error("morphisms do not compose: {0}")]
    Mismatch(String),
}

/// A colimit or limit that does not exist, or is not supported.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum ColimitError {
    /// Gluing forces two different attribute values to be equal.
    #[error("gluing forces `{attr}` of {ob} to be both {a} and {b}")]
    AttrConflict {
        /// The attribute.
        attr: String,
        /// The object.
        ob: String,
        /// One value.
        a: String,
        /// The other.
        b: String,
    },
    /// A diagram's morphism has the wrong domain or codomain.
    #[error("bad diagram: {0}")]
    BadDiagram(String),
    /// A construction not supported for these inputs.
    #[error("unsupported: {0}")]
    Unsupported(String),
}

//! Attribute values: the data (names, counts, weights, flags) that parts of a C-set carry.

use crate::schema::ValueType;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// A data value in an attribute column, or an attribute variable standing for an unknown value.
///
/// Variables are numbered per attribute type, like Catlab's `AttrVar`: `Var(0)` of type `Name`
/// and `Var(0)` of type `Weight` are different variables.
#[derive(Clone, Debug)]
pub enum Value {
    /// Text.
    Str(Arc<str>),
    /// An integer.
    Int(i64),
    /// A floating point number (compared and hashed by its bits).
    Float(f64),
    /// A boolean.
    Bool(bool),
    /// An attribute variable: a value not known here (0-based index among the type's variables).
    Var(u32),
}

impl Value {
    /// Makes a text value.
    pub fn str(s: &str) -> Value {
        Value::Str(Arc::from(s))
    }
    /// Whether this is an attribute variable.
    pub fn is_var(&self) -> bool {
        matches!(self, Value::Var(_))
    }
    /// The primitive type of a concrete value, `None` for a variable.
    pub fn value_type(&self) -> Option<ValueType> {
        match self {
            Value::Str(_) => Some(ValueType::String),
            Value::Int(_) => Some(ValueType::Int),
            Value::Float(_) => Some(ValueType::Float),
            Value::Bool(_) => Some(ValueType::Bool),
            Value::Var(_) => None,
        }
    }
    /// Whether a concrete value fits a declared type (`Any` takes everything, an Int fits Float).
    pub fn fits(&self, ty: ValueType) -> bool {
        match (self.value_type(), ty) {
            (None, _) | (_, ValueType::Any) => true,
            (Some(ValueType::Int), ValueType::Float) => true,
            (Some(t), ty) => t == ty,
        }
    }
}

impl PartialEq for Value {
    fn eq(&self, other: &Value) -> bool {
        match (self, other) {
            (Value::Str(a), Value::Str(b)) => a == b,
            (Value::Int(a), Value::Int(b)) => a == b,
            (Value::Float(a), Value::Float(b)) => a.to_bits() == b.to_bits(),
            (Value::Bool(a), Value::Bool(b)) => a == b,
            (Value::Var(a), Value::Var(b)) => a == b,
            _ => false,
        }
    }
}
impl Eq for Value {}

impl Hash for Value {
    fn hash<H: Hasher>(&self, state: &mut H) {
        std::mem::discriminant(self).hash(state);
        match self {
            Value::Str(s) => s.hash(state),
            Value::Int(i) => i.hash(state),
            Value::Float(f) => f.to_bits().hash(state),
            Value::Bool(b) => b.hash(state),
            Value::Var(v) => v.hash(state),
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Str(s) => write!(f, "{s:?}"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Float(x) => write!(f, "{x:?}"),
            Value::Bool(b) => write!(f, "{b}"),
            Value::Var(v) => write!(f, "?{}", v + 1),
        }
    }
}

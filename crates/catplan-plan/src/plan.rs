//! Plans: steps naming a rule and binding its generators to elements by label, printed one
//! step a line as `move(loaf=bread, from=counter, to=stool)`.
//!
//! # Naming elements
//! An element is named by its label: initial elements by their generator names (and implied
//! parts by the generator they stand for, see [`crate::name_implied_parts`]); an element that
//! step `i` (1-based) of a plan creates for the effect generator `g` is labelled `g_i` (e.g.
//! `r2_1`), so later steps can name it. An element with no label is written `#<Ob><id>` with
//! its 1-based id in the state at that step (`#Thing3`).
//!
//! # What a step binds and what it prints
//! [`PlanStep::bindings`] binds every kept and every deleted generator of the rule's
//! precondition, kept first, each group in the rule's generator order. The printed form leaves
//! out deleted generators that are facts about the kept ones (every morphism out of them lands
//! on a kept part, and they carry no attributes: `r : InOn { above = loaf, below = from }`),
//! since the printed parameters determine them; so the kitchen's step prints as
//! `move(loaf=bread, from=counter, to=stool)`. Validation accepts either form.

use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;
use thiserror::Error;

/// Generator name → element name, in order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Bindings(pub Vec<(String, String)>);

impl Bindings {
    /// The element bound to a generator.
    pub fn get(&self, generator: &str) -> Option<&str> {
        self.0.iter().find(|(g, _)| g == generator).map(|(_, e)| e.as_str())
    }
    /// The number of bindings.
    pub fn len(&self) -> usize {
        self.0.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl Serialize for Bindings {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for Bindings {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Bindings, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Bindings;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a map from generator names to element names")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Bindings, A::Error> {
                let mut v = Vec::new();
                while let Some((k, e)) = a.next_entry::<String, String>()? {
                    v.push((k, e));
                }
                Ok(Bindings(v))
            }
        }
        d.deserialize_map(V)
    }
}

/// One step of a plan: a rule and how its generators are bound.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlanStep {
    /// The rule's name.
    pub rule: String,
    /// Generator → element (see the module docs for which generators are bound).
    pub bindings: Bindings,
    /// For each binding, whether the printed form shows it; empty shows all.
    #[serde(skip)]
    pub shown: Vec<bool>,
}

impl fmt::Display for PlanStep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}(", self.rule)?;
        let mut first = true;
        for (i, (g, e)) in self.bindings.0.iter().enumerate() {
            if self.shown.get(i).copied().unwrap_or(true) {
                if !first {
                    f.write_str(", ")?;
                }
                first = false;
                write!(f, "{g}={e}")?;
            }
        }
        f.write_str(")")
    }
}

/// A plan: its steps and their total cost.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The sum of the steps' rule costs.
    pub cost: f64,
    /// The steps, in order.
    pub steps: Vec<PlanStep>,
}

impl Plan {
    /// The number of steps.
    pub fn len(&self) -> usize {
        self.steps.len()
    }
    /// Whether the plan has no steps (the goal holds initially).
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }
}

impl fmt::Display for Plan {
    /// One step a line, each line ended by a newline.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for s in &self.steps {
            writeln!(f, "{s}")?;
        }
        Ok(())
    }
}

/// A line of a plan file that does not read as `rule(gen=elem, ...)`.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error("line {line}: {why}")]
pub struct ParsePlanError {
    /// The 1-based line.
    pub line: usize,
    /// What is wrong.
    pub why: String,
}

impl std::str::FromStr for PlanStep {
    type Err = ParsePlanError;
    /// Reads `rule(gen=elem, ...)` (the printed form).
    fn from_str(s: &str) -> Result<PlanStep, ParsePlanError> {
        let bad = |why: &str| ParsePlanError { line: 1, why: why.into() };
        let s = s.trim();
        let open = s.find('(').ok_or_else(|| bad("expected `rule(...)`"))?;
        if !s.ends_with(')') {
            return Err(bad("expected `)` at the end"));
        }
        let rule = s[..open].trim();
        if rule.is_empty() {
            return Err(bad("missing rule name"));
        }
        let inner = &s[open + 1..s.len() - 1];
        let mut bindings = Vec::new();
        for part in inner.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (g, e) =
                part.split_once('=').ok_or_else(|| bad(&format!("expected `generator=element`, found `{part}`")))?;
            bindings.push((g.trim().to_string(), e.trim().to_string()));
        }
        Ok(PlanStep { rule: rule.into(), bindings: Bindings(bindings), shown: Vec::new() })
    }
}

/// Reads a plan file: one step a line; blank lines and lines starting with `#` or `;` are
/// skipped.
///
/// # Errors
/// The first line that does not read as a step.
pub fn parse_plan(text: &str) -> Result<Vec<PlanStep>, ParsePlanError> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| {
            let t = l.trim();
            !t.is_empty() && !t.starts_with('#') && !t.starts_with(';')
        })
        .map(|(i, l)| l.parse::<PlanStep>().map_err(|e| ParsePlanError { line: i + 1, ..e }))
        .collect()
}

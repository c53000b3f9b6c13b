//! The elaborator's shared state: the sources (for quoting terms in messages), the diagnostics
//! so far, and caches of facts about schemas.

use crate::diagnostic::Diagnostic;
use crate::span::{SourceMap, Span};
use catplan_core::{HomId, ObId, Schema, SchemaError};
use std::collections::{HashMap, HashSet};

/// What every elaboration step can reach: sources, diagnostics, caches.
pub(crate) struct Cx<'s> {
    /// The files being elaborated.
    pub sources: &'s SourceMap,
    /// Diagnostics reported so far, in order.
    pub diags: Vec<Diagnostic>,
    /// `(code, span, message)` of every diagnostic reported, to drop exact repeats (one mistake
    /// in a rule's `keep` block shows up in each of its sides).
    seen: HashSet<(&'static str, Span, String)>,
    /// Per (schema name, object): the paths of its representable, or why it is infinite.
    reps: HashMap<(String, ObId), Result<RepPaths, SchemaError>>,
}

impl<'s> Cx<'s> {
    /// A fresh context over `sources`.
    pub fn new(sources: &'s SourceMap) -> Cx<'s> {
        Cx { sources, diags: Vec::new(), seen: HashSet::new(), reps: HashMap::new() }
    }

    /// Reports a diagnostic, unless the very same one was reported already.
    pub fn report(&mut self, d: Diagnostic) {
        if self.seen.insert((d.code, d.primary.span, d.message.clone())) {
            self.diags.push(d);
        }
    }

    /// The source text of `span` (empty if it is not valid).
    pub fn text(&self, span: Span) -> String {
        self.sources.snippet(span).unwrap_or("").to_string()
    }

    /// Whether the representable of `ob` in `schema` (named `name`) is finite; the error
    /// names the unbounded loop.
    pub fn representable_ok(&mut self, name: &str, schema: &Schema, ob: ObId) -> Result<(), SchemaError> {
        self.representable_paths(name, schema, ob).map(|_| ())
    }

    /// Per object type, one path from `ob` per element of the hom-set (computed once per
    /// schema and object).
    fn representable_paths(&mut self, name: &str, schema: &Schema, ob: ObId) -> Result<&RepPaths, SchemaError> {
        let key = (name.to_string(), ob);
        if !self.reps.contains_key(&key) {
            let r = match schema.find_loop_from(ob) {
                // A loop and no equation at all: infinite, no need to try.
                Some(cycle) if schema.equations().is_empty() => {
                    let mut loop_path = schema.ob_name(ob).to_string();
                    for h in cycle {
                        loop_path.push('.');
                        loop_path.push_str(&schema.hom(h).name);
                    }
                    Err(SchemaError::InfiniteRepresentable { ob: schema.ob_name(ob).into(), loop_path })
                }
                _ => catplan_core::present::representable(schema, ob).map(|r| r.paths),
            };
            self.reps.insert(key.clone(), r);
        }
        self.reps[&key].as_ref().map_err(Clone::clone)
    }

    /// The non-empty paths from `from` to `to`, one per element of the hom-set when it is
    /// finite (paths the equations make equal count once), else every path of length at most 4.
    pub fn connecting(&mut self, name: &str, schema: &Schema, from: ObId, to: ObId) -> Vec<Vec<HomId>> {
        let mut paths = match self.representable_paths(name, schema, from) {
            Ok(reps) => reps[to.idx()].clone(),
            Err(_) => schema.paths_between(from, to, 4),
        };
        paths.retain(|p| !p.is_empty());
        paths.sort_by_key(|p| p.len());
        paths.dedup();
        paths
    }
}

/// Per object type, the paths that reach each element of a representable.
type RepPaths = Vec<Vec<Vec<HomId>>>;

/// `a, b and c` with backquotes, for messages.
pub(crate) fn quoted_list<S: AsRef<str>>(items: &[S]) -> String {
    quoted_joined(items, "and")
}

/// `a, b or c` with backquotes, for messages.
pub(crate) fn quoted_alternatives<S: AsRef<str>>(items: &[S]) -> String {
    quoted_joined(items, "or")
}

/// `a, b {last} c` with backquotes.
fn quoted_joined<S: AsRef<str>>(items: &[S], last: &str) -> String {
    let q: Vec<String> = items.iter().map(|s| format!("`{}`", s.as_ref())).collect();
    match q.len() {
        0 => String::new(),
        1 => q[0].clone(),
        n => format!("{} {last} {}", q[..n - 1].join(", "), q[n - 1]),
    }
}

/// "a" or "an" before a word, for messages.
pub(crate) fn article(word: &str) -> &'static str {
    match word.chars().next().map(|c| c.to_ascii_lowercase()) {
        Some('a' | 'e' | 'i' | 'o' | 'u') => "an",
        _ => "a",
    }
}

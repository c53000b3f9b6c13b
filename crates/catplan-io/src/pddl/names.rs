//! Names: turning PDDL names (case-insensitive, with `-`) into catplan identifiers that the
//! `.cat` language accepts, and catplan names back into PDDL names, each kept unique.

use std::collections::HashSet;

/// Words of the `.cat` language that a generated name must not be (keywords that start an
/// item, a declaration, a clause or a block, and the reserved literals).
const CAT_KEYWORDS: &[&str] = &[
    "schema", "instance", "rule", "problem", "import", "extends", "ob", "hom", "attrtype", "attr", "eq", "unique",
    "keep", "delete", "add", "forbid", "where", "set", "nonmonic", "cost", "init", "rules", "goal", "avoid", "true",
    "false", "and", "or", "not", "String", "Int", "Float", "Bool",
];

/// Words PDDL reserves that an exported name must not be.
const PDDL_KEYWORDS: &[&str] = &[
    "define",
    "domain",
    "problem",
    "and",
    "or",
    "not",
    "imply",
    "exists",
    "forall",
    "when",
    "either",
    "object",
    "number",
    "increase",
    "decrease",
    "assign",
    "at",
    "over",
    "start",
    "end",
    "all",
    "total-cost",
    // Not PDDL's, but VAL's parser refuses it as a type or predicate name.
    "name",
];

/// Returns `name` as a `.cat` identifier: letters, digits and `_`, not starting with a digit
/// (`pick-up` becomes `pick_up`, `2x` becomes `_2x`), and no keyword (`add` becomes `add_`).
pub(crate) fn cat_ident(name: &str) -> String {
    let mut s: String = name.chars().map(|c| if c.is_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    if CAT_KEYWORDS.contains(&s.as_str()) {
        s.push('_');
    }
    s
}

/// Returns `name` as a PDDL name: ASCII letters, digits, `-` and `_`, starting with a letter,
/// and no PDDL keyword.
pub(crate) fn pddl_ident(name: &str) -> String {
    let mut s: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect();
    if !s.starts_with(|c: char| c.is_ascii_alphabetic()) {
        s.insert(0, 'x');
    }
    if PDDL_KEYWORDS.contains(&s.to_lowercase().as_str()) {
        s.push('_');
    }
    s
}

/// Hands out names that are unique within one namespace, appending `_2`, `_3`, ... to a name
/// already taken. Comparison is exact unless the allocator folds case (PDDL's namespaces).
#[derive(Clone, Debug, Default)]
pub(crate) struct Names {
    taken: HashSet<String>,
    fold_case: bool,
}

impl Names {
    /// An allocator whose names compare exactly.
    pub(crate) fn new() -> Names {
        Names::default()
    }

    /// An allocator whose names compare case-insensitively.
    pub(crate) fn case_insensitive() -> Names {
        Names { taken: HashSet::new(), fold_case: true }
    }

    fn key(&self, s: &str) -> String {
        if self.fold_case {
            s.to_lowercase()
        } else {
            s.to_string()
        }
    }

    /// Marks `name` as taken without handing it out.
    pub(crate) fn reserve(&mut self, name: &str) {
        let k = self.key(name);
        self.taken.insert(k);
    }

    /// Returns `base` if it is free, else the first free `base_2`, `base_3`, ...; marks it taken.
    pub(crate) fn fresh(&mut self, base: &str) -> String {
        let mut name = base.to_string();
        let mut k = 2;
        while self.taken.contains(&self.key(&name)) {
            name = format!("{base}_{k}");
            k += 1;
        }
        let key = self.key(&name);
        self.taken.insert(key);
        name
    }
}

/// Capitalises the first letter (`truck` becomes `Truck`), for the object types made from
/// PDDL types, so that they stand apart from the relation objects made from predicates.
pub(crate) fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cat_identifiers_are_valid_and_not_keywords() {
        assert_eq!(cat_ident("pick-up"), "pick_up");
        assert_eq!(cat_ident("2x"), "_2x");
        assert_eq!(cat_ident("add"), "add_");
        assert_eq!(cat_ident("room24_lobby"), "room24_lobby");
    }

    #[test]
    fn pddl_identifiers_start_with_a_letter() {
        assert_eq!(pddl_ident("_2"), "x_2");
        assert_eq!(pddl_ident("at"), "at_");
        assert_eq!(pddl_ident("Thing"), "Thing");
        assert_eq!(pddl_ident("a b"), "a_b");
    }

    #[test]
    fn fresh_names_do_not_repeat() {
        let mut n = Names::case_insensitive();
        assert_eq!(n.fresh("on"), "on");
        assert_eq!(n.fresh("ON"), "ON_2");
        assert_eq!(n.fresh("on"), "on_3");
    }
}

//! "Did you mean ...?" suggestions by edit distance, for misspelt names and keywords.

/// Returns the candidate closest to `name`, if one is close enough to be a likely typo.
///
/// Closeness is the optimal-string-alignment distance (insertions, deletions, substitutions
/// and swaps of neighbours, each costing 1), on characters. A candidate that differs only in
/// case always wins; otherwise the distance must be at most a third of the longer name's
/// length (and at least 1 is allowed). Ties go to the earlier candidate; `name` itself is
/// never suggested.
///
/// # Examples
///
/// ```
/// use catplan_lang::did_you_mean;
/// assert_eq!(did_you_mean("Thng", ["Stool", "Thing"]), Some("Thing".to_string()));
/// assert_eq!(did_you_mean("xyz", ["Thing"]), None);
/// ```
pub fn did_you_mean<I, S>(name: &str, candidates: I) -> Option<String>
where
    I: IntoIterator<Item = S>,
    S: AsRef<str>,
{
    let mut best: Option<(usize, String)> = None;
    for candidate in candidates {
        let candidate = candidate.as_ref();
        if candidate == name {
            continue;
        }
        if candidate.to_lowercase() == name.to_lowercase() {
            return Some(candidate.to_string());
        }
        let distance = edit_distance(name, candidate);
        let longest = name.chars().count().max(candidate.chars().count());
        let allowed = (longest / 3).max(1);
        let better = match &best {
            Some((d, _)) => distance < *d,
            None => true,
        };
        if distance <= allowed && better {
            best = Some((distance, candidate.to_string()));
        }
    }
    best.map(|(_, c)| c)
}

/// Returns the optimal-string-alignment distance between `a` and `b`, counted in characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // rows[k][j] holds the distance between a[..i+1-k] and b[..j] for the last three rows.
    let mut prev2: Vec<usize> = Vec::new();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut row = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            row[j] = (prev[j] + 1).min(row[j - 1] + 1).min(prev[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                row[j] = row[j].min(prev2[j - 2] + 1);
            }
        }
        prev2 = std::mem::replace(&mut prev, row);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(edit_distance("", ""), 0);
        assert_eq!(edit_distance("abc", ""), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("ab", "ba"), 1);
        assert_eq!(edit_distance("hmo", "hom"), 1);
        assert_eq!(edit_distance("é", "e"), 1);
    }

    #[test]
    fn suggestions() {
        let kws = ["keep", "delete", "add", "forbid", "where", "set", "nonmonic", "cost"];
        assert_eq!(did_you_mean("kep", kws), Some("keep".into()));
        assert_eq!(did_you_mean("delet", kws), Some("delete".into()));
        assert_eq!(did_you_mean("frobid", kws), Some("forbid".into()));
        assert_eq!(did_you_mean("banana", kws), None);
        assert_eq!(did_you_mean("keep", kws), None);
        assert_eq!(did_you_mean("thing", ["Thing"]), Some("Thing".into()));
        assert_eq!(did_you_mean("x", Vec::<String>::new()), None);
    }

    #[test]
    fn ties_go_to_the_first() {
        assert_eq!(did_you_mean("ab", ["ac", "ad"]), Some("ac".into()));
    }
}

//! The verb lexicon: the English action verbs the parser takes as verbs (`data/verbs.txt`,
//! from WordNet 3.0; its header names the source, the selection and the licence).
//!
//! A word starts a step only if it is one of these, or a verb the user taught
//! ([`KnownTasks::knows_verb`](crate::KnownTasks::knows_verb)): so `quickly the cup` or
//! `sugar the cup then …` never become a tree with a non-verb as its verb.

use std::sync::OnceLock;

/// The data file, compiled in: one verb a line, `#` comments.
const VERBS_TXT: &str = include_str!("../data/verbs.txt");

/// The verbs, sorted, for binary search.
fn sorted() -> &'static [&'static str] {
    static VERBS: OnceLock<Vec<&'static str>> = OnceLock::new();
    VERBS.get_or_init(|| {
        let mut v: Vec<&'static str> = VERBS_TXT
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    })
}

/// Whether `word` (lower case, base form) is an action verb of the lexicon.
pub fn is_lexicon_verb(word: &str) -> bool {
    sorted().binary_search(&word).is_ok()
}

/// Every verb of the lexicon, sorted.
pub fn lexicon_verbs() -> impl Iterator<Item = &'static str> {
    sorted().iter().copied()
}

/// The lexicon verb nearest `word` in spelling (one letter added, dropped, changed or two
/// swapped), if there is exactly one best: for "Did you mean …?".
pub fn nearest_verb(word: &str) -> Option<&'static str> {
    let mut best: Option<&'static str> = None;
    for verb in sorted() {
        if verb.len().abs_diff(word.len()) <= 1 && within_one_edit(word, verb) {
            match best {
                None => best = Some(verb),
                Some(_) => return None,
            }
        }
    }
    best
}

/// Whether `a` becomes `b` by one insertion, deletion, substitution or swap of neighbours.
fn within_one_edit(a: &str, b: &str) -> bool {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    if a == b {
        return false;
    }
    let prefix = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let (ra, rb) = (&a[prefix..], &b[prefix..]);
    match (ra.len(), rb.len()) {
        (x, y) if x == y => {
            ra[1..] == rb[1..] || (x >= 2 && ra[0] == rb[1] && ra[1] == rb[0] && ra[2..] == rb[2..])
        }
        (x, y) if x + 1 == y => ra == &rb[1..],
        (x, y) if y + 1 == x => &ra[1..] == rb,
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lexicon_is_large_and_holds_the_dissertation_verbs() {
        assert!(lexicon_verbs().count() >= 1000);
        for verb in [
            "place", "put", "push", "move", "chase", "lift", "fill", "stack", "take", "hold", "do",
            "pick", "give", "bring",
        ] {
            assert!(is_lexicon_verb(verb), "{verb}");
        }
        for word in [
            "the",
            "quickly",
            "up",
            "before",
            "finally",
            "red",
            "sugar_cup",
        ] {
            assert!(!is_lexicon_verb(word), "{word}");
        }
    }

    #[test]
    fn nearest_spelling() {
        assert_eq!(nearest_verb("plcae"), Some("place"));
        assert_eq!(nearest_verb("grabb"), Some("grab"));
        assert_eq!(nearest_verb("zzzzzz"), None);
        assert!(within_one_edit("pick", "pikc"));
        assert!(!within_one_edit("pick", "pick"));
    }
}

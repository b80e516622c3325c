//! The relation words the simulated world knows (`on`, `next+to`, `in+front+of`, ...), and the
//! check that every leaf of a task uses one, with a "did you mean" for near misses.
//!
//! [`crate::body::placement`] interprets these words; a test keeps the two in step.

use grove_framework::task::{limits::quote, Tree, ROBOT_TARGET};
use thiserror::Error;

/// Every relation word [`crate::body::placement`] understands, each optionally followed by a
/// slot suffix `_l` or `_r`.
pub const KNOWN_RELATIONS: &[&str] = &[
    "on",
    "onto",
    "on+top+of",
    "in",
    "into",
    "inside",
    "over",
    "above",
    "upon",
    "on+to",
    "across",
    "next+to",
    "beside",
    "by",
    "near",
    "adjacent+to",
    "at",
    "with",
    "to",
    "against",
    "along",
    "alongside",
    "around",
    "close+to",
    "in+front+of",
    "before",
    "toward",
    "towards",
    "behind",
    "beyond",
    "past",
    "after",
    "left+of",
    "to+the+left+of",
    "on+the+left+of",
    "right+of",
    "to+the+right+of",
    "on+the+right+of",
    "under",
    "below",
    "beneath",
    "underneath",
    "between",
    "among",
    "out+of",
    "off",
    "from",
    "away+from",
];

/// A leaf whose relation the world does not know.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{leaf}: unknown relation {relation}{hint}")]
pub struct RelationError {
    /// The leaf, in notation (shortened).
    pub leaf: String,
    /// The relation as written (quoted, shortened).
    pub relation: String,
    /// `; did you mean `next+to`?`, or a pointer to the known words.
    pub hint: String,
}

/// The relation without its slot suffix (`on_l` → `on`).
fn base(relation: &str) -> &str {
    match relation.rsplit_once('_') {
        Some((b, "l" | "r")) => b,
        _ => relation,
    }
}

/// Whether the world knows `relation` (slot suffix allowed).
pub fn is_known(relation: &str) -> bool {
    KNOWN_RELATIONS.contains(&base(relation))
}

/// The known relation nearest to `relation`, when it is a near miss (an edit or two away).
pub fn nearest(relation: &str) -> Option<&'static str> {
    let word = base(relation);
    if word.chars().count() > 40 {
        return None;
    }
    let allowed = if word.chars().count() <= 4 { 1 } else { 2 };
    KNOWN_RELATIONS
        .iter()
        .map(|k| (edit_distance(word, k), *k))
        .filter(|(d, _)| *d <= allowed)
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

/// Checks that every placing leaf of `tree` (target other than `robot`) names a relation the
/// world knows.
pub fn check_relations(tree: &Tree) -> Result<(), RelationError> {
    for leaf in tree.leaves() {
        let Some(place) = &leaf.target else { continue };
        if place.target == ROBOT_TARGET || is_known(&place.relation) {
            continue;
        }
        let hint = match nearest(&place.relation) {
            Some(k) => format!("; did you mean `{k}`?"),
            None => " (known relations: on, in, next+to, in+front+of, behind, left+of, right+of, \
                     under and others; the README lists them all)"
                .to_string(),
        };
        return Err(RelationError {
            leaf: grove_framework::task::limits::shorten(&leaf.to_string()),
            relation: quote(&place.relation),
            hint,
        });
    }
    Ok(())
}

/// Levenshtein distance over characters (both words are short: at most 40 characters).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != *cb));
            diagonal = above;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::placement;
    use crate::shape::ObjectShape;
    use nalgebra::Point3;

    fn places(relation: &str) -> bool {
        let shape = ObjectShape::Ball { radius: 0.03 };
        let target = Point3::new(0.0, 0.0, 0.03);
        placement(relation, target, &shape, 0.03, Point3::new(0.0, -0.6, 0.0)).is_some()
    }

    #[test]
    fn the_list_is_exactly_what_placement_understands() {
        for r in KNOWN_RELATIONS {
            assert!(places(r), "{r} is listed but placement refuses it");
            assert!(places(&format!("{r}_l")) && is_known(&format!("{r}_r")));
        }
        for r in ["nex+to", "onn", "in+front", "sideways", ""] {
            assert!(!places(r) && !is_known(r), "{r}");
        }
    }

    #[test]
    fn near_misses_get_a_suggestion() {
        assert_eq!(nearest("nex+to"), Some("next+to"));
        assert_eq!(nearest("in+frnt+of_l"), Some("in+front+of"));
        assert_eq!(nearest("benind"), Some("behind"));
        assert_eq!(nearest("xylophone"), None);
        let tree = grove_framework::task::parse("(PLACE a b nex+to)").unwrap();
        let e = check_relations(&tree).unwrap_err().to_string();
        assert_eq!(
            e,
            "(PLACE a b nex+to): unknown relation `nex+to`; did you mean `next+to`?"
        );
        let ok = grove_framework::task::parse("(THEN (PLACE a b on_l) (PLACE c robot anyhow))");
        assert!(check_relations(&ok.unwrap()).is_ok());
    }
}

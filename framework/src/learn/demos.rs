//! The demonstration file of `grove learn`, and the demonstrations themselves.
//!
//! ```yaml
//! good: [[0, 1, 3], [1, 0, 2]]
//! bad: [[2, 3]]
//! objects: {0: cup, 1: sugar, 2: tea, 3: milk}
//! ```
//!
//! The same in JSON: `{"good": [[0,1,3],[1,0,2]], "bad": [[2,3]], "objects": {"0": "cup"}}`.
//! `bad` and `objects` are optional. Objects are non-negative integer ids; `objects` names some
//! or all of them (names are printed in learned trees on request, so they must be words of the
//! tree notation: spaces become `_`, parentheses are refused).

use crate::task::{Leaf, Node, Tree};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt;
use std::path::Path;
use thiserror::Error;

/// Which list a demonstration belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DemoKind {
    /// A complete, valid execution.
    Good,
    /// An order that never happens (complete or partial).
    Bad,
}

impl fmt::Display for DemoKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            DemoKind::Good => "good",
            DemoKind::Bad => "bad",
        })
    }
}

/// A demonstration file that could not be read.
#[derive(Debug, Error)]
pub enum DemoError {
    /// The file could not be read.
    #[error("{file}: {source}")]
    Io {
        /// The file.
        file: String,
        /// What the system said.
        source: std::io::Error,
    },
    /// The text is not a demonstration file.
    #[error("{file}: not a demonstration file ({{\"good\": [[0,1,2],...], \"bad\": [[1,0],...]}}): {message}")]
    Format {
        /// The file.
        file: String,
        /// What the parser said, with its location.
        message: String,
    },
    /// An entry of `objects` is unusable.
    #[error("{file}: objects: {message}")]
    Objects {
        /// The file.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// Good and bad demonstrations over numbered objects, with optional names.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Demonstrations {
    /// Complete, valid executions: object ids in the order placed.
    pub good: Vec<Vec<u32>>,
    /// Orders that never happen, complete or partial.
    pub bad: Vec<Vec<u32>>,
    /// Names of objects, by id (may be empty or partial).
    pub objects: BTreeMap<u32, String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DemoFile {
    good: Vec<Vec<u32>>,
    #[serde(default)]
    bad: Vec<Vec<u32>>,
    #[serde(default)]
    objects: BTreeMap<Key, String>,
}

/// A map key: JSON keys are strings, YAML keys may be numbers.
#[derive(PartialEq, Eq, PartialOrd, Ord)]
enum Key {
    Number(u64),
    Text(String),
}

impl<'de> Deserialize<'de> for Key {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Key, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Key;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an object id (0, 1, ...)")
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Key, E> {
                Ok(Key::Number(v))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Key, E> {
                Ok(Key::Text(v.to_string()))
            }
        }
        d.deserialize_any(Visitor)
    }
}

impl Demonstrations {
    /// Demonstrations without names.
    pub fn new(good: Vec<Vec<u32>>, bad: Vec<Vec<u32>>) -> Demonstrations {
        Demonstrations {
            good,
            bad,
            objects: BTreeMap::new(),
        }
    }

    /// Reads a demonstration file: JSON when the text starts with `{`, YAML otherwise.
    pub fn load(path: &Path) -> Result<Demonstrations, DemoError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| DemoError::Io {
            file: file.clone(),
            source,
        })?;
        Demonstrations::from_text(&text, &file)
    }

    /// Reads a demonstration file's text; `origin` names it in errors.
    pub fn from_text(text: &str, origin: &str) -> Result<Demonstrations, DemoError> {
        let format = |message: String| DemoError::Format {
            file: origin.to_string(),
            message,
        };
        let parsed: DemoFile = crate::task::from_json_or_yaml(text).map_err(format)?;
        let objects_error = |message: String| DemoError::Objects {
            file: origin.to_string(),
            message,
        };
        let mut objects = BTreeMap::new();
        for (key, name) in parsed.objects {
            let id = match key {
                Key::Number(n) => u32::try_from(n).ok(),
                Key::Text(t) => t.trim().parse::<u32>().ok(),
            }
            .ok_or_else(|| objects_error("keys must be object ids (0, 1, ...)".into()))?;
            let word = name.split_whitespace().collect::<Vec<_>>().join("_");
            if word.is_empty() || word.contains(['(', ')']) {
                return Err(objects_error(format!(
                    "the name of object {id}, `{name}`, is not a word of the tree notation"
                )));
            }
            if let Some((other, _)) = objects.iter().find(|(_, n)| **n == word) {
                return Err(objects_error(format!(
                    "objects {other} and {id} are both named `{word}`"
                )));
            }
            objects.insert(id, word);
        }
        Ok(Demonstrations {
            good: parsed.good,
            bad: parsed.bad,
            objects,
        })
    }

    /// The distinct objects of the good demonstrations, in increasing id order.
    pub fn good_objects(&self) -> Vec<u32> {
        let mut ids: Vec<u32> = self.good.iter().flatten().copied().collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    }

    /// Checks what every learner needs: at least one good demonstration, no empty
    /// demonstration, no object twice in one demonstration.
    pub fn check(&self) -> Result<(), super::LearnError> {
        use super::LearnError;
        if self.good.is_empty() {
            return Err(LearnError::NoGoodDemonstrations);
        }
        for (kind, list) in [(DemoKind::Good, &self.good), (DemoKind::Bad, &self.bad)] {
            for (i, demo) in list.iter().enumerate() {
                if demo.is_empty() {
                    return Err(LearnError::EmptyDemonstration {
                        kind,
                        number: i + 1,
                    });
                }
                let mut seen = std::collections::HashSet::new();
                for &object in demo {
                    if !seen.insert(object) {
                        return Err(LearnError::RepeatedObject {
                            kind,
                            number: i + 1,
                            object,
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// The tree with each bare id leaf replaced by the object's name, where it has one.
    pub fn name_leaves(&self, tree: &Tree) -> Tree {
        Tree::new(rename(&tree.root, &self.objects))
    }
}

fn rename(node: &Node, names: &BTreeMap<u32, String>) -> Node {
    match node {
        Node::Leaf(leaf) => {
            let name = leaf
                .object
                .parse::<u32>()
                .ok()
                .and_then(|id| names.get(&id));
            match (name, &leaf.verb) {
                (Some(name), None) => Node::Leaf(Leaf::bare(name.clone())),
                _ => node.clone(),
            }
        }
        Node::Goal(goal) => Node::goal(
            goal.kind.clone(),
            goal.children.iter().map(|c| rename(c, names)).collect(),
        ),
    }
}

/// The sequence of a demonstration as leaf words (`[0, 2]` → `["0", "2"]`), as the checks of
/// [`super::Language`] take them.
pub fn as_words(demo: &[u32]) -> Vec<String> {
    demo.iter().map(u32::to_string).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_json_and_yaml() {
        let j = Demonstrations::from_text(
            r#"{"good": [[0,1,2]], "bad": [[1,0]], "objects": {"0": "red cup"}}"#,
            "t.json",
        )
        .unwrap();
        assert_eq!(j.good, vec![vec![0, 1, 2]]);
        assert_eq!(j.bad, vec![vec![1, 0]]);
        assert_eq!(j.objects.get(&0).map(String::as_str), Some("red_cup"));
        let y = Demonstrations::from_text(
            "good:\n  - [0, 1, 2]\nbad: [[1, 0]]\nobjects: {0: red cup}\n",
            "t.yaml",
        )
        .unwrap();
        assert_eq!(j, y);
        let no_bad = Demonstrations::from_text("good: [[3]]", "t.yaml").unwrap();
        assert!(no_bad.bad.is_empty());
    }

    #[test]
    fn errors_are_clear() {
        let e = Demonstrations::from_text(r#"{"good": [[0, -1]]}"#, "t.json").unwrap_err();
        assert!(e.to_string().contains("t.json"), "{e}");
        let e = Demonstrations::from_text("bad: [[0]]", "t.yaml").unwrap_err();
        assert!(e.to_string().contains("good"), "{e}");
        let e = Demonstrations::from_text(r#"{"good": [[0]], "objects": {"x": "cup"}}"#, "t")
            .unwrap_err();
        assert!(e.to_string().contains("object ids"), "{e}");
        let e = Demonstrations::from_text(r#"{"good": [[0]], "objects": {"0": "a(b"}}"#, "t")
            .unwrap_err();
        assert!(e.to_string().contains("not a word"), "{e}");
        let d = Demonstrations::new(vec![vec![0, 1, 0]], vec![]);
        assert!(d
            .check()
            .unwrap_err()
            .to_string()
            .contains("more than once"));
    }
}

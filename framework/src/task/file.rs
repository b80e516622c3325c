//! The task file: a task as YAML or JSON, with an optional name.
//!
//! ```yaml
//! name: tea_time
//! tree: (THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))
//! ```
//!
//! The tree may also be written out as nested maps, which some generators find easier:
//!
//! ```yaml
//! tree:
//!   kind: THEN
//!   children:
//!     - {verb: PLACE, object: cup}
//!     - kind: AND
//!       children: [{verb: PLACE, object: sugar}, {verb: PLACE, object: tea}]
//! ```

use super::notation::{check_goal, parse, NotationError};
use super::read::from_json_or_yaml;
use super::tree::{Goal, GoalKind, Leaf, Node, Placement, Tree};
use serde::{Deserialize, Serialize};
use std::path::Path as FsPath;
use thiserror::Error;

/// A task as stored in a file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskFile {
    /// The task's name, if it has one (stored tasks are referred to by name).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The tree, in notation or as nested maps.
    pub tree: TreeSpec,
}

/// A tree as written in a file: the notation in one string, or nested maps.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum TreeSpec {
    /// `(THEN (PLACE cup) (PLACE tea))`.
    Notation(String),
    /// `{kind: THEN, children: [...]}` or `{verb: PLACE, object: cup}`.
    Nested(NodeSpec),
}

/// One node written out as a map.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum NodeSpec {
    /// A goal node.
    Goal {
        /// `THEN`, `AND`, `OR`, `WHILE` or a custom kind's head word.
        kind: String,
        /// Its children.
        children: Vec<NodeSpec>,
    },
    /// A behaviour leaf.
    Leaf {
        /// The verb (`PLACE`); absent for a bare object leaf.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        verb: Option<String>,
        /// The object acted on.
        object: String,
        /// The target object, with `relation`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        target: Option<String>,
        /// The relation to the target (`on`, `in+front+of`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        relation: Option<String>,
    },
}

/// What a tree in a file may be, for messages.
const TREE_FORMS: &str = "a tree in notation, as in \"(THEN (PLACE cup) (PLACE tea))\", or a node \
                          map such as {kind: THEN, children: [...]} or {verb: PLACE, object: cup}";

/// What a node map may hold, for messages.
const NODE_FIELDS: &[&str] = &["kind", "children", "verb", "object", "target", "relation"];

impl<'de> Deserialize<'de> for TreeSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<TreeSpec, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = TreeSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(TREE_FORMS)
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<TreeSpec, E> {
                Ok(TreeSpec::Notation(v.to_string()))
            }
            // A learned tree of one object is a bare number: `tree: 5`.
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<TreeSpec, E> {
                Ok(TreeSpec::Notation(v.to_string()))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<TreeSpec, A::Error> {
                NodeVisitor.visit_map(map).map(TreeSpec::Nested)
            }
        }
        d.deserialize_any(Visitor)
    }
}

impl<'de> Deserialize<'de> for NodeSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<NodeSpec, D::Error> {
        d.deserialize_map(NodeVisitor)
    }
}

/// Reads one node map, naming the field that is wrong; nesting is bounded by the file reader's
/// depth limit before this recursion starts.
struct NodeVisitor;

impl<'de> serde::de::Visitor<'de> for NodeVisitor {
    type Value = NodeSpec;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a node map: {kind: THEN, children: [...]} or {verb: PLACE, object: cup}")
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<NodeSpec, A::Error> {
        use serde::de::Error;
        let mut kind: Option<String> = None;
        let mut children: Option<Vec<NodeSpec>> = None;
        let mut words: [Option<String>; 4] = Default::default();
        while let Some(key) = map.next_key::<String>()? {
            let slot = match key.as_str() {
                "kind" => &mut kind,
                "children" => {
                    if children.is_some() {
                        return Err(A::Error::duplicate_field("children"));
                    }
                    children = Some(map.next_value()?);
                    continue;
                }
                "verb" => &mut words[0],
                "object" => &mut words[1],
                "target" => &mut words[2],
                "relation" => &mut words[3],
                other => {
                    return Err(A::Error::custom(format!(
                        "unknown field `{}` in a node, expected one of {}",
                        super::limits::shorten(other),
                        NODE_FIELDS
                            .iter()
                            .map(|f| format!("`{f}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )))
                }
            };
            if slot.is_some() {
                return Err(A::Error::custom(format!("`{key}` is given twice")));
            }
            *slot = Some(map.next_value()?);
        }
        let [verb, object, target, relation] = words;
        match (kind, children, object) {
            (Some(kind), Some(children), None)
                if verb.is_none() && target.is_none() && relation.is_none() =>
            {
                Ok(NodeSpec::Goal { kind, children })
            }
            (None, None, Some(object)) => Ok(NodeSpec::Leaf {
                verb,
                object,
                target,
                relation,
            }),
            (Some(_), None, _) => Err(A::Error::custom(
                "a goal node with `kind` needs `children` too",
            )),
            (None, Some(_), _) => Err(A::Error::custom(
                "a goal node with `children` needs a `kind` too (THEN, AND, OR, WHILE)",
            )),
            (None, None, None) => Err(A::Error::custom(
                "a behaviour node needs an `object` (and usually a `verb`)",
            )),
            _ => Err(A::Error::custom(
                "a node is a goal ({kind, children}) or a behaviour ({verb, object, target, \
                 relation}), not both",
            )),
        }
    }
}

/// A task file that could not be read, saying which file and what is wrong in it.
#[derive(Debug, Error)]
pub enum TaskFileError {
    /// The file could not be read at all.
    #[error("cannot read {file}")]
    Io {
        /// The file.
        file: String,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not valid YAML/JSON of the task file's shape.
    #[error("{file}: {message}")]
    Format {
        /// The file.
        file: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// The tree inside is malformed.
    #[error("{file}: in `tree`, {error}")]
    Notation {
        /// The file.
        file: String,
        /// What is wrong in the tree (said in this message, so not a `source`).
        error: NotationError,
    },
    /// A nested node is malformed.
    #[error("{file}: in `tree` at node {path}: {problem}")]
    Node {
        /// The file.
        file: String,
        /// Which node (child indices from the root).
        path: String,
        /// What is wrong.
        problem: String,
    },
}

impl TaskFile {
    /// A task file holding `tree` in notation.
    pub fn new(name: Option<String>, tree: &Tree) -> TaskFile {
        TaskFile {
            name,
            tree: TreeSpec::Notation(tree.to_string()),
        }
    }

    /// Reads a task file; `.json` files as JSON, anything else as YAML (JSON is YAML too).
    pub fn load(path: &FsPath) -> Result<(TaskFile, Tree), TaskFileError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| TaskFileError::Io {
            file: file.clone(),
            source,
        })?;
        TaskFile::from_text(&text, &file)
    }

    /// Reads a task file's text; `origin` names it in errors.
    pub fn from_text(text: &str, origin: &str) -> Result<(TaskFile, Tree), TaskFileError> {
        let parsed: TaskFile =
            from_json_or_yaml(text).map_err(|message| TaskFileError::Format {
                file: origin.to_string(),
                message,
            })?;
        let tree = parsed.tree(origin)?;
        Ok((parsed, tree))
    }

    /// The tree this file holds, checked.
    pub fn tree(&self, origin: &str) -> Result<Tree, TaskFileError> {
        match &self.tree {
            TreeSpec::Notation(text) => parse(text).map_err(|error| TaskFileError::Notation {
                file: origin.to_string(),
                error,
            }),
            TreeSpec::Nested(spec) => Ok(Tree::new(spec.to_node(origin, &mut Vec::new())?)),
        }
    }

    /// The file's YAML text.
    pub fn to_yaml(&self) -> String {
        let mut out = String::new();
        if let Some(name) = &self.name {
            out.push_str(&format!("name: {}\n", yaml_scalar(name)));
        }
        match &self.tree {
            TreeSpec::Notation(text) => out.push_str(&format!("tree: {}\n", yaml_scalar(text))),
            TreeSpec::Nested(_) => {
                // Nested trees are written back in notation: one form on disk.
                if let Ok(tree) = self.tree("") {
                    out.push_str(&format!("tree: {}\n", yaml_scalar(&tree.to_string())));
                }
            }
        }
        out
    }
}

fn yaml_scalar(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| format!("'{}'", s.replace('\'', "''")))
}

impl NodeSpec {
    fn to_node(&self, origin: &str, path: &mut Vec<usize>) -> Result<Node, TaskFileError> {
        let fail = |path: &Vec<usize>, problem: String| TaskFileError::Node {
            file: origin.to_string(),
            path: format!("{path:?}"),
            problem,
        };
        match self {
            NodeSpec::Goal { kind, children } => {
                let kind =
                    GoalKind::builtin(kind).unwrap_or_else(|| GoalKind::Custom(kind.clone()));
                let mut nodes = Vec::with_capacity(children.len());
                for (i, child) in children.iter().enumerate() {
                    path.push(i);
                    nodes.push(child.to_node(origin, path)?);
                    path.pop();
                }
                check_goal(&kind, &nodes).map_err(|p| fail(path, p))?;
                Ok(Node::Goal(Goal {
                    kind,
                    children: nodes,
                }))
            }
            NodeSpec::Leaf {
                verb,
                object,
                target,
                relation,
            } => {
                let target =
                    match (target, relation) {
                        (None, None) => None,
                        (Some(t), Some(r)) => Some(Placement {
                            target: t.clone(),
                            relation: r.clone(),
                        }),
                        _ => return Err(fail(
                            path,
                            "a leaf with a target needs a relation too, and the other way round"
                                .into(),
                        )),
                    };
                if object.trim().is_empty() || object.contains(char::is_whitespace) {
                    return Err(fail(path, format!("`{object}` is not an object name")));
                }
                Ok(Node::Leaf(Leaf {
                    verb: verb.clone(),
                    object: object.clone(),
                    target,
                }))
            }
        }
    }
}

/// Writes `contents` to `path` atomically: to a temporary file beside it, flushed, then renamed
/// over the old file, so a crash mid-write leaves the old file or the new one, never half.
pub fn write_atomically(path: &FsPath, contents: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or_else(|| FsPath::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "file".into());
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}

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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum TreeSpec {
    /// `(THEN (PLACE cup) (PLACE tea))`.
    Notation(String),
    /// `{kind: THEN, children: [...]}` or `{verb: PLACE, object: cup}`.
    Nested(NodeSpec),
}

/// One node written out as a map.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged, deny_unknown_fields)]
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
    #[error("{file}: in `tree`, {source}")]
    Notation {
        /// The file.
        file: String,
        /// What is wrong in the tree.
        source: NotationError,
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
            TreeSpec::Notation(text) => parse(text).map_err(|source| TaskFileError::Notation {
                file: origin.to_string(),
                source,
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

/// Reads JSON (text starting with `{`) or YAML into `T`; the error is the parser's message,
/// with line and column. Every grove file format (tasks, scenarios, demonstrations) reads
/// through here.
pub fn from_json_or_yaml<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, String> {
    if text.trim_start().starts_with('{') {
        serde_json::from_str(text).map_err(|e| e.to_string())
    } else {
        serde_saphyr::from_str(text).map_err(|e| e.to_string())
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

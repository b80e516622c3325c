//! The checks every tree passes before a team runs it, however it was made (notation, file,
//! sentence, learner or code): size and depth within the limits, goal nodes of the right
//! arity, and no WHILE whose held object is also acted on by its other child.
//!
//! One iterative pass, linear in the tree's size: nothing here recurses on the tree's depth.

use super::limits::{quote, MAX_DEPTH, MAX_NODES};
use super::notation::check_goal;
use super::tree::{GoalKind, Node, Path, Tree};
use std::collections::HashMap;
use thiserror::Error;

/// A tree that cannot be run, saying what is wrong and at which node.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum TreeError {
    /// The tree nests deeper than [`MAX_DEPTH`].
    #[error("the tree nests deeper than {limit} levels, the limit (see Limits in the README)")]
    TooDeep {
        /// The limit.
        limit: usize,
    },
    /// The tree has more than [`MAX_NODES`] nodes.
    #[error("the tree has more than {limit} nodes, the limit (see Limits in the README)")]
    TooLarge {
        /// The limit.
        limit: usize,
    },
    /// A goal node with the wrong number or kind of children.
    #[error("node {path}: {problem}")]
    Goal {
        /// Which node.
        path: Path,
        /// What is wrong.
        problem: String,
    },
    /// A WHILE holds an object that its other child also acts on.
    #[error(
        "{leaf} (node {path}) acts on {object}, which the WHILE at {} holds throughout: a WHILE \
         holds one object while the team acts on others",
        at_node(hold_path)
    )]
    HeldAndActedOn {
        /// The leaf that acts on the held object.
        path: Path,
        /// The leaf, in notation (shortened).
        leaf: String,
        /// The object (quoted, shortened).
        object: String,
        /// The WHILE node.
        hold_path: Path,
    },
}

/// `the root` or `node [0, 1]`.
fn at_node(path: &Path) -> String {
    if path.0.is_empty() {
        "the root".into()
    } else {
        format!("node {path}")
    }
}

/// Checks `tree` for everything that can be known before a run: at most [`MAX_DEPTH`] levels
/// and [`MAX_NODES`] nodes, goal nodes of the right arity (THEN, AND, OR two or more children;
/// WHILE exactly two, one a HOLD), and no leaf inside a WHILE's action acting on (as its
/// object) the object that WHILE holds. Time and memory are linear in the tree's size, and the
/// size check stops the walk as soon as the limit is crossed.
pub fn check(tree: &Tree) -> Result<(), TreeError> {
    /// A step of the walk: visit a node, or leave a WHILE's action child.
    enum Step<'t> {
        Enter(Path, &'t Node, usize),
        Hold(&'t str, Path),
        Release(&'t str),
    }
    // Objects held by the WHILEs whose action the walk is inside: object -> (count, WHILE).
    let mut held: HashMap<&str, (usize, Path)> = HashMap::new();
    let mut stack = vec![Step::Enter(Path::root(), &tree.root, 1)];
    let mut count = 0usize;
    while let Some(step) = stack.pop() {
        let (path, node, depth) = match step {
            Step::Enter(path, node, depth) => (path, node, depth),
            Step::Hold(object, at) => {
                held.entry(object).or_insert((0, at)).0 += 1;
                continue;
            }
            Step::Release(object) => {
                if let Some(entry) = held.get_mut(object) {
                    entry.0 -= 1;
                    if entry.0 == 0 {
                        held.remove(object);
                    }
                }
                continue;
            }
        };
        count += 1;
        if count > MAX_NODES {
            return Err(TreeError::TooLarge { limit: MAX_NODES });
        }
        if depth > MAX_DEPTH {
            return Err(TreeError::TooDeep { limit: MAX_DEPTH });
        }
        match node {
            Node::Leaf(leaf) => {
                if let Some((_, hold_path)) = held.get(leaf.object.as_str()) {
                    return Err(TreeError::HeldAndActedOn {
                        leaf: super::limits::shorten(&leaf.to_string()),
                        object: quote(&leaf.object),
                        hold_path: hold_path.clone(),
                        path,
                    });
                }
            }
            Node::Goal(goal) => {
                check_goal(&goal.kind, &goal.children).map_err(|problem| TreeError::Goal {
                    path: path.clone(),
                    problem,
                })?;
                let hold = match (&goal.kind, goal.children.as_slice()) {
                    (GoalKind::While, [a, b]) => {
                        let is_hold = |n: &Node| n.as_leaf().is_some_and(|l| l.is_hold());
                        if is_hold(a) {
                            Some((a, 1))
                        } else if is_hold(b) {
                            Some((b, 0))
                        } else {
                            None
                        }
                    }
                    _ => None,
                };
                for (i, child) in goal.children.iter().enumerate().rev() {
                    let child_step = Step::Enter(path.child(i), child, depth + 1);
                    match hold {
                        Some((hold_leaf, action)) if action == i => {
                            let object = hold_leaf.as_leaf().map_or("", |l| l.object.as_str());
                            // The hold is in force while the action is walked.
                            stack.push(Step::Release(object));
                            stack.push(child_step);
                            stack.push(Step::Hold(object, path.clone()));
                        }
                        _ => stack.push(child_step),
                    }
                }
            }
        }
    }
    Ok(())
}

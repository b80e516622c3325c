//! The task model: trees, their notation and their files. No actors here: this is what a task
//! *is*; [`crate::runtime`] is how a team carries it out.

mod check;
mod file;
pub mod limits;
mod notation;
mod read;
mod show;
mod tree;

pub use check::{check, TreeError};
pub use file::{write_atomically, NodeSpec, TaskFile, TaskFileError, TreeSpec};
pub use notation::{check_goal, parse, parse_with, NotationError};
pub use read::from_json_or_yaml;
pub use show::{to_dot, to_text};
pub use tree::{
    Goal, GoalKind, Leaf, Node, NodeId, Path, Placement, Tree, HOLD_VERB, ROBOT_TARGET,
};

//! # grove-framework
//!
//! The core of grove: the task model (what a task is) and the runtime that carries a task out
//! across a team of agents, each holding its own copy of the tree.
#![warn(missing_docs)]

pub mod learn;
pub mod picture;
pub mod runtime;
pub mod task;
pub mod trace;
pub mod verify;

pub use task::{parse, Tree};

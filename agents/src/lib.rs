//! # grove-agents
//!
//! Simulated robots in an embedded tabletop world.
#![warn(missing_docs)]

pub mod grasp;
pub mod profile;
pub mod shape;

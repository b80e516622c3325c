//! # grove-agents
//!
//! Simulated robots in an embedded tabletop world.
#![warn(missing_docs)]

pub mod shape;

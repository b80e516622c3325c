//! grove-nodes

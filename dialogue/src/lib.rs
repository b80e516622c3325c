//! grove-dialogue

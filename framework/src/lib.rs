//! # grove-framework
//!
//! The core of grove: the task model (what a task is) and the runtime that carries a task out
//! across a team of agents, each holding its own copy of the tree.
//!
//! - [`task`]: trees of goal nodes (THEN, AND, OR, WHILE, or your own kinds) over behaviour
//!   leaves; the parenthesized notation, read and printed exactly; task files.
//! - [`runtime`]: every node of every agent's tree is an actor. Activation spreads top-down as
//!   explicit state, activation potential bottom-up when an agent's arm is free, and peers settle
//!   who does what by claims (earliest stamp wins) and OR commitments. Its module docs explain the
//!   protocol in a page and run an example.
//! - [`trace`]: what happened in a run, as events and the contract's JSON lines.
//! - [`verify`]: an independent checker that judges a run from its tree and trace alone.
//! - [`picture`]: timing diagrams and heat maps as SVG, timelines as text.
//! - [`learn`]: learning a task tree from demonstrations.
//!
//! Supervision: each agent actor supervises its node actors; a failed node actor is respawned
//! over its kept state and resynchronises.
//!
//! ```text
//! Team::run
//! ├── agent robot1 ── supervises ── node [] ─ node [0] ─ node [1] ─ node [1,0] ...
//! ├── agent robot2 ── supervises ── node [] ─ node [0] ─ ...
//! └── LocalNetwork (PeerTransport): agent ⇄ agent, in order per link
//! ```
#![warn(missing_docs)]

pub mod learn;
pub mod picture;
pub mod runtime;
pub mod task;
pub mod trace;
pub mod verify;

pub use task::{parse, Tree};

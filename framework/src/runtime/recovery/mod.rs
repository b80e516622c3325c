//! Fault recovery with a person (chapter 5), as the runtime sees it: two hooks a team is given
//! ([`Team::recovery`](crate::runtime::Team::recovery)) and the two actors per agent that run
//! them, supervised by the agent like its nodes.
//!
//! - A [`FaultWatch`] watches one attempt at a leaf: told each step the behaviour finished and
//!   asked before each next step starts (before each motion of the arm), it may raise an
//!   *issue* (`missed`, `dropped`, ...). It runs in the agent's **monitor actor**.
//! - A [`Resolver`] talks the issue over with the person and settles it: a [`Settlement`]
//!   naming the resolution and what becomes of the leaf ([`Then`]). It runs in the agent's
//!   **dialogue actor**.
//!
//! ```text
//!  behaviour ──motion──> gate ──Starting──> monitor actor ──issue?──> gate
//!                         │ issue: the arm waits (the leaf stays claimed and working)
//!                         └──Resolve──> dialogue actor ──Settlement──> gate ──> agent
//!       Resume: the arm goes on · Replace: another behaviour finishes the leaf
//!       Done: the leaf is done on every agent · Retry: the leaf is free again for anyone
//! ```
//!
//! The gate is the agent's body as the behaviour sees it ([`gate`]): every motion first asks
//! the monitor whether the next step may start. While a dialogue runs, the leaf stays
//! `working` and claimed, so every peer keeps answering `Busy` for it and no constraint can
//! break; the agent takes no other leaf; the other agents go on.
//!
//! Both actors keep their state in cells the agent holds: a restarted monitor answers a
//! repeated question from its cache, a restarted dialogue replays the lines already spoken
//! (its [`Talk`] knows them) instead of asking again.

mod dialogue;
pub(crate) mod gate;
mod monitor;
pub(crate) mod rig;

pub(crate) use rig::Rig;

use super::behaviour::{Behaviour, Body, BoxFuture};
use crate::task::Leaf;
use std::sync::{Arc, Mutex};

/// Watches attempts at leaves for faults: one [`AttemptWatch`] per attempt.
pub trait FaultWatch: Send + Sync + 'static {
    /// A watch over an attempt by agent `agent` (its name) at `leaf`, starting now; `None`
    /// when this attempt is not watched.
    fn attempt(&self, agent: &str, leaf: &Leaf) -> Option<Box<dyn AttemptWatch>>;
}

/// One attempt at one leaf, watched.
pub trait AttemptWatch: Send {
    /// The behaviour reported that step `name` is finished; the name of an issue to raise now,
    /// if any (it pauses the arm before its next motion).
    fn finished(&mut self, name: &str) -> Option<String>;
    /// The next step is about to start (the arm is about to move for it); an issue to raise
    /// before it does, if any.
    fn starting(&mut self) -> Option<String>;
    /// The issue raised in this attempt was settled with `resolution`, and the attempt goes on
    /// (e.g. after a hand-over the next step is the move above the place).
    fn resolved(&mut self, resolution: &str);
}

/// Talks an issue over with the person and settles it.
pub trait Resolver: Send + Sync + 'static {
    /// Settles the issue of `talk`. Runs in the agent's dialogue actor; may take time (the
    /// person answering, the arm moving to a neutral pose). It says its lines through `talk`.
    fn resolve(&self, talk: Talk) -> BoxFuture<'static, Settlement>;
}

/// The two hooks of fault recovery, registered with a team.
#[derive(Clone)]
pub struct Recovery {
    /// The fault monitors.
    pub watch: Arc<dyn FaultWatch>,
    /// The recovery dialogue.
    pub resolver: Arc<dyn Resolver>,
}

/// How a dialogue settled an issue: the resolution's name (for the trace) and what becomes of
/// the leaf.
#[derive(Clone)]
pub struct Settlement {
    /// `robot_retry`, `human_finish`, `robot_finish`, `collab_finish`, ...
    pub resolution: String,
    /// What the agent does with the leaf.
    pub then: Then,
}

/// What becomes of a leaf whose issue was settled.
#[derive(Clone)]
pub enum Then {
    /// The arm goes on with the behaviour where it paused.
    Resume,
    /// The behaviour stops and `behaviour` finishes the leaf instead (same leaf, same watch).
    Replace(Arc<dyn Behaviour>),
    /// The behaviour stops and the leaf is done (the world shows it done: someone finished it).
    Done,
    /// The behaviour stops and the leaf goes back to its state before activation, on every
    /// agent: free for any capable agent to take again, in the task's order.
    Retry,
}

impl std::fmt::Debug for Then {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Then::Resume => "Resume",
            Then::Replace(_) => "Replace",
            Then::Done => "Done",
            Then::Retry => "Retry",
        })
    }
}

/// Who spoke a dialogue line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Speaker {
    /// The robot said it (a `say` event).
    Robot,
    /// The person answered it (a `hear` event).
    Person,
}

/// Where a dialogue's lines are recorded.
pub(crate) type LineSink = Arc<dyn Fn(Speaker, &str) + Send + Sync>;

/// What a [`Resolver`] is given: the issue, the leaf, the agent's (ungated) body, and where
/// its lines go.
pub struct Talk {
    /// The agent's name.
    pub agent: String,
    /// The leaf being worked on.
    pub leaf: Leaf,
    /// The issue's name.
    pub issue: String,
    /// The agent's body, for the motions a resolution needs (to a neutral pose).
    pub body: Arc<dyn Body>,
    pub(crate) lines: Arc<Mutex<Vec<(Speaker, String)>>>,
    pub(crate) replay: usize,
    pub(crate) said: Arc<Mutex<usize>>,
    pub(crate) record: LineSink,
}

impl Talk {
    /// The lines an earlier incarnation of the dialogue actor already spoke in this dialogue
    /// (it was restarted in the middle): a resolver replays them instead of asking again.
    pub fn spoken(&self) -> Vec<(Speaker, String)> {
        let lines = self.lines.lock().unwrap_or_else(|p| p.into_inner());
        lines[..self.replay.min(lines.len())].to_vec()
    }

    /// A line of the dialogue, in order: recorded (a `say`/`hear` event) unless it is one of
    /// the [`Talk::spoken`] lines being replayed.
    pub fn line(&self, who: Speaker, text: &str) {
        let mut said = self.said.lock().unwrap_or_else(|p| p.into_inner());
        *said += 1;
        if *said <= self.replay {
            return;
        }
        self.lines
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .push((who, text.to_string()));
        (self.record)(who, text);
    }
}

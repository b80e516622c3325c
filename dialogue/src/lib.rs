//! # grove-dialogue
//!
//! Teaching a robot by instruction (chapter 4 and section 8.2 of the dissertation): English
//! sentences become task trees, a dialogue collects them into named tasks, and a library
//! folder keeps those tasks.
//!
//! * [`parse`] / [`parse_instruction`] — one instruction to a [`Tree`](grove_framework::Tree):
//!   `"Place the pink bar on the green leg while holding the yellow bar"` →
//!   `(WHILE (PLACE pink_bar green_leg on) (HOLD yellow_bar))`. The grammar is in
//!   [`grammar`]; its word lists in [`lexicon`]; its verbs in [`verbs`] (over 2,000 English
//!   action verbs from WordNet 3.0, kept as data, plus the verbs the user taught). People's
//!   phrasings are read too: `pick up the red cup and put it on the tray`, `first place the
//!   cup, then the sugar`, `place the cup after the sugar`, `Place the cup. Then place the
//!   sugar.`, `put the cup in the sink or the dishwasher`, `while holding the bar, place …`.
//!   A word is a verb only if the lexicon knows it, so a sentence is parsed right or refused,
//!   never made into a wrong tree. Our own deterministic code: no external grammar engine, no
//!   panics, located errors ([`InstructionError`]).
//! * [`Conversation`] — the teaching dialogue of tables 4.1 and 4.2 as a state machine, and
//!   [`DialogueManager`] — the same as a ractor actor, one message enum ([`DialogueMsg`]).
//!   It carries tasks out through a [`TaskRunner`], which the runtime provides.
//! * [`Library`] — stored tasks, one YAML file each, written atomically.
//! * [`Person`] — the person a robot talks to (scripted, terminal, later speech), and yes/no
//!   dialogues run over it by [`talk`]: the fault [`Recovery`] of figure 5.3 and the
//!   [`Collision`] question of section 6.1.3.
//!
//! On the command line: `grove parse "<sentence>" [--yaml] [--library DIR]`,
//! `grove teach [--library DIR] [--script FILE]` and `grove tasks [--library DIR]`; the
//! library folder defaults to `$GROVE_LIBRARY`, else `./grove-tasks` ([`default_dir`]).
//!
//! ```text
//!  human line ──▶ DialogueManager (actor) ──▶ Conversation ──▶ parse_instruction ──▶ Tree
//!                                                  │  store ──▶ Library (folder of YAML)
//!                                                  └─ run   ──▶ TaskRunner (simulator, robot)
//! ```
#![warn(missing_docs)]

pub mod collision;
mod discourse;
mod error;
pub mod grammar;
mod known;
pub mod lexicon;
pub mod library;
mod manager;
pub mod person;
pub mod recovery;
pub mod runner;
pub mod speech;
pub mod teach;
pub mod verbs;
mod words;

pub use collision::{Collision, CollisionOutcome};
pub use error::{InstructionError, Place, Problem};
pub use grammar::{parse, parse_instruction, Instruction};
pub use known::{KnownTasks, NoTasks, TaughtVerbs};
pub use library::{
    check_name, check_verb, default_dir, Library, LibraryError, LoadProblem, Stored, VERBS_FILE,
};
pub use manager::{DialogueError, DialogueHandle, DialogueManager, DialogueMsg, Voice};
pub use person::{
    talk, talk_with, Answer, Face, FaceError, Flow, Line, LineKind, Person, PersonError,
    ScriptedPerson, TerminalPerson, Transcript, Turn,
};
pub use recovery::{IssueKind, Recovery, Resolution};
pub use runner::{PrintingRunner, RecordingRunner, TaskRunner};
pub use teach::Conversation;

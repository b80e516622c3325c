//! The person a robot talks to, behind one trait ([`Person`]) with several faces:
//!
//! * [`ScriptedPerson`] — answers from a list (`--answers FILE`: one `yes` or `no` a line, used
//!   in order; once it runs out, or with no file, every answer is `yes`);
//! * [`TerminalPerson`] — the robot's lines printed, yes/no read from the keyboard (any
//!   `BufRead`), asked again on anything else;
//! * speech later: a face that speaks [`Person::say`] aloud and listens for the answer only
//!   needs to implement the same two methods.
//!
//! A dialogue is a [`Flow`] (a pure state machine of yes/no questions, e.g. the recovery
//! dialogue of figure 5.3 or the collision question of section 6.1.3), run over a person by
//! [`talk`], which returns the flow's outcome and the say/hear [`Transcript`].
//!
//! Both methods return boxed futures, so a tokio actor can await a person without blocking
//! the runtime: the terminal face reads on tokio's blocking pool.

mod face;
mod scripted;
mod talk;
mod terminal;

use grove_framework::runtime::BoxFuture;
use std::fmt;
use thiserror::Error;

pub use face::{Face, FaceError};
pub use scripted::{AnswersError, ScriptedPerson};
pub use talk::{talk, talk_with, Flow, Line, LineKind, Transcript, Turn};
pub use terminal::TerminalPerson;

/// A person's answer to a yes/no question.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Answer {
    /// Yes.
    Yes,
    /// No.
    No,
}

impl Answer {
    /// The answer as the word heard: `yes` or `no` (the text of a `hear` line).
    pub fn word(self) -> &'static str {
        match self {
            Answer::Yes => "yes",
            Answer::No => "no",
        }
    }

    /// Reads one answer word: `yes`/`y` or `no`/`n`, any case, spaces around ignored; `None`
    /// for anything else.
    pub fn from_word(word: &str) -> Option<Answer> {
        match word.trim().to_ascii_lowercase().as_str() {
            "yes" | "y" => Some(Answer::Yes),
            "no" | "n" => Some(Answer::No),
            _ => None,
        }
    }
}

impl fmt::Display for Answer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.word())
    }
}

/// Why a person could not be talked to.
#[derive(Debug, Error)]
pub enum PersonError {
    /// The person's side ended (end of input on the terminal) before an answer came.
    #[error("no answer from the person: {0} ended")]
    Closed(String),
    /// Reading or writing the person's side failed.
    #[error("cannot talk to the person over {what}: {source}")]
    Io {
        /// The channel (e.g. `the terminal`).
        what: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

/// The person a robot talks to: it can be told a line and asked a yes/no question.
///
/// `agent` names the robot speaking (e.g. `robot1`), so one person can talk with several
/// robots. Implementations must not block the async runtime.
pub trait Person: Send + Sync {
    /// The robot `agent` says `text` to the person.
    fn say<'a>(&'a self, agent: &'a str, text: &'a str) -> BoxFuture<'a, Result<(), PersonError>>;

    /// The robot `agent` asks the yes/no `question` and waits for the answer.
    fn ask_yes_no<'a>(
        &'a self,
        agent: &'a str,
        question: &'a str,
    ) -> BoxFuture<'a, Result<Answer, PersonError>>;
}

impl<P: Person + ?Sized> Person for std::sync::Arc<P> {
    fn say<'a>(&'a self, agent: &'a str, text: &'a str) -> BoxFuture<'a, Result<(), PersonError>> {
        (**self).say(agent, text)
    }

    fn ask_yes_no<'a>(
        &'a self,
        agent: &'a str,
        question: &'a str,
    ) -> BoxFuture<'a, Result<Answer, PersonError>> {
        (**self).ask_yes_no(agent, question)
    }
}

/// How a dialogue names an object aloud: `pink_bar` → `the pink bar` (underscores read as
/// spaces).
pub fn spoken(object: &str) -> String {
    format!("the {}", object.replace('_', " "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn answer_words_round_trip() {
        for a in [Answer::Yes, Answer::No] {
            assert_eq!(Answer::from_word(a.word()), Some(a));
        }
        assert_eq!(Answer::from_word("  YES "), Some(Answer::Yes));
        assert_eq!(Answer::from_word("n"), Some(Answer::No));
        assert_eq!(Answer::from_word("maybe"), None);
        assert_eq!(Answer::from_word(""), None);
    }

    #[test]
    fn objects_are_read_as_words() {
        assert_eq!(spoken("pink_bar"), "the pink bar");
        assert_eq!(spoken("cup"), "the cup");
    }
}

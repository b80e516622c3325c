//! A yes/no dialogue as a pure state machine ([`Flow`]), and the driver ([`talk`]) that runs it
//! over a [`Person`] and keeps the say/hear [`Transcript`].

use super::{Answer, Person, PersonError};
use std::fmt;

/// What a dialogue does next.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Turn<O> {
    /// Ask the person this yes/no question (the whole line the robot says).
    Ask(String),
    /// Say these lines, in order, and end with `outcome`.
    End {
        /// The robot's closing lines.
        say: Vec<String>,
        /// What the dialogue settled.
        outcome: O,
    },
}

/// A dialogue of yes/no questions: question → answer → next question or an outcome. Pure (no
/// input or output): [`talk`] does the talking.
pub trait Flow {
    /// What the dialogue settles (e.g. a recovery resolution).
    type Outcome;
    /// The first turn.
    fn start(&mut self) -> Turn<Self::Outcome>;
    /// The turn after the person answered the last question with `answer`.
    fn answer(&mut self, answer: Answer) -> Turn<Self::Outcome>;
}

/// Who spoke a line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LineKind {
    /// The robot said it (a `say` event).
    Say,
    /// The robot heard it from the person (a `hear` event).
    Hear,
}

impl LineKind {
    /// The event name of a line of this kind in the trace: `say` or `hear`.
    pub fn event(self) -> &'static str {
        match self {
            LineKind::Say => "say",
            LineKind::Hear => "hear",
        }
    }
}

/// One line of a dialogue, as the trace records it
/// (`{"agent":"robot1","event":"say","text":"…"}`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Line {
    /// Said or heard.
    pub kind: LineKind,
    /// The robot in the dialogue.
    pub agent: String,
    /// What was said; for a heard line, the answer word (`yes` or `no`).
    pub text: String,
}

/// The lines of one dialogue, in the order they were spoken.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Transcript {
    /// The lines.
    pub lines: Vec<Line>,
}

impl Transcript {
    /// The transcript as text, one `say: …` or `hear: …` line each (for golden tests and
    /// printing a run's dialogue).
    pub fn to_text(&self) -> String {
        self.to_string()
    }

    /// The answers the person gave, in order.
    pub fn answers(&self) -> Vec<Answer> {
        self.lines
            .iter()
            .filter(|l| l.kind == LineKind::Hear)
            .filter_map(|l| Answer::from_word(&l.text))
            .collect()
    }
}

impl fmt::Display for Transcript {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for l in &self.lines {
            writeln!(f, "{}: {}", l.kind.event(), l.text)?;
        }
        Ok(())
    }
}

/// Runs `flow` with `person` for the robot `agent`; returns the outcome and the transcript.
pub async fn talk<F: Flow>(
    person: &dyn Person,
    agent: &str,
    flow: F,
) -> Result<(F::Outcome, Transcript), PersonError> {
    talk_with(person, agent, flow, |_| {}).await
}

/// As [`talk`], and tells `on_line` each line the moment it is said or heard (so a runtime can
/// stamp it with the time and write its `say`/`hear` event).
pub async fn talk_with<F: Flow>(
    person: &dyn Person,
    agent: &str,
    mut flow: F,
    mut on_line: impl FnMut(&Line),
) -> Result<(F::Outcome, Transcript), PersonError> {
    let mut transcript = Transcript::default();
    let mut record = |kind, text: &str, transcript: &mut Transcript| {
        let line = Line {
            kind,
            agent: agent.to_string(),
            text: text.to_string(),
        };
        on_line(&line);
        transcript.lines.push(line);
    };
    let mut turn = flow.start();
    loop {
        match turn {
            Turn::Ask(question) => {
                record(LineKind::Say, &question, &mut transcript);
                let answer = person.ask_yes_no(agent, &question).await?;
                record(LineKind::Hear, answer.word(), &mut transcript);
                turn = flow.answer(answer);
            }
            Turn::End { say, outcome } => {
                for text in &say {
                    record(LineKind::Say, text, &mut transcript);
                    person.say(agent, text).await?;
                }
                return Ok((outcome, transcript));
            }
        }
    }
}

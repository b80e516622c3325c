//! The speech face of the person: every robot line spoken with the robot's voice (and
//! printed), yes/no answers listened for; an answer not heard for sure is asked for again.

use super::{Ears, Heard, Listener, Listening, Model, Speaker, Vocabulary, DEFAULT_THRESHOLD};
use crate::person::{Answer, Person, PersonError};
use grove_framework::runtime::BoxFuture;
use std::io::Write;
use std::sync::{Arc, Mutex};

/// How many times a question is asked before the person counts as not answering.
const TRIES: usize = 3;

/// A person spoken to with espeak-ng and heard with PocketSphinx (`--human speech`).
pub struct SpeechPerson {
    inner: Arc<Inner>,
}

struct Inner {
    speaker: Speaker,
    ears: Mutex<Ears>,
    model: Model,
    threshold: f64,
    print: bool,
}

impl SpeechPerson {
    /// A person who hears `speaker` and answers into `ears`; with `print`, every line is
    /// also printed on standard output as `robot1: …` (and each answer as `(heard: yes)`).
    pub fn new(speaker: Speaker, ears: Ears, model: Model, print: bool) -> SpeechPerson {
        SpeechPerson {
            inner: Arc::new(Inner {
                speaker,
                ears: Mutex::new(ears),
                model,
                threshold: DEFAULT_THRESHOLD,
                print,
            }),
        }
    }
}

fn io_error(e: impl std::fmt::Display) -> PersonError {
    PersonError::Io {
        what: "speech".into(),
        source: std::io::Error::other(e.to_string()),
    }
}

impl Inner {
    fn say(&self, agent: &str, text: &str) -> Result<(), PersonError> {
        if self.print {
            let _ = writeln!(std::io::stdout(), "{agent}: {text}");
        }
        self.speaker.say(agent, text).map_err(io_error)
    }

    fn ask(&self, agent: &str, question: &str) -> Result<Answer, PersonError> {
        let listener = Listener::new(
            &self.model,
            &Vocabulary::default(),
            Listening::YesNo,
            self.threshold,
        )
        .map_err(io_error)?;
        self.say(agent, question)?;
        for _ in 0..TRIES {
            let audio = {
                let mut ears = self.ears.lock().unwrap_or_else(|e| e.into_inner());
                ears.next_utterance()
            };
            let audio = match audio {
                Ok(a) => a,
                Err(super::EarsError::NoMore(n)) => {
                    return Err(PersonError::Closed(format!("the {n} --audio file(s)")))
                }
                Err(e) => return Err(io_error(e)),
            };
            match listener.hear(&audio).map_err(io_error)? {
                Heard::Sure(text) => {
                    if let Some(answer) = Answer::from_word(&text) {
                        if self.print {
                            let _ = writeln!(std::io::stdout(), "(heard: {text})");
                        }
                        return Ok(answer);
                    }
                }
                Heard::Unsure { .. } | Heard::Nothing => {}
            }
            self.say(
                agent,
                "Sorry, I did not understand. Please answer yes or no.",
            )?;
        }
        Err(PersonError::Closed(format!(
            "the person's speech (no clear yes or no in {TRIES} tries)"
        )))
    }
}

impl Person for SpeechPerson {
    fn say<'a>(&'a self, agent: &'a str, text: &'a str) -> BoxFuture<'a, Result<(), PersonError>> {
        let inner = self.inner.clone();
        let (agent, text) = (agent.to_string(), text.to_string());
        Box::pin(async move {
            tokio::task::spawn_blocking(move || inner.say(&agent, &text))
                .await
                .map_err(io_error)?
        })
    }

    fn ask_yes_no<'a>(
        &'a self,
        agent: &'a str,
        question: &'a str,
    ) -> BoxFuture<'a, Result<Answer, PersonError>> {
        let inner = self.inner.clone();
        let (agent, question) = (agent.to_string(), question.to_string());
        Box::pin(async move {
            tokio::task::spawn_blocking(move || inner.ask(&agent, &question))
                .await
                .map_err(io_error)?
        })
    }
}

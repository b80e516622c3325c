//! The scripted person: answers from a list, used in order; `yes` once the list runs out.

use super::{Answer, Person, PersonError};
use grove_framework::runtime::BoxFuture;
use std::collections::VecDeque;
use std::path::Path;
use std::sync::Mutex;
use thiserror::Error;

/// Why an answers file could not be read.
#[derive(Debug, Error)]
pub enum AnswersError {
    /// The file could not be read.
    #[error("cannot read the answers file {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A line is neither `yes` nor `no`.
    #[error("{origin}:{line}: `{text}` is not an answer; write `yes` or `no`, one a line")]
    BadLine {
        /// Where the text came from (the file name).
        origin: String,
        /// The line number, from 1.
        line: usize,
        /// The line as written.
        text: String,
    },
}

/// A person whose answers are written down beforehand (`--answers FILE`): one `yes` or `no`
/// a line, used in order; once they run out, or with none, every answer is `yes`. What the
/// robot says to it is dropped (the dialogue's transcript keeps it).
#[derive(Debug, Default)]
pub struct ScriptedPerson {
    answers: Mutex<VecDeque<Answer>>,
}

impl ScriptedPerson {
    /// A person who answers `answers` in order, then `yes`.
    pub fn new(answers: impl IntoIterator<Item = Answer>) -> ScriptedPerson {
        ScriptedPerson {
            answers: Mutex::new(answers.into_iter().collect()),
        }
    }

    /// A person who answers `yes` to everything (no `--answers` file).
    pub fn always_yes() -> ScriptedPerson {
        ScriptedPerson::default()
    }

    /// Reads answers from the text of an answers file; `origin` names it in errors. Blank lines
    /// are skipped; `yes`/`no` in any case, spaces around ignored; anything else is refused
    /// with its line number.
    pub fn from_text(text: &str, origin: &str) -> Result<ScriptedPerson, AnswersError> {
        let mut answers = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let word = raw.trim();
            if word.is_empty() {
                continue;
            }
            match word.to_ascii_lowercase().as_str() {
                "yes" => answers.push(Answer::Yes),
                "no" => answers.push(Answer::No),
                _ => {
                    return Err(AnswersError::BadLine {
                        origin: origin.to_string(),
                        line: i + 1,
                        text: raw.to_string(),
                    })
                }
            }
        }
        Ok(ScriptedPerson::new(answers))
    }

    /// Reads the answers file at `path` (see [`ScriptedPerson::from_text`]).
    pub fn load(path: &Path) -> Result<ScriptedPerson, AnswersError> {
        let text = std::fs::read_to_string(path).map_err(|source| AnswersError::Read {
            path: path.display().to_string(),
            source,
        })?;
        ScriptedPerson::from_text(&text, &path.display().to_string())
    }

    /// How many written answers are still unused.
    pub fn remaining(&self) -> usize {
        self.queue().len()
    }

    /// The next answer: the next written one, else `yes`.
    pub fn next_answer(&self) -> Answer {
        self.queue().pop_front().unwrap_or(Answer::Yes)
    }

    fn queue(&self) -> std::sync::MutexGuard<'_, VecDeque<Answer>> {
        // A poisoned queue still holds valid answers: popping cannot leave it half-changed.
        self.answers.lock().unwrap_or_else(|e| e.into_inner())
    }
}

impl Person for ScriptedPerson {
    fn say<'a>(
        &'a self,
        _agent: &'a str,
        _text: &'a str,
    ) -> BoxFuture<'a, Result<(), PersonError>> {
        Box::pin(async { Ok(()) })
    }

    fn ask_yes_no<'a>(
        &'a self,
        _agent: &'a str,
        _question: &'a str,
    ) -> BoxFuture<'a, Result<Answer, PersonError>> {
        let answer = self.next_answer();
        Box::pin(async move { Ok(answer) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn answers_are_used_in_order_then_yes() {
        let p = ScriptedPerson::from_text("no\n\nYES\n no \n", "a.txt").unwrap();
        assert_eq!(p.remaining(), 3);
        let got: Vec<Answer> = (0..5).map(|_| p.next_answer()).collect();
        use Answer::*;
        assert_eq!(got, vec![No, Yes, No, Yes, Yes]);
    }

    #[test]
    fn no_file_means_yes() {
        let p = ScriptedPerson::always_yes();
        assert_eq!(p.next_answer(), Answer::Yes);
    }

    #[test]
    fn a_bad_line_is_refused_with_its_number() {
        let err = ScriptedPerson::from_text("yes\nno\nmaybe\n", "answers.txt").unwrap_err();
        assert_eq!(
            err.to_string(),
            "answers.txt:3: `maybe` is not an answer; write `yes` or `no`, one a line"
        );
    }

    #[test]
    fn a_missing_file_names_it() {
        let err = ScriptedPerson::load(Path::new("/nonexistent/answers.txt")).unwrap_err();
        assert!(
            err.to_string().contains("/nonexistent/answers.txt"),
            "{err}"
        );
    }
}

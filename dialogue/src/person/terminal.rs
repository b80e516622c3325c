//! The terminal person: the robot's lines printed, yes/no read from the keyboard.

use super::{Answer, Person, PersonError};
use grove_framework::runtime::BoxFuture;
use std::io::{BufRead, Write};
use std::sync::{Arc, Mutex};

type Input = Arc<Mutex<Box<dyn BufRead + Send>>>;
type Output = Arc<Mutex<Box<dyn Write + Send>>>;

/// A person at a terminal (`--human terminal`): every robot line is printed as
/// `robot1: I dropped the pink bar. Should I try again?`, a question is followed by a
/// `(yes/no) ` prompt, and the answer is read from the input (`yes`/`y`/`no`/`n`, any case);
/// anything else is asked again. Reading and writing run on tokio's blocking pool, so an actor
/// awaiting the answer does not block the runtime.
pub struct TerminalPerson {
    input: Input,
    output: Output,
    what: String,
}

impl TerminalPerson {
    /// A person reading answers from `input` and shown the robot's lines on `output`; `what`
    /// names the channel in errors (e.g. `the terminal`).
    pub fn new(
        input: impl BufRead + Send + 'static,
        output: impl Write + Send + 'static,
        what: &str,
    ) -> TerminalPerson {
        TerminalPerson {
            input: Arc::new(Mutex::new(Box::new(input))),
            output: Arc::new(Mutex::new(Box::new(output))),
            what: what.to_string(),
        }
    }

    /// The person at this process's terminal: standard input and standard output.
    pub fn stdio() -> TerminalPerson {
        TerminalPerson::new(
            std::io::BufReader::new(std::io::stdin()),
            std::io::stdout(),
            "the terminal",
        )
    }

    async fn blocking<T: Send + 'static>(
        &self,
        job: impl FnOnce(&str) -> Result<T, PersonError> + Send + 'static,
    ) -> Result<T, PersonError> {
        let what = self.what.clone();
        tokio::task::spawn_blocking(move || job(&what))
            .await
            .map_err(|e| PersonError::Io {
                what: self.what.clone(),
                source: std::io::Error::other(e.to_string()),
            })?
    }
}

fn io(what: &str) -> impl Fn(std::io::Error) -> PersonError + '_ {
    move |source| PersonError::Io {
        what: what.to_string(),
        source,
    }
}

fn write_line(output: &Output, what: &str, line: &str) -> Result<(), PersonError> {
    let mut out = output.lock().unwrap_or_else(|e| e.into_inner());
    out.write_all(line.as_bytes()).map_err(io(what))?;
    out.flush().map_err(io(what))
}

impl Person for TerminalPerson {
    fn say<'a>(&'a self, agent: &'a str, text: &'a str) -> BoxFuture<'a, Result<(), PersonError>> {
        let output = self.output.clone();
        let line = format!("{agent}: {text}\n");
        Box::pin(self.blocking(move |what| write_line(&output, what, &line)))
    }

    fn ask_yes_no<'a>(
        &'a self,
        agent: &'a str,
        question: &'a str,
    ) -> BoxFuture<'a, Result<Answer, PersonError>> {
        let (input, output) = (self.input.clone(), self.output.clone());
        let line = format!("{agent}: {question}\n");
        Box::pin(self.blocking(move |what| {
            write_line(&output, what, &line)?;
            let mut input = input.lock().unwrap_or_else(|e| e.into_inner());
            loop {
                write_line(&output, what, "(yes/no) ")?;
                let mut reply = String::new();
                if input.read_line(&mut reply).map_err(io(what))? == 0 {
                    return Err(PersonError::Closed(what.to_string()));
                }
                if let Some(answer) = Answer::from_word(&reply) {
                    return Ok(answer);
                }
                write_line(&output, what, "Please answer yes or no.\n")?;
            }
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Cursor;

    /// A writer whose bytes the test can read afterwards.
    #[derive(Clone, Default)]
    struct Shared(Arc<Mutex<Vec<u8>>>);

    impl Write for Shared {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(buf);
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl Shared {
        fn text(&self) -> String {
            String::from_utf8(self.0.lock().unwrap().clone()).unwrap()
        }
    }

    #[tokio::test]
    async fn asks_again_until_yes_or_no() {
        let out = Shared::default();
        let p = TerminalPerson::new(Cursor::new("maybe\n\nN\n"), out.clone(), "the test");
        let answer = p.ask_yes_no("robot1", "Should I try again?").await.unwrap();
        assert_eq!(answer, Answer::No);
        assert_eq!(
            out.text(),
            "robot1: Should I try again?\n(yes/no) Please answer yes or no.\n(yes/no) \
             Please answer yes or no.\n(yes/no) "
        );
    }

    #[tokio::test]
    async fn prints_what_the_robot_says() {
        let out = Shared::default();
        let p = TerminalPerson::new(Cursor::new(""), out.clone(), "the test");
        p.say("robot2", "Thank you.").await.unwrap();
        assert_eq!(out.text(), "robot2: Thank you.\n");
    }

    #[tokio::test]
    async fn end_of_input_is_an_error_not_an_answer() {
        let p = TerminalPerson::new(Cursor::new("perhaps\n"), Shared::default(), "the test");
        let err = p
            .ask_yes_no("robot1", "Will you place it?")
            .await
            .unwrap_err();
        assert_eq!(err.to_string(), "no answer from the person: the test ended");
    }
}

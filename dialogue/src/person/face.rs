//! Choosing the person's face from the command line (`--human NAME`, `--answers FILE`).

use super::{AnswersError, Person, ScriptedPerson, TerminalPerson};
use std::path::Path;
use std::str::FromStr;
use std::sync::Arc;
use thiserror::Error;

/// Which face of the person a run talks to.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Face {
    /// Answers from `--answers FILE`, else `yes` (the default).
    #[default]
    Scripted,
    /// The terminal: lines printed, yes/no read from standard input (`--human terminal`).
    Terminal,
}

impl FromStr for Face {
    type Err = String;

    /// `scripted` or `terminal`; the error names the choices.
    fn from_str(s: &str) -> Result<Face, String> {
        match s {
            "scripted" => Ok(Face::Scripted),
            "terminal" => Ok(Face::Terminal),
            other => Err(format!(
                "`{other}` is not a person's face; expected scripted or terminal"
            )),
        }
    }
}

/// Why the person could not be set up.
#[derive(Debug, Error)]
pub enum FaceError {
    /// The answers file was refused.
    #[error(transparent)]
    Answers(#[from] AnswersError),
    /// `--answers` was given with a face that does not read it.
    #[error("--answers is for the scripted person, not --human terminal")]
    AnswersWithTerminal,
}

impl Face {
    /// The person for this face: the scripted one reads `answers` (or answers `yes` to all),
    /// the terminal one talks over standard input and output.
    pub fn person(self, answers: Option<&Path>) -> Result<Arc<dyn Person>, FaceError> {
        match (self, answers) {
            (Face::Scripted, Some(path)) => Ok(Arc::new(ScriptedPerson::load(path)?)),
            (Face::Scripted, None) => Ok(Arc::new(ScriptedPerson::always_yes())),
            (Face::Terminal, None) => Ok(Arc::new(TerminalPerson::stdio())),
            (Face::Terminal, Some(_)) => Err(FaceError::AnswersWithTerminal),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_by_name() {
        assert_eq!("terminal".parse(), Ok(Face::Terminal));
        assert_eq!("scripted".parse(), Ok(Face::Scripted));
        assert!("speech".parse::<Face>().unwrap_err().contains("speech"));
        assert_eq!(Face::default(), Face::Scripted);
    }

    #[test]
    fn answers_only_with_the_scripted_face() {
        let err = Face::Terminal
            .person(Some(Path::new("a.txt")))
            .err()
            .unwrap();
        assert!(matches!(err, FaceError::AnswersWithTerminal));
        assert!(Face::Scripted.person(None).is_ok());
        assert!(Face::Scripted
            .person(Some(Path::new("/nonexistent/a")))
            .is_err());
    }
}

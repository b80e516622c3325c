//! Judging what the recognizer heard: sure enough to act on, or to be asked back ("Did you say
//! place the cup on the table?"), or nothing at all.

use super::SpokenGrammar;

/// The confidence below which a hypothesis is asked back rather than acted on (a
/// [`Listener`](super::Listener)'s confidence is 1 when its two analyses agree, else 0).
pub const DEFAULT_THRESHOLD: f64 = 0.5;

/// Why a hypothesis is not acted on as it stands.
#[derive(Clone, Debug, PartialEq)]
pub enum Doubt {
    /// The words stop before a sentence of the grammar ends (a short last word not heard:
    /// `place the cup on the`).
    Incomplete,
    /// The recognizer's confidence is below the threshold.
    LowConfidence(f64),
}

/// What was heard, judged.
#[derive(Clone, Debug, PartialEq)]
pub enum Heard {
    /// A whole sentence with enough confidence: act on it.
    Sure(String),
    /// Words heard, but not sure enough: ask back before acting.
    Unsure {
        /// The words heard.
        text: String,
        /// Why.
        doubt: Doubt,
    },
    /// Nothing recognizable was heard.
    Nothing,
}

impl Heard {
    /// Judges the words `text` heard with `confidence` (0..1) against `grammar`: empty is
    /// [`Heard::Nothing`]; not a whole sentence, or below `threshold`, is
    /// [`Heard::Unsure`]; else [`Heard::Sure`].
    pub fn judge(text: &str, confidence: f64, grammar: &SpokenGrammar, threshold: f64) -> Heard {
        let words: Vec<&str> = text.split_whitespace().collect();
        if words.is_empty() {
            return Heard::Nothing;
        }
        let text = words.join(" ");
        if !grammar.accepts(&words) {
            Heard::Unsure {
                text,
                doubt: Doubt::Incomplete,
            }
        } else if confidence < threshold {
            Heard::Unsure {
                text,
                doubt: Doubt::LowConfidence(confidence),
            }
        } else {
            Heard::Sure(text)
        }
    }

    /// The words heard, if any.
    pub fn text(&self) -> Option<&str> {
        match self {
            Heard::Sure(t) | Heard::Unsure { text: t, .. } => Some(t),
            Heard::Nothing => None,
        }
    }

    /// Why the robot is not acting on it, for a one-line error (`grove parse --audio`).
    pub fn why_unsure(&self) -> Option<String> {
        match self {
            Heard::Sure(_) => None,
            Heard::Nothing => Some("nothing recognizable was heard".into()),
            Heard::Unsure {
                text,
                doubt: Doubt::Incomplete,
            } => Some(format!(
                "heard `{text}`, which stops before the sentence ends (a word was not heard)"
            )),
            Heard::Unsure {
                text,
                doubt: Doubt::LowConfidence(c),
            } => Some(format!(
                "heard `{text}`, but not clearly (confidence {:.0}%)",
                c * 100.0
            )),
        }
    }
}

/// The robot's question back when unsure: `Did you say place the cup on the table?`.
pub fn did_you_say(text: &str) -> String {
    format!("Did you say {text}?")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::speech::{Listening, Vocabulary};

    #[test]
    fn judging() {
        let g = SpokenGrammar::new(&Vocabulary::default(), Listening::Instruction);
        let whole = "place the cup on the table";
        assert_eq!(Heard::judge(whole, 0.9, &g, 0.5), Heard::Sure(whole.into()));
        assert_eq!(
            Heard::judge(whole, 0.2, &g, 0.5),
            Heard::Unsure {
                text: whole.into(),
                doubt: Doubt::LowConfidence(0.2)
            }
        );
        let cut = Heard::judge("place the cup on the", 0.99, &g, 0.5);
        assert_eq!(cut.text(), Some("place the cup on the"));
        assert!(cut.why_unsure().unwrap().contains("stops before"));
        assert_eq!(Heard::judge("  ", 1.0, &g, 0.5), Heard::Nothing);
        assert_eq!(
            did_you_say(whole),
            "Did you say place the cup on the table?"
        );
    }
}

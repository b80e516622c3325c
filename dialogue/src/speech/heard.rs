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
    /// A name said alone (a recipe's or a stored task's, `tea time`): confirmed before it is
    /// used, since a name alone has no sentence around it to hold the recognizer to it
    /// (README, "Speech": espeak-ng's `breakfast` was heard as `blue cup` or `bread`).
    NameAlone,
    /// The sound stops while the person is still speaking (the recording cut off in a
    /// word): the last word may be missing, whatever the recognizer made of what is left
    /// (`place the cup on the ta…` heard as `… on the tray`).
    CutOff,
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
    /// [`Heard::Nothing`]; not a whole sentence, below `threshold`, or a name said alone
    /// ([`SpokenGrammar::is_name_alone`]) is [`Heard::Unsure`]; else [`Heard::Sure`].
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
        } else if grammar.is_name_alone(&words) {
            Heard::Unsure {
                text,
                doubt: Doubt::NameAlone,
            }
        } else {
            Heard::Sure(text)
        }
    }

    /// This judgement for a sound that stops while the person is still speaking: what would
    /// have been sure is asked back ([`Doubt::CutOff`]); the rest stays as it is.
    pub fn cut_off(self) -> Heard {
        match self {
            Heard::Sure(text) => Heard::Unsure {
                text,
                doubt: Doubt::CutOff,
            },
            other => other,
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
            Heard::Unsure {
                text,
                doubt: Doubt::NameAlone,
            } => Some(format!(
                "heard `{text}`, a name said alone, which is confirmed before it is used"
            )),
            Heard::Unsure {
                text,
                doubt: Doubt::CutOff,
            } => Some(format!(
                "heard `{text}`, but the sound stops in a word (the end was cut off)"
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
    fn a_name_alone_is_confirmed() {
        let mut v = Vocabulary::default();
        v.tasks.insert("tea time".into());
        let g = SpokenGrammar::new(&v, Listening::Teaching);
        for name in ["tea time", "breakfast", "sandwich"] {
            let heard = Heard::judge(name, 1.0, &g, 0.5);
            assert_eq!(
                heard,
                Heard::Unsure {
                    text: name.into(),
                    doubt: Doubt::NameAlone
                }
            );
            assert!(heard.why_unsure().unwrap().contains("name said alone"));
        }
        for sure in [
            "place the sandwich",
            "tea time and place the cup",
            "make recipe",
        ] {
            assert_eq!(Heard::judge(sure, 1.0, &g, 0.5), Heard::Sure(sure.into()));
        }
    }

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
        let cut_off = Heard::judge(whole, 0.9, &g, 0.5).cut_off();
        assert_eq!(
            cut_off,
            Heard::Unsure {
                text: whole.into(),
                doubt: Doubt::CutOff
            }
        );
        assert!(cut_off.why_unsure().unwrap().contains("cut off"));
        assert_eq!(Heard::Nothing.cut_off(), Heard::Nothing);
        assert_eq!(
            cut.clone().cut_off(),
            cut,
            "already unsure: the first doubt stays"
        );
        assert_eq!(
            did_you_say(whole),
            "Did you say place the cup on the table?"
        );
    }
}

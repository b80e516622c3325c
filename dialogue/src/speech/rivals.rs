//! The rival check: a heard sentence scored against the sentences it could be confused with.
//!
//! The two analyses of a [`Listener`](super::Listener) differ in the front end and the word
//! insertion penalty, so they catch a word forced in, but not a word heard as another of the
//! same length and place: a verb swapped (British `hold` heard as `move`, `move` as `put`)
//! comes out the same in both. So the sentence heard is aligned with the sound once more,
//! alone (a grammar that holds only it), and so is each of its rivals: the sentences with
//! one verb swapped for a verb whose first vowel is of the same kind but another vowel
//! ([`vowel_class`]: `put`, `move`, `hold`, `pour` have different back rounded vowels, which
//! the model confuses; `push` is no rival of `put`, whose vowel it shares).
//! The same for an object heard as a longer one's first word (seed 5's `the black leg or`
//! heard as `the box and`): a one-word object's rivals are the two-word objects whose first
//! word begins with the same phone (`box`: `blue cup`, `blue leg`, `black leg`). Not the other
//! way (`blue cup` for `burger`), nor objects of the same length: right `black leg`
//! sentences fitted `box` or `blue leg` better than themselves (measured on seed 7).
//! When the best rival's acoustic score comes within [`DEFAULT_RIVAL_MARGIN`] of the sentence
//! heard, or beats it, the sentence is not sure.
//!
//! Measured (README, "Speech"): against *every* other verb the lead of a wrong sentence lies
//! among the right ones' (the nearest rival is seldom the verb really said), so do rivals
//! searched together (the search finds their best by the whole path's score, not the
//! acoustic one), and other front ends (VTLN warps 0.85–1.15, 22.05 kHz) hear the same swaps.

use super::sentences_jsgf;
use super::{Audio, Hypothesis, Model, Recognizer, RecognizerError, SpokenGrammar};
use std::collections::BTreeMap;

/// The margin (log, base 1.0001, of the acoustic likelihood) by which the sentence heard
/// must fit the sound better than its best rival to be acted on. Measured on the round
/// trip's seeds 7, 11, 2026 and 3 (README, "Speech"): the verb-swapped sentences led their
/// best rival by at most 13 (most by less than 0), the right ones by 31 or more but five;
/// on seeds 5 and 13, not looked at before, one swap led by 24 (20 let it through).
pub const DEFAULT_RIVAL_MARGIN: i32 = 30;

/// The grammar's rule whose phrases are the objects (`cup`, `blue cup`, `black leg`).
const OBJECT_RULE: &str = "thing";

/// The first phone of a phone sequence (`B` of `B ER G ER`).
fn onset(phones: &str) -> Option<&str> {
    phones.split_whitespace().next()
}

/// Whether `other` has more words than `said` and a first word beginning with the same phone
/// as `said`'s, by the first phones of each word's pronunciations in `onsets` (`box` and
/// `black leg`; not `black leg` and `box`, nor `blue leg`, which the alignment alone does
/// not tell from `black leg`: right `black leg` sentences fitted them better, measured).
fn close_onsets(onsets: &BTreeMap<String, Vec<String>>, said: &[String], other: &[String]) -> bool {
    match (said.first(), other.first()) {
        (Some(wa), Some(wb)) if said.len() < other.len() => {
            match (onsets.get(wa), onsets.get(wb)) {
                (Some(a), Some(b)) => a.iter().any(|x| b.contains(x)),
                _ => false,
            }
        }
        _ => false,
    }
}

/// The kinds of vowel whose verbs are rivals (CMUdict's phones): back rounded, front close,
/// front mid, open. Other vowels are each a kind of their own.
const VOWEL_CLASSES: &[&[&str]] = &[
    &["UH", "UW", "OW", "AO"],
    &["IY", "IH"],
    &["EY", "EH"],
    &["AE", "AA", "AH"],
];

/// The first vowel of a phone sequence (`UH` of `P UH T`).
fn first_vowel(phones: &str) -> Option<&str> {
    phones
        .split_whitespace()
        .find(|p| p.starts_with(['A', 'E', 'I', 'O', 'U']))
}

/// The kind of a phone sequence's first vowel: the first phone of its class in
/// [`VOWEL_CLASSES`], or the vowel itself; `None` without a vowel.
pub fn vowel_class(phones: &str) -> Option<&str> {
    let vowel = first_vowel(phones)?;
    Some(
        VOWEL_CLASSES
            .iter()
            .find(|class| class.contains(&vowel))
            .map_or(vowel, |class| class[0]),
    )
}

/// How the sentence heard and its best rival fit the sound.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RivalScore {
    /// The best-fitting rival; `None` when the sentence has none (no verb with a rival).
    pub rival: Option<String>,
    /// The acoustic score of the sentence heard, aligned alone; `None` when it could not be
    /// aligned with the sound at all.
    pub own: Option<i32>,
    /// The acoustic score of the best rival.
    pub best_rival: i32,
}

impl RivalScore {
    /// How much better the sentence heard fits than its best rival (negative: the rival fits
    /// better); `None` when it has no rival, `Some(i32::MIN)` when it could not be aligned.
    pub fn lead(&self) -> Option<i32> {
        self.rival.as_ref()?;
        Some(match self.own {
            Some(own) => own.saturating_sub(self.best_rival),
            None => i32::MIN,
        })
    }
}

/// A recognizer kept for scoring sentences and their rivals against a sound, with the vowel
/// kind of each verb.
pub struct RivalCheck {
    recognizer: Recognizer,
    /// The first words of each verb phrase, with the kinds of their vowels (one per
    /// pronunciation CMUdict has).
    verb_vowels: BTreeMap<String, Vec<(String, String)>>,
    /// The first words of each object phrase, with the first phone of each pronunciation
    /// CMUdict has.
    object_onsets: BTreeMap<String, Vec<String>>,
}

/// The first word of each phrase of `grammar`'s rule `rule`.
fn first_words(grammar: &SpokenGrammar, rule: &str) -> std::collections::BTreeSet<String> {
    grammar
        .phrases(rule)
        .into_iter()
        .filter_map(|p| p.into_iter().next())
        .collect()
}

impl RivalCheck {
    /// A rival check over `grammar`'s words with `model` (at the model's 16 kHz).
    pub fn new(model: &Model, grammar: &SpokenGrammar) -> Result<RivalCheck, RecognizerError> {
        let cmudict = model.dictionary_text()?;
        let verb_vowels =
            super::pronounce::dictionary_entries(&cmudict, &first_words(grammar, "verb"))
                .into_iter()
                .map(|(word, prons)| {
                    let kinds = prons
                        .iter()
                        .filter_map(|p| {
                            Some((vowel_class(p)?.to_string(), first_vowel(p)?.to_string()))
                        })
                        .collect();
                    (word, kinds)
                })
                .collect();
        let object_firsts = first_words(grammar, OBJECT_RULE);
        let object_onsets = super::pronounce::dictionary_entries(&cmudict, &object_firsts)
            .into_iter()
            .map(|(word, prons)| {
                let onsets = prons.iter().filter_map(|p| onset(p)).map(String::from);
                (word, onsets.collect())
            })
            .collect();
        Ok(RivalCheck {
            recognizer: Recognizer::new(model, grammar)?,
            verb_vowels,
            object_onsets,
        })
    }

    /// Whether the verb phrases `said` and `other` are rivals: the same number of words, and
    /// first words whose vowels are of the same kind but not the same vowel (`put` and `push`
    /// differ in a consonant, which the model tells apart; measured, README "Speech").
    fn close(&self, said: &[String], other: &[String]) -> bool {
        let vowels = |p: &[String]| p.first().and_then(|w| self.verb_vowels.get(w));
        said.len() == other.len()
            && match (vowels(said), vowels(other)) {
                (Some(a), Some(b)) => a.iter().any(|(ka, va)| {
                    b.iter().any(|(kb, _)| ka == kb) && !b.iter().any(|(_, vb)| vb == va)
                }),
                _ => false,
            }
    }

    /// Whether the object phrases `said` and `other` are rivals: `other` longer, with
    /// first words that begin with the same phone (`burger` and `blue cup`, `box` and `black leg`: objects
    /// the recognizer heard as each other; README "Speech").
    fn close_object(&self, said: &[String], other: &[String]) -> bool {
        close_onsets(&self.object_onsets, said, other)
    }

    /// The rivals of the sentence `words` in `grammar`: verb swaps, then object swaps.
    pub fn rivals(&self, grammar: &SpokenGrammar, words: &[&str]) -> Vec<String> {
        let mut out = grammar.rivals(words, "verb", &|said, other| self.close(said, other));
        out.extend(grammar.rivals(words, OBJECT_RULE, &|said, other| {
            self.close_object(said, other)
        }));
        out.sort();
        out.dedup();
        out
    }

    /// Scores the sentence `heard` (a whole sentence of `grammar`) and its rivals against
    /// `audio`.
    pub fn score(
        &self,
        grammar: &SpokenGrammar,
        heard: &str,
        audio: &Audio,
    ) -> Result<RivalScore, RecognizerError> {
        let words: Vec<&str> = heard.split_whitespace().collect();
        let rivals = self.rivals(grammar, &words);
        if rivals.is_empty() {
            return Ok(RivalScore {
                rival: None,
                own: None,
                best_rival: 0,
            });
        }
        let sentence = words.join(" ");
        let own = self.aligned(&sentence, audio)?;
        // Each rival aligned alone: a search over them all finds the best by the whole
        // path's score, whose acoustic part need not be the best.
        let mut best: Option<(String, i32)> = None;
        for rival in rivals {
            if let Some(score) = self.aligned(&rival, audio)? {
                if best.as_ref().is_none_or(|(_, b)| score > *b) {
                    best = Some((rival, score));
                }
            }
        }
        Ok(match best {
            Some((rival, best_rival)) => RivalScore {
                rival: Some(rival),
                own,
                best_rival,
            },
            // No rival could be aligned with the sound: none fits it.
            None => RivalScore {
                rival: None,
                own,
                best_rival: 0,
            },
        })
    }

    /// The acoustic score of `sentence` aligned alone with `audio`; `None` when the
    /// search could not reach its end.
    fn aligned(&self, sentence: &str, audio: &Audio) -> Result<Option<i32>, RecognizerError> {
        let alone = self.recognizer.decode_with(
            "alone",
            &sentences_jsgf(&[sentence.to_string()]),
            audio,
        )?;
        Ok((alone.text == sentence).then(|| acoustic(&alone)))
    }
}

/// The acoustic score of a hypothesis's best path: its segments' summed, fillers and
/// silences included, so two paths over the same sound are compared frame for frame.
fn acoustic(h: &Hypothesis) -> i32 {
    h.segments
        .iter()
        .fold(0i32, |sum, s| sum.saturating_add(s.ascr))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vowels_of_a_kind() {
        assert_eq!(vowel_class("P UH T"), vowel_class("M UW V"));
        assert_eq!(vowel_class("HH OW L D"), vowel_class("P AO R"));
        assert_eq!(vowel_class("B R IH NG"), vowel_class("G IH V"));
        assert_ne!(vowel_class("P UH T"), vowel_class("T EY K"));
        assert_ne!(vowel_class("P ER"), vowel_class("P OY"));
        assert_eq!(vowel_class("S T"), None);
        let score = RivalScore {
            rival: Some("move the cup".into()),
            own: Some(-1000),
            best_rival: -1200,
        };
        assert_eq!(score.lead(), Some(200));
        let unaligned = RivalScore {
            own: None,
            ..score.clone()
        };
        assert_eq!(unaligned.lead(), Some(i32::MIN));
        let alone = RivalScore {
            rival: None,
            ..score
        };
        assert_eq!(alone.lead(), None);
    }

    #[test]
    fn objects_of_the_same_onset_are_rivals() {
        let onsets: BTreeMap<String, Vec<String>> = [
            ("burger", vec!["B"]),
            ("blue", vec!["B"]),
            ("box", vec!["B"]),
            ("cup", vec!["K"]),
            ("green", vec!["G"]),
        ]
        .into_iter()
        .map(|(w, o)| (w.to_string(), o.into_iter().map(String::from).collect()))
        .collect();
        let p = |s: &str| s.split(' ').map(String::from).collect::<Vec<_>>();
        let close = |a: &str, b: &str| close_onsets(&onsets, &p(a), &p(b));
        assert!(close("burger", "blue cup"));
        assert!(close("box", "blue leg"));
        assert!(!close("blue leg", "box"), "shorter");
        assert!(!close("burger", "cup"), "another onset");
        assert!(!close("blue cup", "blue leg"), "the same length");
        assert!(!close("burger", "box"), "the same length");
        assert!(!close("burger", "sugar"), "a word without a pronunciation");
        assert_eq!(onset("B ER G ER"), Some("B"));
        assert_eq!(onset(""), None);

        // In the grammar: each object of the sentence swapped, one at a time.
        let g = SpokenGrammar::new(
            &super::super::Vocabulary::default(),
            super::super::Listening::Instruction,
        );
        let words = ["put", "the", "burger", "on", "the", "box"];
        let rivals = g.rivals(&words, OBJECT_RULE, &|a, b| close_onsets(&onsets, a, b));
        assert!(rivals.contains(&"put the blue cup on the box".to_string()));
        assert!(!rivals.contains(&"put the box on the box".to_string()));
        assert!(rivals.contains(&"put the burger on the blue leg".to_string()));
        assert!(!rivals.iter().any(|r| r.contains("green")), "{rivals:?}");
        // One swap at a time.
        assert!(!rivals.contains(&"put the blue cup on the blue leg".to_string()));
        let longer = ["put", "the", "black", "leg", "on", "the", "box"];
        let rivals = g.rivals(&longer, OBJECT_RULE, &|a, b| close_onsets(&onsets, a, b));
        assert_eq!(
            rivals,
            [
                "put the black leg on the blue cup",
                "put the black leg on the blue leg"
            ]
        );
        assert!(rivals
            .iter()
            .all(|r| g.accepts(&r.split(' ').collect::<Vec<_>>())));
    }
}

//! Speech in: utterances from WAV files in turn (`--audio FILE`, so runs can be replayed) or
//! from the default input (the `arecord` program of Debian's `alsa-utils`, cut at the pause
//! after speech), and a [`Listener`] that decodes and judges them.

use super::{Audio, Heard, Listening, Model, Recognizer, RecognizerError, SpokenGrammar};
use super::{RivalCheck, Vocabulary, DEFAULT_RIVAL_MARGIN, MODEL_RATE};
use std::collections::VecDeque;
use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use thiserror::Error;

/// Why no utterance could be had.
#[derive(Debug, Error)]
pub enum EarsError {
    /// Every `--audio` file was used.
    #[error("no more audio: all {0} --audio file(s) were heard")]
    NoMore(usize),
    /// A file could not be read.
    #[error(transparent)]
    Audio(#[from] super::AudioError),
    /// The default input could not be recorded.
    #[error(
        "cannot record from the default input ({0}); give the audio as --audio FILE.wav, \
         or install alsa-utils for `arecord`"
    )]
    Record(String),
    /// The recognizer failed.
    #[error(transparent)]
    Recognizer(#[from] RecognizerError),
}

/// Where utterances come from.
#[derive(Debug)]
pub enum Ears {
    /// WAV files, one utterance each, used in order.
    Files {
        /// The files not heard yet.
        left: VecDeque<PathBuf>,
        /// How many there were.
        total: usize,
    },
    /// The default audio input.
    Microphone,
}

/// The loudness (RMS of 16-bit samples) above which a 30 ms frame counts as speech.
const SPEECH_RMS: f64 = 600.0;
/// The pause that ends an utterance, in 30 ms frames (0.9 s).
const PAUSE_FRAMES: usize = 30;
/// The longest utterance recorded, in 30 ms frames (15 s).
const MAX_FRAMES: usize = 500;

impl Ears {
    /// Ears hearing `files` in order.
    pub fn files(files: impl IntoIterator<Item = PathBuf>) -> Ears {
        let left: VecDeque<PathBuf> = files.into_iter().collect();
        Ears::Files {
            total: left.len(),
            left,
        }
    }

    /// The next utterance.
    pub fn next_utterance(&mut self) -> Result<Audio, EarsError> {
        match self {
            Ears::Files { left, total } => {
                let path = left.pop_front().ok_or(EarsError::NoMore(*total))?;
                Ok(Audio::load(&path)?)
            }
            Ears::Microphone => record(),
        }
    }
}

/// Records one utterance from the default input: from the first loud frame to the pause
/// after it.
fn record() -> Result<Audio, EarsError> {
    let mut child = Command::new("arecord")
        .args(["-q", "-f", "S16_LE", "-c", "1", "-t", "raw", "-r"])
        .arg(MODEL_RATE.to_string())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| EarsError::Record(format!("arecord: {e}")))?;
    let frame_len = (MODEL_RATE as usize * 30) / 1000;
    let mut bytes = vec![0u8; frame_len * 2];
    let mut kept: Vec<i16> = Vec::new();
    let (mut started, mut quiet, mut frames) = (false, 0usize, 0usize);
    let result = (|| {
        let stdout = child
            .stdout
            .as_mut()
            .ok_or_else(|| EarsError::Record("arecord gave no output".into()))?;
        loop {
            if let Err(e) = stdout.read_exact(&mut bytes) {
                return Err(EarsError::Record(format!("arecord stopped: {e}")));
            }
            let frame: Vec<i16> = bytes
                .chunks_exact(2)
                .map(|b| i16::from_le_bytes([b[0], b[1]]))
                .collect();
            let rms = (frame.iter().map(|&s| f64::from(s).powi(2)).sum::<f64>()
                / frame.len() as f64)
                .sqrt();
            let loud = rms > SPEECH_RMS;
            if loud {
                started = true;
                quiet = 0;
            } else if started {
                quiet += 1;
            }
            if started {
                kept.extend_from_slice(&frame);
                frames += 1;
            }
            if (started && quiet >= PAUSE_FRAMES) || frames >= MAX_FRAMES {
                return Ok(());
            }
        }
    })();
    let _ = child.kill();
    let status = child.wait();
    if let Err(e) = result {
        let mut stderr = String::new();
        if let Some(mut err) = child.stderr.take() {
            let _ = err.read_to_string(&mut stderr);
        }
        let said = stderr.lines().next().unwrap_or_default().trim().to_string();
        return Err(match (said.is_empty(), status) {
            (false, _) => EarsError::Record(said),
            _ => e,
        });
    }
    Ok(Audio {
        rate: MODEL_RATE,
        samples: kept.iter().map(|&s| f32::from(s) / 32768.0).collect(),
    })
}

/// Two recognizers with one grammar and the confidence needed to act.
///
/// PocketSphinx held to a grammar always answers with *some* sentence of it, and its lattice
/// posterior for a grammar search comes out as 1 whatever was said (so do its per-word
/// posteriors; its N-best list from a grammar lattice holds cut or unrelated sentences), so it
/// gives no usable confidence. A listener therefore hears each utterance twice, through two
/// configurations: 16 kHz with a 512-point FFT and the usual word insertion penalty, and
/// 22.05 kHz with a 1024-point FFT and a word insertion penalty 130 times harsher
/// ([`SECOND_WIP`]). A guess forced onto words that were not clearly said tends to fall
/// differently in the two: most wrong sentences heard were a short word or phrase put in
/// (`on the spoon`, `on you`, `blue cup` for `burger`), which the second, loath to add
/// words, does not put in, while clear speech comes out the same (for yes/no, a single
/// word, the second keeps the usual penalty). Neither catches a verb heard as another
/// (`hold` as `move`): a third look, the [`RivalCheck`], aligns the sentence and each of its
/// verb-swapped rivals alone with the sound and doubts it when a rival fits within
/// [`DEFAULT_RIVAL_MARGIN`]. Its confidence is 1 when
/// both heard the same words and no rival came close, else 0. Both know the grammar's words as CMUdict and as
/// espeak-ng's British and American English say them, `ɜː` also as a schwa
/// ([`super::Pronunciations::WithSchwa`]).
pub struct Listener {
    recognizer: Recognizer,
    second: Recognizer,
    /// The third look, at the sentence against its rivals (not for yes/no).
    rivals: Option<RivalCheck>,
    /// How much better than its best rival a sentence must fit to be sure.
    rival_margin: i32,
    grammar: SpokenGrammar,
    threshold: f64,
}

/// The rate of the listener's second analysis (espeak-ng's own rate).
const SECOND_RATE: u32 = 22_050;

/// The word insertion penalty of the listener's second analysis (PocketSphinx's `-wip`; its
/// default is 0.65). Measured on the round trip's 100 sentences (seed 2026; README,
/// "Speech"): with 0.65 in both, 94 right and 4 wrong trees acted on; 0.02, 84 right and
/// none wrong; 0.005, 95 right and none wrong.
pub const SECOND_WIP: &str = "0.005";

impl Listener {
    /// A listener for `listening` over `vocabulary` (words the model cannot pronounce are
    /// left out) with the English `model`.
    pub fn new(
        model: &Model,
        vocabulary: &Vocabulary,
        listening: Listening,
        threshold: f64,
    ) -> Result<Listener, RecognizerError> {
        let mut vocabulary = vocabulary.clone();
        let words = model.words()?;
        let dropped = vocabulary.retain_pronounceable(|w| words.contains(w));
        if !dropped.is_empty() {
            tracing::warn!(
                words = %dropped.join(", "),
                "words not in the speech dictionary cannot be heard"
            );
        }
        let grammar = SpokenGrammar::new(&vocabulary, listening);
        Ok(Listener {
            recognizer: Recognizer::configured(
                model,
                &grammar,
                MODEL_RATE,
                super::Pronunciations::WithSchwa,
                &[],
            )?,
            second: Recognizer::configured(
                model,
                &grammar,
                SECOND_RATE,
                super::Pronunciations::WithSchwa,
                // One word (yes or no) has nothing to insert: the penalty only costs there.
                if listening == Listening::YesNo {
                    &[]
                } else {
                    &["-wip", SECOND_WIP]
                },
            )?,
            rivals: if listening == Listening::YesNo {
                None
            } else {
                Some(RivalCheck::new(model, &grammar)?)
            },
            rival_margin: DEFAULT_RIVAL_MARGIN,
            grammar,
            threshold,
        })
    }

    /// The listener with `margin` as the lead over its best rival a sentence needs to be
    /// sure ([`DEFAULT_RIVAL_MARGIN`]).
    pub fn with_rival_margin(mut self, margin: i32) -> Listener {
        self.rival_margin = margin;
        self
    }

    /// Decodes `audio` and judges what was heard.
    pub fn hear(&self, audio: &Audio) -> Result<Heard, RecognizerError> {
        Ok(self.judge(&self.hypothesis(audio)?))
    }

    /// Judges a hypothesis of [`Listener::hypothesis`]: as [`Heard::judge`] does, and asked
    /// back when its sound was cut off in a word ([`Heard::cut_off`]).
    pub fn judge(&self, h: &super::Hypothesis) -> Heard {
        let heard = Heard::judge(&h.text, h.confidence, &self.grammar, self.threshold);
        if h.cut_off {
            heard.cut_off()
        } else {
            heard
        }
    }

    /// Decodes `audio`: the first analysis's words, with the two analyses' agreement and the
    /// rival check as the confidence (1 or 0; [`super::Hypothesis::rival_lead`] holds the
    /// lead over the best rival) and whether the sound was cut off in a word
    /// ([`super::Hypothesis::cut_off`]), before judging ([`Listener::judge`]).
    pub fn hypothesis(&self, audio: &Audio) -> Result<super::Hypothesis, RecognizerError> {
        let mut first = self.recognizer.decode(audio)?;
        first.cut_off = audio.ends_in_speech();
        let second = self.second.decode(audio)?;
        let agree = first.text == second.text && !first.text.is_empty();
        first.confidence = if agree { 1.0 } else { 0.0 };
        if let (true, Some(rivals)) = (agree, &self.rivals) {
            if self
                .grammar
                .accepts(&first.text.split(' ').collect::<Vec<_>>())
            {
                first.rival_lead = rivals.score(&self.grammar, &first.text, audio)?.lead();
                if first
                    .rival_lead
                    .is_some_and(|lead| lead <= self.rival_margin)
                {
                    first.confidence = 0.0;
                }
            }
        }
        Ok(first)
    }

    /// The grammar listened with.
    pub fn grammar(&self) -> &SpokenGrammar {
        &self.grammar
    }
}

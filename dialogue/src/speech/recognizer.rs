//! The recognizer: PocketSphinx (Debian's `libpocketsphinx-dev` and its English model,
//! `pocketsphinx-en-us`) held to a [`SpokenGrammar`] written out as JSGF.
//!
//! A decoder is not thread-safe and holds raw C pointers, so a [`Recognizer`] stays on the
//! thread that made it (it is not `Send`): callers make one on a blocking thread and decode
//! there.

use super::sphinx::Decoder;
use super::{Audio, SpokenGrammar, MODEL_RATE};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Where Debian's `pocketsphinx-en-us` puts the English model.
pub const DEBIAN_MODEL_DIR: &str = "/usr/share/pocketsphinx/model/en-us";

/// Why the recognizer could not be set up or run.
#[derive(Debug, Error)]
pub enum RecognizerError {
    /// The acoustic model or its dictionary is missing.
    #[error(
        "the English speech model is missing ({path}); install it with \
         `apt-get install pocketsphinx-en-us`, or set GROVE_SPEECH_MODEL to its folder"
    )]
    NoModel {
        /// The file looked for.
        path: String,
    },
    /// The grammar file could not be written.
    #[error("cannot write the speech grammar to {path}: {source}")]
    Grammar {
        /// The file.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// PocketSphinx refused its configuration or failed while decoding.
    #[error("the speech recognizer failed: {0}")]
    Decoder(String),
}

/// The English model's files.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Model {
    /// The acoustic model folder (`…/en-us/en-us`).
    pub hmm: PathBuf,
    /// The pronouncing dictionary (`…/cmudict-en-us.dict`).
    pub dict: PathBuf,
}

impl Model {
    /// The model in `dir` (laid out as Debian's package lays it), checked to exist.
    pub fn in_dir(dir: &Path) -> Result<Model, RecognizerError> {
        let model = Model {
            hmm: dir.join("en-us"),
            dict: dir.join("cmudict-en-us.dict"),
        };
        for needed in [model.hmm.join("mdef"), model.dict.clone()] {
            if !needed.is_file() {
                return Err(RecognizerError::NoModel {
                    path: needed.display().to_string(),
                });
            }
        }
        Ok(model)
    }

    /// The model in `$GROVE_SPEECH_MODEL`, else where Debian installs it.
    pub fn find() -> Result<Model, RecognizerError> {
        let dir = std::env::var_os("GROVE_SPEECH_MODEL")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from(DEBIAN_MODEL_DIR));
        Model::in_dir(&dir)
    }

    /// The pronouncing dictionary's text.
    pub fn dictionary_text(&self) -> Result<String, RecognizerError> {
        std::fs::read_to_string(&self.dict).map_err(|_| RecognizerError::NoModel {
            path: self.dict.display().to_string(),
        })
    }

    /// The words of the pronouncing dictionary (alternative pronunciations `word(2)` folded
    /// into `word`).
    pub fn words(&self) -> Result<HashSet<String>, RecognizerError> {
        let text = std::fs::read_to_string(&self.dict).map_err(|_| RecognizerError::NoModel {
            path: self.dict.display().to_string(),
        })?;
        Ok(text
            .lines()
            .filter_map(|l| l.split_whitespace().next())
            .map(|w| w.split('(').next().unwrap_or(w).to_string())
            .collect())
    }
}

/// Which pronunciations a recognizer knows for the grammar's words.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pronunciations {
    /// The model's dictionary (CMUdict) alone.
    Cmudict,
    /// CMUdict's and, added, espeak-ng's British and American ones.
    WithAccents,
    /// Those, and espeak-ng's long central `ɜː` (`burger`) also read as a schwa
    /// ([`super::ipa_readings`]): for hearing, not for the rival check, whose right `burger`
    /// sentences then fitted their `blue cup` rivals nearly as well (README, "Speech").
    WithSchwa,
}

/// What the recognizer heard in one utterance.
#[derive(Clone, Debug, PartialEq)]
pub struct Hypothesis {
    /// The words, lower case, separated by single spaces; empty when nothing was heard.
    pub text: String,
    /// The posterior probability of the whole hypothesis, 0..1 (from the word lattice).
    pub confidence: f64,
    /// The path score of the hypothesis (log, base 1.0001; higher is better).
    pub score: i32,
    /// How many 10 ms frames were decoded.
    pub frames: i32,
    /// The words of the best path with their frames and scores, silences and fillers
    /// included (`<s>`, `<sil>`, `</s>`, `(NULL)`).
    pub segments: Vec<Segment>,
    /// How much better the words fit the sound than their best-fitting rival (the same
    /// sentence with one verb or conjunction swapped; log, base 1.0001, of the acoustic
    /// likelihood; negative when the rival fits better), when a
    /// [`Listener`](super::Listener) checked them against their rivals.
    pub rival_lead: Option<i32>,
    /// Whether the sound stops while the person is still speaking
    /// ([`Audio::ends_in_speech`]), when a [`Listener`](super::Listener) looked.
    pub cut_off: bool,
}

/// One word of a hypothesis, where it lies and how well it fits.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// The word, lower case, as the dictionary spells it (`cup`, `<sil>`).
    pub word: String,
    /// Its first frame (10 ms each, from the start of the padded utterance).
    pub start: i32,
    /// Its last frame.
    pub end: i32,
    /// Its acoustic score (log, base 1.0001; higher is better).
    pub ascr: i32,
    /// Its posterior probability (log, base 1.0001), from the lattice.
    pub posterior: i32,
}

/// PocketSphinx with one grammar.
pub struct Recognizer {
    decoder: Decoder,
    rate: u32,
    primed: std::cell::Cell<bool>,
}

impl Recognizer {
    /// A recognizer for `grammar` with `model`. Every word of the grammar must be in the
    /// model's dictionary (see [`super::Vocabulary::retain_pronounceable`]).
    pub fn new(model: &Model, grammar: &SpokenGrammar) -> Result<Recognizer, RecognizerError> {
        Recognizer::at_rate(model, grammar, MODEL_RATE)
    }

    /// A recognizer that takes audio at `rate` Hz as it is (22050 Hz is espeak-ng's rate),
    /// its analysis window widened to match (`-nfft 1024` above 16 kHz), with the British and
    /// American pronunciations added to the dictionary's.
    pub fn at_rate(
        model: &Model,
        grammar: &SpokenGrammar,
        rate: u32,
    ) -> Result<Recognizer, RecognizerError> {
        Recognizer::configured(model, grammar, rate, Pronunciations::WithAccents, &[])
    }

    /// A recognizer for `grammar` at `rate` Hz with the chosen `pronunciations` and further
    /// PocketSphinx settings (`tuning`, e.g. `["-wip", "0.005"]`).
    pub fn configured(
        model: &Model,
        grammar: &SpokenGrammar,
        rate: u32,
        pronunciations: Pronunciations,
        tuning: &[&str],
    ) -> Result<Recognizer, RecognizerError> {
        let cmudict = model.dictionary_text()?;
        let words: std::collections::BTreeSet<String> = grammar.words().into_iter().collect();
        let entries = super::pronounce::dictionary_entries(&cmudict, &words);
        if let Some(missing) = words.iter().find(|w| !entries.contains_key(*w)) {
            return Err(RecognizerError::Decoder(format!(
                "the grammar's word `{missing}` is not in the dictionary {}",
                model.dict.display()
            )));
        }
        let dictionary = match pronunciations {
            Pronunciations::Cmudict => super::pronounce::dictionary_text(&entries),
            Pronunciations::WithAccents => {
                super::pronounce::grammar_dictionary(&cmudict, &words, false)
            }
            Pronunciations::WithSchwa => {
                super::pronounce::grammar_dictionary(&cmudict, &words, true)
            }
        };
        let file = temp_file("gram");
        let dict_file = temp_file("dict");
        let written = std::fs::write(&file, grammar.to_jsgf())
            .map_err(|source| (file.clone(), source))
            .and_then(|()| {
                std::fs::write(&dict_file, dictionary).map_err(|source| (dict_file.clone(), source))
            });
        let result = match written {
            Ok(()) => {
                let jsgf = file.display().to_string();
                let dict = dict_file.display().to_string();
                let mut search = vec!["-jsgf", jsgf.as_str()];
                search.extend_from_slice(tuning);
                Recognizer::with_search(model, &dict, &search, rate)
            }
            Err((path, source)) => Err(RecognizerError::Grammar {
                path: path.display().to_string(),
                source,
            }),
        };
        let _ = std::fs::remove_file(&file);
        let _ = std::fs::remove_file(&dict_file);
        result
    }

    fn with_search(
        model: &Model,
        dict: &str,
        search: &[&str],
        rate: u32,
    ) -> Result<Recognizer, RecognizerError> {
        let hmm = model.hmm.display().to_string();
        for arg in [hmm.as_str(), dict].iter().chain(search) {
            if arg.contains('\0') {
                return Err(RecognizerError::Decoder(format!(
                    "the path {arg:?} holds a NUL byte"
                )));
            }
        }
        let samprate = rate.to_string();
        let nfft = if rate > MODEL_RATE { "1024" } else { "512" };
        let mut args = vec![
            "-hmm",
            &hmm,
            "-dict",
            dict,
            "-samprate",
            &samprate,
            "-nfft",
            nfft,
            "-logfn",
            "/dev/null",
            "-bestpath",
            "yes",
        ];
        args.extend_from_slice(search);
        let decoder = Decoder::new(&args).map_err(|why| {
            RecognizerError::Decoder(format!("{why} (model {})", model.hmm.display()))
        })?;
        Ok(Recognizer {
            decoder,
            rate,
            primed: std::cell::Cell::new(false),
        })
    }

    /// Decodes one utterance of `audio` (resampled to the model's rate if need be).
    ///
    /// Half a second of silence is put before and after it (speech that starts at the first
    /// sample, as espeak-ng's does, otherwise loses its first sound), and a dither of a few
    /// least significant bits (seeded, so decoding is repeatable) is added: digital silence
    /// has no spectrum to take the logarithm of.
    pub fn decode(&self, audio: &Audio) -> Result<Hypothesis, RecognizerError> {
        let samples = self.padded(audio);
        // The decoder's running cepstral mean starts from the model's guess, which fits
        // espeak-ng's (and many a microphone's) sound badly: a fresh decoder hears its first
        // utterance once to set it, then decodes it for real.
        if !self.primed.replace(true) {
            self.decode_samples(&samples)?;
        }
        self.decode_samples(&samples)
    }

    /// Decodes one utterance of `audio` as [`Recognizer::decode`] does, but held to the JSGF
    /// grammar `jsgf` (kept as the search `name`, which later utterances are decoded with too):
    /// a grammar of a few sentences scores how well each fits the sound.
    pub fn decode_with(
        &self,
        name: &str,
        jsgf: &str,
        audio: &Audio,
    ) -> Result<Hypothesis, RecognizerError> {
        self.decoder
            .use_jsgf(name, jsgf)
            .map_err(RecognizerError::Decoder)?;
        self.decode(audio)
    }

    /// `audio` at the recognizer's rate as 16-bit samples, with half a second of silence
    /// before and after and a seeded dither.
    fn padded(&self, audio: &Audio) -> Vec<i16> {
        let speech = audio.resampled(self.rate).to_i16();
        let pad = self.rate as usize / 2;
        let mut state: u32 = 0x2545_F491;
        std::iter::repeat_n(0, pad)
            .chain(speech)
            .chain(std::iter::repeat_n(0, pad))
            .map(|s: i16| {
                state ^= state << 13;
                state ^= state >> 17;
                state ^= state << 5;
                s.saturating_add((state % 7) as i16 - 3)
            })
            .collect()
    }

    /// Decodes one utterance of 16-bit samples at the recognizer's rate.
    pub fn decode_samples(&self, samples: &[i16]) -> Result<Hypothesis, RecognizerError> {
        self.decoder
            .decode(samples)
            .map_err(|what| RecognizerError::Decoder(format!("it could not {what}")))?;
        let (text, score) = self
            .decoder
            .hyp()
            .map(|(hyp, score)| {
                let words: Vec<String> = hyp
                    .split_whitespace()
                    .map(str::to_ascii_lowercase)
                    .collect();
                (words.join(" "), score)
            })
            .unwrap_or_default();
        // The posterior is a log in base 1.0001 (PocketSphinx's default log base).
        let log = f64::from(self.decoder.prob());
        let confidence = if text.is_empty() {
            0.0
        } else {
            (log * 1.0001f64.ln()).exp().clamp(0.0, 1.0)
        };
        let segments = if text.is_empty() {
            Vec::new()
        } else {
            self.decoder
                .segments()
                .into_iter()
                .map(|seg| Segment {
                    word: seg.word.to_ascii_lowercase(),
                    start: seg.start,
                    end: seg.end,
                    ascr: seg.ascr,
                    posterior: seg.posterior,
                })
                .collect()
        };
        Ok(Hypothesis {
            text,
            confidence,
            score,
            frames: self.decoder.n_frames(),
            segments,
            rival_lead: None,
            cut_off: false,
        })
    }
}

/// A fresh file name in the temporary folder, ending in `.ext`.
fn temp_file(ext: &str) -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    std::env::temp_dir().join(format!(
        "grove-speech-{}-{}.{ext}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ))
}

//! Speech in and out, fully offline (chapters 4–6 of the dissertation: the robots spoke and
//! listened in every dialogue).
//!
//! * [`Vocabulary`] and [`SpokenGrammar`] — what may be said: the instruction grammar's
//!   sentence shapes over the known objects, verbs, places and stored task names, plus yes/no
//!   and the recipe commands, written as JSGF for the recognizer and kept to check that a
//!   heard sentence is whole;
//! * [`Audio`] — WAV files in (any rate, mono or stereo), resampled to the model's 16 kHz;
//! * [`Heard`] — a hypothesis judged: acted on, asked back ([`did_you_say`]) or not heard;
//! * with the cargo feature `speech` (Debian `libpocketsphinx-dev`, `pocketsphinx-en-us`,
//!   `espeak-ng`): [`Recognizer`] (PocketSphinx held to the grammar), [`Speaker`] (espeak-ng,
//!   a voice per robot), [`Ears`] (WAV files in turn, or the default input) and
//!   [`SpeechPerson`], the [`Person`](crate::Person) face that speaks and listens.

mod audio;
mod grammar;
mod heard;
mod pronounce;
mod vocabulary;

#[cfg(feature = "speech")]
mod listen;
#[cfg(feature = "speech")]
mod person;
#[cfg(feature = "speech")]
mod recognizer;
#[cfg(feature = "speech")]
mod rivals;
#[cfg(feature = "speech")]
mod sphinx;
#[cfg(feature = "speech")]
mod voice;

pub use audio::{load_for_model, to_wav, Audio, AudioError, CUT_OFF_SHARE, MODEL_RATE};
pub use grammar::{sentences_jsgf, Listening, SpokenGrammar};
pub use heard::{did_you_say, Doubt, Heard, DEFAULT_THRESHOLD};
pub use vocabulary::{spoken_name, Vocabulary};

#[cfg(feature = "speech")]
pub use listen::{Ears, EarsError, Listener, SECOND_WIP};
#[cfg(feature = "speech")]
pub use person::SpeechPerson;
pub use pronounce::{dictionary_entries, dictionary_text, ipa_readings, ipa_to_phones};
#[cfg(feature = "speech")]
pub use recognizer::{
    Hypothesis, Model, Pronunciations, Recognizer, RecognizerError, Segment, DEBIAN_MODEL_DIR,
};
#[cfg(feature = "speech")]
pub use rivals::{vowel_class, RivalCheck, RivalScore, DEFAULT_RIVAL_MARGIN};
#[cfg(feature = "speech")]
pub use voice::{
    installed_voices, render, Mouth, Speaker, VoiceError, Voices, DEFAULT_PITCH, DEFAULT_SPEED,
    DEFAULT_VOICES,
};

//! Speech on the command line: `grove parse --audio`, `grove answer --audio`, `grove teach
//! --speech` and the speech person of a run (feature `speech`).
//!
//! Built without the feature, every speech flag stops with one line saying how to build with
//! speech ([`not_built`]).

#[cfg(feature = "speech")]
use anyhow::Context;
use std::path::{Path, PathBuf};

/// The Debian packages speech needs, as one install line.
#[cfg_attr(feature = "speech", allow(dead_code))]
pub const APT_LINE: &str =
    "apt-get install -y espeak-ng libespeak-ng-dev libpocketsphinx-dev pocketsphinx-en-us";

/// The error of a speech flag in a build without speech.
#[cfg_attr(feature = "speech", allow(dead_code))]
pub fn not_built(flag: &str) -> anyhow::Error {
    anyhow::anyhow!(
        "{flag} needs speech, and this grove was built without it: install the speech packages \
         (`{APT_LINE}`) and build with `cargo build --release --features speech`"
    )
}

/// The speech flags shared by `grove teach` and `grove run`'s speech person.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct SpeechArgs {
    /// Hear the person from this WAV file instead of the default input (repeat it: one
    /// utterance a file, used in order), so a dialogue can be replayed.
    #[arg(long = "audio", value_name = "FILE")]
    pub audio: Vec<PathBuf>,
    /// The robots' voices: VOICE for all, or AGENT=VOICE (repeatable), from `espeak-ng
    /// --voices=en` [default: a different English voice per robot].
    #[arg(long = "voice", value_name = "VOICE")]
    pub voice: Vec<String>,
    /// Write the robots' spoken lines as numbered WAV files into DIR instead of playing them.
    #[arg(long = "speak-to", value_name = "DIR")]
    pub speak_to: Option<PathBuf>,
}

impl SpeechArgs {
    /// Whether any speech flag was given (so a build without speech can refuse it).
    pub fn any(&self) -> bool {
        !self.audio.is_empty() || !self.voice.is_empty() || self.speak_to.is_some()
    }
}

/// The words of the spoken instruction in `file`, when they were heard for sure; with
/// `library`, its task names, objects and taught verbs can be said too.
#[cfg(feature = "speech")]
pub fn hear_instruction(
    file: &Path,
    library: Option<&grove_dialogue::Library>,
) -> anyhow::Result<String> {
    use grove_dialogue::speech::{Listening, Vocabulary};
    let vocabulary = match library {
        Some(l) => Vocabulary::with_known(l, l.taught_verbs()),
        None => Vocabulary::default(),
    };
    hear_sure(file, &vocabulary, Listening::Instruction)
}

/// The words of the spoken instruction in `file` (needs the `speech` feature).
#[cfg(not(feature = "speech"))]
pub fn hear_instruction(
    _file: &Path,
    _library: Option<&grove_dialogue::Library>,
) -> anyhow::Result<String> {
    Err(not_built("--audio"))
}

/// The yes or no spoken in `file`, when it was heard for sure.
#[cfg(feature = "speech")]
pub fn hear_answer(file: &Path) -> anyhow::Result<grove_dialogue::Answer> {
    use grove_dialogue::speech::{Listening, Vocabulary};
    let text = hear_sure(file, &Vocabulary::default(), Listening::YesNo)?;
    grove_dialogue::Answer::from_word(&text)
        .ok_or_else(|| anyhow::anyhow!("{}: heard `{text}`, not yes or no", file.display()))
}

/// The yes or no spoken in `file` (needs the `speech` feature).
#[cfg(not(feature = "speech"))]
pub fn hear_answer(_file: &Path) -> anyhow::Result<grove_dialogue::Answer> {
    Err(not_built("--audio"))
}

/// Decodes `file` with the grammar for `listening` and returns the words only when sure.
#[cfg(feature = "speech")]
fn hear_sure(
    file: &Path,
    vocabulary: &grove_dialogue::speech::Vocabulary,
    listening: grove_dialogue::speech::Listening,
) -> anyhow::Result<String> {
    use grove_dialogue::speech::{Audio, Heard, Listener, Model, DEFAULT_THRESHOLD};
    let audio = Audio::load(file)?;
    let model = Model::find()?;
    let listener = Listener::new(&model, vocabulary, listening, DEFAULT_THRESHOLD)
        .context("cannot start the speech recognizer")?;
    match listener.hear(&audio)? {
        Heard::Sure(text) => Ok(text),
        unsure => Err(anyhow::anyhow!(
            "{}: unsure what was said: {}",
            file.display(),
            unsure.why_unsure().unwrap_or_default()
        )),
    }
}

/// The speaker of the robots' lines for these flags: into `--speak-to DIR`, else played.
#[cfg(feature = "speech")]
pub fn speaker(args: &SpeechArgs) -> anyhow::Result<grove_dialogue::speech::Speaker> {
    use grove_dialogue::speech::{installed_voices, Mouth, Speaker, Voices};
    let installed = if args.voice.is_empty() {
        Vec::new()
    } else {
        installed_voices()?
    };
    let voices = Voices::from_choices(&args.voice, &installed)?;
    Ok(match &args.speak_to {
        Some(dir) => Speaker::to_files(voices, dir)?,
        None => Speaker::new(voices, Mouth::Play),
    })
}

/// Where the person's utterances come from for these flags: the `--audio` files, else the
/// default input.
#[cfg(feature = "speech")]
pub fn ears(args: &SpeechArgs) -> grove_dialogue::speech::Ears {
    use grove_dialogue::speech::Ears;
    if args.audio.is_empty() {
        Ears::Microphone
    } else {
        Ears::files(args.audio.clone())
    }
}

/// Who answers the robots in a run (`--human`): a face of the person, or `speech`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Human {
    /// `scripted` (the answers file) or `terminal`.
    Face(grove_dialogue::person::Face),
    /// `speech`: espeak-ng says the robots' lines, PocketSphinx hears yes or no (from the
    /// default input or `--audio` files in turn).
    Speech,
}

impl Human {
    /// The face, when it is not speech.
    pub fn face(self) -> Option<grove_dialogue::person::Face> {
        match self {
            Human::Face(f) => Some(f),
            Human::Speech => None,
        }
    }
}

/// Reads `--human`: `scripted`, `terminal` or `speech`.
pub fn human(s: &str) -> Result<Human, String> {
    if s == "speech" {
        return Ok(Human::Speech);
    }
    s.parse()
        .map(Human::Face)
        .map_err(|_| format!("`{s}` is not a person's face; expected scripted, terminal or speech"))
}

/// The person of a run's `--human` (`None`: scripted) with its `--answers` file and speech
/// flags; with `json`, the terminal and speech faces print the robots' lines on standard
/// error (standard output is JSON lines alone).
pub fn run_person(
    human: Option<Human>,
    answers: Option<&Path>,
    json: bool,
    speech: &SpeechArgs,
) -> anyhow::Result<std::sync::Arc<dyn grove_dialogue::Person>> {
    use grove_dialogue::person::{Face, TerminalPerson};
    if speech.any() && human != Some(Human::Speech) {
        anyhow::bail!(
            "--audio, --voice and --speak-to are for the speaking person: add --human speech"
        );
    }
    Ok(match (human, json, answers) {
        (Some(Human::Speech), _, Some(_)) => {
            anyhow::bail!("--answers is for the scripted person, not --human speech")
        }
        (Some(Human::Speech), _, None) => speech_person(speech, !json)?,
        (Some(Human::Face(Face::Terminal)), true, None) => {
            std::sync::Arc::new(TerminalPerson::new(
                std::io::BufReader::new(std::io::stdin()),
                std::io::stderr(),
                "the terminal",
            ))
        }
        (human, _, answers) => human
            .and_then(Human::face)
            .unwrap_or_default()
            .person(answers)?,
    })
}

/// The person of `--human speech`: the robots' lines spoken (and, with `print`, printed as
/// `robot1: …` on standard output), yes/no heard.
#[cfg(feature = "speech")]
pub fn speech_person(
    args: &SpeechArgs,
    print: bool,
) -> anyhow::Result<std::sync::Arc<dyn grove_dialogue::Person>> {
    use grove_dialogue::speech::{Model, SpeechPerson};
    let model = Model::find()?;
    Ok(std::sync::Arc::new(SpeechPerson::new(
        speaker(args)?,
        ears(args),
        model,
        print,
    )))
}

/// The person of `--human speech` (needs the `speech` feature).
#[cfg(not(feature = "speech"))]
pub fn speech_person(
    _args: &SpeechArgs,
    _print: bool,
) -> anyhow::Result<std::sync::Arc<dyn grove_dialogue::Person>> {
    Err(not_built("--human speech"))
}

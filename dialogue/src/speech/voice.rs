//! Speech out: the robots' lines spoken by the `espeak-ng` program (Debian `espeak-ng`), one
//! voice per robot so people can tell them apart.
//!
//! The program, not the library: libespeak-ng keeps one global voice and output per process
//! (not thread-safe), while several robots speak from their own tasks with their own voices;
//! one short process a line needs no `unsafe`, and the same program renders the WAV files the
//! round-trip tests feed to the recognizer.

use super::Audio;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use thiserror::Error;

/// The voices robots get in turn when none is chosen for them: clearly different English
/// accents.
pub const DEFAULT_VOICES: &[&str] = &["en-us", "en-gb", "en-gb-scotland", "en-029", "en-gb-x-rp"];

/// espeak-ng's default speed, in words a minute.
pub const DEFAULT_SPEED: u32 = 175;

/// Why a line could not be spoken.
#[derive(Debug, Error)]
pub enum VoiceError {
    /// The program is not installed.
    #[error("cannot run espeak-ng ({source}); install it with `apt-get install espeak-ng`")]
    Missing {
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The program ran and failed.
    #[error("espeak-ng could not speak with voice `{voice}`: {message}")]
    Failed {
        /// The voice asked for.
        voice: String,
        /// What espeak-ng said.
        message: String,
    },
    /// A spoken line could not be written to a file.
    #[error("cannot write the spoken line to {path}: {source}")]
    Write {
        /// The file.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A `--voice` choice is malformed or names no voice espeak-ng has.
    #[error("{0}")]
    BadChoice(String),
    /// The audio espeak-ng wrote could not be read.
    #[error(transparent)]
    Audio(#[from] super::AudioError),
}

/// espeak-ng's default pitch (0..99).
pub const DEFAULT_PITCH: u32 = 50;

/// Renders `text` with `voice` at `speed` words a minute and `pitch` (0..99) as audio
/// (espeak-ng writes 22050 Hz).
pub fn render(text: &str, voice: &str, speed: u32, pitch: u32) -> Result<Audio, VoiceError> {
    let out = espeak(voice, speed)
        .arg("-p")
        .arg(pitch.min(99).to_string())
        .arg("--stdout")
        .arg("--")
        .arg(text)
        .stdin(Stdio::null())
        .output()
        .map_err(|source| VoiceError::Missing { source })?;
    if !out.status.success() {
        return Err(failed(voice, &out.stderr));
    }
    Ok(Audio::from_wav(&out.stdout, "espeak-ng's output")?)
}

fn espeak(voice: &str, speed: u32) -> Command {
    let mut c = Command::new("espeak-ng");
    c.arg("-v").arg(voice).arg("-s").arg(speed.to_string());
    c
}

fn failed(voice: &str, stderr: &[u8]) -> VoiceError {
    let text = String::from_utf8_lossy(stderr);
    VoiceError::Failed {
        voice: voice.to_string(),
        message: text
            .lines()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("it exited with an error")
            .trim()
            .to_string(),
    }
}

/// The voices espeak-ng has, by language name (`en-us`) and voice file name (`gmw/en-US`).
pub fn installed_voices() -> Result<Vec<String>, VoiceError> {
    let out = Command::new("espeak-ng")
        .arg("--voices")
        .stdin(Stdio::null())
        .output()
        .map_err(|source| VoiceError::Missing { source })?;
    let text = String::from_utf8_lossy(&out.stdout);
    Ok(text
        .lines()
        .skip(1)
        .flat_map(|l| {
            let cols: Vec<&str> = l.split_whitespace().collect();
            [cols.get(1), cols.get(4)]
                .into_iter()
                .flatten()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
        })
        .collect())
}

/// Who speaks with which voice: chosen ones (`--voice robot1=en-gb`, or `--voice en-gb` for
/// all), the others [`DEFAULT_VOICES`] in turn as they first speak.
#[derive(Debug)]
pub struct Voices {
    all: Option<String>,
    chosen: BTreeMap<String, String>,
    given: Mutex<BTreeMap<String, String>>,
    speed: u32,
}

impl Default for Voices {
    fn default() -> Voices {
        Voices {
            all: None,
            chosen: BTreeMap::new(),
            given: Mutex::new(BTreeMap::new()),
            speed: DEFAULT_SPEED,
        }
    }
}

impl Voices {
    /// Reads `--voice` choices: `VOICE` (everyone) or `AGENT=VOICE`; each voice must be one of
    /// `installed` (skipped when `installed` is empty).
    pub fn from_choices(choices: &[String], installed: &[String]) -> Result<Voices, VoiceError> {
        let mut v = Voices::default();
        for choice in choices {
            let (agent, voice) = match choice.split_once('=') {
                Some((a, v)) => (Some(a.trim()), v.trim()),
                None => (None, choice.trim()),
            };
            if voice.is_empty() || agent.is_some_and(str::is_empty) {
                return Err(VoiceError::BadChoice(format!(
                    "--voice `{choice}`: write VOICE or AGENT=VOICE, e.g. robot1=en-gb"
                )));
            }
            if !installed.is_empty() && !installed.iter().any(|i| i == voice) {
                return Err(VoiceError::BadChoice(format!(
                    "--voice `{choice}`: espeak-ng has no voice `{voice}` \
                     (`espeak-ng --voices=en` lists the English ones)"
                )));
            }
            match agent {
                Some(a) => {
                    v.chosen.insert(a.to_string(), voice.to_string());
                }
                None => v.all = Some(voice.to_string()),
            }
        }
        Ok(v)
    }

    /// The same voices at `speed` words a minute.
    pub fn with_speed(mut self, speed: u32) -> Voices {
        self.speed = speed.clamp(80, 450);
        self
    }

    /// The voice of `agent`.
    pub fn voice_of(&self, agent: &str) -> String {
        if let Some(v) = self.chosen.get(agent).or(self.all.as_ref()) {
            return v.clone();
        }
        let mut given = self.given.lock().unwrap_or_else(|e| e.into_inner());
        let n = given.len();
        given
            .entry(agent.to_string())
            .or_insert_with(|| DEFAULT_VOICES[n % DEFAULT_VOICES.len()].to_string())
            .clone()
    }

    /// The speed, in words a minute.
    pub fn speed(&self) -> u32 {
        self.speed
    }
}

/// Where spoken lines go.
#[derive(Debug)]
pub enum Mouth {
    /// To the default audio output (espeak-ng plays them).
    Play,
    /// Into numbered WAV files in a folder (`0001-robot1.wav`, …), to replay or test.
    Files {
        /// The folder.
        dir: PathBuf,
        /// How many lines were written.
        count: Mutex<usize>,
    },
}

/// Speaks lines with per-agent voices.
#[derive(Debug)]
pub struct Speaker {
    voices: Voices,
    mouth: Mouth,
}

impl Speaker {
    /// A speaker with `voices`, speaking to `mouth`.
    pub fn new(voices: Voices, mouth: Mouth) -> Speaker {
        Speaker { voices, mouth }
    }

    /// A speaker writing WAV files into `dir` (made if missing).
    pub fn to_files(voices: Voices, dir: &Path) -> Result<Speaker, VoiceError> {
        std::fs::create_dir_all(dir).map_err(|source| VoiceError::Write {
            path: dir.display().to_string(),
            source,
        })?;
        Ok(Speaker::new(
            voices,
            Mouth::Files {
                dir: dir.to_path_buf(),
                count: Mutex::new(0),
            },
        ))
    }

    /// The voices.
    pub fn voices(&self) -> &Voices {
        &self.voices
    }

    /// `agent` says `text`; returns when it has been said (or written).
    pub fn say(&self, agent: &str, text: &str) -> Result<(), VoiceError> {
        let voice = self.voices.voice_of(agent);
        match &self.mouth {
            Mouth::Play => {
                // With no sound card espeak-ng complains on standard error and still exits 0:
                // that complaint is not shown (the line is printed anyway).
                let out = espeak(&voice, self.voices.speed())
                    .arg("--")
                    .arg(text)
                    .stdin(Stdio::null())
                    .stdout(Stdio::null())
                    .output()
                    .map_err(|source| VoiceError::Missing { source })?;
                if out.status.success() {
                    Ok(())
                } else {
                    Err(failed(&voice, &out.stderr))
                }
            }
            Mouth::Files { dir, count } => {
                let audio = render(text, &voice, self.voices.speed(), DEFAULT_PITCH)?;
                let mut n = count.lock().unwrap_or_else(|e| e.into_inner());
                *n += 1;
                let safe: String = agent
                    .chars()
                    .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                    .collect();
                let path = dir.join(format!("{:04}-{safe}.wav", *n));
                std::fs::write(&path, super::audio::to_wav(&audio)).map_err(|source| {
                    VoiceError::Write {
                        path: path.display().to_string(),
                        source,
                    }
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn voices_by_agent_then_in_turn() {
        let v = Voices::from_choices(&["robot2=en-gb-scotland".into()], &[]).unwrap();
        assert_eq!(v.voice_of("robot2"), "en-gb-scotland");
        assert_eq!(v.voice_of("robot1"), "en-us");
        assert_eq!(v.voice_of("robot3"), "en-gb");
        assert_eq!(v.voice_of("robot1"), "en-us", "a robot keeps its voice");
        let all = Voices::from_choices(&["en-gb".into()], &[]).unwrap();
        assert_eq!(all.voice_of("anyone"), "en-gb");
    }

    #[test]
    fn bad_choices_are_refused() {
        let installed = vec!["en-us".to_string()];
        let e = Voices::from_choices(&["robot1=klingon".into()], &installed).unwrap_err();
        assert!(e.to_string().contains("no voice `klingon`"), "{e}");
        let e = Voices::from_choices(&["=en-us".into()], &installed).unwrap_err();
        assert!(e.to_string().contains("AGENT=VOICE"), "{e}");
    }
}

//! Audio for the recognizer: WAV files read (any sample rate, mono or stereo, 8/16/24/32-bit
//! integer or 32-bit float PCM), mixed down to mono and resampled to the 16 kHz the English
//! acoustic model was trained on.

use std::path::Path;
use thiserror::Error;

/// The sample rate the recognizer's acoustic model expects.
pub const MODEL_RATE: u32 = 16_000;

/// Why a WAV file could not be read.
#[derive(Debug, Error)]
pub enum AudioError {
    /// The file could not be read.
    #[error("cannot read the audio file {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The bytes are not a WAV file this reader takes.
    #[error("{origin} is not a WAV file grove can read: {problem}")]
    Format {
        /// The file (or `the audio`).
        origin: String,
        /// What is wrong.
        problem: String,
    },
}

/// How loud, as a share of the way from its quietest 30 ms to its loudest, the end of a
/// sound may be and still count as the end of speech ([`Audio::ends_in_speech`]). Measured on
/// espeak-ng's sentences cut at 50–95 % of their length (README, "Speech"): cut in a word,
/// their last 30 ms lay at 9–40 % of the loudest; uncut, at the noise (under 2 %).
pub const CUT_OFF_SHARE: f32 = 0.08;

/// Mono audio: samples in -1..1 at `rate` Hz.
#[derive(Clone, Debug, PartialEq)]
pub struct Audio {
    /// Samples per second.
    pub rate: u32,
    /// The samples, -1..1.
    pub samples: Vec<f32>,
}

impl Audio {
    /// Reads the WAV file at `path`.
    pub fn load(path: &Path) -> Result<Audio, AudioError> {
        let bytes = std::fs::read(path).map_err(|source| AudioError::Read {
            path: path.display().to_string(),
            source,
        })?;
        Audio::from_wav(&bytes, &path.display().to_string())
    }

    /// Reads WAV bytes; `origin` names them in errors.
    pub fn from_wav(bytes: &[u8], origin: &str) -> Result<Audio, AudioError> {
        let bad = |problem: &str| AudioError::Format {
            origin: origin.to_string(),
            problem: problem.to_string(),
        };
        if bytes.len() < 12 || &bytes[0..4] != b"RIFF" || &bytes[8..12] != b"WAVE" {
            return Err(bad("no RIFF/WAVE header"));
        }
        let mut format: Option<(u16, u16, u32, u16)> = None;
        let mut at = 12;
        while at + 8 <= bytes.len() {
            let id = &bytes[at..at + 4];
            let declared =
                u32::from_le_bytes([bytes[at + 4], bytes[at + 5], bytes[at + 6], bytes[at + 7]])
                    as usize;
            let body_start = at + 8;
            // A streamed WAV (espeak-ng --stdout) declares an unknown length: take what is there.
            let body_end = body_start.saturating_add(declared).min(bytes.len());
            let body = &bytes[body_start..body_end];
            if id == b"fmt " {
                if body.len() < 16 {
                    return Err(bad("its fmt chunk is too short"));
                }
                let u16_at = |i: usize| u16::from_le_bytes([body[i], body[i + 1]]);
                let mut tag = u16_at(0);
                if tag == 0xFFFE && body.len() >= 26 {
                    tag = u16_at(24); // WAVE_FORMAT_EXTENSIBLE: the sub-format's first two bytes
                }
                let rate = u32::from_le_bytes([body[4], body[5], body[6], body[7]]);
                format = Some((tag, u16_at(2), rate, u16_at(14)));
            } else if id == b"data" {
                let (tag, channels, rate, bits) =
                    format.ok_or_else(|| bad("its data come before its fmt chunk"))?;
                return decode(body, tag, channels, rate, bits).map_err(|p| bad(&p));
            }
            at = body_start
                .saturating_add(declared)
                .saturating_add(declared & 1);
        }
        Err(bad("it has no data chunk"))
    }

    /// Seconds of audio.
    pub fn seconds(&self) -> f64 {
        self.samples.len() as f64 / f64::from(self.rate.max(1))
    }

    /// Whether the sound stops while someone is still speaking: its last 30 ms are louder
    /// than its quietest 30 ms by more than [`CUT_OFF_SHARE`] of the way up to its loudest.
    /// Speech ends in quiet (espeak-ng's trails off into silence; a recording from the
    /// default input stops after a pause), so a loud end is a recording cut off in a word,
    /// and its last word may be missing whatever the recognizer made of it.
    pub fn ends_in_speech(&self) -> bool {
        let frame = (self.rate as usize * 30 / 1000).max(1);
        let rms = |c: &[f32]| (c.iter().map(|x| x * x).sum::<f32>() / c.len() as f32).sqrt();
        let frames: Vec<f32> = self.samples.rchunks_exact(frame).map(rms).collect();
        let (Some(&last), true) = (frames.first(), frames.len() >= 3) else {
            return false;
        };
        let loudest = frames.iter().copied().fold(0.0, f32::max);
        let quietest = frames.iter().copied().fold(f32::INFINITY, f32::min);
        loudest > 2.0 * quietest && last > quietest + CUT_OFF_SHARE * (loudest - quietest)
    }

    /// The audio at `rate` Hz: low-pass filtered (windowed sinc) and interpolated.
    pub fn resampled(&self, rate: u32) -> Audio {
        if rate == self.rate || self.samples.is_empty() || self.rate == 0 || rate == 0 {
            return self.clone();
        }
        let ratio = f64::from(rate) / f64::from(self.rate);
        // Cut off below the lower Nyquist frequency, relative to the input's sample rate.
        let cutoff = 0.95 * ratio.min(1.0) * 0.5;
        const HALF: i64 = 16;
        let out_len = (self.samples.len() as f64 * ratio).floor() as usize;
        let input = &self.samples;
        let samples = (0..out_len)
            .map(|i| {
                let t = i as f64 / ratio;
                let centre = t.floor() as i64;
                let mut acc = 0.0;
                let mut weight = 0.0;
                for k in (centre - HALF + 1)..=(centre + HALF) {
                    let Some(&x) = usize::try_from(k).ok().and_then(|k| input.get(k)) else {
                        continue;
                    };
                    let d = t - k as f64;
                    let sinc = if d.abs() < 1e-9 {
                        2.0 * cutoff
                    } else {
                        (2.0 * std::f64::consts::PI * cutoff * d).sin() / (std::f64::consts::PI * d)
                    };
                    let window = 0.5
                        + 0.5
                            * (std::f64::consts::PI * d / HALF as f64)
                                .cos()
                                .clamp(-1.0, 1.0);
                    let w = sinc * window;
                    acc += f64::from(x) * w;
                    weight += w;
                }
                if weight.abs() > 1e-9 {
                    (acc / weight) as f32
                } else {
                    0.0
                }
            })
            .collect();
        Audio { rate, samples }
    }

    /// The samples as 16-bit integers (what the recognizer takes).
    pub fn to_i16(&self) -> Vec<i16> {
        self.samples
            .iter()
            .map(|s| (s.clamp(-1.0, 1.0) * 32767.0).round() as i16)
            .collect()
    }
}

/// Decodes interleaved PCM to mono samples.
fn decode(body: &[u8], tag: u16, channels: u16, rate: u32, bits: u16) -> Result<Audio, String> {
    if channels == 0 {
        return Err("it has no channels".into());
    }
    if rate == 0 {
        return Err("its sample rate is 0".into());
    }
    let width = usize::from(bits).div_ceil(8);
    let sample: fn(&[u8]) -> f32 = match (tag, bits) {
        (1, 8) => |b| (f32::from(b[0]) - 128.0) / 128.0,
        (1, 16) => |b| f32::from(i16::from_le_bytes([b[0], b[1]])) / 32768.0,
        (1, 24) => |b| (i32::from_le_bytes([0, b[0], b[1], b[2]]) >> 8) as f32 / 8_388_608.0,
        (1, 32) => |b| i32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32 / 2_147_483_648.0,
        (3, 32) => |b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
        (1, other) | (3, other) => return Err(format!("{other}-bit samples are not supported")),
        (other, _) => {
            return Err(format!(
                "format {other} is not PCM (only integer and float PCM are read)"
            ))
        }
    };
    let frame = width * usize::from(channels);
    let samples = body
        .chunks_exact(frame)
        .map(|f| {
            let sum: f32 = f.chunks_exact(width).map(sample).sum();
            sum / f32::from(channels)
        })
        .collect();
    Ok(Audio { rate, samples })
}

/// 16-bit mono WAV bytes of `audio` (for recordings and tests).
pub fn to_wav(audio: &Audio) -> Vec<u8> {
    let data: Vec<u8> = audio
        .to_i16()
        .iter()
        .flat_map(|s| s.to_le_bytes())
        .collect();
    let mut out = Vec::with_capacity(44 + data.len());
    out.extend_from_slice(b"RIFF");
    out.extend_from_slice(&(36 + data.len() as u32).to_le_bytes());
    out.extend_from_slice(b"WAVEfmt ");
    out.extend_from_slice(&16u32.to_le_bytes());
    out.extend_from_slice(&1u16.to_le_bytes());
    out.extend_from_slice(&1u16.to_le_bytes());
    out.extend_from_slice(&audio.rate.to_le_bytes());
    out.extend_from_slice(&(audio.rate * 2).to_le_bytes());
    out.extend_from_slice(&2u16.to_le_bytes());
    out.extend_from_slice(&16u16.to_le_bytes());
    out.extend_from_slice(b"data");
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend_from_slice(&data);
    out
}

/// The model-rate 16-bit samples of the WAV file at `path`.
pub fn load_for_model(path: &Path) -> Result<Vec<i16>, AudioError> {
    Ok(Audio::load(path)?.resampled(MODEL_RATE).to_i16())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tone(rate: u32, hz: f64, seconds: f64) -> Audio {
        let n = (f64::from(rate) * seconds) as usize;
        Audio {
            rate,
            samples: (0..n)
                .map(|i| {
                    (0.5 * (2.0 * std::f64::consts::PI * hz * i as f64 / f64::from(rate)).sin())
                        as f32
                })
                .collect(),
        }
    }

    #[test]
    fn a_sound_cut_off_in_speech_is_told_from_one_that_trails_off() {
        // Speech-like: 0.3 s of tone, then quiet with a little noise.
        let mut speech = tone(16_000, 300.0, 0.3);
        let mut noise = 0x1234_5678u32;
        let mut quiet = |n: usize| -> Vec<f32> {
            (0..n)
                .map(|_| {
                    noise ^= noise << 13;
                    noise ^= noise >> 17;
                    noise ^= noise << 5;
                    (noise % 1000) as f32 / 200_000.0 - 0.0025
                })
                .collect()
        };
        let before = quiet(3200);
        let after = quiet(3200);
        speech.samples = before
            .iter()
            .chain(&speech.samples)
            .chain(&after)
            .copied()
            .collect();
        assert!(!speech.ends_in_speech(), "it trails off into quiet");
        let mut cut = speech.clone();
        cut.samples.truncate(3200 + 4000);
        assert!(cut.ends_in_speech(), "it stops in the tone");
        let silence = Audio {
            rate: 16_000,
            samples: vec![0.0; 16_000],
        };
        assert!(!silence.ends_in_speech(), "silence has no speech");
        let short = Audio {
            rate: 16_000,
            samples: vec![0.5; 100],
        };
        assert!(!short.ends_in_speech(), "too short to tell");
        assert!(
            !tone(16_000, 300.0, 0.5).ends_in_speech(),
            "one loudness throughout"
        );
    }

    #[test]
    fn wav_round_trip() {
        let a = tone(22_050, 440.0, 0.1);
        let b = Audio::from_wav(&to_wav(&a), "t.wav").unwrap();
        assert_eq!(b.rate, 22_050);
        assert_eq!(b.samples.len(), a.samples.len());
        assert!(a
            .samples
            .iter()
            .zip(&b.samples)
            .all(|(x, y)| (x - y).abs() < 1e-4));
    }

    #[test]
    fn stereo_is_mixed_down() {
        let mut wav = to_wav(&Audio {
            rate: 8000,
            samples: vec![0.5, -0.5, 0.25, 0.25],
        });
        // The same bytes read as two channels at 8 kHz: frames (0.5,-0.5) and (0.25,0.25).
        wav[22] = 2;
        let a = Audio::from_wav(&wav, "s.wav").unwrap();
        assert_eq!(a.samples.len(), 2);
        assert!(a.samples[0].abs() < 1e-3 && (a.samples[1] - 0.25).abs() < 1e-3);
    }

    #[test]
    fn resampling_keeps_a_tone_and_its_length() {
        let a = tone(22_050, 440.0, 0.5).resampled(MODEL_RATE);
        assert_eq!(a.rate, MODEL_RATE);
        assert_eq!(a.samples.len(), 8000);
        // Its zero crossings still count 440 Hz (2 a period).
        let crossings = a
            .samples
            .windows(2)
            .filter(|w| (w[0] < 0.0) != (w[1] < 0.0))
            .count();
        assert!((438..=442).contains(&crossings), "{crossings}");
        let peak = a.samples[100..7900]
            .iter()
            .fold(0f32, |m, s| m.max(s.abs()));
        assert!((peak - 0.5).abs() < 0.02, "{peak}");
    }

    #[test]
    fn bad_files_are_refused_with_a_reason() {
        let e = Audio::from_wav(b"hello", "x.wav").unwrap_err();
        assert_eq!(
            e.to_string(),
            "x.wav is not a WAV file grove can read: no RIFF/WAVE header"
        );
        let mut wav = to_wav(&tone(8000, 100.0, 0.01));
        wav[20] = 2; // ADPCM
        let e = Audio::from_wav(&wav, "a.wav").unwrap_err();
        assert!(e.to_string().contains("not PCM"), "{e}");
        let e = Audio::load(Path::new("/nonexistent/a.wav")).unwrap_err();
        assert!(e.to_string().contains("/nonexistent/a.wav"));
    }
}

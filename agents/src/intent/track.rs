//! Hand tracks: timed hand positions, read from JSON Lines `{"t": 0.033, "hand": [x, y, z]}`
//! (seconds; metres, table frame), one sample per line, from a file or any reader (standard
//! input included), sample by sample so a live tracker can be piped in.

use nalgebra::Vector3;
use serde::Deserialize;
use std::io::BufRead;
use thiserror::Error;

/// One hand position at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandSample {
    /// Seconds since the track began.
    pub t: f64,
    /// The hand's position, metres, table frame.
    pub hand: Vector3<f64>,
}

impl HandSample {
    /// A sample at `t` with the hand at `(x, y, z)`.
    pub fn new(t: f64, x: f64, y: f64, z: f64) -> HandSample {
        HandSample {
            t,
            hand: Vector3::new(x, y, z),
        }
    }

    /// The sample as one JSON line, the format [`TrackReader`] reads.
    pub fn to_json_line(&self) -> String {
        serde_json::json!({"t": self.t, "hand": [self.hand.x, self.hand.y, self.hand.z]})
            .to_string()
    }
}

/// A track line that cannot be used, naming where it is.
#[derive(Debug, Error)]
pub enum TrackError {
    /// The track could not be read.
    #[error("{origin}: cannot read line {line}")]
    Io {
        /// The file (or `standard input`).
        origin: String,
        /// The line that failed.
        line: usize,
        /// Why.
        source: std::io::Error,
    },
    /// A line is not a sample.
    #[error("{origin} line {line}: {message}")]
    Line {
        /// The file (or `standard input`).
        origin: String,
        /// The line, counting from 1.
        line: usize,
        /// What is wrong.
        message: String,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Line {
    t: f64,
    hand: [f64; 3],
}

/// Reads samples one line at a time; blank lines are skipped. Each sample must have finite
/// numbers and a time no earlier than the sample before it.
pub struct TrackReader<R> {
    input: R,
    origin: String,
    line: usize,
    last_t: Option<f64>,
    buffer: String,
}

impl<R: BufRead> TrackReader<R> {
    /// Reads from `input`; `origin` names it in errors (a file name, `standard input`).
    pub fn new(input: R, origin: impl Into<String>) -> TrackReader<R> {
        TrackReader {
            input,
            origin: origin.into(),
            line: 0,
            last_t: None,
            buffer: String::new(),
        }
    }

    fn error(&self, message: impl Into<String>) -> TrackError {
        TrackError::Line {
            origin: self.origin.clone(),
            line: self.line,
            message: message.into(),
        }
    }

    fn parse(&mut self) -> Result<HandSample, TrackError> {
        let text = self.buffer.trim();
        let parsed: Line = serde_json::from_str(text).map_err(|e| {
            self.error(format!(
                "not a hand sample {{\"t\": seconds, \"hand\": [x, y, z]}}: {e}"
            ))
        })?;
        if !parsed.t.is_finite() || parsed.hand.iter().any(|v| !v.is_finite()) {
            return Err(self.error("numbers must be finite"));
        }
        if let Some(last) = self.last_t {
            if parsed.t < last {
                return Err(self.error(format!("t goes back in time, from {last} to {}", parsed.t)));
            }
        }
        self.last_t = Some(parsed.t);
        let [x, y, z] = parsed.hand;
        Ok(HandSample::new(parsed.t, x, y, z))
    }
}

impl<R: BufRead> Iterator for TrackReader<R> {
    type Item = Result<HandSample, TrackError>;

    fn next(&mut self) -> Option<Self::Item> {
        loop {
            self.buffer.clear();
            self.line += 1;
            match self.input.read_line(&mut self.buffer) {
                Ok(0) => return None,
                Ok(_) if self.buffer.trim().is_empty() => continue,
                Ok(_) => return Some(self.parse()),
                Err(source) => {
                    return Some(Err(TrackError::Io {
                        origin: self.origin.clone(),
                        line: self.line,
                        source,
                    }))
                }
            }
        }
    }
}

/// Reads a whole track from `input` (`origin` names it in errors).
pub fn read_track(input: impl BufRead, origin: &str) -> Result<Vec<HandSample>, TrackError> {
    TrackReader::new(input, origin).collect()
}

/// Reads a whole track from text; errors name it `track`.
pub fn read_track_text(text: &str) -> Result<Vec<HandSample>, TrackError> {
    read_track(text.as_bytes(), "track")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<Vec<HandSample>, String> {
        read_track(text.as_bytes(), "track.jsonl").map_err(|e| e.to_string())
    }

    #[test]
    fn reads_samples_and_skips_blank_lines() {
        let track = read(
            "{\"t\": 0.0, \"hand\": [0.1, -0.3, 0.1]}\n\n{\"t\":0.033,\"hand\":[0.1,-0.29,0.1]}\n",
        );
        assert_eq!(
            track,
            Ok(vec![
                HandSample::new(0.0, 0.1, -0.3, 0.1),
                HandSample::new(0.033, 0.1, -0.29, 0.1)
            ])
        );
    }

    #[test]
    fn a_sample_survives_its_own_json_line() {
        let s = HandSample::new(1.25, -0.125, 0.5, 0.0625);
        assert_eq!(read(&s.to_json_line()), Ok(vec![s]));
    }

    #[test]
    fn errors_name_the_line() {
        let bad = "{\"t\": 0.0, \"hand\": [0, 0, 0]}\n{\"t\": 0.1, \"hand\": [0, 0]}\n";
        let e = read(bad).err().unwrap_or_default();
        assert!(
            e.starts_with("track.jsonl line 2: not a hand sample"),
            "{e}"
        );
        let back = "{\"t\": 0.2, \"hand\": [0, 0, 0]}\n{\"t\": 0.1, \"hand\": [0, 0, 0]}\n";
        assert_eq!(
            read(back),
            Err("track.jsonl line 2: t goes back in time, from 0.2 to 0.1".to_string())
        );
        let extra = "{\"t\": 0.0, \"hand\": [0, 0, 0], \"head\": 1}";
        assert!(read(extra).is_err());
        assert!(read("garbage").err().unwrap_or_default().contains("line 1"));
    }
}

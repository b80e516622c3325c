//! The disturbance file (`--disturb FILE`): what a simulated person does to the world during a
//! run, and which objects need a hand to place (chapter 5; CONTRACTS.md, "Fault recovery with a
//! person"). YAML or JSON, a list:
//!
//! ```yaml
//! - {object: pink_bar, step: 5, do: take}    # taken at the start of step 5 of the first attempt
//! - {object: blue_leg, step: 2, do: take}
//! - {object: purple_top, do: out_of_reach}   # before the start: beyond every robot's reach
//! - {object: yellow_bar, do: needs_help}     # its placement needs the person to align it
//! ```
//!
//! Read with the project's one JSON-or-YAML reader
//! ([`from_json_or_yaml`](grove_framework::task::from_json_or_yaml)), then checked entry by
//! entry: a `take` needs a step 1–8, the other two take none, an unknown `do` is refused, and so
//! is a second entry doing the same to the same object; every error names the entry.

use crate::faults::{MonitorBook, PickStep};
use serde::Deserialize;
use std::path::Path;
use thiserror::Error;

/// One thing the simulated person does.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Disturbance {
    /// The person takes `object` at the start of `step` of the first attempt at it, and keeps
    /// it until a resolution says where it goes.
    Take {
        /// The object.
        object: String,
        /// The PickAndPlace step at whose start it is taken.
        step: PickStep,
    },
    /// Before the start, `object` is moved beyond every robot's reach.
    OutOfReach {
        /// The object.
        object: String,
    },
    /// `object`'s placement needs the person to align it (a `positioning` issue at step 5).
    NeedsHelp {
        /// The object.
        object: String,
    },
}

impl Disturbance {
    /// The object it concerns.
    pub fn object(&self) -> &str {
        match self {
            Disturbance::Take { object, .. }
            | Disturbance::OutOfReach { object }
            | Disturbance::NeedsHelp { object } => object,
        }
    }

    /// Its `do:` word: `take`, `out_of_reach` or `needs_help`.
    pub fn action(&self) -> &'static str {
        match self {
            Disturbance::Take { .. } => "take",
            Disturbance::OutOfReach { .. } => "out_of_reach",
            Disturbance::NeedsHelp { .. } => "needs_help",
        }
    }
}

/// Why a disturbance file was refused.
#[derive(Debug, Error)]
pub enum DisturbError {
    /// The file could not be read.
    #[error("cannot read the disturbance file {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The text is not a list of `{object, step, do}` entries.
    #[error("{origin}: not a disturbance list ({message})")]
    Format {
        /// Where the text came from.
        origin: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// One entry is wrong.
    #[error("{origin}: entry {entry} (`{object}`): {problem}")]
    Entry {
        /// Where the text came from.
        origin: String,
        /// The entry's number in the list, from 1.
        entry: usize,
        /// Its object as written.
        object: String,
        /// What is wrong.
        problem: String,
    },
}

/// An entry as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEntry {
    object: String,
    #[serde(default)]
    step: Option<i64>,
    #[serde(rename = "do")]
    action: String,
}

/// A checked disturbance file, entries in file order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Disturbances {
    entries: Vec<Disturbance>,
}

impl Disturbances {
    /// No disturbances (a run without `--disturb`).
    pub fn none() -> Disturbances {
        Disturbances::default()
    }

    /// Reads and checks the disturbance file at `path`.
    pub fn load(path: &Path) -> Result<Disturbances, DisturbError> {
        let text = std::fs::read_to_string(path).map_err(|source| DisturbError::Read {
            path: path.display().to_string(),
            source,
        })?;
        Disturbances::from_text(&text, &path.display().to_string())
    }

    /// Reads and checks a disturbance list from `text` (JSON or YAML); `origin` names it in
    /// errors.
    pub fn from_text(text: &str, origin: &str) -> Result<Disturbances, DisturbError> {
        let raw: Vec<RawEntry> =
            grove_framework::task::from_json_or_yaml(text).map_err(|message| {
                DisturbError::Format {
                    origin: origin.to_string(),
                    message,
                }
            })?;
        let mut entries: Vec<Disturbance> = Vec::with_capacity(raw.len());
        for (i, r) in raw.into_iter().enumerate() {
            let refuse = |problem: String| DisturbError::Entry {
                origin: origin.to_string(),
                entry: i + 1,
                object: r.object.clone(),
                problem,
            };
            let object = r.object.trim();
            if object.is_empty() || object.contains(char::is_whitespace) {
                return Err(refuse("not an object name".into()));
            }
            let object = object.to_string();
            let d = match (r.action.as_str(), r.step) {
                ("take", Some(n)) => {
                    let step = u8::try_from(n)
                        .ok()
                        .and_then(PickStep::from_number)
                        .ok_or_else(|| {
                            refuse(format!("step {n} is not a PickAndPlace step (1–8)"))
                        })?;
                    Disturbance::Take { object, step }
                }
                ("take", None) => return Err(refuse("`do: take` needs a `step` (1–8)".into())),
                ("out_of_reach" | "needs_help", Some(_)) => {
                    return Err(refuse(format!(
                        "`step` is only for `do: take`, not `do: {}`",
                        r.action
                    )))
                }
                ("out_of_reach", None) => Disturbance::OutOfReach { object },
                ("needs_help", None) => Disturbance::NeedsHelp { object },
                (other, _) => {
                    return Err(refuse(format!(
                        "unknown `do: {other}`; expected take, out_of_reach or needs_help"
                    )))
                }
            };
            if let Some(j) = entries
                .iter()
                .position(|e| e.object() == d.object() && e.action() == d.action())
            {
                return Err(refuse(format!(
                    "entry {} already says `do: {}` for it (a take applies to the first attempt \
                     only)",
                    j + 1,
                    d.action()
                )));
            }
            entries.push(d);
        }
        Ok(Disturbances { entries })
    }

    /// Refuses the first entry whose object `known` does not know (e.g. not in the scenario),
    /// naming it; `origin` names the file.
    pub fn check_objects(
        &self,
        origin: &str,
        known: impl Fn(&str) -> bool,
    ) -> Result<(), DisturbError> {
        match self.entries.iter().position(|e| !known(e.object())) {
            None => Ok(()),
            Some(i) => Err(DisturbError::Entry {
                origin: origin.to_string(),
                entry: i + 1,
                object: self.entries[i].object().to_string(),
                problem: "no such object in the scenario".into(),
            }),
        }
    }

    /// The entries, in file order.
    pub fn entries(&self) -> &[Disturbance] {
        &self.entries
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The step at whose start the person takes `object` on its first attempt, if they do.
    pub fn take_step(&self, object: &str) -> Option<PickStep> {
        self.entries.iter().find_map(|e| match e {
            Disturbance::Take { object: o, step } if o == object => Some(*step),
            _ => None,
        })
    }

    /// Whether `object` is moved beyond every robot's reach before the start.
    pub fn out_of_reach(&self, object: &str) -> bool {
        self.entries
            .iter()
            .any(|e| matches!(e, Disturbance::OutOfReach { object: o } if o == object))
    }

    /// The objects that need the person's hand to be placed.
    pub fn needs_help(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().filter_map(|e| match e {
            Disturbance::NeedsHelp { object } => Some(object.as_str()),
            _ => None,
        })
    }

    /// The four standard monitors, the positioning one watching this file's `needs_help`
    /// objects.
    pub fn monitors(&self) -> MonitorBook {
        MonitorBook::standard(self.needs_help().map(str::to_string))
    }
}

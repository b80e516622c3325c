//! Intent recognition: which object a person is reaching for, inferred from their hand alone
//! (chapter 6 of the dissertation, section 6.1.2).
//!
//! A recogniser is fed [`HandSample`]s one at a time ([`IntentRecognizer::observe`]) and
//! reports the object it has decided the person is going for ([`IntentRecognizer::started`]);
//! whoever knows that the person finished an object tells it ([`IntentRecognizer::mark_done`]),
//! and the next sample starts a new reach. Two methods, chosen by [`Method`]:
//!
//! - [`similarity`]: the dissertation's SimScore / Chance / Started / Done (equation 6.1);
//! - [`bayes`]: Bayesian goal inference over straight (minimum-jerk) reaching motions, with a
//!   decision threshold and a minimum evidence;
//! - [`path`]: the same over the whole path of the reach, its one sideways bow integrated
//!   out, deciding by a threshold that falls when mid-reach comes.
//!
//! Around them: hand [`track`]s in JSON Lines, a simulated person's minimum-jerk [`reach`]es,
//! the [`follow`]er that turns a recorded track into per-frame decisions, and the
//! [`evaluate`]ion of both methods on synthetic reaches.

pub mod bayes;
pub mod evaluate;
pub mod follow;
pub mod path;
pub mod reach;
pub mod similarity;
pub mod track;

pub use bayes::{BayesConfig, BayesRecognizer};
pub use follow::Follower;
pub use path::{PathConfig, PathRecognizer};
pub use reach::{PersonConfig, Reach, SimulatedPerson, Tracker};
pub use similarity::{SimReading, SimilarityConfig, SimilarityRecognizer};
pub use track::{read_track, read_track_text, HandSample, TrackError, TrackReader};

use nalgebra::Vector3;
use std::fmt;
use std::str::FromStr;

/// An object a person may reach for: its name and where its centre is (metres, table frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    /// The object's name, as the task's leaves name it.
    pub name: String,
    /// The object's centre.
    pub position: Vector3<f64>,
}

impl Target {
    /// A target named `name` at `position`.
    pub fn new(name: impl Into<String>, position: Vector3<f64>) -> Target {
        Target {
            name: name.into(),
            position,
        }
    }
}

/// What a recogniser says about one object: the dissertation's object status message
/// (section 6.1.2), which carries Chance, Started and Done.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectStatus {
    /// How strongly the person seems to go for it: the Chance count of the similarity method,
    /// the posterior probability of the Bayesian one.
    pub chance: f64,
    /// Whether the recogniser has decided the person is going for it.
    pub started: bool,
    /// Whether the person has finished it (told by [`IntentRecognizer::mark_done`]).
    pub done: bool,
}

/// A recogniser of which object a person's hand is going for, fed sample by sample.
///
/// A decision is kept until the object is done ([`mark_done`](Self::mark_done)) or the reach
/// is abandoned ([`restart`](Self::restart)); the sample after either begins a new reach.
pub trait IntentRecognizer: Send {
    /// Which method this is.
    fn method(&self) -> Method;
    /// The objects it chooses among, in the order statuses and indices refer to.
    fn targets(&self) -> &[Target];
    /// Takes the next hand position; returns the object decided on so far (index into
    /// [`targets`](Self::targets)), `None` while undecided.
    fn observe(&mut self, sample: &HandSample) -> Option<usize>;
    /// The object decided on, if any.
    fn started(&self) -> Option<usize>;
    /// Every object's status, in the order of [`targets`](Self::targets).
    fn status(&self) -> Vec<ObjectStatus>;
    /// The person has finished `object` (Done = 1): it is no longer a candidate, and the next
    /// sample begins a new reach. Indices out of range are ignored.
    fn mark_done(&mut self, object: usize);
    /// Forgets the current reach and decision (for example when the person was asked to leave
    /// an object to the robot): the next sample begins a new reach from where the hand is.
    fn restart(&mut self);
}

/// The recognition methods, by name: `dissertation`, `dissertation-motion`, `bayes`,
/// `bayes-path`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Section 6.1.2 as written: the updated vector of equation 6.1 runs from the hand's
    /// current position to each object ([`SimReading::ToObject`]).
    Dissertation,
    /// Section 6.1.2 with the other reading of equation 6.1: the updated vector is the hand's
    /// motion since the reach began ([`SimReading::Motion`]).
    DissertationMotion,
    /// Bayesian goal inference over straight reaching motions ([`bayes`]).
    Bayes,
    /// Bayesian goal inference over the whole path of a minimum-jerk reach, with a decision
    /// deadline ([`path`]).
    BayesPath,
}

impl Method {
    /// Every method, in the order tables list them.
    pub const ALL: [Method; 4] = [
        Method::Dissertation,
        Method::DissertationMotion,
        Method::Bayes,
        Method::BayesPath,
    ];

    /// The method's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Method::Dissertation => "dissertation",
            Method::DissertationMotion => "dissertation-motion",
            Method::Bayes => "bayes",
            Method::BayesPath => "bayes-path",
        }
    }

    /// A recogniser of this method, with its default settings, choosing among `targets`.
    pub fn recognizer(self, targets: Vec<Target>) -> Box<dyn IntentRecognizer> {
        match self {
            Method::Dissertation => Box::new(SimilarityRecognizer::new(
                targets,
                SimilarityConfig::default(),
            )),
            Method::DissertationMotion => Box::new(SimilarityRecognizer::new(
                targets,
                SimilarityConfig {
                    reading: SimReading::Motion,
                    ..SimilarityConfig::default()
                },
            )),
            Method::Bayes => Box::new(BayesRecognizer::new(targets, BayesConfig::default())),
            Method::BayesPath => Box::new(PathRecognizer::new(targets, PathConfig::default())),
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A method name that is none of [`Method::ALL`].
#[derive(Debug, thiserror::Error)]
#[error("unknown intent method `{0}`: use dissertation, dissertation-motion, bayes or bayes-path")]
pub struct UnknownMethod(pub String);

impl FromStr for Method {
    type Err = UnknownMethod;

    fn from_str(s: &str) -> Result<Method, UnknownMethod> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownMethod(s.to_string()))
    }
}

/// The bookkeeping both methods share: where the current reach began, the decision, and
/// which objects are done.
#[derive(Clone, Debug)]
struct ReachState {
    targets: Vec<Target>,
    origin: Option<Vector3<f64>>,
    started: Option<usize>,
    done: Vec<bool>,
}

impl ReachState {
    fn new(targets: Vec<Target>) -> ReachState {
        let done = vec![false; targets.len()];
        ReachState {
            targets,
            origin: None,
            started: None,
            done,
        }
    }

    /// The objects still to choose among.
    fn open(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.targets.len()).filter(|&i| !self.done[i])
    }

    fn mark_done(&mut self, object: usize) {
        if let Some(d) = self.done.get_mut(object) {
            *d = true;
            if self.started == Some(object) {
                self.started = None;
            }
            self.origin = None;
        }
    }

    fn restart(&mut self) {
        self.started = None;
        self.origin = None;
    }

    /// Every object's status, its chance being `chance(i)` (each method scores its own way).
    fn status(&self, chance: impl Fn(usize) -> f64) -> Vec<ObjectStatus> {
        (0..self.targets.len())
            .map(|i| ObjectStatus {
                chance: chance(i),
                started: self.started == Some(i),
                done: self.done[i],
            })
            .collect()
    }
}

/// The cosine of the angle between `a` and `b`; `None` when either is (nearly) zero, where
/// the angle is undefined.
pub fn cosine_similarity(a: &Vector3<f64>, b: &Vector3<f64>) -> Option<f64> {
    let (na, nb) = (a.norm(), b.norm());
    if na < 1e-12 || nb < 1e-12 {
        None
    } else {
        Some((a.dot(b) / (na * nb)).clamp(-1.0, 1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn methods_parse_by_name_and_print_back() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>().ok(), Some(m));
            assert_eq!(m.to_string(), m.name());
        }
        let err = "cosine".parse::<Method>().err().map(|e| e.to_string());
        assert_eq!(
            err.as_deref(),
            Some("unknown intent method `cosine`: use dissertation, dissertation-motion, bayes or bayes-path")
        );
    }

    #[test]
    fn cosine_of_known_angles() {
        let x = Vector3::new(2.0, 0.0, 0.0);
        let c = |v: Vector3<f64>| cosine_similarity(&x, &v).unwrap_or(f64::NAN);
        assert!((c(Vector3::new(1.0, 1.0, 0.0)) - 0.5f64.sqrt()).abs() < 1e-12);
        assert!((c(Vector3::new(0.0, 3.0, 0.0))).abs() < 1e-12);
        assert!((c(Vector3::new(-1.0, 0.0, 0.0)) + 1.0).abs() < 1e-12);
        assert_eq!(cosine_similarity(&x, &Vector3::zeros()), None);
    }
}

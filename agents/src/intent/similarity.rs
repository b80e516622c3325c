//! The dissertation's recogniser (section 6.1.2): SimScore, Chance, Started and Done.
//!
//! When a reach begins, the hand is at `h_XYZ` and each object `i` lies in the direction
//! `V_XYZ,i = (obj_i − h_XYZ) / |obj_i − h_XYZ|`. For every new hand position `h_xyz`:
//!
//! - **SimScore** (equation 6.1): `SimScore_i = cos(V_XYZ,i, V_xyz,i)`, the cosine similarity
//!   of the initial and the updated normalised vector. The text leaves open what the updated
//!   vector is; [`SimReading`] offers both readings.
//! - **Chance**: the object with the highest SimScore gets one more. When several share the
//!   highest score, each gets one more, except the object that had the highest score in the
//!   previous frame, which gets two instead.
//! - **Started**: set for the object with the maximum Chance. The text does not say when;
//!   here, once that maximum is unique and reaches [`SimilarityConfig::chance_threshold`].
//! - **Done**: set when the person has finished the object ([`IntentRecognizer::mark_done`]).

use super::{
    cosine_similarity, HandSample, IntentRecognizer, Method, ObjectStatus, ReachState, Target,
};
use nalgebra::Vector3;

/// Scores closer than this count as the same maximum.
pub const TIE: f64 = 1e-12;

/// What "the updated normalised vector" of equation 6.1 is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SimReading {
    /// From the hand's current position to the object, as the subscripts of equation 6.1
    /// (`V_xyz,i`, one per object, built like the initial one from `h_xyz`) read: the object
    /// the hand heads straight for keeps its direction, `SimScore = 1`.
    ToObject,
    /// The hand's motion since the reach began, `h_xyz − h_XYZ`: the object in the direction
    /// the hand has moved scores highest.
    Motion,
}

/// The settings of the similarity method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimilarityConfig {
    /// Which updated vector equation 6.1 compares with the initial one.
    pub reading: SimReading,
    /// Started is set once the maximum Chance is unique and at least this (frames).
    pub chance_threshold: u32,
}

impl Default for SimilarityConfig {
    /// The text's reading, and Started after 8 frames (about a quarter second at 30 Hz).
    fn default() -> SimilarityConfig {
        SimilarityConfig {
            reading: SimReading::ToObject,
            chance_threshold: 8,
        }
    }
}

/// The dissertation's recogniser.
#[derive(Clone, Debug)]
pub struct SimilarityRecognizer {
    config: SimilarityConfig,
    state: ReachState,
    /// Initial normalised vectors of the current reach, one per object.
    initial: Vec<Vector3<f64>>,
    chance: Vec<u32>,
    sim_score: Vec<f64>,
    /// The object with the highest SimScore in the previous frame, if one was.
    previous_best: Option<usize>,
}

impl SimilarityRecognizer {
    /// A recogniser choosing among `targets`.
    pub fn new(targets: Vec<Target>, config: SimilarityConfig) -> SimilarityRecognizer {
        let n = targets.len();
        SimilarityRecognizer {
            config,
            state: ReachState::new(targets),
            initial: vec![Vector3::zeros(); n],
            chance: vec![0; n],
            sim_score: vec![f64::NAN; n],
            previous_best: None,
        }
    }

    /// The Chance values of the current reach, one per object.
    pub fn chance(&self) -> &[u32] {
        &self.chance
    }

    /// The SimScores of the latest frame (NaN for objects that are done or not yet scored).
    pub fn sim_score(&self) -> &[f64] {
        &self.sim_score
    }

    fn begin(&mut self, hand: Vector3<f64>) {
        self.state.origin = Some(hand);
        for (i, t) in self.state.targets.iter().enumerate() {
            self.initial[i] = (t.position - hand)
                .try_normalize(1e-12)
                .unwrap_or_else(Vector3::zeros);
        }
        self.chance.iter_mut().for_each(|c| *c = 0);
        self.sim_score.iter_mut().for_each(|s| *s = f64::NAN);
        self.previous_best = None;
    }

    /// Equation 6.1 for object `i` with the hand at `hand`; `None` when it is undefined (no
    /// motion yet, in the motion reading).
    fn score(&self, i: usize, origin: &Vector3<f64>, hand: &Vector3<f64>) -> Option<f64> {
        match self.config.reading {
            // At the object itself the direction is undefined; the hand is there: best score.
            SimReading::ToObject => Some(
                cosine_similarity(&self.initial[i], &(self.state.targets[i].position - hand))
                    .unwrap_or(1.0),
            ),
            SimReading::Motion => cosine_similarity(&self.initial[i], &(hand - origin)),
        }
    }

    /// One frame of SimScore and Chance.
    fn update(&mut self, hand: &Vector3<f64>) {
        let Some(origin) = self.state.origin else {
            return;
        };
        let open: Vec<usize> = self.state.open().collect();
        let mut best = f64::NEG_INFINITY;
        for &i in &open {
            let s = self.score(i, &origin, hand);
            self.sim_score[i] = s.unwrap_or(f64::NAN);
            if let Some(s) = s {
                best = best.max(s);
            }
        }
        if !best.is_finite() {
            return;
        }
        let tied: Vec<usize> = open
            .into_iter()
            .filter(|&i| self.sim_score[i] >= best - TIE)
            .collect();
        if let [only] = tied[..] {
            self.chance[only] += 1;
            self.previous_best = Some(only);
        } else {
            let previous = self.previous_best.filter(|p| tied.contains(p));
            for &i in &tied {
                self.chance[i] += if Some(i) == previous { 2 } else { 1 };
            }
            self.previous_best = previous;
        }
    }

    fn decide(&mut self) {
        if self.state.started.is_some() {
            return;
        }
        let mut best: Option<(usize, u32)> = None;
        let mut unique = false;
        for i in self.state.open() {
            let c = self.chance[i];
            match best {
                Some((_, b)) if c == b => unique = false,
                Some((_, b)) if c < b => {}
                _ => {
                    best = Some((i, c));
                    unique = true;
                }
            }
        }
        if let Some((i, c)) = best {
            if unique && c >= self.config.chance_threshold {
                self.state.started = Some(i);
            }
        }
    }
}

impl IntentRecognizer for SimilarityRecognizer {
    fn method(&self) -> Method {
        match self.config.reading {
            SimReading::ToObject => Method::Dissertation,
            SimReading::Motion => Method::DissertationMotion,
        }
    }

    fn targets(&self) -> &[Target] {
        &self.state.targets
    }

    fn observe(&mut self, sample: &HandSample) -> Option<usize> {
        if self.state.origin.is_none() {
            self.begin(sample.hand);
        } else {
            self.update(&sample.hand);
            self.decide();
        }
        self.state.started
    }

    fn started(&self) -> Option<usize> {
        self.state.started
    }

    fn status(&self) -> Vec<ObjectStatus> {
        self.state.status(|i| f64::from(self.chance[i]))
    }

    fn mark_done(&mut self, object: usize) {
        self.state.mark_done(object);
    }

    fn restart(&mut self) {
        self.state.restart();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two objects 0.4 m ahead of the hand, 0.3 m to either side: `a` at (0.3, 0.4, 0),
    /// `b` at (−0.3, 0.4, 0), the hand starting at the origin. Initial vectors
    /// (0.6, 0.8, 0) and (−0.6, 0.8, 0).
    fn two(reading: SimReading, threshold: u32) -> SimilarityRecognizer {
        SimilarityRecognizer::new(
            vec![
                Target::new("a", Vector3::new(0.3, 0.4, 0.0)),
                Target::new("b", Vector3::new(-0.3, 0.4, 0.0)),
            ],
            SimilarityConfig {
                reading,
                chance_threshold: threshold,
            },
        )
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn equation_6_1_hand_worked_to_object() {
        let mut r = two(SimReading::ToObject, 100);
        r.observe(&HandSample::new(0.0, 0.0, 0.0, 0.0));
        // Hand at (0, 0.1, 0): to a (0.3, 0.3, 0)/|..| = (0.7071, 0.7071, 0):
        // cos = 0.6·0.7071 + 0.8·0.7071 = 1.4/√2 = 0.98995; b likewise by symmetry.
        r.observe(&HandSample::new(0.033, 0.0, 0.1, 0.0));
        let want = 1.4 / 2f64.sqrt();
        assert!(close(r.sim_score()[0], want) && close(r.sim_score()[1], want));
        // A tie with no best in the frame before: both get one.
        assert_eq!(r.chance(), &[1, 1]);
        // Hand at (0.15, 0.2, 0), on the way to a: its direction is unchanged, cos = 1;
        // to b (−0.45, 0.2, 0)/0.49244 → cos = (0.27 + 0.16)/0.49244 = 0.87320.
        r.observe(&HandSample::new(0.066, 0.15, 0.2, 0.0));
        assert!(close(r.sim_score()[0], 1.0));
        assert!(close(
            r.sim_score()[1],
            0.43 / (0.45f64.powi(2) + 0.04).sqrt()
        ));
        assert_eq!(r.chance(), &[2, 1]);
    }

    #[test]
    fn equation_6_1_hand_worked_motion() {
        let mut r = two(SimReading::Motion, 100);
        r.observe(&HandSample::new(0.0, 0.0, 0.0, 0.0));
        // Motion (0.1, 0.1, 0)/√0.02: cos with a = (0.06 + 0.08)/0.14142 = 0.98995,
        // with b = (−0.06 + 0.08)/0.14142 = 0.14142.
        r.observe(&HandSample::new(0.033, 0.1, 0.1, 0.0));
        assert!(close(r.sim_score()[0], 0.14 / 0.02f64.sqrt()));
        assert!(close(r.sim_score()[1], 0.02 / 0.02f64.sqrt()));
        assert_eq!(r.chance(), &[1, 0]);
        // No motion: the cosine is undefined, nothing counts.
        r.observe(&HandSample::new(0.066, 0.0, 0.0, 0.0));
        assert_eq!(r.chance(), &[1, 0]);
    }

    #[test]
    fn a_tie_counts_twice_for_the_previous_best() {
        let mut r = two(SimReading::Motion, 100);
        r.observe(&HandSample::new(0.0, 0.0, 0.0, 0.0));
        r.observe(&HandSample::new(0.1, 0.1, 0.1, 0.0)); // a best: [1, 0]
        r.observe(&HandSample::new(0.2, 0.0, 0.1, 0.0)); // straight ahead: a tie, a was best
        assert!(close(r.sim_score()[0], r.sim_score()[1]));
        assert_eq!(r.chance(), &[3, 1]);
        r.observe(&HandSample::new(0.3, 0.0, 0.2, 0.0)); // a tie again: a still the best
        assert_eq!(r.chance(), &[5, 2]);
    }

    #[test]
    fn started_when_the_maximum_chance_reaches_the_threshold() {
        let mut r = two(SimReading::Motion, 3);
        let mut decided = Vec::new();
        for k in 0..5 {
            let s = HandSample::new(f64::from(k), -0.05 * f64::from(k), 0.05 * f64::from(k), 0.0);
            decided.push(r.observe(&s));
        }
        // Chance of b after samples 1, 2, 3 is 1, 2, 3: Started at the fourth sample.
        assert_eq!(decided, vec![None, None, None, Some(1), Some(1)]);
        let status = r.status();
        assert!(status[1].started && !status[0].started);
        assert_eq!(status[1].chance, 4.0);
    }

    #[test]
    fn a_tied_maximum_chance_starts_nothing() {
        let mut r = two(SimReading::ToObject, 1);
        r.observe(&HandSample::new(0.0, 0.0, 0.0, 0.0));
        assert_eq!(r.observe(&HandSample::new(0.1, 0.0, 0.1, 0.0)), None);
        assert_eq!(r.chance(), &[1, 1]);
    }

    #[test]
    fn done_objects_drop_out_and_a_new_reach_begins() {
        let mut r = two(SimReading::Motion, 2);
        r.observe(&HandSample::new(0.0, 0.0, 0.0, 0.0));
        r.observe(&HandSample::new(0.1, 0.1, 0.1, 0.0));
        assert_eq!(r.observe(&HandSample::new(0.2, 0.2, 0.2, 0.0)), Some(0));
        r.mark_done(0);
        assert_eq!(r.started(), None);
        assert!(r.status()[0].done);
        // The next sample is the new reach's start; moving right still favours nothing but b,
        // the only object left.
        r.observe(&HandSample::new(0.3, 0.3, 0.4, 0.0));
        r.observe(&HandSample::new(0.4, 0.35, 0.45, 0.0));
        assert_eq!(r.observe(&HandSample::new(0.5, 0.4, 0.5, 0.0)), Some(1));
        assert_eq!(r.chance()[0], 0);
    }
}

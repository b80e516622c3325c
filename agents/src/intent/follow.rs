//! Following a recorded track: per frame, the object the person is going for, with each
//! object taken as done once the hand has reached it (the track alone cannot tell when the
//! person sets it down; a live human agent is told instead).

use super::{HandSample, IntentRecognizer, Target};

/// How near (metres) the hand must come to a decided object's centre to have reached it.
pub const REACHED: f64 = 0.05;

/// One frame's decision.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The sample's time.
    pub t: f64,
    /// The object decided on (its index among the recogniser's targets), `None` while
    /// undecided.
    pub started: Option<usize>,
    /// Whether the hand reached that object in this frame (it is done from the next frame).
    pub reached: bool,
}

/// Drives a recogniser over a track, sample by sample.
pub struct Follower {
    recognizer: Box<dyn IntentRecognizer>,
    reached: f64,
}

impl Follower {
    /// Follows with `recognizer`; an object counts as reached within [`REACHED`].
    pub fn new(recognizer: Box<dyn IntentRecognizer>) -> Follower {
        Follower {
            recognizer,
            reached: REACHED,
        }
    }

    /// The same with another reach distance (metres).
    pub fn with_reach_distance(mut self, metres: f64) -> Follower {
        self.reached = metres;
        self
    }

    /// The objects, in the order of the frames' indices.
    pub fn targets(&self) -> &[Target] {
        self.recognizer.targets()
    }

    /// The recogniser, for its statuses.
    pub fn recognizer(&self) -> &dyn IntentRecognizer {
        self.recognizer.as_ref()
    }

    /// Takes one sample and gives its frame.
    pub fn step(&mut self, sample: &HandSample) -> Frame {
        let started = self.recognizer.observe(sample);
        let reached = started.is_some_and(|i| {
            (self.recognizer.targets()[i].position - sample.hand).norm() <= self.reached
        });
        if let (true, Some(i)) = (reached, started) {
            self.recognizer.mark_done(i);
        }
        Frame {
            t: sample.t,
            started,
            reached,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::reach::{Reach, Tracker};
    use super::super::Method;
    use super::*;
    use nalgebra::Vector3;
    use rand::SeedableRng;

    #[test]
    fn two_reaches_in_one_track_give_two_decisions() {
        let targets = vec![
            Target::new("cup", Vector3::new(-0.15, 0.0, 0.05)),
            Target::new("tea", Vector3::new(0.15, 0.0, 0.05)),
        ];
        let start = Vector3::new(0.0, -0.4, 0.1);
        let first = Reach::straight(start, targets[1].position, 0.2, 0.8);
        let second = Reach::straight(targets[1].position, targets[0].position, 1.2, 0.8);
        let tracker = Tracker {
            rate_hz: 30.0,
            noise: 0.0,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut track = tracker.sample(&first, 0.0, 1.1, &mut rng);
        track.extend(tracker.sample(&second, 1.1 + 1.0 / 30.0, 2.2, &mut rng));
        for method in Method::ALL {
            let mut f = Follower::new(method.recognizer(targets.clone()));
            let frames: Vec<Frame> = track.iter().map(|s| f.step(s)).collect();
            let mut decided: Vec<usize> = frames.iter().filter_map(|f| f.started).collect();
            decided.dedup();
            assert_eq!(decided, vec![1, 0], "{method}");
            assert_eq!(frames.iter().filter(|f| f.reached).count(), 2, "{method}");
            assert!(frames[0].started.is_none());
        }
    }
}

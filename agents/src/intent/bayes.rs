//! Bayesian goal inference over reaching motions.
//!
//! People reach for an object along a nearly straight path with a bell-shaped speed (the
//! minimum-jerk model, Flash and Hogan 1985); goal inference inverts such a model of
//! goal-directed motion into a posterior over the goals (Baker, Saxe and Tenenbaum 2009;
//! Dragan and Srinivasa 2013). Here, for each object `g` still open, with the reach begun at
//! `h₀` and the hand now at `h`:
//!
//! - `a` is how far the hand has come along the line from `h₀` to `g`, and `e` how far it is
//!   off that line (moving away from `g` counts as being off by the whole way moved; going
//!   past `g` adds the overshoot);
//! - the lateral offset is Gaussian around the line, with a spread that follows how reaching
//!   paths bow out, most in the middle and not at the ends: `σ(a) = σ₀ + κ·L·sin(π a / L)`,
//!   `L` the distance from `h₀` to `g`;
//! - `P(h | g) ∝ σ⁻² exp(−e² / 2σ²)` (two lateral dimensions), and the posterior is
//!   `P(g | h) ∝ P(g) P(h | g)` with a uniform prior.
//!
//! Tracker noise is damped by averaging: the reach's start `h₀` is the mean of its first
//! [`BayesConfig::window`] samples, and `h` the mean of the latest `window` samples (a lag
//! along a straight path moves that mean along the line, hardly across it). The path so far
//! enters through its latest point only: consecutive points of a smooth path
//! are not independent, and multiplying their likelihoods would overstate the evidence. The
//! recogniser decides for the most probable object once the hand has moved at least
//! [`BayesConfig::min_travel`] (the minimum evidence) and that object's posterior has stayed
//! at or above [`BayesConfig::threshold`] for [`BayesConfig::hold`] frames in a row, with the
//! hand no more than [`BayesConfig::max_offset`] σ off that object's line all the while (the
//! posterior only compares the objects: it is 1 for the last object left, wherever the hand
//! goes).

use super::{HandSample, IntentRecognizer, Method, ObjectStatus, ReachState, Target};
use nalgebra::Vector3;
use std::collections::VecDeque;

/// The settings of the Bayesian method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BayesConfig {
    /// The spread of the hand around the straight line at the start of a reach (metres):
    /// tracker noise and the first wobble.
    pub sigma0: f64,
    /// How far paths bow out at their middle, as a fraction of the reach's length (κ).
    pub curvature: f64,
    /// The posterior an object needs to be decided on.
    pub threshold: f64,
    /// The least distance (metres) the hand must have moved from where the reach began.
    pub min_travel: f64,
    /// For how many consecutive frames the posterior must stay above the threshold.
    pub hold: u32,
    /// How many samples are averaged into the start and into the current position (≥ 1).
    pub window: usize,
    /// The decided object must fit: the hand no more than this many σ off its line. The
    /// posterior only compares objects, and is 1 for the last one left wherever the hand goes.
    pub max_offset: f64,
}

impl Default for BayesConfig {
    /// σ₀ = 3 mm, κ = 0.02; decide at 0.85 once the hand has moved 2 cm, on the first frame
    /// over it, averaging 2 samples. Chosen on synthetic reaches ([`super::evaluate`]): a
    /// higher threshold, a longer hold or a wider window decided later, and so less often
    /// right before half of the reach at 10–20 cm.
    fn default() -> BayesConfig {
        BayesConfig {
            sigma0: 0.003,
            curvature: 0.02,
            threshold: 0.85,
            min_travel: 0.02,
            hold: 1,
            window: 2,
            max_offset: 3.0,
        }
    }
}

/// The Bayesian recogniser.
#[derive(Clone, Debug)]
pub struct BayesRecognizer {
    config: BayesConfig,
    state: ReachState,
    posterior: Vec<f64>,
    /// The leading object and for how many frames it has been above the threshold.
    streak: Option<(usize, u32)>,
    log_likelihood: Vec<f64>,
    /// The reach's first samples (up to `window`), averaged into its start.
    first: Vec<Vector3<f64>>,
    /// The latest samples (up to `window`), averaged into the current position.
    recent: VecDeque<Vector3<f64>>,
}

impl BayesRecognizer {
    /// A recogniser choosing among `targets`.
    pub fn new(targets: Vec<Target>, config: BayesConfig) -> BayesRecognizer {
        let n = targets.len();
        let mut r = BayesRecognizer {
            config,
            state: ReachState::new(targets),
            posterior: vec![0.0; n],
            streak: None,
            log_likelihood: vec![0.0; n],
            first: Vec::new(),
            recent: VecDeque::new(),
        };
        r.uniform();
        r
    }

    /// The posterior over the objects after the latest sample (0 for objects done).
    pub fn posterior(&self) -> &[f64] {
        &self.posterior
    }

    fn uniform(&mut self) {
        let open = self.state.open().count().max(1) as f64;
        for i in 0..self.posterior.len() {
            self.posterior[i] = if self.state.done[i] { 0.0 } else { 1.0 / open };
        }
        self.streak = None;
    }

    /// `ln P(h | g)` up to a constant shared by all goals.
    pub fn log_likelihood(
        config: &BayesConfig,
        origin: &Vector3<f64>,
        goal: &Vector3<f64>,
        hand: &Vector3<f64>,
    ) -> f64 {
        let (off2, sigma) = Self::offset(config, origin, goal, hand);
        -off2 / (2.0 * sigma * sigma) - 2.0 * sigma.ln()
    }

    /// How far the hand is off the line to `goal` (squared, m²), and the spread σ there.
    pub fn offset(
        config: &BayesConfig,
        origin: &Vector3<f64>,
        goal: &Vector3<f64>,
        hand: &Vector3<f64>,
    ) -> (f64, f64) {
        let moved = hand - origin;
        let line = goal - origin;
        let length = line.norm();
        let (along, off2) = match line.try_normalize(1e-12) {
            None => (0.0, moved.norm_squared()),
            Some(u) => {
                let a = moved.dot(&u);
                if a < 0.0 {
                    (0.0, moved.norm_squared())
                } else {
                    let lateral = (moved - u * a).norm_squared();
                    let over = (a - length).max(0.0);
                    (a.min(length), lateral + over * over)
                }
            }
        };
        let bow = if length > 1e-12 {
            (std::f64::consts::PI * along / length).sin()
        } else {
            0.0
        };
        let sigma = (config.sigma0 + config.curvature * length * bow).max(1e-6);
        (off2, sigma)
    }

    /// Whether the hand is within [`BayesConfig::max_offset`] σ of the line to `object`.
    fn fits(&self, object: usize, origin: &Vector3<f64>, hand: &Vector3<f64>) -> bool {
        let goal = &self.state.targets[object].position;
        let (off2, sigma) = Self::offset(&self.config, origin, goal, hand);
        off2.sqrt() <= self.config.max_offset * sigma
    }

    fn mean<'a>(points: impl ExactSizeIterator<Item = &'a Vector3<f64>>) -> Vector3<f64> {
        let n = points.len().max(1) as f64;
        points.fold(Vector3::zeros(), |a, p| a + p) / n
    }

    /// Takes one sample of the current reach; gives the averaged start and current position
    /// once the start is known.
    fn smooth(&mut self, hand: &Vector3<f64>) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let window = self.config.window.max(1);
        if self.first.len() < window {
            self.first.push(*hand);
        }
        self.recent.push_back(*hand);
        while self.recent.len() > window {
            self.recent.pop_front();
        }
        if self.first.len() < window {
            return None;
        }
        Some((
            Self::mean(self.first.iter()),
            Self::mean(self.recent.iter()),
        ))
    }

    fn update(&mut self, raw: &Vector3<f64>) {
        let Some((origin, hand)) = self.smooth(raw) else {
            return;
        };
        let hand = &hand;
        let mut best = f64::NEG_INFINITY;
        for i in 0..self.state.targets.len() {
            self.log_likelihood[i] = if self.state.done[i] {
                f64::NEG_INFINITY
            } else {
                Self::log_likelihood(&self.config, &origin, &self.state.targets[i].position, hand)
            };
            best = best.max(self.log_likelihood[i]);
        }
        if !best.is_finite() {
            return;
        }
        let mut total = 0.0;
        for (p, l) in self.posterior.iter_mut().zip(&self.log_likelihood) {
            *p = (l - best).exp();
            total += *p;
        }
        self.posterior.iter_mut().for_each(|p| *p /= total);
        let travelled = (hand - origin).norm();
        let leader = (0..self.posterior.len())
            .filter(|&i| !self.state.done[i])
            .max_by(|&a, &b| self.posterior[a].total_cmp(&self.posterior[b]));
        self.streak = match leader {
            Some(i)
                if self.posterior[i] >= self.config.threshold
                    && travelled >= self.config.min_travel
                    && self.fits(i, &origin, hand) =>
            {
                match self.streak {
                    Some((j, n)) if j == i => Some((i, n + 1)),
                    _ => Some((i, 1)),
                }
            }
            _ => None,
        };
        if self.state.started.is_none() {
            if let Some((i, n)) = self.streak {
                if n >= self.config.hold {
                    self.state.started = Some(i);
                }
            }
        }
    }
}

impl IntentRecognizer for BayesRecognizer {
    fn method(&self) -> Method {
        Method::Bayes
    }

    fn targets(&self) -> &[Target] {
        &self.state.targets
    }

    fn observe(&mut self, sample: &HandSample) -> Option<usize> {
        if self.state.origin.is_none() {
            self.state.origin = Some(sample.hand);
            self.first.clear();
            self.recent.clear();
            self.uniform();
        }
        self.update(&sample.hand);
        self.state.started
    }

    fn started(&self) -> Option<usize> {
        self.state.started
    }

    fn status(&self) -> Vec<ObjectStatus> {
        self.state.status(|i| self.posterior[i])
    }

    fn mark_done(&mut self, object: usize) {
        self.state.mark_done(object);
        self.uniform();
    }

    fn restart(&mut self) {
        self.state.restart();
        self.uniform();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config() -> BayesConfig {
        BayesConfig {
            sigma0: 0.01,
            curvature: 0.0,
            threshold: 0.8,
            min_travel: 0.05,
            hold: 2,
            window: 1,
            max_offset: 3.0,
        }
    }

    #[test]
    fn likelihood_hand_worked() {
        let c = config();
        let o = Vector3::zeros();
        let g = Vector3::new(0.0, 0.4, 0.0);
        // On the line: e = 0, ln P = −2 ln 0.01.
        let on = BayesRecognizer::log_likelihood(&c, &o, &g, &Vector3::new(0.0, 0.1, 0.0));
        assert!((on + 2.0 * 0.01f64.ln()).abs() < 1e-9);
        // 2 cm off the line: −0.0004 / 0.0002 = −2 below.
        let off = BayesRecognizer::log_likelihood(&c, &o, &g, &Vector3::new(0.02, 0.1, 0.0));
        assert!((on - off - 2.0).abs() < 1e-9);
        // 3 cm backwards: off by the whole 3 cm, −4.5 below.
        let back = BayesRecognizer::log_likelihood(&c, &o, &g, &Vector3::new(0.0, -0.03, 0.0));
        assert!((on - back - 4.5).abs() < 1e-9);
        // 1 cm past the goal: the overshoot counts, −0.5 below.
        let past = BayesRecognizer::log_likelihood(&c, &o, &g, &Vector3::new(0.0, 0.41, 0.0));
        assert!((on - past - 0.5).abs() < 1e-9);
    }

    #[test]
    fn posterior_and_decision_with_minimum_evidence_and_hold() {
        let targets = vec![
            Target::new("left", Vector3::new(-0.1, 0.4, 0.0)),
            Target::new("right", Vector3::new(0.1, 0.4, 0.0)),
        ];
        let mut r = BayesRecognizer::new(targets, config());
        assert_eq!(r.posterior(), &[0.5, 0.5]);
        r.observe(&HandSample::new(0.0, 0.0, 0.0, 0.0));
        // Straight ahead: both lines equally far, no decision.
        r.observe(&HandSample::new(0.1, 0.0, 0.1, 0.0));
        assert!((r.posterior()[0] - 0.5).abs() < 1e-12);
        // 4 cm along the right line, 28.07° off the left one (sin² = 0.221453): 1.88 cm
        // off it, e²/2σ² = 1.7716, posterior 0.8547 ≥ 0.8 — but under the 5 cm of travel.
        let along = Vector3::new(0.1, 0.4, 0.0).normalize() * 0.04;
        assert_eq!(
            r.observe(&HandSample::new(0.2, along.x, along.y, 0.0)),
            None
        );
        let sin2 = (0.5f64 / 1.0625).powi(2);
        let want = 1.0 / (1.0 + (-0.0016 * sin2 / 0.0002).exp());
        assert!(
            (r.posterior()[1] - want).abs() < 1e-9,
            "{:?}",
            r.posterior()
        );
        // 6 cm along it, twice: decided on the second frame.
        let along = Vector3::new(0.1, 0.4, 0.0).normalize() * 0.06;
        let s = HandSample::new(0.3, along.x, along.y, 0.0);
        assert_eq!(r.observe(&s), None);
        assert_eq!(r.observe(&s), Some(1));
        assert!(r.status()[1].started);
        r.mark_done(1);
        assert_eq!(r.posterior(), &[1.0, 0.0]);
        // The last object left is certain, but the hand moving away from it is no reach for
        // it: 6 cm backwards is 6σ off its line.
        r.observe(&HandSample::new(0.4, 0.0, 0.0, 0.0));
        assert_eq!(r.observe(&HandSample::new(0.5, 0.0, -0.06, 0.0)), None);
        assert_eq!(r.posterior(), &[1.0, 0.0]);
        let s = HandSample::new(0.6, -0.015, 0.06, 0.0);
        assert_eq!(r.observe(&s), None);
        assert_eq!(r.observe(&s), Some(0));
    }
}

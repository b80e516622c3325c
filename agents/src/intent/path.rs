//! Bayesian goal inference over the whole path of a reach, with a minimum-jerk prior and a
//! decision deadline (`--method bayes-path`).
//!
//! [`bayes`](super::bayes) looks at the latest hand position only. This method uses the path
//! so far, under the model of the simulated person's reaches ([`super::reach`]): a reach from
//! `h₀` to the object `g` runs along the line, `h(s) = h₀ + (g − h₀)·s + b·sin(πs)`, `s` the
//! fraction of the way covered (the minimum-jerk profile of time, Flash and Hogan 1985), and
//! `b` one sideways bow across the line, the same for the whole reach, drawn from
//! `N(0, (κ·L)²)` per axis (`L = |g − h₀|`); the tracker adds `N(0, σₙ²)` to every sample.
//!
//! For each object still open, every sample `h_k` of the reach is split into its progress
//! `s_k = a_k / L` (`a_k` how far along the line to `g` it is) and its offset `r_k` across the
//! line (moving away from `g` counts as being off by the whole way; going past `g` adds the
//! overshoot). The offsets of one reach are not independent, as products of per-sample
//! likelihoods would have them: they share the bow, `b·φ_k` with `φ_k = sin(π s_k)`, and the
//! error `δ` of the estimated start, `−δ·ψ_k` with `ψ_k = 1 − s_k` (a line from a start off
//! by `δ` is off by `δ(1 − s)` along the way). Integrating both out (`b ~ N(0, β²)`,
//! `β = κL`; `δ ~ N(0, σₙ²/m)`, the start being the mean of `m` samples) gives each object's
//! marginal likelihood in closed form: per axis across the line the offsets are Gaussian with
//! the rank-two covariance `σₙ²I + β²φφᵀ + (σₙ²/m)ψψᵀ`, inverted by Woodbury's identity from
//! six running sums (`Σ|r_k|²`, `Σφ_k r_k`, `Σψ_k r_k`, `Σφ_k²`, `Σψ_k²`, `Σφ_kψ_k`), so a
//! sample costs the same whatever the length of the path. The path counts as one curve: a
//! wrong object needs a bow far larger than people make, or a path whose offsets do not grow
//! like `sin(πs)` (at the middle of a reach the hand moves parallel to the line to its
//! object). The posterior is `P(g | path) ∝ P(g)·P(path | g)`, with a uniform prior.
//!
//! **Where a reach starts.** The hand's resting position is the mean of the samples while it
//! stays within [`PathConfig::rest_radius`] of that mean; the first sample beyond starts the
//! motion, and the path counts from there.
//!
//! **Where a reach ends.** A minimum-jerk reach comes to rest only at its end. While the hand
//! has stopped (its latest [`PathConfig::stop_frames`] samples within the rest radius of their
//! mean), the objects it stopped short of (less than [`PathConfig::arrival`] of the way to
//! them) are out — as long as one object is not: for objects one behind the other, the hand
//! going for the near one lies on the line to the far one all the way.
//!
//! **When to decide** (a sequential test with a deadline, whose boundary collapses as the
//! deadline comes: Wald 1945; Frazier and Yu 2007): for the leading object once the hand has
//! moved [`PathConfig::min_travel`], lies within [`PathConfig::max_offset`] σ of its line
//! (the posterior only compares the objects, and is 1 for the last one left wherever the
//! hand goes), and its posterior is at least [`PathConfig::threshold`] — or, once the next
//! frame is expected past [`PathConfig::deadline`] of the way to the leader (its progress now
//! plus what the hand covered since the previous frame), at least
//! [`PathConfig::late_threshold`]. A robot learns early what the person is going for, while
//! the reaches that stay ambiguous get decided on the evidence there is by mid-reach.

use super::{HandSample, IntentRecognizer, Method, ObjectStatus, ReachState, Target};
use nalgebra::Vector3;
use std::collections::VecDeque;

/// The settings of the whole-path method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathConfig {
    /// The tracker's noise on each coordinate (metres, σₙ).
    pub noise: f64,
    /// How far paths bow out at their middle, as a fraction of the reach's length (κ, one
    /// standard deviation per axis across the line).
    pub curvature: f64,
    /// The hand rests while it stays within this distance (metres) of its mean position.
    pub rest_radius: f64,
    /// The least distance (metres) the hand must have moved from where it rested.
    pub min_travel: f64,
    /// The posterior an object needs to be decided on early in the reach.
    pub threshold: f64,
    /// The posterior it needs once the next frame is expected past the deadline.
    pub late_threshold: f64,
    /// The deadline, as the fraction of the way to the leading object.
    pub deadline: f64,
    /// The decided object must fit: the latest sample no more than this many σ off its line
    /// (σ = σₙ + κ·L·sin(πs), the spread there).
    pub max_offset: f64,
    /// The hand has stopped when this many of its latest moving samples all lie within
    /// [`rest_radius`](Self::rest_radius) of their mean.
    pub stop_frames: usize,
    /// A minimum-jerk reach stops only at its end: while the hand has stopped, objects it
    /// stopped short of (less than this fraction of the way to them) are out, as long as one
    /// object is not.
    pub arrival: f64,
}

impl Default for PathConfig {
    /// σₙ = 3 mm and κ = 0.02 (the simulated person and tracker); rest within 1.5 cm; decide
    /// at 0.99 once the hand has moved 2 cm, at 0.9 once the next frame is expected past 45 %
    /// of the way (a margin before mid-reach for the noise in the progress and a speed that is
    /// still growing); within 3 σ. Chosen on synthetic reaches of seeds 3 and 7
    /// ([`super::evaluate`]; README's table is seed 1): a lower late threshold decides more
    /// reaches before half of the way at 5–10 cm, but more of them wrongly at 5 cm.
    fn default() -> PathConfig {
        PathConfig {
            noise: 0.003,
            curvature: 0.02,
            rest_radius: 0.015,
            min_travel: 0.02,
            threshold: 0.99,
            late_threshold: 0.9,
            deadline: 0.45,
            max_offset: 3.0,
            stop_frames: 6,
            arrival: 0.9,
        }
    }
}

/// One object's running sums over the current reach's path: the offsets `r_k`, the bow's
/// shape `φ_k = sin(π s_k)` and the origin error's `ψ_k = 1 − s_k`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Sums {
    /// Σ|r_k|².
    offset2: f64,
    /// Σφ_k r_k.
    phi_offset: Vector3<f64>,
    /// Σψ_k r_k.
    psi_offset: Vector3<f64>,
    /// Σφ_k².
    phi2: f64,
    /// Σψ_k².
    psi2: f64,
    /// Σφ_k ψ_k.
    phi_psi: f64,
}

/// Where one sample lies relative to the line from `origin` to `goal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Split {
    /// How far along the line (metres, may be negative or beyond the goal).
    pub along: f64,
    /// The progress `s`, clamped to 0..=1.
    pub progress: f64,
    /// The offset across the line (with the whole way moved when going backwards, and the
    /// overshoot when past the goal).
    pub offset: Vector3<f64>,
    /// The line's length `L`.
    pub length: f64,
}

impl Split {
    /// Splits `hand` into progress along the line from `origin` to `goal` and offset across.
    pub fn new(origin: &Vector3<f64>, goal: &Vector3<f64>, hand: &Vector3<f64>) -> Split {
        let moved = hand - origin;
        let line = goal - origin;
        let length = line.norm();
        match line.try_normalize(1e-12) {
            None => Split {
                along: 0.0,
                progress: 0.0,
                offset: moved,
                length,
            },
            Some(u) => {
                let along = moved.dot(&u);
                let offset = if along < 0.0 {
                    moved
                } else if along > length {
                    moved - u * length
                } else {
                    moved - u * along
                };
                Split {
                    along,
                    progress: (along / length).clamp(0.0, 1.0),
                    offset,
                    length,
                }
            }
        }
    }

    /// `φ = sin(π s)`, the shape of the bow here.
    pub fn phi(&self) -> f64 {
        (std::f64::consts::PI * self.progress).sin()
    }
}

/// The whole-path recogniser.
#[derive(Clone, Debug)]
pub struct PathRecognizer {
    config: PathConfig,
    state: ReachState,
    posterior: Vec<f64>,
    /// Each object's marginal log-likelihood after the latest sample.
    log_likelihood: Vec<f64>,
    sums: Vec<Sums>,
    /// The resting samples' sum and count (their mean is the reach's start).
    rest: (Vector3<f64>, u32),
    /// Whether the hand has left its resting place in this reach.
    moving: bool,
    /// The previous sample of the reach.
    previous: Option<Vector3<f64>>,
    /// The latest moving samples (up to [`PathConfig::stop_frames`]).
    latest: VecDeque<Vector3<f64>>,
}

impl PathRecognizer {
    /// A recogniser choosing among `targets`.
    pub fn new(targets: Vec<Target>, config: PathConfig) -> PathRecognizer {
        let n = targets.len();
        let mut r = PathRecognizer {
            config,
            state: ReachState::new(targets),
            posterior: vec![0.0; n],
            log_likelihood: vec![0.0; n],
            sums: vec![Sums::default(); n],
            rest: (Vector3::zeros(), 0),
            moving: false,
            previous: None,
            latest: VecDeque::new(),
        };
        r.begin();
        r
    }

    /// The posterior over the objects after the latest sample (0 for objects done).
    pub fn posterior(&self) -> &[f64] {
        &self.posterior
    }

    /// Where the current reach started (the resting hand's mean), if a sample came.
    pub fn origin(&self) -> Option<Vector3<f64>> {
        (self.rest.1 > 0).then(|| self.rest.0 / f64::from(self.rest.1))
    }

    /// Forgets the reach: uniform posterior, no path.
    fn begin(&mut self) {
        let open = self.state.open().count().max(1) as f64;
        for i in 0..self.posterior.len() {
            self.posterior[i] = if self.state.done[i] { 0.0 } else { 1.0 / open };
        }
        self.sums.iter_mut().for_each(|s| *s = Sums::default());
        self.rest = (Vector3::zeros(), 0);
        self.moving = false;
        self.previous = None;
        self.latest.clear();
    }

    /// Whether the hand has stopped: its latest [`PathConfig::stop_frames`] moving samples
    /// all within [`PathConfig::rest_radius`] of their mean.
    fn stopped(&self) -> bool {
        let n = self.config.stop_frames;
        if n == 0 || self.latest.len() < n {
            return false;
        }
        let mean = self.latest.iter().fold(Vector3::zeros(), |a, p| a + p) / n as f64;
        self.latest
            .iter()
            .all(|p| (p - mean).norm() <= self.config.rest_radius)
    }

    /// The marginal `ln P(path | g)` of a path with these sums to a goal `length` away, up to
    /// a constant shared by all goals: the bow (spread `β = κL`) and the error of the origin
    /// (spread `origin`) integrated out, by Woodbury's identity on the rank-two covariance
    /// `σₙ²I + β²φφᵀ + origin²ψψᵀ` of each axis across the line.
    fn marginal(config: &PathConfig, sums: &Sums, length: f64, origin: f64) -> f64 {
        let n2 = (config.noise * config.noise).max(1e-12);
        let b = config.curvature * length;
        let c = origin;
        // N = σₙ²I + Λ^½ UᵀU Λ^½, and w̃ = Λ^½ Uᵀ r (one 3-vector per column).
        let (a, d, off) = (
            n2 + b * b * sums.phi2,
            n2 + c * c * sums.psi2,
            b * c * sums.phi_psi,
        );
        let det = (a * d - off * off).max(1e-300);
        let (wp, wq) = (sums.phi_offset * b, sums.psi_offset * c);
        let explained =
            (d * wp.norm_squared() - 2.0 * off * wp.dot(&wq) + a * wq.norm_squared()) / det;
        -(sums.offset2 - explained) / (2.0 * n2) - (det / (n2 * n2)).ln()
    }

    /// `ln P(path | g)` for the path `hands`, starting at `origin`, to `goal`: the closed form
    /// above, computed from scratch (for tests and tools; the recogniser keeps running sums).
    pub fn log_likelihood(
        config: &PathConfig,
        origin: &Vector3<f64>,
        goal: &Vector3<f64>,
        origin_error: f64,
        hands: &[Vector3<f64>],
    ) -> f64 {
        let mut sums = Sums::default();
        for h in hands {
            Self::add(&mut sums, &Split::new(origin, goal, h));
        }
        Self::marginal(config, &sums, (goal - origin).norm(), origin_error)
    }

    fn add(sums: &mut Sums, split: &Split) {
        let phi = split.phi();
        let psi = 1.0 - split.progress;
        sums.offset2 += split.offset.norm_squared();
        sums.phi_offset += split.offset * phi;
        sums.psi_offset += split.offset * psi;
        sums.phi2 += phi * phi;
        sums.psi2 += psi * psi;
        sums.phi_psi += phi * psi;
    }

    /// One sample of a reach whose hand is moving.
    fn update(&mut self, origin: &Vector3<f64>, hand: &Vector3<f64>) {
        let origin_error = self.config.noise / f64::from(self.rest.1.max(1)).sqrt();
        let mut best = f64::NEG_INFINITY;
        for (i, l) in self.log_likelihood.iter_mut().enumerate() {
            if self.state.done[i] {
                *l = f64::NEG_INFINITY;
                continue;
            }
            let goal = &self.state.targets[i].position;
            let split = Split::new(origin, goal, hand);
            Self::add(&mut self.sums[i], &split);
            *l = Self::marginal(&self.config, &self.sums[i], split.length, origin_error);
            best = best.max(*l);
        }
        if !best.is_finite() {
            return;
        }
        self.latest.push_back(*hand);
        while self.latest.len() > self.config.stop_frames {
            self.latest.pop_front();
        }
        if self.stopped() {
            let short = |i: usize| {
                Split::new(origin, &self.state.targets[i].position, hand).progress
                    < self.config.arrival
            };
            let open: Vec<usize> = self.state.open().collect();
            if open.iter().any(|&i| !short(i)) {
                for &i in &open {
                    if short(i) {
                        self.log_likelihood[i] = f64::NEG_INFINITY;
                    }
                }
                best = open
                    .iter()
                    .map(|&i| self.log_likelihood[i])
                    .fold(f64::NEG_INFINITY, f64::max);
            }
        }
        let mut total = 0.0;
        for (p, l) in self.posterior.iter_mut().zip(&self.log_likelihood) {
            *p = (l - best).exp();
            total += *p;
        }
        self.posterior.iter_mut().for_each(|p| *p /= total);
        if self.state.started.is_none() {
            self.state.started = self.decision(origin, hand);
        }
    }

    /// The object to decide on now, if any.
    fn decision(&self, origin: &Vector3<f64>, hand: &Vector3<f64>) -> Option<usize> {
        let c = &self.config;
        if (hand - origin).norm() < c.min_travel {
            return None;
        }
        let leader = self
            .state
            .open()
            .max_by(|&a, &b| self.posterior[a].total_cmp(&self.posterior[b]))?;
        let goal = &self.state.targets[leader].position;
        let now = Split::new(origin, goal, hand);
        let sigma = c.noise + c.curvature * now.length * now.phi();
        if now.offset.norm() > c.max_offset * sigma.max(1e-9) {
            return None;
        }
        let step = self
            .previous
            .map_or(0.0, |p| now.along - Split::new(origin, goal, &p).along);
        let next = (now.along + step.max(0.0)) / now.length.max(1e-9);
        let threshold = if next > c.deadline {
            c.late_threshold
        } else {
            c.threshold
        };
        (self.posterior[leader] >= threshold).then_some(leader)
    }
}

impl IntentRecognizer for PathRecognizer {
    fn method(&self) -> Method {
        Method::BayesPath
    }

    fn targets(&self) -> &[Target] {
        &self.state.targets
    }

    fn observe(&mut self, sample: &HandSample) -> Option<usize> {
        let hand = sample.hand;
        if self.state.origin.is_none() {
            self.begin();
            self.state.origin = Some(hand);
        }
        if !self.moving {
            match self.origin() {
                Some(rest) if (hand - rest).norm() > self.config.rest_radius => {
                    self.moving = true;
                }
                _ => {
                    self.rest.0 += hand;
                    self.rest.1 += 1;
                }
            }
        }
        if self.moving {
            if let Some(origin) = self.origin() {
                self.update(&origin, &hand);
            }
        }
        self.previous = Some(hand);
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
        self.begin();
    }

    fn restart(&mut self) {
        self.state.restart();
        self.begin();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn a_sample_splits_into_progress_and_offset() {
        let (o, g) = (Vector3::zeros(), Vector3::new(0.0, 0.4, 0.0));
        let s = Split::new(&o, &g, &Vector3::new(0.01, 0.1, 0.02));
        assert!((s.along - 0.1).abs() < 1e-12 && (s.progress - 0.25).abs() < 1e-12);
        assert!((s.offset - Vector3::new(0.01, 0.0, 0.02)).norm() < 1e-12);
        assert!((s.phi() - 0.5f64.sqrt()).abs() < 1e-12);
        // Backwards: off by the whole way moved.
        let back = Split::new(&o, &g, &Vector3::new(0.01, -0.03, 0.0));
        assert_eq!(back.progress, 0.0);
        assert!((back.offset - Vector3::new(0.01, -0.03, 0.0)).norm() < 1e-12);
        // Past the goal: the overshoot counts.
        let past = Split::new(&o, &g, &Vector3::new(0.0, 0.42, 0.01));
        assert_eq!(past.progress, 1.0);
        assert!((past.offset - Vector3::new(0.0, 0.02, 0.01)).norm() < 1e-12);
        assert!(past.phi().abs() < 1e-12);
    }

    /// The closed form against the Gaussian density with its covariance written out: per axis
    /// across the line, `σₙ²I + β²φφᵀ + c²ψψᵀ`; the closed form leaves out `N ln σₙ²` (and
    /// `N ln 2π`), shared by all goals.
    #[test]
    fn the_closed_form_is_the_marginal_of_the_bow_and_the_start() {
        let c = PathConfig::default();
        let (o, g) = (Vector3::zeros(), Vector3::new(0.0, 0.4, 0.0));
        let hands = [
            Vector3::new(0.004, 0.03, -0.002),
            Vector3::new(0.009, 0.09, 0.001),
            Vector3::new(0.013, 0.17, 0.006),
            Vector3::new(0.011, 0.26, 0.004),
            Vector3::new(0.007, 0.33, -0.001),
        ];
        let origin_error = 0.0017;
        let closed = PathRecognizer::log_likelihood(&c, &o, &g, origin_error, &hands);
        let n = hands.len();
        let split: Vec<Split> = hands.iter().map(|h| Split::new(&o, &g, h)).collect();
        let phi = DMatrix::from_fn(n, 1, |k, _| split[k].phi());
        let psi = DMatrix::from_fn(n, 1, |k, _| 1.0 - split[k].progress);
        let beta = c.curvature * 0.4;
        let sigma = DMatrix::<f64>::identity(n, n) * c.noise.powi(2)
            + &phi * phi.transpose() * beta.powi(2)
            + &psi * psi.transpose() * origin_error.powi(2);
        let inverse = sigma
            .clone()
            .try_inverse()
            .unwrap_or_else(|| DMatrix::zeros(n, n));
        let quadratic: f64 = [0, 2]
            .iter()
            .map(|&axis| {
                let r = DMatrix::from_fn(n, 1, |k, _| split[k].offset[axis]);
                (r.transpose() * &inverse * &r)[(0, 0)]
            })
            .sum();
        let direct = -quadratic / 2.0 - sigma.determinant().ln();
        let want = direct + n as f64 * c.noise.powi(2).ln();
        assert!(
            (closed - want).abs() < 1e-6 * want.abs(),
            "{closed} vs {want}"
        );
        // With no error of the start it is the bow's rank-one form.
        let b2 = beta * beta;
        let n2 = c.noise * c.noise;
        let (mut r2, mut pr, mut p2) = (0.0, Vector3::zeros(), 0.0);
        for s in &split {
            r2 += s.offset.norm_squared();
            pr += s.offset * s.phi();
            p2 += s.phi() * s.phi();
        }
        let rank_one = -(r2 - b2 * pr.norm_squared() / (n2 + b2 * p2)) / (2.0 * n2)
            - (1.0 + b2 * p2 / n2).ln();
        let closed = PathRecognizer::log_likelihood(&c, &o, &g, 0.0, &hands);
        assert!((closed - rank_one).abs() < 1e-9 * rank_one.abs());
    }

    fn two_targets() -> Vec<Target> {
        vec![
            Target::new("left", Vector3::new(-0.1, 0.4, 0.0)),
            Target::new("right", Vector3::new(0.1, 0.4, 0.0)),
        ]
    }

    #[test]
    fn the_start_is_the_resting_hand() {
        let mut r = PathRecognizer::new(two_targets(), PathConfig::default());
        assert_eq!(r.origin(), None);
        for (k, y) in [0.0, 0.006, -0.003].into_iter().enumerate() {
            assert_eq!(
                r.observe(&HandSample::new(k as f64 / 30.0, 0.0, y, 0.0)),
                None
            );
        }
        let rest = Vector3::new(0.0, 0.001, 0.0);
        assert!(r.origin().is_some_and(|o| (o - rest).norm() < 1e-12));
        // Straight ahead, between the two: the start stays, the posterior stays even.
        r.observe(&HandSample::new(0.1, 0.0, 0.05, 0.0));
        r.observe(&HandSample::new(0.13, 0.0, 0.15, 0.0));
        assert!(r.origin().is_some_and(|o| (o - rest).norm() < 1e-12));
        assert!((r.posterior()[0] - 0.5).abs() < 1e-9, "{:?}", r.posterior());
        assert_eq!(r.started(), None);
        r.restart();
        assert_eq!(r.origin(), None);
        assert_eq!(r.posterior(), &[0.5, 0.5]);
    }

    /// Early, a decision needs the high threshold; once the next frame is expected past the
    /// deadline, the late one.
    #[test]
    fn the_threshold_falls_at_the_deadline() {
        let targets = two_targets();
        let goal = targets[1].position;
        let config = PathConfig {
            threshold: 2.0, // never reached: only the deadline decides
            late_threshold: 0.5,
            deadline: 0.45,
            ..PathConfig::default()
        };
        let mut r = PathRecognizer::new(targets.clone(), config);
        assert_eq!(r.observe(&HandSample::new(0.0, 0.0, 0.0, 0.0)), None);
        // Exact samples 6 % of the way apart: at 36 % the next is expected at 42 %, at 42 %
        // at 48 % — past the deadline.
        for k in 1..=6 {
            let h = goal * (0.06 * f64::from(k));
            assert_eq!(
                r.observe(&HandSample::new(f64::from(k), h.x, h.y, h.z)),
                None
            );
        }
        let h = goal * 0.42;
        assert_eq!(r.observe(&HandSample::new(7.0, h.x, h.y, h.z)), Some(1));
        // With the default thresholds the same reach is decided early, at 0.99.
        let mut r = PathRecognizer::new(targets, PathConfig::default());
        r.observe(&HandSample::new(0.0, 0.0, 0.0, 0.0));
        let decided = (1..=7).find_map(|k| {
            let h = goal * (0.06 * f64::from(k));
            r.observe(&HandSample::new(f64::from(k), h.x, h.y, h.z))
                .map(|i| (i, k))
        });
        assert!(matches!(decided, Some((1, k)) if k < 7), "{decided:?}");
        assert!(r.posterior()[1] >= 0.99);
    }

    /// Two objects one behind the other: the hand going for the near one is on the line to
    /// the far one too, all the way; that it stops there tells them apart.
    #[test]
    fn a_hand_that_stops_short_of_an_object_is_not_going_for_it() {
        let targets = vec![
            Target::new("near", Vector3::new(0.0, 0.3, 0.0)),
            Target::new("far", Vector3::new(0.0, 0.5, 0.0)),
        ];
        let track: Vec<Vector3<f64>> =
            (0..3)
                .map(|_| Vector3::zeros())
                .chain((1..=20).map(|k| {
                    targets[0].position * super::super::reach::min_jerk(f64::from(k) / 20.0)
                }))
                .chain((0..10).map(|_| targets[0].position))
                .collect();
        let run = |config: PathConfig| {
            let mut r = PathRecognizer::new(targets.clone(), config);
            let first = track.iter().enumerate().find_map(|(k, h)| {
                r.observe(&HandSample::new(k as f64 / 30.0, h.x, h.y, h.z))
                    .map(|i| (i, k))
            });
            (first, r.posterior()[0])
        };
        // Without the rule the far object keeps some of the posterior: the near one is
        // decided only at the late threshold, frames after the hand arrived.
        let (without, near_without) = run(PathConfig {
            stop_frames: 0,
            ..PathConfig::default()
        });
        // With it: the near object, a few frames after the hand stopped there, and certain.
        let (first, near) = run(PathConfig::default());
        assert!(near_without < 0.95, "{near_without}");
        assert!(
            matches!((first, without), (Some((0, k)), Some((0, w))) if k < w),
            "{first:?} {without:?}"
        );
        assert_eq!(near, 1.0);
    }

    /// The posterior is 1 for the last object left; the hand going away from it is still no
    /// reach for it.
    #[test]
    fn the_last_object_left_must_fit() {
        let mut r = PathRecognizer::new(two_targets(), PathConfig::default());
        r.mark_done(0);
        assert_eq!(r.posterior(), &[0.0, 1.0]);
        r.observe(&HandSample::new(0.0, 0.0, 0.0, 0.0));
        for k in 1..5 {
            let y = -0.03 * f64::from(k);
            assert_eq!(r.observe(&HandSample::new(f64::from(k), 0.0, y, 0.0)), None);
        }
        assert_eq!(r.posterior(), &[0.0, 1.0]);
        r.restart();
        r.observe(&HandSample::new(5.0, 0.0, -0.12, 0.0));
        let towards = Vector3::new(0.1, 0.52, 0.0) * 0.2 + Vector3::new(0.0, -0.12, 0.0);
        assert_eq!(
            r.observe(&HandSample::new(6.0, towards.x, towards.y, towards.z)),
            Some(1)
        );
        assert!(r.status()[1].started && r.status()[0].done);
    }
}

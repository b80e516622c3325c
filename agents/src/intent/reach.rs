//! A simulated person's reaches: minimum-jerk paths from the hand to an object, at a person's
//! speed, with seeded noise in the path and in the timing; and a tracker that samples them.
//!
//! The minimum-jerk model (Flash and Hogan 1985) moves the hand along a straight line with the
//! bell-shaped speed `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`, `τ = t / T`. Real paths bow out a little:
//! each reach here bends sideways by `sin(πs)·b`, with `b` a random offset across the line
//! whose size is [`PersonConfig::curvature`] times the reach's length. Timing varies too: the
//! reach starts after a random reaction time, lasts a random time between
//! [`PersonConfig::min_duration`] and [`PersonConfig::max_duration`], and its time runs
//! unevenly (`τ + w·sin(2πτ)/2π`, which keeps it monotone for |w| < 1).

use super::{HandSample, Target};
use nalgebra::Vector3;
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The minimum-jerk position profile: the fraction of the way covered at the fraction `tau`
/// of the time (clamped to 0..=1).
pub fn min_jerk(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 - 15.0 * t + 6.0 * t * t)
}

/// One reach from a start to an end, in time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reach {
    /// Where the hand starts.
    pub from: Vector3<f64>,
    /// Where it ends (the object's centre).
    pub to: Vector3<f64>,
    /// When the hand starts moving (seconds).
    pub onset: f64,
    /// How long the motion takes (seconds, > 0).
    pub duration: f64,
    /// The sideways bend at the middle of the path (metres, across the line).
    pub bend: Vector3<f64>,
    /// The unevenness of the timing (|w| < 1).
    pub warp: f64,
}

impl Reach {
    /// A straight reach with even timing.
    pub fn straight(from: Vector3<f64>, to: Vector3<f64>, onset: f64, duration: f64) -> Reach {
        Reach {
            from,
            to,
            onset,
            duration: duration.max(1e-6),
            bend: Vector3::zeros(),
            warp: 0.0,
        }
    }

    /// When the hand arrives.
    pub fn end(&self) -> f64 {
        self.onset + self.duration
    }

    /// The fraction of the reach's time elapsed at `t` (below 0 before the onset, above 1
    /// after the end).
    pub fn fraction(&self, t: f64) -> f64 {
        (t - self.onset) / self.duration
    }

    /// Where the hand is at time `t` (at the start before the onset, at the end after it).
    pub fn position(&self, t: f64) -> Vector3<f64> {
        let tau = self.fraction(t).clamp(0.0, 1.0);
        let warped = tau
            + self.warp * (2.0 * std::f64::consts::PI * tau).sin() / (2.0 * std::f64::consts::PI);
        let s = min_jerk(warped);
        self.from + (self.to - self.from) * s + self.bend * (std::f64::consts::PI * s).sin()
    }
}

/// How a simulated person moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PersonConfig {
    /// The shortest time a reach takes (seconds).
    pub min_duration: f64,
    /// The longest time a reach takes (seconds).
    pub max_duration: f64,
    /// The shortest reaction time before a reach begins (seconds).
    pub min_onset: f64,
    /// The longest reaction time (seconds).
    pub max_onset: f64,
    /// The sideways bend's standard deviation, per axis across the line, as a fraction of the
    /// reach's length.
    pub curvature: f64,
    /// The largest unevenness of the timing (0 ≤ w < 1).
    pub max_warp: f64,
}

impl Default for PersonConfig {
    /// Reaches of 0.5–1.2 s after 0.1–0.3 s, bending by 2 % of their length (one standard
    /// deviation per axis across the line: 2.5 % on average in all), timing uneven by up to
    /// 0.3.
    fn default() -> PersonConfig {
        PersonConfig {
            min_duration: 0.5,
            max_duration: 1.2,
            min_onset: 0.1,
            max_onset: 0.3,
            curvature: 0.02,
            max_warp: 0.3,
        }
    }
}

/// A standard normal number (Box–Muller), from any seeded generator.
pub fn gaussian(rng: &mut impl Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // in (0, 1]
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// A simulated person: where their hand is, how they move, and in which order (if any) they
/// go for objects. Seeded: the same seed gives the same reaches.
#[derive(Clone, Debug)]
pub struct SimulatedPerson {
    hand: Vector3<f64>,
    config: PersonConfig,
    order: Vec<String>,
    rng: ChaCha8Rng,
}

impl SimulatedPerson {
    /// A person with the hand at `hand`, moving as `config` says, noise drawn from `seed`.
    pub fn new(hand: Vector3<f64>, config: PersonConfig, seed: u64) -> SimulatedPerson {
        SimulatedPerson {
            hand,
            config,
            order: Vec::new(),
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// The person goes for objects in this order (by name) instead of the nearest one.
    pub fn with_order(mut self, order: Vec<String>) -> SimulatedPerson {
        self.order = order;
        self
    }

    /// Where the hand is now.
    pub fn hand(&self) -> Vector3<f64> {
        self.hand
    }

    /// Puts the hand somewhere (for example where the person set an object down).
    pub fn set_hand(&mut self, at: Vector3<f64>) {
        self.hand = at;
    }

    /// The objects still to come in the given order (empty without an order).
    pub fn order(&self) -> &[String] {
        &self.order
    }

    /// The person has finished `name`: it leaves the order.
    pub fn finished(&mut self, name: &str) {
        self.order.retain(|n| n != name);
    }

    /// Which of `eligible` the person goes for next (an index into it): with an order, the
    /// first object of the order that is eligible; without, the one nearest the hand. `None`
    /// when there is none.
    pub fn choose(&self, eligible: &[Target]) -> Option<usize> {
        if self.order.is_empty() {
            (0..eligible.len()).min_by(|&a, &b| {
                let da = (eligible[a].position - self.hand).norm();
                let db = (eligible[b].position - self.hand).norm();
                da.total_cmp(&db)
            })
        } else {
            self.order
                .iter()
                .find_map(|name| eligible.iter().position(|t| &t.name == name))
        }
    }

    /// A reach from the hand to `to`, starting after a reaction time from `now`, with noise
    /// in the path and the timing. The hand is at `to` afterwards.
    pub fn reach(&mut self, to: Vector3<f64>, now: f64) -> Reach {
        let c = self.config;
        let from = self.hand;
        let onset = now + uniform(&mut self.rng, c.min_onset, c.max_onset);
        let duration = uniform(&mut self.rng, c.min_duration, c.max_duration).max(1e-3);
        let line = to - from;
        let length = line.norm();
        let bend = match line.try_normalize(1e-9) {
            None => Vector3::zeros(),
            Some(u) => {
                // Two axes across the line.
                let helper = if u.z.abs() < 0.9 {
                    Vector3::z()
                } else {
                    Vector3::x()
                };
                let a = u.cross(&helper).normalize();
                let b = u.cross(&a);
                let sd = c.curvature * length;
                a * (sd * gaussian(&mut self.rng)) + b * (sd * gaussian(&mut self.rng))
            }
        };
        let warp = uniform(&mut self.rng, -c.max_warp, c.max_warp);
        self.hand = to;
        Reach {
            from,
            to,
            onset,
            duration,
            bend,
            warp,
        }
    }
}

fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    if hi > lo {
        rng.random_range(lo..hi)
    } else {
        lo
    }
}

/// A hand tracker: samples at a fixed rate with Gaussian noise on each position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracker {
    /// Samples per second.
    pub rate_hz: f64,
    /// The standard deviation of the noise on each coordinate (metres).
    pub noise: f64,
}

impl Default for Tracker {
    /// 30 Hz (a Kinect, as in section 6.2) with 3 mm of noise.
    fn default() -> Tracker {
        Tracker {
            rate_hz: 30.0,
            noise: 0.003,
        }
    }
}

impl Tracker {
    /// The samples of `reach` from time `from` to `until` (both included when on a frame).
    pub fn sample(
        &self,
        reach: &Reach,
        from: f64,
        until: f64,
        rng: &mut impl Rng,
    ) -> Vec<HandSample> {
        let dt = 1.0 / self.rate_hz.max(1e-3);
        let mut out = Vec::new();
        let mut k = 0u32;
        loop {
            let t = from + f64::from(k) * dt;
            if t > until + 1e-9 {
                break;
            }
            let p = reach.position(t);
            let noise = Vector3::new(gaussian(rng), gaussian(rng), gaussian(rng)) * self.noise;
            out.push(HandSample { t, hand: p + noise });
            k += 1;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_jerk_profile() {
        assert_eq!(min_jerk(0.0), 0.0);
        assert_eq!(min_jerk(1.0), 1.0);
        assert!((min_jerk(0.5) - 0.5).abs() < 1e-12);
        // 10/8 − 15/16 + 6/32 = 0.5; at a third: 10/27 − 15/81 + 6/243 = 0.20988.
        assert!((min_jerk(1.0 / 3.0) - (10.0 / 27.0 - 15.0 / 81.0 + 6.0 / 243.0)).abs() < 1e-12);
        assert_eq!(min_jerk(-1.0), 0.0);
        assert_eq!(min_jerk(2.0), 1.0);
    }

    #[test]
    fn a_reach_goes_from_start_to_end_on_time() {
        let mut p = SimulatedPerson::new(Vector3::new(0.0, -0.4, 0.1), PersonConfig::default(), 3);
        let to = Vector3::new(0.1, 0.0, 0.05);
        let r = p.reach(to, 1.0);
        assert!(r.onset >= 1.1 && r.onset < 1.3);
        assert!(r.duration >= 0.5 && r.duration < 1.2);
        assert_eq!(r.position(0.0), Vector3::new(0.0, -0.4, 0.1));
        assert!((r.position(r.end()) - to).norm() < 1e-12);
        assert_eq!(p.hand(), to);
        // The bend is across the line.
        assert!(r.bend.dot(&(to - r.from)).abs() < 1e-12);
    }

    #[test]
    fn the_same_seed_gives_the_same_reach() {
        let make = |seed| {
            SimulatedPerson::new(Vector3::zeros(), PersonConfig::default(), seed)
                .reach(Vector3::new(0.3, 0.3, 0.0), 0.0)
        };
        assert_eq!(make(5), make(5));
        assert_ne!(make(5), make(6));
    }

    #[test]
    fn chooses_the_nearest_or_the_order() {
        let targets = vec![
            Target::new("far", Vector3::new(0.0, 0.5, 0.0)),
            Target::new("near", Vector3::new(0.0, 0.1, 0.0)),
        ];
        let p = SimulatedPerson::new(Vector3::zeros(), PersonConfig::default(), 1);
        assert_eq!(p.choose(&targets), Some(1));
        let mut p = p.with_order(vec!["gone".into(), "far".into(), "near".into()]);
        assert_eq!(p.choose(&targets), Some(0));
        p.finished("far");
        assert_eq!(p.choose(&targets[..1]), None);
        assert_eq!(p.choose(&targets), Some(1));
        assert_eq!(p.choose(&[]), None);
    }

    #[test]
    fn tracker_samples_at_its_rate() {
        let r = Reach::straight(Vector3::zeros(), Vector3::new(0.3, 0.0, 0.0), 0.0, 1.0);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let exact = Tracker {
            rate_hz: 10.0,
            noise: 0.0,
        };
        let s = exact.sample(&r, 0.0, 1.0, &mut rng);
        assert_eq!(s.len(), 11);
        assert!((s[5].hand.x - 0.15).abs() < 1e-12);
        assert!((s[10].hand.x - 0.3).abs() < 1e-12);
    }
}

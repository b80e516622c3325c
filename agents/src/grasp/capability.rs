//! From grasp scores and distances to activation potentials (equation 7.1), and grasp outcomes.
//!
//! Equation 7.1 of the dissertation combines a distance score and a grasp score linearly:
//! `activation_potential = w_d · distance_score + w_g · grasp_score`. The original used
//! `distance_score = 1 / distance` (singular at the object, unbounded) with `w_d = 1`,
//! `w_g = 0.001` and grasp scores of 0–100, so the grasp term was at most 0.1 against a distance
//! term of 1–5: grasp quality hardly ever decided anything. Here both terms live on `[0, 1]`:
//!
//! * [`distance_score`] is `1 / (1 + (d / D)²)` with `D` = [`DISTANCE_SCALE`] = 1 m: 1 at the
//!   object, 0.5 at 1 m, smooth, never singular, strictly decreasing;
//! * the grasp score (0–100 from [`crate::grasp::score`]) is divided by 100.
//!
//! Across a tabletop (hand 0.2–1 m from an object) the distance score spans about 0.96–0.5, so
//! with the default weights `w_d = w_g = 1` ([`Weights::default`]) a grasp that is 20 points
//! better outweighs being about 0.3 m farther away; between two equally good grasps the nearer
//! robot wins. A grasp score of 0 means the discrete filters of section 7.1.2 rejected every
//! grasp: the robot cannot do it, so whenever the grasp weight is positive the potential is 0
//! (a robot must not win an object it cannot hold by being near it). With `w_g = 0`
//! ([`Weights::distance_only`]) the potential is the distance term alone, as in the
//! dissertation's distance-only trials.

use serde::{Deserialize, Serialize};

/// The distance at which [`distance_score`] is one half, in metres.
pub const DISTANCE_SCALE: f32 = 1.0;

/// A bounded score for how near a robot's gripper is to an object: `1 / (1 + (d / D)²)` with
/// `D` = [`DISTANCE_SCALE`].
///
/// It is 1 at distance 0, in `(0, 1]` for every finite distance and strictly decreasing in it.
/// The sign of `distance` is ignored; a NaN or infinite distance scores 0.
pub fn distance_score(distance: f32) -> f32 {
    if !distance.is_finite() {
        return 0.0;
    }
    let x = distance.abs() / DISTANCE_SCALE;
    1.0 / (1.0 + x * x)
}

/// Equation 7.1 with both terms on `[0, 1]`: `w_d · distance_score + w_g · grasp_score / 100`.
///
/// `distance_score` comes from [`distance_score`], `grasp_score` (0–100, clamped; NaN counts as
/// 0) from [`crate::grasp::score`]. If `w_g > 0` and the grasp score is 0 the result is 0: the
/// robot cannot grasp the object at all (see the module docs).
pub fn activation_potential(w_d: f32, w_g: f32, distance_score: f32, grasp_score: f32) -> f32 {
    let grasp = normalised_grasp(grasp_score);
    if w_g > 0.0 && grasp <= 0.0 {
        return 0.0;
    }
    w_d * distance_score + w_g * grasp
}

/// The weights of equation 7.1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Weights {
    /// `w_d`, the weight of the distance score.
    pub distance: f32,
    /// `w_g`, the weight of the grasp score (divided by 100).
    pub grasp: f32,
}

impl Default for Weights {
    /// `w_d = 1`, `w_g = 1`: the distance-and-grasp metric (`--metric grasp`).
    fn default() -> Self {
        Self {
            distance: 1.0,
            grasp: 1.0,
        }
    }
}

impl Weights {
    /// `w_d = 1`, `w_g = 0`: the distance-only metric (`--metric distance`).
    pub fn distance_only() -> Self {
        Self {
            distance: 1.0,
            grasp: 0.0,
        }
    }

    /// [`activation_potential`] with these weights.
    pub fn potential(&self, distance_score: f32, grasp_score: f32) -> f32 {
        activation_potential(self.distance, self.grasp, distance_score, grasp_score)
    }
}

fn normalised_grasp(grasp_score: f32) -> f32 {
    if grasp_score.is_nan() {
        0.0
    } else {
        grasp_score.clamp(0.0, 100.0) / 100.0
    }
}

/// The midpoint of the success curve: a grasp of this score succeeds about half the time.
const SUCCESS_MIDPOINT: f32 = 25.0;
/// The width of the success curve's rise, in score points.
const SUCCESS_SPREAD: f32 = 5.0;

fn logistic(score: f32) -> f32 {
    1.0 / (1.0 + (-(score - SUCCESS_MIDPOINT) / SUCCESS_SPREAD).exp())
}

/// The chance that a grasp of this score (0–100) holds the object.
///
/// A logistic curve centred on 25 points with a spread of 5 points, rescaled so that it is
/// exactly 0 at score 0 (no feasible grasp: the gripper knocks the object over, as in the
/// dissertation's distance-only trials) and exactly 1 at 100:
///
/// | score | 0 | 10   | 20   | 25   | 30   | 40   | 50   | 100 |
/// |-------|---|------|------|------|------|------|------|-----|
/// | p     | 0 | 0.04 | 0.26 | 0.50 | 0.73 | 0.95 | 0.99 | 1   |
///
/// It is non-decreasing in the score. Scores are clamped to `[0, 100]`; NaN counts as 0.
pub fn success_probability(score: f32) -> f32 {
    let s = if score.is_nan() {
        0.0
    } else {
        score.clamp(0.0, 100.0)
    };
    let low = logistic(0.0);
    let high = logistic(100.0);
    ((logistic(s) - low) / (high - low)).clamp(0.0, 1.0)
}

/// Whether a grasp of this score succeeds, given a uniform random `draw` in `[0, 1)` that the
/// caller takes from the simulation's seeded generator: `draw < success_probability(score)`.
///
/// Pure and deterministic: the same score and draw always give the same answer. A score of 0
/// never succeeds and a score of 100 always does; a NaN draw never succeeds.
pub fn succeeds(score: f32, draw: f32) -> bool {
    draw < success_probability(score)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_score_is_one_at_the_object_and_one_half_at_the_scale() {
        assert_eq!(distance_score(0.0), 1.0);
        assert!((distance_score(DISTANCE_SCALE) - 0.5).abs() < 1e-6);
        assert_eq!(distance_score(-0.3), distance_score(0.3));
        assert_eq!(distance_score(f32::NAN), 0.0);
        assert_eq!(distance_score(f32::INFINITY), 0.0);
        assert!(distance_score(1e-30) <= 1.0);
    }

    #[test]
    fn grasp_quality_decides_between_robots_at_similar_distances() {
        let w = Weights::default();
        // Scenario 2's burger: PR2 91 vs Baxter 13, Baxter slightly nearer.
        let pr2 = w.potential(distance_score(0.55), 91.0);
        let baxter = w.potential(distance_score(0.50), 13.0);
        assert!(pr2 > baxter, "{pr2} vs {baxter}");
        // Distance-only: the nearer robot wins.
        let d = Weights::distance_only();
        assert!(d.potential(distance_score(0.50), 13.0) > d.potential(distance_score(0.55), 91.0));
        // Equal grasps: the nearer robot wins.
        assert!(w.potential(distance_score(0.3), 50.0) > w.potential(distance_score(0.6), 50.0));
    }

    #[test]
    fn a_robot_that_cannot_grasp_never_wins_on_distance() {
        let w = Weights::default();
        assert_eq!(w.potential(distance_score(0.0), 0.0), 0.0);
        assert!(w.potential(distance_score(5.0), 1.0) > 0.0);
        // ... but the distance-only metric ignores grasping, as in the dissertation.
        assert_eq!(Weights::distance_only().potential(1.0, 0.0), 1.0);
        assert_eq!(
            activation_potential(2.0, 3.0, 0.5, 50.0),
            2.0 * 0.5 + 3.0 * 0.5
        );
        assert_eq!(activation_potential(1.0, 1.0, 0.5, 250.0), 1.5);
        assert_eq!(activation_potential(1.0, 1.0, 0.5, f32::NAN), 0.0);
    }

    #[test]
    fn the_success_curve_has_its_documented_values() {
        assert_eq!(success_probability(0.0), 0.0);
        assert_eq!(success_probability(100.0), 1.0);
        assert!((success_probability(25.0) - 0.5).abs() < 0.01);
        assert!((success_probability(10.0) - 0.04).abs() < 0.01);
        assert!((success_probability(20.0) - 0.26).abs() < 0.01);
        assert!((success_probability(30.0) - 0.73).abs() < 0.01);
        assert!((success_probability(40.0) - 0.95).abs() < 0.01);
        assert!((success_probability(50.0) - 0.99).abs() < 0.01);
        assert_eq!(success_probability(-5.0), 0.0);
        assert_eq!(success_probability(f32::NAN), 0.0);
    }

    #[test]
    fn succeeds_compares_the_draw_with_the_probability() {
        assert!(!succeeds(0.0, 0.0));
        assert!(succeeds(100.0, 0.999_999));
        assert!(succeeds(25.0, 0.49));
        assert!(!succeeds(25.0, 0.51));
        assert!(!succeeds(90.0, f32::NAN));
    }
}

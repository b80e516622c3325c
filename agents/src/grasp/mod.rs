//! Grasp scoring from geometry: how well one robot can grasp one object, 0–100.
//!
//! This is the continuous capability metric of chapter 7 of the dissertation, computed from the
//! object's shape and pose, the robot's base pose and its [`CapabilityProfile`] instead of from a
//! point cloud and GPD. [`score`] generates candidate parallel-jaw grasps, rejects those that
//! fail a filter (among them the two discrete filters of section 7.1.2: the grasp must be
//! reachable and its orientation must be one the gripper allows), scores the others
//! continuously and reports the best. [`distance_score`], [`activation_potential`] and
//! [`succeeds`] turn scores into equation 7.1's potential and into grasp outcomes.
//!
//! # Conventions
//!
//! * World frame: metres, +z up, the table top is the plane under the object (the object's
//!   lowest point, so a knocked-over object is scored where it lies).
//! * `object_pose` is the pose of the object's centre (its centre of mass: boxes, cylinders and
//!   balls are symmetric about it). Identity rotation means standing upright as
//!   [`ObjectShape`] describes it; [`standing_pose`] builds the pose of an object standing on a
//!   table at `z = 0`.
//! * `base` is the pose of the robot's base frame (see [`crate::profile`]: origin on the robot's
//!   axis at table-top height, +x forward); the profile places the shoulder in it.
//!
//! # The model
//!
//! A candidate is an approach direction `a`, a horizontal closing direction `c ⟂ a` and a line
//! through the object along `c` at which the finger pads meet it:
//!
//! ```text
//!   seen from above, a sideways candidate          seen from the side, top-down
//!
//!            c ^   x1 (contact, normal n1)                     palm
//!              |  ___                                      +----------+
//!   palm  |    | /   \                                     |  |    |  |   t: palm to the
//!   ======|====m=|===|==> a                                |  | ## |  |   contact line
//!         |      \___/                                     |  x2##x1  | <- contact line
//!              x2 (contact, normal n2)                        |####|      fingertips never
//!   |<-t->|  m = (x1 + x2) / 2, width w = |x1 - x2|           |####|      below the table
//!                                                          ===========  table
//! ```
//!
//! Candidates, for each approach the gripper allows ([`Approach`]):
//!
//! * **Sideways**: 16 horizontal directions `a` (every 22.5°) plus those along and across the
//!   object's own horizontal axes, at 5 heights (1/6 … 5/6 of the object's height); at each, a
//!   contact line through the object's vertical axis and, if that is deeper than half a finger,
//!   one at half a finger's depth behind the near surface (a pinch of the object's end).
//! * **TopDown**: `a` straight down, 8 closing directions `c` (every 22.5° over a half turn)
//!   plus the object's own axes, contact lines through the vertical axis at the same 5 heights.
//!
//! Two parry3d ray casts along `±c` find the contacts `x1`, `x2` with their normals, a third
//! along `a` through `m` finds the near surface and so the depth. A candidate is rejected, by
//! the first filter it fails ([`Rejections`]), if: the gripper may not approach this way
//! (filter 2 of 7.1.2); a sideways approach points away from the shoulder (the arm would reach
//! around the object); the line misses the object; `w ≥ max_opening`; a contact normal lies
//! outside the friction cone (μ = 0.5, 26.6°) so the object would slip; the palm would hit the
//! object before the contacts reach the fingers (`t ≥ finger_depth`); a sideways finger would
//! hit the table; or the palm is outside the arm's reach shell (filter 1 of 7.1.2). For a
//! top-down grasp the palm stays high enough that the fingertips clear the table, which can
//! push the contact out towards the fingertips. A ball or an upright cylinder looks the same
//! from every direction, so its rays are cast once per height and the contacts turned.
//!
//! A grasp that passes scores `100 × width × friction × depth × centring × approach × reach`,
//! each term in `(0, 1]` ([`ScoreTerms`]), each 1 in comfortable conditions and falling to 0 at
//! its filter's edge, so scores fall continuously towards rejection:
//!
//! * width: `(max_opening − w) / max_opening`, full at a 20 % margin;
//! * friction: `1 − (α/φ)²` for the worse contact, α its angle to `c`, φ the cone's half-angle;
//! * depth: `(finger_depth − t) / (0.4 · finger_depth)`, full unless the contact is in the outer
//!   40 % of the fingers;
//! * centring: `1 − 0.95 · |m − centre| / R`, `R` the object's bounding radius (a grasp far from
//!   the centre of mass lets the object swing);
//! * approach: sideways, `cos β / cos 30°` for β between `a` and the horizontal direction from
//!   the shoulder to the object's centre, full within 30°; top-down, 1 (the wrist turns freely
//!   about the vertical);
//! * reach: full unless the palm is in the outer 15 % of the reach shell.
//!
//! The report's score is the best candidate's, 0 if none passes. So a ball wider than the
//! opening scores 0 (at its equator it is too wide, elsewhere its surface slopes out of the
//! friction cone — strictly so once its diameter exceeds `max_opening / cos φ`, about 1.12 ×
//! the opening; a ball just wider than the opening can at best be pinched off-centre near its
//! cap, which scores below 15); a thin upright bar scores high sideways and low top-down (only its top end
//! is within a finger's depth, far from its centre of mass); a flat wide box is graspable only
//! from the top across its narrow side (sideways fingers would hit the table).
//!
//! Limitations: one contact line per candidate (the fingers' own width and the object's
//! widest section between palm and contacts are not checked), no other objects (clutter) and
//! no inverse kinematics beyond the reach shell.
//!
//! # Example
//!
//! ```
//! use grove_agents::grasp::{self, standing_pose};
//! use grove_agents::profile::CapabilityProfile;
//! use grove_agents::shape::ObjectShape;
//! use nalgebra::Isometry3;
//!
//! let bar = ObjectShape::Cylinder { radius: 0.01, height: 0.2 };
//! let object = standing_pose(&bar, 0.55, -0.19, 0.0);
//! let base = Isometry3::identity();
//!
//! let pr2 = grasp::score(&bar, &object, &base, &CapabilityProfile::pr2());
//! let baxter = grasp::score(&bar, &object, &base, &CapabilityProfile::baxter());
//! assert!(pr2.score > 80.0 && baxter.score < pr2.score / 2.0);
//! assert_eq!(pr2.candidates, pr2.feasible + pr2.rejected.total());
//!
//! // Equation 7.1 with bounded terms; the world draws the outcome from its seeded generator.
//! let potential = grasp::activation_potential(1.0, 1.0, grasp::distance_score(0.4), pr2.score);
//! assert!(potential > 1.0);
//! assert!(grasp::succeeds(pr2.score, 0.9));
//! ```

mod candidates;
pub mod capability;

pub use capability::{
    activation_potential, distance_score, succeeds, success_probability, Weights, DISTANCE_SCALE,
};

use crate::profile::{Approach, CapabilityProfile};
use crate::shape::ObjectShape;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;

/// The friction coefficient between finger pads and objects (rubber on plastic or wood).
pub const FRICTION_COEFFICIENT: f32 = 0.5;

/// The pose of an object standing upright on a table whose top is at `z = 0`, its centre above
/// `(x, y)` and turned by `yaw` radians about the vertical.
pub fn standing_pose(shape: &ObjectShape, x: f32, y: f32, yaw: f32) -> Isometry3<f32> {
    Isometry3::from_parts(
        Translation3::new(x, y, shape.height() / 2.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
    )
}

/// How well a robot with `profile`, its base at `base`, can grasp an object of `shape` at
/// `object_pose` (see the module docs for the conventions and the model).
///
/// Pure and allocation-light; well under a millisecond per call. An object with a non-positive
/// or non-finite size gets an empty report (score 0, no candidates).
pub fn score(
    shape: &ObjectShape,
    object_pose: &Isometry3<f32>,
    base: &Isometry3<f32>,
    profile: &CapabilityProfile,
) -> GraspReport {
    candidates::evaluate(shape, object_pose, base, profile)
}

/// The outcome of [`score`]: the best grasp and what happened to every candidate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraspReport {
    /// The best candidate's score, 0–100; 0 exactly when no candidate passed the filters.
    pub score: f32,
    /// The best candidate, if any passed the filters (the first of equal scores).
    pub best: Option<Grasp>,
    /// How many candidates were considered (`feasible + rejected.total()`).
    pub candidates: usize,
    /// How many candidates passed every filter.
    pub feasible: usize,
    /// How many candidates each filter rejected.
    pub rejected: Rejections,
}

impl GraspReport {
    fn empty() -> Self {
        Self {
            score: 0.0,
            best: None,
            candidates: 0,
            feasible: 0,
            rejected: Rejections::default(),
        }
    }
}

/// One feasible grasp, in world coordinates.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Grasp {
    /// How the gripper comes in.
    pub approach: Approach,
    /// The unit direction in which the palm moves towards the object (`a`).
    pub direction: Vector3<f32>,
    /// The unit direction along which the fingers close (`c`, horizontal).
    pub closing: Vector3<f32>,
    /// Where the finger pads touch the object: on the `+closing` side, then the `−closing` side.
    pub contacts: [Point3<f32>; 2],
    /// The midpoint of the contacts.
    pub centre: Point3<f32>,
    /// The distance between the contacts, in metres.
    pub width: f32,
    /// The distance from the palm to the contact line along the approach, in metres.
    pub depth: f32,
    /// The gripper's pose: origin at the palm centre, x axis along `direction` (approach), y axis
    /// along `closing`, z = x × y (GPD's approach / binormal / axis convention).
    pub pose: Isometry3<f32>,
    /// This grasp's score, 0–100.
    pub score: f32,
    /// The factors of the score.
    pub terms: ScoreTerms,
}

/// The continuous factors of a grasp's score, each in `(0, 1]` (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ScoreTerms {
    /// Margin between the object's width and the gripper's opening.
    pub width: f32,
    /// How close the contact normals are to the closing direction.
    pub friction: f32,
    /// How far the contacts are from the fingertips.
    pub depth: f32,
    /// How close the grasp is to the object's centre of mass.
    pub centring: f32,
    /// How well the approach suits the arm's position.
    pub approach: f32,
    /// How far the palm is inside the reach shell.
    pub reach: f32,
}

impl ScoreTerms {
    /// The score these terms give, `100 × ∏ terms`.
    pub fn score(&self) -> f32 {
        100.0 * self.width * self.friction * self.depth * self.centring * self.approach * self.reach
    }
}

/// How many candidates each filter rejected; a candidate counts under the first filter it fails,
/// in the order of the fields.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Rejections {
    /// The gripper may not approach this way (orientation filter of section 7.1.2). Counted
    /// once per direction and height; no geometry is computed for them.
    pub approach: usize,
    /// A sideways approach points away from the arm's shoulder (the arm would have to reach
    /// around the object). Counted once per direction and height, before any geometry.
    pub facing_away: usize,
    /// The contact line misses the object.
    pub no_contact: usize,
    /// The object is at least as wide as the gripper's opening there.
    pub too_wide: usize,
    /// A contact normal lies outside the friction cone: the object would slip out.
    pub slips: usize,
    /// The palm would hit the object before the contacts reach the fingers.
    pub too_deep: usize,
    /// A finger would hit the table.
    pub table: usize,
    /// The palm is outside the arm's reach (reachability filter of section 7.1.2).
    pub out_of_reach: usize,
}

impl Rejections {
    /// All rejected candidates.
    pub fn total(&self) -> usize {
        self.approach
            + self.facing_away
            + self.no_contact
            + self.too_wide
            + self.slips
            + self.too_deep
            + self.table
            + self.out_of_reach
    }
}

//! A simulated robot's body: what one robot perceives of the [`World`] and how its arm moves
//! in it. Implements the framework's [`Body`], the same interface a real robot implements.
//!
//! Motions take `distance / arm_speed` seconds of (virtual) time; closing and opening the
//! gripper take [`GRIP_SECONDS`](crate::world::GRIP_SECONDS).

use crate::grasp;
use crate::world::{lock, GripFailure, SharedWorld, World, GRIP_SECONDS};
use grove_framework::runtime::{Body, BodyError, BoxFuture, Capability};
use grove_framework::task::{Leaf, ROBOT_TARGET};
use nalgebra::{Point3, Vector3};
use std::time::Duration;

/// Gap left between objects put next to each other, in metres.
const GAP: f32 = 0.02;

/// One simulated robot's body.
#[derive(Clone)]
pub struct SimBody {
    world: SharedWorld,
    robot: usize,
}

impl SimBody {
    /// The body of robot `robot` of `world`.
    pub fn new(world: SharedWorld, robot: usize) -> SimBody {
        SimBody { world, robot }
    }

    /// The robot's index in the world.
    pub fn robot(&self) -> usize {
        self.robot
    }

    async fn wait(seconds: f32) {
        if seconds > 0.0 && seconds.is_finite() {
            tokio::time::sleep(Duration::from_secs_f32(seconds)).await;
        }
    }
}

/// Where an object of half-height `half` goes in `relation` to `target` (its centre and shape),
/// seen from a robot standing at `viewer`. `None` for a relation the world does not know.
///
/// Relations: `on`, `onto`, `on+top+of`, `in`, `into`, `inside`, `over`, `above`, `upon`
/// (on top); `next+to`, `beside`, `by`, `near`, `adjacent+to`, `at`, `with`, `to` (beside, on
/// the far side from the robot's left); `in+front+of`, `before` (between it and the robot);
/// `behind`, `beyond` (past it); `left+of`, `to+the+left+of` / `right+of` ... (beside it on
/// that side); `under`, `below`, `beneath` (beside it: nothing goes under a solid object). A
/// slot suffix `_l` / `_r` shifts the spot a little to the left or right.
pub fn placement(
    relation: &str,
    target: Point3<f32>,
    target_shape: &crate::shape::ObjectShape,
    half: f32,
    viewer: Point3<f32>,
) -> Option<Point3<f32>> {
    let (base, slot) = match relation.rsplit_once('_') {
        Some((b, "l")) => (b, -1.0),
        Some((b, "r")) => (b, 1.0),
        _ => (relation, 0.0),
    };
    let extent = horizontal_extent(target_shape);
    let toward = {
        let v = Vector3::new(viewer.x - target.x, viewer.y - target.y, 0.0);
        if v.norm() > 1e-6 {
            v.normalize()
        } else {
            Vector3::new(0.0, -1.0, 0.0)
        }
    };
    let left = Vector3::new(-toward.y, toward.x, 0.0);
    let side = extent + half + GAP;
    let top = target.z + target_shape.height() / 2.0 + half;
    let on_table = half;
    let p = match base {
        "on" | "onto" | "on+top+of" | "in" | "into" | "inside" | "over" | "above" | "upon"
        | "on+to" | "across" => Point3::new(target.x, target.y, top),
        "next+to" | "beside" | "by" | "near" | "adjacent+to" | "at" | "with" | "to" | "against"
        | "along" | "alongside" | "around" | "close+to" => {
            let q = target - left * side;
            Point3::new(q.x, q.y, on_table)
        }
        "in+front+of" | "before" | "toward" | "towards" => {
            let q = target + toward * side;
            Point3::new(q.x, q.y, on_table)
        }
        "behind" | "beyond" | "past" | "after" => {
            let q = target - toward * side;
            Point3::new(q.x, q.y, on_table)
        }
        "left+of" | "to+the+left+of" | "on+the+left+of" => {
            let q = target + left * side;
            Point3::new(q.x, q.y, on_table)
        }
        "right+of" | "to+the+right+of" | "on+the+right+of" => {
            let q = target - left * side;
            Point3::new(q.x, q.y, on_table)
        }
        "under" | "below" | "beneath" | "underneath" | "between" | "among" | "out+of" | "off"
        | "from" | "away+from" => {
            let q = target - left * (side + 0.05);
            Point3::new(q.x, q.y, on_table)
        }
        _ => return None,
    };
    let shift = left * (slot * (extent * 0.5));
    Some(p + shift)
}

fn horizontal_extent(shape: &crate::shape::ObjectShape) -> f32 {
    use crate::shape::ObjectShape;
    match *shape {
        ObjectShape::Box { size } => size[0].max(size[1]) / 2.0,
        ObjectShape::Cylinder { radius, .. } => radius,
        ObjectShape::Ball { radius } => radius,
    }
}

impl SimBody {
    fn destination_in(&self, w: &World, leaf: &Leaf) -> Option<Point3<f32>> {
        let spot = self.spot_in(w, leaf)?;
        w.reaches(self.robot, &spot).then_some(spot)
    }

    /// Where `leaf`'s object goes, within this robot's reach or not.
    fn spot_in(&self, w: &World, leaf: &Leaf) -> Option<Point3<f32>> {
        let o = w.object(&leaf.object)?;
        let half = w.objects[o].shape.height() / 2.0;
        let spot = match &leaf.target {
            None => w.objects[o].goal?,
            Some(place) if place.target == ROBOT_TARGET => {
                // Hand over in front of this robot.
                let r = &w.robots[self.robot];
                let p = r.base * Point3::new(0.35, 0.0, 0.0);
                Point3::new(p.x, p.y, half)
            }
            Some(place) => {
                let t = w.object(&place.target)?;
                let target = &w.objects[t];
                let viewer = w.robots[self.robot].base * Point3::origin();
                placement(
                    &place.relation,
                    Point3::from(target.pose.translation.vector),
                    &target.shape,
                    half,
                    viewer,
                )?
            }
        };
        Some(spot)
    }
}

impl Body for SimBody {
    fn capability(&self, object: &str) -> Option<Capability> {
        let mut w = lock(&self.world);
        let o = w.object(object)?;
        if w.objects[o].held_by.is_some_and(|r| r != self.robot) || w.person_holds(o) {
            return Some(Capability {
                distance_score: 0.0,
                grasp_score: 0.0,
                reachable: false,
            });
        }
        let at = Point3::from(w.objects[o].pose.translation.vector);
        let distance = (at - w.robots[self.robot].gripper).norm();
        let reachable = w.reaches(self.robot, &at);
        // Always perceived; whether it counts is the behaviour's weights' business.
        let grasp_score = w.grasp_score(self.robot, o);
        Some(Capability {
            distance_score: f64::from(grasp::distance_score(distance)),
            grasp_score: f64::from(grasp_score / 100.0),
            reachable,
        })
    }

    /// As [`Body::capability`] with the gripper at the object: the distance score is 1, the
    /// grasp score and reach are those of the object where it lies (they do not depend on the
    /// arm), so potentials built from it bound every potential the arm's motion can give.
    fn best_capability(&self, object: &str) -> Option<Capability> {
        let mut cap = self.capability(object)?;
        if cap.reachable || cap.grasp_score > 0.0 {
            cap.distance_score = 1.0;
        }
        Some(cap)
    }

    /// The simulator's outcome model: the chance its grasp score gives
    /// ([`grasp::success_probability`]); 0 for an object another robot or the person holds.
    fn grasp_chance(&self, object: &str) -> Option<f64> {
        let mut w = lock(&self.world);
        let o = w.object(object)?;
        if w.objects[o].held_by.is_some_and(|r| r != self.robot) || w.person_holds(o) {
            return Some(0.0);
        }
        let score = w.grasp_score(self.robot, o);
        Some(f64::from(grasp::success_probability(score)))
    }

    fn locate(&self, object: &str) -> Option<Point3<f32>> {
        let w = lock(&self.world);
        let o = w.object(object)?;
        Some(Point3::from(w.objects[o].pose.translation.vector))
    }

    fn destination(&self, leaf: &Leaf) -> Option<Point3<f32>> {
        let w = lock(&self.world);
        self.destination_in(&w, leaf)
    }

    fn belongs(&self, leaf: &Leaf) -> Option<Point3<f32>> {
        let w = lock(&self.world);
        self.spot_in(&w, leaf)
    }

    fn hold_pose(&self, object: &str) -> Option<Point3<f32>> {
        let w = lock(&self.world);
        let o = w.object(object)?;
        let p = Point3::from(w.objects[o].pose.translation.vector);
        Some(p + Vector3::new(0.0, 0.0, 0.05))
    }

    fn move_to(&self, to: Point3<f32>) -> BoxFuture<'_, Result<(), BodyError>> {
        Box::pin(async move {
            let seconds = {
                let w = lock(&self.world);
                if !w.reaches(self.robot, &to) {
                    return Err(BodyError::Unreachable(format!(
                        "({:.2}, {:.2}, {:.2})",
                        to.x, to.y, to.z
                    )));
                }
                let r = &w.robots[self.robot];
                (to - r.gripper).norm() / r.profile.arm_speed * w.slowdown(self.robot)
            };
            SimBody::wait(seconds).await;
            lock(&self.world).move_gripper(self.robot, to);
            Ok(())
        })
    }

    fn close_gripper(&self, object: &str) -> BoxFuture<'_, Result<(), BodyError>> {
        let object = object.to_string();
        Box::pin(async move {
            SimBody::wait(GRIP_SECONDS).await;
            let mut w = lock(&self.world);
            let o = w
                .object(&object)
                .ok_or_else(|| BodyError::UnknownObject(object.clone()))?;
            match w.grip(self.robot, o) {
                Ok(()) => Ok(()),
                Err(GripFailure::Slipped) => Err(BodyError::GraspFailed { object }),
                Err(GripFailure::NotThere) => Err(BodyError::Other(format!(
                    "the gripper is not at {object} (it moved)"
                ))),
                Err(GripFailure::Taken) => Err(BodyError::Other(format!(
                    "{object} is held by another robot"
                ))),
            }
        })
    }

    fn open_gripper(&self) -> BoxFuture<'_, Result<(), BodyError>> {
        Box::pin(async move {
            SimBody::wait(GRIP_SECONDS).await;
            lock(&self.world).release(self.robot);
            Ok(())
        })
    }

    /// The robot died: its gripper lets go at once, and what it held rests where it is.
    fn halt(&self) {
        lock(&self.world).release(self.robot);
    }
}

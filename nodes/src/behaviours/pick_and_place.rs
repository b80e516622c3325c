//! PickAndPlace: the dissertation's eight-step behaviour.
//!
//! Steps, each an event (`above_pick`, `pick`, `close`, `above_pick`, `above_place`, `place`,
//! `open`, `above_place`): move above the object, down to it, close the gripper, lift, move
//! above the destination, down, open, lift. Each motion takes the time the body says
//! (distance / arm speed in the simulator).
//!
//! Potential (equation 7.1 with a bounded distance score): `w_d · distance_score + w_g ·
//! grasp_score`, both in `[0, 1]`; 0 when the object is out of reach, or (when grasp counts,
//! `w_g > 0`) when no grasp is possible.

use grove_framework::runtime::{Act, Behaviour, Body, BodyError, BoxFuture, Failure, Outcome};
use grove_framework::task::Leaf;
use nalgebra::{Point3, Vector3};

/// Height above an object or spot from which the gripper approaches it, in metres.
pub const HOVER: f32 = 0.15;

/// How much distance and grasp quality count in an agent's fitness (equation 7.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weights {
    /// Weight of the bounded distance score.
    pub distance: f64,
    /// Weight of the grasp score; 0 allocates by distance alone.
    pub grasp: f64,
}

impl Default for Weights {
    /// Distance and grasp count equally.
    fn default() -> Weights {
        Weights {
            distance: 1.0,
            grasp: 1.0,
        }
    }
}

/// The fitness of `body` for acting on `object`, by `weights`; 0 when it cannot.
pub fn fitness(weights: Weights, object: &str, body: &dyn Body) -> f64 {
    let Some(cap) = body.capability(object) else {
        return 0.0;
    };
    if !cap.reachable || (weights.grasp > 0.0 && cap.grasp_score <= 0.0) {
        return 0.0;
    }
    weights.distance * cap.distance_score + weights.grasp * cap.grasp_score
}

/// The fitness of `body` for `object` weighed by the chance that its grasp holds (the body's
/// outcome model; a body that cannot tell counts as sure), when grasp quality counts
/// (`w_g > 0`); the plain [`fitness`] under distance alone.
pub fn expected_fitness(weights: Weights, object: &str, body: &dyn Body) -> f64 {
    let f = fitness(weights, object, body);
    if weights.grasp > 0.0 && f > 0.0 {
        f * body.grasp_chance(object).unwrap_or(1.0)
    } else {
        f
    }
}

/// The chance that `body` carries out a leaf on `object` if it tries (0 when its fitness is 0),
/// when grasp quality counts; `None` under distance alone, where nobody defers.
pub fn chance(weights: Weights, object: &str, body: &dyn Body) -> Option<f64> {
    if weights.grasp <= 0.0 {
        return None;
    }
    if fitness(weights, object, body) <= 0.0 {
        return Some(0.0);
    }
    Some(body.grasp_chance(object).unwrap_or(1.0))
}

/// An upper bound on [`expected_fitness`] wherever the arm is: the same with the body's
/// [`Body::best_capability`]; `None` when the body cannot tell.
pub fn fitness_bound(weights: Weights, object: &str, body: &dyn Body) -> Option<f64> {
    let cap = body.best_capability(object)?;
    if !cap.reachable || (weights.grasp > 0.0 && cap.grasp_score <= 0.0) {
        return Some(0.0);
    }
    let f = weights.distance * cap.distance_score + weights.grasp * cap.grasp_score;
    Some(if weights.grasp > 0.0 {
        f * body.grasp_chance(object).unwrap_or(1.0)
    } else {
        f
    })
}

/// The pick-and-place behaviour.
#[derive(Clone, Copy, Debug, Default)]
pub struct PickAndPlace {
    /// The fitness weights.
    pub weights: Weights,
}

impl PickAndPlace {
    /// A pick-and-place with these weights.
    pub fn new(weights: Weights) -> PickAndPlace {
        PickAndPlace { weights }
    }
}

pub(crate) fn above(p: Point3<f32>) -> Point3<f32> {
    p + Vector3::new(0.0, 0.0, HOVER)
}

pub(crate) fn failed(e: BodyError) -> Outcome {
    Outcome::failed(e)
}

/// How close to its destination an object must rest for a pick-and-place to count as done in
/// the world (metres).
const PLACED_WITHIN: f32 = 0.02;

/// Picks `object` up: above it, down, close, back up (four steps).
pub(crate) async fn pick(act: &Act, object: &str) -> Result<(), BodyError> {
    let at = act
        .body
        .locate(object)
        .ok_or_else(|| BodyError::UnknownObject(object.to_string()))?;
    act.body.move_to(above(at)).await?;
    act.step("above_pick");
    act.body.move_to(at).await?;
    act.step("pick");
    act.body.close_gripper(object).await?;
    act.step("close");
    act.body.move_to(above(at)).await?;
    act.step("above_pick");
    Ok(())
}

/// Puts what the gripper holds down at `to`: above it, down, open, back up (four steps).
pub(crate) async fn put(act: &Act, to: Point3<f32>) -> Result<(), BodyError> {
    act.body.move_to(above(to)).await?;
    act.step("above_place");
    act.body.move_to(to).await?;
    act.step("place");
    act.body.open_gripper().await?;
    act.step("open");
    act.body.move_to(above(to)).await?;
    act.step("above_place");
    Ok(())
}

impl Behaviour for PickAndPlace {
    fn potential(&self, leaf: &Leaf, body: &dyn Body) -> f64 {
        if body.destination(leaf).is_none() {
            return 0.0;
        }
        expected_fitness(self.weights, &leaf.object, body)
    }

    fn potential_bound(&self, leaf: &Leaf, body: &dyn Body) -> Option<f64> {
        let bound = fitness_bound(self.weights, &leaf.object, body)?;
        if body.destination(leaf).is_none() {
            return Some(0.0);
        }
        Some(bound)
    }

    fn ability(&self, leaf: &Leaf, body: &dyn Body) -> Option<f64> {
        if body.destination(leaf).is_none() {
            return (self.weights.grasp > 0.0).then_some(0.0);
        }
        chance(self.weights, &leaf.object, body)
    }

    fn achieved(&self, leaf: &Leaf, body: &dyn Body) -> bool {
        match (body.locate(&leaf.object), body.belongs(leaf)) {
            (Some(at), Some(to)) => (at - to).norm() <= PLACED_WITHIN,
            _ => false,
        }
    }

    fn perform(&self, act: Act) -> BoxFuture<'static, Outcome> {
        Box::pin(async move {
            let object = act.leaf.object.clone();
            let Some(to) = act.body.destination(&act.leaf) else {
                return Outcome::Failed(Failure::Unable(format!("nowhere to put {object}")));
            };
            if let Err(e) = pick(&act, &object).await {
                // Let go of anything half-grasped before giving the leaf up.
                let _ = act.body.open_gripper().await;
                return failed(e);
            }
            match put(&act, to).await {
                Ok(()) => Outcome::Done,
                Err(e) => failed(e),
            }
        })
    }
}

//! HOLD: pick an object up and keep it in place while the team works on it.
//!
//! Steps: the four pick steps, then `hold` (move to the hold pose, or stay above the pick spot
//! if the arm cannot reach it), then the behaviour reports `holding` and waits — the agent
//! stays working, and takes no other leaf — until its WHILE says the action is done; then the
//! four put steps (to the object's destination, or back where it was). A put that fails lets
//! go of the object first, so that another try finds it free.

use super::pick_and_place::{chance, expected_fitness, failed, fitness_bound, pick, put, Weights};
use grove_framework::runtime::{Act, Behaviour, Body, BodyError, BoxFuture, Outcome};
use grove_framework::task::Leaf;

/// The hold behaviour.
#[derive(Clone, Copy, Debug, Default)]
pub struct Hold {
    /// The fitness weights.
    pub weights: Weights,
}

impl Hold {
    /// A hold with these weights.
    pub fn new(weights: Weights) -> Hold {
        Hold { weights }
    }
}

impl Behaviour for Hold {
    fn potential(&self, leaf: &Leaf, body: &dyn Body) -> f64 {
        expected_fitness(self.weights, &leaf.object, body)
    }

    fn potential_bound(&self, leaf: &Leaf, body: &dyn Body) -> Option<f64> {
        fitness_bound(self.weights, &leaf.object, body)
    }

    fn ability(&self, leaf: &Leaf, body: &dyn Body) -> Option<f64> {
        chance(self.weights, &leaf.object, body)
    }

    fn holds(&self) -> bool {
        true
    }

    fn perform(&self, mut act: Act) -> BoxFuture<'static, Outcome> {
        Box::pin(async move {
            let object = act.leaf.object.clone();
            let Some(start) = act.body.locate(&object) else {
                return Outcome::failed(BodyError::UnknownObject(object));
            };
            if let Err(e) = pick(&act, &object).await {
                let _ = act.body.open_gripper().await;
                return failed(e);
            }
            // The hold pose, if the arm gets there; otherwise it holds the object where the
            // lift left it (failing here would leave the object in a gripper that gave its
            // leaf up, where nobody could pick it again).
            if let Some(pose) = act.body.hold_pose(&object) {
                let _ = act.body.move_to(pose).await;
            }
            act.step("hold");
            act.holding();
            act.released().await;
            let to = act.body.destination(&act.leaf).unwrap_or(start);
            match put(&act, to).await {
                Ok(()) => Outcome::Done,
                Err(e) => {
                    // Let go, so that whoever tries again finds the object free.
                    let _ = act.body.open_gripper().await;
                    failed(e)
                }
            }
        })
    }
}

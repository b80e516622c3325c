//! The collision question of section 6.1.3: a robot and its person went for the same leaf, and
//! the robot asks who takes it.
//!
//! ```text
//! "It appears that you are going to grab the cup. Should I grab the cup?"
//!     yes → "Alright, I will place the cup."              → the robot goes on, the person
//!                                                            moves to another object
//!     no  → "Okay, then please place the cup. Thank you." → the robot stops (its node back
//!                                                            to active), the person finishes
//! ```
//!
//! [`Collision`] is a pure [`Flow`]; run it with [`talk`](crate::person::talk).

use crate::person::{spoken, Answer, Flow, Turn};
use serde::{Deserialize, Serialize};

/// Who takes the leaf both went for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CollisionOutcome {
    /// The robot carries on with the leaf; the person goes for another object.
    RobotGoesOn,
    /// The robot stops (its node back to `active`, its arm withdrawn) and the person finishes
    /// the leaf.
    PersonFinishes,
}

/// The collision dialogue over one object.
#[derive(Clone, Debug)]
pub struct Collision {
    object: String,
    outcome: Option<CollisionOutcome>,
}

impl Collision {
    /// The dialogue for a collision over the leaf acting on `object`.
    pub fn new(object: &str) -> Collision {
        Collision {
            object: object.to_string(),
            outcome: None,
        }
    }

    /// The outcome, once settled.
    pub fn outcome(&self) -> Option<CollisionOutcome> {
        self.outcome
    }
}

impl Flow for Collision {
    type Outcome = CollisionOutcome;

    fn start(&mut self) -> Turn<CollisionOutcome> {
        if let Some(outcome) = self.outcome {
            return Turn::End {
                say: Vec::new(),
                outcome,
            };
        }
        let o = spoken(&self.object);
        Turn::Ask(format!(
            "It appears that you are going to grab {o}. Should I grab {o}?"
        ))
    }

    /// After the end, an answer changes nothing.
    fn answer(&mut self, answer: Answer) -> Turn<CollisionOutcome> {
        if let Some(outcome) = self.outcome {
            return Turn::End {
                say: Vec::new(),
                outcome,
            };
        }
        let o = spoken(&self.object);
        let (outcome, line) = match answer {
            Answer::Yes => (
                CollisionOutcome::RobotGoesOn,
                format!("Alright, I will place {o}."),
            ),
            Answer::No => (
                CollisionOutcome::PersonFinishes,
                format!("Okay, then please place {o}. Thank you."),
            ),
        };
        self.outcome = Some(outcome);
        Turn::End {
            say: vec![line],
            outcome,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yes_lets_the_robot_go_on_and_no_stops_it() {
        for (answer, want) in [
            (Answer::Yes, CollisionOutcome::RobotGoesOn),
            (Answer::No, CollisionOutcome::PersonFinishes),
        ] {
            let mut c = Collision::new("cup");
            assert!(matches!(c.start(), Turn::Ask(_)));
            let Turn::End { outcome, .. } = c.answer(answer) else {
                panic!("one question only");
            };
            assert_eq!(outcome, want);
            assert_eq!(c.outcome(), Some(want));
        }
    }
}

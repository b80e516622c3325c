//! The fault-recovery dialogue of figure 5.3 (section 5.1.2): the robot tells its person what
//! went wrong and, by at most two yes/no questions, settles how the leaf gets finished.
//!
//! The flow has two checks, both properties of the [`IssueKind`]:
//! 1. *Human collaboration required?* ([`IssueKind::collaboration_required`]) — yes for
//!    `positioning`: the robot asks for help and takes no answer → `collab_finish`.
//! 2. *Should the robot complete the task now?* ([`IssueKind::robot_finishes_now`]) — asked
//!    after the person agreed to help the robot: yes for `unreachable` (the person handed the
//!    object over) → `robot_finish`; no for `missed`/`dropped` (the object goes back to where
//!    it was) → `robot_retry`.
//!
//! Otherwise the robot asks whether the person will finish it: yes → `human_finish`, no →
//! `robot_retry`. Every path, as CONTRACTS.md lists them:
//!
//! ```text
//! missed / dropped:  "… Should I try again?"   yes → robot_retry
//!                                                no → "Will you place …?" yes → human_finish
//!                                                                         no  → robot_retry
//! unreachable:       "… Can you hand it to me?" yes → robot_finish
//!                                                no → "Will you place …?" yes → human_finish
//!                                                                         no  → robot_retry
//! positioning:       asks for help, no answer → collab_finish
//! ```
//!
//! [`Recovery`] is the pure state machine (a [`Flow`]); run it over a person with
//! [`talk`](crate::person::talk).

use crate::person::{spoken, Answer, Flow, Turn};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// What a fault monitor found wrong with the leaf being worked on (section 5.1.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IssueKind {
    /// The object was lost during the pick (steps 1–4): the gripper missed it.
    Missed,
    /// The object was lost after it was picked (steps 4–5): the gripper dropped it.
    Dropped,
    /// The object is out of the robot's reach (checked before step 1).
    Unreachable,
    /// The object needs the person's hand to be aligned as it is placed (step 5).
    Positioning,
}

impl IssueKind {
    /// Every issue kind.
    pub const ALL: [IssueKind; 4] = [
        IssueKind::Missed,
        IssueKind::Dropped,
        IssueKind::Unreachable,
        IssueKind::Positioning,
    ];

    /// The kind's name in the trace (`"issue":"dropped"`).
    pub fn as_str(self) -> &'static str {
        match self {
            IssueKind::Missed => "missed",
            IssueKind::Dropped => "dropped",
            IssueKind::Unreachable => "unreachable",
            IssueKind::Positioning => "positioning",
        }
    }

    /// Figure 5.3's first check: must the person and the robot work together at the same time
    /// to finish the leaf? Then the robot asks for help and expects no answer.
    pub fn collaboration_required(self) -> bool {
        matches!(self, IssueKind::Positioning)
    }

    /// Figure 5.3's second check: once the person agreed to help the robot, should the robot
    /// finish the leaf now (it holds the object: it was handed over) rather than retry later
    /// (the object is put back where it was)?
    pub fn robot_finishes_now(self) -> bool {
        matches!(self, IssueKind::Unreachable)
    }

    /// Whether the issue stops the robot until a resolution comes (a major fault): all but
    /// `positioning`, for which the robot goes on, slowly, while the person aligns the object.
    pub fn pauses_robot(self) -> bool {
        !matches!(self, IssueKind::Positioning)
    }

    /// Whether the arm goes to a neutral pose to wait for the resolution (`missed`, `dropped`).
    pub fn arm_to_neutral(self) -> bool {
        matches!(self, IssueKind::Missed | IssueKind::Dropped)
    }

    /// The robot's opening sentence: what went wrong with `object`.
    fn explain(self, object: &str) -> String {
        let o = spoken(object);
        match self {
            IssueKind::Missed => format!("I missed {o}."),
            IssueKind::Dropped => format!("I dropped {o}."),
            IssueKind::Unreachable => format!("I cannot reach {o}."),
            IssueKind::Positioning => format!("I need help to place {o}."),
        }
    }

    /// The question whether the person will let the robot finish (first question).
    fn robot_question(self) -> &'static str {
        match self {
            IssueKind::Unreachable => "Can you hand it to me?",
            _ => "Should I try again?",
        }
    }

    /// What the person should do for the robot to finish on its own (after a first `yes`).
    fn reset_instruction(self, object: &str) -> String {
        let o = spoken(object);
        match self {
            IssueKind::Unreachable => format!("Please hand me {o}."),
            _ => format!("Please put {o} back where it was."),
        }
    }
}

impl fmt::Display for IssueKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for IssueKind {
    type Err = String;

    /// Reads a kind by its trace name; the error lists the names.
    fn from_str(s: &str) -> Result<IssueKind, String> {
        IssueKind::ALL
            .into_iter()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| {
                format!(
                    "`{s}` is not an issue; expected missed, dropped, unreachable or positioning"
                )
            })
    }
}

/// How a recovery dialogue settled the leaf (section 5.1.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Resolution {
    /// The leaf is deactivated (back to its state before activation) and tried again later.
    RobotRetry,
    /// The person finishes the leaf (places the object at its goal); the leaf is done.
    HumanFinish,
    /// The robot finishes the leaf after brief help (the object handed over); the leaf is done.
    RobotFinish,
    /// Robot and person finish it together (the person aligns it); the leaf is done.
    CollabFinish,
}

impl Resolution {
    /// Every resolution.
    pub const ALL: [Resolution; 4] = [
        Resolution::RobotRetry,
        Resolution::HumanFinish,
        Resolution::RobotFinish,
        Resolution::CollabFinish,
    ];

    /// The resolution's name in the trace (`"resolution":"robot_retry"`).
    pub fn as_str(self) -> &'static str {
        match self {
            Resolution::RobotRetry => "robot_retry",
            Resolution::HumanFinish => "human_finish",
            Resolution::RobotFinish => "robot_finish",
            Resolution::CollabFinish => "collab_finish",
        }
    }

    /// Whether the leaf is done after it (all but `robot_retry`, which deactivates it).
    pub fn finishes_leaf(self) -> bool {
        !matches!(self, Resolution::RobotRetry)
    }

    /// Whether the robot itself still carries the leaf to its end (`robot_finish`,
    /// `collab_finish`); after `human_finish` the person puts the object at its goal.
    pub fn robot_continues(self) -> bool {
        matches!(self, Resolution::RobotFinish | Resolution::CollabFinish)
    }
}

impl fmt::Display for Resolution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Resolution {
    type Err = String;

    /// Reads a resolution by its trace name; the error lists the names.
    fn from_str(s: &str) -> Result<Resolution, String> {
        Resolution::ALL
            .into_iter()
            .find(|r| r.as_str() == s)
            .ok_or_else(|| {
                format!(
                    "`{s}` is not a resolution; expected robot_retry, human_finish, robot_finish \
                     or collab_finish"
                )
            })
    }
}

/// Where a recovery dialogue is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    /// Not started.
    Start,
    /// Asked whether the robot should finish it ("Should I try again?").
    AskedRobot,
    /// Asked whether the person will place it.
    AskedPerson,
    /// Settled.
    Over(Resolution),
}

/// The recovery dialogue for one issue on one object: a pure state machine of figure 5.3.
#[derive(Clone, Debug)]
pub struct Recovery {
    issue: IssueKind,
    object: String,
    state: State,
}

impl Recovery {
    /// The dialogue for `issue` raised on the leaf acting on `object`.
    pub fn new(issue: IssueKind, object: &str) -> Recovery {
        Recovery {
            issue,
            object: object.to_string(),
            state: State::Start,
        }
    }

    /// The issue talked over.
    pub fn issue(&self) -> IssueKind {
        self.issue
    }

    /// The resolution, once settled.
    pub fn resolution(&self) -> Option<Resolution> {
        match self.state {
            State::Over(r) => Some(r),
            _ => None,
        }
    }

    fn end(&mut self, resolution: Resolution, say: Vec<String>) -> Turn<Resolution> {
        self.state = State::Over(resolution);
        Turn::End {
            say,
            outcome: resolution,
        }
    }

    /// The resolution figure 5.3 gives for `issue` when the person's answers come from
    /// `answers` in order (an exhausted source answers `yes`), with the answers used. For
    /// checkers: the same machine, without a person.
    pub fn resolve(
        issue: IssueKind,
        answers: &mut impl Iterator<Item = Answer>,
    ) -> (Resolution, Vec<Answer>) {
        let mut flow = Recovery::new(issue, "object");
        let mut used = Vec::new();
        let mut turn = flow.start();
        loop {
            match turn {
                Turn::Ask(_) => {
                    let a = answers.next().unwrap_or(Answer::Yes);
                    used.push(a);
                    turn = flow.answer(a);
                }
                Turn::End { outcome, .. } => return (outcome, used),
            }
        }
    }
}

impl Flow for Recovery {
    type Outcome = Resolution;

    fn start(&mut self) -> Turn<Resolution> {
        if let State::Over(r) = self.state {
            return Turn::End {
                say: Vec::new(),
                outcome: r,
            };
        }
        let explain = self.issue.explain(&self.object);
        // Check 1: human collaboration required?
        if self.issue.collaboration_required() {
            let help = format!("{explain} Please help me align it while I put it down. Thank you.");
            return self.end(Resolution::CollabFinish, vec![help]);
        }
        self.state = State::AskedRobot;
        Turn::Ask(format!("{explain} {}", self.issue.robot_question()))
    }

    /// An answer with no question pending (before [`Flow::start`]) starts the dialogue; after
    /// the end it changes nothing.
    fn answer(&mut self, answer: Answer) -> Turn<Resolution> {
        let o = spoken(&self.object);
        match (self.state, answer) {
            (State::Start, _) | (State::Over(_), _) => self.start(),
            (State::AskedRobot, Answer::Yes) => {
                let reset = self.issue.reset_instruction(&self.object);
                // Check 2: should the robot complete the task now?
                if self.issue.robot_finishes_now() {
                    let line = format!("{reset} I will finish placing {o}.");
                    self.end(Resolution::RobotFinish, vec![line])
                } else {
                    let line = format!("{reset} I will try again later.");
                    self.end(Resolution::RobotRetry, vec![line])
                }
            }
            (State::AskedRobot, Answer::No) => {
                self.state = State::AskedPerson;
                Turn::Ask(format!("Will you place {o}?"))
            }
            (State::AskedPerson, Answer::Yes) => {
                self.end(Resolution::HumanFinish, vec!["Thank you.".to_string()])
            }
            (State::AskedPerson, Answer::No) => {
                let line = if self.issue.arm_to_neutral() {
                    format!("Okay. Please put {o} back where it was. I will try again later.")
                } else {
                    "Okay. I will try again later.".to_string()
                };
                self.end(Resolution::RobotRetry, vec![line])
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Answer::{No, Yes};

    fn resolve(issue: IssueKind, answers: &[Answer]) -> (Resolution, Vec<Answer>) {
        Recovery::resolve(issue, &mut answers.iter().copied())
    }

    #[test]
    fn the_two_checks() {
        use IssueKind::*;
        let collab: Vec<_> = IssueKind::ALL
            .into_iter()
            .filter(|k| k.collaboration_required())
            .collect();
        assert_eq!(collab, vec![Positioning]);
        let now: Vec<_> = IssueKind::ALL
            .into_iter()
            .filter(|k| k.robot_finishes_now())
            .collect();
        assert_eq!(now, vec![Unreachable]);
    }

    #[test]
    fn every_path_of_figure_5_3() {
        use IssueKind::*;
        use Resolution::*;
        for issue in [Missed, Dropped] {
            assert_eq!(resolve(issue, &[Yes]), (RobotRetry, vec![Yes]));
            assert_eq!(resolve(issue, &[No, Yes]), (HumanFinish, vec![No, Yes]));
            assert_eq!(resolve(issue, &[No, No]), (RobotRetry, vec![No, No]));
        }
        assert_eq!(resolve(Unreachable, &[Yes]), (RobotFinish, vec![Yes]));
        assert_eq!(
            resolve(Unreachable, &[No, Yes]),
            (HumanFinish, vec![No, Yes])
        );
        assert_eq!(resolve(Unreachable, &[No, No]), (RobotRetry, vec![No, No]));
        assert_eq!(resolve(Positioning, &[No, No]), (CollabFinish, vec![]));
    }

    #[test]
    fn no_answers_left_means_yes() {
        assert_eq!(
            resolve(IssueKind::Dropped, &[Answer::No]),
            (Resolution::HumanFinish, vec![No, Yes])
        );
    }

    #[test]
    fn names_round_trip() {
        for k in IssueKind::ALL {
            assert_eq!(k.as_str().parse::<IssueKind>(), Ok(k));
        }
        for r in Resolution::ALL {
            assert_eq!(r.as_str().parse::<Resolution>(), Ok(r));
            assert_eq!(r.finishes_leaf(), r != Resolution::RobotRetry);
        }
        assert!("stolen".parse::<IssueKind>().is_err());
    }

    #[test]
    fn answers_after_the_end_change_nothing() {
        let mut r = Recovery::new(IssueKind::Missed, "blue_leg");
        assert!(matches!(r.start(), Turn::Ask(_)));
        assert!(matches!(
            r.answer(Yes),
            Turn::End {
                outcome: Resolution::RobotRetry,
                ..
            }
        ));
        assert_eq!(
            r.answer(No),
            Turn::End {
                say: vec![],
                outcome: Resolution::RobotRetry
            }
        );
        assert_eq!(r.resolution(), Some(Resolution::RobotRetry));
    }
}

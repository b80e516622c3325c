//! Fault monitors (section 5.1.3): pure checks over PickAndPlace's steps and what the robot's
//! sensors see, each watching a window of steps (a *start step* and a *stop step*, as the
//! dissertation extends the system to a new issue), gathered in a [`MonitorBook`] the way
//! behaviours are gathered in a behaviour book.
//!
//! The four built-in monitors:
//!
//! | monitor                | window      | raises when                                          |
//! |------------------------|-------------|------------------------------------------------------|
//! | [`UnreachableMonitor`] | before 1    | the object fails the reach check                     |
//! | [`MissedMonitor`]      | steps 1–4   | the object is not seen, and the gripper never had it |
//! | [`DroppedMonitor`]     | steps 4–5   | the object is not seen, after the gripper had it     |
//! | [`PositioningMonitor`] | at 5        | the object is one that needs a hand to be placed     |
//!
//! Step 4 lies in both the missed and the dropped window; which one it is depends on whether
//! the gripper closed on the object at step 3 (the dissertation: "depending on which part of
//! the motion was being executed"). A [`Watch`] follows one attempt at one leaf: it numbers
//! PickAndPlace's step events (the behaviour reports `above_pick` twice and `above_place`
//! twice), remembers whether the object was gripped, and asks the book at the start and end of
//! every step. [`SimSensors`] is the [`SensorView`] of a simulated robot. No actor here: the
//! runtime runs a watch per attempt inside the agent's monitor actor.

use grove_dialogue::IssueKind;
use std::collections::BTreeSet;
use std::fmt;
use std::sync::Arc;
use thiserror::Error;

/// A step of PickAndPlace, numbered 1–8 as in section 5.1.3.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PickStep {
    /// 1: move above the pick position.
    AbovePick = 1,
    /// 2: move to the pick position.
    Pick = 2,
    /// 3: close the gripper.
    Close = 3,
    /// 4: move back above the pick position.
    Lift = 4,
    /// 5: move above the place position.
    AbovePlace = 5,
    /// 6: move to the place position.
    Place = 6,
    /// 7: open the gripper.
    Open = 7,
    /// 8: move back above the place position.
    Retreat = 8,
}

impl PickStep {
    /// The eight steps in order.
    pub const ALL: [PickStep; 8] = [
        PickStep::AbovePick,
        PickStep::Pick,
        PickStep::Close,
        PickStep::Lift,
        PickStep::AbovePlace,
        PickStep::Place,
        PickStep::Open,
        PickStep::Retreat,
    ];

    /// The step's number, 1–8.
    pub fn number(self) -> u8 {
        self as u8
    }

    /// The step numbered `n` (1–8).
    pub fn from_number(n: u8) -> Option<PickStep> {
        PickStep::ALL.get(usize::from(n).checked_sub(1)?).copied()
    }

    /// The step event PickAndPlace reports when this step is finished (`above_pick`, `pick`,
    /// `close`, `above_pick`, `above_place`, `place`, `open`, `above_place`).
    pub fn event(self) -> &'static str {
        match self {
            PickStep::AbovePick | PickStep::Lift => "above_pick",
            PickStep::Pick => "pick",
            PickStep::Close => "close",
            PickStep::AbovePlace | PickStep::Retreat => "above_place",
            PickStep::Place => "place",
            PickStep::Open => "open",
        }
    }

    /// The step after this one; `None` after step 8.
    pub fn next(self) -> Option<PickStep> {
        PickStep::from_number(self.number() + 1)
    }
}

impl fmt::Display for PickStep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "step {} ({})", self.number(), self.event())
    }
}

/// Whether a step is about to start or has just finished.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Phase {
    /// The step is about to start (the arm has not moved for it yet).
    Starting,
    /// The step has just finished.
    Finished,
}

/// The steps a monitor watches: from the start of `start` to the end of `stop`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Window {
    /// The first step watched.
    pub start: PickStep,
    /// The last step watched.
    pub stop: PickStep,
}

impl Window {
    /// The window from `start` to `stop`, both included.
    pub fn new(start: PickStep, stop: PickStep) -> Window {
        Window { start, stop }
    }

    /// Whether `step` is watched.
    pub fn contains(self, step: PickStep) -> bool {
        self.start <= step && step <= self.stop
    }
}

/// What a monitor is shown at one moment of an attempt.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepEvent<'a> {
    /// The object of the leaf being worked on.
    pub object: &'a str,
    /// The step.
    pub step: PickStep,
    /// Its start or its end.
    pub phase: Phase,
    /// Whether the gripper closed on the object (it was seen in the gripper at the end of
    /// step 3, or it was handed over).
    pub gripped: bool,
}

/// What a robot's sensors tell the monitors (the dissertation: the forearm camera's colour
/// blob, the head camera's object locations).
pub trait SensorView {
    /// Whether the arm's camera sees `object` where the motion expects it: under the gripper
    /// before it closes, in the gripper after.
    fn sees(&self, object: &str) -> bool;
    /// Whether `object` passes the reach check (distance from the robot to where it is).
    fn within_reach(&self, object: &str) -> bool;
}

/// A fault monitor: a check over step events and a sensor view, for one kind of issue, within a
/// window of steps.
pub trait Monitor: Send + Sync {
    /// The issue it raises.
    fn issue(&self) -> IssueKind;
    /// The steps it watches.
    fn window(&self) -> Window;
    /// Whether the issue should be raised now; asked only for events inside the window.
    fn check(&self, event: &StepEvent<'_>, view: &dyn SensorView) -> bool;
}

/// `unreachable`: before step 1, the object fails the reach check.
#[derive(Clone, Copy, Debug, Default)]
pub struct UnreachableMonitor;

impl Monitor for UnreachableMonitor {
    fn issue(&self) -> IssueKind {
        IssueKind::Unreachable
    }
    fn window(&self) -> Window {
        Window::new(PickStep::AbovePick, PickStep::AbovePick)
    }
    fn check(&self, event: &StepEvent<'_>, view: &dyn SensorView) -> bool {
        event.phase == Phase::Starting && !view.within_reach(event.object)
    }
}

/// `missed`: during steps 1–4 the object is not seen, and the gripper never had it.
#[derive(Clone, Copy, Debug, Default)]
pub struct MissedMonitor;

impl Monitor for MissedMonitor {
    fn issue(&self) -> IssueKind {
        IssueKind::Missed
    }
    fn window(&self) -> Window {
        Window::new(PickStep::AbovePick, PickStep::Lift)
    }
    fn check(&self, event: &StepEvent<'_>, view: &dyn SensorView) -> bool {
        !event.gripped && !view.sees(event.object)
    }
}

/// `dropped`: during steps 4–5 the object is not seen, after the gripper had it.
#[derive(Clone, Copy, Debug, Default)]
pub struct DroppedMonitor;

impl Monitor for DroppedMonitor {
    fn issue(&self) -> IssueKind {
        IssueKind::Dropped
    }
    fn window(&self) -> Window {
        Window::new(PickStep::Lift, PickStep::AbovePlace)
    }
    fn check(&self, event: &StepEvent<'_>, view: &dyn SensorView) -> bool {
        event.gripped && !view.sees(event.object)
    }
}

/// `positioning`: at the start of step 5, the object is one that needs the person's hand to be
/// aligned as it is placed (a list given beforehand: `do: needs_help` in the disturbance file).
#[derive(Clone, Debug, Default)]
pub struct PositioningMonitor {
    needs_help: BTreeSet<String>,
}

impl PositioningMonitor {
    /// A monitor for these objects.
    pub fn new(needs_help: impl IntoIterator<Item = impl Into<String>>) -> PositioningMonitor {
        PositioningMonitor {
            needs_help: needs_help.into_iter().map(Into::into).collect(),
        }
    }
}

impl Monitor for PositioningMonitor {
    fn issue(&self) -> IssueKind {
        IssueKind::Positioning
    }
    fn window(&self) -> Window {
        Window::new(PickStep::AbovePlace, PickStep::AbovePlace)
    }
    fn check(&self, event: &StepEvent<'_>, _view: &dyn SensorView) -> bool {
        event.phase == Phase::Starting && self.needs_help.contains(event.object)
    }
}

/// The monitors an agent runs, asked in the order they were added (the first that raises
/// wins an event).
#[derive(Clone, Default)]
pub struct MonitorBook {
    monitors: Vec<Arc<dyn Monitor>>,
}

impl MonitorBook {
    /// A book with no monitors.
    pub fn new() -> MonitorBook {
        MonitorBook::default()
    }

    /// The four built-in monitors, `needs_help` naming the objects that need a hand to place:
    /// unreachable, missed, dropped, positioning.
    pub fn standard(needs_help: impl IntoIterator<Item = impl Into<String>>) -> MonitorBook {
        MonitorBook::new()
            .with(Arc::new(UnreachableMonitor))
            .with(Arc::new(MissedMonitor))
            .with(Arc::new(DroppedMonitor))
            .with(Arc::new(PositioningMonitor::new(needs_help)))
    }

    /// Adds `monitor` after the others.
    pub fn with(mut self, monitor: Arc<dyn Monitor>) -> MonitorBook {
        self.monitors.push(monitor);
        self
    }

    /// The monitors, in order.
    pub fn monitors(&self) -> &[Arc<dyn Monitor>] {
        &self.monitors
    }

    /// The first issue raised at `event` by a monitor whose window holds it and whose issue is
    /// not in `skip`.
    pub fn check(
        &self,
        event: &StepEvent<'_>,
        view: &dyn SensorView,
        skip: &[IssueKind],
    ) -> Option<IssueKind> {
        self.monitors
            .iter()
            .filter(|m| m.window().contains(event.step) && !skip.contains(&m.issue()))
            .find(|m| m.check(event, view))
            .map(|m| m.issue())
    }
}

impl fmt::Debug for MonitorBook {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list()
            .entries(self.monitors.iter().map(|m| m.issue()))
            .finish()
    }
}

/// An issue a watch raised, and when.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Raised {
    /// The issue.
    pub issue: IssueKind,
    /// The step it was raised at.
    pub step: PickStep,
    /// At that step's start or end.
    pub phase: Phase,
}

/// A step event that does not fit the attempt.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum StepOrderError {
    /// The behaviour reported a step other than the one expected next.
    #[error("step event `{got}` does not follow: expected `{}` ({expected})", expected.event())]
    Unexpected {
        /// The step expected next.
        expected: PickStep,
        /// The event reported.
        got: String,
    },
    /// The behaviour reported a step after step 8.
    #[error("step event `{0}` after the last step of PickAndPlace")]
    PastTheEnd(String),
}

/// One attempt at one leaf, watched: feed it [`Watch::begin`] when the behaviour starts and
/// [`Watch::step_done`] with each step event; it answers with the issue to raise, if any. Each
/// monitor raises at most once per attempt.
#[derive(Clone, Debug)]
pub struct Watch {
    book: Arc<MonitorBook>,
    object: String,
    next: Option<PickStep>,
    gripped: bool,
    raised: Vec<IssueKind>,
}

impl Watch {
    /// A watch over an attempt at `object` with `book`'s monitors.
    pub fn new(book: Arc<MonitorBook>, object: &str) -> Watch {
        Watch {
            book,
            object: object.to_string(),
            next: Some(PickStep::AbovePick),
            gripped: false,
            raised: Vec::new(),
        }
    }

    /// The step expected next; `None` once step 8 is done.
    pub fn next_step(&self) -> Option<PickStep> {
        self.next
    }

    /// Whether the gripper has the object (closed on it at step 3, or it was handed over).
    pub fn gripped(&self) -> bool {
        self.gripped
    }

    /// The issues raised so far, in order.
    pub fn raised(&self) -> &[IssueKind] {
        &self.raised
    }

    /// Asks the monitors at `step`'s `phase`.
    pub fn observe(
        &mut self,
        step: PickStep,
        phase: Phase,
        view: &dyn SensorView,
    ) -> Option<Raised> {
        if step == PickStep::Close && phase == Phase::Finished {
            self.gripped = view.sees(&self.object);
        }
        let event = StepEvent {
            object: &self.object,
            step,
            phase,
            gripped: self.gripped,
        };
        let issue = self.book.check(&event, view, &self.raised)?;
        self.raised.push(issue);
        Some(Raised { issue, step, phase })
    }

    /// The behaviour is about to start step 1: the monitors look before the arm moves.
    pub fn begin(&mut self, view: &dyn SensorView) -> Option<Raised> {
        let step = self.next?;
        self.observe(step, Phase::Starting, view)
    }

    /// The behaviour reported the step event `name` (PickAndPlace's names): the monitors look
    /// at the end of that step, then (if nothing was raised) at the start of the next.
    pub fn step_done(
        &mut self,
        name: &str,
        view: &dyn SensorView,
    ) -> Result<Option<Raised>, StepOrderError> {
        if let Some(raised) = self.finished(name, view)? {
            return Ok(Some(raised));
        }
        Ok(match self.next {
            Some(next) => self.observe(next, Phase::Starting, view),
            None => None,
        })
    }

    /// The behaviour reported the step event `name`: the monitors look at the end of that step
    /// only (the runtime asks about the start of the next one when the arm is about to move,
    /// with [`Watch::starting`]).
    pub fn finished(
        &mut self,
        name: &str,
        view: &dyn SensorView,
    ) -> Result<Option<Raised>, StepOrderError> {
        let Some(step) = self.next else {
            return Err(StepOrderError::PastTheEnd(name.to_string()));
        };
        if step.event() != name {
            return Err(StepOrderError::Unexpected {
                expected: step,
                got: name.to_string(),
            });
        }
        self.next = step.next();
        Ok(self.observe(step, Phase::Finished, view))
    }

    /// The arm is about to start the next step: the monitors look before it moves. `None`
    /// once step 8 is done.
    pub fn starting(&mut self, view: &dyn SensorView) -> Option<Raised> {
        let step = self.next?;
        self.observe(step, Phase::Starting, view)
    }

    /// The person handed the object over (`robot_finish` after `unreachable`): the robot holds
    /// it and goes on from step 5, above the place position.
    pub fn handed_over(&mut self) {
        self.gripped = true;
        self.next = Some(PickStep::AbovePlace);
    }
}

/// How far (metres) an object may lie from where an attempt found it and still be seen there
/// (a failed grasp knocks it up to about 4 cm aside).
pub const SIGHT: f32 = 0.05;

/// What a simulated robot's sensors see in the shared world during one attempt at `object`:
/// the object is seen while the robot holds it, or while it lies free within [`SIGHT`] of where
/// it was when the attempt began; gone once anyone else has it or it was moved away (however
/// the run models the person's take). The reach check is the world's own
/// ([`World::reaches`](crate::world::World::reaches)) from the robot's shoulder to the object.
pub struct SimSensors {
    world: crate::world::SharedWorld,
    robot: usize,
    object: String,
    start: Option<nalgebra::Point3<f32>>,
}

impl SimSensors {
    /// The view of `robot` (its index in the world) for an attempt at `object` starting now.
    pub fn new(world: crate::world::SharedWorld, robot: usize, object: &str) -> SimSensors {
        let start = {
            let w = crate::world::lock(&world);
            w.object(object)
                .map(|o| nalgebra::Point3::from(w.objects[o].pose.translation.vector))
        };
        SimSensors {
            world,
            robot,
            object: object.to_string(),
            start,
        }
    }
}

impl SensorView for SimSensors {
    fn sees(&self, object: &str) -> bool {
        let w = crate::world::lock(&self.world);
        let Some(o) = w.object(object) else {
            return false;
        };
        if w.robots.get(self.robot).and_then(|r| r.holding) == Some(o) {
            return true;
        }
        if w.objects[o].held_by.is_some() || w.person_holds(o) {
            return false;
        }
        let at = nalgebra::Point3::from(w.objects[o].pose.translation.vector);
        match self.start {
            Some(start) if object == self.object => (at - start).norm() <= SIGHT,
            _ => true,
        }
    }

    fn within_reach(&self, object: &str) -> bool {
        let w = crate::world::lock(&self.world);
        let Some(o) = w.object(object) else {
            return false;
        };
        if self.robot >= w.robots.len() {
            return false;
        }
        let at = nalgebra::Point3::from(w.objects[o].pose.translation.vector);
        w.reaches(self.robot, &at)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// A sensor view the test sets by hand.
    struct View {
        sees: Cell<bool>,
        reach: bool,
    }

    impl View {
        fn new(sees: bool, reach: bool) -> View {
            View {
                sees: Cell::new(sees),
                reach,
            }
        }
    }

    impl SensorView for View {
        fn sees(&self, _object: &str) -> bool {
            self.sees.get()
        }
        fn within_reach(&self, _object: &str) -> bool {
            self.reach
        }
    }

    fn book() -> Arc<MonitorBook> {
        Arc::new(MonitorBook::standard(["yellow_bar"]))
    }

    /// Runs a whole attempt at `object`; the object vanishes at the start of step `take`.
    /// Stops at the first issue that pauses the robot.
    fn attempt(object: &str, take: Option<u8>, reach: bool) -> Vec<Raised> {
        let view = View::new(true, reach);
        let mut watch = Watch::new(book(), object);
        let mut raised = Vec::new();
        for step in PickStep::ALL {
            for phase in [Phase::Starting, Phase::Finished] {
                if phase == Phase::Starting && take == Some(step.number()) {
                    view.sees.set(false);
                }
                raised.extend(watch.observe(step, phase, &view));
                if raised.iter().any(|r| r.issue.pauses_robot()) {
                    return raised;
                }
            }
        }
        raised
    }

    fn issues(r: &[Raised]) -> Vec<(IssueKind, u8)> {
        r.iter().map(|r| (r.issue, r.step.number())).collect()
    }

    #[test]
    fn steps_are_numbered_as_in_section_5_1_3() {
        let events: Vec<&str> = PickStep::ALL.iter().map(|s| s.event()).collect();
        assert_eq!(
            events,
            [
                "above_pick",
                "pick",
                "close",
                "above_pick",
                "above_place",
                "place",
                "open",
                "above_place"
            ]
        );
        for s in PickStep::ALL {
            assert_eq!(PickStep::from_number(s.number()), Some(s));
        }
        assert_eq!(PickStep::from_number(0), None);
        assert_eq!(PickStep::from_number(9), None);
    }

    #[test]
    fn a_clean_attempt_raises_nothing() {
        assert_eq!(issues(&attempt("green_leg", None, true)), vec![]);
    }

    #[test]
    fn taken_before_the_grip_is_missed() {
        for take in 1..=3 {
            assert_eq!(
                issues(&attempt("blue_leg", Some(take), true)),
                vec![(IssueKind::Missed, take)],
                "take at step {take}"
            );
        }
    }

    #[test]
    fn taken_after_the_grip_is_dropped() {
        for take in 4..=5 {
            assert_eq!(
                issues(&attempt("pink_bar", Some(take), true)),
                vec![(IssueKind::Dropped, take)],
                "take at step {take}"
            );
        }
    }

    #[test]
    fn out_of_reach_is_raised_before_the_arm_moves() {
        let r = attempt("purple_top", None, false);
        assert_eq!(
            r,
            vec![Raised {
                issue: IssueKind::Unreachable,
                step: PickStep::AbovePick,
                phase: Phase::Starting
            }]
        );
    }

    #[test]
    fn an_object_needing_a_hand_raises_positioning_at_step_5_only() {
        assert_eq!(
            issues(&attempt("yellow_bar", None, true)),
            vec![(IssueKind::Positioning, 5)]
        );
        // Dropped before step 5: the dropped issue, not positioning.
        assert_eq!(
            issues(&attempt("yellow_bar", Some(4), true)),
            vec![(IssueKind::Dropped, 4)]
        );
    }

    #[test]
    fn a_failed_close_is_missed_at_the_end_of_step_3() {
        let view = View::new(true, true);
        let mut w = Watch::new(book(), "cup");
        assert_eq!(w.begin(&view), None);
        assert_eq!(w.step_done("above_pick", &view), Ok(None));
        assert_eq!(w.step_done("pick", &view), Ok(None));
        view.sees.set(false);
        let r = w.step_done("close", &view).unwrap().unwrap();
        assert_eq!(
            (r.issue, r.step, r.phase),
            (IssueKind::Missed, PickStep::Close, Phase::Finished)
        );
        assert!(!w.gripped());
    }

    #[test]
    fn after_a_hand_off_the_robot_goes_on_from_step_5() {
        let view = View::new(true, false);
        let mut w = Watch::new(book(), "purple_top");
        assert_eq!(
            w.begin(&view).map(|r| r.issue),
            Some(IssueKind::Unreachable)
        );
        w.handed_over();
        assert_eq!(w.next_step(), Some(PickStep::AbovePlace));
        for s in &PickStep::ALL[4..] {
            assert_eq!(w.step_done(s.event(), &view), Ok(None));
        }
        assert_eq!(w.next_step(), None);
        assert_eq!(w.raised(), [IssueKind::Unreachable]);
    }

    #[test]
    fn out_of_order_steps_are_refused() {
        let view = View::new(true, true);
        let mut w = Watch::new(book(), "cup");
        let err = w.step_done("close", &view).unwrap_err();
        assert_eq!(
            err.to_string(),
            "step event `close` does not follow: expected `above_pick` (step 1 (above_pick))"
        );
        for s in PickStep::ALL {
            w.step_done(s.event(), &view).unwrap();
        }
        assert!(matches!(
            w.step_done("above_place", &view),
            Err(StepOrderError::PastTheEnd(_))
        ));
    }

    #[test]
    fn a_new_monitor_is_one_more_entry_in_the_book() {
        /// Raises `dropped` whenever the object is unseen between steps 6 and 7.
        struct LateDrop;
        impl Monitor for LateDrop {
            fn issue(&self) -> IssueKind {
                IssueKind::Dropped
            }
            fn window(&self) -> Window {
                Window::new(PickStep::Place, PickStep::Open)
            }
            fn check(&self, e: &StepEvent<'_>, v: &dyn SensorView) -> bool {
                e.gripped && !v.sees(e.object)
            }
        }
        let book = MonitorBook::new().with(Arc::new(LateDrop));
        let view = View::new(false, true);
        let event = |step| StepEvent {
            object: "cup",
            step,
            phase: Phase::Starting,
            gripped: true,
        };
        assert_eq!(book.check(&event(PickStep::AbovePlace), &view, &[]), None);
        assert_eq!(
            book.check(&event(PickStep::Place), &view, &[]),
            Some(IssueKind::Dropped)
        );
        assert_eq!(format!("{book:?}"), "[Dropped]");
    }
}

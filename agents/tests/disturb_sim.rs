//! The monitors over the simulated world's sensors: a person's take (the object moved off to
//! their hand), an object beyond reach, and a clean attempt.

use grove_agents::faults::{MonitorBook, Phase, PickStep, Raised, SimSensors, Watch};
use grove_agents::shape::ObjectShape;
use grove_agents::world::{generic_profile, lock, SharedWorld, SimObject, SimRobot, World};
use grove_dialogue::IssueKind;
use nalgebra::{Isometry3, Point3, Translation3};
use std::sync::Arc;

fn world(at: [f32; 3]) -> SharedWorld {
    let object = SimObject {
        name: "pink_bar".into(),
        shape: ObjectShape::Box {
            size: [0.2, 0.03, 0.03],
        },
        pose: Isometry3::translation(at[0], at[1], at[2]),
        goal: Some(Point3::new(0.3, 0.3, 0.015)),
        held_by: None,
        knocks: 0,
        version: 0,
    };
    let robot = SimRobot {
        name: "robot1".into(),
        base: Isometry3::identity(),
        profile: generic_profile(),
        gripper: Point3::new(0.0, 0.0, 0.5),
        holding: None,
    };
    World::new(vec![object], vec![robot], 7).shared()
}

/// What the person and the robot do to the world as `step` starts: the robot's gripper
/// follows the steps; at `take` the person lifts the object away to their hand.
fn act(w: &SharedWorld, step: PickStep, take: Option<PickStep>) {
    let mut w = lock(w);
    if step == PickStep::Lift {
        // The close (step 3) held: the robot has it.
        w.objects[0].held_by = Some(0);
        w.robots[0].holding = Some(0);
    }
    if Some(step) == take {
        w.release(0);
        w.objects[0].pose.translation = Translation3::new(0.0, -0.9, 0.6);
    }
}

fn run(at: [f32; 3], take: Option<PickStep>) -> Vec<Raised> {
    let w = world(at);
    let view = SimSensors::new(w.clone(), 0, "pink_bar");
    let mut watch = Watch::new(Arc::new(MonitorBook::standard(["yellow_bar"])), "pink_bar");
    let mut raised = Vec::new();
    for step in PickStep::ALL {
        act(&w, step, take);
        for phase in [Phase::Starting, Phase::Finished] {
            if let Some(r) = watch.observe(step, phase, &view) {
                raised.push(r);
                if r.issue.pauses_robot() {
                    return raised;
                }
            }
        }
    }
    raised
}

fn issues(r: &[Raised]) -> Vec<(IssueKind, u8)> {
    r.iter().map(|r| (r.issue, r.step.number())).collect()
}

#[test]
fn a_clean_attempt_raises_nothing() {
    assert_eq!(issues(&run([0.4, 0.0, 0.015], None)), vec![]);
}

#[test]
fn taken_before_the_pick_is_missed() {
    assert_eq!(
        issues(&run([0.4, 0.0, 0.015], Some(PickStep::Pick))),
        vec![(IssueKind::Missed, 2)]
    );
}

#[test]
fn taken_from_the_gripper_is_dropped() {
    assert_eq!(
        issues(&run([0.4, 0.0, 0.015], Some(PickStep::AbovePlace))),
        vec![(IssueKind::Dropped, 5)]
    );
}

#[test]
fn beyond_the_arm_is_unreachable() {
    assert_eq!(
        issues(&run([1.6, 0.0, 0.015], None)),
        vec![(IssueKind::Unreachable, 1)]
    );
}

#[test]
fn a_knocked_object_is_still_seen() {
    let w = world([0.4, 0.0, 0.015]);
    let view = SimSensors::new(w.clone(), 0, "pink_bar");
    lock(&w).objects[0].pose.translation.vector.x += 0.04;
    use grove_agents::faults::SensorView;
    assert!(view.sees("pink_bar"));
    lock(&w).objects[0].pose.translation.vector.x += 0.04;
    assert!(!view.sees("pink_bar"));
    assert!(!view.sees("no_such_object"));
    assert!(!view.within_reach("no_such_object"));
}

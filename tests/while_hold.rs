//! WHILE and HOLD end to end (issue 5): one robot holds an object at its hold pose while the
//! others do the action, the hold is released when the action is done, a team that cannot do
//! a WHILE is refused before it starts, a failing holder releases the WHILE cleanly, and
//! independent WHILEs with too few free arms take turns instead of deadlocking.

mod team_support;

use team_support::generated;

use grove_agents::world::SimObject;
use grove_agents::{Metric, Scenario, Setup, SimBody};
use grove_framework::parse;
use grove_framework::runtime::{
    Body, BodyError, BoxFuture, Capability, Delays, Fault, RunError, RunReport, Team,
};
use grove_framework::task::{Leaf, Path, Tree};
use grove_framework::trace::{EventKind, NodeState, Trace};
use grove_framework::verify;
use grove_nodes::{standard_behaviours, standard_rules};
use nalgebra::Point3;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// One attempt at a leaf: who, from when to when (the end is `None` if it never ended).
#[derive(Debug, Clone)]
struct Attempt {
    agent: String,
    start: f64,
    end: Option<f64>,
}

/// The attempts at the leaf at `path`, from `working` to the agent's next state of that leaf.
fn attempts(trace: &Trace, path: &[usize]) -> Vec<Attempt> {
    let mut out: Vec<Attempt> = Vec::new();
    for e in &trace.events {
        if e.path.0 != path {
            continue;
        }
        let Some(state) = e.state() else { continue };
        if state == NodeState::Working {
            out.push(Attempt {
                agent: e.agent.clone(),
                start: e.t,
                end: None,
            });
        } else if let Some(a) = out
            .iter_mut()
            .rev()
            .find(|a| a.agent == e.agent && a.end.is_none())
        {
            a.end = Some(e.t);
        }
    }
    out
}

/// The time of the first `step` of the leaf at `path` by `agent`.
fn step_at(trace: &Trace, path: &[usize], agent: &str, step: &str) -> Option<f64> {
    trace.events.iter().find_map(|e| match &e.kind {
        EventKind::Step { step: s } if s == step && e.path.0 == path && e.agent == agent => {
            Some(e.t)
        }
        _ => None,
    })
}

fn assert_valid(tree: &Tree, report: &RunReport) {
    assert!(report.completed, "{tree}: not completed");
    let verdict = verify::check(tree, &report.trace);
    assert!(verdict.is_ok(), "{tree}:\n{verdict}");
}

fn object<'a>(objects: &'a [SimObject], name: &str) -> &'a SimObject {
    objects.iter().find(|o| o.name == name).unwrap()
}

#[tokio::test(start_paused = true)]
async fn the_holder_picks_holds_until_the_action_is_done_then_places() {
    let text = "(WHILE (HOLD yellow_bar) (PLACE pink_bar green_leg on))";
    for seed in 1..=10 {
        let setup = generated(text, "2", seed);
        let (report, world) = setup.run(|t| t).await.unwrap();
        assert_valid(&setup.tree, &report);
        let trace = &report.trace;
        let hold = attempts(trace, &[0]);
        let action = attempts(trace, &[1]);
        assert_eq!(hold.len(), 1, "one hold: {hold:?}");
        assert_eq!(action.len(), 1, "one action: {action:?}");
        let holder = &hold[0].agent;
        assert_ne!(
            holder, &action[0].agent,
            "the holder never works on the action"
        );
        // The hold came first: the action starts only once the object is at the hold pose.
        let held = step_at(trace, &[0], holder, "hold").expect("a hold step");
        assert!(
            held <= action[0].start,
            "action at {} before hold at {held}",
            action[0].start
        );
        // The holder stays working until the action is done, then puts the object down.
        let action_done = action[0].end.expect("action ended");
        let put = step_at(trace, &[0], holder, "above_place").expect("a put step");
        assert!(
            put > action_done,
            "put down at {put}, before the action ended at {action_done}"
        );
        assert!(hold[0].end.expect("hold ended") > action_done);
        // The holder took no other leaf while holding.
        let others: Vec<_> = trace
            .events
            .iter()
            .filter(|e| {
                e.agent == *holder
                    && e.path.0 != [0]
                    && e.state() == Some(NodeState::Working)
                    && e.t >= hold[0].start
                    && e.t <= hold[0].end.unwrap()
            })
            .collect();
        assert!(others.is_empty(), "the holder worked on {others:?}");
        // The world: nothing held at the end, the pink bar on the green leg.
        assert!(world.objects.iter().all(|o| o.held_by.is_none()));
        let pink = object(&world.objects, "pink_bar");
        let leg = object(&world.objects, "green_leg");
        assert!(
            pink.pose.translation.z > leg.pose.translation.z,
            "pink bar on the leg"
        );
    }
}

/// The activation potential of a WHILE is its HOLD child's until the hold starts: nothing of
/// the action is even active before an agent holds.
#[tokio::test(start_paused = true)]
async fn the_action_is_activated_only_once_someone_holds() {
    let text = "(WHILE (THEN (PLACE a) (AND (PLACE b) (PLACE c))) (HOLD h))";
    for seed in 1..=5 {
        let setup = generated(text, "3", seed);
        let (report, _) = setup.run(|t| t).await.unwrap();
        assert_valid(&setup.tree, &report);
        let trace = &report.trace;
        let hold = attempts(trace, &[1]);
        let holder = &hold.last().unwrap().agent;
        let held = step_at(trace, &[1], holder, "hold").unwrap();
        let first_active = trace
            .events
            .iter()
            .filter(|e| e.path.0.first() == Some(&0) && e.state() == Some(NodeState::Active))
            .map(|e| e.t)
            .fold(f64::INFINITY, f64::min);
        assert!(
            first_active >= held,
            "action active at {first_active}, hold at {held}"
        );
    }
}

#[test]
fn a_while_nobody_can_carry_out_is_refused_before_it_starts() {
    let rt = || {
        tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .start_paused(true)
            .build()
            .unwrap()
    };
    // One agent: nobody left to work while it holds.
    let one = generated("(WHILE (HOLD a) (PLACE b))", "1", 1);
    let err = rt().block_on(one.run(|t| t)).unwrap_err();
    assert!(matches!(err, RunError::While { .. }), "{err}");
    assert!(err.to_string().contains("two agents"), "{err}");

    // Nested WHILEs need a holder each and one more agent.
    let nested = generated("(WHILE (HOLD a) (WHILE (HOLD b) (PLACE c)))", "2", 1);
    let err = rt().block_on(nested.run(|t| t)).unwrap_err();
    assert!(err.to_string().contains("need 3 agents"), "{err}");
    let nested = generated("(WHILE (HOLD a) (WHILE (HOLD b) (PLACE c)))", "3", 1);
    assert!(rt().block_on(nested.run(|t| t)).unwrap().0.completed);

    // An object too wide for every gripper: nobody can hold it.
    let scenario = Scenario::from_text(
        "task: (WHILE (HOLD crate) (PLACE cup))\n\
         objects:\n  - {name: crate, shape: {box: {size: [0.4, 0.4, 0.2]}}, at: [0.0, 0.0]}\n",
        "test",
    )
    .unwrap();
    let setup = Setup::from_scenario(&scenario, "test", None, Some(1), Metric::Grasp).unwrap();
    let err = rt().block_on(setup.run(|t| t)).unwrap_err();
    assert!(
        err.to_string()
            .contains("no agent of the team can hold crate"),
        "{err}"
    );

    // A WHILE without a HOLD child is not even a tree.
    let err = parse("(WHILE (PLACE a) (PLACE b))").unwrap_err();
    assert!(err.to_string().contains("HOLD"), "{err}");
}

/// A body whose first `failures` grasps of `object` fail, as a slipping grasp does.
struct Slippery {
    inner: SimBody,
    object: String,
    failures: Arc<AtomicU32>,
    /// Gives a hold pose out of every arm's reach.
    far_hold: bool,
}

impl Body for Slippery {
    fn capability(&self, object: &str) -> Option<Capability> {
        self.inner.capability(object)
    }
    fn locate(&self, object: &str) -> Option<Point3<f32>> {
        self.inner.locate(object)
    }
    fn destination(&self, leaf: &Leaf) -> Option<Point3<f32>> {
        self.inner.destination(leaf)
    }
    fn hold_pose(&self, object: &str) -> Option<Point3<f32>> {
        if self.far_hold {
            return Some(Point3::new(5.0, 5.0, 5.0));
        }
        self.inner.hold_pose(object)
    }
    fn move_to(&self, to: Point3<f32>) -> BoxFuture<'_, Result<(), BodyError>> {
        self.inner.move_to(to)
    }
    fn close_gripper(&self, object: &str) -> BoxFuture<'_, Result<(), BodyError>> {
        let slip = object == self.object
            && self
                .failures
                .fetch_update(Ordering::SeqCst, Ordering::SeqCst, |n| n.checked_sub(1))
                .is_ok();
        if slip {
            let object = object.to_string();
            return Box::pin(async move {
                tokio::time::sleep(Duration::from_millis(500)).await;
                Err(BodyError::GraspFailed { object })
            });
        }
        self.inner.close_gripper(object)
    }
    fn open_gripper(&self) -> BoxFuture<'_, Result<(), BodyError>> {
        self.inner.open_gripper()
    }
}

/// A team of simulated robots whose first `failures` grasps of `object` slip.
fn slippery_team(setup: &Setup, object: &str, failures: u32) -> Team {
    team_of(setup, object, failures, false)
}

fn team_of(setup: &Setup, object: &str, failures: u32, far_hold: bool) -> Team {
    let shared = setup.world.clone().shared();
    let left = Arc::new(AtomicU32::new(failures));
    let mut team = Team::new(standard_rules(), standard_behaviours(setup.weights));
    for (i, r) in setup.world.robots.iter().enumerate() {
        team = team.member(
            r.name.clone(),
            Arc::new(Slippery {
                inner: SimBody::new(shared.clone(), i),
                object: object.to_string(),
                failures: left.clone(),
                far_hold,
            }),
        );
    }
    team
}

#[tokio::test(start_paused = true)]
async fn a_holder_whose_grasp_fails_frees_the_hold_for_another_try() {
    let text = "(THEN (PLACE a) (WHILE (HOLD h) (AND (PLACE b) (PLACE c))) (PLACE d))";
    for (robots, failures) in [("2", 1), ("2", 3), ("3", 2), ("3", 5)] {
        let setup = generated(text, robots, 7);
        let team = slippery_team(&setup, "h", failures);
        let report = team.run(&setup.tree).await.unwrap();
        assert_valid(&setup.tree, &report);
        let slips = report
            .trace
            .events
            .iter()
            .filter(|e| e.kind == EventKind::GraspFailed && e.path.0 == [1, 0])
            .count();
        assert_eq!(slips as u32, failures, "every slip is a grasp_failed event");
        let holds = attempts(&report.trace, &[1, 0]);
        assert_eq!(
            holds.len() as u32,
            failures + 1,
            "a new hold after each slip: {holds:?}"
        );
        // Nothing of the action starts before the successful hold.
        let last = holds.last().unwrap();
        for path in [[1, 1, 0], [1, 1, 1]] {
            for a in attempts(&report.trace, &path) {
                assert!(a.start >= last.start, "{path:?} started before the hold");
                assert_ne!(a.agent, last.agent, "the holder did {path:?}");
            }
        }
    }
}

#[tokio::test(start_paused = true)]
async fn a_holder_whose_node_actors_fail_keeps_or_retakes_the_hold() {
    let text = "(THEN (WHILE (HOLD h) (THEN (PLACE b) (PLACE c))) (PLACE d))";
    let setup = generated(text, "2", 11);
    let (clean, _) = setup.run(|t| t).await.unwrap();
    assert_valid(&setup.tree, &clean);
    let hold = attempts(&clean.trace, &[0, 0]);
    let holder = hold[0].agent.clone();
    let ix = setup
        .world
        .robots
        .iter()
        .position(|r| r.name == holder)
        .unwrap();
    let (start, end) = (hold[0].start, hold[0].end.unwrap());
    // Fail the holder's HOLD leaf, its WHILE and the action's nodes, at moments all through
    // the hold: picking up, holding, being released, putting down.
    let targets = [vec![0, 0], vec![0], vec![0, 1], vec![0, 1, 1], vec![]];
    // And at the very moments the holder's leaf is told something: the hold starts, the
    // action ends (the release), the hold ends.
    let held = step_at(&clean.trace, &[0, 0], &holder, "hold").unwrap();
    let released = attempts(&clean.trace, &[0, 1, 1])[0].end.unwrap();
    let mut moments: Vec<f64> = (0..=12)
        .map(|k| start + (end - start) * f64::from(k) / 12.0)
        .collect();
    moments.extend([held, released, end]);
    let mut runs = 0;
    for (k, &at) in moments.iter().enumerate() {
        for (j, path) in targets.iter().enumerate() {
            let delays = Delays {
                min: Duration::ZERO,
                // Exact moments are exact only without delays.
                max: Duration::from_millis(if k > 12 { 0 } else { 40 }),
                seed: k as u64 * 10 + j as u64,
            };
            let (report, _) = setup
                .run(|t| {
                    t.delays(delays).fault(Fault {
                        at: Duration::from_secs_f64(at),
                        agent: ix,
                        path: Path(path.clone()),
                    })
                })
                .await
                .unwrap();
            assert!(
                report.completed,
                "fault at {at:.2} on {path:?}: not completed"
            );
            let restarts = report
                .trace
                .events
                .iter()
                .filter(|e| e.kind == EventKind::Restarted && e.path.0 == *path)
                .count();
            assert_eq!(
                restarts, 1,
                "fault at {at:.2} on {path:?} restarts its actor"
            );
            let verdict = verify::check(&setup.tree, &report.trace);
            assert!(verdict.is_ok(), "fault at {at:.2} on {path:?}:\n{verdict}");
            runs += 1;
        }
    }
    assert_eq!(runs, moments.len() * targets.len());
}

/// `(AND (WHILE (HOLD a) X) (WHILE (HOLD b) Y))` with two agents: if both held, nobody would
/// be left to act. Hold admission makes the two holds take turns.
#[tokio::test(start_paused = true)]
async fn independent_whiles_take_turns_instead_of_deadlocking() {
    let text = "(AND (WHILE (HOLD a) (PLACE x)) (WHILE (HOLD b) (PLACE y)) (PLACE z))";
    for seed in 0..25u64 {
        let setup = generated(text, "2", seed);
        let (report, _) = setup
            .run(|t| {
                t.delays(Delays {
                    min: Duration::ZERO,
                    max: Duration::from_millis(seed * 20),
                    seed,
                })
                .time_limit(Duration::from_secs(600))
            })
            .await
            .unwrap();
        assert_valid(&setup.tree, &report);
        let a = attempts(&report.trace, &[0, 0]);
        let b = attempts(&report.trace, &[1, 0]);
        for x in &a {
            for y in &b {
                let overlap = x.start < y.end.unwrap() && y.start < x.end.unwrap();
                assert!(!overlap, "seed {seed}: holds overlap: {x:?} and {y:?}");
            }
        }
    }
}

/// Nested WHILEs hold together: the outer holder keeps holding while the inner WHILE runs.
#[tokio::test(start_paused = true)]
async fn nested_whiles_hold_at_the_same_time() {
    let text = "(WHILE (HOLD a) (THEN (PLACE b) (WHILE (PLACE d) (HOLD c))))";
    for seed in 1..=5 {
        let setup = generated(text, "3", seed);
        let (report, _) = setup.run(|t| t).await.unwrap();
        assert_valid(&setup.tree, &report);
        let outer = attempts(&report.trace, &[0]);
        let inner = attempts(&report.trace, &[1, 1, 1]);
        let (o, i) = (outer.last().unwrap(), inner.last().unwrap());
        assert_ne!(o.agent, i.agent);
        assert!(
            o.start < i.start && i.end.unwrap() < o.end.unwrap(),
            "{o:?} {i:?}"
        );
    }
}

/// A HOLD that no WHILE keeps (table 8.1's `(OR (PLACE ...) (HOLD blue_leg))`) is an ordinary
/// leaf: picked up, held a moment, put down.
#[tokio::test(start_paused = true)]
async fn a_hold_outside_a_while_is_released_at_once() {
    for text in [
        "(OR (PLACE pink_bar green_leg on_l) (HOLD blue_leg))",
        "(THEN (HOLD magenta_bar) (PLACE yellow_bar))",
        "(HOLD pink_bar)",
    ] {
        for robots in ["1", "2"] {
            let setup = generated(text, robots, 3);
            let (report, world) = setup
                .run(|t| t.time_limit(Duration::from_secs(300)))
                .await
                .unwrap();
            assert_valid(&setup.tree, &report);
            assert!(world.objects.iter().all(|o| o.held_by.is_none()), "{text}");
        }
    }
}

/// Only robot1 can reach `b`, and robot1 is nearer the object to hold (and wins ties): were it
/// to hold, it would wait for itself. An agent never takes a hold whose action has a leaf only it can do.
#[tokio::test(start_paused = true)]
async fn an_agent_never_holds_when_the_action_needs_it() {
    let scenario = |hold_at: &str| {
        format!(
            "task: (WHILE (HOLD a) (PLACE b))\n\
             robots:\n  - {{name: robot1, base: [0.0, 0.6, -90]}}\n  - {{name: robot2, base: [0.0, -0.6, 90]}}\n\
             objects:\n  - {{name: a, shape: {{box: {{size: [0.05, 0.05, 0.08]}}}}, at: {hold_at}, goal: [-0.1, 0.0]}}\n\
             \x20 - {{name: b, shape: {{box: {{size: [0.05, 0.05, 0.08]}}}}, at: [0.0, 0.58], goal: [0.1, 0.4]}}\n"
        )
    };
    let text = scenario("[0.0, 0.3]");
    let scn = Scenario::from_text(&text, "test").unwrap();
    let setup = Setup::from_scenario(&scn, "test", None, Some(1), Metric::Grasp).unwrap();
    let (report, _) = setup
        .run(|t| t.time_limit(Duration::from_secs(300)))
        .await
        .unwrap();
    assert_valid(&setup.tree, &report);
    let hold = attempts(&report.trace, &[0]);
    assert!(hold.iter().all(|h| h.agent == "robot2"), "{hold:?}");
    assert_eq!(attempts(&report.trace, &[1])[0].agent, "robot1");

    // With the object to hold out of robot2's reach too, nobody can do it: refused.
    let text = scenario("[0.0, 0.56]").replace("goal: [-0.1, 0.0]", "goal: [0.1, 0.3]");
    let scn = Scenario::from_text(&text, "test").unwrap();
    let setup = Setup::from_scenario(&scn, "test", None, Some(1), Metric::Grasp).unwrap();
    let err = setup.run(|t| t).await.unwrap_err();
    assert!(err.to_string().contains("only robot1 can hold a"), "{err}");
}

/// A hold pose out of reach: the holder holds where the lift left the object.
#[tokio::test(start_paused = true)]
async fn a_holder_that_cannot_reach_the_hold_pose_holds_where_it_is() {
    let setup = generated("(THEN (WHILE (HOLD h) (PLACE b)) (PLACE c))", "2", 5);
    let report = team_of(&setup, "h", 0, true)
        .run(&setup.tree)
        .await
        .unwrap();
    assert_valid(&setup.tree, &report);
    assert_eq!(
        attempts(&report.trace, &[0, 0]).len(),
        1,
        "one hold, not failed"
    );
}

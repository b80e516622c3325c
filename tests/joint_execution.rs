//! Property test: random trees, worlds, team sizes and message delays, judged by the
//! independent checker (`grove_framework::verify`), which knows nothing of the executor.
//!
//! Trees mix THEN, AND, OR and WHILE: a WHILE is `(HOLD oX)` and an action subtree, in either
//! order, nested anywhere. WHILEs nested `d` deep need `d + 1` agents (a chain of nested holds
//! and one arm to work: the runtime's counted hold admission); a team too small is refused by
//! `Team::check` before anything starts, which the test checks too, then runs the tree with
//! enough agents. Independent WHILEs with few agents (the AND-of-two-WHILEs deadlock) are
//! among the shapes generated.

mod team_support;

use team_support::long_reach;

use grove_agents::scenario::RobotSpec;
use grove_agents::{robots_from_arg, Metric, Setup};
use grove_framework::runtime::{block_on_virtual, Delays, RunError};
use grove_framework::task::{GoalKind, Leaf, Node, Tree};
use grove_framework::verify;
use proptest::prelude::*;
use std::time::Duration;

/// The shape of a tree; objects are named afterwards so that each appears once.
#[derive(Clone, Debug)]
enum Shape {
    Leaf {
        target: bool,
    },
    Goal(u8, Vec<Shape>),
    /// `(WHILE (HOLD oX) action)`, or with the hold written second.
    While {
        hold_first: bool,
        action: Box<Shape>,
    },
}

fn shape() -> impl Strategy<Value = Shape> {
    let leaf = prop_oneof![
        4 => Just(Shape::Leaf { target: false }),
        1 => Just(Shape::Leaf { target: true }),
    ];
    leaf.prop_recursive(4, 20, 4, |inner| {
        prop_oneof![
            3 => (0u8..3, prop::collection::vec(inner.clone(), 2..=4))
                .prop_map(|(k, c)| Shape::Goal(k, c)),
            1 => (any::<bool>(), inner).prop_map(|(hold_first, a)| Shape::While {
                hold_first,
                action: Box::new(a),
            }),
        ]
    })
}

fn leaves(s: &Shape) -> usize {
    match s {
        Shape::Leaf { .. } => 1,
        Shape::Goal(_, c) => c.iter().map(leaves).sum(),
        Shape::While { action, .. } => 1 + leaves(action),
    }
}

/// How deeply WHILEs nest (a WHILE in another's action counts one more).
fn depth(s: &Shape) -> usize {
    match s {
        Shape::Leaf { .. } => 0,
        Shape::Goal(_, c) => c.iter().map(depth).max().unwrap_or(0),
        Shape::While { action, .. } => 1 + depth(action),
    }
}

/// The least team that can carry a shape out: one agent, or one per nested hold plus one.
fn needed(s: &Shape) -> usize {
    match depth(s) {
        0 => 1,
        d => d + 1,
    }
}

fn build(s: &Shape, next: &mut usize) -> Node {
    match s {
        Shape::Leaf { target } => {
            let i = *next;
            *next += 1;
            if *target {
                Node::Leaf(Leaf::placed(
                    "PLACE",
                    format!("o{i}"),
                    format!("t{i}"),
                    "next+to",
                ))
            } else {
                Node::Leaf(Leaf::new("PLACE", format!("o{i}")))
            }
        }
        Shape::Goal(k, children) => {
            let kind = [GoalKind::Then, GoalKind::And, GoalKind::Or][*k as usize].clone();
            Node::goal(kind, children.iter().map(|c| build(c, next)).collect())
        }
        Shape::While { hold_first, action } => {
            let i = *next;
            *next += 1;
            let hold = Node::Leaf(Leaf::new("HOLD", format!("o{i}")));
            let action = build(action, next);
            let children = if *hold_first {
                vec![hold, action]
            } else {
                vec![action, hold]
            };
            Node::goal(GoalKind::While, children)
        }
    }
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(500)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn joint_execution_keeps_every_constraint(
        shape in shape().prop_filter("at most 20 leaves, at most 5 agents needed", |s| {
            leaves(s) <= 20 && needed(s) <= 5
        }),
        asked in 1usize..=5,
        seed in any::<u64>(),
        max_delay_ms in prop_oneof![Just(0u64), 1u64..300],
    ) {
        let tree = Tree::new(build(&shape, &mut 0));
        if asked < needed(&shape) {
            // Too few agents for its WHILEs: refused before it starts, with a WHILE error.
            let robots = robots_from_arg(&asked.to_string()).unwrap();
            let setup = Setup::generated(tree.clone(), &robots, seed, Metric::Grasp)
                .map_err(|e| TestCaseError::fail(format!("setup: {e}")))?;
            let refused = block_on_virtual(setup.run(|team| team)).unwrap();
            prop_assert!(
                matches!(refused, Err(RunError::While { .. })),
                "{tree} with {asked} agents must be refused, got {:?}",
                refused.map(|(r, _)| r.completed)
            );
        }
        let robots = robots_from_arg(&asked.max(needed(&shape)).to_string()).unwrap();
        run_and_judge(&shape, &robots, seed, max_delay_ms)?;
    }

    /// Independent WHILEs competing for a team with hardly an arm to spare: the deadlock
    /// `(AND (WHILE (HOLD a) X) (WHILE (HOLD b) Y))` with two agents, and its relatives.
    #[test]
    fn independent_whiles_with_few_agents_never_deadlock(
        kind in 0u8..3,
        parts in prop::collection::vec(
            prop_oneof![
                3 => (any::<bool>(), shape().prop_filter("small", |s| leaves(s) <= 5))
                    .prop_map(|(hold_first, a)| Shape::While { hold_first, action: Box::new(a) }),
                1 => Just(Shape::Leaf { target: false }),
            ],
            2..=4,
        ).prop_filter("at most 4 agents needed", |p| p.iter().map(needed).max().unwrap_or(1) <= 4),
        extra in prop_oneof![3 => Just(0usize), 1 => Just(1usize)],
        seed in any::<u64>(),
        max_delay_ms in prop_oneof![Just(0u64), 1u64..300],
    ) {
        let shape = Shape::Goal(kind, parts);
        run_and_judge(&shape, &long_reach(needed(&shape) + extra), seed, max_delay_ms)?;
    }
}

/// Runs the tree of `shape` with `robots` and judges the trace.
fn run_and_judge(
    shape: &Shape,
    robots: &[RobotSpec],
    seed: u64,
    max_delay_ms: u64,
) -> Result<(), TestCaseError> {
    let tree = Tree::new(build(shape, &mut 0));
    let agents = robots.len();
    let setup = Setup::generated(tree.clone(), robots, seed, Metric::Grasp)
        .map_err(|e| TestCaseError::fail(format!("setup: {e}")))?;
    let (report, _) = block_on_virtual(setup.run(|team| {
        if max_delay_ms > 0 {
            team.delays(Delays {
                min: Duration::ZERO,
                max: Duration::from_millis(max_delay_ms),
                seed,
            })
        } else {
            team
        }
    }))
    .unwrap()
    .map_err(|e| TestCaseError::fail(format!("run: {e}")))?;
    prop_assert!(
        report.completed,
        "not completed: {tree} with {agents} agents"
    );
    let verdict = verify::check(&tree, &report.trace);
    prop_assert!(
        verdict.is_ok(),
        "{tree} with {agents} agents, delay {max_delay_ms} ms:\n{verdict}"
    );
    Ok(())
}

/// The checker is not a rubber stamp: the same real trace, tampered with, is rejected.
#[test]
fn the_checker_catches_a_leaf_done_twice_in_a_real_trace() {
    use grove_framework::trace::{EventKind, NodeState};
    let tree = grove_framework::parse("(THEN (PLACE a) (AND (PLACE b) (PLACE c)))").unwrap();
    let robots = robots_from_arg("2").unwrap();
    let setup = Setup::generated(tree.clone(), &robots, 5, Metric::Grasp).unwrap();
    let (report, _) = block_on_virtual(setup.run(|t| t)).unwrap().unwrap();
    assert!(verify::check(&tree, &report.trace).is_ok());
    // Replay robot1's execution of (PLACE a) as robot2's too.
    let mut trace = report.trace.clone();
    let copies: Vec<_> = trace
        .events
        .iter()
        .filter(|e| {
            e.path.0 == [0]
                && matches!(
                    e.kind,
                    EventKind::State {
                        state: NodeState::Working,
                        ..
                    }
                )
        })
        .cloned()
        .collect();
    let doer = copies[0].agent.clone();
    let other = robots
        .iter()
        .filter_map(|r| r.name.clone())
        .find(|n| *n != doer)
        .unwrap();
    let at = trace
        .events
        .iter()
        .position(|e| {
            e.path.0 == [0]
                && e.agent == other
                && matches!(
                    e.kind,
                    EventKind::State {
                        state: NodeState::Done,
                        ..
                    }
                )
        })
        .unwrap();
    let mut fake = copies[0].clone();
    fake.agent = other;
    trace.events.insert(at, fake);
    let verdict = verify::check(&tree, &trace);
    assert!(!verdict.is_ok(), "a leaf done twice must be caught");
}

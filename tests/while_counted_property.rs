//! Property test of counted hold admission (issue 13): independent WHILEs (nested up to two
//! deep) under AND, THEN or OR, with teams just big enough for two or three slots (`S·(D + 1)`
//! agents, or one more) so that several holds are under way at once, with message delays.
//! Every run must finish and pass the independent checker: no deadlock with every arm holding,
//! no leaf done twice, THEN order, one OR branch, every WHILE's hold kept. `PROPTEST_CASES`
//! sets the number of cases (48 by default, a few seconds).

mod team_support;

use team_support::long_reach;

use grove_agents::{Metric, Setup};
use grove_framework::runtime::{block_on_virtual, Delays};
use grove_framework::task::{GoalKind, Leaf, Node, Tree};
use grove_framework::verify;
use proptest::prelude::*;
use std::time::Duration;

/// The shape of a tree; objects are named afterwards so that each appears once.
#[derive(Clone, Debug)]
enum Shape {
    Leaf,
    Goal(u8, Vec<Shape>),
    While(Box<Shape>),
}

/// An action: a leaf, or THEN/AND/OR of two or three leaves, or a WHILE of one of these.
fn action() -> impl Strategy<Value = Shape> {
    let plain = prop_oneof![
        2 => Just(Shape::Leaf),
        2 => (0u8..3, prop::collection::vec(Just(Shape::Leaf), 2..=3))
            .prop_map(|(k, c)| Shape::Goal(k, c)),
    ];
    prop_oneof![
        3 => plain.clone(),
        1 => plain.prop_map(|a| Shape::While(Box::new(a))),
    ]
}

/// Two to four parts under one goal, most of them WHILEs.
fn tree() -> impl Strategy<Value = Shape> {
    let part = prop_oneof![
        4 => action().prop_map(|a| Shape::While(Box::new(a))),
        1 => Just(Shape::Leaf),
    ];
    (0u8..3, prop::collection::vec(part, 2..=4)).prop_map(|(k, c)| Shape::Goal(k, c))
}

/// How deeply WHILEs nest.
fn depth(s: &Shape) -> usize {
    match s {
        Shape::Leaf => 0,
        Shape::Goal(_, c) => c.iter().map(depth).max().unwrap_or(0),
        Shape::While(a) => 1 + depth(a),
    }
}

fn build(s: &Shape, next: &mut usize) -> Node {
    match s {
        Shape::Leaf => {
            *next += 1;
            Node::Leaf(Leaf::new("PLACE", format!("o{next}")))
        }
        Shape::Goal(k, children) => {
            let kind = [GoalKind::Then, GoalKind::And, GoalKind::Or][*k as usize].clone();
            Node::goal(kind, children.iter().map(|c| build(c, next)).collect())
        }
        Shape::While(a) => {
            *next += 1;
            let hold = Node::Leaf(Leaf::new("HOLD", format!("o{next}")));
            Node::goal(GoalKind::While, vec![hold, build(a, next)])
        }
    }
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(48)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn counted_holds_never_deadlock_nor_break_a_constraint(
        shape in tree(),
        slots in 2usize..=3,
        extra in 0usize..=1,
        seed in any::<u64>(),
        max_delay_ms in prop_oneof![Just(0u64), 1u64..200],
    ) {
        let d = depth(&shape).max(1);
        let agents = slots * (d + 1) + extra;
        let tree = Tree::new(build(&shape, &mut 0));
        let setup = Setup::generated(tree.clone(), &long_reach(agents), seed, Metric::Grasp)
            .map_err(|e| TestCaseError::fail(format!("setup: {e}")))?;
        let (report, _) = block_on_virtual(setup.run(|team| {
            team.delays(Delays {
                min: Duration::ZERO,
                max: Duration::from_millis(max_delay_ms),
                seed,
            })
            .time_limit(Duration::from_secs(1200))
        }))
        .unwrap()
        .map_err(|e| TestCaseError::fail(format!("run: {e}")))?;
        prop_assert!(report.completed, "not completed: {tree} with {agents} agents");
        let verdict = verify::check(&tree, &report.trace);
        prop_assert!(
            verdict.is_ok(),
            "{tree} with {agents} agents, delay {max_delay_ms} ms:\n{verdict}"
        );
    }
}

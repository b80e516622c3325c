//! Hand-made traces: good runs pass, and each rule broken on purpose is caught.

use super::*;
use crate::task::{parse, GoalKind, Leaf, Node, Path};
use crate::trace::{Event, EventKind, NodeState};

/// Builds a trace for a tree; events are kept in time order, and events at the same time in
/// the order they were added (which is how ties are set up on purpose).
struct Run {
    tree: Tree,
    agents: Vec<&'static str>,
    events: Vec<(f64, usize, Event)>,
}

impl Run {
    fn new(tree: &str, agents: &[&'static str]) -> Run {
        Run::of(parse(tree).expect("test tree"), agents)
    }

    fn of(tree: Tree, agents: &[&'static str]) -> Run {
        Run {
            tree,
            agents: agents.to_vec(),
            events: Vec::new(),
        }
    }

    fn label(&self, path: &[usize]) -> String {
        self.tree
            .get(&Path(path.to_vec()))
            .map_or_else(|| "(UNKNOWN thing)".to_string(), Node::label)
    }

    fn push(&mut self, t: f64, agent: &str, path: &[usize], kind: EventKind) -> &mut Run {
        let seq = self.events.len();
        self.events.push((
            t,
            seq,
            Event {
                t,
                agent: agent.to_string(),
                path: Path(path.to_vec()),
                kind,
            },
        ));
        self
    }

    fn state(&mut self, t: f64, agent: &str, path: &[usize], state: NodeState) -> &mut Run {
        let node = self.label(path);
        self.push(t, agent, path, EventKind::State { node, state })
    }

    fn fail(&mut self, t: f64, agent: &str, path: &[usize]) -> &mut Run {
        self.push(t, agent, path, EventKind::GraspFailed)
    }

    /// `agent` works on the leaf from `t0` to `t1`, then every other agent learns it at `t1`.
    fn does(&mut self, agent: &str, path: &[usize], t0: f64, t1: f64) -> &mut Run {
        self.state(t0, agent, path, NodeState::Working);
        self.state(t1, agent, path, NodeState::Done);
        self.learn(agent, path, t1)
    }

    /// Every agent but `doer` records the leaf done at `t`.
    fn learn(&mut self, doer: &str, path: &[usize], t: f64) -> &mut Run {
        for a in self.agents.clone() {
            if a != doer {
                self.state(t, a, path, NodeState::Done);
            }
        }
        self
    }

    fn trace(&self) -> Trace {
        let mut events = self.events.clone();
        events.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        Trace {
            events: events.into_iter().map(|(_, _, e)| e).collect(),
        }
    }

    fn check(&self) -> Verdict {
        check(&self.tree, &self.trace())
    }

    fn partial(&self) -> Verdict {
        check_partial(&self.tree, &self.trace())
    }
}

fn only(verdict: &Verdict, rule: Rule) -> Vec<Violation> {
    assert!(
        verdict.violations.iter().all(|v| v.rule() == rule),
        "expected only {rule} violations:\n{verdict}"
    );
    assert!(
        verdict.breaks(rule),
        "expected a {rule} violation:\n{verdict}"
    );
    verdict.violations.clone()
}

// ---------------------------------------------------------------- good runs

#[test]
fn a_good_run_passes() {
    let mut r = Run::new(
        "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))",
        &["robot1", "robot2"],
    );
    for a in ["robot1", "robot2"] {
        r.state(0.0, a, &[], NodeState::Active);
        r.state(0.0, a, &[0], NodeState::Active);
    }
    r.state(0.5, "robot1", &[], NodeState::Working);
    r.does("robot1", &[0], 0.5, 3.0);
    r.does("robot2", &[1, 1], 3.0, 6.0);
    r.does("robot1", &[1, 0], 3.5, 5.0);
    for a in ["robot1", "robot2"] {
        r.state(6.0, a, &[1], NodeState::Done);
        r.state(6.0, a, &[], NodeState::Done);
    }
    let v = r.check();
    assert!(v.is_ok(), "{v}");
    assert!(v.summary.complete);
    assert_eq!(v.summary.carried_out, 3);
    assert_eq!(v.summary.executions, vec![2, 1]);
    assert_eq!(v.summary.agents, vec!["robot1", "robot2"]);
    assert_eq!(v.summary.makespan, 6.0);
    let text = v.to_string();
    assert!(text.starts_with("verdict: ok"), "{text}");
    assert!(
        text.contains("3 of 3 leaves carried out (robot1 2, robot2 1)"),
        "{text}"
    );
}

#[test]
fn goal_labels_may_be_the_head_word_or_the_whole_notation() {
    let mut r = Run::new("(AND (PLACE a) (PLACE b))", &["r1"]);
    r.push(
        0.0,
        "r1",
        &[],
        EventKind::State {
            node: "(AND (PLACE a) (PLACE b))".into(),
            state: NodeState::Active,
        },
    );
    r.state(0.0, "r1", &[], NodeState::Working);
    r.does("r1", &[0], 0.0, 1.0).does("r1", &[1], 1.0, 2.0);
    let v = r.check();
    assert!(v.is_ok(), "{v}");
}

#[test]
fn a_good_while_run_passes_in_either_child_order() {
    for (tree, hold, action) in [
        (
            "(WHILE (HOLD green) (THEN (PLACE yellow) (PLACE pink)))",
            [0],
            [1],
        ),
        (
            "(WHILE (THEN (PLACE yellow) (PLACE pink)) (HOLD green))",
            [1],
            [0],
        ),
    ] {
        let mut r = Run::new(tree, &["r1", "r2", "r3"]);
        r.state(0.0, "r1", &hold, NodeState::Working);
        r.does("r2", &[action[0], 0], 2.0, 4.0);
        r.does("r3", &[action[0], 1], 4.0, 7.0);
        r.state(9.0, "r1", &hold, NodeState::Done);
        r.learn("r1", &hold, 9.0);
        let v = r.check();
        assert!(v.is_ok(), "{tree}\n{v}");
    }
}

#[test]
fn a_good_or_run_and_a_retry_after_a_failure_pass() {
    let mut r = Run::new("(OR (PLACE blue) (PLACE pink))", &["r1", "r2"]);
    r.state(0.0, "r1", &[1], NodeState::Working);
    r.fail(2.0, "r1", &[1]);
    r.state(2.0, "r1", &[1], NodeState::Active);
    r.does("r2", &[1], 2.0, 5.0);
    let v = r.check();
    assert!(v.is_ok(), "{v}");
    assert_eq!(v.summary.other_attempts, 1);
    assert_eq!(v.summary.executions, vec![0, 1]);
}

#[test]
fn a_failure_followed_by_done_is_an_execution() {
    let mut r = Run::new("(PLACE cup)", &["r1"]);
    r.state(0.0, "r1", &[], NodeState::Working);
    r.fail(1.0, "r1", &[]);
    r.state(3.0, "r1", &[], NodeState::Done);
    let v = r.check();
    assert!(v.is_ok(), "{v}");
    assert_eq!(v.summary.executions, vec![1]);
}

#[test]
fn a_hold_outside_a_while_is_an_ordinary_leaf() {
    let mut r = Run::new("(THEN (PLACE yellow_bar) (HOLD magenta_bar))", &["r1"]);
    r.does("r1", &[0], 0.0, 1.0).does("r1", &[1], 1.0, 4.0);
    let v = r.check();
    assert!(v.is_ok(), "{v}");
}

#[test]
fn a_custom_goal_completes_when_all_children_do() {
    let tree = Tree::new(Node::goal(
        GoalKind::Custom("SOMETIME".into()),
        vec![Node::leaf("PLACE", "a"), Node::leaf("PLACE", "b")],
    ));
    let mut r = Run::of(tree, &["r1"]);
    r.does("r1", &[1], 0.0, 1.0);
    assert!(r.check().breaks(Rule::Completion));
    r.does("r1", &[0], 1.0, 2.0);
    let v = r.check();
    assert!(v.is_ok(), "{v}");
}

#[test]
fn a_trace_read_from_json_lines_is_checked() {
    let tree = parse("(THEN (PLACE cup) (PLACE tea))").expect("tree");
    let trace = Trace::from_json_lines(concat!(
        r#"{"t": 0.0, "agent": "r1", "path": [0], "node": "(PLACE cup)", "state": "working"}"#,
        "\n",
        r#"{"t": 2.0, "agent": "r1", "path": [0], "node": "(PLACE cup)", "state": "done"}"#,
        "\n",
        r#"{"t": 2.0, "agent": "r2", "path": [0], "node": "(PLACE cup)", "state": "done"}"#,
        "\n",
        r#"{"t": 2.0, "agent": "r2", "path": [1], "node": "(PLACE tea)", "state": "working"}"#,
        "\n",
        r#"{"t": 3.0, "agent": "r2", "path": [1], "node": "(PLACE tea)", "state": "done"}"#,
        "\n",
        r#"{"t": 3.0, "agent": "r1", "path": [1], "node": "(PLACE tea)", "state": "done"}"#,
        "\n",
    ));
    assert!(check(&tree, &trace).is_ok(), "{}", check(&tree, &trace));
    // The same lines with r2 starting the tea before the cup is finished.
    let early = Trace {
        events: vec![
            trace.events[0].clone(),
            trace.events[3].clone(),
            trace.events[1].clone(),
            trace.events[2].clone(),
            trace.events[4].clone(),
            trace.events[5].clone(),
        ],
    };
    let v = check(&tree, &early);
    assert!(v.breaks(Rule::ThenOrder), "{v}");
    assert!(!v.breaks(Rule::Malformed), "{v}");
}

// ---------------------------------------------------------------- (a) once

#[test]
fn a_leaf_done_twice_is_caught() {
    let mut r = Run::new("(AND (PLACE cup) (PLACE tea))", &["r1", "r2"]);
    r.does("r1", &[0], 0.0, 2.0);
    r.does("r2", &[1], 0.0, 3.0);
    r.does("r2", &[0], 3.0, 4.0);
    let v = only(&r.check(), Rule::Once);
    assert_eq!(v.len(), 1, "{v:?}");
    match &v[0] {
        Violation::CarriedOutTwice {
            leaf, executions, ..
        } => {
            assert_eq!(*leaf, Path(vec![0]));
            let who: Vec<&str> = executions.iter().map(|e| e.agent.as_str()).collect();
            assert_eq!(who, ["r1", "r2"]);
            assert_eq!(executions[1].start.t, 3.0);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn two_agents_on_one_leaf_at_once_are_caught_even_when_one_gives_up() {
    let mut r = Run::new("(PLACE cup)", &["r1", "r2"]);
    r.state(0.0, "r1", &[], NodeState::Working);
    r.state(1.0, "r2", &[], NodeState::Working);
    r.state(1.5, "r2", &[], NodeState::Active);
    r.state(3.0, "r1", &[], NodeState::Done);
    r.learn("r1", &[], 3.0);
    let v = only(&r.check(), Rule::Once);
    assert!(
        matches!(&v[..], [Violation::SharedLeaf { first, second }]
            if first.agent == "r1" && second.agent == "r2" && second.outcome == Outcome::Stopped),
        "{v:?}"
    );
}

#[test]
fn handing_a_leaf_over_at_the_same_instant_is_not_an_overlap() {
    let mut r = Run::new("(PLACE cup)", &["r1", "r2"]);
    r.state(0.0, "r1", &[], NodeState::Working);
    r.state(2.0, "r1", &[], NodeState::Active);
    r.state(2.0, "r2", &[], NodeState::Working);
    r.state(4.0, "r2", &[], NodeState::Done);
    r.learn("r2", &[], 4.0);
    let v = r.check();
    assert!(v.is_ok(), "{v}");
}

// ---------------------------------------------------------------- (b) one at a time

#[test]
fn one_agent_on_two_leaves_at_once_is_caught() {
    let mut r = Run::new("(AND (PLACE cup) (PLACE tea))", &["r1"]);
    r.does("r1", &[0], 0.0, 3.0);
    r.does("r1", &[1], 2.0, 4.0);
    let v = only(&r.check(), Rule::OneAtATime);
    assert!(
        matches!(&v[..], [Violation::AgentOverlap { agent, first, second }]
            if agent == "r1" && first.leaf == Path(vec![0]) && second.leaf == Path(vec![1])),
        "{v:?}"
    );
}

#[test]
fn a_finish_recorded_before_a_start_at_the_same_time_is_before() {
    let mut r = Run::new("(THEN (PLACE cup) (PLACE tea))", &["r1"]);
    r.does("r1", &[0], 0.0, 2.0).does("r1", &[1], 2.0, 4.0);
    assert!(r.check().is_ok());

    // The same times, but the start recorded before the finish.
    let mut r = Run::new("(THEN (PLACE cup) (PLACE tea))", &["r1"]);
    r.state(0.0, "r1", &[0], NodeState::Working);
    r.state(2.0, "r1", &[1], NodeState::Working);
    r.state(2.0, "r1", &[0], NodeState::Done);
    r.state(4.0, "r1", &[1], NodeState::Done);
    let v = r.check();
    assert!(v.breaks(Rule::OneAtATime), "{v}");
    assert!(v.breaks(Rule::ThenOrder), "{v}");
}

// ---------------------------------------------------------------- (c) THEN

#[test]
fn a_broken_then_order_is_caught() {
    let mut r = Run::new(
        "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))",
        &["r1", "r2"],
    );
    r.does("r1", &[0], 0.0, 3.0);
    r.does("r2", &[1, 1], 2.0, 5.0);
    r.does("r1", &[1, 0], 3.0, 4.0);
    let v = only(&r.check(), Rule::ThenOrder);
    assert!(
        matches!(&v[..], [Violation::ThenOrder { goal, earlier, later }]
            if goal.0.is_empty() && earlier.leaf == Path(vec![0]) && later.leaf == Path(vec![1, 1])),
        "{v:?}"
    );
}

#[test]
fn a_failed_attempt_in_an_earlier_child_counts_for_then() {
    let mut r = Run::new("(THEN (PLACE cup) (PLACE tea))", &["r1", "r2"]);
    r.state(0.0, "r1", &[0], NodeState::Working);
    r.does("r2", &[1], 1.0, 2.0);
    r.fail(3.0, "r1", &[0]);
    r.state(3.0, "r1", &[0], NodeState::Active);
    let v = r.partial();
    assert!(
        matches!(&only(&v, Rule::ThenOrder)[..], [Violation::ThenOrder { earlier, .. }]
            if earlier.outcome == Outcome::Failed),
        "{v}"
    );
}

#[test]
fn then_compares_every_earlier_child_not_only_the_previous_one() {
    let mut r = Run::new("(THEN (PLACE a) (PLACE b) (PLACE c))", &["r1", "r2"]);
    r.state(0.0, "r1", &[0], NodeState::Working);
    r.does("r2", &[2], 1.0, 2.0);
    let v = r.partial();
    assert!(
        matches!(&only(&v, Rule::ThenOrder)[..], [Violation::ThenOrder { earlier, later, .. }]
            if earlier.leaf == Path(vec![0]) && earlier.end.is_none() && later.leaf == Path(vec![2])),
        "{v}"
    );
}

// ---------------------------------------------------------------- (d) OR

#[test]
fn two_or_branches_are_caught_even_a_failed_one() {
    let mut r = Run::new(
        "(THEN (PLACE cup) (OR (PLACE blue) (PLACE pink)))",
        &["r1", "r2"],
    );
    r.does("r1", &[0], 0.0, 1.0);
    r.state(1.0, "r1", &[1, 0], NodeState::Working);
    r.fail(2.0, "r1", &[1, 0]);
    r.state(2.0, "r1", &[1, 0], NodeState::Inactive);
    r.does("r2", &[1, 1], 2.5, 4.0);
    let v = only(&r.check(), Rule::OrOneBranch);
    match &v[..] {
        [Violation::OrBranches { goal, branches }] => {
            assert_eq!(*goal, Path(vec![1]));
            assert_eq!(branches.len(), 2);
            assert_eq!(branches[0].outcome, Outcome::Failed);
            assert_eq!(branches[1].agent, "r2");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn two_complete_or_branches_are_also_incomplete() {
    let mut r = Run::new("(OR (PLACE blue) (PLACE pink))", &["r1"]);
    r.does("r1", &[0], 0.0, 1.0).does("r1", &[1], 1.0, 2.0);
    let v = r.check();
    assert!(v.breaks(Rule::OrOneBranch), "{v}");
    assert!(
        v.violations
            .iter()
            .any(|x| matches!(x, Violation::Incomplete { missing, .. }
            if missing == &[Missing::TooManyBranches { path: Path::root(), complete: 2 }])),
        "{v}"
    );
}

// ---------------------------------------------------------------- (e) WHILE

const WHILE: &str = "(THEN (WHILE (HOLD green) (AND (PLACE yellow) (PLACE purple))) (PLACE blue))";

#[test]
fn a_hold_released_early_is_caught() {
    let mut r = Run::new(WHILE, &["r1", "r2"]);
    r.state(0.0, "r1", &[0, 0], NodeState::Working);
    r.does("r2", &[0, 1, 0], 1.0, 3.0);
    r.state(4.0, "r1", &[0, 0], NodeState::Done);
    r.learn("r1", &[0, 0], 4.0);
    r.does("r2", &[0, 1, 1], 3.0, 6.0);
    r.does("r1", &[1], 6.0, 8.0);
    let v = only(&r.check(), Rule::WhileHold);
    assert!(
        matches!(&v[..], [Violation::HoldReleased { goal, hold, last_action }]
            if *goal == Path(vec![0]) && hold.agent == "r1" && last_action.leaf == Path(vec![0, 1, 1])),
        "{v:?}"
    );
}

#[test]
fn an_action_before_the_hold_is_caught() {
    let mut r = Run::new(WHILE, &["r1", "r2"]);
    r.state(0.0, "r2", &[0, 1, 0], NodeState::Working);
    r.state(0.0, "r1", &[0, 0], NodeState::Working);
    r.state(2.0, "r2", &[0, 1, 0], NodeState::Done);
    r.learn("r2", &[0, 1, 0], 2.0);
    r.does("r2", &[0, 1, 1], 2.0, 3.0);
    r.state(4.0, "r1", &[0, 0], NodeState::Done);
    r.learn("r1", &[0, 0], 4.0);
    r.does("r2", &[1], 4.0, 5.0);
    let v = only(&r.check(), Rule::WhileHold);
    assert!(
        matches!(&v[..], [Violation::HoldMissing { first_action, hold: Some(h), .. }]
            if first_action.agent == "r2" && h.agent == "r1"),
        "{v:?}"
    );
}

#[test]
fn a_holder_doing_an_action_leaf_is_caught_once() {
    let mut r = Run::new(WHILE, &["r1", "r2"]);
    r.state(0.0, "r1", &[0, 0], NodeState::Working);
    r.does("r2", &[0, 1, 0], 1.0, 3.0);
    r.does("r1", &[0, 1, 1], 2.0, 4.0);
    r.state(5.0, "r1", &[0, 0], NodeState::Done);
    r.learn("r1", &[0, 0], 5.0);
    r.does("r2", &[1], 5.0, 6.0);
    let v = only(&r.check(), Rule::WhileHold);
    assert!(
        matches!(&v[..], [Violation::HolderActs { hold, action, .. }]
            if hold.agent == "r1" && action.agent == "r1" && action.leaf == Path(vec![0, 1, 1])),
        "the overlap is reported once, as the holder acting:\n{v:?}"
    );
}

#[test]
fn a_holder_doing_an_action_leaf_after_letting_go_is_caught() {
    let mut r = Run::new(
        "(WHILE (HOLD green) (THEN (PLACE a) (PLACE b)))",
        &["r1", "r2"],
    );
    r.state(0.0, "r1", &[0], NodeState::Working);
    r.does("r2", &[1, 0], 1.0, 2.0);
    r.state(3.0, "r1", &[0], NodeState::Done);
    r.learn("r1", &[0], 3.0);
    r.does("r1", &[1, 1], 3.0, 5.0);
    let v = only(&r.check(), Rule::WhileHold);
    assert!(
        v.iter()
            .any(|x| matches!(x, Violation::HoldReleased { .. })),
        "{v:?}"
    );
    assert!(
        v.iter()
            .any(|x| matches!(x, Violation::HolderActs { action, .. } if action.agent == "r1")),
        "{v:?}"
    );
}

#[test]
fn a_holder_busy_with_another_leaf_is_caught() {
    let mut r = Run::new(
        "(AND (WHILE (HOLD green) (PLACE yellow)) (PLACE blue))",
        &["r1", "r2"],
    );
    r.state(0.0, "r1", &[0, 0], NodeState::Working);
    r.does("r2", &[0, 1], 1.0, 3.0);
    r.does("r1", &[1], 1.0, 2.0);
    r.state(4.0, "r1", &[0, 0], NodeState::Done);
    r.learn("r1", &[0, 0], 4.0);
    let v = only(&r.check(), Rule::WhileHold);
    assert!(
        matches!(&v[..], [Violation::HolderBusy { hold, other, .. }]
            if hold.leaf == Path(vec![0, 0]) && other.leaf == Path(vec![1])),
        "{v:?}"
    );
}

#[test]
fn a_while_of_the_wrong_shape_is_reported() {
    let tree = Tree::new(Node::goal(
        GoalKind::While,
        vec![
            Node::leaf("PLACE", "a"),
            Node::Leaf(Leaf::new("PLACE", "b")),
        ],
    ));
    let mut r = Run::of(tree, &["r1"]);
    r.does("r1", &[0], 0.0, 1.0).does("r1", &[1], 1.0, 2.0);
    let v = only(&r.check(), Rule::Malformed);
    assert!(matches!(&v[..], [Violation::BadWhile { .. }]), "{v:?}");
}

// ---------------------------------------------------------------- (f) completion

#[test]
fn an_incomplete_task_is_caught_and_a_partial_check_lets_it_pass() {
    let mut r = Run::new(
        "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))",
        &["r1", "r2"],
    );
    r.does("r1", &[0], 0.0, 3.0);
    r.does("r2", &[1, 1], 3.0, 6.0);
    r.state(6.0, "r1", &[], NodeState::Active);
    let v = only(&r.check(), Rule::Completion);
    match &v[..] {
        [Violation::Incomplete {
            missing,
            root_states,
        }] => {
            assert_eq!(
                missing,
                &[Missing::Leaf {
                    path: Path(vec![1, 0]),
                    label: "(PLACE sugar)".into()
                }]
            );
            assert_eq!(
                root_states,
                &[
                    ("r1".to_string(), Some(NodeState::Active)),
                    ("r2".to_string(), None)
                ]
            );
        }
        other => panic!("{other:?}"),
    }
    let p = r.partial();
    assert!(p.is_ok(), "{p}");
    assert!(!p.summary.complete);
    assert!(p.to_string().contains("completion not required"));
}

#[test]
fn an_or_with_no_branch_started_is_named() {
    let mut r = Run::new("(THEN (PLACE cup) (OR (PLACE blue) (PLACE pink)))", &["r1"]);
    r.does("r1", &[0], 0.0, 1.0);
    let v = only(&r.check(), Rule::Completion);
    assert!(
        matches!(&v[..], [Violation::Incomplete { missing, .. }]
            if missing == &[Missing::NoBranch { path: Path(vec![1]) }]),
        "{v:?}"
    );
}

#[test]
fn an_agent_that_never_learned_is_caught() {
    let mut r = Run::new("(AND (PLACE cup) (PLACE tea))", &["r1", "r2", "r3"]);
    r.does("r1", &[0], 0.0, 1.0);
    r.state(0.0, "r2", &[1], NodeState::Working);
    r.state(2.0, "r2", &[1], NodeState::Done);
    r.state(2.0, "r1", &[1], NodeState::Done);
    r.state(2.0, "r3", &[1], NodeState::Active);
    let v = only(&r.check(), Rule::Completion);
    assert!(
        matches!(&v[..], [Violation::NotLearned { leaf, agents, .. }]
            if *leaf == Path(vec![1]) && agents == &[("r3".to_string(), Some(NodeState::Active))]),
        "{v:?}"
    );
    assert!(r.partial().is_ok());
}

#[test]
fn an_agent_still_working_at_the_end_is_caught() {
    let mut r = Run::new("(AND (PLACE cup) (PLACE tea))", &["r1", "r2"]);
    r.does("r1", &[0], 0.0, 1.0).does("r1", &[1], 1.0, 2.0);
    r.state(2.5, "r2", &[1], NodeState::Working);
    let v = r.check();
    assert!(
        v.violations
            .iter()
            .any(|x| matches!(x, Violation::StillWorking { attempt } if attempt.agent == "r2")),
        "{v}"
    );
    // r1 had finished before r2 began: not two agents at once.
    assert!(!v.breaks(Rule::Once), "{v}");
}

// ---------------------------------------------------------------- malformed traces

#[test]
fn unknown_paths_and_wrong_labels_are_reported_once_with_a_count() {
    let mut r = Run::new("(AND (PLACE cup) (PLACE tea))", &["r1"]);
    r.does("r1", &[0], 0.0, 1.0).does("r1", &[1], 1.0, 2.0);
    r.state(2.0, "r1", &[5], NodeState::Active);
    r.state(2.0, "r1", &[5], NodeState::Done);
    for s in [NodeState::Active, NodeState::Active] {
        r.push(
            2.0,
            "r1",
            &[1],
            EventKind::State {
                node: "(PLACE sugar)".into(),
                state: s,
            },
        );
    }
    r.state(2.0, "r1", &[1], NodeState::Done);
    let v = only(&r.check(), Rule::Malformed);
    assert_eq!(v.len(), 2, "{v:?}");
    assert!(v.iter().any(
        |x| matches!(x, Violation::UnknownPath { path, occurrences: 2, .. }
        if *path == Path(vec![5]))
    ));
    assert!(v.iter().any(
        |x| matches!(x, Violation::LabelMismatch { expected, found, occurrences: 2, .. }
        if expected == "(PLACE tea)" && found == "(PLACE sugar)")
    ));
}

#[test]
fn time_going_back_is_reported() {
    let tree = parse("(PLACE cup)").expect("tree");
    let label = "(PLACE cup)".to_string();
    let ev = |t: f64, state| Event {
        t,
        agent: "r1".into(),
        path: Path::root(),
        kind: EventKind::State {
            node: label.clone(),
            state,
        },
    };
    let trace = Trace {
        events: vec![ev(2.0, NodeState::Working), ev(1.0, NodeState::Done)],
    };
    let v = check(&tree, &trace);
    assert!(
        matches!(&only(&v, Rule::Malformed)[..], [Violation::BadTime { at, previous }]
            if at.index == 1 && *previous == 2.0),
        "{v}"
    );
    let trace = Trace {
        events: vec![ev(0.0, NodeState::Working), ev(f64::NAN, NodeState::Done)],
    };
    assert!(check(&tree, &trace).breaks(Rule::Malformed));
}

#[test]
fn a_failure_outside_any_attempt_is_reported() {
    let mut r = Run::new("(AND (PLACE cup) (PLACE tea))", &["r1"]);
    r.fail(0.0, "r1", &[0]);
    r.fail(0.0, "r1", &[]);
    r.does("r1", &[0], 0.0, 1.0).does("r1", &[1], 1.0, 2.0);
    let v = only(&r.check(), Rule::Malformed);
    assert_eq!(v.len(), 2, "{v:?}");
    assert!(v
        .iter()
        .all(|x| matches!(x, Violation::StrayFailure { .. })));
}

#[test]
fn a_peer_done_that_nobody_did_is_reported() {
    let mut r = Run::new("(AND (PLACE cup) (PLACE tea))", &["r1", "r2"]);
    r.state(1.0, "r2", &[0], NodeState::Done);
    r.does("r1", &[0], 1.0, 2.0);
    r.does("r1", &[1], 2.0, 3.0);
    let v = only(&r.check(), Rule::Malformed);
    assert!(
        matches!(&v[..], [Violation::UnfoundedDone { agent, leaf, at, .. }]
            if agent == "r2" && *leaf == Path(vec![0]) && at.t == 1.0),
        "{v:?}"
    );
}

#[test]
fn a_peer_done_logged_just_before_the_doers_done_at_the_same_time_is_accepted() {
    let mut r = Run::new("(PLACE cup)", &["r1", "r2"]);
    r.state(0.0, "r1", &[], NodeState::Working);
    r.state(2.0, "r2", &[], NodeState::Done);
    r.state(2.0, "r1", &[], NodeState::Done);
    let v = r.check();
    assert!(v.is_ok(), "{v}");
}

// ---------------------------------------------------------------- the report

#[test]
fn the_report_is_numbered_and_names_rules_agents_leaves_and_times() {
    let mut r = Run::new(
        "(THEN (PLACE cup) (OR (PLACE blue) (PLACE pink)))",
        &["robot1", "robot2"],
    );
    r.does("robot1", &[0], 0.0, 3.0);
    r.does("robot2", &[1, 0], 2.0, 4.0);
    r.does("robot1", &[1, 1], 3.0, 5.0);
    let v = r.check();
    let text = v.to_string();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("verdict: 3 violations"), "{text}");
    assert!(lines[1].starts_with("  run: 9 events, 2 agents"), "{text}");
    assert!(text.contains("   1. [c: THEN order] THEN []"), "{text}");
    assert!(
        text.contains("[d: OR one branch] OR [1]: 2 branches started"),
        "{text}"
    );
    assert!(
        text.contains("[f: completion] the task is not complete"),
        "{text}"
    );
    assert!(
        text.contains("robot2 on (PLACE blue) [1, 0] from 2.00 s (#"),
        "{text}"
    );
}

#[test]
fn a_big_run_is_checked_quickly() {
    // AND of 3000 leaves, 5 agents each doing every fifth leaf in turn, all learning each.
    let n = 3000;
    let text = format!(
        "(AND {})",
        (0..n)
            .map(|i| format!("(PLACE o{i})"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    let agents = ["a0", "a1", "a2", "a3", "a4"];
    let mut r = Run::new(&text, &agents);
    for i in 0..n {
        let t = (i / 5) as f64;
        r.does(agents[i % 5], &[i], t, t + 1.0);
    }
    let start = std::time::Instant::now();
    let v = r.check();
    let took = start.elapsed();
    assert!(v.is_ok(), "{v}");
    assert_eq!(v.summary.events, n * 6);
    // Generous bound (debug build, shared machine): quadratic work would take minutes.
    assert!(took.as_secs() < 10, "took {took:?}");
}

#[test]
fn a_named_team_member_that_logged_nothing_never_learned() {
    let mut r = Run::new("(PLACE cup)", &["r1"]);
    r.does("r1", &[], 0.0, 1.0);
    assert!(r.check().is_ok());
    let options = Options {
        team: vec!["r1".into(), "r2".into()],
        ..Options::default()
    };
    let v = check_with(&r.tree, &r.trace(), &options);
    assert!(
        matches!(&only(&v, Rule::Completion)[..], [Violation::NotLearned { agents, .. }]
            if agents == &[("r2".to_string(), None)]),
        "{v}"
    );
    assert_eq!(v.summary.agents, vec!["r1", "r2"]);
}

/// Two holders die one after the other; the second had held to the end of the action, and its
/// teammates take its hold as done. Their `done` is backed by the second holder's attempt, not
/// the first's: the first died mid-action, and the action attempt under way then is covered.
#[test]
fn a_peer_done_is_backed_by_the_last_dead_attempt_before_it() {
    let agents = ["robot1", "robot2", "robot3"];
    let mut r = Run::new("(WHILE (HOLD o1) (PLACE o2))", &agents);
    let dead = || EventKind::Dead {
        reason: "killed".into(),
    };
    r.state(0.0, "robot1", &[0], NodeState::Working);
    r.state(1.0, "robot2", &[1], NodeState::Working);
    r.push(2.0, "robot1", &[], dead());
    r.state(2.0, "robot2", &[1], NodeState::Inactive);
    r.state(2.5, "robot3", &[0], NodeState::Working);
    r.does("robot2", &[1], 3.0, 5.0);
    r.push(6.0, "robot3", &[], dead());
    r.state(6.0, "robot2", &[0], NodeState::Done);
    let v = r.check();
    assert!(v.is_ok(), "{v}");
}

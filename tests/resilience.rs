//! A team that survives its members: agents killed mid-task, agents joining late, lost and
//! doubled messages, node actors that fail on every restart, and leaves nobody alive can do —
//! each run judged by the independent checker.

use grove_framework::runtime::{
    Act, Behaviour, BehaviourBook, Body, BoxFuture, Delays, IdealBody, LinkFaults, Outcome,
    RestartLimit, Team,
};
use grove_framework::task::Leaf;
use grove_framework::trace::EventKind;
use grove_framework::{parse, verify};
use std::sync::Arc;
use std::time::Duration;

/// A behaviour that takes two virtual seconds, fit as the body says.
struct Tap;

impl Behaviour for Tap {
    fn potential(&self, leaf: &Leaf, body: &dyn Body) -> f64 {
        body.capability(&leaf.object)
            .map_or(0.0, |c| c.distance_score)
    }
    fn perform(&self, _: Act) -> BoxFuture<'static, Outcome> {
        Box::pin(async {
            tokio::time::sleep(Duration::from_secs(2)).await;
            Outcome::Done
        })
    }
}

fn able(_: &str) -> f64 {
    1.0
}

fn team(n: usize) -> Team {
    let mut team = Team::new(
        grove_nodes::standard_rules(),
        BehaviourBook::new(Arc::new(Tap)),
    );
    for i in 1..=n {
        team = team.member(format!("robot{i}"), Arc::new(IdealBody::new(able)));
    }
    team
}

const TREE: &str = "(THEN (AND (PLACE a) (PLACE b) (PLACE c)) (OR (PLACE d) (PLACE e)) \
                    (AND (PLACE f) (PLACE g) (PLACE h) (PLACE i)))";

fn dead(report: &grove_framework::runtime::RunReport) -> Vec<String> {
    report
        .trace
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::Dead { .. }))
        .map(|e| e.agent.clone())
        .collect()
}

#[tokio::test(start_paused = true)]
async fn a_killed_agents_work_is_redone_by_the_others() {
    let tree = parse(TREE).unwrap();
    // robot2 dies one second into its first leaf.
    let report = team(3)
        .kill("robot2", Duration::from_secs(1))
        .run(&tree)
        .await
        .unwrap();
    assert!(report.completed, "{:?}", report.stall);
    assert_eq!(dead(&report), ["robot2"]);
    assert_eq!(report.dead, ["robot2"]);
    let verdict = verify::check(&tree, &report.trace);
    assert!(verdict.is_ok(), "{verdict}");
    // Its unfinished leaf was carried out by a survivor.
    let robot2_done = report.trace.events.iter().any(|e| {
        e.agent == "robot2"
            && matches!(&e.kind, EventKind::State { state, node } if *state == grove_framework::trace::NodeState::Done && node.starts_with("(PLACE"))
    });
    assert!(!robot2_done, "robot2 died before finishing anything");
    assert_eq!(verdict.summary.executions.iter().sum::<usize>(), 8);
}

#[tokio::test(start_paused = true)]
async fn the_team_finishes_while_one_capable_agent_survives() {
    let tree = parse(TREE).unwrap();
    let report = team(3)
        .kill("robot1", Duration::from_millis(500))
        .kill("robot3", Duration::from_secs(3))
        .run(&tree)
        .await
        .unwrap();
    assert!(report.completed, "{:?}", report.stall);
    let verdict = verify::check(&tree, &report.trace);
    assert!(verdict.is_ok(), "{verdict}");
    assert_eq!(report.dead, ["robot1", "robot3"]);
}

#[tokio::test(start_paused = true)]
async fn a_late_agent_joins_and_takes_part() {
    let tree = parse(TREE).unwrap();
    let report = team(2)
        .member("robot3", Arc::new(IdealBody::new(able)))
        .late("robot3", Duration::from_secs(3))
        .run(&tree)
        .await
        .unwrap();
    assert!(report.completed, "{:?}", report.stall);
    let verdict = verify::check(&tree, &report.trace);
    assert!(verdict.is_ok(), "{verdict}");
    let joined = report
        .trace
        .events
        .iter()
        .find(|e| e.kind == EventKind::Joined)
        .expect("a joined line");
    assert_eq!((joined.agent.as_str(), joined.t), ("robot3", 3.0));
    let first_of_robot3 = report
        .trace
        .events
        .iter()
        .find(|e| e.agent == "robot3" && e.kind != EventKind::Joined)
        .expect("robot3 took part");
    assert!(
        first_of_robot3.t >= 3.0,
        "nothing from robot3 before it joined"
    );
    // It learned what was done before it came, and did work of its own.
    assert_eq!(verdict.summary.agents.len(), 3);
    let i = verdict
        .summary
        .agents
        .iter()
        .position(|a| a == "robot3")
        .unwrap();
    assert!(verdict.summary.executions[i] > 0, "{verdict}");
}

#[tokio::test(start_paused = true)]
async fn lost_and_doubled_messages_change_nothing() {
    let tree = parse(TREE).unwrap();
    for seed in 0..20 {
        let report = team(3)
            .delays(Delays {
                min: Duration::ZERO,
                max: Duration::from_millis(200),
                seed,
            })
            .link_faults(LinkFaults {
                drop: 0.3,
                duplicate: 0.3,
                seed,
            })
            .run(&tree)
            .await
            .unwrap();
        assert!(report.completed, "seed {seed}: {:?}", report.stall);
        let verdict = verify::check(&tree, &report.trace);
        assert!(verdict.is_ok(), "seed {seed}: {verdict}");
        assert!(
            report.links.resent > 0,
            "seed {seed}: something was lost and resent"
        );
        assert!(
            report.links.duplicates > 0,
            "seed {seed}: something came twice"
        );
    }
}

/// A behaviour whose potential panics once the run is under way (the team's check before the
/// start asks once): the goal node that evaluates it on its leaf's behalf fails on every
/// restart.
struct Broken(std::sync::atomic::AtomicUsize);

impl Behaviour for Broken {
    fn potential(&self, _: &Leaf, _: &dyn Body) -> f64 {
        if self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed) == 0 {
            return 1.0;
        }
        panic!("a bug in the user's behaviour")
    }
    fn perform(&self, _: Act) -> BoxFuture<'static, Outcome> {
        Box::pin(async { Outcome::Done })
    }
}

#[tokio::test(start_paused = true)]
async fn a_node_failing_on_every_restart_escalates_instead_of_looping() {
    let tree = parse("(AND (PLACE a) (BREAK b))").unwrap();
    let broken = Broken(std::sync::atomic::AtomicUsize::new(0));
    let books = BehaviourBook::new(Arc::new(Tap)).with("BREAK", Arc::new(broken));
    let team = Team::new(grove_nodes::standard_rules(), books)
        .member("robot1", Arc::new(IdealBody::new(able)))
        .member("robot2", Arc::new(IdealBody::new(able)))
        .restart_limits(
            RestartLimit {
                max: 5,
                within: Duration::from_secs(10),
            },
            RestartLimit {
                max: 2,
                within: Duration::from_secs(60),
            },
        );
    let report = team.run(&tree).await.unwrap();
    assert!(!report.completed);
    let stall = report.stall.expect("the run says why it stopped");
    assert!(
        stall.why.contains("every agent of the team died"),
        "{stall}"
    );
    assert_eq!(report.dead.len(), 2);
    // Bounded: (5 + 1) node failures per incarnation, 3 incarnations, 2 agents.
    let restarts = report
        .trace
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Restarted)
        .count();
    assert!(restarts <= 2 * 3 * 5, "{restarts} restarts");
    assert!(report.makespan < 1.0, "ended at once, not at a time limit");
    let verdict = verify::check_partial(&tree, &report.trace);
    assert!(verdict.is_ok(), "{verdict}");
}

#[tokio::test(start_paused = true)]
async fn a_leaf_nobody_alive_can_do_ends_the_run_with_its_name() {
    // robot1 can do only `a`, robot2 only `b`; robot2 dies before `b`.
    let tree = parse("(THEN (PLACE a) (PLACE b))").unwrap();
    let report = Team::new(
        grove_nodes::standard_rules(),
        BehaviourBook::new(Arc::new(Tap)),
    )
    .member(
        "robot1",
        Arc::new(IdealBody::new(|o: &str| if o == "a" { 1.0 } else { 0.0 })),
    )
    .member(
        "robot2",
        Arc::new(IdealBody::new(|o: &str| if o == "b" { 1.0 } else { 0.0 })),
    )
    .kill("robot2", Duration::from_secs(1))
    .run(&tree)
    .await
    .unwrap();
    assert!(!report.completed);
    let stall = report.stall.expect("a stall");
    assert_eq!(stall.leaf, "(PLACE b)");
    assert!(
        stall.why.contains("robot1 cannot reach or grasp it"),
        "{stall}"
    );
    assert!(stall.why.contains("robot2 died"), "{stall}");
    assert!(report.makespan < 200.0, "promptly: {}", report.makespan);
    let verdict = verify::check_partial(&tree, &report.trace);
    assert!(verdict.is_ok(), "{verdict}");
}

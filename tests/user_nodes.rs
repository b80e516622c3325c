//! Users' own behaviours and goal kinds, through the public API only: a behaviour that fails
//! its first attempt at every leaf, and a custom goal kind — and the checker still passes.

use grove_framework::runtime::{
    Act, Behaviour, BehaviourBook, Body, BodyError, BoxFuture, Delays, GoalRule, GoalView,
    IdealBody, Outcome, Team,
};
use grove_framework::task::{GoalKind, Leaf};
use grove_framework::verify;
use std::collections::HashSet;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// Fails the first attempt at each object (whoever makes it), succeeds afterwards.
struct FlakyOnce {
    tried: Arc<Mutex<HashSet<String>>>,
}

impl Behaviour for FlakyOnce {
    fn potential(&self, leaf: &Leaf, body: &dyn Body) -> f64 {
        body.capability(&leaf.object)
            .map_or(0.0, |c| 0.1 + c.distance_score)
    }
    fn perform(&self, act: Act) -> BoxFuture<'static, Outcome> {
        let first = self
            .tried
            .lock()
            .map(|mut t| t.insert(act.leaf.object.clone()))
            .unwrap_or(false);
        Box::pin(async move {
            tokio::time::sleep(Duration::from_secs(2)).await;
            if first {
                Outcome::failed(BodyError::GraspFailed {
                    object: "it".into(),
                })
            } else {
                Outcome::Done
            }
        })
    }
}

/// LAST: a user-defined kind — all children, but the last one only after all others.
struct Last;

impl GoalRule for Last {
    fn activate(&self, view: &GoalView<'_>, active: &mut [bool]) {
        let n = view.children.len();
        let rest_done = view.children[..n - 1].iter().all(|c| c.done);
        for (i, a) in active.iter_mut().enumerate() {
            *a = !view.children[i].done && (i + 1 < n || rest_done);
        }
    }
    fn done(&self, view: &GoalView<'_>) -> bool {
        view.children.iter().all(|c| c.done)
    }
}

#[tokio::test(start_paused = true)]
async fn failures_are_retried_and_custom_kinds_obeyed() {
    let rules = grove_nodes::standard_rules().with(GoalKind::Custom("LAST".into()), Arc::new(Last));
    // Registered once: the rule book's parser knows LAST from here on.
    let tree = rules
        .parse(
            "(AND (LAST (PLACE a) (PLACE bb) (PLACE ccc)) (OR (PLACE d) (PLACE ee)) (PLACE fff))",
        )
        .unwrap();
    for agents in 1..=4 {
        let flaky = FlakyOnce {
            tried: Arc::new(Mutex::new(HashSet::new())),
        };
        let mut team =
            Team::new(rules.clone(), BehaviourBook::new(Arc::new(flaky))).delays(Delays {
                min: Duration::ZERO,
                max: Duration::from_millis(50),
                seed: agents as u64,
            });
        for i in 0..agents {
            let offset = i as f64 * 0.37;
            let body = IdealBody::new(move |o: &str| (offset + o.len() as f64 * 0.01).fract());
            team = team.member(format!("r{i}"), Arc::new(body));
        }
        let report = team.run(&tree).await.unwrap();
        assert!(report.completed, "{agents} agents");
        let verdict = verify::check(&tree, &report.trace);
        assert!(verdict.is_ok(), "{agents} agents:\n{verdict}");
        let failures = report
            .trace
            .events
            .iter()
            .filter(|e| e.kind == grove_framework::trace::EventKind::GraspFailed)
            .count();
        assert_eq!(failures, 5, "one failed attempt per leaf carried out");
        // LAST: (PLACE ccc) starts only after a and bb are done.
        let t = |path: &[usize], state| {
            report
                .trace
                .events
                .iter()
                .filter(|e| e.path.0 == path && e.state() == Some(state))
                .map(|e| e.t)
                .collect::<Vec<_>>()
        };
        use grove_framework::trace::NodeState::{Done, Working};
        let first_ccc = t(&[0, 2], Working).into_iter().fold(f64::MAX, f64::min);
        let last_rest = t(&[0, 0], Done)
            .into_iter()
            .chain(t(&[0, 1], Done))
            .fold(0.0, f64::max);
        assert!(first_ccc >= last_rest, "{agents} agents: LAST broken");
    }
}

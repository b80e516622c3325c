//! Big tasks in the default world: the table grows (a long table, robots spread along it) so
//! that every object of a task fits, each graspable by some robot of the team.

use grove_agents::{robots_from_arg, Metric, Setup};
use grove_framework::{task::Node, task::Tree, verify};
use std::process::Command;

fn flat_places(n: usize) -> Tree {
    Tree::new(Node::and(
        (1..=n)
            .map(|i| Node::leaf("PLACE", &format!("p{i}")))
            .collect(),
    ))
}

#[test]
fn three_hundred_leaves_with_six_robots_run_valid_and_completed_on_the_command_line() {
    let task = flat_places(300).to_string();
    let out = Command::new(env!("CARGO_BIN_EXE_grove"))
        .args(["run", "--task", &task, "--robots", "6", "--json"])
        .output()
        .expect("grove runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).expect("utf-8");
    let trace = grove_framework::trace::Trace::from_json_lines(&stdout);
    let tree = grove_framework::parse(&task).expect("the task parses");
    let verdict = verify::check(&tree, &trace);
    assert!(verdict.is_ok(), "{verdict}");
    // Every robot of the team worked on some of the leaves.
    let workers: std::collections::BTreeSet<String> = stdout
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter(|v| v["state"] == "working")
        .map(|v| v["agent"].as_str().unwrap_or("").to_string())
        .collect();
    assert_eq!(workers.len(), 6, "only {workers:?} worked");
}

#[test]
fn every_generated_object_of_a_big_world_is_graspable_well_by_some_robot() {
    for (n, robots) in [
        (30, "2"),
        (120, "4"),
        (200, "pr2,baxter,pr2,baxter,pr2,baxter"),
    ] {
        let robots = robots_from_arg(robots).expect("robots");
        let setup = Setup::generated(flat_places(n), &robots, 7, Metric::Grasp)
            .unwrap_or_else(|e| panic!("{n} objects: {e}"));
        let mut world = setup.world.clone();
        assert_eq!(world.objects.len(), n);
        for o in 0..world.objects.len() {
            let goal = world.objects[o].goal.expect("a goal spot");
            let able: Vec<usize> = (0..world.robots.len())
                .filter(|&r| world.reaches(r, &goal))
                .collect();
            let best = able
                .into_iter()
                .map(|r| world.grasp_score(r, o))
                .fold(0.0, f32::max);
            assert!(
                best >= grove_agents::scenario::GENERATED_MIN_SCORE,
                "{n} objects: `{}` scores {best}",
                world.objects[o].name
            );
        }
        // Spots are apart from each other.
        let mut spots: Vec<_> = world
            .objects
            .iter()
            .map(|o| o.pose.translation.vector)
            .collect();
        spots.extend(
            world
                .objects
                .iter()
                .filter_map(|o| o.goal.map(|g| g.coords)),
        );
        for (i, a) in spots.iter().enumerate() {
            for b in &spots[i + 1..] {
                let gap = ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt();
                assert!(gap >= grove_agents::scenario::SPACING * 0.99, "{n}: {gap}");
            }
        }
    }
}

#[test]
fn a_task_too_big_for_its_team_is_refused_with_how_many_robots_it_would_need() {
    let Err(err) = Setup::generated(
        flat_places(400),
        &robots_from_arg("1").expect("one"),
        1,
        Metric::Grasp,
    ) else {
        panic!("400 objects do not fit within one robot's reach");
    };
    let msg = err.to_string();
    assert!(msg.contains("within reach of 1 robots"), "{msg}");
    assert!(!msg.contains('\n'), "{msg}");
}

#[test]
fn small_tasks_keep_the_round_table() {
    let robots = robots_from_arg("3").expect("three");
    let setup = Setup::generated(flat_places(20), &robots, 3, Metric::Grasp).expect("setup");
    for o in &setup.world.objects {
        let p = o.pose.translation.vector;
        assert!(
            p.x.abs() <= grove_agents::scenario::TABLE_HALF_X,
            "{}",
            o.name
        );
        assert!(
            p.y.abs() <= grove_agents::scenario::TABLE_HALF_Y,
            "{}",
            o.name
        );
    }
}

mod bounded_rounds {
    //! Decision rounds that evaluate from the highest potential bound down choose exactly what
    //! evaluating every leaf chooses, with far fewer evaluations.

    use grove_framework::runtime::{
        block_on_virtual, Act, Behaviour, BehaviourBook, Body, BoxFuture, IdealBody, Outcome, Team,
    };
    use grove_framework::task::{Leaf, Node, Tree};
    use std::sync::Arc;
    use std::time::Duration;

    /// Takes a virtual second; its potential is the body's distance score, with or without
    /// the bound the body's best capability gives.
    struct Timed {
        bounded: bool,
    }

    impl Behaviour for Timed {
        fn potential(&self, leaf: &Leaf, body: &dyn Body) -> f64 {
            body.capability(&leaf.object)
                .map_or(0.0, |c| c.distance_score)
        }
        fn potential_bound(&self, leaf: &Leaf, body: &dyn Body) -> Option<f64> {
            if !self.bounded {
                return None;
            }
            body.best_capability(&leaf.object).map(|c| c.distance_score)
        }
        fn perform(&self, _act: Act) -> BoxFuture<'static, Outcome> {
            Box::pin(async {
                tokio::time::sleep(Duration::from_secs(1)).await;
                Outcome::Done
            })
        }
    }

    fn fitness(agent: u64, object: &str) -> f64 {
        let n: u64 = object.trim_start_matches('o').parse().unwrap_or(0);
        // Ties on purpose (every fifth object alike), so tie-breaks are exercised too.
        0.1 + ((n / 5 * 7919 + agent * 104_729) % 97) as f64 / 100.0
    }

    fn run(bounded: bool, agents: u64) -> (Vec<(String, String)>, u64) {
        let tree = Tree::new(Node::and(
            (0..150)
                .map(|i| Node::leaf("PLACE", &format!("o{i}")))
                .collect(),
        ));
        let mut team = Team::new(
            grove_nodes::standard_rules(),
            BehaviourBook::new(Arc::new(Timed { bounded })),
        );
        for a in 0..agents {
            team = team.member(
                format!("robot{}", a + 1),
                Arc::new(IdealBody::new(move |o: &str| fitness(a, o))),
            );
        }
        let report = block_on_virtual(team.run(&tree))
            .expect("runtime")
            .expect("run");
        assert!(report.completed);
        assert!(grove_framework::verify::check(&tree, &report.trace).is_ok());
        let order = report
            .trace
            .events
            .iter()
            .filter_map(|e| match &e.kind {
                grove_framework::trace::EventKind::State { state, .. }
                    if *state == grove_framework::trace::NodeState::Working =>
                {
                    Some((e.agent.clone(), format!("{:?} at {}", e.path, e.t)))
                }
                _ => None,
            })
            .collect();
        (order, report.evaluations)
    }

    #[test]
    fn bounds_change_no_choice_and_spare_most_evaluations() {
        for agents in [1, 3] {
            let (every, all_evals) = run(false, agents);
            let (bounded, few_evals) = run(true, agents);
            assert_eq!(every, bounded, "{agents} agents");
            assert!(
                few_evals * 10 < all_evals,
                "{agents} agents: {few_evals} evaluations with bounds, {all_evals} without"
            );
        }
    }
}

mod simulated_bounds {
    //! The simulator's pick-and-place bounds its potential by the body's best capability (the
    //! gripper at the object): on 120 leaves × 4 robots the choices are those of evaluating
    //! every leaf, with fewer evaluations.

    use grove_agents::{robots_from_arg, Metric, Setup, SimBody};
    use grove_framework::runtime::{
        block_on_virtual, Act, Behaviour, BehaviourBook, Body, BoxFuture, Outcome, Team,
    };
    use grove_framework::task::{Leaf, Node, Tree};
    use grove_nodes::behaviours::PickAndPlace;
    use std::sync::Arc;

    /// Pick-and-place without its bound.
    struct Unbounded(PickAndPlace);

    impl Behaviour for Unbounded {
        fn potential(&self, leaf: &Leaf, body: &dyn Body) -> f64 {
            self.0.potential(leaf, body)
        }
        fn ability(&self, leaf: &Leaf, body: &dyn Body) -> Option<f64> {
            self.0.ability(leaf, body)
        }
        fn perform(&self, act: Act) -> BoxFuture<'static, Outcome> {
            self.0.perform(act)
        }
    }

    fn run(bounded: bool) -> (Vec<(String, String, String)>, u64) {
        let tree = Tree::new(Node::and(
            (1..=120)
                .map(|i| Node::leaf("PLACE", &format!("p{i}")))
                .collect(),
        ));
        let setup = Setup::generated(tree, &robots_from_arg("4").expect("team"), 7, Metric::Grasp)
            .expect("setup");
        let p = PickAndPlace::new(grove_nodes::Weights::default());
        let book = if bounded {
            BehaviourBook::new(Arc::new(p))
        } else {
            BehaviourBook::new(Arc::new(Unbounded(p)))
        };
        let shared = setup.world.clone().shared();
        let mut team = Team::new(grove_nodes::standard_rules(), book);
        for (i, r) in setup.world.robots.iter().enumerate() {
            team = team.member(r.name.clone(), Arc::new(SimBody::new(shared.clone(), i)));
        }
        let report = block_on_virtual(team.run(&setup.tree))
            .expect("runtime")
            .expect("run");
        assert!(report.completed);
        let order = grove_agents::compare::attempts(&setup.tree, &report.trace)
            .into_iter()
            .map(|a| (a.agent, a.object, format!("{:.3}", a.start)))
            .collect();
        (order, report.evaluations)
    }

    #[test]
    fn the_simulators_bound_changes_no_choice_and_spares_evaluations() {
        let (every, all_evals) = run(false);
        let (bounded, few_evals) = run(true);
        assert_eq!(every, bounded);
        println!("evaluations: {all_evals} without bounds, {few_evals} with");
        assert!(
            few_evals < all_evals,
            "{few_evals} evaluations with bounds, {all_evals} without"
        );
    }
}

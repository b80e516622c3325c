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
    let err = Setup::generated(
        flat_places(400),
        &robots_from_arg("1").expect("one"),
        1,
        Metric::Grasp,
    )
    .err()
    .expect("400 objects do not fit within one robot's reach");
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

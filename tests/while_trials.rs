//! The experiments of figures 8.4 and 8.5: the trees of figures 8.1 and 8.2 (reconstructed in
//! `examples/while_hold.rs`), 30 trials each with two robots, judged by their grab orders.

use grove_agents::{robots_from_arg, trials, Metric};
use grove_framework::parse;

const FIGURE_8_1: &str = "(WHILE (HOLD green_block) (THEN (AND (PLACE yellow_block) \
                          (PLACE purple_block)) (OR (PLACE blue_block) (PLACE pink_block))))";
const FIGURE_8_2: &str = "(THEN (WHILE (HOLD green_block) (PLACE yellow_block)) \
                          (AND (PLACE purple_block) (OR (PLACE blue_block) (PLACE pink_block))))";

async fn thirty(text: &str) -> trials::Trials {
    let tree = parse(text).unwrap();
    let robots = robots_from_arg("2").unwrap();
    let t = trials::run(&tree, &robots, 30, 1, Metric::Distance)
        .await
        .unwrap();
    println!("{tree}\n{}", t.table());
    assert_eq!(t.trials(), 30);
    assert_eq!(t.completed, 30, "every trial completes");
    assert!(t.violations.is_empty(), "{:?}", t.violations);
    assert_eq!(t.columns(), 4, "four objects grabbed per trial");
    t
}

#[tokio::test(start_paused = true)]
async fn figure_8_4_green_first_and_pair_then_or() {
    let t = thirty(FIGURE_8_1).await;
    assert_eq!(
        t.count("green_block", 0),
        30,
        "the held block is grabbed first every time"
    );
    for p in [1, 2] {
        assert_eq!(t.count("yellow_block", p) + t.count("purple_block", p), 30);
    }
    assert_eq!(t.count("blue_block", 3) + t.count("pink_block", 3), 30);
    // Each order is a valid one: the OR's choice varies with where the blocks lie.
    assert!(
        t.count("blue_block", 3) > 0 && t.count("pink_block", 3) > 0,
        "{}",
        t.table()
    );
}

#[tokio::test(start_paused = true)]
async fn figure_8_5_green_then_yellow_then_the_and() {
    let t = thirty(FIGURE_8_2).await;
    assert_eq!(t.count("green_block", 0), 30);
    assert_eq!(
        t.count("yellow_block", 1),
        30,
        "the WHILE's action comes second"
    );
    for p in [2, 3] {
        let or = t.count("blue_block", p) + t.count("pink_block", p);
        assert_eq!(t.count("purple_block", p) + or, 30);
    }
    assert!(
        t.count("purple_block", 2) > 0 && t.count("purple_block", 3) > 0,
        "{}",
        t.table()
    );
    let svg = t.heatmap_svg("figure 8.5");
    assert!(svg.starts_with("<svg") && svg.contains("green_block"));
}

#[tokio::test(start_paused = true)]
async fn trials_are_reproducible_from_their_seed() {
    let tree = parse(FIGURE_8_2).unwrap();
    let robots = robots_from_arg("2").unwrap();
    let a = trials::run(&tree, &robots, 5, 40, Metric::Grasp)
        .await
        .unwrap();
    let b = trials::run(&tree, &robots, 5, 40, Metric::Grasp)
        .await
        .unwrap();
    assert_eq!(a, b);
    assert_eq!(a.seeds, [40, 41, 42, 43, 44]);
}

#[tokio::test(start_paused = true)]
async fn a_task_refused_in_every_trial_is_an_error() {
    let tree = parse("(WHILE (HOLD a) (PLACE b))").unwrap();
    let robots = robots_from_arg("1").unwrap();
    let err = trials::run(&tree, &robots, 3, 1, Metric::Grasp)
        .await
        .unwrap_err();
    assert!(
        matches!(err, trials::TrialError::Run { trial: 1, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("two agents"), "{err}");
}

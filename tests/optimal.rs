//! Team efficiency: grove's makespan against the optimal makespan of 200 random small
//! instances (2–8 PLACE leaves under THEN/AND/OR, 1–3 robots, sure grasps), the optimum found
//! by exhaustive search over allocations and orders that obey the tree with the simulator's
//! duration model (`grove_agents::sim_optimal`). Grove runs on the paused clock.

use grove_agents::sim_optimal::{instance, optimal_makespan, ratios};
use grove_framework::runtime::block_on_virtual;
use std::time::Duration;

#[test]
fn grove_is_within_ten_percent_of_the_optimum_at_the_median_and_half_again_at_worst() {
    let r = ratios(200).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.len(), 200);
    let median = (r[99] + r[100]) / 2.0;
    let worst = r[199];
    println!(
        "makespan ratio to the optimum over 200 instances: median {median:.3}, worst {worst:.3}"
    );
    // Grove can never beat the optimum (its own schedule is one the search considers).
    assert!(r[0] >= 1.0 - 1e-3, "best ratio {:.4} below 1", r[0]);
    assert!(median <= 1.10, "median {median:.3}");
    assert!(worst <= 1.5, "worst {worst:.3}");
}

#[test]
fn the_optimum_is_no_worse_than_grove_on_a_single_robot_chain() {
    // One robot, a THEN of every leaf: only one order, so grove's makespan is the optimum's
    // (up to the instants its messages take).
    for seed in 1..=40 {
        let mut s = instance(seed).expect("instance");
        if s.world.robots.len() != 1 {
            continue;
        }
        let leaves: Vec<String> = s
            .tree
            .leaves()
            .iter()
            .map(|l| format!("(PLACE {})", l.object))
            .collect();
        s.tree = grove_framework::parse(&format!("(THEN {})", leaves.join(" "))).expect("tree");
        let best = optimal_makespan(&s.tree, &s.world).expect("optimal");
        let (report, _) = block_on_virtual(s.run(|t| t.time_limit(Duration::from_secs(3600))))
            .expect("runtime")
            .expect("run");
        assert!(report.completed);
        assert!(
            (report.makespan - best).abs() < 0.01,
            "seed {seed}: grove {} vs optimum {best}",
            report.makespan
        );
    }
}

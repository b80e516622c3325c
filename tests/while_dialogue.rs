//! End to end: an English instruction with WHILE, parsed by grove-dialogue, shown, and carried
//! out by two simulated robots.

use grove_agents::{robots_from_arg, Metric, Setup};
use grove_framework::task::to_text;
use grove_framework::trace::NodeState;
use grove_framework::verify;

#[tokio::test(start_paused = true)]
async fn place_the_pink_bar_on_the_green_leg_while_holding_the_yellow_bar() {
    let sentence = "place the pink bar on the green leg while holding the yellow bar";
    let tree = grove_dialogue::parse(sentence).unwrap();
    assert_eq!(
        tree.to_string(),
        "(WHILE (PLACE pink_bar green_leg on) (HOLD yellow_bar))"
    );
    let shown = to_text(&tree);
    println!("{shown}");
    assert!(
        shown.contains("WHILE") && shown.contains("HOLD yellow_bar"),
        "{shown}"
    );
    let robots = robots_from_arg("2").unwrap();
    for seed in 1..=5 {
        let setup = Setup::generated(tree.clone(), &robots, seed, Metric::Grasp).unwrap();
        let (report, world) = setup.run(|t| t).await.unwrap();
        assert!(report.completed);
        let verdict = verify::check(&tree, &report.trace);
        assert!(verdict.is_ok(), "{verdict}");
        let worker = |path: &[usize]| {
            report
                .trace
                .events
                .iter()
                .find(|e| e.path.0 == path && e.state() == Some(NodeState::Working))
                .map(|e| e.agent.clone())
                .unwrap()
        };
        assert_ne!(
            worker(&[1]),
            worker(&[0]),
            "one robot holds, the other places"
        );
        let find = |n: &str| world.objects.iter().find(|o| o.name == n).unwrap();
        let (pink, leg) = (find("pink_bar"), find("green_leg"));
        let dx = pink.pose.translation.x - leg.pose.translation.x;
        let dy = pink.pose.translation.y - leg.pose.translation.y;
        assert!(dx.hypot(dy) < 0.05 && pink.pose.translation.z > leg.pose.translation.z);
    }
}

use grove_agents::{robots_from_arg, Metric, Setup};
use grove_framework::parse;

#[tokio::test(start_paused = true)]
async fn tea_time_two_robots() {
    let tree = parse("(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))").unwrap();
    let setup = Setup::generated(tree, &robots_from_arg("2").unwrap(), 1, Metric::Grasp).unwrap();
    let (report, _world) = setup.run(|t| t).await.unwrap();
    for e in &report.trace.events {
        println!("{}", e.to_json_line());
    }
    assert!(report.completed);
}

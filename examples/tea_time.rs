//! Tea time (figures 3.1 and 4.4): two robots share a sandwich and a cup of tea.
//!
//! `cargo run --example tea_time` prints the timeline and writes `tea_time.svg`, the timing
//! diagram (a row per behaviour per robot: inactive, active, working, done).

use grove_agents::{robots_from_arg, Metric, Setup};
use grove_framework::runtime::block_on_virtual;
use grove_framework::{parse, picture, task, verify};

const TEA_TIME: &str = "(AND (THEN (PLACE left_bread) (OR (PLACE meat) (PLACE lettuce)) \
                        (PLACE right_bread)) (THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea))))";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let tree = parse(TEA_TIME)?;
    print!("{}", task::to_text(&tree));
    let setup = Setup::generated(tree, &robots_from_arg("2")?, 1, Metric::Grasp)?;
    let (report, _world) = block_on_virtual(setup.run(|team| team))??;
    print!("\n{}", picture::timeline_text(&report.trace));
    let verdict = verify::check(&setup.tree, &report.trace);
    println!(
        "checker: {}",
        if verdict.is_ok() {
            "every constraint kept"
        } else {
            "VIOLATIONS"
        }
    );
    if !verdict.is_ok() {
        println!("{verdict}");
    }
    task::write_atomically(
        std::path::Path::new("tea_time.svg"),
        picture::timing_svg(&setup.tree, &report.trace).as_bytes(),
    )?;
    println!("timing diagram: tea_time.svg");
    Ok(())
}

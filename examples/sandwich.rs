//! The sandwich task (figure 4.4, left): left bread, then meat or lettuce, then right bread —
//! two different pieces of bread, so the THEN order is visible in who places what when.
//!
//! `cargo run --example sandwich [ROBOTS]` (default 2) prints the timeline, the checker's
//! verdict, and writes `sandwich.svg`.

use grove_agents::{robots_from_arg, Metric, Setup};
use grove_framework::runtime::block_on_virtual;
use grove_framework::{parse, picture, task, verify};

const SANDWICH: &str =
    "(THEN (PLACE left_bread) (OR (PLACE meat) (PLACE lettuce)) (PLACE right_bread))";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let robots = std::env::args().nth(1).unwrap_or_else(|| "2".into());
    let tree = parse(SANDWICH)?;
    let setup = Setup::generated(tree, &robots_from_arg(&robots)?, 4, Metric::Grasp)?;
    let (report, _world) = block_on_virtual(setup.run(|team| team))??;
    print!("{}", picture::timeline_text(&report.trace));
    let verdict = verify::check(&setup.tree, &report.trace);
    println!(
        "checker: {}",
        if verdict.is_ok() {
            "every constraint kept"
        } else {
            "VIOLATIONS"
        }
    );
    task::write_atomically(
        std::path::Path::new("sandwich.svg"),
        picture::timing_svg(&setup.tree, &report.trace).as_bytes(),
    )?;
    println!("timing diagram: sandwich.svg");
    Ok(())
}

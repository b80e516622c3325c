//! Section 7.2 of the dissertation: the food-serving task of figure 7.1 carried out by a
//! PR2-like and a Baxter-like robot in three placements, each with the distance-only and the
//! distance-and-grasp metric (timing diagrams as in figures 7.5-7.7, grasp scores as in tables
//! 7.1 and 7.2, failed grasps and makespans), then the same task with teams of three and four
//! robots of mixed profiles.
//!
//! ```text
//! cargo run --example heterogeneous [-- DIAGRAM_DIR]
//! ```

use grove_agents::compare::{compare, metric_name, misallocations};
use grove_agents::{robots_from_arg, Scenario};
use grove_framework::picture;
use grove_framework::task::write_atomically;
use std::path::{Path, PathBuf};

fn main() -> anyhow::Result<()> {
    let diagrams: Option<PathBuf> = std::env::args().nth(1).map(PathBuf::from);
    if let Some(dir) = &diagrams {
        std::fs::create_dir_all(dir)?;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let files: Vec<PathBuf> = (1..=3)
        .map(|n| root.join(format!("scenarios/food_serving_{n}.yaml")))
        .collect();

    for file in &files {
        let origin = file.display().to_string();
        let scenario = Scenario::load(file)?;
        let c = compare(&scenario, &origin, None, None)?;
        print!("{}", c.render());
        if let Some(dir) = &diagrams {
            let stem = file
                .file_stem()
                .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
            for (trial, suffix) in [(&c.distance, "distance"), (&c.grasp, "grasp")] {
                let path = dir.join(format!("{stem}-{suffix}.svg"));
                write_atomically(&path, picture::timing_svg(&c.tree, &trial.trace).as_bytes())?;
                println!(
                    "  {} timing diagram: {}",
                    metric_name(trial.metric),
                    path.display()
                );
            }
        }
        println!();
    }

    println!("Beyond two robots (robots placed evenly around the table)");
    println!(
        "  {:<24} {:<22} {:>6} {:>9} {:>6} {:>9} {:>13}",
        "scenario", "team", "d fail", "d time", "g fail", "g time", "misallocated"
    );
    for team in ["pr2,baxter,pr2", "pr2,baxter,pr2,baxter"] {
        for file in &files {
            let origin = file.display().to_string();
            let scenario = Scenario::load(file)?;
            let c = compare(&scenario, &origin, Some(robots_from_arg(team)?), None)?;
            let wrong = misallocations(&c.tree, &c.world, &c.grasp.trace).len();
            let time = |t: &grove_agents::compare::Trial| {
                if t.completed {
                    format!("{:.1}", t.makespan)
                } else {
                    "unfinished".to_string()
                }
            };
            println!(
                "  {:<24} {:<22} {:>6} {:>9} {:>6} {:>9} {:>13}",
                file.file_name()
                    .map_or_else(String::new, |s| s.to_string_lossy().into_owned()),
                team,
                c.distance.failed_grasps,
                time(&c.distance),
                c.grasp.failed_grasps,
                time(&c.grasp),
                wrong
            );
        }
    }
    Ok(())
}

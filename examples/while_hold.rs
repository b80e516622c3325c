//! Figures 8.4 and 8.5 of the dissertation: the trees of figures 8.1 and 8.2, each carried out
//! 30 times by two simulated robots with the objects at seeded random spots, and the heat map
//! of which block was grabbed 1st, 2nd, 3rd, 4th.
//!
//! `cargo run --example while_hold [OUT_DIR]` prints both tables and writes
//! `figure_8_4.svg` and `figure_8_5.svg` into `OUT_DIR` (default: the current folder).
//!
//! # The trees, reconstructed from the text and captions
//!
//! The figures themselves are pictures; their trees follow from what chapter 8 says of them.
//!
//! - **Figure 8.1**: WHILE at the root; its left child is the HOLD of the green block, its right
//!   child the action, a THEN "with AND and OR as its children". The heat map (figure 8.4) has
//!   four grab positions: green first, then yellow and purple "alternating" second and third
//!   (so they are the AND's children), then blue (10 trials) or pink (20) fourth (the OR's).
//!
//!   `(WHILE (HOLD green_block) (THEN (AND (PLACE yellow_block) (PLACE purple_block))
//!   (OR (PLACE blue_block) (PLACE pink_block))))`
//!
//! - **Figure 8.2**: a THEN root "with WHILE and AND nodes as children"; the WHILE holds the
//!   green block and its action is a single behaviour, which the caption names "place yellow
//!   block" (the running text says pink, but also counts pink among the OR's choices, 20 of 30,
//!   so the caption is taken); the tree has all four constraints, so the OR is under the AND,
//!   next to the remaining block, purple. The AND's two children are grabbed 3rd and 4th in
//!   either order.
//!
//!   `(THEN (WHILE (HOLD green_block) (PLACE yellow_block)) (AND (PLACE purple_block)
//!   (OR (PLACE blue_block) (PLACE pink_block))))`
//!
//! The dissertation's OR went to "whichever block was closest to the robots when the OR node
//! was activated", so these trials allocate by distance alone (`Metric::Distance`). Its
//! simulation put every block down in the same spot; grove's world gives each its own goal
//! spot, which does not change the grab order.

use grove_agents::{robots_from_arg, trials, Metric};
use grove_framework::runtime::block_on_virtual;
use grove_framework::task::write_atomically;
use std::path::PathBuf;

/// Figure 8.1's tree.
pub const FIGURE_8_1: &str = "(WHILE (HOLD green_block) (THEN (AND (PLACE yellow_block) \
                              (PLACE purple_block)) (OR (PLACE blue_block) (PLACE pink_block))))";

/// Figure 8.2's tree.
pub const FIGURE_8_2: &str = "(THEN (WHILE (HOLD green_block) (PLACE yellow_block)) \
                              (AND (PLACE purple_block) (OR (PLACE blue_block) (PLACE pink_block))))";

fn main() -> anyhow::Result<()> {
    let out = std::env::args_os()
        .nth(1)
        .map_or_else(|| PathBuf::from("."), PathBuf::from);
    let robots = robots_from_arg("2")?;
    for (figure, heatmap, text) in [("8.1", "8.4", FIGURE_8_1), ("8.2", "8.5", FIGURE_8_2)] {
        let tree = grove_framework::parse(text)?;
        let results = block_on_virtual(trials::run(&tree, &robots, 30, 1, Metric::Distance))??;
        println!("Figure {figure}: {tree}");
        println!(
            "30 trials, 2 robots, seeds 1..=30, {} completed, {} broke a constraint",
            results.completed,
            results.violations.len()
        );
        print!("{}", results.table());
        let file = out.join(format!("figure_{}.svg", heatmap.replace('.', "_")));
        let title = format!("Figure {heatmap}: the tree of figure {figure}, 30 trials");
        write_atomically(&file, results.heatmap_svg(&title).as_bytes())?;
        println!("heat map: {}\n", file.display());
    }
    Ok(())
}

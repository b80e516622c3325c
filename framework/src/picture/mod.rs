//! Pictures of runs, as hand-written SVG (no dependencies) and plain text.
//!
//! - [`timing_svg`]: the timing diagram of figures 6.5 / 7.5 — a panel per agent, a row per
//!   behaviour, bars coloured by state (brown inactive, orange active, green working, blue
//!   done), failures as red marks, time in seconds along the bottom.
//! - [`heatmap_svg`]: the heat map of figures 8.4 / 8.5 — objects against grab order, the
//!   count in each cell, a colour scale.
//! - [`timeline_text`]: the run as lines for a terminal, and a summary.
//!
//! All text is escaped, so labels with `<`, `&` or quotes give valid documents.

mod heatmap;
mod svg;
mod timeline;
mod timing;

pub use heatmap::{heatmap_svg, ordinal};
pub use timeline::timeline_text;
pub use timing::{timing_svg, ALL_LEAVES_UP_TO};

#[cfg(test)]
mod tests;

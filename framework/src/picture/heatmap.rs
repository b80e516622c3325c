//! The heat map of figures 8.4 and 8.5: how often each object was grabbed in each position
//! over many runs.
//!
//! - Objects on the left axis, grab order on the bottom axis (`1st`, `2nd`, `3rd`, ...), the
//!   frequency as colour, with a colour scale on the right.
//! - Each cell shows its count, in white on dark cells and black on light ones.
//! - The scale is viridis (dark purple for 0, yellow for the largest count).
//! - `counts[r][c]` is the count of object `r` in position `c`; missing entries count 0 and
//!   entries beyond `rows` × `columns` are ignored.

use super::svg::{along, escape, num, open, shorten, text, ticks, Rgb};
use std::fmt::Write;

/// Viridis, in nine evenly spaced stops.
const VIRIDIS: [Rgb; 9] = [
    Rgb(68, 1, 84),
    Rgb(72, 40, 120),
    Rgb(62, 74, 137),
    Rgb(49, 104, 142),
    Rgb(38, 130, 142),
    Rgb(31, 158, 137),
    Rgb(53, 183, 121),
    Rgb(109, 205, 89),
    Rgb(253, 231, 37),
];

const CELL_W: f64 = 64.0;
const CELL_H: f64 = 40.0;
const LABEL_MAX_CHARS: usize = 28;

/// `1st`, `2nd`, `3rd`, `4th`, ..., `11th`, `12th`, `13th`, `21st`, ...
pub fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// A heat map of grab counts as an SVG document: `rows` are the objects, `columns` the number
/// of grab positions, `counts[row][column]` the counts.
pub fn heatmap_svg(title: &str, rows: &[String], columns: usize, counts: &[Vec<u32>]) -> String {
    let count = |r: usize, c: usize| -> u32 {
        counts
            .get(r)
            .and_then(|row| row.get(c))
            .copied()
            .unwrap_or(0)
    };
    let max = (0..rows.len())
        .flat_map(|r| (0..columns).map(move |c| (r, c)))
        .map(|(r, c)| count(r, c))
        .max()
        .unwrap_or(0);
    let longest = rows
        .iter()
        .map(|r| r.chars().count().min(LABEL_MAX_CHARS))
        .max()
        .unwrap_or(0);
    let label_w = (longest as f64 * 7.0 + 46.0).max(70.0);
    let top = 56.0;
    let grid_x = 20.0 + label_w;
    let grid_w = columns as f64 * CELL_W;
    let grid_h = rows.len() as f64 * CELL_H;
    let scale_x = grid_x + grid_w + 28.0;
    let scale_h = grid_h.max(120.0);
    let title_w = title.chars().count() as f64 * 8.6 + 40.0;
    let width = (scale_x + 90.0).max(grid_x + 200.0).max(title_w);
    let height = top + scale_h.max(grid_h) + 64.0;

    let mut out = String::new();
    open(&mut out, width, height);
    let _ = writeln!(out, "<title>{}</title>", escape(title));
    text(
        &mut out,
        width / 2.0,
        30.0,
        15.0,
        "middle",
        " font-weight=\"bold\"",
        title,
    );

    let colour = |n: u32| {
        let x = if max == 0 { 0.0 } else { n as f64 / max as f64 };
        along(&VIRIDIS, x)
    };

    for (r, object) in rows.iter().enumerate() {
        let y = top + r as f64 * CELL_H;
        text(
            &mut out,
            grid_x - 8.0,
            y + CELL_H / 2.0 + 4.0,
            12.0,
            "end",
            "",
            &shorten(object, LABEL_MAX_CHARS),
        );
        for c in 0..columns {
            let x = grid_x + c as f64 * CELL_W;
            let n = count(r, c);
            let fill = colour(n);
            let _ = writeln!(
                out,
                "<rect class=\"cell\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" stroke=\"#ffffff\" stroke-width=\"1\"><title>{}, {}: {n}</title></rect>",
                num(x),
                num(y),
                num(CELL_W),
                num(CELL_H),
                fill.hex(),
                escape(object),
                ordinal(c + 1)
            );
            let ink = if fill.luminance() < 0.35 {
                "#ffffff"
            } else {
                "#000000"
            };
            text(
                &mut out,
                x + CELL_W / 2.0,
                y + CELL_H / 2.0 + 5.0,
                14.0,
                "middle",
                &format!(" fill=\"{ink}\""),
                &n.to_string(),
            );
        }
    }
    for c in 0..columns {
        text(
            &mut out,
            grid_x + (c as f64 + 0.5) * CELL_W,
            top + grid_h + 18.0,
            12.0,
            "middle",
            "",
            &ordinal(c + 1),
        );
    }
    text(
        &mut out,
        grid_x + grid_w / 2.0,
        top + grid_h + 40.0,
        12.0,
        "middle",
        " fill=\"#333333\"",
        "grab order",
    );
    let oy = top + grid_h / 2.0;
    text(
        &mut out,
        18.0,
        oy,
        12.0,
        "middle",
        &format!(" fill=\"#333333\" transform=\"rotate(-90 18 {})\"", num(oy)),
        "object",
    );

    // The colour scale: a gradient bar from 0 (bottom) to the largest count (top).
    let _ = writeln!(
        out,
        "<defs><linearGradient id=\"scale\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">"
    );
    for (i, stop) in VIRIDIS.iter().enumerate() {
        let _ = writeln!(
            out,
            "<stop offset=\"{}\" stop-color=\"{}\"/>",
            num(i as f64 / (VIRIDIS.len() - 1) as f64),
            stop.hex()
        );
    }
    let _ = writeln!(out, "</linearGradient></defs>");
    let _ = writeln!(
        out,
        "<rect class=\"scale\" x=\"{}\" y=\"{}\" width=\"16\" height=\"{}\" fill=\"url(#scale)\" stroke=\"#444444\" stroke-width=\"0.5\"/>",
        num(scale_x),
        num(top),
        num(scale_h)
    );
    let scale_max = max.max(1) as f64;
    let (_, mut tick_values) = ticks(scale_max, 5);
    if tick_values.get(1).is_some_and(|s| *s < 1.0) {
        // Counts are whole: no fractional ticks on a small scale.
        tick_values = (0..=max.max(1)).map(f64::from).collect();
    }
    for tv in tick_values.into_iter().filter(|v| *v <= scale_max + 1e-9) {
        let y = top + scale_h - tv / scale_max * scale_h;
        let _ = writeln!(
            out,
            "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#444444\" stroke-width=\"1\"/>",
            num(scale_x + 16.0),
            num(scale_x + 20.0),
            y = num(y)
        );
        text(
            &mut out,
            scale_x + 23.0,
            y + 4.0,
            10.0,
            "start",
            "",
            &format!("{tv}"),
        );
    }
    let fy = top + scale_h / 2.0;
    let fx = scale_x + 62.0;
    text(
        &mut out,
        fx,
        fy,
        12.0,
        "middle",
        &format!(
            " fill=\"#333333\" transform=\"rotate(90 {} {})\"",
            num(fx),
            num(fy)
        ),
        "frequency",
    );
    out.push_str("</svg>\n");
    out
}

//! The timing diagram of figures 6.5 and 7.5: when each behaviour was inactive, active, working
//! or done, on each agent.
//!
//! - One panel per agent (panels side by side, wrapping onto new lines for big teams), one row
//!   per behaviour leaf, labelled with the leaf's notation (`(PLACE cup)`).
//! - The horizontal axis is virtual time in seconds, with round ticks and grid lines; every
//!   panel has the same scale.
//! - Bars take the dissertation's colours: brown inactive, orange active, green working, blue
//!   done. A row is blank before its first recorded state; the last state lasts to the right
//!   edge (the axis runs a little past the last event, so a state reached at the end shows).
//! - `grasp_failed` and `behaviour_failed` are small red triangles on the row, at their time.
//! - Trees with more than [`ALL_LEAVES_UP_TO`] leaves show only the leaves some agent worked
//!   on (the header says so), so the picture stays readable.
//! - Each bar and mark has a `<title>` tooltip with its times.

use super::svg::{escape, num, open, shorten, text, tick_label, ticks};
use crate::task::Tree;
use crate::trace::{EventKind, NodeState, Trace};
use std::collections::HashMap;
use std::fmt::Write;

/// Up to this many leaves every leaf has a row; above it, only the leaves someone worked on.
pub const ALL_LEAVES_UP_TO: usize = 40;

/// The colour of each state, as in the dissertation's timing diagrams.
pub(crate) fn state_colour(state: NodeState) -> &'static str {
    match state {
        NodeState::Inactive => "#8c564b",
        NodeState::Active => "#ff7f0e",
        NodeState::Working => "#2ca02c",
        NodeState::Done => "#1f77b4",
    }
}

const FAILURE: &str = "#d62728";
const PLOT_WIDTH: f64 = 440.0;
const MARGIN: f64 = 24.0;
const PANEL_GAP: f64 = 36.0;
const LABEL_MAX_CHARS: usize = 34;

/// One stretch of a state on one row.
struct Bar {
    state: NodeState,
    from: f64,
    to: f64,
    /// The row's last state: it lasts past the end of the trace.
    last: bool,
}

struct Mark {
    t: f64,
    what: String,
}

#[derive(Default)]
struct Row {
    bars: Vec<Bar>,
    open: Option<(NodeState, f64)>,
    marks: Vec<Mark>,
}

/// The timing diagram of a run as an SVG document.
pub fn timing_svg(tree: &Tree, trace: &Trace) -> String {
    let all: Vec<(crate::task::Path, String)> = tree
        .nodes()
        .into_iter()
        .filter(|(_, n)| n.as_leaf().is_some())
        .map(|(p, n)| (p, n.label()))
        .collect();
    let filtered = all.len() > ALL_LEAVES_UP_TO;
    let leaves: Vec<(crate::task::Path, String)> = if filtered {
        let worked: std::collections::HashSet<&crate::task::Path> = trace
            .events
            .iter()
            .filter(|e| e.state() == Some(NodeState::Working))
            .map(|e| &e.path)
            .collect();
        all.iter()
            .filter(|(p, _)| worked.contains(p))
            .cloned()
            .collect()
    } else {
        all.clone()
    };
    let leaf_row: HashMap<&[usize], usize> = leaves
        .iter()
        .enumerate()
        .map(|(i, (p, _))| (p.0.as_slice(), i))
        .collect();
    let agents = trace.agents();
    let agent_id: HashMap<&str, usize> = agents
        .iter()
        .enumerate()
        .map(|(i, a)| (a.as_str(), i))
        .collect();
    let makespan = trace.makespan();

    // Bars and marks per (agent, leaf), from the state changes in order.
    let mut rows: Vec<Vec<Row>> = (0..agents.len())
        .map(|_| (0..leaves.len()).map(|_| Row::default()).collect())
        .collect();
    for e in &trace.events {
        let (Some(&a), Some(&l)) = (
            agent_id.get(e.agent.as_str()),
            leaf_row.get(e.path.0.as_slice()),
        ) else {
            continue;
        };
        let row = &mut rows[a][l];
        match &e.kind {
            EventKind::State { state, .. } => {
                if let Some((s, from)) = row.open {
                    if s == *state {
                        continue;
                    }
                    row.bars.push(Bar {
                        state: s,
                        from,
                        to: e.t,
                        last: false,
                    });
                }
                row.open = Some((*state, e.t));
            }
            EventKind::GraspFailed => row.marks.push(Mark {
                t: e.t,
                what: "grasp failed".into(),
            }),
            EventKind::BehaviourFailed { reason } => row.marks.push(Mark {
                t: e.t,
                what: if reason.is_empty() {
                    "behaviour failed".into()
                } else {
                    format!("behaviour failed: {reason}")
                },
            }),
            EventKind::Issue { issue } => row.marks.push(Mark {
                t: e.t,
                what: format!("issue: {issue}"),
            }),
            EventKind::Resolution { resolution } => row.marks.push(Mark {
                t: e.t,
                what: format!("resolution: {resolution}"),
            }),
            _ => {}
        }
    }

    // Layout.
    let n_rows = leaves.len().max(1);
    let row_h = if n_rows <= 12 {
        20.0
    } else if n_rows <= 24 {
        15.0
    } else {
        12.0
    };
    let font = if row_h >= 15.0 { 11.0 } else { 9.5 };
    let longest = leaves
        .iter()
        .map(|(_, l)| l.chars().count().min(LABEL_MAX_CHARS))
        .max()
        .unwrap_or(4);
    let label_w = (longest as f64 * font * 0.6 + 14.0).max(60.0);
    let panel_w = label_w + PLOT_WIDTH;
    let panel_h = 26.0 + n_rows as f64 * row_h + 40.0;
    let columns = match agents.len() {
        0 | 1 => 1,
        2..=6 => 2,
        _ => 3,
    };
    let panel_rows = agents.len().div_ceil(columns).max(1);
    let header_h = 84.0;
    let width = MARGIN * 2.0 + columns as f64 * panel_w + (columns - 1) as f64 * PANEL_GAP;
    let height = header_h + panel_rows as f64 * (panel_h + PANEL_GAP) + MARGIN - PANEL_GAP;
    // A little room after the last event, so that a state reached at the very end shows.
    let (axis_end, tick_values) = ticks(makespan * 1.02, 8);
    // The last state of each row lasts to the right edge: nothing changed it.
    for agent_rows in &mut rows {
        for row in agent_rows {
            if let Some((s, from)) = row.open.take() {
                row.bars.push(Bar {
                    state: s,
                    from,
                    to: axis_end.max(from),
                    last: true,
                });
            }
        }
    }
    let step = tick_values.get(1).copied().unwrap_or(1.0);
    let x_of = |t: f64| (t / axis_end).clamp(0.0, 1.0) * PLOT_WIDTH;

    let mut out = String::new();
    open(&mut out, width, height);
    let _ = writeln!(out, "<title>Timing diagram</title>");

    // Header: title, what is shown, the legend.
    text(
        &mut out,
        MARGIN,
        MARGIN + 6.0,
        15.0,
        "start",
        " font-weight=\"bold\"",
        "Timing diagram",
    );
    let mut about = format!(
        "{} agent{}, {} of {} behaviours, makespan {:.2} s",
        agents.len(),
        if agents.len() == 1 { "" } else { "s" },
        leaves.len(),
        all.len(),
        makespan
    );
    if filtered {
        about.push_str(" (only behaviours some agent worked on)");
    }
    text(
        &mut out,
        MARGIN + 140.0,
        MARGIN + 6.0,
        11.0,
        "start",
        " fill=\"#555555\"",
        &about,
    );
    text(
        &mut out,
        MARGIN,
        MARGIN + 24.0,
        10.0,
        "start",
        " fill=\"#555555\" font-family=\"Menlo, Consolas, monospace\"",
        &shorten(&tree.to_string(), ((width - 2.0 * MARGIN) / 6.3) as usize),
    );
    let mut lx = MARGIN;
    let ly = MARGIN + 36.0;
    for state in [
        NodeState::Inactive,
        NodeState::Active,
        NodeState::Working,
        NodeState::Done,
    ] {
        let _ = writeln!(
            out,
            "<rect x=\"{}\" y=\"{}\" width=\"14\" height=\"10\" fill=\"{}\"/>",
            num(lx),
            num(ly),
            state_colour(state)
        );
        text(
            &mut out,
            lx + 19.0,
            ly + 9.0,
            11.0,
            "start",
            "",
            state.as_str(),
        );
        lx += 90.0;
    }
    let _ = writeln!(
        out,
        "<line x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\" stroke=\"{FAILURE}\" stroke-width=\"2\"/>\
         <path d=\"M{} {} l9 0 l-4.5 7 z\" fill=\"{FAILURE}\"/>",
        num(ly + 3.0),
        num(ly + 11.0),
        num(lx + 2.5),
        num(ly - 1.0),
        x = num(lx + 7.0)
    );
    text(&mut out, lx + 19.0, ly + 9.0, 11.0, "start", "", "failure");

    if agents.is_empty() {
        text(
            &mut out,
            MARGIN,
            header_h + 30.0,
            12.0,
            "start",
            "",
            "(no events)",
        );
    }

    for (a, agent) in agents.iter().enumerate() {
        let px = MARGIN + (a % columns) as f64 * (panel_w + PANEL_GAP);
        let py = header_h + (a / columns) as f64 * (panel_h + PANEL_GAP);
        let plot_x = px + label_w;
        let plot_y = py + 26.0;
        let plot_h = n_rows as f64 * row_h;
        let _ = writeln!(out, "<g class=\"agent\" data-agent=\"{}\">", escape(agent));
        text(
            &mut out,
            plot_x + PLOT_WIDTH / 2.0,
            py + 14.0,
            13.0,
            "middle",
            " font-weight=\"bold\"",
            agent,
        );
        // Grid lines under the bars.
        for &tv in &tick_values {
            let x = plot_x + x_of(tv);
            let _ = writeln!(
                out,
                "<line x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\" stroke=\"#dddddd\" stroke-width=\"1\"/>",
                num(plot_y),
                num(plot_y + plot_h),
                x = num(x)
            );
        }
        for (l, (path, label)) in leaves.iter().enumerate() {
            let y = plot_y + l as f64 * row_h;
            let _ = writeln!(
                out,
                "<g class=\"row\" data-agent=\"{}\" data-leaf=\"{}\">",
                escape(agent),
                escape(&path.to_string())
            );
            if l % 2 == 1 {
                let _ = writeln!(
                    out,
                    "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#f4f4f4\"/>",
                    num(plot_x),
                    num(y),
                    num(PLOT_WIDTH),
                    num(row_h)
                );
            }
            let _ = writeln!(
                out,
                "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"end\"><title>{} {}</title>{}</text>",
                num(plot_x - 6.0),
                num(y + row_h / 2.0 + font * 0.35),
                num(font),
                escape(label),
                escape(&path.to_string()),
                escape(&shorten(label, LABEL_MAX_CHARS))
            );
            let row = &rows[a][l];
            let bar_h = row_h * 0.66;
            let bar_y = y + (row_h - bar_h) / 2.0;
            for bar in &row.bars {
                let x0 = x_of(bar.from);
                let mut w = x_of(bar.to) - x0;
                if w <= 0.0 {
                    if bar.state != NodeState::Working {
                        continue;
                    }
                    w = 1.5;
                }
                let when = if bar.last {
                    format!("from {:.2} s", bar.from)
                } else {
                    format!("{:.2}–{:.2} s", bar.from, bar.to)
                };
                let _ = writeln!(
                    out,
                    "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"><title>{} {}: {} {when}</title></rect>",
                    num(plot_x + x0),
                    num(bar_y),
                    num(w.max(0.5)),
                    num(bar_h),
                    state_colour(bar.state),
                    escape(agent),
                    escape(label),
                    bar.state,
                );
            }
            for mark in &row.marks {
                // A red tick through the bar, capped by a triangle pointing down at it.
                let x = plot_x + x_of(mark.t);
                let s = (row_h * 0.5).clamp(6.0, 9.0);
                let _ = writeln!(
                    out,
                    "<g class=\"failure\"><title>{} {}: {} at {:.2} s</title>\
                     <line x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\" stroke=\"{FAILURE}\" stroke-width=\"2\"/>\
                     <path d=\"M{} {} l{} 0 l{} {} z\" fill=\"{FAILURE}\" stroke=\"#ffffff\" stroke-width=\"0.8\"/></g>",
                    escape(agent),
                    escape(label),
                    escape(&mark.what),
                    mark.t,
                    num(bar_y),
                    num(bar_y + bar_h),
                    num(x - s / 2.0),
                    num(y - 1.0),
                    num(s),
                    num(-s / 2.0),
                    num(s * 0.8),
                    x = num(x)
                );
            }
            let _ = writeln!(out, "</g>");
        }
        // Frame and time axis.
        let _ = writeln!(
            out,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444444\" stroke-width=\"1\"/>",
            num(plot_x),
            num(plot_y),
            num(PLOT_WIDTH),
            num(plot_h)
        );
        let axis_y = plot_y + plot_h;
        for &tv in &tick_values {
            let x = plot_x + x_of(tv);
            let _ = writeln!(
                out,
                "<line x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\" stroke=\"#444444\" stroke-width=\"1\"/>",
                num(axis_y),
                num(axis_y + 4.0),
                x = num(x)
            );
            text(
                &mut out,
                x,
                axis_y + 15.0,
                10.0,
                "middle",
                "",
                &tick_label(tv, step),
            );
        }
        text(
            &mut out,
            plot_x + PLOT_WIDTH / 2.0,
            axis_y + 31.0,
            11.0,
            "middle",
            " fill=\"#333333\"",
            "virtual time (s)",
        );
        let _ = writeln!(out, "</g>");
    }
    out.push_str("</svg>\n");
    out
}

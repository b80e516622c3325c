//! Merging the JSON lines of a team's processes into one stream, in time order.
//!
//! Each process prints its events as they happen; lines from different processes reach the
//! launcher a little out of order. The merger holds each line for a short window and lets
//! lines out by their time (`t`), so the merged stream never goes back in time as long as no
//! line is later than the window.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::{Duration, Instant};

/// How long a line waits for earlier ones from other processes.
pub const WINDOW: Duration = Duration::from_millis(300);

#[derive(PartialEq, Eq, PartialOrd, Ord)]
struct Held {
    /// The line's time in microseconds (virtual).
    t: i64,
    /// Arrival order, for lines of the same time.
    n: u64,
    arrived: Reverse<Instant>,
    line: String,
}

/// Lines waiting to go out, earliest time first.
#[derive(Default)]
pub struct Merger {
    held: BinaryHeap<Reverse<Held>>,
    n: u64,
    last_t: i64,
}

/// The `t` of a JSON line (`None` for a line that is not an event).
pub fn time_of(line: &str) -> Option<f64> {
    let v: serde_json::Value = serde_json::from_str(line).ok()?;
    v.get("t")?.as_f64().filter(|t| t.is_finite())
}

impl Merger {
    /// A line arrived now.
    pub fn push(&mut self, line: String, now: Instant) {
        let t = time_of(&line).map_or(self.last_t, |t| (t * 1e6) as i64);
        self.n += 1;
        self.held.push(Reverse(Held {
            t,
            n: self.n,
            arrived: Reverse(now),
            line,
        }));
    }

    /// The lines that may go out at `now` (all of them with `flush`), in order.
    pub fn ready(&mut self, now: Instant, flush: bool) -> Vec<String> {
        let mut out = Vec::new();
        // A line goes out once every line still held arrived at least a window ago or is
        // later than it: the earliest line goes when it has waited its window.
        while let Some(Reverse(first)) = self.held.peek() {
            let waited = now.saturating_duration_since(first.arrived.0);
            if !flush && waited < WINDOW {
                break;
            }
            if let Some(Reverse(h)) = self.held.pop() {
                self.last_t = self.last_t.max(h.t);
                out.push(h.line);
            }
        }
        out
    }

    /// Whether no line is held.
    pub fn is_empty(&self) -> bool {
        self.held.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_out_of_order_come_out_in_time_order() {
        let mut m = Merger::default();
        let t0 = Instant::now();
        m.push(r#"{"t": 2.0, "agent": "b"}"#.into(), t0);
        m.push(
            r#"{"t": 1.0, "agent": "a"}"#.into(),
            t0 + Duration::from_millis(10),
        );
        assert!(m.ready(t0 + Duration::from_millis(100), false).is_empty());
        let out = m.ready(t0 + Duration::from_millis(400), false);
        assert_eq!(out.len(), 2);
        assert!(out[0].contains("\"a\"") && out[1].contains("\"b\""));
        m.push(r#"{"t": 3.0}"#.into(), t0);
        assert_eq!(m.ready(t0, true).len(), 1);
        assert!(m.is_empty());
    }
}

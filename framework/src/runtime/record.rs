//! Where a run's events go: a channel drained into the run's [`Trace`], an optional live
//! listener (for streaming JSON lines in real time), and a `tracing` event for each.

use crate::task::Path;
use crate::trace::{Event, EventKind, NodeState};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::SystemTime;
use tokio::sync::mpsc;
use tokio::time::Instant;

/// A live listener for events, called as each happens.
pub type Listener = Arc<dyn Fn(&Event) + Send + Sync>;

/// How a run tells the time of its events and claim stamps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Clock {
    /// Seconds of tokio's clock since the run started: virtual time on a paused runtime.
    Runtime,
    /// The wall clock since `epoch`, sped up `speed` times: what agents in separate processes
    /// (and on separate machines) share, given one epoch.
    Wall {
        /// When the run started.
        epoch: SystemTime,
        /// How many virtual seconds one wall second is.
        speed: f64,
    },
}

/// The shared sink every actor of a run records into. Cloning is cheap.
#[derive(Clone)]
pub struct Recorder {
    start: Instant,
    clock: Clock,
    events: mpsc::UnboundedSender<Event>,
    listener: Option<Listener>,
    messages: Arc<AtomicU64>,
    evaluations: Arc<AtomicU64>,
}

impl Recorder {
    /// A recorder whose clock starts now; returns the receiving end of its events.
    pub fn new(listener: Option<Listener>) -> (Recorder, mpsc::UnboundedReceiver<Event>) {
        Recorder::with_clock(listener, Clock::Runtime)
    }

    /// A recorder that tells the time by `clock`; returns the receiving end of its events.
    pub fn with_clock(
        listener: Option<Listener>,
        clock: Clock,
    ) -> (Recorder, mpsc::UnboundedReceiver<Event>) {
        let (tx, rx) = mpsc::unbounded_channel();
        (
            Recorder {
                start: Instant::now(),
                clock,
                events: tx,
                listener,
                messages: Arc::new(AtomicU64::new(0)),
                evaluations: Arc::new(AtomicU64::new(0)),
            },
            rx,
        )
    }

    /// Virtual seconds since the run started.
    pub fn now(&self) -> f64 {
        self.elapsed().as_secs_f64()
    }

    /// Virtual nanoseconds since the run started (for claim stamps).
    pub fn now_nanos(&self) -> u64 {
        u64::try_from(self.elapsed().as_nanos()).unwrap_or(u64::MAX)
    }

    fn elapsed(&self) -> std::time::Duration {
        match self.clock {
            Clock::Runtime => self.start.elapsed(),
            Clock::Wall { epoch, speed } => {
                let wall = SystemTime::now()
                    .duration_since(epoch)
                    .unwrap_or_default()
                    .as_secs_f64();
                std::time::Duration::try_from_secs_f64(wall * speed).unwrap_or_default()
            }
        }
    }

    /// Counts one node message handled.
    pub fn count_message(&self) {
        self.messages.fetch_add(1, Ordering::Relaxed);
    }

    /// Counts one leaf potential evaluated by its parent on the leaf's behalf (a node visit
    /// that costs no message).
    pub fn count_evaluation(&self) {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
    }

    /// Leaf potentials evaluated so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations.load(Ordering::Relaxed)
    }

    /// Node messages handled so far.
    pub fn messages(&self) -> u64 {
        self.messages.load(Ordering::Relaxed)
    }

    /// Records a node's state change.
    pub fn state(&self, agent: &str, path: &Path, node: &str, state: NodeState) {
        tracing::debug!(target: "grove::trace", t = self.now(), agent, path = %path, node, state = %state, "node state");
        self.record(
            agent,
            path,
            EventKind::State {
                node: node.to_string(),
                state,
            },
        );
    }

    /// Records any event.
    pub fn record(&self, agent: &str, path: &Path, kind: EventKind) {
        if !matches!(kind, EventKind::State { .. }) {
            tracing::debug!(target: "grove::trace", t = self.now(), agent, path = %path, event = ?kind, "event");
        }
        let event = Event {
            t: self.now(),
            agent: agent.to_string(),
            path: path.clone(),
            kind,
        };
        if let Some(listener) = &self.listener {
            listener(&event);
        }
        // The receiver lives as long as the run; after it, events have nowhere to go.
        let _ = self.events.send(event);
    }
}

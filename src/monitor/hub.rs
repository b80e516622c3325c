//! The hub: every JSON line of a run, in order, shared between the run (which appends) and the
//! web server's clients (each of which reads from the start).

use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use tokio::sync::watch;

/// What the clients wait on: how many lines there are, and whether the run is over.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Progress {
    /// Lines so far.
    pub lines: usize,
    /// No more lines will come.
    pub finished: bool,
}

/// The lines of one run, growing as it goes. Cheap to append to from the run's listener: one
/// short lock and a wake-up of the waiting clients, who read on the server's own threads.
#[derive(Debug)]
pub struct Hub {
    lines: Mutex<Vec<Arc<str>>>,
    progress: watch::Sender<Progress>,
    /// The run's context for the page: the tree and the team, as JSON.
    meta: serde_json::Value,
    /// How many `/events` clients are connected, and a signal when that changes.
    clients: Mutex<usize>,
    clients_changed: Condvar,
}

/// One connected `/events` client; it counts as connected until dropped.
#[derive(Debug)]
pub struct Client(Arc<Hub>);

impl Drop for Client {
    fn drop(&mut self) {
        self.0.count_client(false);
    }
}

impl Hub {
    /// An empty hub; `meta` is what `/meta` serves (the tree, the agents).
    pub fn new(meta: serde_json::Value) -> Hub {
        Hub {
            lines: Mutex::new(Vec::new()),
            progress: watch::Sender::new(Progress::default()),
            meta,
            clients: Mutex::new(0),
            clients_changed: Condvar::new(),
        }
    }

    /// A hub holding a recorded run's lines, already finished.
    pub fn recorded(meta: serde_json::Value, lines: impl IntoIterator<Item = String>) -> Hub {
        let hub = Hub::new(meta);
        for l in lines {
            hub.push(l);
        }
        hub.finish();
        hub
    }

    fn lock(&self) -> MutexGuard<'_, Vec<Arc<str>>> {
        // A panic while holding the lock cannot leave the vector half-written: push is atomic.
        self.lines.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Appends one JSON line (no trailing newline).
    pub fn push(&self, line: String) {
        let n = {
            let mut lines = self.lock();
            lines.push(line.into());
            lines.len()
        };
        self.progress.send_modify(|p| p.lines = n);
    }

    /// Says the run is over: clients get the rest and then the end of the stream.
    pub fn finish(&self) {
        self.progress.send_modify(|p| p.finished = true);
    }

    /// The lines from index `i` on (none when there are none yet), taken under one lock.
    pub fn lines_from(&self, i: usize) -> Vec<Arc<str>> {
        self.lock().get(i..).map(<[_]>::to_vec).unwrap_or_default()
    }

    /// How many lines there are now.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    /// A receiver that wakes whenever a line is added or the run ends.
    pub fn watch(&self) -> watch::Receiver<Progress> {
        self.progress.subscribe()
    }

    /// Counts a client in, until the returned guard is dropped.
    pub fn client(self: &Arc<Hub>) -> Client {
        self.count_client(true);
        Client(self.clone())
    }

    fn count_client(&self, connected: bool) {
        let mut n = self.clients.lock().unwrap_or_else(|e| e.into_inner());
        if connected {
            *n += 1;
        } else {
            *n = n.saturating_sub(1);
        }
        self.clients_changed.notify_all();
    }

    /// Blocks until at least `n` clients are connected to `/events`.
    pub fn wait_for_clients(&self, n: usize) {
        let mut now = self.clients.lock().unwrap_or_else(|e| e.into_inner());
        while *now < n {
            now = self
                .clients_changed
                .wait(now)
                .unwrap_or_else(|e| e.into_inner());
        }
    }

    /// The run's context for the page.
    pub fn meta(&self) -> &serde_json::Value {
        &self.meta
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_kept_in_order_and_the_end_is_announced() {
        let hub = Hub::new(serde_json::json!({}));
        let rx = hub.watch();
        hub.push("a".into());
        hub.push("b".into());
        assert_eq!(hub.len(), 2);
        let from1: Vec<String> = hub.lines_from(1).iter().map(|l| l.to_string()).collect();
        assert_eq!(from1, ["b"]);
        assert!(hub.lines_from(2).is_empty());
        assert!(hub.lines_from(3).is_empty());
        assert!(!rx.borrow().finished);
        let hub = Arc::new(hub);
        let c = hub.client();
        hub.wait_for_clients(1);
        drop(c);
        assert_eq!(*hub.clients.lock().unwrap(), 0);
        hub.finish();
        assert_eq!(
            *rx.borrow(),
            Progress {
                lines: 2,
                finished: true
            }
        );
    }
}

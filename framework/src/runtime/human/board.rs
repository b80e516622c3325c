//! The board: what an observed agent's copy of each leaf shows, kept up to date by the leaves
//! themselves and read by the agent's observer (the simulated person chooses among the leaves
//! it shows eligible).

use crate::task::NodeId;
use std::sync::Mutex;
use tokio::sync::watch;

/// What one leaf shows on the observed agent.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LeafView {
    /// Activated by its parent (its THENs before it are done, its OR went its way).
    pub active: bool,
    /// Done, by anyone.
    pub done: bool,
    /// This agent's own claim on it is open or won.
    pub mine: bool,
    /// Some peer claimed it or holds it.
    pub peer_claimed: bool,
}

impl LeafView {
    /// Whether a person may go for it: active, not done, not already theirs.
    pub fn eligible(&self) -> bool {
        self.active && !self.done && !self.mine
    }
}

/// Every leaf's view on one agent, with a change counter to wait on.
pub struct Board {
    views: Mutex<Vec<LeafView>>,
    version: watch::Sender<u64>,
}

impl Board {
    /// A board for a tree of `nodes` nodes, every view empty.
    pub fn new(nodes: usize) -> Board {
        Board {
            views: Mutex::new(vec![LeafView::default(); nodes]),
            version: watch::Sender::new(0),
        }
    }

    /// The view of node `id` (empty for a goal node or an id out of range).
    pub fn get(&self, id: NodeId) -> LeafView {
        let views = self.views.lock().unwrap_or_else(|p| p.into_inner());
        views.get(id.0 as usize).copied().unwrap_or_default()
    }

    /// Sets the view of node `id`; waiters wake when it changed.
    pub(crate) fn set(&self, id: NodeId, view: LeafView) {
        let changed = {
            let mut views = self.views.lock().unwrap_or_else(|p| p.into_inner());
            match views.get_mut(id.0 as usize) {
                Some(v) if *v != view => {
                    *v = view;
                    true
                }
                _ => false,
            }
        };
        if changed {
            self.version.send_modify(|v| *v += 1);
        }
    }

    /// A receiver that sees every change from now on (`changed().await`).
    pub fn changed(&self) -> watch::Receiver<u64> {
        self.version.subscribe()
    }
}

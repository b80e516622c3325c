//! How peer messages travel between agents.
//!
//! Two layers, as in any network stack:
//!
//! - a [`PeerTransport`] carries [`Frame`]s between agents and says which agents are alive. It
//!   may lose, repeat, delay and reorder frames. [`LocalNetwork`] is the one for agents in one
//!   process (with seeded random delays, losses and duplicates on purpose); a transport between
//!   processes (zenoh) implements the same trait, its liveliness tokens telling who is alive;
//! - each agent's gateway (`runtime::gateway`) turns that into what the node protocol needs:
//!   every message delivered once, in order per link (sequence numbers, acknowledgements,
//!   resends), and news of peers that die or join.

use super::protocol::{AgentIx, PeerMsg};
use crate::task::NodeId;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::sync::{Arc, Mutex, OnceLock, Weak};
use std::time::Duration;
use tokio::sync::mpsc;
use tokio::time::Instant;

/// What crosses between two agents' gateways.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Frame {
    /// A peer message, the `seq`-th on its link (from `from` to the receiver).
    Data {
        /// The sending agent.
        from: AgentIx,
        /// Its place on the link, from 0.
        seq: u64,
        /// The node it is for (the same id on every agent).
        node: NodeId,
        /// The message.
        msg: PeerMsg,
    },
    /// Every data frame on the link from the receiver to `from` below `next` has arrived.
    Ack {
        /// The acknowledging agent.
        from: AgentIx,
        /// The first sequence number not yet received in order.
        next: u64,
    },
}

impl Frame {
    /// The agent that sent the frame.
    pub fn from(&self) -> AgentIx {
        match self {
            Frame::Data { from, .. } | Frame::Ack { from, .. } => *from,
        }
    }
}

/// Where a transport hands what arrives for one agent: its frames, and news of its peers.
pub trait Inbox: Send + Sync + 'static {
    /// A frame arrived for this agent.
    fn frame(&self, frame: Frame);
    /// Agent `peer` is alive (joined the team) or not (died, left).
    fn peer(&self, peer: AgentIx, alive: bool);
}

/// Carries frames between agents, and knows who is alive.
pub trait PeerTransport: Send + Sync + 'static {
    /// Sends `frame` to agent `to`. Frames may be lost, repeated, delayed or reordered.
    fn send(&self, to: AgentIx, frame: Frame);
    /// Connects agent `agent`'s inbox: frames for it, and liveness news of its peers, go there
    /// from now on.
    fn attach(&self, agent: AgentIx, inbox: Arc<dyn Inbox>);
    /// Agent `agent`, run in this process, is alive from now on: its peers hear of it (the
    /// team supervisor calls this before the agent's actor starts). Default: nothing (a
    /// transport that learns who is alive by other means).
    fn join(&self, agent: AgentIx) {
        let _ = agent;
    }
    /// Agent `agent`, run in this process, is dead from now on: its peers hear of it.
    /// Default: nothing.
    fn leave(&self, agent: AgentIx) {
        let _ = agent;
    }
}

/// Random per-frame delays for a [`LocalNetwork`]: uniform in `[min, max]`, seeded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Delays {
    /// The shortest delay.
    pub min: Duration,
    /// The longest delay.
    pub max: Duration,
    /// The seed of the delays' random numbers.
    pub seed: u64,
}

/// Losses and duplicates on purpose, for a [`LocalNetwork`]: each frame is lost with
/// probability `drop`, and delivered twice with probability `duplicate`, seeded.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LinkFaults {
    /// The chance that a frame is lost.
    pub drop: f64,
    /// The chance that a frame is delivered twice.
    pub duplicate: f64,
    /// The seed of the draws.
    pub seed: u64,
}

struct Members {
    inboxes: Vec<Option<Arc<dyn Inbox>>>,
    alive: Vec<bool>,
}

/// A transport between agents in one process. With [`Delays`], each frame waits a random time
/// on its link (never overtaking an earlier one there, as over one connection); with
/// [`LinkFaults`], frames are lost or repeated on purpose.
pub struct LocalNetwork {
    members: Mutex<Members>,
    links: OnceLock<Vec<mpsc::UnboundedSender<(AgentIx, Frame, Instant)>>>,
    size: usize,
    faults: LinkFaults,
    draws: Mutex<ChaCha8Rng>,
}

impl LocalNetwork {
    /// A network for `size` agents. Must be created inside a tokio runtime when `delays` is
    /// given. No agent is alive until it [`joins`](LocalNetwork::join).
    pub fn new(size: usize, delays: Option<Delays>, faults: LinkFaults) -> Arc<LocalNetwork> {
        let net = Arc::new(LocalNetwork {
            members: Mutex::new(Members {
                inboxes: vec![None; size],
                alive: vec![false; size],
            }),
            links: OnceLock::new(),
            size,
            faults,
            draws: Mutex::new(ChaCha8Rng::seed_from_u64(faults.seed ^ 0x5eed_f00d)),
        });
        if let Some(d) = delays {
            let mut links = Vec::with_capacity(size * size);
            for from in 0..size {
                for to in 0..size {
                    let (tx, rx) = mpsc::unbounded_channel::<(AgentIx, Frame, Instant)>();
                    links.push(tx);
                    let seed = d.seed ^ ((from as u64) << 32) ^ (to as u64) ^ 0x9e37_79b9;
                    tokio::spawn(carry(Arc::downgrade(&net), d, seed, rx));
                }
            }
            let _ = net.links.set(links);
        }
        net
    }

    fn members(&self) -> std::sync::MutexGuard<'_, Members> {
        self.members.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Agent `agent` is alive from now on: every living agent hears of it, and it hears of
    /// every living agent.
    pub fn join(&self, agent: AgentIx) {
        let (me, others) = {
            let mut m = self.members();
            let Some(slot) = m.alive.get_mut(agent.0 as usize) else {
                return;
            };
            *slot = true;
            let others: Vec<(AgentIx, Arc<dyn Inbox>)> = (0..self.size)
                .filter(|&j| j != agent.0 as usize && m.alive[j])
                .filter_map(|j| m.inboxes[j].clone().map(|i| (AgentIx(j as u16), i)))
                .collect();
            (m.inboxes[agent.0 as usize].clone(), others)
        };
        for (j, inbox) in others {
            inbox.peer(agent, true);
            if let Some(me) = &me {
                me.peer(j, true);
            }
        }
    }

    /// Agent `agent` is dead from now on: frames for it are lost, and every living agent hears
    /// of its death.
    pub fn leave(&self, agent: AgentIx) {
        let others = {
            let mut m = self.members();
            let Some(slot) = m.alive.get_mut(agent.0 as usize) else {
                return;
            };
            if !std::mem::replace(slot, false) {
                return;
            }
            m.inboxes[agent.0 as usize] = None;
            (0..self.size)
                .filter(|&j| m.alive[j])
                .filter_map(|j| m.inboxes[j].clone())
                .collect::<Vec<_>>()
        };
        for inbox in others {
            inbox.peer(agent, false);
        }
    }

    /// Whether agent `agent` is alive.
    pub fn alive(&self, agent: AgentIx) -> bool {
        self.members()
            .alive
            .get(agent.0 as usize)
            .copied()
            .unwrap_or(false)
    }

    fn deliver(&self, to: AgentIx, frame: Frame) {
        let inbox = {
            let m = self.members();
            match m.alive.get(to.0 as usize) {
                Some(true) => m.inboxes[to.0 as usize].clone(),
                _ => None,
            }
        };
        if let Some(inbox) = inbox {
            inbox.frame(frame);
        }
    }

    /// Puts one copy of `frame` on its link (or delivers it at once, with no delays).
    fn carry_one(&self, to: AgentIx, frame: Frame) {
        match self.links.get() {
            Some(links) => {
                let link = frame.from().0 as usize * self.size + to.0 as usize;
                if let Some(tx) = links.get(link) {
                    let _ = tx.send((to, frame, Instant::now()));
                }
            }
            None => self.deliver(to, frame),
        }
    }

    /// How many copies of a frame the link carries: 0 (lost), 1, or 2 (repeated).
    fn copies(&self) -> usize {
        let f = self.faults;
        if f.drop <= 0.0 && f.duplicate <= 0.0 {
            return 1;
        }
        let mut rng = self.draws.lock().unwrap_or_else(|p| p.into_inner());
        if rng.random_bool(f.drop.clamp(0.0, 1.0)) {
            0
        } else if rng.random_bool(f.duplicate.clamp(0.0, 1.0)) {
            2
        } else {
            1
        }
    }
}

/// Carries one link's frames, each its random delay after it was sent, in order (a frame
/// never overtakes an earlier one, and waits for no more than that).
async fn carry(
    net: Weak<LocalNetwork>,
    d: Delays,
    seed: u64,
    mut rx: mpsc::UnboundedReceiver<(AgentIx, Frame, Instant)>,
) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut last = Instant::now();
    while let Some((to, frame, sent)) = rx.recv().await {
        let span = d.max.saturating_sub(d.min).as_nanos() as u64;
        let extra = if span == 0 {
            0
        } else {
            rng.random_range(0..=span)
        };
        let at = (sent + d.min + Duration::from_nanos(extra)).max(last);
        last = at;
        tokio::time::sleep_until(at).await;
        let Some(net) = net.upgrade() else { return };
        net.deliver(to, frame);
    }
}

impl PeerTransport for LocalNetwork {
    fn send(&self, to: AgentIx, frame: Frame) {
        match self.copies() {
            0 => {}
            1 => self.carry_one(to, frame),
            _ => {
                self.carry_one(to, frame.clone());
                self.carry_one(to, frame);
            }
        }
    }

    fn attach(&self, agent: AgentIx, inbox: Arc<dyn Inbox>) {
        if let Some(slot) = self.members().inboxes.get_mut(agent.0 as usize) {
            *slot = Some(inbox);
        }
    }

    fn join(&self, agent: AgentIx) {
        LocalNetwork::join(self, agent);
    }

    fn leave(&self, agent: AgentIx) {
        LocalNetwork::leave(self, agent);
    }
}

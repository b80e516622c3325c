//! An agent's gateway: the one path between its nodes and its peers'.
//!
//! ```text
//!  node ──send──> gateway ──Frame::Data──> transport ──> peer's gateway ──> peer's agent ──> node
//!                    ^                                        │
//!                    └──────────────── Frame::Ack ────────────┘
//! ```
//!
//! The transport may lose, repeat, delay and reorder frames; the gateway makes each link
//! (this agent to one peer) deliver every message exactly once and in order, as the node
//! protocol needs:
//!
//! - every data frame carries the next sequence number of its link and is kept until the peer
//!   acknowledges it; frames not acknowledged within the retransmission time are sent again,
//!   with the time doubling on each try (up to a cap);
//! - the receiver delivers frames in sequence order, keeps those that arrive early, drops those
//!   it has delivered already (a duplicate changes nothing), and acknowledges cumulatively;
//! - the transport's liveness news decide who the peers are: frames from an agent not alive
//!   are dropped, frames to it are no longer kept, and the agent hears of every death and
//!   arrival (its nodes then forget the dead peer, or ask the newcomer too).

use super::context::AgentSlot;
use super::protocol::{AgentIx, AgentMsg, PeerEnvelope};
use super::transport::{Frame, Inbox, PeerTransport};
use std::collections::{BTreeMap, BTreeSet};
use std::sync::{Arc, Mutex, MutexGuard, Weak};
use std::time::Duration;
use tokio::sync::Notify;
use tokio::time::Instant;

/// The longest wait between two resends of one frame.
const MAX_BACKOFF: Duration = Duration::from_secs(5);

#[derive(Default)]
struct OutLink {
    next: u64,
    /// Unacknowledged frames: the frame, when to resend it, and how often it was sent.
    unacked: BTreeMap<u64, (Frame, Instant, u32)>,
}

#[derive(Default)]
struct InLink {
    expected: u64,
    early: BTreeMap<u64, PeerEnvelope>,
}

#[derive(Default)]
struct Links {
    live: BTreeSet<AgentIx>,
    out: BTreeMap<AgentIx, OutLink>,
    inn: BTreeMap<AgentIx, InLink>,
    stopped: bool,
}

/// What the gateway has counted, for reports and benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkStats {
    /// Data frames sent for the first time.
    pub sent: u64,
    /// Data frames sent again.
    pub resent: u64,
    /// Data frames received that had been received already.
    pub duplicates: u64,
}

/// One agent's gateway (see the module docs).
pub(crate) struct Gateway {
    me: AgentIx,
    transport: Arc<dyn PeerTransport>,
    agent: Arc<AgentSlot>,
    rto: Duration,
    links: Mutex<Links>,
    stats: Mutex<LinkStats>,
    resend: Notify,
}

impl Gateway {
    /// The gateway of agent `me`, over `transport`, delivering to `agent`; unacknowledged
    /// frames are resent after `rto`. Starts its resend task (inside a tokio runtime) and
    /// attaches itself to the transport.
    pub fn start(
        me: AgentIx,
        transport: Arc<dyn PeerTransport>,
        agent: Arc<AgentSlot>,
        rto: Duration,
    ) -> Arc<Gateway> {
        let gw = Arc::new(Gateway {
            me,
            transport: transport.clone(),
            agent,
            rto,
            links: Mutex::new(Links::default()),
            stats: Mutex::new(LinkStats::default()),
            resend: Notify::new(),
        });
        tokio::spawn(resend_loop(Arc::downgrade(&gw)));
        transport.attach(me, gw.clone());
        gw
    }

    fn links(&self) -> MutexGuard<'_, Links> {
        self.links.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn count(&self, f: impl FnOnce(&mut LinkStats)) {
        f(&mut self.stats.lock().unwrap_or_else(|p| p.into_inner()));
    }

    /// What was counted so far.
    pub fn stats(&self) -> LinkStats {
        *self.stats.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The peers alive now, in order.
    pub fn live_peers(&self) -> Vec<AgentIx> {
        self.links().live.iter().copied().collect()
    }

    /// Sends `envelope` to peer `to`, reliably; nothing when `to` is not alive.
    pub fn send(&self, to: AgentIx, envelope: PeerEnvelope) {
        let frame = {
            let mut links = self.links();
            if links.stopped || !links.live.contains(&to) {
                return;
            }
            let idle = links.out.values().all(|l| l.unacked.is_empty());
            let link = links.out.entry(to).or_default();
            let seq = link.next;
            link.next += 1;
            let frame = Frame::Data {
                from: self.me,
                seq,
                node: envelope.node,
                msg: envelope.msg,
            };
            link.unacked
                .insert(seq, (frame.clone(), Instant::now() + self.rto, 1));
            (frame, idle)
        };
        let (frame, idle) = frame;
        self.count(|s| s.sent += 1);
        self.transport.send(to, frame);
        // A resend task with frames in flight wakes by itself; an idle one must be told.
        if idle {
            self.resend.notify_one();
        }
    }

    /// Stops the gateway: nothing is sent or resent any more, and its resend task ends.
    pub fn stop(&self) {
        self.links().stopped = true;
        self.resend.notify_one();
    }

    /// Resends every frame due by `now`; returns when the next one falls due.
    fn resend_due(&self, now: Instant) -> Option<Instant> {
        let mut due = Vec::new();
        let mut next: Option<Instant> = None;
        {
            let mut links = self.links();
            if links.stopped {
                return None;
            }
            for (to, link) in links.out.iter_mut() {
                for (frame, at, tries) in link.unacked.values_mut() {
                    if *at <= now {
                        *tries += 1;
                        let wait = self
                            .rto
                            .saturating_mul(1 << (*tries - 1).min(16))
                            .min(MAX_BACKOFF);
                        *at = now + wait;
                        due.push((*to, frame.clone()));
                    }
                    next = Some(next.map_or(*at, |n| n.min(*at)));
                }
            }
        }
        if !due.is_empty() {
            self.count(|s| s.resent += due.len() as u64);
        }
        for (to, frame) in due {
            self.transport.send(to, frame);
        }
        next
    }
}

impl Inbox for Gateway {
    fn frame(&self, frame: Frame) {
        match frame {
            Frame::Ack { from, next } => {
                let mut links = self.links();
                if let Some(link) = links.out.get_mut(&from) {
                    link.unacked = link.unacked.split_off(&next);
                }
            }
            Frame::Data {
                from,
                seq,
                node,
                msg,
            } => {
                let (deliver, ack, duplicate) = {
                    let mut links = self.links();
                    if links.stopped || !links.live.contains(&from) {
                        return;
                    }
                    let link = links.inn.entry(from).or_default();
                    let mut deliver = Vec::new();
                    let duplicate = seq < link.expected || link.early.contains_key(&seq);
                    if !duplicate {
                        let envelope = PeerEnvelope { from, node, msg };
                        if seq == link.expected {
                            deliver.push(envelope);
                            link.expected += 1;
                            while let Some(e) = link.early.remove(&link.expected) {
                                deliver.push(e);
                                link.expected += 1;
                            }
                        } else {
                            link.early.insert(seq, envelope);
                        }
                    }
                    (deliver, link.expected, duplicate)
                };
                if duplicate {
                    self.count(|s| s.duplicates += 1);
                }
                self.transport.send(
                    from,
                    Frame::Ack {
                        from: self.me,
                        next: ack,
                    },
                );
                for envelope in deliver {
                    self.agent.tell(AgentMsg::Peer(envelope));
                }
            }
        }
    }

    fn peer(&self, peer: AgentIx, alive: bool) {
        {
            let mut links = self.links();
            if peer == self.me || links.stopped {
                return;
            }
            // A peer that (re)joins starts its links afresh; a dead one's are dropped.
            links.out.remove(&peer);
            links.inn.remove(&peer);
            let changed = if alive {
                links.live.insert(peer)
            } else {
                links.live.remove(&peer)
            };
            if !changed {
                return;
            }
        }
        self.agent.tell(if alive {
            AgentMsg::PeerJoined(peer)
        } else {
            AgentMsg::PeerGone(peer)
        });
    }
}

/// Resends unacknowledged frames when they fall due; sleeps while there are none.
async fn resend_loop(gw: Weak<Gateway>) {
    loop {
        let (next, notified) = {
            let Some(g) = gw.upgrade() else { return };
            if g.links().stopped {
                return;
            }
            let next = g.resend_due(Instant::now());
            // Wait for a new frame or the next due time (`Gateway::stop` ends the wait).
            let g2 = g.clone();
            drop(g);
            (next, async move { g2.resend.notified().await })
        };
        match next {
            Some(at) => {
                tokio::select! {
                    _ = tokio::time::sleep_until(at) => {}
                    _ = notified => {}
                }
            }
            None => notified.await,
        }
    }
}

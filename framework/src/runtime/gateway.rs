//! An agent's gateway: the one path between its nodes and its peers'.
//!
//! ```text
//!  node ──send──> gateway ──Frame::Data──> transport ──> peer's gateway ──> peer's node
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
                    // Not acknowledged, so resent: frames from a peer not alive, and frames
                    // that come before this agent's actor is there to hear them (a peer in
                    // another process may start talking a moment before this one is up).
                    if links.stopped || !links.live.contains(&from) || !self.agent.ready() {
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
                    self.agent.deliver(envelope);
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
            let changed = if alive {
                links.live.insert(peer)
            } else {
                links.live.remove(&peer)
            };
            // News repeated (a network engine may tell of one peer's presence several times)
            // changes nothing: resetting the links then would forget frames not yet
            // acknowledged and the sequence numbers both sides are at.
            if !changed {
                return;
            }
            // A peer that (re)joins starts its links afresh; a dead one's are dropped.
            links.out.remove(&peer);
            links.inn.remove(&peer);
        }
        // The agent first (its hold book), then every node, straight, as its messages go:
        // a node hears of a death after the dead peer's last message, and of an arrival
        // before the newcomer's first.
        self.agent.tell(if alive {
            AgentMsg::PeerJoined(peer)
        } else {
            AgentMsg::PeerGone(peer)
        });
        self.agent.presence(peer, alive);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::protocol::{PeerMsg, Stamp};
    use crate::task::NodeId;

    /// A transport that keeps what is sent on it.
    #[derive(Default)]
    struct Wire(Mutex<Vec<(AgentIx, Frame)>>);

    impl PeerTransport for Wire {
        fn send(&self, to: AgentIx, frame: Frame) {
            self.0
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .push((to, frame));
        }
        fn attach(&self, _: AgentIx, _: Arc<dyn Inbox>) {}
    }

    /// An agent (or a node) that hears everything and does nothing.
    struct Deaf<M>(std::marker::PhantomData<fn() -> M>);

    impl<M: ractor::Message> ractor::Actor for Deaf<M> {
        type Msg = M;
        type State = ();
        type Arguments = ();
        async fn pre_start(
            &self,
            _: ractor::ActorRef<M>,
            _: (),
        ) -> Result<(), ractor::ActorProcessingErr> {
            Ok(())
        }
    }

    fn deaf<M: ractor::Message>() -> Deaf<M> {
        Deaf(std::marker::PhantomData)
    }

    fn claim(from: u16, seq: u64) -> Frame {
        Frame::Data {
            from: AgentIx(from),
            seq,
            node: NodeId(3),
            msg: PeerMsg::Claim(Stamp {
                nanos: seq,
                agent: format!("robot{}", from + 1),
            }),
        }
    }

    /// zenoh may tell of one peer's presence more than once: the news repeated must keep the
    /// frames not yet acknowledged (they are resent) and the sequence numbers heard so far.
    #[tokio::test(start_paused = true)]
    async fn presence_told_twice_keeps_the_links() {
        let wire = Arc::new(Wire::default());
        let slot = Arc::new(AgentSlot::default());
        let gw = Gateway::start(
            AgentIx(0),
            wire.clone(),
            slot.clone(),
            Duration::from_millis(100),
        );
        gw.peer(AgentIx(1), true);
        // Before the agent is there, a frame is not acknowledged (its sender resends it).
        gw.frame(claim(1, 0));
        assert!(wire.0.lock().unwrap().is_empty());
        // Nor while the agent is there but its nodes are not.
        let (agent, _) = ractor::Actor::spawn(None, deaf::<AgentMsg>(), ())
            .await
            .unwrap();
        slot.set(agent);
        gw.frame(claim(1, 0));
        assert!(wire.0.lock().unwrap().is_empty());
        let (node, _) = ractor::Actor::spawn(None, deaf::<crate::runtime::protocol::NodeMsg>(), ())
            .await
            .unwrap();
        slot.set_nodes(vec![None, None, None, Some(node)]);
        gw.send(
            AgentIx(1),
            PeerEnvelope {
                from: AgentIx(0),
                node: NodeId(3),
                msg: PeerMsg::Done,
            },
        );
        gw.frame(claim(1, 0));
        gw.peer(AgentIx(1), true);
        // The next frame of the peer's link is delivered in order, not kept as early.
        gw.frame(claim(1, 1));
        let acks: Vec<u64> = wire
            .0
            .lock()
            .unwrap()
            .iter()
            .filter_map(|(_, f)| match f {
                Frame::Ack { next, .. } => Some(*next),
                Frame::Data { .. } => None,
            })
            .collect();
        assert_eq!(
            acks,
            vec![1, 2],
            "acknowledged cumulatively across the repeated news"
        );
        wire.0.lock().unwrap().clear();
        tokio::time::sleep(Duration::from_millis(150)).await;
        let resent = wire
            .0
            .lock()
            .unwrap()
            .iter()
            .filter(|(to, f)| *to == AgentIx(1) && matches!(f, Frame::Data { seq: 0, .. }))
            .count();
        assert_eq!(resent, 1, "the unacknowledged frame is still resent");
        gw.stop();
    }
}

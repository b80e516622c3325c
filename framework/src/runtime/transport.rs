//! How peer messages travel between agents.
//!
//! The runtime needs one thing of a transport: deliver a [`PeerEnvelope`] to an agent, **in
//! order per link** (messages from one agent to another arrive in the order sent, as over one
//! TCP connection). [`LocalNetwork`] carries them between agents in one process, optionally with
//! seeded random delays; a cluster transport (ractor_cluster) can implement the same trait.

use super::protocol::{AgentIx, AgentMsg, PeerEnvelope};
use ractor::ActorRef;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::OnceLock;
use std::time::Duration;
use tokio::sync::mpsc;
use tokio::time::Instant;

/// Carries peer messages to other agents, in order per link.
pub trait PeerTransport: Send + Sync + 'static {
    /// Sends `envelope` (from `envelope.from`) to agent `to`.
    fn send(&self, to: AgentIx, envelope: PeerEnvelope);
}

/// Random per-message delays for a [`LocalNetwork`]: uniform in `[min, max]`, seeded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Delays {
    /// The shortest delay.
    pub min: Duration,
    /// The longest delay.
    pub max: Duration,
    /// The seed of the delays' random numbers.
    pub seed: u64,
}

/// A transport between agents in one process.
pub struct LocalNetwork {
    agents: OnceLock<Vec<ActorRef<AgentMsg>>>,
    links: Vec<mpsc::UnboundedSender<(AgentIx, PeerEnvelope)>>,
    size: usize,
}

impl LocalNetwork {
    /// A network for `size` agents; with `delays`, each message waits a random time (per link,
    /// never overtaking an earlier one on the same link). Must be created inside a tokio
    /// runtime when `delays` is given.
    pub fn new(size: usize, delays: Option<Delays>) -> std::sync::Arc<LocalNetwork> {
        let mut links = Vec::new();
        let net = std::sync::Arc::new_cyclic(|weak: &std::sync::Weak<LocalNetwork>| {
            if let Some(d) = delays {
                for from in 0..size {
                    for to in 0..size {
                        let (tx, mut rx) = mpsc::unbounded_channel::<(AgentIx, PeerEnvelope)>();
                        links.push(tx);
                        let weak = weak.clone();
                        let seed = d.seed ^ ((from as u64) << 32) ^ (to as u64) ^ 0x9e37_79b9;
                        tokio::spawn(async move {
                            let mut rng = ChaCha8Rng::seed_from_u64(seed);
                            let mut last = Instant::now();
                            while let Some((to, env)) = rx.recv().await {
                                let span = d.max.saturating_sub(d.min).as_nanos() as u64;
                                let extra = if span == 0 {
                                    0
                                } else {
                                    rng.random_range(0..=span)
                                };
                                let at = (Instant::now() + d.min + Duration::from_nanos(extra))
                                    .max(last);
                                last = at;
                                tokio::time::sleep_until(at).await;
                                let Some(net) = weak.upgrade() else { return };
                                net.deliver(to, env);
                            }
                        });
                    }
                }
            }
            LocalNetwork {
                agents: OnceLock::new(),
                links: std::mem::take(&mut links),
                size,
            }
        });
        net
    }

    /// Tells the network where the agents are (once, after they are spawned).
    pub fn connect(&self, agents: Vec<ActorRef<AgentMsg>>) {
        let _ = self.agents.set(agents);
    }

    fn deliver(&self, to: AgentIx, envelope: PeerEnvelope) {
        if let Some(agent) = self.agents.get().and_then(|a| a.get(to.0 as usize)) {
            // An agent that has stopped (the run is over) no longer listens.
            let _ = agent.cast(AgentMsg::Peer(envelope));
        }
    }
}

impl PeerTransport for LocalNetwork {
    fn send(&self, to: AgentIx, envelope: PeerEnvelope) {
        if self.links.is_empty() {
            self.deliver(to, envelope);
        } else {
            let link = envelope.from.0 as usize * self.size + to.0 as usize;
            if let Some(tx) = self.links.get(link) {
                let _ = tx.send((to, envelope));
            }
        }
    }
}

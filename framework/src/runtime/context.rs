//! What every actor of one agent shares: who the agent is, how to reach its actor (which
//! changes when it is restarted), its peers (through its gateway), the world (its body) and the
//! run's recorder.

use super::behaviour::Body;
use super::gateway::Gateway;
use super::holds::HoldBook;
use super::node::plan::TreePlan;
use super::protocol::{AgentIx, AgentMsg, NodeMsg, PeerEnvelope};
use super::record::Recorder;
use crate::task::NodeId;
use ractor::ActorRef;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::{Arc, Mutex, RwLock};

/// Where an agent's actor and its node actors are now: node actors, the gateway and the running
/// behaviour reach their agent through this, so a restarted agent is found at once; the
/// gateway delivers peer messages straight to the node they are for (one mailbox hop, not two).
#[derive(Default)]
pub(crate) struct AgentSlot {
    agent: RwLock<Option<ActorRef<AgentMsg>>>,
    nodes: RwLock<Nodes>,
}

/// The node actors as the gateway reaches them.
#[derive(Default)]
struct Nodes {
    /// By node id; empty while the agent's nodes are not all there.
    refs: Vec<Option<ActorRef<NodeMsg>>>,
    /// While the nodes are down between two incarnations of the agent: the news of peers
    /// (joined: true, died: false) they missed, told to the next incarnation's nodes first.
    missed: Option<Vec<(AgentIx, bool)>>,
}

/// Tells every node of `nodes` that `peer` joined (`alive`) or died.
fn announce(nodes: &[Option<ActorRef<NodeMsg>>], peer: AgentIx, alive: bool) {
    for n in nodes.iter().flatten() {
        let _ = n.cast(if alive {
            NodeMsg::PeerJoined(peer)
        } else {
            NodeMsg::PeerGone(peer)
        });
    }
}

impl AgentSlot {
    fn nodes(&self) -> std::sync::RwLockReadGuard<'_, Nodes> {
        self.nodes.read().unwrap_or_else(|p| p.into_inner())
    }

    fn nodes_mut(&self) -> std::sync::RwLockWriteGuard<'_, Nodes> {
        self.nodes.write().unwrap_or_else(|p| p.into_inner())
    }

    /// The agent's actor is now `agent`.
    pub fn set(&self, agent: ActorRef<AgentMsg>) {
        *self.agent.write().unwrap_or_else(|p| p.into_inner()) = Some(agent);
    }

    /// The agent is gone for good: messages to it and its nodes are dropped from now on.
    pub fn clear(&self) {
        *self.agent.write().unwrap_or_else(|p| p.into_inner()) = None;
        *self.nodes_mut() = Nodes::default();
    }

    /// The agent's node actors are now `nodes`, by node id (every one spawned and told what
    /// it must hear first): they hear the peers' news they missed while down, then the peers'
    /// messages from now on.
    pub fn set_nodes(&self, nodes: Vec<Option<ActorRef<NodeMsg>>>) {
        let mut st = self.nodes_mut();
        for (peer, alive) in st.missed.take().unwrap_or_default() {
            announce(&nodes, peer, alive);
        }
        st.refs = nodes;
    }

    /// Node `id`'s actor is now `actor` (it was restarted).
    pub fn set_node(&self, id: NodeId, actor: ActorRef<NodeMsg>) {
        if let Some(slot) = self.nodes_mut().refs.get_mut(id.0 as usize) {
            *slot = Some(actor);
        }
    }

    /// The node actors are going with the agent's actor, which is restarted: until the next
    /// incarnation's are there, peers' frames are not taken (their senders resend them) and
    /// the peers' news is kept for them.
    pub fn clear_nodes(&self) {
        let mut st = self.nodes_mut();
        st.refs.clear();
        st.missed.get_or_insert_with(Vec::new);
    }

    /// Whether an agent's actor is there to hear messages (it is not yet while a team of
    /// separate processes starts: peers may already be talking).
    pub fn is_set(&self) -> bool {
        self.agent
            .read()
            .unwrap_or_else(|p| p.into_inner())
            .is_some()
    }

    /// Whether the agent and all its nodes are there to hear peers.
    pub fn ready(&self) -> bool {
        self.is_set() && !self.nodes().refs.is_empty()
    }

    /// Sends `msg` to the agent; false when it is not there to hear it.
    pub fn tell(&self, msg: AgentMsg) -> bool {
        let agent = self.agent.read().unwrap_or_else(|p| p.into_inner());
        agent.as_ref().is_some_and(|a| a.cast(msg).is_ok())
    }

    /// Delivers a peer's message to the node it is for; false when that node is not there (a
    /// node actor that failed: it asks its peers again once restarted).
    pub fn deliver(&self, envelope: PeerEnvelope) -> bool {
        let nodes = self.nodes();
        nodes
            .refs
            .get(envelope.node.0 as usize)
            .and_then(|n| n.as_ref())
            .is_some_and(|n| {
                n.cast(NodeMsg::Peer {
                    from: envelope.from,
                    msg: envelope.msg,
                })
                .is_ok()
            })
    }

    /// Tells every node that `peer` joined the team (`alive`) or died, in order with that
    /// peer's messages; kept for the nodes while they are down between two incarnations.
    /// (News before the agent's first start is not kept: its nodes start knowing the team.)
    pub fn presence(&self, peer: AgentIx, alive: bool) {
        let mut st = self.nodes_mut();
        if st.refs.is_empty() {
            if let Some(missed) = &mut st.missed {
                missed.push((peer, alive));
            }
            return;
        }
        announce(&st.refs, peer, alive);
    }
}

/// Fault injection: each message a node actor handles makes it fail with probability `p`,
/// drawn from a seeded generator (so a run is the same every time).
pub(crate) struct PanicDice {
    p: f64,
    rng: Mutex<ChaCha8Rng>,
}

impl PanicDice {
    /// Dice that come up "fail" with probability `p`.
    pub fn new(p: f64, seed: u64) -> PanicDice {
        PanicDice {
            p,
            rng: Mutex::new(ChaCha8Rng::seed_from_u64(seed)),
        }
    }

    /// Rolls once.
    pub fn roll(&self) -> bool {
        self.rng
            .lock()
            .map(|mut r| r.random_bool(self.p.clamp(0.0, 1.0)))
            .unwrap_or(false)
    }
}

/// What every node of one agent shares.
pub(crate) struct AgentContext {
    pub ix: AgentIx,
    pub name: String,
    /// The agent's link to its peers.
    pub gateway: Arc<Gateway>,
    pub recorder: Recorder,
    pub body: Arc<dyn Body>,
    /// Hold admission: which holds conflict, and who this agent knows is on each.
    pub holds: HoldBook,
    /// The tree's read-only plan.
    pub plan: Arc<TreePlan>,
    /// The agent's actor.
    pub agent: Arc<AgentSlot>,
    /// Injected node failures, if any.
    pub panics: Option<PanicDice>,
    /// An observed agent's link to its observer (a person's agent); `None` for a robot.
    pub human: Option<Arc<super::human::Link>>,
    /// How this agent settles a collision on a leaf it works on; `None`: the claim is refused.
    pub judge: Option<Arc<dyn super::human::CollisionJudge>>,
    /// Fault recovery with a person, when the team was given it.
    pub recovery: Option<Arc<super::recovery::Rig>>,
}

//! Every message of the runtime, one enum per actor kind, plus the peer messages that cross
//! between agents (serde types, so a transport can carry them between processes).

use super::behaviour::Outcome;
use super::rules::ChildStatus;
use crate::task::NodeId;
use ractor::ActorRef;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// An agent's position in its team (0-based, in the order the team was given).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct AgentIx(pub u16);

/// When and by whom a claim (of a leaf) or a proposal (of an OR branch) was made. Stamps are
/// ordered by time, then by agent name: the earliest claim wins, and a tie is settled the same
/// way on every agent.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Stamp {
    /// Virtual nanoseconds since the run started.
    pub nanos: u64,
    /// The claiming agent's name.
    pub agent: String,
}

impl Ord for Stamp {
    fn cmp(&self, other: &Stamp) -> Ordering {
        (self.nanos, &self.agent).cmp(&(other.nanos, &other.agent))
    }
}

impl PartialOrd for Stamp {
    fn partial_cmp(&self, other: &Stamp) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// A peer's answer to a claim for a leaf.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ClaimVerdict {
    /// Go ahead: I am not working on it and have no earlier claim.
    Ack,
    /// No: I am working on it, or my own claim is earlier.
    Busy,
    /// No: it is already done.
    Done,
}

/// A peer's answer to a proposal to commit an OR to one branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ProposalVerdict {
    /// Go ahead.
    Ack,
    /// No: my own proposal for another branch is earlier.
    Reject,
    /// The team is already committed to this branch.
    Committed(usize),
}

/// What one node tells its peer (the same node on another agent). Every message is safe to
/// receive twice: after a restart a node asks its peers to repeat what it may have missed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum PeerMsg {
    /// I want to carry this leaf out; my claim's stamp.
    Claim(Stamp),
    /// My answer to your claim with this stamp.
    ClaimReply {
        /// The claim answered.
        stamp: Stamp,
        /// The answer.
        verdict: ClaimVerdict,
    },
    /// My claim with this stamp is over without the leaf being done (lost, or the behaviour
    /// failed): the leaf is free again as far as I am concerned.
    Release(Stamp),
    /// I finished this leaf.
    Done,
    /// I am holding this leaf's object in place (true), or no longer (false).
    Holding(bool),
    /// I propose that the team commits this OR to child `child`.
    Propose {
        /// The proposal's stamp.
        stamp: Stamp,
        /// The branch.
        child: usize,
    },
    /// My answer to your proposal with this stamp.
    ProposalReply {
        /// The proposal answered.
        stamp: Stamp,
        /// The answer.
        verdict: ProposalVerdict,
    },
    /// My proposal with this stamp is withdrawn (it lost).
    Withdraw(Stamp),
    /// The team is committed to child `0` of this OR.
    Committed(usize),
    /// My chance of carrying out leaf child `child` of this goal node, if I tried
    /// ([`crate::runtime::Behaviour::ability`]); 0 when I cannot.
    Able {
        /// The child's index.
        child: usize,
        /// The chance, in `[0, 1]`.
        chance: f64,
    },
    /// Tell me all you know of this node (I was restarted).
    SyncRequest,
    /// All I know of this node.
    SyncReply(PeerSnapshot),
}

/// A node's peer-facing state, sent when a restarted peer asks for it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PeerSnapshot {
    /// The node is done.
    pub done: bool,
    /// My claim (pending or being carried out), for a leaf.
    pub claim: Option<Stamp>,
    /// Whether I am holding this leaf's object.
    pub holding: bool,
    /// My pending proposal, for an OR.
    pub proposal: Option<(Stamp, usize)>,
    /// The branch this OR is committed to.
    pub committed: Option<usize>,
}

/// A peer message on its way: from which agent, for which node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PeerEnvelope {
    /// The sending agent.
    pub from: AgentIx,
    /// The node (the same id on every agent).
    pub node: NodeId,
    /// The message.
    pub msg: PeerMsg,
}

/// The best leaf a subtree offers its agent, with the agent's potential for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Offer {
    /// The agent's activation potential for the leaf.
    pub potential: f64,
    /// The leaf.
    pub leaf: NodeId,
}

impl Offer {
    /// Whether `self` beats `other`: higher potential, then the leaf written first.
    pub fn beats(&self, other: &Offer) -> bool {
        self.potential > other.potential
            || (self.potential == other.potential && self.leaf < other.leaf)
    }
}

/// The mailbox of a node actor: messages every node understands, and those for goal nodes
/// ([`GoalMsg`]) or leaves ([`LeafMsg`]) alone. A message sent to the wrong role is ignored.
#[derive(Debug)]
pub enum NodeMsg {
    /// From the parent: whether this node is activated.
    Activation(bool),
    /// From the parent (or the agent, at the root): offer your best leaf for round `round`.
    Bid {
        /// The decision round.
        round: u64,
    },
    /// From a peer, through the agent.
    Peer {
        /// The peer's agent.
        from: AgentIx,
        /// The message.
        msg: PeerMsg,
    },
    /// From the agent: this peer agent died (or left the team); forget its claims, holds and
    /// votes.
    PeerGone(AgentIx),
    /// From the agent: this peer agent joined the team; ask it too in every agreement still
    /// open.
    PeerJoined(AgentIx),
    /// From the agent after a restart: your parent (`None` keeps it) or one child was replaced.
    Rewire {
        /// The new parent reference.
        parent: Option<ActorRef<NodeMsg>>,
        /// A child index and its new reference.
        child: Option<(usize, ActorRef<NodeMsg>)>,
    },
    /// From the agent, to a restarted node: ask everyone around for what you may have missed.
    Resync,
    /// From a restarted parent: send me your status again.
    ResendStatus,
    /// For goal nodes.
    Goal(GoalMsg),
    /// For leaves.
    Leaf(LeafMsg),
    /// Fault injection (tests and chaos runs): fail now, as a crashing actor would.
    Fault,
}

/// What only goal nodes are told.
#[derive(Debug)]
pub enum GoalMsg {
    /// From child `child`: its status.
    Status {
        /// Which child.
        child: usize,
        /// Its status.
        status: ChildStatus,
    },
    /// From a child: its best leaf for round `round`.
    Offer {
        /// The decision round.
        round: u64,
        /// The offer, if the child has one.
        offer: Option<Offer>,
    },
    /// From child `child`: a leaf below it wants to start; commit if you are an OR, and pass
    /// it up.
    Acquire {
        /// The acquisition.
        acq: u64,
        /// Which child the leaf is under.
        child: usize,
    },
    /// From a restarted child: send me my activation again.
    ResendActivation {
        /// Which child asks.
        child: usize,
    },
}

/// What only leaves are told, all by their agent.
#[derive(Debug)]
pub enum LeafMsg {
    /// You were chosen; acquire your ancestors (commit ORs).
    Start {
        /// The acquisition.
        acq: u64,
    },
    /// Your ancestors are acquired; claim yourself from your peers.
    Claim {
        /// The acquisition.
        acq: u64,
    },
    /// The acquisition `acq` is abandoned (an ancestor refused, or the agent restarted a node
    /// on the way); the leaf is free again.
    Abandon {
        /// The acquisition.
        acq: u64,
    },
    /// The agent has no acquisition of this leaf under way (told to a restarted leaf): one
    /// the leaf still keeps was given up while its mailbox was down, and the leaf is free.
    NoAcquisition,
    /// The agent restarted while your claim for `acq` was open: tell it again how the claim
    /// was settled, if it was.
    Settled {
        /// The acquisition.
        acq: u64,
    },
    /// The behaviour ended.
    Finished(Outcome),
    /// The behaviour (HOLD) is now holding its object.
    HoldStarted,
    /// From the parent: the hold may end.
    ReleaseHold,
    /// An observed agent's person has the object in hand: the won claim turns `working`.
    Handled,
    /// The agent's claim on this leaf ends without the leaf done and without counting as a
    /// failure (the person left it, or the robot stopped after a collision): released to the
    /// peers, the leaf free again.
    Withdraw,
    /// The collision on this leaf is settled: `keep` refuses the colliding claim (this agent
    /// goes on); otherwise this agent withdraws and grants it.
    Contest {
        /// Whether this agent goes on.
        keep: bool,
    },
    /// From the agent: a dialogue settled this leaf's issue with `robot_retry`: the claim ends
    /// without a failure and the leaf is free again, here and on every peer.
    Retry,
}

/// The mailbox of an agent actor: its node actors' reports, its arm's, and peer traffic.
#[derive(Debug)]
pub enum AgentMsg {
    /// Something changed that may make a leaf available: decide again if the arm is free.
    Wake,
    /// The root's answer for decision round `round`.
    RoundResult {
        /// The round.
        round: u64,
        /// The best leaf, if any.
        offer: Option<Offer>,
    },
    /// The leaf's ancestors are acquired (ORs committed to its branch).
    Acquired {
        /// The acquisition.
        acq: u64,
    },
    /// The acquisition failed (the leaf is no longer free, or an OR went another way).
    AcquireFailed {
        /// The acquisition.
        acq: u64,
    },
    /// The leaf's claim was settled.
    ClaimSettled {
        /// The acquisition.
        acq: u64,
        /// Whether this agent won the leaf.
        won: bool,
    },
    /// The behaviour of leaf `leaf` ended (how is in the agent's kept state, written by the
    /// behaviour before it said so).
    BehaviourEnded {
        /// The leaf.
        leaf: NodeId,
    },
    /// The behaviour of leaf `leaf` finished one step.
    Step {
        /// The leaf.
        leaf: NodeId,
        /// The step's name.
        step: String,
    },
    /// The HOLD behaviour of leaf `leaf` is now holding.
    Holding {
        /// The leaf.
        leaf: NodeId,
    },
    /// The HOLD leaf `leaf` was told the hold may end.
    ReleaseHold {
        /// The leaf.
        leaf: NodeId,
    },
    /// The root node is done on this agent.
    RootDone,
    /// From the gateway: this peer died or left the team.
    PeerGone(AgentIx),
    /// From the gateway: this peer joined the team.
    PeerJoined(AgentIx),
    /// From an observed agent's observer: what the person did.
    Sighting(super::human::Sighting),
    /// From a leaf at work: a peer (named `with`) went for it too; settle the collision.
    Collision {
        /// The leaf.
        leaf: NodeId,
        /// The peer's name.
        with: String,
    },
    /// The collision on `leaf` is settled: `keep` when this agent goes on.
    CollisionSettled {
        /// The leaf.
        leaf: NodeId,
        /// Whether this agent goes on.
        keep: bool,
    },
    /// `leaf`, at work, was deactivated (its WHILE lost its holder): the behaviour stops and
    /// the arm withdraws; the leaf is free again for when its WHILE holds again.
    Interrupted {
        /// The leaf.
        leaf: NodeId,
    },
    /// The arm, stopped (after a collision, or interrupted), has withdrawn from `leaf`'s object.
    Withdrawn {
        /// The leaf.
        leaf: NodeId,
    },
    /// Fault injection: make the node at `node` fail.
    InjectFault {
        /// The node.
        node: NodeId,
    },
    /// Fault injection: make the agent's own actor fail.
    Fail,
    /// The issue raised on leaf `leaf` was settled (what to do is in the agent's recovery rig).
    Resolved {
        /// The leaf.
        leaf: NodeId,
    },
}

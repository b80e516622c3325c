//! The node actor: one per node of the tree, per agent.
//!
//! - [`plan`]: what never changes during a run (the node's place, label, rule or behaviour),
//!   shared read-only by every agent;
//! - this file: the actor itself, a thin wrapper that does the cross-cutting work once per
//!   message — counting it, injecting faults, and afterwards reporting the node's status to its
//!   parent and its hold to the agent's hold book (as BehaviorTree.CPP's `executeTick` wraps
//!   `tick`) — and the run state a restart must keep ([`NodeCore`]);
//! - [`goal`]: goal nodes (activation by their rule, decision rounds, OR commitment);
//! - [`leaf`]: leaves (acquisition, the claim's life, the behaviour's end, holds);
//! - [`ballot`]: the one stamp-ordered agreement with the peers that leaf claims and OR
//!   commitment share;
//! - [`resync`]: what a node does after a restart, or when a peer dies or joins.
//!
//! A node's run state lives in a cell shared with its agent, which supervises it: when the
//! actor fails, the agent spawns a new one over the same cell, and the new actor asks its
//! parent, children and peers to repeat what it may have missed (every message is idempotent).
//! The cell is locked only by the node's own actor while it handles a message, and by the agent
//! while it restarts that actor: it is never contended.

pub(crate) mod ballot;
mod goal;
pub(crate) mod leaf;
pub(crate) mod plan;
mod resync;

pub(crate) use goal::GoalState;
pub(crate) use leaf::LeafState;

use super::context::AgentContext;
use super::protocol::{AgentIx, AgentMsg, NodeMsg, PeerEnvelope, PeerMsg};
use super::rules::ChildStatus;
use crate::task::NodeId;
use crate::trace::{EventKind, NodeState};
use plan::{NodePlan, PlanKind};
use ractor::{Actor, ActorProcessingErr, ActorRef};
use std::collections::BTreeSet;
use std::sync::{Arc, Mutex, MutexGuard};

/// After this many failed attempts at one leaf, an agent leaves it to its teammates.
pub const MAX_ATTEMPTS: u32 = 3;

/// A node's run state: everything a restart must keep.
pub(crate) struct NodeCore {
    pub id: NodeId,
    /// The parent's actor (the index among its children is in the plan).
    pub parent: Option<ActorRef<NodeMsg>>,
    pub active: bool,
    /// The state last recorded in the trace.
    pub shown: Option<NodeState>,
    /// The status last sent to the parent (or that the parent assumes: see `guessed`).
    pub reported: Option<ChildStatus>,
    /// Whether the parent has ever had a status from this node, or assumed one. The first
    /// activation of a node that never reported finds the parent with the default status and
    /// nothing from this node on its way, so the parent's assumption (a leaf free to take, a
    /// goal with nothing to tell) is known exactly and need not be confirmed by a message:
    /// at the start of a run that spares one status per node per agent.
    pub guessed: bool,
    /// Peers asked for a snapshot ([`PeerMsg::SyncRequest`]) that have not answered yet: if
    /// one dies first, what it knew of this node is lost, and the world is asked instead.
    pub unsynced: BTreeSet<AgentIx>,
    /// A peer died before it answered that request: once every other peer has answered,
    /// the world tells whether the leaf was carried out.
    pub ask_world: bool,
    pub role: RoleState,
}

/// The run state of a goal node or a leaf.
pub(crate) enum RoleState {
    Goal(GoalState),
    Leaf(LeafState),
}

impl NodeCore {
    /// The initial run state of the node `plan`.
    pub fn new(plan: &NodePlan) -> NodeCore {
        let role = match &plan.kind {
            PlanKind::Goal { holds, .. } => RoleState::Goal(GoalState::new(holds.len())),
            PlanKind::Leaf {
                release_at_once, ..
            } => RoleState::Leaf(LeafState::new(*release_at_once)),
        };
        NodeCore {
            id: plan.id,
            parent: None,
            active: false,
            shown: None,
            reported: None,
            guessed: false,
            unsynced: BTreeSet::new(),
            ask_world: false,
            role,
        }
    }
}

/// The shared cell holding a node's run state.
pub(crate) type CoreCell = Arc<Mutex<NodeCore>>;

/// Locks a node's cell. A poisoned cell holds the state as the failed actor left it: that is
/// what we restart from.
pub(crate) fn lock(cell: &CoreCell) -> MutexGuard<'_, NodeCore> {
    cell.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The node actor. Stateless itself: its state is the [`CoreCell`] it is given.
pub(crate) struct NodeActor;

/// What a node actor is spawned with.
pub(crate) struct NodeArgs {
    pub cell: CoreCell,
    pub ctx: Arc<AgentContext>,
}

/// The node actor's state: its cell and its agent's context.
pub(crate) struct NodeHandle {
    cell: CoreCell,
    ctx: Arc<AgentContext>,
}

impl Actor for NodeActor {
    type Msg = NodeMsg;
    type State = NodeHandle;
    type Arguments = NodeArgs;

    async fn pre_start(
        &self,
        _myself: ActorRef<NodeMsg>,
        args: NodeArgs,
    ) -> Result<NodeHandle, ActorProcessingErr> {
        Ok(NodeHandle {
            cell: args.cell,
            ctx: args.ctx,
        })
    }

    async fn handle(
        &self,
        _myself: ActorRef<NodeMsg>,
        msg: NodeMsg,
        state: &mut NodeHandle,
    ) -> Result<(), ActorProcessingErr> {
        let ctx = &state.ctx;
        ctx.recorder.count_message();
        tracing::trace!(agent = %ctx.name, node = ?ctx.plan.node(lock(&state.cell).id).path, ?msg, "node message");
        if matches!(msg, NodeMsg::Fault) {
            return Err("injected fault".into());
        }
        if ctx.panics.as_ref().is_some_and(|d| d.roll()) {
            // Fails before touching the state, as a crash on arrival would; the message is lost
            // with the mailbox and the restarted actor resynchronises.
            return Err("injected node panic".into());
        }
        let mut core = lock(&state.cell);
        let plan = ctx.plan.node(core.id);
        let mut node = Node {
            out: Out { plan, ctx },
            core: &mut core,
        };
        node.handle(msg);
        // Whatever changed, the parent hears of it (a leaf's availability changes with claims
        // and acquisitions, not only with activation): a status is sent only when it differs.
        node.report();
        node.book_hold();
        Ok(())
    }
}

/// Activates an agent's tree at its first start, in place: every node that its parent's rule
/// activates handles its activation as if the parent's message had come, in the order the
/// messages would have been handled (breadth first), but with no message (on a big AND that
/// is one message per leaf per agent). Called by the agent before any peer's message can reach
/// a node.
pub(crate) fn activate_tree(cells: &[CoreCell], ctx: &AgentContext) {
    let mut todo = std::collections::VecDeque::from([NodeId(0)]);
    while let Some(id) = todo.pop_front() {
        let Some(cell) = cells.get(id.0 as usize) else {
            continue;
        };
        let plan = ctx.plan.node(id);
        let mut core = lock(cell);
        if let RoleState::Goal(g) = &mut core.role {
            g.tally.deferred = Some(Vec::new());
        }
        let mut node = Node {
            out: Out { plan, ctx },
            core: &mut core,
        };
        node.handle(NodeMsg::Activation(true));
        node.report();
        node.book_hold();
        if let RoleState::Goal(g) = &mut core.role {
            for i in g.tally.deferred.take().unwrap_or_default() {
                if let Some(&child) = plan.children.get(i) {
                    todo.push_back(child);
                }
            }
        }
    }
}

/// A node at work on one message: its plan and context (read-only) and its run state.
pub(crate) struct Node<'a> {
    pub out: Out<'a>,
    pub core: &'a mut NodeCore,
}

/// The read-only half of a [`Node`], copied freely so that it can be used while the run state
/// is borrowed: the node's plan, its agent's context, and the ways out of the node.
#[derive(Clone, Copy)]
pub(crate) struct Out<'a> {
    pub plan: &'a NodePlan,
    pub ctx: &'a AgentContext,
}

impl Out<'_> {
    /// Sends `msg` to this node's peer on every living agent.
    pub fn broadcast(self, msg: PeerMsg) {
        for peer in self.ctx.gateway.live_peers() {
            self.send(peer, msg.clone());
        }
    }

    /// Sends `msg` to this node's peer on agent `to`.
    pub fn send(self, to: AgentIx, msg: PeerMsg) {
        self.ctx.gateway.send(
            to,
            PeerEnvelope {
                from: self.ctx.ix,
                node: self.plan.id,
                msg,
            },
        );
    }

    pub fn tell_agent(self, msg: AgentMsg) {
        self.ctx.agent.tell(msg);
    }

    /// Something changed that may make a leaf available: the agent decides again.
    pub fn wake(self) {
        self.tell_agent(AgentMsg::Wake);
    }

    /// This node's index among its parent's children (0 at the root).
    pub fn index(self) -> usize {
        self.plan.parent.map_or(0, |(_, i)| i)
    }

    /// Tells the parent `up`, or the agent `at_root` when this node is the root.
    pub fn up(self, parent: &Option<ActorRef<NodeMsg>>, up: NodeMsg, at_root: AgentMsg) {
        match parent {
            Some(p) => {
                let _ = p.cast(up);
            }
            None => self.tell_agent(at_root),
        }
    }

    /// Records an event of this node in the trace.
    pub fn record(self, kind: EventKind) {
        self.ctx
            .recorder
            .record(&self.ctx.name, &self.plan.path, kind);
    }

    /// A fresh stamp for a ballot of this agent's.
    pub fn stamp(self) -> super::protocol::Stamp {
        super::protocol::Stamp {
            nanos: self.ctx.recorder.now_nanos(),
            agent: self.ctx.name.clone(),
        }
    }
}

impl Node<'_> {
    fn handle(&mut self, msg: NodeMsg) {
        match msg {
            NodeMsg::Activation(active) => {
                if self.core.active != active {
                    self.core.active = active;
                    if active && !self.core.guessed && self.core.parent.is_some() {
                        self.core.reported = Some(match &self.core.role {
                            RoleState::Leaf(_) => ChildStatus {
                                available: true,
                                ..ChildStatus::default()
                            },
                            RoleState::Goal(_) => ChildStatus::default(),
                        });
                    }
                    self.core.guessed = true;
                    // A robot's leaf at work that is deactivated (its WHILE lost its holder)
                    // must not go on: the action would be done with nothing held.
                    if !active && self.out.ctx.human.is_none() {
                        if let RoleState::Leaf(l) = &self.core.role {
                            if matches!(l.claim, leaf::Claim::Working { .. }) {
                                self.out.tell_agent(AgentMsg::Interrupted {
                                    leaf: self.out.plan.id,
                                });
                            }
                        }
                    }
                    self.update();
                    // A node activated by its parent was woken for by the parent, once for all
                    // its children activated at once.
                    if !active || self.core.parent.is_none() {
                        self.out.wake();
                    }
                }
            }
            NodeMsg::Bid { round } => match &self.core.role {
                RoleState::Goal(_) => self.goal_bid(round),
                RoleState::Leaf(_) => self.leaf_bid(round),
            },
            NodeMsg::Peer { from, msg } => self.peer(from, msg),
            NodeMsg::PeerGone(agent) => self.peer_gone(agent),
            NodeMsg::PeerJoined(agent) => self.peer_joined(agent),
            NodeMsg::Rewire { parent, child } => {
                if let Some(p) = parent {
                    if self.core.parent.is_some() {
                        self.core.parent = Some(p);
                    }
                }
                if let (Some((i, r)), RoleState::Goal(g)) = (child, &mut self.core.role) {
                    if let Some(slot) = g.children.get_mut(i) {
                        *slot = Some(r);
                    }
                }
            }
            NodeMsg::Resync => self.resync(),
            NodeMsg::ResendStatus => {
                self.core.reported = None;
                self.report();
            }
            NodeMsg::Goal(msg) => self.goal_msg(msg),
            NodeMsg::Leaf(msg) => self.leaf_msg(msg),
            NodeMsg::Fault => {}
        }
    }

    fn peer(&mut self, from: AgentIx, msg: PeerMsg) {
        match &self.core.role {
            RoleState::Goal(_) => self.goal_peer(from, msg),
            RoleState::Leaf(_) => self.leaf_peer(from, msg),
        }
    }

    /// Re-derives everything that follows from the node's inputs: for a goal, which children
    /// are active and whether it is done; then its status to the parent and its visible state.
    fn update(&mut self) {
        if let RoleState::Goal(_) = self.core.role {
            self.goal_update();
        }
        // Recorded before it is reported: the parent's state that follows from it (and, over
        // processes, a peer's) is stamped after it.
        self.show();
        self.report();
    }

    fn status(&self) -> ChildStatus {
        let mut status = match &self.core.role {
            RoleState::Goal(g) => g.status(),
            RoleState::Leaf(l) => l.status(self.core.active),
        };
        // Claims matter to OR ancestors alone: elsewhere they would only be more messages.
        status.claimed &= self.out.plan.under_or;
        status
    }

    /// Sends the node's status to its parent when it changed (at the root: tells the agent
    /// when the whole task is done).
    fn report(&mut self) {
        self.post_view();
        let status = self.status();
        if self.core.reported == Some(status) {
            return;
        }
        self.core.reported = Some(status);
        self.core.guessed = true;
        match &self.core.parent {
            Some(parent) => {
                let _ = parent.cast(NodeMsg::Goal(super::protocol::GoalMsg::Status {
                    child: self.out.index(),
                    status,
                }));
            }
            None => {
                if status.done {
                    self.out.tell_agent(AgentMsg::RootDone);
                }
            }
        }
    }

    fn visible_state(&self) -> NodeState {
        match &self.core.role {
            RoleState::Goal(g) if g.done => NodeState::Done,
            RoleState::Leaf(l) if l.done => NodeState::Done,
            RoleState::Leaf(l) if l.claim.at_work() && !l.reaching => NodeState::Working,
            _ if self.core.active => NodeState::Active,
            _ => NodeState::Inactive,
        }
    }

    /// Records the node's visible state when it changed.
    fn show(&mut self) {
        let state = self.visible_state();
        if self.core.shown == Some(state) {
            return;
        }
        // The first state shown is `inactive` only if it is news; a node starts inactive.
        if self.core.shown.is_none() && state == NodeState::Inactive {
            self.core.shown = Some(state);
            return;
        }
        self.core.shown = Some(state);
        let ctx = self.out.ctx;
        ctx.recorder
            .state(&ctx.name, &self.out.plan.path, &self.out.plan.label, state);
    }
}

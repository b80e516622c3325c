//! The node actor: one per node of the tree, per agent.
//!
//! A node's durable state ([`NodeCore`]) lives in a cell shared with its agent, which supervises
//! it: when the actor fails, the agent spawns a new one over the same cell, and the new actor
//! asks its parent, children and peers to repeat what it may have missed (every message is
//! idempotent). The cell is locked only by the node's own actor while it handles a message, and
//! by the agent while it restarts that actor: it is never contended.
//!
//! Goal nodes follow their [`GoalRule`]; exclusive rules (OR) also run the commitment protocol
//! with their peers. Leaves run the claim protocol with their peers:
//!
//! 1. a claim carries a [`Stamp`] (virtual time, agent name) and goes to every peer;
//! 2. a peer answers `Busy` if it is working on the leaf or holds an earlier claim, `Done` if the
//!    leaf is done, and otherwise `Ack`, recording the claim (it will not claim the leaf itself
//!    while that claim stands);
//! 3. the claim wins when every peer acknowledged it; a lost claim is released to every peer.

use super::behaviour::{Behaviour, Outcome};
use super::holds::{HoldBook, HoldEntry};
use super::protocol::{
    AgentIx, AgentMsg, ClaimVerdict, NodeMsg, Offer, PeerEnvelope, PeerMsg, PeerSnapshot,
    ProposalVerdict, Stamp,
};
use super::rules::{ChildStatus, GoalRule, GoalView};
use super::transport::PeerTransport;
use super::Recorder;
use crate::runtime::behaviour::Body;
use crate::task::{Leaf, NodeId, Path};
use crate::trace::{EventKind, NodeState};
use ractor::{Actor, ActorProcessingErr, ActorRef};
use std::collections::{BTreeMap, BTreeSet};
use std::sync::{Arc, Mutex, MutexGuard};

/// After this many failed attempts at one leaf, an agent leaves it to its teammates.
pub const MAX_ATTEMPTS: u32 = 3;

/// What every node of one agent shares: who the agent is and how to reach the world.
pub(crate) struct AgentContext {
    pub ix: AgentIx,
    pub name: String,
    pub peers: Vec<AgentIx>,
    pub transport: Arc<dyn PeerTransport>,
    pub recorder: Recorder,
    pub body: Arc<dyn Body>,
    /// Hold admission: which holds conflict, and who this agent knows is on each.
    pub holds: HoldBook,
}

/// A node's durable state.
pub(crate) struct NodeCore {
    pub id: NodeId,
    pub path: Path,
    pub label: String,
    /// The parent's reference and this node's index among its children.
    pub parent: Option<(ActorRef<NodeMsg>, usize)>,
    pub agent: Option<ActorRef<AgentMsg>>,
    pub active: bool,
    pub shown: Option<NodeState>,
    pub reported: Option<ChildStatus>,
    pub role: Role,
}

pub(crate) enum Role {
    Goal(GoalCore),
    Leaf(LeafCore),
}

/// What a goal node keeps of a leaf child, to evaluate its potential on the leaf's behalf.
pub(crate) struct LeafChild {
    pub id: NodeId,
    pub leaf: Leaf,
    pub behaviour: Arc<dyn Behaviour>,
}

pub(crate) struct GoalCore {
    pub rule: Arc<dyn GoalRule>,
    pub children: Vec<Option<ActorRef<NodeMsg>>>,
    /// The children that are leaves (the rest `None`).
    pub leaves: Vec<Option<LeafChild>>,
    pub status: Vec<ChildStatus>,
    pub holds: Vec<bool>,
    pub sent: Vec<bool>,
    pub done: bool,
    pub released: bool,
    pub committed: Option<usize>,
    pub proposal: Option<Proposal>,
    pub peer_proposals: BTreeMap<AgentIx, (Stamp, usize)>,
    pub round: u64,
    pub waiting: usize,
    pub best: Option<Offer>,
}

pub(crate) struct Proposal {
    stamp: Stamp,
    child: usize,
    acq: u64,
    pending: BTreeSet<AgentIx>,
    rejected: bool,
    committed_seen: Option<usize>,
}

pub(crate) struct LeafCore {
    pub leaf: Leaf,
    pub behaviour: Arc<dyn Behaviour>,
    pub done: bool,
    pub working: bool,
    pub mine: Option<Stamp>,
    pub acq: Option<u64>,
    pub pending: BTreeSet<AgentIx>,
    pub rejected: bool,
    pub peer_claims: BTreeMap<AgentIx, Stamp>,
    pub failures: u32,
    pub holding_here: bool,
    pub peer_holding: BTreeSet<AgentIx>,
    pub release_requested: bool,
}

impl GoalCore {
    pub fn new(rule: Arc<dyn GoalRule>, holds: Vec<bool>) -> GoalCore {
        let n = holds.len();
        GoalCore {
            rule,
            children: vec![None; n],
            leaves: (0..n).map(|_| None).collect(),
            status: vec![ChildStatus::default(); n],
            holds,
            sent: vec![false; n],
            done: false,
            released: false,
            committed: None,
            proposal: None,
            peer_proposals: BTreeMap::new(),
            round: 0,
            waiting: 0,
            best: None,
        }
    }
}

impl LeafCore {
    pub fn new(leaf: Leaf, behaviour: Arc<dyn Behaviour>) -> LeafCore {
        LeafCore {
            leaf,
            behaviour,
            done: false,
            working: false,
            mine: None,
            acq: None,
            pending: BTreeSet::new(),
            rejected: false,
            peer_claims: BTreeMap::new(),
            failures: 0,
            holding_here: false,
            peer_holding: BTreeSet::new(),
            release_requested: false,
        }
    }

    /// Free for this agent to take: activated, not done, nobody on it, not given up on.
    fn free(&self, active: bool) -> bool {
        active
            && !self.done
            && !self.working
            && self.mine.is_none()
            && self.acq.is_none()
            && self.peer_claims.is_empty()
            && self.failures < MAX_ATTEMPTS
    }
}

/// The shared cell holding a node's durable state.
pub(crate) type CoreCell = Arc<Mutex<NodeCore>>;

pub(crate) fn lock(cell: &CoreCell) -> MutexGuard<'_, NodeCore> {
    // A poisoned cell holds the state as the failed actor left it: that is what we restart
    // from.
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
        state.ctx.recorder.count_message();
        if matches!(msg, NodeMsg::Fault) {
            return Err("injected fault".into());
        }
        let mut core = lock(&state.cell);
        core.handle(&state.ctx, msg);
        // Whatever changed, the parent hears of it (a leaf's availability changes with claims
        // and acquisitions, not only with activation): a status is sent only when it differs.
        core.report(&state.ctx);
        core.book_hold(&state.ctx);
        Ok(())
    }
}

impl NodeCore {
    fn handle(&mut self, ctx: &AgentContext, msg: NodeMsg) {
        match msg {
            NodeMsg::Activation(active) => {
                if self.active != active {
                    self.active = active;
                    self.update(ctx);
                    self.wake();
                }
            }
            NodeMsg::Status { child, status } => {
                if let Role::Goal(g) = &mut self.role {
                    if let Some(s) = g.status.get_mut(child) {
                        if *s != status {
                            *s = status;
                            if status.done {
                                if let Some(c) = g.committed {
                                    if c != child {
                                        tracing::error!(node = %self.path, "OR branch {child} done while committed to {c}");
                                    }
                                } else if g.rule.exclusive() {
                                    // A branch done means the team went that way.
                                    g.committed = Some(child);
                                }
                            }
                            self.update(ctx);
                        }
                    }
                }
            }
            NodeMsg::Bid { round } => self.bid(ctx, round),
            NodeMsg::Offer { round, offer } => self.offer(round, offer),
            NodeMsg::Start { acq } => self.start(ctx, acq),
            NodeMsg::Acquire { acq, child } => self.acquire(ctx, acq, child),
            NodeMsg::Claim { acq } => self.claim(ctx, acq),
            NodeMsg::Abandon { acq } => {
                if let Role::Leaf(l) = &mut self.role {
                    if l.acq == Some(acq) && l.mine.is_none() {
                        l.acq = None;
                    }
                }
            }
            NodeMsg::Finished(outcome) => self.finished(ctx, outcome),
            NodeMsg::HoldStarted => {
                if let Role::Leaf(l) = &mut self.role {
                    if l.working && !l.holding_here {
                        l.holding_here = true;
                        let release_now = l.release_requested;
                        self.broadcast(ctx, PeerMsg::Holding(true));
                        self.update(ctx);
                        if release_now {
                            self.tell_agent(AgentMsg::ReleaseHold { leaf: self.id });
                        }
                    }
                }
            }
            NodeMsg::ReleaseHold => {
                if let Role::Leaf(l) = &mut self.role {
                    l.release_requested = true;
                    if l.holding_here {
                        self.tell_agent(AgentMsg::ReleaseHold { leaf: self.id });
                    }
                }
            }
            NodeMsg::Peer { from, msg } => self.peer(ctx, from, msg),
            NodeMsg::Rewire { parent, child } => {
                if let Some(p) = parent {
                    if let Some((old, _)) = &mut self.parent {
                        *old = p;
                    }
                }
                if let (Some((i, r)), Role::Goal(g)) = (child, &mut self.role) {
                    if let Some(slot) = g.children.get_mut(i) {
                        *slot = Some(r);
                    }
                }
            }
            NodeMsg::Resync => self.resync(ctx),
            NodeMsg::ResendActivation { child } => {
                if let Role::Goal(g) = &self.role {
                    if let (Some(Some(c)), Some(&on)) = (g.children.get(child), g.sent.get(child)) {
                        let _ = c.cast(NodeMsg::Activation(on));
                        // A release sent while the hold's actor was down was lost with it.
                        if g.released && g.holds[child] {
                            let _ = c.cast(NodeMsg::ReleaseHold);
                        }
                    }
                }
            }
            NodeMsg::ResendStatus => {
                self.reported = None;
                self.report(ctx);
            }
            NodeMsg::Fault => {}
        }
    }

    // ----- hold admission (see the `holds` module) -----

    /// For a hold that admission governs: writes what this leaf knows into the agent's hold
    /// book, and wakes the agent when someone left it (a conflicting hold may be free now).
    fn book_hold(&self, ctx: &AgentContext) {
        let Role::Leaf(l) = &self.role else {
            return;
        };
        if l.done && ctx.holds.leaf_done(self.id) {
            self.wake();
        }
        if !ctx.holds.governs(self.id) {
            return;
        }
        let entry = if l.done {
            HoldEntry::default()
        } else {
            let mut agents: std::collections::BTreeSet<AgentIx> = l
                .peer_claims
                .keys()
                .chain(l.peer_holding.iter())
                .copied()
                .collect();
            if l.mine.is_some() || l.working {
                agents.insert(ctx.ix);
            }
            HoldEntry {
                agents,
                mine: l.mine.clone(),
                working: l.working,
            }
        };
        if ctx.holds.sync(self.id, entry) {
            self.wake();
        }
    }

    /// Whether this agent may take this leaf now: it is free, and if it is a hold, no
    /// conflicting hold is under way.
    fn takeable(&self, ctx: &AgentContext) -> bool {
        match &self.role {
            Role::Leaf(l) => l.free(self.active) && !ctx.holds.blocked(self.id),
            Role::Goal(_) => false,
        }
    }

    // ----- activation and status -----

    /// Re-derives everything that follows from the node's inputs: which children are active,
    /// whether it is done, its status to the parent and its visible state.
    fn update(&mut self, ctx: &AgentContext) {
        let active = self.active;
        if let Role::Goal(g) = &mut self.role {
            let view = GoalView {
                children: &g.status,
                committed: g.committed,
                holds: &g.holds,
            };
            g.done = g.rule.done(&view);
            let mut want = vec![false; g.status.len()];
            if active && !g.done {
                g.rule.activate(&view, &mut want);
            }
            let release = !g.released && g.rule.release_holds(&view);
            for (i, &on) in want.iter().enumerate() {
                if g.sent[i] != on {
                    g.sent[i] = on;
                    if let Some(c) = &g.children[i] {
                        let _ = c.cast(NodeMsg::Activation(on));
                    }
                }
            }
            if release {
                g.released = true;
                for (i, &hold) in g.holds.iter().enumerate() {
                    if hold {
                        if let Some(c) = &g.children[i] {
                            let _ = c.cast(NodeMsg::ReleaseHold);
                        }
                    }
                }
            }
        }
        self.report(ctx);
        self.show(ctx);
    }

    fn status(&self) -> ChildStatus {
        match &self.role {
            Role::Goal(g) => ChildStatus {
                done: g.done,
                holding: g.status.iter().any(|s| s.holding) && !g.done,
                available: false,
                failures: 0,
            },
            Role::Leaf(l) => ChildStatus {
                done: l.done,
                holding: !l.done && (l.holding_here || !l.peer_holding.is_empty()),
                available: l.free(self.active),
                failures: l.failures,
            },
        }
    }

    fn report(&mut self, _ctx: &AgentContext) {
        let status = self.status();
        if self.reported == Some(status) {
            return;
        }
        self.reported = Some(status);
        match &self.parent {
            Some((parent, index)) => {
                let _ = parent.cast(NodeMsg::Status {
                    child: *index,
                    status,
                });
            }
            None => {
                if status.done {
                    self.tell_agent(AgentMsg::RootDone);
                }
            }
        }
    }

    fn visible_state(&self) -> NodeState {
        match &self.role {
            Role::Goal(g) if g.done => NodeState::Done,
            Role::Leaf(l) if l.done => NodeState::Done,
            Role::Leaf(l) if l.working => NodeState::Working,
            _ if self.active => NodeState::Active,
            _ => NodeState::Inactive,
        }
    }

    fn show(&mut self, ctx: &AgentContext) {
        let state = self.visible_state();
        if self.shown == Some(state) {
            return;
        }
        // The first state shown is `inactive` only if it is news; a node starts inactive.
        if self.shown.is_none() && state == NodeState::Inactive {
            self.shown = Some(state);
            return;
        }
        self.shown = Some(state);
        ctx.recorder
            .state(&ctx.name, &self.path, &self.label, state);
    }

    fn wake(&self) {
        self.tell_agent(AgentMsg::Wake);
    }

    fn tell_agent(&self, msg: AgentMsg) {
        if let Some(agent) = &self.agent {
            let _ = agent.cast(msg);
        }
    }

    fn tell_parent_or_agent(&self, up: NodeMsg, at_root: AgentMsg) {
        match &self.parent {
            Some((parent, _)) => {
                let _ = parent.cast(up);
            }
            None => self.tell_agent(at_root),
        }
    }

    fn index(&self) -> usize {
        self.parent.as_ref().map_or(0, |(_, i)| *i)
    }

    // ----- decision rounds (activation potential, bottom-up) -----

    fn bid(&mut self, ctx: &AgentContext, round: u64) {
        let active = self.active;
        let reply = match &mut self.role {
            Role::Leaf(l) => {
                if l.free(active) && !ctx.holds.blocked(self.id) {
                    let p = l.behaviour.potential(&l.leaf, ctx.body.as_ref())
                        / f64::from(1 + l.failures);
                    (p > 0.0).then_some(Offer {
                        potential: p,
                        leaf: self.id,
                    })
                } else {
                    None
                }
            }
            Role::Goal(g) => {
                let deciding = g.rule.exclusive()
                    && g.committed.is_none()
                    && (g.proposal.is_some() || !g.peer_proposals.is_empty());
                if !active || g.done || deciding {
                    None
                } else {
                    g.round = round;
                    g.best = None;
                    g.waiting = 0;
                    for (i, c) in g.children.iter().enumerate() {
                        // A hold that has started offers nothing more: from then on a WHILE's
                        // potential is its action's (algorithm 6).
                        let held = g.holds[i] && g.status[i].holding;
                        if !g.sent[i] || g.status[i].done || held {
                            continue;
                        }
                        match &g.leaves[i] {
                            // A leaf child's potential is its behaviour's fitness for this
                            // agent now, evaluated here on the leaf's behalf (no message) once
                            // the leaf has reported itself available.
                            Some(leaf) => {
                                let s = g.status[i];
                                if !s.available || ctx.holds.blocked(leaf.id) {
                                    continue;
                                }
                                ctx.recorder.count_evaluation();
                                let potential =
                                    leaf.behaviour.potential(&leaf.leaf, ctx.body.as_ref())
                                        / f64::from(1 + s.failures);
                                let offer = Offer {
                                    potential,
                                    leaf: leaf.id,
                                };
                                if potential > 0.0 && g.best.is_none_or(|b| offer.beats(&b)) {
                                    g.best = Some(offer);
                                }
                            }
                            None => {
                                if let Some(c) = c {
                                    g.waiting += 1;
                                    let _ = c.cast(NodeMsg::Bid { round });
                                }
                            }
                        }
                    }
                    if g.waiting > 0 {
                        return;
                    }
                    g.best
                }
            }
        };
        self.tell_parent_or_agent(
            NodeMsg::Offer {
                round,
                offer: reply,
            },
            AgentMsg::RoundResult {
                round,
                offer: reply,
            },
        );
    }

    fn offer(&mut self, round: u64, offer: Option<Offer>) {
        let Role::Goal(g) = &mut self.role else {
            return;
        };
        if round != g.round || g.waiting == 0 {
            return;
        }
        g.waiting -= 1;
        if let Some(o) = offer {
            if g.best.is_none_or(|b| o.beats(&b)) {
                g.best = Some(o);
            }
        }
        if g.waiting == 0 {
            let best = g.best;
            self.tell_parent_or_agent(
                NodeMsg::Offer { round, offer: best },
                AgentMsg::RoundResult { round, offer: best },
            );
        }
    }

    // ----- acquisition: commit the ORs above a leaf, then claim it -----

    fn start(&mut self, ctx: &AgentContext, acq: u64) {
        let index = self.index();
        let takeable = self.takeable(ctx);
        let Role::Leaf(l) = &mut self.role else {
            return;
        };
        if !takeable {
            self.tell_agent(AgentMsg::AcquireFailed { acq });
            return;
        }
        l.acq = Some(acq);
        self.tell_parent_or_agent(
            NodeMsg::Acquire { acq, child: index },
            AgentMsg::Acquired { acq },
        );
    }

    fn acquire(&mut self, ctx: &AgentContext, acq: u64, child: usize) {
        let active = self.active;
        let index = self.index();
        let Role::Goal(g) = &mut self.role else {
            return;
        };
        if !active || g.done || !g.sent.get(child).copied().unwrap_or(false) {
            self.tell_agent(AgentMsg::AcquireFailed { acq });
            return;
        }
        if g.rule.exclusive() {
            match g.committed {
                Some(c) if c == child => {}
                Some(_) => {
                    self.tell_agent(AgentMsg::AcquireFailed { acq });
                    return;
                }
                None => {
                    if g.proposal.is_some() || !g.peer_proposals.is_empty() {
                        self.tell_agent(AgentMsg::AcquireFailed { acq });
                        return;
                    }
                    let stamp = Stamp {
                        nanos: ctx.recorder.now_nanos(),
                        agent: ctx.name.clone(),
                    };
                    g.proposal = Some(Proposal {
                        stamp: stamp.clone(),
                        child,
                        acq,
                        pending: ctx.peers.iter().copied().collect(),
                        rejected: false,
                        committed_seen: None,
                    });
                    if ctx.peers.is_empty() {
                        self.settle_proposal(ctx);
                    } else {
                        self.broadcast(ctx, PeerMsg::Propose { stamp, child });
                    }
                    return;
                }
            }
        }
        self.tell_parent_or_agent(
            NodeMsg::Acquire { acq, child: index },
            AgentMsg::Acquired { acq },
        );
    }

    fn settle_proposal(&mut self, ctx: &AgentContext) {
        let index = self.index();
        let Role::Goal(g) = &mut self.role else {
            return;
        };
        let Some(p) = g.proposal.take_if(|p| p.pending.is_empty()) else {
            return;
        };
        let (won, notice) = if let Some(c) = p.committed_seen {
            g.committed = Some(c);
            (c == p.child, None)
        } else if p.rejected {
            (false, Some(PeerMsg::Withdraw(p.stamp.clone())))
        } else {
            g.committed = Some(p.child);
            (true, Some(PeerMsg::Committed(p.child)))
        };
        ctx.recorder.record(
            &ctx.name,
            &self.path,
            EventKind::Claim {
                outcome: if won { "committed" } else { "lost" }.into(),
            },
        );
        if let Some(n) = notice {
            self.broadcast(ctx, n);
        }
        self.update(ctx);
        if won {
            self.tell_parent_or_agent(
                NodeMsg::Acquire {
                    acq: p.acq,
                    child: index,
                },
                AgentMsg::Acquired { acq: p.acq },
            );
        } else {
            self.tell_agent(AgentMsg::AcquireFailed { acq: p.acq });
        }
    }

    fn claim(&mut self, ctx: &AgentContext, acq: u64) {
        let Role::Leaf(l) = &mut self.role else {
            return;
        };
        if l.acq != Some(acq) {
            return;
        }
        l.acq = None;
        let takeable = self.takeable(ctx);
        let Role::Leaf(l) = &mut self.role else {
            return;
        };
        if !takeable {
            self.tell_agent(AgentMsg::ClaimSettled { acq, won: false });
            return;
        }
        let stamp = Stamp {
            nanos: ctx.recorder.now_nanos(),
            agent: ctx.name.clone(),
        };
        l.mine = Some(stamp.clone());
        l.acq = Some(acq);
        l.pending = ctx.peers.iter().copied().collect();
        l.rejected = false;
        if ctx.peers.is_empty() {
            self.settle_claim(ctx);
        } else {
            self.broadcast(ctx, PeerMsg::Claim(stamp));
        }
    }

    fn settle_claim(&mut self, ctx: &AgentContext) {
        let Role::Leaf(l) = &mut self.role else {
            return;
        };
        if !l.pending.is_empty() || l.working {
            return;
        }
        let (Some(stamp), Some(acq)) = (l.mine.clone(), l.acq) else {
            return;
        };
        let won = !l.rejected && !l.done;
        l.acq = None;
        if won {
            l.working = true;
        } else {
            l.mine = None;
        }
        ctx.recorder.record(
            &ctx.name,
            &self.path,
            EventKind::Claim {
                outcome: if won { "won" } else { "lost" }.into(),
            },
        );
        if !won {
            self.broadcast(ctx, PeerMsg::Release(stamp));
        }
        self.tell_agent(AgentMsg::ClaimSettled { acq, won });
        self.update(ctx);
    }

    fn finished(&mut self, ctx: &AgentContext, outcome: Outcome) {
        let Role::Leaf(l) = &mut self.role else {
            return;
        };
        if !l.working {
            return;
        }
        l.working = false;
        let stamp = l.mine.take();
        let was_holding = std::mem::take(&mut l.holding_here);
        match outcome {
            Outcome::Done => {
                l.done = true;
                self.broadcast(ctx, PeerMsg::Done);
            }
            Outcome::Failed { .. } => {
                l.failures += 1;
                if was_holding {
                    self.broadcast(ctx, PeerMsg::Holding(false));
                }
                if let Some(s) = stamp {
                    self.broadcast(ctx, PeerMsg::Release(s));
                }
                // The leaf is free again: `update` tells the parent so, and then the agent must
                // decide again: its own round, started as the behaviour ended, may have reached
                // the parent before this status did and found nothing to take.
                self.update(ctx);
                self.wake();
                return;
            }
        }
        self.update(ctx);
    }

    // ----- peers -----

    fn broadcast(&self, ctx: &AgentContext, msg: PeerMsg) {
        for &peer in &ctx.peers {
            self.send(ctx, peer, msg.clone());
        }
    }

    fn send(&self, ctx: &AgentContext, to: AgentIx, msg: PeerMsg) {
        ctx.transport.send(
            to,
            PeerEnvelope {
                from: ctx.ix,
                node: self.id,
                msg,
            },
        );
    }

    fn peer(&mut self, ctx: &AgentContext, from: AgentIx, msg: PeerMsg) {
        match msg {
            PeerMsg::Claim(stamp) => {
                let verdict = self.judge_claim(ctx, from, stamp.clone());
                self.send(ctx, from, PeerMsg::ClaimReply { stamp, verdict });
            }
            PeerMsg::ClaimReply { stamp, verdict } => {
                if let Role::Leaf(l) = &mut self.role {
                    if l.mine.as_ref() == Some(&stamp) && l.pending.remove(&from) {
                        match verdict {
                            ClaimVerdict::Ack => {}
                            ClaimVerdict::Busy => l.rejected = true,
                            ClaimVerdict::Done => {
                                l.rejected = true;
                                l.done = true;
                            }
                        }
                        self.settle_claim(ctx);
                    }
                }
            }
            PeerMsg::Release(stamp) => {
                if let Role::Leaf(l) = &mut self.role {
                    if l.peer_claims.get(&from) == Some(&stamp) {
                        l.peer_claims.remove(&from);
                        self.wake();
                    }
                }
            }
            PeerMsg::Done => {
                if let Role::Leaf(l) = &mut self.role {
                    if l.working {
                        tracing::error!(node = %self.path, agent = %ctx.name, "a peer finished a leaf this agent is working on");
                    }
                    l.peer_claims.remove(&from);
                    l.peer_holding.remove(&from);
                    if !l.done {
                        l.done = true;
                        self.update(ctx);
                    }
                }
            }
            PeerMsg::Holding(on) => {
                if let Role::Leaf(l) = &mut self.role {
                    let changed = if on {
                        l.peer_holding.insert(from)
                    } else {
                        l.peer_holding.remove(&from)
                    };
                    if changed {
                        self.update(ctx);
                    }
                }
            }
            PeerMsg::Propose { stamp, child } => {
                let verdict = self.judge_proposal(from, stamp.clone(), child);
                self.send(ctx, from, PeerMsg::ProposalReply { stamp, verdict });
            }
            PeerMsg::ProposalReply { stamp, verdict } => {
                if let Role::Goal(g) = &mut self.role {
                    if let Some(p) = &mut g.proposal {
                        if p.stamp == stamp && p.pending.remove(&from) {
                            match verdict {
                                ProposalVerdict::Ack => {}
                                ProposalVerdict::Reject => p.rejected = true,
                                ProposalVerdict::Committed(c) => p.committed_seen = Some(c),
                            }
                            self.settle_proposal(ctx);
                        }
                    }
                }
            }
            PeerMsg::Withdraw(stamp) => {
                if let Role::Goal(g) = &mut self.role {
                    if g.peer_proposals
                        .get(&from)
                        .is_some_and(|(s, _)| *s == stamp)
                    {
                        g.peer_proposals.remove(&from);
                        self.wake();
                    }
                }
            }
            PeerMsg::Committed(child) => self.commit(ctx, from, child),
            PeerMsg::SyncRequest => {
                let snapshot = self.snapshot();
                self.send(ctx, from, PeerMsg::SyncReply(snapshot));
            }
            PeerMsg::SyncReply(snap) => self.reconcile(ctx, from, snap),
        }
    }

    fn judge_claim(&mut self, ctx: &AgentContext, from: AgentIx, stamp: Stamp) -> ClaimVerdict {
        // A conflicting hold of mine, earlier or under way, beats a claim for this hold.
        let hold_beaten = ctx.holds.beats(self.id, &stamp);
        let Role::Leaf(l) = &mut self.role else {
            return ClaimVerdict::Busy;
        };
        if l.done {
            ClaimVerdict::Done
        } else if l.working || l.mine.as_ref().is_some_and(|m| *m < stamp) || hold_beaten {
            ClaimVerdict::Busy
        } else {
            l.peer_claims.insert(from, stamp);
            ClaimVerdict::Ack
        }
    }

    fn judge_proposal(&mut self, from: AgentIx, stamp: Stamp, child: usize) -> ProposalVerdict {
        let Role::Goal(g) = &mut self.role else {
            return ProposalVerdict::Reject;
        };
        if let Some(c) = g.committed {
            ProposalVerdict::Committed(c)
        } else if g
            .proposal
            .as_ref()
            .is_some_and(|p| p.stamp < stamp && p.child != child)
        {
            ProposalVerdict::Reject
        } else {
            g.peer_proposals.insert(from, (stamp, child));
            ProposalVerdict::Ack
        }
    }

    fn commit(&mut self, ctx: &AgentContext, from: AgentIx, child: usize) {
        if let Role::Goal(g) = &mut self.role {
            g.peer_proposals.remove(&from);
            match g.committed {
                Some(c) if c != child => {
                    tracing::error!(node = %self.path, "peers committed this OR to branches {c} and {child}");
                }
                Some(_) => {}
                None => {
                    g.committed = Some(child);
                    self.update(ctx);
                    self.wake();
                }
            }
        }
    }

    fn snapshot(&self) -> PeerSnapshot {
        match &self.role {
            Role::Leaf(l) => PeerSnapshot {
                done: l.done,
                claim: l.mine.clone(),
                holding: l.holding_here,
                ..PeerSnapshot::default()
            },
            Role::Goal(g) => PeerSnapshot {
                done: g.done,
                proposal: g.proposal.as_ref().map(|p| (p.stamp.clone(), p.child)),
                committed: g.committed,
                ..PeerSnapshot::default()
            },
        }
    }

    fn reconcile(&mut self, ctx: &AgentContext, from: AgentIx, snap: PeerSnapshot) {
        match &mut self.role {
            Role::Leaf(l) => {
                if snap.done {
                    self.peer(ctx, from, PeerMsg::Done);
                    return;
                }
                match snap.claim {
                    Some(stamp) => self.peer(ctx, from, PeerMsg::Claim(stamp)),
                    None => {
                        if l.peer_claims.remove(&from).is_some() {
                            self.wake();
                        }
                    }
                }
                self.peer(ctx, from, PeerMsg::Holding(snap.holding));
            }
            Role::Goal(g) => {
                if let Some(c) = snap.committed {
                    self.commit(ctx, from, c);
                } else if let Some((stamp, child)) = snap.proposal {
                    self.peer(ctx, from, PeerMsg::Propose { stamp, child });
                } else if g.peer_proposals.remove(&from).is_some() {
                    self.wake();
                }
            }
        }
    }

    /// After a restart: ask the parent, the children and the peers for what may have been lost,
    /// and repeat what this node may still be waiting for.
    fn resync(&mut self, ctx: &AgentContext) {
        let index = self.index();
        if let Some((parent, _)) = &self.parent {
            let _ = parent.cast(NodeMsg::ResendActivation { child: index });
        }
        self.reported = None;
        match &self.role {
            Role::Goal(g) => {
                for c in g.children.iter().flatten() {
                    let _ = c.cast(NodeMsg::ResendStatus);
                }
                if let Some(p) = &g.proposal {
                    for &peer in &p.pending {
                        self.send(
                            ctx,
                            peer,
                            PeerMsg::Propose {
                                stamp: p.stamp.clone(),
                                child: p.child,
                            },
                        );
                    }
                }
            }
            Role::Leaf(l) => {
                if let Some(stamp) = &l.mine {
                    for &peer in &l.pending {
                        self.send(ctx, peer, PeerMsg::Claim(stamp.clone()));
                    }
                }
            }
        }
        self.broadcast(ctx, PeerMsg::SyncRequest);
        self.update(ctx);
        self.wake();
    }
}

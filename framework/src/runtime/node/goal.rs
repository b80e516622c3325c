//! Goal nodes: activation by their rule, decision rounds, and OR commitment.
//!
//! - **Activation** (top-down): whenever a child's status or the node's own activation
//!   changes, the node asks its [`GoalRule`](crate::runtime::GoalRule) which children are
//!   active and tells each child that changed.
//! - **Decision rounds** (bottom-up): asked for a bid, an active goal node asks its active
//!   children and answers with the best offer; leaf children's potentials are evaluated here, on
//!   their behalf, with no message.
//! - **Commitment** (exclusive rules, OR): before a leaf below an undecided OR starts, the OR
//!   proposes that branch to its peers in a [`Ballot`]; the earliest proposal wins. A branch
//!   that some agent claims, works on or finished also commits the OR to it (nobody claims a
//!   leaf below an OR before the team committed it), which keeps the commitment known when the
//!   agent that proposed it died before everyone heard.

use super::ballot::{accepts, Ballot, Reply, Verdict};
use super::plan::PlanKind;
use super::{Node, RoleState};
use crate::runtime::protocol::{
    AgentIx, AgentMsg, GoalMsg, LeafMsg, NodeMsg, Offer, PeerMsg, ProposalVerdict, Stamp,
};
use crate::runtime::rules::{ChildStatus, GoalView};
use crate::trace::EventKind;
use ractor::ActorRef;
use std::collections::BTreeMap;

/// This agent's proposal to commit an OR to one branch, for an acquisition.
pub(crate) struct Proposal {
    pub ballot: Ballot<usize>,
    pub child: usize,
    pub acq: u64,
}

/// A goal node's run state.
pub(crate) struct GoalState {
    /// The children's actors.
    pub children: Vec<Option<ActorRef<NodeMsg>>>,
    /// What each child last reported.
    pub status: Vec<ChildStatus>,
    /// The activation last sent to each child.
    pub sent: Vec<bool>,
    pub done: bool,
    /// The hold child was told it may end.
    pub released: bool,
    /// The branch the team committed this OR to.
    pub committed: Option<usize>,
    pub proposal: Option<Proposal>,
    /// Peers' proposals this agent acknowledged.
    pub peer_proposals: BTreeMap<AgentIx, (Stamp, usize)>,
    /// The decision round under way, the answers it waits for and the best offer so far.
    pub round: u64,
    pub waiting: usize,
    pub best: Option<Offer>,
}

impl GoalState {
    pub fn new(n: usize) -> GoalState {
        GoalState {
            children: vec![None; n],
            status: vec![ChildStatus::default(); n],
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

    pub fn status(&self) -> ChildStatus {
        ChildStatus {
            done: self.done,
            holding: !self.done && self.status.iter().any(|s| s.holding),
            available: false,
            failures: 0,
            claimed: !self.done && self.status.iter().any(|s| s.claimed),
        }
    }
}

impl Node<'_> {
    fn goal(&mut self) -> Option<&mut GoalState> {
        match &mut self.core.role {
            RoleState::Goal(g) => Some(g),
            RoleState::Leaf(_) => None,
        }
    }

    fn exclusive(&self) -> bool {
        matches!(&self.out.plan.kind, PlanKind::Goal { rule, .. } if rule.exclusive())
    }

    pub(super) fn goal_msg(&mut self, msg: GoalMsg) {
        match msg {
            GoalMsg::Status { child, status } => self.child_status(child, status),
            GoalMsg::Offer { round, offer } => self.offer(round, offer),
            GoalMsg::Acquire { acq, child } => self.acquire(acq, child),
            GoalMsg::ResendActivation { child } => {
                let out = self.out;
                let PlanKind::Goal { holds, .. } = &out.plan.kind else {
                    return;
                };
                let Some(g) = self.goal() else { return };
                if let (Some(Some(c)), Some(&on)) = (g.children.get(child), g.sent.get(child)) {
                    let _ = c.cast(NodeMsg::Activation(on));
                    // A release sent while the hold's actor was down was lost with it.
                    if g.released && holds.get(child).copied().unwrap_or(false) {
                        let _ = c.cast(NodeMsg::Leaf(LeafMsg::ReleaseHold));
                    }
                }
            }
        }
    }

    fn child_status(&mut self, child: usize, status: ChildStatus) {
        let exclusive = self.exclusive();
        let path = &self.out.plan.path;
        let RoleState::Goal(g) = &mut self.core.role else {
            return;
        };
        let Some(s) = g.status.get_mut(child) else {
            return;
        };
        if *s == status {
            return;
        }
        // A child that became available may be what a decision round just missed (its status
        // was lost with a restarted mailbox and arrives after the round): decide again.
        let rose = status.available && !s.available;
        *s = status;
        if exclusive && (status.done || status.claimed) {
            match g.committed {
                Some(c) if c != child => {
                    tracing::error!(node = %path, "OR branch {child} taken while committed to {c}");
                }
                Some(_) => {}
                // A branch taken means the team went that way.
                None => g.committed = Some(child),
            }
        }
        self.update();
        if rose {
            self.out.wake();
        }
    }

    /// Re-derives which children are active and whether the node is done, and tells the
    /// children whose activation changed (and the hold child when it may end).
    pub(super) fn goal_update(&mut self) {
        let active = self.core.active;
        let PlanKind::Goal { rule, holds, .. } = &self.out.plan.kind else {
            return;
        };
        let RoleState::Goal(g) = &mut self.core.role else {
            return;
        };
        let view = GoalView {
            children: &g.status,
            committed: g.committed,
            holds,
        };
        g.done = rule.done(&view);
        let mut want = vec![false; g.status.len()];
        if active && !g.done {
            rule.activate(&view, &mut want);
        }
        let release = !g.released && rule.release_holds(&view);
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
            for (i, &hold) in holds.iter().enumerate() {
                if hold {
                    if let Some(c) = &g.children[i] {
                        let _ = c.cast(NodeMsg::Leaf(LeafMsg::ReleaseHold));
                    }
                }
            }
        }
    }

    // ----- decision rounds (activation potential, bottom-up) -----

    pub(super) fn goal_bid(&mut self, round: u64) {
        let out = self.out;
        let active = self.core.active;
        let PlanKind::Goal {
            rule,
            holds,
            leaves,
        } = &out.plan.kind
        else {
            return;
        };
        let RoleState::Goal(g) = &mut self.core.role else {
            return;
        };
        let deciding = rule.exclusive()
            && g.committed.is_none()
            && (g.proposal.is_some() || !g.peer_proposals.is_empty());
        let reply = if !active || g.done || deciding {
            None
        } else {
            g.round = round;
            g.best = None;
            g.waiting = 0;
            for (i, c) in g.children.iter().enumerate() {
                // A hold that has started offers nothing more: from then on a WHILE's
                // potential is its action's (algorithm 6).
                let held = holds[i] && g.status[i].holding;
                if !g.sent[i] || g.status[i].done || held {
                    continue;
                }
                match &leaves[i] {
                    // A leaf child's potential is its behaviour's fitness for this agent now,
                    // evaluated here on the leaf's behalf (no message) once the leaf has
                    // reported itself available.
                    Some(leaf) => {
                        let s = g.status[i];
                        if !s.available || out.ctx.holds.blocked(leaf.id) {
                            continue;
                        }
                        out.ctx.recorder.count_evaluation();
                        let potential = leaf.behaviour.potential(&leaf.leaf, out.ctx.body.as_ref())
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
        };
        out.up(
            &self.core.parent,
            NodeMsg::Goal(GoalMsg::Offer {
                round,
                offer: reply,
            }),
            AgentMsg::RoundResult {
                round,
                offer: reply,
            },
        );
    }

    fn offer(&mut self, round: u64, offer: Option<Offer>) {
        let out = self.out;
        let RoleState::Goal(g) = &mut self.core.role else {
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
            out.up(
                &self.core.parent,
                NodeMsg::Goal(GoalMsg::Offer { round, offer: best }),
                AgentMsg::RoundResult { round, offer: best },
            );
        }
    }

    // ----- acquisition: commit the ORs above a leaf -----

    fn acquire(&mut self, acq: u64, child: usize) {
        let out = self.out;
        let active = self.core.active;
        let exclusive = self.exclusive();
        let RoleState::Goal(g) = &mut self.core.role else {
            return;
        };
        if !active || g.done || !g.sent.get(child).copied().unwrap_or(false) {
            out.tell_agent(AgentMsg::AcquireFailed { acq });
            return;
        }
        if exclusive {
            match g.committed {
                Some(c) if c == child => {}
                Some(_) => {
                    out.tell_agent(AgentMsg::AcquireFailed { acq });
                    return;
                }
                None => {
                    if g.proposal.is_some() || !g.peer_proposals.is_empty() {
                        out.tell_agent(AgentMsg::AcquireFailed { acq });
                        return;
                    }
                    let stamp = out.stamp();
                    let ballot = Ballot::open(stamp.clone(), out.ctx.gateway.live_peers());
                    for peer in ballot.asked() {
                        out.send(
                            peer,
                            PeerMsg::Propose {
                                stamp: stamp.clone(),
                                child,
                            },
                        );
                    }
                    g.proposal = Some(Proposal { ballot, child, acq });
                    self.settle_proposal();
                    return;
                }
            }
        }
        out.up(
            &self.core.parent,
            NodeMsg::Goal(GoalMsg::Acquire {
                acq,
                child: out.index(),
            }),
            AgentMsg::Acquired { acq },
        );
    }

    /// Ends this agent's proposal once every living peer answered.
    pub(super) fn settle_proposal(&mut self) {
        let out = self.out;
        let RoleState::Goal(g) = &mut self.core.role else {
            return;
        };
        let Some(verdict) = g.proposal.as_ref().and_then(|p| p.ballot.verdict()) else {
            return;
        };
        let Some(p) = g.proposal.take() else { return };
        let stamp = p.ballot.stamp().clone();
        // A commitment this agent learned meanwhile (a branch taken) decides too.
        let decided = match verdict {
            Verdict::Decided(c) => Some(c),
            _ => g.committed,
        };
        let (won, notice) = match decided {
            Some(c) => {
                g.committed = Some(c);
                (
                    c == p.child,
                    (c != p.child).then(|| PeerMsg::Withdraw(stamp.clone())),
                )
            }
            None if verdict == Verdict::Lost => (false, Some(PeerMsg::Withdraw(stamp))),
            None => {
                g.committed = Some(p.child);
                (true, Some(PeerMsg::Committed(p.child)))
            }
        };
        out.record(EventKind::Claim {
            outcome: if won { "committed" } else { "lost" }.into(),
        });
        if let Some(n) = notice {
            out.broadcast(n);
        }
        self.update();
        if won {
            out.up(
                &self.core.parent,
                NodeMsg::Goal(GoalMsg::Acquire {
                    acq: p.acq,
                    child: out.index(),
                }),
                AgentMsg::Acquired { acq: p.acq },
            );
        } else {
            out.tell_agent(AgentMsg::AcquireFailed { acq: p.acq });
        }
    }

    pub(super) fn goal_peer(&mut self, from: AgentIx, msg: PeerMsg) {
        let out = self.out;
        match msg {
            PeerMsg::Propose { stamp, child } => {
                let verdict = self.judge_proposal(from, stamp.clone(), child);
                out.send(from, PeerMsg::ProposalReply { stamp, verdict });
            }
            PeerMsg::ProposalReply { stamp, verdict } => {
                let Some(g) = self.goal() else { return };
                if let Some(p) = &mut g.proposal {
                    let reply = match verdict {
                        ProposalVerdict::Ack => Reply::Ack,
                        ProposalVerdict::Reject => Reply::Refuse,
                        ProposalVerdict::Committed(c) => Reply::Decided(c),
                    };
                    if p.ballot.reply(from, &stamp, reply) {
                        self.settle_proposal();
                    }
                }
            }
            PeerMsg::Withdraw(stamp) => {
                let Some(g) = self.goal() else { return };
                if g.peer_proposals
                    .get(&from)
                    .is_some_and(|(s, _)| *s == stamp)
                {
                    g.peer_proposals.remove(&from);
                    out.wake();
                }
            }
            PeerMsg::Committed(child) => self.commit(from, child),
            PeerMsg::SyncRequest => {
                let snapshot = self.snapshot();
                out.send(from, PeerMsg::SyncReply(snapshot));
            }
            PeerMsg::SyncReply(snap) => self.reconcile(from, snap),
            // Leaf messages: not for a goal.
            PeerMsg::Claim(_)
            | PeerMsg::ClaimReply { .. }
            | PeerMsg::Release(_)
            | PeerMsg::Done
            | PeerMsg::Holding(_) => {}
        }
    }

    fn judge_proposal(&mut self, from: AgentIx, stamp: Stamp, child: usize) -> ProposalVerdict {
        let Some(g) = self.goal() else {
            return ProposalVerdict::Reject;
        };
        if let Some(c) = g.committed {
            return ProposalVerdict::Committed(c);
        }
        // Only a competing proposal (for another branch) can refuse.
        let own = g
            .proposal
            .as_ref()
            .filter(|p| p.child != child)
            .map(|p| p.ballot.stamp());
        if accepts(false, own, &stamp) {
            g.peer_proposals.insert(from, (stamp, child));
            ProposalVerdict::Ack
        } else {
            ProposalVerdict::Reject
        }
    }

    pub(super) fn commit(&mut self, from: AgentIx, child: usize) {
        let out = self.out;
        let Some(g) = self.goal() else { return };
        g.peer_proposals.remove(&from);
        match g.committed {
            Some(c) if c != child => {
                tracing::error!(node = %out.plan.path, "peers committed this OR to branches {c} and {child}");
            }
            Some(_) => {}
            None => {
                g.committed = Some(child);
                self.update();
                out.wake();
            }
        }
    }
}

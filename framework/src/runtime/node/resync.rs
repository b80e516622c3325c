//! Keeping a node's knowledge of its peers whole: after its actor restarted (messages in the
//! failed mailbox were lost), when a peer dies, and when a peer joins.
//!
//! - **Restart** ([`Node::resync`]): ask the parent for the activation again, the children for
//!   their status, every living peer for a snapshot of its own copy ([`PeerSnapshot`]), and
//!   repeat the ballot this node may still be waiting on. Every message involved is idempotent,
//!   so asking twice is harmless.
//! - **A peer died** ([`Node::peer_gone`]): its claims, holds and proposals are forgotten and
//!   no ballot waits for it. If it was on this leaf and the world shows the leaf carried out
//!   ([`Behaviour::achieved`](crate::runtime::Behaviour::achieved)), the leaf is done: it
//!   finished, and died before its teammates all heard. So is a hold it was on whose WHILE's
//!   action is done: it held to the end.
//! - **A peer joined** ([`Node::peer_joined`]): every ballot still open asks it too.

use super::leaf::Claim;
use super::plan::PlanKind;
use super::{Node, RoleState};
use crate::runtime::protocol::{AgentIx, GoalMsg, LeafMsg, NodeMsg, PeerMsg, PeerSnapshot};
use std::collections::BTreeSet;

impl Node<'_> {
    /// This node's peer-facing state, for a peer that asks.
    pub(super) fn snapshot(&self) -> PeerSnapshot {
        match &self.core.role {
            RoleState::Leaf(l) => PeerSnapshot {
                done: l.done,
                claim: l.claim.own_stamp().cloned(),
                holding: matches!(l.claim, Claim::Holding { .. }),
                ..PeerSnapshot::default()
            },
            RoleState::Goal(g) => PeerSnapshot {
                done: g.done,
                proposal: g
                    .proposal
                    .as_ref()
                    .map(|p| (p.ballot.stamp().clone(), p.child)),
                committed: g.committed,
                ..PeerSnapshot::default()
            },
        }
    }

    /// Takes in a peer's snapshot as if its messages had all arrived.
    pub(super) fn reconcile(&mut self, from: AgentIx, snap: PeerSnapshot) {
        self.core.unsynced.remove(&from);
        self.apply_snapshot(from, snap);
        // The last answer in after a peer died unheard: the world tells the rest.
        if self.core.ask_world && self.core.unsynced.is_empty() {
            self.core.ask_world = false;
            if self.done_in_world() {
                tracing::info!(node = %self.out.plan.path, agent = %self.out.ctx.name, "a dead peer's leaf is done in the world");
                self.peer_done(from);
            }
        }
    }

    fn apply_snapshot(&mut self, from: AgentIx, snap: PeerSnapshot) {
        let out = self.out;
        match &mut self.core.role {
            RoleState::Leaf(l) => {
                if snap.done {
                    self.peer_done(from);
                    return;
                }
                match snap.claim {
                    Some(stamp) => self.leaf_peer(from, PeerMsg::Claim(stamp)),
                    None => {
                        if l.peer_claims.remove(&from).is_some() {
                            out.wake();
                        }
                    }
                }
                self.leaf_peer(from, PeerMsg::Holding(snap.holding));
            }
            RoleState::Goal(g) => {
                if let Some(c) = snap.committed {
                    self.commit(from, c);
                } else if let Some((stamp, child)) = snap.proposal {
                    self.goal_peer(from, PeerMsg::Propose { stamp, child });
                } else if g.peer_proposals.remove(&from).is_some() {
                    out.wake();
                }
            }
        }
    }

    /// After a restart: asks the parent, the children and the peers for what may have been
    /// lost, and repeats what this node may still be waiting for.
    pub(super) fn resync(&mut self) {
        let out = self.out;
        if let Some(parent) = &self.core.parent {
            let _ = parent.cast(NodeMsg::Goal(GoalMsg::ResendActivation {
                child: out.index(),
            }));
        }
        self.core.reported = None;
        match &self.core.role {
            RoleState::Goal(g) => {
                // A child that asked for its activation while this actor was down asked in
                // vain: say it again to every child (a child ignores an activation it has).
                let holds = match &out.plan.kind {
                    PlanKind::Goal { holds, .. } => holds.as_slice(),
                    PlanKind::Leaf { .. } => &[],
                };
                for (i, c) in g.children.iter().enumerate() {
                    let Some(c) = c else { continue };
                    let _ = c.cast(NodeMsg::ResendStatus);
                    let _ = c.cast(NodeMsg::Activation(g.sent[i]));
                    if g.released && holds.get(i).copied().unwrap_or(false) {
                        let _ = c.cast(NodeMsg::Leaf(LeafMsg::ReleaseHold));
                    }
                }
                if let Some(p) = &g.proposal {
                    for peer in p.ballot.pending() {
                        out.send(
                            peer,
                            PeerMsg::Propose {
                                stamp: p.ballot.stamp().clone(),
                                child: p.child,
                            },
                        );
                    }
                }
            }
            RoleState::Leaf(l) => {
                if let Claim::Claiming { ballot, .. } = &l.claim {
                    for peer in ballot.pending() {
                        out.send(peer, PeerMsg::Claim(ballot.stamp().clone()));
                    }
                }
            }
        }
        self.core.unsynced = out.ctx.gateway.live_peers().into_iter().collect();
        out.broadcast(PeerMsg::SyncRequest);
        // A peer's death told while this actor was down was lost with its mailbox.
        let live: BTreeSet<AgentIx> = out.ctx.gateway.live_peers().into_iter().collect();
        for gone in self.known_peers().difference(&live) {
            self.peer_gone(*gone);
        }
        self.update();
        out.wake();
    }

    /// Every peer this node has any record of.
    fn known_peers(&self) -> BTreeSet<AgentIx> {
        let mut out = BTreeSet::new();
        match &self.core.role {
            RoleState::Leaf(l) => {
                out.extend(l.peer_claims.keys().copied());
                out.extend(l.peer_holding.iter().copied());
                if let Claim::Claiming { ballot, .. } = &l.claim {
                    out.extend(ballot.pending());
                }
            }
            RoleState::Goal(g) => {
                out.extend(g.peer_proposals.keys().copied());
                if let Some(p) = &g.proposal {
                    out.extend(p.ballot.pending());
                }
            }
        }
        out
    }

    /// A peer died: forget it everywhere, and settle what waited for it.
    pub(super) fn peer_gone(&mut self, agent: AgentIx) {
        let out = self.out;
        // It died before it answered this node's request for a snapshot: whatever it had
        // done here is known only to the world, which is asked once every other peer has
        // answered (one of them may be at work on it).
        if self.core.unsynced.remove(&agent) {
            self.core.ask_world = true;
        }
        let ask_world = self.core.ask_world && self.core.unsynced.is_empty();
        if ask_world {
            self.core.ask_world = false;
        }
        match &mut self.core.role {
            RoleState::Leaf(l) => {
                let was_on_it = l.peer_claims.remove(&agent).is_some();
                let was_holding = l.peer_holding.remove(&agent);
                let forgot_vote = match &mut l.claim {
                    Claim::Claiming { ballot, .. } => ballot.forget(agent),
                    _ => false,
                };
                // Only when the dead peer was (or may have been) the one on it: it claimed it,
                // or died before it answered this node's snapshot request, or before it
                // answered this agent's own claim (its "done" may be what was lost) while
                // every other peer let the claim through. Nobody else may claim it (a live
                // teammate placing it now also leaves it where it belongs), and this agent
                // must not be on it already.
                let may_have_done = match &l.claim {
                    Claim::Free | Claim::Acquiring { .. } => was_on_it || ask_world,
                    Claim::Claiming { ballot, .. } => {
                        forgot_vote && ballot.pending().next().is_none()
                    }
                    Claim::Working { .. } | Claim::Holding { .. } => false,
                };
                // A hold whose WHILE's action is done here has served its purpose: the dead
                // peer held it to the end (it died releasing it, or before its teammates heard
                // it had), and holding it again would do it twice.
                let served = l.release_requested && (was_on_it || was_holding);
                if may_have_done
                    && !l.done
                    && l.peer_claims.is_empty()
                    && (served || out.plan.shows_done(out.ctx.body.as_ref()))
                {
                    tracing::info!(node = %out.plan.path, agent = %out.ctx.name, "a dead peer's leaf is done in the world");
                    if matches!(l.claim, Claim::Claiming { .. }) {
                        // The claim settles as lost below: the leaf is done.
                        l.done = true;
                    } else {
                        self.peer_done(agent);
                    }
                }
                if forgot_vote {
                    self.settle_claim();
                }
                if was_on_it || was_holding {
                    self.update();
                    out.wake();
                }
            }
            RoleState::Goal(g) => {
                let had_proposal = g.peer_proposals.remove(&agent).is_some();
                let forgot_vote = g.proposal.as_mut().is_some_and(|p| p.ballot.forget(agent));
                if forgot_vote {
                    self.settle_proposal();
                }
                if had_proposal {
                    out.wake();
                }
            }
        }
    }

    /// Whether this leaf is not done here, nobody else is known to be on it, and the world
    /// shows it carried out.
    fn done_in_world(&self) -> bool {
        let RoleState::Leaf(l) = &self.core.role else {
            return false;
        };
        !l.done
            && l.peer_claims.is_empty()
            && l.claim.own_stamp().is_none()
            && self.out.plan.shows_done(self.out.ctx.body.as_ref())
    }

    /// A peer joined: every ballot still open asks it too.
    pub(super) fn peer_joined(&mut self, agent: AgentIx) {
        let out = self.out;
        match &mut self.core.role {
            RoleState::Leaf(l) => {
                if let Claim::Claiming { ballot, .. } = &mut l.claim {
                    if ballot.include(agent) {
                        out.send(agent, PeerMsg::Claim(ballot.stamp().clone()));
                    }
                }
            }
            RoleState::Goal(g) => {
                if let Some(p) = &mut g.proposal {
                    if p.ballot.include(agent) {
                        out.send(
                            agent,
                            PeerMsg::Propose {
                                stamp: p.ballot.stamp().clone(),
                                child: p.child,
                            },
                        );
                    }
                }
            }
        }
    }
}

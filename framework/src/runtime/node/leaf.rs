//! Leaves: how one agent's copy of a behaviour leaf is acquired, claimed from the peers,
//! carried out and finished.
//!
//! A leaf's claim lives one life at a time ([`Claim`]):
//!
//! ```text
//!  Free --Start--> Acquiring --Claim--> Claiming --won--> Working --HoldStarted--> Holding
//!   ^                 | Abandon            | lost          | Finished               | Finished
//!   +-----------------+--------------------+---------------+------------------------+
//! ```
//!
//! The claim is a [`Ballot`] with the peers: a peer answers `Busy` if it is working on the leaf
//! or holds an earlier claim, `Done` if the leaf is done, and otherwise `Ack`, recording the
//! claim (it will not claim the leaf itself while that claim stands). The claim wins when every
//! living peer acknowledged it; a lost claim is released to every peer.

use super::ballot::{accepts, Ballot, Reply, Verdict};
use super::plan::PlanKind;
use super::{Node, RoleState, MAX_ATTEMPTS};
use crate::runtime::behaviour::Outcome;
use crate::runtime::holds::HoldEntry;
use crate::runtime::protocol::{
    AgentIx, AgentMsg, ClaimVerdict, GoalMsg, LeafMsg, NodeMsg, Offer, PeerMsg, Stamp,
};
use crate::runtime::rules::ChildStatus;
use crate::trace::EventKind;
use std::collections::{BTreeMap, BTreeSet};

/// Where this agent's claim on a leaf stands.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Claim {
    /// Nobody here is on it.
    Free,
    /// The agent chose it; its ancestors (ORs) are being acquired.
    Acquiring { acq: u64 },
    /// Claimed from the peers; their answers awaited.
    Claiming { acq: u64, ballot: Ballot<()> },
    /// Won: the behaviour is being carried out.
    Working { stamp: Stamp },
    /// Won, and the behaviour (HOLD) holds its object for the team.
    Holding { stamp: Stamp },
}

impl Claim {
    /// This agent's own claim's stamp, pending or being carried out.
    pub fn own_stamp(&self) -> Option<&Stamp> {
        match self {
            Claim::Claiming { ballot, .. } => Some(ballot.stamp()),
            Claim::Working { stamp } | Claim::Holding { stamp } => Some(stamp),
            Claim::Free | Claim::Acquiring { .. } => None,
        }
    }

    /// Where the claim stands, in a few words (for a stall's diagnosis).
    pub fn describe(&self) -> &'static str {
        match self {
            Claim::Free => "free",
            Claim::Acquiring { .. } => "acquiring its OR ancestors",
            Claim::Claiming { .. } => "awaiting its peers' answers",
            Claim::Working { .. } => "at work",
            Claim::Holding { .. } => "holding",
        }
    }

    /// Whether this agent is physically on it.
    pub fn at_work(&self) -> bool {
        matches!(self, Claim::Working { .. } | Claim::Holding { .. })
    }
}

/// A leaf's run state.
pub(crate) struct LeafState {
    pub claim: Claim,
    pub done: bool,
    /// This agent's failed attempts.
    pub failures: u32,
    /// This agent's attempts a dialogue sent back (`robot_retry`): they lower its potential
    /// like failures, so the leaf is taken again later, but never make it give the leaf up.
    pub retries: u32,
    /// Peers' claims this agent acknowledged (pending or being carried out).
    pub peer_claims: BTreeMap<AgentIx, Stamp>,
    /// Peers holding this leaf's object for the team.
    pub peer_holding: BTreeSet<AgentIx>,
    /// The hold may end as soon as it holds.
    pub release_requested: bool,
    /// An observed agent's won claim whose person has not got the object in hand yet: shown
    /// `active`, not `working`.
    pub reaching: bool,
    /// A peer's claim that collided with this agent's work on the leaf, awaiting the
    /// collision's settlement (its answer is held back until then).
    pub contest: Option<(AgentIx, Stamp)>,
}

impl LeafState {
    /// Ends this agent's claim if it is at work on the leaf (working, or holding for a WHILE):
    /// the claim is free again; its stamp, and whether it was a hold. `None`, the claim left
    /// as it was, otherwise.
    fn end_claim(&mut self) -> Option<(Stamp, bool)> {
        let ended = match std::mem::replace(&mut self.claim, Claim::Free) {
            Claim::Working { stamp } => (stamp, false),
            Claim::Holding { stamp } => (stamp, true),
            other => {
                self.claim = other;
                return None;
            }
        };
        Some(ended)
    }

    pub fn new(release_at_once: bool) -> LeafState {
        LeafState {
            claim: Claim::Free,
            done: false,
            failures: 0,
            retries: 0,
            peer_claims: BTreeMap::new(),
            peer_holding: BTreeSet::new(),
            release_requested: release_at_once,
            reaching: false,
            contest: None,
        }
    }

    /// Free for this agent to take: activated, not done, nobody on it, not given up on.
    pub fn free(&self, active: bool) -> bool {
        active
            && !self.done
            && self.claim == Claim::Free
            && self.peer_claims.is_empty()
            && self.failures < MAX_ATTEMPTS
    }

    pub fn status(&self, active: bool) -> ChildStatus {
        ChildStatus {
            done: self.done,
            holding: !self.done
                && (matches!(self.claim, Claim::Holding { .. }) || !self.peer_holding.is_empty()),
            available: self.free(active),
            failures: self.failures + self.retries,
            claimed: !self.done
                && (self.claim.own_stamp().is_some()
                    || !self.peer_claims.is_empty()
                    || !self.peer_holding.is_empty()),
        }
    }
}

impl Node<'_> {
    fn leaf(&mut self) -> Option<&mut LeafState> {
        match &mut self.core.role {
            RoleState::Leaf(l) => Some(l),
            RoleState::Goal(_) => None,
        }
    }

    /// Whether this agent may take this leaf now: it is free, and if it is a hold, no
    /// conflicting hold is under way.
    fn takeable(&self) -> bool {
        if self.out.ctx.human.is_some() {
            return self.sightable();
        }
        match &self.core.role {
            RoleState::Leaf(l) => {
                l.free(self.core.active) && !self.out.ctx.holds.blocked(self.out.plan.id)
            }
            RoleState::Goal(_) => false,
        }
    }

    pub(super) fn leaf_msg(&mut self, msg: LeafMsg) {
        match msg {
            LeafMsg::Start { acq } => self.start(acq),
            LeafMsg::Claim { acq } => self.claim(acq),
            LeafMsg::Abandon { acq } => {
                if let Some(l) = self.leaf() {
                    if l.claim == (Claim::Acquiring { acq }) {
                        l.claim = Claim::Free;
                    }
                }
            }
            LeafMsg::NoAcquisition => {
                let out = self.out;
                if let Some(l) = self.leaf() {
                    if matches!(l.claim, Claim::Acquiring { .. }) {
                        l.claim = Claim::Free;
                        self.update();
                        out.wake();
                    }
                }
            }
            LeafMsg::Settled { acq } => self.report_settled(acq),
            LeafMsg::Finished(outcome) => self.finished(outcome),
            LeafMsg::HoldStarted => self.hold_started(),
            LeafMsg::Retry => self.retry(),
            LeafMsg::ReleaseHold => {
                let out = self.out;
                if let Some(l) = self.leaf() {
                    l.release_requested = true;
                    if matches!(l.claim, Claim::Holding { .. }) {
                        out.tell_agent(AgentMsg::ReleaseHold { leaf: out.plan.id });
                    }
                }
            }
            LeafMsg::Handled => {
                if let Some(l) = self.leaf() {
                    if l.claim.at_work() && l.reaching {
                        l.reaching = false;
                        self.update();
                    }
                }
            }
            LeafMsg::Withdraw => self.withdraw(),
            LeafMsg::Contest { keep } => self.settle_contest(keep),
        }
    }

    /// For an observed agent, whether the person may be taken to go for this leaf: it is
    /// active, not done, and this agent is not already on it. A peer's claim does not stop a
    /// person (they do not see it): their claim then collides with it.
    fn sightable(&self) -> bool {
        match &self.core.role {
            RoleState::Leaf(l) => self.core.active && !l.done && l.claim == Claim::Free,
            RoleState::Goal(_) => false,
        }
    }

    /// Writes what this leaf shows into an observed agent's board.
    pub(super) fn post_view(&self) {
        let (RoleState::Leaf(l), Some(human)) = (&self.core.role, &self.out.ctx.human) else {
            return;
        };
        human.board.set(
            self.out.plan.id,
            crate::runtime::human::LeafView {
                active: self.core.active,
                done: l.done,
                mine: l.claim != Claim::Free,
                peer_claimed: !l.peer_claims.is_empty() || !l.peer_holding.is_empty(),
            },
        );
    }

    /// The agent's claim ends without the leaf done and without a failure: released to every
    /// peer, the leaf free again (a person left it; a robot stopped after a collision).
    fn withdraw(&mut self) {
        let out = self.out;
        let Some(l) = self.leaf() else { return };
        let Some((stamp, was_holding)) = l.end_claim() else {
            return;
        };
        l.reaching = false;
        if was_holding {
            out.broadcast(PeerMsg::Holding(false));
        }
        out.broadcast(PeerMsg::Release(stamp));
        self.update();
        out.wake();
    }

    /// The collision on this leaf is settled: refuse the colliding claim (`keep`), or withdraw
    /// and grant it.
    fn settle_contest(&mut self, keep: bool) {
        let out = self.out;
        let Some(l) = self.leaf() else { return };
        let Some((from, stamp)) = l.contest.take() else {
            return;
        };
        if keep && l.claim.at_work() {
            out.send(
                from,
                PeerMsg::ClaimReply {
                    stamp,
                    verdict: ClaimVerdict::Busy,
                },
            );
            return;
        }
        self.withdraw();
        let verdict = self.judge_claim(from, stamp.clone());
        out.send(from, PeerMsg::ClaimReply { stamp, verdict });
    }

    /// A peer's claim reached this leaf while this agent works on it: with a collision judge,
    /// the agent settles the collision (the answer waits); true when it was taken up so.
    fn collide(&mut self, from: AgentIx, stamp: &Stamp) -> bool {
        let out = self.out;
        if out.ctx.judge.is_none() {
            return false;
        }
        let Some(l) = self.leaf() else { return false };
        if l.done || !matches!(l.claim, Claim::Working { .. }) {
            return false;
        }
        match &l.contest {
            Some((f, s)) if *f == from && s == stamp => true, // asked again: still settling
            Some(_) => false,
            None => {
                l.contest = Some((from, stamp.clone()));
                out.tell_agent(AgentMsg::Collision {
                    leaf: out.plan.id,
                    with: stamp.agent.clone(),
                });
                true
            }
        }
    }

    /// A decision round that reached a leaf (a one-leaf tree: the root is the leaf).
    pub(super) fn leaf_bid(&mut self, round: u64) {
        let out = self.out;
        let offer = match (&self.core.role, &out.plan.kind) {
            (
                RoleState::Leaf(l),
                PlanKind::Leaf {
                    leaf, behaviour, ..
                },
            ) if self.takeable() => {
                let p = behaviour.potential(leaf, out.ctx.body.as_ref())
                    / f64::from(1 + l.failures + l.retries);
                (p > 0.0).then_some(Offer {
                    potential: p,
                    leaf: out.plan.id,
                })
            }
            _ => None,
        };
        out.up(
            &self.core.parent,
            NodeMsg::Goal(GoalMsg::Offer { round, offer }),
            AgentMsg::RoundResult { round, offer },
        );
    }

    fn start(&mut self, acq: u64) {
        let out = self.out;
        if !self.takeable() {
            // The parent may have listed this leaf on a guess (activated with a default
            // status, none heard since: a peer's claim acknowledged before the activation
            // leaves the status as it was). Telling it again ends the guess, or the agent
            // would choose this leaf again and again.
            self.core.reported = None;
            out.tell_agent(AgentMsg::AcquireFailed { acq });
            return;
        }
        if let Some(l) = self.leaf() {
            l.claim = Claim::Acquiring { acq };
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

    fn claim(&mut self, acq: u64) {
        let out = self.out;
        let Some(l) = self.leaf() else { return };
        if l.claim != (Claim::Acquiring { acq }) {
            return;
        }
        l.claim = Claim::Free;
        if !self.takeable() {
            out.tell_agent(AgentMsg::ClaimSettled { acq, won: false });
            return;
        }
        let stamp = out.stamp();
        let ballot = Ballot::open(stamp.clone(), out.ctx.gateway.live_peers());
        let asked: Vec<AgentIx> = ballot.asked().collect();
        if let Some(l) = self.leaf() {
            l.claim = Claim::Claiming { acq, ballot };
        }
        for peer in asked {
            out.send(peer, PeerMsg::Claim(stamp.clone()));
        }
        self.settle_claim();
    }

    /// Ends the claim once every living peer answered.
    pub(super) fn settle_claim(&mut self) {
        let out = self.out;
        let active = self.core.active;
        let Some(l) = self.leaf() else { return };
        let Claim::Claiming { acq, ballot } = &l.claim else {
            return;
        };
        let Some(verdict) = ballot.verdict() else {
            return;
        };
        let (acq, stamp) = (*acq, ballot.stamp().clone());
        if verdict == Verdict::Decided(()) {
            l.done = true;
        }
        // A leaf deactivated meanwhile (its WHILE's holder died) is not started.
        let won = verdict == Verdict::Won && !l.done && active;
        l.reaching = won && out.ctx.human.is_some();
        l.claim = if won {
            Claim::Working {
                stamp: stamp.clone(),
            }
        } else {
            Claim::Free
        };
        out.record(EventKind::Claim {
            outcome: if won { "won" } else { "lost" }.into(),
        });
        if !won {
            out.broadcast(PeerMsg::Release(stamp));
        }
        out.tell_agent(AgentMsg::ClaimSettled { acq, won });
        self.update();
    }

    /// The agent restarted while the claim for `acq` was open: its answer may have been lost.
    fn report_settled(&mut self, acq: u64) {
        let out = self.out;
        let Some(l) = self.leaf() else { return };
        match &l.claim {
            Claim::Claiming { acq: a, .. } if *a == acq => {} // still open: it will report
            Claim::Working { .. } | Claim::Holding { .. } => {
                out.tell_agent(AgentMsg::ClaimSettled { acq, won: true });
            }
            other => {
                // The order to claim was lost with the mailbox: the acquisition is over.
                if *other == (Claim::Acquiring { acq }) {
                    l.claim = Claim::Free;
                }
                out.tell_agent(AgentMsg::ClaimSettled { acq, won: false });
                self.update();
            }
        }
    }

    /// The agent's behaviour on this leaf ended. The agent decides its next leaf only when
    /// woken from here, after this leaf's new state is recorded and reported: otherwise, with no
    /// live peer to wait for, its next claim could be won (and its `working` recorded) before
    /// this leaf's `done`, and the arm would seem to be at work on two leaves at once.
    fn finished(&mut self, outcome: Outcome) {
        self.take_end(outcome);
        self.out.wake();
    }

    fn take_end(&mut self, outcome: Outcome) {
        let out = self.out;
        let Some(l) = self.leaf() else { return };
        let Some((stamp, was_holding)) = l.end_claim() else {
            return;
        };
        l.reaching = false;
        // A collision still being settled: the work ended first, so its answer is the end's.
        let contest = l.contest.take();
        match outcome {
            Outcome::Done => {
                l.done = true;
                // Recorded here before the peers hear it: over processes each stamps its own
                // record, and a peer's `done` must not come before the doer's.
                self.update();
                out.broadcast(PeerMsg::Done);
                if let Some((from, stamp)) = contest {
                    out.send(
                        from,
                        PeerMsg::ClaimReply {
                            stamp,
                            verdict: ClaimVerdict::Done,
                        },
                    );
                }
            }
            Outcome::Failed(_) => {
                l.failures += 1;
                if was_holding {
                    out.broadcast(PeerMsg::Holding(false));
                }
                out.broadcast(PeerMsg::Release(stamp));
                if let Some((from, stamp)) = contest {
                    let verdict = self.judge_claim(from, stamp.clone());
                    out.send(from, PeerMsg::ClaimReply { stamp, verdict });
                }
                // The leaf is free again: `update` tells the parent so before `finished` wakes
                // the agent to decide again.
                self.update();
            }
        }
    }

    /// A dialogue settled the issue of the attempt under way with `robot_retry`: the leaf goes
    /// back to its state before activation, on every agent: this agent's claim ends (no
    /// failure counted) and its peers hear the claim released, so any capable agent may take
    /// it again. The agent decides again when woken from here, as after [`Self::finished`].
    fn retry(&mut self) {
        let out = self.out;
        if let Some(l) = self.leaf() {
            match std::mem::replace(&mut l.claim, Claim::Free) {
                Claim::Working { stamp } => {
                    l.retries += 1;
                    out.broadcast(PeerMsg::Release(stamp));
                    self.update();
                }
                other => l.claim = other,
            }
        }
        out.wake();
    }

    fn hold_started(&mut self) {
        let out = self.out;
        let Some(l) = self.leaf() else { return };
        let Claim::Working { stamp } = &l.claim else {
            return;
        };
        l.claim = Claim::Holding {
            stamp: stamp.clone(),
        };
        let release_now = l.release_requested;
        out.broadcast(PeerMsg::Holding(true));
        self.update();
        if release_now {
            out.tell_agent(AgentMsg::ReleaseHold { leaf: out.plan.id });
        }
    }

    pub(super) fn leaf_peer(&mut self, from: AgentIx, msg: PeerMsg) {
        let out = self.out;
        match msg {
            PeerMsg::Claim(stamp) => {
                if self.collide(from, &stamp) {
                    return;
                }
                let verdict = self.judge_claim(from, stamp.clone());
                out.send(from, PeerMsg::ClaimReply { stamp, verdict });
            }
            PeerMsg::ClaimReply { stamp, verdict } => {
                let Some(l) = self.leaf() else { return };
                if let Claim::Claiming { ballot, .. } = &mut l.claim {
                    let reply = match verdict {
                        ClaimVerdict::Ack => Reply::Ack,
                        ClaimVerdict::Busy => Reply::Refuse,
                        ClaimVerdict::Done => Reply::Decided(()),
                    };
                    if ballot.reply(from, &stamp, reply) {
                        self.settle_claim();
                    }
                }
            }
            PeerMsg::Release(stamp) => {
                let Some(l) = self.leaf() else { return };
                if l.peer_claims.get(&from) == Some(&stamp) {
                    l.peer_claims.remove(&from);
                    out.wake();
                }
            }
            PeerMsg::Done => self.peer_done(from),
            PeerMsg::Holding(on) => {
                let Some(l) = self.leaf() else { return };
                let changed = if on {
                    l.peer_holding.insert(from)
                } else {
                    l.peer_holding.remove(&from)
                };
                if changed {
                    self.update();
                }
            }
            PeerMsg::SyncRequest => {
                let snapshot = self.snapshot();
                out.send(from, PeerMsg::SyncReply(snapshot));
            }
            PeerMsg::SyncReply(snap) => self.reconcile(from, snap),
            // OR messages: not for a leaf.
            PeerMsg::Propose { .. }
            | PeerMsg::ProposalReply { .. }
            | PeerMsg::Withdraw(_)
            | PeerMsg::Committed(_)
            | PeerMsg::Able { .. } => {}
        }
    }

    /// A peer finished the leaf (or a survivor found it done).
    pub(super) fn peer_done(&mut self, from: AgentIx) {
        let out = self.out;
        let Some(l) = self.leaf() else { return };
        if l.claim.at_work() {
            tracing::error!(node = %out.plan.path, agent = %out.ctx.name, "a peer finished a leaf this agent is working on");
        }
        l.peer_claims.remove(&from);
        l.peer_holding.remove(&from);
        if !l.done {
            l.done = true;
            self.update();
        }
    }

    fn judge_claim(&mut self, from: AgentIx, stamp: Stamp) -> ClaimVerdict {
        // A conflicting hold of mine, earlier or under way, beats a claim for this hold.
        let hold_beaten = self.out.ctx.holds.beats(self.out.plan.id, &stamp);
        let Some(l) = self.leaf() else {
            return ClaimVerdict::Busy;
        };
        if l.done {
            ClaimVerdict::Done
        } else if hold_beaten || !accepts(l.claim.at_work(), l.claim.own_stamp(), &stamp) {
            ClaimVerdict::Busy
        } else {
            l.peer_claims.insert(from, stamp);
            ClaimVerdict::Ack
        }
    }

    /// For a hold that admission governs: writes what this leaf knows into the agent's hold
    /// book, and wakes the agent when someone left it (a conflicting hold may be free now).
    pub(super) fn book_hold(&self) {
        let RoleState::Leaf(l) = &self.core.role else {
            return;
        };
        let ctx = self.out.ctx;
        let id = self.out.plan.id;
        if l.done && ctx.holds.leaf_done(id) {
            self.out.wake();
        }
        if !ctx.holds.governs(id) {
            return;
        }
        let entry = if l.done {
            HoldEntry::default()
        } else {
            let mut agents: BTreeSet<AgentIx> = l
                .peer_claims
                .keys()
                .chain(l.peer_holding.iter())
                .copied()
                .collect();
            if l.claim.own_stamp().is_some() {
                agents.insert(ctx.ix);
            }
            HoldEntry {
                agents,
                mine: l.claim.own_stamp().cloned(),
                working: l.claim.at_work(),
            }
        };
        if ctx.holds.sync(id, entry) {
            self.out.wake();
        }
    }
}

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
use super::plan::{LeafChild, PlanKind};
use super::{Node, RoleState, MAX_ATTEMPTS};
use crate::runtime::ability::{Abilities, Defer};
use crate::runtime::offers::Offers;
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
    /// What keeps the node's updates and rounds from walking every child (boxed: every leaf's
    /// run state is as big as a goal's).
    pub tally: Box<Tally>,
}

/// A goal node's bookkeeping for updates and rounds that cost O(log n) per change.
pub(crate) struct Tally {
    /// The leaf children that may offer themselves, by the bound on their potential.
    pub offers: Offers,
    /// The goal children's indices (found at the first round).
    pub goal_children: Option<Vec<usize>>,
    /// How many children are done, holding, claimed (kept as their statuses change).
    pub counts: Counts,
    /// The node's activation when the rule last decided about every child.
    pub synced: Option<bool>,
    /// Children whose status changed since the last update, and a mark per child listed there.
    pub pending: Vec<usize>,
    pub marked: Vec<bool>,
    /// This agent's and its peers' chances for the leaf children (allocation by expected
    /// outcome).
    pub abilities: Abilities,
    /// Children activated that have not reported a status since (a leaf just activated is
    /// free: it is offered at once, so that the first decision rounds see the whole tree).
    pub fresh: Vec<bool>,
    /// For an OR: how many leaves each branch has (found at the first offer).
    pub branch_leaves: Option<Vec<u32>>,
    /// While the agent activates its tree in place at its first start: the children
    /// activated, to be activated by the agent in turn instead of by a message each.
    pub deferred: Option<Vec<usize>>,
}

/// How many children are done, holding and claimed.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Counts {
    pub done: usize,
    pub holding: usize,
    pub claimed: usize,
}

impl Counts {
    fn add(&mut self, s: &ChildStatus, sign: isize) {
        let step = |n: &mut usize, on: bool| {
            if on {
                *n = n.saturating_add_signed(sign);
            }
        };
        step(&mut self.done, s.done);
        step(&mut self.holding, s.holding);
        step(&mut self.claimed, s.claimed);
    }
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
            tally: Box::new(Tally {
                offers: Offers::new(n),
                goal_children: None,
                counts: Counts::default(),
                synced: None,
                pending: Vec::new(),
                marked: vec![false; n],
                abilities: Abilities::default(),
                fresh: vec![false; n],
                branch_leaves: None,
                deferred: None,
            }),
        }
    }

    pub fn status(&self) -> ChildStatus {
        ChildStatus {
            done: self.done,
            holding: !self.done && self.tally.counts.holding > 0,
            available: false,
            failures: 0,
            claimed: !self.done && self.tally.counts.claimed > 0,
        }
    }
}

impl GoalState {
    /// Sets child `i`'s activation, telling it when it changed; whether it changed.
    fn activate(&mut self, i: usize, on: bool) -> bool {
        if self.sent[i] == on {
            return false;
        }
        self.sent[i] = on;
        self.tally.fresh[i] = on && self.status[i] == ChildStatus::default();
        if on {
            if let Some(deferred) = &mut self.tally.deferred {
                deferred.push(i);
                return true;
            }
        }
        // A child done has nothing left to stop: its deactivation is not sent (on a big AND
        // that is one message per leaf per agent).
        if on || !self.status[i].done {
            if let Some(c) = &self.children[i] {
                let _ = c.cast(NodeMsg::Activation(on));
            }
        }
        true
    }

    /// Lists leaf child `i` among the offers, under its bound, when it may offer itself now
    /// (activated, not done, not a hold that has started, available to this agent); takes it
    /// off the list otherwise.
    fn relist(&mut self, i: usize, leaf: &Option<LeafChild>, hold: bool, out: super::Out<'_>) {
        let s = self.status[i];
        match leaf {
            Some(leaf)
                if self.sent[i]
                    && !s.done
                    && !(hold && s.holding)
                    && (s.available || self.tally.fresh[i]) =>
            {
                let ability = leaf.behaviour.ability(&leaf.leaf, out.ctx.body.as_ref());
                let bound = leaf
                    .behaviour
                    .potential_bound(&leaf.leaf, out.ctx.body.as_ref())
                    .map_or(f64::INFINITY, |b| {
                        b * priority(leaf.tail, ability) / f64::from(1 + s.failures)
                    });
                self.tally.offers.list(i, leaf.id, bound);
                if let Some(chance) = ability {
                    self.tally
                        .abilities
                        .offerable(i, out.ctx.recorder.now_nanos());
                    // An agent that cannot do the leaf at all (out of its reach) is no one to
                    // wait for, however well it would grasp.
                    let can = bound > 0.0
                        && leaf.behaviour.potential(&leaf.leaf, out.ctx.body.as_ref()) > 0.0;
                    self.tell_ability(i, if can { chance } else { 0.0 }, out);
                }
            }
            // Out of attempts: peers must not wait for this agent.
            Some(_) if !s.done && s.failures >= MAX_ATTEMPTS && self.tally.abilities.told(i) => {
                self.tally.offers.unlist(i);
                self.tell_ability(i, 0.0, out);
            }
            _ => self.tally.offers.unlist(i),
        }
    }

    /// Tells the peers this agent's chance for leaf child `i`, if it changed.
    fn tell_ability(&mut self, i: usize, chance: f64, out: super::Out<'_>) {
        if self.tally.abilities.tell(i, chance) {
            out.broadcast(PeerMsg::Able { child: i, chance });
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
        let mut was_fresh = false;
        if let Some(f) = g.tally.fresh.get_mut(child) {
            if *f {
                *f = false;
                was_fresh = true;
                if let Some(m) = g.tally.marked.get_mut(child) {
                    if !*m {
                        *m = true;
                        g.tally.pending.push(child);
                    }
                }
            }
        }
        if *s == status {
            // A child listed on a guess (fresh) whose first status is the default: relisted.
            if was_fresh {
                self.update();
            }
            return;
        }
        // A child that became available may be what a decision round just missed (its status
        // was lost with a restarted mailbox and arrives after the round): decide again.
        let rose = status.available && !s.available;
        g.tally.counts.add(s, -1);
        g.tally.counts.add(&status, 1);
        *s = status;
        if let Some(m) = g.tally.marked.get_mut(child) {
            if !*m {
                *m = true;
                g.tally.pending.push(child);
            }
        }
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
    /// children whose activation changed (and the hold child when it may end). Under a rule
    /// whose children are independent (AND), only the children that changed are looked at.
    pub(super) fn goal_update(&mut self) {
        let active = self.core.active;
        let out = self.out;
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
        let n = g.status.len();
        let was_done = g.done;
        let independent = rule.independent_children() && g.tally.synced == Some(active);
        let view = GoalView {
            children: &g.status,
            committed: g.committed,
            holds,
        };
        g.done = if independent {
            g.tally.counts.done == n
        } else {
            rule.done(&view)
        };
        let release = !g.released && rule.release_holds(&view);
        let pending = std::mem::take(&mut g.tally.pending);
        // Whether a child was activated: the agent is woken once for all of them (a child
        // activated by its parent does not wake it itself).
        let mut activated = false;
        if independent && g.done == was_done {
            for &i in &pending {
                g.tally.marked[i] = false;
                let on = active && !g.done && !g.status[i].done;
                activated |= g.activate(i, on) && on;
                g.relist(i, &leaves[i], holds[i], out);
            }
        } else {
            let mut want = vec![false; n];
            if active && !g.done {
                rule.activate(&view, &mut want);
            }
            for (i, &on) in want.iter().enumerate() {
                let changed = g.activate(i, on);
                activated |= changed && on;
                if changed || g.tally.marked[i] {
                    g.tally.marked[i] = false;
                    g.relist(i, &leaves[i], holds[i], out);
                }
            }
            g.tally.synced = Some(active);
        }
        let mut pending = pending;
        pending.clear();
        g.tally.pending = pending;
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
        if activated {
            out.wake();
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
            let goal_children = g.tally.goal_children.get_or_insert_with(|| {
                leaves
                    .iter()
                    .enumerate()
                    .filter(|(_, l)| l.is_none())
                    .map(|(i, _)| i)
                    .collect()
            });
            for &i in goal_children.iter() {
                // A hold that has started offers nothing more: from then on a WHILE's
                // potential is its action's (algorithm 6).
                let held = holds[i] && g.status[i].holding;
                if !g.sent[i] || g.status[i].done || held {
                    continue;
                }
                if let Some(c) = &g.children[i] {
                    g.waiting += 1;
                    let _ = c.cast(NodeMsg::Bid { round });
                }
            }
            // A leaf child's potential is its behaviour's fitness for this agent now, evaluated
            // here on the leaf's behalf (no message), from the highest bound down until no
            // bound left could beat the best offer.
            let mut best: Option<Offer> = None;
            let mut live = None;
            for (bound, leaf_id, i) in g.tally.offers.best_first() {
                let could = Offer {
                    potential: bound,
                    leaf: leaf_id,
                };
                if bound <= 0.0 || best.is_some_and(|b| !could.beats(&b)) {
                    break;
                }
                let Some(leaf) = &leaves[i] else { continue };
                if out.ctx.holds.blocked(leaf.id) {
                    continue;
                }
                out.ctx.recorder.count_evaluation();
                let ability = leaf.behaviour.ability(&leaf.leaf, out.ctx.body.as_ref());
                let potential = leaf.behaviour.potential(&leaf.leaf, out.ctx.body.as_ref())
                    * priority(leaf.tail, ability)
                    / f64::from(1 + g.status[i].failures);
                let offer = Offer {
                    potential,
                    leaf: leaf.id,
                };
                if potential <= 0.0 || best.is_some_and(|b| !offer.beats(&b)) {
                    continue;
                }
                // Allocation by expected outcome: an agent likely to fail leaves the leaf to
                // an able peer.
                if let Some(mine) = ability {
                    let now = out.ctx.recorder.now_nanos();
                    // A hold whose taker is the last one likely to do a leaf of its action
                    // well is left to a teammate who can hold instead, for a while.
                    let to_teammate = out
                        .ctx
                        .holds
                        .leave_to_teammate(leaf.id)
                        .then(|| g.tally.abilities.patience(i, now))
                        .flatten();
                    let defer = match to_teammate {
                        Some(until) => Defer::ToAbler(until),
                        None => {
                            let live = live.get_or_insert_with(|| out.ctx.gateway.live_peers());
                            g.tally.abilities.defer(i, mine, live, now)
                        }
                    };
                    match defer {
                        Defer::No => {}
                        Defer::ToAbler(until) => {
                            if g.tally.abilities.wake_for_patience(i, until) {
                                wake_at(out, until.saturating_sub(now));
                            }
                            continue;
                        }
                        Defer::Untold(until) => {
                            if g.tally.abilities.wake_needed(i) {
                                wake_at(out, until.saturating_sub(now));
                            }
                            continue;
                        }
                    }
                }
                if best.is_none_or(|b| offer.beats(&b)) {
                    best = Some(offer);
                }
            }
            g.best = best;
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
        let exclusive = self.exclusive();
        let RoleState::Goal(g) = &mut self.core.role else {
            return;
        };
        if round != g.round || g.waiting == 0 {
            return;
        }
        g.waiting -= 1;
        // An uncommitted OR weighs each branch's offer by the work the branch takes: a branch
        // of k leaves offers 1/k of its first leaf's potential, so the team goes the short way.
        let offer = match offer {
            Some(mut o) if exclusive && g.committed.is_none() => {
                let sizes = g
                    .tally
                    .branch_leaves
                    .get_or_insert_with(|| branch_leaves(out));
                if let Some(k) = branch_of(out, o.leaf).and_then(|c| sizes.get(c)) {
                    o.potential /= f64::from((*k).max(1));
                }
                Some(o)
            }
            other => other,
        };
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
            PeerMsg::Able { child, chance } => {
                let Some(g) = self.goal() else { return };
                g.tally.abilities.hear(child, from, chance);
                // News that may end this agent's deferring: decide again.
                if g.tally
                    .abilities
                    .mine(child)
                    .is_some_and(|c| c < crate::runtime::ability::CONFIDENT)
                {
                    out.wake();
                }
            }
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

/// Wakes the agent of `out` after `nanos` virtual nanoseconds (the end of a wait for peers'
/// chances).
fn wake_at(out: super::Out<'_>, nanos: u64) {
    let slot = out.ctx.agent.clone();
    tokio::spawn(async move {
        tokio::time::sleep(std::time::Duration::from_nanos(nanos)).await;
        slot.tell(AgentMsg::Wake);
    });
}

/// How much more a leaf counts for each leaf a THEN orders after it.
const TAIL_WEIGHT: f64 = 1.0;

/// The critical-path factor of a leaf's potential: `1 + TAIL_WEIGHT · tail`, `tail` the leaves
/// that wait on it, so that an agent starts a long chain before work nothing waits for (the
/// team finishes sooner; each agent reads it from its own tree). Only for behaviours that
/// weigh outcomes (an `ability`); others (the distance-only baseline of chapter 7, custom
/// behaviours) keep their potential as it is.
fn priority(tail: u32, ability: Option<f64>) -> f64 {
    if ability.is_some() {
        1.0 + TAIL_WEIGHT * f64::from(tail)
    } else {
        1.0
    }
}

/// How many leaves each child of the node of `out` has under it.
fn branch_leaves(out: super::Out<'_>) -> Vec<u32> {
    fn count(plan: &super::plan::TreePlan, id: crate::task::NodeId) -> u32 {
        let node = plan.node(id);
        if node.children.is_empty() {
            1
        } else {
            node.children.iter().map(|&c| count(plan, c)).sum()
        }
    }
    out.plan
        .children
        .iter()
        .map(|&c| count(&out.ctx.plan, c))
        .collect()
}

/// Which child of the node of `out` leaf `leaf` is under, if it is.
fn branch_of(out: super::Out<'_>, leaf: crate::task::NodeId) -> Option<usize> {
    let mut id = leaf;
    loop {
        let (parent, i) = out.ctx.plan.node(id).parent?;
        if parent == out.plan.id {
            return Some(i);
        }
        id = parent;
    }
}

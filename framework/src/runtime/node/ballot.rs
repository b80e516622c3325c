//! One stamp-ordered agreement with the peers: the *ballot*, shared by leaf claims ("may I do
//! this leaf?") and OR commitment ("shall the team take this branch?").
//!
//! 1. The asking agent opens a ballot with a [`Stamp`] (virtual time, then agent name) and
//!    sends it to every living peer.
//! 2. Each peer judges it with [`accepts`]: it refuses when it is carrying the thing out itself
//!    or has a competing ballot of its own with an earlier stamp, and otherwise acknowledges
//!    (and records the ballot, so it will not open a competing one while it stands). A peer that
//!    knows the matter is already decided (the leaf done, the OR committed) says so instead.
//! 3. The ballot is settled once every peer it waits for has answered: [`Verdict::Decided`] if
//!    any peer reported a decision, [`Verdict::Lost`] if any refused, [`Verdict::Won`] otherwise.
//!
//! Two competing ballots can never both win: each peer acknowledges at most the earlier of two
//! competing stamps it has seen, and every stamp is ordered the same way on every agent. A peer
//! that dies is no longer waited for ([`Ballot::forget`]); a peer that joins while the ballot
//! is open is asked too ([`Ballot::include`]), so a newcomer cannot win a competing ballot
//! unseen. Everything here is pure: the node actors send and receive the messages.

use super::super::protocol::{AgentIx, Stamp};
use std::collections::BTreeSet;

/// A peer's answer to a ballot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Reply<D> {
    /// Go ahead.
    Ack,
    /// No: the peer is carrying it out, or its own competing ballot is earlier.
    Refuse,
    /// The matter is already decided, this way (the leaf done: `()`; the OR's branch).
    Decided(D),
}

/// How a settled ballot ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Verdict<D> {
    /// Every peer acknowledged.
    Won,
    /// Some peer refused.
    Lost,
    /// Some peer reported the matter decided.
    Decided(D),
}

/// One open agreement: its stamp, and the peers whose answer it still waits for.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Ballot<D> {
    stamp: Stamp,
    asked: BTreeSet<AgentIx>,
    pending: BTreeSet<AgentIx>,
    refused: bool,
    decided: Option<D>,
}

impl<D: Copy> Ballot<D> {
    /// Opens a ballot stamped `stamp`, asking `peers`.
    pub fn open(stamp: Stamp, peers: impl IntoIterator<Item = AgentIx>) -> Ballot<D> {
        let asked: BTreeSet<AgentIx> = peers.into_iter().collect();
        Ballot {
            stamp,
            pending: asked.clone(),
            asked,
            refused: false,
            decided: None,
        }
    }

    /// The ballot's stamp.
    pub fn stamp(&self) -> &Stamp {
        &self.stamp
    }

    /// The peers asked (to send the ballot to).
    pub fn asked(&self) -> impl Iterator<Item = AgentIx> + '_ {
        self.asked.iter().copied()
    }

    /// The peers whose answer is still awaited.
    pub fn pending(&self) -> impl Iterator<Item = AgentIx> + '_ {
        self.pending.iter().copied()
    }

    /// Counts peer `from`'s answer to the ballot stamped `stamp`. Returns false (and changes
    /// nothing) when the answer is for another ballot or was already counted.
    pub fn reply(&mut self, from: AgentIx, stamp: &Stamp, reply: Reply<D>) -> bool {
        if *stamp != self.stamp || !self.pending.remove(&from) {
            return false;
        }
        match reply {
            Reply::Ack => {}
            Reply::Refuse => self.refused = true,
            Reply::Decided(d) => self.decided = Some(d),
        }
        true
    }

    /// A peer died: its answer is no longer awaited. Returns whether it was.
    pub fn forget(&mut self, peer: AgentIx) -> bool {
        self.pending.remove(&peer)
    }

    /// A peer joined: it must be asked too. Returns true when it was not asked before (the
    /// caller then sends it the ballot).
    pub fn include(&mut self, peer: AgentIx) -> bool {
        if self.asked.insert(peer) {
            self.pending.insert(peer);
            true
        } else {
            false
        }
    }

    /// The verdict, once no answer is awaited.
    pub fn verdict(&self) -> Option<Verdict<D>> {
        if !self.pending.is_empty() {
            None
        } else if let Some(d) = self.decided {
            Some(Verdict::Decided(d))
        } else if self.refused {
            Some(Verdict::Lost)
        } else {
            Some(Verdict::Won)
        }
    }
}

/// How a peer judges a ballot stamped `incoming`: it accepts unless it is carrying the thing
/// out itself (`busy`) or its own competing ballot (`own`) is earlier.
pub(crate) fn accepts(busy: bool, own: Option<&Stamp>, incoming: &Stamp) -> bool {
    !busy && own.is_none_or(|mine| mine > incoming)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stamp(nanos: u64, agent: &str) -> Stamp {
        Stamp {
            nanos,
            agent: agent.into(),
        }
    }

    fn ix(i: u16) -> AgentIx {
        AgentIx(i)
    }

    #[test]
    fn a_ballot_with_no_peers_is_won_at_once() {
        let b: Ballot<()> = Ballot::open(stamp(1, "a"), []);
        assert_eq!(b.verdict(), Some(Verdict::Won));
    }

    #[test]
    fn every_ack_wins_one_refusal_loses_a_decision_tells() {
        let s = stamp(5, "a");
        let mut b: Ballot<usize> = Ballot::open(s.clone(), [ix(1), ix(2)]);
        assert!(b.reply(ix(1), &s, Reply::Ack));
        assert_eq!(b.verdict(), None, "still waiting for agent 2");
        assert!(b.reply(ix(2), &s, Reply::Ack));
        assert_eq!(b.verdict(), Some(Verdict::Won));

        let mut b: Ballot<usize> = Ballot::open(s.clone(), [ix(1), ix(2)]);
        b.reply(ix(1), &s, Reply::Refuse);
        b.reply(ix(2), &s, Reply::Ack);
        assert_eq!(b.verdict(), Some(Verdict::Lost));

        let mut b: Ballot<usize> = Ballot::open(s.clone(), [ix(1), ix(2)]);
        b.reply(ix(1), &s, Reply::Refuse);
        b.reply(ix(2), &s, Reply::Decided(3));
        assert_eq!(
            b.verdict(),
            Some(Verdict::Decided(3)),
            "a decision beats a refusal"
        );
    }

    #[test]
    fn answers_to_other_ballots_and_repeats_are_not_counted() {
        let s = stamp(5, "a");
        let mut b: Ballot<()> = Ballot::open(s.clone(), [ix(1), ix(2)]);
        assert!(
            !b.reply(ix(1), &stamp(4, "a"), Reply::Refuse),
            "another ballot"
        );
        assert!(b.reply(ix(1), &s, Reply::Ack));
        assert!(
            !b.reply(ix(1), &s, Reply::Refuse),
            "a duplicate changes nothing"
        );
        assert!(!b.reply(ix(3), &s, Reply::Refuse), "a peer never asked");
        b.reply(ix(2), &s, Reply::Ack);
        assert_eq!(b.verdict(), Some(Verdict::Won));
    }

    #[test]
    fn a_dead_peer_is_not_waited_for_and_a_newcomer_is_asked_once() {
        let s = stamp(5, "a");
        let mut b: Ballot<()> = Ballot::open(s.clone(), [ix(1), ix(2)]);
        b.reply(ix(1), &s, Reply::Ack);
        assert!(b.forget(ix(2)));
        assert!(!b.forget(ix(2)));
        assert_eq!(b.verdict(), Some(Verdict::Won));

        let mut b: Ballot<()> = Ballot::open(s.clone(), [ix(1)]);
        assert!(!b.include(ix(1)), "already asked");
        assert!(b.include(ix(3)));
        assert!(!b.include(ix(3)));
        b.reply(ix(1), &s, Reply::Ack);
        assert_eq!(b.verdict(), None, "the newcomer must answer");
        b.reply(ix(3), &s, Reply::Ack);
        assert_eq!(b.verdict(), Some(Verdict::Won));
        assert_eq!(b.asked().count(), 2);
    }

    #[test]
    fn the_earlier_stamp_wins_and_ties_go_by_name() {
        let early = stamp(1, "b");
        let late = stamp(2, "a");
        assert!(accepts(false, None, &late));
        assert!(accepts(false, Some(&late), &early));
        assert!(!accepts(false, Some(&early), &late));
        assert!(!accepts(true, None, &early), "busy refuses everything");
        assert!(!accepts(false, Some(&stamp(1, "a")), &stamp(1, "b")));
        assert!(accepts(false, Some(&stamp(1, "b")), &stamp(1, "a")));
    }

    #[test]
    fn two_competing_ballots_never_both_win() {
        // Agents a and b each open a ballot and judge the other's. Whether each had opened its
        // own when the other's arrived varies; a judge that had not yet opened one accepts and
        // then opens none (it recorded the other's claim), so it cannot win either.
        for (a_first, b_first) in [(true, true), (true, false), (false, true), (false, false)] {
            let a = stamp(3, "a");
            let b = stamp(3, "b");
            let mut wins = 0;
            let judge = |opened: bool, own: &Stamp, incoming: &Stamp| {
                if accepts(false, opened.then_some(own), incoming) {
                    Reply::Ack
                } else {
                    Reply::Refuse
                }
            };
            if a_first {
                let mut ballot: Ballot<()> = Ballot::open(a.clone(), [ix(1)]);
                ballot.reply(ix(1), &a, judge(b_first, &b, &a));
                wins += usize::from(ballot.verdict() == Some(Verdict::Won));
            }
            if b_first {
                let mut ballot: Ballot<()> = Ballot::open(b.clone(), [ix(0)]);
                ballot.reply(ix(0), &b, judge(a_first, &a, &b));
                wins += usize::from(ballot.verdict() == Some(Verdict::Won));
            }
            assert!(
                wins <= 1,
                "a first: {a_first}, b first: {b_first}: both won"
            );
        }
    }
}

//! Leaving a leaf to an abler teammate: allocation by expected outcome, with no scheduler.
//!
//! A behaviour that weighs outcomes ([`Behaviour::ability`](crate::runtime::Behaviour::ability))
//! gives each agent its chance of carrying a leaf out if it tried. Whenever a goal node lists a
//! leaf child among its offers, it tells the same goal node on every peer its chance for that
//! child ([`PeerMsg::Able`](crate::runtime::PeerMsg), sent only when the chance changed), and
//! keeps what its peers told it. In a decision round an agent whose own chance is below
//! [`CONFIDENT`] leaves the leaf alone while a living peer told a chance of at least
//! [`CONFIDENT`] and at least [`MUCH_ABLER`] above its own: that peer will take it once it is free, instead of this
//! agent trying a grasp it is likely to fail. For the first [`GRACE`] after the leaf became
//! offerable it also waits for living peers that have not told their chance yet (the news of an
//! able peer may still be on its way).
//!
//! A leaf is never left with no able agent while one lives: the agent with the highest chance
//! never defers (nobody is abler), a dead peer's word no longer counts, a peer that has used
//! its attempts on the leaf or cannot do it at all (out of reach) tells 0, and nobody waits
//! longer than [`PATIENCE`] for an abler peer that may never be free (one holding an object
//! for a WHILE whose action this leaf is).

use super::protocol::AgentIx;
use std::collections::{BTreeMap, HashMap};
use std::time::Duration;

/// The chance of success from which an agent counts as able for a leaf: below it, it leaves
/// the leaf to a living peer at least this able (a grasp score of about 40 in the simulator's
/// outcome model).
pub const CONFIDENT: f64 = 0.95;

/// How much abler than this agent a peer must be for this agent to wait for it: a chance
/// within this of the peer's fails rarely enough that waiting for a busy peer costs more.
pub const MUCH_ABLER: f64 = 0.1;

/// How long after a leaf became offerable a less-than-able agent waits for the peers that have
/// not told their chance for it yet.
pub const GRACE: Duration = Duration::from_millis(500);

/// How long after a leaf became offerable an agent leaves it to an abler peer at most; after
/// that it tries itself.
pub const PATIENCE: Duration = Duration::from_secs(30);

/// What one goal node knows of its own and its peers' chances for its leaf children.
#[derive(Debug, Default)]
pub(crate) struct Abilities {
    /// What this agent last told its peers, per child.
    told: HashMap<usize, f64>,
    /// What each peer last told, per child.
    heard: HashMap<usize, BTreeMap<AgentIx, f64>>,
    /// Per child: until when (virtual nanoseconds) to wait for untold peers, and whether a
    /// wake-up for then was asked for.
    grace: HashMap<usize, (u64, bool)>,
    /// Per child: when (virtual nanoseconds) it became offerable, and the last wake-up asked
    /// for the end of a wait.
    since: HashMap<usize, (u64, Option<u64>)>,
}

/// Why an agent does not take a leaf now.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Defer {
    /// Take it.
    No,
    /// A living peer is able and abler: wait for it until this virtual instant (nanoseconds).
    ToAbler(u64),
    /// Some living peer has not told its chance yet, until this virtual instant (nanoseconds).
    Untold(u64),
}

impl Abilities {
    /// Records that this agent's chance for `child` is `chance`; whether that is news for the
    /// peers (it differs from what was last told).
    pub fn tell(&mut self, child: usize, chance: f64) -> bool {
        let chance = if chance.is_finite() {
            chance.clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.told.insert(child, chance) != Some(chance)
    }

    /// What this agent last told for `child`.
    pub fn mine(&self, child: usize) -> Option<f64> {
        self.told.get(&child).copied()
    }

    /// Whether this agent ever told a chance for `child`.
    pub fn told(&self, child: usize) -> bool {
        self.told.contains_key(&child)
    }

    /// Starts the grace period of `child` at `now` (virtual nanoseconds), if it has none yet.
    pub fn offerable(&mut self, child: usize, now: u64) {
        let until = now.saturating_add(GRACE.as_nanos().try_into().unwrap_or(u64::MAX));
        self.grace.entry(child).or_insert((until, false));
        self.since.entry(child).or_insert((now, None));
    }

    /// Peer `from` told its chance for `child`.
    pub fn hear(&mut self, child: usize, from: AgentIx, chance: f64) {
        let chance = if chance.is_finite() {
            chance.clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.heard.entry(child).or_default().insert(from, chance);
    }

    /// Whether an agent with chance `mine` for `child` leaves it to a peer now (`now` in
    /// virtual nanoseconds), with `live` the peers alive.
    pub fn defer(&self, child: usize, mine: f64, live: &[AgentIx], now: u64) -> Defer {
        if mine >= CONFIDENT {
            return Defer::No;
        }
        let heard = self.heard.get(&child);
        let abler = live.iter().any(|p| {
            heard
                .and_then(|h| h.get(p))
                .is_some_and(|&c| c >= CONFIDENT && c >= mine + MUCH_ABLER)
        });
        if abler {
            return self.patience(child, now).map_or(Defer::No, Defer::ToAbler);
        }
        let untold = live
            .iter()
            .any(|p| heard.is_none_or(|h| !h.contains_key(p)));
        match self.grace.get(&child) {
            Some(&(until, _)) if untold && now < until => Defer::Untold(until),
            _ => Defer::No,
        }
    }

    /// Until when (virtual nanoseconds) an agent may still wait for a teammate on `child` at
    /// `now`: [`PATIENCE`] after the leaf became offerable; `None` once that is over.
    pub fn patience(&self, child: usize, now: u64) -> Option<u64> {
        let patience: u64 = PATIENCE.as_nanos().try_into().unwrap_or(u64::MAX);
        let until = match self.since.get(&child) {
            Some(&(since, _)) => since.saturating_add(patience),
            None => now.saturating_add(patience),
        };
        (now < until).then_some(until)
    }

    /// Whether a wake-up at `until`, the end of a wait for an abler peer on `child`, is still
    /// to be asked for (true once per instant).
    pub fn wake_for_patience(&mut self, child: usize, until: u64) -> bool {
        match self.since.get_mut(&child) {
            Some((_, asked)) if *asked != Some(until) => {
                *asked = Some(until);
                true
            }
            _ => false,
        }
    }

    /// Whether a wake-up at the end of `child`'s grace is still to be asked for (true once).
    pub fn wake_needed(&mut self, child: usize) -> bool {
        match self.grace.get_mut(&child) {
            Some((_, asked)) if !*asked => {
                *asked = true;
                true
            }
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: AgentIx = AgentIx(1);
    const B: AgentIx = AgentIx(2);

    #[test]
    fn an_unlikely_agent_leaves_the_leaf_to_a_living_able_peer_only() {
        let mut a = Abilities::default();
        a.offerable(0, 0);
        let late = 10 * GRACE.as_nanos() as u64;
        // Nobody told: wait within the grace, take it after.
        assert_eq!(
            a.defer(0, 0.3, &[A, B], 0),
            Defer::Untold(GRACE.as_nanos() as u64)
        );
        assert_eq!(a.defer(0, 0.3, &[A, B], late), Defer::No);
        a.hear(0, A, 0.99);
        assert_eq!(
            a.defer(0, 0.3, &[A, B], late),
            Defer::ToAbler(PATIENCE.as_nanos() as u64)
        );
        // A dead peer's word does not count; an able agent never defers.
        assert_eq!(a.defer(0, 0.3, &[B], late), Defer::No);
        assert_eq!(a.defer(0, 0.96, &[A, B], 0), Defer::No);
        // A peer no abler than CONFIDENT does not take it from anyone.
        a.hear(0, A, 0.5);
        a.hear(0, B, 0.2);
        assert_eq!(a.defer(0, 0.3, &[A, B], 0), Defer::No);
        // A peer only a little abler is not waited for.
        a.hear(0, A, 0.97);
        assert_eq!(a.defer(0, 0.9, &[A, B], 0), Defer::No);
        assert_eq!(
            a.defer(0, 0.8, &[A, B], 0),
            Defer::ToAbler(PATIENCE.as_nanos() as u64)
        );
        // Nobody waits past PATIENCE for an abler peer (it may never be free).
        let patient = PATIENCE.as_nanos() as u64;
        assert_eq!(a.defer(0, 0.8, &[A, B], patient), Defer::No);
        assert!(a.wake_for_patience(0, patient));
        assert!(!a.wake_for_patience(0, patient));
        // The ablest never defers, even below CONFIDENT.
        a.hear(1, A, 0.97);
        a.offerable(1, 0);
        assert_eq!(a.defer(1, 0.97, &[A], 0), Defer::No);
    }

    #[test]
    fn only_changes_are_news_and_the_wake_is_asked_once() {
        let mut a = Abilities::default();
        assert!(!a.told(3));
        assert!(a.tell(3, 0.5));
        assert!(!a.tell(3, 0.5));
        assert!(a.tell(3, f64::NAN));
        assert!(a.told(3));
        a.offerable(3, 5);
        assert!(a.wake_needed(3));
        assert!(!a.wake_needed(3));
        assert!(!a.wake_needed(4));
    }
}

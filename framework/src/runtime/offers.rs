//! A goal node's leaf children in the order their offers could be best, so that a decision
//! round evaluates a few potentials instead of every leaf's.
//!
//! Each leaf child that may offer itself (activated, not done, available to this agent) is
//! listed under an upper bound of its potential ([`crate::runtime::Behaviour::potential_bound`],
//! `+∞` when the behaviour gives none). A round walks the list from the highest bound,
//! evaluating potentials exactly, and stops as soon as the next bound could not beat the best
//! offer found: the same leaf wins as if every potential had been evaluated, at the cost of
//! O(log n) per change of a child and per round (plus the evaluations the bounds cannot spare).

use crate::task::NodeId;
use std::cmp::Ordering;
use std::collections::BTreeSet;

/// One listed child: its bound, its leaf (ties go to the leaf written first, as
/// [`Offer::beats`](crate::runtime::Offer::beats) breaks them) and its index among the children.
#[derive(Clone, Copy, Debug)]
struct Entry {
    bound: f64,
    leaf: NodeId,
    child: usize,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Entry) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Entry) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    /// Highest bound first, then the lowest leaf id, then the child.
    fn cmp(&self, other: &Entry) -> Ordering {
        other
            .bound
            .total_cmp(&self.bound)
            .then(self.leaf.cmp(&other.leaf))
            .then(self.child.cmp(&other.child))
    }
}

/// The leaf children that may offer themselves, ordered by the bound on their potential.
#[derive(Debug, Default)]
pub(crate) struct Offers {
    listed: BTreeSet<Entry>,
    /// Each child's entry, if listed.
    entries: Vec<Option<Entry>>,
}

impl Offers {
    /// An empty list for a node of `children` children.
    pub fn new(children: usize) -> Offers {
        Offers {
            listed: BTreeSet::new(),
            entries: vec![None; children],
        }
    }

    /// Lists `child` (leaf `leaf`) under `bound`, replacing its earlier entry; a NaN bound is
    /// taken as no bound at all (`+∞`).
    pub fn list(&mut self, child: usize, leaf: NodeId, bound: f64) {
        let bound = if bound.is_nan() { f64::INFINITY } else { bound };
        let entry = Entry { bound, leaf, child };
        let Some(slot) = self.entries.get_mut(child) else {
            return;
        };
        if let Some(old) = slot.replace(entry) {
            self.listed.remove(&old);
        }
        self.listed.insert(entry);
    }

    /// Takes `child` off the list.
    pub fn unlist(&mut self, child: usize) {
        if let Some(old) = self.entries.get_mut(child).and_then(Option::take) {
            self.listed.remove(&old);
        }
    }

    /// Whether `child` is listed.
    #[cfg(test)]
    pub fn is_listed(&self, child: usize) -> bool {
        self.entries.get(child).is_some_and(Option::is_some)
    }

    /// The listed children, highest bound first: `(bound, leaf, child)`.
    pub fn best_first(&self) -> impl Iterator<Item = (f64, NodeId, usize)> + '_ {
        self.listed.iter().map(|e| (e.bound, e.leaf, e.child))
    }

    /// How many children are listed.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.listed.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn children_come_highest_bound_first_and_ties_by_leaf() {
        let mut o = Offers::new(4);
        o.list(0, NodeId(1), 0.5);
        o.list(1, NodeId(2), 0.9);
        o.list(2, NodeId(3), 0.9);
        o.list(3, NodeId(4), f64::NAN);
        let order: Vec<usize> = o.best_first().map(|(_, _, c)| c).collect();
        assert_eq!(order, [3, 1, 2, 0]);
        o.list(1, NodeId(2), 0.1);
        o.unlist(3);
        let order: Vec<usize> = o.best_first().map(|(_, _, c)| c).collect();
        assert_eq!(order, [2, 0, 1]);
        assert_eq!(o.len(), 3);
        assert!(!o.is_listed(3));
        o.unlist(3);
        o.list(9, NodeId(9), 1.0);
        assert_eq!(o.len(), 3);
    }
}

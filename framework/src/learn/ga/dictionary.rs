//! The compression dictionary of section 9.2.1.
//!
//! Entries `0..n` are the objects (by their position in the sorted list of object ids). Every
//! rule `(left, constraint, right)` whose fitness passes the threshold is appended and gets the
//! next number, so later rules can name earlier ones: the dictionary *compresses* a tree into
//! one three-gene chromosome. Each entry stores the objects it covers (for the duplicate-object
//! check of the assist functions), its multiplier (equation 9.2) and its fitness, so a rule is
//! scored once. Rules that failed the threshold go to the *bad dictionary*, with their fitness.

use crate::learn::language::Op;
use crate::task::{Leaf, Node};
use std::collections::HashMap;

/// A chromosome: `(number_left, constraint, number_right)`, numbers naming dictionary entries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) struct Rule {
    pub left: usize,
    pub op: Op,
    pub right: usize,
}

/// One dictionary entry.
#[derive(Debug, Clone)]
pub(crate) enum Entry {
    /// A base object (index into the sorted object ids).
    Object(u8),
    /// A stored rule, with its cached evaluation.
    Rule {
        rule: Rule,
        /// The objects the rule covers; `None` when an object appears twice.
        objects: Option<u64>,
        multiplier: i128,
        fitness: i128,
    },
}

/// The dictionary of rules and the bad dictionary.
#[derive(Debug, Clone)]
pub(crate) struct Dictionary {
    pub entries: Vec<Entry>,
    index: HashMap<Rule, usize>,
    bad: HashMap<Rule, i128>,
}

impl Dictionary {
    /// A dictionary holding the `n` objects only.
    pub fn new(n: usize) -> Dictionary {
        Dictionary {
            entries: (0..n).map(|i| Entry::Object(i as u8)).collect(),
            index: HashMap::new(),
            bad: HashMap::new(),
        }
    }

    /// How many numbers the dictionary gives out (objects and stored rules).
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// The cached fitness of a rule already scored, in either dictionary.
    pub fn cached(&self, rule: &Rule) -> Option<i128> {
        if let Some(&i) = self.index.get(rule) {
            if let Entry::Rule { fitness, .. } = self.entries[i] {
                return Some(fitness);
            }
        }
        self.bad.get(rule).copied()
    }

    /// Stores a scored rule: in the dictionary when `good`, in the bad dictionary otherwise.
    pub fn store(&mut self, rule: Rule, fitness: i128, good: bool) {
        if good {
            let objects = self.objects_of_rule(&rule);
            let multiplier = self.multiplier_of_rule(&rule);
            self.index.insert(rule, self.entries.len());
            self.entries.push(Entry::Rule {
                rule,
                objects,
                multiplier,
                fitness,
            });
        } else {
            self.bad.insert(rule, fitness);
        }
    }

    /// The objects an entry covers; `None` when some object is covered twice.
    pub fn objects_of(&self, entry: usize) -> Option<u64> {
        match self.entries.get(entry)? {
            Entry::Object(o) => Some(1u64 << o),
            Entry::Rule { objects, .. } => *objects,
        }
    }

    /// The objects a rule covers; `None` on a duplicate object (the duplicate-object check).
    pub fn objects_of_rule(&self, rule: &Rule) -> Option<u64> {
        let l = self.objects_of(rule.left)?;
        let r = self.objects_of(rule.right)?;
        (l & r == 0).then_some(l | r)
    }

    /// Equation 9.2 for an entry: 1 for an object (our choice: the text leaves the base case
    /// open), the stored multiplier for a rule.
    pub fn multiplier_of(&self, entry: usize) -> i128 {
        match self.entries.get(entry) {
            Some(Entry::Rule { multiplier, .. }) => *multiplier,
            _ => 1,
        }
    }

    /// Equation 9.2: `(multiplier_left + multiplier_right) * w_constraint` (equation 9.3).
    pub fn multiplier_of_rule(&self, rule: &Rule) -> i128 {
        let w = match rule.op {
            Op::Then => 4,
            Op::And | Op::Or => 1,
        };
        (self.multiplier_of(rule.left) + self.multiplier_of(rule.right)).saturating_mul(w)
    }

    /// The stored rule with the highest fitness (the earliest stored on ties).
    pub fn best(&self) -> Option<(Rule, i128)> {
        let mut best: Option<(Rule, i128)> = None;
        for e in &self.entries {
            if let Entry::Rule { rule, fitness, .. } = e {
                if best.is_none_or(|(_, f)| *fitness > f) {
                    best = Some((*rule, *fitness));
                }
            }
        }
        best
    }

    /// Decodes a rule into the binary tree it compresses, leaves named by `ids`.
    pub fn decode(&self, rule: &Rule, ids: &[u32]) -> Node {
        Node::goal(
            rule.op.kind(),
            vec![
                self.decode_entry(rule.left, ids),
                self.decode_entry(rule.right, ids),
            ],
        )
    }

    fn decode_entry(&self, entry: usize, ids: &[u32]) -> Node {
        match &self.entries[entry] {
            Entry::Object(o) => Node::Leaf(Leaf::bare(ids[*o as usize].to_string())),
            Entry::Rule { rule, .. } => self.decode(rule, ids),
        }
    }
}

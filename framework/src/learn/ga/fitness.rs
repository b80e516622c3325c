//! The assist functions of section 9.2.2.1 and the fitness of equations 9.1–9.3.
//!
//! A rule *fits* a demonstration when the assist function of its constraint passes, and,
//! recursively, its sub-rules fit (the assist functions are "stacked"). Every assist function
//! first makes the duplicate-object check: a rule that covers an object twice fits nothing.
//!
//! - `THEN(l, r)`: `l` and `r` both fit, and `l` occurs before `r`: every object of `l` present
//!   in the demonstration precedes every object of `r` present (our reading of "occur in the
//!   correct order" for sub-rules).
//! - `AND(l, r)`: `l` and `r` both fit, in any order.
//! - `OR(l, r)`: exactly one of `l` and `r` appears (has an object in the demonstration), and
//!   that one fits (our reading of "appear" for sub-rules).
//! - an object fits when it appears.
//!
//! A bad demonstration counts against a rule only when the rule covers all of its objects
//! (our reading: a rule over some objects cannot say whether an order of others happens). This
//! is needed to reproduce figure 9.3 at all: its ground truth's sub-rules `(AND 0 1)` and
//! `(THEN 2 3)` both fit the bad demonstration `(2, 1, 0, 3)` restricted to their objects, so
//! counted against them they would score at most `THRESH` and never enter the dictionary.
//!
//! Fitness (equation 9.1): `count_good * multiplier - count_bad * multiplier`, where
//! `count_good` / `count_bad` count the good / bad demonstrations the rule fits. The corrected
//! variant also counts as bad every good demonstration the rule *rejects* (the demonstration
//! has some of the rule's objects, and the rule does not fit it):
//! `(count_good - rejected_good - count_bad) * multiplier`.

use super::dictionary::{Dictionary, Entry, Rule};
use crate::learn::language::Op;

/// Which fitness the GA scores rules with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Fitness {
    /// Equations 9.1–9.3 exactly as written.
    #[default]
    AsWritten,
    /// As written, but a good demonstration that a rule rejects (it has some of the rule's
    /// objects and the rule does not fit it) counts as a bad one.
    Corrected,
}

/// A demonstration prepared for the assist functions: position of each object, or MAX.
pub(crate) struct Prepared {
    pos: [usize; 64],
    objects: u64,
}

impl Prepared {
    pub fn new(demo: &[u8]) -> Prepared {
        let mut pos = [usize::MAX; 64];
        let mut objects = 0;
        for (i, &o) in demo.iter().enumerate() {
            pos[o as usize] = i;
            objects |= 1u64 << o;
        }
        Prepared { pos, objects }
    }
}

/// What an entry looks like in one demonstration.
#[derive(Clone, Copy)]
struct Seen {
    fits: bool,
    present: bool,
    first: usize,
    last: usize,
}

fn see_entry(dict: &Dictionary, entry: usize, demo: &Prepared) -> Seen {
    match &dict.entries[entry] {
        Entry::Object(o) => {
            let p = demo.pos[*o as usize];
            let present = p != usize::MAX;
            Seen {
                fits: present,
                present,
                first: p,
                last: if present { p } else { 0 },
            }
        }
        Entry::Rule { rule, .. } => see_rule(dict, rule, demo),
    }
}

fn see_rule(dict: &Dictionary, rule: &Rule, demo: &Prepared) -> Seen {
    let l = see_entry(dict, rule.left, demo);
    let r = see_entry(dict, rule.right, demo);
    let no_duplicates = dict.objects_of_rule(rule).is_some();
    let fits = no_duplicates
        && match rule.op {
            Op::Then => l.fits && r.fits && l.last < r.first,
            Op::And => l.fits && r.fits,
            Op::Or => match (l.present, r.present) {
                (true, false) => l.fits,
                (false, true) => r.fits,
                _ => false,
            },
        };
    Seen {
        fits,
        present: l.present || r.present,
        first: l.first.min(r.first),
        last: l.last.max(r.last),
    }
}

/// Whether a rule fits one demonstration.
pub(crate) fn fits(dict: &Dictionary, rule: &Rule, demo: &Prepared) -> bool {
    see_rule(dict, rule, demo).fits
}

/// The fitness of a rule over the prepared good and bad demonstrations.
pub(crate) fn score(
    dict: &Dictionary,
    rule: &Rule,
    good: &[Prepared],
    bad: &[Prepared],
    variant: Fitness,
) -> i128 {
    let seen: Vec<Seen> = good.iter().map(|d| see_rule(dict, rule, d)).collect();
    let count_good = seen.iter().filter(|s| s.fits).count() as i128;
    let covered = dict.objects_of_rule(rule).unwrap_or(0);
    let mut count_bad = bad
        .iter()
        .filter(|d| d.objects & !covered == 0 && fits(dict, rule, d))
        .count() as i128;
    if variant == Fitness::Corrected {
        // A good demonstration the rule rejects: it has some of the rule's objects, and the
        // rule does not fit it. (One without any of them says nothing about the rule: under an
        // OR root, each good demonstration lacks the other branch's objects.)
        count_bad += seen.iter().filter(|s| s.present && !s.fits).count() as i128;
    }
    let multiplier = dict.multiplier_of_rule(rule);
    count_good.saturating_mul(multiplier) - count_bad.saturating_mul(multiplier)
}

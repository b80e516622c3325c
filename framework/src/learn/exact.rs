//! The exact learner: a consistent tree whenever one exists, the most specific first.
//!
//! ## The structure it uses
//!
//! Every object is a leaf once, so a goal node splits its objects into disjoint sets, one per
//! child, and for a set of objects `A` and the good demonstrations restricted to `A` only three
//! kinds of split can be the root of a subtree over `A`:
//!
//! - `OR`: every good demonstration lies inside one child. When the goods' *co-occurrence*
//!   graph over `A` (objects joined when some good demonstration has both) falls into several
//!   components, the root is the `OR` of the components. This is forced, not a guess: any tree
//!   accepting the goods can be cut down to its objects in each component, and the `OR` of the
//!   cut-down trees accepts the same goods, has a language no larger and rejects every bad
//!   demonstration the first tree rejected.
//! - `THEN` (`X` first, then the rest): every good touches both sides and places all of `X`
//!   before the rest. `X` is then down-closed under "some good has this object before that
//!   one"; the smallest such cut is the closure of the goods' first objects.
//! - `AND` (`X` and the rest, interleaved): every good touches both sides; nothing is said
//!   about order.
//!
//! A child's goods are the goods restricted to its objects; they must form an antichain of
//! object sets (a tree's executions never have one object set strictly inside another).
//!
//! A bad demonstration is rejected by a tree exactly when two of its objects are, in the tree,
//! either the two sides of an `OR` or the two sides of a `THEN` in the other order. So a bad
//! demonstration is caught at one node: at the node's own split (its objects spread over two
//! `OR` children, or against a `THEN`'s order), or inside one child. The search passes each
//! bad demonstration down to the only child that can still catch it, and checks the ones two
//! children could catch when both children are chosen.
//!
//! ## "Most specific": the definition
//!
//! A tree is *more specific* than another when its language (the set of complete executions)
//! is smaller: it accepts fewer executions that nobody demonstrated, and it rejects every
//! partial order the other rejects whenever its language is a subset of the other's. The
//! learner builds the tree from the root down and at every node tries the splits in this
//! order of specificity, returning the **first tree in that order** that accepts every good
//! and rejects every bad demonstration:
//!
//! 1. the `OR` of the co-occurrence components (forced, see above);
//! 2. otherwise, first the splits that add the fewest *new object sets*: the children of THEN
//!    and AND combine their choices freely, so a split between objects whose choices go
//!    together (the goods place `0 1` or `2 3`, never `0 3`) would accept combinations no good
//!    demonstration has;
//! 3. among those, `THEN` cuts before `AND` splits (`THEN` allows one order between its sides,
//!    the fewest possible), the finest cut (smallest first part) first;
//! 4. then `AND` splits: first the split into the components of the *consistent-order* graph
//!    (objects joined when some good has both and every good having both has them in the same
//!    order), so that no pair the goods always order alike is interleaved; then every other
//!    split, cutting the fewest consistently ordered pairs first, then the one with the fewest
//!    interleavings (`C(|A|, |X|)`), then by object ids. Listing every split costs
//!    `2^(|A|-1)`, so these are listed only when the search comes back to this node, and rank
//!    after the THEN cuts and the first AND split whatever their count of new object sets.
//!
//! When the goods' common order is series-parallel (for instance when every ordering of the
//! ground truth is demonstrated) the first choice at every node is the unique smallest tree
//! accepting the goods. When it is not (a "prime" set of objects: the goods order `a<b`, `c<b`,
//! `c<d` but no tree of THEN and AND orders exactly these), no tree is smallest, and the order
//! above is the documented tie-break. The result is printed in [canonical form](super::canonical)
//! (nested nodes of one kind flattened, `AND`/`OR` children sorted), so it is deterministic and
//! as compact as its language allows.
//!
//! ## Exactness and cost
//!
//! Every tree that accepts the goods is reachable by these splits (with `OR` taken where it is
//! forced), so when the search ends without a tree, none exists, and the learner says why
//! ([`LearnError::NoConsistentTree`]). The common case costs one pass down the tree
//! (polynomial); backtracking happens only when the most specific tree for the goods accepts
//! a bad demonstration. The search counts its steps and stops at a budget
//! ([`LearnError::BudgetExhausted`]); it never claims "no tree" unless it searched everything.

use super::demos::Demonstrations;
use super::language::Op;
use super::LearnError;
use crate::task::{Leaf, Node, Tree};
use std::collections::{HashMap, HashSet};
use std::rc::Rc;

/// A subproblem: objects, the root kind it may not have, the bad demonstrations to catch.
type Key = (Mask, Option<Op>, Vec<usize>);

type Mask = u64;

/// The exact learner, with its search budget.
#[derive(Debug, Clone, Copy)]
pub struct ExactLearner {
    budget: u64,
}

/// A learned tree and what it cost.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Learned {
    /// The tree, in canonical form, with object ids as bare leaves.
    pub tree: Tree,
    /// Search steps spent (split candidates tried).
    pub steps: u64,
}

impl Default for ExactLearner {
    fn default() -> Self {
        ExactLearner { budget: 20_000_000 }
    }
}

/// Learns with the default budget: see [`ExactLearner::learn`].
pub fn learn_exact(demos: &Demonstrations) -> Result<Learned, LearnError> {
    ExactLearner::default().learn(demos)
}

impl ExactLearner {
    /// A learner that gives up after `budget` search steps.
    pub fn with_budget(budget: u64) -> ExactLearner {
        ExactLearner { budget }
    }

    /// The first tree, in the order of specificity of the module docs, that accepts every good
    /// and rejects every bad demonstration; or why there is none.
    pub fn learn(&self, demos: &Demonstrations) -> Result<Learned, LearnError> {
        demos.check()?;
        let ids = demos.good_objects();
        if ids.len() > 64 {
            return Err(LearnError::TooManyObjects { count: ids.len() });
        }
        let index = |id: u32| ids.binary_search(&id).ok().map(|i| i as u8);
        let mut goods: Vec<Vec<u8>> = demos
            .good
            .iter()
            .map(|g| g.iter().filter_map(|&o| index(o)).collect())
            .collect();
        goods.sort();
        goods.dedup();
        check_goods(&goods, &ids)?;

        // Bad demonstrations that some tree might accept; the others need no work.
        let mut bads: Vec<Vec<u8>> = Vec::new();
        let mut numbers: Vec<usize> = Vec::new();
        for (i, bad) in demos.bad.iter().enumerate() {
            let letters: Option<Vec<u8>> = bad.iter().map(|&o| index(o)).collect();
            // An object no good demonstration has is in no execution: rejected already.
            let Some(letters) = letters else { continue };
            if letters.len() < 2 {
                return Err(LearnError::NoConsistentTree {
                    reason: format!(
                        "bad demonstration #{} {:?} names one object of the task, and every \
                         execution contains it",
                        i + 1,
                        bad
                    ),
                });
            }
            if let Some(j) = demos.good.iter().position(|g| restricts_to(g, bad)) {
                let what = if demos.good[j].len() == bad.len() {
                    "is".to_string()
                } else {
                    "is the restriction of".to_string()
                };
                return Err(LearnError::NoConsistentTree {
                    reason: format!(
                        "bad demonstration #{} {:?} {} good demonstration #{} {:?}",
                        i + 1,
                        bad,
                        what,
                        j + 1,
                        demos.good[j]
                    ),
                });
            }
            bads.push(letters);
            numbers.push(i + 1);
        }

        let all: Mask = full_mask(ids.len());
        let mut search = Search::new(&bads, &goods, self.budget);
        let must: Vec<usize> = (0..bads.len()).collect();
        let found = search.first(all, &goods, &must);
        let steps = search.steps;
        match found {
            Some(sub) => Ok(Learned {
                tree: Tree::new(super::canonical(&sub.to_node(&ids))),
                steps,
            }),
            None if search.incomplete => Err(LearnError::BudgetExhausted {
                budget: self.budget,
            }),
            None => {
                let mut goods_only = Search::new(&[], &goods, self.budget);
                match goods_only.first(all, &goods, &[]) {
                    None => Err(LearnError::NoTreeForGoods {
                        reason: "their object sets and orders cannot be split into THEN, AND \
                                 and OR children"
                            .into(),
                    }),
                    Some(sub) => {
                        let tree = super::canonical(&sub.to_node(&ids));
                        let accepted: Vec<String> = bads
                            .iter()
                            .zip(&numbers)
                            .filter(|(b, _)| !sub.rejects(b))
                            .map(|(_, n)| format!("#{n}"))
                            .collect();
                        Err(LearnError::NoConsistentTree {
                            reason: format!(
                                "every tree accepting the good demonstrations accepts some bad \
                                 one (the most specific, {tree}, accepts bad demonstration{} {})",
                                if accepted.len() == 1 { "" } else { "s" },
                                accepted.join(", ")
                            ),
                        })
                    }
                }
            }
        }
    }
}

/// Whether the good demonstration `good`, restricted to the objects of `bad`, equals `bad`.
fn restricts_to(good: &[u32], bad: &[u32]) -> bool {
    let kept: Vec<u32> = good.iter().copied().filter(|o| bad.contains(o)).collect();
    kept == bad
}

/// Goods whose object sets are nested cannot all be accepted.
fn check_goods(goods: &[Vec<u8>], ids: &[u32]) -> Result<(), LearnError> {
    let masks: Vec<Mask> = goods.iter().map(|g| mask_of(g)).collect();
    for (i, &a) in masks.iter().enumerate() {
        for &b in &masks[i + 1..] {
            if a != b && (a & b == a || a & b == b) {
                let (small, big) = if a & b == a { (a, b) } else { (b, a) };
                let names = |m: Mask| -> Vec<u32> { letters(m).map(|l| ids[l as usize]).collect() };
                return Err(LearnError::NoTreeForGoods {
                    reason: format!(
                        "one good demonstration places the objects {:?}, another {:?}, which \
                         include them; no execution of a tree places part of what another \
                         places",
                        names(small),
                        names(big)
                    ),
                });
            }
        }
    }
    Ok(())
}

fn full_mask(n: usize) -> Mask {
    if n >= 64 {
        Mask::MAX
    } else {
        (1u64 << n) - 1
    }
}

fn mask_of(word: &[u8]) -> Mask {
    word.iter().fold(0, |m, &l| m | (1u64 << l))
}

fn letters(mask: Mask) -> impl Iterator<Item = u8> {
    (0..64u8).filter(move |l| mask & (1u64 << l) != 0)
}

fn project(goods: &[Vec<u8>], mask: Mask) -> Vec<Vec<u8>> {
    let mut out: Vec<Vec<u8>> = goods
        .iter()
        .map(|g| {
            g.iter()
                .copied()
                .filter(|&l| mask & (1u64 << l) != 0)
                .collect()
        })
        .filter(|g: &Vec<u8>| !g.is_empty())
        .collect();
    out.sort();
    out.dedup();
    out
}

/// A subtree under construction, over object indices.
#[derive(Debug, Clone)]
enum Sub {
    Leaf(u8),
    Goal(Op, Vec<Sub>),
}

impl Sub {
    fn join(op: Op, a: Sub, b: Sub) -> Sub {
        let mut children = Vec::new();
        for part in [a, b] {
            match part {
                Sub::Goal(inner, kids) if inner == op => children.extend(kids),
                other => children.push(other),
            }
        }
        Sub::Goal(op, children)
    }

    fn to_node(&self, ids: &[u32]) -> Node {
        match self {
            Sub::Leaf(l) => Node::Leaf(Leaf::bare(ids[*l as usize].to_string())),
            Sub::Goal(op, kids) => {
                Node::goal(op.kind(), kids.iter().map(|k| k.to_node(ids)).collect())
            }
        }
    }

    /// Whether this subtree rejects the bad demonstration restricted to its objects.
    fn rejects(&self, bad: &[u8]) -> bool {
        let mut pos = [usize::MAX; 64];
        for (i, &l) in bad.iter().enumerate() {
            pos[l as usize] = i;
        }
        !self.fits(&pos).3
    }

    /// (count, first, last, fits) of the bad demonstration's objects in this subtree.
    fn fits(&self, pos: &[usize; 64]) -> (usize, usize, usize, bool) {
        match self {
            Sub::Leaf(l) => {
                let p = pos[*l as usize];
                if p == usize::MAX {
                    (0, usize::MAX, 0, true)
                } else {
                    (1, p, p, true)
                }
            }
            Sub::Goal(op, kids) => {
                let seen: Vec<_> = kids.iter().map(|k| k.fits(pos)).collect();
                let count = seen.iter().map(|s| s.0).sum();
                let first = seen.iter().map(|s| s.1).min().unwrap_or(usize::MAX);
                let last = seen.iter().map(|s| s.2).max().unwrap_or(0);
                let present: Vec<_> = seen.iter().filter(|s| s.0 > 0).collect();
                let ok = present.iter().all(|s| s.3)
                    && match op {
                        Op::Or => present.len() <= 1,
                        Op::And => true,
                        Op::Then => present.windows(2).all(|w| w[0].2 < w[1].1),
                    };
                (count, first, last, ok)
            }
        }
    }
}

#[derive(PartialEq, Eq)]
enum Flow {
    Go,
    Stop,
}

/// The depth-first search over splits, in the order of specificity.
struct Search<'b> {
    bads: &'b [Vec<u8>],
    steps: u64,
    budget: u64,
    /// Set when a candidate was skipped (budget, or too many objects to list every split).
    incomplete: bool,
    /// Subproblems searched to the end without a single tree.
    failed: HashSet<Key>,
    /// `after[u]`: the objects some good demonstration places after `u`.
    after: [Mask; 64],
    /// The listed AND splits of each object set (listing costs `2^(|A|-1)`).
    listed: HashMap<Mask, (Rc<Vec<Mask>>, bool)>,
}

/// The objects of one child, its goods, and the bad demonstrations it alone can catch.
struct Part {
    mask: Mask,
    goods: Vec<Vec<u8>>,
    must: Vec<usize>,
}

impl<'b> Search<'b> {
    fn new(bads: &'b [Vec<u8>], goods: &[Vec<u8>], budget: u64) -> Search<'b> {
        let mut after = [0u64; 64];
        for g in goods {
            let mut later = 0u64;
            for &l in g.iter().rev() {
                after[l as usize] |= later;
                later |= 1u64 << l;
            }
        }
        Search {
            after,
            bads,
            steps: 0,
            budget,
            incomplete: false,
            failed: HashSet::new(),
            listed: HashMap::new(),
        }
    }

    fn first(&mut self, a: Mask, goods: &[Vec<u8>], must: &[usize]) -> Option<Sub> {
        let mut found = None;
        self.each(a, None, goods, must, &mut |_, sub| {
            found = Some(sub);
            Flow::Stop
        });
        found
    }

    /// Whether some tree over `a` accepting the goods could reject bad demonstration `b`: it
    /// needs two of its objects in `a` that it orders in a way no good demonstration does
    /// (a THEN the other way round, or an OR between objects never placed together).
    fn catchable(&self, b: usize, a: Mask) -> bool {
        let bad = &self.bads[b];
        let mut earlier = 0u64;
        for &l in bad {
            if a & (1u64 << l) == 0 {
                continue;
            }
            // An earlier object u with no good placing u before l.
            if letters(earlier).any(|u| self.after[u as usize] & (1u64 << l) == 0) {
                return true;
            }
            earlier |= 1u64 << l;
        }
        false
    }

    fn tick(&mut self, n: u64) -> bool {
        self.steps += n;
        if self.steps > self.budget {
            self.incomplete = true;
            false
        } else {
            true
        }
    }

    /// Calls `f` with every subtree over `a` that accepts `goods` and catches the bad
    /// demonstrations `must`, most specific first, until `f` says stop. `forbid`: a root kind
    /// left out because the caller's split already covers it (the first child of a THEN is
    /// not a THEN, the first child of an AND not an AND: the same trees come by a smaller
    /// split). Subproblems that yield nothing are remembered.
    fn each(
        &mut self,
        a: Mask,
        forbid: Option<Op>,
        goods: &[Vec<u8>],
        must: &[usize],
        f: &mut dyn FnMut(&mut Self, Sub) -> Flow,
    ) -> Flow {
        let mut key_must = must.to_vec();
        key_must.sort_unstable();
        let key: Key = (a, forbid, key_must);
        if self.failed.contains(&key) {
            return Flow::Go;
        }
        let mut produced = false;
        let flow = self.each_uncached(a, forbid, goods, must, &mut |s, sub| {
            produced = true;
            f(s, sub)
        });
        if flow == Flow::Go && !produced {
            self.failed.insert(key);
        }
        flow
    }

    fn each_uncached(
        &mut self,
        a: Mask,
        forbid: Option<Op>,
        goods: &[Vec<u8>],
        must: &[usize],
        f: &mut dyn FnMut(&mut Self, Sub) -> Flow,
    ) -> Flow {
        if !self.tick(1) {
            return Flow::Stop;
        }
        if must.iter().any(|&b| !self.catchable(b, a)) {
            return Flow::Go;
        }
        if a.count_ones() == 1 {
            if !must.is_empty() {
                return Flow::Go;
            }
            return f(self, Sub::Leaf(a.trailing_zeros() as u8));
        }
        let components = components(a, goods);
        if components.len() > 1 {
            return self.or_of(&components, goods, must, f);
        }
        // Candidates keyed by (new object sets, THEN before AND, rank within the kind).
        let mut eager: Vec<(u64, u8, usize, Op, Mask)> = then_cuts(a, goods)
            .into_iter()
            .enumerate()
            .map(|(i, x)| (new_sets(goods, x, a & !x), 0, i, Op::Then, x))
            .collect();
        let (first, k_graph) = and_first_split(a, goods);
        if let Some(x) = first {
            eager.push((new_sets(goods, x, a & !x), 1, 0, Op::And, x));
        }
        eager.sort_unstable_by_key(|c| (c.0, c.1, c.2));
        for &(_, _, _, op, x) in &eager {
            if Some(op) == forbid {
                continue;
            }
            if !self.tick(1) || self.split(op, a, x, goods, must, f) == Flow::Stop {
                return Flow::Stop;
            }
        }
        if forbid != Some(Op::And) {
            let mut rest = Vec::new();
            if !self.and_splits_into(a, goods, first, &k_graph, &mut rest) {
                return Flow::Stop;
            }
            rest.sort_unstable_by_key(|c| (c.0, c.1, c.2));
            for &(_, _, _, op, x) in &rest {
                if Some(op) == forbid {
                    break;
                }
                if !self.tick(1) || self.split(op, a, x, goods, must, f) == Flow::Stop {
                    return Flow::Stop;
                }
            }
        }
        Flow::Go
    }

    /// Appends the AND splits other than `first`, keyed like the others; false when the
    /// budget ran out.
    fn and_splits_into(
        &mut self,
        a: Mask,
        goods: &[Vec<u8>],
        first: Option<Mask>,
        k_graph: &[Mask; 64],
        out: &mut Vec<(u64, u8, usize, Op, Mask)>,
    ) -> bool {
        let (rest, complete) = match self.listed.get(&a) {
            Some((rest, complete)) => (Rc::clone(rest), *complete),
            None => {
                let (rest, complete) = and_other_splits(a, goods, first, k_graph);
                if !self.tick(rest.len() as u64) {
                    return false;
                }
                let rest = Rc::new(rest);
                self.listed.insert(a, (Rc::clone(&rest), complete));
                (rest, complete)
            }
        };
        if !complete {
            self.incomplete = true;
        }
        out.extend(rest.iter().enumerate().map(|(i, &x)| (0, 2, i, Op::And, x)));
        true
    }

    /// The forced OR over co-occurrence components.
    fn or_of(
        &mut self,
        components: &[Mask],
        goods: &[Vec<u8>],
        must: &[usize],
        f: &mut dyn FnMut(&mut Self, Sub) -> Flow,
    ) -> Flow {
        let mut parts: Vec<Part> = components
            .iter()
            .map(|&c| Part {
                mask: c,
                goods: goods
                    .iter()
                    .filter(|g| mask_of(g) & c != 0)
                    .cloned()
                    .collect(),
                must: Vec::new(),
            })
            .collect();
        for &b in must {
            let bm = mask_of(&self.bads[b]);
            let touched: Vec<usize> = (0..parts.len())
                .filter(|&i| parts[i].mask & bm != 0)
                .collect();
            if let [only] = touched.as_slice() {
                // Within one child: only that child can catch it.
                if !self.catchable(b, parts[*only].mask) {
                    return Flow::Go;
                }
                parts[*only].must.push(b);
            }
            // Spread over two children: the OR catches it.
        }
        let mut chosen = Vec::with_capacity(parts.len());
        self.product(&parts, &mut chosen, f)
    }

    fn product(
        &mut self,
        parts: &[Part],
        chosen: &mut Vec<Sub>,
        f: &mut dyn FnMut(&mut Self, Sub) -> Flow,
    ) -> Flow {
        let Some(part) = parts.get(chosen.len()) else {
            return f(self, Sub::Goal(Op::Or, chosen.clone()));
        };
        self.each(part.mask, None, &part.goods, &part.must, &mut |s, sub| {
            chosen.push(sub);
            let flow = s.product(parts, chosen, f);
            chosen.pop();
            flow
        })
    }

    /// THEN (x first) or AND over `x` and the rest of `a`.
    fn split(
        &mut self,
        op: Op,
        a: Mask,
        x: Mask,
        goods: &[Vec<u8>],
        must: &[usize],
        f: &mut dyn FnMut(&mut Self, Sub) -> Flow,
    ) -> Flow {
        let y = a & !x;
        let mut must_x = Vec::new();
        let mut must_y = Vec::new();
        let mut either = Vec::new();
        for &b in must {
            let bad = &self.bads[b];
            if op == Op::Then && reversed_across(bad, x, y) {
                continue;
            }
            match (self.catchable(b, x), self.catchable(b, y)) {
                (false, false) => return Flow::Go,
                (true, false) => must_x.push(b),
                (false, true) => must_y.push(b),
                (true, true) => either.push(b),
            }
        }
        let goods_x = project(goods, x);
        let goods_y = project(goods, y);
        if !antichain(&goods_x) || !antichain(&goods_y) {
            return Flow::Go;
        }
        self.each(x, Some(op), &goods_x, &must_x, &mut |s, tx| {
            let mut must_y = must_y.clone();
            for &b in &either {
                if !tx.rejects(&s.bads[b]) {
                    must_y.push(b);
                }
            }
            s.each(y, None, &goods_y, &must_y, &mut |s2, ty| {
                f(s2, Sub::join(op, tx.clone(), ty))
            })
        })
    }
}

/// Whether the bad demonstration has an object of `y` before an object of `x`.
fn reversed_across(bad: &[u8], x: Mask, y: Mask) -> bool {
    let mut seen_y = false;
    for &l in bad {
        if x & (1u64 << l) != 0 {
            if seen_y {
                return true;
            }
        } else if y & (1u64 << l) != 0 {
            seen_y = true;
        }
    }
    false
}

/// How many object sets a split adds that no good demonstration has: the children's sets
/// combine freely under THEN and AND, so a split that separates objects whose choices go
/// together (`0 1` or `2 3`, never `0 3`) allows new combinations.
fn new_sets(goods: &[Vec<u8>], x: Mask, y: Mask) -> u64 {
    let mut fx: Vec<Mask> = Vec::new();
    let mut fy: Vec<Mask> = Vec::new();
    let mut pairs: Vec<(Mask, Mask)> = Vec::new();
    for g in goods {
        let m = mask_of(g);
        fx.push(m & x);
        fy.push(m & y);
        pairs.push((m & x, m & y));
    }
    for v in [&mut fx, &mut fy] {
        v.sort_unstable();
        v.dedup();
    }
    pairs.sort_unstable();
    pairs.dedup();
    (fx.len() as u64 * fy.len() as u64).saturating_sub(pairs.len() as u64)
}

/// No object set of one good strictly inside another's.
fn antichain(goods: &[Vec<u8>]) -> bool {
    let mut masks: Vec<Mask> = goods.iter().map(|g| mask_of(g)).collect();
    masks.sort_unstable();
    masks.dedup();
    masks
        .iter()
        .all(|&m| masks.iter().all(|&o| o == m || o & m != m))
}

/// The components of the co-occurrence graph of `a`, ordered by smallest object.
fn components(a: Mask, goods: &[Vec<u8>]) -> Vec<Mask> {
    let mut comps: Vec<Mask> = Vec::new();
    for g in goods {
        let m = mask_of(g) & a;
        if m == 0 {
            continue;
        }
        absorb(&mut comps, m);
    }
    let covered = comps.iter().fold(0, |acc, &c| acc | c);
    for l in letters(a & !covered) {
        comps.push(1u64 << l);
    }
    comps.sort_unstable_by_key(|c| c.trailing_zeros());
    comps
}

/// For each object, the objects some good places before it (within `a`).
fn predecessors(goods: &[Vec<u8>]) -> [Mask; 64] {
    let mut pred = [0u64; 64];
    for g in goods {
        let mut before = 0u64;
        for &l in g {
            pred[l as usize] |= before;
            before |= 1u64 << l;
        }
    }
    pred
}

fn close_down(mut x: Mask, pred: &[Mask; 64]) -> Mask {
    loop {
        let next = letters(x).fold(x, |m, l| m | pred[l as usize]);
        if next == x {
            return x;
        }
        x = next;
    }
}

/// Every valid THEN cut of `a` (first part `x`), the smallest first, then by size.
fn then_cuts(a: Mask, goods: &[Vec<u8>]) -> Vec<Mask> {
    let pred = predecessors(goods);
    let firsts = goods.iter().fold(0u64, |m, g| m | (1u64 << g[0]));
    let smallest = close_down(firsts, &pred);
    let valid = |x: Mask| x != a && goods.iter().all(|g| mask_of(g) & !x != 0);
    if !valid(smallest) {
        return Vec::new();
    }
    let mut seen: HashSet<Mask> = HashSet::new();
    let mut out = vec![smallest];
    seen.insert(smallest);
    let mut i = 0;
    while i < out.len() && out.len() < 4096 {
        let x = out[i];
        for l in letters(a & !x) {
            let bigger = close_down(x | (1u64 << l), &pred);
            if valid(bigger) && seen.insert(bigger) {
                out.push(bigger);
            }
        }
        i += 1;
    }
    out[1..].sort_unstable_by_key(|&x| (x.count_ones(), x));
    out
}

/// Pairs some good has together, and every such good orders the same way.
fn consistent_pairs(a: Mask, goods: &[Vec<u8>]) -> [Mask; 64] {
    let mut before = [0u64; 64]; // before[x]: objects placed after x in some good
    let mut after = [0u64; 64];
    for g in goods {
        for (i, &p) in g.iter().enumerate() {
            for &q in &g[i + 1..] {
                before[p as usize] |= 1u64 << q;
                after[q as usize] |= 1u64 << p;
            }
        }
    }
    let mut k = [0u64; 64];
    for x in letters(a) {
        let xi = x as usize;
        let both = before[xi] & after[xi];
        k[xi] = (before[xi] | after[xi]) & !both & a;
    }
    k
}

/// Adds `m` to disjoint `parts`, merging it with every part it overlaps, so the parts stay
/// disjoint (the connected components of the sets added so far).
fn absorb(parts: &mut Vec<Mask>, mut m: Mask) {
    let mut i = 0;
    while i < parts.len() {
        if parts[i] & m != 0 {
            m |= parts.swap_remove(i);
        } else {
            i += 1;
        }
    }
    parts.push(m);
}

/// The AND split along the consistent-order graph's components, merged until every good
/// touches every part; `x` is the part holding the smallest object.
fn and_first_split(a: Mask, goods: &[Vec<u8>]) -> (Option<Mask>, [Mask; 64]) {
    let k = consistent_pairs(a, goods);
    let mut parts: Vec<Mask> = Vec::new();
    for x in letters(a) {
        absorb(&mut parts, (1u64 << x) | k[x as usize]);
    }
    let cooccur = |p: Mask, q: Mask| {
        goods
            .iter()
            .any(|g| mask_of(g) & p != 0 && mask_of(g) & q != 0)
    };
    loop {
        if parts.len() < 2 {
            return (None, k);
        }
        let missing = parts.iter().enumerate().find_map(|(i, &p)| {
            goods
                .iter()
                .find(|g| mask_of(g) & p == 0)
                .map(|g| (i, mask_of(g)))
        });
        let Some((i, g)) = missing else { break };
        let p = parts.swap_remove(i);
        // Merge with the parts the good uses that hold an alternative of p (an object never
        // placed with p's), or with all of them.
        let alternatives: Vec<usize> = (0..parts.len())
            .filter(|&j| parts[j] & g != 0)
            .filter(|&j| {
                letters(parts[j]).any(|z| letters(p).any(|q| !cooccur(1u64 << z, 1u64 << q)))
            })
            .collect();
        let chosen: Vec<usize> = if alternatives.is_empty() {
            (0..parts.len()).filter(|&j| parts[j] & g != 0).collect()
        } else {
            alternatives
        };
        let mut merged = p;
        for &j in chosen.iter().rev() {
            merged |= parts.swap_remove(j);
        }
        parts.push(merged);
    }
    let low = a & a.wrapping_neg();
    let x = parts.iter().copied().find(|&p| p & low != 0);
    (x, k)
}

/// Every other valid AND split (`x` holds the smallest object), in the documented order.
/// The second value is false when `a` is too large to list every split.
fn and_other_splits(
    a: Mask,
    goods: &[Vec<u8>],
    first: Option<Mask>,
    k: &[Mask; 64],
) -> (Vec<Mask>, bool) {
    let low = a & a.wrapping_neg();
    let others: Vec<u8> = letters(a & !low).collect();
    let n = a.count_ones() as usize;
    let masks: Vec<Mask> = goods.iter().map(|g| mask_of(g)).collect();
    let valid = |x: Mask| {
        let y = a & !x;
        y != 0 && masks.iter().all(|&g| g & x != 0 && g & y != 0)
    };
    let mut out: Vec<(u32, u128, Mask)> = Vec::new();
    let complete = others.len() <= 22;
    let push = |x: Mask, out: &mut Vec<(u32, u128, Mask)>| {
        if Some(x) == first || !valid(x) {
            return;
        }
        let y = a & !x;
        let cut: u32 = letters(x).map(|l| (k[l as usize] & y).count_ones()).sum();
        let size = x.count_ones() as usize;
        out.push((cut, binomial(n, size), x));
    };
    if complete {
        for bits in 0..(1u64 << others.len()) {
            let mut x = low;
            for (i, &l) in others.iter().enumerate() {
                if bits & (1u64 << i) != 0 {
                    x |= 1u64 << l;
                }
            }
            push(x, &mut out);
        }
    } else {
        // Too many to list: the splits that take one or two objects aside.
        for (i, &p) in others.iter().enumerate() {
            push(a & !(1u64 << p), &mut out);
            push(low | (1u64 << p), &mut out);
            for &q in &others[i + 1..] {
                push(a & !(1u64 << p) & !(1u64 << q), &mut out);
                push(low | (1u64 << p) | (1u64 << q), &mut out);
            }
        }
        out.sort_unstable();
        out.dedup();
    }
    out.sort_unstable();
    (out.into_iter().map(|(_, _, x)| x).collect(), complete)
}

fn binomial(n: usize, k: usize) -> u128 {
    let k = k.min(n - k);
    (0..k).fold(1u128, |r, i| r * (n - i) as u128 / (i as u128 + 1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::{equivalent, Language};

    fn learn(good: &[&[u32]], bad: &[&[u32]]) -> Result<Learned, LearnError> {
        learn_exact(&Demonstrations::new(
            good.iter().map(|g| g.to_vec()).collect(),
            bad.iter().map(|b| b.to_vec()).collect(),
        ))
    }

    #[test]
    fn figure_9_2_and_root() {
        let figure = crate::learn::sample::figure_9_2();
        let learned = learn_exact(&figure.demos).unwrap();
        assert!(equivalent(&learned.tree, &figure.truth), "{}", learned.tree);
    }

    #[test]
    fn figure_9_3_or_root() {
        let learned = learn(&[&[0, 1], &[2, 3], &[1, 0]], &[&[2, 1, 0, 3]]).unwrap();
        assert_eq!(learned.tree.to_string(), "(OR (AND 0 1) (THEN 2 3))");
    }

    #[test]
    fn backtracks_to_reject_a_bad_order() {
        // The goods order a<b, c<b, c<d (0<1, 2<1, 2<3): no tree orders exactly that. The
        // first choice interleaves 0 and 1; the bad demonstration (1, 0) forbids that.
        let goods: &[&[u32]] = &[
            &[0, 2, 1, 3],
            &[0, 2, 3, 1],
            &[2, 0, 1, 3],
            &[2, 0, 3, 1],
            &[2, 3, 0, 1],
        ];
        let free = learn(goods, &[]).unwrap();
        let bad: &[u32] = &[1, 0];
        let words: Vec<String> = bad.iter().map(u32::to_string).collect();
        let strict = learn(goods, &[bad]).unwrap();
        let l = Language::of(&strict.tree).unwrap();
        assert!(!l.fits_partial(&words), "{}", strict.tree);
        for g in goods {
            let w: Vec<String> = g.iter().map(u32::to_string).collect();
            assert!(l.accepts(&w), "{} rejects {g:?}", strict.tree);
        }
        assert!(
            Language::of(&free.tree).unwrap().fits_partial(&words),
            "{}",
            free.tree
        );
    }

    #[test]
    fn says_when_no_tree_exists() {
        let e = learn(&[&[0, 1]], &[&[0, 1]]).unwrap_err();
        assert!(matches!(e, LearnError::NoConsistentTree { .. }), "{e}");
        assert!(e.to_string().contains("#1"), "{e}");
        let e = learn(&[&[0, 1, 2]], &[&[0, 2]]).unwrap_err();
        assert!(e.to_string().contains("restriction"), "{e}");
        let e = learn(&[&[0, 1], &[0]], &[]).unwrap_err();
        assert!(matches!(e, LearnError::NoTreeForGoods { .. }), "{e}");
        let e = learn(&[&[0, 1, 0]], &[]).unwrap_err();
        assert!(matches!(e, LearnError::RepeatedObject { .. }), "{e}");
        // Every pair is good in both orders, so only (AND 0 1 2) accepts the goods.
        let e = learn(&[&[0, 1, 2], &[2, 1, 0]], &[&[0, 2, 1]]).unwrap_err();
        assert!(matches!(e, LearnError::NoConsistentTree { .. }), "{e}");
        assert!(learn(&[], &[]).is_err());
    }

    #[test]
    fn bad_objects_outside_the_task_need_nothing() {
        let learned = learn(&[&[0, 1], &[1, 0]], &[&[7, 0]]).unwrap();
        assert_eq!(learned.tree.to_string(), "(AND 0 1)");
    }

    #[test]
    fn single_demonstration_is_a_sequence() {
        let learned = learn(&[&[3, 1, 2]], &[]).unwrap();
        assert_eq!(learned.tree.to_string(), "(THEN 3 1 2)");
        let one = learn(&[&[5]], &[]).unwrap();
        assert_eq!(one.tree.to_string(), "5");
    }
}

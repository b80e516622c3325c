//! The language of a learned tree, and the checks built on it.
//!
//! A learned tree's leaves are objects, each named once; its goal nodes are `THEN`, `AND` and
//! `OR`. Its *language* is the set of its complete executions, as sequences of objects:
//!
//! - a leaf `x`: the one sequence `x`;
//! - `THEN c1 .. cn`: an execution of `c1`, then one of `c2`, …;
//! - `AND c1 .. cn`: one execution of every child, interleaved in any way (a shuffle);
//! - `OR c1 .. cn`: an execution of exactly one child.
//!
//! Because the children of a node have disjoint objects, a sequence `w` is in the language of
//! a node exactly when its restriction to each child is in that child's language and the node's
//! own rule holds between the children (`THEN`: every object of child i before any of child
//! i+1; `OR`: only one child's objects appear). That makes [`Language::accepts`] linear in the
//! size of the tree plus the length of the sequence.
//!
//! A partial sequence `d` (a bad demonstration) *fits* a tree when some complete execution,
//! restricted to the objects of `d`, equals `d` ([`Language::fits_partial`]): the same
//! recursion, where children without objects of `d` are simply absent (every child has some
//! execution, and its restriction to no objects is empty).
//!
//! The [`canonical`] form flattens nested nodes of the same kind (`(THEN a (THEN b c))` is
//! `(THEN a b c)`) and sorts the children of `AND` and `OR` (which commute). Two learned trees
//! have the same language exactly when their canonical forms are equal ([`equivalent`]).

use crate::task::{GoalKind, Leaf, Node, Tree};
use std::cmp::Ordering;
use std::collections::HashMap;
use thiserror::Error;

/// A tree that has no language in the sense of this module.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum LanguageError {
    /// A goal kind other than THEN, AND and OR (WHILE or a custom kind).
    #[error("`{0}` nodes have no language here: learned trees use THEN, AND and OR only")]
    UnsupportedGoal(String),
    /// The same object names two leaves.
    #[error("object `{0}` is the object of more than one leaf")]
    RepeatedObject(String),
    /// A goal node without children.
    #[error("a `{0}` node has no children")]
    EmptyGoal(String),
}

/// The three goal kinds of learned trees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Op {
    Then,
    And,
    Or,
}

impl Op {
    pub(crate) fn kind(self) -> GoalKind {
        match self {
            Op::Then => GoalKind::Then,
            Op::And => GoalKind::And,
            Op::Or => GoalKind::Or,
        }
    }
}

/// A tree compiled for language checks: objects are numbered in the order first named.
#[derive(Debug, Clone)]
pub struct Language {
    objects: Vec<String>,
    index: HashMap<String, usize>,
    root: Compiled,
}

#[derive(Debug, Clone)]
enum Compiled {
    Leaf(usize),
    Goal(Op, Vec<Compiled>),
}

/// What a node sees of one sequence: how many of its objects appear, where the first and last
/// of them stand, and whether the restriction is acceptable.
#[derive(Clone, Copy)]
struct Seen {
    count: usize,
    first: usize,
    last: usize,
    ok: bool,
}

impl Language {
    /// Compiles a learned tree; fails on WHILE or custom nodes and on repeated objects.
    pub fn of(tree: &Tree) -> Result<Language, LanguageError> {
        let mut objects = Vec::new();
        let mut index = HashMap::new();
        let root = compile(&tree.root, &mut objects, &mut index)?;
        Ok(Language {
            objects,
            index,
            root,
        })
    }

    /// The objects of the tree, in the order first named.
    pub fn objects(&self) -> &[String] {
        &self.objects
    }

    /// Positions of the sequence's objects, or `None` when it names an object twice or one
    /// the tree does not have.
    fn positions<S: AsRef<str>>(&self, seq: &[S]) -> Option<Vec<usize>> {
        let mut pos = vec![usize::MAX; self.objects.len()];
        for (i, s) in seq.iter().enumerate() {
            let &k = self.index.get(s.as_ref())?;
            if pos[k] != usize::MAX {
                return None;
            }
            pos[k] = i;
        }
        Some(pos)
    }

    /// Whether `seq` is a complete execution of the tree (linear time).
    pub fn accepts<S: AsRef<str>>(&self, seq: &[S]) -> bool {
        match self.positions(seq) {
            Some(pos) => {
                let seen = see(&self.root, &pos, true);
                seen.ok && seen.count == seq.len()
            }
            None => false,
        }
    }

    /// Whether some complete execution, restricted to the objects of `seq`, equals `seq`
    /// (linear time). A tree *rejects* a bad demonstration when this is false.
    pub fn fits_partial<S: AsRef<str>>(&self, seq: &[S]) -> bool {
        match self.positions(seq) {
            Some(pos) => see(&self.root, &pos, false).ok,
            None => false,
        }
    }

    /// How many complete executions the tree has (saturating at `u128::MAX`).
    pub fn size(&self) -> u128 {
        counts(&self.root)
            .iter()
            .fold(0u128, |a, &c| a.saturating_add(c))
    }
}

fn compile(
    node: &Node,
    objects: &mut Vec<String>,
    index: &mut HashMap<String, usize>,
) -> Result<Compiled, LanguageError> {
    match node {
        Node::Leaf(leaf) => {
            if index.contains_key(&leaf.object) {
                return Err(LanguageError::RepeatedObject(leaf.object.clone()));
            }
            index.insert(leaf.object.clone(), objects.len());
            objects.push(leaf.object.clone());
            Ok(Compiled::Leaf(objects.len() - 1))
        }
        Node::Goal(goal) => {
            let op = match goal.kind {
                GoalKind::Then => Op::Then,
                GoalKind::And => Op::And,
                GoalKind::Or => Op::Or,
                ref other => return Err(LanguageError::UnsupportedGoal(other.head().into())),
            };
            if goal.children.is_empty() {
                return Err(LanguageError::EmptyGoal(goal.kind.head().into()));
            }
            let children = goal
                .children
                .iter()
                .map(|c| compile(c, objects, index))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(Compiled::Goal(op, children))
        }
    }
}

/// One bottom-up pass. `complete`: every child of THEN/AND must appear (membership); otherwise
/// absent children are allowed (partial fit).
fn see(node: &Compiled, pos: &[usize], complete: bool) -> Seen {
    match node {
        Compiled::Leaf(k) => {
            let p = pos[*k];
            if p == usize::MAX {
                Seen {
                    count: 0,
                    first: usize::MAX,
                    last: 0,
                    ok: !complete,
                }
            } else {
                Seen {
                    count: 1,
                    first: p,
                    last: p,
                    ok: true,
                }
            }
        }
        Compiled::Goal(op, children) => {
            let seen: Vec<Seen> = children.iter().map(|c| see(c, pos, complete)).collect();
            let count = seen.iter().map(|s| s.count).sum();
            let first = seen.iter().map(|s| s.first).min().unwrap_or(usize::MAX);
            let last = seen.iter().map(|s| s.last).max().unwrap_or(0);
            let present: Vec<&Seen> = seen.iter().filter(|s| s.count > 0).collect();
            let ok = match op {
                Op::Or => match present.as_slice() {
                    [] => !complete,
                    [one] => one.ok,
                    _ => false,
                },
                Op::And | Op::Then => {
                    let children_ok = if complete {
                        seen.iter().all(|s| s.ok && s.count > 0)
                    } else {
                        present.iter().all(|s| s.ok)
                    };
                    let ordered =
                        *op == Op::And || present.windows(2).all(|w| w[0].last < w[1].first);
                    children_ok && ordered
                }
            };
            Seen {
                count,
                first,
                last,
                ok,
            }
        }
    }
}

/// Number of complete executions by length.
fn counts(node: &Compiled) -> Vec<u128> {
    match node {
        Compiled::Leaf(_) => vec![0, 1],
        Compiled::Goal(op, children) => {
            let mut acc: Option<Vec<u128>> = None;
            for child in children {
                let c = counts(child);
                acc = Some(match acc {
                    None => c,
                    Some(a) => combine(*op, &a, &c),
                });
            }
            acc.unwrap_or_default()
        }
    }
}

fn combine(op: Op, a: &[u128], b: &[u128]) -> Vec<u128> {
    match op {
        Op::Or => {
            let mut out = vec![0u128; a.len().max(b.len())];
            for (i, v) in a.iter().enumerate() {
                out[i] = out[i].saturating_add(*v);
            }
            for (i, v) in b.iter().enumerate() {
                out[i] = out[i].saturating_add(*v);
            }
            out
        }
        Op::Then | Op::And => {
            let mut out = vec![0u128; a.len() + b.len()];
            for (i, x) in a.iter().enumerate() {
                for (j, y) in b.iter().enumerate() {
                    if *x == 0 || *y == 0 {
                        continue;
                    }
                    let ways = if op == Op::And { binomial(i + j, i) } else { 1 };
                    let v = x.saturating_mul(*y).saturating_mul(ways);
                    out[i + j] = out[i + j].saturating_add(v);
                }
            }
            out
        }
    }
}

fn binomial(n: usize, k: usize) -> u128 {
    let k = k.min(n - k);
    let mut r: u128 = 1;
    for i in 0..k {
        // r * (n - i) / (i + 1) stays an integer at every step.
        r = match r.checked_mul((n - i) as u128) {
            Some(v) => v / (i as u128 + 1),
            None => return u128::MAX,
        };
    }
    r
}

/// The canonical form of a learned tree's node: nested nodes of the same kind flattened, the
/// children of AND and OR sorted (by their smallest object, numbers in numeric order), THEN
/// children kept in order. Leaves keep their verb and target. Equal canonical forms mean equal
/// languages, and (for trees of THEN, AND and OR over distinct objects) the converse holds.
pub fn canonical(node: &Node) -> Node {
    match node {
        Node::Leaf(_) => node.clone(),
        Node::Goal(goal) => {
            let mut children = Vec::with_capacity(goal.children.len());
            for child in &goal.children {
                let c = canonical(child);
                let same = matches!(goal.kind, GoalKind::Then | GoalKind::And | GoalKind::Or)
                    && c.kind() == Some(&goal.kind);
                match c {
                    Node::Goal(inner) if same => children.extend(inner.children),
                    other => children.push(other),
                }
            }
            if matches!(goal.kind, GoalKind::And | GoalKind::Or) {
                children.sort_by(compare_nodes);
            }
            if children.len() == 1 && matches!(goal.kind, GoalKind::Then | GoalKind::And) {
                if let Some(only) = children.pop() {
                    return only;
                }
            }
            Node::goal(goal.kind.clone(), children)
        }
    }
}

/// Whether two learned trees have the same language (compares canonical forms).
pub fn equivalent(a: &Tree, b: &Tree) -> bool {
    canonical(&a.root) == canonical(&b.root)
}

fn compare_nodes(a: &Node, b: &Node) -> Ordering {
    let (ka, kb) = (smallest_object(a), smallest_object(b));
    compare_objects(&ka, &kb).then_with(|| a.to_string().cmp(&b.to_string()))
}

fn smallest_object(node: &Node) -> String {
    let mut best: Option<String> = None;
    let mut stack = vec![node];
    while let Some(n) = stack.pop() {
        match n {
            Node::Leaf(Leaf { object, .. }) => {
                if best
                    .as_ref()
                    .is_none_or(|b| compare_objects(object, b) == Ordering::Less)
                {
                    best = Some(object.clone());
                }
            }
            Node::Goal(g) => stack.extend(g.children.iter()),
        }
    }
    best.unwrap_or_default()
}

/// Numbers in numeric order, before words; words in text order.
pub(crate) fn compare_objects(a: &str, b: &str) -> Ordering {
    match (a.parse::<u64>(), b.parse::<u64>()) {
        (Ok(x), Ok(y)) => x.cmp(&y),
        (Ok(_), Err(_)) => Ordering::Less,
        (Err(_), Ok(_)) => Ordering::Greater,
        (Err(_), Err(_)) => a.cmp(b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::parse;

    fn lang(text: &str) -> Language {
        Language::of(&parse(text).unwrap()).unwrap()
    }

    #[test]
    fn membership_follows_the_semantics() {
        let l = lang("(THEN 0 (AND 1 2) (OR 3 4))");
        assert!(l.accepts(&["0", "1", "2", "3"]));
        assert!(l.accepts(&["0", "2", "1", "4"]));
        assert!(!l.accepts(&["1", "0", "2", "3"]), "THEN order");
        assert!(!l.accepts(&["0", "1", "2", "3", "4"]), "both OR children");
        assert!(!l.accepts(&["0", "1", "2"]), "OR child missing");
        assert!(!l.accepts(&["0", "1", "3"]), "AND child missing");
        assert!(!l.accepts(&["0", "1", "1", "2", "3"]), "repeat");
        assert!(!l.accepts(&["0", "1", "2", "9"]), "foreign object");
        let and = lang("(AND (THEN 0 1) (THEN 2 3))");
        assert!(and.accepts(&["0", "2", "1", "3"]), "AND interleaves");
        assert!(!and.accepts(&["1", "2", "0", "3"]));
    }

    #[test]
    fn partial_fit_restricts_executions() {
        let l = lang("(AND (THEN 0 1 (OR 2 3)) (THEN 4 (AND 5 6)))");
        assert!(!l.fits_partial(&["1", "0"]));
        assert!(!l.fits_partial(&["5", "4", "6"]));
        assert!(!l.fits_partial(&["3", "2", "1", "0"]), "2 and 3 together");
        assert!(l.fits_partial(&["0", "4", "2"]));
        assert!(l.fits_partial(&["6", "5"]));
        assert!(l.fits_partial::<&str>(&[]));
        assert!(!l.fits_partial(&["7"]));
    }

    #[test]
    fn sizes_count_executions() {
        assert_eq!(lang("(THEN 0 1 2)").size(), 1);
        assert_eq!(lang("(AND 0 1 2)").size(), 6);
        assert_eq!(lang("(OR 0 (THEN 1 2))").size(), 2);
        assert_eq!(lang("(AND (THEN 0 1) (THEN 2 3))").size(), 6);
        assert_eq!(lang("(AND (OR 0 (THEN 1 2)) 3)").size(), 2 + 3);
    }

    #[test]
    fn canonical_forms_decide_equivalence() {
        let a = parse("(THEN 0 (THEN 1 (OR 3 2)) (AND 6 5))").unwrap();
        let b = parse("(THEN (THEN 0 1) (OR 2 3) (AND 5 6))").unwrap();
        assert!(equivalent(&a, &b));
        assert_eq!(
            canonical(&a.root).to_string(),
            "(THEN 0 1 (OR 2 3) (AND 5 6))"
        );
        let c = parse("(THEN 0 1 (OR 2 3) (THEN 5 6))").unwrap();
        assert!(!equivalent(&a, &c));
        let d = parse("(AND 10 (AND 2 9))").unwrap();
        assert_eq!(canonical(&d.root).to_string(), "(AND 2 9 10)");
    }
}

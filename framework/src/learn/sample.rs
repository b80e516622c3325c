//! Experiments for the learners: the dissertation's published ones, and random ground truths
//! with demonstrations drawn from them.
//!
//! Figures 9.2 and 9.3 print their demonstrations; their ground-truth trees are pictures, and
//! the text describes them: figure 9.2's first four objects are a THEN group with an OR of 2
//! and 3 ("the OR constraint can have either the 2 or the 3"), its last three a THEN group
//! whose 5 and 6 come in either order, the groups under an AND; figure 9.3 is an OR of
//! `(AND 0 1)` ("0 and 1 can appear in either order") and the sequence 2, 3. (Figure 9.1's
//! demonstrations are not printed, so it is not reproduced.)

use super::demos::Demonstrations;
use super::language::Language;
use crate::task::{parse, Leaf, Node, Tree};
use rand::seq::SliceRandom;
use rand::Rng;

/// A published experiment: its demonstrations and its ground truth.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// Which figure it is.
    pub name: &'static str,
    /// The demonstrations printed in the figure.
    pub demos: Demonstrations,
    /// The human-generated ground-truth tree.
    pub truth: Tree,
}

fn experiment(name: &'static str, good: &[&[u32]], bad: &[&[u32]], truth: &str) -> Experiment {
    Experiment {
        name,
        demos: Demonstrations::new(
            good.iter().map(|g| g.to_vec()).collect(),
            bad.iter().map(|b| b.to_vec()).collect(),
        ),
        truth: parse(truth).unwrap_or_else(|e| panic!("built-in tree {truth}: {e}")),
    }
}

/// Figure 9.2: an AND root over two THEN groups.
pub fn figure_9_2() -> Experiment {
    experiment(
        "figure 9.2 (AND root)",
        &[
            &[0, 1, 3, 4, 5, 6],
            &[0, 1, 2, 4, 5, 6],
            &[0, 1, 3, 4, 6, 5],
            &[0, 1, 2, 4, 6, 5],
            &[4, 5, 6, 0, 1, 3],
            &[4, 5, 6, 0, 1, 2],
            &[4, 6, 5, 0, 1, 3],
            &[4, 6, 5, 0, 1, 2],
        ],
        &[
            &[1, 0],
            &[5, 4, 6],
            &[6, 4, 5],
            &[3, 2, 1, 0],
            &[2, 3, 1, 0],
        ],
        "(AND (THEN 0 1 (OR 2 3)) (THEN 4 (AND 5 6)))",
    )
}

/// Figure 9.3: an OR root.
pub fn figure_9_3() -> Experiment {
    experiment(
        "figure 9.3 (OR root)",
        &[&[0, 1], &[2, 3], &[1, 0]],
        &[&[2, 1, 0, 3]],
        "(OR (AND 0 1) (THEN 2 3))",
    )
}

/// A random learned-style tree over the objects `0..n` (`n >= 1`): goal kinds drawn
/// uniformly, two to four children, never a child of its parent's kind (so it is canonical up
/// to child order).
pub fn random_tree(rng: &mut impl Rng, n: u32) -> Tree {
    let mut ids: Vec<u32> = (0..n.max(1)).collect();
    ids.shuffle(rng);
    Tree::new(super::canonical(&random_node(rng, &ids, None)))
}

fn random_node(rng: &mut impl Rng, ids: &[u32], parent: Option<usize>) -> Node {
    if ids.len() == 1 {
        return Node::Leaf(Leaf::bare(ids[0].to_string()));
    }
    let mut kind = rng.random_range(0..3);
    if Some(kind) == parent {
        kind = (kind + 1 + rng.random_range(0..2)) % 3;
    }
    let parts = rng.random_range(2..=ids.len().min(4));
    // Cut points: parts - 1 distinct positions in 1..len.
    let mut cuts: Vec<usize> = (1..ids.len()).collect();
    cuts.shuffle(rng);
    cuts.truncate(parts - 1);
    cuts.sort_unstable();
    let mut children = Vec::with_capacity(parts);
    let mut start = 0;
    for end in cuts.into_iter().chain(std::iter::once(ids.len())) {
        children.push(random_node(rng, &ids[start..end], Some(kind)));
        start = end;
    }
    let kind = match kind {
        0 => crate::task::GoalKind::Then,
        1 => crate::task::GoalKind::And,
        _ => crate::task::GoalKind::Or,
    };
    Node::goal(kind, children)
}

/// One complete execution of a learned tree, drawn at random: one child of every OR, and for
/// AND a uniformly random interleaving of its children's executions.
pub fn random_execution(rng: &mut impl Rng, tree: &Tree) -> Vec<u32> {
    execution(rng, &tree.root)
}

fn execution(rng: &mut impl Rng, node: &Node) -> Vec<u32> {
    match node {
        Node::Leaf(leaf) => leaf.object.parse().into_iter().collect(),
        Node::Goal(goal) => {
            let runs: Vec<Vec<u32>> = match goal.kind {
                crate::task::GoalKind::Or => {
                    let i = rng.random_range(0..goal.children.len().max(1));
                    goal.children
                        .get(i)
                        .map(|c| vec![execution(rng, c)])
                        .unwrap_or_default()
                }
                _ => goal.children.iter().map(|c| execution(rng, c)).collect(),
            };
            if goal.kind != crate::task::GoalKind::And {
                return runs.concat();
            }
            let mut next = vec![0usize; runs.len()];
            let mut left: usize = runs.iter().map(Vec::len).sum();
            let mut out = Vec::with_capacity(left);
            while left > 0 {
                // Pick a child with probability proportional to what it has left.
                let mut r = rng.random_range(0..left);
                for (i, run) in runs.iter().enumerate() {
                    let rest = run.len() - next[i];
                    if r < rest {
                        out.push(run[next[i]]);
                        next[i] += 1;
                        break;
                    }
                    r -= rest;
                }
                left -= 1;
            }
            out
        }
    }
}

/// Every complete execution of a learned tree, or `None` when there are more than `limit`.
pub fn all_executions(tree: &Tree, limit: usize) -> Option<Vec<Vec<u32>>> {
    let mut out = executions(&tree.root, limit)?;
    out.sort();
    Some(out)
}

fn executions(node: &Node, limit: usize) -> Option<Vec<Vec<u32>>> {
    match node {
        Node::Leaf(leaf) => Some(vec![leaf.object.parse().into_iter().collect()]),
        Node::Goal(goal) => {
            let mut acc: Option<Vec<Vec<u32>>> = None;
            for child in &goal.children {
                let c = executions(child, limit)?;
                acc = Some(match acc {
                    None => c,
                    Some(a) => {
                        let mut out = Vec::new();
                        for x in &a {
                            for y in &c {
                                match goal.kind {
                                    crate::task::GoalKind::Or => {}
                                    crate::task::GoalKind::Then => {
                                        out.push([&x[..], &y[..]].concat())
                                    }
                                    _ => shuffles(x, y, &mut Vec::new(), &mut out, limit)?,
                                }
                                if out.len() > limit {
                                    return None;
                                }
                            }
                        }
                        if goal.kind == crate::task::GoalKind::Or {
                            out = a.into_iter().chain(c).collect();
                        }
                        if out.len() > limit {
                            return None;
                        }
                        out
                    }
                });
            }
            acc
        }
    }
}

fn shuffles(
    x: &[u32],
    y: &[u32],
    prefix: &mut Vec<u32>,
    out: &mut Vec<Vec<u32>>,
    limit: usize,
) -> Option<()> {
    if out.len() > limit {
        return None;
    }
    match (x.split_first(), y.split_first()) {
        (None, _) => out.push([&prefix[..], y].concat()),
        (_, None) => out.push([&prefix[..], x].concat()),
        (Some((a, xs)), Some((b, ys))) => {
            prefix.push(*a);
            shuffles(xs, y, prefix, out, limit)?;
            prefix.pop();
            prefix.push(*b);
            shuffles(x, ys, prefix, out, limit)?;
            prefix.pop();
        }
    }
    Some(())
}

/// Up to `count` distinct bad demonstrations for a learned tree: random orders of random sets
/// of two or more of its objects that the tree rejects (drawn in at most `count * 50` tries).
pub fn violations(rng: &mut impl Rng, tree: &Tree, count: usize) -> Vec<Vec<u32>> {
    let Ok(language) = Language::of(tree) else {
        return Vec::new();
    };
    let objects: Vec<u32> = language
        .objects()
        .iter()
        .filter_map(|o| o.parse().ok())
        .collect();
    let mut out: Vec<Vec<u32>> = Vec::new();
    if objects.len() < 2 {
        return out;
    }
    for _ in 0..count * 50 {
        if out.len() >= count {
            break;
        }
        let size = rng.random_range(2..=objects.len().min(5));
        let mut pick = objects.clone();
        pick.shuffle(rng);
        pick.truncate(size);
        let words: Vec<String> = pick.iter().map(u32::to_string).collect();
        if !language.fits_partial(&words) && !out.contains(&pick) {
            out.push(pick);
        }
    }
    out
}

/// Demonstrations of a ground truth: `goods` random executions (distinct) and `bads`
/// violations.
pub fn demonstrations(
    rng: &mut impl Rng,
    truth: &Tree,
    goods: usize,
    bads: usize,
) -> Demonstrations {
    let mut good: Vec<Vec<u32>> = Vec::new();
    for _ in 0..goods * 4 {
        if good.len() >= goods {
            break;
        }
        let e = random_execution(rng, truth);
        if !good.contains(&e) {
            good.push(e);
        }
    }
    Demonstrations::new(good, violations(rng, truth, bads))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn executions_are_in_the_language() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for n in 1..9 {
            let tree = random_tree(&mut rng, n);
            let language = Language::of(&tree).unwrap();
            let all = all_executions(&tree, 100_000).unwrap();
            assert_eq!(all.len() as u128, language.size(), "{tree}");
            for e in &all {
                let w: Vec<String> = e.iter().map(u32::to_string).collect();
                assert!(language.accepts(&w), "{tree} {e:?}");
            }
            let e = random_execution(&mut rng, &tree);
            assert!(all.contains(&e));
            for b in violations(&mut rng, &tree, 5) {
                let w: Vec<String> = b.iter().map(u32::to_string).collect();
                assert!(!language.fits_partial(&w));
            }
        }
    }

    #[test]
    fn published_experiments_fit_their_truth() {
        for exp in [figure_9_2(), figure_9_3()] {
            let language = Language::of(&exp.truth).unwrap();
            for g in &exp.demos.good {
                let w: Vec<String> = g.iter().map(u32::to_string).collect();
                assert!(language.accepts(&w), "{} {g:?}", exp.name);
            }
            for b in &exp.demos.bad {
                let w: Vec<String> = b.iter().map(u32::to_string).collect();
                assert!(!language.fits_partial(&w), "{} {b:?}", exp.name);
            }
        }
    }
}

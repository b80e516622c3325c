//! What never changes during a run: each node's place in the tree, its label, its rule or its
//! behaviour. Built once per run from the tree and the books, shared read-only by every agent
//! (the *recipe*, as bonsai-bt calls it); a node's actor keeps only its run state
//! ([`super::NodeCore`]), which is all a restart must preserve.

use super::super::behaviour::{Behaviour, BehaviourBook};
use super::super::holds::{kept_hold, kept_holds};
use super::super::rules::{GoalRule, RuleBook};
use crate::task::{Leaf, Node, NodeId, Path, Tree};
use std::collections::HashMap;
use std::sync::Arc;

/// One node of the plan.
pub(crate) struct NodePlan {
    /// The node's id: its position in the tree's preorder.
    pub id: NodeId,
    /// Child indices from the root.
    pub path: Path,
    /// Its label in the trace (a goal's head word, a leaf's notation).
    pub label: String,
    /// The parent's id and this node's index among its children.
    pub parent: Option<(NodeId, usize)>,
    /// The children's ids, in the order written.
    pub children: Vec<NodeId>,
    /// Some ancestor is exclusive (an OR): only then is whether the node is claimed news to
    /// anyone ([`ChildStatus::claimed`](crate::runtime::ChildStatus::claimed)).
    pub under_or: bool,
    /// What kind of node it is.
    pub kind: PlanKind,
}

impl NodePlan {
    /// Whether the world, as `body` perceives it, shows this leaf carried out
    /// ([`Behaviour::achieved`]); never for a goal node.
    pub fn shows_done(&self, body: &dyn super::super::behaviour::Body) -> bool {
        match &self.kind {
            PlanKind::Leaf {
                leaf, behaviour, ..
            } => behaviour.achieved(leaf, body),
            PlanKind::Goal { .. } => false,
        }
    }
}

/// A goal node's rule, or a leaf's behaviour.
pub(crate) enum PlanKind {
    /// A goal node.
    Goal {
        /// Its rule.
        rule: Arc<dyn GoalRule>,
        /// Which child is the hold its rule keeps (WHILE).
        holds: Vec<bool>,
        /// The children that are leaves, with what the goal needs to evaluate their
        /// potential on their behalf.
        leaves: Vec<Option<LeafChild>>,
    },
    /// A behaviour leaf.
    Leaf {
        /// The leaf.
        leaf: Leaf,
        /// Its behaviour.
        behaviour: Arc<dyn Behaviour>,
        /// A hold that no WHILE keeps: released as soon as it holds.
        release_at_once: bool,
    },
}

/// What a goal node keeps of a leaf child, to evaluate its potential on the leaf's behalf.
pub(crate) struct LeafChild {
    /// How many leaves a THEN above this leaf orders after it: the work waiting on it (the
    /// critical-path term of the decision, see `goal.rs`).
    pub tail: u32,
    pub id: NodeId,
    pub leaf: Leaf,
    pub behaviour: Arc<dyn Behaviour>,
}

/// The whole plan: one [`NodePlan`] per node, indexed by [`NodeId`].
pub(crate) struct TreePlan {
    pub nodes: Vec<NodePlan>,
}

impl TreePlan {
    /// The plan of `tree`, whose goal kinds must all have a rule in `rules` (else the error
    /// names the first that has none).
    pub fn build(
        tree: &Tree,
        rules: &RuleBook,
        behaviours: &BehaviourBook,
    ) -> Result<TreePlan, String> {
        let flat = tree.nodes();
        let index: HashMap<&Path, NodeId> = flat
            .iter()
            .enumerate()
            .map(|(i, (p, _))| (p, NodeId(i as u32)))
            .collect();
        let id_of = |p: &Path| index.get(p).copied().unwrap_or(NodeId(0));
        let kept = kept_holds(tree, rules, behaviours);
        let tails = tails(&flat);
        let mut nodes: Vec<NodePlan> = Vec::with_capacity(flat.len());
        for (i, (path, node)) in flat.iter().enumerate() {
            let kind = match node {
                Node::Goal(goal) => {
                    let rule = rules.get(&goal.kind).cloned().ok_or_else(|| {
                        format!("no rule for goal kind {} at {path}", goal.kind.head())
                    })?;
                    let kept = kept_hold(node, rules, behaviours);
                    let holds = (0..goal.children.len()).map(|c| Some(c) == kept).collect();
                    let leaves = goal
                        .children
                        .iter()
                        .enumerate()
                        .map(|(c, child)| {
                            child.as_leaf().map(|leaf| LeafChild {
                                tail: tails.get(i).and_then(|t| t.get(c)).copied().unwrap_or(0),
                                id: id_of(&path.child(c)),
                                leaf: leaf.clone(),
                                behaviour: behaviours.for_leaf(leaf).clone(),
                            })
                        })
                        .collect();
                    PlanKind::Goal {
                        rule,
                        holds,
                        leaves,
                    }
                }
                Node::Leaf(leaf) => {
                    let behaviour = behaviours.for_leaf(leaf).clone();
                    PlanKind::Leaf {
                        leaf: leaf.clone(),
                        release_at_once: behaviour.holds() && !kept.contains(path),
                        behaviour,
                    }
                }
            };
            let parent = path.0.split_last().map(|(&last, up)| {
                let pp = Path(up.to_vec());
                (id_of(&pp), last)
            });
            // Preorder: the parent is already planned.
            let under_or = parent.is_some_and(|(p, _)| {
                let up = &nodes[p.0 as usize];
                up.under_or || matches!(&up.kind, PlanKind::Goal { rule, .. } if rule.exclusive())
            });
            nodes.push(NodePlan {
                id: NodeId(i as u32),
                path: path.clone(),
                label: node.label(),
                parent,
                under_or,
                children: (0..node.children().len())
                    .map(|c| id_of(&path.child(c)))
                    .collect(),
                kind,
            });
        }
        Ok(TreePlan { nodes })
    }

    /// The node `id`.
    pub fn node(&self, id: NodeId) -> &NodePlan {
        &self.nodes[id.0 as usize]
    }
}

/// Per node of `flat` (pre-order), per child: how many leaves the THENs above that child order
/// after it (THENs inside an OR branch not counted).
fn tails(flat: &[(Path, &Node)]) -> Vec<Vec<u32>> {
    // Leaves under each node, children after parents in pre-order, so from the end.
    let index: HashMap<&Path, usize> = flat.iter().enumerate().map(|(i, (p, _))| (p, i)).collect();
    let mut leaves = vec![0u32; flat.len()];
    for i in (0..flat.len()).rev() {
        let (path, node) = &flat[i];
        leaves[i] = match node {
            Node::Leaf(_) => 1,
            Node::Goal(g) => (0..g.children.len())
                .filter_map(|c| index.get(&path.child(c)).map(|&j| leaves[j]))
                .sum(),
        };
    }
    let mut own = vec![0u32; flat.len()];
    let mut under_or = vec![false; flat.len()];
    let mut out = vec![Vec::new(); flat.len()];
    for i in 0..flat.len() {
        let (path, node) = &flat[i];
        let Node::Goal(g) = node else { continue };
        let kids: Vec<usize> = (0..g.children.len())
            .filter_map(|c| index.get(&path.child(c)).copied())
            .collect();
        // Inside an OR branch a chain's length must not draw agents to that branch.
        let then = g.kind == crate::task::GoalKind::Then && !under_or[i];
        let or = g.kind == crate::task::GoalKind::Or;
        let mut after: u32 = if then {
            kids.iter().map(|&j| leaves[j]).sum()
        } else {
            0
        };
        let mut row = Vec::with_capacity(kids.len());
        for &j in &kids {
            if then {
                after -= leaves[j];
            }
            own[j] = own[i] + after;
            under_or[j] = under_or[i] || or;
            row.push(own[j]);
        }
        out[i] = row;
    }
    out
}

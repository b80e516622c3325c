//! The task tree as plain data: goal nodes over behaviour leaves.
//!
//! This is the *recipe* (what the task is), never the *run* (where an execution stands): the
//! runtime builds its actors from a [`Tree`] and never changes it.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A whole task: the root node of a hierarchical task tree.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Tree {
    /// The root node.
    pub root: Node,
}

/// One node of a task tree.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Node {
    /// A goal node: a constraint (THEN, AND, OR, WHILE, or a user's own kind) over children.
    Goal(Goal),
    /// A behaviour leaf: something an agent physically does.
    Leaf(Leaf),
}

/// A goal node: its kind and its children, in the order written.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Goal {
    /// Which constraint the node encodes.
    pub kind: GoalKind,
    /// The children, in the order they were written.
    pub children: Vec<Node>,
}

/// The constraint a goal node encodes.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum GoalKind {
    /// Children in order: every leaf of child i finishes before any leaf of child i+1 starts.
    Then,
    /// All children, in any order; leaves of different children may interleave.
    And,
    /// Exactly one child, carried out by the whole team.
    Or,
    /// One agent holds (first child, a HOLD leaf) while the team does the other child.
    While,
    /// A goal kind defined by a user of the library; its rules come from a registered rule set.
    Custom(String),
}

impl GoalKind {
    /// The head word of this kind in the tree notation (`THEN`, `AND`, ...).
    pub fn head(&self) -> &str {
        match self {
            GoalKind::Then => "THEN",
            GoalKind::And => "AND",
            GoalKind::Or => "OR",
            GoalKind::While => "WHILE",
            GoalKind::Custom(name) => name,
        }
    }

    /// The built-in kind with this head word, if it is one.
    pub fn builtin(head: &str) -> Option<GoalKind> {
        match head {
            "THEN" => Some(GoalKind::Then),
            "AND" => Some(GoalKind::And),
            "OR" => Some(GoalKind::Or),
            "WHILE" => Some(GoalKind::While),
            _ => None,
        }
    }
}

/// A behaviour leaf: `(VERB object)` or `(VERB object target relation)`, or a bare object (a
/// leaf of a tree learned from demonstrations, meaning "place this object").
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Leaf {
    /// The verb as written (`PLACE`, `HOLD`, `PICK+UP`); `None` for a bare object leaf.
    pub verb: Option<String>,
    /// The object the behaviour acts on (`pink_bar`, or a learned id such as `3`).
    pub object: String,
    /// Where the object goes, when the leaf says so.
    pub target: Option<Placement>,
}

/// Where a behaviour puts its object: a target object and the spatial relation to it.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Placement {
    /// The target object (`green_leg`), or `robot` for "you"/"me".
    pub target: String,
    /// The relation, words joined by `+` (`on`, `in+front+of`, `on_l`).
    pub relation: String,
}

/// The verb of a HOLD behaviour, the first child of a WHILE.
pub const HOLD_VERB: &str = "HOLD";

impl Leaf {
    /// A `(VERB object)` leaf.
    pub fn new(verb: impl Into<String>, object: impl Into<String>) -> Leaf {
        Leaf {
            verb: Some(verb.into()),
            object: object.into(),
            target: None,
        }
    }

    /// A `(VERB object target relation)` leaf.
    pub fn placed(
        verb: impl Into<String>,
        object: impl Into<String>,
        target: impl Into<String>,
        relation: impl Into<String>,
    ) -> Leaf {
        Leaf {
            verb: Some(verb.into()),
            object: object.into(),
            target: Some(Placement {
                target: target.into(),
                relation: relation.into(),
            }),
        }
    }

    /// A bare object leaf, as in learned trees: `3`.
    pub fn bare(object: impl Into<String>) -> Leaf {
        Leaf {
            verb: None,
            object: object.into(),
            target: None,
        }
    }

    /// Whether this is a HOLD behaviour.
    pub fn is_hold(&self) -> bool {
        self.verb.as_deref() == Some(HOLD_VERB)
    }
}

impl Node {
    /// A goal node of `kind` over `children`.
    pub fn goal(kind: GoalKind, children: Vec<Node>) -> Node {
        Node::Goal(Goal { kind, children })
    }

    /// `(THEN children...)`.
    pub fn then(children: Vec<Node>) -> Node {
        Node::goal(GoalKind::Then, children)
    }

    /// `(AND children...)`.
    pub fn and(children: Vec<Node>) -> Node {
        Node::goal(GoalKind::And, children)
    }

    /// `(OR children...)`.
    pub fn or(children: Vec<Node>) -> Node {
        Node::goal(GoalKind::Or, children)
    }

    /// `(VERB object)`.
    pub fn leaf(verb: &str, object: &str) -> Node {
        Node::Leaf(Leaf::new(verb, object))
    }

    /// The children of a goal node; none for a leaf.
    pub fn children(&self) -> &[Node] {
        match self {
            Node::Goal(goal) => &goal.children,
            Node::Leaf(_) => &[],
        }
    }

    /// The leaf, if this node is one.
    pub fn as_leaf(&self) -> Option<&Leaf> {
        match self {
            Node::Leaf(leaf) => Some(leaf),
            Node::Goal(_) => None,
        }
    }

    /// The goal kind, if this node is a goal node.
    pub fn kind(&self) -> Option<&GoalKind> {
        match self {
            Node::Goal(goal) => Some(&goal.kind),
            Node::Leaf(_) => None,
        }
    }

    /// The node's label for events and pictures: the head word of a goal node, the whole
    /// notation of a leaf.
    pub fn label(&self) -> String {
        match self {
            Node::Goal(goal) => goal.kind.head().to_string(),
            Node::Leaf(leaf) => leaf.to_string(),
        }
    }

    /// How many nodes this subtree has.
    pub fn size(&self) -> usize {
        1 + self.children().iter().map(Node::size).sum::<usize>()
    }
}

impl Tree {
    /// A tree with this root.
    pub fn new(root: Node) -> Tree {
        Tree { root }
    }

    /// Every node with its path (child indices from the root), in pre-order. The position of a
    /// node in this list is its [`NodeId`].
    pub fn nodes(&self) -> Vec<(Path, &Node)> {
        let mut out = Vec::with_capacity(self.root.size());
        let mut stack = vec![(Path::root(), &self.root)];
        while let Some((path, node)) = stack.pop() {
            for (i, child) in node.children().iter().enumerate().rev() {
                stack.push((path.child(i), child));
            }
            out.push((path, node));
        }
        out
    }

    /// The leaves, in the order written.
    pub fn leaves(&self) -> Vec<&Leaf> {
        self.nodes()
            .into_iter()
            .filter_map(|(_, node)| node.as_leaf())
            .collect()
    }

    /// The node at `path`, if there is one.
    pub fn get(&self, path: &Path) -> Option<&Node> {
        let mut node = &self.root;
        for &i in &path.0 {
            node = node.children().get(i)?;
        }
        Some(node)
    }

    /// The distinct objects the leaves act on, in the order first named, then the targets that
    /// are not themselves objects of a leaf.
    pub fn objects(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        let leaves = self.leaves();
        for leaf in &leaves {
            if !out.contains(&leaf.object) {
                out.push(leaf.object.clone());
            }
        }
        for leaf in &leaves {
            if let Some(place) = &leaf.target {
                if place.target != ROBOT_TARGET && !out.contains(&place.target) {
                    out.push(place.target.clone());
                }
            }
        }
        out
    }
}

/// The target word that stands for the robot itself ("give me the cup", "bring it to you").
pub const ROBOT_TARGET: &str = "robot";

/// Child indices from the root to a node; the root's path is empty.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Path(pub Vec<usize>);

impl Path {
    /// The root's path, `[]`.
    pub fn root() -> Path {
        Path(Vec::new())
    }

    /// The path of this node's child `i`.
    pub fn child(&self, i: usize) -> Path {
        let mut v = Vec::with_capacity(self.0.len() + 1);
        v.extend_from_slice(&self.0);
        v.push(i);
        Path(v)
    }

    /// Whether `self` is `other` or lies below it.
    pub fn starts_with(&self, other: &Path) -> bool {
        self.0.starts_with(&other.0)
    }
}

impl fmt::Display for Path {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[")?;
        for (i, step) in self.0.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{step}")?;
        }
        write!(f, "]")
    }
}

/// A node's position in the pre-order of its tree: the same on every agent's copy, so it names
/// a node and all its peers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct NodeId(pub u32);

impl fmt::Display for NodeId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "n{}", self.0)
    }
}

//! The rules of goal nodes, as a trait users can implement for goal kinds of their own.
//!
//! A goal node's actor keeps its children's status and asks its [`GoalRule`] which children
//! to activate and whether it is done. The built-in rules (THEN, AND, OR, WHILE) live in the
//! `grove-nodes` crate, one file each; the runtime knows nothing of them but this trait.

use crate::task::GoalKind;
use std::collections::HashMap;
use std::sync::Arc;

/// What a goal node knows of one child.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ChildStatus {
    /// The child is done (by this agent or a peer).
    pub done: bool,
    /// An agent of the team is holding the child's object in place (a HOLD leaf that has
    /// started holding; for goal nodes, any child holding).
    pub holding: bool,
    /// For a leaf: this agent may take it now (active, not done, nobody working on it or
    /// claiming it, not given up on). Always false for goal nodes.
    pub available: bool,
    /// For a leaf: how many of this agent's attempts at it failed (its potential is divided by
    /// one more than this).
    pub failures: u32,
    /// Some agent of the team claims, works on or holds a leaf of the child (as far as this
    /// agent knows). Under an OR this means the team committed to that child.
    pub claimed: bool,
}

/// A goal node's view of its children when its rule decides.
#[derive(Clone, Copy, Debug)]
pub struct GoalView<'a> {
    /// Each child's status, in the order written.
    pub children: &'a [ChildStatus],
    /// For exclusive rules (OR): the child the team has committed to, if it has.
    pub committed: Option<usize>,
    /// Which child is the HOLD leaf this rule keeps holding (see [`GoalRule::keeps_holds`]):
    /// at most one entry is true.
    pub holds: &'a [bool],
}

/// The rules of one kind of goal node.
pub trait GoalRule: Send + Sync + 'static {
    /// Writes into `active[i]` whether child `i` should be active now, given that the node
    /// itself is active. `active` has one entry per child, all `false` on entry.
    fn activate(&self, view: &GoalView<'_>, active: &mut [bool]);
    /// Whether the node is done.
    fn done(&self, view: &GoalView<'_>) -> bool;
    /// Whether the team must agree on one child before any leaf in it starts (OR). The runtime
    /// then runs the commitment protocol and fills [`GoalView::committed`].
    fn exclusive(&self) -> bool {
        false
    }
    /// Whether each child's activation depends on that child's status alone — active exactly
    /// when not done — and the node is done exactly when every child is (AND). A node of such
    /// a rule updates only the child that changed, in constant time, instead of asking
    /// [`GoalRule::activate`] about every child; the default, `false`, always asks.
    fn independent_children(&self) -> bool {
        false
    }
    /// For WHILE-like rules: when true, the node tells its HOLD child that the hold may end.
    fn release_holds(&self, _view: &GoalView<'_>) -> bool {
        false
    }
    /// Whether this rule keeps its first HOLD child holding until [`GoalRule::release_holds`]
    /// (WHILE). Only that child is marked in [`GoalView::holds`]; a HOLD leaf under any other
    /// rule (or a second HOLD child) is an ordinary leaf: it is released as soon as it holds.
    fn keeps_holds(&self) -> bool {
        false
    }
}

/// Which rule governs which goal kind.
#[derive(Clone, Default)]
pub struct RuleBook {
    rules: HashMap<GoalKind, Arc<dyn GoalRule>>,
}

impl RuleBook {
    /// An empty book (see `grove_nodes::standard_rules` for THEN, AND, OR, WHILE).
    pub fn new() -> RuleBook {
        RuleBook::default()
    }

    /// Governs goal nodes of `kind` with `rule`.
    pub fn with(mut self, kind: GoalKind, rule: Arc<dyn GoalRule>) -> RuleBook {
        self.rules.insert(kind, rule);
        self
    }

    /// The rule for `kind`, if the book has one.
    pub fn get(&self, kind: &GoalKind) -> Option<&Arc<dyn GoalRule>> {
        self.rules.get(kind)
    }

    /// Reads a tree in notation, knowing this book's custom goal kinds: a kind registered once
    /// (with [`RuleBook::with`]) is understood by the parser too.
    pub fn parse(&self, src: &str) -> Result<crate::task::Tree, crate::task::NotationError> {
        crate::task::parse_with(src, &self.custom_heads())
    }

    /// The head words of the custom kinds in the book, for reading trees that use them.
    pub fn custom_heads(&self) -> Vec<&str> {
        self.rules
            .keys()
            .filter_map(|k| match k {
                GoalKind::Custom(name) => Some(name.as_str()),
                _ => None,
            })
            .collect()
    }
}

//! Hold admission: which holds may be under way at once, so that the team never deadlocks with
//! every free arm holding.
//!
//! # The problem
//!
//! A hold keeps an agent's arm busy until its WHILE's action is done, and the action needs
//! another agent. In `(AND (WHILE (HOLD a) X) (WHILE (HOLD b) Y))` with two agents, if both
//! start holding, nobody is left to do `X` or `Y`: a deadlock that no later decision can undo.
//!
//! # The policy: holds under way always form one chain of nested WHILEs
//!
//! Two holds *conflict* unless one's WHILE lies inside the other's action subtree. The team
//! never has two conflicting holds under way (claimed, being picked up, or holding) at once:
//!
//! - an agent does not bid for a hold while it knows a conflicting hold is under way (by a
//!   claim it acknowledged, or a peer's `Holding`), and is woken when that changes;
//! - a claim for a hold is judged by every peer against the peer's own conflicting claim or
//!   hold: a peer answers `Busy` if it carries a conflicting hold out, or claimed one with an
//!   earlier stamp. This is the leaf claim protocol (earliest stamp wins) applied to the set of
//!   mutually conflicting holds, so two conflicting claims can never both win.
//!
//! So the holds under way are the holds of WHILEs nested one inside the other's action: at most
//! as many as the deepest nesting of WHILEs in the tree. `Team::check` refuses a team with no
//! more agents than that depth, so at least one agent is always left free, and the innermost
//! held WHILE's action (active, since its hold is held) always has an agent to work on it:
//! every hold is eventually released. Independent WHILEs take turns; nested ones run together.
//! The price is parallelism: two independent WHILEs never hold at the same time, even with
//! agents to spare.
//!
//! # Who may hold: never the agent the action needs
//!
//! A free agent is no use to an action it cannot do. Before the start the team notes, for each
//! leaf of each hold's action, which agents are able to do it ([`HoldPlan::needs`], from their
//! potentials then). An agent does not take a hold while some unfinished leaf of its action
//! could then be done only by agents that would all be holding: itself and the holders of the
//! enclosing holds. `Team::check` refuses a WHILE whose every able holder is, alone, needed by
//! its action. What this cannot foresee is the world changing mid-action (a knocked object
//! rolling out of every free agent's reach): the action then waits for a holder, and the hold
//! cannot be dropped without breaking the WHILE.
//!
//! Why not the alternatives: a hold that times out and backs off would put an object down
//! half-way through its action, which is exactly what WHILE forbids, and two backing-off
//! holders can livelock; a team-wide count of free arms needs the same agreement as this, but
//! still deadlocks on nested WHILEs (two independent chains each holding their outer object).

use super::behaviour::BehaviourBook;
use super::protocol::{AgentIx, Stamp};
use super::rules::RuleBook;
use crate::task::{Node, NodeId, Path, Tree};
use std::collections::{BTreeSet, HashMap, HashSet};
use std::sync::Mutex;

/// The index of the child that `node`'s rule keeps holding (a WHILE's first HOLD child), if
/// `node` is a goal whose rule keeps holds.
pub(crate) fn kept_hold(
    node: &Node,
    rules: &RuleBook,
    behaviours: &BehaviourBook,
) -> Option<usize> {
    let Node::Goal(goal) = node else {
        return None;
    };
    if !rules.get(&goal.kind).is_some_and(|r| r.keeps_holds()) {
        return None;
    }
    goal.children
        .iter()
        .position(|c| c.as_leaf().is_some_and(|l| behaviours.for_leaf(l).holds()))
}

/// The paths of the hold leaves that a WHILE keeps holding until its action is done. Any
/// other leaf whose behaviour holds (a HOLD outside a WHILE) is released as soon as it holds.
pub(crate) fn kept_holds(
    tree: &Tree,
    rules: &RuleBook,
    behaviours: &BehaviourBook,
) -> HashSet<Path> {
    tree.nodes()
        .into_iter()
        .filter_map(|(path, node)| kept_hold(node, rules, behaviours).map(|i| path.child(i)))
        .collect()
}

/// What one agent knows of one hold leaf.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct HoldEntry {
    /// Agents known to be on it: claimed (acknowledged), picking up or holding; this agent too.
    pub agents: BTreeSet<AgentIx>,
    /// This agent's own claim on it, pending or being carried out.
    pub mine: Option<Stamp>,
    /// This agent is carrying it out.
    pub working: bool,
}

/// For each hold a WHILE keeps: the leaves of its action (nested holds included), each with the
/// agents able to do it, as the team perceived it before the start.
pub(crate) type Needs = HashMap<NodeId, Vec<(NodeId, BTreeSet<AgentIx>)>>;

/// How the holds of one tree relate, the same for every agent.
#[derive(Clone, Debug, Default)]
pub(crate) struct HoldPlan {
    /// Each hold's conflicting holds.
    pub conflicts: HashMap<NodeId, Vec<NodeId>>,
    /// Each hold's enclosing holds: those whose action holds its WHILE.
    pub enclosing: HashMap<NodeId, Vec<NodeId>>,
    /// What each hold's action needs.
    pub needs: Needs,
}

/// One agent's book of holds: which holds conflict, and who is on each.
pub(crate) struct HoldBook {
    me: AgentIx,
    /// Every other agent that may ever be in the team.
    others: BTreeSet<AgentIx>,
    plan: std::sync::Arc<HoldPlan>,
    state: Mutex<BookState>,
}

#[derive(Default)]
struct BookState {
    entries: HashMap<NodeId, HoldEntry>,
    /// Agents not in the team now (dead, or not yet joined): no use to any action.
    absent: BTreeSet<AgentIx>,
    /// Leaves of some hold's action known to be done.
    done: HashSet<NodeId>,
}

/// The hold leaves of `tree` that their WHILE keeps holding (`is_hold` says which leaf is a
/// WHILE's hold), each with the holds it conflicts with and the holds that enclose it; `needs`
/// left empty.
pub(crate) fn plan(tree: &Tree, is_hold: impl Fn(&Path, &Node) -> bool) -> HoldPlan {
    // Each hold: its id, and the paths of its WHILE's action children.
    let nodes = tree.nodes();
    let mut holds: Vec<(NodeId, Path, Vec<Path>)> = Vec::new();
    for (id, (path, node)) in nodes.iter().enumerate() {
        if is_hold(path, node) {
            let Some(parent) = path.0.split_last().map(|(_, p)| Path(p.to_vec())) else {
                continue;
            };
            let siblings = tree.get(&parent).map_or(0, |p| p.children().len());
            let actions = (0..siblings)
                .map(|i| parent.child(i))
                .filter(|p| p != path)
                .collect();
            holds.push((NodeId(id as u32), parent, actions));
        }
    }
    let inside = |w: &Path, actions: &[Path]| actions.iter().any(|a| w.0.starts_with(&a.0));
    let mut out = HoldPlan::default();
    for (id, w, actions) in &holds {
        let others = holds
            .iter()
            .filter(|(o, ow, oa)| o != id && !inside(ow, actions) && !inside(w, oa))
            .map(|(o, _, _)| *o)
            .collect();
        out.conflicts.insert(*id, others);
        let outer = holds
            .iter()
            .filter(|(o, _, oa)| o != id && inside(w, oa))
            .map(|(o, _, _)| *o)
            .collect();
        out.enclosing.insert(*id, outer);
    }
    out
}

impl HoldBook {
    /// Agent `me`'s book for the holds of `plan`, nobody on any yet; `team` is every agent
    /// that may ever be in the team, all absent until they join.
    pub fn new(
        me: AgentIx,
        plan: std::sync::Arc<HoldPlan>,
        team: impl IntoIterator<Item = AgentIx>,
    ) -> HoldBook {
        let others: BTreeSet<AgentIx> = team.into_iter().filter(|a| *a != me).collect();
        HoldBook {
            me,
            plan,
            state: Mutex::new(BookState {
                absent: others.clone(),
                ..BookState::default()
            }),
            others,
        }
    }

    /// The agents in the team now are `live` (and this one): every other is absent.
    pub fn set_live(&self, live: &[AgentIx]) {
        let absent = self
            .others
            .iter()
            .filter(|a| !live.contains(a))
            .copied()
            .collect();
        self.state().absent = absent;
    }

    /// Agent `agent` is in the team now (`true`: it joined) or no longer (`false`: it died).
    /// Returns true when that changed.
    pub fn set_present(&self, agent: AgentIx, present: bool) -> bool {
        let mut st = self.state();
        if present {
            st.absent.remove(&agent)
        } else {
            agent != self.me && st.absent.insert(agent)
        }
    }

    fn state(&self) -> std::sync::MutexGuard<'_, BookState> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Whether `leaf` is a hold that admission governs.
    pub fn governs(&self, leaf: NodeId) -> bool {
        self.plan.conflicts.contains_key(&leaf)
    }

    /// Records that `leaf` is done: no hold waits on the agents able to do it any more.
    /// Returns true when that is news to a tree with holds (a hold may be free now).
    pub fn leaf_done(&self, leaf: NodeId) -> bool {
        !self.plan.needs.is_empty() && self.state().done.insert(leaf)
    }

    /// Whether this agent must not take `hold` now, as far as it knows:
    ///
    /// - a conflicting hold is under way or claimed; or
    /// - some unfinished leaf of its action could then be done only by agents that would all
    ///   be holding: this one, and the holders of the holds that enclose it (it would wait for
    ///   itself, or for them).
    pub fn blocked(&self, hold: NodeId) -> bool {
        let Some(others) = self.plan.conflicts.get(&hold) else {
            return false;
        };
        let st = self.state();
        let busy_with = |o: &NodeId| st.entries.get(o).is_some_and(|e| !e.agents.is_empty());
        if others.iter().any(busy_with) {
            return true;
        }
        // Absent agents can no more work on the action than holders can.
        let mut holding: BTreeSet<AgentIx> = st.absent.clone();
        holding.insert(self.me);
        for outer in self.plan.enclosing.get(&hold).into_iter().flatten() {
            if let Some(e) = st.entries.get(outer) {
                holding.extend(e.agents.iter().copied());
            }
        }
        self.plan.needs.get(&hold).is_some_and(|needs| {
            needs
                .iter()
                .any(|(leaf, able)| !st.done.contains(leaf) && able.is_subset(&holding))
        })
    }

    /// Whether this agent's own claim on a hold conflicting with `hold` beats a peer's claim
    /// stamped `stamp` (it is earlier, or already being carried out).
    pub fn beats(&self, hold: NodeId, stamp: &Stamp) -> bool {
        let Some(others) = self.plan.conflicts.get(&hold) else {
            return false;
        };
        let st = self.state();
        others.iter().any(|o| {
            st.entries
                .get(o)
                .is_some_and(|e| e.working || e.mine.as_ref().is_some_and(|m| m < stamp))
        })
    }

    /// Records what the leaf `hold` knows now. Returns true when an agent left it (a hold
    /// waiting on it may be free now).
    pub fn sync(&self, hold: NodeId, entry: HoldEntry) -> bool {
        let mut st = self.state();
        let old = st.entries.entry(hold).or_default();
        if *old == entry {
            return false;
        }
        let left = old.agents.iter().any(|a| !entry.agents.contains(a));
        *old = entry;
        left
    }
}

/// How deeply WHILEs nest in `node`: 1 for a WHILE whose action holds no WHILE, and one more
/// for each WHILE nested in an action. `hold_of` gives, for a WHILE, the index of its hold
/// child, and `None` for any other node.
pub(crate) fn while_depth(node: &Node, hold_of: &impl Fn(&Node) -> Option<usize>) -> usize {
    let below = |skip: Option<usize>| {
        node.children()
            .iter()
            .enumerate()
            .filter(|(i, _)| Some(*i) != skip)
            .map(|(_, c)| while_depth(c, hold_of))
            .max()
            .unwrap_or(0)
    };
    match hold_of(node) {
        Some(h) => 1 + below(Some(h)),
        None => below(None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::parse;

    fn holds_of(text: &str) -> (Tree, HoldPlan) {
        let tree = parse(text).unwrap();
        let p = plan(&tree, |_, n| n.as_leaf().is_some_and(|l| l.is_hold()));
        (tree, p)
    }

    fn id(tree: &Tree, path: &[usize]) -> NodeId {
        let i = tree.nodes().iter().position(|(p, _)| p.0 == path).unwrap();
        NodeId(i as u32)
    }

    #[test]
    fn independent_whiles_conflict_nested_ones_do_not() {
        let (tree, p) = holds_of(
            "(AND (WHILE (HOLD a) (PLACE x)) (WHILE (HOLD b) (WHILE (HOLD c) (PLACE y))))",
        );
        let c = &p.conflicts;
        let (a, b, cc) = (
            id(&tree, &[0, 0]),
            id(&tree, &[1, 0]),
            id(&tree, &[1, 1, 0]),
        );
        assert_eq!(c[&a], vec![b, cc]);
        assert_eq!(c[&b], vec![a]);
        assert_eq!(c[&cc], vec![a]);
        assert_eq!(p.enclosing[&cc], vec![b]);
        assert!(p.enclosing[&a].is_empty() && p.enclosing[&b].is_empty());
    }

    #[test]
    fn a_hold_waits_when_its_action_would_have_nobody_left() {
        let (tree, mut p) = holds_of("(WHILE (HOLD a) (WHILE (HOLD b) (PLACE y)))");
        let (a, b, y) = (id(&tree, &[0]), id(&tree, &[1, 0]), id(&tree, &[1, 1]));
        // Only agents 0 and 1 can place y.
        p.needs
            .insert(b, vec![(y, [AgentIx(0), AgentIx(1)].into())]);
        let p = std::sync::Arc::new(p);
        let book1 = HoldBook::new(AgentIx(1), p.clone(), []);
        let book2 = HoldBook::new(AgentIx(2), p, []);
        assert!(!book1.blocked(b) && !book2.blocked(b));
        let outer = HoldEntry {
            agents: [AgentIx(0)].into(),
            ..HoldEntry::default()
        };
        book1.sync(a, outer.clone());
        book2.sync(a, outer);
        assert!(
            book1.blocked(b),
            "agent 0 holds a: agent 1 must not hold b too"
        );
        assert!(!book2.blocked(b), "agent 2 may: agent 1 is left for y");
        book1.leaf_done(y);
        assert!(!book1.blocked(b), "nothing left that needs agent 1");
    }

    #[test]
    fn a_claim_blocks_and_beats_conflicting_holds_only() {
        let (tree, p) = holds_of("(AND (WHILE (HOLD a) (PLACE x)) (WHILE (HOLD b) (PLACE y)))");
        let (a, b) = (id(&tree, &[0, 0]), id(&tree, &[1, 0]));
        let book = HoldBook::new(AgentIx(0), std::sync::Arc::new(p), []);
        let stamp = |nanos| Stamp {
            nanos,
            agent: "r".into(),
        };
        assert!(!book.blocked(b));
        let mine = HoldEntry {
            agents: [AgentIx(0)].into(),
            mine: Some(stamp(5)),
            working: false,
        };
        assert!(!book.sync(a, mine));
        assert!(book.blocked(b) && !book.blocked(a));
        assert!(book.beats(b, &stamp(6)) && !book.beats(b, &stamp(4)));
        assert!(book.sync(a, HoldEntry::default()), "leaving is news");
        assert!(!book.blocked(b));
    }

    #[test]
    fn depth_counts_whiles_nested_in_actions() {
        let hold_of = |n: &Node| {
            matches!(n, Node::Goal(g) if g.kind == crate::task::GoalKind::While).then_some(0)
        };
        let t = parse("(AND (WHILE (HOLD a) (PLACE x)) (WHILE (HOLD b) (PLACE y)))").unwrap();
        assert_eq!(while_depth(&t.root, &hold_of), 1);
        let t = parse("(WHILE (HOLD a) (THEN (PLACE x) (WHILE (HOLD b) (PLACE y))))").unwrap();
        assert_eq!(while_depth(&t.root, &hold_of), 2);
        let t = parse("(THEN (PLACE x) (PLACE y))").unwrap();
        assert_eq!(while_depth(&t.root, &hold_of), 0);
    }
}

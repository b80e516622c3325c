//! Hold admission: which holds may be under way at once, so that the team never deadlocks with
//! every free arm holding, and independent WHILEs still hold at the same time when the team has
//! the arms for them.
//!
//! # The problem
//!
//! A hold keeps an agent's arm busy until its WHILE's action is done, and the action needs
//! another agent. In `(AND (WHILE (HOLD a) X) (WHILE (HOLD b) Y))` with two agents, if both
//! start holding, nobody is left to do `X` or `Y`: a deadlock that no later decision can undo.
//! With four agents both may hold: two arms are left for `X` and `Y`.
//!
//! # The policy: counted slots, each holding one chain of nested WHILEs
//!
//! Let `D` be how deeply the tree's WHILEs nest (1 when no WHILE holds another in its action)
//! and `n` the agents this agent knows to be living (itself included). The team has
//! `S = max(1, ⌊n / (D + 1)⌋)` *slots*: each can carry one chain of nested WHILEs to the end,
//! `D` holders and one arm to work. Every outermost WHILE (one in no other WHILE's action) has
//! a colour, its index among the outermost WHILEs in preorder; a nested hold takes the colour
//! of its outermost WHILE, and a hold's slot is its colour modulo `S`.
//!
//! Two holds are *independent* when neither's WHILE lies in the other's action. Two
//! independent holds *conflict*, and are never under way (claimed, being picked up, or
//! holding) at the same time, when
//!
//! - they are in the same slot (with one slot, every independent pair: holds take turns); or
//! - either is *narrow*: some leaf of its action can be done by no more than `S·D` of the
//!   team's agents, counting every absent agent as unable (so all of them could be holding
//!   elsewhere). A narrow hold runs alone, under the old rule below.
//!
//! Nested holds never conflict. Admission is the leaf claim protocol applied to conflicting
//! holds, so the rule is *pairwise* and two agents deciding at once cannot both break it:
//!
//! - an agent does not bid for a hold while it knows a conflicting hold is under way (by a
//!   claim it acknowledged, a peer's `Holding`, or its own claim), and is woken when that
//!   changes;
//! - a claim for a hold is judged by every peer against the peer's own conflicting claim or
//!   hold: a peer answers `Busy` if it carries a conflicting hold out, or claimed one with an
//!   earlier stamp. Of two conflicting claims the earlier wins, as claims on one leaf do, so
//!   two conflicting claims never both win and never both lose for it.
//!
//! Each agent judges with its own `n`, so after a death two agents may disagree on `S` for a
//! moment; a pair is then treated as conflicting if the agent on either hold thinks so (every
//! living peer judges every claim), which is the stricter view.
//!
//! # Why it cannot deadlock
//!
//! *Bounded holders.* The holds under way in one slot are pairwise non-conflicting, so pairwise
//! nested: a chain, at most `D` long. So at most `S·D ≤ n − S` agents hold at once, and at
//! least `S ≥ 1` living agents are free.
//!
//! *Something can always move.* Take a held hold `w` with no hold under way in its action
//! (one exists: the holds under way are finite). Its action is active and not done, so it has
//! an available leaf `L`.
//!
//! - If `L` is a plain leaf and `w` is not narrow, more than `S·D` living agents can do `L`,
//!   so at least one of them is not holding: it is free, or busy with a leaf that ends, and
//!   then can take `L`.
//! - If `L` is the hold `h` of a WHILE nested in `w`'s action, `h` conflicts with no hold `y`
//!   under way. `y` encloses `w` (then it encloses `h`: nested), or is independent of `w`.
//!   Then `y` is not in `h`'s slot, which is `w`'s (same outermost WHILE `t`): it would
//!   conflict with `w`, under way with it. So `y` is not in `t`'s action either (everything
//!   there has `t`'s colour) and is independent of `t`. `y` is not narrow (it would conflict
//!   with `w`), nor is `h`: narrowness passes outwards (`t`'s action holds `h`'s), so `t`
//!   would be narrow and conflict with `y`.
//! - If `w` is narrow, so is `t`, and every hold under way is nested with `t` (any other
//!   conflicts with it) and has `t`'s colour: pairwise nested, one chain, the case below.
//!
//! Every step takes a leaf or a hold, and a tree has finitely many, so holds end.
//!
//! # One chain: who may hold, never the agent the action needs
//!
//! With one slot (or a narrow hold) the holds under way form one chain of nested WHILEs, at most
//! `D` long. `Team::check` refuses a team with no more agents than `D`, so at least one agent is
//! always left free, and the innermost held WHILE's action (active, since its hold is held)
//! always has an agent to work on it, if an able one is free. For that: before the start the
//! team notes, for each leaf of each hold's action, which agents are able to do it
//! ([`HoldPlan::needs`], from their potentials then). An agent does not take a hold while some
//! unfinished leaf of its action could then be done only by agents that would all be holding:
//! itself and the holders of the enclosing holds. `Team::check` refuses a WHILE whose every
//! able holder is, alone, needed by its action. What this cannot foresee is the world changing
//! mid-action (a knocked object rolling out of every free agent's reach): the action then waits
//! for a holder, and the hold cannot be dropped without breaking the WHILE.
//!
//! # Who holds: not the agent the action needs most
//!
//! Abilities are not all alike: an agent may be able to do a leaf but likely to fail it (a
//! poor grasp). Before the start the team also notes who is *likely* to succeed at each leaf of
//! each hold's action and at each hold (a chance of at least
//! [`CONFIDENT`](super::ability::CONFIDENT), [`HoldPlan::sure`]). An agent about to take a
//! hold that would leave some unfinished leaf of the action with nobody likely to do it
//! (every likely agent holding or absent) leaves the hold, for at most the goal node's
//! patience, to a living teammate likely to hold it that would strand nothing so
//! ([`HoldBook::leave_to_teammate`]). That teammate's own answer is no, so the hold is always
//! taken: this only chooses who.
//!
//! # Deaths
//!
//! Counting costs fault tolerance: the `S` spare arms are counted among the living when a hold
//! starts. If free agents die while several holds are under way, the holders may be left with
//! nobody to act (with four agents and two independent WHILEs holding, both free ones must
//! die). The one-chain rule survives any death that leaves one free agent; this one survives
//! `S − 1` deaths of free agents in the worst case, and `n` falling below `2(D + 1)` brings back
//! the one-chain rule for every hold started after the news.
//!
//! Why not the alternatives: a hold that times out and backs off would put an object down
//! half-way through its action, which is exactly what WHILE forbids, and two backing-off
//! holders can livelock; a plain team-wide count of free arms (admit while one arm stays free)
//! deadlocks on nested WHILEs (two independent chains each holding their outer object, the
//! last free arm unable to take either inner hold), and is not pairwise: three claims may each
//! fit with any other one but not all together.

use super::behaviour::BehaviourBook;
use super::protocol::{AgentIx, Stamp};
use super::rules::RuleBook;
use crate::task::{Node, NodeId, Path, Tree};
use std::collections::{BTreeSet, HashMap, HashSet};
use std::sync::{Mutex, OnceLock};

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

/// For each leaf of a hold's action and each hold, when its behaviour weighs outcomes: the
/// agents likely to carry it out (a chance of at least [`CONFIDENT`]), as the team perceived it
/// before the start.
///
/// [`CONFIDENT`]: super::ability::CONFIDENT
pub(crate) type Sure = HashMap<NodeId, BTreeSet<AgentIx>>;

/// How the holds of one tree relate, the same for every agent.
#[derive(Clone, Debug, Default)]
pub(crate) struct HoldPlan {
    /// Each hold's independent holds (neither's WHILE in the other's action): those it may
    /// conflict with.
    pub independent: HashMap<NodeId, Vec<NodeId>>,
    /// Each hold's enclosing holds: those whose action holds its WHILE.
    pub enclosing: HashMap<NodeId, Vec<NodeId>>,
    /// Each hold's colour: its outermost WHILE's index among the tree's outermost WHILEs, in
    /// preorder (its slot is the colour modulo the number of slots).
    pub colour: HashMap<NodeId, usize>,
    /// How deeply WHILEs nest: the longest chain of holds, each in the previous one's action.
    pub depth: usize,
    /// What each hold's action needs.
    pub needs: Needs,
    /// Who is likely to succeed at each leaf that weighs outcomes: a hold is left to a teammate
    /// when its taker is the last likely one for a leaf of its action (see
    /// [`HoldBook::leave_to_teammate`]).
    pub sure: Sure,
    /// Each hold's fewest able agents over the leaves of its action, from `needs` (worked out
    /// on first use, once `needs` is filled in).
    width: OnceLock<HashMap<NodeId, usize>>,
}

impl HoldPlan {
    /// The fewest agents able to do any one leaf of `hold`'s action; unbounded when the plan
    /// knows nothing of what the action needs.
    fn width(&self, hold: NodeId) -> usize {
        let widths = self.width.get_or_init(|| {
            self.needs
                .iter()
                .map(|(h, needs)| {
                    let w = needs.iter().map(|(_, able)| able.len()).min();
                    (*h, w.unwrap_or(usize::MAX))
                })
                .collect()
        });
        widths.get(&hold).copied().unwrap_or(usize::MAX)
    }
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
/// WHILE's hold), each with its independent holds, the holds that enclose it and its colour;
/// `needs` left empty.
pub(crate) fn plan(tree: &Tree, is_hold: impl Fn(&Path, &Node) -> bool) -> HoldPlan {
    // Each hold: its id, and the paths of its WHILE's action children (preorder).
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
    let mut outermost: HashMap<NodeId, usize> = HashMap::new();
    for (id, w, actions) in &holds {
        let others = holds
            .iter()
            .filter(|(o, ow, oa)| o != id && !inside(ow, actions) && !inside(w, oa))
            .map(|(o, _, _)| *o)
            .collect();
        out.independent.insert(*id, others);
        let outer: Vec<NodeId> = holds
            .iter()
            .filter(|(o, _, oa)| o != id && inside(w, oa))
            .map(|(o, _, _)| *o)
            .collect();
        out.depth = out.depth.max(outer.len() + 1);
        if outer.is_empty() {
            let n = outermost.len();
            outermost.insert(*id, n);
        }
        out.enclosing.insert(*id, outer);
    }
    // An enclosing hold comes before the holds in its action (preorder): colour them all.
    for (id, _, _) in &holds {
        let top = out.enclosing[id]
            .iter()
            .find(|o| out.enclosing[o].is_empty())
            .unwrap_or(id);
        let colour = outermost.get(top).copied().unwrap_or(0);
        out.colour.insert(*id, colour);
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
            agent != self.me && self.others.contains(&agent) && st.absent.insert(agent)
        }
    }

    fn state(&self) -> std::sync::MutexGuard<'_, BookState> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Whether `leaf` is a hold that admission governs.
    pub fn governs(&self, leaf: NodeId) -> bool {
        self.plan.independent.contains_key(&leaf)
    }

    /// Records that `leaf` is done: no hold waits on the agents able to do it any more.
    /// Returns true when that is news to a tree with holds (a hold may be free now).
    pub fn leaf_done(&self, leaf: NodeId) -> bool {
        !self.plan.needs.is_empty() && self.state().done.insert(leaf)
    }

    /// How many slots the team has, as this agent knows it: one per `D + 1` living agents,
    /// and at least one.
    fn slots(&self, st: &BookState) -> usize {
        let living = (self.others.len() + 1).saturating_sub(st.absent.len());
        (living / (self.plan.depth + 1)).max(1)
    }

    /// Whether the independent holds `a` and `b` conflict with `slots` slots: the same slot,
    /// or either narrow (some leaf of its action has no more living able agents than could
    /// all be holding).
    fn conflict(&self, st: &BookState, slots: usize, a: NodeId, b: NodeId) -> bool {
        if slots <= 1 {
            return true;
        }
        let slot = |h: NodeId| self.plan.colour.get(&h).copied().unwrap_or(0) % slots;
        let narrow = |h: NodeId| {
            self.plan.width(h).saturating_sub(st.absent.len()) <= slots * self.plan.depth
        };
        slot(a) == slot(b) || narrow(a) || narrow(b)
    }

    /// The holds that conflict with `hold` now, as this agent counts the team.
    fn conflicting<'a>(
        &'a self,
        st: &'a BookState,
        hold: NodeId,
    ) -> Option<impl Iterator<Item = NodeId> + 'a> {
        let slots = self.slots(st);
        let independent = self.plan.independent.get(&hold)?;
        Some(
            independent
                .iter()
                .copied()
                .filter(move |&o| self.conflict(st, slots, hold, o)),
        )
    }

    /// The agents that cannot work on `hold`'s action whoever holds it: the absent, and those
    /// on the holds that enclose it (absent agents can no more work on it than holders can).
    fn unavailable(&self, st: &BookState, hold: NodeId) -> BTreeSet<AgentIx> {
        let mut out = st.absent.clone();
        for outer in self.plan.enclosing.get(&hold).into_iter().flatten() {
            if let Some(e) = st.entries.get(outer) {
                out.extend(e.agents.iter().copied());
            }
        }
        out
    }

    /// Whether this agent must not take `hold` now, as far as it knows:
    ///
    /// - a conflicting hold is under way or claimed; or
    /// - some unfinished leaf of its action could then be done only by agents that would all
    ///   be holding: this one, and the holders of the holds that enclose it (it would wait for
    ///   itself, or for them).
    pub fn blocked(&self, hold: NodeId) -> bool {
        let st = self.state();
        let Some(mut conflicting) = self.conflicting(&st, hold) else {
            return false;
        };
        let busy_with = |o: NodeId| st.entries.get(&o).is_some_and(|e| !e.agents.is_empty());
        if conflicting.any(busy_with) {
            return true;
        }
        let mut holding = self.unavailable(&st, hold);
        holding.insert(self.me);
        self.plan.needs.get(&hold).is_some_and(|needs| {
            needs
                .iter()
                .any(|(leaf, able)| !st.done.contains(leaf) && able.is_subset(&holding))
        })
    }

    /// Whether this agent should leave `hold` to a teammate for a while, though it may take it:
    ///
    /// - holding, it would leave some unfinished leaf of the action with nobody likely to do
    ///   it well (every agent likely to succeed at it would be holding: this one, or the holder
    ///   of an enclosing hold, or absent), so a less able agent would try it and might use its
    ///   attempts; and
    /// - some other living agent, not holding an enclosing hold, is likely to succeed at the
    ///   hold itself and would leave no leaf of the action so: it should hold instead.
    ///
    /// That teammate is never asked to leave the hold in its turn (its own answer is no), so
    /// the hold is always taken. Who asks this waits a bounded time (the goal node's patience
    /// for abler teammates): the teammate may be busy for long, or fail the hold.
    pub fn leave_to_teammate(&self, hold: NodeId) -> bool {
        let plan = &self.plan;
        let (Some(needs), Some(holders)) = (plan.needs.get(&hold), plan.sure.get(&hold)) else {
            return false;
        };
        let st = self.state();
        let enclosing = self.unavailable(&st, hold);
        // Whether `who` holding leaves a leaf with nobody able (`able`) or nobody likely
        // (`sure`) to do it.
        let strands = |who: AgentIx, likely: bool| {
            needs.iter().any(|(leaf, able)| {
                if st.done.contains(leaf) {
                    return false;
                }
                let left = |set: &BTreeSet<AgentIx>| {
                    set.iter().all(|a| *a == who || enclosing.contains(a))
                };
                if likely {
                    plan.sure
                        .get(leaf)
                        .is_some_and(|s| !s.is_empty() && left(s))
                } else {
                    left(able)
                }
            })
        };
        strands(self.me, true)
            && holders.iter().any(|&y| {
                y != self.me && !enclosing.contains(&y) && !strands(y, false) && !strands(y, true)
            })
    }

    /// Whether this agent's own claim on a hold conflicting with `hold` beats a peer's claim
    /// stamped `stamp` (it is earlier, or already being carried out).
    pub fn beats(&self, hold: NodeId, stamp: &Stamp) -> bool {
        let st = self.state();
        let Some(mut conflicting) = self.conflicting(&st, hold) else {
            return false;
        };
        conflicting.any(|o| {
            st.entries
                .get(&o)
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
        let c = &p.independent;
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
        assert_eq!(p.depth, 2);
        // The nested hold takes its outermost WHILE's colour.
        assert_eq!((p.colour[&a], p.colour[&b], p.colour[&cc]), (0, 1, 1));
    }

    fn team(n: u16) -> Vec<AgentIx> {
        (0..n).map(AgentIx).collect()
    }

    fn claimed_by(agent: u16, stamp: Option<Stamp>) -> HoldEntry {
        HoldEntry {
            agents: [AgentIx(agent)].into(),
            working: false,
            mine: stamp,
        }
    }

    #[test]
    fn independent_holds_run_together_when_every_slot_has_its_arms() {
        let text = "(AND (WHILE (HOLD a) (PLACE x)) (WHILE (HOLD b) (PLACE y)) \
                    (WHILE (HOLD c) (PLACE z)))";
        let (tree, p) = holds_of(text);
        let (a, b, c) = (id(&tree, &[0, 0]), id(&tree, &[1, 0]), id(&tree, &[2, 0]));
        let p = std::sync::Arc::new(p);
        // Four agents: two slots (a and c share one), each a holder and an arm to work.
        let book = HoldBook::new(AgentIx(0), p.clone(), team(4));
        book.set_live(&team(4));
        book.sync(a, claimed_by(1, None));
        assert!(!book.blocked(b), "b has a slot of its own");
        assert!(book.blocked(c), "c shares a's slot");
        // Three agents: one slot, the holds take turns.
        let book3 = HoldBook::new(AgentIx(0), p.clone(), team(3));
        book3.set_live(&team(3));
        book3.sync(a, claimed_by(1, None));
        assert!(book3.blocked(b) && book3.blocked(c));
        // Six agents: three slots, all three together.
        let book6 = HoldBook::new(AgentIx(0), p, team(6));
        book6.set_live(&team(6));
        book6.sync(a, claimed_by(1, None));
        book6.sync(b, claimed_by(2, None));
        assert!(!book6.blocked(c));
        // Two die: four left, two slots; c shares a's again.
        assert!(book6.set_present(AgentIx(4), false) && book6.set_present(AgentIx(5), false));
        assert!(book6.blocked(c));
    }

    #[test]
    fn the_last_agent_likely_to_do_the_action_leaves_the_hold_to_a_teammate() {
        // (WHILE (HOLD a) (WHILE (PLACE x) (HOLD b))) with three agents: 0 holds a; 1 and 2
        // can place x, but only 2 is likely to succeed; both are likely to hold b.
        let (tree, mut p) = holds_of("(WHILE (HOLD a) (WHILE (PLACE x) (HOLD b)))");
        let (a, x, b) = (id(&tree, &[0]), id(&tree, &[1, 0]), id(&tree, &[1, 1]));
        let all: BTreeSet<AgentIx> = team(3).into_iter().collect();
        p.needs
            .insert(b, vec![(x, [AgentIx(1), AgentIx(2)].into())]);
        p.needs.insert(
            a,
            vec![(x, [AgentIx(1), AgentIx(2)].into()), (b, all.clone())],
        );
        p.sure.insert(x, [AgentIx(2)].into());
        p.sure.insert(b, [AgentIx(1), AgentIx(2)].into());
        let p = std::sync::Arc::new(p);
        let book = |me: u16| {
            let book = HoldBook::new(AgentIx(me), p.clone(), team(3));
            book.set_live(&team(3));
            book.sync(a, claimed_by(0, None));
            book
        };
        assert!(book(2).leave_to_teammate(b), "2 is the one to place x");
        assert!(
            !book(1).leave_to_teammate(b),
            "1 holds instead: nobody asks it to leave"
        );
        // Neither is blocked outright: either may hold if the other cannot.
        assert!(!book(2).blocked(b) && !book(1).blocked(b));
        // If 1 is not likely to hold b either, 2 takes it after all.
        let mut q = (*p).clone();
        q.sure.insert(b, [AgentIx(2)].into());
        let q = std::sync::Arc::new(q);
        let alone = HoldBook::new(AgentIx(2), q, team(3));
        alone.set_live(&team(3));
        alone.sync(a, claimed_by(0, None));
        assert!(!alone.leave_to_teammate(b));
        // Once x is done, nothing is left for 2 to do: it holds.
        let done = book(2);
        done.leaf_done(x);
        assert!(!done.leave_to_teammate(b));
    }

    #[test]
    fn a_claim_beats_only_holds_of_its_own_slot() {
        let text = "(AND (WHILE (HOLD a) (PLACE x)) (WHILE (HOLD b) (PLACE y)) \
                    (WHILE (HOLD c) (PLACE z)))";
        let (tree, p) = holds_of(text);
        let (a, b, c) = (id(&tree, &[0, 0]), id(&tree, &[1, 0]), id(&tree, &[2, 0]));
        let book = HoldBook::new(AgentIx(0), std::sync::Arc::new(p), team(4));
        book.set_live(&team(4));
        let stamp = |nanos| Stamp {
            nanos,
            agent: "r".into(),
        };
        book.sync(a, claimed_by(0, Some(stamp(5))));
        assert!(book.beats(c, &stamp(6)), "same slot, later claim: refused");
        assert!(
            !book.beats(c, &stamp(4)),
            "same slot, earlier claim: granted"
        );
        assert!(!book.beats(b, &stamp(6)), "another slot: granted");
    }

    #[test]
    fn nested_holds_share_their_outer_slot_and_slots_count_the_depth() {
        let text = "(AND (WHILE (HOLD a) (AND (WHILE (HOLD a1) (PLACE x)) \
                    (WHILE (HOLD a2) (PLACE w)))) (WHILE (HOLD b) (WHILE (HOLD b1) (PLACE y))))";
        let (tree, p) = holds_of(text);
        let (a, a1, a2) = (
            id(&tree, &[0, 0]),
            id(&tree, &[0, 1, 0, 0]),
            id(&tree, &[0, 1, 1, 0]),
        );
        let (b, b1) = (id(&tree, &[1, 0]), id(&tree, &[1, 1, 0]));
        let p = std::sync::Arc::new(p);
        // Depth 2: five agents are one slot (b waits for a's chain), six are two.
        let book5 = HoldBook::new(AgentIx(0), p.clone(), team(5));
        book5.set_live(&team(5));
        book5.sync(a, claimed_by(1, None));
        assert!(book5.blocked(b));
        let book = HoldBook::new(AgentIx(0), p, team(6));
        book.set_live(&team(6));
        book.sync(a, claimed_by(1, None));
        book.sync(b, claimed_by(2, None));
        assert!(
            !book.blocked(a1) && !book.blocked(b1),
            "inner holds: never blocked"
        );
        book.sync(a1, claimed_by(3, None));
        assert!(book.blocked(a2), "a1 and a2 share a's slot");
        assert!(!book.blocked(b1));
    }

    #[test]
    fn a_narrow_hold_runs_alone() {
        let (tree, mut p) = holds_of("(AND (WHILE (HOLD a) (PLACE x)) (WHILE (HOLD b) (PLACE y)))");
        let (a, b, x, y) = (
            id(&tree, &[0, 0]),
            id(&tree, &[1, 0]),
            id(&tree, &[0, 1]),
            id(&tree, &[1, 1]),
        );
        // Of four agents, all can place x, only 0 and 1 can place y: b is narrow (two able,
        // and two slots of one holder each could hold them both).
        p.needs.insert(a, vec![(x, team(4).into_iter().collect())]);
        p.needs
            .insert(b, vec![(y, [AgentIx(0), AgentIx(1)].into())]);
        let book = HoldBook::new(AgentIx(3), std::sync::Arc::new(p), team(4));
        book.set_live(&team(4));
        book.sync(a, claimed_by(2, None));
        assert!(book.blocked(b));
        book.sync(a, HoldEntry::default());
        book.sync(b, claimed_by(2, None));
        assert!(book.blocked(a), "nor does anything start beside it");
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

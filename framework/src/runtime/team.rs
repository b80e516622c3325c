//! A team run: spawn every agent (and through it every node actor), let them work, and collect
//! what happened. Nothing here schedules: once spawned, the agents decide alone.

use super::agent::{lock_agent, AgentCell, AgentCore};
use super::behaviour::BoxFuture;
use super::behaviour::{BehaviourBook, Body};
use super::context::{AgentContext, AgentSlot, PanicDice};
use super::gateway::{Gateway, LinkStats};
use super::holds::{self, kept_hold, kept_holds, while_depth, HoldBook, Needs, Sure};
use super::node::plan::TreePlan;
use super::protocol::AgentIx;
use super::record::{Clock, Listener, Recorder};
use super::rules::RuleBook;
use super::supervise::RestartLimit;
use super::supervisor::{Schedule, Stall, TeamActor, TeamArgs, TeamEnd, TeamMember};
use super::transport::{Delays, LinkFaults, LocalNetwork, PeerTransport};
use crate::task::{GoalKind, Node, NodeId, Path, Tree};
use crate::trace::Trace;
use ractor::Actor;
use std::collections::{HashMap, HashSet};
use std::sync::Arc;
use std::time::Duration;
use thiserror::Error;
use tokio::sync::mpsc;

pub(crate) use super::supervisor::TeamMsg;

/// One member of a team: its name and its body.
#[derive(Clone)]
pub struct Member {
    /// The agent's name (`robot1`, `pr2-1`).
    pub name: String,
    /// Its body: perception and arm.
    pub body: Arc<dyn Body>,
}

/// A node actor to make fail at a virtual time, to prove that supervision restarts it.
#[derive(Clone, Debug, PartialEq)]
pub struct Fault {
    /// When, in virtual time from the start.
    pub at: Duration,
    /// Which agent (index in the team).
    pub agent: usize,
    /// Which node.
    pub path: Path,
}

/// Why a team could not run a task.
#[derive(Debug, Error)]
pub enum RunError {
    /// The team has no members.
    #[error("the team has no agents")]
    NoAgents,
    /// Two members share a name.
    #[error("two agents are named `{0}`")]
    DuplicateName(String),
    /// A goal kind in the tree has no rule in the rule book.
    #[error("node {path}: no rule for goal kind `{kind}`")]
    UnknownGoal {
        /// Where.
        path: Path,
        /// The kind's head word.
        kind: String,
    },
    /// No agent of the team can carry out a leaf.
    #[error("node {path} {leaf}: no agent of the team can do it ({why})")]
    Unable {
        /// Where.
        path: Path,
        /// The leaf.
        leaf: String,
        /// Why.
        why: String,
    },
    /// A WHILE that the team cannot carry out.
    #[error("node {path}: {why}")]
    While {
        /// Where.
        path: Path,
        /// Why.
        why: String,
    },
    /// An actor could not be spawned.
    #[error("could not start the team: {0}")]
    Spawn(String),
    /// The tree breaks a limit or a rule of its own (see [`crate::task::check`]).
    #[error(transparent)]
    Tree(#[from] crate::task::TreeError),
    /// A fault schedule names an agent the team does not have.
    #[error("no agent of the team is named `{0}`")]
    UnknownAgent(String),
}

/// What a run gives back.
#[derive(Debug)]
pub struct RunReport {
    /// Every event, in order.
    pub trace: Trace,
    /// Whether every agent saw the whole task done before the time limit.
    pub completed: bool,
    /// Virtual seconds from start to the last agent seeing the task done (or to the limit).
    pub makespan: f64,
    /// Node messages handled, over all agents.
    pub messages: u64,
    /// Leaf potentials evaluated by parents on their leaves' behalf, over all agents.
    pub evaluations: u64,
    /// Actors in the run: one per node per agent, plus the agents.
    pub actors: usize,
    /// Why the run ended unfinished before its time limit, when it did: the first leaf no
    /// living agent can do any more, and why.
    pub stall: Option<Stall>,
    /// The agents that died during the run, in the order they died.
    pub dead: Vec<String>,
    /// What the agents' gateways counted, over all agents.
    pub links: LinkStats,
}

/// What a process that runs one agent of a team spread over processes does once its agent saw
/// the task done (`true`) or gave up, before its gateway stops: typically, wait until its peers
/// are done too, so that its last messages reach them (see [`Team::linger`]).
pub type Linger = Arc<dyn Fn(bool) -> BoxFuture<'static, ()> + Send + Sync>;

/// A team ready to carry out tasks.
#[derive(Clone)]
pub struct Team {
    members: Vec<Member>,
    rules: RuleBook,
    behaviours: BehaviourBook,
    delays: Option<Delays>,
    link_faults: LinkFaults,
    node_panics: Option<(f64, u64)>,
    faults: Vec<Fault>,
    kills: Vec<(String, Duration)>,
    lates: Vec<(String, Duration)>,
    limits: (RestartLimit, RestartLimit),
    rto: Option<Duration>,
    limit: Duration,
    listener: Option<Listener>,
    transport: Option<Arc<dyn PeerTransport>>,
    local: Option<String>,
    rejoin: bool,
    clock: Clock,
    linger: Option<Linger>,
    /// Observed members (people), by name, with what drives them.
    observers: HashMap<String, Arc<dyn super::human::Observer>>,
    /// How robots settle collisions with observed members.
    judge: Option<Arc<dyn super::human::CollisionJudge>>,
    recovery: Option<super::recovery::Recovery>,
}

impl Team {
    /// A team with no members yet, whose goal nodes follow `rules` and whose leaves run the
    /// behaviours of `behaviours`.
    pub fn new(rules: RuleBook, behaviours: BehaviourBook) -> Team {
        Team {
            members: Vec::new(),
            rules,
            behaviours,
            delays: None,
            link_faults: LinkFaults::default(),
            node_panics: None,
            faults: Vec::new(),
            kills: Vec::new(),
            lates: Vec::new(),
            limits: (RestartLimit::NODES, RestartLimit::AGENT),
            rto: None,
            limit: Duration::from_secs(24 * 3600),
            listener: None,
            transport: None,
            local: None,
            rejoin: false,
            clock: Clock::Runtime,
            linger: None,
            observers: HashMap::new(),
            judge: None,
            recovery: None,
        }
    }

    /// Carries peer messages over `transport` instead of a [`LocalNetwork`] made for the run
    /// (whose delays and link faults then do not apply). Every agent of the team must be
    /// attached to the same network, in this process or in others.
    pub fn transport(mut self, transport: Arc<dyn PeerTransport>) -> Team {
        self.transport = Some(transport);
        self
    }

    /// Runs only the member named `name` in this process: the others are its peers elsewhere,
    /// reached through [`Team::transport`]. Every process must build the team with the same
    /// members in the same order (an agent's index in the team names it on the wire).
    pub fn local_member(mut self, name: impl Into<String>) -> Team {
        self.local = Some(name.into());
        self
    }

    /// With [`Team::local_member`]: the agent joins a team already at work (it was restarted,
    /// or started late): it asks its peers what they know before it decides anything.
    pub fn rejoin(mut self) -> Team {
        self.rejoin = true;
        self
    }

    /// How the run tells the time of its events and claim stamps (default: the runtime's
    /// clock, virtual time when it is paused).
    pub fn clock(mut self, clock: Clock) -> Team {
        self.clock = clock;
        self
    }

    /// Called once the run's end is known, before the agents stop (see [`Linger`]).
    pub fn linger(mut self, linger: Linger) -> Team {
        self.linger = Some(linger);
        self
    }

    /// Adds a member.
    pub fn member(mut self, name: impl Into<String>, body: Arc<dyn Body>) -> Team {
        self.members.push(Member {
            name: name.into(),
            body,
        });
        self
    }

    /// Adds an observed member (a person): its leaves are driven by what `observer` sees it do,
    /// never by decisions of its own (see [`super::human`]).
    pub fn observed_member(
        mut self,
        name: impl Into<String>,
        body: Arc<dyn Body>,
        observer: Arc<dyn super::human::Observer>,
    ) -> Team {
        let name = name.into();
        self.observers.insert(name.clone(), observer);
        self.member(name, body)
    }

    /// Robots settle a collision (an observed member going for the leaf they work on) with
    /// `judge`; without one the member's claim is refused.
    pub fn collisions(mut self, judge: Arc<dyn super::human::CollisionJudge>) -> Team {
        self.judge = Some(judge);
        self
    }

    /// Whether the member named `name` is observed (a person).
    pub fn is_observed(&self, name: &str) -> bool {
        self.observers.contains_key(name)
    }

    /// Delays every peer message by a seeded random time in `[min, max]`.
    pub fn delays(mut self, delays: Delays) -> Team {
        self.delays = Some(delays);
        self
    }

    /// Loses and repeats peer messages on purpose (each with its probability, seeded); the
    /// agents' gateways resend and de-duplicate.
    pub fn link_faults(mut self, faults: LinkFaults) -> Team {
        self.link_faults = faults;
        self
    }

    /// Makes each message a node actor handles fail it with probability `p` (seeded).
    pub fn node_panics(mut self, p: f64, seed: u64) -> Team {
        self.node_panics = (p > 0.0).then_some((p, seed));
        self
    }

    /// Makes a node actor fail during the run.
    pub fn fault(mut self, fault: Fault) -> Team {
        self.faults.push(fault);
        self
    }

    /// Kills the agent named `name` at `at` (virtual time from the start): it dies and never
    /// comes back; its teammates redo its unfinished work.
    pub fn kill(mut self, name: impl Into<String>, at: Duration) -> Team {
        self.kills.push((name.into(), at));
        self
    }

    /// The agent named `name` joins the team only at `at`.
    pub fn late(mut self, name: impl Into<String>, at: Duration) -> Team {
        self.lates.push((name.into(), at));
        self
    }

    /// How often an agent restarts its node actors, and the team an agent, before giving up
    /// (default [`RestartLimit::NODES`] and [`RestartLimit::AGENT`]).
    pub fn restart_limits(mut self, nodes: RestartLimit, agent: RestartLimit) -> Team {
        self.limits = (nodes, agent);
        self
    }

    /// How long a gateway waits for an acknowledgement before sending a message again
    /// (default: 250 ms, or twice the longest delay plus 100 ms).
    pub fn retransmission_time(mut self, rto: Duration) -> Team {
        self.rto = Some(rto);
        self
    }

    /// Gives up when the task is not done after this much (virtual) time. Default: a day.
    pub fn time_limit(mut self, limit: Duration) -> Team {
        self.limit = limit;
        self
    }

    /// Calls `listener` with every event as it happens (for live output).
    pub fn listener(mut self, listener: Listener) -> Team {
        self.listener = Some(listener);
        self
    }

    /// Watches every attempt at a leaf (but holds) for faults and talks each issue over with
    /// a person (chapter 5): each agent runs `recovery`'s monitors and dialogue in actors of
    /// its own (see [`recovery`](super::recovery)).
    pub fn recovery(mut self, recovery: super::recovery::Recovery) -> Team {
        self.recovery = Some(recovery);
        self
    }

    /// The members.
    pub fn members(&self) -> &[Member] {
        &self.members
    }

    /// Checks, before anything starts, that the team can carry out `tree`: every goal kind
    /// has a rule, every leaf has an agent able to do it, every WHILE has a holder and a
    /// teammate.
    pub fn check(&self, tree: &Tree) -> Result<(), RunError> {
        self.checked(tree).map(|_| ())
    }

    /// [`Team::check`], giving back what each hold's action needs (a run's hold admission
    /// reads it too, so it is worked out once).
    fn checked(&self, tree: &Tree) -> Result<(Needs, Sure), RunError> {
        // First, before anything walks the tree: its size and depth are bounded.
        crate::task::check(tree)?;
        if self.members.is_empty() {
            return Err(RunError::NoAgents);
        }
        for (i, m) in self.members.iter().enumerate() {
            if self.members[..i].iter().any(|o| o.name == m.name) {
                return Err(RunError::DuplicateName(m.name.clone()));
            }
        }
        let (needs, sure) = self.hold_needs(tree);
        let excluded = self.hold_exclusions(&needs);
        let ids: HashMap<Path, NodeId> = tree
            .nodes()
            .into_iter()
            .enumerate()
            .map(|(i, (p, _))| (p, NodeId(i as u32)))
            .collect();
        for (path, node) in tree.nodes() {
            match node {
                Node::Goal(goal) => {
                    if self.rules.get(&goal.kind).is_none() {
                        return Err(RunError::UnknownGoal {
                            path,
                            kind: goal.kind.head().to_string(),
                        });
                    }
                    if goal.kind == GoalKind::While {
                        self.check_while(&path, node, &ids, &excluded)?;
                    }
                    if path.0.is_empty() {
                        self.check_nesting(node)?;
                    }
                }
                Node::Leaf(leaf) => {
                    let behaviour = self.behaviours.for_leaf(leaf);
                    if !self
                        .members
                        .iter()
                        .any(|m| behaviour.potential(leaf, m.body.as_ref()) > 0.0)
                    {
                        let why = if self
                            .members
                            .iter()
                            .all(|m| m.body.locate(&leaf.object).is_none())
                        {
                            format!("no agent knows an object `{}`", leaf.object)
                        } else {
                            "it is out of every agent's reach or grasp".to_string()
                        };
                        return Err(RunError::Unable {
                            path,
                            leaf: leaf.to_string(),
                            why,
                        });
                    }
                }
            }
        }
        Ok((needs, sure))
    }

    /// Each slot of hold admission holds one chain of nested WHILEs and keeps one arm to work
    /// (see the runtime's `holds` module), so WHILEs nested `d` deep need `d` holders and one
    /// more agent.
    fn check_nesting(&self, root: &Node) -> Result<(), RunError> {
        let depth = while_depth(root, &|n: &Node| {
            kept_hold(n, &self.rules, &self.behaviours)
        });
        let n = self.members.len();
        if depth >= 2 && n <= depth {
            return Err(RunError::While {
                path: Path::root(),
                why: format!(
                    "WHILEs nested {depth} deep need {} agents ({depth} holding at once, one \
                     working), and the team has {n}",
                    depth + 1
                ),
            });
        }
        Ok(())
    }

    /// For each member, the holds it must never take: those whose WHILE's action has a leaf
    /// that this member alone can do. Holding, it would wait for itself forever.
    fn hold_exclusions(&self, needs: &Needs) -> Vec<HashSet<NodeId>> {
        let mut out = vec![HashSet::new(); self.members.len()];
        for (&hold, needs) in needs {
            for (_, able) in needs {
                if let [only] = able.iter().collect::<Vec<_>>().as_slice() {
                    out[only.0 as usize].insert(hold);
                }
            }
        }
        out
    }

    /// For each hold a WHILE keeps: the leaves of its action, each with the members able to
    /// do it (by their potential now, before the start); and for those leaves and the holds,
    /// the members likely to succeed.
    fn hold_needs(&self, tree: &Tree) -> (Needs, Sure) {
        let kept = kept_holds(tree, &self.rules, &self.behaviours);
        let mut out = (Needs::new(), Sure::new());
        if kept.is_empty() {
            return out;
        }
        let nodes = tree.nodes();
        let index: HashMap<&Path, usize> =
            nodes.iter().enumerate().map(|(i, (p, _))| (p, i)).collect();
        // Each leaf's able agents, asked once however many WHILEs enclose it.
        let mut able: HashMap<usize, std::collections::BTreeSet<AgentIx>> = HashMap::new();
        for (hold, (hold_path, _)) in nodes.iter().enumerate() {
            if !kept.contains(hold_path) {
                continue;
            }
            let Some((_, up)) = hold_path.0.split_last() else {
                continue;
            };
            let Some(&goal) = index.get(&Path(up.to_vec())) else {
                continue;
            };
            // The WHILE's subtree is a run of the preorder: its leaves are all in it.
            let end = goal + nodes[goal].1.size();
            let mut needs = Vec::new();
            for (id, (_, node)) in nodes.iter().enumerate().take(end).skip(goal) {
                let Some(leaf) = node.as_leaf() else { continue };
                if id == hold {
                    continue;
                }
                let agents = able.entry(id).or_insert_with(|| {
                    let behaviour = self.behaviours.for_leaf(leaf);
                    (0..self.members.len())
                        .filter(|&m| behaviour.potential(leaf, self.members[m].body.as_ref()) > 0.0)
                        .map(|m| AgentIx(m as u16))
                        .collect()
                });
                needs.push((NodeId(id as u32), agents.clone()));
                self.note_sure(id, leaf, &mut out.1);
            }
            if let Some(leaf) = nodes[hold].1.as_leaf() {
                self.note_sure(hold, leaf, &mut out.1);
            }
            out.0.insert(NodeId(hold as u32), needs);
        }
        out
    }

    /// Notes in `sure` who is likely to carry out `leaf` (node `id`), if its behaviour weighs
    /// outcomes: able to, with a chance of at least [`CONFIDENT`](super::ability::CONFIDENT).
    fn note_sure(&self, id: usize, leaf: &crate::task::Leaf, sure: &mut Sure) {
        let key = NodeId(id as u32);
        if sure.contains_key(&key) {
            return;
        }
        let behaviour = self.behaviours.for_leaf(leaf);
        let mut likely = std::collections::BTreeSet::new();
        for (m, member) in self.members.iter().enumerate() {
            let body = member.body.as_ref();
            match behaviour.ability(leaf, body) {
                None => return,
                Some(c)
                    if c >= super::ability::CONFIDENT && behaviour.potential(leaf, body) > 0.0 =>
                {
                    likely.insert(AgentIx(m as u16));
                }
                Some(_) => {}
            }
        }
        sure.insert(key, likely);
    }

    fn check_while(
        &self,
        path: &Path,
        node: &Node,
        ids: &HashMap<Path, NodeId>,
        excluded: &[HashSet<NodeId>],
    ) -> Result<(), RunError> {
        if self.members.len() < 2 {
            return Err(RunError::While {
                path: path.clone(),
                why: "a WHILE needs two agents: one to hold, one to work, and the team has one"
                    .into(),
            });
        }
        let Some(hold) = node
            .children()
            .iter()
            .filter_map(Node::as_leaf)
            .find(|l| self.behaviours.for_leaf(l).holds())
        else {
            return Err(RunError::While {
                path: path.clone(),
                why: "a WHILE needs a HOLD behaviour child".into(),
            });
        };
        let behaviour = self.behaviours.for_leaf(hold);
        let able: Vec<usize> = (0..self.members.len())
            .filter(|&m| behaviour.potential(hold, self.members[m].body.as_ref()) > 0.0)
            .collect();
        if able.is_empty() {
            return Err(RunError::While {
                path: path.clone(),
                why: format!("no agent of the team can hold {}", hold.object),
            });
        }
        let id =
            kept_hold(node, &self.rules, &self.behaviours).and_then(|i| ids.get(&path.child(i)));
        if let Some(id) = id {
            if able.iter().all(|&m| excluded[m].contains(id)) {
                let names: Vec<&str> = able
                    .iter()
                    .map(|&m| self.members[m].name.as_str())
                    .collect();
                let who = if names.len() == 1 {
                    "it is"
                } else {
                    "each of them is"
                };
                return Err(RunError::While {
                    path: path.clone(),
                    why: format!(
                        "only {} can hold {}, and {who} also the only agent able to do a leaf \
                         of its action",
                        names.join(", "),
                        hold.object
                    ),
                });
            }
        }
        Ok(())
    }

    fn index_of(&self, name: &str) -> Result<AgentIx, RunError> {
        self.members
            .iter()
            .position(|m| m.name == name)
            .map(|i| AgentIx(i as u16))
            .ok_or_else(|| RunError::UnknownAgent(name.to_string()))
    }

    /// Carries out `tree` with the whole team and returns what happened. Runs on whatever
    /// clock the tokio runtime has: paused (virtual time) in tests and by default in the CLI.
    ///
    /// The run ends when every living agent has seen the task done; or, unfinished, when no
    /// living agent can make progress any more (see [`RunReport::stall`]), or at the time
    /// limit.
    pub async fn run(&self, tree: &Tree) -> Result<RunReport, RunError> {
        let (needs, sure) = self.checked(tree)?;
        let n = self.members.len();
        let mut schedule = Schedule::default();
        for (name, at) in &self.kills {
            schedule.kills.push((self.index_of(name)?, *at));
        }
        for (name, at) in &self.lates {
            schedule.lates.push((self.index_of(name)?, *at));
        }
        let local = match &self.local {
            Some(name) => Some(self.index_of(name)?),
            None => None,
        };
        if let (Some(ix), true) = (local, self.rejoin) {
            schedule.lates.push((ix, Duration::ZERO));
        }
        let ids: HashMap<Path, NodeId> = tree
            .nodes()
            .into_iter()
            .enumerate()
            .map(|(i, (p, _))| (p, NodeId(i as u32)))
            .collect();
        for f in &self.faults {
            if let (Some(id), true) = (ids.get(&f.path), f.agent < n) {
                schedule.faults.push((AgentIx(f.agent as u16), *id, f.at));
            }
        }
        let plan = Arc::new(
            TreePlan::build(tree, &self.rules, &self.behaviours).map_err(|why| {
                RunError::UnknownGoal {
                    path: Path::root(),
                    kind: why,
                }
            })?,
        );
        let (recorder, mut events) = Recorder::with_clock(self.listener.clone(), self.clock);
        let transport: Arc<dyn PeerTransport> = match &self.transport {
            Some(t) => t.clone(),
            None => LocalNetwork::new(n, self.delays, self.link_faults),
        };
        let kept = kept_holds(tree, &self.rules, &self.behaviours);
        let mut holds_plan = holds::plan(tree, |path, _| kept.contains(path));
        holds_plan.needs = needs;
        holds_plan.sure = sure;
        let holds_plan = Arc::new(holds_plan);
        let max_delay = self.delays.map_or(Duration::ZERO, |d| d.max);
        let rto = self.rto.unwrap_or_else(|| {
            (max_delay * 2 + Duration::from_millis(100)).max(Duration::from_millis(250))
        });
        let everyone: Vec<AgentIx> = (0..n).map(|i| AgentIx(i as u16)).collect();
        let mut members = Vec::with_capacity(n);
        for (i, member) in self.members.iter().enumerate() {
            let ix = AgentIx(i as u16);
            if local.is_some_and(|l| l != ix) {
                continue;
            }
            let slot = Arc::new(AgentSlot::default());
            let ctx = Arc::new(AgentContext {
                ix,
                name: member.name.clone(),
                gateway: Gateway::start(ix, transport.clone(), slot.clone(), rto),
                recorder: recorder.clone(),
                body: member.body.clone(),
                holds: HoldBook::new(ix, holds_plan.clone(), everyone.iter().copied()),
                plan: plan.clone(),
                agent: slot,
                panics: self
                    .node_panics
                    .map(|(p, seed)| PanicDice::new(p, seed ^ (0x51_7cc1_b727 * (i as u64 + 1)))),
                human: self
                    .observers
                    .get(&member.name)
                    .map(|o| Arc::new(super::human::Link::new(o.clone(), plan.nodes.len()))),
                judge: if self.observers.contains_key(&member.name) {
                    None
                } else {
                    self.judge.clone()
                },
                recovery: self
                    .recovery
                    .clone()
                    .map(|r| Arc::new(super::recovery::Rig::new(r))),
            });
            let cell: AgentCell = AgentCore::new(&ctx);
            members.push(TeamMember { ctx, cell });
        }
        let cells: Vec<(Arc<AgentContext>, AgentCell)> = members
            .iter()
            .map(|m| (m.ctx.clone(), m.cell.clone()))
            .collect();
        let (end_tx, mut end_rx) = mpsc::unbounded_channel();
        let spawned = Actor::spawn(
            None,
            TeamActor,
            TeamArgs {
                members,
                network: transport.clone(),
                schedule,
                limits: self.limits,
                // One agent of a team spread over processes cannot see its peers' arms: it must
                // not judge the team stuck from its own quiet (its time limit still applies).
                quiet_window: if local.is_some() {
                    self.limit
                } else {
                    Duration::from_secs(60) + max_delay * 4 + rto * 64
                },
                end: end_tx,
            },
        )
        .await;
        let (team, handle) = spawned.map_err(|e| RunError::Spawn(e.to_string()))?;
        let end = tokio::time::timeout(self.limit, end_rx.recv())
            .await
            .ok()
            .flatten();
        let makespan = recorder.now();
        let messages = recorder.messages();
        let evaluations = recorder.evaluations();
        if let Some(linger) = &self.linger {
            linger(end.as_ref().is_some_and(|e| e.completed)).await;
        }
        team.stop(None);
        let _ = handle.await;
        let mut links = LinkStats::default();
        for (ctx, cell) in &cells {
            ctx.gateway.stop();
            ctx.agent.clear();
            lock_agent(cell).stop_actors(true);
            let s = ctx.gateway.stats();
            links.sent += s.sent;
            links.resent += s.resent;
            links.duplicates += s.duplicates;
        }
        drop(cells);
        drop(recorder);
        // Let the actors that were told to stop finish their last messages.
        tokio::task::yield_now().await;
        let mut trace = Trace::default();
        while let Ok(e) = events.try_recv() {
            trace.events.push(e);
        }
        let (completed, stall, dead) = match end {
            Some(TeamEnd {
                completed,
                stall,
                dead,
            }) => (completed, stall, dead),
            None => (false, None, Vec::new()),
        };
        Ok(RunReport {
            completed,
            makespan,
            messages,
            evaluations,
            actors: n * (tree.root.size() + 1),
            trace,
            stall,
            dead,
            links,
        })
    }
}

/// Runs `future` on a single-threaded tokio runtime whose clock is paused: virtual time, so a
/// ten-minute task finishes in milliseconds, the same way every time.
pub fn block_on_virtual<F: std::future::Future>(future: F) -> std::io::Result<F::Output> {
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .start_paused(true)
        .build()?;
    Ok(rt.block_on(future))
}

/// Runs `future` on a single-threaded tokio runtime on the wall clock (`--realtime`).
pub fn block_on_realtime<F: std::future::Future>(future: F) -> std::io::Result<F::Output> {
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()?;
    Ok(rt.block_on(future))
}

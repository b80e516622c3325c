//! The agent actor: one per team member. It supervises its node actors (restarting a failed
//! one over its kept state, within a restart limit), owns the arm (at most one behaviour at a
//! time), and routes peer messages and peer liveness news to its nodes.
//!
//! The arm's cycle, driven only by messages:
//!
//! ```text
//!  Idle --Wake--> Deciding --best leaf--> Acquiring --ORs committed--> Claiming --won--> Working
//!   ^                |  no leaf               | refused                     | lost         |
//!   +----------------+------------------------+-----------------------------+--------------+
//! ```
//!
//! Everything the agent must not lose lives in an [`AgentCell`] that the team supervisor keeps:
//! when the agent's own actor fails, the team spawns a new one over the same cell, which
//! respawns every node actor over its kept state, has each resynchronise, and picks the arm's
//! cycle up where it was (a behaviour under way carries on; its end, reported while the actor
//! was down, is found in the cell).

use super::behaviour::{Act, Failure, Outcome};
use super::context::AgentContext;
use super::node::plan::PlanKind;
use super::node::{lock, CoreCell, NodeActor, NodeArgs, NodeCore, RoleState};
use super::protocol::{AgentMsg, LeafMsg, NodeMsg};
use super::recovery::gate::{Gate, GatedBody};
use super::recovery::rig::{hold, Which};
use super::recovery::{Rig, Then};
use super::supervise::{RestartLimit, RestartLog};
use super::team::TeamMsg;
use crate::task::NodeId;
use crate::trace::EventKind;
use ractor::{Actor, ActorId, ActorProcessingErr, ActorRef, SupervisionEvent};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, MutexGuard};
use tokio::sync::watch;
use tokio::task::AbortHandle;

/// Consecutive refused acquisitions after which an agent stops retrying until woken: a guard
/// against a livelock that the protocol should never produce.
const FUTILE_LIMIT: u32 = 10_000;

pub(crate) struct AgentActor;

/// What an agent actor is spawned with: its context, its kept state, and its team.
pub(crate) struct AgentArgs {
    pub ctx: Arc<AgentContext>,
    pub cell: AgentCell,
    pub team: ActorRef<TeamMsg>,
    /// Node restarts allowed before the agent gives up (and fails to its team).
    pub limit: RestartLimit,
    /// The agent joins a team already at work: its nodes ask their peers what they know.
    pub late: bool,
}

pub(crate) struct Slot {
    pub cell: CoreCell,
    pub actor: Option<ActorRef<NodeMsg>>,
}

/// Where the arm stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Arm {
    Idle,
    Deciding { round: u64 },
    Acquiring { acq: u64, leaf: NodeId },
    Claiming { acq: u64, leaf: NodeId },
    Working { leaf: NodeId },
}

/// An agent's kept state.
pub(crate) struct AgentCore {
    pub nodes: Vec<Slot>,
    by_actor: HashMap<ActorId, NodeId>,
    pub arm: Arm,
    round: u64,
    acq: u64,
    dirty: bool,
    futile: u32,
    release: Option<watch::Sender<bool>>,
    /// The behaviour being carried out has started holding (HOLD).
    pub held: bool,
    /// The last behaviour that ended, and how: repeated to its leaf if the leaf's actor fails
    /// before it hears.
    ended: Option<(NodeId, Outcome)>,
    /// The last leaf whose work was stopped to be tried again (interrupted): repeated to it
    /// if its actor fails before it hears.
    retried: Option<NodeId>,
    /// Written by the running behaviour before it tells the agent, so an end or a hold told
    /// while the agent's actor was down is not lost.
    unreported_end: Option<(NodeId, Outcome)>,
    unreported_hold: Option<NodeId>,
    /// The running behaviour, to stop it if the agent dies.
    task: Option<AbortHandle>,
    root_done: bool,
    restarts: RestartLog,
    /// How many actors this agent has had (more than one: it was restarted).
    incarnation: u32,
    /// An observed agent (a person's): its leaves are taken on what its observer sees, never
    /// by a decision round.
    observed: bool,
    /// The observer's task, to stop it when the agent dies or the run ends.
    observer_task: Option<AbortHandle>,
    /// Fault recovery's rig (its monitor and dialogue actors), if the team has it.
    rig: Option<Arc<Rig>>,
}

/// The cell holding an agent's kept state.
pub(crate) type AgentCell = Arc<Mutex<AgentCore>>;

/// Locks an agent's cell (a poisoned one holds the state as the failed actor left it).
pub(crate) fn lock_agent(cell: &AgentCell) -> MutexGuard<'_, AgentCore> {
    cell.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl AgentCore {
    /// A new agent's state: one node cell per node of the plan, no actors yet.
    pub fn new(ctx: &AgentContext) -> AgentCell {
        let nodes = ctx
            .plan
            .nodes
            .iter()
            .map(|p| Slot {
                cell: Arc::new(Mutex::new(NodeCore::new(p))),
                actor: None,
            })
            .collect();
        Arc::new(Mutex::new(AgentCore {
            nodes,
            by_actor: HashMap::new(),
            arm: Arm::Idle,
            round: 0,
            acq: 0,
            dirty: false,
            futile: 0,
            release: None,
            held: false,
            ended: None,
            retried: None,
            unreported_end: None,
            unreported_hold: None,
            task: None,
            root_done: false,
            restarts: RestartLog::default(),
            incarnation: 0,
            observed: ctx.human.is_some(),
            observer_task: None,
            rig: ctx.recovery.clone(),
        }))
    }

    /// The attempt under way is over before its behaviour ended: nothing held, nothing left to
    /// report of it.
    fn forget_attempt(&mut self) {
        self.held = false;
        self.release = None;
        self.unreported_end = None;
        self.unreported_hold = None;
    }

    /// Stops every node actor and the running behaviour (the agent died, or its actor failed
    /// and is about to be respawned).
    pub fn stop_actors(&mut self, behaviour_too: bool) {
        for slot in &mut self.nodes {
            if let Some(a) = slot.actor.take() {
                a.stop(None);
            }
        }
        self.by_actor.clear();
        if let Some(rig) = &self.rig {
            rig.stop_all();
        }
        if behaviour_too {
            if let Some(t) = self.task.take() {
                t.abort();
            }
            if let Some(t) = self.observer_task.take() {
                t.abort();
            }
        }
    }

    /// Whether the agent can make no progress by itself: its arm is idle, or holding for a team
    /// that has to act.
    pub fn quiet(&self) -> bool {
        match self.arm {
            Arm::Idle => true,
            Arm::Working { .. } => self.held,
            _ => false,
        }
    }

    fn tell(&self, node: NodeId, msg: NodeMsg) {
        self.told(node, msg);
    }

    /// Tells `node` `msg`; whether it reached a mailbox.
    fn told(&self, node: NodeId, msg: NodeMsg) -> bool {
        match self.nodes.get(node.0 as usize).map(|s| &s.actor) {
            Some(Some(actor)) => actor.cast(msg).is_ok(),
            _ => false,
        }
    }

    /// Tells `leaf` the arm's work on it is over (`msg`: finished, or to be retried). The leaf
    /// wakes the arm once its new state is recorded, so the next leaf's `working` never comes
    /// before this one's end; a leaf that is down (it hears the end again when respawned) does
    /// not hold the arm up.
    fn end_work(&mut self, leaf: NodeId, msg: NodeMsg) {
        self.arm = Arm::Idle;
        if !self.told(leaf, msg) {
            self.decide();
        }
    }

    fn tell_all(&self, msg: impl Fn() -> NodeMsg) {
        for slot in &self.nodes {
            if let Some(a) = &slot.actor {
                let _ = a.cast(msg());
            }
        }
    }

    /// Starts a decision round: the root asks its active subtrees for their best leaf.
    fn decide(&mut self) {
        if self.root_done || self.nodes.is_empty() || self.observed {
            self.arm = Arm::Idle;
            return;
        }
        self.round += 1;
        self.dirty = false;
        self.arm = Arm::Deciding { round: self.round };
        self.tell(NodeId(0), NodeMsg::Bid { round: self.round });
    }

    /// An acquisition or claim was refused: decide again (the refusal changed what the nodes
    /// know), unless refusals keep coming without progress.
    fn refused(&mut self, ctx: &AgentContext) {
        self.futile += 1;
        self.arm = Arm::Idle;
        if self.futile < FUTILE_LIMIT {
            self.decide();
        } else {
            tracing::error!(agent = %ctx.name, "{FUTILE_LIMIT} refusals in a row; waiting for news");
            self.futile = 0;
        }
    }
}

impl Actor for AgentActor {
    type Msg = AgentMsg;
    type State = AgentHandle;
    type Arguments = AgentArgs;

    async fn pre_start(
        &self,
        myself: ActorRef<AgentMsg>,
        args: AgentArgs,
    ) -> Result<AgentHandle, ActorProcessingErr> {
        let restart = {
            let mut core = lock_agent(&args.cell);
            core.incarnation += 1;
            core.incarnation > 1
        };
        let cells: Vec<CoreCell> = lock_agent(&args.cell)
            .nodes
            .iter()
            .map(|s| s.cell.clone())
            .collect();
        let mut actors = Vec::with_capacity(cells.len());
        for cell in cells {
            actors.push(spawn_node(&myself, cell, args.ctx.clone()).await?);
        }
        {
            let mut core = lock_agent(&args.cell);
            core.by_actor.clear();
            for (i, actor) in actors.iter().enumerate() {
                core.by_actor.insert(actor.get_id(), NodeId(i as u32));
                core.nodes[i].actor = Some(actor.clone());
            }
            // Wire parents and children before any message flows.
            for (i, slot) in core.nodes.iter().enumerate() {
                let plan = args.ctx.plan.node(NodeId(i as u32));
                let mut node = lock(&slot.cell);
                node.parent = plan.parent.map(|(p, _)| actors[p.0 as usize].clone());
                if let RoleState::Goal(g) = &mut node.role {
                    for (c, id) in plan.children.iter().enumerate() {
                        g.children[c] = Some(actors[id.0 as usize].clone());
                    }
                }
            }
        }
        Rig::spawn_all(&args.ctx, &myself).await?;
        // Who is in the team now: news of arrivals and deaths before this actor was there to
        // hear them (or while it was down) is in the gateway.
        args.ctx.holds.set_live(&args.ctx.gateway.live_peers());
        args.ctx.agent.set(myself.clone());
        Ok(AgentHandle {
            ctx: args.ctx,
            cell: args.cell,
            team: args.team,
            limit: args.limit,
            late: args.late,
            restart,
        })
    }

    async fn post_start(
        &self,
        myself: ActorRef<AgentMsg>,
        state: &mut AgentHandle,
    ) -> Result<(), ActorProcessingErr> {
        let mut core = lock_agent(&state.cell);
        if state.restart {
            // Every node lost its mailbox: each asks around (the root's activation comes from
            // here). Then the arm picks up.
            core.tell_all(|| NodeMsg::Resync);
            core.tell(NodeId(0), NodeMsg::Activation(true));
            match core.arm {
                Arm::Idle | Arm::Deciding { .. } => core.decide(),
                Arm::Acquiring { acq, leaf } => {
                    core.tell(leaf, NodeMsg::Leaf(LeafMsg::Abandon { acq }));
                    core.decide();
                }
                Arm::Claiming { acq, leaf } => {
                    core.tell(leaf, NodeMsg::Leaf(LeafMsg::Settled { acq }))
                }
                Arm::Working { .. } => {}
            }
            if let Some(leaf) = core.unreported_hold {
                let _ = myself.cast(AgentMsg::Holding { leaf });
            }
            if let Some((leaf, _)) = &core.unreported_end {
                let _ = myself.cast(AgentMsg::BehaviourEnded { leaf: *leaf });
            }
            if core.root_done {
                let _ = state.team.cast(TeamMsg::RootDone(state.ctx.ix));
            }
            if let Some(rig) = &core.rig {
                rig.repeat(&myself);
            }
        } else {
            if state.late {
                core.tell_all(|| NodeMsg::Resync);
                core.tell(NodeId(0), NodeMsg::Activation(true));
            } else {
                // The whole tree's first activations, in place (no peer's message has reached
                // a node yet, and no node has had a message).
                let cells: Vec<_> = core.nodes.iter().map(|n| n.cell.clone()).collect();
                super::node::activate_tree(&cells, &state.ctx);
            }
            super::human::start_observer(&mut core.observer_task, &state.ctx);
        }
        // Peers' messages go straight to the nodes from now on, after what this start told
        // them (a restarted node's resync first).
        let nodes = core.nodes.iter().map(|n| n.actor.clone()).collect();
        state.ctx.agent.set_nodes(nodes);
        Ok(())
    }

    async fn post_stop(
        &self,
        _myself: ActorRef<AgentMsg>,
        state: &mut AgentHandle,
    ) -> Result<(), ActorProcessingErr> {
        // The node actors go with the agent's actor (a next incarnation spawns new ones over
        // their cells); a behaviour under way carries on unless the team stops it.
        state.ctx.agent.clear_nodes();
        lock_agent(&state.cell).stop_actors(false);
        Ok(())
    }

    async fn handle(
        &self,
        _myself: ActorRef<AgentMsg>,
        msg: AgentMsg,
        state: &mut AgentHandle,
    ) -> Result<(), ActorProcessingErr> {
        let ctx = state.ctx.clone();
        let mut core = lock_agent(&state.cell);
        tracing::trace!(agent = %ctx.name, arm = ?core.arm, ?msg, "agent message");
        match msg {
            AgentMsg::Wake => {
                if core.arm == Arm::Idle {
                    core.decide();
                } else {
                    core.dirty = true;
                }
            }
            AgentMsg::RoundResult { round, offer } => {
                if core.arm != (Arm::Deciding { round }) {
                    return Ok(());
                }
                match offer {
                    Some(offer) => {
                        core.acq += 1;
                        let acq = core.acq;
                        core.arm = Arm::Acquiring {
                            acq,
                            leaf: offer.leaf,
                        };
                        core.tell(offer.leaf, NodeMsg::Leaf(LeafMsg::Start { acq }));
                    }
                    None => {
                        core.arm = Arm::Idle;
                        if core.dirty {
                            core.decide();
                        }
                    }
                }
            }
            AgentMsg::Acquired { acq } => {
                if let Arm::Acquiring { acq: a, leaf } = core.arm {
                    if a == acq {
                        core.arm = Arm::Claiming { acq, leaf };
                        core.tell(leaf, NodeMsg::Leaf(LeafMsg::Claim { acq }));
                    }
                }
            }
            AgentMsg::AcquireFailed { acq } => {
                if let Arm::Acquiring { acq: a, leaf } = core.arm {
                    if a == acq {
                        core.tell(leaf, NodeMsg::Leaf(LeafMsg::Abandon { acq }));
                        super::human::tell_news(&ctx, super::human::News::Lost(leaf));
                        core.refused(&ctx);
                    }
                }
            }
            AgentMsg::ClaimSettled { acq, won } => {
                if let Arm::Claiming { acq: a, leaf } = core.arm {
                    if a == acq {
                        if won && core.observed {
                            core.futile = 0;
                            core.arm = Arm::Working { leaf };
                            super::human::tell_news(&ctx, super::human::News::Won(leaf));
                        } else if won {
                            core.futile = 0;
                            perform(&mut core, &state.cell, &ctx, leaf);
                        } else {
                            super::human::tell_news(&ctx, super::human::News::Lost(leaf));
                            core.refused(&ctx);
                        }
                    }
                }
            }
            AgentMsg::BehaviourEnded { leaf } => {
                let Some((l, outcome)) = core.unreported_end.take_if(|(l, _)| *l == leaf) else {
                    return Ok(());
                };
                if core.arm != (Arm::Working { leaf: l }) {
                    return Ok(());
                }
                if let Outcome::Failed(why) = &outcome {
                    let kind = if why.is_grasp() {
                        EventKind::GraspFailed
                    } else {
                        EventKind::BehaviourFailed {
                            reason: why.to_string(),
                        }
                    };
                    ctx.recorder
                        .record(&ctx.name, &ctx.plan.node(leaf).path, kind);
                }
                core.ended = Some((leaf, outcome.clone()));
                core.held = false;
                core.release = None;
                core.task = None;
                core.unreported_hold = None;
                core.end_work(leaf, NodeMsg::Leaf(LeafMsg::Finished(outcome)));
            }
            AgentMsg::Step { leaf, step } => {
                ctx.recorder.record(
                    &ctx.name,
                    &ctx.plan.node(leaf).path,
                    EventKind::Step { step },
                );
            }
            AgentMsg::Holding { leaf } => {
                if core.arm == (Arm::Working { leaf }) && !core.held {
                    core.held = true;
                    core.tell(leaf, NodeMsg::Leaf(LeafMsg::HoldStarted));
                }
            }
            AgentMsg::ReleaseHold { leaf } => {
                if core.arm == (Arm::Working { leaf }) {
                    if let Some(tx) = &core.release {
                        let _ = tx.send(true);
                    }
                }
            }
            AgentMsg::RootDone => {
                if !core.root_done {
                    core.root_done = true;
                    let _ = state.team.cast(TeamMsg::RootDone(ctx.ix));
                }
            }
            AgentMsg::PeerGone(peer) => {
                // The gateway tells the nodes itself, in order with the peer's messages.
                ctx.holds.set_present(peer, false);
                if core.arm == Arm::Idle {
                    core.decide();
                }
            }
            AgentMsg::PeerJoined(peer) => {
                ctx.holds.set_present(peer, true);
                // A larger team may admit a hold that was waiting (more slots): decide again.
                if core.arm == Arm::Idle {
                    core.decide();
                }
            }
            AgentMsg::Sighting(sighting) => sighted(&mut core, &ctx, sighting),
            AgentMsg::Collision { leaf, with } => {
                collision(&core, &ctx, leaf, with);
            }
            AgentMsg::Interrupted { leaf } => {
                if core.arm == (Arm::Working { leaf }) && !core.held {
                    tracing::info!(agent = %ctx.name, node = %ctx.plan.node(leaf).path, "work interrupted: its leaf was deactivated");
                    if let Some(t) = core.task.take() {
                        t.abort();
                    }
                    ctx.body.halt();
                    if ctx.plan.node(leaf).shows_done(ctx.body.as_ref()) {
                        // Stopped too late: the world shows the leaf carried out (the object is
                        // where it belongs), so it is done, not to be done again.
                        core.forget_attempt();
                        core.ended = Some((leaf, Outcome::Done));
                        core.end_work(leaf, NodeMsg::Leaf(LeafMsg::Finished(Outcome::Done)));
                    } else {
                        // The leaf is free again at once (tried again, not failed); the arm
                        // decides again once withdrawn.
                        stand_down(&mut core, &ctx, leaf, LeafMsg::Retry);
                    }
                }
            }
            AgentMsg::CollisionSettled { leaf, keep } => {
                collision_settled(&mut core, &ctx, leaf, keep);
            }
            AgentMsg::Withdrawn { leaf } => {
                if core.arm == (Arm::Working { leaf }) {
                    core.arm = Arm::Idle;
                    core.decide();
                }
            }
            AgentMsg::InjectFault { node } => core.tell(node, NodeMsg::Fault),
            AgentMsg::Fail => return Err("injected agent fault".into()),
            AgentMsg::Resolved { leaf } => settled(&mut core, &state.cell, &ctx, leaf),
        }
        Ok(())
    }

    async fn handle_supervisor_evt(
        &self,
        myself: ActorRef<AgentMsg>,
        event: SupervisionEvent,
        state: &mut AgentHandle,
    ) -> Result<(), ActorProcessingErr> {
        if let SupervisionEvent::ActorFailed(cell, error) = event {
            let recovery = {
                let mut core = lock_agent(&state.cell);
                match core.by_actor.contains_key(&cell.get_id()) {
                    true => None,
                    false => {
                        let which = core.rig.as_ref().and_then(|r| r.owns(cell.get_id()));
                        let now = tokio::time::Instant::now();
                        Some((
                            which,
                            which.is_some() && core.restarts.allow(now, &state.limit),
                        ))
                    }
                }
            };
            if let Some((which, allowed)) = recovery {
                return restart_recovery(&myself, state, which, allowed, &error.to_string()).await;
            }
            let id = {
                let mut core = lock_agent(&state.cell);
                let Some(id) = core.by_actor.remove(&cell.get_id()) else {
                    return Ok(());
                };
                let now = tokio::time::Instant::now();
                if !core.restarts.allow(now, &state.limit) {
                    let path = &state.ctx.plan.node(id).path;
                    return Err(format!(
                        "node {path} failed {} times within {:?}, the last time with: {error}",
                        state.limit.max + 1,
                        state.limit.within
                    )
                    .into());
                }
                id
            };
            restart_node(&myself, state, id, &error.to_string()).await?;
        }
        Ok(())
    }
}

/// The agent actor's state: its context, its kept cell, and how to reach its team.
pub(crate) struct AgentHandle {
    ctx: Arc<AgentContext>,
    cell: AgentCell,
    team: ActorRef<TeamMsg>,
    limit: RestartLimit,
    late: bool,
    restart: bool,
}

/// Spawns a node actor over `cell`, supervised by the agent `myself`.
async fn spawn_node(
    myself: &ActorRef<AgentMsg>,
    cell: CoreCell,
    ctx: Arc<AgentContext>,
) -> Result<ActorRef<NodeMsg>, ractor::SpawnErr> {
    let (actor, _) =
        Actor::spawn_linked(None, NodeActor, NodeArgs { cell, ctx }, myself.get_cell()).await?;
    Ok(actor)
}

/// Starts the behaviour of `leaf` on the arm.
fn perform(core: &mut AgentCore, cell: &AgentCell, ctx: &Arc<AgentContext>, leaf: NodeId) {
    let plan = ctx.plan.node(leaf);
    let super::node::plan::PlanKind::Leaf { behaviour, .. } = &plan.kind else {
        return;
    };
    // A new attempt: watched for faults (but a hold), by a gate of its own.
    let gate = match &ctx.recovery {
        Some(rig) if !behaviour.holds() => Some(Gate::new(
            rig.clone(),
            leaf,
            plan_leaf(ctx, leaf),
            plan.path.clone(),
            ctx.name.clone(),
            ctx.recorder.clone(),
            ctx.agent.clone(),
        )),
        _ => None,
    };
    if let Some(rig) = &ctx.recovery {
        *hold(&rig.current) = gate.clone();
    }
    perform_with(core, cell, ctx, leaf, behaviour.clone(), gate);
}

/// The leaf data of leaf node `leaf`.
fn plan_leaf(ctx: &AgentContext, leaf: NodeId) -> crate::task::Leaf {
    match &ctx.plan.node(leaf).kind {
        super::node::plan::PlanKind::Leaf { leaf, .. } => leaf.clone(),
        super::node::plan::PlanKind::Goal { .. } => crate::task::Leaf::bare(""),
    }
}

/// Starts `behaviour` on the arm for `leaf`, behind `gate` when the attempt is watched.
fn perform_with(
    core: &mut AgentCore,
    cell: &AgentCell,
    ctx: &Arc<AgentContext>,
    leaf: NodeId,
    behaviour: Arc<dyn super::behaviour::Behaviour>,
    gate: Option<Arc<Gate>>,
) {
    let leaf_data = plan_leaf(ctx, leaf);
    core.arm = Arm::Working { leaf };
    core.held = false;
    core.retried = None;
    core.unreported_end = None;
    core.unreported_hold = None;
    let (tx, rx) = watch::channel(false);
    core.release = Some(tx);
    let steps = {
        let (ctx, gate) = (ctx.clone(), gate.clone());
        Arc::new(move |step: &str| {
            if let Some(gate) = &gate {
                gate.step(step);
            }
            ctx.recorder.record(
                &ctx.name,
                &ctx.plan.node(leaf).path,
                EventKind::Step {
                    step: step.to_string(),
                },
            );
        })
    };
    let holding = {
        let (cell, slot) = (cell.clone(), ctx.agent.clone());
        Arc::new(move || {
            lock_agent(&cell).unreported_hold = Some(leaf);
            slot.tell(AgentMsg::Holding { leaf });
        })
    };
    let body: Arc<dyn super::behaviour::Body> = match gate {
        Some(gate) => Arc::new(GatedBody {
            inner: ctx.body.clone(),
            gate,
        }),
        None => ctx.body.clone(),
    };
    let act = Act::new(leaf_data, body, steps, holding, rx);
    let job = tokio::spawn(behaviour.perform(act));
    core.task = Some(job.abort_handle());
    let (cell, slot) = (cell.clone(), ctx.agent.clone());
    tokio::spawn(async move {
        let outcome = match job.await {
            Ok(outcome) => outcome,
            Err(e) if e.is_cancelled() => return,
            Err(e) => Outcome::Failed(Failure::Panicked(e.to_string())),
        };
        lock_agent(&cell).unreported_end = Some((leaf, outcome));
        slot.tell(AgentMsg::BehaviourEnded { leaf });
    });
}

/// Restarts the failed actor of node `id` over its kept state, rewires its neighbours to the
/// new actor, and has it resynchronise.
async fn restart_node(
    myself: &ActorRef<AgentMsg>,
    state: &mut AgentHandle,
    id: NodeId,
    error: &str,
) -> Result<(), ActorProcessingErr> {
    let ctx = state.ctx.clone();
    let plan = ctx.plan.node(id);
    tracing::warn!(agent = %ctx.name, node = %plan.path, error, "node actor failed; restarting it with its state");
    ctx.recorder
        .record(&ctx.name, &plan.path, EventKind::Restarted);
    let cell = lock_agent(&state.cell).nodes[id.0 as usize].cell.clone();
    let actor = spawn_node(myself, cell, ctx.clone()).await?;
    let mut core = lock_agent(&state.cell);
    core.by_actor.insert(actor.get_id(), id);
    core.nodes[id.0 as usize].actor = Some(actor.clone());
    ctx.agent.set_node(id, actor.clone());
    // The node's own references come from the agent's table, not from what it last heard: a
    // neighbour's `Rewire` may have died in the failed mailbox.
    {
        let mut node = lock(&core.nodes[id.0 as usize].cell);
        node.parent = plan
            .parent
            .and_then(|(p, _)| core.nodes[p.0 as usize].actor.clone());
        if let RoleState::Goal(g) = &mut node.role {
            for (c, child) in plan.children.iter().enumerate() {
                g.children[c] = core.nodes[child.0 as usize].actor.clone();
            }
        }
    }
    if let Some((p, index)) = plan.parent {
        core.tell(
            p,
            NodeMsg::Rewire {
                parent: None,
                child: Some((index, actor.clone())),
            },
        );
    }
    for c in &plan.children {
        core.tell(
            *c,
            NodeMsg::Rewire {
                parent: Some(actor.clone()),
                child: None,
            },
        );
    }
    let _ = actor.cast(NodeMsg::Resync);
    // The root's activation comes from the agent, not a parent: say it again.
    if plan.parent.is_none() {
        let _ = actor.cast(NodeMsg::Activation(true));
    }
    // What this agent told the leaf may have died with its mailbox: say it again (both
    // messages are ignored by a leaf that already knows).
    if core.retried == Some(id) {
        // Its work was stopped to be tried again (the arm may still be withdrawing): a leaf
        // still at work in its kept state goes free.
        let _ = actor.cast(NodeMsg::Leaf(LeafMsg::Retry));
    } else if core.arm == (Arm::Working { leaf: id }) {
        if core.held {
            let _ = actor.cast(NodeMsg::Leaf(LeafMsg::HoldStarted));
        }
    } else if let Some((leaf, outcome)) = &core.ended {
        if *leaf == id {
            let _ = actor.cast(NodeMsg::Leaf(LeafMsg::Finished(outcome.clone())));
        }
    }
    // An abandonment told while a leaf was down was lost with its mailbox: a leaf the arm is
    // not acquiring or claiming hears that no acquisition of it is under way.
    let on_it = matches!(core.arm,
        Arm::Acquiring { leaf, .. } | Arm::Claiming { leaf, .. } if leaf == id);
    if !on_it && matches!(plan.kind, PlanKind::Leaf { .. }) {
        let _ = actor.cast(NodeMsg::Leaf(LeafMsg::NoAcquisition));
    }
    // A decision round or an acquisition may have lost a message in the failed mailbox:
    // start over. Claims and behaviours carry on (the node's resync repeats claims).
    match core.arm {
        Arm::Deciding { .. } => core.decide(),
        Arm::Acquiring { acq, leaf } => {
            core.tell(leaf, NodeMsg::Leaf(LeafMsg::Abandon { acq }));
            core.arm = Arm::Idle;
            core.decide();
        }
        Arm::Claiming { acq, leaf } if leaf == id => {
            // The settlement may have been lost on the way out: ask the leaf.
            core.tell(leaf, NodeMsg::Leaf(LeafMsg::Settled { acq }));
        }
        _ => {}
    }
    Ok(())
}

/// An observed agent's observer saw its person do something: the arm's cycle follows.
fn sighted(core: &mut AgentCore, ctx: &Arc<AgentContext>, sighting: super::human::Sighting) {
    use super::human::{News, Sighting};
    match sighting {
        Sighting::Intent(leaf) => {
            match core.arm {
                Arm::Idle | Arm::Deciding { .. } => {}
                Arm::Working { leaf: other } if other != leaf => {
                    // The person went from one object to another without finishing it.
                    core.tell(other, NodeMsg::Leaf(LeafMsg::Withdraw));
                }
                Arm::Working { .. } => return,
                Arm::Acquiring { leaf: l, .. } | Arm::Claiming { leaf: l, .. } => {
                    if l != leaf {
                        super::human::tell_news(ctx, News::Lost(leaf));
                    }
                    return;
                }
            }
            let Some(plan) = ctx.plan.nodes.get(leaf.0 as usize) else {
                return;
            };
            if let super::node::plan::PlanKind::Leaf { leaf: l, .. } = &plan.kind {
                let mut fields = serde_json::Map::new();
                fields.insert("object".into(), serde_json::json!(l.object));
                ctx.recorder.record(
                    &ctx.name,
                    &plan.path,
                    EventKind::Note {
                        event: "intent".into(),
                        fields,
                    },
                );
            }
            core.acq += 1;
            let acq = core.acq;
            core.arm = Arm::Acquiring { acq, leaf };
            core.tell(leaf, NodeMsg::Leaf(LeafMsg::Start { acq }));
        }
        Sighting::Handling(leaf) => {
            if core.arm == (Arm::Working { leaf }) {
                core.tell(leaf, NodeMsg::Leaf(LeafMsg::Handled));
            }
        }
        Sighting::Finished(leaf) => {
            if core.arm == (Arm::Working { leaf }) {
                core.tell(leaf, NodeMsg::Leaf(LeafMsg::Finished(Outcome::Done)));
                core.ended = Some((leaf, Outcome::Done));
                core.arm = Arm::Idle;
            }
        }
        Sighting::Left(leaf) => {
            if core.arm == (Arm::Working { leaf }) {
                core.tell(leaf, NodeMsg::Leaf(LeafMsg::Withdraw));
                core.arm = Arm::Idle;
            }
        }
    }
}

/// A leaf this agent works on met a peer's claim: the collision judge settles it (the answer
/// comes back as `CollisionSettled`); with no judge, or the arm elsewhere, the agent goes on.
fn collision(core: &AgentCore, ctx: &Arc<AgentContext>, leaf: NodeId, with: String) {
    // A behaviour that has just ended (its end not yet handled) leaves nothing to settle.
    let ended = core
        .unreported_end
        .as_ref()
        .is_some_and(|(l, _)| *l == leaf);
    let (Some(judge), true, false) = (&ctx.judge, core.arm == (Arm::Working { leaf }), ended)
    else {
        core.tell(leaf, NodeMsg::Leaf(LeafMsg::Contest { keep: true }));
        return;
    };
    let plan = ctx.plan.node(leaf);
    let mut fields = serde_json::Map::new();
    fields.insert("with".into(), serde_json::json!(with));
    ctx.recorder.record(
        &ctx.name,
        &plan.path,
        EventKind::Note {
            event: "collision".into(),
            fields,
        },
    );
    let super::node::plan::PlanKind::Leaf { leaf: l, .. } = &plan.kind else {
        return;
    };
    let call = super::human::CollisionCall {
        robot: ctx.name.clone(),
        with,
        leaf: l.clone(),
        path: plan.path.clone(),
        scribe: super::human::Scribe::new(ctx.recorder.clone(), &ctx.name, plan.path.clone()),
    };
    let answer = judge.settle(call);
    ctx.body.hold_still(true);
    let slot = ctx.agent.clone();
    tokio::spawn(async move {
        let keep = answer.await;
        slot.tell(AgentMsg::CollisionSettled { leaf, keep });
    });
}

/// The collision on `leaf` is settled: go on, or stop — the behaviour stopped, what the
/// gripper held let go, the arm withdrawn — and leave the leaf to the peer.
fn collision_settled(core: &mut AgentCore, ctx: &Arc<AgentContext>, leaf: NodeId, keep: bool) {
    ctx.body.hold_still(false);
    if keep || core.arm != (Arm::Working { leaf }) {
        core.tell(leaf, NodeMsg::Leaf(LeafMsg::Contest { keep: true }));
        return;
    }
    if let Some(t) = core.task.take() {
        t.abort();
    }
    ctx.body.halt();
    let_go(core, ctx, leaf);
}

/// The agent stops its attempt at `leaf` (its behaviour already stopped): nothing held, nothing
/// left to report, the leaf's contest given up, and the arm withdrawn (`Withdrawn` when back).
fn let_go(core: &mut AgentCore, ctx: &Arc<AgentContext>, leaf: NodeId) {
    stand_down(core, ctx, leaf, LeafMsg::Contest { keep: false });
}

/// The agent stops its attempt at `leaf` (its behaviour already stopped): nothing held, nothing
/// left to report, the leaf told `tell`, and the arm withdrawn (`Withdrawn` when back).
fn stand_down(core: &mut AgentCore, ctx: &Arc<AgentContext>, leaf: NodeId, tell: LeafMsg) {
    core.forget_attempt();
    if matches!(tell, LeafMsg::Retry) {
        core.retried = Some(leaf);
    }
    core.tell(leaf, NodeMsg::Leaf(tell));
    let (body, slot) = (ctx.body.clone(), ctx.agent.clone());
    tokio::spawn(async move {
        body.withdraw().await;
        slot.tell(AgentMsg::Withdrawn { leaf });
    });
}

/// A dialogue settled the issue of the attempt at `leaf` under way: the agent does what the
/// settlement says (the arm goes on, another behaviour finishes the leaf, the leaf is done, or
/// it goes back for anyone to take again).
fn settled(core: &mut AgentCore, cell: &AgentCell, ctx: &Arc<AgentContext>, leaf: NodeId) {
    let Some(rig) = ctx.recovery.clone() else {
        return;
    };
    let Some((l, settlement)) = hold(&rig.unacted).take() else {
        return;
    };
    if l != leaf || core.arm != (Arm::Working { leaf }) {
        return;
    }
    let outcome = match settlement.then {
        Then::Resume => return,
        Then::Replace(behaviour) => {
            if let Some(t) = core.task.take() {
                t.abort();
            }
            let gate = hold(&rig.current).clone();
            perform_with(core, cell, ctx, leaf, behaviour, gate);
            return;
        }
        Then::Done => Some(super::behaviour::Outcome::Done),
        Then::Retry => None,
    };
    if let Some(t) = core.task.take() {
        t.abort();
    }
    *hold(&rig.current) = None;
    let_go(core, ctx, leaf);
    match outcome {
        Some(outcome) => {
            core.ended = Some((leaf, outcome.clone()));
            core.end_work(leaf, NodeMsg::Leaf(LeafMsg::Finished(outcome)));
        }
        None => core.end_work(leaf, NodeMsg::Leaf(LeafMsg::Retry)),
    }
}

/// A failed actor that is not a node: the monitor or dialogue actor of fault recovery
/// (`which`) is restarted over its kept state, if the agent's restart limit `allowed` it.
async fn restart_recovery(
    myself: &ActorRef<AgentMsg>,
    state: &AgentHandle,
    which: Option<Which>,
    allowed: bool,
    error: &str,
) -> Result<(), ActorProcessingErr> {
    let (Some(which), Some(rig)) = (which, state.ctx.recovery.clone()) else {
        return Ok(());
    };
    if !allowed {
        return Err(format!(
            "the {which:?} actor failed {} times within {:?}, the last time with: {error}",
            state.limit.max + 1,
            state.limit.within
        )
        .into());
    }
    tracing::warn!(agent = %state.ctx.name, actor = ?which, error, "recovery actor failed; restarting it with its state");
    state.ctx.recorder.record(
        &state.ctx.name,
        &crate::task::Path::root(),
        EventKind::Restarted,
    );
    Rig::spawn(&state.ctx, &rig, which, myself.get_cell()).await?;
    Ok(())
}

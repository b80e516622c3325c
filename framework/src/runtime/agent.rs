//! The agent actor: one per team member. It supervises its node actors (restarting a failed
//! one over its kept state), owns the arm (at most one behaviour at a time), and routes peer
//! messages to its nodes.
//!
//! The arm's cycle, driven only by messages:
//!
//! ```text
//!  Idle --Wake--> Deciding --best leaf--> Acquiring --ORs committed--> Claiming --won--> Working
//!   ^                |  no leaf               | refused                     | lost         |
//!   +----------------+------------------------+-----------------------------+--------------+
//! ```

use super::behaviour::{Act, BehaviourBook, Outcome};
use super::holds::{kept_hold, kept_holds};
use super::node::{
    lock, AgentContext, CoreCell, GoalCore, LeafChild, LeafCore, NodeActor, NodeArgs, NodeCore,
    Role,
};
use super::protocol::{AgentIx, AgentMsg, NodeMsg};
use super::rules::RuleBook;
use crate::task::{Node, NodeId, Tree};
use crate::trace::EventKind;
use ractor::{Actor, ActorId, ActorProcessingErr, ActorRef, SupervisionEvent};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use tokio::sync::{mpsc, watch};

/// Consecutive refused acquisitions after which an agent stops retrying until woken: a guard
/// against a livelock that the protocol should never produce.
const FUTILE_LIMIT: u32 = 10_000;

pub(crate) struct AgentActor;

pub(crate) struct AgentArgs {
    pub ctx: Arc<AgentContext>,
    pub tree: Arc<Tree>,
    pub rules: RuleBook,
    pub behaviours: BehaviourBook,
    pub done: mpsc::UnboundedSender<AgentIx>,
}

struct Slot {
    cell: CoreCell,
    actor: ActorRef<NodeMsg>,
    parent: Option<NodeId>,
    children: Vec<NodeId>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Arm {
    Idle,
    Deciding { round: u64 },
    Acquiring { acq: u64, leaf: NodeId },
    Claiming { acq: u64, leaf: NodeId },
    Working { leaf: NodeId },
}

pub(crate) struct AgentState {
    ctx: Arc<AgentContext>,
    nodes: Vec<Slot>,
    by_actor: HashMap<ActorId, NodeId>,
    arm: Arm,
    round: u64,
    acq: u64,
    dirty: bool,
    futile: u32,
    release: Option<watch::Sender<bool>>,
    /// The behaviour being carried out has started holding (HOLD).
    held: bool,
    /// The last behaviour that ended, and how: repeated to its leaf if the leaf's actor fails
    /// before it hears.
    ended: Option<(NodeId, Outcome)>,
    done: mpsc::UnboundedSender<AgentIx>,
    root_done: bool,
}

impl Actor for AgentActor {
    type Msg = AgentMsg;
    type State = AgentState;
    type Arguments = AgentArgs;

    async fn pre_start(
        &self,
        myself: ActorRef<AgentMsg>,
        args: AgentArgs,
    ) -> Result<AgentState, ActorProcessingErr> {
        let flat = args.tree.nodes();
        let index: HashMap<&crate::task::Path, usize> =
            flat.iter().enumerate().map(|(i, (p, _))| (p, i)).collect();
        let kept = kept_holds(&args.tree, &args.rules, &args.behaviours);
        let mut cells = Vec::with_capacity(flat.len());
        let mut parents = Vec::with_capacity(flat.len());
        let mut kids = Vec::with_capacity(flat.len());
        for (i, (path, node)) in flat.iter().enumerate() {
            let role = match node {
                Node::Goal(goal) => {
                    let rule = args.rules.get(&goal.kind).cloned().ok_or_else(|| {
                        format!("no rule for goal kind {} at {path}", goal.kind.head())
                    })?;
                    let kept = kept_hold(node, &args.rules, &args.behaviours);
                    let holds = (0..goal.children.len()).map(|c| Some(c) == kept).collect();
                    let mut core = GoalCore::new(rule, holds);
                    for (c, child) in goal.children.iter().enumerate() {
                        if let Some(leaf) = child.as_leaf() {
                            core.leaves[c] = Some(LeafChild {
                                id: NodeId(index.get(&path.child(c)).copied().unwrap_or(0) as u32),
                                leaf: leaf.clone(),
                                behaviour: args.behaviours.for_leaf(leaf).clone(),
                            });
                        }
                    }
                    Role::Goal(core)
                }
                Node::Leaf(leaf) => {
                    let behaviour = args.behaviours.for_leaf(leaf).clone();
                    let mut core = LeafCore::new(leaf.clone(), behaviour);
                    // A HOLD that no WHILE keeps is released as soon as it holds: it picks the
                    // object up, holds it a moment and puts it down, like any leaf.
                    core.release_requested = core.behaviour.holds() && !kept.contains(path);
                    Role::Leaf(core)
                }
            };
            cells.push(Arc::new(Mutex::new(NodeCore {
                id: NodeId(i as u32),
                path: path.clone(),
                label: node.label(),
                parent: None,
                agent: Some(myself.clone()),
                active: false,
                shown: None,
                reported: None,
                role,
            })));
            let parent = (!path.0.is_empty()).then(|| {
                let pp = crate::task::Path(path.0[..path.0.len() - 1].to_vec());
                NodeId(index.get(&pp).copied().unwrap_or(0) as u32)
            });
            parents.push(parent);
            kids.push(
                (0..node.children().len())
                    .map(|c| NodeId(index.get(&path.child(c)).copied().unwrap_or(0) as u32))
                    .collect::<Vec<_>>(),
            );
        }
        let mut nodes = Vec::with_capacity(cells.len());
        let mut by_actor = HashMap::with_capacity(cells.len());
        for (i, cell) in cells.into_iter().enumerate() {
            let actor = spawn_node(&myself, cell.clone(), args.ctx.clone()).await?;
            by_actor.insert(actor.get_id(), NodeId(i as u32));
            nodes.push(Slot {
                cell,
                actor,
                parent: parents[i],
                children: kids[i].clone(),
            });
        }
        // Wire parents and children before any message flows.
        for slot in &nodes {
            let mut core = lock(&slot.cell);
            if let Some(p) = slot.parent {
                let index = nodes[p.0 as usize]
                    .children
                    .iter()
                    .position(|c| *c == core.id)
                    .unwrap_or(0);
                core.parent = Some((nodes[p.0 as usize].actor.clone(), index));
            }
            if let Role::Goal(g) = &mut core.role {
                for (c, id) in slot.children.iter().enumerate() {
                    g.children[c] = Some(nodes[id.0 as usize].actor.clone());
                }
            }
        }
        Ok(AgentState {
            ctx: args.ctx,
            nodes,
            by_actor,
            arm: Arm::Idle,
            round: 0,
            acq: 0,
            dirty: false,
            futile: 0,
            release: None,
            held: false,
            ended: None,
            done: args.done,
            root_done: false,
        })
    }

    async fn post_start(
        &self,
        _myself: ActorRef<AgentMsg>,
        state: &mut AgentState,
    ) -> Result<(), ActorProcessingErr> {
        if let Some(root) = state.nodes.first() {
            let _ = root.actor.cast(NodeMsg::Activation(true));
        }
        Ok(())
    }

    async fn post_stop(
        &self,
        myself: ActorRef<AgentMsg>,
        _state: &mut AgentState,
    ) -> Result<(), ActorProcessingErr> {
        myself.stop_children(None);
        Ok(())
    }

    async fn handle(
        &self,
        myself: ActorRef<AgentMsg>,
        msg: AgentMsg,
        state: &mut AgentState,
    ) -> Result<(), ActorProcessingErr> {
        match msg {
            AgentMsg::Wake => {
                if state.arm == Arm::Idle {
                    state.decide();
                } else {
                    state.dirty = true;
                }
            }
            AgentMsg::RoundResult { round, offer } => {
                if state.arm != (Arm::Deciding { round }) {
                    return Ok(());
                }
                match offer {
                    Some(offer) => {
                        state.acq += 1;
                        let acq = state.acq;
                        state.arm = Arm::Acquiring {
                            acq,
                            leaf: offer.leaf,
                        };
                        state.tell(offer.leaf, NodeMsg::Start { acq });
                    }
                    None => {
                        state.arm = Arm::Idle;
                        if state.dirty {
                            state.decide();
                        }
                    }
                }
            }
            AgentMsg::Acquired { acq } => {
                if let Arm::Acquiring { acq: a, leaf } = state.arm {
                    if a == acq {
                        state.arm = Arm::Claiming { acq, leaf };
                        state.tell(leaf, NodeMsg::Claim { acq });
                    }
                }
            }
            AgentMsg::AcquireFailed { acq } => {
                if let Arm::Acquiring { acq: a, leaf } = state.arm {
                    if a == acq {
                        state.tell(leaf, NodeMsg::Abandon { acq });
                        state.refused();
                    }
                }
            }
            AgentMsg::ClaimSettled { acq, won } => {
                if let Arm::Claiming { acq: a, leaf } = state.arm {
                    if a == acq {
                        if won {
                            state.futile = 0;
                            state.perform(&myself, leaf);
                        } else {
                            state.refused();
                        }
                    }
                }
            }
            AgentMsg::BehaviourEnded { leaf, outcome } => {
                if let Outcome::Failed { reason, grasp } = &outcome {
                    let path = lock(&state.nodes[leaf.0 as usize].cell).path.clone();
                    let kind = if *grasp {
                        EventKind::GraspFailed
                    } else {
                        EventKind::BehaviourFailed {
                            reason: reason.clone(),
                        }
                    };
                    state.ctx.recorder.record(&state.ctx.name, &path, kind);
                }
                state.tell(leaf, NodeMsg::Finished(outcome.clone()));
                state.ended = Some((leaf, outcome));
                state.held = false;
                state.release = None;
                state.arm = Arm::Idle;
                state.decide();
            }
            AgentMsg::Step { leaf, step } => {
                let path = lock(&state.nodes[leaf.0 as usize].cell).path.clone();
                state
                    .ctx
                    .recorder
                    .record(&state.ctx.name, &path, EventKind::Step { step });
            }
            AgentMsg::Holding { leaf } => {
                if state.arm == (Arm::Working { leaf }) {
                    state.held = true;
                    state.tell(leaf, NodeMsg::HoldStarted);
                }
            }
            AgentMsg::ReleaseHold { leaf } => {
                if state.arm == (Arm::Working { leaf }) {
                    if let Some(tx) = &state.release {
                        let _ = tx.send(true);
                    }
                }
            }
            AgentMsg::RootDone => {
                if !state.root_done {
                    state.root_done = true;
                    let _ = state.done.send(state.ctx.ix);
                }
            }
            AgentMsg::Peer(env) => {
                if let Some(slot) = state.nodes.get(env.node.0 as usize) {
                    let _ = slot.actor.cast(NodeMsg::Peer {
                        from: env.from,
                        msg: env.msg,
                    });
                }
            }
            AgentMsg::InjectFault { node } => state.tell(node, NodeMsg::Fault),
        }
        Ok(())
    }

    async fn handle_supervisor_evt(
        &self,
        myself: ActorRef<AgentMsg>,
        event: SupervisionEvent,
        state: &mut AgentState,
    ) -> Result<(), ActorProcessingErr> {
        if let SupervisionEvent::ActorFailed(cell, error) = event {
            let Some(id) = state.by_actor.remove(&cell.get_id()) else {
                return Ok(());
            };
            state.restart(&myself, id, &error.to_string()).await?;
        }
        Ok(())
    }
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

impl AgentState {
    fn tell(&self, node: NodeId, msg: NodeMsg) {
        if let Some(slot) = self.nodes.get(node.0 as usize) {
            let _ = slot.actor.cast(msg);
        }
    }

    /// Starts a decision round: the root asks its active subtrees for their best leaf.
    fn decide(&mut self) {
        if self.root_done || self.nodes.is_empty() {
            self.arm = Arm::Idle;
            return;
        }
        self.round += 1;
        self.dirty = false;
        self.arm = Arm::Deciding { round: self.round };
        let _ = self.nodes[0].actor.cast(NodeMsg::Bid { round: self.round });
    }

    /// An acquisition or claim was refused: decide again (the refusal changed what the nodes
    /// know), unless refusals keep coming without progress.
    fn refused(&mut self) {
        self.futile += 1;
        self.arm = Arm::Idle;
        if self.futile < FUTILE_LIMIT {
            self.decide();
        } else {
            tracing::error!(agent = %self.ctx.name, "{FUTILE_LIMIT} refusals in a row; waiting for news");
            self.futile = 0;
        }
    }

    fn perform(&mut self, myself: &ActorRef<AgentMsg>, leaf: NodeId) {
        let (leaf_data, behaviour, path) = {
            let core = lock(&self.nodes[leaf.0 as usize].cell);
            match &core.role {
                Role::Leaf(l) => (l.leaf.clone(), l.behaviour.clone(), core.path.clone()),
                Role::Goal(_) => return,
            }
        };
        self.arm = Arm::Working { leaf };
        self.held = false;
        let (tx, rx) = watch::channel(false);
        self.release = Some(tx);
        let recorder = self.ctx.recorder.clone();
        let name = self.ctx.name.clone();
        let steps = Arc::new(move |step: &str| {
            recorder.record(
                &name,
                &path,
                EventKind::Step {
                    step: step.to_string(),
                },
            );
        });
        let me = myself.clone();
        let holding = Arc::new(move || {
            let _ = me.cast(AgentMsg::Holding { leaf });
        });
        let act = Act::new(leaf_data, self.ctx.body.clone(), steps, holding, rx);
        let job = behaviour.perform(act);
        let me = myself.clone();
        tokio::spawn(async move {
            let outcome = match tokio::spawn(job).await {
                Ok(outcome) => outcome,
                Err(e) => Outcome::Failed {
                    reason: format!("the behaviour panicked: {e}"),
                    grasp: false,
                },
            };
            let _ = me.cast(AgentMsg::BehaviourEnded { leaf, outcome });
        });
    }

    /// Restarts the failed actor of node `id` over its kept state, rewires its neighbours to
    /// the new actor, and has it resynchronise.
    async fn restart(
        &mut self,
        myself: &ActorRef<AgentMsg>,
        id: NodeId,
        error: &str,
    ) -> Result<(), ActorProcessingErr> {
        let slot = &self.nodes[id.0 as usize];
        let (path, index_in_parent) = {
            let core = lock(&slot.cell);
            (core.path.clone(), core.parent.as_ref().map(|(_, i)| *i))
        };
        tracing::warn!(agent = %self.ctx.name, node = %path, error, "node actor failed; restarting it with its state");
        self.ctx
            .recorder
            .record(&self.ctx.name, &path, EventKind::Restarted);
        let actor = spawn_node(myself, slot.cell.clone(), self.ctx.clone()).await?;
        self.by_actor.insert(actor.get_id(), id);
        self.nodes[id.0 as usize].actor = actor.clone();
        let slot = &self.nodes[id.0 as usize];
        if let (Some(p), Some(index)) = (slot.parent, index_in_parent) {
            self.tell(
                p,
                NodeMsg::Rewire {
                    parent: None,
                    child: Some((index, actor.clone())),
                },
            );
        }
        for c in &slot.children {
            self.tell(
                *c,
                NodeMsg::Rewire {
                    parent: Some(actor.clone()),
                    child: None,
                },
            );
        }
        let _ = actor.cast(NodeMsg::Resync);
        // What this agent told the leaf may have died with its mailbox: say it again (both
        // messages are ignored by a leaf that already knows).
        if self.arm == (Arm::Working { leaf: id }) {
            if self.held {
                let _ = actor.cast(NodeMsg::HoldStarted);
            }
        } else if let Some((leaf, outcome)) = &self.ended {
            if *leaf == id {
                let _ = actor.cast(NodeMsg::Finished(outcome.clone()));
            }
        }
        // A decision round or an acquisition may have lost a message in the failed mailbox:
        // start over. Claims and behaviours carry on (the node's resync repeats claims).
        match self.arm {
            Arm::Deciding { .. } => self.decide(),
            Arm::Acquiring { acq, leaf } => {
                self.tell(leaf, NodeMsg::Abandon { acq });
                self.arm = Arm::Idle;
                self.decide();
            }
            _ => {}
        }
        Ok(())
    }
}

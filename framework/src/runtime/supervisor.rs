//! The team supervisor: one per run (per process), the root of the supervision tree.
//!
//! ```text
//!  team supervisor ── links every agent; restarts a failed agent over its kept state (within
//!  │                  its limit) or declares it dead; kills and late joins on schedule;
//!  │                  notices when the run is over (done, or stuck)
//!  ├── agent robot1 ── supervises its node actors; owns the arm; its gateway links it to peers
//!  └── agent robot2 ── ...
//! ```
//!
//! It schedules no work: once spawned, the agents decide alone. It only does what a team's
//! surroundings do — a robot switched off, one switched on later, a crashed controller
//! restarted — and what an observer does: it notices that every living agent has seen the task
//! done, or that nobody can make progress any more (every living agent idle or holding, and no
//! message moving for a while), and then names the leaf that cannot be done and why.

use super::agent::{lock_agent, AgentActor, AgentArgs, AgentCell, Arm};
use super::context::AgentContext;
use super::node::leaf::Claim;
use super::node::plan::PlanKind;
use super::node::{lock, RoleState, MAX_ATTEMPTS};
use super::protocol::{AgentIx, AgentMsg};
use super::supervise::{RestartLimit, RestartLog};
use super::transport::PeerTransport;
use crate::task::{NodeId, Path};
use crate::trace::EventKind;
use ractor::{Actor, ActorProcessingErr, ActorRef, SupervisionEvent};
use std::fmt;
use std::sync::Arc;
use std::time::Duration;
use tokio::sync::mpsc;

/// Why a run cannot finish: the first leaf (in tree order) that the team wants done and no
/// living agent can do any more, and why for each agent.
#[derive(Clone, Debug, PartialEq)]
pub struct Stall {
    /// The leaf's path (`None` when no single leaf is to blame, e.g. every agent died).
    pub path: Option<Path>,
    /// The leaf in notation.
    pub leaf: String,
    /// Why nobody does it.
    pub why: String,
}

impl fmt::Display for Stall {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.path {
            Some(path) => write!(f, "node {path} {}: {}", self.leaf, self.why),
            None => f.write_str(&self.why),
        }
    }
}

/// The supervisor's mailbox.
pub(crate) enum TeamMsg {
    /// This agent saw the whole task done.
    RootDone(AgentIx),
    /// Kill this agent now (`--kill`).
    Kill(AgentIx),
    /// This agent joins now (`--late`).
    Join(AgentIx),
    /// Look whether the run is stuck.
    Watch,
}

/// When the schedule kills agents, lets them join, and fails node actors.
#[derive(Default)]
pub(crate) struct Schedule {
    pub kills: Vec<(AgentIx, Duration)>,
    pub lates: Vec<(AgentIx, Duration)>,
    pub faults: Vec<(AgentIx, NodeId, Duration)>,
}

/// One member as the supervisor keeps it.
pub(crate) struct TeamMember {
    pub ctx: Arc<AgentContext>,
    pub cell: AgentCell,
}

/// How a run ended, told to the caller.
pub(crate) struct TeamEnd {
    pub completed: bool,
    pub stall: Option<Stall>,
    pub dead: Vec<String>,
}

pub(crate) struct TeamArgs {
    pub members: Vec<TeamMember>,
    /// The transport: the supervisor tells it when its agents join and leave.
    pub network: Arc<dyn PeerTransport>,
    pub schedule: Schedule,
    /// Node and agent restart limits.
    pub limits: (RestartLimit, RestartLimit),
    /// How long nothing may move before the run counts as stuck.
    pub quiet_window: Duration,
    pub end: mpsc::UnboundedSender<TeamEnd>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Life {
    Waiting,
    Living,
    Dead,
}

struct Run {
    member: TeamMember,
    actor: Option<ActorRef<AgentMsg>>,
    life: Life,
    done: bool,
    restarts: RestartLog,
}

pub(crate) struct TeamState {
    /// The agents run in this process (every agent of the team, or one of a team spread over
    /// processes), each knowing its index in the team.
    runs: Vec<Run>,
    network: Arc<dyn PeerTransport>,
    limits: (RestartLimit, RestartLimit),
    quiet_window: Duration,
    end: mpsc::UnboundedSender<TeamEnd>,
    dead: Vec<String>,
    last_messages: u64,
    ended: bool,
}

pub(crate) struct TeamActor;

impl Actor for TeamActor {
    type Msg = TeamMsg;
    type State = TeamState;
    type Arguments = TeamArgs;

    async fn pre_start(
        &self,
        myself: ActorRef<TeamMsg>,
        args: TeamArgs,
    ) -> Result<TeamState, ActorProcessingErr> {
        let late: Vec<AgentIx> = args.schedule.lates.iter().map(|(a, _)| *a).collect();
        let mut state = TeamState {
            runs: args
                .members
                .into_iter()
                .map(|member| Run {
                    member,
                    actor: None,
                    life: Life::Waiting,
                    done: false,
                    restarts: RestartLog::default(),
                })
                .collect(),
            network: args.network,
            limits: args.limits,
            quiet_window: args.quiet_window,
            end: args.end,
            dead: Vec::new(),
            last_messages: u64::MAX,
            ended: false,
        };
        // The agents there from the start are all alive before any decides: none may claim
        // a leaf from a team it does not know yet.
        let on_time: Vec<AgentIx> = state
            .runs
            .iter()
            .map(|r| r.member.ctx.ix)
            .filter(|ix| !late.contains(ix))
            .collect();
        for run in &mut state.runs {
            if !late.contains(&run.member.ctx.ix) {
                run.life = Life::Living;
                state.network.join(run.member.ctx.ix);
            }
        }
        for &ix in &on_time {
            state.start(&myself, ix, false).await?;
        }
        for (ix, at) in args.schedule.lates {
            after(at, &myself, TeamMsg::Join(ix));
        }
        for (ix, at) in args.schedule.kills {
            after(at, &myself, TeamMsg::Kill(ix));
        }
        for (ix, node, at) in args.schedule.faults {
            let Some(i) = state.slot(ix) else { continue };
            let slot = state.runs[i].member.ctx.agent.clone();
            tokio::spawn(async move {
                tokio::time::sleep(at).await;
                slot.tell(AgentMsg::InjectFault { node });
            });
        }
        let window = state.quiet_window;
        after(window, &myself, TeamMsg::Watch);
        Ok(state)
    }

    async fn post_stop(
        &self,
        _myself: ActorRef<TeamMsg>,
        state: &mut TeamState,
    ) -> Result<(), ActorProcessingErr> {
        for run in &mut state.runs {
            if let Some(a) = run.actor.take() {
                a.stop(None);
            }
        }
        Ok(())
    }

    async fn handle(
        &self,
        myself: ActorRef<TeamMsg>,
        msg: TeamMsg,
        state: &mut TeamState,
    ) -> Result<(), ActorProcessingErr> {
        match msg {
            TeamMsg::RootDone(ix) => {
                if let Some(run) = state.slot(ix).map(|i| &mut state.runs[i]) {
                    run.done = true;
                }
                state.check_end();
            }
            TeamMsg::Kill(ix) => {
                state.kill(ix, "killed".into());
            }
            TeamMsg::Join(ix) => {
                let Some(i) = state.slot(ix) else {
                    return Ok(());
                };
                let anyone = state.runs.iter().any(|r| r.life == Life::Living);
                if !anyone && state.runs.iter().any(|r| r.life == Life::Dead) {
                    // Nobody is left to tell it what was done: the team died out.
                    let name = state.runs[i].member.ctx.name.clone();
                    state.finish(
                        false,
                        Some(Stall {
                            path: None,
                            leaf: String::new(),
                            why: format!(
                                "every agent of the team died before {name} joined, and nobody is left to tell it what was done"
                            ),
                        }),
                    );
                } else if state.runs[i].life == Life::Waiting && !state.ended {
                    let ctx = state.runs[i].member.ctx.clone();
                    ctx.recorder
                        .record(&ctx.name, &Path::root(), EventKind::Joined);
                    state.start(&myself, ix, true).await?;
                }
            }
            TeamMsg::Watch => {
                state.watch();
                if !state.ended {
                    after(state.quiet_window, &myself, TeamMsg::Watch);
                }
            }
        }
        Ok(())
    }

    async fn handle_supervisor_evt(
        &self,
        myself: ActorRef<TeamMsg>,
        event: SupervisionEvent,
        state: &mut TeamState,
    ) -> Result<(), ActorProcessingErr> {
        if let SupervisionEvent::ActorFailed(cell, error) = event {
            let Some(i) = state.runs.iter().position(|r| {
                r.life == Life::Living
                    && r.actor
                        .as_ref()
                        .is_some_and(|a| a.get_id() == cell.get_id())
            }) else {
                return Ok(());
            };
            let ix = state.runs[i].member.ctx.ix;
            let limit = state.limits.1;
            let now = tokio::time::Instant::now();
            let run = &mut state.runs[i];
            run.actor = None;
            if run.restarts.allow(now, &limit) {
                let ctx = run.member.ctx.clone();
                tracing::warn!(agent = %ctx.name, %error, "agent failed; restarting it with its state");
                ctx.recorder
                    .record(&ctx.name, &Path::root(), EventKind::AgentRestarted);
                ctx.agent.clear_nodes();
                lock_agent(&run.member.cell).stop_actors(false);
                state.start(&myself, ix, false).await?;
            } else {
                state.kill(
                    ix,
                    format!(
                        "failed more than {} times within {:?}: {error}",
                        limit.max, limit.within
                    ),
                );
            }
        }
        Ok(())
    }
}

/// Sends `msg` to the supervisor after `at`.
fn after(at: Duration, team: &ActorRef<TeamMsg>, msg: TeamMsg) {
    let team = team.clone();
    tokio::spawn(async move {
        tokio::time::sleep(at).await;
        let _ = team.cast(msg);
    });
}

impl TeamState {
    /// Where agent `ix` is in `runs`, when it runs in this process.
    fn slot(&self, ix: AgentIx) -> Option<usize> {
        self.runs.iter().position(|r| r.member.ctx.ix == ix)
    }

    /// Spawns agent `ix`'s actor (its first, or a new one over its kept state).
    async fn start(
        &mut self,
        myself: &ActorRef<TeamMsg>,
        ix: AgentIx,
        late: bool,
    ) -> Result<(), ActorProcessingErr> {
        let Some(i) = self.slot(ix) else {
            return Ok(());
        };
        if self.runs[i].life == Life::Waiting {
            // Alive on the network before its actor starts: its first resync reaches its peers.
            self.runs[i].life = Life::Living;
            self.network.join(ix);
        }
        let run = &mut self.runs[i];
        let (agent, _) = Actor::spawn_linked(
            None,
            AgentActor,
            AgentArgs {
                ctx: run.member.ctx.clone(),
                cell: run.member.cell.clone(),
                team: myself.clone(),
                limit: self.limits.0,
                late,
            },
            myself.get_cell(),
        )
        .await?;
        run.actor = Some(agent);
        Ok(())
    }

    /// Agent `ix` dies: its peers hear of it, its actors and its arm stop, and whatever it
    /// held rests where the world puts it.
    fn kill(&mut self, ix: AgentIx, reason: String) {
        let Some(run) = self.slot(ix).map(|i| &mut self.runs[i]) else {
            return;
        };
        if run.life == Life::Dead || self.ended {
            return;
        }
        let was_waiting = run.life == Life::Waiting;
        run.life = Life::Dead;
        let ctx = run.member.ctx.clone();
        self.network.leave(ix);
        ctx.agent.clear();
        ctx.gateway.stop();
        if let Some(a) = run.actor.take() {
            a.stop(None);
        }
        lock_agent(&run.member.cell).stop_actors(true);
        if !was_waiting {
            ctx.body.halt();
        }
        tracing::warn!(agent = %ctx.name, reason, "agent dead");
        ctx.recorder
            .record(&ctx.name, &Path::root(), EventKind::Dead { reason });
        self.dead.push(ctx.name.clone());
        self.check_end();
    }

    fn finish(&mut self, completed: bool, stall: Option<Stall>) {
        if !self.ended {
            self.ended = true;
            let _ = self.end.send(TeamEnd {
                completed,
                stall,
                dead: self.dead.clone(),
            });
        }
    }

    /// Ends the run when every living agent saw the task done, or nobody is left.
    fn check_end(&mut self) {
        let living: Vec<&Run> = self
            .runs
            .iter()
            .filter(|r| r.life == Life::Living)
            .collect();
        if !living.is_empty() && living.iter().all(|r| r.done) {
            self.finish(true, None);
        } else if living.is_empty() && self.runs.iter().all(|r| r.life == Life::Dead) {
            self.finish(
                false,
                Some(Stall {
                    path: None,
                    leaf: String::new(),
                    why: "every agent of the team died".into(),
                }),
            );
        }
    }

    /// Ends the run when nobody can make progress any more: every living agent idle or
    /// holding, nobody waiting to join, and not one message handled for a whole window.
    fn watch(&mut self) {
        if self.ended {
            return;
        }
        let Some(first) = self.runs.first() else {
            return;
        };
        let messages = first.member.ctx.recorder.messages();
        let moved = messages != self.last_messages;
        self.last_messages = messages;
        if moved || self.runs.iter().any(|r| r.life == Life::Waiting) {
            return;
        }
        let living: Vec<&Run> = self
            .runs
            .iter()
            .filter(|r| r.life == Life::Living)
            .collect();
        for r in &living {
            let c = lock_agent(&r.member.cell);
            tracing::debug!(agent = %r.member.ctx.name, arm = ?c.arm, held = c.held, "watch");
        }
        if living.is_empty() || !living.iter().all(|r| lock_agent(&r.member.cell).quiet()) {
            return;
        }
        let stall = self.diagnose();
        tracing::error!(%stall, "the team is stuck");
        self.finish(false, Some(stall));
    }

    /// The first leaf that some living agent's copy wants done (active, not done) and nobody
    /// takes, with each agent's reason.
    fn diagnose(&self) -> Stall {
        let living: Vec<&Run> = self
            .runs
            .iter()
            .filter(|r| r.life == Life::Living)
            .collect();
        let Some(first) = living.first() else {
            return Stall {
                path: None,
                leaf: String::new(),
                why: "every agent of the team died".into(),
            };
        };
        let plan = first.member.ctx.plan.clone();
        for node in &plan.nodes {
            let PlanKind::Leaf {
                leaf, behaviour, ..
            } = &node.kind
            else {
                continue;
            };
            let wanted = living.iter().any(|r| {
                let core = lock_agent(&r.member.cell);
                let n = lock(&core.nodes[node.id.0 as usize].cell);
                n.active && matches!(&n.role, RoleState::Leaf(l) if !l.done)
            });
            // A leaf someone is at work on (a hold kept for the team) is not what is stuck.
            let under_way = living
                .iter()
                .any(|r| lock_agent(&r.member.cell).arm == (Arm::Working { leaf: node.id }));
            if !wanted || under_way {
                continue;
            }
            let mut reasons = Vec::new();
            for r in &self.runs {
                let ctx = &r.member.ctx;
                let why = match r.life {
                    Life::Dead => "died".to_string(),
                    Life::Waiting => "never joined".to_string(),
                    Life::Living => {
                        let core = lock_agent(&r.member.cell);
                        let n = lock(&core.nodes[node.id.0 as usize].cell);
                        let failures = match &n.role {
                            RoleState::Leaf(l) => l.failures,
                            RoleState::Goal(_) => 0,
                        };
                        if let Arm::Working { leaf: other } = core.arm {
                            if core.held && other != node.id {
                                format!("is holding {}", ctx.plan.node(other).label)
                            } else {
                                continue;
                            }
                        } else if failures >= MAX_ATTEMPTS {
                            format!("used its {MAX_ATTEMPTS} attempts")
                        } else if behaviour.potential(leaf, ctx.body.as_ref()) <= 0.0 {
                            unable(leaf, ctx.body.as_ref()).to_string()
                        } else if ctx.holds.blocked(node.id) {
                            "may not take this hold while another is under way".to_string()
                        } else if !n.active {
                            "has it inactive".to_string()
                        } else {
                            match &n.role {
                                RoleState::Leaf(l) if l.claim != Claim::Free => {
                                    format!("is stuck with its claim {}", l.claim.describe())
                                }
                                _ => "is waiting for its teammates".to_string(),
                            }
                        }
                    }
                };
                reasons.push(format!("{} {why}", ctx.name));
            }
            return Stall {
                path: Some(node.path.clone()),
                leaf: node.label.clone(),
                why: format!("no living agent can do it ({})", reasons.join(", ")),
            };
        }
        Stall {
            path: None,
            leaf: String::new(),
            why: "the team is stuck with no leaf left to take".into(),
        }
    }
}

/// Why a body's potential for `leaf` is nil, as precisely as the body tells.
fn unable(leaf: &crate::task::Leaf, body: &dyn super::behaviour::Body) -> &'static str {
    match body.capability(&leaf.object) {
        None => "does not know the object",
        Some(c) if !c.reachable => "cannot reach it",
        Some(c) if c.grasp_score <= 0.0 => "cannot grasp it",
        Some(_) if leaf.target.is_some() || !leaf.is_hold() => {
            if body.destination(leaf).is_none() {
                "cannot reach where it goes"
            } else {
                "cannot reach or grasp it"
            }
        }
        Some(_) => "cannot reach or grasp it",
    }
}

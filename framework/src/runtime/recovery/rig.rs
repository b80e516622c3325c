//! One agent's fault-recovery rig: its hooks, the cells its monitor and dialogue actors keep
//! their state in, where those actors are now, and the settlements the agent has yet to act
//! on. Held by the agent's context, so it outlives every actor it serves.

use super::dialogue::{DialogueActor, DialogueMsg, DialogueState};
use super::gate::Gate;
use super::monitor::{MonitorActor, MonitorMsg, MonitorState};
use super::{Recovery, Settlement};
use crate::runtime::context::AgentContext;
use crate::runtime::protocol::AgentMsg;
use crate::task::{Leaf, NodeId, Path};
use ractor::{Actor, ActorCell, ActorId, ActorRef};
use std::sync::{Arc, Mutex, MutexGuard, RwLock};
use tokio::sync::watch;

/// Locks a rig's mutex; a poisoned one holds the state as a failed actor left it.
pub(crate) fn hold<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// Where one of the rig's actors is now.
pub(crate) struct ActorSlot<M: ractor::Message>(RwLock<Option<ActorRef<M>>>);

impl<M: ractor::Message> Default for ActorSlot<M> {
    fn default() -> Self {
        ActorSlot(RwLock::new(None))
    }
}

impl<M: ractor::Message> ActorSlot<M> {
    fn set(&self, actor: Option<ActorRef<M>>) -> Option<ActorRef<M>> {
        std::mem::replace(
            &mut *self.0.write().unwrap_or_else(|p| p.into_inner()),
            actor,
        )
    }

    /// Sends `msg`; false when the actor is not there to hear it.
    pub fn tell(&self, msg: M) -> bool {
        let a = self.0.read().unwrap_or_else(|p| p.into_inner());
        a.as_ref().is_some_and(|a| a.cast(msg).is_ok())
    }

    fn id(&self) -> Option<ActorId> {
        self.0
            .read()
            .unwrap_or_else(|p| p.into_inner())
            .as_ref()
            .map(|a| a.get_id())
    }
}

/// A dialogue the gate asked for.
#[derive(Clone)]
pub(crate) struct Request {
    /// The dialogue's number in this agent's run.
    pub id: u64,
    pub leaf: Leaf,
    pub path: Path,
    pub issue: String,
}

/// Which of the rig's actors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Which {
    Monitor,
    Dialogue,
}

/// One agent's fault-recovery rig.
pub(crate) struct Rig {
    pub recovery: Recovery,
    pub monitor: ActorSlot<MonitorMsg>,
    pub dialogue: ActorSlot<DialogueMsg>,
    pub monitor_state: Mutex<MonitorState>,
    pub dialogue_state: Mutex<DialogueState>,
    /// Attempts and dialogues numbered so far.
    counters: Mutex<(u64, u64)>,
    /// The last dialogue settled, by number.
    pub settled: watch::Sender<Option<(u64, Settlement)>>,
    /// A settlement the agent was told of but may not have acted on yet (its actor may have
    /// been down): the leaf and what to do.
    pub unacted: Mutex<Option<(NodeId, Settlement)>>,
    /// The gate of the attempt under way.
    pub current: Mutex<Option<Arc<Gate>>>,
}

impl Rig {
    /// A rig for these hooks.
    pub fn new(recovery: Recovery) -> Rig {
        Rig {
            recovery,
            monitor: ActorSlot::default(),
            dialogue: ActorSlot::default(),
            monitor_state: Mutex::new(MonitorState::default()),
            dialogue_state: Mutex::new(DialogueState::default()),
            counters: Mutex::new((0, 0)),
            settled: watch::channel(None).0,
            unacted: Mutex::new(None),
            current: Mutex::new(None),
        }
    }

    /// The next attempt's number.
    pub fn next_attempt(&self) -> u64 {
        let mut c = hold(&self.counters);
        c.0 += 1;
        c.0
    }

    /// Opens a dialogue about `issue` on `leaf` and asks the dialogue actor to hold it; its
    /// number.
    pub fn open_dialogue(&self, leaf: &Leaf, path: &Path, issue: &str) -> u64 {
        let id = {
            let mut c = hold(&self.counters);
            c.1 += 1;
            c.1
        };
        hold(&self.dialogue_state).open = Some(Request {
            id,
            leaf: leaf.clone(),
            path: path.clone(),
            issue: issue.to_string(),
        });
        // If the actor is down, its next incarnation finds the request in its cell.
        self.dialogue.tell(DialogueMsg::Resolve);
        id
    }

    /// Which of this rig's actors `id` is.
    pub fn owns(&self, id: ActorId) -> Option<Which> {
        if self.monitor.id() == Some(id) {
            Some(Which::Monitor)
        } else if self.dialogue.id() == Some(id) {
            Some(Which::Dialogue)
        } else {
            None
        }
    }

    /// Spawns (or respawns) one of the rig's actors, supervised by the agent `agent`.
    pub async fn spawn(
        ctx: &Arc<AgentContext>,
        rig: &Arc<Rig>,
        which: Which,
        agent: ActorCell,
    ) -> Result<(), ractor::SpawnErr> {
        match which {
            Which::Monitor => {
                let (a, _) = Actor::spawn_linked(None, MonitorActor, rig.clone(), agent).await?;
                rig.monitor.set(Some(a));
            }
            Which::Dialogue => {
                let (a, _) =
                    Actor::spawn_linked(None, DialogueActor, (ctx.clone(), rig.clone()), agent)
                        .await?;
                rig.dialogue.set(Some(a));
            }
        }
        Ok(())
    }

    /// Spawns both actors (the agent's actor starts).
    pub async fn spawn_all(
        ctx: &Arc<AgentContext>,
        agent: &ActorRef<AgentMsg>,
    ) -> Result<(), ractor::SpawnErr> {
        if let Some(rig) = &ctx.recovery {
            Rig::spawn(ctx, rig, Which::Monitor, agent.get_cell()).await?;
            Rig::spawn(ctx, rig, Which::Dialogue, agent.get_cell()).await?;
        }
        Ok(())
    }

    /// Stops both actors (the agent's actor stops, or the agent died). A dialogue in the middle
    /// is dropped; a next incarnation replays it from its cell.
    pub fn stop_all(&self) {
        if let Some(a) = self.monitor.set(None) {
            a.stop(None);
        }
        if let Some(a) = self.dialogue.set(None) {
            a.kill();
        }
    }

    /// After the agent's actor restarted: a settlement it was told of while down is told
    /// again.
    pub fn repeat(&self, agent: &ActorRef<AgentMsg>) {
        if let Some((leaf, _)) = hold(&self.unacted).as_ref() {
            let _ = agent.cast(AgentMsg::Resolved { leaf: *leaf });
        }
    }
}

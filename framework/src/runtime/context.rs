//! What every actor of one agent shares: who the agent is, how to reach its actor (which
//! changes when it is restarted), its peers (through its gateway), the world (its body) and the
//! run's recorder.

use super::behaviour::Body;
use super::gateway::Gateway;
use super::holds::HoldBook;
use super::node::plan::TreePlan;
use super::protocol::{AgentIx, AgentMsg};
use super::record::Recorder;
use ractor::ActorRef;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::{Arc, Mutex, RwLock};

/// Where an agent's actor is now: node actors, the gateway and the running behaviour reach
/// their agent through this, so a restarted agent is found at once.
#[derive(Default)]
pub(crate) struct AgentSlot(RwLock<Option<ActorRef<AgentMsg>>>);

impl AgentSlot {
    /// The agent's actor is now `agent`.
    pub fn set(&self, agent: ActorRef<AgentMsg>) {
        *self.0.write().unwrap_or_else(|p| p.into_inner()) = Some(agent);
    }

    /// The agent is gone for good: messages to it are dropped from now on.
    pub fn clear(&self) {
        *self.0.write().unwrap_or_else(|p| p.into_inner()) = None;
    }

    /// Whether an agent's actor is there to hear messages (it is not yet while a team of
    /// separate processes starts: peers may already be talking).
    pub fn is_set(&self) -> bool {
        self.0.read().unwrap_or_else(|p| p.into_inner()).is_some()
    }

    /// Sends `msg` to the agent; false when it is not there to hear it.
    pub fn tell(&self, msg: AgentMsg) -> bool {
        let agent = self.0.read().unwrap_or_else(|p| p.into_inner());
        agent.as_ref().is_some_and(|a| a.cast(msg).is_ok())
    }
}

/// Fault injection: each message a node actor handles makes it fail with probability `p`,
/// drawn from a seeded generator (so a run is the same every time).
pub(crate) struct PanicDice {
    p: f64,
    rng: Mutex<ChaCha8Rng>,
}

impl PanicDice {
    /// Dice that come up "fail" with probability `p`.
    pub fn new(p: f64, seed: u64) -> PanicDice {
        PanicDice {
            p,
            rng: Mutex::new(ChaCha8Rng::seed_from_u64(seed)),
        }
    }

    /// Rolls once.
    pub fn roll(&self) -> bool {
        self.rng
            .lock()
            .map(|mut r| r.random_bool(self.p.clamp(0.0, 1.0)))
            .unwrap_or(false)
    }
}

/// What every node of one agent shares.
pub(crate) struct AgentContext {
    pub ix: AgentIx,
    pub name: String,
    /// The agent's link to its peers.
    pub gateway: Arc<Gateway>,
    pub recorder: Recorder,
    pub body: Arc<dyn Body>,
    /// Hold admission: which holds conflict, and who this agent knows is on each.
    pub holds: HoldBook,
    /// The tree's read-only plan.
    pub plan: Arc<TreePlan>,
    /// The agent's actor.
    pub agent: Arc<AgentSlot>,
    /// Injected node failures, if any.
    pub panics: Option<PanicDice>,
    /// An observed agent's link to its observer (a person's agent); `None` for a robot.
    pub human: Option<Arc<super::human::Link>>,
    /// How this agent settles a collision on a leaf it works on; `None`: the claim is refused.
    pub judge: Option<Arc<dyn super::human::CollisionJudge>>,
    /// Fault recovery with a person, when the team was given it.
    pub recovery: Option<Arc<super::recovery::Rig>>,
}

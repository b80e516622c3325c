//! An agent's body when the world is another process: it perceives from its copy of the
//! world (kept up to date by the world's changes) and acts by asking the world process.

use super::wire::{Act, ActReply, WorldState};
use grove_agents::world::lock;
use grove_agents::{SharedWorld, SimBody};
use grove_framework::runtime::net::engine::{pubsub::Subscriber, Session};
use grove_framework::runtime::net::Keys;
use grove_framework::runtime::{Body, BodyError, BoxFuture, Capability};
use grove_framework::task::Leaf;
use nalgebra::Point3;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// The longest an act may take before the body gives up on the world's answer.
const ACT_TIMEOUT: Duration = Duration::from_secs(600);

/// This process's copy of the world, and the way to the world process.
pub struct WorldLink {
    session: Session,
    keys: Keys,
    copy: SharedWorld,
    seq: AtomicU64,
    _updates: std::sync::Mutex<Option<Subscriber<()>>>,
}

impl WorldLink {
    /// Connects `copy` (built from the same task and team as the world's) to the world
    /// process: asks for its state, within `wait`, and follows its changes from then on.
    pub async fn connect(
        session: Session,
        keys: Keys,
        copy: SharedWorld,
        wait: Duration,
    ) -> anyhow::Result<Arc<WorldLink>> {
        let link = Arc::new(WorldLink {
            session,
            keys,
            copy,
            seq: AtomicU64::new(0),
            _updates: std::sync::Mutex::new(None),
        });
        let weak = Arc::downgrade(&link);
        let sub = link
            .session
            .declare_subscriber(link.keys.world("state"))
            .callback(move |sample| {
                let Some(link) = weak.upgrade() else { return };
                match serde_json::from_slice::<WorldState>(&sample.payload().to_bytes()) {
                    Ok(state) => {
                        if let Err(e) = link.apply(&state) {
                            tracing::error!(%e, "world state");
                        }
                    }
                    Err(e) => tracing::warn!(%e, "dropped a world state that does not decode"),
                }
            })
            .await
            .map_err(|e| anyhow::anyhow!("zenoh: {e}"))?;
        *link._updates.lock().unwrap_or_else(|p| p.into_inner()) = Some(sub);
        // The world's queryable may be declared a moment after its router is up (zenoh
        // issue 588): ask again until it answers.
        let deadline = tokio::time::Instant::now() + wait;
        loop {
            if let Some(state) = link.ask_state().await {
                link.apply(&state).map_err(anyhow::Error::msg)?;
                return Ok(link);
            }
            if tokio::time::Instant::now() >= deadline {
                anyhow::bail!(
                    "no world process answered on {} within {:.0} s (start `grove world` first, \
                     with the same --team)",
                    link.keys.world("state"),
                    wait.as_secs_f64()
                );
            }
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    }

    async fn ask_state(&self) -> Option<WorldState> {
        let replies = self
            .session
            .get(self.keys.world("state"))
            .timeout(Duration::from_secs(2))
            .await
            .ok()?;
        while let Ok(reply) = replies.recv_async().await {
            if let Ok(sample) = reply.result() {
                if let Ok(state) = serde_json::from_slice(&sample.payload().to_bytes()) {
                    return Some(state);
                }
            }
        }
        None
    }

    /// Applies a state newer than the copy's.
    fn apply(&self, state: &WorldState) -> Result<(), String> {
        let mut w = lock(&self.copy);
        if state.seq < self.seq.load(Ordering::SeqCst) {
            return Ok(());
        }
        state.apply(&mut w)?;
        self.seq.store(state.seq, Ordering::SeqCst);
        Ok(())
    }

    async fn act(&self, robot: &str, act: Act) -> Result<(), BodyError> {
        let bytes = serde_json::to_vec(&act).map_err(|e| BodyError::Other(e.to_string()))?;
        let replies = self
            .session
            .get(self.keys.world(&format!("act/{robot}")))
            .payload(bytes)
            .timeout(ACT_TIMEOUT)
            .await
            .map_err(|e| BodyError::Other(format!("the world could not be asked: {e}")))?;
        while let Ok(reply) = replies.recv_async().await {
            let Ok(sample) = reply.result() else { continue };
            let Ok(reply) = serde_json::from_slice::<ActReply>(&sample.payload().to_bytes()) else {
                continue;
            };
            self.apply(&reply.state).map_err(BodyError::Other)?;
            return reply.result.map_err(BodyError::from);
        }
        Err(BodyError::Other("the world process did not answer".into()))
    }
}

/// A robot's body whose world is another process.
pub struct RemoteBody {
    local: SimBody,
    name: String,
    link: Arc<WorldLink>,
}

impl RemoteBody {
    /// Robot `robot` (named `name`) of the world `link` copies.
    pub fn new(link: Arc<WorldLink>, robot: usize, name: String) -> RemoteBody {
        RemoteBody {
            local: SimBody::new(link.copy.clone(), robot),
            name,
            link,
        }
    }
}

impl Body for RemoteBody {
    fn capability(&self, object: &str) -> Option<Capability> {
        self.local.capability(object)
    }

    fn locate(&self, object: &str) -> Option<Point3<f32>> {
        self.local.locate(object)
    }

    fn destination(&self, leaf: &Leaf) -> Option<Point3<f32>> {
        self.local.destination(leaf)
    }

    fn hold_pose(&self, object: &str) -> Option<Point3<f32>> {
        self.local.hold_pose(object)
    }

    fn move_to(&self, to: Point3<f32>) -> BoxFuture<'_, Result<(), BodyError>> {
        Box::pin(self.link.act(
            &self.name,
            Act::Move {
                to: [to.x, to.y, to.z],
            },
        ))
    }

    fn close_gripper(&self, object: &str) -> BoxFuture<'_, Result<(), BodyError>> {
        let act = Act::Close {
            object: object.to_string(),
        };
        Box::pin(self.link.act(&self.name, act))
    }

    fn open_gripper(&self) -> BoxFuture<'_, Result<(), BodyError>> {
        Box::pin(self.link.act(&self.name, Act::Open))
    }
}

//! The gate: the agent's body as a watched behaviour sees it. Every motion (move, close, open)
//! first asks the monitor actor whether the next step may start; on an issue, the gate opens a
//! dialogue and holds the arm still until it is settled. Perception passes straight through.

use super::monitor::MonitorMsg;
use super::rig::{hold, Rig};
use super::Then;
use crate::runtime::behaviour::{Body, BodyError, BoxFuture, Capability};
use crate::runtime::context::AgentSlot;
use crate::runtime::protocol::AgentMsg;
use crate::runtime::record::Recorder;
use crate::task::{Leaf, NodeId, Path};
use crate::trace::EventKind;
use nalgebra::Point3;
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::sync::oneshot;

/// How long the gate waits before asking a monitor again whose answer was lost (it failed and
/// is being restarted).
const ASK_AGAIN: Duration = Duration::from_millis(1);

#[derive(Default)]
struct Progress {
    seq: u64,
    steps: Vec<String>,
    resolutions: Vec<String>,
}

/// One watched attempt at one leaf.
pub(crate) struct Gate {
    rig: Arc<Rig>,
    attempt: u64,
    leaf: NodeId,
    leaf_data: Leaf,
    path: Path,
    agent: String,
    recorder: Recorder,
    slot: Arc<AgentSlot>,
    progress: Mutex<Progress>,
}

impl Gate {
    /// A gate for a new attempt at `leaf` by the agent `agent`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        rig: Arc<Rig>,
        leaf: NodeId,
        leaf_data: Leaf,
        path: Path,
        agent: String,
        recorder: Recorder,
        slot: Arc<AgentSlot>,
    ) -> Arc<Gate> {
        let attempt = rig.next_attempt();
        Arc::new(Gate {
            rig,
            attempt,
            leaf,
            leaf_data,
            path,
            agent,
            recorder,
            slot,
            progress: Mutex::new(Progress::default()),
        })
    }

    /// The behaviour finished step `name`.
    pub fn step(&self, name: &str) {
        hold(&self.progress).steps.push(name.to_string());
    }

    /// Waits until the next step may start: asks the monitor, and on an issue holds the arm
    /// until the dialogue settles it. Returns only when the arm may go on; otherwise the
    /// agent stops the behaviour while this waits.
    async fn pass(&self) {
        loop {
            let (seq, steps, resolutions) = {
                let mut p = hold(&self.progress);
                p.seq += 1;
                (p.seq, p.steps.clone(), p.resolutions.clone())
            };
            let issue = loop {
                let (tx, rx) = oneshot::channel();
                let asked = self.rig.monitor.tell(MonitorMsg::Starting {
                    attempt: self.attempt,
                    seq,
                    agent: self.agent.clone(),
                    leaf: self.leaf_data.clone(),
                    steps: steps.clone(),
                    resolutions: resolutions.clone(),
                    reply: tx,
                });
                if asked {
                    if let Ok(answer) = rx.await {
                        break answer;
                    }
                }
                tokio::time::sleep(ASK_AGAIN).await;
            };
            let Some(issue) = issue else { return };
            tracing::info!(target: "grove::recovery", agent = %self.agent, path = %self.path, issue, "issue");
            self.recorder.record(
                &self.agent,
                &self.path,
                EventKind::Issue {
                    issue: issue.clone(),
                },
            );
            let id = self.rig.open_dialogue(&self.leaf_data, &self.path, &issue);
            let mut settled = self.rig.settled.subscribe();
            let settlement = loop {
                let found = settled
                    .borrow_and_update()
                    .as_ref()
                    .filter(|(d, _)| *d == id)
                    .map(|(_, s)| s.clone());
                if let Some(s) = found {
                    break s;
                }
                if settled.changed().await.is_err() {
                    return std::future::pending().await;
                }
            };
            hold(&self.progress)
                .resolutions
                .push(settlement.resolution.clone());
            let resume = matches!(settlement.then, Then::Resume);
            *hold(&self.rig.unacted) = Some((self.leaf, settlement));
            self.slot.tell(AgentMsg::Resolved { leaf: self.leaf });
            if !resume {
                // The agent stops this behaviour: the arm stays where it is until then.
                return std::future::pending().await;
            }
            // Resumed: the monitors look again before the arm moves (a new question).
        }
    }
}

/// The agent's body behind a gate.
pub(crate) struct GatedBody {
    pub inner: Arc<dyn Body>,
    pub gate: Arc<Gate>,
}

impl Body for GatedBody {
    fn capability(&self, object: &str) -> Option<Capability> {
        self.inner.capability(object)
    }
    fn locate(&self, object: &str) -> Option<Point3<f32>> {
        self.inner.locate(object)
    }
    fn destination(&self, leaf: &Leaf) -> Option<Point3<f32>> {
        self.inner.destination(leaf)
    }
    fn hold_pose(&self, object: &str) -> Option<Point3<f32>> {
        self.inner.hold_pose(object)
    }
    fn move_to(&self, to: Point3<f32>) -> BoxFuture<'_, Result<(), BodyError>> {
        Box::pin(async move {
            self.gate.pass().await;
            self.inner.move_to(to).await
        })
    }
    fn close_gripper(&self, object: &str) -> BoxFuture<'_, Result<(), BodyError>> {
        let object = object.to_string();
        Box::pin(async move {
            self.gate.pass().await;
            self.inner.close_gripper(&object).await
        })
    }
    fn open_gripper(&self) -> BoxFuture<'_, Result<(), BodyError>> {
        Box::pin(async move {
            self.gate.pass().await;
            self.inner.open_gripper().await
        })
    }
    fn halt(&self) {
        self.inner.halt();
    }
}

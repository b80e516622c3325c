//! The monitor actor: one per agent, it runs the [`AttemptWatch`] of the attempt under way.
//! The gate asks it before each motion; its state (the watch, how far it has read, its last
//! answer) lives in the agent's rig, so a restarted monitor carries on, and a question asked
//! again (its answer lost with a failed actor) gets the same answer.

use super::rig::{hold, Rig};
use super::AttemptWatch;
use crate::task::Leaf;
use ractor::{Actor, ActorProcessingErr, ActorRef};
use std::sync::Arc;
use tokio::sync::oneshot;

/// What the monitor keeps.
#[derive(Default)]
pub(crate) struct MonitorState {
    /// The attempt watched, and its watch (`None`: not watched).
    attempt: u64,
    watch: Option<Box<dyn AttemptWatch>>,
    /// Steps and resolutions of the attempt already fed to the watch.
    steps_seen: usize,
    resolutions_seen: usize,
    /// The last question answered: (attempt, sequence number, answer).
    last: Option<(u64, u64, Option<String>)>,
}

/// The monitor actor's mailbox.
pub(crate) enum MonitorMsg {
    /// May the next step of attempt `attempt` start? Carries everything the attempt reported
    /// so far, so a lost message loses nothing.
    Starting {
        attempt: u64,
        /// The question's number within the attempt.
        seq: u64,
        agent: String,
        leaf: Leaf,
        /// Every step the behaviour finished in this attempt, in order.
        steps: Vec<String>,
        /// Every resolution of an issue of this attempt, in order.
        resolutions: Vec<String>,
        /// The issue to raise, if any.
        reply: oneshot::Sender<Option<String>>,
    },
    /// Fault injection (tests): fail now.
    #[allow(dead_code)]
    Fault,
}

pub(crate) struct MonitorActor;

impl Actor for MonitorActor {
    type Msg = MonitorMsg;
    type State = Arc<Rig>;
    type Arguments = Arc<Rig>;

    async fn pre_start(
        &self,
        _myself: ActorRef<MonitorMsg>,
        rig: Arc<Rig>,
    ) -> Result<Arc<Rig>, ActorProcessingErr> {
        Ok(rig)
    }

    async fn handle(
        &self,
        _myself: ActorRef<MonitorMsg>,
        msg: MonitorMsg,
        rig: &mut Arc<Rig>,
    ) -> Result<(), ActorProcessingErr> {
        let MonitorMsg::Starting {
            attempt,
            seq,
            agent,
            leaf,
            steps,
            resolutions,
            reply,
        } = msg
        else {
            return Err("injected monitor fault".into());
        };
        let mut st = hold(&rig.monitor_state);
        if let Some((a, s, answer)) = &st.last {
            if (*a, *s) == (attempt, seq) {
                let _ = reply.send(answer.clone());
                return Ok(());
            }
        }
        if st.attempt != attempt {
            st.attempt = attempt;
            st.watch = rig.recovery.watch.attempt(&agent, &leaf);
            st.steps_seen = 0;
            st.resolutions_seen = 0;
        }
        let mut answer = None;
        let MonitorState {
            watch,
            steps_seen,
            resolutions_seen,
            ..
        } = &mut *st;
        if let Some(watch) = watch {
            while *resolutions_seen < resolutions.len() {
                watch.resolved(&resolutions[*resolutions_seen]);
                *resolutions_seen += 1;
            }
            while *steps_seen < steps.len() {
                let issue = watch.finished(&steps[*steps_seen]);
                *steps_seen += 1;
                if issue.is_some() {
                    answer = issue;
                    break;
                }
            }
            if answer.is_none() && *steps_seen == steps.len() {
                answer = watch.starting();
            }
        }
        st.last = Some((attempt, seq, answer.clone()));
        let _ = reply.send(answer);
        Ok(())
    }
}

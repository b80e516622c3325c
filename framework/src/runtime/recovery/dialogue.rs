//! The dialogue actor: one per agent, it runs the [`Resolver`](super::Resolver) for the issue
//! the gate opened, records its `say`/`hear` lines and the `resolution`, and publishes the
//! settlement. Its state (the open request, the lines spoken so far, the last settlement)
//! lives in the agent's rig: a restarted dialogue actor replays the lines already spoken and
//! carries on from there.

use super::rig::{hold, Request, Rig};
use super::{Settlement, Speaker, Talk};
use crate::runtime::context::AgentContext;
use crate::task::Path;
use crate::trace::EventKind;
use ractor::{Actor, ActorProcessingErr, ActorRef};
use std::sync::{Arc, Mutex};

/// What the dialogue actor keeps.
#[derive(Default)]
pub(crate) struct DialogueState {
    /// The dialogue asked for and not settled yet.
    pub open: Option<Request>,
    /// The lines of the open dialogue spoken so far.
    lines: Arc<Mutex<Vec<(Speaker, String)>>>,
}

/// The dialogue actor's mailbox.
pub(crate) enum DialogueMsg {
    /// Talk the open request over.
    Resolve,
    /// Fault injection (tests): fail now.
    #[allow(dead_code)]
    Fault,
}

pub(crate) struct DialogueActor;

impl Actor for DialogueActor {
    type Msg = DialogueMsg;
    type State = (Arc<AgentContext>, Arc<Rig>);
    type Arguments = (Arc<AgentContext>, Arc<Rig>);

    async fn pre_start(
        &self,
        _myself: ActorRef<DialogueMsg>,
        args: Self::Arguments,
    ) -> Result<Self::State, ActorProcessingErr> {
        Ok(args)
    }

    async fn post_start(
        &self,
        myself: ActorRef<DialogueMsg>,
        state: &mut Self::State,
    ) -> Result<(), ActorProcessingErr> {
        // A dialogue left open by an earlier incarnation goes on.
        if hold(&state.1.dialogue_state).open.is_some() {
            let _ = myself.cast(DialogueMsg::Resolve);
        }
        Ok(())
    }

    async fn handle(
        &self,
        _myself: ActorRef<DialogueMsg>,
        msg: DialogueMsg,
        state: &mut Self::State,
    ) -> Result<(), ActorProcessingErr> {
        if let DialogueMsg::Fault = msg {
            return Err("injected dialogue fault".into());
        }
        let (ctx, rig) = (&state.0, &state.1);
        let (request, lines) = {
            let st = hold(&rig.dialogue_state);
            let Some(request) = st.open.clone() else {
                return Ok(());
            };
            (request, st.lines.clone())
        };
        let replay = hold(&lines).len();
        let record = {
            let (ctx, path) = (ctx.clone(), Path::root());
            Arc::new(move |who: Speaker, text: &str| {
                let kind = match who {
                    Speaker::Robot => EventKind::Say { text: text.into() },
                    Speaker::Person => EventKind::Hear { text: text.into() },
                };
                tracing::info!(target: "grove::dialogue", agent = %ctx.name, ?who, text, "dialogue line");
                ctx.recorder.record(&ctx.name, &path, kind);
            })
        };
        let talk = Talk {
            agent: ctx.name.clone(),
            leaf: request.leaf.clone(),
            issue: request.issue.clone(),
            body: ctx.body.clone(),
            lines: lines.clone(),
            replay,
            said: Arc::new(Mutex::new(0)),
            record,
        };
        let settlement: Settlement = rig.recovery.resolver.resolve(talk).await;
        tracing::info!(target: "grove::dialogue", agent = %ctx.name, path = %request.path, resolution = %settlement.resolution, "resolution");
        ctx.recorder.record(
            &ctx.name,
            &request.path,
            EventKind::Resolution {
                resolution: settlement.resolution.clone(),
            },
        );
        {
            let mut st = hold(&rig.dialogue_state);
            if st.open.as_ref().map(|r| r.id) == Some(request.id) {
                st.open = None;
                st.lines = Arc::new(Mutex::new(Vec::new()));
            }
        }
        rig.settled.send_replace(Some((request.id, settlement)));
        Ok(())
    }
}

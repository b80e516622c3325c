//! The dialogue manager: the teaching [`Conversation`] as a ractor actor, so that a speech
//! front end, a terminal and the runtime can all talk to one dialogue.
//!
//! ```text
//! caller ──DialogueMsg::Hear──▶ DialogueManager ──▶ Conversation ──▶ Library / TaskRunner
//!        ◀──── robot's lines ───┘
//! ```
//!
//! The actor handles one line at a time, to the end (a basic step is carried out before the
//! next line is heard, as in table 4.1).

use crate::runner::TaskRunner;
use crate::teach::Conversation;
use ractor::{Actor, ActorProcessingErr, ActorRef, RpcReplyPort};
use std::marker::PhantomData;
use thiserror::Error;

pub use crate::teach::Voice;

/// The dialogue manager's whole protocol.
pub enum DialogueMsg {
    /// The human said `line`; `reply` gets the robot's lines, in order.
    Hear {
        /// What the human said.
        line: String,
        /// Where the robot's answer goes.
        reply: RpcReplyPort<Vec<String>>,
    },
    /// The names of the stored tasks, in name order.
    TaskNames(RpcReplyPort<Vec<String>>),
    /// The recipe being taught, if one is.
    Recipe(RpcReplyPort<Option<String>>),
}

/// The dialogue-manager actor; its state is a [`Conversation`] carrying tasks out with `R`.
pub struct DialogueManager<R>(PhantomData<fn() -> R>);

impl<R> Default for DialogueManager<R> {
    fn default() -> Self {
        DialogueManager(PhantomData)
    }
}

impl<R: TaskRunner> Actor for DialogueManager<R> {
    type Msg = DialogueMsg;
    type State = Conversation<R>;
    type Arguments = Conversation<R>;

    async fn pre_start(
        &self,
        _myself: ActorRef<DialogueMsg>,
        conversation: Conversation<R>,
    ) -> Result<Conversation<R>, ActorProcessingErr> {
        tracing::info!(
            library = %conversation.library().dir().display(),
            tasks = conversation.library().len(),
            "dialogue manager started"
        );
        Ok(conversation)
    }

    async fn handle(
        &self,
        _myself: ActorRef<DialogueMsg>,
        message: DialogueMsg,
        conversation: &mut Conversation<R>,
    ) -> Result<(), ActorProcessingErr> {
        match message {
            DialogueMsg::Hear { line, reply } => {
                let lines = conversation.hear(&line).await;
                // A caller that stopped waiting does not stop the dialogue.
                let _ = reply.send(lines);
            }
            DialogueMsg::TaskNames(reply) => {
                let names = conversation
                    .library()
                    .iter()
                    .map(|(n, _)| n.to_string())
                    .collect();
                let _ = reply.send(names);
            }
            DialogueMsg::Recipe(reply) => {
                let _ = reply.send(conversation.recipe().map(str::to_string));
            }
        }
        Ok(())
    }
}

/// Why talking to the dialogue manager failed.
#[derive(Debug, Error)]
pub enum DialogueError {
    /// The actor could not start.
    #[error("the dialogue manager could not start: {0}")]
    Spawn(String),
    /// The actor is gone (stopped or failed).
    #[error("the dialogue manager is not answering: {0}")]
    Gone(String),
}

/// A running dialogue manager.
pub struct DialogueHandle {
    actor: ActorRef<DialogueMsg>,
    join: ractor::concurrency::JoinHandle<()>,
}

impl DialogueHandle {
    /// Starts a dialogue manager for `conversation`.
    pub async fn spawn<R: TaskRunner>(
        conversation: Conversation<R>,
    ) -> Result<DialogueHandle, DialogueError> {
        let (actor, join) = Actor::spawn(None, DialogueManager::<R>::default(), conversation)
            .await
            .map_err(|e| DialogueError::Spawn(e.to_string()))?;
        Ok(DialogueHandle { actor, join })
    }

    /// The actor, for callers that send [`DialogueMsg`]s themselves.
    pub fn actor(&self) -> &ActorRef<DialogueMsg> {
        &self.actor
    }

    /// Says `line` to the robot; returns its answer.
    pub async fn hear(&self, line: &str) -> Result<Vec<String>, DialogueError> {
        let line = line.to_string();
        self.ask(|reply| DialogueMsg::Hear { line, reply }).await
    }

    /// The names of the stored tasks.
    pub async fn task_names(&self) -> Result<Vec<String>, DialogueError> {
        self.ask(DialogueMsg::TaskNames).await
    }

    /// The recipe being taught, if one is.
    pub async fn recipe(&self) -> Result<Option<String>, DialogueError> {
        self.ask(DialogueMsg::Recipe).await
    }

    async fn ask<T: Send + 'static>(
        &self,
        msg: impl FnOnce(RpcReplyPort<T>) -> DialogueMsg,
    ) -> Result<T, DialogueError> {
        match self.actor.call(msg, None).await {
            Ok(ractor::rpc::CallResult::Success(value)) => Ok(value),
            Ok(ractor::rpc::CallResult::Timeout) => Err(DialogueError::Gone("timed out".into())),
            Ok(ractor::rpc::CallResult::SenderError) => {
                Err(DialogueError::Gone("no answer".into()))
            }
            Err(e) => Err(DialogueError::Gone(e.to_string())),
        }
    }

    /// Stops the dialogue manager and waits for it to end.
    pub async fn stop(self) -> Result<(), DialogueError> {
        self.actor.stop(None);
        self.join
            .await
            .map_err(|e| DialogueError::Gone(e.to_string()))
    }
}

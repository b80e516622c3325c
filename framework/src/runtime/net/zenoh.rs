//! [`ZenohTransport`]: a [`PeerTransport`] over zenoh, one per process.

use super::{Keys, NetError, Roster};
use crate::runtime::codec::{decode_frame, encode_frame};
use crate::runtime::protocol::AgentIx;
use crate::runtime::transport::{Frame, Inbox, PeerTransport};
use std::collections::{BTreeMap, BTreeSet};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;
use tokio::sync::{mpsc, watch};
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::Subscriber;
use zenoh::sample::{Sample, SampleKind};
use zenoh::Session;

/// Who of the team is on the network now, as the liveliness tokens say.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Presence {
    /// The agents alive.
    pub alive: BTreeSet<String>,
    /// The agents that saw the whole task done (alive or not any more).
    pub done: BTreeSet<String>,
}

#[derive(Default)]
struct Local {
    inbox: Option<Arc<dyn Inbox>>,
    token: Option<LivelinessToken>,
    done_token: Option<LivelinessToken>,
    subscribers: Vec<Subscriber<()>>,
    presence: Presence,
    incarnations: Incarnations,
}

/// The live liveliness tokens of each agent: one per process incarnation. Two at once mean the
/// agent's process was restarted and its dead one's token is not gone yet.
#[derive(Debug, Default)]
struct Incarnations(BTreeMap<String, BTreeSet<String>>);

/// What a liveliness token's news changes for an agent.
#[derive(Debug, PartialEq, Eq)]
enum TokenNews {
    /// Nothing: the token was known, or another of the agent's tokens lingers.
    Nothing,
    /// The agent is alive (its first token) or gone (its last token lost).
    Alive(bool),
    /// A new process of an agent still alive: its peers start afresh with it.
    Restarted,
}

impl Incarnations {
    fn heard(&mut self, name: &str, incarnation: &str, put: bool) -> TokenNews {
        let tokens = self.0.entry(name.to_string()).or_default();
        let was_alive = !tokens.is_empty();
        let known = if put {
            !tokens.insert(incarnation.to_string())
        } else {
            !tokens.remove(incarnation)
        };
        match (known, put, was_alive, tokens.is_empty()) {
            (true, ..) => TokenNews::Nothing,
            (false, true, true, _) => TokenNews::Restarted,
            (false, true, false, _) => TokenNews::Alive(true),
            (false, false, _, true) => TokenNews::Alive(false),
            (false, false, _, false) => TokenNews::Nothing,
        }
    }
}

/// This process's incarnation: its start time and process id, so that a restarted agent's
/// token differs from the one its dead process held.
fn incarnation() -> String {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64);
    format!("{nanos:x}-{:x}", std::process::id())
}

/// Carries one process's agent's frames to its peers over zenoh, and says who is alive by
/// zenoh's liveliness tokens (see the module docs of `runtime::net` for the keys).
///
/// Frames are sent in order by one task (zenoh's own links are reliable and ordered; the
/// gateway still numbers, acknowledges and resends, since a peer can go away and come back).
pub struct ZenohTransport {
    session: Session,
    roster: Roster,
    keys: Keys,
    me: Option<AgentIx>,
    out: mpsc::UnboundedSender<(String, Vec<u8>)>,
    local: Mutex<Local>,
    presence: watch::Sender<Presence>,
    dropped: AtomicU64,
}

impl ZenohTransport {
    /// Opens a zenoh session with `config` for agent `me` of `roster` (or, with `None`, for an
    /// observer: the world, a launcher), declares `me`'s liveliness token and starts hearing
    /// the team's. Call inside a tokio runtime.
    pub async fn open(
        config: zenoh::Config,
        roster: Roster,
        me: Option<&str>,
    ) -> Result<Arc<ZenohTransport>, NetError> {
        let me = match me {
            Some(name) => Some(AgentIx(
                roster
                    .index(name)
                    .ok_or_else(|| NetError::NotOnRoster(name.to_string()))? as u16,
            )),
            None => None,
        };
        let session = zenoh::open(config)
            .await
            .map_err(|e| NetError::Zenoh(format!("could not open a session: {e}")))?;
        let (out, rx) = mpsc::unbounded_channel();
        let keys = roster.keys();
        let t = Arc::new(ZenohTransport {
            session: session.clone(),
            roster,
            keys,
            me,
            out,
            local: Mutex::new(Local::default()),
            presence: watch::Sender::new(Presence::default()),
            dropped: AtomicU64::new(0),
        });
        tokio::spawn(put_loop(session, rx));
        let mut subscribers = Vec::new();
        if let Some(me) = me {
            let name = t.name(me).to_string();
            let weak = Arc::downgrade(&t);
            subscribers.push(
                t.session
                    .declare_subscriber(t.keys.inbox(&name))
                    .callback(move |s| {
                        if let Some(t) = weak.upgrade() {
                            t.on_frame(&s);
                        }
                    })
                    .await
                    .map_err(|e| NetError::Zenoh(e.to_string()))?,
            );
        }
        for which_done in [false, true] {
            let weak = Arc::downgrade(&t);
            let keys = if which_done {
                format!("{}/done/*", t.keys.root())
            } else {
                t.keys.alive_all()
            };
            subscribers.push(
                t.session
                    .liveliness()
                    .declare_subscriber(keys)
                    .history(true)
                    .callback(move |s| {
                        if let Some(t) = weak.upgrade() {
                            t.on_token(&s, which_done);
                        }
                    })
                    .await
                    .map_err(|e| NetError::Zenoh(e.to_string()))?,
            );
        }
        let token = match me {
            Some(me) => Some(
                t.session
                    .liveliness()
                    .declare_token(t.keys.alive(t.name(me), &incarnation()))
                    .await
                    .map_err(|e| NetError::Zenoh(e.to_string()))?,
            ),
            None => None,
        };
        {
            let mut local = t.lock();
            local.subscribers = subscribers;
            local.token = token;
        }
        Ok(t)
    }

    fn lock(&self) -> MutexGuard<'_, Local> {
        self.local.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn name(&self, ix: AgentIx) -> &str {
        self.roster
            .names()
            .get(ix.0 as usize)
            .map_or("?", String::as_str)
    }

    /// The zenoh session (for the other services of a process: the world's).
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// The team's roster.
    pub fn roster(&self) -> &Roster {
        &self.roster
    }

    /// Who is on the network now; changes as tokens come and go.
    pub fn presence(&self) -> watch::Receiver<Presence> {
        self.presence.subscribe()
    }

    /// Bytes and frames dropped so far: undecodable, from a name not on the roster, or from
    /// another agent than their key names.
    pub fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }

    /// Declares that this process's agent saw the whole task done (`grove/T/done/NAME`).
    pub async fn announce_done(&self) -> Result<(), NetError> {
        let Some(me) = self.me else { return Ok(()) };
        if self.lock().done_token.is_some() {
            return Ok(());
        }
        let token = self
            .session
            .liveliness()
            .declare_token(self.keys.done(self.name(me)))
            .await
            .map_err(|e| NetError::Zenoh(e.to_string()))?;
        self.lock().done_token = Some(token);
        Ok(())
    }

    /// Waits until `until` holds of the presence, or `timeout` passes; whether it held.
    pub async fn wait_for(&self, timeout: Duration, until: impl FnMut(&Presence) -> bool) -> bool {
        let mut rx = self.presence();
        tokio::time::timeout(timeout, rx.wait_for(until))
            .await
            .is_ok_and(|r| r.is_ok())
    }

    /// Undeclares everything and closes the session: peers see this agent leave at once.
    pub async fn close(&self) {
        let (subs, token, done) = {
            let mut l = self.lock();
            l.inbox = None;
            (
                std::mem::take(&mut l.subscribers),
                l.token.take(),
                l.done_token.take(),
            )
        };
        drop((subs, token, done));
        if let Err(e) = self.session.close().await {
            tracing::debug!(%e, "closing the zenoh session");
        }
    }

    fn drop_bytes(&self, key: &str, why: &str) {
        self.dropped.fetch_add(1, Ordering::Relaxed);
        tracing::warn!(key, why, "dropped bytes from the network");
    }

    fn on_frame(&self, sample: &Sample) {
        let key = sample.key_expr().as_str();
        let Some((from, node)) = self.keys.parse_frame_key(key) else {
            return self.drop_bytes(key, "not a frame key");
        };
        let Some(ix) = self.roster.index(from) else {
            return self.drop_bytes(key, "the sender is not on the team's roster");
        };
        let frame = match decode_frame(&sample.payload().to_bytes()) {
            Ok(f) => f,
            Err(e) => return self.drop_bytes(key, &e.to_string()),
        };
        let consistent = frame.from().0 as usize == ix
            && match (&frame, node) {
                (Frame::Data { node: n, .. }, Some(k)) => n.0 == k,
                (Frame::Ack { .. }, None) => true,
                _ => false,
            };
        if !consistent {
            return self.drop_bytes(key, "the frame's sender or node is not its key's");
        }
        let inbox = self.lock().inbox.clone();
        if let Some(inbox) = inbox {
            inbox.frame(frame);
        }
    }

    fn on_token(&self, sample: &Sample, done: bool) {
        let key = sample.key_expr().as_str();
        let which = if done { "done" } else { "alive" };
        let (name, incarnation) = if done {
            match self.keys.parse_token("done", key) {
                Some(name) => (name, ""),
                None => return,
            }
        } else {
            match self.keys.parse_alive(key) {
                Some(token) => token,
                None => return,
            }
        };
        let Some(ix) = self.roster.index(name) else {
            tracing::warn!(
                name,
                "a token of an agent not on the team's roster, ignored"
            );
            return;
        };
        let put = sample.kind() == SampleKind::Put;
        let mut local = self.lock();
        if !done {
            // Per incarnation: the agent is alive while any of its processes' tokens is. A
            // second token is a restarted process whose dead one's loss is not heard yet: its
            // peers must start afresh with it (as after a loss and a return), or their links
            // would go on from where the dead process was.
            match local.incarnations.heard(name, incarnation, put) {
                TokenNews::Nothing => return,
                TokenNews::Alive(_) => {}
                TokenNews::Restarted => {
                    tracing::info!(agent = name, "team presence: a new process of a live agent");
                    if let Some(inbox) = &local.inbox {
                        inbox.peer(AgentIx(ix as u16), false);
                        inbox.peer(AgentIx(ix as u16), true);
                    }
                    return;
                }
            }
        }
        let set = if done {
            &mut local.presence.done
        } else {
            &mut local.presence.alive
        };
        let changed = if put {
            set.insert(name.to_string())
        } else if done {
            // A done agent stays done when its process ends.
            false
        } else {
            set.remove(name)
        };
        if !changed {
            return;
        }
        let presence = local.presence.clone();
        if !done {
            if let Some(inbox) = &local.inbox {
                inbox.peer(AgentIx(ix as u16), put);
            }
        }
        drop(local);
        tracing::info!(agent = name, which, present = put, "team presence");
        self.presence.send_replace(presence);
    }
}

/// Sends the frames queued by [`PeerTransport::send`], in order. A full link makes this task
/// wait (zenoh's `Block`) rather than drop frames the gateway would only have to resend; the
/// agent's actors never wait on it (the queue in front of it is unbounded).
async fn put_loop(session: Session, mut rx: mpsc::UnboundedReceiver<(String, Vec<u8>)>) {
    while let Some((key, bytes)) = rx.recv().await {
        if let Err(e) = session
            .put(&key, bytes)
            .congestion_control(zenoh::qos::CongestionControl::Block)
            .await
        {
            tracing::debug!(key, %e, "a frame could not be sent (the gateway resends it)");
        }
    }
}

impl PeerTransport for ZenohTransport {
    fn send(&self, to: AgentIx, frame: Frame) {
        let (Some(me), Some(to_name)) = (self.me, self.roster.names().get(to.0 as usize)) else {
            return;
        };
        let from = self.name(me);
        let key = match &frame {
            Frame::Data { node, .. } => self.keys.data(to_name, from, node.0),
            Frame::Ack { .. } => self.keys.ack(to_name, from),
        };
        let _ = self.out.send((key, encode_frame(&frame)));
    }

    fn attach(&self, agent: AgentIx, inbox: Arc<dyn Inbox>) {
        if Some(agent) != self.me {
            tracing::warn!(
                agent = agent.0,
                "attach: this process's transport is not that agent's"
            );
            return;
        }
        let mut local = self.lock();
        // The peers already alive, heard before the gateway was there.
        for name in &local.presence.alive {
            if let Some(ix) = self.roster.index(name) {
                inbox.peer(AgentIx(ix as u16), true);
            }
        }
        local.inbox = Some(inbox);
    }

    fn join(&self, agent: AgentIx) {
        // This process's agent declared its token when the session opened.
        let _ = agent;
    }

    fn leave(&self, agent: AgentIx) {
        if Some(agent) == self.me {
            let mut local = self.lock();
            local.token = None;
            local.inbox = None;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Incarnations, TokenNews};

    #[test]
    fn a_restarted_process_is_news_whatever_order_its_tokens_come_in() {
        let mut i = Incarnations::default();
        assert_eq!(i.heard("r2", "a", true), TokenNews::Alive(true));
        assert_eq!(
            i.heard("r2", "a", true),
            TokenNews::Nothing,
            "repeated news"
        );
        // The new process's token before the dead one's loss: a restart, then nothing.
        assert_eq!(i.heard("r2", "b", true), TokenNews::Restarted);
        assert_eq!(i.heard("r2", "a", false), TokenNews::Nothing);
        // The loss first, then the new token: gone, then alive.
        assert_eq!(i.heard("r2", "b", false), TokenNews::Alive(false));
        assert_eq!(i.heard("r2", "c", true), TokenNews::Alive(true));
        assert_eq!(
            i.heard("r2", "z", false),
            TokenNews::Nothing,
            "an unknown loss"
        );
        assert_eq!(
            i.heard("r1", "a", true),
            TokenNews::Alive(true),
            "per agent"
        );
    }
}

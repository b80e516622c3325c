//! The web server: `/` the page, `/page.js` its script, `/meta` the run's tree and team,
//! `/events` every JSON line of the run as Server-Sent Events, from the start for every client.

use super::hub::{Client, Hub, Progress};
use anyhow::Context;
use axum::extract::State;
use axum::http::{header, HeaderMap, HeaderValue};
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{Html, IntoResponse};
use axum::routing::get;
use axum::Router;
use futures_util::stream::{self, Stream};
use std::collections::VecDeque;
use std::convert::Infallible;
use std::net::SocketAddr;
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;
use tokio::sync::{oneshot, watch};

/// The page: everything it needs comes from this server (no network beyond it).
const PAGE: &str = include_str!("page.html");
/// The page's script.
const SCRIPT: &str = include_str!("page.js");
/// Nothing may be loaded from anywhere but this server.
const CSP: &str = "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:";

/// A running monitor server, on a thread and a (real-time) tokio runtime of its own, so a run
/// on virtual time is not slowed and its clock not disturbed by the clients.
pub struct Server {
    addr: SocketAddr,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<JoinHandle<anyhow::Result<()>>>,
}

impl Server {
    /// Binds `addr` (`127.0.0.1:8080`; port 0 picks a free one) and starts serving `hub`.
    /// Fails, before anything runs, when the address is malformed or taken.
    pub fn start(addr: &str, hub: Arc<Hub>) -> anyhow::Result<Server> {
        let listener = std::net::TcpListener::bind(addr)
            .with_context(|| format!("--monitor/--listen: cannot listen on `{addr}`"))?;
        listener
            .set_nonblocking(true)
            .context("setting the monitor's socket non-blocking")?;
        let local = listener
            .local_addr()
            .context("reading the monitor's address")?;
        let (stop, stopped) = oneshot::channel::<()>();
        let thread = std::thread::Builder::new()
            .name("grove-monitor".into())
            .spawn(move || -> anyhow::Result<()> {
                let rt = tokio::runtime::Builder::new_current_thread()
                    .enable_all()
                    .build()
                    .context("starting the monitor's runtime")?;
                rt.block_on(async move {
                    let listener = tokio::net::TcpListener::from_std(listener)
                        .context("handing the monitor's socket to tokio")?;
                    axum::serve(listener, router(hub))
                        .with_graceful_shutdown(async {
                            let _ = stopped.await;
                        })
                        .await
                        .context("serving the monitor")
                })
            })
            .context("starting the monitor's thread")?;
        Ok(Server {
            addr: local,
            stop: Some(stop),
            thread: Some(thread),
        })
    }

    /// The address it listens on.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Serves until the process is interrupted (or the server fails).
    pub fn serve_forever(mut self) -> anyhow::Result<()> {
        match self.thread.take() {
            Some(t) => t
                .join()
                .map_err(|_| anyhow::anyhow!("the monitor's thread panicked"))?,
            None => Ok(()),
        }
    }

    /// Stops serving (open streams of a finished run have ended by then) and waits for it.
    pub fn stop(mut self) -> anyhow::Result<()> {
        if let Some(s) = self.stop.take() {
            let _ = s.send(());
        }
        self.serve_forever()
    }
}

fn router(hub: Arc<Hub>) -> Router {
    Router::new()
        .route("/", get(page))
        .route("/page.js", get(script))
        .route("/meta", get(meta))
        .route("/events", get(events))
        .with_state(hub)
}

async fn page() -> impl IntoResponse {
    ([(header::CONTENT_SECURITY_POLICY, CSP)], Html(PAGE))
}

async fn script() -> impl IntoResponse {
    (
        [
            (header::CONTENT_TYPE, "text/javascript; charset=utf-8"),
            (header::CONTENT_SECURITY_POLICY, CSP),
        ],
        SCRIPT,
    )
}

async fn meta(State(hub): State<Arc<Hub>>) -> impl IntoResponse {
    (
        [(header::CONTENT_TYPE, "application/json")],
        hub.meta().to_string(),
    )
}

/// Where a client's stream starts: the line after its `Last-Event-ID` when it reconnects,
/// otherwise the first line of the run.
fn first_line(headers: &HeaderMap) -> usize {
    headers
        .get("last-event-id")
        .and_then(|v: &HeaderValue| v.to_str().ok())
        .and_then(|s| s.trim().parse::<usize>().ok())
        .unwrap_or(0)
}

/// How long a client waits after being woken before it takes the new lines: lines come in
/// bursts (a virtual-time run makes hundreds in milliseconds), and taking them in batches keeps
/// the wake-ups, locks and writes few, so serving costs the run little. 25 ms is still live to
/// the eye.
const BATCH: Duration = Duration::from_millis(25);

/// One client's place in the stream.
struct Cursor {
    hub: Arc<Hub>,
    rx: watch::Receiver<Progress>,
    /// The index of the next line to take from the hub.
    next: usize,
    /// Lines taken from the hub, not yet sent.
    batch: VecDeque<Arc<str>>,
    /// The `end` event has been sent.
    ended: bool,
    _client: Client,
}

impl Cursor {
    /// The next event for this client, waiting for one; `None` at the end of the stream.
    async fn next_event(&mut self) -> Option<Event> {
        loop {
            if self.ended {
                return None;
            }
            if let Some(line) = self.batch.pop_front() {
                let id = self.next - self.batch.len();
                return Some(Event::default().id(id.to_string()).data(&*line));
            }
            let p = *self.rx.borrow_and_update();
            let lines = self.hub.lines_from(self.next);
            if !lines.is_empty() {
                self.next += lines.len();
                self.batch.extend(lines);
                continue;
            }
            if p.finished && p.lines <= self.next {
                self.ended = true;
                let data = format!("{{\"lines\":{}}}", self.next);
                return Some(Event::default().event("end").data(data));
            }
            if p.lines > self.next {
                continue;
            }
            if self.rx.changed().await.is_err() {
                return None;
            }
            if !self.rx.borrow().finished {
                tokio::time::sleep(BATCH).await;
            }
        }
    }
}

/// Every line as one event (`id:` its number from 1, `data:` the JSON line), then, once the
/// run is over, one `end` event (its data `{"lines": N}`, so the page knows not to reconnect)
/// and the end of the stream. Only the run's lines are unnamed (`message`) events.
async fn events(
    State(hub): State<Arc<Hub>>,
    headers: HeaderMap,
) -> Sse<impl Stream<Item = Result<Event, Infallible>>> {
    let cursor = Cursor {
        next: first_line(&headers),
        rx: hub.watch(),
        batch: VecDeque::new(),
        ended: false,
        _client: hub.client(),
        hub,
    };
    let stream = stream::unfold(cursor, |mut c| async move {
        let ev = c.next_event().await?;
        Some((Ok(ev), c))
    });
    Sse::new(stream).keep_alive(KeepAlive::default())
}

//! The web server: `/` the page, `/page.js` its script, `/meta` the run's tree and team,
//! `/events` every JSON line of the run as Server-Sent Events, from the start for every client.

use super::hub::{Client, Hub, Progress};
use anyhow::Context;
use axum::body::{Body, Bytes};
use axum::extract::State;
use axum::http::{header, HeaderMap, HeaderValue};
use axum::response::{Html, IntoResponse};
use axum::routing::get;
use axum::Router;
use futures_util::stream;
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

/// How long a stream stays silent before it sends a comment, so proxies and browsers keep an
/// idle connection open (as axum's `KeepAlive` does).
const KEEP_ALIVE: Duration = Duration::from_secs(15);

/// The most lines written in one chunk: a client that connects to a long recorded run gets it
/// in pieces of bounded size.
const CHUNK_LINES: usize = 4096;

/// One client's place in the stream.
struct Cursor {
    hub: Arc<Hub>,
    rx: watch::Receiver<Progress>,
    /// The index of the next line to take from the hub.
    next: usize,
    /// The `end` event has been sent.
    ended: bool,
    _client: Client,
}

impl Cursor {
    /// The next piece of the stream for this client, waiting for one: every line taken from the
    /// hub since the last, as events written into one chunk (one write, not one per line, is
    /// what keeps serving ten clients cheap); `None` at the end of the stream.
    async fn next_chunk(&mut self) -> Option<Bytes> {
        loop {
            if self.ended {
                return None;
            }
            let p = *self.rx.borrow_and_update();
            let mut lines = self.hub.lines_from(self.next);
            lines.truncate(CHUNK_LINES);
            if !lines.is_empty() {
                let first = self.next + 1;
                self.next += lines.len();
                return Some(sse_events(first, &lines));
            }
            if p.finished && p.lines <= self.next {
                self.ended = true;
                let data = format!("{{\"lines\":{}}}", self.next);
                return Some(Bytes::from(format!("event: end\ndata: {data}\n\n")));
            }
            if p.lines > self.next {
                continue;
            }
            match tokio::time::timeout(KEEP_ALIVE, self.rx.changed()).await {
                Err(_) => return Some(Bytes::from_static(b":\n\n")),
                Ok(Err(_)) => return None,
                Ok(Ok(())) => {}
            }
            if !self.rx.borrow().finished {
                tokio::time::sleep(BATCH).await;
            }
        }
    }
}

/// `lines` as Server-Sent Events numbered from `first`: `id: N`, then the line as `data:` (a
/// line broken by a newline or carriage return, which a JSON line never is but a hand-edited
/// trace might be, as one `data:` field per piece, as the standard has it).
fn sse_events(first: usize, lines: &[Arc<str>]) -> Bytes {
    let mut out = String::with_capacity(lines.iter().map(|l| l.len() + 24).sum());
    for (i, line) in lines.iter().enumerate() {
        out.push_str("id: ");
        out.push_str(&(first + i).to_string());
        out.push('\n');
        for piece in line.split(['\n', '\r']) {
            out.push_str("data: ");
            out.push_str(piece);
            out.push('\n');
        }
        out.push('\n');
    }
    Bytes::from(out)
}

/// Every line as one event (`id:` its number from 1, `data:` the JSON line), then, once the
/// run is over, one `end` event (its data `{"lines": N}`, so the page knows not to reconnect)
/// and the end of the stream. Only the run's lines are unnamed (`message`) events.
async fn events(State(hub): State<Arc<Hub>>, headers: HeaderMap) -> impl IntoResponse {
    let cursor = Cursor {
        next: first_line(&headers),
        rx: hub.watch(),
        ended: false,
        _client: hub.client(),
        hub,
    };
    let stream = stream::unfold(cursor, |mut c| async move {
        let chunk = c.next_chunk().await?;
        Some((Ok::<_, Infallible>(chunk), c))
    });
    (
        [
            (header::CONTENT_TYPE, "text/event-stream"),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        Body::from_stream(stream),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_become_numbered_events_and_a_broken_line_several_data_fields() {
        let lines: Vec<Arc<str>> = vec!["{\"a\":1}".into(), "x\ny".into()];
        let text = sse_events(7, &lines);
        assert_eq!(
            &text[..],
            b"id: 7\ndata: {\"a\":1}\n\nid: 8\ndata: x\ndata: y\n\n"
        );
    }
}

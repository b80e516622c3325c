//! The live monitor: a web page of every agent's tree, claims and events, live or replayed
//! (contract in CONTRACTS.md, "Live monitor").
//!
//! - [`Hub`] keeps every JSON line of a run, growing as the run goes;
//! - [`Server`] serves the page (embedded in the binary), `/meta` (the tree and the team) and
//!   `/events` (Server-Sent Events, one JSON line each, from the start for every client) on a
//!   thread and runtime of its own, so a run on virtual time keeps its speed and its clock.

mod hub;
mod server;

pub use hub::Hub;
pub use server::Server;

use grove_framework::task::Tree;
use serde_json::{json, Value};
use std::sync::Arc;
use std::time::Duration;

/// What the page is told before the first event: a title, the agents (in order) and the
/// tree's nodes (path and label, in depth-first order), when they are known.
pub fn meta(title: &str, tree: Option<&Tree>, agents: &[String]) -> Value {
    let nodes = tree.map(|t| {
        t.nodes()
            .into_iter()
            .map(|(path, node)| {
                json!({
                    "path": path.0,
                    "label": node.label(),
                    "leaf": node.as_leaf().is_some(),
                })
            })
            .collect::<Vec<_>>()
    });
    json!({
        "title": title,
        "tree": tree.map(|t| t.to_string()),
        "agents": agents,
        "nodes": nodes,
    })
}

/// Starts a server for `hub` on `addr` and says where on standard error.
pub fn start(addr: &str, hub: Arc<Hub>) -> anyhow::Result<Server> {
    let server = Server::start(addr, hub)?;
    eprintln!("grove: monitor at http://{}/", server.addr());
    Ok(server)
}

/// After the run: serves on for `linger` seconds and stops, or, with no linger, until the
/// process is interrupted.
pub fn linger(server: Server, linger: Option<f64>) -> anyhow::Result<()> {
    match linger {
        Some(s) => {
            eprintln!("grove: the monitor stops in {s} s");
            std::thread::sleep(Duration::from_secs_f64(s));
            server.stop()
        }
        None => {
            eprintln!("grove: the monitor serves until interrupted (Ctrl-C)");
            server.serve_forever()
        }
    }
}

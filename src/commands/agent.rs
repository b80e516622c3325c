//! `grove agent`: one agent of a team spread over processes or machines (contract in
//! CONTRACTS.md, "Agents as separate processes"; README, "A team on two machines").
//!
//! It builds the same table as every other process of the team (same task, team and seed),
//! connects to the world process and its peers over zenoh, waits until every agent of the team
//! is there (unless it `--rejoin`s a team at work), carries the task out with its own copy of
//! the tree, and prints its events as JSON lines on standard output. Once it saw the task done
//! it stays until each peer saw it done too (or is gone), so its last messages reach them.

use crate::processes::body::{RemoteBody, WorldLink};
use crate::processes::{TeamArgs, DEFAULT_ENDPOINT};
use anyhow::Context;
use grove_agents::SimBody;
use grove_framework::runtime::net::{Endpoints, ZenohTransport};
use grove_framework::runtime::{Body, Clock, Linger, PeerTransport, Team};
use grove_framework::trace::Event;
use grove_nodes::{standard_behaviours, standard_rules};
use std::io::Write;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Duration;

/// Arguments of `grove agent`.
#[derive(clap::Args)]
pub struct Args {
    /// This agent's name: one of the team's robots (`robot1`).
    #[arg(long)]
    pub name: String,
    /// The table and the team (the same for every process of the team).
    #[command(flatten)]
    pub team: TeamArgs,
    /// zenoh endpoints to connect to (default `tcp/127.0.0.1:7447` unless `--zenoh-config`
    /// says where); repeatable.
    #[arg(long, value_name = "ENDPOINT")]
    pub connect: Vec<String>,
    /// Join a team already at work (this agent was restarted, or comes late): ask the peers
    /// what they know instead of waiting for all of them.
    #[arg(long)]
    pub rejoin: bool,
    /// How long to wait (wall seconds) for the world and every agent of the team.
    #[arg(long, value_name = "S", default_value_t = 30.0, value_parser = crate::commands::run::parse_seconds)]
    pub wait: f64,
    /// Once done, how long at most (wall seconds) to wait for the peers to be done too.
    #[arg(long, value_name = "S", default_value_t = 30.0, value_parser = crate::commands::run::parse_seconds)]
    pub linger: f64,
    /// Give up when the task is not done after this many virtual seconds (default: a day).
    #[arg(long, value_name = "S", value_parser = crate::commands::run::parse_seconds)]
    pub time_limit: Option<f64>,
}

/// Runs `grove agent`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let setup = args.team.setup()?;
    let roster = args.team.roster(&setup)?;
    let Some(me) = roster.index(&args.name) else {
        anyhow::bail!(
            "--name {}: the team has no such agent (it has {})",
            args.name,
            roster.names().join(", ")
        );
    };
    let mut connect = args.connect.clone();
    if connect.is_empty() && args.team.zenoh_config.is_none() {
        connect.push(DEFAULT_ENDPOINT.to_string());
    }
    let config = args.team.zenoh(&Endpoints {
        listen: Vec::new(),
        connect,
        connect_timeout: Some(Duration::from_secs_f64(args.wait)),
    })?;
    args.team.watch_stdin();
    let wait = Duration::from_secs_f64(args.wait);
    let epoch = args.team.epoch();
    let rt = crate::processes::runtime()?;
    let completed = rt.block_on(async move {
        let net = ZenohTransport::open(config, roster.clone(), Some(&args.name))
            .await
            .context("joining the team's network")?;
        tracing::debug!(agent = %args.name, "joined the team's network");
        let copy = setup.world.clone().shared();
        let link =
            WorldLink::connect(net.session().clone(), roster.keys(), copy.clone(), wait).await?;
        tracing::debug!(agent = %args.name, "has the world's state");
        let mut team = Team::new(standard_rules(), standard_behaviours(setup.weights));
        for (i, name) in roster.names().iter().enumerate() {
            let body: Arc<dyn Body> = if i == me {
                Arc::new(RemoteBody::new(link.clone(), i, name.clone()))
            } else {
                // A peer's body, for the checks before the start (who can do what).
                Arc::new(SimBody::new(copy.clone(), i))
            };
            team = team.member(name.clone(), body);
        }
        if !args.rejoin {
            let names = roster.names().to_vec();
            let all_there = net
                .wait_for(wait, |p| names.iter().all(|n| p.alive.contains(n)))
                .await;
            if !all_there {
                let p = net.presence().borrow().clone();
                let missing: Vec<&str> = names
                    .iter()
                    .filter(|n| !p.alive.contains(*n))
                    .map(String::as_str)
                    .collect();
                net.close().await;
                anyhow::bail!(
                    "{} never joined within {:.0} s (start every agent with the same --team, \
                     or give --rejoin to join a team at work)",
                    missing.join(", "),
                    args.wait
                );
            }
        }
        tracing::debug!(agent = %args.name, "sees every agent of the team");
        // Every agent of a run starts at its epoch (the launcher sets it a moment ahead).
        if let Ok(ahead) = epoch.duration_since(std::time::SystemTime::now()) {
            tokio::time::sleep(ahead).await;
        }
        let linger_net = net.clone();
        let peers: Vec<String> = roster
            .names()
            .iter()
            .filter(|n| **n != args.name)
            .cloned()
            .collect();
        let linger_for = Duration::from_secs_f64(args.linger);
        let linger: Linger = Arc::new(move |done| {
            let net = linger_net.clone();
            let peers = peers.clone();
            Box::pin(async move {
                if !done {
                    return;
                }
                if let Err(e) = net.announce_done().await {
                    tracing::warn!(%e, "could not say the task is done");
                }
                net.wait_for(linger_for, |p| {
                    peers
                        .iter()
                        .all(|n| p.done.contains(n) || !p.alive.contains(n))
                })
                .await;
            })
        });
        let transport: Arc<dyn PeerTransport> = net.clone();
        team = team
            .transport(transport)
            .local_member(args.name.clone())
            .clock(Clock::Wall {
                epoch,
                speed: args.team.speed,
            })
            .linger(linger)
            .listener(Arc::new(|e: &Event| {
                let mut out = std::io::stdout().lock();
                let _ = writeln!(out, "{}", e.to_json_line());
                let _ = out.flush();
            }));
        if args.rejoin {
            team = team.rejoin();
        }
        if let Some(s) = args.time_limit {
            team = team.time_limit(Duration::from_secs_f64(s / args.team.speed));
        }
        tracing::debug!(agent = %args.name, "starts");
        let report = team.run(&setup.tree).await;
        net.close().await;
        let report = report?;
        if !report.completed {
            if let Some(stall) = &report.stall {
                eprintln!(
                    "grove agent {}: the task cannot be finished: {stall}",
                    args.name
                );
            } else {
                eprintln!("grove agent {}: the task was not finished", args.name);
            }
        }
        anyhow::Ok(report.completed)
    })?;
    Ok(if completed {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

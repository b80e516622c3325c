//! A team spread over processes (and machines): one process per agent, one for the simulated
//! world, the peers talking over zenoh (`grove_framework::runtime::net`).
//!
//! ```text
//!   grove run --processes                    (launcher: merges every child's JSON lines)
//!   ├── grove world   (zenoh router; the table's physics: arm motions, grasps, releases)
//!   ├── grove agent --name robot1   ──┐
//!   └── grove agent --name robot2   ──┴── peers over zenoh; each body acts through the world
//! ```
//!
//! Every process builds the same table from the same arguments (task, team, seed), so each
//! agent has a copy of the world to perceive from (its potentials are computed locally, as
//! in-process); the world process is the one that moves things: an agent's body asks it for
//! each motion and grasp, and it sends every change to every copy. The world schedules
//! nothing: it is physics, and it answers only what an arm does.

pub mod body;
pub mod launch;
pub mod merge;
pub mod wire;
pub mod world;

use anyhow::Context;
use grove_agents::Setup;
use grove_framework::runtime::net::{self, Endpoints, Roster};
use std::path::PathBuf;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

/// The default team name on the network.
pub const DEFAULT_TEAM: &str = "grove";

/// The default zenoh endpoint of the world process.
pub const DEFAULT_ENDPOINT: &str = "tcp/127.0.0.1:7447";

/// What every process of a team must be given alike: the table (task, team, seed), the team's
/// name, the zenoh configuration and the clock.
#[derive(clap::Args, Clone, Debug)]
pub struct TeamArgs {
    /// The table: task, team, seed, metric.
    #[command(flatten)]
    pub table: crate::commands::run::TableArgs,
    /// The team's name on the network: processes of other teams are not heard.
    #[arg(long, default_value = DEFAULT_TEAM)]
    pub team: String,
    /// A zenoh configuration file (JSON5): endpoints, TLS, user and password (see README).
    #[arg(long, value_name = "FILE")]
    pub zenoh_config: Option<PathBuf>,
    /// Wall time is sped up this many times: one wall second is K virtual seconds.
    #[arg(long, value_name = "K", default_value_t = 20.0, value_parser = parse_speed)]
    pub speed: f64,
    /// The run's start, in milliseconds since 1970 (every process of a run is given the
    /// same; default: now).
    #[arg(long, value_name = "MS")]
    pub epoch_ms: Option<u64>,
    /// Exit when standard input closes (the launcher's way to take its children along).
    #[arg(long, hide = true)]
    pub exit_on_stdin_eof: bool,
}

/// `grove run`'s options for a team spread over processes (on loopback).
#[derive(clap::Args, Clone, Debug)]
pub struct LaunchArgs {
    /// Run every agent in its own process (and the world in one more), the peers talking over
    /// zenoh on loopback; their lines are merged as an in-process run prints them.
    #[arg(long)]
    pub processes: bool,
    /// With `--processes`: one wall second is K virtual seconds.
    #[arg(long, value_name = "K", default_value_t = 20.0, requires = "processes", value_parser = crate::processes::parse_speed)]
    pub speed: f64,
    /// With `--processes`: kill an agent's process at a virtual time and start it again at
    /// once, e.g. `robot2@12.5`; the new process rejoins the team (repeatable).
    #[arg(long, value_name = "NAME@T", requires = "processes", value_parser = crate::commands::run::agent_at)]
    pub restart: Vec<(String, f64)>,
    /// With `--processes`: the team's name on the network.
    #[arg(long, default_value = crate::processes::DEFAULT_TEAM, requires = "processes")]
    pub team: String,
    /// With `--processes`: a zenoh configuration file (JSON5) for every process (credentials,
    /// TLS; see README, "A team on two machines").
    #[arg(long, value_name = "FILE", requires = "processes")]
    pub zenoh_config: Option<PathBuf>,
}

impl Default for LaunchArgs {
    fn default() -> LaunchArgs {
        LaunchArgs {
            processes: false,
            speed: 20.0,
            restart: Vec::new(),
            team: DEFAULT_TEAM.to_string(),
            zenoh_config: None,
        }
    }
}

/// Reads `--speed`: a positive number, at most 10,000.
pub fn parse_speed(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(k) if k.is_finite() && k > 0.0 && k <= 10_000.0 => Ok(k),
        _ => Err(format!(
            "`{s}` is not a speed-up: give a number above 0 and at most 10000 (e.g. 20)"
        )),
    }
}

impl TeamArgs {
    /// The table these arguments describe.
    pub fn setup(&self) -> anyhow::Result<Setup> {
        self.table.setup()
    }

    /// The team's roster: its robots' names, in the world's order.
    pub fn roster(&self, setup: &Setup) -> anyhow::Result<Roster> {
        let names = setup.world.robots.iter().map(|r| r.name.clone()).collect();
        Ok(Roster::new(&self.team, names)?)
    }

    /// The zenoh configuration, with these endpoints added.
    pub fn zenoh(&self, endpoints: &Endpoints) -> anyhow::Result<net::engine::Config> {
        Ok(net::config(self.zenoh_config.as_deref(), endpoints)?)
    }

    /// When the run started.
    pub fn epoch(&self) -> SystemTime {
        match self.epoch_ms {
            Some(ms) => UNIX_EPOCH + Duration::from_millis(ms),
            None => SystemTime::now(),
        }
    }

    /// The arguments again, for a child process.
    pub fn to_args(&self, epoch_ms: u64) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(t) = &self.table.task {
            out.extend(["--task".to_string(), t.clone()]);
        }
        if let Some(s) = &self.table.scenario {
            out.extend(["--scenario".to_string(), s.display().to_string()]);
        }
        if let Some(r) = &self.table.robots {
            out.extend(["--robots".to_string(), r.clone()]);
        }
        if let Some(s) = self.table.seed {
            out.extend(["--seed".to_string(), s.to_string()]);
        }
        let metric = match self.table.metric {
            crate::commands::run::MetricArg::Distance => "distance",
            crate::commands::run::MetricArg::Grasp => "grasp",
        };
        out.extend(["--metric".to_string(), metric.to_string()]);
        out.extend(["--team".to_string(), self.team.clone()]);
        if let Some(z) = &self.zenoh_config {
            out.extend(["--zenoh-config".to_string(), z.display().to_string()]);
        }
        out.extend(["--speed".to_string(), self.speed.to_string()]);
        out.extend(["--epoch-ms".to_string(), epoch_ms.to_string()]);
        out.push("--exit-on-stdin-eof".to_string());
        out
    }

    /// With `--exit-on-stdin-eof`: a thread that ends the process when standard input closes
    /// (its launcher died, or stopped it).
    pub fn watch_stdin(&self) {
        if !self.exit_on_stdin_eof {
            return;
        }
        std::thread::spawn(|| {
            let mut sink = Vec::new();
            let _ = std::io::Read::read_to_end(&mut std::io::stdin(), &mut sink);
            std::process::exit(3);
        });
    }
}

/// A multi-threaded runtime on the wall clock, for a process of a team (zenoh's own tasks
/// need one).
pub fn runtime() -> anyhow::Result<tokio::runtime::Runtime> {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("could not start the runtime")
}

/// Milliseconds since 1970 of `t`.
pub fn millis(t: SystemTime) -> u64 {
    t.duration_since(UNIX_EPOCH)
        .map(|d| d.as_millis() as u64)
        .unwrap_or(0)
}

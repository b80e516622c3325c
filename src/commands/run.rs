//! `grove run`: carry a task out with a team of simulated robots (contract in CONTRACTS.md).

use crate::monitor::{self, Hub};
use crate::progress;
use anyhow::Context;
use grove_agents::disturb::Disturbances;
use grove_agents::recovery::run_disturbed;
use grove_agents::{robots_from_arg, Metric, Scenario, Setup};
use grove_dialogue::person::Person;
use grove_framework::picture;
use grove_framework::runtime::{
    block_on_realtime, block_on_virtual, Delays, LinkFaults, Listener, RunReport,
};
use grove_framework::task::{write_atomically, Tree};
use grove_framework::trace::Event;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Duration;

/// The largest `--max-delay`: a day, in milliseconds (a run gives up after a virtual day).
pub const MAX_DELAY_MS: u64 = 86_400_000;

/// What a run is carried out on: the task, the team, the world's seed and the metric. Shared by
/// `grove run` and every process of a team spread over processes (`grove agent`, `grove world`).
#[derive(clap::Args, Clone, Debug)]
pub struct TableArgs {
    /// The task: a tree in notation, or a task file (YAML/JSON).
    #[arg(
        long,
        conflicts_with = "scenario",
        required_unless_present = "scenario"
    )]
    pub task: Option<String>,
    /// A scenario file: task, team and objects (YAML/JSON).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// The team: a count of generic robots (2), or built-in profiles (pr2,baxter).
    #[arg(long)]
    pub robots: Option<String>,
    /// The seed of the generated world and of grasp outcomes.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Allocate by `distance` alone, or by distance and `grasp` score (equation 7.1).
    #[arg(long, value_enum, default_value_t = MetricArg::Grasp)]
    pub metric: MetricArg,
}

/// Arguments of `grove run`.
#[derive(clap::Args)]
pub struct Args {
    /// The table: task, team, seed, metric.
    #[command(flatten)]
    pub table: TableArgs,
    /// Print JSON Lines, one per node state change (and other events), nothing else.
    #[arg(long)]
    pub json: bool,
    /// Also write the JSON Lines to this file.
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// Write the timing diagram (SVG) to this file.
    #[arg(long)]
    pub diagram: Option<PathBuf>,
    /// Run on the wall clock instead of virtual time.
    #[arg(long)]
    pub realtime: bool,
    /// Delay each peer message by a seeded random time up to this many milliseconds (at most
    /// a day, 86400000: a run gives up after a virtual day).
    #[arg(long, value_name = "MS", value_parser = clap::value_parser!(u64).range(0..=MAX_DELAY_MS))]
    pub max_delay: Option<u64>,
    /// Lose each peer message with this probability (seeded); the gateways resend.
    #[arg(long, value_name = "P", value_parser = probability)]
    pub drop: Option<f64>,
    /// Deliver each peer message twice with this probability (seeded).
    #[arg(long, value_name = "P", value_parser = probability)]
    pub duplicate: Option<f64>,
    /// Make each message a node actor handles fail it with this probability (seeded).
    #[arg(long, value_name = "P", value_parser = probability)]
    pub node_panics: Option<f64>,
    /// Kill an agent at a virtual time, e.g. `robot2@12.5`; it never comes back (repeatable).
    #[arg(long, value_name = "NAME@T", value_parser = agent_at)]
    pub kill: Vec<(String, f64)>,
    /// Let an agent join the team only at a virtual time, e.g. `robot3@10` (repeatable).
    #[arg(long, value_name = "NAME@T", value_parser = agent_at)]
    pub late: Vec<(String, f64)>,
    /// Serve the live monitor's page and `/events` on this address (`127.0.0.1:8080`).
    #[arg(long, value_name = "ADDR")]
    pub monitor: Option<String>,
    /// With `--monitor`: stop serving this many seconds after the run ends (default: serve until
    /// interrupted).
    #[arg(long, value_name = "S", requires = "monitor", value_parser = parse_seconds)]
    pub monitor_linger: Option<f64>,
    /// With `--monitor`: wait until this many clients are connected to `/events` before the
    /// run starts (to watch it from its first moment).
    #[arg(long, value_name = "N", requires = "monitor")]
    pub monitor_wait: Option<usize>,
    /// Show a one-line progress bar on standard error, leaves done of all (the default on a
    /// terminal, without `--json`).
    #[arg(long, conflicts_with = "no_progress")]
    pub progress: bool,
    /// Show no progress bar.
    #[arg(long)]
    pub no_progress: bool,
    /// One process per agent (`--processes` and its options).
    #[command(flatten)]
    pub distributed: crate::processes::LaunchArgs,
    /// The order a simulated person goes for objects in: a YAML/JSON list of object names (or
    /// a map from people, `human-1`, to such lists). Without it, the nearest eligible first.
    #[arg(long, value_name = "FILE")]
    pub person: Option<PathBuf>,
    /// The intent recogniser watching people: bayes, bayes-path, dissertation or
    /// dissertation-motion.
    #[arg(long, value_name = "NAME", default_value = "bayes-path")]
    pub method: String,
    /// Robots never move within this distance (metres) of a person's hand.
    #[arg(long, value_name = "M", value_parser = parse_seconds)]
    pub stop_distance: Option<f64>,
    /// Robots slow down within this distance (metres) of a person's hand.
    #[arg(long, value_name = "M", value_parser = parse_seconds)]
    pub slow_distance: Option<f64>,
    /// What a simulated person does to the world (YAML/JSON list of `{object, step, do}`:
    /// `take`, `out_of_reach`, `needs_help`); the robots watch for faults and talk them over.
    #[arg(long, value_name = "FILE")]
    pub disturb: Option<PathBuf>,
    /// The person's answers (fault recovery's questions, a robot's question on a collision),
    /// one `yes` or `no` a line, used in order (then `yes` to everything).
    #[arg(long, value_name = "FILE")]
    pub answers: Option<PathBuf>,
    /// Who answers the robots: `scripted` (the answers file, the default), `terminal` (the
    /// robot's lines printed, yes/no read from the keyboard) or `speech` (spoken by espeak-ng,
    /// heard by PocketSphinx; feature `speech`).
    #[arg(long, value_name = "FACE", value_parser = super::speech::human)]
    pub human: Option<super::speech::Human>,
    /// The speaking person's flags (`--audio FILE`, `--voice`, `--speak-to DIR`).
    #[command(flatten)]
    pub speech: super::speech::SpeechArgs,
}

/// The person and the disturbances of a run with fault recovery (`--disturb`, `--answers`,
/// `--human`); `None` when none of them was given.
fn recovery(args: &Args, setup: &Setup) -> anyhow::Result<Option<(Disturbances, Arc<dyn Person>)>> {
    if args.disturb.is_none()
        && args.answers.is_none()
        && args.human.is_none()
        && !args.speech.any()
    {
        return Ok(None);
    }
    let disturbances = match &args.disturb {
        Some(path) => {
            let d = Disturbances::load(path)?;
            d.check_objects(&path.display().to_string(), |o| {
                setup.world.object(o).is_some()
            })?;
            d
        }
        None => Disturbances::none(),
    };
    // With --json standard output is JSON lines alone: the robot speaks on standard error.
    let person =
        super::speech::run_person(args.human, args.answers.as_deref(), args.json, &args.speech)?;
    Ok(Some((disturbances, person)))
}

/// Reads a probability: a number from 0 to 1.
pub fn probability(s: &str) -> Result<f64, String> {
    let p: f64 = s
        .parse()
        .map_err(|_| format!("`{s}` is not a number; give a probability from 0 to 1"))?;
    if (0.0..=1.0).contains(&p) {
        Ok(p)
    } else {
        Err(format!(
            "{s} is not a probability; give a number from 0 to 1"
        ))
    }
}

/// Reads `NAME@T`: an agent's name and a virtual time in seconds.
pub fn agent_at(s: &str) -> Result<(String, f64), String> {
    let (name, t) = s
        .rsplit_once('@')
        .ok_or_else(|| format!("`{s}`: write the agent's name and a time, as `robot2@12.5`"))?;
    let t: f64 = t
        .parse()
        .map_err(|_| format!("`{s}`: `{t}` is not a time in seconds"))?;
    if name.is_empty() {
        return Err(format!("`{s}`: the agent's name is missing before `@`"));
    }
    if !t.is_finite() || !(0.0..=1e9).contains(&t) {
        return Err(format!("`{s}`: the time must be between 0 and 1e9 seconds"));
    }
    Ok((name.to_string(), t))
}

/// Reads a number of seconds: finite and not negative.
pub fn parse_seconds(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        _ => Err(format!(
            "`{s}` is not a number of seconds (0 or more, e.g. 30 or 2.5)"
        )),
    }
}

/// The allocation metric, on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MetricArg {
    /// Distance alone.
    Distance,
    /// Distance and grasp score.
    Grasp,
}

impl From<MetricArg> for Metric {
    fn from(m: MetricArg) -> Metric {
        match m {
            MetricArg::Distance => Metric::Distance,
            MetricArg::Grasp => Metric::Grasp,
        }
    }
}

impl TableArgs {
    /// Builds the setup these arguments describe.
    pub fn setup(&self) -> anyhow::Result<Setup> {
        let metric = self.metric.into();
        let robots = self.robots.as_deref().map(robots_from_arg).transpose()?;
        if let Some(path) = &self.scenario {
            let scn = Scenario::load(path)?;
            return Ok(Setup::from_scenario(
                &scn,
                &path.display().to_string(),
                robots,
                self.seed,
                metric,
            )?);
        }
        let tree: Tree = super::read_tree(self.task.as_deref().unwrap_or_default())?;
        let robots = match robots {
            Some(r) => r,
            None => robots_from_arg("2")?,
        };
        Ok(Setup::generated(
            tree,
            &robots,
            self.seed.unwrap_or(1),
            metric,
        )?)
    }
}

/// Runs `grove run`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if args.distributed.processes {
        return crate::processes::launch::run(&args);
    }
    if super::run_human::wanted(&args)? {
        return super::run_human::run(&args);
    }
    let setup = args.table.setup()?;
    let agents: Vec<String> = setup.world.robots.iter().map(|r| r.name.clone()).collect();
    let server = serve_monitor(&args, &setup.tree, &agents)?;
    let show_progress =
        args.progress || (!args.no_progress && !args.json && std::io::stderr().is_terminal());
    let bar = show_progress.then(|| progress::LeafBar::new(&setup.tree));
    let hub = server.as_ref().map(|(_, hub)| hub.clone());
    let started = std::time::Instant::now();
    let report = execute(&setup, &args, hub.clone(), bar.clone());
    let wall = started.elapsed();
    if let Some(bar) = &bar {
        bar.finish();
    }
    let code = finish(&setup, &report?, &args)?;
    end_monitor(server, wall, &args)?;
    Ok(code)
}

/// With `--monitor`: starts serving the page of `tree` and `agents` (waiting for
/// `--monitor-wait` clients); its hub takes the run's JSON lines. `None` without `--monitor`.
pub(crate) fn serve_monitor(
    args: &Args,
    tree: &Tree,
    agents: &[String],
) -> anyhow::Result<Option<(monitor::Server, Arc<Hub>)>> {
    let Some(addr) = &args.monitor else {
        return Ok(None);
    };
    let title = format!(
        "grove run: {} agents, seed {}{}",
        agents.len(),
        args.table.seed.unwrap_or(1),
        if args.realtime {
            ", wall clock"
        } else {
            ", virtual time"
        }
    );
    let hub = Arc::new(Hub::new(monitor::meta(&title, Some(tree), agents)));
    let server = monitor::start(addr, hub.clone())?;
    if let Some(n) = args.monitor_wait {
        eprintln!("grove: waiting for {n} clients on /events");
        hub.wait_for_clients(n);
    }
    Ok(Some((server, hub)))
}

/// After the run: ends the monitor's stream and serves on as `--monitor-linger` says.
pub(crate) fn end_monitor(
    server: Option<(monitor::Server, Arc<Hub>)>,
    wall: Duration,
    args: &Args,
) -> anyhow::Result<()> {
    if let Some((server, hub)) = server {
        hub.finish();
        eprintln!(
            "grove: the run took {:.1} ms of wall time",
            wall.as_secs_f64() * 1e3
        );
        monitor::linger(server, args.monitor_linger)?;
    }
    Ok(())
}

/// What a run injects into its team (`--max-delay`, `--drop`, `--duplicate`, `--node-panics`,
/// `--kill`, `--late`), read once from the arguments and applied the same way with or without
/// people in the team.
pub(crate) struct Faults {
    seed: u64,
    max_delay: Option<u64>,
    link: LinkFaults,
    node_panics: f64,
    kills: Vec<(String, f64)>,
    lates: Vec<(String, f64)>,
}

impl Faults {
    /// The faults `args` ask for.
    pub(crate) fn of(args: &Args) -> Faults {
        let seed = args.table.seed.unwrap_or(1);
        Faults {
            seed,
            max_delay: args.max_delay,
            link: LinkFaults {
                drop: args.drop.unwrap_or(0.0),
                duplicate: args.duplicate.unwrap_or(0.0),
                seed,
            },
            node_panics: args.node_panics.unwrap_or(0.0),
            kills: args.kill.clone(),
            lates: args.late.clone(),
        }
    }

    /// `team` with these faults.
    pub(crate) fn apply(
        self,
        mut team: grove_framework::runtime::Team,
    ) -> grove_framework::runtime::Team {
        if let Some(ms) = self.max_delay {
            team = team.delays(Delays {
                min: Duration::ZERO,
                max: Duration::from_millis(ms),
                seed: self.seed,
            });
        }
        team = team
            .link_faults(self.link)
            .node_panics(self.node_panics, self.seed);
        for (name, t) in self.kills {
            team = team.kill(name, Duration::from_secs_f64(t));
        }
        for (name, t) in self.lates {
            team = team.late(name, Duration::from_secs_f64(t));
        }
        team
    }
}

fn execute(
    setup: &Setup,
    args: &Args,
    hub: Option<Arc<Hub>>,
    bar: Option<progress::LeafBar>,
) -> anyhow::Result<RunReport> {
    let json = args.json;
    let faults = Faults::of(args);
    let recovery = recovery(args, setup)?;
    let job = async move {
        let configure = |mut team: grove_framework::runtime::Team| {
            let mut sinks: Vec<Listener> = Vec::new();
            if json {
                sinks.push(Arc::new(|e: &Event| {
                    let mut out = std::io::stdout().lock();
                    let _ = writeln!(out, "{}", e.to_json_line());
                }));
            }
            if let Some(hub) = hub {
                sinks.push(Arc::new(move |e: &Event| hub.push(e.to_json_line())));
            }
            if let Some(bar) = bar {
                sinks.push(bar.listener());
            }
            if let Some(listener) = fan_out(sinks) {
                team = team.listener(listener);
            }
            faults.apply(team)
        };
        match recovery {
            Some((disturbances, person)) => {
                run_disturbed(setup, &disturbances, person, configure).await
            }
            None => setup.run(configure).await,
        }
    };
    let result = if args.realtime {
        block_on_realtime(job)
    } else {
        block_on_virtual(job)
    }
    .context("could not start the runtime")?;
    let (report, _world) = result?;
    Ok(report)
}

/// One listener that calls every one of `sinks` in turn (none when there are none).
pub(crate) fn fan_out(mut sinks: Vec<Listener>) -> Option<Listener> {
    match sinks.len() {
        0 => None,
        1 => sinks.pop(),
        _ => Some(Arc::new(move |e: &Event| {
            for s in &sinks {
                s(e);
            }
        })),
    }
}

fn finish(setup: &Setup, report: &RunReport, args: &Args) -> anyhow::Result<ExitCode> {
    if let Some(path) = &args.trace {
        write_atomically(path, report.trace.to_json_lines().as_bytes())
            .with_context(|| format!("writing the trace to {}", path.display()))?;
    }
    if let Some(path) = &args.diagram {
        let svg = picture::timing_svg(&setup.tree, &report.trace);
        write_atomically(path, svg.as_bytes())
            .with_context(|| format!("writing the diagram to {}", path.display()))?;
    }
    if !args.json {
        print!("{}", picture::timeline_text(&report.trace));
        if let Some(path) = &args.diagram {
            println!("timing diagram: {}", path.display());
        }
    }
    Ok(exit_code(report))
}

/// A run's exit status: success when the task was completed; otherwise failure, with the
/// reason on standard error (what stalled, or that time ran out).
pub(crate) fn exit_code(report: &RunReport) -> ExitCode {
    if report.completed {
        return ExitCode::SUCCESS;
    }
    if let Some(stall) = &report.stall {
        eprintln!(
            "grove: the task cannot be finished (at {:.1} virtual seconds): {stall}",
            report.makespan
        );
    } else {
        eprintln!(
            "grove: the task was not finished after {:.1} virtual seconds",
            report.makespan
        );
    }
    ExitCode::FAILURE
}

//! `grove run ... --processes`: one process per agent and one for the world, on loopback; their
//! JSON lines merged into one standard output as an in-process run prints them; every child
//! taken along on exit or Ctrl-C (each also ends when its standard input closes, should the
//! launcher itself be killed).

use super::merge::Merger;
use super::{millis, TeamArgs};
use crate::commands::run::Args;
use crate::monitor::{self, Hub};
use anyhow::Context;
use grove_framework::picture;
use grove_framework::task::{write_atomically, Path};
use grove_framework::trace::{Event, EventKind, Trace};
use std::io::{BufRead, BufReader, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::process::{Child, ChildStdin, Command, ExitCode, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::{Duration, Instant, SystemTime};

/// How long agents may take to exit by themselves after the world process ended on its own
/// (it ends once it has seen every agent done or gone) before the launcher stops them.
const WORLD_GRACE: Duration = Duration::from_secs(3);

/// How far ahead of the agents' start the run's time 0 is set: time for each process to
/// start, connect and find its peers.
pub const START_ALLOWANCE: Duration = Duration::from_millis(1500);

/// One child process.
struct Proc {
    name: String,
    child: Child,
    /// Held open while the child should live: closing it ends the child.
    stdin: Option<ChildStdin>,
    /// Killed on purpose (`--kill`, `--restart`).
    killed: bool,
    exited: Option<std::process::ExitStatus>,
}

impl Proc {
    fn reap(&mut self) {
        if self.exited.is_none() {
            if let Ok(Some(status)) = self.child.try_wait() {
                self.exited = Some(status);
            }
        }
    }

    fn kill(&mut self) {
        self.stdin = None;
        let _ = self.child.kill();
        let _ = self.child.wait().map(|s| self.exited = Some(s));
    }
}

/// A scheduled kill: at virtual time `t`, SIGKILL agent `name`'s process; `restart` starts a
/// new one with the same name, which rejoins.
struct Kill {
    name: String,
    t: f64,
    restart: bool,
    done: bool,
}

/// Refuses the in-process-only options with `--processes`.
fn check_args(args: &Args) -> anyhow::Result<()> {
    let refused = [
        (args.max_delay.is_some(), "--max-delay"),
        (args.drop.is_some(), "--drop"),
        (args.duplicate.is_some(), "--duplicate"),
        (args.node_panics.is_some(), "--node-panics"),
        (!args.late.is_empty(), "--late"),
        (args.realtime, "--realtime"),
    ];
    for (given, flag) in refused {
        if given {
            anyhow::bail!(
                "{flag} is for agents in one process; with --processes the network is real \
                 (use --kill or --restart NAME@T for faults)"
            );
        }
    }
    let people = [
        (args.disturb.is_some(), "--disturb"),
        (args.answers.is_some(), "--answers"),
        (args.human.is_some(), "--human"),
        (args.person.is_some(), "--person"),
        (
            crate::commands::run_human::wanted(args)?,
            "a person in the team",
        ),
    ];
    for (given, what) in people {
        if given {
            anyhow::bail!(
                "{what}: runs with people (fault recovery, a person in the team) are in one \
                 process for now; leave out --processes"
            );
        }
    }
    Ok(())
}

/// A free TCP port on loopback.
fn free_port() -> anyhow::Result<u16> {
    let l = TcpListener::bind("127.0.0.1:0").context("finding a free port on loopback")?;
    Ok(l.local_addr()?.port())
}

fn spawn(args: &[String], piped_out: bool) -> anyhow::Result<Child> {
    let exe = std::env::current_exe().context("finding the grove program")?;
    Command::new(exe)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(if piped_out {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stderr(Stdio::inherit())
        .spawn()
        .with_context(|| format!("starting `grove {}`", args.first().map_or("", |s| s)))
}

/// Runs `grove run ... --processes`.
pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    check_args(args)?;
    let team = TeamArgs {
        table: args.table.clone(),
        team: args.distributed.team.clone(),
        zenoh_config: args.distributed.zenoh_config.clone(),
        speed: args.distributed.speed,
        epoch_ms: None,
        exit_on_stdin_eof: true,
    };
    let setup = team.setup()?;
    let roster = team.roster(&setup)?;
    let mut kills = Vec::new();
    for ((name, t), restart) in args
        .kill
        .iter()
        .map(|k| (k, false))
        .chain(args.distributed.restart.iter().map(|k| (k, true)))
    {
        if roster.index(name).is_none() {
            anyhow::bail!(
                "--{} {name}@{t}: the team has no agent `{name}` (it has {})",
                if restart { "restart" } else { "kill" },
                roster.names().join(", ")
            );
        }
        kills.push(Kill {
            name: name.clone(),
            t: *t,
            restart,
            done: false,
        });
    }
    let monitor = match &args.monitor {
        Some(addr) => {
            let title = format!(
                "grove run --processes: {} agents, seed {}, {}x wall clock",
                roster.names().len(),
                args.table.seed.unwrap_or(1),
                args.distributed.speed
            );
            let hub = Arc::new(Hub::new(monitor::meta(
                &title,
                Some(&setup.tree),
                roster.names(),
            )));
            let server = monitor::start(addr, hub.clone())?;
            if let Some(n) = args.monitor_wait {
                eprintln!("grove: waiting for {n} clients on /events");
                hub.wait_for_clients(n);
            }
            Some((server, hub))
        }
        None => None,
    };
    let hub = monitor.as_ref().map(|(_, h)| h.clone());
    let port = free_port()?;
    let endpoint = format!("tcp/127.0.0.1:{port}");
    // The clock starts when the world is up: agents take a moment to start.
    let mut world_args = vec!["world".to_string()];
    world_args.extend(team.to_args(millis(SystemTime::now())));
    world_args.extend(["--listen".to_string(), endpoint.clone()]);
    let mut world = Proc {
        name: "world".into(),
        child: spawn(&world_args, false)?,
        stdin: None,
        killed: false,
        exited: None,
    };
    world.stdin = world.child.stdin.take();
    let addr: SocketAddr = ([127, 0, 0, 1], port).into();
    let up = Instant::now();
    while TcpStream::connect_timeout(&addr, Duration::from_millis(200)).is_err() {
        world.reap();
        if world.exited.is_some() || up.elapsed() > Duration::from_secs(20) {
            world.kill();
            anyhow::bail!("the world process did not start listening on {endpoint}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    // Time 0 is a moment ahead, when every agent has started and found its peers.
    let epoch = SystemTime::now() + START_ALLOWANCE;
    let epoch_ms = millis(epoch);
    let agent_args = |name: &str, rejoin: bool| {
        let mut a = vec!["agent".to_string(), "--name".to_string(), name.to_string()];
        a.extend(team.to_args(epoch_ms));
        a.extend(["--connect".to_string(), endpoint.clone()]);
        if rejoin {
            a.push("--rejoin".to_string());
        }
        a
    };
    let (tx, rx) = mpsc::channel::<String>();
    let start_agent = |name: &str, rejoin: bool| -> anyhow::Result<Proc> {
        let mut child = spawn(&agent_args(name, rejoin), true)?;
        let stdin = child.stdin.take();
        if let Some(out) = child.stdout.take() {
            let tx = tx.clone();
            std::thread::spawn(move || {
                for line in BufReader::new(out).lines().map_while(Result::ok) {
                    if tx.send(line).is_err() {
                        break;
                    }
                }
            });
        }
        Ok(Proc {
            name: name.to_string(),
            child,
            stdin,
            killed: false,
            exited: None,
        })
    };
    let mut agents = Vec::new();
    for name in roster.names() {
        match start_agent(name, false) {
            Ok(p) => agents.push(p),
            Err(e) => {
                for a in &mut agents {
                    a.kill();
                }
                world.kill();
                return Err(e);
            }
        }
    }
    let interrupted = Arc::new(AtomicBool::new(false));
    watch_ctrl_c(interrupted.clone());
    let mut merger = Merger::default();
    let mut lines: Vec<String> = Vec::new();
    let json = args.json;
    let emit = |out: Vec<String>, lines: &mut Vec<String>| {
        if let Some(hub) = &hub {
            for l in &out {
                hub.push(l.clone());
            }
        }
        if json {
            let mut stdout = std::io::stdout().lock();
            for l in &out {
                let _ = writeln!(stdout, "{l}");
            }
            let _ = stdout.flush();
        }
        lines.extend(out);
    };
    let mut world_ended_at: Option<Instant> = None;
    loop {
        match rx.recv_timeout(Duration::from_millis(20)) {
            Ok(line) => merger.push(line, Instant::now()),
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => {}
        }
        while let Ok(line) = rx.try_recv() {
            merger.push(line, Instant::now());
        }
        if interrupted.load(Ordering::SeqCst) {
            for a in &mut agents {
                a.kill();
            }
            world.kill();
            emit(merger.ready(Instant::now(), true), &mut lines);
            eprintln!("grove: interrupted; every process of the team was stopped");
            return Ok(ExitCode::from(130));
        }
        let now_t = SystemTime::now()
            .duration_since(epoch)
            .unwrap_or_default()
            .as_secs_f64()
            * args.distributed.speed;
        for k in kills.iter_mut().filter(|k| !k.done && k.t <= now_t) {
            k.done = true;
            if let Some(p) = agents
                .iter_mut()
                .rev()
                .find(|p| p.name == k.name && p.exited.is_none())
            {
                p.killed = true;
                p.kill();
                // When it really died: after SIGKILL took effect (`kill` waits for the exit),
                // so nothing the process printed is stamped later; the launcher looks every
                // 20 ms.
                let died_t = SystemTime::now()
                    .duration_since(epoch)
                    .unwrap_or_default()
                    .as_secs_f64()
                    * args.distributed.speed;
                let dead = Event {
                    t: died_t.max(k.t),
                    agent: k.name.clone(),
                    path: Path::root(),
                    kind: EventKind::Dead {
                        reason: "killed".into(),
                    },
                };
                merger.push(dead.to_json_line(), Instant::now());
                if k.restart {
                    agents.push(start_agent(&k.name, true)?);
                }
            }
        }
        emit(merger.ready(Instant::now(), false), &mut lines);
        for a in &mut agents {
            a.reap();
        }
        world.reap();
        let pending_kills = kills.iter().any(|k| !k.done);
        if agents.iter().all(|a| a.exited.is_some()) && !pending_kills {
            break;
        }
        let world_ended = match (world.exited, world_ended_at) {
            (None, _) => false,
            (Some(_), None) => {
                world_ended_at = Some(Instant::now());
                false
            }
            // The world ends by itself once every agent it saw is done or gone, which it can
            // see before the last agents have exited: they get a moment to do so.
            (Some(status), Some(at)) => !status.success() || at.elapsed() > WORLD_GRACE,
        };
        if world_ended && agents.iter().any(|a| a.exited.is_none()) {
            // Without the world nobody can act: stop the team.
            eprintln!("grove: the world process ended; stopping the team");
            for a in &mut agents {
                a.kill();
            }
            break;
        }
    }
    // Lines still in the pipes, then everything held.
    drop(tx);
    while let Ok(line) = rx.recv_timeout(Duration::from_millis(200)) {
        merger.push(line, Instant::now());
    }
    emit(merger.ready(Instant::now(), true), &mut lines);
    debug_assert!(merger.is_empty(), "every line went out");
    world.stdin = None;
    let t0 = Instant::now();
    while world.exited.is_none() && t0.elapsed() < Duration::from_secs(2) {
        world.reap();
        std::thread::sleep(Duration::from_millis(20));
    }
    if world.exited.is_none() {
        world.kill();
    }
    let trace = Trace::from_json_lines(&lines.join("\n"));
    let code = finish(args, &setup.tree, &trace, &agents)?;
    if let Some((server, hub)) = monitor {
        hub.finish();
        monitor::linger(server, args.monitor_linger)?;
    }
    Ok(code)
}

/// Writes the trace and diagram, prints the timeline, and says how the run ended.
fn finish(
    args: &Args,
    tree: &grove_framework::task::Tree,
    trace: &Trace,
    agents: &[Proc],
) -> anyhow::Result<ExitCode> {
    if let Some(path) = &args.trace {
        write_atomically(path, trace.to_json_lines().as_bytes())
            .with_context(|| format!("writing the trace to {}", path.display()))?;
    }
    if let Some(path) = &args.diagram {
        let svg = picture::timing_svg(tree, trace);
        write_atomically(path, svg.as_bytes())
            .with_context(|| format!("writing the diagram to {}", path.display()))?;
    }
    if !args.json {
        print!("{}", picture::timeline_text(trace));
        if let Some(path) = &args.diagram {
            println!("timing diagram: {}", path.display());
        }
    }
    // Each agent's last process decides; one killed for good counts as dead, not failed.
    let mut failed = Vec::new();
    let mut any_finished = false;
    for (i, a) in agents.iter().enumerate() {
        let last = agents[i + 1..].iter().all(|b| b.name != a.name);
        if !last || a.killed {
            continue;
        }
        match a.exited {
            Some(s) if s.success() => any_finished = true,
            _ => failed.push(a.name.clone()),
        }
    }
    if failed.is_empty() && any_finished {
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!(
            "grove: the task was not finished ({})",
            if failed.is_empty() {
                "every agent was killed".to_string()
            } else {
                format!("{} did not see it done", failed.join(", "))
            }
        );
        Ok(ExitCode::FAILURE)
    }
}

/// Sets `flag` on Ctrl-C (SIGINT) or SIGTERM.
fn watch_ctrl_c(flag: Arc<AtomicBool>) {
    std::thread::spawn(move || {
        let Ok(rt) = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
        else {
            return;
        };
        rt.block_on(async {
            let term = async {
                match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
                    Ok(mut s) => {
                        s.recv().await;
                    }
                    Err(_) => std::future::pending::<()>().await,
                }
            };
            tokio::select! {
                _ = tokio::signal::ctrl_c() => {}
                _ = term => {}
            }
        });
        flag.store(true, Ordering::SeqCst);
    });
}

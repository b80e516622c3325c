//! `grove bench`: how fast the runtime carries large trees out.
//!
//! Two trees — a flat AND of 1,000 leaves and a nested tree of about 1,000 nodes (THEN / AND /
//! OR, four children each) — with 1, 4 and 10 agents. Each configuration runs in a child process
//! of its own, so its peak memory is its own. Behaviours take one virtual second each, so the
//! figures measure the runtime (actors, messages, claims), not motions.

use anyhow::Context;
use grove_framework::runtime::{
    block_on_virtual, Act, Behaviour, BehaviourBook, Body, BoxFuture, IdealBody, Outcome, Team,
};
use grove_framework::task::{GoalKind, Leaf, Node, Tree};
use std::process::{Command, ExitCode};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Arguments of `grove bench`.
#[derive(clap::Args)]
pub struct Args {
    /// Leaves of the flat AND, comma-separated for several sizes (`1000,2000,4000,8000,10000`:
    /// the growth of each team's wall time from the first size to the others is printed too).
    #[arg(long, default_value = "1000", value_delimiter = ',',
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(2..=100_000))]
    leaves: Vec<usize>,
    /// Team sizes to try, comma-separated.
    #[arg(long, default_value = "1,4,10", value_delimiter = ',',
          value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=64))]
    agents: Vec<usize>,
    /// Run one configuration in this process (`flat:10`, `nested:4`) and print its line.
    #[arg(long, hide = true)]
    only: Option<String>,
    /// Instead: team efficiency. Grove's makespan against the optimal makespan (exhaustive
    /// search over allocations and orders) of this many random small instances (≤ 8 leaves,
    /// ≤ 3 robots, the simulator's durations), with the median and worst ratio.
    #[arg(long, num_args = 0..=1, default_missing_value = "200",
          value_parser = clap::builder::RangedU64ValueParser::<u64>::new().range(1..=10_000))]
    optimal: Option<u64>,
}

/// `grove bench --optimal N`: grove's makespan ratios to the optimum, printed.
fn optimal(count: u64) -> anyhow::Result<ExitCode> {
    let started = Instant::now();
    let r = grove_agents::sim_optimal::ratios(count).map_err(anyhow::Error::msg)?;
    let at = |q: f64| r[((r.len() - 1) as f64 * q).round() as usize];
    println!(
        "team efficiency over {} random instances (<= {} leaves, <= {} robots): makespan / optimal \
         median {:.3}, p90 {:.3}, worst {:.3}, best {:.3} ({} ms)",
        r.len(),
        grove_agents::sim_optimal::MAX_LEAVES,
        grove_agents::sim_optimal::MAX_AGENTS,
        at(0.5),
        at(0.9),
        at(1.0),
        at(0.0),
        started.elapsed().as_millis()
    );
    Ok(ExitCode::SUCCESS)
}

/// A pseudo-random fitness per agent and object (FNV-1a: cheap, deterministic).
fn fitness(salt: u64, object: &str) -> f64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325 ^ salt;
    for b in object.bytes() {
        h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
    }
    0.1 + (h % 1000) as f64 / 1000.0
}

/// A behaviour that takes one virtual second; its potential is the body's distance score.
struct OneSecond;

impl Behaviour for OneSecond {
    fn potential(&self, leaf: &Leaf, body: &dyn Body) -> f64 {
        body.capability(&leaf.object)
            .map_or(0.0, |c| c.distance_score)
    }
    /// The distance score is at most the body's best for the object.
    fn potential_bound(&self, leaf: &Leaf, body: &dyn Body) -> Option<f64> {
        body.best_capability(&leaf.object).map(|c| c.distance_score)
    }
    fn perform(&self, _act: Act) -> BoxFuture<'static, Outcome> {
        Box::pin(async {
            tokio::time::sleep(Duration::from_secs(1)).await;
            Outcome::Done
        })
    }
}

fn flat(leaves: usize) -> Tree {
    Tree::new(Node::and(
        (0..leaves)
            .map(|i| Node::leaf("PLACE", &format!("o{i}")))
            .collect(),
    ))
}

/// A tree of about `target` nodes: levels of four children, goal kinds cycling THEN, AND, OR.
fn nested(target: usize) -> Tree {
    fn grow(depth: usize, next: &mut usize, level: usize) -> Node {
        if depth == 0 {
            *next += 1;
            return Node::leaf("PLACE", &format!("o{next}"));
        }
        let kind = [GoalKind::Then, GoalKind::And, GoalKind::Or][level % 3].clone();
        Node::goal(
            kind,
            (0..4).map(|_| grow(depth - 1, next, level + 1)).collect(),
        )
    }
    // 4^5 = 1024 leaves is 1365 nodes; depth 5 under a root AND of 3 depth-4 subtrees ≈ 1000.
    let mut next = 0;
    let per = (target + 170) / 341; // a depth-4 subtree has 341 nodes
    Tree::new(Node::and(
        (0..per.max(2)).map(|i| grow(4, &mut next, i)).collect(),
    ))
}

fn peak_memory_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
}

fn one(config: &str, leaves: usize) -> anyhow::Result<()> {
    let (kind, agents) = config
        .split_once(':')
        .context("--only takes flat:N or nested:N")?;
    let agents: usize = agents.parse().context("agent count")?;
    let tree = match kind {
        "flat" => flat(leaves),
        "nested" => nested(1000),
        other => anyhow::bail!("unknown tree `{other}`"),
    };
    let mut team = Team::new(
        grove_nodes::standard_rules(),
        BehaviourBook::new(Arc::new(OneSecond)),
    );
    for a in 0..agents {
        let salt = a as u64;
        team = team.member(
            format!("robot{}", a + 1),
            Arc::new(IdealBody::new(move |o: &str| fitness(salt, o))),
        );
    }
    let started = Instant::now();
    let report = block_on_virtual(team.run(&tree))??;
    let wall = started.elapsed();
    anyhow::ensure!(report.completed, "the run did not complete");
    let visits = report.messages + report.evaluations;
    let per_visit = wall.as_nanos() as f64 / visits.max(1) as f64;
    println!(
        "{:<7} {:>5} {:>6} {:>7} {:>9.1} {:>9} {:>9} {:>11.0} {:>8.0} {:>9} {:>9}",
        kind,
        tree.root.size(),
        agents,
        report.actors,
        wall.as_secs_f64() * 1e3,
        report.messages,
        report.evaluations,
        report.messages as f64 / wall.as_secs_f64(),
        per_visit,
        peak_memory_kib().map_or("?".to_string(), |k| format!("{:.1}", k as f64 / 1024.0)),
        peak_memory_kib().map_or("?".to_string(), |k| format!(
            "{:.2}",
            k as f64 / report.actors.max(1) as f64
        )),
    );
    println!("        virtual makespan {:.0} s", report.makespan);
    Ok(())
}

/// Runs `grove bench`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if let Some(count) = args.optimal {
        return optimal(count);
    }
    let first = args.leaves.first().copied().unwrap_or(1000);
    if let Some(config) = &args.only {
        one(config, first)?;
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "{:<7} {:>5} {:>6} {:>7} {:>9} {:>9} {:>9} {:>11} {:>8} {:>9} {:>9}",
        "tree",
        "nodes",
        "agents",
        "actors",
        "wall ms",
        "messages",
        "evals",
        "msgs/s",
        "ns/visit",
        "peak MiB",
        "KiB/actor"
    );
    println!("(wall: spawning every actor, the whole run and stopping; a visit is a node message");
    println!(
        " handled or a leaf potential evaluated by its parent; peak: the child process's RSS, also per actor)"
    );
    let exe = std::env::current_exe().context("finding the grove binary")?;
    // Wall ms of the flat AND per (leaves, agents), for the growth ratios.
    let mut walls: Vec<(usize, usize, f64)> = Vec::new();
    let mut configs: Vec<(&str, usize)> = args.leaves.iter().map(|&n| ("flat", n)).collect();
    // The nested tree has its own size; it runs once.
    configs.push(("nested", first));
    for (kind, leaves) in configs {
        for &agents in &args.agents {
            let out = Command::new(&exe)
                .args(["bench", "--leaves", &leaves.to_string()])
                .args(["--only", &format!("{kind}:{agents}")])
                .output()
                .context("running a benchmark child")?;
            let stdout = String::from_utf8_lossy(&out.stdout);
            print!("{stdout}");
            if !out.status.success() {
                eprint!("{}", String::from_utf8_lossy(&out.stderr));
            }
            if kind == "flat" {
                if let Some(wall) = wall_ms(&stdout) {
                    walls.push((leaves, agents, wall));
                }
            }
        }
    }
    if args.leaves.len() > 1 {
        println!("growth of the flat AND's wall time from {first} leaves:");
        for &agents in &args.agents {
            let base = walls
                .iter()
                .find(|w| w.0 == first && w.1 == agents)
                .map(|w| w.2);
            let ratios: Vec<String> = walls
                .iter()
                .filter(|w| w.1 == agents && w.0 != first)
                .map(|w| {
                    base.map_or(format!("{}: ?", w.0), |b| {
                        format!("{}: {:.1}x", w.0, w.2 / b.max(1e-9))
                    })
                })
                .collect();
            println!("  {agents} agents  {}", ratios.join("  "));
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The wall time (ms) in a benchmark child's line.
fn wall_ms(line: &str) -> Option<f64> {
    line.lines().next()?.split_whitespace().nth(4)?.parse().ok()
}

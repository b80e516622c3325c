//! `grove run` with people in the team (`--robots human,baxter`, or a scenario whose team has a
//! `profile: human`): CONTRACTS.md, "A person in the team". Each person is simulated (their hand
//! reaches for objects) and watched by an intent recogniser (`--method`); robots keep their
//! arms clear of hands (`--stop-distance`, `--slow-distance`) and settle collisions by asking
//! (answers from `--answers`). After the node lines, one `separation` line per robot reports the
//! smallest distance between its moving arm and a hand.

use super::run::{fan_out, Args};
use crate::monitor::Hub;
use anyhow::Context;
use grove_agents::human_team::{
    has_people, read_orders, scenario_has_people, team_from_arg, HumanRun, HumanSetup,
};
use grove_agents::intent::Method;
use grove_agents::Scenario;
use grove_dialogue::Person;
use grove_framework::picture;
use grove_framework::runtime::{block_on_realtime, block_on_virtual, Listener};
use grove_framework::task::write_atomically;
use grove_framework::trace::Event;
use std::io::Write;
use std::process::ExitCode;
use std::sync::Arc;

/// Whether this run has people in its team.
pub fn wanted(args: &Args) -> anyhow::Result<bool> {
    if let Some(r) = &args.table.robots {
        return Ok(has_people(r));
    }
    if let Some(path) = &args.table.scenario {
        return Ok(scenario_has_people(&Scenario::load(path)?));
    }
    if args.person.is_some() {
        anyhow::bail!("--person needs a person in the team: give --robots human,... ");
    }
    Ok(false)
}

fn setup(args: &Args) -> anyhow::Result<HumanSetup> {
    let team = args
        .table
        .robots
        .as_deref()
        .map(team_from_arg)
        .transpose()?;
    let metric = args.table.metric.into();
    let mut setup = match &args.table.scenario {
        Some(path) => {
            let scn = Scenario::load(path)?;
            HumanSetup::from_scenario(
                &scn,
                &path.display().to_string(),
                team.as_deref(),
                args.table.seed,
                metric,
            )?
        }
        None => {
            let tree = super::read_tree(args.table.task.as_deref().unwrap_or_default())?;
            let team = team.unwrap_or_default();
            HumanSetup::generated(tree, &team, args.table.seed.unwrap_or(1), metric)?
        }
    };
    if let Some(path) = &args.person {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("reading the person's order from {}", path.display()))?;
        let orders = read_orders(&text, &path.display().to_string()).map_err(anyhow::Error::msg)?;
        setup = setup
            .with_orders(orders)
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    }
    setup.config.method = args
        .method
        .parse::<Method>()
        .map_err(|e| anyhow::anyhow!("--method: {e}"))?;
    if let Some(d) = args.stop_distance {
        setup.ssm.stop = d;
    }
    if let Some(d) = args.slow_distance {
        setup.ssm.slow = d;
    }
    setup
        .ssm
        .validate()
        .map_err(|e| anyhow::anyhow!("--stop-distance / --slow-distance: {e}"))?;
    Ok(setup)
}

/// Runs `grove run` with people.
pub fn run(args: &Args) -> anyhow::Result<ExitCode> {
    let setup = setup(args)?;
    let person =
        super::speech::run_person(args.human, args.answers.as_deref(), args.json, &args.speech)?;
    // The monitor shows the run's JSON lines, the people's included.
    let server = super::run::serve_monitor(args, &setup.tree, &setup.names())?;
    let hub = server.as_ref().map(|(_, hub)| hub.clone());
    let started = std::time::Instant::now();
    let run = execute(&setup, args, person, hub.clone())?;
    let wall = started.elapsed();
    if let Some(hub) = &hub {
        for e in run.separation_events() {
            hub.push(e.to_json_line());
        }
    }
    let code = finish(&setup, &run, args)?;
    super::run::end_monitor(server, wall, args)?;
    Ok(code)
}

fn execute(
    setup: &HumanSetup,
    args: &Args,
    person: Arc<dyn Person>,
    hub: Option<Arc<Hub>>,
) -> anyhow::Result<HumanRun> {
    let json = args.json;
    let faults = super::run::Faults::of(args);
    let job = async move {
        setup
            .run(person, |mut team| {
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
                if let Some(listener) = fan_out(sinks) {
                    team = team.listener(listener);
                }
                faults.apply(team)
            })
            .await
    };
    let result = if args.realtime {
        block_on_realtime(job)
    } else {
        block_on_virtual(job)
    }
    .context("could not start the runtime")?;
    Ok(result?)
}

fn finish(setup: &HumanSetup, run: &HumanRun, args: &Args) -> anyhow::Result<ExitCode> {
    let report = &run.report;
    let separation = run.separation_events();
    if args.json {
        let mut out = std::io::stdout().lock();
        for e in &separation {
            writeln!(out, "{}", e.to_json_line())?;
        }
    }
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
        print!("{run}");
        if let Some(path) = &args.diagram {
            println!("timing diagram: {}", path.display());
        }
    }
    Ok(super::run::exit_code(report))
}

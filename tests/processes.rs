//! A team spread over processes (`grove run --processes`): one process per agent and one for
//! the world, talking over zenoh on loopback. Each run's merged trace must pass the
//! independent checker. Runs are sped up (`--speed`) to take seconds.

use grove_framework::trace::{EventKind, NodeState, Trace};
use grove_framework::{parse, verify};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::process::{Command, Output};

const TEA: &str = "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))";

/// Runs grove, interrupted (Ctrl-C: the launcher stops every child) if it takes over two
/// minutes, so a team that hangs fails its test instead of holding CI up.
fn grove(args: &[&str]) -> Output {
    Command::new("timeout")
        .args(["-s", "INT", "120", env!("CARGO_BIN_EXE_grove")])
        .args(args)
        .output()
        .expect("grove runs")
}

/// Runs `tree` with `robots` agents in processes; returns the merged trace, checked.
fn run_checked(tree: &str, robots: &str, extra: &[&str]) -> Trace {
    let mut args = vec![
        "run",
        "--task",
        tree,
        "--robots",
        robots,
        "--processes",
        "--json",
    ];
    args.extend_from_slice(extra);
    let out = grove(&args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "grove {args:?} failed: {}\n{stdout}",
        String::from_utf8_lossy(&out.stderr)
    );
    let trace = Trace::from_json_lines(&stdout);
    let parsed = parse(tree).expect("the test's tree parses");
    let verdict = verify::check(&parsed, &trace);
    assert!(verdict.is_ok(), "{verdict}\n{stdout}");
    trace
}

fn agents_of(trace: &Trace) -> std::collections::BTreeSet<String> {
    trace.events.iter().map(|e| e.agent.clone()).collect()
}

#[test]
fn tea_time_with_two_processes_passes_the_checker() {
    let trace = run_checked(TEA, "2", &["--speed", "50"]);
    assert_eq!(agents_of(&trace).len(), 2, "both agents logged");
    // The merged stream never goes back in time.
    assert!(trace.events.windows(2).all(|w| w[0].t <= w[1].t));
}

/// A random tree of THEN/AND/OR over PLACE leaves of distinct objects.
fn random_tree(rng: &mut ChaCha8Rng) -> String {
    fn node(rng: &mut ChaCha8Rng, depth: u32, next: &mut u32) -> String {
        if depth == 0 || rng.random_bool(0.35) {
            *next += 1;
            return format!("(PLACE o{next})");
        }
        let kind = ["THEN", "AND", "OR"][rng.random_range(0..3)];
        let n = rng.random_range(2..=3);
        let kids: Vec<String> = (0..n).map(|_| node(rng, depth - 1, next)).collect();
        format!("({kind} {})", kids.join(" "))
    }
    let mut next = 0;
    let kind = ["THEN", "AND"][rng.random_range(0..2)];
    let kids: Vec<String> = (0..3).map(|_| node(rng, 1, &mut next)).collect();
    format!("({kind} {})", kids.join(" "))
}

#[test]
fn random_trees_with_two_to_four_processes_pass_the_checker() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for robots in ["2", "3", "4"] {
        let tree = random_tree(&mut rng);
        let trace = run_checked(&tree, robots, &["--speed", "60"]);
        assert!(!trace.events.is_empty(), "{tree}");
    }
}

/// The leaf `agent` was working on at `t` (its last `working` before `t` with no end yet).
fn working_at(trace: &Trace, agent: &str, t: f64) -> Option<String> {
    let mut open: Option<String> = None;
    for e in trace.events.iter().filter(|e| e.agent == agent && e.t <= t) {
        if let EventKind::State { node, state } = &e.kind {
            if node.starts_with("(PLACE") {
                match state {
                    NodeState::Working => open = Some(node.clone()),
                    _ if open.as_deref() == Some(node) => open = None,
                    _ => {}
                }
            }
        }
    }
    open
}

/// When `agent` works on its first leaf in an in-process run: the middle of that attempt.
fn mid_first_leaf(tree: &str, robots: &str, agent: &str) -> f64 {
    let out = grove(&["run", "--task", tree, "--robots", robots, "--json"]);
    assert!(out.status.success());
    let trace = Trace::from_json_lines(&String::from_utf8_lossy(&out.stdout));
    let mut start = None;
    for e in trace.events.iter().filter(|e| e.agent == agent) {
        if let EventKind::State { node, state } = &e.kind {
            if node.starts_with("(PLACE") {
                match (state, start) {
                    (NodeState::Working, None) => start = Some(e.t),
                    (NodeState::Done, Some(s)) => return (s + e.t) / 2.0,
                    _ => {}
                }
            }
        }
    }
    panic!("{agent} did no leaf in the in-process run");
}

#[test]
fn sigkill_of_one_agent_mid_task_others_finish_and_redo_its_leaf_once() {
    let tree = "(AND (PLACE a) (PLACE b) (PLACE c) (PLACE d))";
    let t = mid_first_leaf(tree, "2", "robot2");
    let at = format!("robot2@{t:.2}");
    // The kill is aimed at the middle of robot2's first leaf in one process; over processes on
    // a loaded machine the start can shift so that it falls between two leaves. Every run must
    // finish, pass the checker and hear nothing from robot2 after its death; up to three runs
    // are made for one whose kill falls mid-leaf, which robot1 must then redo once.
    for _ in 0..3 {
        let trace = run_checked(tree, "2", &["--speed", "20", "--kill", &at]);
        let dead = trace
            .events
            .iter()
            .find(|e| e.agent == "robot2" && matches!(e.kind, EventKind::Dead { .. }))
            .expect("the kill is in the trace");
        assert!(!trace
            .events
            .iter()
            .any(|e| e.agent == "robot2" && e.t > dead.t));
        let Some(leaf) = working_at(&trace, "robot2", dead.t) else {
            continue;
        };
        // Redone by robot1, once: the checker already refuses a leaf carried out twice.
        let redone = trace.events.iter().filter(|e| {
            e.agent == "robot1"
                && e.t >= dead.t
                && matches!(&e.kind, EventKind::State { node, state: NodeState::Working } if *node == leaf)
        });
        assert_eq!(redone.count(), 1, "{leaf} redone once by robot1");
        return;
    }
    panic!("in three runs the kill never fell while robot2 was at work on a leaf");
}

#[test]
fn an_agent_restarted_with_the_same_name_rejoins() {
    let tree = "(AND (PLACE a) (PLACE b) (PLACE c) (PLACE d) (PLACE e) (PLACE f))";
    let t = mid_first_leaf(tree, "2", "robot2");
    let at = format!("robot2@{t:.2}");
    let trace = run_checked(tree, "2", &["--speed", "20", "--restart", &at]);
    let dead = trace
        .events
        .iter()
        .position(|e| e.agent == "robot2" && matches!(e.kind, EventKind::Dead { .. }))
        .expect("the kill is in the trace");
    let after = &trace.events[dead..];
    assert!(
        after
            .iter()
            .any(|e| e.agent == "robot2" && matches!(e.kind, EventKind::Joined)),
        "the new robot2 joined"
    );
    assert!(
        after.iter().any(|e| e.agent == "robot2"
            && matches!(
                &e.kind,
                EventKind::State {
                    state: NodeState::Done,
                    ..
                }
            )),
        "the new robot2 caught up with the team"
    );
}

#[test]
fn in_process_only_options_are_refused_with_processes() {
    let out = grove(&["run", "--task", TEA, "--processes", "--drop", "0.1"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--drop"), "{err}");
    let out = grove(&["run", "--task", TEA, "--processes", "--kill", "robot9@1"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("robot9"));
    let out = grove(&["run", "--task", TEA, "--processes", "--team", "a/b"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("a/b"));
    let out = grove(&[
        "run",
        "--task",
        TEA,
        "--processes",
        "--robots",
        "human,baxter",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("a person in the team") && err.contains("one process"),
        "{err}"
    );
}

/// Two network namespaces joined by a veth pair, removed on drop.
struct Namespaces {
    names: [String; 2],
}

impl Namespaces {
    /// Creates them, or says why it cannot.
    fn create() -> Result<Namespaces, String> {
        let id = std::process::id() % 100_000;
        let names = [format!("grove12a{id}"), format!("grove12b{id}")];
        let ns = Namespaces { names };
        let [a, b] = &ns.names;
        let steps: Vec<Vec<String>> = vec![
            vec!["netns".into(), "add".into(), a.clone()],
            vec!["netns".into(), "add".into(), b.clone()],
            format!("link add gva{id} netns {a} type veth peer name gvb{id} netns {b}")
                .split(' ')
                .map(String::from)
                .collect(),
        ];
        for step in steps {
            let out = Command::new("ip")
                .args(&step)
                .output()
                .map_err(|e| format!("`ip` cannot run: {e}"))?;
            if !out.status.success() {
                return Err(format!(
                    "`ip {}`: {}",
                    step.join(" "),
                    String::from_utf8_lossy(&out.stderr).trim()
                ));
            }
        }
        for (n, dev, addr) in [
            (a, format!("gva{id}"), "10.212.0.1/24"),
            (b, format!("gvb{id}"), "10.212.0.2/24"),
        ] {
            for cmd in [
                format!("addr add {addr} dev {dev}"),
                format!("link set {dev} up"),
                "link set lo up".to_string(),
            ] {
                let mut args = vec!["netns".to_string(), "exec".into(), n.clone(), "ip".into()];
                args.extend(cmd.split(' ').map(String::from));
                let ok = Command::new("ip")
                    .args(&args)
                    .status()
                    .is_ok_and(|s| s.success());
                if !ok {
                    return Err(format!("`ip {}` failed", args.join(" ")));
                }
            }
        }
        Ok(ns)
    }

    fn command(&self, which: usize, args: &[&str]) -> Command {
        let mut c = Command::new("ip");
        c.args([
            "netns",
            "exec",
            &self.names[which],
            env!("CARGO_BIN_EXE_grove"),
        ]);
        c.args(args);
        c
    }
}

impl Drop for Namespaces {
    fn drop(&mut self) {
        for n in &self.names {
            let _ = Command::new("ip").args(["netns", "del", n]).status();
        }
    }
}

#[test]
fn a_team_across_two_network_namespaces() {
    let ns = match Namespaces::create() {
        Ok(ns) => ns,
        Err(why) => {
            eprintln!("skipped: cannot create network namespaces here ({why})");
            return;
        }
    };
    let epoch = (std::time::SystemTime::now() + std::time::Duration::from_secs(3))
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_millis()
        .to_string();
    let common = [
        "--task",
        TEA,
        "--robots",
        "2",
        "--team",
        "netns",
        "--speed",
        "50",
        "--epoch-ms",
        &epoch,
    ];
    let endpoint = "tcp/10.212.0.1:7447";
    let mut world_args = vec!["world"];
    world_args.extend_from_slice(&common);
    world_args.extend_from_slice(&["--listen", endpoint]);
    let mut world = ns
        .command(0, &world_args)
        .stdout(std::process::Stdio::null())
        .spawn()
        .expect("the world starts");
    // The agents keep trying to connect until the world listens.
    let agent = |which: usize, name: &str| {
        let mut args = vec!["agent", "--name", name];
        args.extend_from_slice(&common);
        // A team that hangs fails the test within seconds rather than holding CI up.
        args.extend_from_slice(&["--connect", endpoint, "--time-limit", "3000"]);
        ns.command(which, &args)
            .stdout(std::process::Stdio::piped())
            .spawn()
            .expect("the agent starts")
    };
    // robot2 is in the other namespace: its traffic crosses the veth pair.
    let a = agent(0, "robot1");
    let b = agent(1, "robot2");
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    let _ = world.kill();
    let _ = world.wait();
    assert!(
        a.status.success() && b.status.success(),
        "both agents finish"
    );
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&a.stdout),
        String::from_utf8_lossy(&b.stdout)
    );
    let mut trace = Trace::from_json_lines(&text);
    trace.events.sort_by(|x, y| x.t.total_cmp(&y.t));
    let verdict = verify::check(&parse(TEA).unwrap(), &trace);
    assert!(verdict.is_ok(), "{verdict}\n{text}");
    assert_eq!(agents_of(&trace).len(), 2);
}

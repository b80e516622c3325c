//! Shared by the monitor's tests: start `grove` serving on 127.0.0.1 (port 0, the address read
//! back from standard error), read `/events` as a client would, and drive headless chromium.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::Duration;

/// The tea-time task (figure 4.4).
pub const TEA_TIME: &str = "(AND (THEN (PLACE left_bread) (OR (PLACE meat) (PLACE lettuce)) \
                            (PLACE right_bread)) (THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea))))";

/// A `grove` process serving the monitor.
pub struct Served {
    /// The process.
    pub child: Child,
    /// `127.0.0.1:PORT`.
    pub addr: String,
    stdout: Option<JoinHandle<String>>,
}

impl Served {
    /// Starts `grove ARGS` and waits until it says where the monitor listens.
    pub fn start(args: &[&str]) -> Served {
        let mut child = Command::new(env!("CARGO_BIN_EXE_grove"))
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("grove starts");
        let mut out = child.stdout.take().expect("piped stdout");
        let stdout = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = out.read_to_string(&mut s);
            s
        });
        let err = child.stderr.take().expect("piped stderr");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let mut seen = Vec::new();
            for line in BufReader::new(err).lines().map_while(Result::ok) {
                if let Some(rest) = line.split("monitor at http://").nth(1) {
                    let _ = tx.send(Ok(rest.trim_end_matches('/').to_string()));
                }
                seen.push(line);
            }
            let _ = tx.send(Err(seen.join("\n")));
        });
        let addr = match rx.recv_timeout(Duration::from_secs(120)) {
            Ok(Ok(addr)) => addr,
            Ok(Err(stderr)) => panic!("grove {args:?} never served; its stderr:\n{stderr}"),
            Err(_) => panic!("grove {args:?} did not say where it serves"),
        };
        Served {
            child,
            addr,
            stdout: Some(stdout),
        }
    }

    /// The page's address.
    pub fn url(&self, path: &str) -> String {
        format!("http://{}{path}", self.addr)
    }

    /// Stops the process (it would serve until interrupted) and returns its standard output.
    pub fn stop(mut self) -> String {
        let _ = self.child.kill();
        let _ = self.child.wait();
        self.stdout
            .take()
            .map(|h| h.join().expect("stdout reader"))
            .unwrap_or_default()
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A plain HTTP/1.0 GET (the server closes the connection at the end of the body).
pub fn get(addr: &str, path: &str) -> (String, String) {
    let mut s = TcpStream::connect(addr).expect("connects to the monitor");
    s.set_read_timeout(Some(Duration::from_secs(120))).unwrap();
    write!(s, "GET {path} HTTP/1.0\r\nHost: {addr}\r\n\r\n").unwrap();
    let mut text = String::new();
    s.read_to_string(&mut text).expect("reads the response");
    let (head, body) = text.split_once("\r\n\r\n").expect("an HTTP response");
    (head.to_string(), body.to_string())
}

/// What one `/events` client receives: the data of every unnamed event, and the named events.
pub struct Stream {
    /// The `data:` of each message event, in order.
    pub lines: Vec<String>,
    /// `(event name, data)` of every named event.
    pub named: Vec<(String, String)>,
}

/// Reads `/events` to its end (the stream ends once the run is over and every line sent).
pub fn events(addr: &str) -> Stream {
    let (head, body) = get(addr, "/events");
    assert!(
        head.starts_with("HTTP/1.0 200") || head.starts_with("HTTP/1.1 200"),
        "{head}"
    );
    assert!(
        head.to_ascii_lowercase().contains("text/event-stream"),
        "{head}"
    );
    let mut out = Stream {
        lines: Vec::new(),
        named: Vec::new(),
    };
    for block in body.split("\n\n") {
        let mut name = None;
        let mut data: Vec<&str> = Vec::new();
        for field in block.lines() {
            if let Some(v) = field.strip_prefix("event:") {
                name = Some(v.trim().to_string());
            } else if let Some(v) = field.strip_prefix("data:") {
                data.push(v.strip_prefix(' ').unwrap_or(v));
            }
        }
        if data.is_empty() {
            continue; // a keep-alive comment
        }
        match name {
            Some(n) => out.named.push((n, data.join("\n"))),
            None => out.lines.push(data.join("\n")),
        }
    }
    out
}

/// Debian's chromium, if installed. Without it, a test fails under CI (CI=true, where `.ci/run`
/// installs it) and is skipped with a message elsewhere.
pub fn chromium() -> Option<PathBuf> {
    let candidates = [
        std::env::var_os("GROVE_CHROMIUM").map(PathBuf::from),
        Some(PathBuf::from("/usr/bin/chromium")),
        Some(PathBuf::from("/usr/bin/chromium-browser")),
    ];
    if let Some(p) = candidates.into_iter().flatten().find(|p| p.is_file()) {
        return Some(p);
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("chromium is not installed (.ci/run installs Debian's `chromium`); CI needs it");
    }
    eprintln!("SKIPPED: no chromium (apt-get install -y chromium, or set GROVE_CHROMIUM)");
    None
}

fn headless(chromium: &Path, budget_ms: u32) -> Command {
    let profile = std::env::temp_dir().join(format!(
        "grove-chromium-{}-{}",
        std::process::id(),
        rand_suffix()
    ));
    let mut c = Command::new(chromium);
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        "--hide-scrollbars",
    ])
    .arg(format!("--user-data-dir={}", profile.display()))
    .arg(format!("--virtual-time-budget={budget_ms}"))
    .stdin(Stdio::null());
    c
}

fn rand_suffix() -> u128 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0)
}

/// The page's DOM after it ran for `budget_ms` of the browser's virtual time.
pub fn dump_dom(chromium: &Path, url: &str, budget_ms: u32) -> String {
    let out = headless(chromium, budget_ms)
        .arg("--dump-dom")
        .arg(url)
        .stderr(Stdio::null())
        .output()
        .expect("chromium runs");
    assert!(out.status.success(), "chromium --dump-dom {url} failed");
    String::from_utf8(out.stdout).expect("the DOM is UTF-8")
}

/// A PNG of the page, `width`×`height`.
pub fn screenshot(chromium: &Path, url: &str, file: &Path, width: u32, height: u32) {
    let status = headless(chromium, 5000)
        .arg(format!("--window-size={width},{height}"))
        .arg(format!("--screenshot={}", file.display()))
        .arg(url)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("chromium runs");
    assert!(status.success(), "chromium --screenshot {url} failed");
}

/// What the page shows: for every agent's column, every node row's `(agent, path) -> state`
/// (`path` as `1,0`; `none` when it has had no state yet), and the columns' agents in order.
pub fn page_states(dom: &str) -> (Vec<String>, BTreeMap<(String, String), String>) {
    let mut columns = Vec::new();
    let mut rows = BTreeMap::new();
    for piece in dom.split("data-agent=\"").skip(1) {
        let Some((agent, rest)) = piece.split_once('"') else {
            continue;
        };
        if let Some(rest) = rest.strip_prefix(" data-path=\"") {
            let (path, rest) = rest.split_once('"').expect("a path attribute");
            let rest = rest
                .strip_prefix(" data-state=\"")
                .expect("a state attribute");
            let (state, _) = rest.split_once('"').expect("a state value");
            let old = rows.insert((agent.to_string(), path.to_string()), state.to_string());
            assert!(old.is_none(), "row {agent} [{path}] twice");
        } else {
            columns.push(agent.to_string());
        }
    }
    (columns, rows)
}

/// The last state of every `(agent, path)` in JSON lines (the first `n` of them).
pub fn final_states(lines: &[String], n: usize) -> BTreeMap<(String, String), String> {
    let mut out = BTreeMap::new();
    for line in lines.iter().take(n) {
        let v: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
        let Some(state) = v.get("state").and_then(|s| s.as_str()) else {
            continue;
        };
        let path: Vec<String> = v["path"]
            .as_array()
            .expect("a path")
            .iter()
            .map(|x| x.to_string())
            .collect();
        let agent = v["agent"].as_str().expect("an agent").to_string();
        out.insert((agent, path.join(",")), state.to_string());
    }
    out
}

/// The agents of JSON lines, in order of first appearance.
pub fn agents(lines: &[String]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for line in lines {
        let v: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
        if let Some(a) = v["agent"].as_str() {
            if !out.iter().any(|x| x == a) {
                out.push(a.to_string());
            }
        }
    }
    out
}

//! About forty bad inputs to the command line, each with the exact message it gets, compared
//! with `tests/bad_inputs.golden` (reviewed for wording). Set `GROVE_BLESS=1` to rewrite the
//! golden file after a deliberate change, then review the diff.
//!
//! Every message is checked for the rules of issue 16 too: one line, `grove: ` first, at most
//! about 60 characters of input quoted, no parser or Rust type names. The deep inputs (14,000
//! levels, a 5,000-deep WHILE, 100,001 nodes) are among the cases: they are refused by the
//! limits, which are checked before any recursion (no timing here: see the README's Limits).

use std::path::{Path, PathBuf};
use std::process::Command;

/// One bad input: the arguments, and the files it reads (written into a scratch folder that is
/// the working directory).
struct Case {
    name: &'static str,
    args: Vec<String>,
    files: Vec<(&'static str, String)>,
    /// clap's own usage errors are several lines; grove's messages are one.
    clap: bool,
}

fn case(name: &'static str, args: &[&str]) -> Case {
    Case {
        name,
        args: args.iter().map(|s| s.to_string()).collect(),
        files: Vec::new(),
        clap: false,
    }
}

fn with_file(name: &'static str, args: &[&str], file: &'static str, text: &str) -> Case {
    Case {
        files: vec![(file, text.to_string())],
        ..case(name, args)
    }
}

fn nested(depth: usize, open: &str, inner: &str) -> String {
    format!("{}{inner}{}", open.repeat(depth), ")".repeat(depth))
}

fn cases() -> Vec<Case> {
    let deep_parens = "(".repeat(14_000);
    let deep_and = nested(14_000, "(AND ", "(PLACE z)");
    let deep_then = nested(14_000, "(THEN (PLACE a) ", "(PLACE z)");
    let deep_while: String = {
        let mut s = String::new();
        for i in 0..5_000 {
            s.push_str(&format!("(WHILE (HOLD h{i}) "));
        }
        s.push_str("(PLACE x)");
        s.push_str(&")".repeat(5_000));
        s
    };
    let wide: String = {
        let leaves: Vec<String> = (0..100_001).map(|i| format!("(PLACE o{i})")).collect();
        format!("tree: \"(AND {})\"\n", leaves.join(" "))
    };
    let deep_json = format!(
        "{{\"tree\": {}{}}}",
        "{\"kind\": \"AND\", \"children\": [".repeat(100),
        "]}".repeat(100)
    );
    let long = "x".repeat(5_000);
    vec![
        // The notation, on the command line.
        case("a lone closing parenthesis", &["show", ")"]),
        case("an unclosed list", &["show", "(THEN (PLACE cup) (PLACE tea)"]),
        case("one parenthesis too many", &["show", "(PLACE cup))"]),
        case("a second tree after the first", &["show", "(PLACE cup) (PLACE tea)"]),
        case("a goal node with one child", &["show", "(THEN (PLACE cup))"]),
        case("an empty node", &["show", "(THEN () (PLACE a))"]),
        case("a WHILE without a HOLD", &["show", "(WHILE (PLACE a) (PLACE b))"]),
        case("a behaviour with two words", &["show", "(PLACE cup shelf)"]),
        case("a behaviour with five words", &["show", "(PLACE a b on c d)"]),
        case("a word before the tree", &["show", "PLACE cup"]),
        Case {
            args: vec!["show".into(), format!("(PLACE {long} shelf)")],
            ..case("a 5,000-character word", &[])
        },
        Case {
            args: vec!["show".into(), deep_parens],
            ..case("14,000 opening parentheses", &[])
        },
        Case {
            args: vec!["show".into(), deep_and],
            ..case("an AND nested 14,000 deep", &[])
        },
        Case {
            files: vec![("deep.yaml", format!("tree: {deep_then}\n"))],
            ..case("a THEN chain 14,000 deep in a task file", &["show", "deep.yaml"])
        },
        Case {
            args: vec!["run".into(), "--task".into(), deep_while],
            ..case("a WHILE nested 5,000 deep", &[])
        },
        with_file("a tree of 100,001 nodes in a task file", &["show", "wide.yaml"], "wide.yaml", &wide),
        // Checks before a run.
        case("the same object held and placed", &["run", "--task", "(WHILE (HOLD a) (PLACE a))"]),
        case(
            "the held object placed deeper down",
            &["run", "--task", "(WHILE (HOLD a) (THEN (PLACE b) (PLACE a b on)))"],
        ),
        case("a misspelled relation", &["run", "--task", "(PLACE a b nex+to)"]),
        case("an unknown relation", &["run", "--task", "(PLACE a b sideways)"]),
        Case {
            clap: true,
            ..case(
                "--max-delay above a day",
                &["run", "--task", "(PLACE a)", "--max-delay", "86400001"],
            )
        },
        Case {
            clap: true,
            ..case("--leaves 0 for bench", &["bench", "--leaves", "0"])
        },
        case("--robots 0", &["run", "--task", "(PLACE a)", "--robots", "0"]),
        // Task files.
        case("a task file that does not exist", &["show", "tasks/none.yaml"]),
        with_file("a list as the tree", &["show", "t.yaml"], "t.yaml", "tree: [1, 2]\n"),
        with_file(
            "a nested leaf without an object",
            &["show", "t.yaml"],
            "t.yaml",
            "tree: {kind: THEN, children: [{verb: PLACE, object: cup}, {verb: PLACE}]}\n",
        ),
        with_file(
            "a nested node with an unknown field",
            &["show", "t.yaml"],
            "t.yaml",
            "tree:\n  kind: AND\n  children:\n    - {verb: PLACE, object: cup}\n    - {verb: PLACE, object: tea, colour: red}\n",
        ),
        with_file(
            "a nested node that is goal and leaf at once",
            &["show", "t.json"],
            "t.json",
            "{\"tree\": {\"kind\": \"AND\", \"children\": [], \"object\": \"cup\"}}\n",
        ),
        with_file(
            "a nested goal node with one child",
            &["show", "t.yaml"],
            "t.yaml",
            "tree: {kind: AND, children: [{object: cup}]}\n",
        ),
        with_file(
            "a key given twice",
            &["show", "t.yaml"],
            "t.yaml",
            "tree: (PLACE cup)\ntree: (PLACE tea)\n",
        ),
        with_file("an unknown top-level key", &["show", "t.yaml"], "t.yaml", "trees: (PLACE cup)\n"),
        with_file("JSON nested 200 deep", &["show", "t.json"], "t.json", &deep_json),
        with_file(
            "a 5,000-character key",
            &["show", "t.json"],
            "t.json",
            &format!("{{\"tree\": \"(PLACE a)\", \"{long}\": 1}}"),
        ),
        with_file(
            "a notation error inside a task file",
            &["show", "t.yaml"],
            "t.yaml",
            "name: tea\ntree: (THEN (PLACE cup) (PLACE tea)\n",
        ),
        // Demonstration files.
        with_file("good is a number", &["learn", "d.yaml"], "d.yaml", "good: 5\n"),
        with_file("good given twice", &["learn", "d.yaml"], "d.yaml", "good: [[0, 1]]\ngood: [[1, 0]]\n"),
        with_file("a negative object id", &["learn", "d.yaml"], "d.yaml", "good: [[0, -1]]\n"),
        with_file(
            "an object name keyed by a word",
            &["learn", "d.yaml"],
            "d.yaml",
            "good: [[0, 1]]\nobjects: {cup: 0}\n",
        ),
        with_file(
            "an unknown field in JSON",
            &["learn", "d.json"],
            "d.json",
            "{\"good\": [[0, 1]], \"bda\": [[1, 0]]}",
        ),
        with_file("unclosed JSON", &["learn", "d.json"], "d.json", "{\"good\": [[0, 1]]"),
        with_file("an empty file", &["learn", "d.yaml"], "d.yaml", ""),
        // Scenario files.
        with_file(
            "a robot base that is not a number",
            &["run", "--scenario", "s.yaml"],
            "s.yaml",
            "task: (PLACE cup)\nrobots:\n  - {name: r1, base: [.nan, 0, 0]}\n",
        ),
        with_file(
            "an object at infinity",
            &["run", "--scenario", "s.yaml"],
            "s.yaml",
            "task: (PLACE cup)\nobjects:\n  - {name: cup, shape: {ball: {radius: 0.03}}, at: [.inf, 0]}\n",
        ),
        with_file(
            "a weight that is not a number",
            &["run", "--scenario", "s.yaml"],
            "s.yaml",
            "task: (PLACE cup)\nweights: {distance: .nan, grasp: 1}\n",
        ),
        with_file(
            "a profile that is a number",
            &["run", "--scenario", "s.yaml"],
            "s.yaml",
            "task: (PLACE cup)\nrobots:\n  - {profile: 123}\n",
        ),
        with_file(
            "an unknown built-in profile",
            &["run", "--scenario", "s.yaml"],
            "s.yaml",
            "task: (PLACE cup)\nrobots:\n  - {profile: pr3}\n",
        ),
        with_file(
            "an unknown shape",
            &["run", "--scenario", "s.yaml"],
            "s.yaml",
            "task: (PLACE cup)\nobjects:\n  - {name: cup, shape: {cube: 1}, at: [0, 0]}\n",
        ),
        with_file(
            "an object that is a word",
            &["run", "--scenario", "s.yaml"],
            "s.yaml",
            "task: (PLACE cup)\nobjects: [cup]\n",
        ),
        with_file("a scenario without a task", &["run", "--scenario", "s.yaml"], "s.yaml", "seed: 3\n"),
        with_file(
            "a scenario holding and placing one object",
            &["run", "--scenario", "s.yaml"],
            "s.yaml",
            "{task: \"(WHILE (HOLD a) (AND (PLACE b) (PLACE a)))\"}\n",
        ),
    ]
}

/// The command line as shown in the golden file: long arguments cut short.
fn shown(args: &[String]) -> String {
    args.iter()
        .map(|a| {
            let a = if a.chars().count() > 70 {
                format!(
                    "{}… ({} characters)",
                    a.chars().take(40).collect::<String>(),
                    a.chars().count()
                )
            } else {
                a.clone()
            };
            if a.contains([' ', '(', ')', '\'']) || a.is_empty() {
                format!("'{a}'")
            } else {
                a
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("grove-bad-inputs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

fn run_case(dir: &Path, c: &Case) -> (String, String) {
    for (name, text) in &c.files {
        std::fs::write(dir.join(name), text).expect("writing a case's file");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_grove"))
        .args(&c.args)
        .current_dir(dir)
        .output()
        .expect("grove runs");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let code = out
        .status
        .code()
        .map_or("a signal".to_string(), |c| c.to_string());
    let mut entry = format!("## {}\n$ grove {}\n", c.name, shown(&c.args));
    for (name, text) in &c.files {
        if text.len() <= 200 {
            entry.push_str(&format!("--- {name}\n{text}"));
            if !text.ends_with('\n') {
                entry.push('\n');
            }
        } else {
            entry.push_str(&format!("--- {name} ({} bytes, generated)\n", text.len()));
        }
    }
    entry.push_str(&format!("exit {code}\n{stderr}\n"));
    (entry, stderr)
}

#[test]
fn bad_inputs_get_the_golden_messages() {
    let dir = scratch();
    let mut golden = String::from(
        "# Bad inputs and the exact messages grove gives them (tests/bad_inputs.rs).\n\
         # Regenerate with GROVE_BLESS=1 cargo test --test bad_inputs, then review the diff.\n\n",
    );
    let mut problems = Vec::new();
    for c in cases() {
        let (entry, stderr) = run_case(&dir, &c);
        golden.push_str(&entry);
        if c.clap {
            if !stderr.starts_with("error: ") {
                problems.push(format!("{}: not a usage error: {stderr}", c.name));
            }
            continue;
        }
        let line = stderr.trim_end_matches('\n');
        let quoted_ok = !line.contains(&"x".repeat(61));
        let banned = [
            "struct ", "enum ", "Options", "serde", "saphyr", "untagged", "variant", "Spec",
        ];
        if !line.starts_with("grove: ")
            || line.contains('\n')
            || !quoted_ok
            || line.len() > 400
            || banned.iter().any(|b| line.contains(b))
        {
            problems.push(format!("{}: {line}", c.name));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs.golden");
    if std::env::var_os("GROVE_BLESS").is_some() {
        std::fs::write(&path, &golden).expect("writing the golden file");
    }
    assert!(
        problems.is_empty(),
        "messages that break the rules:\n{}",
        problems.join("\n")
    );
    let want = std::fs::read_to_string(&path).unwrap_or_default();
    if want != golden {
        let first = want
            .lines()
            .zip(golden.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(want.lines().count().min(golden.lines().count()));
        panic!(
            "the messages differ from tests/bad_inputs.golden from line {}:\n  want: {:?}\n  got:  {:?}",
            first + 1,
            want.lines().nth(first),
            golden.lines().nth(first)
        );
    }
}

#[test]
fn the_readme_states_the_limits_the_code_enforces() {
    use grove_framework::task::limits;
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("README.md");
    let thousands = |n: usize| {
        let s = n.to_string();
        let mut out = String::new();
        for (i, c) in s.chars().enumerate() {
            if i > 0 && (s.len() - i) % 3 == 0 {
                out.push(',');
            }
            out.push(c);
        }
        out
    };
    for want in [
        format!("| {} levels |", limits::MAX_DEPTH),
        format!("| {} |", thousands(limits::MAX_NODES)),
        format!("| {} levels (", limits::MAX_FILE_DEPTH),
        format!("| {} MiB |", limits::MAX_FILE_BYTES / (1024 * 1024)),
        format!("| {} characters, then `…` |", limits::MAX_QUOTE),
    ] {
        assert!(readme.contains(&want), "the README's Limits lack `{want}`");
    }
}

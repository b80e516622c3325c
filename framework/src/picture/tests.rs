//! The pictures are well-formed XML, have the rows and cells they should, and escape labels.

use super::*;
use crate::task::{parse, Path, Tree};
use crate::trace::{Event, EventKind, NodeState, Trace};

/// A small XML well-formedness check, enough for the SVG written here: tags balance and nest,
/// attributes are `name="value"`, and `<` / `&` never appear raw in text or attribute values
/// (only the five named entities and numeric references are allowed). Returns the element
/// names in document order.
fn well_formed(doc: &str) -> Result<Vec<String>, String> {
    fn check_text(s: &str) -> Result<(), String> {
        let mut rest = s;
        while let Some(i) = rest.find('&') {
            let after = &rest[i + 1..];
            let end = after.find(';').ok_or_else(|| format!("bare & in {s:?}"))?;
            let entity = &after[..end];
            let ok = matches!(entity, "amp" | "lt" | "gt" | "quot" | "apos")
                || (entity.starts_with('#')
                    && entity[1..]
                        .chars()
                        .all(|c| c.is_ascii_hexdigit() || c == 'x'));
            if !ok {
                return Err(format!("unknown entity &{entity}; in {s:?}"));
            }
            rest = &after[end + 1..];
        }
        if s.contains('>') && s.contains('<') {
            return Err(format!("markup in text {s:?}"));
        }
        Ok(())
    }
    let mut stack: Vec<String> = Vec::new();
    let mut names = Vec::new();
    let mut rest = doc;
    let mut roots = 0;
    while let Some(open) = rest.find('<') {
        check_text(&rest[..open])?;
        if stack.is_empty() && !rest[..open].trim().is_empty() {
            return Err(format!("text outside the root: {:?}", &rest[..open]));
        }
        let close = rest[open..]
            .find('>')
            .map(|c| open + c)
            .ok_or("unclosed tag")?;
        let tag = &rest[open + 1..close];
        rest = &rest[close + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            match stack.pop() {
                Some(top) if top == name.trim() => {}
                other => return Err(format!("</{name}> closes {other:?}")),
            }
            continue;
        }
        if tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        let self_closing = tag.ends_with('/');
        let body = tag.trim_end_matches('/');
        let name_end = body.find(char::is_whitespace).unwrap_or(body.len());
        let name = &body[..name_end];
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == ':' || c == '-')
        {
            return Err(format!("bad element name in <{tag}>"));
        }
        // Attributes: name="value" pairs.
        let mut attrs = body[name_end..].trim_start();
        let mut seen: Vec<&str> = Vec::new();
        while !attrs.is_empty() {
            let eq = attrs
                .find('=')
                .ok_or_else(|| format!("attribute without value in <{tag}>"))?;
            let an = attrs[..eq].trim();
            if an.is_empty() || seen.contains(&an) {
                return Err(format!("bad or repeated attribute {an:?} in <{tag}>"));
            }
            seen.push(an);
            let after = &attrs[eq + 1..];
            let after = after
                .strip_prefix('"')
                .ok_or_else(|| format!("unquoted attribute in <{tag}>"))?;
            let vend = after.find('"').ok_or("unterminated attribute")?;
            let value = &after[..vend];
            if value.contains('<') {
                return Err(format!("< in attribute of <{tag}>"));
            }
            check_text(value)?;
            attrs = after[vend + 1..].trim_start();
        }
        if stack.is_empty() {
            roots += 1;
        }
        names.push(name.to_string());
        if !self_closing {
            stack.push(name.to_string());
        }
    }
    check_text(rest)?;
    if !stack.is_empty() {
        return Err(format!("unclosed elements {stack:?}"));
    }
    if roots != 1 {
        return Err(format!("{roots} root elements"));
    }
    Ok(names)
}

#[test]
fn the_xml_check_can_fail() {
    assert!(well_formed("<svg><g></svg>").is_err());
    assert!(well_formed("<svg><text>a < b</text></svg>").is_err());
    assert!(well_formed("<svg><text>a & b</text></svg>").is_err());
    assert!(well_formed("<svg x=1/>").is_err());
    assert!(well_formed("<svg/><svg/>").is_err());
    assert!(well_formed("<svg><text>a &lt; b &amp; c</text></svg>").is_ok());
}

fn state(t: f64, agent: &str, tree: &Tree, path: &[usize], state: NodeState) -> Event {
    let path = Path(path.to_vec());
    Event {
        t,
        agent: agent.into(),
        kind: EventKind::State {
            node: tree.get(&path).map(|n| n.label()).unwrap_or_default(),
            state,
        },
        path,
    }
}

/// The tea-time run of figure 6.5, more or less: two agents, a collision on the apple.
fn tea_time() -> (Tree, Trace) {
    let tree = parse("(THEN (AND (PLACE cup) (PLACE teapot)) (AND (PLACE apple) (PLACE burger)))")
        .expect("tree");
    let mut ev = Vec::new();
    let agents = ["baxter", "human"];
    for a in agents {
        for p in [[0, 0], [0, 1], [1, 0], [1, 1]] {
            ev.push(state(0.0, a, &tree, &p, NodeState::Inactive));
        }
    }
    for a in agents {
        ev.push(state(1.0, a, &tree, &[0, 0], NodeState::Active));
        ev.push(state(1.0, a, &tree, &[0, 1], NodeState::Active));
    }
    ev.push(state(2.0, "baxter", &tree, &[0, 0], NodeState::Working));
    ev.push(state(3.0, "human", &tree, &[0, 1], NodeState::Working));
    ev.push(state(9.0, "baxter", &tree, &[0, 0], NodeState::Done));
    ev.push(state(9.0, "human", &tree, &[0, 0], NodeState::Done));
    ev.push(state(10.0, "human", &tree, &[0, 1], NodeState::Done));
    ev.push(state(10.0, "baxter", &tree, &[0, 1], NodeState::Done));
    for a in agents {
        ev.push(state(10.0, a, &tree, &[1, 0], NodeState::Active));
        ev.push(state(10.0, a, &tree, &[1, 1], NodeState::Active));
    }
    ev.push(state(11.0, "baxter", &tree, &[1, 0], NodeState::Working));
    ev.push(Event {
        t: 13.0,
        agent: "baxter".into(),
        path: Path(vec![1, 0]),
        kind: EventKind::GraspFailed,
    });
    ev.push(state(13.0, "baxter", &tree, &[1, 0], NodeState::Active));
    ev.push(state(13.5, "baxter", &tree, &[1, 1], NodeState::Working));
    ev.push(state(14.0, "human", &tree, &[1, 0], NodeState::Working));
    ev.push(state(19.0, "human", &tree, &[1, 0], NodeState::Done));
    ev.push(state(19.0, "baxter", &tree, &[1, 0], NodeState::Done));
    ev.push(state(21.5, "baxter", &tree, &[1, 1], NodeState::Done));
    ev.push(state(21.5, "human", &tree, &[1, 1], NodeState::Done));
    (tree, Trace { events: ev })
}

#[test]
fn the_timing_diagram_is_well_formed_with_a_row_per_leaf_per_agent() {
    let (tree, trace) = tea_time();
    let verdict = crate::verify::check(&tree, &trace);
    assert!(verdict.is_ok(), "{verdict}");
    let svg = timing_svg(&tree, &trace);
    let names = well_formed(&svg).unwrap_or_else(|e| panic!("{e}\n{svg}"));
    assert_eq!(names[0], "svg");
    assert_eq!(svg.matches("class=\"row\"").count(), 4 * 2);
    assert_eq!(svg.matches("class=\"agent\"").count(), 2);
    for a in ["baxter", "human"] {
        for p in ["[0, 0]", "[0, 1]", "[1, 0]", "[1, 1]"] {
            let row = format!("class=\"row\" data-agent=\"{a}\" data-leaf=\"{p}\"");
            assert_eq!(svg.matches(&row).count(), 1, "{row}");
        }
    }
    assert!(svg.contains(">(PLACE teapot)</text>"));
    assert_eq!(svg.matches("class=\"failure\"").count(), 1);
    for colour in ["#8c564b", "#ff7f0e", "#2ca02c", "#1f77b4"] {
        assert!(svg.contains(colour), "{colour}");
    }
    // Ticks in seconds up to the makespan (21.5 s → 0, 5, ..., 25).
    assert!(svg.contains(">25</text>") && svg.contains("virtual time (s)"));
}

#[test]
fn the_timing_diagram_escapes_labels_and_names() {
    let tree = parse("(AND (PLACE a<b) (PLACE c&d))").expect("tree");
    let trace = Trace {
        events: vec![
            state(0.0, "r<1>", &tree, &[0], NodeState::Working),
            state(1.0, "r<1>", &tree, &[0], NodeState::Done),
            state(1.0, "\"q\"&co", &tree, &[1], NodeState::Working),
            state(2.0, "\"q\"&co", &tree, &[1], NodeState::Done),
        ],
    };
    let svg = timing_svg(&tree, &trace);
    well_formed(&svg).unwrap_or_else(|e| panic!("{e}\n{svg}"));
    assert!(svg.contains("(PLACE a&lt;b)") && svg.contains("(PLACE c&amp;d)"));
    assert!(svg.contains("r&lt;1&gt;") && svg.contains("&quot;q&quot;&amp;co"));
    assert!(!svg.contains("a<b"));
    assert_eq!(svg.matches("class=\"row\"").count(), 4);
}

#[test]
fn a_big_tree_shows_only_the_leaves_someone_worked_on() {
    let n = 60;
    let text = format!(
        "(AND {})",
        (0..n)
            .map(|i| format!("(PLACE o{i})"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    let tree = parse(&text).expect("tree");
    let mut events = Vec::new();
    for i in 0..10 {
        let agent = format!("robot{}", i % 3);
        events.push(state(i as f64, &agent, &tree, &[i], NodeState::Working));
        events.push(state(i as f64 + 1.0, &agent, &tree, &[i], NodeState::Done));
    }
    let trace = Trace { events };
    let svg = timing_svg(&tree, &trace);
    well_formed(&svg).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(svg.matches("class=\"row\"").count(), 10 * 3);
    assert!(svg.contains("10 of 60 behaviours"));
    assert!(svg.contains("only behaviours some agent worked on"));
}

#[test]
fn an_empty_trace_still_gives_a_valid_picture() {
    let tree = parse("(PLACE cup)").expect("tree");
    let svg = timing_svg(&tree, &Trace::default());
    well_formed(&svg).unwrap_or_else(|e| panic!("{e}"));
    assert!(svg.contains("(no events)"));
    assert_eq!(svg.matches("class=\"row\"").count(), 0);
}

#[test]
fn the_heat_map_has_a_cell_per_object_and_position_with_its_count() {
    let rows: Vec<String> = ["green", "yellow", "purple", "blue", "pink"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let counts = vec![
        vec![30, 0, 0, 0],
        vec![0, 16, 14, 0],
        vec![0, 14, 16, 0],
        vec![0, 0, 0, 10],
        vec![0, 0, 0, 20],
    ];
    let svg = heatmap_svg("Figure 8.1 tree, 30 runs", &rows, 4, &counts);
    well_formed(&svg).unwrap_or_else(|e| panic!("{e}\n{svg}"));
    assert_eq!(svg.matches("class=\"cell\"").count(), 5 * 4);
    for label in [
        "1st",
        "2nd",
        "3rd",
        "4th",
        "grab order",
        "frequency",
        "green",
    ] {
        assert!(svg.contains(&format!(">{label}</text>")), "{label}");
    }
    assert!(svg.contains("<title>yellow, 2nd: 16</title>"));
    assert!(svg.contains("<title>pink, 4th: 20</title>"));
    // The largest count is the top of the scale (yellow); 0 is its bottom (dark purple).
    assert!(svg.contains("fill=\"#fde725\""));
    assert!(svg.contains("fill=\"#440154\""));
}

#[test]
fn the_heat_map_escapes_and_tolerates_ragged_counts() {
    let rows = vec!["a<b".to_string(), "c&d".to_string()];
    let svg = heatmap_svg("x < y & z", &rows, 3, &[vec![1]]);
    well_formed(&svg).unwrap_or_else(|e| panic!("{e}\n{svg}"));
    assert_eq!(svg.matches("class=\"cell\"").count(), 6);
    assert!(svg.contains("x &lt; y &amp; z") && svg.contains("a&lt;b") && svg.contains("c&amp;d"));
    assert!(svg.contains("<title>c&amp;d, 3rd: 0</title>"));
}

#[test]
fn ordinals() {
    let got: Vec<String> = [1, 2, 3, 4, 11, 12, 13, 21, 22, 23, 101, 111]
        .into_iter()
        .map(ordinal)
        .collect();
    assert_eq!(
        got,
        [
            "1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd", "23rd", "101st",
            "111th"
        ]
    );
}

#[test]
fn the_timeline_shows_what_agents_did_and_sums_up() {
    let (_, trace) = tea_time();
    let text = timeline_text(&trace);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "    2.00 s  baxter  starts (PLACE cup)");
    assert!(
        lines.contains(&"    3.00 s  human   starts (PLACE teapot)"),
        "{text}"
    );
    assert!(
        lines.contains(&"    9.00 s  baxter  finishes (PLACE cup)"),
        "{text}"
    );
    assert!(
        lines.contains(&"   13.00 s  baxter  grasp failed (PLACE apple)"),
        "{text}"
    );
    assert!(
        lines.contains(&"   13.00 s  baxter  gives up (PLACE apple) (active)"),
        "{text}"
    );
    // Peers' done are not shown: the human never worked on the cup.
    assert!(!text.contains("human   finishes (PLACE cup)"), "{text}");
    // 5 starts, 4 finishes, 1 failure, 1 give-up, 1 summary.
    assert_eq!(lines.len(), 12, "{text}");
    assert_eq!(
        lines[11],
        "makespan 21.50 s; leaves finished: baxter 2, human 2; failures: 1"
    );
}

#[test]
fn the_timeline_leaves_out_goal_nodes() {
    let tree = parse("(THEN (PLACE cup) (PLACE tea))").expect("tree");
    let trace = Trace {
        events: vec![
            state(0.0, "r1", &tree, &[], NodeState::Working),
            state(0.0, "r1", &tree, &[0], NodeState::Working),
            state(1.0, "r1", &tree, &[0], NodeState::Done),
            state(1.0, "r1", &tree, &[], NodeState::Done),
        ],
    };
    let text = timeline_text(&trace);
    assert_eq!(
        text,
        "    0.00 s  r1  starts (PLACE cup)\n    1.00 s  r1  finishes (PLACE cup)\nmakespan 1.00 s; leaves finished: r1 1; failures: 0\n"
    );
}

#[test]
fn the_timeline_names_behaviour_failures_and_restarts() {
    let tree = parse("(PLACE cup)").expect("tree");
    let at = |t: f64, kind: EventKind| Event {
        t,
        agent: "r1".into(),
        path: Path::root(),
        kind,
    };
    let trace = Trace {
        events: vec![
            state(0.0, "r1", &tree, &[], NodeState::Working),
            at(
                1.0,
                EventKind::BehaviourFailed {
                    reason: "out of reach".into(),
                },
            ),
            at(1.5, EventKind::Restarted),
            state(2.0, "r1", &tree, &[], NodeState::Inactive),
        ],
    };
    let text = timeline_text(&trace);
    assert!(
        text.contains("    1.00 s  r1  behaviour failed (PLACE cup): out of reach\n"),
        "{text}"
    );
    assert!(
        text.contains("    1.50 s  r1  restarted (PLACE cup)\n"),
        "{text}"
    );
    assert!(
        text.contains("    2.00 s  r1  gives up (PLACE cup) (inactive)\n"),
        "{text}"
    );
    assert!(
        text.ends_with("leaves finished: r1 0; failures: 1\n"),
        "{text}"
    );
    let svg = timing_svg(&tree, &trace);
    well_formed(&svg).unwrap_or_else(|e| panic!("{e}"));
    assert!(svg.contains("behaviour failed: out of reach at 1.00 s"));
}

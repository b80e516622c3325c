//! People in the team (chapter 6): figure 6.5 as a golden test of the states' order, and a
//! property test over random trees, teams of one or two people with zero to three robots,
//! random person orders and answers — judged by the independent checker (each leaf once, one
//! leaf at a time per agent, the people included; every collision with its one dialogue), the
//! task complete, and no robot arm ever moving within the stop distance of a hand.

use grove_agents::human_team::{count_dialogues, HumanRun, HumanSetup, MemberSpec};
use grove_agents::scenario::RobotSpec;
use grove_agents::{Metric, Scenario};
use grove_dialogue::{Answer, ScriptedPerson};
use grove_framework::runtime::block_on_virtual;
use grove_framework::task::{GoalKind, Leaf, Node, Tree};
use grove_framework::trace::{EventKind, NodeState};
use grove_framework::verify;
use proptest::prelude::*;
use std::collections::BTreeMap;
use std::sync::Arc;

fn tea_setup() -> HumanSetup {
    let text = include_str!("../scenarios/tea_human.yaml");
    let scenario = Scenario::from_text(text, "tea_human.yaml").expect("the scenario reads");
    HumanSetup::from_scenario(&scenario, "tea_human.yaml", None, None, Metric::Grasp)
        .expect("the scenario builds")
        .with_orders(BTreeMap::from([(
            "human-1".to_string(),
            vec!["cup".into(), "teapot".into(), "apple".into()],
        )]))
        .expect("the order names the task's objects")
}

fn run(setup: &HumanSetup, answers: Vec<Answer>) -> HumanRun {
    let person = Arc::new(ScriptedPerson::new(answers));
    block_on_virtual(setup.run(person, |team| team))
        .expect("a runtime")
        .expect("the team runs")
}

/// Each agent's leaf states and dialogue lines, in order, as `agent: object state` lines.
fn story(run: &HumanRun) -> Vec<String> {
    let mut out = Vec::new();
    for e in &run.report.trace.events {
        match &e.kind {
            EventKind::State { node, state } if node.starts_with('(') => {
                let object = node
                    .trim_matches(|c| c == '(' || c == ')')
                    .split(' ')
                    .nth(1)
                    .unwrap_or("");
                out.push(format!("{}: {object} {state}", e.agent));
            }
            EventKind::Hear { text } => {
                out.push(format!("{}: hear {text}", e.agent).trim_end().to_string());
            }
            EventKind::Note { event, fields } if event == "collision" => {
                let text = fields.get("text").and_then(|t| t.as_str()).unwrap_or("");
                out.push(
                    format!("{}: {event} {text}", e.agent)
                        .trim_end()
                        .to_string(),
                );
            }
            _ => {}
        }
    }
    out
}

/// One agent's lines of the story, in order.
fn of(story: &[String], agent: &str) -> Vec<String> {
    story
        .iter()
        .filter(|l| l.starts_with(&format!("{agent}:")))
        .map(|l| l[agent.len() + 2..].to_string())
        .collect()
}

#[test]
fn figure_6_5_collision_on_the_cup_robot_goes_on_on_the_apple_the_person_finishes() {
    let setup = tea_setup();
    let run = run(&setup, vec![Answer::Yes, Answer::No]);
    assert!(run.report.completed);
    let verdict = verify::check(&setup.tree, &run.report.trace);
    assert!(verdict.is_ok(), "{verdict}");
    let story = story(&run);
    // Figure 6.5a, the Baxter: the cup and teapot active; it works on the cup, collides, is
    // told to go on and finishes it; the apple and burger turn active, it works on the apple,
    // collides, is told to stop (apple back to active), works on the burger.
    assert_eq!(
        of(&story, "baxter-2"),
        [
            "cup active",
            "teapot active",
            "cup working",
            "collision",
            "hear yes",
            "teapot done",
            "cup done",
            "apple active",
            "burger active",
            "apple working",
            "collision",
            "hear no",
            "apple active",
            "burger working",
            "apple done",
            "burger done",
        ]
    );
    // Figure 6.5b, the person: goes for the cup (left to the robot), places the teapot, then
    // the apple once the robot stopped.
    assert_eq!(
        of(&story, "human-1"),
        [
            "cup active",
            "teapot active",
            "teapot working",
            "teapot done",
            "cup done",
            "apple active",
            "burger active",
            "apple working",
            "apple done",
            "burger done",
        ]
    );
    assert_eq!(count_dialogues(&run.report.trace.events), (2, 2));
    assert!(run.min_separation() >= setup.ssm.stop);
}

#[test]
fn answering_no_to_the_cup_leaves_it_to_the_person() {
    let setup = tea_setup();
    let run = run(&setup, vec![Answer::No]);
    assert!(run.report.completed);
    let verdict = verify::check(&setup.tree, &run.report.trace);
    assert!(verdict.is_ok(), "{verdict}");
    let story = story(&run);
    let person = of(&story, "human-1");
    assert!(person.contains(&"cup working".to_string()), "{person:?}");
    let robot = of(&story, "baxter-2");
    let no = robot.iter().position(|l| l == "hear no");
    assert_eq!(
        no.and_then(|n| robot.get(n + 1)).map(String::as_str),
        Some("cup active"),
        "{robot:?}"
    );
}

/// The shape of a random tree (no WHILE: people do not hold), objects named afterwards.
#[derive(Clone, Debug)]
enum Shape {
    Leaf,
    Goal(u8, Vec<Shape>),
}

fn shape() -> impl Strategy<Value = Shape> {
    Just(Shape::Leaf).prop_recursive(3, 8, 3, |inner| {
        (0u8..3, prop::collection::vec(inner, 2..=3)).prop_map(|(k, c)| Shape::Goal(k, c))
    })
}

fn build(s: &Shape, next: &mut usize) -> Node {
    match s {
        Shape::Leaf => {
            *next += 1;
            Node::Leaf(Leaf::new("PLACE", format!("o{}", *next - 1)))
        }
        Shape::Goal(k, children) => {
            let kind = [GoalKind::Then, GoalKind::And, GoalKind::Or][*k as usize].clone();
            Node::goal(kind, children.iter().map(|c| build(c, next)).collect())
        }
    }
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(200)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn people_and_robots_keep_every_constraint(
        shape in shape(),
        people in 1usize..=2,
        robots in 0usize..=3,
        positions in prop::collection::vec(any::<u8>(), 5),
        order in prop::collection::vec(0usize..8, 0..5),
        answers in prop::collection::vec(any::<bool>(), 0..6),
        seed in 0u64..1_000_000,
    ) {
        let tree = Tree::new(build(&shape, &mut 0));
        let objects = tree.objects();
        // People and robots in a shuffled order around the table.
        let mut kinds: Vec<bool> = (0..people).map(|_| true).chain((0..robots).map(|_| false)).collect();
        for (i, p) in positions.iter().enumerate().take(kinds.len()) {
            let j = *p as usize % kinds.len();
            kinds.swap(i, j);
        }
        let team: Vec<MemberSpec> = kinds
            .iter()
            .enumerate()
            .map(|(i, person)| {
                if *person {
                    MemberSpec::Person(format!("human-{}", i + 1))
                } else {
                    MemberSpec::Robot(RobotSpec { name: Some(format!("robot{}", i + 1)), profile: None, base: None })
                }
            })
            .collect();
        let first = team.iter().find_map(|m| match m { MemberSpec::Person(n) => Some(n.clone()), _ => None });
        let order: Vec<String> = order.iter().filter_map(|&i| objects.get(i).cloned()).collect();
        let setup = HumanSetup::generated(tree.clone(), &team, seed, Metric::Grasp)
            .map_err(|e| TestCaseError::fail(format!("setup: {e}")))?
            .with_orders(BTreeMap::from([(first.unwrap_or_default(), order)]))
            .map_err(TestCaseError::fail)?;
        let answers: Vec<Answer> = answers.iter().map(|&y| if y { Answer::Yes } else { Answer::No }).collect();
        let run = run(&setup, answers);
        let trace = &run.report.trace;
        prop_assert!(run.report.completed, "{tree} with {team:?}: not completed ({:?})\n{}", run.report.stall, trace.to_json_lines());
        let verdict = verify::check_with(&tree, trace, &verify::Options {
            require_completion: true,
            team: setup.names(),
        });
        prop_assert!(verdict.is_ok(), "{tree} with {team:?}:\n{verdict}");
        let (collisions, asked) = count_dialogues(&trace.events);
        prop_assert_eq!(collisions, asked, "every collision gets one dialogue");
        prop_assert!(run.min_separation() >= setup.ssm.stop, "separation {}", run.min_separation());
        // People count as agents: whatever a person carried out, they were working on.
        for e in &trace.events {
            if let EventKind::State { state: NodeState::Working, .. } = e.kind {
                prop_assert!(setup.names().contains(&e.agent));
            }
        }
    }
}

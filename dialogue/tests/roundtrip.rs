//! Random task trees, said in varied English (orders, fillers, pronouns, several sentences,
//! fronted clauses, alternative places), parse back to the same tree.
//!
//! The trees are those English can say without brackets: a THEN of groups, each group one
//! step, an AND or OR list of objects for one verb, an OR of places for one object, or a
//! WHILE of such a group and a HOLD. The rendering picks, at random, how to join the groups
//! (`then`, `, and finally`, `after that`, `followed by`, separate sentences with leading
//! `Then` / `Next,` / `Finally,`, or `before` / `after` in either order, fronted or not), and
//! says a step's object as `it` when it is the object of the step before.

use grove_dialogue::parse;
use grove_framework::task::{GoalKind, Leaf, Node, Placement, Tree};
use proptest::prelude::*;

/// A small deterministic random source, seeded by proptest.
struct Dice(u64);

impl Dice {
    fn roll(&mut self, n: usize) -> usize {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 33) as usize % n
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.roll(items.len())]
    }
    fn chance(&mut self, percent: usize) -> bool {
        self.roll(100) < percent
    }
}

/// Verbs as said, their `-ing` forms and their tree form; whether they take a place.
const VERBS: &[(&str, &str, &str, bool)] = &[
    ("place", "placing", "PLACE", true),
    ("put", "putting", "PUT", true),
    ("set", "setting", "SET", true),
    ("stack", "stacking", "STACK", true),
    ("pick up", "picking up", "PICK+UP", false),
    ("wipe", "wiping", "WIPE", false),
    ("lift", "lifting", "LIFT", false),
];
const NOUNS: &[&str] = &[
    "cup", "mug", "plate", "fork", "spoon", "bowl", "napkin", "bread", "apple", "bar", "leg",
    "kettle", "jar", "lid", "saucer", "knife",
];
const ADJECTIVES: &[&str] = &["red", "blue", "green", "small", "big", "yellow"];
const TARGETS: &[&str] = &["table", "shelf", "tray", "box", "sink", "counter", "rack"];
/// Relations as said and in the tree.
const RELATIONS: &[(&str, &str)] = &[
    ("on", "on"),
    ("in", "in"),
    ("next to", "next+to"),
    ("under", "under"),
    ("onto", "onto"),
    ("in front of", "in+front+of"),
    ("on top of", "on+top+of"),
];

/// One object said with its determiner (and maybe an adjective), and its tree name.
fn object(d: &mut Dice) -> (String, String) {
    let noun = *d.pick(NOUNS);
    if d.chance(40) {
        let adj = *d.pick(ADJECTIVES);
        (format!("the {adj} {noun}"), format!("{adj}_{noun}"))
    } else {
        (format!("the {noun}"), noun.to_string())
    }
}

fn place(d: &mut Dice) -> (String, Placement) {
    let target = *d.pick(TARGETS);
    let (said, rel) = *d.pick(RELATIONS);
    (
        format!("{said} the {target}"),
        Placement {
            target: target.to_string(),
            relation: rel.to_string(),
        },
    )
}

fn leaf(verb: &str, object: &str, place: Option<&Placement>) -> Node {
    Node::Leaf(Leaf {
        verb: Some(verb.to_string()),
        object: object.to_string(),
        target: place.cloned(),
    })
}

/// A group: its tree, its English (verb first), its English in the `-ing` form, and its
/// object if it is one step (for a later `it`).
struct Group {
    tree: Node,
    said: String,
    ing: String,
    single: Option<(String, String)>,
    has_while: bool,
}

/// Objects said as a list: `a`, `a and b`, `a, b and c` (or with `or`, maybe `either`).
fn list(said: &[String], joint: &str, d: &mut Dice) -> String {
    match said.len() {
        1 => said[0].clone(),
        n => {
            let mut s = String::new();
            if joint == "or" && d.chance(30) {
                s.push_str("either ");
            }
            s.push_str(&said[..n - 1].join(", "));
            s.push_str(&format!(" {joint} {}", said[n - 1]));
            s
        }
    }
}

/// A group, maybe reusing `previous` (the object of the step before) as `it`.
fn group(d: &mut Dice, previous: Option<&(String, String)>) -> Group {
    let (verb, ing, verb_tree, takes_place) = *d.pick(VERBS);
    let kind = d.roll(10);
    // One step on the object of the step before: `… and put it on the tray`.
    if let (Some((_, name)), true) = (previous, kind < 3) {
        let (place_said, placement) = place(d);
        let with_place = takes_place && d.chance(70);
        let tail = if with_place {
            format!(" {place_said}")
        } else {
            String::new()
        };
        let tree = leaf(verb_tree, name, with_place.then_some(&placement));
        // `pick it up`, the particle after the pronoun.
        let (said, ing) = match verb.split_once(' ') {
            Some((v, particle)) => (
                format!("{v} it {particle}{tail}"),
                format!(
                    "{} it {particle}{tail}",
                    ing.split(' ').next().unwrap_or(ing)
                ),
            ),
            None => (format!("{verb} it{tail}"), format!("{ing} it{tail}")),
        };
        return Group {
            tree,
            said,
            ing,
            single: None,
            has_while: false,
        };
    }
    let (place_said, placement) = place(d);
    let with_place = takes_place && d.chance(60);
    let tail = if with_place {
        format!(" {place_said}")
    } else {
        String::new()
    };
    let g = match kind {
        // AND or OR list of objects with one verb and a shared place.
        3..=5 => {
            let n = 2 + d.roll(2);
            let mut said = Vec::new();
            let mut names: Vec<String> = Vec::new();
            while names.len() < n {
                let (s, name) = object(d);
                if !names.contains(&name) {
                    said.push(s);
                    names.push(name);
                }
            }
            let joint = if kind == 5 { "or" } else { "and" };
            let words = list(&said, joint, d);
            let children = names
                .iter()
                .map(|o| leaf(verb_tree, o, with_place.then_some(&placement)))
                .collect();
            let kind = if joint == "or" {
                GoalKind::Or
            } else {
                GoalKind::And
            };
            Group {
                tree: Node::goal(kind, children),
                said: format!("{verb} {words}{tail}"),
                ing: format!("{ing} {words}{tail}"),
                single: None,
                has_while: false,
            }
        }
        // An OR of two places for one object.
        6 if takes_place => {
            let (obj_said, name) = object(d);
            let (second_said, second) = loop {
                let p = place(d);
                if p.1 != placement {
                    break p;
                }
            };
            let places = if second.relation == placement.relation && d.chance(60) {
                let either = if d.chance(40) { "either " } else { "" };
                let (rel_said, _) = RELATIONS
                    .iter()
                    .find(|(_, r)| *r == placement.relation)
                    .copied()
                    .unwrap_or(("on", "on"));
                format!(
                    "{rel_said} {either}the {} or the {}",
                    placement.target, second.target
                )
            } else {
                format!("{place_said} or {second_said}")
            };
            Group {
                tree: Node::goal(
                    GoalKind::Or,
                    vec![
                        leaf(verb_tree, &name, Some(&placement)),
                        leaf(verb_tree, &name, Some(&second)),
                    ],
                ),
                said: format!("{verb} {obj_said} {places}"),
                ing: format!("{ing} {obj_said} {places}"),
                single: None,
                has_while: false,
            }
        }
        // WHILE holding something.
        7 => {
            let (obj_said, name) = object(d);
            let (held_said, held) = loop {
                let o = object(d);
                if o.1 != name {
                    break o;
                }
            };
            let hold = if d.chance(50) {
                format!("while holding {held_said}")
            } else {
                format!("while you hold {held_said}")
            };
            let action = leaf(verb_tree, &name, with_place.then_some(&placement));
            Group {
                tree: Node::goal(GoalKind::While, vec![action, leaf("HOLD", &held, None)]),
                said: format!("{verb} {obj_said}{tail} {hold}"),
                ing: String::new(),
                single: None,
                has_while: true,
            }
        }
        // One step.
        _ => {
            let (obj_said, name) = object(d);
            Group {
                tree: leaf(verb_tree, &name, with_place.then_some(&placement)),
                said: format!("{verb} {obj_said}{tail}"),
                ing: format!("{ing} {obj_said}{tail}"),
                single: Some((obj_said, name)),
                has_while: false,
            }
        }
    };
    g
}

/// `said` with its first letter upper case.
fn capital(said: &str) -> String {
    let mut c = said.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

/// A random tree and a way to say it.
fn instruction(seed: u64) -> (Tree, String) {
    let mut d = Dice(seed | 1);
    let k = 1 + d.roll(4);
    let mut groups: Vec<Group> = Vec::new();
    for _ in 0..k {
        let previous = groups.last().and_then(|g| g.single.clone());
        groups.push(group(&mut d, previous.as_ref()));
    }
    let tree = if groups.len() == 1 {
        groups[0].tree.clone()
    } else {
        Node::goal(
            GoalKind::Then,
            groups.iter().map(|g| g.tree.clone()).collect(),
        )
    };
    let style = d.roll(4);
    let uses_it = groups.iter().any(|g| g.said.contains(" it"));
    let text = if k == 2 && style == 0 && !uses_it && !groups[0].has_while {
        // Order words: the second group said first, or `before`.
        let (a, b) = (&groups[0], &groups[1]);
        match d.roll(4) {
            0 => format!("{} after you {}", b.said, a.said),
            1 if !b.has_while => format!("After {}, {}", a.ing, b.said),
            2 if !b.has_while => format!("{} before {}", a.said, b.ing),
            _ => format!("Before you {}, {}", b.said, a.said),
        }
    } else if style == 1 && k > 1 {
        // Sentences.
        let mut text = String::new();
        for (n, g) in groups.iter().enumerate() {
            let lead = if n == 0 {
                *d.pick(&["", "First, ", "Please "])
            } else {
                *d.pick(&["", "Then ", "Next, ", "After that, ", "Finally, ", "Now "])
            };
            let body = if g.has_while && d.chance(50) {
                // Fronted: `While holding X, place Y`.
                let (action, hold) = g.said.split_once(" while ").unwrap_or((&g.said, ""));
                format!("while {hold}, {action}")
            } else {
                g.said.clone()
            };
            let stop = *d.pick(&[".", "!", "."]);
            text.push_str(&format!("{}{stop} ", capital(&format!("{lead}{body}"))));
        }
        text
    } else {
        // One sentence, joined with order words.
        let mut text = String::new();
        if d.chance(20) {
            let filler: &&str = d.pick(&["please ", "could you ", "first "]);
            text.push_str(filler);
        }
        for (n, g) in groups.iter().enumerate() {
            if n > 0 {
                let last = n + 1 == groups.len();
                let joints: &[&str] =
                    if g.said.starts_with(|c: char| c.is_alphabetic()) && g.said.contains(" it") {
                        &[" and ", " then ", ", then ", " and then "]
                    } else if last {
                        &[
                            " then ",
                            ", and finally ",
                            ", then ",
                            " and then ",
                            " followed by ",
                        ]
                    } else {
                        &[
                            " then ",
                            ", then ",
                            " and then ",
                            ", after that, ",
                            ", next ",
                        ]
                    };
                let joint: &&str = d.pick(joints);
                text.push_str(joint);
            }
            text.push_str(&g.said);
        }
        if d.chance(15) {
            text.push_str(", please");
        }
        text
    };
    (Tree::new(tree), text)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn varied_english_parses_back_to_its_tree(seed in any::<u64>()) {
        let (tree, text) = instruction(seed);
        match parse(&text) {
            Ok(parsed) => prop_assert_eq!(parsed.to_string(), tree.to_string(), "{:?}", text),
            Err(e) => return Err(TestCaseError::fail(format!("{text:?} was refused: {e}"))),
        }
    }
}

#[test]
fn the_renderings_vary() {
    // Every style of the generator comes up in a few hundred seeds.
    let texts: Vec<String> = (1..400u64).map(|s| instruction(s * 7919).1).collect();
    for needle in [
        " it",
        ". ",
        " after you ",
        " before ",
        "While ",
        " or ",
        " and finally ",
    ] {
        assert!(
            texts
                .iter()
                .any(|t| t.contains(needle) || t.contains(&needle.to_lowercase())),
            "no rendering has {needle:?}"
        );
    }
}

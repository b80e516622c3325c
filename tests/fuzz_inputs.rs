//! Fuzz-style properties over every reader grove has: random and mutated notation, YAML and
//! JSON task files, scenario and demonstration files, sentences and peer-message bytes. Each
//! must answer (a value or an error), never panic; errors are one line with at most about 60
//! characters of input quoted. Inputs stay small so the suite takes seconds.

use grove_agents::{check_task, Scenario};
use grove_framework::learn::Demonstrations;
use grove_framework::runtime::codec;
use grove_framework::task::{self, TaskFile};
use proptest::prelude::*;

const TREES: &[&str] = &[
    "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))",
    "(WHILE (HOLD yellow_bar) (PLACE pink_bar green_leg on))",
    "(OR (PUT book shelf in+front+of) (PICK+UP pen))",
    "(THEN 0 (AND 1 2) (OR 3 4))",
];

const FILES: &[&str] = &[
    "name: tea\ntree: (THEN (PLACE cup) (PLACE tea))\n",
    "{\"tree\": {\"kind\": \"AND\", \"children\": [{\"verb\": \"PLACE\", \"object\": \"a\"}, {\"object\": \"b\"}]}}",
    "tree:\n  kind: THEN\n  children:\n    - {verb: PLACE, object: cup}\n    - {verb: PLACE, object: tea}\n",
    "{good: [[0,1],[1,0]], bad: [[1]], objects: {0: cup}}",
    "good: [[0, 1, 2], [1, 0, 2]]\nbad: [[2, 0]]\n",
    "{\"good\": [[0,1]], \"objects\": {\"0\": \"cup\"}}",
    "task: (PLACE cup)\nrobots:\n  - {profile: pr2, base: [0.0, -0.6, 90]}\nobjects:\n  - {name: cup, shape: {ball: {radius: 0.03}}, at: [0.1, 0.0]}\nweights: {distance: 1.0, grasp: 0.5}\nseed: 7\n",
];

/// Text from `base` with up to eight random edits: a character inserted, deleted or replaced
/// by one that matters to the readers (brackets, quotes, colons, dashes, newlines).
fn mutated(bases: &'static [&'static str]) -> impl Strategy<Value = String> {
    let edit = (
        any::<prop::sample::Index>(),
        0..3u8,
        prop::sample::select(vec![
            '(', ')', '{', '}', '[', ']', '"', '\'', ':', ',', '-', ' ', '\n', '\t', '#', '&', '*',
            '!', '|', '>', 'a', '0', '.', 'é', '\\', '%', '@', '`',
        ]),
    );
    (
        prop::sample::select(bases),
        prop::collection::vec(edit, 0..8),
    )
        .prop_map(|(base, edits)| {
            let mut chars: Vec<char> = base.chars().collect();
            for (at, kind, c) in edits {
                let i = at.index(chars.len() + 1);
                match kind {
                    0 => chars.insert(i, c),
                    1 if i < chars.len() => {
                        chars.remove(i);
                    }
                    _ if i < chars.len() => chars[i] = c,
                    _ => chars.push(c),
                }
            }
            chars.into_iter().collect()
        })
}

fn one_line(message: &str) {
    assert!(!message.contains('\n'), "more than one line: {message}");
}

fn readers_answer(text: &str) {
    match task::parse(text) {
        Ok(tree) => {
            let _ = task::check(&tree);
            let _ = check_task(&tree);
        }
        Err(e) => one_line(&e.to_string()),
    }
    match TaskFile::from_text(text, "t.yaml") {
        Ok((_, tree)) => {
            let _ = task::check(&tree);
        }
        Err(e) => one_line(&e.to_string()),
    }
    if let Err(e) = Demonstrations::from_text(text, "d.yaml") {
        one_line(&e.to_string());
    }
    match Scenario::from_text(text, "s.yaml") {
        Ok(s) => {
            if let Ok(tree) = s.tree("s.yaml") {
                let _ = check_task(&tree);
            }
        }
        Err(e) => one_line(&e.to_string()),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(text in "[()A-Z a-z0-9+_\n{}\\[\\]:,\"'-]{0,120}") {
        readers_answer(&text);
    }

    #[test]
    fn mutated_trees_never_panic(text in mutated(TREES)) {
        readers_answer(&text);
        let _ = grove_dialogue::parse(&text);
    }

    #[test]
    fn mutated_files_never_panic(text in mutated(FILES)) {
        readers_answer(&text);
    }

    #[test]
    fn sentences_never_panic(text in "[a-z ,.'!?]{0,80}", words in prop::collection::vec(
        prop::sample::select(vec!["put", "the", "cup", "on", "tea", "then", "and", "while",
            "hold", "next", "to", "me", "you", "first", "after", "or", "pick", "up", "it"]), 0..16)) {
        let _ = grove_dialogue::parse(&text);
        let _ = grove_dialogue::parse(&words.join(" "));
    }

    #[test]
    fn peer_message_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..256)) {
        let _ = codec::decode(&bytes);
    }

    #[test]
    fn nesting_is_read_up_to_the_limit_and_refused_past_it(depth in 1usize..1200, kind in 0..2usize) {
        let open = ["(THEN (PLACE a) ", "(AND "][kind];
        let text = format!("{}(PLACE z){}", open.repeat(depth), ")".repeat(depth));
        // `depth` goal nodes and the innermost leaf.
        let levels = depth + 1;
        match task::parse(&text) {
            Ok(tree) => {
                prop_assert!(levels <= task::limits::MAX_DEPTH, "{} levels read", levels);
                prop_assert!(kind == 1 || task::check(&tree).is_ok());
            }
            Err(e) => {
                if kind == 0 {
                    prop_assert!(levels > task::limits::MAX_DEPTH, "{}", e);
                    prop_assert!(e.problem.contains("levels, the limit"), "{}", e);
                }
            }
        }
        let json = format!("{}{}", "[".repeat(depth), "]".repeat(depth));
        if depth > task::limits::MAX_FILE_DEPTH {
            let e = TaskFile::from_text(&json, "t.json").map(|_| ()).unwrap_err().to_string();
            prop_assert!(e.contains("levels of maps and lists, the limit"), "{}", e);
        }
    }
}

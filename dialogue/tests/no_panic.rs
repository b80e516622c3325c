//! Random word sequences never make the parser panic, every tree it gives reads back through
//! the notation unchanged, and every refusal is one line with a place inside the sentence.

use grove_dialogue::{parse_instruction, InstructionError};
use grove_framework::task;
use proptest::prelude::*;
use std::collections::BTreeMap;

/// The grammar's own words, some open-class words, punctuation and odd characters.
const VOCABULARY: &[&str] = &[
    "place", "put", "pick", "up", "down", "hold", "holding", "placing", "give", "stack", "the",
    "a", "an", "this", "my", "either", "both", "all", "some", "it", "you", "me", "red", "big",
    "biggest", "smaller", "most", "very", "cup", "bar", "leg", "table", "box", "and", "or", "then",
    "while", ",", ".", "!", "?", ";", "please", "can", "on", "in", "front", "of", "next", "to",
    "out", "onto", "into", "under", "top", "as", "far", "back", "away", "from", "sandwich", "tea",
    "time", "tea-time", "x_y", "'", "-", "_", "@", "\"", "(", ")", "ÄÖ", "straße", "ǆ", "İ", "3",
    "+",
];

fn known() -> BTreeMap<String, task::Tree> {
    let mut known = BTreeMap::new();
    for (name, tree) in [
        (
            "sandwich",
            "(THEN (PLACE bread) (OR (PLACE meat) (PLACE lettuce)))",
        ),
        ("tea", "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))"),
        ("tea_time", "(AND (PLACE x) (PLACE y))"),
    ] {
        if let Ok(tree) = task::parse(tree) {
            known.insert(name.to_string(), tree);
        }
    }
    known
}

fn sentence() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(VOCABULARY), 0..14).prop_flat_map(|words| {
        let n = words.len();
        (Just(words), prop::collection::vec(prop::bool::ANY, n)).prop_map(|(words, glue)| {
            let mut s = String::new();
            for (w, g) in words.iter().zip(glue) {
                if !s.is_empty() && !g {
                    s.push(' ');
                }
                s.push_str(w);
            }
            s
        })
    })
}

fn check(text: &str, known: &BTreeMap<String, task::Tree>) -> Result<(), TestCaseError> {
    match parse_instruction(text, known) {
        Ok(instruction) => {
            let printed = instruction.tree.to_string();
            let back = task::parse(&printed);
            prop_assert_eq!(
                back.as_ref(),
                Ok(&instruction.tree),
                "{} -> {}",
                text,
                printed
            );
        }
        Err(e) => {
            let line = e.to_string();
            prop_assert!(!line.contains('\n'), "{}", line);
            if let InstructionError::At { at, .. } = &e {
                prop_assert!(at.column >= 1 && at.column <= text.chars().count().max(1));
                prop_assert!(at.word >= 1);
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn random_word_sequences(text in sentence()) {
        check(&text, &known())?;
        check(&text, &BTreeMap::new())?;
    }

    #[test]
    fn sentences_of_the_shape_verb_object(
        verb in prop::sample::select(&["place", "pick up", "hold", "put"][..]),
        rest in sentence(),
    ) {
        check(&format!("{verb} the {rest}"), &known())?;
    }

    #[test]
    fn any_text(text in "\\PC{0,40}") {
        check(&text, &known())?;
    }
}

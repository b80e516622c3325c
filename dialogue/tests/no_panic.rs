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

/// One object with its words: determiner, adjectives, noun, and maybe a place.
fn object() -> impl Strategy<Value = String> {
    (
        prop::sample::select(&["the ", "a ", "", "my "][..]),
        prop::collection::vec(
            prop::sample::select(&["red", "big", "biggest", "smaller", "pretty", "very tall"][..]),
            0..3,
        ),
        prop::sample::select(&["cup", "bar", "leg", "table", "box", "tea-pot"][..]),
        prop::option::of((
            prop::sample::select(
                &[
                    "on",
                    "in front of",
                    "next to",
                    "onto",
                    "out of",
                    "under",
                    "to the left of",
                ][..],
            ),
            prop::sample::select(&["the shelf", "you", "me", "the small green base"][..]),
        )),
    )
        .prop_map(|(det, adjs, noun, place)| {
            let mut s = format!(
                "{det}{}{noun}",
                adjs.iter().map(|a| format!("{a} ")).collect::<String>()
            );
            if let Some((prep, target)) = place {
                s.push_str(&format!(" {prep} {target}"));
            }
            s
        })
}

/// A step: a verb and its objects joined by `and` / `or`.
fn step() -> impl Strategy<Value = String> {
    (
        prop::sample::select(
            &[
                "place", "put", "stack", "hold", "pick up", "give me", "attach",
            ][..],
        ),
        object(),
        prop::collection::vec(
            (prop::sample::select(&[" and ", " or ", ", "][..]), object()),
            0..3,
        ),
        prop::sample::select(&[" and ", " or "][..]),
    )
        .prop_map(|(verb, first, rest, last_conj)| {
            let mut s = format!("{verb} {first}");
            let n = rest.len();
            for (k, (conj, obj)) in rest.into_iter().enumerate() {
                // A list comma needs an `and`/`or` after it: the last joint is never a comma.
                let conj = if k + 1 == n && conj == ", " {
                    last_conj
                } else {
                    conj
                };
                s.push_str(conj);
                s.push_str(&obj);
            }
            s
        })
}

/// A whole grammatical instruction: steps joined by `and`/`or`/`then`, some with a
/// `while holding` clause at the end of their part.
fn grammatical() -> impl Strategy<Value = String> {
    prop::collection::vec(
        (
            prop::collection::vec((prop::sample::select(&[" and ", " or "][..]), step()), 0..2),
            step(),
            prop::option::of(prop::sample::select(&["the leg", "the big red bar"][..])),
        ),
        1..4,
    )
    .prop_map(|segments| {
        let mut out = Vec::new();
        for (more, first, hold) in segments {
            let mut s = first;
            for (conj, st) in more {
                s.push_str(conj);
                s.push_str(&st);
            }
            if let Some(h) = hold {
                s.push_str(&format!(" while holding {h}"));
            }
            out.push(s);
        }
        out.join(" then ")
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn grammatical_instructions_parse_and_read_back(text in grammatical()) {
        let parsed = parse_instruction(&text, &BTreeMap::new());
        prop_assert!(parsed.is_ok(), "{} refused: {}", text, parsed.err().map(|e| e.to_string()).unwrap_or_default());
        check(&text, &known())?;
    }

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

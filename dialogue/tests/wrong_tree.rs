//! "Never a wrong tree" (issue 17): sentences with misplaced or unknown words are refused
//! with one line naming the word and its place, and no sentence, however random, becomes a
//! tree whose verb is not a verb.

use grove_dialogue::{parse, parse_instruction, verbs, NoTasks};
use grove_framework::task::{Node, Tree};
use proptest::prelude::*;

/// Misplaced order words, adverbs and fillers; nouns and adjectives where the verb goes;
/// unknown verbs; pronouns with nothing to refer to; broken lists and clauses.
const REFUSED: &[&str] = &[
    "quickly the cup",
    "quickly place the cup",
    "place the cup quickly",
    "place the cup carefully on the table",
    "place the cup before",
    "place the cup after",
    "place the cup then",
    "place the cup finally",
    "place finally the cup",
    "place the cup first the sugar",
    "then place the cup",
    "and place the cup",
    "or else place the cup",
    "followed by the cup",
    "before the cup",
    "after the sugar",
    "while the cup",
    "red cup on the table",
    "the cup on the table",
    "cup on the table",
    "sugar the tea",
    "table the cup",
    "the red cup then the sugar",
    "frobnicate the widget",
    "blorp the cup",
    "zorp the red cup onto the tray",
    "snarfle the plate then place the cup",
    "place the cup then blorp the plate",
    "place it",
    "put them on the table",
    "take that one",
    "it on the table",
    "place the cup please on the table",
    "put the cup there",
    "put the cup here",
    "place the cup again",
    "place the cup on the table or",
    "place the cup and",
    "place the cup, the sugar",
    "place the cup and or the tea",
    "very the cup",
    "the",
    "a cup",
    "my cup on the table",
    "your turn",
    "now the cup",
    "finally the lid",
    "first the cup then the sugar",
    "next the cup",
    "please the cup",
    "place the cup now",
    "place the cup later",
    "place the cup soon",
    "hold the bar while",
    "while holding the bar",
    "while holding the bar place the cup",
    "after placing the sugar",
    "before placing the lid",
    "place the cup after you",
    "place the cup before you",
    "put the cup in the sink or",
    "put the cup in or the sink",
    "place all the cups",
    "place some cups",
    "place every cup",
    "place the cup in the box on the table",
    "place the cup on",
    "place the green leg in front of",
    "place the",
    "place",
    "give",
    "pick up",
    "pick up it",
    "put it down",
    "place the cup. it on the table",
    "place the cup. then",
    "place the cup. and the sugar",
    "while holding the bar, the cup",
    "place the cup while holding",
    "place the cup while the bar",
    "place the red one",
    "place the cup, then",
    "slowly",
    "gently put the cup down",
    "place the cup gently",
    "place the cup together",
    "place the cup too",
    "place the cup also",
    "put the cup away quickly",
    "move the cup to there",
    "stack the cups everywhere",
    "place the cup instead",
    "place the cup meanwhile",
    "place the cup on the table then quickly the sugar",
    "place the cup then the sugar quickly",
    "the sugar before the cup",
    "cup before sugar",
    "put the cup in the sink or the dishwasher quickly",
    "either the cup or the mug",
    "both the cup and the mug",
    "place either",
    "place both",
    "it",
    "them",
    "that one",
    "this one",
    "place the cup and it",
    "place that one",
    "lift them",
    "place the cup. now",
    "place the cup or else",
    "place the cup followed by",
    "thanks",
    "please please",
    "okay",
    "could you",
    "place the c@p",
    "place the cup (now)",
];

/// Every verb of `tree`'s leaves, lower case, without its particles.
fn verbs_of(node: &Node, out: &mut Vec<String>) {
    match node {
        Node::Goal(goal) => goal.children.iter().for_each(|c| verbs_of(c, out)),
        Node::Leaf(leaf) => {
            if let Some(verb) = &leaf.verb {
                let head = verb.split('+').next().unwrap_or_default();
                out.push(head.to_lowercase());
            }
        }
    }
}

/// Whether every verb of `tree` is a verb of the lexicon.
fn only_lexicon_verbs(tree: &Tree) -> Result<(), String> {
    let mut found = Vec::new();
    verbs_of(&tree.root, &mut found);
    match found.iter().find(|v| !verbs::is_lexicon_verb(v)) {
        Some(bad) => Err(format!("`{bad}` is no verb, in {tree}")),
        None => Ok(()),
    }
}

#[test]
fn at_least_a_hundred_misplaced_or_unknown_words_are_refused() {
    assert!(REFUSED.len() >= 100, "{}", REFUSED.len());
    for sentence in REFUSED {
        match parse(sentence) {
            Ok(tree) => panic!("{sentence:?} became {tree}"),
            Err(e) => {
                let line = e.to_string();
                assert!(!line.contains('\n'), "one line: {line}");
                if let Some(place) = e.place() {
                    let column = place.column;
                    let said: String = sentence.chars().skip(column - 1).collect();
                    assert!(
                        said.to_lowercase().starts_with(&place.text.to_lowercase()),
                        "{sentence:?}: {line} names a word at its place"
                    );
                }
            }
        }
    }
}

/// Words people say to robots, of every class: verbs, nouns that are verbs too (`cup`,
/// `box`), nouns that are not, adjectives, adverbs, order words, fillers, pronouns.
const WORDS: &[&str] = &[
    "place",
    "put",
    "pick",
    "up",
    "down",
    "take",
    "hold",
    "holding",
    "placing",
    "give",
    "stack",
    "move",
    "the",
    "a",
    "my",
    "either",
    "both",
    "it",
    "them",
    "that",
    "one",
    "you",
    "me",
    "red",
    "big",
    "first",
    "cup",
    "box",
    "table",
    "sugar",
    "tea",
    "tray",
    "lid",
    "water",
    "sink",
    "quickly",
    "carefully",
    "now",
    "then",
    "finally",
    "next",
    "after",
    "before",
    "while",
    "and",
    "or",
    "else",
    "followed",
    "by",
    "please",
    "could",
    "just",
    "on",
    "in",
    "to",
    "of",
    "front",
    "into",
    ",",
    ".",
    "!",
    "frobnicate",
    "blorp",
    "teh",
    "again",
    "there",
];

fn sentence() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(WORDS), 1..12).prop_map(|w| w.join(" "))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// Whatever the words, a tree that comes out has only verbs of the lexicon as verbs.
    #[test]
    fn no_tree_has_a_non_verb_as_verb(text in sentence()) {
        if let Ok(i) = parse_instruction(&text, &NoTasks) {
            if let Err(why) = only_lexicon_verbs(&i.tree) {
                return Err(TestCaseError::fail(format!("{text:?}: {why}")));
            }
        }
    }
}

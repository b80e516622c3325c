//! The grammar beyond the dissertation's examples: verbs, particles, conjunctions, places,
//! and the refusals.

use grove_dialogue::{parse, parse_instruction, InstructionError, Problem, TaughtVerbs};
use grove_framework::task;
use std::collections::BTreeMap;

fn tree(sentence: &str) -> String {
    match parse(sentence) {
        Ok(tree) => {
            let text = tree.to_string();
            assert_eq!(task::parse(&text).as_ref(), Ok(&tree), "{text} reads back");
            text
        }
        Err(e) => panic!("{sentence:?} was refused: {e}"),
    }
}

fn refusal(sentence: &str) -> InstructionError {
    match parse(sentence) {
        Ok(tree) => panic!("{sentence:?} was taken as {tree}"),
        Err(e) => {
            let line = e.to_string();
            assert!(!line.contains('\n'), "one line: {line}");
            e
        }
    }
}

#[test]
fn any_verb() {
    assert_eq!(tree("attach the leg to the top"), "(ATTACH leg top to)");
    assert_eq!(tree("carry the box"), "(CARRY box)");
    assert_eq!(tree("set the table"), "(SET table)");
    // A verb is a word of the lexicon, or one the user taught.
    let e = refusal("frobnicate the widget");
    assert_eq!(
        e.problem(),
        Some(&Problem::UnknownVerb("frobnicate".into()))
    );
    let taught = TaughtVerbs(["frobnicate".to_string()].into());
    let i = parse_instruction("frobnicate the widget then frobnicate the cup", &taught).unwrap();
    assert_eq!(
        i.tree.to_string(),
        "(THEN (FROBNICATE widget) (FROBNICATE cup))"
    );
    assert_eq!(tree("Please stack the blocks."), "(STACK blocks)");
    assert_eq!(tree("can you stack the blocks please"), "(STACK blocks)");
}

#[test]
fn particles() {
    assert_eq!(tree("pick up the cup"), "(PICK+UP cup)");
    assert_eq!(tree("put down the red cup"), "(PUT+DOWN red_cup)");
    assert_eq!(tree("pick the cup up"), "(PICK+UP cup)");
    assert_eq!(
        tree("put the cup back on the shelf"),
        "(PUT+BACK cup shelf on)"
    );
    assert_eq!(tree("take the cup out of the box"), "(TAKE cup box out+of)");
    assert_eq!(tree("carry the box up the stairs"), "(CARRY box stairs up)");
    assert_eq!(
        tree("move the cup away from the edge"),
        "(MOVE cup edge away+from)"
    );
    assert_eq!(
        tree("place the cup then pick up the plate"),
        "(THEN (PLACE cup) (PICK+UP plate))"
    );
}

#[test]
fn while_forms() {
    assert_eq!(
        tree("hold the leg while putting the bar on the leg"),
        "(WHILE (HOLD leg) (PUT bar leg on))"
    );
    assert_eq!(
        tree("attach the top while you hold the base"),
        "(WHILE (ATTACH top) (HOLD base))"
    );
    // WHILE binds looser than AND and OR, tighter than THEN.
    assert_eq!(
        tree("place the pink bar and the yellow bar on the leg while holding the leg"),
        "(WHILE (AND (PLACE pink_bar leg on) (PLACE yellow_bar leg on)) (HOLD leg))"
    );
    assert_eq!(
        tree("place the cup then place the bar while holding the leg"),
        "(THEN (PLACE cup) (WHILE (PLACE bar) (HOLD leg)))"
    );
    assert_eq!(
        tree("hold the leg while placing the bar and the top"),
        "(WHILE (HOLD leg) (AND (PLACE bar) (PLACE top)))"
    );
}

#[test]
fn conjunctions_and_lists() {
    assert_eq!(
        tree("place the cup, the sugar and the tea"),
        "(AND (PLACE cup) (PLACE sugar) (PLACE tea))"
    );
    assert_eq!(
        tree("place the cup and then the tea"),
        "(THEN (PLACE cup) (PLACE tea))"
    );
    assert_eq!(
        tree("place x then y then z"),
        "(THEN (PLACE x) (PLACE y) (PLACE z))"
    );
    // AND binds tighter than OR.
    assert_eq!(
        tree("place the bread and the meat or the cheese"),
        "(OR (AND (PLACE bread) (PLACE meat)) (PLACE cheese))"
    );
    assert_eq!(
        tree("place either the meat or the lettuce"),
        "(OR (PLACE meat) (PLACE lettuce))"
    );
    assert_eq!(
        tree("place the cup then stack cups"),
        "(THEN (PLACE cup) (STACK cups))"
    );
    // After a conjunction, an unknown word with no determiner after it is one more object.
    assert_eq!(
        tree("place the cup then apple pie"),
        "(THEN (PLACE cup) (PLACE apple_pie))"
    );
}

#[test]
fn places() {
    // A place applies back to the objects of its step that have none.
    assert_eq!(
        tree("place the cup on the tray and the plate and the fork on the table"),
        "(AND (PLACE cup tray on) (PLACE plate table on) (PLACE fork table on))"
    );
    assert_eq!(
        tree("place the cup on the table and the plate"),
        "(AND (PLACE cup table on) (PLACE plate))"
    );
    // ... but not across steps.
    assert_eq!(
        tree("hold the leg then place the bar on the leg"),
        "(THEN (HOLD leg) (PLACE bar leg on))"
    );
    assert_eq!(tree("give me the cup"), "(GIVE cup robot to)");
    assert_eq!(tree("bring the cup to me"), "(BRING cup robot to)");
    assert_eq!(
        tree("put the lid on top of the box"),
        "(PUT lid box on+top+of)"
    );
    assert_eq!(
        tree("set the cup next to the plate"),
        "(SET cup plate next+to)"
    );
    assert_eq!(
        tree("put the cup to the left of the plate"),
        "(PUT cup plate to+the+left+of)"
    );
}

#[test]
fn known_task_names() {
    let mut known = BTreeMap::new();
    known.insert("tea".to_string(), task::parse("(PLACE tea)").unwrap());
    known.insert(
        "sandwich".to_string(),
        task::parse("(PLACE bread)").unwrap(),
    );
    let i = parse_instruction("place the cup then sandwich", &known).unwrap();
    assert_eq!(i.tree.to_string(), "(THEN (PLACE cup) (PLACE bread))");
    assert_eq!(i.tasks_used, ["sandwich"]);
    // With a determiner, it is an object.
    let i = parse_instruction("place the cup then the sandwich", &known).unwrap();
    assert_eq!(i.tree.to_string(), "(THEN (PLACE cup) (PLACE sandwich))");
    assert!(i.tasks_used.is_empty());
    // Where no step is open, `the` may come before a name.
    let i = parse_instruction("the sandwich and the tea", &known).unwrap();
    assert_eq!(i.tree.to_string(), "(AND (PLACE bread) (PLACE tea))");
    assert_eq!(i.tasks_used, ["sandwich", "tea"]);
    let e = parse_instruction("sandwich and coffee", &known).unwrap_err();
    assert!(
        matches!(e.problem(), Some(Problem::UnknownTask { .. })),
        "{e}"
    );
    assert_eq!(e.place().map(|p| p.word), Some(3));
    assert!(e.to_string().contains("sandwich, tea"), "{e}");
}

#[test]
fn refusals_name_the_word() {
    assert_eq!(refusal(""), InstructionError::Empty);
    assert_eq!(refusal(" ... "), InstructionError::Empty);
    assert_eq!(refusal("please"), InstructionError::Empty);

    let e = refusal("the cup on the table");
    assert_eq!(e.problem(), Some(&Problem::NoVerb("the".into())));
    assert_eq!(e.place().map(|p| (p.word, p.column)), Some((1, 1)));

    let e = refusal("red cup");
    assert_eq!(e.problem(), Some(&Problem::NoVerb("red".into())));

    let e = refusal("place the cup and");
    assert_eq!(
        e.problem(),
        Some(&Problem::DanglingConjunction("and".into()))
    );
    assert_eq!(e.place().map(|p| (p.word, p.column)), Some((4, 15)));
    assert_eq!(
        e.to_string(),
        "word 4 `and` (column 15): `and` ends the instruction: say what comes after it"
    );

    let e = refusal("place the cup and or the tea");
    assert_eq!(e.problem(), Some(&Problem::DoubleConjunction("or".into())));

    let e = refusal("and place the cup");
    assert_eq!(
        e.problem(),
        Some(&Problem::LeadingConjunction("and".into()))
    );

    let e = refusal("place the cup on");
    assert_eq!(
        e.problem(),
        Some(&Problem::DanglingPreposition("on".into()))
    );
    assert_eq!(e.place().map(|p| p.word), Some(4));

    let e = refusal("place the green leg in front of");
    assert_eq!(
        e.problem(),
        Some(&Problem::DanglingPreposition("in front of".into()))
    );

    let e = refusal("place");
    assert_eq!(e.problem(), Some(&Problem::MissingObject("place".into())));

    let e = refusal("place the");
    assert_eq!(e.problem(), Some(&Problem::MissingNoun("the".into())));

    let e = refusal("place the cup the plate");
    assert!(
        matches!(e.problem(), Some(Problem::Unexpected { .. })),
        "{e}"
    );
    assert_eq!(e.place().map(|p| p.word), Some(4));

    let e = refusal("place all the cups");
    assert_eq!(e.problem(), Some(&Problem::Quantifier("all".into())));

    let e = refusal("place it on the table");
    assert_eq!(e.problem(), Some(&Problem::Pronoun("it".into())));

    let e = refusal("place the cup in the box on the table");
    assert!(
        matches!(e.problem(), Some(Problem::TwoPlaces { .. })),
        "{e}"
    );

    let e = refusal("place the cup, the plate");
    assert_eq!(e.problem(), Some(&Problem::UnfinishedList));

    let e = refusal("sandwich and tea");
    assert!(
        matches!(e.problem(), Some(Problem::UnknownTask { .. })),
        "{e}"
    );
    assert!(e.to_string().contains("I know no tasks yet"), "{e}");

    // Sentences are done in order; a fronted clause cannot end its sentence.
    assert_eq!(
        tree("place the cup. place the tea"),
        "(THEN (PLACE cup) (PLACE tea))"
    );
    let e = refusal("while holding the bar. place the cup");
    assert_eq!(e.problem(), Some(&Problem::EarlyStop(".".into())));

    let e = refusal("place the c#p");
    assert_eq!(e.problem(), Some(&Problem::BadCharacter));
    assert_eq!(e.place().map(|p| p.column), Some(12));

    let e = refusal("place the cup while holding");
    assert_eq!(e.problem(), Some(&Problem::MissingObject("holding".into())));

    let e = refusal("place the cup while the bar");
    assert!(
        matches!(e.problem(), Some(Problem::Unexpected { .. })),
        "{e}"
    );
}

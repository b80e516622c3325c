//! Instructions as people say them to robots (issue 17), one test per phrasing family, each
//! sentence with the tree it must give. The sentences are written from how people talk to
//! robots: the Train Robots corpus of SemEval-2014 task 6 (`pick up … and put it on …`),
//! kitchen and assembly commands, and the issue's own list of sentences that came out wrong.
//! The dissertation's sentences are in `golden.rs`, unchanged.

use grove_dialogue::{parse, parse_instruction, Problem};
use grove_framework::task;
use std::collections::BTreeMap;

/// Parses each sentence and checks its tree prints as expected and reads back unchanged.
fn check_all(cases: &[(&str, &str)]) {
    for (sentence, expected) in cases {
        let tree = match parse(sentence) {
            Ok(tree) => tree,
            Err(e) => panic!("{sentence:?} was refused: {e}"),
        };
        assert_eq!(tree.to_string(), *expected, "{sentence:?}");
        assert_eq!(
            task::parse(expected).as_ref(),
            Ok(&tree),
            "{expected} reads back"
        );
    }
}

#[test]
fn the_issues_wrong_trees_are_right_now() {
    check_all(&[
        (
            "place the cup then the sugar, and finally the tea",
            "(THEN (PLACE cup) (PLACE sugar) (PLACE tea))",
        ),
        (
            "place the cup or else the mug",
            "(OR (PLACE cup) (PLACE mug))",
        ),
        (
            "put the cup in the sink or the dishwasher",
            "(OR (PUT cup sink in) (PUT cup dishwasher in))",
        ),
    ]);
    for refused in ["quickly the cup", "place the cup before"] {
        assert!(parse(refused).is_err(), "{refused:?}");
    }
}

#[test]
fn semeval_2014_task_6_pick_up_and_put_it_on() {
    // One object, two verbs: a THEN of the two steps (see the grammar's docs for why).
    check_all(&[
        (
            "pick up the red cup and put it on the tray",
            "(THEN (PICK+UP red_cup) (PUT red_cup tray on))",
        ),
        (
            "Pick up the blue block and place it on top of the green block.",
            "(THEN (PICK+UP blue_block) (PLACE blue_block green_block on+top+of))",
        ),
        (
            "take the green pyramid and put it on the red cube",
            "(THEN (TAKE green_pyramid) (PUT green_pyramid red_cube on))",
        ),
        (
            "grab the yellow cube and drop it onto the white block",
            "(THEN (GRAB yellow_cube) (DROP yellow_cube white_block onto))",
        ),
        (
            "pick up the cup, put it on the tray",
            "(THEN (PICK+UP cup) (PUT cup tray on))",
        ),
        (
            "pick the red brick up and move it next to the blue brick",
            "(THEN (PICK+UP red_brick) (MOVE red_brick blue_brick next+to))",
        ),
        (
            "lift the grey prism and then set it down on the table",
            "(THEN (LIFT grey_prism) (SET+DOWN grey_prism table on))",
        ),
        (
            "pick up the cup and the plate and put them on the tray",
            "(THEN (AND (PICK+UP cup) (PICK+UP plate)) (AND (PUT cup tray on) (PUT plate tray on)))",
        ),
        (
            "pick up the block and put the cube on it",
            "(THEN (PICK+UP block) (PUT cube block on))",
        ),
        (
            "Pick up the green block. Put it on the red block.",
            "(THEN (PICK+UP green_block) (PUT green_block red_block on))",
        ),
        (
            "find the small box and then push that one to the wall",
            "(THEN (FIND small_box) (PUSH small_box wall to))",
        ),
        (
            "move the cup onto the plate, then lift it",
            "(THEN (MOVE cup plate onto) (LIFT cup))",
        ),
    ]);
}

#[test]
fn pronouns_need_something_to_refer_to() {
    for (sentence, word) in [
        ("place it on the table", "it"),
        ("put them on the shelf", "them"),
        ("take that one", "that one"),
        ("place the cup and it", "it"),
    ] {
        let e = parse(sentence).unwrap_err();
        assert_eq!(
            e.problem(),
            Some(&Problem::Pronoun(word.into())),
            "{sentence:?}"
        );
    }
}

#[test]
fn order_words() {
    check_all(&[
        (
            "place the sugar before the cup",
            "(THEN (PLACE sugar) (PLACE cup))",
        ),
        (
            "place the cup after the sugar",
            "(THEN (PLACE sugar) (PLACE cup))",
        ),
        (
            "place the cup after you place the sugar",
            "(THEN (PLACE sugar) (PLACE cup))",
        ),
        (
            "put the lid on the pot before placing the pot on the stove",
            "(THEN (PUT lid pot on) (PLACE pot stove on))",
        ),
        (
            "after placing the sugar, place the cup",
            "(THEN (PLACE sugar) (PLACE cup))",
        ),
        (
            "Before you place the cup, wipe the table.",
            "(THEN (WIPE table) (PLACE cup))",
        ),
        (
            "place the cup and the plate before the tea",
            "(THEN (AND (PLACE cup) (PLACE plate)) (PLACE tea))",
        ),
        (
            "place the cup then the plate after the tray",
            "(THEN (PLACE tray) (PLACE cup) (PLACE plate))",
        ),
        (
            "place the sugar first, then the cup",
            "(THEN (PLACE sugar) (PLACE cup))",
        ),
        // After a verb of motion along a path, `after` is still the place of section 4.3.2.3.
        ("chase the dog after the car", "(CHASE dog car after)"),
    ]);
}

#[test]
fn leading_order_words_and_fillers() {
    check_all(&[
        (
            "first place the cup, then the sugar",
            "(THEN (PLACE cup) (PLACE sugar))",
        ),
        ("finally place the lid", "(PLACE lid)"),
        (
            "Now stack the red block on the blue block.",
            "(STACK red_block blue_block on)",
        ),
        ("please place the cup on the table", "(PLACE cup table on)"),
        (
            "Could you please put the cup down, thanks",
            "(PUT+DOWN cup)",
        ),
        ("I want you to wipe the table", "(WIPE table)"),
        ("go ahead and open the drawer", "(OPEN drawer)"),
        ("Kindly close the door please.", "(CLOSE door)"),
        (
            "First of all, clear the table, then wipe it",
            "(THEN (CLEAR table) (WIPE table))",
        ),
        (
            "fill the kettle, next boil the water, and finally pour the tea",
            "(THEN (FILL kettle) (BOIL water) (POUR tea))",
        ),
        (
            "place the cup, and then the saucer",
            "(THEN (PLACE cup) (PLACE saucer))",
        ),
        (
            "place the cup followed by the plate",
            "(THEN (PLACE cup) (PLACE plate))",
        ),
        (
            "place the cup as well as the plate",
            "(AND (PLACE cup) (PLACE plate))",
        ),
        (
            "open the door and after that close the window",
            "(THEN (OPEN door) (CLOSE window))",
        ),
        (
            "place the cup, now the tea",
            "(THEN (PLACE cup) (PLACE tea))",
        ),
    ]);
}

#[test]
fn several_sentences_in_order() {
    check_all(&[
        (
            "Place the cup. Then place the sugar.",
            "(THEN (PLACE cup) (PLACE sugar))",
        ),
        (
            "Place the cup. Then the sugar.",
            "(THEN (PLACE cup) (PLACE sugar))",
        ),
        (
            "Open the drawer. Take out the spoon! Close the drawer.",
            "(THEN (OPEN drawer) (TAKE+OUT spoon) (CLOSE drawer))",
        ),
        (
            "Place the bread. Finally, place the meat or the lettuce.",
            "(THEN (PLACE bread) (OR (PLACE meat) (PLACE lettuce)))",
        ),
        (
            "Place the cup then the plate. After that, wipe the table.",
            "(THEN (PLACE cup) (PLACE plate) (WIPE table))",
        ),
        (
            "Put the cup in the sink. Next, rinse it.",
            "(THEN (PUT cup sink in) (RINSE cup))",
        ),
    ]);
}

#[test]
fn alternative_places_and_either_or() {
    check_all(&[
        (
            "put the cup in either the sink or the dishwasher",
            "(OR (PUT cup sink in) (PUT cup dishwasher in))",
        ),
        (
            "put the cup in the sink or on the shelf",
            "(OR (PUT cup sink in) (PUT cup shelf on))",
        ),
        (
            "place the book on the shelf or the desk or the chair",
            "(OR (PLACE book shelf on) (PLACE book desk on) (PLACE book chair on))",
        ),
        (
            "place either the cup or the mug on the tray",
            "(OR (PLACE cup tray on) (PLACE mug tray on))",
        ),
        (
            "either place the cup on the tray or put it in the sink",
            "(OR (PLACE cup tray on) (PUT cup sink in))",
        ),
        (
            "put the cup in the sink or the plate in the rack",
            "(OR (PUT cup sink in) (PUT plate rack in))",
        ),
        (
            "put the fork in the drawer or the box, then close it",
            "(THEN (OR (PUT fork drawer in) (PUT fork box in)) (CLOSE fork))",
        ),
    ]);
}

#[test]
fn fronted_while() {
    check_all(&[
        (
            "while holding the yellow bar, place the pink bar on the green leg",
            "(WHILE (PLACE pink_bar green_leg on) (HOLD yellow_bar))",
        ),
        (
            "While you hold the base, attach the top.",
            "(WHILE (ATTACH top) (HOLD base))",
        ),
        (
            "while holding the leg, place the bar and the top on it",
            "(WHILE (AND (PLACE bar leg on) (PLACE top leg on)) (HOLD leg))",
        ),
    ]);
    // The same tree as the usual order.
    assert_eq!(
        parse("while holding the yellow bar, place the pink bar on the green leg"),
        parse("place the pink bar on the green leg while holding the yellow bar")
    );
}

#[test]
fn the_same_phrasings_with_stored_tasks() {
    let mut known = BTreeMap::new();
    known.insert("tea".to_string(), task::parse("(PLACE tea)").unwrap());
    known.insert(
        "sandwich".to_string(),
        task::parse("(PLACE bread)").unwrap(),
    );
    let i = parse_instruction("First the sandwich. Then tea, please.", &known).unwrap();
    assert_eq!(i.tree.to_string(), "(THEN (PLACE bread) (PLACE tea))");
    assert_eq!(i.tasks_used, ["sandwich", "tea"]);
}

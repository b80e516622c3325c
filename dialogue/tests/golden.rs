//! Every example instruction of chapters 4 and 8 of the dissertation, with the tree grove
//! gives. Where the dissertation prints an output, it is quoted in a comment; where ours
//! differs, the comment says why.
//!
//! Two differences run through the whole file:
//! * Verbs are upper case (`PUSH`), as CONTRACTS.md's notation asks; figure 4.9 prints them
//!   lower case.
//! * Table 8.1 gives bars the relations `on_l` / `on_r` (left or right end of a leg in the EKET
//!   set-up: the first `on` of a sentence is `_l`, the second `_r`). Those slots are not in
//!   the words; they are knowledge of the scene, so the parser writes the relation said
//!   (`on`) and leaves slots to whoever places the objects. Chapter 4's own account of the
//!   same sentence (section 4.1, after algorithm 3: "'pink_bar green_leg on', 'yellow_bar
//!   green_leg on'") agrees with ours.

use grove_dialogue::{parse, parse_instruction, Problem};
use grove_framework::task;
use std::collections::BTreeMap;

/// Parses `sentence`, checks the tree prints as `expected` and reads back unchanged.
fn check(sentence: &str, expected: &str) {
    let tree = match parse(sentence) {
        Ok(tree) => tree,
        Err(e) => panic!("{sentence:?} was refused: {e}"),
    };
    assert_eq!(tree.to_string(), expected, "{sentence:?}");
    assert_eq!(
        task::parse(expected).as_ref(),
        Ok(&tree),
        "{expected} reads back"
    );
}

// ---- Section 4.1, figure 4.2 and algorithms 2-4 ----

#[test]
fn section_4_1_pink_and_yellow_bar_on_the_green_leg() {
    // The text after algorithm 3: 'pink_bar green_leg on', 'yellow_bar green_leg on'.
    check(
        "Place the pink bar and the yellow bar on the green leg",
        "(AND (PLACE pink_bar green_leg on) (PLACE yellow_bar green_leg on))",
    );
}

// ---- Section 4.2 ----

#[test]
fn section_4_2_basic_commands() {
    check("Place the bread", "(PLACE bread)");
    // Figure 4.4, right branch (the tea task).
    check(
        "Place the cup, then the sugar and the tea",
        "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))",
    );
}

// ---- Table 4.1: the sandwich ----

#[test]
fn table_4_1_sandwich_steps() {
    // Dissertation: (PLACE Bread). It drops `left`; by algorithm 2 the adjective joins the noun,
    // which also tells the two breads apart.
    check("Place the left bread.", "(PLACE left_bread)");
    // Dissertation: (OR (PLACE Meat) (PLACE lettuce)) — the same, in our letter case.
    check(
        "Place the meat or the lettuce.",
        "(OR (PLACE meat) (PLACE lettuce))",
    );
    // Dissertation: (PLACE Bread); see the left bread.
    check("Place the right bread.", "(PLACE right_bread)");
}

// ---- Table 4.2: tea time, from two stored tasks ----

#[test]
fn table_4_2_sandwich_and_tea() {
    let mut known = BTreeMap::new();
    known.insert(
        "sandwich".to_string(),
        task::parse(
            "(THEN (PLACE left_bread) (OR (PLACE meat) (PLACE lettuce)) (PLACE right_bread))",
        )
        .unwrap(),
    );
    known.insert(
        "tea".to_string(),
        task::parse("(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))").unwrap(),
    );
    // Figure 4.4: a single AND over the two tasks.
    let i = parse_instruction("Sandwich and tea", &known).unwrap();
    assert_eq!(
        i.tree.to_string(),
        "(AND (THEN (PLACE left_bread) (OR (PLACE meat) (PLACE lettuce)) (PLACE right_bread)) \
         (THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea))))"
    );
    assert_eq!(i.tasks_used, ["sandwich", "tea"]);
    // A name of more than one word, said with a space or a hyphen.
    known.insert("tea_time".to_string(), i.tree.clone());
    let again = parse_instruction("tea time then sandwich", &known).unwrap();
    assert_eq!(again.tasks_used, ["tea_time", "sandwich"]);
    let hyphen = parse_instruction("Tea-time", &known).unwrap();
    assert_eq!(hyphen.tree, i.tree);
}

// ---- Table 4.3: the EKET base ----

#[test]
fn table_4_3_eket() {
    // Table 8.1 prints the same output for this sentence.
    check(
        "Place the green leg in front of you.",
        "(PLACE green_leg robot in+front+of)",
    );
    check(
        "Place the pink bar and the yellow bar on the green leg.",
        "(AND (PLACE pink_bar green_leg on) (PLACE yellow_bar green_leg on))",
    );
    check(
        "Place the blue leg onto the base.",
        "(PLACE blue_leg base onto)",
    );
    check(
        "Place the orange top or the purple top on the base.",
        "(OR (PLACE orange_top base on) (PLACE purple_top base on))",
    );
}

// ---- Figures 4.6-4.8: complex constraints in one sentence ----
// The figures are pictures of trees (not in the text we have); the trees here follow their
// captions and section 4.3.2.1: THEN for `then`, OR for `or`, AND for `and`, and the place at
// the end applying to every object before it.

#[test]
fn figure_4_6() {
    check(
        "Place the blue small plate then the small red apple or the big yellow cup on the table.",
        "(THEN (PLACE small_blue_plate table on) \
         (OR (PLACE red_small_apple table on) (PLACE yellow_big_cup table on)))",
    );
}

#[test]
fn figure_4_7() {
    check(
        "Put the books then the pencil or the pen or the eraser on the shelf.",
        "(THEN (PUT books shelf on) \
         (OR (PUT pencil shelf on) (PUT pen shelf on) (PUT eraser shelf on)))",
    );
}

#[test]
fn figure_4_8() {
    check(
        "Put the book and the pad then the pencil or the pen on the table.",
        "(THEN (AND (PUT book table on) (PUT pad table on)) \
         (OR (PUT pencil table on) (PUT pen table on)))",
    );
}

// ---- Figure 4.9: adjectives and prepositions ----

#[test]
fn figure_4_9() {
    // (push tall_large_chair pretty_small_table around)
    check(
        "Push the large tall chair around the small pretty table",
        "(PUSH tall_large_chair pretty_small_table around)",
    );
    // (move tool table above)
    check("Move the tool above the table", "(MOVE tool table above)");
    // Dissertation: (put yellow_small_book brown_table under). It lost `round`; we keep every
    // descriptive adjective (section 4.3.2.2), nearest the noun first.
    check(
        "Put the small yellow book under the brown round table",
        "(PUT yellow_small_book round_brown_table under)",
    );
    // (move sharp_tool red_tiny_box near)
    check(
        "Move the sharp tool near the tiny red box",
        "(MOVE sharp_tool red_tiny_box near)",
    );
    // (move purple_big_ball red_tiny_table from)
    check(
        "Move the big purple ball from the tiny red table",
        "(MOVE purple_big_ball red_tiny_table from)",
    );
    // (chase big_man right_door to)
    check(
        "Chase the big man to the right door",
        "(CHASE big_man right_door to)",
    );
}

// ---- Section 4.3.2.3: every preposition of the list ----

#[test]
fn section_4_3_2_3_every_preposition() {
    let list = "with, at, from, into, during, against, among, towards, upon, in, on, by, over, \
                through, of, throughout, to, for, about, after, under, within, aboard, next to, \
                in front of, along, across, behind, beyond, but, up, out of, out, around, down, \
                off, above, near, below, beside, beyond, inside, onto, opposite, outside, \
                underneath, unto, adjacent to, ahead of, as of, other than, outside of, as far as";
    for prep in list.split(", ") {
        let sentence = format!("move the red box {prep} the blue table");
        let relation = prep.replace(' ', "+");
        check(&sentence, &format!("(MOVE red_box blue_table {relation})"));
    }
}

// ---- Section 4.3.2.2: positive, comparative and superlative adjectives ----

#[test]
fn section_4_3_2_2_degrees_of_adjectives() {
    check("Lift the biggest box", "(LIFT biggest_box)");
    check("Fill the smaller cup", "(FILL smaller_cup)");
    check(
        "Stack the big box on the bigger box",
        "(STACK big_box bigger_box on)",
    );
    check(
        "Take the most fragile red cup",
        "(TAKE red_most_fragile_cup)",
    );
}

// ---- Table 8.1: WHILE in verbal instructions ----

#[test]
fn table_8_1() {
    // (HOLD pink_bar)
    check("hold the pink bar", "(HOLD pink_bar)");
    // (PLACE green_leg robot in+front+of)
    check(
        "place the green leg in front of you",
        "(PLACE green_leg robot in+front+of)",
    );
    // Dissertation: (AND (PLACE pink_bar green_leg on_l) (PLACE yellow_bar green_leg on_r));
    // slots: see the top of the file.
    check(
        "place the pink bar and the yellow bar on the green leg",
        "(AND (PLACE pink_bar green_leg on) (PLACE yellow_bar green_leg on))",
    );
    // (THEN (PLACE yellow_bar) (HOLD magenta_bar))
    check(
        "place the yellow bar then hold the magenta bar",
        "(THEN (PLACE yellow_bar) (HOLD magenta_bar))",
    );
    // Dissertation: (WHILE (PLACE pink_bar green_leg on_l) (HOLD yellow_bar)); slots as above.
    // The same in section 8.2.1.
    check(
        "place the pink bar on the green leg while holding the yellow bar",
        "(WHILE (PLACE pink_bar green_leg on) (HOLD yellow_bar))",
    );
    // Dissertation: (OR (PLACE pink_bar green_leg on_l) (HOLD blue_leg)); slots as above.
    check(
        "place the pink bar on the green leg or hold the blue leg",
        "(OR (PLACE pink_bar green_leg on) (HOLD blue_leg))",
    );
}

#[test]
fn table_8_1_while_placing_is_refused() {
    // Dissertation: (WHILE (PLACE pink_bar blue_leg on_l) (PLACE yellow_bar green_leg on_r)).
    // A WHILE with no HOLD child breaks CONTRACTS.md ("WHILE: two children, a HOLD behaviour
    // and an action") and section 8.1's own rule (an agent holds the HOLD object while the
    // other child is done), so grove refuses it, naming `while`.
    let e =
        parse("place the pink bar on the blue leg while placing the yellow bar on the green leg")
            .unwrap_err();
    assert!(
        matches!(e.problem(), Some(Problem::WhileWithoutHold(_))),
        "{e}"
    );
    assert_eq!(e.place().map(|p| p.text.as_str()), Some("while"));
    assert_eq!(e.place().map(|p| p.word), Some(9));
}

// ---- Chapter 2's "Do a THEN b OR c OR d" ----

#[test]
fn chapter_2_do_a_then_b_or_c_or_d() {
    // With `a` as the article it is, "do a then …" is refused (`a` needs a noun after it), so
    // the letters here are w, x, y, z.
    check(
        "do w then x or y or z",
        "(THEN (DO w) (OR (DO x) (DO y) (DO z)))",
    );
    assert!(parse("do a then b or c or d").is_err());
}

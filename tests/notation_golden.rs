//! Golden tests of the tree notation and task files: round trips, and errors that say where.

use grove_framework::task::{parse, TaskFile};

#[test]
fn notation_round_trips_exactly() {
    for text in [
        "(PLACE cup)",
        "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))",
        "(AND (THEN (PLACE left_bread) (OR (PLACE meat) (PLACE lettuce)) (PLACE right_bread)) (THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea))))",
        "(WHILE (HOLD yellow_bar) (PLACE pink_bar green_leg on))",
        "(WHILE (PLACE pink_bar green_leg on_l) (HOLD yellow_bar))",
        "(THEN (PLACE green_leg robot in+front+of) (AND (PLACE pink_bar green_leg on) (PLACE yellow_bar green_leg on)))",
        "(OR (PICK+UP pen) (PUT+DOWN eraser) (STACK box_1 box_2 on+top+of))",
        "(THEN 0 (AND 1 2) (OR 3 4))",
    ] {
        let tree = parse(text).unwrap();
        assert_eq!(tree.to_string(), text);
        assert_eq!(parse(&tree.to_string()).unwrap(), tree);
    }
}

#[test]
fn malformed_trees_name_line_column_and_token() {
    let cases = [
        ("", "line 1, column 1: the tree is empty"),
        (
            "PLACE cup",
            "line 1, column 1: `PLACE`: a tree starts with `(`",
        ),
        ("(THEN (PLACE cup) (PLACE tea)", "never closed"),
        (
            "(THEN (PLACE cup) (PLACE tea)))",
            "line 1, column 31: `)` closes nothing",
        ),
        (
            "(OR (PLACE cup))",
            "line 1, column 2: OR needs two or more children, it has 1",
        ),
        (
            "(THEN\n  (PLACE)\n  (PLACE tea))",
            "line 2, column 4: `(PLACE)` names no object",
        ),
        (
            "(PLACE cup shelf)",
            "line 1, column 12: `shelf`: a behaviour takes an object",
        ),
        (
            "(WHILE (PLACE a) (PLACE b))",
            "WHILE needs a (HOLD object) child",
        ),
        (
            "(THEN () (PLACE a))",
            "line 1, column 8: `()` is an empty node",
        ),
    ];
    for (text, want) in cases {
        let got = parse(text).unwrap_err().to_string();
        assert!(got.contains(want), "{text:?}: got `{got}`, want `{want}`");
    }
}

#[test]
fn task_files_in_yaml_json_and_nested_form() {
    let yaml = "name: tea\ntree: (THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))\n";
    let (file, tree) = TaskFile::from_text(yaml, "tea.yaml").unwrap();
    assert_eq!(file.name.as_deref(), Some("tea"));
    let json = r#"{"tree": "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))"}"#;
    assert_eq!(TaskFile::from_text(json, "tea.json").unwrap().1, tree);
    let nested = "tree:\n  kind: THEN\n  children:\n    - {verb: PLACE, object: cup}\n    - kind: AND\n      children: [{verb: PLACE, object: sugar}, {verb: PLACE, object: tea}]\n";
    assert_eq!(TaskFile::from_text(nested, "n.yaml").unwrap().1, tree);
    // Written back, it reads the same.
    assert_eq!(
        TaskFile::from_text(&file.to_yaml(), "back.yaml").unwrap().1,
        tree
    );
}

#[test]
fn task_file_errors_name_the_file_and_the_place() {
    let bad = [
        (
            "tree: (THEN (PLACE cup)\n",
            "bad.yaml: in `tree`, line 1, column",
        ),
        ("{\"tree\": 3", "bad.yaml: "),
        ("name: x\n", "bad.yaml: "),
        (
            "tree: {kind: AND, children: [{verb: PLACE, object: cup}]}\n",
            "at node []: AND needs two or more children",
        ),
        (
            "tree: {kind: THEN, children: [{object: a}, {object: b, target: c}]}\n",
            "at node [1]: a leaf with a target needs a relation",
        ),
        ("tree: (PLACE cup)\ncolour: red\n", "bad.yaml: "),
    ];
    for (text, want) in bad {
        let got = TaskFile::from_text(text, "bad.yaml")
            .unwrap_err()
            .to_string();
        assert!(got.contains(want), "{text:?}: got `{got}`, want `{want}`");
    }
}

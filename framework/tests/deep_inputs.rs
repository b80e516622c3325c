//! The deep and large inputs of issue 16, refused by the limits before any recursion: 14,000
//! levels of parentheses or of AND, a 5,000-deep WHILE, trees built in code, and deep task
//! files. (No timing here: the limits bound the work; the README's Limits section says how.)

use grove_framework::task::{self, limits, Node, TaskFile, Tree, TreeError};

fn nested(depth: usize, open: &str, inner: &str) -> String {
    format!("{}{inner}{}", open.repeat(depth), ")".repeat(depth))
}

fn refused_for_depth(text: &str) {
    let e = task::parse(text).unwrap_err();
    assert!(
        e.problem
            .contains("the tree nests deeper than 256 levels, the limit"),
        "{e}"
    );
}

#[test]
fn fourteen_thousand_levels_are_refused_by_the_limit() {
    refused_for_depth(&nested(14_000, "(AND ", "(PLACE z)"));
    refused_for_depth(&nested(14_000, "(THEN (PLACE a) ", "(PLACE z)"));
    let e = task::parse(&"(".repeat(14_000)).unwrap_err();
    assert_eq!((e.line, e.column), (1, 2), "{e}");
}

#[test]
fn a_five_thousand_deep_while_is_refused_by_the_limit() {
    let mut text = String::new();
    for i in 0..5_000 {
        text.push_str(&format!("(WHILE (HOLD h{i}) "));
    }
    text.push_str("(PLACE x)");
    text.push_str(&")".repeat(5_000));
    refused_for_depth(&text);
}

#[test]
fn the_deepest_legal_tree_is_read_checked_and_printed() {
    // 255 THENs and the innermost leaf: 256 levels.
    let text = nested(255, "(THEN (PLACE a) ", "(PLACE z)");
    let tree = task::parse(&text).unwrap();
    task::check(&tree).unwrap();
    assert_eq!(tree.to_string(), text);
    // One more level is one too many.
    refused_for_depth(&nested(256, "(THEN (PLACE a) ", "(PLACE z)"));
    // A bare leaf counts as a level too.
    refused_for_depth(&nested(256, "(THEN 0 ", "1"));
    task::parse(&nested(255, "(THEN 0 ", "1")).unwrap();
}

#[test]
fn too_many_nodes_are_refused_by_the_limit() {
    let leaves: Vec<String> = (0..=limits::MAX_NODES).map(|i| format!("o{i}")).collect();
    let e = task::parse(&format!("(AND {})", leaves.join(" "))).unwrap_err();
    assert!(e.problem.contains("more than 100000 nodes"), "{e}");
    let tree = Tree::new(Node::and(
        (0..=limits::MAX_NODES)
            .map(|i| Node::leaf("PLACE", &format!("o{i}")))
            .collect(),
    ));
    assert_eq!(
        task::check(&tree),
        Err(TreeError::TooLarge {
            limit: limits::MAX_NODES
        })
    );
}

#[test]
fn trees_built_in_code_are_checked_without_recursion() {
    // Built bottom-up in a loop: 2,000 levels (deep enough to show the check stops at the
    // limit, shallow enough for the tree's own recursive drop).
    let mut node = Node::leaf("PLACE", "z");
    for _ in 0..2_000 {
        node = Node::then(vec![Node::leaf("PLACE", "a"), node]);
    }
    let tree = Tree::new(node);
    assert_eq!(
        task::check(&tree),
        Err(TreeError::TooDeep {
            limit: limits::MAX_DEPTH
        })
    );
}

#[test]
fn the_same_object_held_and_acted_on_is_refused() {
    for (text, path) in [
        ("(WHILE (HOLD a) (PLACE a))", "[1]"),
        ("(WHILE (PLACE a b on) (HOLD a))", "[0]"),
        (
            "(WHILE (HOLD a) (THEN (PLACE b) (AND (PLACE c) (PLACE a c on))))",
            "[1, 1, 1]",
        ),
        ("(WHILE (HOLD a) (WHILE (HOLD a) (PLACE b)))", "[1, 0]"),
    ] {
        let tree = task::parse(text).unwrap();
        match task::check(&tree) {
            Err(TreeError::HeldAndActedOn { path: p, .. }) => {
                assert_eq!(p.to_string(), path, "{text}")
            }
            other => panic!("{text}: {other:?}"),
        }
    }
    for text in [
        "(WHILE (HOLD a) (PLACE b a on))",
        "(THEN (WHILE (HOLD a) (PLACE b)) (PLACE a))",
        "(WHILE (HOLD a) (WHILE (HOLD b) (PLACE c)))",
        "(AND (WHILE (HOLD a) (PLACE b)) (WHILE (HOLD b) (PLACE a)))",
    ] {
        task::check(&task::parse(text).unwrap()).unwrap_or_else(|e| panic!("{text}: {e}"));
    }
}

#[test]
fn deep_task_files_are_refused_by_the_file_limit() {
    let json = format!(
        "{{\"tree\": {}{}}}",
        "{\"kind\": \"AND\", \"children\": [".repeat(7_000),
        "]}".repeat(7_000)
    );
    let e = TaskFile::from_text(&json, "t.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("nests deeper than 128 levels of maps and lists"),
        "{e}"
    );
    let yaml: String = (0..1_000)
        .map(|i| {
            format!(
                "{}- kind: AND\n{}  children:\n",
                "  ".repeat(i),
                "  ".repeat(i)
            )
        })
        .collect();
    let e = TaskFile::from_text(&format!("tree:\n{yaml}"), "t.yaml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("nests deeper than 128 levels"), "{e}");
    let notation = format!("tree: {}\n", nested(14_000, "(AND ", "(PLACE z)"));
    let e = TaskFile::from_text(&notation, "t.yaml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("nests deeper than 256 levels"), "{e}");
}

#[test]
fn nested_maps_as_deep_as_the_file_limit_allows_are_read() {
    // 60 tree levels written as maps: about 120 levels of maps and lists, within 128.
    let mut json = String::from("{\"object\": \"z\"}");
    for _ in 0..59 {
        json = format!(
            "{{\"kind\": \"THEN\", \"children\": [{{\"verb\": \"PLACE\", \"object\": \"a\"}}, {json}]}}"
        );
    }
    let (_, tree) = TaskFile::from_text(&format!("{{\"tree\": {json}}}"), "t.json").unwrap();
    task::check(&tree).unwrap();
    let yaml = format!("tree: {json}\n");
    let (_, again) = TaskFile::from_text(&yaml, "t.yaml").unwrap();
    assert_eq!(tree, again);
}

#[test]
fn flow_style_yaml_is_read_for_every_file_kind() {
    let (_, tree) = TaskFile::from_text(
        "{tree: {kind: AND, children: [{verb: PLACE, object: a}, {object: b}]}}",
        "t.yaml",
    )
    .unwrap();
    assert_eq!(tree.to_string(), "(AND (PLACE a) b)");
    let demos =
        grove_framework::learn::Demonstrations::from_text("{good: [[0,1],[1,0]]}", "d.yaml")
            .unwrap();
    assert_eq!(demos.good, vec![vec![0, 1], vec![1, 0]]);
}

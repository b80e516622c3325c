//! Table tests of every built-in goal rule: for each situation of the children (done,
//! holding, the OR's commitment), which children the rule activates, whether it is done, and
//! whether it releases its hold. Each row is one line of the rule's documentation.

use grove_framework::runtime::{ChildStatus, GoalRule, GoalView};
use grove_nodes::goals::{And, Or, Then, While};

/// A child: `d` done, `h` holding, `-` neither.
fn kids(spec: &str) -> Vec<ChildStatus> {
    spec.chars()
        .map(|c| ChildStatus {
            done: c == 'd',
            holding: c == 'h',
            ..ChildStatus::default()
        })
        .collect()
}

/// The rule's answer as text: which children are active (`1`/`0`), `done`, `release`.
fn judge(rule: &dyn GoalRule, spec: &str, committed: Option<usize>, holds: &[bool]) -> String {
    let children = kids(spec);
    let no_holds = vec![false; children.len()];
    let view = GoalView {
        children: &children,
        committed,
        holds: if holds.is_empty() { &no_holds } else { holds },
    };
    let mut active = vec![false; children.len()];
    rule.activate(&view, &mut active);
    let on: String = active.iter().map(|&a| if a { '1' } else { '0' }).collect();
    format!(
        "{on}{}{}",
        if rule.done(&view) { " done" } else { "" },
        if rule.release_holds(&view) {
            " release"
        } else {
            ""
        }
    )
}

#[test]
fn then_activates_its_first_unfinished_child_only() {
    let table = [
        ("---", "100"),
        ("d--", "010"),
        ("dd-", "001"),
        ("ddd", "000 done"),
        ("-d-", "100"), // a later child done out of order changes nothing
    ];
    for (spec, want) in table {
        assert_eq!(judge(&Then, spec, None, &[]), want, "THEN {spec}");
    }
    assert!(!Then.exclusive() && !Then.keeps_holds());
}

#[test]
fn and_activates_every_unfinished_child() {
    let table = [
        ("---", "111"),
        ("d--", "011"),
        ("-d-", "101"),
        ("dd-", "001"),
        ("ddd", "000 done"),
    ];
    for (spec, want) in table {
        assert_eq!(judge(&And, spec, None, &[]), want, "AND {spec}");
    }
    assert!(!And.exclusive() && !And.keeps_holds());
}

#[test]
fn or_offers_every_branch_until_committed_then_only_that_one() {
    let table = [
        ("---", None, "111"),
        ("---", Some(1), "010"),
        ("-d-", Some(1), "000 done"),
        ("d--", Some(1), "010"), // another branch done: not this OR's business once committed
        ("---", Some(2), "001"),
    ];
    for (spec, committed, want) in table {
        assert_eq!(
            judge(&Or, spec, committed, &[]),
            want,
            "OR {spec} {committed:?}"
        );
    }
    assert!(Or.exclusive(), "the team must agree on a branch");
}

#[test]
fn while_holds_first_acts_only_while_held_and_releases_when_the_action_is_done() {
    // Hold first, action second.
    let hold_first = [true, false];
    let table = [
        ("--", "10"),              // the hold alone
        ("h-", "11"),              // someone holds: the action too
        ("hd", "10 release"),      // action done: the hold may end
        ("dd", "00 done release"), // both done
    ];
    for (spec, want) in table {
        assert_eq!(judge(&While, spec, None, &hold_first), want, "WHILE {spec}");
    }
    // The action written first, the hold second.
    let hold_second = [false, true];
    let table = [
        ("--", "01"),
        ("-h", "11"),
        ("dh", "01 release"),
        ("dd", "00 done release"),
    ];
    for (spec, want) in table {
        assert_eq!(
            judge(&While, spec, None, &hold_second),
            want,
            "WHILE {spec} (hold second)"
        );
    }
    assert!(While.keeps_holds() && !While.exclusive());
}

#[test]
fn a_while_without_a_hold_activates_nothing() {
    assert_eq!(judge(&While, "--", None, &[false, false]), "00");
}

//! The disturbance file: read as YAML or JSON, typed, checked entry by entry, and turned into
//! the monitors that notice what it does.

use grove_agents::disturb::{DisturbError, Disturbance, Disturbances};
use grove_agents::faults::{Phase, PickStep, SensorView, Watch};
use grove_dialogue::IssueKind;
use std::cell::Cell;
use std::sync::Arc;

const FIGURE_5_4: &str = "\
- {object: pink_bar, step: 5, do: take}    # takes it at the start of step 5 of the first attempt
- {object: yellow_bar, step: 4, do: take}
- {object: blue_leg, step: 2, do: take}
- {object: purple_top, do: out_of_reach}   # before the start: beyond every robot's reach
- {object: yellow_bar, do: needs_help}     # its placement needs the person to align it
- {object: blue_leg, do: needs_help}
";

fn refused(text: &str) -> String {
    Disturbances::from_text(text, "d.yaml")
        .expect_err("should be refused")
        .to_string()
}

#[test]
fn the_contract_example_reads_as_typed_entries() {
    let d = Disturbances::from_text(FIGURE_5_4, "fault_recovery.yaml").unwrap();
    assert_eq!(d.entries().len(), 6);
    assert_eq!(
        d.entries()[0],
        Disturbance::Take {
            object: "pink_bar".into(),
            step: PickStep::AbovePlace
        }
    );
    assert_eq!(d.take_step("blue_leg"), Some(PickStep::Pick));
    assert_eq!(d.take_step("green_leg"), None);
    assert!(d.out_of_reach("purple_top"));
    assert!(!d.out_of_reach("pink_bar"));
    assert_eq!(
        d.needs_help().collect::<Vec<_>>(),
        ["yellow_bar", "blue_leg"]
    );
    assert!(Disturbances::none().is_empty());
}

#[test]
fn json_reads_the_same_as_yaml() {
    let json = r#"[{"object": "pink_bar", "step": 5, "do": "take"},
                   {"object": "purple_top", "do": "out_of_reach"},
                   {"object": "yellow_bar", "do": "needs_help"}]"#;
    let yaml = "- {object: pink_bar, step: 5, do: take}\n\
                - {object: purple_top, do: out_of_reach}\n\
                - {object: yellow_bar, do: needs_help}\n";
    assert_eq!(
        Disturbances::from_text(json, "d.json").unwrap(),
        Disturbances::from_text(yaml, "d.yaml").unwrap()
    );
}

#[test]
fn an_unknown_do_is_refused_naming_the_entry() {
    assert_eq!(
        refused("- {object: cup, do: needs_help}\n- {object: pink_bar, step: 2, do: steal}\n"),
        "d.yaml: entry 2 (`pink_bar`): unknown `do: steal`; expected take, out_of_reach or \
         needs_help"
    );
}

#[test]
fn a_take_needs_a_step_from_1_to_8() {
    for step in [0, 9, -1, 300] {
        assert_eq!(
            refused(&format!("- {{object: cup, step: {step}, do: take}}\n")),
            format!("d.yaml: entry 1 (`cup`): step {step} is not a PickAndPlace step (1–8)")
        );
    }
    assert_eq!(
        refused("- {object: cup, do: take}\n"),
        "d.yaml: entry 1 (`cup`): `do: take` needs a `step` (1–8)"
    );
    for n in 1..=8u8 {
        let d = Disturbances::from_text(&format!("- {{object: cup, step: {n}, do: take}}"), "d")
            .unwrap();
        assert_eq!(d.take_step("cup").map(PickStep::number), Some(n));
    }
}

#[test]
fn only_a_take_has_a_step() {
    assert_eq!(
        refused("- {object: top, step: 3, do: out_of_reach}\n"),
        "d.yaml: entry 1 (`top`): `step` is only for `do: take`, not `do: out_of_reach`"
    );
}

#[test]
fn the_same_thing_twice_to_one_object_is_refused() {
    assert_eq!(
        refused("- {object: cup, step: 2, do: take}\n- {object: cup, step: 5, do: take}\n"),
        "d.yaml: entry 2 (`cup`): entry 1 already says `do: take` for it (a take applies to \
         the first attempt only)"
    );
}

#[test]
fn bad_shapes_are_refused_with_the_parsers_place() {
    for text in [
        "object: cup\n",
        "- {object: cup, do: take, step: 2, when: later}\n",
        "- {do: take, step: 2}\n",
        "- {object: cup, step: five, do: take}\n",
    ] {
        let err = Disturbances::from_text(text, "d.yaml").unwrap_err();
        assert!(matches!(err, DisturbError::Format { .. }), "{text}: {err}");
        assert!(
            err.to_string()
                .starts_with("d.yaml: not a disturbance list"),
            "{err}"
        );
    }
    assert_eq!(
        refused("- {object: '  ', do: needs_help}\n"),
        "d.yaml: entry 1 (`  `): not an object name"
    );
}

#[test]
fn objects_are_checked_against_the_scenario() {
    let d = Disturbances::from_text(FIGURE_5_4, "f.yaml").unwrap();
    let known = [
        "pink_bar",
        "yellow_bar",
        "blue_leg",
        "green_leg",
        "orange_top",
    ];
    let err = d
        .check_objects("f.yaml", |o| known.contains(&o))
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "f.yaml: entry 4 (`purple_top`): no such object in the scenario"
    );
    assert!(d.check_objects("f.yaml", |_| true).is_ok());
}

#[test]
fn a_missing_file_names_it() {
    let err = Disturbances::load(std::path::Path::new("/nonexistent/d.yaml")).unwrap_err();
    assert!(err.to_string().contains("/nonexistent/d.yaml"), "{err}");
}

/// The simulated world of one attempt, as the monitors see it: the object is where the
/// motion expects it until the person takes it; out of reach when the file says so.
struct Table<'a> {
    file: &'a Disturbances,
    taken: Cell<bool>,
}

impl SensorView for Table<'_> {
    fn sees(&self, _object: &str) -> bool {
        !self.taken.get()
    }
    fn within_reach(&self, object: &str) -> bool {
        !self.file.out_of_reach(object)
    }
}

/// One first attempt at `object` under the file: the first issue that pauses the robot, and
/// every issue raised on the way.
fn first_attempt(file: &Disturbances, object: &str) -> Vec<(IssueKind, u8)> {
    let table = Table {
        file,
        taken: Cell::new(false),
    };
    let mut watch = Watch::new(Arc::new(file.monitors()), object);
    let mut raised = Vec::new();
    for step in PickStep::ALL {
        for phase in [Phase::Starting, Phase::Finished] {
            if phase == Phase::Starting && file.take_step(object) == Some(step) {
                table.taken.set(true);
            }
            if let Some(r) = watch.observe(step, phase, &table) {
                raised.push((r.issue, r.step.number()));
                if r.issue.pauses_robot() {
                    return raised;
                }
            }
        }
    }
    raised
}

#[test]
fn the_figure_5_4_file_raises_the_figure_5_4_issues() {
    let d = Disturbances::from_text(FIGURE_5_4, "fault_recovery.yaml").unwrap();
    use IssueKind::*;
    assert_eq!(first_attempt(&d, "green_leg"), vec![]);
    assert_eq!(first_attempt(&d, "pink_bar"), vec![(Dropped, 5)]);
    assert_eq!(first_attempt(&d, "yellow_bar"), vec![(Dropped, 4)]);
    assert_eq!(first_attempt(&d, "blue_leg"), vec![(Missed, 2)]);
    assert_eq!(first_attempt(&d, "purple_top"), vec![(Unreachable, 1)]);
    // The retries: a take applies to the first attempt only, so only the hand is needed.
    let retry = Disturbances::from_text(
        "- {object: yellow_bar, do: needs_help}\n- {object: blue_leg, do: needs_help}\n",
        "retry",
    )
    .unwrap();
    assert_eq!(first_attempt(&retry, "yellow_bar"), vec![(Positioning, 5)]);
    assert_eq!(first_attempt(&retry, "blue_leg"), vec![(Positioning, 5)]);
}

#[test]
fn every_take_in_the_watched_steps_raises_exactly_one_issue() {
    for n in 1..=5u8 {
        let d = Disturbances::from_text(&format!("- {{object: cup, step: {n}, do: take}}"), "d")
            .unwrap();
        let want = if n <= 3 {
            IssueKind::Missed
        } else {
            IssueKind::Dropped
        };
        assert_eq!(
            first_attempt(&d, "cup"),
            vec![(want, n)],
            "take at step {n}"
        );
    }
}

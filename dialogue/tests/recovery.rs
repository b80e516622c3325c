//! Golden tests of the recovery dialogue (figure 5.3): every issue kind down every answer path,
//! run over a scripted person, with the exact say/hear lines.

use grove_dialogue::{
    talk, talk_with, Answer, IssueKind, Line, LineKind, Recovery, Resolution, ScriptedPerson,
    TerminalPerson,
};
use std::io::Cursor;

async fn run(issue: IssueKind, object: &str, answers: &str) -> (Resolution, String, usize) {
    let person = ScriptedPerson::from_text(answers, "answers.txt").expect("answers");
    let (resolution, transcript) = talk(&person, "robot1", Recovery::new(issue, object))
        .await
        .expect("a scripted person always answers");
    assert!(transcript.lines.iter().all(|l| l.agent == "robot1"));
    (resolution, transcript.to_text(), person.remaining())
}

#[tokio::test]
async fn dropped_try_again() {
    let (r, text, left) = run(IssueKind::Dropped, "pink_bar", "yes\nno\n").await;
    assert_eq!(r, Resolution::RobotRetry);
    assert_eq!(
        text,
        "say: I dropped the pink bar. Should I try again?\n\
         hear: yes\n\
         say: Please put the pink bar back where it was. I will try again later.\n"
    );
    assert_eq!(left, 1, "one question asked, one answer left");
}

#[tokio::test]
async fn dropped_person_places_it() {
    let (r, text, _) = run(IssueKind::Dropped, "pink_bar", "no\nyes\n").await;
    assert_eq!(r, Resolution::HumanFinish);
    assert_eq!(
        text,
        "say: I dropped the pink bar. Should I try again?\n\
         hear: no\n\
         say: Will you place the pink bar?\n\
         hear: yes\n\
         say: Thank you.\n"
    );
}

#[tokio::test]
async fn dropped_nobody_now() {
    let (r, text, _) = run(IssueKind::Dropped, "yellow_bar", "no\nno\n").await;
    assert_eq!(r, Resolution::RobotRetry);
    assert_eq!(
        text,
        "say: I dropped the yellow bar. Should I try again?\n\
         hear: no\n\
         say: Will you place the yellow bar?\n\
         hear: no\n\
         say: Okay. Please put the yellow bar back where it was. I will try again later.\n"
    );
}

#[tokio::test]
async fn missed_try_again() {
    let (r, text, _) = run(IssueKind::Missed, "blue_leg", "yes\n").await;
    assert_eq!(r, Resolution::RobotRetry);
    assert_eq!(
        text,
        "say: I missed the blue leg. Should I try again?\n\
         hear: yes\n\
         say: Please put the blue leg back where it was. I will try again later.\n"
    );
}

#[tokio::test]
async fn missed_person_places_it() {
    let (r, text, _) = run(IssueKind::Missed, "blue_leg", "no\nyes\n").await;
    assert_eq!(r, Resolution::HumanFinish);
    assert_eq!(
        text,
        "say: I missed the blue leg. Should I try again?\n\
         hear: no\n\
         say: Will you place the blue leg?\n\
         hear: yes\n\
         say: Thank you.\n"
    );
}

#[tokio::test]
async fn missed_nobody_now() {
    let (r, text, _) = run(IssueKind::Missed, "blue_leg", "no\nno\n").await;
    assert_eq!(r, Resolution::RobotRetry);
    assert_eq!(
        text,
        "say: I missed the blue leg. Should I try again?\n\
         hear: no\n\
         say: Will you place the blue leg?\n\
         hear: no\n\
         say: Okay. Please put the blue leg back where it was. I will try again later.\n"
    );
}

#[tokio::test]
async fn unreachable_hand_off() {
    let (r, text, _) = run(IssueKind::Unreachable, "purple_top", "yes\n").await;
    assert_eq!(r, Resolution::RobotFinish);
    assert_eq!(
        text,
        "say: I cannot reach the purple top. Can you hand it to me?\n\
         hear: yes\n\
         say: Please hand me the purple top. I will finish placing the purple top.\n"
    );
}

#[tokio::test]
async fn unreachable_person_places_it() {
    let (r, text, _) = run(IssueKind::Unreachable, "purple_top", "no\nyes\n").await;
    assert_eq!(r, Resolution::HumanFinish);
    assert_eq!(
        text,
        "say: I cannot reach the purple top. Can you hand it to me?\n\
         hear: no\n\
         say: Will you place the purple top?\n\
         hear: yes\n\
         say: Thank you.\n"
    );
}

#[tokio::test]
async fn unreachable_ask_again_later() {
    let (r, text, _) = run(IssueKind::Unreachable, "purple_top", "no\nno\n").await;
    assert_eq!(r, Resolution::RobotRetry);
    assert_eq!(
        text,
        "say: I cannot reach the purple top. Can you hand it to me?\n\
         hear: no\n\
         say: Will you place the purple top?\n\
         hear: no\n\
         say: Okay. I will try again later.\n"
    );
}

#[tokio::test]
async fn positioning_asks_for_help_and_takes_no_answer() {
    let (r, text, left) = run(IssueKind::Positioning, "yellow_bar", "no\nno\n").await;
    assert_eq!(r, Resolution::CollabFinish);
    assert_eq!(
        text,
        "say: I need help to place the yellow bar. Please help me align it while I put it \
         down. Thank you.\n"
    );
    assert_eq!(left, 2, "no answer taken");
}

#[tokio::test]
async fn without_answers_every_answer_is_yes() {
    let person = ScriptedPerson::always_yes();
    let mut got = Vec::new();
    for issue in IssueKind::ALL {
        let (r, _) = talk(&person, "robot1", Recovery::new(issue, "cup"))
            .await
            .unwrap();
        got.push(r);
    }
    use Resolution::*;
    assert_eq!(got, vec![RobotRetry, RobotRetry, RobotFinish, CollabFinish]);
}

#[tokio::test]
async fn answers_carry_over_from_one_dialogue_to_the_next() {
    // Figure 5.4's answers in order: pink bar dropped → the person places it; yellow bar
    // dropped → retry; yellow bar positioning; blue leg missed → retry; purple top → hand-off.
    let person = ScriptedPerson::from_text("no\nyes\nyes\nyes\nyes\n", "fig5.4").unwrap();
    let runs = [
        (IssueKind::Dropped, "pink_bar"),
        (IssueKind::Dropped, "yellow_bar"),
        (IssueKind::Positioning, "yellow_bar"),
        (IssueKind::Missed, "blue_leg"),
        (IssueKind::Unreachable, "purple_top"),
    ];
    let mut got = Vec::new();
    for (issue, object) in runs {
        let (r, _) = talk(&person, "robot1", Recovery::new(issue, object))
            .await
            .unwrap();
        got.push(r);
    }
    use Resolution::*;
    assert_eq!(
        got,
        vec![
            HumanFinish,
            RobotRetry,
            CollabFinish,
            RobotRetry,
            RobotFinish
        ]
    );
    assert_eq!(person.remaining(), 0);
}

#[tokio::test]
async fn lines_are_told_as_they_happen_and_match_the_transcript() {
    let person = ScriptedPerson::new([Answer::No, Answer::Yes]);
    let mut seen: Vec<Line> = Vec::new();
    let (r, transcript) = talk_with(
        &person,
        "robot2",
        Recovery::new(IssueKind::Dropped, "pink_bar"),
        |l| seen.push(l.clone()),
    )
    .await
    .unwrap();
    assert_eq!(r, Resolution::HumanFinish);
    assert_eq!(seen, transcript.lines);
    let kinds: Vec<&str> = seen.iter().map(|l| l.kind.event()).collect();
    assert_eq!(kinds, ["say", "hear", "say", "hear", "say"]);
    assert_eq!(seen[0].agent, "robot2");
    assert_eq!(seen[1].kind, LineKind::Hear);
    assert_eq!(transcript.answers(), vec![Answer::No, Answer::Yes]);
}

#[tokio::test]
async fn the_terminal_face_runs_the_same_dialogue() {
    // A typo is asked again; the dialogue goes on with the real answers.
    let person = TerminalPerson::new(Cursor::new("nope\nno\nyes\n"), std::io::sink(), "test");
    let (r, transcript) = talk(
        &person,
        "robot1",
        Recovery::new(IssueKind::Unreachable, "purple_top"),
    )
    .await
    .unwrap();
    assert_eq!(r, Resolution::HumanFinish);
    assert_eq!(transcript.answers(), vec![Answer::No, Answer::Yes]);
}

#[tokio::test]
async fn a_person_who_leaves_ends_the_dialogue_with_an_error() {
    let person = TerminalPerson::new(Cursor::new("no\n"), std::io::sink(), "the terminal");
    let err = talk(
        &person,
        "robot1",
        Recovery::new(IssueKind::Missed, "blue_leg"),
    )
    .await
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "no answer from the person: the terminal ended"
    );
}

#[tokio::test(start_paused = true)]
async fn the_driver_runs_in_a_spawned_task_while_others_go_on() {
    // An actor's handler is a spawned task: the dialogue's future must be Send + 'static when
    // it owns its person, and must not hold up the other tasks.
    let person: std::sync::Arc<dyn grove_dialogue::Person> =
        std::sync::Arc::new(ScriptedPerson::new([Answer::No, Answer::No]));
    let other = tokio::spawn(async {
        tokio::time::sleep(std::time::Duration::from_secs(1)).await;
        "the other robot went on"
    });
    let dialogue = tokio::spawn(async move {
        talk(
            &*person,
            "robot1",
            Recovery::new(IssueKind::Unreachable, "purple_top"),
        )
        .await
    });
    let (r, _) = dialogue.await.unwrap().unwrap();
    assert_eq!(r, Resolution::RobotRetry);
    assert_eq!(other.await.unwrap(), "the other robot went on");
}

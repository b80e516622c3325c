//! Golden tests of the collision question (section 6.1.3), run by the same driver as the
//! recovery dialogue.

use grove_dialogue::{talk, Collision, CollisionOutcome, ScriptedPerson};

#[tokio::test]
async fn yes_the_robot_grabs_the_cup() {
    let person = ScriptedPerson::from_text("yes\n", "answers").unwrap();
    let (outcome, transcript) = talk(&person, "baxter-2", Collision::new("cup"))
        .await
        .unwrap();
    assert_eq!(outcome, CollisionOutcome::RobotGoesOn);
    assert_eq!(
        transcript.to_text(),
        "say: It appears that you are going to grab the cup. Should I grab the cup?\n\
         hear: yes\n\
         say: Alright, I will place the cup.\n"
    );
}

#[tokio::test]
async fn no_the_person_places_the_apple() {
    let person = ScriptedPerson::from_text("no\n", "answers").unwrap();
    let (outcome, transcript) = talk(&person, "baxter-2", Collision::new("green_apple"))
        .await
        .unwrap();
    assert_eq!(outcome, CollisionOutcome::PersonFinishes);
    assert_eq!(
        transcript.to_text(),
        "say: It appears that you are going to grab the green apple. Should I grab the green \
         apple?\n\
         hear: no\n\
         say: Okay, then please place the green apple. Thank you.\n"
    );
    assert!(transcript.lines.iter().all(|l| l.agent == "baxter-2"));
}

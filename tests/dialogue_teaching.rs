//! A scripted teaching session through the library's public API: tables 4.1 and 4.2 are
//! taught, stored in a folder, read back by a fresh dialogue, and the high-level task is
//! carried out with a RecordingRunner.

use grove_dialogue::{Conversation, DialogueHandle, Library, RecordingRunner};
use std::path::PathBuf;

fn fresh_dir(label: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let dir = std::env::temp_dir().join(format!("grove-it-{label}-{}-{nanos}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

const SANDWICH: &str =
    "(THEN (PLACE left_bread) (OR (PLACE meat) (PLACE lettuce)) (PLACE right_bread))";
const TEA: &str = "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))";

#[tokio::test]
async fn teach_store_reload_and_run_a_high_level_task() {
    let dir = fresh_dir("teach");

    // Session 1: the two basic tasks.
    let (library, problems) = Library::open(&dir).unwrap();
    assert!(problems.is_empty() && library.is_empty());
    let runner = RecordingRunner::new();
    let dialogue = DialogueHandle::spawn(Conversation::new(library, runner.clone()))
        .await
        .unwrap();
    let mut transcript = Vec::new();
    for line in [
        "Make recipe.",
        "Make sandwich.",
        "Place the left bread.",
        "Place the meat or the lettuce.",
        "Place the right bread.",
        "Store recipe.",
        "Make recipe.",
        "Make tea.",
        "Place the cup, then the sugar and the tea.",
        "Store recipe.",
    ] {
        transcript.extend(dialogue.hear(line).await.unwrap());
    }
    dialogue.stop().await.unwrap();
    assert_eq!(
        transcript[..4],
        [
            "Ok, make recipe. What is the name of the recipe?",
            "Ok, recipe for sandwich. Please start with the instructions.",
            "Ok, place the left bread.",
            "What's the next step?",
        ]
    );
    assert!(transcript.contains(&"Ok, recipe for tea is complete and stored.".to_string()));
    assert_eq!(runner.runs().len(), 4, "each basic step ran once");

    // Session 2: a new dialogue reads the tasks from the folder and builds tea time on them.
    let (library, problems) = Library::open(&dir).unwrap();
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(library.len(), 2);
    let runner = RecordingRunner::new();
    let dialogue = DialogueHandle::spawn(Conversation::new(library, runner.clone()))
        .await
        .unwrap();
    assert_eq!(dialogue.task_names().await.unwrap(), ["sandwich", "tea"]);
    let mut answers = Vec::new();
    for line in [
        "Make recipe.",
        "Tea time.",
        "Sandwich and tea",
        "Store recipe.",
    ] {
        answers.push(dialogue.hear(line).await.unwrap());
    }
    assert_eq!(answers[2], ["Ok, sandwich and tea. What else?"]);
    assert_eq!(
        answers[3],
        ["Ok, recipe for tea time is complete and stored."]
    );
    let tea_time = format!("(AND {SANDWICH} {TEA})");
    let runs: Vec<String> = runner.runs().iter().map(|t| t.to_string()).collect();
    assert_eq!(runs.len(), 1, "only the whole task ran, after storing");
    assert_eq!(runs[0], tea_time);

    // And it can be run later by its name alone.
    assert_eq!(dialogue.hear("tea time").await.unwrap(), ["Ok, tea time."]);
    assert_eq!(runner.runs().len(), 2);
    dialogue.stop().await.unwrap();

    let (library, _) = Library::open(&dir).unwrap();
    assert_eq!(
        library.get("tea_time").map(|t| t.to_string()),
        Some(tea_time)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

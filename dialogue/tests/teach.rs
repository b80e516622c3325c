//! The teaching dialogue of tables 4.1 and 4.2, line by line, and the library under it.

mod support;

use grove_dialogue::{Conversation, DialogueHandle, Library, RecordingRunner};
use std::sync::{Arc, Mutex};
use support::TempDir;

async fn say(c: &mut Conversation<RecordingRunner>, line: &str) -> Vec<String> {
    c.hear(line).await
}

#[tokio::test]
async fn table_4_1_and_table_4_2() {
    let dir = TempDir::new("tables");
    let (library, problems) = Library::open(&dir.0).unwrap();
    assert!(problems.is_empty());
    let runner = RecordingRunner::new();
    let mut c = Conversation::new(library, runner.clone());

    assert_eq!(
        say(&mut c, "Make recipe.").await,
        ["Ok, make recipe. What is the name of the recipe?"]
    );
    assert_eq!(
        say(&mut c, "Make sandwich.").await,
        ["Ok, recipe for sandwich. Please start with the instructions."]
    );
    assert_eq!(
        say(&mut c, "Place the left bread.").await,
        ["Ok, place the left bread.", "What's the next step?"]
    );
    assert_eq!(
        say(&mut c, "Place the meat or the lettuce.").await,
        [
            "Ok, place the meat or the lettuce.",
            "What's the next step?"
        ]
    );
    // Not understood: asked again, nothing lost.
    let sorry = say(&mut c, "Place the right bread and").await;
    assert_eq!(sorry.len(), 1);
    assert!(
        sorry[0].starts_with("Sorry, I did not understand: "),
        "{sorry:?}"
    );
    assert!(
        sorry[0].ends_with("Please repeat the instruction."),
        "{sorry:?}"
    );
    assert_eq!(
        say(&mut c, "Place the right bread.").await,
        ["Ok, place the right bread.", "What's the next step?"]
    );
    assert_eq!(
        say(&mut c, "Store recipe.").await,
        ["Ok, recipe for sandwich is complete and stored."]
    );
    // Basic steps were carried out at once, one by one; storing carried nothing out.
    let runs: Vec<String> = runner.runs().iter().map(|t| t.to_string()).collect();
    assert_eq!(
        runs,
        [
            "(PLACE left_bread)",
            "(OR (PLACE meat) (PLACE lettuce))",
            "(PLACE right_bread)"
        ]
    );
    let sandwich =
        "(THEN (PLACE left_bread) (OR (PLACE meat) (PLACE lettuce)) (PLACE right_bread))";
    assert_eq!(
        c.library()
            .get("sandwich")
            .map(|t| t.to_string())
            .as_deref(),
        Some(sandwich)
    );

    // The tea task: one step, which stays itself.
    say(&mut c, "make recipe").await;
    say(&mut c, "Tea").await;
    say(&mut c, "Place the cup, then the sugar and the tea").await;
    say(&mut c, "store recipe").await;
    let tea = "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))";
    assert_eq!(
        c.library().get("tea").map(|t| t.to_string()).as_deref(),
        Some(tea)
    );

    // Table 4.2: tea time, a high-level task.
    let before = runner.runs().len();
    assert_eq!(
        say(&mut c, "Make recipe.").await,
        ["Ok, make recipe. What is the name of the recipe?"]
    );
    assert_eq!(
        say(&mut c, "Tea time.").await,
        ["Ok, recipe for tea time. Please start with the instructions."]
    );
    assert_eq!(
        say(&mut c, "Sandwich and tea").await,
        ["Ok, sandwich and tea. What else?"]
    );
    assert_eq!(runner.runs().len(), before, "a high-level step waits");
    assert_eq!(
        say(&mut c, "Store recipe.").await,
        ["Ok, recipe for tea time is complete and stored."]
    );
    let tea_time = format!("(AND {sandwich} {tea})");
    assert_eq!(
        runner.runs().last().map(|t| t.to_string()),
        Some(tea_time.clone()),
        "carried out after storing"
    );

    // Everything is in the folder: a fresh library reads the same tasks back.
    let (again, problems) = Library::open(&dir.0).unwrap();
    assert!(problems.is_empty(), "{problems:?}");
    let stored: Vec<(String, String)> = again
        .iter()
        .map(|(n, t)| (n.to_string(), t.to_string()))
        .collect();
    assert_eq!(
        stored,
        [
            ("sandwich".to_string(), sandwich.to_string()),
            ("tea".to_string(), tea.to_string()),
            ("tea_time".to_string(), tea_time),
        ]
    );
}

#[tokio::test]
async fn cues_out_of_turn_and_undo() {
    let dir = TempDir::new("cues");
    let (library, _) = Library::open(&dir.0).unwrap();
    let runner = RecordingRunner::new();
    let mut c = Conversation::new(library, runner.clone());
    assert_eq!(
        say(&mut c, "store recipe").await,
        ["There is no recipe open. Say \"make recipe\" to start one."]
    );
    say(&mut c, "make recipe").await;
    let bad = say(&mut c, "a/b").await;
    assert!(bad[0].contains("path separator"), "{bad:?}");
    assert!(
        bad[0].ends_with("What is the name of the recipe?"),
        "{bad:?}"
    );
    say(&mut c, "stack").await;
    assert_eq!(
        say(&mut c, "store recipe").await,
        ["The recipe for stack has no steps yet. What's the next step?"]
    );
    say(&mut c, "stack the red block on the blue block").await;
    say(&mut c, "place the cup").await;
    assert_eq!(
        say(&mut c, "undo").await,
        ["Ok, I removed: place the cup. What's the next step?"]
    );
    assert_eq!(
        say(&mut c, "store recipe").await,
        ["Ok, recipe for stack is complete and stored."]
    );
    assert_eq!(
        c.library().get("stack").map(|t| t.to_string()).as_deref(),
        Some("(STACK red_block blue_block on)")
    );
    assert_eq!(say(&mut c, "list recipes").await, ["I know: stack."]);
    // Outside a recipe, a stored task's name is carried out.
    assert_eq!(say(&mut c, "Stack").await, ["Ok, stack."]);
    assert_eq!(
        runner.runs().last().map(|t| t.to_string()).as_deref(),
        Some("(STACK red_block blue_block on)")
    );
    assert!(say(&mut c, "   ").await.is_empty());
}

#[tokio::test]
async fn a_failed_run_is_reported_and_the_step_kept() {
    let dir = TempDir::new("failing");
    let (library, _) = Library::open(&dir.0).unwrap();
    let mut c = Conversation::new(library, RecordingRunner::failing("the cup is out of reach"));
    say(&mut c, "make recipe").await;
    say(&mut c, "cups").await;
    assert_eq!(
        say(&mut c, "place the cup").await,
        [
            "Ok, place the cup.",
            "I could not carry it out: the cup is out of reach.",
            "What's the next step?"
        ]
    );
    say(&mut c, "store recipe").await;
    assert!(c.library().get("cups").is_some());
}

#[tokio::test]
async fn the_actor_speaks_in_order_and_answers() {
    let dir = TempDir::new("actor");
    let (library, _) = Library::open(&dir.0).unwrap();
    let heard = Arc::new(Mutex::new(Vec::<String>::new()));
    let voice = {
        let heard = heard.clone();
        move |line: &str| heard.lock().unwrap().push(line.to_string())
    };
    let runner = RecordingRunner::new();
    let conversation = Conversation::new(library, runner.clone()).with_voice(voice);
    let dialogue = DialogueHandle::spawn(conversation).await.unwrap();
    let mut answers = Vec::new();
    for line in [
        "make recipe",
        "eket",
        "Place the green leg in front of you.",
        "Place the pink bar and the yellow bar on the green leg.",
        "store recipe",
    ] {
        answers.extend(dialogue.hear(line).await.unwrap());
    }
    assert_eq!(dialogue.task_names().await.unwrap(), ["eket"]);
    assert_eq!(dialogue.recipe().await.unwrap(), None);
    assert_eq!(*heard.lock().unwrap(), answers);
    assert_eq!(
        answers.last().map(String::as_str),
        Some("Ok, recipe for eket is complete and stored.")
    );
    dialogue.stop().await.unwrap();
    let (library, _) = Library::open(&dir.0).unwrap();
    assert_eq!(
        library.get("eket").map(|t| t.to_string()).as_deref(),
        Some(
            "(THEN (PLACE green_leg robot in+front+of) \
             (AND (PLACE pink_bar green_leg on) (PLACE yellow_bar green_leg on)))"
        )
    );
    assert_eq!(runner.runs().len(), 2);
}

#[tokio::test]
async fn everyday_phrasings_in_a_recipe() {
    let dir = TempDir::new("phrasings");
    let (library, _) = Library::open(&dir.0).unwrap();
    let runner = RecordingRunner::new();
    let mut c = Conversation::new(library, runner.clone());
    say(&mut c, "make recipe").await;
    say(&mut c, "tea").await;
    assert_eq!(
        say(&mut c, "Please pick up the red cup and put it on the tray.").await,
        [
            "Ok, please pick up the red cup and put it on the tray.",
            "What's the next step?"
        ]
    );
    assert_eq!(
        say(&mut c, "Place the sugar. Then the tea.").await,
        [
            "Ok, place the sugar. Then the tea.",
            "What's the next step?"
        ]
    );
    say(&mut c, "store recipe").await;
    assert_eq!(
        c.library().get("tea").map(|t| t.to_string()).as_deref(),
        Some(
            "(THEN (THEN (PICK+UP red_cup) (PUT red_cup tray on)) \
             (THEN (PLACE sugar) (PLACE tea)))"
        )
    );
}

#[tokio::test]
async fn did_you_mean_asks_back() {
    let dir = TempDir::new("did-you-mean");
    let (library, _) = Library::open(&dir.0).unwrap();
    let runner = RecordingRunner::new();
    let mut c = Conversation::new(library, runner.clone());
    say(&mut c, "make recipe").await;
    say(&mut c, "tea").await;
    // A list with no joint before its last item.
    assert_eq!(
        say(&mut c, "place the cup, the sugar, the tea").await,
        ["Did you mean: place the cup, then the sugar, then the tea?"]
    );
    assert_eq!(
        say(&mut c, "yes").await,
        [
            "Ok, place the cup, then the sugar, then the tea.",
            "What's the next step?"
        ]
    );
    // A misspelt verb; "no" asks to repeat and keeps nothing.
    assert_eq!(
        say(&mut c, "plcae the lid").await,
        ["Did you mean: place the lid?"]
    );
    assert_eq!(
        say(&mut c, "no").await,
        ["Ok. Please repeat the instruction."]
    );
    // Anything else than yes or no is heard as itself.
    say(&mut c, "plcae the lid").await;
    assert_eq!(
        say(&mut c, "put the lid on the pot").await,
        ["Ok, put the lid on the pot.", "What's the next step?"]
    );
    let runs: Vec<String> = runner.runs().iter().map(|t| t.to_string()).collect();
    assert_eq!(
        runs,
        [
            "(THEN (PLACE cup) (PLACE sugar) (PLACE tea))",
            "(PUT lid pot on)"
        ]
    );
}

#[tokio::test]
async fn a_taught_verb_is_kept_in_the_library() {
    let dir = TempDir::new("verbs");
    let (library, _) = Library::open(&dir.0).unwrap();
    let mut c = Conversation::new(library, RecordingRunner::new());
    let sorry = say(&mut c, "frobnicate the widget").await;
    assert!(
        sorry[0].contains("`frobnicate` is not a verb I know"),
        "{sorry:?}"
    );
    assert!(
        sorry[0].ends_with("say \"teach the verb frobnicate\"."),
        "{sorry:?}"
    );
    assert_eq!(
        say(&mut c, "teach the verb frobnicate").await,
        ["Ok, `frobnicate` is a verb now."]
    );
    assert_eq!(
        say(&mut c, "place is a verb").await,
        ["I know the verb `place` already."]
    );
    assert_eq!(
        say(&mut c, "frobnicate the widget").await,
        ["Ok, frobnicate the widget."]
    );
    let bad = say(&mut c, "teach the verb the").await;
    assert!(
        bad[0].starts_with("Sorry, `the` cannot be taught"),
        "{bad:?}"
    );
    // Opened again, the library still knows it.
    let (again, problems) = Library::open(&dir.0).unwrap();
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(again.taught_verbs().collect::<Vec<_>>(), ["frobnicate"]);
    assert!(again.is_empty(), "the verbs file is no task");
    let i = grove_dialogue::parse_instruction("frobnicate the cup", &again).unwrap();
    assert_eq!(i.tree.to_string(), "(FROBNICATE cup)");
}

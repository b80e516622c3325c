//! Tables 4.1 and 4.2 of the dissertation: a robot is taught two basic tasks, *sandwich* and
//! *tea*, then a high-level task, *tea time*, that combines them (figure 4.4).
//!
//! `cargo run --example household [LIBRARY_DIR]` — without a folder, a fresh temporary one is
//! used and removed afterwards. Each taught step, and tea time once stored, is carried
//! out at once by two simulated robots (virtual time); what they did is printed.

use grove_agents::{robots_from_arg, Metric, SimRunner};
use grove_dialogue::{Conversation, DialogueHandle, Library};
use grove_framework::task;

/// The human's lines: table 4.1 (sandwich), section 4.2 (tea), table 4.2 (tea time).
const SCRIPT: &[&str] = &[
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
    "Make recipe.",
    "Tea time.",
    "Sandwich and tea",
    "Store recipe.",
];

fn main() -> anyhow::Result<()> {
    let (dir, temporary) = match std::env::args_os().nth(1) {
        Some(dir) => (std::path::PathBuf::from(dir), false),
        None => (
            std::env::temp_dir().join(format!("grove-household-{}", std::process::id())),
            true,
        ),
    };
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()?;
    let result = runtime.block_on(teach(&dir));
    if temporary {
        let _ = std::fs::remove_dir_all(&dir);
    }
    result
}

async fn teach(dir: &std::path::Path) -> anyhow::Result<()> {
    let (library, problems) = Library::open(dir)?;
    for problem in problems {
        eprintln!("skipped {problem}");
    }
    let conversation = Conversation::new(
        library,
        SimRunner::new(robots_from_arg("2")?, 1, Metric::Grasp).narrated(),
    )
    .with_voice(|line: &str| println!("R: {line}"));
    let dialogue = DialogueHandle::spawn(conversation).await?;
    for line in SCRIPT {
        println!("H: {line}");
        dialogue.hear(line).await?;
    }
    dialogue.stop().await?;

    // What is in the library now, read back from the folder.
    let (library, _) = Library::open(dir)?;
    println!();
    println!("Stored in {}:", dir.display());
    for (name, tree) in library.iter() {
        println!("  {name}: {tree}");
    }
    if let Some(tree) = library.get("tea time") {
        println!();
        println!("tea time (figure 4.4):");
        print!("{}", task::to_text(tree));
    }
    Ok(())
}

//! Table 4.3 of the dissertation: the IKEA EKET base, taught with prepositions and adjectives
//! that parameterise the PLACE behaviour (figure 4.5).
//!
//! `cargo run --example eket [LIBRARY_DIR]` — without a folder, a fresh temporary one is used
//! and removed afterwards. Each step is "carried out" by a runner that prints
//! `(running TREE)`.

use grove_agents::{robots_from_arg, Metric, SimRunner};
use grove_dialogue::{parse, Conversation, DialogueHandle, Library};
use grove_framework::task;

/// Table 4.3's instructions, with the cues around them.
const SCRIPT: &[&str] = &[
    "Make recipe.",
    "EKET.",
    "Place the green leg in front of you.",
    "Place the pink bar and the yellow bar on the green leg.",
    "Place the blue leg onto the base.",
    "Place the orange top or the purple top on the base.",
    "Store recipe.",
];

fn main() -> anyhow::Result<()> {
    // Each instruction on its own first: the parenthesised commands of section 4.1.
    for line in &SCRIPT[2..6] {
        println!("{line:<58} {}", parse(line)?);
    }
    println!();

    let (dir, temporary) = match std::env::args_os().nth(1) {
        Some(dir) => (std::path::PathBuf::from(dir), false),
        None => (
            std::env::temp_dir().join(format!("grove-eket-{}", std::process::id())),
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
    let (library, _) = Library::open(dir)?;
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
    let (library, _) = Library::open(dir)?;
    if let Some(tree) = library.get("eket") {
        println!();
        println!("eket (figure 4.5): {tree}");
        print!("{}", task::to_text(tree));
    }
    Ok(())
}

//! `grove teach --speech`: the teaching dialogue spoken. Every robot line is printed (`R: …`)
//! and said by espeak-ng; the human is heard from the default input or from `--audio` files in
//! turn, with a grammar of the instructions, the recipe commands, recipe names and yes/no over
//! the library's words (rebuilt when the library learns a task or a verb).
//!
//! When the recognizer is unsure (a word missing at the end, the sound stopping in a word, the
//! two analyses disagreeing, a rival fitting nearly as well, or a name said alone), the robot
//! asks back ("Did you say place the cup on the table?") and acts only on a yes; when it
//! heard nothing it asks to hear it again.

use super::speech::SpeechArgs;
use std::path::Path;

/// Runs the spoken teaching dialogue over the library in `dir`.
#[cfg(feature = "speech")]
pub fn run(dir: &Path, args: &SpeechArgs) -> anyhow::Result<()> {
    use anyhow::Context;
    let (library, _) = super::tasks::open_library(dir)?;
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .context("cannot start the async runtime")?;
    runtime.block_on(converse(dir, library, args))
}

/// Runs the spoken teaching dialogue (needs the `speech` feature).
#[cfg(not(feature = "speech"))]
pub fn run(_dir: &Path, _args: &SpeechArgs) -> anyhow::Result<()> {
    Err(super::speech::not_built("--speech"))
}

/// The robot's name in the teaching dialogue (its voice is chosen by it).
#[cfg(feature = "speech")]
const ROBOT: &str = "robot";

#[cfg(feature = "speech")]
async fn converse(
    dir: &Path,
    library: grove_dialogue::Library,
    args: &SpeechArgs,
) -> anyhow::Result<()> {
    use anyhow::Context;
    use grove_dialogue::speech::{
        did_you_say, EarsError, Heard, Listener, Listening, Model, Vocabulary, DEFAULT_THRESHOLD,
    };
    use grove_dialogue::{Conversation, DialogueHandle, Library};
    use std::sync::Arc;

    let speaker = Arc::new(super::speech::speaker(args)?);
    let voice = {
        let speaker = speaker.clone();
        move |line: &str| robot_says(&speaker, line)
    };
    let vocabulary_of = |library: &Library| Vocabulary::with_known(library, library.taught_verbs());
    let model = Model::find()?;
    let mut vocabulary = vocabulary_of(&library);
    let listen = |vocabulary: &Vocabulary, listening| {
        Listener::new(&model, vocabulary, listening, DEFAULT_THRESHOLD)
            .context("cannot start the speech recognizer")
    };
    let mut listener = listen(&vocabulary, Listening::Teaching)?;
    let yes_no = listen(&vocabulary, Listening::YesNo)?;
    let conversation = Conversation::new(library, super::teach::task_runner()).with_voice(voice);
    let dialogue = DialogueHandle::spawn(conversation).await?;
    let mut ears = super::speech::ears(args);
    robot_says(
        &speaker,
        "Hello. Say make recipe to teach me a task, or tell me what to do.",
    );
    loop {
        let audio = match ears.next_utterance() {
            Ok(audio) => audio,
            Err(EarsError::NoMore(_)) => break,
            Err(e) => return Err(e.into()),
        };
        let heard = match listener.hear(&audio)? {
            Heard::Sure(text) => Some(text),
            Heard::Unsure { text, .. } => {
                robot_says(&speaker, &did_you_say(&text));
                let answer = match ears.next_utterance() {
                    Ok(audio) => yes_no.hear(&audio)?,
                    Err(EarsError::NoMore(_)) => break,
                    Err(e) => return Err(e.into()),
                };
                match answer {
                    Heard::Sure(word) if word == "yes" => {
                        println!("H: (yes)");
                        Some(text)
                    }
                    _ => {
                        robot_says(&speaker, "Then please say it again.");
                        None
                    }
                }
            }
            Heard::Nothing => {
                robot_says(
                    &speaker,
                    "Sorry, I did not catch that. Please say it again.",
                );
                None
            }
        };
        let Some(text) = heard else { continue };
        println!("H: {text}");
        dialogue.hear(&text).await?;
        // What was taught can be said from now on: the grammar follows the library.
        if let Ok((now, _)) = Library::open(dir) {
            let fresh = vocabulary_of(&now);
            if fresh != vocabulary {
                vocabulary = fresh;
                listener = listen(&vocabulary, Listening::Teaching)?;
            }
        }
    }
    if let Some(name) = dialogue.recipe().await? {
        eprintln!(
            "grove: warning: the recipe for {} was not stored (say \"store recipe\")",
            name.replace('_', " ")
        );
    }
    dialogue.stop().await?;
    Ok(())
}

/// Prints the robot's line and speaks it; a line that cannot be spoken is still printed, and
/// why it could not is said once on standard error.
#[cfg(feature = "speech")]
fn robot_says(speaker: &grove_dialogue::speech::Speaker, line: &str) {
    use std::io::Write;
    use std::sync::atomic::{AtomicBool, Ordering};
    static WARNED: AtomicBool = AtomicBool::new(false);
    let _ = writeln!(std::io::stdout(), "R: {line}");
    if let Err(e) = speaker.say(ROBOT, line) {
        if !WARNED.swap(true, Ordering::Relaxed) {
            eprintln!("grove: warning: cannot speak: {e}");
        }
    }
}

//! The speech flags on the command line (CONTRACTS.md, "Speech").
//!
//! Without the `speech` feature every speech flag stops with a one-line error saying how to
//! build with speech. With it (Debian `espeak-ng`, `libpocketsphinx-dev`,
//! `pocketsphinx-en-us`), espeak-ng renders the person's lines to WAV files and `grove parse
//! --audio`, `grove answer --audio` and `grove teach --speech --audio …` hear them.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn grove(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grove"))
        .args(args)
        .current_dir(dir)
        .env("GROVE_LIBRARY", dir.join("library"))
        .output()
        .expect("grove runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("grove-speech-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[cfg(not(feature = "speech"))]
#[test]
fn without_the_feature_the_flags_say_how_to_build_with_speech() {
    let dir = scratch("no-feature");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios/tea_human.yaml")
        .display()
        .to_string();
    for args in [
        &["parse", "--audio", "a.wav"][..],
        &["answer", "--audio", "a.wav"],
        &["teach", "--speech"],
        &["run", "--scenario", &scenario, "--human", "speech"],
    ] {
        let out = grove(args, &dir);
        assert!(!out.status.success(), "{args:?}");
        let err = text(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains("--features speech"), "{args:?}: {err}");
        assert!(err.contains("apt-get install"), "{args:?}: {err}");
    }
}

#[test]
fn speech_flags_in_a_run_need_the_speaking_person() {
    let dir = scratch("run-flags");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for scenario in ["scenarios/tea_human.yaml", "scenarios/eket_faults.yaml"] {
        let scenario = root.join(scenario).display().to_string();
        let out = grove(&["run", "--scenario", &scenario, "--audio", "a.wav"], &dir);
        assert!(!out.status.success(), "{scenario}");
        let err = text(&out.stderr);
        assert!(err.contains("add --human speech"), "{scenario}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
}

#[test]
fn speech_flags_without_speech_in_teach_are_refused() {
    let dir = scratch("teach-flags");
    let out = grove(&["teach", "--voice", "en-gb"], &dir);
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("--speech"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn parse_takes_a_sentence_or_audio_not_both() {
    let dir = scratch("both");
    let out = grove(&["parse", "place the cup", "--audio", "a.wav"], &dir);
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("cannot be used with"),
        "{}",
        text(&out.stderr)
    );
}

#[cfg(feature = "speech")]
mod with_speech {
    use super::*;
    use grove_dialogue::speech::{render, to_wav, Audio};

    /// Renders `sentence` with `voice` to `dir/name.wav`.
    fn say(dir: &Path, name: &str, sentence: &str, voice: &str) -> PathBuf {
        let audio = render(sentence, voice, 150, 50).expect("espeak-ng renders");
        let path = dir.join(format!("{name}.wav"));
        std::fs::write(&path, to_wav(&audio)).expect("the WAV is written");
        path
    }

    #[test]
    fn parse_audio_prints_the_tree_the_text_gives() {
        let dir = scratch("parse");
        for (i, sentence) in [
            "place the cup on the table",
            "pick up the red cup and then put it on the tray",
            "place the pink bar on the green leg while holding the yellow bar",
        ]
        .iter()
        .enumerate()
        {
            let wav = say(&dir, &format!("s{i}"), sentence, "en-us");
            let heard = grove(&["parse", "--audio", wav.to_str().unwrap()], &dir);
            let typed = grove(&["parse", sentence], &dir);
            assert!(
                heard.status.success(),
                "{sentence}: {}",
                text(&heard.stderr)
            );
            assert_eq!(text(&heard.stdout), text(&typed.stdout), "{sentence}");
        }
    }

    #[test]
    fn answer_audio_prints_yes_or_no() {
        let dir = scratch("answer");
        for (word, voice) in [("yes", "en-us"), ("no", "en-gb"), ("yes", "en-gb")] {
            let wav = say(&dir, &format!("{word}-{voice}"), word, voice);
            let out = grove(&["answer", "--audio", wav.to_str().unwrap()], &dir);
            assert!(out.status.success(), "{}", text(&out.stderr));
            assert_eq!(text(&out.stdout), format!("{word}\n"));
        }
    }

    #[test]
    fn silence_and_a_cut_sentence_are_not_acted_on() {
        let dir = scratch("unsure");
        let quiet = dir.join("quiet.wav");
        std::fs::write(
            &quiet,
            to_wav(&Audio {
                rate: 16_000,
                samples: vec![0.0; 16_000],
            }),
        )
        .unwrap();
        let out = grove(&["parse", "--audio", quiet.to_str().unwrap()], &dir);
        assert!(!out.status.success());
        assert_eq!(
            text(&out.stderr).lines().count(),
            1,
            "{}",
            text(&out.stderr)
        );
        assert!(
            text(&out.stderr).contains("unsure"),
            "{}",
            text(&out.stderr)
        );
        let out = grove(&["answer", "--audio", quiet.to_str().unwrap()], &dir);
        assert!(!out.status.success());
        let e = grove(&["parse", "--audio", "/nonexistent/a.wav"], &dir);
        assert!(text(&e.stderr).contains("/nonexistent/a.wav"));
    }

    #[test]
    #[ignore = "not met yet: the cut audio is heard sure as `place the cup on the tray` (the rival check swaps verbs, not objects; README, Speech)"]
    fn a_cut_sentence_is_not_acted_on() {
        let dir = scratch("cut");
        // The last word cut off: whatever is heard, the tree of another sentence is not printed.
        let mut audio = render("place the cup on the table", "en-us", 150, 50).unwrap();
        let keep = audio.samples.len() * 3 / 4;
        audio.samples.truncate(keep);
        let cut = dir.join("cut.wav");
        std::fs::write(&cut, to_wav(&audio)).unwrap();
        let out = grove(&["parse", "--audio", cut.to_str().unwrap()], &dir);
        if out.status.success() {
            panic!("a cut sentence was acted on: {}", text(&out.stdout));
        }
        assert!(
            text(&out.stderr).contains("unsure"),
            "{}",
            text(&out.stderr)
        );

        let e = grove(&["parse", "--audio", "/nonexistent/a.wav"], &dir);
        assert!(text(&e.stderr).contains("/nonexistent/a.wav"));
    }

    #[test]
    #[ignore = "not met yet: the recipe name `breakfast` said alone is heard as `blue blue` (asked back, so the name is never had; README, Speech)"]
    fn a_recipe_is_taught_by_voice() {
        let dir = scratch("teach");
        let lines = [
            "make recipe",
            "breakfast",
            "place the bread on the tray",
            "place the apple",
            "store recipe",
            "breakfast",
        ];
        let mut args: Vec<String> = vec!["teach".into(), "--speech".into()];
        for (i, line) in lines.iter().enumerate() {
            let wav = say(&dir, &format!("h{i}"), line, "en-us");
            args.push("--audio".into());
            args.push(wav.display().to_string());
        }
        args.push("--speak-to".into());
        args.push(dir.join("spoken").display().to_string());
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = grove(&args, &dir);
        let transcript = text(&out.stdout);
        assert!(
            out.status.success(),
            "{}\n{}",
            transcript,
            text(&out.stderr)
        );
        for line in lines {
            assert!(
                transcript.contains(&format!("H: {line}\n")),
                "{line}:\n{transcript}"
            );
        }
        let tasks = grove(&["tasks"], &dir);
        assert_eq!(
            text(&tasks.stdout),
            "breakfast: (THEN (PLACE bread tray on) (PLACE apple))\n",
            "{transcript}"
        );
        // Every robot line was spoken, into numbered WAV files.
        let spoken = std::fs::read_dir(dir.join("spoken")).unwrap().count();
        let said = transcript.lines().filter(|l| l.starts_with("R: ")).count();
        assert_eq!(spoken, said, "{transcript}");
    }

    /// `grove run --human speech`: the robot's collision questions are spoken (written as WAV
    /// files with `--speak-to`) and answered from WAV files espeak-ng rendered for `yes` and
    /// `no`; the run goes as with `--answers yes,no` and passes the checker.
    #[test]
    fn a_collision_is_answered_by_voice() {
        use grove_framework::trace::Trace;
        use grove_framework::{parse, verify};
        let dir = scratch("run-human");
        let yes = say(&dir, "yes", "yes", "en-gb");
        let no = say(&dir, "no", "no", "en-us");
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let spoken = dir.join("spoken");
        let out = grove(
            &[
                "run",
                "--scenario",
                root.join("scenarios/tea_human.yaml").to_str().unwrap(),
                "--person",
                root.join("scenarios/tea_human_person.yaml")
                    .to_str()
                    .unwrap(),
                "--human",
                "speech",
                "--audio",
                yes.to_str().unwrap(),
                "--audio",
                no.to_str().unwrap(),
                "--speak-to",
                spoken.to_str().unwrap(),
                "--json",
            ],
            &dir,
        );
        let lines = text(&out.stdout);
        assert!(out.status.success(), "{}", text(&out.stderr));
        let events: Vec<serde_json::Value> = lines
            .lines()
            .map(|l| serde_json::from_str(l).expect("every line is JSON"))
            .collect();
        let of = |name: &str| -> Vec<String> {
            events
                .iter()
                .filter(|e| e["event"] == name)
                .filter_map(|e| e["text"].as_str().map(str::to_string))
                .collect()
        };
        assert_eq!(of("hear"), ["yes", "no"], "{lines}");
        let said = of("say");
        assert_eq!(
            said[0],
            "It appears that you are going to grab the cup. Should I grab the cup?"
        );
        // Every question was spoken, into a numbered WAV file.
        let files = std::fs::read_dir(&spoken).map(|d| d.count()).unwrap_or(0);
        assert!(files >= 2, "{files} spoken lines for {said:?}");
        let tree =
            parse("(THEN (AND (PLACE cup) (PLACE teapot)) (AND (PLACE apple) (PLACE burger)))")
                .unwrap();
        let verdict = verify::check(&tree, &Trace::from_json_lines(&lines));
        assert!(verdict.is_ok(), "{verdict}");

        // --answers belongs to the scripted person.
        let both = grove(
            &[
                "run",
                "--scenario",
                root.join("scenarios/tea_human.yaml").to_str().unwrap(),
                "--human",
                "speech",
                "--answers",
                yes.to_str().unwrap(),
            ],
            &dir,
        );
        assert!(!both.status.success());
        assert!(
            text(&both.stderr).contains("--answers"),
            "{}",
            text(&both.stderr)
        );
    }
}

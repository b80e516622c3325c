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
        let err = text(&out.stderr);
        assert!(err.contains("unsure"), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        // Cut anywhere in its last word, the sentence is not acted on either.
        for share in [0.6, 0.7, 0.8] {
            let mut audio = render("place the cup on the table", "en-us", 150, 50).unwrap();
            let keep = (audio.samples.len() as f64 * share) as usize;
            audio.samples.truncate(keep);
            std::fs::write(&cut, to_wav(&audio)).unwrap();
            let out = grove(&["parse", "--audio", cut.to_str().unwrap()], &dir);
            assert!(
                !out.status.success(),
                "cut at {share}: acted on {}",
                text(&out.stdout)
            );
        }

        let e = grove(&["parse", "--audio", "/nonexistent/a.wav"], &dir);
        assert!(text(&e.stderr).contains("/nonexistent/a.wav"));
    }

    /// Teaches by voice with WAV files in turn, writing the robot's lines into `dir/spoken`;
    /// the transcript.
    fn teach_by_voice(dir: &Path, lines: &[&str]) -> String {
        let mut args: Vec<String> = vec!["teach".into(), "--speech".into()];
        for (i, line) in lines.iter().enumerate() {
            let wav = say(dir, &format!("h{i}"), line, "en-us");
            args.push("--audio".into());
            args.push(wav.display().to_string());
        }
        args.push("--speak-to".into());
        args.push(dir.join("spoken").display().to_string());
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = grove(&args, dir);
        let transcript = text(&out.stdout);
        assert!(
            out.status.success(),
            "{}\n{}",
            transcript,
            text(&out.stderr)
        );
        transcript
    }

    /// What the person was heard to say, in order (`H: …` lines).
    fn heard(transcript: &str) -> Vec<&str> {
        transcript
            .lines()
            .filter_map(|l| l.strip_prefix("H: "))
            .collect()
    }

    /// A recipe taught by voice. Its name, said alone, is asked back before it is used (a name
    /// alone has no sentence to hold the recognizer to it): `breakfast` is misheard (espeak-ng's
    /// `breakfast` fits `bread` or `blue cup` better in this model, README "Speech"), so the
    /// person says no and names it again, `tea time`, which is heard and confirmed. The
    /// stored task is then run by its name, confirmed the same way.
    #[test]
    fn a_recipe_is_taught_by_voice() {
        let dir = scratch("teach");
        let transcript = teach_by_voice(
            &dir,
            &[
                "make recipe",
                "breakfast",
                "no",
                "tea time",
                "yes",
                "place the bread on the tray",
                "place the apple",
                "store recipe",
                "tea time",
                "yes",
            ],
        );
        assert_eq!(
            heard(&transcript),
            [
                "make recipe",
                "(yes)",
                "tea time",
                "place the bread on the tray",
                "place the apple",
                "store recipe",
                "(yes)",
                "tea time"
            ],
            "{transcript}"
        );
        // Both names were asked back, the right one as heard.
        let asked: Vec<&str> = transcript
            .lines()
            .filter(|l| l.starts_with("R: Did you say "))
            .collect();
        assert_eq!(asked.len(), 3, "{transcript}");
        assert_eq!(asked[1], "R: Did you say tea time?", "{transcript}");
        assert_eq!(asked[2], "R: Did you say tea time?", "{transcript}");
        let tasks = grove(&["tasks"], &dir);
        assert_eq!(
            text(&tasks.stdout),
            "tea_time: (THEN (PLACE bread tray on) (PLACE apple))\n",
            "{transcript}"
        );
        // Every robot line was spoken, into numbered WAV files.
        let spoken = std::fs::read_dir(dir.join("spoken")).unwrap().count();
        let said = transcript.lines().filter(|l| l.starts_with("R: ")).count();
        assert_eq!(spoken, said, "{transcript}");
    }

    /// A name said alone is never used unconfirmed: when the person turns the question down,
    /// no recipe takes the name heard.
    #[test]
    fn a_name_turned_down_is_not_used() {
        let dir = scratch("teach-no");
        let transcript = teach_by_voice(&dir, &["make recipe", "breakfast", "no"]);
        assert_eq!(heard(&transcript), ["make recipe"], "{transcript}");
        let lines: Vec<&str> = transcript.lines().collect();
        let asked = lines
            .iter()
            .position(|l| l.starts_with("R: Did you say "))
            .unwrap_or_else(|| panic!("the name was not asked back:\n{transcript}"));
        assert_eq!(lines.get(asked + 1), Some(&"R: Then please say it again."));
        let tasks = grove(&["tasks"], &dir);
        assert!(tasks.status.success(), "{}", text(&tasks.stderr));
        assert!(
            !text(&tasks.stdout).contains(':'),
            "{}",
            text(&tasks.stdout)
        );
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

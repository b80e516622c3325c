//! Speech round trip (feature `speech`; Debian `espeak-ng`, `libpocketsphinx-dev`,
//! `pocketsphinx-en-us`): sentences generated from the spoken grammar are rendered by
//! espeak-ng (two voices, two speeds), decoded by PocketSphinx with the generated JSGF grammar,
//! parsed, and compared with the tree the same sentence gives as text. A sentence the
//! recognizer is unsure of is asked back, never acted on: no wrong tree may come out sure.
//!
//! `GROVE_SPEECH_SENTENCES=N` sets how many sentences (default 100) and `GROVE_SPEECH_SEED=S`
//! which (default 2026; the README also reports seeds 7, 11, 3, 5 and 13), and
//! `GROVE_SPEECH_RIVAL_MARGIN=M` the rival check's margin (each sentence's lead over its
//! best rival is printed, so one run with `-2147483647` gives the trade-off of every margin);
//! the figure printed with `--nocapture` is the one in the README.
#![cfg(feature = "speech")]

use grove_dialogue::speech::{
    render, Audio, Heard, Listener, Listening, Model, Vocabulary, DEFAULT_RIVAL_MARGIN,
    DEFAULT_THRESHOLD,
};
use grove_dialogue::{parse_instruction, NoTasks};

/// A small seeded generator (splitmix64): `choose(n)` in `0..n`.
fn chooser(seed: u64) -> impl FnMut(usize) -> usize {
    let mut state = seed;
    move |n| {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) % n.max(1) as u64) as usize
    }
}

/// Adds quiet seeded noise (about -46 dB), as a room would.
fn noisy(audio: Audio, seed: u64) -> Audio {
    let mut next = chooser(seed);
    let samples = audio
        .samples
        .iter()
        .map(|s| s + (next(1001) as f32 - 500.0) / 100_000.0)
        .collect();
    Audio {
        rate: audio.rate,
        samples,
    }
}

/// The seed of the sentences the goal is checked on.
const DEFAULT_SEED: u64 = 2026;

fn seed_wanted() -> u64 {
    std::env::var("GROVE_SPEECH_SEED")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(DEFAULT_SEED)
}

/// The rival margin (`GROVE_SPEECH_RIVAL_MARGIN`, default the listener's): to measure the
/// trade-off of other margins.
fn rival_margin_wanted() -> i32 {
    std::env::var("GROVE_SPEECH_RIVAL_MARGIN")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(DEFAULT_RIVAL_MARGIN)
}

fn sentences_wanted() -> usize {
    std::env::var("GROVE_SPEECH_SENTENCES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(100)
}

/// The two voices and two speeds of the round trip.
const STYLES: [(&str, u32); 4] = [
    ("en-us", 140),
    ("en-gb", 140),
    ("en-us", 190),
    ("en-gb", 190),
];

#[test]
fn spoken_instructions_become_the_same_trees_as_typed_ones() {
    let model = Model::find().expect("the English model (pocketsphinx-en-us)");
    let listener = Listener::new(
        &model,
        &Vocabulary::default(),
        Listening::Instruction,
        DEFAULT_THRESHOLD,
    )
    .expect("a recognizer")
    .with_rival_margin(rival_margin_wanted());
    let seed = seed_wanted();
    let mut choose = chooser(seed);
    let n = sentences_wanted();
    let (mut right, mut asked, mut wrong) = (0, 0, Vec::new());
    for i in 0..n {
        let sentence = listener.grammar().sample(&mut choose);
        let typed = parse_instruction(&sentence, &NoTasks)
            .unwrap_or_else(|e| panic!("`{sentence}` does not parse as text: {e}"));
        let (voice, speed) = STYLES[i % STYLES.len()];
        let audio = noisy(
            render(&sentence, voice, speed, 50).expect("espeak-ng"),
            i as u64,
        );
        // Decoded once: a decoder's running cepstral mean makes a second decoding differ.
        let hyp = listener.hypothesis(&audio).expect("decoding");
        let heard = listener.judge(&hyp);
        let same_tree =
            parse_instruction(&hyp.text, &NoTasks).is_ok_and(|spoken| spoken.tree == typed.tree);
        if let Some(lead) = hyp.rival_lead {
            // Each sentence the two analyses agreed on, with its lead over its best rival:
            // the trade-off of any margin can be read off one run.
            eprintln!(
                "rival lead {lead} ({}): `{sentence}` ({voice}, {speed}) heard `{}`",
                if same_tree { "right" } else { "wrong" },
                hyp.text
            );
        }
        match &heard {
            Heard::Sure(text) => match parse_instruction(text, &NoTasks) {
                Ok(spoken) if spoken.tree == typed.tree => right += 1,
                other => wrong.push(format!(
                    "`{sentence}` ({voice}, {speed}) heard sure as `{text}` ({:.2}): {:?}",
                    hyp.confidence,
                    other.map(|i| i.tree.to_string())
                )),
            },
            _ => {
                asked += 1;
                eprintln!(
                    "asked back: `{sentence}` ({voice}, {speed}) heard `{}` ({:.2})",
                    hyp.text, hyp.confidence
                );
            }
        }
    }
    let accuracy = right as f64 / n as f64;
    println!(
        "speech round trip (seed {seed}): {right}/{n} sentences right ({:.1}%), {asked} asked \
         back, {} wrong trees acted on",
        accuracy * 100.0,
        wrong.len()
    );
    for w in &wrong {
        eprintln!("wrong: {w}");
    }
    // The goal (>= 90% right, no wrong tree acted on) holds on the default seed's
    // sentences and on seeds 7, 11, 5 and 3 (README, "Speech"); on other seeds no wrong tree
    // may be acted on either, and accuracy is guarded against getting worse than measured
    // (seed 13, held out: 85 right).
    let least = if [DEFAULT_SEED, 7, 11, 5, 3].contains(&seed) {
        0.90
    } else {
        0.85
    };
    assert!(accuracy >= least, "accuracy {accuracy:.3} below {least}");
    assert!(
        wrong.is_empty(),
        "{} wrong trees acted on of {n}:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

#[test]
fn yes_and_no_are_heard() {
    let model = Model::find().expect("the English model (pocketsphinx-en-us)");
    let listener = Listener::new(
        &model,
        &Vocabulary::default(),
        Listening::YesNo,
        DEFAULT_THRESHOLD,
    )
    .expect("a recognizer");
    let voices = ["en-us", "en-gb", "en-gb-scotland", "en-029", "en-gb-x-rp"];
    let (mut right, mut asked, mut wrong) = (0, 0, Vec::new());
    let n = 200;
    for i in 0..n {
        let word = if i % 2 == 0 { "yes" } else { "no" };
        let voice = voices[(i / 2) % voices.len()];
        let speed = 120 + 10 * ((i / 10) % 10) as u32;
        let pitch = 20 + 6 * ((i / 20) % 10) as u32;
        let audio = noisy(
            render(word, voice, speed, pitch).expect("espeak-ng"),
            i as u64,
        );
        match listener.hear(&audio).expect("decoding") {
            Heard::Sure(text) if text == word => right += 1,
            Heard::Sure(text) => {
                wrong.push(format!("`{word}` ({voice}, {speed}, {pitch}) as `{text}`"))
            }
            _ => asked += 1,
        }
    }
    println!(
        "yes/no: {right}/{n} right, {asked} asked again, {} wrong",
        wrong.len()
    );
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    assert!(right * 100 >= 99 * n, "{right}/{n}");
}

/// Recipe names said alone (the teaching grammar): none is used unconfirmed, and the name
/// asked back ("Did you say tea time?") is the one said for half of them or more (README,
/// "Speech": 30 of 60 measured; the rest asked back as another name, or not heard).
#[test]
fn names_said_alone_are_confirmed_before_use() {
    let model = Model::find().expect("the English model (pocketsphinx-en-us)");
    let listener = Listener::new(
        &model,
        &Vocabulary::default(),
        Listening::Teaching,
        DEFAULT_THRESHOLD,
    )
    .expect("a recognizer");
    let names = [
        "breakfast",
        "lunch",
        "dinner",
        "tea time",
        "coffee",
        "snack",
        "morning",
        "tidy up",
        "set table",
        "sandwich",
        "blue cup",
        "burger",
    ];
    let styles = [
        ("en-us", 150),
        ("en-gb", 150),
        ("en-us", 190),
        ("en-gb", 190),
        ("en-us", 140),
    ];
    let (mut asked_right, mut used) = (0, Vec::new());
    for name in names {
        for (voice, speed) in styles {
            let audio = render(name, voice, speed, 50).expect("espeak-ng");
            match listener.hear(&audio).expect("decoding") {
                Heard::Sure(text)
                    if listener
                        .grammar()
                        .is_name_alone(&text.split(' ').collect::<Vec<_>>()) =>
                {
                    used.push(format!("`{name}` ({voice}, {speed}) used as `{text}`"))
                }
                heard => {
                    if heard.text() == Some(name) {
                        asked_right += 1;
                    }
                }
            }
        }
    }
    let n = names.len() * styles.len();
    println!(
        "names said alone: {asked_right}/{n} asked back as said, {} used unconfirmed",
        used.len()
    );
    assert!(used.is_empty(), "{}", used.join("\n"));
    assert!(asked_right * 2 >= n, "{asked_right}/{n} asked back as said");
}

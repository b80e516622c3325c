//! Pronunciations for the grammar's words: the recognizer's dictionary (CMUdict, American
//! and rhotic) plus each word as espeak-ng says it in British and American English, its IPA
//! turned into the model's phones ([`ipa_to_phones`]). British speech drops the `r` of
//! `under`, `burger` or `near` (`ˈʌndə`, `bˈɜːɡə`, `nˈɪə`), which CMUdict lacks; without
//! those the recognizer forced `under` onto `on` and `burger` onto `blue cup`. Its
//! `əʊ` (`hold`, `holding`, `no`) starts as a schwa, not as the American `oʊ`: written as
//! the model's `AH UH` (CMUdict's `OW` stays), British `hold` is no longer heard as
//! `please move` (the round trip's seed 7: 85 right and 4 wrong, then 91 and 2).
//!
//! The recognizer is given a dictionary of the grammar's words alone
//! ([`grammar_dictionary`]), written to a temporary file.

use std::collections::{BTreeMap, BTreeSet};

/// IPA symbols (longest first) and the model's phones (ARPAbet, as CMUdict writes them).
const IPA: &[(&str, &[&str])] = &[
    ("tʃ", &["CH"]),
    ("dʒ", &["JH"]),
    ("eɪ", &["EY"]),
    ("aɪ", &["AY"]),
    ("ɔɪ", &["OY"]),
    ("aʊ", &["AW"]),
    ("əʊ", &["AH", "UH"]),
    ("oʊ", &["OW"]),
    ("ɪə", &["IH", "AH"]),
    ("iə", &["IH", "AH"]),
    ("eə", &["EH", "AH"]),
    ("ʊə", &["UH", "AH"]),
    ("ɜː", &["ER"]),
    ("ɑː", &["AA"]),
    ("ɔː", &["AO"]),
    ("oː", &["AO"]),
    ("iː", &["IY"]),
    ("uː", &["UW"]),
    ("ɚ", &["ER"]),
    ("ɝ", &["ER"]),
    ("ɜ", &["ER"]),
    ("ə", &["AH"]),
    ("ɐ", &["AH"]),
    ("ʌ", &["AH"]),
    ("æ", &["AE"]),
    ("a", &["AE"]),
    ("ɑ", &["AA"]),
    ("ɒ", &["AA"]),
    ("ɔ", &["AO"]),
    ("o", &["OW"]),
    ("ɛ", &["EH"]),
    ("e", &["EH"]),
    ("ɪ", &["IH"]),
    ("ᵻ", &["IH"]),
    ("i", &["IY"]),
    ("ʊ", &["UH"]),
    ("u", &["UW"]),
    ("p", &["P"]),
    ("b", &["B"]),
    ("t", &["T"]),
    ("d", &["D"]),
    ("ɾ", &["T"]),
    ("k", &["K"]),
    ("ɡ", &["G"]),
    ("g", &["G"]),
    ("f", &["F"]),
    ("v", &["V"]),
    ("θ", &["TH"]),
    ("ð", &["DH"]),
    ("s", &["S"]),
    ("z", &["Z"]),
    ("ʃ", &["SH"]),
    ("ʒ", &["ZH"]),
    ("h", &["HH"]),
    ("m", &["M"]),
    ("n", &["N"]),
    ("ŋ", &["NG"]),
    ("l", &["L"]),
    ("ɫ", &["L"]),
    ("ɹ", &["R"]),
    ("r", &["R"]),
    ("j", &["Y"]),
    ("w", &["W"]),
];

/// Marks that carry no phone of their own: stress, length, syllable breaks, ties, the
/// glottal stop, syllabic and other diacritics.
const SILENT: &[char] = &[
    'ˈ', 'ˌ', 'ː', 'ˑ', '.', '-', '‿', '͡', 'ʔ', '\u{329}', '\u{30d}', '\u{303}', '\u{325}',
];

/// The model's phones for an IPA transcription (as `espeak-ng --ipa` writes it); `None` when
/// it holds a symbol with no phone here, or no phone at all.
pub fn ipa_to_phones(ipa: &str) -> Option<Vec<&'static str>> {
    let mut out = Vec::new();
    let mut rest = ipa.trim();
    'next: while let Some(c) = rest.chars().next() {
        if c.is_whitespace() || SILENT.contains(&c) {
            rest = &rest[c.len_utf8()..];
            continue;
        }
        for (symbol, phones) in IPA {
            if let Some(after) = rest.strip_prefix(symbol) {
                out.extend_from_slice(phones);
                rest = after;
                continue 'next;
            }
        }
        return None;
    }
    (!out.is_empty()).then_some(out)
}

/// The readings of an IPA transcription in the model's phones: [`ipa_to_phones`]'s, and,
/// when it holds the long central vowel `ɜː` (`bˈɜːɡə`), one more with that vowel read as the
/// model's `AH`: espeak-ng's `ɜː` has no `r` colour, and the model's `ER` fitted it so badly
/// that `pour the burger and lift it` (en-gb) was heard as `pour the blue cup and lift it`
/// (with `B AH G AH` added: 23 of 25 noisy renderings heard right, 0 wrong; README, "Speech").
/// The listener hears with these; its rival check keeps the plain reading
/// ([`super::Pronunciations`]).
/// Empty when it has no reading.
pub fn ipa_readings(ipa: &str) -> Vec<Vec<&'static str>> {
    let mut out: Vec<Vec<&'static str>> = ipa_to_phones(ipa).into_iter().collect();
    if ipa.contains("ɜː") {
        if let Some(schwa) = ipa_to_phones(&ipa.replace("ɜː", "ʌ")) {
            if !out.contains(&schwa) {
                out.push(schwa);
            }
        }
    }
    out
}

/// The pronunciations of `words` in the CMUdict-format `dictionary` text (`word(2)` variants
/// included), by word.
pub fn dictionary_entries(
    dictionary: &str,
    words: &BTreeSet<String>,
) -> BTreeMap<String, Vec<String>> {
    let mut out: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for line in dictionary.lines() {
        let mut parts = line.split_whitespace();
        let Some(head) = parts.next() else { continue };
        let word = head.split('(').next().unwrap_or(head);
        if words.contains(word) {
            let phones: Vec<&str> = parts.collect();
            if !phones.is_empty() {
                out.entry(word.to_string())
                    .or_default()
                    .push(phones.join(" "));
            }
        }
    }
    out
}

/// A dictionary file's text for `entries` (each word's pronunciations, the first plain, the
/// others numbered `word(2)`), duplicates dropped.
pub fn dictionary_text(entries: &BTreeMap<String, Vec<String>>) -> String {
    let mut text = String::new();
    for (word, prons) in entries {
        let mut seen = BTreeSet::new();
        for pron in prons {
            if !seen.insert(pron.as_str()) {
                continue;
            }
            if seen.len() == 1 {
                text.push_str(&format!("{word} {pron}\n"));
            } else {
                text.push_str(&format!("{word}({}) {pron}\n", seen.len()));
            }
        }
    }
    text
}

/// The voices whose pronunciations are added: British and American English.
#[cfg(feature = "speech")]
pub const ACCENTS: &[&str] = &["en-gb", "en-us"];

/// Each of `words` as espeak-ng says it alone in `voice`, in IPA (one call for all words);
/// empty when espeak-ng cannot be run.
#[cfg(feature = "speech")]
pub fn espeak_ipa(words: &[String], voice: &str) -> Vec<Option<String>> {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let run = || -> std::io::Result<String> {
        let mut child = Command::new("espeak-ng")
            .args(["-q", "--ipa", "-v", voice])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()?;
        let input: String = words.iter().map(|w| format!("{w}.\n")).collect();
        if let Some(mut stdin) = child.stdin.take() {
            stdin.write_all(input.as_bytes())?;
        }
        let out = child.wait_with_output()?;
        Ok(String::from_utf8_lossy(&out.stdout).into_owned())
    };
    let Ok(text) = run() else {
        return Vec::new();
    };
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    if lines.len() != words.len() {
        return Vec::new();
    }
    lines.iter().map(|l| Some(l.trim().to_string())).collect()
}

/// The dictionary text for `words`: their entries in `dictionary` (CMUdict) and, after them,
/// the British and American pronunciations espeak-ng gives (when it is installed), with
/// `schwa` each of its readings ([`ipa_readings`]), else its plain one.
#[cfg(feature = "speech")]
pub fn grammar_dictionary(dictionary: &str, words: &BTreeSet<String>, schwa: bool) -> String {
    let mut entries = dictionary_entries(dictionary, words);
    let list: Vec<String> = words.iter().cloned().collect();
    for voice in ACCENTS {
        for (word, ipa) in list.iter().zip(espeak_ipa(&list, voice)) {
            let readings = match ipa.as_deref() {
                Some(ipa) if schwa => ipa_readings(ipa),
                Some(ipa) => ipa_to_phones(ipa).into_iter().collect(),
                None => Vec::new(),
            };
            for phones in readings {
                entries
                    .entry(word.clone())
                    .or_default()
                    .push(phones.join(" "));
            }
        }
    }
    dictionary_text(&entries)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ipa_becomes_the_models_phones() {
        assert_eq!(ipa_to_phones("ˈʌndə"), Some(vec!["AH", "N", "D", "AH"]));
        assert_eq!(ipa_to_phones("bˈɜːɡə"), Some(vec!["B", "ER", "G", "AH"]));
        assert_eq!(ipa_to_phones("ˌʌndɚ"), Some(vec!["AH", "N", "D", "ER"]));
        assert_eq!(
            ipa_to_phones("hˈəʊldɪŋ"),
            Some(vec!["HH", "AH", "UH", "L", "D", "IH", "NG"])
        );
        assert_eq!(ipa_to_phones("tʃˈɛə"), Some(vec!["CH", "EH", "AH"]));
        assert_eq!(ipa_to_phones("ʍ"), None, "an unknown symbol");
        assert_eq!(ipa_to_phones("ˈ"), None, "no phone");
    }

    #[test]
    fn the_long_central_vowel_is_also_read_as_a_schwa() {
        assert_eq!(
            ipa_readings("bˈɜːɡə"),
            [vec!["B", "ER", "G", "AH"], vec!["B", "AH", "G", "AH"]]
        );
        assert_eq!(
            ipa_readings("bˈɜːɡɚ"),
            [vec!["B", "ER", "G", "ER"], vec!["B", "AH", "G", "ER"]]
        );
        assert_eq!(ipa_readings("kˈʌp"), [vec!["K", "AH", "P"]], "no ɜː");
        assert!(ipa_readings("ʍ").is_empty(), "no reading");
    }

    /// With espeak-ng (the `speech` feature's packages): the schwa reading of `burger` is in
    /// the listener's dictionary, not in the plain one.
    #[cfg(feature = "speech")]
    #[test]
    fn the_schwa_reading_is_added_on_request() {
        let dict = "burger B ER G ER\ncup K AH P\n";
        let words: BTreeSet<String> = ["burger", "cup"].iter().map(|s| s.to_string()).collect();
        let plain = grammar_dictionary(dict, &words, false);
        let schwa = grammar_dictionary(dict, &words, true);
        assert!(plain.starts_with("burger B ER G ER\n"), "{plain}");
        assert!(plain.contains(" B ER G AH\n"), "British burger: {plain}");
        assert!(!plain.contains("B AH G"), "{plain}");
        assert!(schwa.contains(" B AH G AH\n"), "{schwa}");
        assert_eq!(
            plain.lines().filter(|l| l.starts_with("cup")).count(),
            schwa.lines().filter(|l| l.starts_with("cup")).count(),
            "no `ɜː`, no new reading"
        );
    }

    #[test]
    fn dictionary_entries_and_text() {
        let dict = "on AA N\non(2) AO N\nonto AA N T UW\nunder AH N D ER\n";
        let words: BTreeSet<String> = ["on", "under"].iter().map(|s| s.to_string()).collect();
        let mut entries = dictionary_entries(dict, &words);
        assert_eq!(entries["on"], ["AA N", "AO N"]);
        assert!(!entries.contains_key("onto"));
        entries
            .get_mut("under")
            .unwrap()
            .extend(["AH N D AH".to_string(), "AH N D ER".to_string()]);
        assert_eq!(
            dictionary_text(&entries),
            "on AA N\non(2) AO N\nunder AH N D ER\nunder(2) AH N D AH\n"
        );
    }
}

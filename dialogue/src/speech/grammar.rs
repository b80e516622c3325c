//! The spoken grammar: the instructions the recognizer may hear, generated from the instruction
//! grammar's sentence shapes and a [`Vocabulary`], written out as JSGF for PocketSphinx and
//! also kept here, so a heard word sequence can be checked for being a *whole* sentence
//! ([`SpokenGrammar::accepts`]: the recognizer falls back to a partial path when no path
//! reaches the end, e.g. when a short last word was not heard) and sentences can be generated
//! for tests ([`SpokenGrammar::sample`]).
//!
//! ```text
//! instruction := [please] step [conj later-step] [while holding object]
//! step        := verb object [preposition target] | task-name
//! later-step  := verb (object | it) [preposition target] | task-name
//! conj        := and | or | and then   (`then` alone was heard as `and` too often)
//! object      := the thing          target := object | you | me
//! ```
//!
//! Teaching adds yes/no, the recipe commands and a recipe's name said alone:
//! `name := name-word [name-word] | thing` (`tea time`, `sandwich`).
//!
//! Every sentence it generates is one the instruction parser reads (tested), so a heard
//! sentence becomes the same tree as the typed one.

use super::Vocabulary;
use std::collections::BTreeMap;
use std::fmt::Write;

/// What a listener is waiting for, which decides the grammar.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Listening {
    /// One instruction (`grove parse --audio`).
    Instruction,
    /// `yes` or `no` (`grove answer --audio`, the person's answers in a run).
    YesNo,
    /// Anything the teaching dialogue takes: instructions, task names, a recipe's name, the
    /// recipe commands (`make recipe`, `store recipe`, …) and yes/no.
    Teaching,
}

/// One right-hand side of the grammar.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Expr {
    /// One word.
    Word(String),
    /// In order.
    Seq(Vec<Expr>),
    /// One of.
    Alt(Vec<Expr>),
    /// Present or not.
    Opt(Box<Expr>),
    /// Another rule by name.
    Rule(&'static str),
}

impl Expr {
    /// A phrase of words separated by spaces (`in front of`).
    fn phrase(text: &str) -> Expr {
        let words: Vec<Expr> = text.split(' ').map(|w| Expr::Word(w.to_string())).collect();
        match <[Expr; 1]>::try_from(words) {
            Ok([one]) => one,
            Err(words) => Expr::Seq(words),
        }
    }

    /// One of the phrases (`cup | pink bar`).
    fn phrases<'a>(texts: impl IntoIterator<Item = &'a String>) -> Expr {
        Expr::Alt(texts.into_iter().map(|t| Expr::phrase(t)).collect())
    }

    fn seq(parts: impl IntoIterator<Item = Expr>) -> Expr {
        Expr::Seq(parts.into_iter().collect())
    }

    fn opt(e: Expr) -> Expr {
        Expr::Opt(Box::new(e))
    }

    fn word(w: &str) -> Expr {
        Expr::Word(w.to_string())
    }
}

/// The recipe commands of the teaching dialogue, one phrase of each.
const TEACHING_COMMANDS: &[&str] = &[
    "make recipe",
    "store recipe",
    "cancel recipe",
    "undo",
    "list recipes",
];

/// The rule of a recipe's name said alone (teaching).
const NAME_RULE: &str = "name";
/// The rule of the stored tasks' names.
const TASK_RULE: &str = "task";

/// A grammar of what may be said, with its JSGF text.
#[derive(Clone, Debug)]
pub struct SpokenGrammar {
    rules: BTreeMap<&'static str, Expr>,
    top: &'static str,
}

impl SpokenGrammar {
    /// The grammar for `listening`, over the words of `vocabulary`. Empty word lists are left
    /// out (no stored task: no task-name step).
    pub fn new(vocabulary: &Vocabulary, listening: Listening) -> SpokenGrammar {
        let mut rules = BTreeMap::new();
        rules.insert(
            "yes_no",
            Expr::Alt(vec![Expr::word("yes"), Expr::word("no")]),
        );
        let top = match listening {
            Listening::YesNo => "yes_no",
            Listening::Instruction => {
                instruction_rules(vocabulary, &mut rules);
                "instruction"
            }
            Listening::Teaching => {
                instruction_rules(vocabulary, &mut rules);
                let mut alts = vec![Expr::Rule("instruction"), Expr::Rule("yes_no")];
                alts.extend(TEACHING_COMMANDS.iter().map(|c| Expr::phrase(c)));
                // A recipe's name: one or two name words (`tea time`), or one whole object
                // (`sandwich`, `blue cup`). Not any two objects' words: that free loop heard
                // `breakfast` as `blue blue` and `lunch` as `bar lid` (README, "Speech").
                let mut names = vec![Expr::Rule("thing")];
                if !vocabulary.name_words.is_empty() {
                    rules.insert("name_word", Expr::phrases(&vocabulary.name_words));
                    names.insert(
                        0,
                        Expr::seq([Expr::Rule("name_word"), Expr::opt(Expr::Rule("name_word"))]),
                    );
                }
                rules.insert(NAME_RULE, Expr::Alt(names));
                alts.push(Expr::Rule(NAME_RULE));
                rules.insert("utterance", Expr::Alt(alts));
                "utterance"
            }
        };
        SpokenGrammar { rules, top }
    }

    /// The grammar as JSGF text, its public rule `<utterance>`.
    pub fn to_jsgf(&self) -> String {
        let mut out = String::from("#JSGF V1.0;\n\ngrammar grove;\n\n");
        let _ = writeln!(out, "public <utterance> = <{}>;", self.top);
        for (name, expr) in &self.rules {
            if *name == "utterance" {
                let _ = writeln!(out, "<{name}_> = {};", jsgf(expr));
            } else {
                let _ = writeln!(out, "<{name}> = {};", jsgf(expr));
            }
        }
        // The public rule is always `<utterance>`; when the top rule is itself called that,
        // its body was written as `<utterance_>`.
        if self.top == "utterance" {
            out = out.replacen(
                "public <utterance> = <utterance>;",
                "public <utterance> = <utterance_>;",
                1,
            );
        }
        out
    }

    /// Whether `words` is a whole sentence of the grammar (not a prefix of one).
    pub fn accepts(&self, words: &[&str]) -> bool {
        self.ends(&Expr::Rule(self.top), words, 0)
            .contains(&words.len())
    }

    /// Whether `words` is a name said alone: a recipe's name (`tea time`, `sandwich`) or a
    /// stored task's name, and nothing else. Such an utterance is confirmed before it is
    /// used ([`super::Doubt::NameAlone`]): a name alone has no sentence around it to hold the
    /// recognizer to it (README, "Speech").
    pub fn is_name_alone(&self, words: &[&str]) -> bool {
        !words.is_empty()
            && [NAME_RULE, TASK_RULE].into_iter().any(|rule| {
                self.rules.contains_key(rule)
                    && self
                        .ends(&Expr::Rule(rule), words, 0)
                        .contains(&words.len())
            })
    }

    /// The whole sentences of the grammar that differ from `words` in one phrase of `rule`
    /// (`verb`) put in place of another phrase of it for which `close(said, other)` holds:
    /// `hold the cup` gives `move the cup`, `put the cup`, … The rivals a recognizer could
    /// have confused the sentence with, sorted, `words` itself not among them.
    pub fn rivals(
        &self,
        words: &[&str],
        rule: &str,
        close: &dyn Fn(&[String], &[String]) -> bool,
    ) -> Vec<String> {
        let mut out = Vec::new();
        let phrases = self.phrases_of(rule);
        for start in 0..words.len() {
            let from = &words[start..];
            let starts =
                |p: &&Vec<String>| p.len() <= from.len() && p.iter().zip(from).all(|(a, b)| a == b);
            for said in phrases.iter().filter(starts) {
                for other in phrases.iter().filter(|p| *p != said && close(said, p)) {
                    let mut rival: Vec<&str> = words[..start].to_vec();
                    rival.extend(other.iter().map(String::as_str));
                    rival.extend_from_slice(&words[start + said.len()..]);
                    if rival != words && self.accepts(&rival) {
                        out.push(rival.join(" "));
                    }
                }
            }
        }
        out.sort();
        out.dedup();
        out
    }

    /// The phrases of `rule`, a rule made of a choice of phrases (`verb`: `place`, `pick up`,
    /// …), each as its words; empty for another rule, or one the grammar does not hold.
    pub fn phrases(&self, rule: &str) -> Vec<Vec<String>> {
        self.phrases_of(rule)
    }

    /// The phrases (each its words) a rule made of a choice of phrases offers; empty for
    /// another rule, or one the grammar does not hold.
    fn phrases_of(&self, rule: &str) -> Vec<Vec<String>> {
        let Some(Expr::Alt(alternatives)) = self.rules.get(rule) else {
            return Vec::new();
        };
        alternatives
            .iter()
            .filter_map(|e| match e {
                Expr::Word(w) => Some(vec![w.clone()]),
                Expr::Seq(parts) => parts
                    .iter()
                    .map(|p| match p {
                        Expr::Word(w) => Some(w.clone()),
                        _ => None,
                    })
                    .collect(),
                _ => None,
            })
            .collect()
    }

    /// Every word the grammar uses, sorted (each must be in the recognizer's dictionary).
    pub fn words(&self) -> Vec<String> {
        fn collect(e: &Expr, out: &mut Vec<String>) {
            match e {
                Expr::Word(w) => out.push(w.clone()),
                Expr::Seq(v) | Expr::Alt(v) => v.iter().for_each(|e| collect(e, out)),
                Expr::Opt(e) => collect(e, out),
                Expr::Rule(_) => {}
            }
        }
        let mut out = Vec::new();
        self.rules.values().for_each(|e| collect(e, &mut out));
        out.sort();
        out.dedup();
        out
    }

    /// A random sentence of the grammar; `choose(n)` picks one of `n` choices (`0..n`), so a
    /// seeded generator gives the same sentences every time.
    pub fn sample(&self, choose: &mut dyn FnMut(usize) -> usize) -> String {
        let mut words = Vec::new();
        self.expand(&Expr::Rule(self.top), choose, &mut words);
        words.join(" ")
    }

    fn expand(&self, e: &Expr, choose: &mut dyn FnMut(usize) -> usize, out: &mut Vec<String>) {
        match e {
            Expr::Word(w) => out.push(w.clone()),
            Expr::Seq(v) => v.iter().for_each(|e| self.expand(e, choose, out)),
            Expr::Alt(v) if !v.is_empty() => {
                let i = choose(v.len()).min(v.len() - 1);
                self.expand(&v[i], choose, out)
            }
            Expr::Alt(_) => {}
            Expr::Opt(e) => {
                if choose(2) == 1 {
                    self.expand(e, choose, out)
                }
            }
            Expr::Rule(name) => {
                if let Some(e) = self.rules.get(name) {
                    self.expand(e, choose, out)
                }
            }
        }
    }

    /// The positions where `e` can end when it starts at `start` of `words`.
    fn ends(&self, e: &Expr, words: &[&str], start: usize) -> Vec<usize> {
        let mut out = match e {
            Expr::Word(w) => {
                if words.get(start) == Some(&w.as_str()) {
                    vec![start + 1]
                } else {
                    vec![]
                }
            }
            Expr::Seq(parts) => parts.iter().fold(vec![start], |at, part| {
                let mut next: Vec<usize> = at
                    .into_iter()
                    .flat_map(|s| self.ends(part, words, s))
                    .collect();
                next.sort_unstable();
                next.dedup();
                next
            }),
            Expr::Alt(v) => v.iter().flat_map(|e| self.ends(e, words, start)).collect(),
            Expr::Opt(e) => {
                let mut v = self.ends(e, words, start);
                v.push(start);
                v
            }
            Expr::Rule(name) => self
                .rules
                .get(name)
                .map_or_else(Vec::new, |e| self.ends(e, words, start)),
        };
        out.sort_unstable();
        out.dedup();
        out
    }
}

/// A JSGF grammar whose sentences are exactly `sentences` (each words separated by single
/// spaces), its public rule `<utterance>`: to score a few sentences against one sound.
pub fn sentences_jsgf(sentences: &[String]) -> String {
    format!(
        "#JSGF V1.0;\n\ngrammar rivals;\n\npublic <utterance> = {};\n",
        sentences
            .iter()
            .map(|s| format!("( {s} )"))
            .collect::<Vec<_>>()
            .join(" | ")
    )
}

/// The rules of an instruction (see the module documentation).
fn instruction_rules(v: &Vocabulary, rules: &mut BTreeMap<&'static str, Expr>) {
    use Expr::Rule;
    rules.insert("thing", Expr::phrases(&v.objects));
    rules.insert("object", Expr::seq([Expr::word("the"), Rule("thing")]));
    rules.insert(
        "target",
        Expr::Alt(vec![Rule("object"), Expr::word("you"), Expr::word("me")]),
    );
    rules.insert("preposition", Expr::phrases(&v.prepositions));
    rules.insert("verb", Expr::phrases(&v.verbs));
    let place = Expr::opt(Expr::seq([Rule("preposition"), Rule("target")]));
    let mut step = vec![Expr::seq([Rule("verb"), Rule("object"), place.clone()])];
    let mut later = vec![Expr::seq([
        Rule("verb"),
        Expr::Alt(vec![Rule("object"), Expr::word("it")]),
        place,
    ])];
    let verb_step = step[0].clone();
    rules.insert("verb_step", verb_step);
    // After a task name, `it` has nothing to refer to: a task name is followed by a step.
    let mut first = vec![Expr::seq([
        Rule("verb_step"),
        Expr::opt(Expr::seq([Rule("conjunction"), Rule("later_step")])),
    ])];
    if !v.tasks.is_empty() {
        rules.insert(TASK_RULE, Expr::phrases(&v.tasks));
        step.push(Rule(TASK_RULE));
        later.push(Rule(TASK_RULE));
        first.push(Expr::seq([
            Rule(TASK_RULE),
            Expr::opt(Expr::seq([Rule("conjunction"), Rule("step")])),
        ]));
    }
    rules.insert("step", Expr::Alt(step));
    rules.insert("later_step", Expr::Alt(later));
    rules.insert(
        "conjunction",
        Expr::Alt(vec![
            Expr::word("and"),
            Expr::word("or"),
            Expr::phrase("and then"),
        ]),
    );
    rules.insert(
        "instruction",
        Expr::seq([
            Expr::opt(Expr::word("please")),
            Expr::Alt(first),
            Expr::opt(Expr::seq([
                Expr::word("while"),
                Expr::word("holding"),
                Rule("object"),
            ])),
        ]),
    );
}

/// One expression in JSGF notation.
fn jsgf(e: &Expr) -> String {
    match e {
        Expr::Word(w) => w.clone(),
        Expr::Seq(v) => v.iter().map(jsgf).collect::<Vec<_>>().join(" "),
        Expr::Alt(v) => format!("({})", v.iter().map(jsgf).collect::<Vec<_>>().join(" | ")),
        Expr::Opt(e) => format!("[{}]", jsgf(e)),
        Expr::Rule(name) => format!("<{name}>"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// A small seeded generator (splitmix64) for choosing.
    fn chooser(seed: u64) -> impl FnMut(usize) -> usize {
        let mut state = seed;
        move |n| {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) % n as u64) as usize
        }
    }

    fn known() -> BTreeMap<String, grove_framework::Tree> {
        let mut known = BTreeMap::new();
        known.insert(
            "tea_time".to_string(),
            crate::parse("place the cup then the teapot").unwrap(),
        );
        known
    }

    #[test]
    fn yes_no_takes_only_yes_and_no() {
        let g = SpokenGrammar::new(&Vocabulary::default(), Listening::YesNo);
        assert!(g.accepts(&["yes"]) && g.accepts(&["no"]));
        assert!(!g.accepts(&["yes", "no"]) && !g.accepts(&[]));
        assert_eq!(g.words(), ["no", "yes"]);
        assert!(g.to_jsgf().contains("public <utterance> = <yes_no>;"));
    }

    #[test]
    fn whole_sentences_are_accepted_and_cut_ones_are_not() {
        let g = SpokenGrammar::new(&Vocabulary::default(), Listening::Instruction);
        fn s(t: &str) -> Vec<&str> {
            t.split(' ').collect()
        }
        assert!(g.accepts(&s("place the cup on the table")));
        assert!(g.accepts(&s("pick up the red cup and put it on the tray")));
        assert!(g.accepts(&s(
            "place the pink bar on the green leg while holding the yellow bar"
        )));
        assert!(g.accepts(&s("put the cup in front of you and then place the sugar")));
        assert!(
            !g.accepts(&s("place the cup on the")),
            "the last word is missing"
        );
        assert!(!g.accepts(&s("place the cup on")));
        assert!(!g.accepts(&s("place it")), "no earlier step for `it`");
    }

    #[test]
    fn rivals_swap_one_phrase_of_a_rule_and_stay_whole_sentences() {
        let g = SpokenGrammar::new(&Vocabulary::default(), Listening::Instruction);
        let words = ["hold", "the", "cup", "and", "move", "it"];
        let any = |_: &[String], _: &[String]| true;
        let rivals = g.rivals(&words, "verb", &any);
        assert!(rivals.contains(&"move the cup and move it".to_string()));
        assert!(rivals.contains(&"hold the cup and put it".to_string()));
        assert!(rivals.contains(&"pick up the cup and move it".to_string()));
        assert!(!rivals.iter().any(|r| r == "hold the cup and move it"));
        // One swap at a time, and only into sentences of the grammar.
        assert!(!rivals.contains(&"move the cup and put it".to_string()));
        assert!(rivals
            .iter()
            .all(|r| g.accepts(&r.split(' ').collect::<Vec<_>>())));
        let verbs = Vocabulary::default().verbs.len();
        assert_eq!(rivals.len(), 2 * (verbs - 1));
        let conj = g.rivals(&words, "conjunction", &any);
        assert_eq!(
            conj,
            ["hold the cup and then move it", "hold the cup or move it"]
        );
        // Only the close ones.
        let short = |_: &[String], other: &[String]| other.len() == 1 && other[0].starts_with('p');
        let close = g.rivals(&words, "verb", &short);
        assert!(close.iter().all(|r| !r.contains("pick up")), "{close:?}");
        assert!(close.contains(&"push the cup and move it".to_string()));
        assert!(g.rivals(&words, "no such rule", &any).is_empty());
        assert_eq!(g.phrases("conjunction").len(), 3);
        let jsgf = sentences_jsgf(&rivals[..2]);
        assert!(jsgf.starts_with("#JSGF V1.0;"));
        assert!(jsgf.contains(&format!(
            "public <utterance> = ( {} ) | ( {} );",
            rivals[0], rivals[1]
        )));
    }

    #[test]
    fn every_generated_sentence_parses() {
        let known = known();
        let v = Vocabulary::with_known(&known, std::iter::empty());
        let g = SpokenGrammar::new(&v, Listening::Instruction);
        let mut choose = chooser(7);
        for _ in 0..2000 {
            let s = g.sample(&mut choose);
            let words: Vec<&str> = s.split(' ').collect();
            assert!(g.accepts(&words), "{s}");
            crate::parse_instruction(&s, &known)
                .unwrap_or_else(|e| panic!("`{s}` does not parse: {e}"));
        }
        let teaching = SpokenGrammar::new(&v, Listening::Teaching);
        let mut choose = chooser(8);
        for _ in 0..500 {
            let s = teaching.sample(&mut choose);
            assert!(teaching.accepts(&s.split(' ').collect::<Vec<_>>()), "{s}");
        }
        for s in [
            "make recipe",
            "yes",
            "tea time",
            "breakfast",
            "place the cup",
        ] {
            assert!(teaching.accepts(&s.split(' ').collect::<Vec<_>>()), "{s}");
        }
    }

    #[test]
    fn names_alone_are_name_words_or_one_object() {
        let v = Vocabulary::with_known(&known(), std::iter::empty());
        let teaching = SpokenGrammar::new(&v, Listening::Teaching);
        fn w(t: &str) -> Vec<&str> {
            t.split(' ').collect()
        }
        for name in ["tea time", "breakfast", "sandwich", "blue cup", "tidy up"] {
            assert!(teaching.accepts(&w(name)), "{name}");
            assert!(teaching.is_name_alone(&w(name)), "{name}");
        }
        // Two objects' words are no name (the free loop that heard `breakfast` as them).
        for not_a_name in ["blue blue", "bar lid", "teapot yellow", "cup cup"] {
            assert!(!teaching.accepts(&w(not_a_name)), "{not_a_name}");
            assert!(!teaching.is_name_alone(&w(not_a_name)), "{not_a_name}");
        }
        for said in [
            "place the cup",
            "make recipe",
            "yes",
            "tea time and place the cup",
        ] {
            assert!(teaching.accepts(&w(said)), "{said}");
            assert!(!teaching.is_name_alone(&w(said)), "{said}");
        }
        assert!(!teaching.is_name_alone(&[]));
        // A stored task said alone is a name alone when instructing too; other sentences not.
        let instruction = SpokenGrammar::new(&v, Listening::Instruction);
        assert!(instruction.is_name_alone(&w("tea time")));
        assert!(
            !instruction.is_name_alone(&w("sandwich")),
            "no recipe names here"
        );
        assert!(!instruction.is_name_alone(&w("place the cup")));
        let none = SpokenGrammar::new(&Vocabulary::default(), Listening::Instruction);
        assert!(!none.is_name_alone(&w("tea time")), "no stored task");
    }

    #[test]
    fn jsgf_names_every_rule_once() {
        let v = Vocabulary::with_known(&known(), std::iter::empty());
        let text = SpokenGrammar::new(&v, Listening::Teaching).to_jsgf();
        assert!(text.starts_with("#JSGF V1.0;"));
        assert!(
            text.contains("public <utterance> = <utterance_>;"),
            "{text}"
        );
        assert!(text.contains("<task> = (tea time);"), "{text}");
        assert!(text.contains("<utterance_> = (<instruction> | <yes_no> | make recipe"));
        for rule in ["thing", "object", "step", "later_step", "instruction"] {
            assert_eq!(text.matches(&format!("\n<{rule}> =")).count(), 1, "{rule}");
        }
    }
}

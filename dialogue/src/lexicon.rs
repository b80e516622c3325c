//! The closed word classes of the instruction grammar: determiners, conjunctions, location
//! prepositions, particles, pronouns and the few words the grammar refuses.
//!
//! Verbs are the words of the verb lexicon ([`crate::verbs`], over a thousand action verbs
//! kept as data) and the verbs the user taught; adjectives and nouns are not listed: a word's
//! place in the noun phrase decides which it is. The short list of common verbs below helps
//! to tell a new clause from another object after a conjunction (`… then stack cups`).
//! Manner and time adverbs (`quickly`, `again`) are listed only to be refused, so that they
//! never end up as the name of an object.

use std::sync::OnceLock;

/// A fixed set of words, looked up by binary search (sorted on first use).
struct WordSet {
    words: &'static [&'static str],
    sorted: OnceLock<Vec<&'static str>>,
}

impl WordSet {
    const fn new(words: &'static [&'static str]) -> WordSet {
        WordSet {
            words,
            sorted: OnceLock::new(),
        }
    }

    fn contains(&self, word: &str) -> bool {
        self.sorted
            .get_or_init(|| {
                let mut v = self.words.to_vec();
                v.sort_unstable();
                v.dedup();
                v
            })
            .binary_search(&word)
            .is_ok()
    }
}

/// The first words of the prepositions, for a quick "not a preposition".
fn preposition_first_words() -> &'static [&'static str] {
    static FIRST: OnceLock<Vec<&'static str>> = OnceLock::new();
    FIRST.get_or_init(|| {
        let mut v: Vec<&'static str> = PREPOSITIONS
            .iter()
            .filter_map(|p| p.first().copied())
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    })
}

/// Words that open a noun phrase and are dropped from the object's name.
static DETERMINERS: WordSet = WordSet::new(&[
    "the", "a", "an", "this", "that", "these", "those", "my", "your", "his", "her", "its", "our",
    "their",
]);

/// Quantitative and distributive words, which section 4.3.2.2 does not handle.
static QUANTIFIERS: WordSet = WordSet::new(&[
    "some", "all", "each", "every", "any", "few", "many", "several", "most", "no", "none",
]);

/// Words that only mark a list (`either … or`, `both … and`) and are dropped.
static CORRELATIVES: WordSet = WordSet::new(&["either", "both"]);

/// Words glued to the adjective after them (`most fragile` → one adjective `most_fragile`).
static INTENSIFIERS: WordSet = WordSet::new(&["very", "more", "less", "least", "most"]);

/// Pronouns that would need the previous sentence to resolve.
static PRONOUNS: WordSet = WordSet::new(&["it", "them", "him", "they", "one", "ones"]);

/// Words that stand for the robot as a target or an object.
static ROBOT_WORDS: WordSet = WordSet::new(&["you", "me", "us"]);

/// Location prepositions: every one in section 4.3.2.3 and a few more multi-word ones, each as
/// its words. Longest first, so that matching tries `in front of` before `in`.
const PREPOSITIONS: &[&[&str]] = &[
    &["to", "the", "right", "of"],
    &["to", "the", "left", "of"],
    &["on", "the", "right", "of"],
    &["on", "the", "left", "of"],
    &["in", "front", "of"],
    &["in", "back", "of"],
    &["on", "top", "of"],
    &["as", "far", "as"],
    &["next", "to"],
    &["out", "of"],
    &["adjacent", "to"],
    &["ahead", "of"],
    &["as", "of"],
    &["other", "than"],
    &["outside", "of"],
    &["inside", "of"],
    &["close", "to"],
    &["near", "to"],
    &["away", "from"],
    &["far", "from"],
    &["with"],
    &["at"],
    &["from"],
    &["into"],
    &["during"],
    &["against"],
    &["among"],
    &["towards"],
    &["toward"],
    &["upon"],
    &["in"],
    &["on"],
    &["by"],
    &["over"],
    &["through"],
    &["of"],
    &["throughout"],
    &["to"],
    &["for"],
    &["about"],
    &["after"],
    &["under"],
    &["within"],
    &["aboard"],
    &["along"],
    &["across"],
    &["behind"],
    &["beyond"],
    &["but"],
    &["up"],
    &["out"],
    &["around"],
    &["down"],
    &["off"],
    &["above"],
    &["near"],
    &["below"],
    &["beside"],
    &["beneath"],
    &["inside"],
    &["onto"],
    &["opposite"],
    &["outside"],
    &["underneath"],
    &["unto"],
];

/// Words that may end a verb phrase as a particle (`pick the cup up`, `put the cup away`).
static SEPARABLE_PARTICLES: WordSet = WordSet::new(&["up", "down", "out", "off", "away", "back"]);

/// Common colour and size words: a sentence that starts with one has no verb (`red cup`).
static COMMON_ADJECTIVES: WordSet = WordSet::new(&[
    "red", "green", "blue", "yellow", "pink", "purple", "orange", "black", "white", "gray", "grey",
    "magenta", "cyan", "violet", "big", "bigger", "biggest", "small", "smaller", "smallest",
    "large", "larger", "largest", "tiny", "tall", "taller", "tallest", "little", "huge", "left",
    "right", "top", "bottom", "first", "second", "third", "last", "other", "next", "new", "old",
]);

/// Common imperative verbs of manipulation and movement (base forms). Not a limit on what the
/// parser takes: see the module documentation.
static COMMON_VERBS: WordSet = WordSet::new(&[
    "add", "align", "arrange", "assemble", "attach", "bake", "bend", "bring", "build", "carry",
    "catch", "chase", "check", "chop", "clean", "clear", "close", "collect", "combine", "connect",
    "cook", "cover", "cut", "deliver", "detach", "dip", "drag", "drop", "dry", "empty", "fetch",
    "fill", "find", "fit", "fix", "flip", "fold", "follow", "get", "give", "glue", "go", "grab",
    "grasp", "hand", "hang", "heat", "help", "hold", "insert", "join", "keep", "kick", "lay",
    "lean", "leave", "lift", "load", "lock", "look", "lower", "make", "mix", "mount", "move",
    "open", "pack", "paint", "pass", "peel", "pick", "pile", "place", "plug", "point", "polish",
    "position", "pour", "press", "pull", "push", "put", "raise", "reach", "release", "remove",
    "replace", "rinse", "roll", "rotate", "run", "scoop", "screw", "serve", "set", "shake",
    "shift", "show", "shut", "slice", "slide", "sort", "spin", "spread", "squeeze", "stack",
    "stir", "store", "take", "tap", "throw", "tie", "tighten", "tilt", "toss", "touch", "turn",
    "twist", "unload", "unlock", "unpack", "unscrew", "use", "wait", "walk", "wash", "wipe",
    "wrap", "bring", "sing", "string", "swing", "ring", "wring", "sling",
]);

/// Manner, time and place adverbs: never part of an object's name, never a verb. The grammar
/// refuses them where a noun or a verb should be (order words have their own rules).
static ADVERBS: WordSet = WordSet::new(&[
    "quickly",
    "slowly",
    "carefully",
    "gently",
    "softly",
    "firmly",
    "tightly",
    "loosely",
    "fast",
    "immediately",
    "again",
    "also",
    "too",
    "there",
    "here",
    "later",
    "soon",
    "first",
    "firstly",
    "finally",
    "lastly",
    "afterwards",
    "afterward",
    "now",
    "already",
    "still",
    "just",
    "always",
    "never",
    "sometimes",
    "often",
    "twice",
    "once",
    "together",
    "apart",
    "aside",
    "somewhere",
    "anywhere",
    "everywhere",
    "elsewhere",
    "properly",
    "neatly",
    "quietly",
    "safely",
    "securely",
    "steadily",
    "smoothly",
    "precisely",
    "exactly",
    "straight",
    "instead",
    "meanwhile",
    "please",
    "kindly",
    "thanks",
    "maybe",
    "perhaps",
    "really",
    "simply",
    "right_away",
    "asap",
    "before",
    "gingerly",
    "rapidly",
    "swiftly",
    "hastily",
    "eventually",
    "subsequently",
    "else",
]);

/// Verbs of motion along a path, for which `after` is a place (`chase the man after the car`,
/// `move the box after the table`, as section 4.3.2.3 lists it); after any other verb `after`
/// states the order (`place the cup after the sugar`).
static MOTION_VERBS: WordSet = WordSet::new(&[
    "move", "push", "pull", "chase", "follow", "run", "walk", "go", "drive", "roll", "slide",
    "drag", "carry", "steer", "guide", "lead", "fly", "swim", "race", "hurry", "trail", "come",
    "ride", "travel", "wheel", "tow", "haul", "shove", "kick", "throw", "toss",
]);

/// A conjunction of the grammar.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Conj {
    /// `and`.
    And,
    /// `or`.
    Or,
    /// `then`, `, then`, `and then`.
    Then,
    /// `while`.
    While,
    /// `before`: the left side is carried out first.
    Before,
    /// `after` (said as an order word): the right side is carried out first.
    After,
}

/// The conjunction a word is, if it is one.
pub(crate) fn conjunction(word: &str) -> Option<Conj> {
    match word {
        "and" => Some(Conj::And),
        "or" => Some(Conj::Or),
        "then" => Some(Conj::Then),
        "while" => Some(Conj::While),
        "before" => Some(Conj::Before),
        _ => None,
    }
}

/// Whether `word` is a determiner (dropped from the object's name).
pub(crate) fn is_determiner(word: &str) -> bool {
    DETERMINERS.contains(word)
}

/// Whether `word` is a quantity word the grammar refuses.
pub(crate) fn is_quantifier(word: &str) -> bool {
    QUANTIFIERS.contains(word)
}

/// Whether `word` only marks a list (`either`, `both`).
pub(crate) fn is_correlative(word: &str) -> bool {
    CORRELATIVES.contains(word)
}

/// Whether `word` glues to the adjective after it.
pub(crate) fn is_intensifier(word: &str) -> bool {
    INTENSIFIERS.contains(word)
}

/// Whether `word` is a pronoun the grammar cannot resolve.
pub(crate) fn is_pronoun(word: &str) -> bool {
    PRONOUNS.contains(word)
}

/// Whether `word` stands for the robot (`you`, `me`).
pub(crate) fn is_robot_word(word: &str) -> bool {
    ROBOT_WORDS.contains(word)
}

/// Whether `word` may end a verb phrase as a particle.
pub(crate) fn is_separable_particle(word: &str) -> bool {
    SEPARABLE_PARTICLES.contains(word)
}

/// Whether `word` is a common colour or size word.
pub(crate) fn is_common_adjective(word: &str) -> bool {
    COMMON_ADJECTIVES.contains(word)
}

/// Whether `word` is a common verb in its base form.
pub(crate) fn is_common_verb(word: &str) -> bool {
    COMMON_VERBS.contains(word)
}

/// Whether `word` is an adverb the grammar refuses where a noun or verb should be.
pub(crate) fn is_adverb(word: &str) -> bool {
    ADVERBS.contains(word)
}

/// Whether `verb` (the word, lower case) moves something along a path, so that `after` is a
/// place for it.
pub(crate) fn is_motion_verb(verb: &str) -> bool {
    MOTION_VERBS.contains(verb)
}

/// The longest location preposition that starts `words`, as the number of words it takes.
pub(crate) fn preposition_at(words: &[&str]) -> Option<usize> {
    let first = words.first()?;
    if preposition_first_words().binary_search(first).is_err() {
        return None;
    }
    PREPOSITIONS
        .iter()
        .find(|prep| words.len() >= prep.len() && words[..prep.len()] == prep[..])
        .map(|prep| prep.len())
}

/// Every location preposition, each as its words (for documentation and tests).
pub fn prepositions() -> impl Iterator<Item = &'static [&'static str]> {
    PREPOSITIONS.iter().copied()
}

/// Whether the word belongs to a closed class of the grammar (so it cannot be a verb).
pub(crate) fn is_function_word(word: &str) -> bool {
    conjunction(word).is_some()
        || is_determiner(word)
        || is_quantifier(word)
        || is_correlative(word)
        || is_pronoun(word)
        || is_robot_word(word)
        || is_adverb(word)
        || preposition_at(&[word]).is_some()
}

/// The base form of a verb said in its `-ing` form (`holding` → `hold`, `placing` → `place`,
/// `putting` → `put`); other words come back unchanged.
pub(crate) fn base_form(word: &str) -> String {
    let is_verb = |w: &str| is_common_verb(w) || crate::verbs::is_lexicon_verb(w);
    let chars: Vec<char> = word.chars().collect();
    if chars.len() <= 4 || !word.ends_with("ing") || is_verb(word) {
        return word.to_string();
    }
    let stem: String = chars[..chars.len() - 3].iter().collect();
    let stem_chars: Vec<char> = stem.chars().collect();
    let doubled = stem_chars.len() >= 2
        && stem_chars[stem_chars.len() - 1] == stem_chars[stem_chars.len() - 2]
        && !is_vowel(stem_chars[stem_chars.len() - 1]);
    let undoubled: String = stem_chars[..stem_chars.len() - 1].iter().collect();
    let with_e = format!("{stem}e");
    let last = stem_chars[stem_chars.len() - 1];
    if doubled && !matches!(last, 'l' | 's' | 'z' | 'f') && is_verb(&undoubled) {
        return undoubled;
    }
    if is_verb(&stem) {
        return stem;
    }
    if is_verb(&with_e) {
        return with_e;
    }
    if doubled && is_verb(&undoubled) {
        return undoubled;
    }
    // Not a verb we know: the regular spelling rules.
    if stem_chars.len() == 2 && last == 'y' {
        // tying → tie, lying → lie
        return format!("{}ie", stem_chars[0]);
    }
    if doubled && !matches!(last, 'l' | 's' | 'z' | 'f') {
        return undoubled;
    }
    if matches!(last, 'c' | 'v' | 'u') {
        return with_e;
    }
    if last == 'l'
        && stem_chars.len() >= 2
        && !is_vowel(stem_chars[stem_chars.len() - 2])
        && stem_chars[stem_chars.len() - 2] != 'l'
    {
        // stapling → staple, handling → handle (but filling → fill, above)
        return with_e;
    }
    let n = stem_chars.len();
    let cvc = n >= 2
        && !is_vowel(last)
        && !matches!(last, 'w' | 'x' | 'y')
        && is_vowel(stem_chars[n - 2])
        && (n == 2 || !is_vowel(stem_chars[n - 3]));
    let vowel_groups = stem_chars
        .iter()
        .zip(std::iter::once(&'b').chain(stem_chars.iter()))
        .filter(|(c, prev)| is_vowel(**c) && !is_vowel(**prev))
        .count();
    if cvc && vowel_groups == 1 && n <= 4 {
        return with_e;
    }
    stem
}

fn is_vowel(c: char) -> bool {
    matches!(c, 'a' | 'e' | 'i' | 'o' | 'u')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base_forms() {
        for (ing, base) in [
            ("holding", "hold"),
            ("placing", "place"),
            ("putting", "put"),
            ("setting", "set"),
            ("stacking", "stack"),
            ("carrying", "carry"),
            ("attaching", "attach"),
            ("moving", "move"),
            ("taking", "take"),
            ("adding", "add"),
            ("filling", "fill"),
            ("rotating", "rotate"),
            ("tying", "tie"),
            ("bringing", "bring"),
            ("opening", "open"),
            ("grabbing", "grab"),
            ("wiping", "wipe"),
            ("gluing", "glue"),
            ("stapling", "staple"),
            ("handling", "handle"),
            ("pulling", "pull"),
            ("spilling", "spill"),
            ("turning", "turn"),
        ] {
            assert_eq!(base_form(ing), base, "{ing}");
        }
        assert_eq!(base_form("bring"), "bring");
        assert_eq!(base_form("hold"), "hold");
    }

    #[test]
    fn longest_preposition_first() {
        assert_eq!(preposition_at(&["in", "front", "of", "you"]), Some(3));
        assert_eq!(preposition_at(&["in", "the", "box"]), Some(1));
        assert_eq!(preposition_at(&["to", "the", "right", "door"]), Some(1));
        assert_eq!(preposition_at(&["next", "cup"]), None);
        assert_eq!(preposition_at(&["cup"]), None);
    }
}

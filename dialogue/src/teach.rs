//! The teaching dialogue of tables 4.1 and 4.2, as a state machine: one human line in, the
//! robot's lines out.
//!
//! ```text
//! H: Make recipe.              R: Ok, make recipe. What is the name of the recipe?
//! H: Make sandwich.            R: Ok, recipe for sandwich. Please start with the instructions.
//! H: Place the left bread.     R: Ok, place the left bread.        (carried out at once)
//!                              R: What's the next step?
//! H: Store recipe.             R: Ok, recipe for sandwich is complete and stored.
//! ```
//!
//! * A *basic* step (behaviours only) is confirmed and carried out at once; a *high-level*
//!   step (one naming stored tasks, "sandwich and tea") is confirmed with "What else?" and the
//!   whole task is carried out after it is stored (section 4.2).
//! * "Store recipe" joins the steps under a THEN, in the order given (a single step stays
//!   itself), and stores the task in the [`Library`].
//! * Whatever the robot did not understand gets "Sorry, I did not understand: …" and a request
//!   to repeat; nothing taught so far is lost.
//! * Also understood: "undo" (drops the last step), "cancel recipe", "list recipes". Outside a
//!   recipe, an instruction or a stored task's name is carried out at once.
//! * Instructions take every phrasing the parser does (pronouns, order words, several
//!   sentences, fillers). When one is refused but a small change would make it clear, the
//!   robot asks back: "Did you mean: place the cup, then the sugar, then the tea?" — a list
//!   with no joint before its last item gets `then`s, a misspelt verb the lexicon verb one
//!   letter away. "yes" takes the suggestion, "no" asks to repeat.
//! * "teach the verb frobnicate" (or "frobnicate is a verb") adds a verb beyond the lexicon;
//!   the library keeps it.

use crate::error::{InstructionError, Problem};
use crate::grammar::parse_instruction;
use crate::library::{check_name, Library};
use crate::runner::TaskRunner;
use crate::verbs::nearest_verb;
use grove_framework::task::{Node, Tree};

/// Where the robot's lines go as they are said (before any task is carried out), e.g. a
/// terminal. Any `Fn(&str)` closure is one.
pub trait Voice: Send + Sync + 'static {
    /// Says one line.
    fn say(&self, line: &str);
}

impl<F: Fn(&str) + Send + Sync + 'static> Voice for F {
    fn say(&self, line: &str) {
        self(line)
    }
}

/// The phrases that start, store, cancel and undo a recipe, and list the stored ones.
const MAKE: &[&str] = &[
    "make recipe",
    "make a recipe",
    "make a new recipe",
    "new recipe",
    "start recipe",
    "start a recipe",
    "teach recipe",
];
const STORE: &[&str] = &[
    "store recipe",
    "store the recipe",
    "save recipe",
    "save the recipe",
];
const CANCEL: &[&str] = &["cancel recipe", "cancel the recipe", "forget recipe"];
const UNDO: &[&str] = &["undo", "undo that", "undo the last step", "scratch that"];
const LIST: &[&str] = &[
    "list recipes",
    "list the recipes",
    "what recipes do you know",
    "which recipes do you know",
];
/// Answers that take the robot's "Did you mean: …?" suggestion, and that turn it down.
const YES: &[&str] = &[
    "yes",
    "yes please",
    "yeah",
    "yep",
    "right",
    "correct",
    "exactly",
    "ok",
];
const NO: &[&str] = &["no", "nope", "no thanks", "wrong"];
/// Ways to teach a verb: before the word, and after it.
const VERB_PREFIXES: &[&str] = &["teach the verb ", "learn the verb ", "the verb "];
const VERB_SUFFIXES: &[&str] = &[" is a verb", " is an action"];
/// Words that may come before the name when the robot asks for it ("Make sandwich.").
const NAME_PREFIXES: &[&str] = &[
    "the name is ",
    "its name is ",
    "it is called ",
    "call it ",
    "name it ",
    "it is ",
    "it's ",
    "make ",
    "recipe for ",
    "a ",
    "the ",
];

/// What the dialogue is waiting for.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Phase {
    /// No recipe open.
    Idle,
    /// "What is the name of the recipe?"
    Naming,
    /// Taking the steps of the recipe `name`.
    Teaching { name: String, steps: Vec<Step> },
}

/// One taught step: what was said and its tree.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Step {
    said: String,
    tree: Tree,
    high_level: bool,
}

/// One teaching dialogue with its library and its runner.
pub struct Conversation<R: TaskRunner> {
    library: Library,
    runner: R,
    voice: Option<Box<dyn Voice>>,
    phase: Phase,
    /// The instruction the robot asked "Did you mean: …?" about, waiting for yes or no.
    suggestion: Option<String>,
}

impl<R: TaskRunner> Conversation<R> {
    /// A dialogue that stores tasks in `library` and carries them out with `runner`.
    pub fn new(library: Library, runner: R) -> Conversation<R> {
        Conversation {
            library,
            runner,
            voice: None,
            phase: Phase::Idle,
            suggestion: None,
        }
    }

    /// The same dialogue, also saying each robot line to `voice` as it is said.
    pub fn with_voice(mut self, voice: impl Voice) -> Conversation<R> {
        self.voice = Some(Box::new(voice));
        self
    }

    /// The library the dialogue stores tasks in.
    pub fn library(&self) -> &Library {
        &self.library
    }

    /// The runner the dialogue carries tasks out with.
    pub fn runner(&self) -> &R {
        &self.runner
    }

    /// The name of the recipe being taught, if one is.
    pub fn recipe(&self) -> Option<&str> {
        match &self.phase {
            Phase::Teaching { name, .. } => Some(name),
            _ => None,
        }
    }

    /// Hears one line of the human and answers it. Returns the robot's lines in order (an empty
    /// line gets no answer).
    pub async fn hear(&mut self, line: &str) -> Vec<String> {
        let mut said = clean(line);
        let mut out = Vec::new();
        if said.is_empty() {
            return out;
        }
        tracing::info!(human = %said, phase = self.phase_name(), "dialogue: heard");
        let key = said.to_lowercase();
        let key = key.trim_end_matches(['.', '!', '?', ',']).trim();
        if let Some(suggestion) = self.suggestion.take() {
            if YES.contains(&key) {
                said = suggestion;
            } else if NO.contains(&key) {
                self.say(&mut out, "Ok. Please repeat the instruction.".into());
                return out;
            }
        }
        let key = said.to_lowercase();
        let key = key.trim_end_matches(['.', '!', '?']).trim();
        if let Some(word) = verb_to_teach(key) {
            let line = match self.library.teach_verb(word) {
                Ok(true) => format!("Ok, `{word}` is a verb now."),
                Ok(false) => format!("I know the verb `{word}` already."),
                Err(e) => format!("Sorry, {e}."),
            };
            self.say(&mut out, line);
        } else if MAKE.contains(&key) {
            match &self.phase {
                Phase::Teaching { name, .. } => {
                    let line = format!(
                        "We are already making the recipe for {}. Say \"store recipe\" when it is \
                         done, or \"cancel recipe\".",
                        spoken(name)
                    );
                    self.say(&mut out, line);
                }
                _ => {
                    self.phase = Phase::Naming;
                    self.say(
                        &mut out,
                        "Ok, make recipe. What is the name of the recipe?".into(),
                    );
                }
            }
        } else if LIST.contains(&key) {
            let names: Vec<String> = self.library.iter().map(|(n, _)| spoken(n)).collect();
            let line = if names.is_empty() {
                "I know no recipes yet.".to_string()
            } else {
                format!("I know: {}.", names.join(", "))
            };
            self.say(&mut out, line);
        } else if CANCEL.contains(&key) {
            let line = match std::mem::replace(&mut self.phase, Phase::Idle) {
                Phase::Teaching { name, .. } => {
                    format!("Ok, I forgot the recipe for {}.", spoken(&name))
                }
                Phase::Naming => "Ok, no recipe.".to_string(),
                Phase::Idle => "There is no recipe to cancel.".to_string(),
            };
            self.say(&mut out, line);
        } else {
            match self.phase.clone() {
                Phase::Idle => self.idle(&said, key, &mut out).await,
                Phase::Naming => self.naming(key, &mut out),
                Phase::Teaching { name, steps } => {
                    self.teaching(name, steps, &said, key, &mut out).await
                }
            }
        }
        out
    }

    fn phase_name(&self) -> &'static str {
        match self.phase {
            Phase::Idle => "idle",
            Phase::Naming => "naming",
            Phase::Teaching { .. } => "teaching",
        }
    }

    fn say(&self, out: &mut Vec<String>, line: String) {
        tracing::info!(robot = %line, "dialogue: said");
        if let Some(voice) = &self.voice {
            voice.say(&line);
        }
        out.push(line);
    }

    async fn run(&self, tree: &Tree, out: &mut Vec<String>) {
        tracing::info!(task = %tree, "dialogue: carrying out");
        match self.runner.run(tree).await {
            Ok(summary) => tracing::info!(%summary, "dialogue: carried out"),
            Err(reason) => {
                let reason = reason.replace('\n', " ");
                tracing::warn!(%reason, "dialogue: could not carry out");
                self.say(out, format!("I could not carry it out: {reason}."));
            }
        }
    }

    async fn idle(&mut self, said: &str, key: &str, out: &mut Vec<String>) {
        if STORE.contains(&key) || UNDO.contains(&key) {
            self.say(
                out,
                "There is no recipe open. Say \"make recipe\" to start one.".into(),
            );
            return;
        }
        match parse_instruction(said, &self.library) {
            Ok(instruction) => {
                self.say(out, format!("Ok, {}.", echo(said)));
                self.run(&instruction.tree, out).await;
            }
            Err(e) => self.sorry(said, &e, out),
        }
    }

    /// Says what was not understood: asks back "Did you mean: …?" when a small change makes
    /// the instruction clear, else asks to repeat it.
    fn sorry(&mut self, said: &str, e: &InstructionError, out: &mut Vec<String>) {
        if let Some(suggestion) = suggest(said, e, &self.library) {
            let line = format!("Did you mean: {}?", echo(&suggestion));
            self.suggestion = Some(suggestion);
            return self.say(out, line);
        }
        let mut line = format!("Sorry, I did not understand: {e}. Please repeat the instruction.");
        if let Some(Problem::UnknownVerb(word)) = e.problem() {
            line.push_str(&format!(
                " If `{word}` is a verb, say \"teach the verb {word}\"."
            ));
        }
        self.say(out, line);
    }

    fn naming(&mut self, key: &str, out: &mut Vec<String>) {
        if STORE.contains(&key) || UNDO.contains(&key) {
            self.say(
                out,
                "There is nothing to store yet. What is the name of the recipe?".into(),
            );
            return;
        }
        let mut name = key;
        for prefix in NAME_PREFIXES {
            if let Some(rest) = name.strip_prefix(prefix) {
                if !rest.trim().is_empty() {
                    name = rest.trim();
                }
            }
        }
        match check_name(name) {
            Ok(name) => {
                let line = format!(
                    "Ok, recipe for {}. Please start with the instructions.",
                    spoken(&name)
                );
                self.phase = Phase::Teaching {
                    name,
                    steps: Vec::new(),
                };
                self.say(out, line);
            }
            Err(e) => self.say(
                out,
                format!("Sorry, I did not understand: {e}. What is the name of the recipe?"),
            ),
        }
    }

    async fn teaching(
        &mut self,
        name: String,
        mut steps: Vec<Step>,
        said: &str,
        key: &str,
        out: &mut Vec<String>,
    ) {
        if STORE.contains(&key) {
            return self.store(name, steps, out).await;
        }
        if UNDO.contains(&key) {
            let line = match steps.pop() {
                Some(step) => format!("Ok, I removed: {}. What's the next step?", step.said),
                None => "There is no step to undo. What's the next step?".to_string(),
            };
            self.phase = Phase::Teaching { name, steps };
            return self.say(out, line);
        }
        match parse_instruction(said, &self.library) {
            Ok(instruction) => {
                let high_level = !instruction.tasks_used.is_empty();
                let step = Step {
                    said: echo(said),
                    tree: instruction.tree,
                    high_level,
                };
                if high_level {
                    self.say(out, format!("Ok, {}. What else?", step.said));
                } else {
                    self.say(out, format!("Ok, {}.", step.said));
                    self.run(&step.tree, out).await;
                    self.say(out, "What's the next step?".into());
                }
                steps.push(step);
            }
            Err(e) => self.sorry(said, &e, out),
        }
        self.phase = Phase::Teaching { name, steps };
    }

    async fn store(&mut self, name: String, steps: Vec<Step>, out: &mut Vec<String>) {
        if steps.is_empty() {
            let line = format!(
                "The recipe for {} has no steps yet. What's the next step?",
                spoken(&name)
            );
            self.phase = Phase::Teaching { name, steps };
            return self.say(out, line);
        }
        let high_level = steps.iter().any(|s| s.high_level);
        let tree = if steps.len() == 1 {
            steps[0].tree.clone()
        } else {
            Tree::new(Node::then(
                steps.iter().map(|s| s.tree.root.clone()).collect(),
            ))
        };
        match self.library.store(&name, &tree) {
            Ok(stored) => {
                let mut line = format!(
                    "Ok, recipe for {} is complete and stored.",
                    spoken(&stored.name)
                );
                if stored.replaced {
                    line.push_str(" It replaces the earlier one.");
                }
                self.phase = Phase::Idle;
                self.say(out, line);
                if high_level {
                    self.run(&tree, out).await;
                }
            }
            Err(e) => {
                let line = format!(
                    "Sorry, I could not store the recipe for {}: {e}. Say \"store recipe\" to try \
                     again.",
                    spoken(&name)
                );
                self.phase = Phase::Teaching { name, steps };
                self.say(out, line);
            }
        }
    }
}

/// The word of a line that teaches a verb ("teach the verb frobnicate", "frobnicate is a
/// verb"), if the line is one.
fn verb_to_teach(key: &str) -> Option<&str> {
    let word = VERB_PREFIXES
        .iter()
        .find_map(|p| key.strip_prefix(p))
        .or_else(|| VERB_SUFFIXES.iter().find_map(|s| key.strip_suffix(s)))?
        .trim()
        .trim_matches(|c| matches!(c, '`' | '\'' | '"'));
    (!word.is_empty() && !word.contains(' ')).then_some(word)
}

/// An instruction close to `said` that parses, for "Did you mean: …?": a list with no joint
/// before its last item (`place the cup, the sugar, the tea`) gets `then` after each comma;
/// a word that is no verb gets the lexicon verb one letter away (`plcae` → `place`).
fn suggest(said: &str, e: &InstructionError, library: &Library) -> Option<String> {
    let candidate = match e.problem()? {
        Problem::UnfinishedList => {
            let mut text = String::new();
            for (k, part) in said.split(',').enumerate() {
                if k > 0 {
                    let rest = part.trim_start().to_lowercase();
                    let joined = ["and ", "or ", "then "].iter().any(|j| rest.starts_with(j));
                    text.push_str(if joined { "," } else { ", then" });
                }
                text.push_str(part);
            }
            text
        }
        Problem::UnknownVerb(word) => {
            let place = e.place()?;
            let verb = nearest_verb(word)?;
            let start = said
                .char_indices()
                .nth(place.column.checked_sub(1)?)
                .map(|(b, _)| b)?;
            let end = start + place.text.len();
            format!("{}{verb}{}", said.get(..start)?, said.get(end..)?)
        }
        _ => return None,
    };
    parse_instruction(&candidate, library)
        .is_ok()
        .then_some(candidate)
}

/// The line as said: trimmed, without surrounding quotes or spaces in a row.
fn clean(line: &str) -> String {
    line.trim()
        .trim_matches(|c| matches!(c, '"' | '“' | '”'))
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// The line as the robot repeats it: first letter lower case, no final stop.
fn echo(said: &str) -> String {
    let said = said.trim_end_matches(['.', '!', '?']).trim_end();
    let mut chars = said.chars();
    match chars.next() {
        Some(first) => first.to_lowercase().chain(chars).collect(),
        None => String::new(),
    }
}

/// A stored name as said: `tea_time` → `tea time`.
fn spoken(name: &str) -> String {
    name.replace('_', " ")
}

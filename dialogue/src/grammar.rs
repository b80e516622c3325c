//! The instruction grammar: English words to a task [`Tree`].
//!
//! ```text
//! instruction := sentence ("." [then] sentence)*        sentences are done in order (THEN)
//! sentence    := [fronted ","] chain
//! fronted     := (while | before | after) chain        "while holding the bar, …"
//! chain       := step (conjunction step)*
//! step        := task-name                      "sandwich", "tea time"
//!              | [you] verb [particle] [me|you] object place*
//!              | object place*                  another object of the step before
//! conjunction := and | or | then | and then | , then | , | while | before | after
//! object      := [either|both] [determiner] modifier* noun  |  you | me | it | them | that one
//! place       := preposition object            "in front of you", "on the green leg"
//! ```
//!
//! Fillers and sequencing words (`please`, `could you`, `first`, `now`, `finally`, `after
//! that`, `or else`, `followed by`) are read first, in [`crate::discourse`].
//!
//! * **Verbs.** A step starts with a verb of the lexicon ([`crate::verbs`]) or one the user
//!   taught ([`KnownTasks::knows_verb`]); any other word there is refused, naming it. The
//!   verb is printed upper case; a preposition
//!   right after it, or a particle ending the step (`pick the cup up`), joins it with `+`
//!   (`PICK+UP`). After `while` the verb may be an `-ing` form (`holding` → `HOLD`). After
//!   another conjunction a word starts a new step when a determiner, `me`/`you` or a particle
//!   and a determiner follows it (`then hold the bar`), or when it is a common verb
//!   (`then stack cups`); otherwise it is one more object of the step before.
//! * **Objects.** Determiners are dropped; the adjectives are glued to the noun with `_`,
//!   nearest the noun first, as in figure 4.9: `the large tall chair` → `tall_large_chair`,
//!   `the blue small plate` → `small_blue_plate`. `very`/`more`/`most`/`less`/`least` stay
//!   with their adjective (`the most fragile cup` → `most_fragile_cup`).
//! * **Places.** `(VERB object target relation)`, a multi-word relation joined by `+`
//!   (`in+front+of`); `you`/`me` as target is [`ROBOT_TARGET`]. A place applies to its object
//!   and to every object of the same step before it that has none of its own (figures
//!   4.6–4.8: "put the books then the pencil or the pen on the shelf" puts all three on it).
//!   `give me the cup` is `(GIVE cup robot to)`.
//! * **Conjunctions**, loosest first: `then` (THEN), `while` (WHILE), `or` (OR), `and` (AND).
//!   Lists are flat (`a or b or c` is one OR); `a, b and c` is `a and b and c`. WHILE keeps
//!   the sentence's order of its two sides, one of which must be a HOLD behaviour.
//! * **Task names** (of [`KnownTasks`]) stand for their trees where a step starts.
//! * **Order words.** `a before b` is `(THEN a b)`, `a after b` is `(THEN b a)`; they bind
//!   loosest of all within a sentence, and what follows them may be a step (`after you place
//!   the sugar`, `before placing the lid`) or one more object of the step before (`place the
//!   cup after the sugar`). After a verb of motion along a path (`move`, `push`, `chase`, …)
//!   `after` stays the place of section 4.3.2.3 (`move the box after the table`). Fronted,
//!   `after S, M` is `(THEN S M)`, `before S, M` is `(THEN M S)` and `while S, M` is the
//!   `(WHILE M S)` of `M while S`. Sentences are joined in order under one THEN, as are the
//!   sides of order words (nested THENs there are flattened: `(THEN a b c)`).
//! * **Pronouns.** `it` and `that one` stand for the nearest earlier object of an earlier
//!   step of the instruction, `them` for all the objects of that step; with no earlier step
//!   they are refused. A step whose pronoun refers back is done *after* the step it refers
//!   to: the `and` (or list comma) before it becomes a THEN. So `pick up the red cup and put
//!   it on the tray` is `(THEN (PICK+UP red_cup) (PUT red_cup tray on))`: two steps in
//!   order, not one merged pick-and-place, because AND would let two robots do them in any
//!   order (putting before picking up), and merging would drop a verb the human said.
//! * **Alternative places.** After an object with a place, `or` and a noun phrase with no
//!   place of its own (or `or` and a place) is another place for the same object: `put the
//!   cup in the sink or the dishwasher` is `(OR (PUT cup sink in) (PUT cup dishwasher in))`;
//!   `in either the sink or the dishwasher` is the same.

use crate::discourse::normalise;
use crate::error::{InstructionError, Place, Problem};
use crate::known::{KnownTasks, NoTasks};
use crate::lexicon::{self, Conj};
use crate::verbs::is_lexicon_verb;
use crate::words::{tokenize, Kind, Token};
use grove_framework::task::{
    check_goal, Goal, GoalKind, Leaf, Node, Placement, Tree, ROBOT_TARGET,
};

/// A parsed instruction: its tree and the stored tasks it named.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Instruction {
    /// The task tree.
    pub tree: Tree,
    /// The names of the stored tasks the instruction used, in the order said. Empty for a
    /// *basic* instruction (behaviours only); a *high-level* one names at least one task.
    pub tasks_used: Vec<String>,
}

/// Parses an instruction that names no stored tasks.
///
/// ```
/// let tree = grove_dialogue::parse("Place the green leg in front of you.").unwrap();
/// assert_eq!(tree.to_string(), "(PLACE green_leg robot in+front+of)");
/// ```
pub fn parse(text: &str) -> Result<Tree, InstructionError> {
    parse_instruction(text, &NoTasks).map(|i| i.tree)
}

/// Parses an instruction in which the names of `known` tasks stand for their trees.
///
/// ```
/// use std::collections::BTreeMap;
/// let mut known = BTreeMap::new();
/// known.insert("tea".to_string(), grove_dialogue::parse("place the cup then the tea").unwrap());
/// known.insert("sandwich".to_string(), grove_dialogue::parse("place the bread").unwrap());
/// let i = grove_dialogue::parse_instruction("Sandwich and tea", &known).unwrap();
/// assert_eq!(i.tree.to_string(), "(AND (PLACE bread) (THEN (PLACE cup) (PLACE tea)))");
/// assert_eq!(i.tasks_used, ["sandwich", "tea"]);
/// ```
pub fn parse_instruction(
    text: &str,
    known: &dyn KnownTasks,
) -> Result<Instruction, InstructionError> {
    let toks = normalise(tokenize(text)?);
    if toks.is_empty() {
        return Err(InstructionError::Empty);
    }
    let prepositions = (0..toks.len())
        .map(|i| {
            let mut words = [""; 4];
            let mut n = 0;
            while n < 4 && toks.get(i + n).is_some_and(|t| t.kind == Kind::Word) {
                words[n] = toks[i + n].word.as_str();
                n += 1;
            }
            lexicon::preposition_at(&words[..n]).map_or(0, |len| len as u8)
        })
        .collect();
    let mut parser = Parser {
        toks: &toks,
        prepositions,
        pos: 0,
        known,
        no_tasks: known.is_empty(),
        clauses: Vec::new(),
        units: Vec::new(),
        ops: Vec::new(),
        current: None,
        tasks_used: Vec::new(),
        chain_ops: 0,
        chain_units: 0,
        clause_op: None,
    };
    let root = parser.instruction()?;
    Ok(Instruction {
        tree: Tree::new(root),
        tasks_used: parser.tasks_used,
    })
}

/// A THEN of `children`, with the children that are THENs themselves spliced in.
fn then_of(children: Vec<Node>) -> Node {
    let mut flat = Vec::with_capacity(children.len());
    for child in children {
        match child {
            Node::Goal(Goal {
                kind: GoalKind::Then,
                children,
            }) => flat.extend(children),
            other => flat.push(other),
        }
    }
    if flat.len() == 1 {
        if let Some(only) = flat.pop() {
            return only;
        }
    }
    Node::goal(GoalKind::Then, flat)
}

/// One step's verb, shared by its objects.
struct Clause {
    /// The verb, upper case, particles joined with `+`.
    verb: String,
    /// `give me …`: objects with no place of their own go to the robot.
    to_robot: bool,
    /// The objects said for it, in order (what a later pronoun refers to).
    objects: Vec<String>,
}

/// An operand of the conjunctions.
enum Unit {
    /// One object of a step.
    Item {
        clause: usize,
        object: String,
        place: Option<Placement>,
    },
    /// A stored task.
    Task(Tree),
}

/// A conjunction between two units; `None` is a list comma, which takes the kind of the next
/// conjunction.
#[derive(Clone, Copy)]
struct Op {
    conj: Option<Conj>,
    at: usize,
}

/// How the first step of a chain is read.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Start {
    /// A verb must start it.
    Main,
    /// After `then` at the start of a later sentence: a verb, or one more object of the step
    /// before.
    Continue,
    /// After `while`, `before` or `after`: `you`, a verb maybe in its `-ing` form, or one
    /// more object of the step before.
    Sub,
}

/// The precedence level of a conjunction, loosest first.
fn level_of(conj: Conj) -> usize {
    match conj {
        Conj::Before | Conj::After => 0,
        Conj::Then => 1,
        Conj::While => 2,
        Conj::Or => 3,
        Conj::And => 4,
    }
}

struct Parser<'a> {
    toks: &'a [Token],
    /// For each token, the number of words of the preposition that starts there (0: none).
    prepositions: Vec<u8>,
    pos: usize,
    known: &'a dyn KnownTasks,
    /// Whether `known` is empty.
    no_tasks: bool,
    clauses: Vec<Clause>,
    units: Vec<Unit>,
    ops: Vec<Op>,
    /// The step that a bare object after a conjunction belongs to.
    current: Option<usize>,
    tasks_used: Vec<String>,
    /// Where the ops of the chain being read start.
    chain_ops: usize,
    /// Where the units of the chain being read start.
    chain_units: usize,
    /// The op that joined the current step to the one before, in this chain.
    clause_op: Option<usize>,
}

impl Parser<'_> {
    fn word(&self, i: usize) -> Option<&str> {
        self.toks
            .get(i)
            .filter(|t| t.kind == Kind::Word)
            .map(|t| t.word.as_str())
    }

    fn is_stop(&self, i: usize) -> bool {
        self.toks.get(i).is_some_and(|t| t.kind == Kind::Stop)
    }

    /// Whether token `i` ends a run of words: the end, a comma, a stop or a conjunction.
    fn is_boundary(&self, i: usize) -> bool {
        match self.word(i) {
            None => true,
            Some(w) => lexicon::conjunction(w).is_some(),
        }
    }

    /// The number of words of the preposition that starts at token `i`, if one does.
    fn preposition_at(&self, i: usize) -> Option<usize> {
        match self.prepositions.get(i) {
            Some(&n) if n > 0 => Some(usize::from(n)),
            _ => None,
        }
    }

    /// Whether `w` is a verb: of the lexicon, common, or taught, and no word of a closed class.
    fn is_verb(&self, w: &str) -> bool {
        !lexicon::is_function_word(w)
            && (lexicon::is_common_verb(w) || is_lexicon_verb(w) || self.known.knows_verb(w))
    }

    fn place_of(&self, i: usize) -> Place {
        let i = i.min(self.toks.len().saturating_sub(1));
        self.toks.get(i).map(|t| t.place.clone()).unwrap_or(Place {
            word: 1,
            column: 1,
            text: String::new(),
        })
    }

    fn err(&self, i: usize, problem: Problem) -> InstructionError {
        InstructionError::At {
            at: self.place_of(i),
            problem,
        }
    }

    fn text(&self, from: usize, to: usize) -> String {
        self.toks[from.min(self.toks.len())..to.min(self.toks.len())]
            .iter()
            .map(|t| t.word.as_str())
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The whole instruction: its sentences, in order.
    fn instruction(&mut self) -> Result<Node, InstructionError> {
        let mut sentences = Vec::new();
        loop {
            let continues = !sentences.is_empty() && self.word(self.pos) == Some("then");
            if continues {
                self.pos += 1;
                if self.pos >= self.toks.len() || self.is_stop(self.pos) {
                    let word = self.toks[self.pos - 1].word.clone();
                    return Err(self.err(self.pos - 1, Problem::DanglingConjunction(word)));
                }
            } else {
                self.current = None;
            }
            sentences.push(self.sentence(continues)?);
            if self.pos >= self.toks.len() {
                break;
            }
            // A sentence stop (the chain ends at nothing else).
            self.pos += 1;
        }
        Ok(then_of(sentences))
    }

    /// One sentence, with its fronted clause if it has one.
    fn sentence(&mut self, continues: bool) -> Result<Node, InstructionError> {
        let at = self.pos;
        let fronted = match self.word(at) {
            Some("while") => Some(Conj::While),
            Some("before") => Some(Conj::Before),
            Some("after") => Some(Conj::After),
            _ => None,
        };
        let Some(kind) = fronted else {
            let start = if continues {
                Start::Continue
            } else {
                Start::Main
            };
            return self.chain(start, false);
        };
        self.pos += 1;
        if self.is_boundary(self.pos) {
            let word = self.toks[at].word.clone();
            return Err(self.err(at, Problem::DanglingConjunction(word)));
        }
        let sub = self.chain(Start::Sub, true)?;
        if self.pos >= self.toks.len() || self.is_stop(self.pos) {
            if self.is_stop(self.pos) {
                let stop = self.toks[self.pos].word.clone();
                return Err(self.err(self.pos, Problem::EarlyStop(stop)));
            }
            let said = self.toks[at].word.clone();
            return Err(self.err(at, Problem::FrontedWithoutMain(said)));
        }
        // The comma before the main step.
        self.pos += 1;
        let main = self.chain(Start::Main, false)?;
        Ok(match kind {
            Conj::Before => then_of(vec![main, sub]),
            Conj::After => then_of(vec![sub, main]),
            _ => {
                let pair = vec![main, sub];
                check_goal(&GoalKind::While, &pair)
                    .map_err(|p| self.err(at, Problem::WhileWithoutHold(p)))?;
                Node::goal(GoalKind::While, pair)
            }
        })
    }

    /// Steps joined by conjunctions, up to a sentence stop, the end, or (for a fronted clause)
    /// a comma before a verb. Returns their node.
    fn chain(&mut self, start: Start, fronted: bool) -> Result<Node, InstructionError> {
        let (outer_ops, outer_units) = (self.chain_ops, self.chain_units);
        self.chain_ops = self.ops.len();
        self.chain_units = self.units.len();
        self.clause_op = None;
        match start {
            Start::Main => self.step_start()?,
            Start::Continue => self.after_conjunction()?,
            Start::Sub => self.sub_step()?,
        }
        loop {
            self.places()?;
            if self.pos >= self.toks.len() || self.is_stop(self.pos) {
                break;
            }
            if fronted
                && self.toks[self.pos].kind == Kind::Comma
                && self.word(self.pos + 1).is_some_and(|w| self.is_verb(w))
            {
                break;
            }
            let op = self.conjunction()?;
            if self.pos >= self.toks.len() || self.is_stop(self.pos) {
                let word = self.toks[op.at].word.clone();
                return Err(self.err(op.at, Problem::DanglingConjunction(word)));
            }
            if self.is_boundary(self.pos) {
                let word = self.toks[self.pos].word.clone();
                return Err(self.err(self.pos, Problem::DoubleConjunction(word)));
            }
            self.ops.push(op);
            match op.conj {
                Some(Conj::While) => self.while_step()?,
                Some(Conj::Before | Conj::After) => self.sub_step()?,
                _ => self.after_conjunction()?,
            }
        }
        let node = self.finish_chain()?;
        self.chain_ops = outer_ops;
        self.chain_units = outer_units;
        Ok(node)
    }

    /// The conjunction a word at `i` is (`after` counts, here, as an order word).
    fn conj_at(&self, i: usize) -> Option<Conj> {
        match self.word(i)? {
            "after" => Some(Conj::After),
            w => lexicon::conjunction(w),
        }
    }

    /// Reads the conjunction at the cursor.
    fn conjunction(&mut self) -> Result<Op, InstructionError> {
        let i = self.pos;
        let mut conj = None;
        if self.toks[i].kind == Kind::Comma {
            self.pos += 1;
            if let Some(c) = self.conj_at(self.pos) {
                conj = Some(c);
                self.pos += 1;
            }
        } else if let Some(c) = self.conj_at(i) {
            conj = Some(c);
            self.pos += 1;
        } else {
            let w = self.toks[i].word.clone();
            if lexicon::is_adverb(&w) {
                return Err(self.err(i, Problem::Adverb(w)));
            }
            return Err(self.err(
                i,
                Problem::Unexpected {
                    word: w,
                    expected: "join two objects or steps with `and`, `or`, `then` or `while`",
                },
            ));
        }
        if conj == Some(Conj::And) && self.word(self.pos) == Some("then") {
            conj = Some(Conj::Then);
            self.pos += 1;
        }
        Ok(Op {
            conj,
            at: self.pos - 1,
        })
    }

    /// The stored task named by the words from `i` to the next boundary (an optional `the`
    /// first, unless the words could be one more object of the step before), with the number
    /// of tokens it takes.
    fn task_at(&self, i: usize) -> Option<(String, usize)> {
        if self.no_tasks {
            return None;
        }
        let mut from = i;
        if self.current.is_none() && self.word(from) == Some("the") {
            from += 1;
        }
        let mut to = from;
        while !self.is_boundary(to) {
            to += 1;
        }
        if to == from {
            return None;
        }
        let name = (from..to)
            .filter_map(|j| self.word(j))
            .map(|w| w.replace('-', "_"))
            .collect::<Vec<_>>()
            .join("_");
        self.known.task(&name).map(|_| (name, to - i))
    }

    fn push_task(&mut self, name: String, len: usize) {
        if let Some(tree) = self.known.task(&name) {
            self.units.push(Unit::Task(tree.clone()));
            self.tasks_used.push(name);
        }
        self.pos += len;
        self.current = None;
        self.clause_op = None;
    }

    fn unknown_task(&self, i: usize) -> InstructionError {
        let mut to = i;
        while !self.is_boundary(to) {
            to += 1;
        }
        let names = self.known.names();
        let known = if names.is_empty() {
            "I know no tasks yet".to_string()
        } else {
            format!("I know: {}", names.join(", "))
        };
        self.err(
            i,
            Problem::UnknownTask {
                name: self.text(i, to.max(i + 1)),
                known,
            },
        )
    }

    /// Why the word at `i` cannot start a step (it is no verb).
    fn not_a_verb(&self, i: usize) -> InstructionError {
        let Some(w) = self.word(i) else {
            let word = self.toks[i.min(self.toks.len() - 1)].word.clone();
            return self.err(i, Problem::NoVerb(word));
        };
        if lexicon::conjunction(w).is_some() || w == "after" {
            return self.err(i, Problem::LeadingConjunction(w.to_string()));
        }
        if lexicon::is_adverb(w) && !lexicon::is_common_adjective(w) {
            return self.err(i, Problem::Adverb(w.to_string()));
        }
        if lexicon::is_function_word(w)
            || lexicon::is_common_adjective(w)
            || lexicon::is_intensifier(w)
        {
            return self.err(i, Problem::NoVerb(w.to_string()));
        }
        if self.is_boundary(i + 1) {
            return self.unknown_task(i);
        }
        self.err(i, Problem::UnknownVerb(w.to_string()))
    }

    /// Skips a `you` before a step (`you place the cup`, `while you hold the bar`).
    fn skip_you(&mut self) {
        if self.word(self.pos) == Some("you") && !self.is_boundary(self.pos + 1) {
            let next = self.word(self.pos + 1).unwrap_or_default();
            if self.is_verb(next) || self.is_verb(&lexicon::base_form(next)) {
                self.pos += 1;
            }
        }
    }

    /// The first step of a chain: a task name or a verb.
    fn step_start(&mut self) -> Result<(), InstructionError> {
        self.skip_you();
        let i = self.pos;
        if let Some((name, len)) = self.task_at(i) {
            self.push_task(name, len);
            return Ok(());
        }
        match self.word(i) {
            Some(w) if self.is_verb(w) => {
                let verb = w.to_string();
                self.verb_step(verb, i)
            }
            _ => Err(self.not_a_verb(i)),
        }
    }

    /// A step after a conjunction other than `while`, `before` and `after`.
    fn after_conjunction(&mut self) -> Result<(), InstructionError> {
        if self.word(self.pos) == Some("you") && self.starts_step(self.pos + 1) {
            self.pos += 1;
        }
        let i = self.pos;
        if let Some((name, len)) = self.task_at(i) {
            self.push_task(name, len);
            return Ok(());
        }
        if self.starts_step(i) {
            let verb = self.word(i).unwrap_or_default().to_string();
            return self.verb_step(verb, i);
        }
        if let Some(clause) = self.current {
            return self.object_or_place(clause);
        }
        match self.word(i) {
            Some(w) if self.is_verb(w) && !self.is_boundary(i + 1) => {
                let verb = w.to_string();
                self.verb_step(verb, i)
            }
            _ => Err(self.not_a_verb(i)),
        }
    }

    /// Whether the word at `i` starts a new step (is a verb) after a conjunction.
    fn starts_step(&self, i: usize) -> bool {
        let Some(w) = self.word(i) else {
            return false;
        };
        if !self.is_verb(w)
            || lexicon::is_common_adjective(w)
            || lexicon::is_intensifier(w)
            || self.is_boundary(i + 1)
        {
            return false;
        }
        let next = self.word(i + 1).unwrap_or_default();
        let opens_object = |w: &str| {
            lexicon::is_determiner(w)
                || lexicon::is_quantifier(w)
                || lexicon::is_correlative(w)
                || lexicon::is_robot_word(w)
                || lexicon::is_pronoun(w)
        };
        if opens_object(next) || lexicon::is_common_verb(w) || self.known.knows_verb(w) {
            return true;
        }
        lexicon::is_separable_particle(next) && self.word(i + 2).is_some_and(opens_object)
    }

    /// The step after `while` in the middle of a sentence: its verb may be an `-ing` form.
    fn while_step(&mut self) -> Result<(), InstructionError> {
        self.skip_you();
        let i = self.pos;
        let w = self.word(i).unwrap_or_default().to_string();
        if lexicon::is_function_word(&w)
            || lexicon::is_common_adjective(&w)
            || lexicon::is_intensifier(&w)
        {
            return Err(self.err(
                i,
                Problem::Unexpected {
                    word: w,
                    expected: "`while` is followed by a verb, as in `while holding the bar`",
                },
            ));
        }
        let verb = lexicon::base_form(&w);
        if !self.is_verb(&verb) {
            return Err(self.err(i, Problem::UnknownVerb(w)));
        }
        self.verb_step(verb, i)
    }

    /// The step after `before`, `after` or a fronted `while`: `you` and a verb, an `-ing`
    /// form, or one more object of the step before (`place the cup after the sugar`).
    fn sub_step(&mut self) -> Result<(), InstructionError> {
        self.skip_you();
        let i = self.pos;
        let w = self.word(i).unwrap_or_default().to_string();
        let base = lexicon::base_form(&w);
        if base != w && self.is_verb(&base) && !self.is_boundary(i + 1) {
            return self.verb_step(base, i);
        }
        if self.starts_step(i) {
            return self.verb_step(w, i);
        }
        if let Some(clause) = self.current {
            if lexicon::is_robot_word(&w) {
                return Err(self.err(
                    i,
                    Problem::Unexpected {
                        word: w,
                        expected: "say what is done first, as in `after you place the sugar`",
                    },
                ));
            }
            return self.object(clause);
        }
        match self.word(i) {
            Some(w) if self.is_verb(w) && !self.is_boundary(i + 1) => {
                let verb = w.to_string();
                self.verb_step(verb, i)
            }
            _ => Err(self.not_a_verb(i)),
        }
    }

    /// A step with its verb at `i` (said as `verb`, in its base form).
    fn verb_step(&mut self, verb: String, i: usize) -> Result<(), InstructionError> {
        self.pos = i + 1;
        let mut verb_up = verb.to_uppercase();
        if let Some(n) = self.preposition_at(self.pos) {
            let prep = self.word(self.pos).unwrap_or_default();
            // A verb that is mostly a noun (`cup`, `table`) takes no preposition straight
            // after it: `cup on the table` is no instruction.
            if !(lexicon::is_common_verb(&verb)
                || self.known.knows_verb(&verb)
                || lexicon::is_separable_particle(prep))
            {
                return Err(self.err(
                    self.pos,
                    Problem::Unexpected {
                        word: prep.to_string(),
                        expected:
                            "an object comes after the verb, as in `place the cup on the table`",
                    },
                ));
            }
            if prep != "after" {
                for j in self.pos..self.pos + n {
                    verb_up.push('+');
                    verb_up.push_str(&self.word(j).unwrap_or_default().to_uppercase());
                }
                self.pos += n;
            }
        }
        let mut to_robot = false;
        if self.word(self.pos).is_some_and(lexicon::is_robot_word)
            && !self.is_boundary(self.pos + 1)
            && self.preposition_at(self.pos + 1).is_none()
        {
            to_robot = true;
            self.pos += 1;
        }
        if self.is_boundary(self.pos) {
            let said = self.text(i, self.pos);
            return Err(self.err(i, Problem::MissingObject(said)));
        }
        self.clause_op = (self.ops.len() > self.chain_ops).then(|| self.ops.len() - 1);
        self.clauses.push(Clause {
            verb: verb_up,
            to_robot,
            objects: Vec::new(),
        });
        let clause = self.clauses.len() - 1;
        self.current = Some(clause);
        self.object(clause)
    }

    /// The pronoun at `i`, if one is there: its length in tokens, whether it is plural, and
    /// the words said.
    fn pronoun_at(&self, i: usize) -> Option<(usize, bool, String)> {
        let (len, plural) = match self.word(i)? {
            "it" => (1, false),
            "them" => (1, true),
            "that" | "this" if self.word(i + 1) == Some("one") => (2, false),
            _ => return None,
        };
        let after = i + len;
        if !self.is_boundary(after) && self.preposition_at(after).is_none() {
            let w = self.word(after).unwrap_or_default();
            if !lexicon::is_separable_particle(w) {
                return None;
            }
        }
        Some((len, plural, self.text(i, after)))
    }

    /// What a pronoun at `i` refers to: the last object (or, `plural`, all the objects) of
    /// the nearest earlier step that has objects. The op joining this step to the one
    /// before becomes a THEN.
    fn resolve(
        &mut self,
        i: usize,
        plural: bool,
        said: &str,
    ) -> Result<Vec<String>, InstructionError> {
        let upto = self.current.unwrap_or(self.clauses.len());
        let found = self.clauses[..upto]
            .iter()
            .rev()
            .find(|c| !c.objects.is_empty())
            .map(|c| {
                if plural {
                    c.objects.clone()
                } else {
                    c.objects.last().cloned().into_iter().collect()
                }
            });
        let Some(names) = found else {
            return Err(self.err(i, Problem::Pronoun(said.to_string())));
        };
        if let Some(k) = self.clause_op {
            if let Some(op) = self.ops.get_mut(k) {
                if matches!(op.conj, None | Some(Conj::And)) {
                    op.conj = Some(Conj::Then);
                }
            }
        }
        Ok(names)
    }

    /// One object of `clause` (or, for a pronoun, the objects it stands for), at the cursor.
    fn object(&mut self, clause: usize) -> Result<(), InstructionError> {
        let i = self.pos;
        if let Some((len, plural, said)) = self.pronoun_at(i) {
            let names = self.resolve(i, plural, &said)?;
            self.pos += len;
            for (k, object) in names.into_iter().enumerate() {
                if k > 0 {
                    self.ops.push(Op {
                        conj: Some(Conj::And),
                        at: i,
                    });
                }
                self.clauses[clause].objects.push(object.clone());
                self.units.push(Unit::Item {
                    clause,
                    object,
                    place: None,
                });
            }
            return Ok(());
        }
        let object = self.noun_phrase()?;
        self.clauses[clause].objects.push(object.clone());
        self.units.push(Unit::Item {
            clause,
            object,
            place: None,
        });
        Ok(())
    }

    /// After `or` that follows an object with a place: another place for the same object
    /// (`in the sink or the dishwasher`, `in the sink or on the shelf`); else one more
    /// object of `clause`.
    fn object_or_place(&mut self, clause: usize) -> Result<(), InstructionError> {
        let after_or = self.ops.len() > self.chain_ops
            && self.ops.last().is_some_and(|o| o.conj == Some(Conj::Or));
        let previous = match self.units.last() {
            Some(Unit::Item {
                clause: c,
                object,
                place: Some(p),
            }) if after_or && *c == clause && self.units.len() > self.chain_units => {
                Some((object.clone(), p.relation.clone()))
            }
            _ => None,
        };
        let Some((object, relation)) = previous else {
            return self.object(clause);
        };
        let i = self.pos;
        let (relation, target) = if let Some(n) = self.preposition_at(i) {
            let relation = (i..i + n)
                .filter_map(|j| self.word(j))
                .collect::<Vec<_>>()
                .join("+");
            self.pos = i + n;
            if self.is_boundary(self.pos) {
                let said = self.text(i, i + n);
                return Err(self.err(i, Problem::DanglingPreposition(said)));
            }
            (relation, self.target()?)
        } else {
            if self.pronoun_at(i).is_some() {
                return self.object(clause);
            }
            let target = self.noun_phrase()?;
            if self.place_at(self.pos, clause) {
                // `… or the plate in the box`: an object with a place of its own.
                self.pos = i;
                return self.object(clause);
            }
            (relation, target)
        };
        self.units.push(Unit::Item {
            clause,
            object,
            place: Some(Placement { target, relation }),
        });
        Ok(())
    }

    /// Whether a place of `clause` starts at `i`: a preposition, where `after` counts only
    /// after a verb of motion along a path (elsewhere it states the order).
    fn place_at(&self, i: usize, clause: usize) -> bool {
        match self.preposition_at(i) {
            None => false,
            Some(1) if self.word(i) == Some("after") => {
                let verb = self.clauses[clause].verb.to_lowercase();
                lexicon::is_motion_verb(verb.split('+').next().unwrap_or_default())
            }
            Some(_) => true,
        }
    }

    /// A target at the cursor: a noun phrase, `you`/`me`, or a pronoun for one earlier object.
    fn target(&mut self) -> Result<String, InstructionError> {
        let i = self.pos;
        if let Some((len, plural, said)) = self.pronoun_at(i) {
            if plural {
                return Err(self.err(i, Problem::Pronoun(said)));
            }
            let names = self.resolve(i, false, &said)?;
            self.pos += len;
            return names
                .into_iter()
                .next()
                .ok_or_else(|| self.err(i, Problem::Pronoun(said)));
        }
        self.noun_phrase()
    }

    /// A noun phrase (or `you`/`me`), as the object name.
    fn noun_phrase(&mut self) -> Result<String, InstructionError> {
        let start = self.pos;
        let mut opener: Option<usize> = None;
        if let Some(w) = self.word(self.pos) {
            if lexicon::is_robot_word(w) && self.is_boundary(self.pos + 1) {
                self.pos += 1;
                return Ok(ROBOT_TARGET.to_string());
            }
        }
        if self.word(self.pos).is_some_and(lexicon::is_correlative) {
            opener = Some(self.pos);
            self.pos += 1;
        }
        if let Some(w) = self.word(self.pos) {
            if lexicon::is_quantifier(w) {
                return Err(self.err(self.pos, Problem::Quantifier(w.to_string())));
            }
            if lexicon::is_pronoun(w) {
                return Err(self.err(self.pos, Problem::Pronoun(w.to_string())));
            }
            if lexicon::is_determiner(w) {
                opener = Some(self.pos);
                self.pos += 1;
            }
        }
        let mut units: Vec<String> = Vec::new();
        while !self.is_boundary(self.pos) {
            let i = self.pos;
            let w = self.word(i).unwrap_or_default();
            if units.is_empty() && self.preposition_at(i).is_some() {
                let next = self.word(i + 1);
                if self.is_boundary(i + 1) || next.is_some_and(lexicon::is_determiner) {
                    let at = opener.unwrap_or(i);
                    let word = self.toks[at].word.clone();
                    return Err(self.err(at, Problem::MissingNoun(word)));
                }
            } else if !units.is_empty()
                && (self.preposition_at(i).is_some() || lexicon::is_separable_particle(w))
            {
                break;
            }
            if lexicon::is_adverb(w) && !lexicon::is_common_adjective(w) {
                return Err(self.err(i, Problem::Adverb(w.to_string())));
            }
            if lexicon::is_determiner(w)
                || lexicon::is_robot_word(w)
                || lexicon::is_pronoun(w)
                || lexicon::is_correlative(w)
            {
                return Err(self.err(
                    i,
                    Problem::Unexpected {
                        word: w.to_string(),
                        expected: "join two objects with `and`, `or` or `then`",
                    },
                ));
            }
            if lexicon::is_intensifier(w)
                && !self.is_boundary(i + 1)
                && self.preposition_at(i + 1).is_none()
            {
                let next = self.word(i + 1).unwrap_or_default();
                units.push(format!("{w}_{next}"));
                self.pos += 2;
                continue;
            }
            units.push(w.to_string());
            self.pos += 1;
        }
        let Some(noun) = units.pop() else {
            let at = opener.unwrap_or(start);
            let word = self.toks[at.min(self.toks.len() - 1)].word.clone();
            return Err(self.err(at, Problem::MissingNoun(word)));
        };
        units.reverse();
        units.push(noun);
        Ok(units.join("_"))
    }

    /// Particles and places after the last object.
    fn places(&mut self) -> Result<(), InstructionError> {
        let Some(Unit::Item { clause, .. }) = self.units.last() else {
            return Ok(());
        };
        let clause = *clause;
        loop {
            let i = self.pos;
            let Some(w) = self.word(i).map(str::to_string) else {
                return Ok(());
            };
            let w = w.as_str();
            let long_preposition = self.preposition_at(i).is_some_and(|n| n >= 2);
            if lexicon::is_separable_particle(w)
                && !long_preposition
                && (self.is_boundary(i + 1) || self.preposition_at(i + 1).is_some())
            {
                let particle = w.to_uppercase();
                let verb = &mut self.clauses[clause].verb;
                if verb.split('+').any(|p| p == particle) {
                    return Err(self.err(
                        i,
                        Problem::Unexpected {
                            word: w.to_string(),
                            expected: "the verb already has this particle",
                        },
                    ));
                }
                verb.push('+');
                verb.push_str(&particle);
                self.pos += 1;
                continue;
            }
            let Some(n) = self.preposition_at(i) else {
                return Ok(());
            };
            if !self.place_at(i, clause) {
                return Ok(());
            }
            let relation = (i..i + n)
                .filter_map(|j| self.word(j))
                .collect::<Vec<_>>()
                .join("+");
            self.pos = i + n;
            if self.is_boundary(self.pos) {
                let said = self.text(i, i + n);
                return Err(self.err(i, Problem::DanglingPreposition(said)));
            }
            let target = self.target()?;
            if let Some(Unit::Item {
                object,
                place: Some(p),
                ..
            }) = self.units.last()
            {
                return Err(self.err(
                    i,
                    Problem::TwoPlaces {
                        object: object.clone(),
                        target: p.target.clone(),
                        relation: p.relation.clone(),
                    },
                ));
            }
            let placement = Placement { target, relation };
            for unit in self.units.iter_mut().rev() {
                match unit {
                    Unit::Item {
                        clause: c, place, ..
                    } if *c == clause => {
                        if place.is_none() {
                            *place = Some(placement.clone());
                        }
                    }
                    _ => break,
                }
            }
        }
    }

    /// The node of the chain's units and ops.
    fn finish_chain(&mut self) -> Result<Node, InstructionError> {
        let mut ops: Vec<Op> = self.ops.drain(self.chain_ops..).collect();
        let units: Vec<Unit> = self.units.drain(self.chain_units..).collect();
        // A list comma takes the kind of the next conjunction.
        for k in 0..ops.len() {
            if ops[k].conj.is_none() {
                let next = ops[k + 1..].iter().find_map(|o| o.conj);
                match next {
                    Some(Conj::And | Conj::Or | Conj::Then) => ops[k].conj = next,
                    _ => return Err(self.err(ops[k].at, Problem::UnfinishedList)),
                }
            }
        }
        let mut nodes: Vec<Option<Node>> = Vec::with_capacity(units.len());
        for unit in units {
            nodes.push(Some(match unit {
                Unit::Task(tree) => tree.root,
                Unit::Item {
                    clause,
                    object,
                    place,
                } => {
                    let c = &self.clauses[clause];
                    let target = place.or_else(|| {
                        c.to_robot.then(|| Placement {
                            target: ROBOT_TARGET.to_string(),
                            relation: "to".to_string(),
                        })
                    });
                    Node::Leaf(Leaf {
                        verb: Some(c.verb.clone()),
                        object,
                        target,
                    })
                }
            }));
        }
        if nodes.is_empty() || nodes.len() != ops.len() + 1 {
            return Err(self.err(self.pos, Problem::UnfinishedList));
        }
        let last = nodes.len() - 1;
        self.build(&mut nodes, &ops, 0, last, 0)
    }

    /// The node for operands `lo..=hi`, splitting first at the loosest conjunction from
    /// `level` on.
    fn build(
        &self,
        nodes: &mut [Option<Node>],
        ops: &[Op],
        lo: usize,
        hi: usize,
        level: usize,
    ) -> Result<Node, InstructionError> {
        if lo == hi {
            return nodes[lo]
                .take()
                .ok_or_else(|| self.err(self.pos, Problem::UnfinishedList));
        }
        for lev in level..5 {
            let splits: Vec<usize> = (lo..hi)
                .filter(|&k| ops[k].conj.map(level_of) == Some(lev))
                .collect();
            if splits.is_empty() {
                continue;
            }
            let mut children = Vec::with_capacity(splits.len() + 1);
            let mut from = lo;
            for &k in &splits {
                children.push(self.build(nodes, ops, from, k, lev + 1)?);
                from = k + 1;
            }
            children.push(self.build(nodes, ops, from, hi, lev + 1)?);
            let mut children = children.into_iter();
            let first = children
                .next()
                .ok_or_else(|| self.err(self.pos, Problem::UnfinishedList))?;
            return match lev {
                // Order words, left to right: `a before b after c` is c, then a, then b.
                0 => {
                    let mut node = first;
                    for (child, &k) in children.zip(&splits) {
                        node = if ops[k].conj == Some(Conj::After) {
                            then_of(vec![child, node])
                        } else {
                            then_of(vec![node, child])
                        };
                    }
                    Ok(node)
                }
                // WHILE is binary: `a while b while c` is `(WHILE (WHILE a b) c)`.
                2 => {
                    let mut node = first;
                    for (child, &k) in children.zip(&splits) {
                        let pair = vec![node, child];
                        check_goal(&GoalKind::While, &pair)
                            .map_err(|p| self.err(ops[k].at, Problem::WhileWithoutHold(p)))?;
                        node = Node::goal(GoalKind::While, pair);
                    }
                    Ok(node)
                }
                _ => {
                    let kind = match lev {
                        1 => GoalKind::Then,
                        3 => GoalKind::Or,
                        _ => GoalKind::And,
                    };
                    Ok(Node::goal(
                        kind,
                        std::iter::once(first).chain(children).collect(),
                    ))
                }
            };
        }
        Err(self.err(self.pos, Problem::UnfinishedList))
    }
}

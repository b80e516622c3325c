//! The instruction grammar: English words to a task [`Tree`].
//!
//! ```text
//! instruction := [please | can you] step (conjunction step)* [please]
//! step        := task-name                      "sandwich", "tea time"
//!              | [you] verb [particle] [me|you] object place*
//!              | object place*                  another object of the step before
//! conjunction := and | or | then | and then | , then | , | while
//! object      := [either|both] [determiner] modifier* noun  |  you | me
//! place       := preposition object            "in front of you", "on the green leg"
//! ```
//!
//! * **Verbs.** Any word where a step starts is its verb, printed upper case; a preposition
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

use crate::error::{InstructionError, Place, Problem};
use crate::known::{KnownTasks, NoTasks};
use crate::lexicon::{self, Conj};
use crate::words::{tokenize, Kind, Token};
use grove_framework::task::{check_goal, GoalKind, Leaf, Node, Placement, Tree, ROBOT_TARGET};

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
    let tokens = tokenize(text)?;
    let (start, end) = strip_politeness(&tokens);
    if start >= end {
        return Err(InstructionError::Empty);
    }
    let toks = &tokens[..end];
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
        toks,
        prepositions,
        pos: start,
        known,
        no_tasks: known.is_empty(),
        clauses: Vec::new(),
        units: Vec::new(),
        ops: Vec::new(),
        current: None,
        tasks_used: Vec::new(),
    };
    parser.sentence()?;
    let tree = parser.finish()?;
    Ok(Instruction {
        tree,
        tasks_used: parser.tasks_used,
    })
}

/// The range of tokens left after a leading `please` / `can you` and a trailing `please`.
fn strip_politeness(toks: &[Token]) -> (usize, usize) {
    let word = |i: usize| {
        toks.get(i)
            .filter(|t| t.kind == Kind::Word)
            .map(|t| t.word.as_str())
    };
    let mut start = 0;
    let mut end = toks.len();
    if matches!(word(0), Some("can" | "could" | "would" | "will")) && word(1) == Some("you") {
        start = 2;
    }
    while word(start) == Some("please") || toks.get(start).is_some_and(|t| t.kind == Kind::Comma) {
        start += 1;
    }
    while end > start
        && (word(end - 1) == Some("please")
            || toks.get(end - 1).is_some_and(|t| t.kind == Kind::Comma))
    {
        end -= 1;
    }
    (start, end)
}

/// One step's verb, shared by its objects.
struct Clause {
    /// The verb, upper case, particles joined with `+`.
    verb: String,
    /// `give me …`: objects with no place of their own go to the robot.
    to_robot: bool,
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
}

impl Parser<'_> {
    fn word(&self, i: usize) -> Option<&str> {
        self.toks
            .get(i)
            .filter(|t| t.kind == Kind::Word)
            .map(|t| t.word.as_str())
    }

    /// Whether token `i` ends a run of words: the end, a comma or a conjunction.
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

    fn sentence(&mut self) -> Result<(), InstructionError> {
        self.step_start()?;
        loop {
            self.places()?;
            if self.pos >= self.toks.len() {
                return Ok(());
            }
            let op = self.conjunction()?;
            if self.pos >= self.toks.len() {
                let word = self.toks[op.at].word.clone();
                return Err(self.err(op.at, Problem::DanglingConjunction(word)));
            }
            if self.is_boundary(self.pos) {
                let word = self.toks[self.pos].word.clone();
                return Err(self.err(self.pos, Problem::DoubleConjunction(word)));
            }
            self.ops.push(op);
            if op.conj == Some(Conj::While) {
                self.while_step()?;
            } else {
                self.after_conjunction()?;
            }
        }
    }

    /// Reads the conjunction at the cursor.
    fn conjunction(&mut self) -> Result<Op, InstructionError> {
        let i = self.pos;
        let mut conj = None;
        if self.toks[i].kind == Kind::Comma {
            self.pos += 1;
            if let Some(c) = self.word(self.pos).and_then(lexicon::conjunction) {
                conj = Some(c);
                self.pos += 1;
            }
        } else if let Some(c) = self.word(i).and_then(lexicon::conjunction) {
            conj = Some(c);
            self.pos += 1;
        } else {
            return Err(self.err(
                i,
                Problem::Unexpected {
                    word: self.toks[i].word.clone(),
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

    /// The first step of the instruction.
    fn step_start(&mut self) -> Result<(), InstructionError> {
        if self.word(self.pos) == Some("you") && !self.is_boundary(self.pos + 1) {
            self.pos += 1;
        }
        let i = self.pos;
        if let Some((name, len)) = self.task_at(i) {
            self.push_task(name, len);
            return Ok(());
        }
        let Some(w) = self.word(i) else {
            let word = self.toks[i].word.clone();
            return Err(self.err(i, Problem::NoVerb(word)));
        };
        if lexicon::conjunction(w).is_some() {
            return Err(self.err(i, Problem::LeadingConjunction(w.to_string())));
        }
        if lexicon::is_function_word(w)
            || lexicon::is_common_adjective(w)
            || lexicon::is_intensifier(w)
        {
            return Err(self.err(i, Problem::NoVerb(w.to_string())));
        }
        if self.is_boundary(i + 1) && !lexicon::is_common_verb(w) {
            return Err(self.unknown_task(i));
        }
        let verb = w.to_string();
        self.verb_step(verb, i)
    }

    /// A step after a conjunction other than `while`.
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
            return self.object(clause);
        }
        let w = self.word(i).unwrap_or_default().to_string();
        if lexicon::is_function_word(&w)
            || lexicon::is_common_adjective(&w)
            || lexicon::is_intensifier(&w)
        {
            return Err(self.err(i, Problem::NoVerb(w)));
        }
        if self.is_boundary(i + 1) {
            return Err(self.unknown_task(i));
        }
        self.verb_step(w, i)
    }

    /// Whether the word at `i` starts a new step (is a verb) after a conjunction.
    fn starts_step(&self, i: usize) -> bool {
        let Some(w) = self.word(i) else {
            return false;
        };
        if lexicon::is_function_word(w)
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
        if opens_object(next) || lexicon::is_common_verb(w) {
            return true;
        }
        lexicon::is_separable_particle(next) && self.word(i + 2).is_some_and(opens_object)
    }

    /// The step after `while`: its verb may be an `-ing` form.
    fn while_step(&mut self) -> Result<(), InstructionError> {
        if self.word(self.pos) == Some("you") && !self.is_boundary(self.pos + 1) {
            self.pos += 1;
        }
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
        self.verb_step(verb, i)
    }

    /// A step with its verb at `i` (said as `verb`, in its base form).
    fn verb_step(&mut self, verb: String, i: usize) -> Result<(), InstructionError> {
        self.pos = i + 1;
        let mut verb_up = verb.to_uppercase();
        if let Some(n) = self.preposition_at(self.pos) {
            for j in self.pos..self.pos + n {
                verb_up.push('+');
                verb_up.push_str(&self.word(j).unwrap_or_default().to_uppercase());
            }
            self.pos += n;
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
        self.clauses.push(Clause {
            verb: verb_up,
            to_robot,
        });
        let clause = self.clauses.len() - 1;
        self.current = Some(clause);
        self.object(clause)
    }

    /// One object of `clause`, at the cursor.
    fn object(&mut self, clause: usize) -> Result<(), InstructionError> {
        let object = self.noun_phrase()?;
        self.units.push(Unit::Item {
            clause,
            object,
            place: None,
        });
        Ok(())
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
            let relation = (i..i + n)
                .filter_map(|j| self.word(j))
                .collect::<Vec<_>>()
                .join("+");
            self.pos = i + n;
            if self.is_boundary(self.pos) {
                let said = self.text(i, i + n);
                return Err(self.err(i, Problem::DanglingPreposition(said)));
            }
            let target = self.noun_phrase()?;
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

    /// The tree of the whole instruction.
    fn finish(&mut self) -> Result<Tree, InstructionError> {
        // A list comma takes the kind of the next conjunction.
        for k in 0..self.ops.len() {
            if self.ops[k].conj.is_none() {
                let next = self.ops[k + 1..].iter().find_map(|o| o.conj);
                match next {
                    Some(Conj::While) | None => {
                        return Err(self.err(self.ops[k].at, Problem::UnfinishedList))
                    }
                    Some(c) => self.ops[k].conj = Some(c),
                }
            }
        }
        let mut nodes: Vec<Option<Node>> = Vec::with_capacity(self.units.len());
        for unit in std::mem::take(&mut self.units) {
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
        if nodes.len() != self.ops.len() + 1 {
            return Err(self.err(self.pos, Problem::UnfinishedList));
        }
        let last = nodes.len() - 1;
        let root = self.build(&mut nodes, 0, last, 0)?;
        Ok(Tree::new(root))
    }

    /// The node for operands `lo..=hi`, splitting first at the loosest conjunction from
    /// `level` on.
    fn build(
        &self,
        nodes: &mut [Option<Node>],
        lo: usize,
        hi: usize,
        level: usize,
    ) -> Result<Node, InstructionError> {
        const LEVELS: [Conj; 4] = [Conj::Then, Conj::While, Conj::Or, Conj::And];
        if lo == hi {
            return nodes[lo]
                .take()
                .ok_or_else(|| self.err(self.pos, Problem::UnfinishedList));
        }
        for (lev, conj) in LEVELS.iter().enumerate().skip(level) {
            let splits: Vec<usize> = (lo..hi)
                .filter(|&k| self.ops[k].conj == Some(*conj))
                .collect();
            if splits.is_empty() {
                continue;
            }
            let mut children = Vec::with_capacity(splits.len() + 1);
            let mut from = lo;
            for &k in &splits {
                children.push(self.build(nodes, from, k, lev + 1)?);
                from = k + 1;
            }
            children.push(self.build(nodes, from, hi, lev + 1)?);
            if *conj != Conj::While {
                let kind = match conj {
                    Conj::Then => GoalKind::Then,
                    Conj::Or => GoalKind::Or,
                    _ => GoalKind::And,
                };
                return Ok(Node::goal(kind, children));
            }
            // WHILE is binary: `a while b while c` is `(WHILE (WHILE a b) c)`.
            let mut children = children.into_iter();
            let mut node = children
                .next()
                .ok_or_else(|| self.err(self.pos, Problem::UnfinishedList))?;
            for (child, &k) in children.zip(&splits) {
                let pair = vec![node, child];
                check_goal(&GoalKind::While, &pair)
                    .map_err(|p| self.err(self.ops[k].at, Problem::WhileWithoutHold(p)))?;
                node = Node::goal(GoalKind::While, pair);
            }
            return Ok(node);
        }
        Err(self.err(self.pos, Problem::UnfinishedList))
    }
}

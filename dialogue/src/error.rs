//! Why an instruction could not be understood, and where.

use std::fmt;
use thiserror::Error;

/// An instruction that could not be turned into a task tree. Its `Display` is one line that
/// names the word and its place: ``word 4 `and` (column 15): `and` ends the instruction …``.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum InstructionError {
    /// Nothing was said (or only punctuation and `please`).
    #[error("the instruction is empty: say what to do, as in `place the cup on the table`")]
    Empty,
    /// A word, or a character, that the grammar could not place.
    #[error("{at}: {problem}")]
    At {
        /// Where the trouble is.
        at: Place,
        /// What is wrong there.
        problem: Problem,
    },
}

impl InstructionError {
    /// The place of the trouble, unless the instruction was empty.
    pub fn place(&self) -> Option<&Place> {
        match self {
            InstructionError::Empty => None,
            InstructionError::At { at, .. } => Some(at),
        }
    }

    /// What is wrong, unless the instruction was empty.
    pub fn problem(&self) -> Option<&Problem> {
        match self {
            InstructionError::Empty => None,
            InstructionError::At { problem, .. } => Some(problem),
        }
    }
}

/// A place in the instruction: the word as said, its position among the words (punctuation
/// counts as a word) and its character column, both from 1.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Place {
    /// 1-based position of the word (or punctuation mark) in the instruction.
    pub word: usize,
    /// 1-based character column where it starts.
    pub column: usize,
    /// The word as written.
    pub text: String,
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "word {} `{}` (column {})",
            self.word, self.text, self.column
        )
    }
}

/// What is wrong at a [`Place`]. Each message names the word and says what would work.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum Problem {
    /// A character that cannot be part of an instruction.
    #[error("this character cannot be part of an instruction")]
    BadCharacter,
    /// The instruction starts with a word that cannot be a verb.
    #[error("an instruction starts with a verb (`place the cup`), not with `{0}`")]
    NoVerb(String),
    /// A conjunction where the sentence starts.
    #[error("`{0}` starts the instruction: it joins two things, say the first one before it")]
    LeadingConjunction(String),
    /// A conjunction with nothing after it.
    #[error("`{0}` ends the instruction: say what comes after it")]
    DanglingConjunction(String),
    /// Two conjunctions in a row.
    #[error("`{0}` follows another conjunction: say what comes between them")]
    DoubleConjunction(String),
    /// A preposition with no object after it.
    #[error("`{0}` needs a place after it, as in `{0} the table`")]
    DanglingPreposition(String),
    /// A verb with no object.
    #[error("`{0}` needs an object, as in `{0} the cup`")]
    MissingObject(String),
    /// A determiner with no noun after it.
    #[error("`{0}` must be followed by an object, as in `{0} cup`")]
    MissingNoun(String),
    /// A bare name where a clause should start that is no stored task.
    #[error("`{name}` is not a task I know ({known}), and an instruction needs a verb")]
    UnknownTask {
        /// The name as said.
        name: String,
        /// The known task names, or a note that there are none.
        known: String,
    },
    /// A word the grammar understands in general but not here.
    #[error("`{word}` cannot come here: {expected}")]
    Unexpected {
        /// The word.
        word: String,
        /// What could come here instead.
        expected: &'static str,
    },
    /// A quantity word (`all`, `some`, `each`), which section 4.3.2.2 leaves out.
    #[error("quantity words like `{0}` are not understood: name each object")]
    Quantifier(String),
    /// A pronoun with no earlier object of the instruction to refer to (or one that cannot
    /// be a place).
    #[error("`{0}` has no earlier object to refer to: name the object")]
    Pronoun(String),
    /// A word where a step starts that is no verb of the lexicon and no taught verb.
    #[error("`{0}` is not a verb I know: start the step with what to do, as in `place the cup`")]
    UnknownVerb(String),
    /// An adverb or order word where an object or verb should be.
    #[error("`{0}` cannot be part of an object or a step here: say the order with `then`, `before` or `after`, and leave out how")]
    Adverb(String),
    /// A fronted clause (`while holding the bar`, `after placing the cup`) with no step after it.
    #[error(
        "`{0}` needs the main step after it, following a comma, as in `{0} the bar, place the cup`"
    )]
    FrontedWithoutMain(String),
    /// A second place for an object that already has one.
    #[error("`{object}` already goes `{relation}` `{target}`: one place per object")]
    TwoPlaces {
        /// The object.
        object: String,
        /// Its first target.
        target: String,
        /// Its first relation.
        relation: String,
    },
    /// A WHILE with no HOLD behaviour on either side.
    #[error("`while` joins a HOLD behaviour and an action, as in `place the bar while holding the leg`: {0}")]
    WhileWithoutHold(String),
    /// A list comma that no `and`, `or` or `then` follows.
    #[error("a list needs `and`, `or` or `then` before its last item")]
    UnfinishedList,
    /// A sentence stop inside a clause that needs more (a fronted `while …` clause).
    #[error("`{0}` ends the sentence before the instruction does: join the steps with `then`")]
    EarlyStop(String),
}

//! Sequencing and filler words, read before the grammar: `please`, `could you`, `first`,
//! `now`, `finally`, `after that`, `or else`, `followed by` are words of their own, never
//! objects or verbs. This pass drops the fillers and turns the sequencing words into the
//! conjunction they mean, so that the grammar sees `and`, `or` and `then` only.
//!
//! ```text
//! Please first place the cup, then the sugar, and finally the tea.
//!   →  place the cup then the sugar then the tea
//! Place the cup or else the mug          →  place the cup or the mug
//! Place the cup. Finally, place the lid. →  place the cup . then place the lid
//! ```
//!
//! * Fillers where a step may start (the start, after a comma, a stop or a conjunction):
//!   `please`, `kindly`, `just`, `ok`, `okay`, `also`, `either`, `can/could/would/will you`,
//!   `i want you to`, `i'd like you to`, `i would like you to`, `go ahead and`.
//! * Sequencing words where a step may start: `first`, `firstly`, `first of all`, `now`,
//!   `then`, `next`, `finally`, `lastly`, `after that`, `afterwards`, `at last`. After a comma
//!   or `and` they make the joint a THEN; at the start of a later sentence they become `then`
//!   (which the grammar reads as "in order, and the verb may be left out"); at the start of
//!   the instruction they are dropped (`then` there stays, and is refused).
//! * Anywhere: `or else` → `or`, `followed by` → `then`, `as well as` / `and also` → `and`;
//!   a `first` that ends a step (`place the sugar first, then …`) and a closing `please`,
//!   `thanks` or `thank you` are dropped.

use crate::verbs::is_lexicon_verb;
use crate::words::{Kind, Token};

/// Fillers, longest first.
const FILLERS: &[&[&str]] = &[
    &["i", "would", "like", "you", "to"],
    &["i'd", "like", "you", "to"],
    &["i", "want", "you", "to"],
    &["go", "ahead", "and"],
    &["can", "you"],
    &["could", "you"],
    &["would", "you"],
    &["will", "you"],
    &["please"],
    &["kindly"],
    &["just"],
    &["ok"],
    &["okay"],
    &["also"],
    &["either"],
];

/// Sequencing words, longest first.
const SEQUENCERS: &[&[&str]] = &[
    &["first", "of", "all"],
    &["after", "that"],
    &["after", "this"],
    &["at", "last"],
    &["and", "then"],
    &["and", "finally"],
    &["first"],
    &["firstly"],
    &["now"],
    &["then"],
    &["next"],
    &["finally"],
    &["lastly"],
    &["afterwards"],
    &["afterward"],
];

/// Joints said in two or three words, and the conjunction each means.
const JOINTS: &[(&[&str], &str)] = &[
    (&["as", "well", "as"], "and"),
    (&["or", "else"], "or"),
    (&["followed", "by"], "then"),
    (&["and", "also"], "and"),
];

/// Closing politeness.
const CLOSINGS: &[&[&str]] = &[&["thank", "you"], &["thanks"], &["please"]];

/// The words of `toks` from `i` on, as far as they are words.
fn starts_with(toks: &[Token], i: usize, phrase: &[&str]) -> bool {
    phrase.iter().enumerate().all(|(k, w)| {
        toks.get(i + k)
            .is_some_and(|t| t.kind == Kind::Word && t.word == *w)
    })
}

fn matching<'p>(toks: &[Token], i: usize, phrases: &[&'p [&'p str]]) -> Option<usize> {
    phrases
        .iter()
        .find(|p| starts_with(toks, i, p))
        .map(|p| p.len())
}

/// Whether a step may start after `out`'s last token.
fn at_step_start(out: &[Token]) -> bool {
    match out.last() {
        None => true,
        Some(t) => {
            t.kind != Kind::Word || matches!(t.word.as_str(), "and" | "or" | "then" | "while")
        }
    }
}

/// Moves token `i` out of `toks` (leaving an empty comma, which is never read again: the
/// pass only looks ahead).
fn take(toks: &mut [Token], i: usize) -> Token {
    let empty = Token {
        kind: Kind::Comma,
        word: String::new(),
        place: crate::error::Place {
            word: 0,
            column: 0,
            text: String::new(),
        },
    };
    std::mem::replace(&mut toks[i], empty)
}

/// A word token with the text and place of `like`.
fn word_as(like: &Token, word: &str) -> Token {
    Token {
        kind: Kind::Word,
        word: word.to_string(),
        place: like.place.clone(),
    }
}

/// Drops fillers and turns sequencing words into conjunctions (see the module docs).
pub(crate) fn normalise(mut toks: Vec<Token>) -> Vec<Token> {
    let mut out: Vec<Token> = Vec::with_capacity(toks.len());
    let mut i = 0;
    while i < toks.len() {
        let t = &toks[i];
        // Stops: none at the start, none twice, none after a comma.
        if t.kind == Kind::Stop {
            while out.last().is_some_and(|l| l.kind == Kind::Comma) {
                out.pop();
            }
            if out.last().is_some_and(|l| l.kind != Kind::Stop) {
                out.push(take(&mut toks, i));
            }
            i += 1;
            continue;
        }
        if t.kind == Kind::Comma {
            if out.last().is_some_and(|l| l.kind == Kind::Word) {
                out.push(take(&mut toks, i));
            }
            i += 1;
            continue;
        }
        if let Some((n, conj)) = JOINTS
            .iter()
            .find(|(p, _)| starts_with(&toks, i, p))
            .map(|(p, c)| (p.len(), *c))
        {
            out.push(word_as(t, conj));
            i += n;
            continue;
        }
        if at_step_start(&out) {
            if let Some(n) = matching(&toks, i, FILLERS) {
                i += n;
                i += usize::from(toks.get(i).is_some_and(|t| t.kind == Kind::Comma));
                continue;
            }
            if let Some(n) = matching(&toks, i, SEQUENCERS) {
                let next = toks.get(i + n);
                // `next to` is a place and `next cup` an object: `next` is an order word only
                // before a comma or a verb.
                let is_order = t.word != "next"
                    || next.is_some_and(|n| n.kind == Kind::Comma || is_lexicon_verb(&n.word));
                if is_order {
                    sequence(&mut out, t);
                    i += n;
                    i += usize::from(toks.get(i).is_some_and(|t| t.kind == Kind::Comma));
                    continue;
                }
            }
        } else if t.word == "first" && ends_step(&toks, i + 1) {
            i += 1;
            continue;
        }
        if matching(&toks, i, CLOSINGS).is_some_and(|n| ends_sentence(&toks, i + n)) {
            i += matching(&toks, i, CLOSINGS).unwrap_or(1);
            continue;
        }
        out.push(take(&mut toks, i));
        i += 1;
    }
    while out
        .last()
        .is_some_and(|l| matches!(l.kind, Kind::Comma | Kind::Stop))
    {
        out.pop();
    }
    out
}

/// A sequencing word `t` where a step may start.
fn sequence(out: &mut Vec<Token>, t: &Token) {
    let then = word_as(t, "then");
    match out.last().map(|l| (l.kind, l.word.as_str())) {
        // The start of the instruction: `first`, `now`, `finally` … are dropped, a bare `then`
        // stays (and is refused: there is nothing before it).
        None => {
            if t.word == "then" || t.word == "and" {
                out.push(t.clone());
            }
        }
        Some((Kind::Stop, _)) => out.push(then),
        Some((Kind::Comma, _)) | Some((Kind::Word, "and")) => {
            // `first` after a comma says nothing about the order (`…, first the cup`).
            if t.word.starts_with("first") {
                return;
            }
            if let Some(last) = out.last_mut() {
                *last = then;
            }
            // `, and finally`: the comma and the `and` are one joint.
            if out.len() >= 2
                && out[out.len() - 2].kind == Kind::Comma
                && out.last().is_some_and(|l| l.word == "then")
            {
                let joint = out.pop();
                out.pop();
                out.extend(joint);
            }
        }
        // `then finally`, `or next`: the conjunction said already holds.
        Some(_) => {}
    }
}

/// Whether a step ends at token `i` (the end, a comma, a stop, `then` or `and then`).
fn ends_step(toks: &[Token], i: usize) -> bool {
    match toks.get(i) {
        None => true,
        Some(t) if t.kind != Kind::Word => true,
        Some(t) => t.word == "then" || starts_with(toks, i, &["and", "then"]),
    }
}

/// Whether a sentence ends at token `i` (the end or a stop, maybe after a comma).
fn ends_sentence(toks: &[Token], i: usize) -> bool {
    toks[i.min(toks.len())..]
        .iter()
        .take_while(|t| t.kind != Kind::Word)
        .any(|t| t.kind == Kind::Stop)
        || toks[i.min(toks.len())..]
            .iter()
            .all(|t| t.kind != Kind::Word)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::words::tokenize;

    fn norm(s: &str) -> String {
        let toks = tokenize(s).unwrap_or_default();
        normalise(toks)
            .iter()
            .map(|t| t.word.as_str())
            .collect::<Vec<_>>()
            .join(" ")
    }

    #[test]
    fn sequencing_and_fillers() {
        assert_eq!(
            norm("Please first place the cup, then the sugar, and finally the tea."),
            "place the cup then the sugar then the tea"
        );
        assert_eq!(
            norm("place the cup or else the mug"),
            "place the cup or the mug"
        );
        assert_eq!(
            norm("Place the cup. Finally, place the lid!"),
            "place the cup . then place the lid"
        );
        assert_eq!(
            norm("could you please put the cup down, thanks"),
            "put the cup down"
        );
        assert_eq!(
            norm("place the sugar first, then the cup"),
            "place the sugar then the cup"
        );
        assert_eq!(
            norm("place the cup next to the plate"),
            "place the cup next to the plate"
        );
        assert_eq!(norm("then place the cup"), "then place the cup");
        assert_eq!(
            norm("place the cup and now the tea"),
            "place the cup then the tea"
        );
        assert_eq!(
            norm("place the cup followed by the tea"),
            "place the cup then the tea"
        );
    }
}

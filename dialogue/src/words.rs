//! Splitting an instruction into words, commas and sentence stops, each with its place.

use crate::error::{InstructionError, Place, Problem};

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// A word (letters, digits, `_`, `-`, `'`).
    Word,
    /// `,` or `;`.
    Comma,
    /// `.`, `!` or `?`.
    Stop,
}

/// One token of an instruction.
#[derive(Clone, Debug)]
pub(crate) struct Token {
    /// What it is.
    pub kind: Kind,
    /// The word in lower case (the mark itself for punctuation).
    pub word: String,
    /// Where it is, as said.
    pub place: Place,
}

fn is_word_char(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '_' | '-' | '\'' | '’')
}

/// Splits `src` into tokens. Double quotes are ignored; sentence stops at the end are dropped
/// (a stop before the end separates sentences); any character no word or mark can hold is an
/// error.
pub(crate) fn tokenize(src: &str) -> Result<Vec<Token>, InstructionError> {
    let mut out: Vec<Token> = Vec::new();
    let mut word: Option<(String, usize)> = None;
    let mut column = 0;
    let flush = |word: &mut Option<(String, usize)>, out: &mut Vec<Token>| {
        if let Some((text, column)) = word.take() {
            let trimmed = text.trim_matches(|c| matches!(c, '_' | '-' | '\'' | '’'));
            let lower = if trimmed.contains('’') {
                trimmed.replace('’', "'").to_lowercase()
            } else {
                trimmed.to_lowercase()
            };
            let place = Place {
                word: out.len() + 1,
                column,
                text,
            };
            if lower.is_empty() {
                return Err(InstructionError::At {
                    at: place,
                    problem: Problem::BadCharacter,
                });
            }
            out.push(Token {
                kind: Kind::Word,
                word: lower,
                place,
            });
        }
        Ok(())
    };
    for c in src.chars() {
        column += 1;
        if is_word_char(c) {
            match &mut word {
                Some((text, _)) => text.push(c),
                None => word = Some((c.to_string(), column)),
            }
            continue;
        }
        flush(&mut word, &mut out)?;
        let kind = match c {
            ',' | ';' => Kind::Comma,
            '.' | '!' | '?' => Kind::Stop,
            '"' | '“' | '”' => continue,
            c if c.is_whitespace() => continue,
            _ => {
                return Err(InstructionError::At {
                    at: Place {
                        word: out.len() + 1,
                        column,
                        text: c.to_string(),
                    },
                    problem: Problem::BadCharacter,
                })
            }
        };
        out.push(Token {
            kind,
            word: c.to_string(),
            place: Place {
                word: out.len() + 1,
                column,
                text: c.to_string(),
            },
        });
    }
    flush(&mut word, &mut out)?;
    while out.last().is_some_and(|t| t.kind == Kind::Stop) {
        out.pop();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_and_places() {
        let toks = tokenize("Place the cup, then “the” Sugar.").unwrap();
        let words: Vec<&str> = toks.iter().map(|t| t.word.as_str()).collect();
        assert_eq!(words, ["place", "the", "cup", ",", "then", "the", "sugar"]);
        assert_eq!(toks[4].place.column, 16);
        assert_eq!(toks[4].place.word, 5);
        assert_eq!(toks[6].place.text, "Sugar");
    }

    #[test]
    fn refuses_odd_characters_and_keeps_inner_stops() {
        let e = tokenize("place the c@p").unwrap_err();
        assert_eq!(e.place().map(|p| p.column), Some(12));
        let toks = tokenize("place the cup. place the tea.").unwrap();
        assert_eq!(toks.iter().filter(|t| t.kind == Kind::Stop).count(), 1);
        assert!(tokenize("place the - cup").is_err());
    }
}

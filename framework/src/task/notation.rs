//! The parenthesized tree notation of CONTRACTS.md, read and printed.
//!
//! `(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))`. Printing gives one line, and reading
//! what was printed gives the same tree back.
//!
//! A list is a goal node when its head is a goal word (`THEN`, `AND`, `OR`, `WHILE`, or a
//! custom kind registered with [`parse_with`]) or when any of its arguments is itself a list;
//! otherwise it is a behaviour leaf `(VERB object)` or `(VERB object target relation)`. A bare
//! word inside a goal node is a leaf of a learned tree (`(THEN 0 (AND 1 2))`).

use super::tree::{Goal, GoalKind, Leaf, Node, Placement, Tree};
use std::fmt;
use thiserror::Error;

/// A tree text that could not be read: what is wrong and where.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("line {line}, column {column}: {problem}")]
pub struct NotationError {
    /// 1-based line of the offending token.
    pub line: usize,
    /// 1-based column (in characters) of the offending token.
    pub column: usize,
    /// What is wrong, naming the token.
    pub problem: String,
}

#[derive(Debug, Clone, PartialEq)]
enum Token<'a> {
    Open,
    Close,
    Word(&'a str),
}

#[derive(Debug, Clone, Copy)]
struct At {
    line: usize,
    column: usize,
}

fn tokenize(src: &str) -> Vec<(Token<'_>, At)> {
    let mut out = Vec::new();
    let mut line = 1;
    let mut column = 1;
    let mut word_start: Option<(usize, At)> = None;
    for (i, c) in src.char_indices() {
        let at = At { line, column };
        let breaks = c.is_whitespace() || c == '(' || c == ')';
        if breaks {
            if let Some((start, wat)) = word_start.take() {
                out.push((Token::Word(&src[start..i]), wat));
            }
            if c == '(' {
                out.push((Token::Open, at));
            } else if c == ')' {
                out.push((Token::Close, at));
            }
        } else if word_start.is_none() {
            word_start = Some((i, at));
        }
        if c == '\n' {
            line += 1;
            column = 1;
        } else {
            column += 1;
        }
    }
    if let Some((start, wat)) = word_start {
        out.push((Token::Word(&src[start..]), wat));
    }
    out
}

/// Reads a tree in the notation, with the four built-in goal kinds.
pub fn parse(src: &str) -> Result<Tree, NotationError> {
    parse_with(src, &[])
}

/// Reads a tree in the notation; `custom_goals` are the head words of user-defined goal kinds.
pub fn parse_with(src: &str, custom_goals: &[&str]) -> Result<Tree, NotationError> {
    let tokens = tokenize(src);
    let end = end_of(src);
    let mut reader = Reader {
        tokens: &tokens,
        pos: 0,
        custom_goals,
        end,
    };
    let root = match reader.tokens.first() {
        None => return Err(error(end, "the tree is empty".into())),
        // A lone word is a bare leaf: a learned tree of one object prints as `5`.
        Some((Token::Word(w), _)) if reader.tokens.len() == 1 => {
            return Ok(Tree::new(Node::Leaf(Leaf::bare(*w))))
        }
        Some((Token::Word(w), at)) => {
            return Err(error(
                *at,
                format!("`{w}`: a tree starts with `(`, as in `(THEN (PLACE cup) (PLACE tea))`"),
            ))
        }
        Some(_) => reader.node()?,
    };
    if let Some((token, at)) = reader.tokens.get(reader.pos) {
        let what = match token {
            Token::Close => "`)` closes nothing: too many closing parentheses".to_string(),
            Token::Open => "a second tree follows the first: wrap both in a goal node".into(),
            Token::Word(w) => format!("`{w}` follows the end of the tree"),
        };
        return Err(error(*at, what));
    }
    Ok(Tree::new(root))
}

fn end_of(src: &str) -> At {
    let line = src.lines().count().max(1);
    let column = src.lines().last().map_or(0, |l| l.chars().count()) + 1;
    At { line, column }
}

fn error(at: At, problem: String) -> NotationError {
    NotationError {
        line: at.line,
        column: at.column,
        problem,
    }
}

struct Reader<'t, 'a> {
    tokens: &'t [(Token<'a>, At)],
    pos: usize,
    custom_goals: &'t [&'t str],
    end: At,
}

enum Item<'a> {
    Word(&'a str, At),
    List(Node),
}

impl<'a> Reader<'_, 'a> {
    fn next(&mut self) -> Option<(Token<'a>, At)> {
        let t = self.tokens.get(self.pos).cloned();
        self.pos += 1;
        t
    }

    /// Reads one list; the opening parenthesis is the next token.
    fn node(&mut self) -> Result<Node, NotationError> {
        let (_, open_at) = self
            .next()
            .ok_or_else(|| error(self.end, "unexpected end".into()))?;
        let (head, head_at) = match self.next() {
            Some((Token::Word(w), at)) => (w, at),
            Some((Token::Close, at)) => return Err(error(at, "`()` is an empty node".into())),
            Some((Token::Open, at)) => return Err(error(
                at,
                "a node must start with its head word (THEN, AND, OR, WHILE or a verb), not `(`"
                    .into(),
            )),
            None => return Err(self.unclosed(open_at)),
        };
        let mut items = Vec::new();
        loop {
            match self.tokens.get(self.pos) {
                None => return Err(self.unclosed(open_at)),
                Some((Token::Close, _)) => {
                    self.pos += 1;
                    break;
                }
                Some((Token::Open, _)) => {
                    let child = self.node()?;
                    items.push(Item::List(child));
                }
                Some((Token::Word(w), at)) => {
                    items.push(Item::Word(w, *at));
                    self.pos += 1;
                }
            }
        }
        self.build(head, head_at, items)
    }

    fn unclosed(&self, open_at: At) -> NotationError {
        error(
            self.end,
            format!(
                "the `(` at line {}, column {} is never closed",
                open_at.line, open_at.column
            ),
        )
    }

    fn build(&self, head: &str, head_at: At, items: Vec<Item<'_>>) -> Result<Node, NotationError> {
        let builtin = GoalKind::builtin(head);
        let custom = self.custom_goals.contains(&head);
        let has_list = items.iter().any(|i| matches!(i, Item::List(_)));
        if builtin.is_some() || custom || has_list {
            let kind = builtin.unwrap_or_else(|| GoalKind::Custom(head.to_string()));
            let children: Vec<Node> = items
                .into_iter()
                .map(|item| match item {
                    Item::List(node) => node,
                    Item::Word(w, _) => Node::Leaf(Leaf::bare(w)),
                })
                .collect();
            check_goal(&kind, &children).map_err(|p| error(head_at, p))?;
            return Ok(Node::Goal(Goal { kind, children }));
        }
        let words: Vec<(&str, At)> = items
            .into_iter()
            .filter_map(|i| match i {
                Item::Word(w, at) => Some((w, at)),
                Item::List(_) => None,
            })
            .collect();
        match words.as_slice() {
            [(object, _)] => Ok(Node::Leaf(Leaf::new(head, *object))),
            [(object, _), (target, _), (relation, _)] => {
                Ok(Node::Leaf(Leaf::placed(head, *object, *target, *relation)))
            }
            [] => Err(error(
                head_at,
                format!("`({head})` names no object: a behaviour is `({head} object)`"),
            )),
            [_, (extra, at)] => Err(error(
                *at,
                format!(
                    "`{extra}`: a behaviour takes an object, or an object, a target and a relation \
                     (`({head} object target relation)`), not two words"
                ),
            )),
            [_, _, _, (extra, at), ..] => Err(error(
                *at,
                format!("`{extra}`: a behaviour takes at most three words after its verb"),
            )),
        }
    }
}

/// Checks a goal node's arity: THEN, AND, OR take two or more children; WHILE takes exactly
/// two, one of them a HOLD behaviour.
pub fn check_goal(kind: &GoalKind, children: &[Node]) -> Result<(), String> {
    match kind {
        GoalKind::Then | GoalKind::And | GoalKind::Or if children.len() < 2 => Err(format!(
            "{} needs two or more children, it has {}",
            kind.head(),
            children.len()
        )),
        GoalKind::While => {
            if children.len() != 2 {
                return Err(format!(
                    "WHILE needs exactly two children (a HOLD behaviour and an action), it has {}",
                    children.len()
                ));
            }
            let holds = children
                .iter()
                .filter(|c| c.as_leaf().is_some_and(Leaf::is_hold))
                .count();
            if holds == 0 {
                return Err("WHILE needs a (HOLD object) child".into());
            }
            Ok(())
        }
        _ if children.is_empty() => Err(format!("{} has no children", kind.head())),
        _ => Ok(()),
    }
}

impl fmt::Display for Leaf {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.verb, &self.target) {
            (None, _) => write!(f, "{}", self.object),
            (Some(verb), None) => write!(f, "({verb} {})", self.object),
            (Some(verb), Some(Placement { target, relation })) => {
                write!(f, "({verb} {} {target} {relation})", self.object)
            }
        }
    }
}

impl fmt::Display for Node {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Node::Leaf(leaf) => write!(f, "{leaf}"),
            Node::Goal(goal) => {
                write!(f, "({}", goal.kind.head())?;
                for child in &goal.children {
                    write!(f, " {child}")?;
                }
                write!(f, ")")
            }
        }
    }
}

impl fmt::Display for Tree {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.root)
    }
}

impl std::str::FromStr for Tree {
    type Err = NotationError;
    fn from_str(s: &str) -> Result<Tree, NotationError> {
        parse(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips() {
        for text in [
            "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))",
            "(PLACE pink_bar green_leg on)",
            "(THEN 0 (AND 1 2))",
            "(WHILE (HOLD yellow_bar) (PLACE pink_bar green_leg on_l))",
            "(OR (PUT book shelf in+front+of) (PICK+UP pen))",
            "5",
        ] {
            let tree = parse(text).unwrap();
            assert_eq!(tree.to_string(), text);
        }
    }

    #[test]
    fn errors_name_the_place() {
        let e = parse("(THEN (PLACE cup)\n  (PLACE))").unwrap_err();
        assert_eq!((e.line, e.column), (2, 4), "{e}");
        let e = parse("(THEN (PLACE cup) (PLACE tea)").unwrap_err();
        assert!(e.problem.contains("never closed"), "{e}");
        let e = parse("(AND (PLACE cup))").unwrap_err();
        assert!(e.problem.contains("two or more"), "{e}");
        let e = parse("(PLACE cup))").unwrap_err();
        assert_eq!((e.line, e.column), (1, 12));
    }
}

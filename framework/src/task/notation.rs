//! The parenthesized tree notation of CONTRACTS.md, read and printed.
//!
//! `(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))`. Printing gives one line, and reading
//! what was printed gives the same tree back.
//!
//! A list is a goal node when its head is a goal word (`THEN`, `AND`, `OR`, `WHILE`, or a
//! custom kind registered with [`parse_with`]) or when any of its arguments is itself a list;
//! otherwise it is a behaviour leaf `(VERB object)` or `(VERB object target relation)`. A bare
//! word inside a goal node is a leaf of a learned tree (`(THEN 0 (AND 1 2))`).

use super::limits::{quote, shorten, MAX_DEPTH, MAX_NODES};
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
///
/// The reading is iterative (no recursion on the input's depth) and refuses a tree that nests
/// deeper than [`MAX_DEPTH`] or has more than [`MAX_NODES`] nodes at the token that crosses
/// the limit, so any input is refused or read in time linear in its length.
pub fn parse_with(src: &str, custom_goals: &[&str]) -> Result<Tree, NotationError> {
    let tokens = tokenize(src);
    let end = end_of(src);
    let reader = Reader { custom_goals };
    match tokens.first() {
        None => Err(error(end, "the tree is empty".into())),
        // A lone word is a bare leaf: a learned tree of one object prints as `5`.
        Some((Token::Word(w), _)) if tokens.len() == 1 => Ok(Tree::new(Node::Leaf(Leaf::bare(*w)))),
        Some((Token::Word(w), at)) => Err(error(
            *at,
            format!(
                "{}: a tree starts with `(`, as in `(THEN (PLACE cup) (PLACE tea))`",
                quote(w)
            ),
        )),
        Some((Token::Close, at)) => Err(error(
            *at,
            "unexpected `)`: it closes nothing (a tree starts with `(`)".into(),
        )),
        Some((Token::Open, _)) => reader.read(&tokens, end),
    }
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

struct Reader<'t> {
    custom_goals: &'t [&'t str],
}

enum Item<'a> {
    Word(&'a str, At),
    List(Node),
}

/// A list being read: where it opened, its head word and the items so far.
struct Open<'a> {
    open_at: At,
    head: &'a str,
    head_at: At,
    items: Vec<Item<'a>>,
}

impl Reader<'_> {
    /// Reads the tree that starts at the first token (an opening parenthesis), with an explicit
    /// stack of open lists instead of recursion.
    fn read<'a>(&self, tokens: &[(Token<'a>, At)], end: At) -> Result<Tree, NotationError> {
        let mut stack: Vec<Open<'a>> = Vec::new();
        let mut nodes = 0usize;
        let mut pos = 0;
        while let Some((token, at)) = tokens.get(pos) {
            pos += 1;
            match token {
                Token::Open => {
                    if stack.len() >= MAX_DEPTH {
                        return Err(too_deep(*at));
                    }
                    let (head, head_at) =
                        match tokens.get(pos) {
                            Some((Token::Word(w), wat)) => (*w, *wat),
                            Some((Token::Close, cat)) => {
                                return Err(error(*cat, "`()` is an empty node".into()))
                            }
                            Some((Token::Open, oat)) => return Err(error(
                                *oat,
                                "a node must start with its head word (THEN, AND, OR, WHILE or a \
                             verb), not `(`"
                                    .into(),
                            )),
                            None => return Err(unclosed(end, *at)),
                        };
                    pos += 1;
                    stack.push(Open {
                        open_at: *at,
                        head,
                        head_at,
                        items: Vec::new(),
                    });
                }
                Token::Word(w) => match stack.last_mut() {
                    Some(open) => open.items.push(Item::Word(w, *at)),
                    None => {
                        return Err(error(
                            *at,
                            format!("{} follows the end of the tree", quote(w)),
                        ))
                    }
                },
                Token::Close => {
                    let Some(open) = stack.pop() else {
                        return Err(error(
                            *at,
                            "`)` closes nothing: too many closing parentheses".into(),
                        ));
                    };
                    nodes += 1 + open
                        .items
                        .iter()
                        .filter(|i| matches!(i, Item::Word(..)))
                        .count();
                    if nodes > MAX_NODES {
                        return Err(error(
                            *at,
                            format!(
                                "the tree has more than {MAX_NODES} nodes, the limit \
                                 (see Limits in the README)"
                            ),
                        ));
                    }
                    let level = stack.len() + 1;
                    let node = self.build(open.head, open.head_at, open.items)?;
                    // A bare word in a goal node is a leaf one level below it.
                    if level >= MAX_DEPTH && node.children().iter().any(|c| c.as_leaf().is_some()) {
                        return Err(too_deep(open.head_at));
                    }
                    match stack.last_mut() {
                        Some(parent) => parent.items.push(Item::List(node)),
                        None => {
                            if let Some((token, at)) = tokens.get(pos) {
                                let what = match token {
                                    Token::Close => {
                                        "`)` closes nothing: too many closing parentheses"
                                            .to_string()
                                    }
                                    Token::Open => "a second tree follows the first: wrap both \
                                                    in a goal node"
                                        .into(),
                                    Token::Word(w) => {
                                        format!("{} follows the end of the tree", quote(w))
                                    }
                                };
                                return Err(error(*at, what));
                            }
                            return Ok(Tree::new(node));
                        }
                    }
                }
            }
        }
        let open_at = stack.last().map_or(end, |o| o.open_at);
        Err(unclosed(end, open_at))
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
                format!(
                    "`({})` names no object: a behaviour is `({} object)`",
                    shorten(head),
                    shorten(head)
                ),
            )),
            [_, (extra, at)] => Err(error(
                *at,
                format!(
                    "{}: a behaviour takes an object, or an object, a target and a relation \
                     (`({} object target relation)`), not two words",
                    quote(extra),
                    shorten(head)
                ),
            )),
            [_, _, _, (extra, at), ..] => Err(error(
                *at,
                format!(
                    "{}: a behaviour takes at most three words after its verb",
                    quote(extra)
                ),
            )),
        }
    }
}

fn too_deep(at: At) -> NotationError {
    error(
        at,
        format!(
            "the tree nests deeper than {MAX_DEPTH} levels, the limit (see Limits in the README)"
        ),
    )
}

fn unclosed(end: At, open_at: At) -> NotationError {
    error(
        end,
        format!(
            "the `(` at line {}, column {} is never closed",
            open_at.line, open_at.column
        ),
    )
}

/// Checks a goal node's arity: THEN, AND, OR take two or more children; WHILE takes exactly
/// two, one of them a HOLD behaviour.
pub fn check_goal(kind: &GoalKind, children: &[Node]) -> Result<(), String> {
    match kind {
        GoalKind::Then | GoalKind::And | GoalKind::Or if children.len() < 2 => Err(format!(
            "{} needs two or more children, it has {}",
            shorten(kind.head()),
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
        _ if children.is_empty() => Err(format!("{} has no children", shorten(kind.head()))),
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

//! One reader for JSON-or-YAML files (tasks, scenarios, demonstrations), with errors in the
//! user's words.
//!
//! Text that is strict JSON is read as JSON; anything else (flow-style YAML such as
//! `{good: [[0,1],[1,0]]}` included) is read as YAML. An error is one line: where (line and
//! column) and what was expected, never a parser's or a Rust type's name, and never more than
//! [`MAX_QUOTE`](super::limits::MAX_QUOTE) characters of the input quoted at once.

use super::limits::{shorten, MAX_FILE_BYTES, MAX_FILE_DEPTH};

/// Reads strict JSON or else YAML into `T`; the error is one line naming the line and column,
/// and what was wrong there. Every grove file format (tasks, scenarios, demonstrations) reads
/// through here. Files larger than [`MAX_FILE_BYTES`] or nested deeper than
/// [`MAX_FILE_DEPTH`] are refused with a message naming the limit.
pub fn from_json_or_yaml<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, String> {
    if text.trim().is_empty() {
        return Err("the file is empty".into());
    }
    if text.len() > MAX_FILE_BYTES {
        return Err(format!(
            "the file is larger than {} MiB, the limit (see Limits in the README)",
            MAX_FILE_BYTES / (1024 * 1024)
        ));
    }
    if let Some(at) = nesting_beyond_limit(text) {
        return Err(format!(
            "{at}: the file nests deeper than {MAX_FILE_DEPTH} levels of maps and lists, the \
             limit (see Limits in the README)"
        ));
    }
    let first = text.trim_start().chars().next();
    let json_like = matches!(first, Some('{' | '['));
    if json_like && serde_json::from_str::<serde::de::IgnoredAny>(text).is_ok() {
        return serde_json::from_str(text).map_err(|e| json_message(&e));
    }
    let options = serde_saphyr::options! {
        with_snippet: false,
        budget: serde_saphyr::budget! { max_depth: MAX_FILE_DEPTH + 2 },
    };
    serde_saphyr::from_str_with_options(text, options).map_err(|e| yaml_message(&e))
}

/// Where the text first nests deeper than [`MAX_FILE_DEPTH`]: brackets (JSON, YAML flow
/// style) outside quotes, plus block indentation levels (YAML). A linear scan that errs on the
/// side of counting: YAML block lists written flush with their key count a level each.
fn nesting_beyond_limit(text: &str) -> Option<String> {
    let mut indents: Vec<usize> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let content = line.trim_start_matches([' ', '-']);
        if content.is_empty() || content.starts_with('#') {
            continue;
        }
        let indent = line.len() - content.len();
        while indents.last().is_some_and(|&i| i >= indent) {
            indents.pop();
        }
        indents.push(indent);
        // Each `- ` on a line opens a list item inside the previous level.
        let dashes = line[..indent].matches('-').count();
        if indents.len() + dashes > MAX_FILE_DEPTH {
            return Some(format!("line {}", n + 1));
        }
    }
    let mut depth = 0usize;
    let mut quote: Option<char> = None;
    let mut escaped = false;
    let (mut line, mut column) = (1, 0);
    for c in text.chars() {
        if c == '\n' {
            line += 1;
            column = 0;
            // YAML quoted scalars may span lines, but a stray quote must not hide the rest.
            if quote == Some('\'') {
                quote = None;
            }
            continue;
        }
        column += 1;
        match quote {
            Some(q) => {
                if escaped {
                    escaped = false;
                } else if c == '\\' && q == '"' {
                    escaped = true;
                } else if c == q {
                    quote = None;
                }
            }
            None => match c {
                '"' | '\'' => quote = Some(c),
                '[' | '{' => {
                    depth += 1;
                    if depth > MAX_FILE_DEPTH {
                        return Some(format!("line {line}, column {column}"));
                    }
                }
                ']' | '}' => depth = depth.saturating_sub(1),
                _ => {}
            },
        }
    }
    None
}

fn json_message(e: &serde_json::Error) -> String {
    located(e.line(), e.column(), &e.to_string())
}

fn yaml_message(e: &serde_saphyr::Error) -> String {
    let e = e.without_snippet();
    let message = e.to_string();
    let message = message.strip_prefix("error: ").unwrap_or(&message);
    // The message starts with its own location, `line L column C: `; say it once, our way.
    let rest = match message.split_once(": ") {
        Some((head, rest)) if head.starts_with("line ") => rest,
        _ => message,
    };
    match e.location() {
        Some(at) if at.line() > 0 => located(at.line() as usize, at.column() as usize, rest),
        _ => plain(rest),
    }
}

/// `message` without a trailing ` at line L, column C` (or `L column C`).
fn strip_location(message: &str) -> &str {
    let Some(i) = message.rfind(" at line ") else {
        return message;
    };
    let tail = &message[i + " at line ".len()..];
    let Some((l, c)) = tail.split_once(" column ") else {
        return message;
    };
    let digits = |s: &str| !s.is_empty() && s.chars().all(|ch| ch.is_ascii_digit());
    if digits(l.trim_end_matches(',')) && digits(c) {
        &message[..i]
    } else {
        message
    }
}

fn located(line: usize, column: usize, message: &str) -> String {
    // Some messages end with their location again: say it once.
    let message = strip_location(message);
    if line == 0 {
        return plain(message);
    }
    format!("line {line}, column {column}: {}", plain(message))
}

/// A parser's message in the user's words: one line, no type or option names, quotes cut
/// short.
pub(crate) fn plain(message: &str) -> String {
    let message = message.lines().next().unwrap_or("").trim();
    let mut out = message.to_string();
    if let Some(rest) = out.strip_prefix("duplicate mapping key: ") {
        let key = rest
            .split(", set DuplicateKeyPolicy")
            .next()
            .unwrap_or(rest)
            .trim();
        out = format!("`{}` is given twice", shorten(key));
    }
    for (from, to) in [
        (
            "data did not match any variant of untagged enum ",
            "none of the accepted forms: ",
        ),
        ("expected struct ", "expected a map: "),
        ("expected enum ", "expected one of the accepted forms: "),
        ("recursion limit exceeded", "the file nests too deeply"),
    ] {
        // (the replacements drop the type name that follows)
        if let Some(i) = out.find(from) {
            // The type's name follows: drop it.
            let after = &out[i + from.len()..];
            let name_end = after
                .find(|c: char| !c.is_alphanumeric() && c != '_')
                .unwrap_or(after.len());
            let tail = &after[name_end..];
            out = format!("{}{}{}", &out[..i], to.trim_end_matches(": "), tail);
        }
    }
    for (from, to) in [
        ("unknown variant ", "unknown value "),
        ("expected sequence start", "expected a list"),
        ("expected mapping start", "expected a map"),
        (
            "invalid u32",
            "expected a whole number from 0 to 4294967295",
        ),
        ("invalid u64", "expected a whole number, 0 or more"),
        ("invalid type: sequence", "found a list"),
        ("invalid type: map", "found a map"),
        ("invalid type: integer", "found the number"),
        ("invalid type: floating point", "found the number"),
        ("invalid type: string", "found the text"),
        ("invalid type: boolean", "found"),
        ("invalid type: unit value", "found nothing"),
        ("invalid type: ", "found "),
    ] {
        out = out.replace(from, to);
    }
    cut_quotes(&out)
}

/// Cuts every quoted stretch (in `"`, or in backquotes) longer than the quoting limit.
fn cut_quotes(message: &str) -> String {
    let mut out = String::with_capacity(message.len().min(400));
    let mut rest = message;
    while let Some(start) = rest.find(['"', '`']) {
        let q = rest[start..].chars().next().unwrap_or('"');
        out.push_str(&rest[..=start]);
        let after = &rest[start + 1..];
        match after.find(q) {
            Some(end) => {
                out.push_str(&shorten(&after[..end]));
                out.push(q);
                rest = &after[end + 1..];
            }
            None => {
                out.push_str(&shorten(after));
                rest = "";
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[allow(dead_code)]
    struct Demo {
        good: Vec<Vec<u32>>,
    }

    #[test]
    fn flow_style_yaml_is_yaml() {
        let d: Demo = from_json_or_yaml("{good: [[0,1],[1,0]]}").unwrap();
        assert_eq!(d.good, vec![vec![0, 1], vec![1, 0]]);
        let d: Demo = from_json_or_yaml("{\"good\": [[0,1]]}").unwrap();
        assert_eq!(d.good, vec![vec![0, 1]]);
    }

    #[test]
    fn errors_are_one_line_in_plain_words() {
        let e = from_json_or_yaml::<Demo>("good: [[0,1]]\ngood: [[1]]\n").unwrap_err();
        assert_eq!(e, "line 2, column 1: `good` is given twice");
        let e = from_json_or_yaml::<Demo>(&format!("{{\"good\": \"{}\"}}", "x".repeat(5000)))
            .unwrap_err();
        assert!(!e.contains('\n') && e.len() < 200, "{e}");
    }

    #[test]
    fn deep_files_are_refused_before_parsing() {
        let deep = format!("{}{}", "[".repeat(14_000), "]".repeat(14_000));
        let e = from_json_or_yaml::<Demo>(&deep).unwrap_err();
        assert!(e.contains("nests deeper than 128 levels"), "{e}");
        let deep: String = (0..2000)
            .map(|i| format!("{}a:\n", " ".repeat(i)))
            .collect();
        let e = from_json_or_yaml::<Demo>(&deep).unwrap_err();
        assert!(e.contains("nests deeper than 128 levels"), "{e}");
    }
}

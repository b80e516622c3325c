//! The limits every reader enforces before it recurses, and the quoting of user input in
//! messages.
//!
//! The README's "Limits" section states the same numbers; a test keeps them in step.

/// The deepest nesting of a tree: at most this many goal nodes and leaves on the way from the
/// root to any leaf, the root and the leaf included (a lone `(PLACE cup)` nests one level).
pub const MAX_DEPTH: usize = 256;

/// The most nodes (goal nodes and leaves) a tree may have.
pub const MAX_NODES: usize = 100_000;

/// The deepest nesting of a YAML or JSON file: maps and lists inside one another. A tree
/// written out as nested maps takes two levels per tree level (a map and its `children` list),
/// so trees deeper than about 60 levels are written in notation instead.
pub const MAX_FILE_DEPTH: usize = 128;

/// The largest file grove reads (tasks, scenarios, demonstrations), in bytes.
pub const MAX_FILE_BYTES: usize = 16 * 1024 * 1024;

/// The most characters of user input a message quotes; longer input is cut with `…`.
pub const MAX_QUOTE: usize = 60;

/// `text` cut to at most [`MAX_QUOTE`] characters, with `…` when it was longer.
pub fn shorten(text: &str) -> String {
    if text.chars().count() <= MAX_QUOTE {
        return text.to_string();
    }
    let mut out: String = text.chars().take(MAX_QUOTE - 1).collect();
    out.push('…');
    out
}

/// `text` in backquotes for a message, cut to at most [`MAX_QUOTE`] characters.
pub fn quote(text: &str) -> String {
    format!("`{}`", shorten(text))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_input_is_cut_short_input_is_kept() {
        assert_eq!(quote("cup"), "`cup`");
        let long = "x".repeat(1000);
        let q = shorten(&long);
        assert_eq!(q.chars().count(), MAX_QUOTE);
        assert!(q.ends_with('…'));
        assert_eq!(shorten(&"é".repeat(MAX_QUOTE)), "é".repeat(MAX_QUOTE));
    }
}

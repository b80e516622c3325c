//! Trees for people: indented text and Graphviz DOT.

use super::tree::{Node, Tree};
use std::fmt::Write;

/// The tree as indented text, one node a line, each with its path:
///
/// ```text
/// THEN []
///   (PLACE cup) [0]
///   AND [1]
///     (PLACE sugar) [1, 0]
/// ```
pub fn to_text(tree: &Tree) -> String {
    let mut out = String::new();
    for (path, node) in tree.nodes() {
        let indent = "  ".repeat(path.0.len());
        let _ = writeln!(out, "{indent}{} {path}", node.label());
    }
    out
}

/// The tree as a Graphviz DOT digraph: goal nodes light purple boxes, behaviours dark purple
/// ellipses, as in the dissertation's figures. Render with `dot -Tsvg`.
pub fn to_dot(tree: &Tree) -> String {
    let mut out = String::from(
        "digraph task {\n  node [fontname=\"Helvetica\"];\n  edge [arrowhead=none];\n",
    );
    let nodes = tree.nodes();
    for (id, (_, node)) in nodes.iter().enumerate() {
        let label = node.label().replace('"', "\\\"");
        let style = match node {
            Node::Goal(_) => "shape=box, style=\"rounded,filled\", fillcolor=\"#d9c8f0\"",
            Node::Leaf(_) => "shape=ellipse, style=filled, fillcolor=\"#7b4fb8\", fontcolor=white",
        };
        let _ = writeln!(out, "  n{id} [label=\"{label}\", {style}];");
    }
    for (id, (path, _)) in nodes.iter().enumerate() {
        if path.0.is_empty() {
            continue;
        }
        let parent_path = crate::task::Path(path.0[..path.0.len() - 1].to_vec());
        if let Some(parent) = nodes.iter().position(|(p, _)| *p == parent_path) {
            let _ = writeln!(out, "  n{parent} -> n{id};");
        }
    }
    out.push_str("}\n");
    out
}

//! What `aerie plan --format json` writes besides `aerie::htn::plan_json`: the decomposition tree
//! (`--tree`) and the check that every number is one JSON can carry.
//!
//! The tree is an array of the problem's tasks, each a nested object:
//! `{"task": NAME, "args": [...], "branch": LABEL, "subtasks": [...]}` for a task a method
//! reduced (`LABEL` names the method's branch, as JSHOP2 does), `{"task", "args", "step": K}` for
//! a primitive task (`K` = its step in the plan, 1-based), `{"task", "args", "open": true}` for a
//! task the search left undone. Written with an explicit stack: any depth, linear time.

use aerie::htn::{Domain, DoneBy, Names, Plan, term_json};
use std::fmt::Write as _;

/// The tree of `plan` as JSON text, if the plan keeps its tree.
pub fn tree_json(plan: &Plan, domain: &Domain, names: Names<'_>) -> Option<String> {
    enum Item {
        /// A node, and whether it is the first of its siblings.
        Node(usize, bool),
        Text(&'static str),
    }
    let tree = plan.tree.as_ref()?;
    let text = |s: &str| serde_json::Value::from(s).to_string();
    let mut out = String::from("[");
    let mut stack = vec![Item::Text("]")];
    let children = |list: &[usize]| {
        let mut items: Vec<Item> = list
            .iter()
            .enumerate()
            .map(|(i, &c)| Item::Node(c, i == 0))
            .collect();
        items.reverse();
        items
    };
    stack.extend(children(&tree.roots));
    while let Some(item) = stack.pop() {
        let (n, first) = match item {
            Item::Text(t) => {
                out.push_str(t);
                continue;
            }
            Item::Node(n, first) => (n, first),
        };
        let node = &tree.nodes[n];
        if !first {
            out.push(',');
        }
        let args: Vec<serde_json::Value> = node.args.iter().map(|a| term_json(a, names)).collect();
        let _ = write!(
            out,
            "{{\"task\":{},\"args\":{}",
            text(names.symbols.name(node.name)),
            serde_json::Value::Array(args)
        );
        match node.done_by {
            DoneBy::Method { method, branch } => {
                let _ = write!(
                    out,
                    ",\"branch\":{},\"subtasks\":[",
                    text(domain.branch_label(method, branch))
                );
                stack.push(Item::Text("]}"));
                stack.extend(children(&node.children));
            }
            DoneBy::Step(step) => {
                let _ = write!(out, ",\"step\":{}}}", step + 1);
            }
            DoneBy::Open => out.push_str(",\"open\":true}"),
        }
    }
    Some(out)
}

/// The first place in `v` that holds no value: `serde_json` writes a number that is not finite
/// (an infinite cost, a NaN argument) as `null`, and nothing else of a plan is `null`.
pub fn non_finite(v: &serde_json::Value) -> Option<String> {
    use serde_json::Value;
    let mut stack = vec![(String::new(), v)];
    while let Some((at, v)) = stack.pop() {
        match v {
            Value::Null => return Some(at),
            Value::Array(items) => stack.extend(
                items
                    .iter()
                    .enumerate()
                    .rev()
                    .map(|(i, x)| (format!("{at}[{i}]"), x)),
            ),
            Value::Object(map) => {
                stack.extend(map.iter().rev().map(|(k, x)| (format!("{at}.{k}"), x)))
            }
            _ => {}
        }
    }
    None
}

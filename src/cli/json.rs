//! What `aerie plan --format json` writes besides `aerie::htn::plan_json`: the decomposition tree
//! (`--tree`) and the check that every number is one JSON can carry.
//!
//! The tree is one object, flat (its nesting does not grow with the tree's depth, so any JSON
//! reader takes it) and linear in the plan's size (a long argument is written once):
//!
//! ```text
//! {"terms": [TERM, ...], "roots": [N, ...], "nodes": [NODE, ...]}
//! NODE = {"task": NAME, "args": [ARG, ...], "branch": LABEL, "subtasks": [N, ...]}  (a method's)
//!      | {"task": NAME, "args": [ARG, ...], "step": K}                              (a primitive's)
//!      | {"task": NAME, "args": [ARG, ...], "open": true}                           (left undone)
//! ARG  = a term as in the plan's steps | {"term": T}
//! ```
//!
//! `roots` are the problem's tasks and `subtasks` a node's children, as indices into `nodes`,
//! which lists the tree depth first (a node before its subtasks); `LABEL` names the method's
//! branch (as JSHOP2 does), `K` is the task's step in the plan (1-based). A list argument of
//! [`SHARED_ITEMS`] items or more is written once into `terms` and referred to as `{"term": T}`
//! (the index into `terms`) wherever it recurs; an entry of `terms` may itself be
//! `{"list": [ITEM, ...], "tail": {"term": T}}`: those items, then the items of entry `T`, which
//! comes earlier (a list that grows by an item per level is written an item per level). Replacing
//! each `{"term": T}` by its entry, and a `"tail"` that is a list by its items, gives every
//! argument in full.

use aerie::htn::{Domain, DoneBy, List, Names, Plan, Term, term_json};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::Arc;

/// A list argument of this many items or more is written once, in the tree's `terms`.
pub const SHARED_ITEMS: usize = 8;

/// The tree of `plan` as JSON text, if the plan keeps its tree.
pub fn tree_json(plan: &Plan, domain: &Domain, names: Names<'_>) -> Option<String> {
    let tree = plan.tree.as_ref()?;
    // Depth first, with an explicit stack (a tree may be a million levels deep).
    let mut order = Vec::with_capacity(tree.nodes.len());
    let mut stack: Vec<usize> = tree.roots.iter().rev().copied().collect();
    while let Some(n) = stack.pop() {
        order.push(n);
        stack.extend(tree.nodes[n].children.iter().rev());
    }
    let mut index = vec![0usize; tree.nodes.len()];
    for (i, &n) in order.iter().enumerate() {
        index[n] = i;
    }
    let indices = |list: &[usize]| {
        let shown: Vec<String> = list.iter().map(|&n| index[n].to_string()).collect();
        format!("[{}]", shown.join(","))
    };
    let text = |s: &str| serde_json::Value::from(s).to_string();
    let mut terms = Terms::new(names);
    let mut nodes = String::new();
    for (i, &n) in order.iter().enumerate() {
        let node = &tree.nodes[n];
        if i > 0 {
            nodes.push(',');
        }
        let args: Vec<String> = node.args.iter().map(|a| terms.arg(a)).collect();
        let _ = write!(
            nodes,
            "{{\"task\":{},\"args\":[{}]",
            text(names.symbols.name(node.name)),
            args.join(",")
        );
        let _ = match node.done_by {
            DoneBy::Method { method, branch } => write!(
                nodes,
                ",\"branch\":{},\"subtasks\":{}}}",
                text(domain.branch_label(method, branch)),
                indices(&node.children)
            ),
            DoneBy::Step(step) => write!(nodes, ",\"step\":{}}}", step + 1),
            DoneBy::Open => write!(nodes, ",\"open\":true}}"),
        };
    }
    Some(format!(
        "{{\"terms\":[{}],\"roots\":{},\"nodes\":[{nodes}]}}",
        terms.entries.join(","),
        indices(&tree.roots)
    ))
}

/// The tree's table of long list arguments: each written once, a list that extends an earlier
/// entry written as its own items and a reference to that entry.
struct Terms<'a> {
    names: Names<'a>,
    /// The JSON text of each entry.
    entries: Vec<String>,
    /// Entries by the list they stand for (an argument passed on unchanged is the same list;
    /// the tree keeps every list alive while it is written).
    by_list: HashMap<*const List, usize>,
    /// Entries by the hash and length of their list, with the list.
    by_value: HashMap<(u64, usize), Vec<(usize, Term)>>,
}

impl<'a> Terms<'a> {
    fn new(names: Names<'a>) -> Self {
        Terms {
            names,
            entries: Vec::new(),
            by_list: HashMap::new(),
            by_value: HashMap::new(),
        }
    }

    /// An argument as written in a node: the term, or a reference to its entry.
    fn arg(&mut self, t: &Term) -> String {
        match t {
            Term::List(l) if l.items().len() >= SHARED_ITEMS => {
                format!("{{\"term\":{}}}", self.entry(t, l))
            }
            _ => term_json(t, self.names).to_string(),
        }
    }

    /// The entry of the list `t` (= `l`), made if there is none equal to it.
    fn entry(&mut self, t: &Term, l: &Arc<List>) -> usize {
        if let Some(&k) = self.by_list.get(&Arc::as_ptr(l)) {
            return k;
        }
        let items = l.items();
        let n = items.len();
        // The hash of each suffix `items[j..]` with the tail, from the right: linear.
        let mut suffix = vec![hash(&l.tail); n + 1];
        for j in (0..n).rev() {
            suffix[j] = hash(&(hash(&items[j]), suffix[j + 1]));
        }
        // The longest suffix that is an entry already (entries have SHARED_ITEMS items or more).
        let found = (0..=n - SHARED_ITEMS).find_map(|j| {
            let candidates = self.by_value.get(&(suffix[j], n - j))?;
            candidates.iter().find_map(|(k, e)| match e {
                Term::List(e) if same_items(&items[j..], &l.tail, e) => Some((j, *k)),
                _ => None,
            })
        });
        let text = match found {
            Some((0, k)) => {
                self.by_list.insert(Arc::as_ptr(l), k);
                return k;
            }
            Some((j, k)) => {
                let head: Vec<serde_json::Value> = items[..j]
                    .iter()
                    .map(|x| term_json(x, self.names))
                    .collect();
                format!(
                    "{{\"list\":{},\"tail\":{{\"term\":{k}}}}}",
                    serde_json::Value::Array(head)
                )
            }
            None => term_json(t, self.names).to_string(),
        };
        let k = self.entries.len();
        self.entries.push(text);
        self.by_list.insert(Arc::as_ptr(l), k);
        self.by_value
            .entry((suffix[0], n))
            .or_default()
            .push((k, t.clone()));
        k
    }
}

fn hash(t: &impl Hash) -> u64 {
    let mut h = DefaultHasher::new();
    t.hash(&mut h);
    h.finish()
}

/// Whether `items` then `tail` are the items and tail of `e`, numbers bit for bit (`-0.0` is
/// written apart from `0.0`).
fn same_items(items: &[Term], tail: &Term, e: &List) -> bool {
    items.len() == e.items().len()
        && items.iter().zip(e.items()).all(|(a, b)| same(a, b))
        && same(tail, &e.tail)
}

fn same(a: &Term, b: &Term) -> bool {
    match (a, b) {
        (Term::Num(x), Term::Num(y)) => x.to_bits() == y.to_bits(),
        (Term::List(x), Term::List(y)) => same_items(x.items(), &x.tail, y),
        (Term::Var(_) | Term::Call(_), _) => false,
        _ => a == b,
    }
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

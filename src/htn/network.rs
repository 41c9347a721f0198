//! Task networks (`tests/domains/unordered`, `tests/domains/immediate`) as persistent lists, so that each search step shares the rest of the
//! network with its parent and backtracking is dropping a pointer.
//!
//! A network is an ordered sequence of items; an item is a task or an unordered set of
//! sequences. Ordered lists nested in ordered lists are concatenated, and empty items are never
//! stored, which leaves JSHOP2's `getFirst` unchanged: an ordered list offers the first tasks of
//! its first non-empty child, an unordered one those of every child, and the first `:immediate`
//! task met becomes the only candidate.

use super::builtins::Functions;
use super::domain::TaskTree;
use super::error::PlanError;
use super::term::{Sym, Term};
use super::unify::{Bindings, instantiate_all};
use std::hash::{Hash, Hasher};
use std::rc::Rc;

/// A task instance in a network.
#[derive(Debug)]
pub struct Task {
    pub name: Sym,
    pub args: Box<[Term]>,
    pub primitive: bool,
    pub immediate: bool,
}

#[derive(Clone, Debug)]
pub enum Item {
    Task(Rc<Task>),
    Unordered(Rc<[Net]>),
}

/// An ordered sequence of items.
#[derive(Clone, Debug, Default)]
pub struct Net(Option<Rc<(Item, Net)>>);

/// Long sequences are freed in a loop, not by recursion.
impl Drop for Net {
    fn drop(&mut self) {
        let mut cur = self.0.take();
        while let Some(rc) = cur {
            match Rc::try_unwrap(rc) {
                Ok((_item, mut rest)) => cur = rest.0.take(),
                Err(_) => break,
            }
        }
    }
}

/// A task that can be done next, and the path to it: the child index at each unordered item on
/// the way (the task is the first item of the sequence the path leads to).
#[derive(Clone, Debug)]
pub struct Candidate {
    pub task: Rc<Task>,
    pub path: Box<[u32]>,
}

impl Net {
    pub fn is_empty(&self) -> bool {
        self.0.is_none()
    }

    /// `items` followed by `rest`.
    pub fn prepend(
        items: impl IntoIterator<Item = Item, IntoIter: DoubleEndedIterator>,
        rest: Net,
    ) -> Net {
        items
            .into_iter()
            .rev()
            .fold(rest, |acc, it| Net(Some(Rc::new((it, acc)))))
    }

    /// The candidates of JSHOP2's `getFirst`, with paths prefixed by `prefix`.
    pub fn first(&self, prefix: &[u32]) -> Vec<Candidate> {
        if self.is_empty() {
            return Vec::new();
        }
        // Made with the room a first push would give it (without growing it from nothing).
        let mut res = Vec::with_capacity(4);
        let mut path = prefix.to_vec();
        walk(self, &mut path, &mut res);
        res
    }

    /// The network with the task at `path` replaced by `items`.
    pub fn replace(&self, path: &[u32], items: &[Item]) -> Net {
        let (item, rest) = &**self.0.as_ref().expect("path leads to a task");
        match path.split_first() {
            None => Net::prepend(items.iter().cloned(), rest.clone()),
            Some((&i, tail)) => {
                let Item::Unordered(children) = item else {
                    unreachable!("path step into a task")
                };
                let mut new: Vec<Net> = children.to_vec();
                new[i as usize] = children[i as usize].replace(tail, items);
                if new.iter().all(Net::is_empty) {
                    rest.clone()
                } else {
                    Net(Some(Rc::new((Item::Unordered(new.into()), rest.clone()))))
                }
            }
        }
    }

    /// A hash of the network's structure and tasks, variables by their slot (the verifier's
    /// memo of refuted search nodes: equal networks give equal fingerprints).
    pub fn fingerprint(&self, h: &mut impl Hasher) {
        let mut cur = self;
        while let Some(cell) = &cur.0 {
            match &cell.0 {
                Item::Task(t) => {
                    h.write_u8(1);
                    h.write_u32(t.name.0);
                    h.write_u8(u8::from(t.immediate));
                    h.write_usize(t.args.len());
                    t.args.iter().for_each(|a| term_fingerprint(a, h));
                }
                Item::Unordered(cs) => {
                    h.write_u8(2);
                    h.write_usize(cs.len());
                    cs.iter().for_each(|c| c.fingerprint(h));
                }
            }
            cur = &cell.1;
        }
        h.write_u8(0);
    }

    /// Every task in the network, in order (for display).
    pub fn tasks(&self) -> Vec<Rc<Task>> {
        let mut out = Vec::new();
        let mut stack = vec![self.clone()];
        while let Some(net) = stack.pop() {
            let Some(cell) = &net.0 else { continue };
            stack.push(cell.1.clone());
            match &cell.0 {
                Item::Task(t) => out.push(t.clone()),
                Item::Unordered(cs) => stack.extend(cs.iter().rev().cloned()),
            }
        }
        out
    }
}

fn term_fingerprint(t: &Term, h: &mut impl Hasher) {
    match t {
        Term::Var(v) => {
            h.write_u8(3);
            h.write_u32(*v);
        }
        Term::List(l) => {
            h.write_u8(4);
            h.write_usize(l.items().len());
            l.items().iter().for_each(|i| term_fingerprint(i, h));
            term_fingerprint(&l.tail, h);
        }
        // Not evaluated yet: only the same call is the same.
        Term::Call(c) => {
            h.write_u8(5);
            h.write_usize(std::sync::Arc::as_ptr(c) as usize);
        }
        t => t.hash(h),
    }
}

fn walk(net: &Net, path: &mut Vec<u32>, res: &mut Vec<Candidate>) -> bool {
    let Some(cell) = &net.0 else { return false };
    match &cell.0 {
        Item::Task(t) => {
            let c = Candidate {
                task: t.clone(),
                path: path.as_slice().into(),
            };
            if t.immediate {
                res.clear();
                res.push(c);
                return true;
            }
            res.push(c);
            false
        }
        Item::Unordered(children) => {
            for (i, c) in children.iter().enumerate() {
                path.push(i as u32);
                let imm = walk(c, path, res);
                path.pop();
                if imm {
                    return true;
                }
            }
            false
        }
    }
}

/// Instantiates a task list template with a binding, into the items of an ordered sequence
/// (nested ordered lists are concatenated, empty parts dropped). The top level is always ordered:
/// JSHOP2 ignores `:unordered` at the top of a method's task list (`tests/domains/unordered`); pass
/// `keep_top_unordered` for a problem's task list, where it works.
pub fn build(
    t: &TaskTree,
    b: &Bindings,
    f: &Functions,
    keep_top_unordered: bool,
) -> Result<Vec<Item>, PlanError> {
    // Room for an item per task or list of the template's top level (a nested ordered list
    // adds its items: then it grows).
    let mut out = Vec::with_capacity(match t {
        TaskTree::List { items, .. } => items.len(),
        TaskTree::Task(_) => 1,
    });
    match t {
        TaskTree::List {
            unordered: true,
            items,
        } if keep_top_unordered => push_unordered(items, b, f, &mut out)?,
        TaskTree::List { items, .. } => {
            for i in items.iter() {
                push(i, b, f, &mut out)?;
            }
        }
        TaskTree::Task(_) => push(t, b, f, &mut out)?,
    }
    Ok(out)
}

fn push(t: &TaskTree, b: &Bindings, f: &Functions, out: &mut Vec<Item>) -> Result<(), PlanError> {
    match t {
        TaskTree::Task(p) => out.push(Item::Task(Rc::new(Task {
            name: p.name,
            args: instantiate_all(&p.args, b, f)?.into_boxed_slice(),
            primitive: p.primitive,
            immediate: p.immediate,
        }))),
        TaskTree::List {
            unordered: false,
            items,
        } => {
            for i in items.iter() {
                push(i, b, f, out)?;
            }
        }
        TaskTree::List {
            unordered: true,
            items,
        } => push_unordered(items, b, f, out)?,
    }
    Ok(())
}

fn push_unordered(
    items: &[TaskTree],
    b: &Bindings,
    f: &Functions,
    out: &mut Vec<Item>,
) -> Result<(), PlanError> {
    let mut children = Vec::with_capacity(items.len());
    for i in items {
        let mut seq = Vec::new();
        push(i, b, f, &mut seq)?;
        children.push(Net::prepend(seq, Net::default()));
    }
    if !children.iter().all(Net::is_empty) {
        out.push(Item::Unordered(children.into()));
    }
    Ok(())
}

//! The pretty-printer: a syntax tree back to canonical JSHOP2 text, which reads back to an equal
//! tree (`parse(print(t)) == t`).
//!
//! Layout: one domain element or problem part per line group, each part of an operator, method
//! or axiom on its own line, and the items of a conjunction, delete/add list, task list or
//! initial state one per line when there are several. Expressions inside an item stay on one
//! line. Conjunctions are written `(A B)` (never `(and A B)`), empty lists `()`, numbers in the
//! shortest form that reads back as the same double.
//!
//! ```
//! use aerie::syntax::{Source, parse_domain, print};
//! let d = parse_domain(&Source::new("d", "(defdomain D ((:operator (!A) nil nil nil 0)))")).unwrap();
//! assert_eq!(print::domain(&d), "(defdomain d\n  (\n    (:operator (!a)\n      nil\n      nil\n      nil\n      0)\n  ))\n");
//! ```

use super::ast::*;
use std::fmt::Write;

pub fn file(f: &File) -> String {
    match f {
        File::Domain(d) => domain(d),
        File::Problem(p) => problem(p),
    }
}

pub fn domain(d: &Domain) -> String {
    let mut out = format!("(defdomain {}\n  (\n", d.name.name);
    for (i, e) in d.elements.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        element(&mut out, e);
    }
    out.push_str("  ))\n");
    out
}

pub fn problem(p: &Problem) -> String {
    let mut out = format!("(defproblem {} {}", p.name.name, p.domain.name);
    for pair in &p.pairs {
        out.push_str("\n  ");
        if pair.state.is_empty() {
            out.push_str("nil");
        } else {
            let atoms: Vec<String> = pair.state.iter().map(atom).collect();
            block(&mut out, 2, "", &atoms);
        }
        out.push_str("\n  ");
        task_list_block(&mut out, 2, &pair.tasks);
    }
    out.push_str(")\n");
    out
}

const PART: &str = "\n      ";

fn element(out: &mut String, e: &Element) {
    match e {
        Element::Operator(op) => {
            let _ = write!(out, "    (:operator {}", head(&op.head));
            out.push_str(PART);
            precondition_block(out, &op.precondition);
            out.push_str(PART);
            effects_block(out, &op.delete);
            out.push_str(PART);
            effects_block(out, &op.add);
            if let Some(cost) = &op.cost {
                out.push_str(PART);
                out.push_str(&term(cost));
            }
        }
        Element::Method(m) => {
            let _ = write!(out, "    (:method {}", head(&m.head));
            for b in &m.branches {
                if let Some(l) = &b.label {
                    out.push_str(PART);
                    out.push_str(&l.name);
                }
                out.push_str(PART);
                precondition_block(out, &b.precondition);
                out.push_str(PART);
                task_list_block(out, 6, &b.tasks);
            }
        }
        Element::Axiom(a) => {
            let _ = write!(out, "    (:- {}", atom(&a.head));
            for b in &a.branches {
                if let Some(l) = &b.label {
                    out.push_str(PART);
                    out.push_str(&l.name);
                }
                out.push_str(PART);
                precondition_block(out, &b.precondition);
            }
        }
    }
    out.push_str(")\n");
}

/// `(PREFIX ITEM1\n ITEM2 ...)`, the items after the first aligned one column in from `indent`.
fn block(out: &mut String, indent: usize, prefix: &str, items: &[String]) {
    out.push('(');
    out.push_str(prefix);
    for (i, item) in items.iter().enumerate() {
        if i > 0 {
            out.push('\n');
            out.push_str(&" ".repeat(indent + 1));
        } else if !prefix.is_empty() {
            out.push(' ');
        }
        out.push_str(item);
    }
    out.push(')');
}

fn precondition_block(out: &mut String, p: &Precondition) {
    match p {
        Precondition::Plain(Expr::And { items, .. }) if items.len() > 1 => {
            let items: Vec<String> = items.iter().map(expr).collect();
            block(out, 6, "", &items);
        }
        _ => out.push_str(&precondition(p)),
    }
}

fn effects_block(out: &mut String, e: &Effects) {
    match e {
        Effects::List { items, .. } if items.len() > 1 => {
            let items: Vec<String> = items.iter().map(effect).collect();
            block(out, 6, "", &items);
        }
        _ => out.push_str(&effects(e)),
    }
}

fn task_list_block(out: &mut String, indent: usize, t: &TaskList) {
    match t {
        TaskList::List {
            unordered, items, ..
        } if items.len() > 1 => {
            let items: Vec<String> = items.iter().map(task_item).collect();
            block(
                out,
                indent,
                if *unordered { ":unordered" } else { "" },
                &items,
            );
        }
        _ => out.push_str(&task_list(t)),
    }
}

fn head(h: &Head) -> String {
    call_like(&h.name.name, &h.args)
}

/// `(NAME ARG...)`
fn call_like(name: &str, args: &[Term]) -> String {
    let mut s = format!("({name}");
    for a in args {
        s.push(' ');
        s.push_str(&term(a));
    }
    s.push(')');
    s
}

/// `(ITEM...)` with items already printed.
fn list(items: impl IntoIterator<Item = String>) -> String {
    let items: Vec<String> = items.into_iter().collect();
    format!("({})", items.join(" "))
}

pub fn precondition(p: &Precondition) -> String {
    match p {
        Precondition::Plain(e) => expr(e),
        Precondition::First { expr: e, .. } => format!("(:first {})", expr(e)),
        Precondition::SortBy {
            var, cmp, expr: e, ..
        } => match cmp {
            Some(f) => format!("(:sort-by {} {} {})", var.name, fun(f), expr(e)),
            None => format!("(:sort-by {} {})", var.name, expr(e)),
        },
    }
}

pub fn expr(e: &Expr) -> String {
    match e {
        Expr::Nil(_) => "nil".into(),
        // `(A B)` reads back as a conjunction: every expression starts with `(`, `nil` or `?`.
        Expr::And { items, .. } => list(items.iter().map(expr)),
        Expr::Or { items, .. } => format!("(or {})", join(items.iter().map(expr))),
        Expr::Not { expr: e, .. } => format!("(not {})", expr(e)),
        Expr::Imply {
            premise,
            consequence,
            ..
        } => format!("(imply {} {})", expr(premise), expr(consequence)),
        Expr::Forall {
            vars,
            premise,
            consequence,
            ..
        } => format!(
            "(forall {} {} {})",
            var_list(vars),
            expr(premise),
            expr(consequence)
        ),
        Expr::Assign { var, value, .. } => format!("(assign {} {})", var.name, term(value)),
        Expr::Call(c) => call(c),
        Expr::Atom(a) => atom(a),
    }
}

fn join(items: impl Iterator<Item = String>) -> String {
    items.collect::<Vec<_>>().join(" ")
}

fn var_list(vars: &[Var]) -> String {
    list(vars.iter().map(|v| v.name.clone()))
}

pub fn atom(a: &Atom) -> String {
    match a {
        Atom::Pred(p) => call_like(&p.pred.name, &p.args),
        Atom::Var(v) => v.name.clone(),
    }
}

pub fn effects(e: &Effects) -> String {
    match e {
        Effects::Nil(_) => "nil".into(),
        Effects::List { items, .. } => list(items.iter().map(effect)),
        Effects::Var(v) => v.name.clone(),
    }
}

fn effect(e: &Effect) -> String {
    match e {
        Effect::Atom(a) => atom(a),
        Effect::Protection { atom: a, .. } => format!("(:protection {})", atom(a)),
        Effect::Forall {
            vars,
            condition,
            atoms,
            ..
        } => format!(
            "(forall {} {} {})",
            var_list(vars),
            expr(condition),
            list(atoms.iter().map(atom))
        ),
    }
}

pub fn task_list(t: &TaskList) -> String {
    match t {
        TaskList::Nil(_) => "nil".into(),
        TaskList::List {
            unordered, items, ..
        } => {
            let mut items: Vec<String> = items.iter().map(task_item).collect();
            if *unordered {
                items.insert(0, ":unordered".into());
            }
            list(items)
        }
    }
}

fn task_item(t: &TaskItem) -> String {
    match t {
        TaskItem::List(l) => task_list(l),
        TaskItem::Task(t) => task(t),
    }
}

pub fn task(t: &TaskAtom) -> String {
    let s = call_like(&t.name.name, &t.args);
    if t.immediate {
        format!("(:immediate {}", &s[1..])
    } else {
        s
    }
}

pub fn term(t: &Term) -> String {
    match t {
        Term::Var(v) => v.name.clone(),
        Term::Const(n) => n.name.clone(),
        Term::Num { value, .. } => number(*value),
        Term::Nil(_) => "nil".into(),
        Term::List { items, tail, .. } => {
            let mut s = list(items.iter().map(term));
            if let Some(tail) = tail {
                s.pop();
                let _ = write!(s, " . {})", term(tail));
            }
            s
        }
        Term::Call(c) => call(c),
    }
}

fn call(c: &Call) -> String {
    let mut s = format!("(call {}", fun(&c.fun));
    for a in &c.args {
        s.push(' ');
        s.push_str(&term(a));
    }
    // `-` and `+` are function names only when one whitespace character follows.
    if c.args.is_empty()
        && matches!(
            c.fun,
            FunName::Builtin {
                op: Builtin::Minus | Builtin::Plus,
                ..
            }
        )
    {
        s.push(' ');
    }
    s.push(')');
    s
}

fn fun(f: &FunName) -> String {
    match f {
        FunName::Builtin { op, .. } => op.symbol().into(),
        FunName::User { name, .. } => name.clone(),
    }
}

/// A number in a form the lexer reads back as the same double: integers without a fraction,
/// others in Rust's shortest round-trip form (`0.5`, `1e-7`); infinities as an overflowing
/// exponent. NaN cannot be read, so it cannot be printed faithfully: it prints as `0`.
pub fn number(v: f64) -> String {
    if v.is_nan() {
        "0".into()
    } else if v.is_infinite() {
        if v > 0.0 {
            "1e999".into()
        } else {
            "-1e999".into()
        }
    } else if v == v.trunc() && v.abs() < 1e15 {
        if v == 0.0 && v.is_sign_negative() {
            "-0".into()
        } else {
            format!("{v}")
        }
    } else {
        format!("{v:?}")
    }
}

/// `Display` writes a node as the printer does (one line, except for domains and problems).
macro_rules! display_with {
    ($($ty:ty => $f:expr),* $(,)?) => {$(
        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(&$f(self))
            }
        }
    )*};
}

display_with! {
    File => file,
    Domain => domain,
    Problem => problem,
    Precondition => precondition,
    Expr => expr,
    Atom => atom,
    Effects => effects,
    TaskList => task_list,
    TaskAtom => task,
    Term => term,
}

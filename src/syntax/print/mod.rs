//! The pretty-printer: a syntax tree back to canonical JSHOP2 text, which reads back to a tree of
//! the same structure (`parse(print(t))` equals `t` but for spans), and [`formatted`], the same
//! layout with the comments and blank lines of the file the tree was read from (`aerie fmt`).
//!
//! Layout: one domain element or problem part per line group, each part of an operator, method
//! or axiom on its own line, and the items of a conjunction, delete/add list, task list or
//! initial state one per line when there are several. Expressions inside an item stay on one
//! line (a comment inside one breaks the line after it). Conjunctions are written `(A B)`
//! (never `(and A B)`), empty lists `()`, numbers in the shortest form that reads back as the
//! same double.
//!
//! ```
//! use aerie::syntax::{Source, parse_domain, print};
//! let d = parse_domain(&Source::new("d", "(defdomain D ((:operator (!A) nil nil nil 0)))")).unwrap();
//! assert_eq!(print::domain(&d), "(defdomain d\n  (\n    (:operator (!a)\n      nil\n      nil\n      nil\n      0)\n  ))\n");
//! ```

mod writer;

use super::ast::*;
use writer::{Trivia, Writer};

/// A printer: the layout rules, over a [`Writer`].
struct Printer<'t> {
    w: Writer<'t>,
}

/// Prints with `f` and returns the text.
fn plain(f: impl FnOnce(&mut Printer<'_>)) -> String {
    let mut p = Printer {
        w: Writer::new(None),
    };
    f(&mut p);
    p.w.out
}

pub fn file(f: &File) -> String {
    plain(|p| p.file(f))
}

pub fn domain(d: &DomainAst) -> String {
    plain(|p| p.domain(d))
}

pub fn problem(p: &ProblemAst) -> String {
    plain(|pr| pr.problem(p))
}

/// `tree` (read from `text`) in canonical layout, with the comments and blank lines of `text`
/// in their places, and whatever follows the form (which JSHOP2 ignores) kept as it is. The
/// result reads back to a tree of the same structure, and formatting it again changes nothing.
pub fn formatted(tree: &File, text: &str) -> String {
    let end = match tree {
        File::Domain(d) => d.span.end,
        File::Problem(p) => p.span.end,
    };
    let mut p = Printer {
        w: Writer::new(Some(Trivia::of(text, end))),
    };
    p.file(tree);
    let mut out = p.w.finish(end);
    let rest = text.get(end..).unwrap_or("");
    let kept = rest.trim_matches(|c: char| c.is_whitespace());
    if !kept.is_empty() {
        let breaks = rest[..rest.len() - rest.trim_start().len()].replace("\r\n", "\n");
        if breaks.matches(['\n', '\r']).count() >= 2 {
            out.push('\n');
        }
        out.push_str(kept);
        out.push('\n');
    }
    out
}

impl Printer<'_> {
    fn file(&mut self, f: &File) {
        match f {
            File::Domain(d) => self.domain(d),
            File::Problem(p) => self.problem(p),
        }
    }

    fn domain(&mut self, d: &DomainAst) {
        let at = d.span.start;
        self.w.open(at);
        self.w.word(self.w.token_from(at + 1), "defdomain");
        self.name(&d.name);
        self.w.newline(2);
        self.w.open(self.w.token_from(d.name.span.end));
        for (i, e) in d.elements.iter().enumerate() {
            self.w.item(e.span().start, 4, i > 0);
            self.element(e);
        }
        let elements_end = self.w.token_until(d.span.end.saturating_sub(1));
        self.w.comment_lines(elements_end.saturating_sub(1), 4);
        self.w.newline(2);
        self.w.close(elements_end);
        self.w.close(d.span.end);
        self.w.raw("\n");
    }

    fn problem(&mut self, p: &ProblemAst) {
        let at = p.span.start;
        self.w.open(at);
        self.w.word(self.w.token_from(at + 1), "defproblem");
        self.name(&p.name);
        self.name(&p.domain);
        for pair in &p.pairs {
            let at = pair.span.start;
            self.w.item(at, 2, false);
            if pair.state.is_empty() {
                self.w.word(at, "nil");
            } else {
                let end = self.w.token_until(pair.tasks.span().start);
                self.block(2, at, end, None, &pair.state, |p, a| p.atom(a));
            }
            self.w.item(pair.tasks.span().start, 2, false);
            self.task_list_block(2, &pair.tasks);
        }
        self.w.close(p.span.end);
        self.w.raw("\n");
    }

    fn name(&mut self, n: &Name) {
        self.w.word(n.span.start, &n.name);
    }

    fn element(&mut self, e: &Element) {
        let at = e.span().start;
        self.w.open(at);
        let keyword = self.w.token_from(at + 1);
        match e {
            Element::Operator(op) => {
                self.w.word(keyword, ":operator");
                self.call_like(&op.head.name, &op.head.args, op.head.span);
                self.w.item(op.precondition.span().start, 6, false);
                self.precondition_block(&op.precondition);
                self.w.item(op.delete.span().start, 6, false);
                self.effects_block(&op.delete);
                self.w.item(op.add.span().start, 6, false);
                self.effects_block(&op.add);
                if let Some(cost) = &op.cost {
                    self.w.item(cost.span().start, 6, false);
                    self.term(cost);
                }
            }
            Element::Method(m) => {
                self.w.word(keyword, ":method");
                self.call_like(&m.head.name, &m.head.args, m.head.span);
                for b in &m.branches {
                    self.label(b.label.as_ref());
                    self.w.item(b.precondition.span().start, 6, false);
                    self.precondition_block(&b.precondition);
                    self.w.item(b.tasks.span().start, 6, false);
                    self.task_list_block(6, &b.tasks);
                }
            }
            Element::Axiom(a) => {
                self.w.word(keyword, ":-");
                self.atom(&a.head);
                for b in &a.branches {
                    self.label(b.label.as_ref());
                    self.w.item(b.precondition.span().start, 6, false);
                    self.precondition_block(&b.precondition);
                }
            }
        }
        self.w.close(e.span().end);
    }

    fn label(&mut self, label: Option<&Name>) {
        if let Some(l) = label {
            self.w.item(l.span.start, 6, false);
            self.name(l);
        }
    }

    /// `(PREFIX ITEM1\n ITEM2 ...)`, the list from `start` to `end`, the items after the first
    /// aligned one column in from `indent`.
    fn block<T>(
        &mut self,
        indent: usize,
        start: usize,
        end: usize,
        prefix: Option<&str>,
        items: &[T],
        mut item: impl FnMut(&mut Self, &T),
    ) where
        T: HasSpan,
    {
        self.w.open(start);
        if let Some(prefix) = prefix {
            self.w.word(self.w.token_from(start + 1), prefix);
        }
        for (i, x) in items.iter().enumerate() {
            if i > 0 {
                self.w.item(x.start(), indent + 1, false);
            } else {
                self.w.comment_lines(x.start(), indent + 1);
            }
            item(self, x);
        }
        self.w.close(end);
    }

    fn precondition_block(&mut self, p: &Precondition) {
        match p {
            Precondition::Plain(ExprAst::And { items, span }) if items.len() > 1 => {
                self.block(6, span.start, span.end, None, items, |p, e| p.expr(e));
            }
            _ => self.precondition(p),
        }
    }

    fn effects_block(&mut self, e: &Effects) {
        match e {
            Effects::List { items, span } if items.len() > 1 => {
                self.block(6, span.start, span.end, None, items, |p, e| p.effect(e));
            }
            _ => self.effects(e),
        }
    }

    fn task_list_block(&mut self, indent: usize, t: &TaskList) {
        match t {
            TaskList::List {
                unordered,
                items,
                span,
            } if items.len() > 1 => {
                let prefix = unordered.then_some(":unordered");
                self.block(indent, span.start, span.end, prefix, items, |p, t| {
                    p.task_item(t)
                });
            }
            _ => self.task_list(t),
        }
    }

    /// `(NAME ARG...)`
    fn call_like(&mut self, name: &Name, args: &[TermAst], span: Span) {
        self.w.open(span.start);
        self.name(name);
        args.iter().for_each(|a| self.term(a));
        self.w.close(span.end);
    }

    fn precondition(&mut self, p: &Precondition) {
        match p {
            Precondition::Plain(e) => self.expr(e),
            Precondition::First { expr, span } => {
                self.keyword_list(*span, ":first");
                self.expr(expr);
                self.w.close(span.end);
            }
            Precondition::SortBy {
                var,
                cmp,
                expr,
                span,
            } => {
                self.keyword_list(*span, ":sort-by");
                self.w.word(var.span.start, &var.name);
                if let Some(f) = cmp {
                    self.fun(f);
                }
                self.expr(expr);
                self.w.close(span.end);
            }
        }
    }

    /// `(KEYWORD` at `span`'s start.
    fn keyword_list(&mut self, span: Span, keyword: &str) {
        self.w.open(span.start);
        self.w.word(self.w.token_from(span.start + 1), keyword);
    }

    fn expr(&mut self, e: &ExprAst) {
        match e {
            ExprAst::Nil(span) => self.w.word(span.start, "nil"),
            // `(A B)` reads back as a conjunction: every expression starts with `(`, `nil` or `?`.
            ExprAst::And { items, span } => {
                self.w.open(span.start);
                items.iter().for_each(|e| self.expr(e));
                self.w.close(span.end);
            }
            ExprAst::Or { items, span } => {
                self.keyword_list(*span, "or");
                items.iter().for_each(|e| self.expr(e));
                self.w.close(span.end);
            }
            ExprAst::Not { expr, span } => {
                self.keyword_list(*span, "not");
                self.expr(expr);
                self.w.close(span.end);
            }
            ExprAst::Imply {
                premise,
                consequence,
                span,
            } => {
                self.keyword_list(*span, "imply");
                self.expr(premise);
                self.expr(consequence);
                self.w.close(span.end);
            }
            ExprAst::Forall {
                vars,
                premise,
                consequence,
                span,
            } => {
                self.keyword_list(*span, "forall");
                self.var_list(*span, premise.span().start, vars);
                self.expr(premise);
                self.expr(consequence);
                self.w.close(span.end);
            }
            ExprAst::Assign { var, value, span } => {
                self.keyword_list(*span, "assign");
                self.w.word(var.span.start, &var.name);
                self.term(value);
                self.w.close(span.end);
            }
            ExprAst::Call(c) => self.call(c),
            ExprAst::Atom(a) => self.atom(a),
        }
    }

    /// `(?x ...)` or `()` (or `nil`, printed `()`): the variables of the `forall` at `forall`,
    /// before the expression at `next`.
    fn var_list(&mut self, forall: Span, next: usize, vars: &[Var]) {
        let keyword = self.w.token_from(forall.start + 1);
        let start = self.w.token_from(keyword + 1);
        self.w.open(start);
        for v in vars {
            self.w.word(v.span.start, &v.name);
        }
        self.w.close(self.w.token_until(next).max(start + 1));
    }

    fn atom(&mut self, a: &Atom) {
        match a {
            Atom::Pred(p) => self.call_like(&p.pred, &p.args, p.span),
            Atom::Var(v) => self.w.word(v.span.start, &v.name),
        }
    }

    fn effects(&mut self, e: &Effects) {
        match e {
            Effects::Nil(span) => self.w.word(span.start, "nil"),
            Effects::List { items, span } => {
                self.w.open(span.start);
                items.iter().for_each(|e| self.effect(e));
                self.w.close(span.end);
            }
            Effects::Var(v) => self.w.word(v.span.start, &v.name),
        }
    }

    fn effect(&mut self, e: &Effect) {
        match e {
            Effect::Atom(a) => self.atom(a),
            Effect::Protection { atom, span } => {
                self.keyword_list(*span, ":protection");
                self.atom(atom);
                self.w.close(span.end);
            }
            Effect::Forall {
                vars,
                condition,
                atoms,
                span,
            } => {
                self.keyword_list(*span, "forall");
                self.var_list(*span, condition.span().start, vars);
                self.expr(condition);
                let start = self.w.token_from(condition.span().end);
                self.w.open(start);
                atoms.iter().for_each(|a| self.atom(a));
                let end = self.w.token_until(span.end.saturating_sub(1));
                self.w.close(end.max(start + 1));
                self.w.close(span.end);
            }
        }
    }

    fn task_list(&mut self, t: &TaskList) {
        match t {
            TaskList::Nil(span) => self.w.word(span.start, "nil"),
            TaskList::List {
                unordered,
                items,
                span,
            } => {
                self.w.open(span.start);
                if *unordered {
                    self.w.word(self.w.token_from(span.start + 1), ":unordered");
                }
                items.iter().for_each(|t| self.task_item(t));
                self.w.close(span.end);
            }
        }
    }

    fn task_item(&mut self, t: &TaskItem) {
        match t {
            TaskItem::List(l) => self.task_list(l),
            TaskItem::Task(t) => self.task(t),
        }
    }

    fn task(&mut self, t: &TaskAtom) {
        if t.immediate {
            self.keyword_list(t.span, ":immediate");
            self.name(&t.name);
            t.args.iter().for_each(|a| self.term(a));
            self.w.close(t.span.end);
        } else {
            self.call_like(&t.name, &t.args, t.span);
        }
    }

    fn term(&mut self, t: &TermAst) {
        match t {
            TermAst::Var(v) => self.w.word(v.span.start, &v.name),
            TermAst::Const(n) => self.name(n),
            TermAst::Num { value, span } => self.w.word(span.start, &number(*value)),
            TermAst::Nil(span) => self.w.word(span.start, "nil"),
            TermAst::List { items, tail, span } => {
                self.w.open(span.start);
                items.iter().for_each(|t| self.term(t));
                if let Some(tail) = tail {
                    let dot = self.w.token_until(tail.span().start).saturating_sub(1);
                    self.w.word(dot, ".");
                    self.term(tail);
                }
                self.w.close(span.end);
            }
            TermAst::Call(c) => self.call(c),
        }
    }

    fn call(&mut self, c: &Call) {
        self.keyword_list(c.span, "call");
        self.fun(&c.fun);
        c.args.iter().for_each(|a| self.term(a));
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
            self.w.raw(" ");
        }
        self.w.close(c.span.end);
    }

    fn fun(&mut self, f: &FunName) {
        match f {
            FunName::Builtin { op, span } => self.w.word(span.start, op.symbol()),
            FunName::User { name, span } => self.w.word(span.start, name),
        }
    }
}

/// The start of a node, for the items of a block.
trait HasSpan {
    fn start(&self) -> usize;
}

impl HasSpan for ExprAst {
    fn start(&self) -> usize {
        self.span().start
    }
}
impl HasSpan for Effect {
    fn start(&self) -> usize {
        self.span().start
    }
}
impl HasSpan for Atom {
    fn start(&self) -> usize {
        self.span().start
    }
}
impl HasSpan for TaskItem {
    fn start(&self) -> usize {
        self.span().start
    }
}

pub fn precondition(p: &Precondition) -> String {
    plain(|pr| pr.precondition(p))
}

pub fn expr(e: &ExprAst) -> String {
    plain(|p| p.expr(e))
}

pub fn atom(a: &Atom) -> String {
    plain(|p| p.atom(a))
}

pub fn effects(e: &Effects) -> String {
    plain(|p| p.effects(e))
}

pub fn task_list(t: &TaskList) -> String {
    plain(|p| p.task_list(t))
}

pub fn task(t: &TaskAtom) -> String {
    plain(|p| p.task(t))
}

pub fn term(t: &TermAst) -> String {
    plain(|p| p.term(t))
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
    DomainAst => domain,
    ProblemAst => problem,
    Precondition => precondition,
    ExprAst => expr,
    Atom => atom,
    Effects => effects,
    TaskList => task_list,
    TaskAtom => task,
    TermAst => term,
}

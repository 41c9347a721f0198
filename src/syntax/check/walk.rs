//! Visiting the names in a syntax tree: tasks, predicates, constants and variables.

use crate::syntax::ast::*;

/// Every task atom in a task list, depth first.
pub fn tasks<'a>(list: &'a TaskList, out: &mut Vec<&'a TaskAtom>) {
    if let TaskList::List { items, .. } = list {
        for item in items {
            match item {
                TaskItem::List(l) => tasks(l, out),
                TaskItem::Task(t) => out.push(t),
            }
        }
    }
}

/// What a part of a tree mentions: predicate names, constants, variables and call terms, in
/// order of appearance.
#[derive(Default)]
pub struct Mentions<'a> {
    pub preds: Vec<&'a Name>,
    pub consts: Vec<&'a Name>,
    pub vars: Vec<&'a Var>,
    pub calls: Vec<&'a Call>,
}

impl<'a> Mentions<'a> {
    pub fn term(&mut self, t: &'a TermAst) {
        match t {
            TermAst::Var(v) => self.vars.push(v),
            TermAst::Const(n) => self.consts.push(n),
            TermAst::Num { .. } | TermAst::Nil(_) => {}
            TermAst::List { items, tail, .. } => {
                items.iter().for_each(|t| self.term(t));
                if let Some(t) = tail {
                    self.term(t);
                }
            }
            TermAst::Call(c) => self.call(c),
        }
    }

    pub fn terms(&mut self, ts: &'a [TermAst]) {
        ts.iter().for_each(|t| self.term(t));
    }

    fn call(&mut self, c: &'a Call) {
        self.calls.push(c);
        self.terms(&c.args);
    }

    pub fn atom(&mut self, a: &'a Atom) {
        match a {
            Atom::Pred(p) => {
                self.preds.push(&p.pred);
                self.terms(&p.args);
            }
            Atom::Var(v) => self.vars.push(v),
        }
    }

    pub fn expr(&mut self, e: &'a ExprAst) {
        match e {
            ExprAst::Nil(_) => {}
            ExprAst::And { items, .. } | ExprAst::Or { items, .. } => {
                items.iter().for_each(|e| self.expr(e));
            }
            ExprAst::Not { expr, .. } => self.expr(expr),
            ExprAst::Imply {
                premise,
                consequence,
                ..
            }
            | ExprAst::Forall {
                premise,
                consequence,
                ..
            } => {
                self.expr(premise);
                self.expr(consequence);
            }
            ExprAst::Assign { var, value, .. } => {
                self.vars.push(var);
                self.term(value);
            }
            ExprAst::Call(c) => self.call(c),
            ExprAst::Atom(a) => self.atom(a),
        }
    }

    pub fn precondition(&mut self, p: &'a Precondition) {
        match p {
            Precondition::Plain(e) | Precondition::First { expr: e, .. } => self.expr(e),
            Precondition::SortBy { var, expr, .. } => {
                self.vars.push(var);
                self.expr(expr);
            }
        }
    }

    pub fn effects(&mut self, e: &'a Effects) {
        match e {
            Effects::Nil(_) => {}
            Effects::Var(v) => self.vars.push(v),
            Effects::List { items, .. } => {
                for item in items {
                    match item {
                        Effect::Atom(a) | Effect::Protection { atom: a, .. } => self.atom(a),
                        Effect::Forall {
                            condition, atoms, ..
                        } => {
                            self.expr(condition);
                            atoms.iter().for_each(|a| self.atom(a));
                        }
                    }
                }
            }
        }
    }

    pub fn task_list(&mut self, l: &'a TaskList) {
        let mut ts = Vec::new();
        tasks(l, &mut ts);
        for t in ts {
            self.terms(&t.args);
        }
    }

    /// Every name of a domain element, in every role.
    pub fn element(&mut self, e: &'a Element) {
        match e {
            Element::Operator(op) => {
                self.terms(&op.head.args);
                self.precondition(&op.precondition);
                self.effects(&op.delete);
                self.effects(&op.add);
                if let Some(c) = &op.cost {
                    self.term(c);
                }
            }
            Element::Method(m) => {
                self.terms(&m.head.args);
                for b in &m.branches {
                    self.precondition(&b.precondition);
                    self.task_list(&b.tasks);
                }
            }
            Element::Axiom(a) => {
                self.atom(&a.head);
                for b in &a.branches {
                    self.precondition(&b.precondition);
                }
            }
        }
    }
}

//! Preconditions, logical expressions, atoms, terms, effects and task lists.

use super::{PResult, Parser};
use crate::syntax::ast::*;
use crate::syntax::diagnostic::Diagnostic;
use crate::syntax::lexer::{ColonWord, Reserved, Tok};

const LE: &str = "a logical expression (`nil`, `(...)` or a variable)";

impl Parser<'_> {
    /// `lp`: an expression, `(:first E)` or `(:sort-by ?v [CMP] E)`. `what` and `form` describe
    /// the missing part when the enclosing list closes first.
    pub(super) fn precondition(&mut self, what: &str, form: &str) -> PResult<Precondition> {
        if self.at(Tok::RParen) {
            return self.missing(what, form);
        }
        if !self.at(Tok::LParen) {
            return self.expr().map(Precondition::Plain);
        }
        match self.peek2().tok {
            Tok::Colon(ColonWord::First) => {
                self.open()?;
                self.bump();
                let expr = self.expr()?;
                let span = self.close_with_help(
                    "`(:first`",
                    "`:first` takes one expression; write (:first (A B)) for a conjunction",
                )?;
                Ok(Precondition::First { expr, span })
            }
            Tok::Colon(ColonWord::SortBy) => {
                self.open()?;
                self.bump();
                let var = self.var("the variable to sort by")?;
                let cmp = match self.peek().tok {
                    Tok::Id | Tok::Op(_) | Tok::Reserved(Reserved::Member) => Some(self.fun()?),
                    _ => None,
                };
                let expr = self.expr()?;
                let span = self.close("`(:sort-by`")?;
                Ok(Precondition::SortBy {
                    var,
                    cmp,
                    expr,
                    span,
                })
            }
            _ => self.expr().map(Precondition::Plain),
        }
    }

    /// `close`, with help text when something else than `)` follows.
    fn close_with_help(&mut self, what: &str, help: &str) -> PResult<Span> {
        let n = self.diags.len();
        let r = self.close(what);
        if let Some(d) = self.diags.get_mut(n) {
            d.help = Some(help.to_string());
        }
        r
    }

    /// `le`
    pub(super) fn expr(&mut self) -> PResult<ExprAst> {
        let t = self.peek();
        match t.tok {
            Tok::Reserved(Reserved::Nil) => {
                self.bump();
                Ok(ExprAst::Nil(t.span))
            }
            Tok::Var => self.var("").map(|v| ExprAst::Atom(Atom::Var(v))),
            Tok::LParen => self.list_expr(),
            _ => self.unexpected(LE),
        }
    }

    fn exprs_until_close(&mut self) -> PResult<Vec<ExprAst>> {
        let mut items = Vec::new();
        while self.more() {
            items.push(self.expr()?);
        }
        Ok(items)
    }

    fn list_expr(&mut self) -> PResult<ExprAst> {
        let second = self.peek2();
        match second.tok {
            Tok::Id => return self.pred_atom().map(|a| ExprAst::Atom(Atom::Pred(a))),
            Tok::Reserved(Reserved::Call) => return self.call().map(ExprAst::Call),
            _ => {}
        }
        self.open()?;
        match second.tok {
            Tok::Reserved(Reserved::And) | Tok::LParen | Tok::RParen => {
                if second.tok != Tok::LParen && second.tok != Tok::RParen {
                    self.bump();
                }
                let items = self.exprs_until_close()?;
                let span = self.close("the conjunction")?;
                Ok(ExprAst::And { items, span })
            }
            Tok::Reserved(Reserved::Nil) | Tok::Var => {
                let items = self.exprs_until_close()?;
                let span = self.close("the conjunction")?;
                Ok(ExprAst::And { items, span })
            }
            Tok::Reserved(Reserved::Or) => {
                self.bump();
                if self.at(Tok::RParen) {
                    return self.missing("a disjunct", "`(or)` has no disjuncts; `or` needs one");
                }
                let items = self.exprs_until_close()?;
                let span = self.close("the disjunction")?;
                Ok(ExprAst::Or { items, span })
            }
            Tok::Reserved(Reserved::Not) => {
                self.bump();
                let expr = Box::new(self.expr()?);
                let span = self.close_with_help(
                    "`(not`",
                    "`not` takes one expression; write (not (A B)) to negate a conjunction",
                )?;
                Ok(ExprAst::Not { expr, span })
            }
            Tok::Reserved(Reserved::Imply) => {
                self.bump();
                let premise = Box::new(self.expr()?);
                let consequence = Box::new(self.expr()?);
                let span = self.close("`(imply`")?;
                Ok(ExprAst::Imply {
                    premise,
                    consequence,
                    span,
                })
            }
            Tok::Reserved(Reserved::Forall) => {
                self.bump();
                let vars = self.forall_vars()?;
                let premise = Box::new(self.expr()?);
                let consequence = Box::new(self.expr()?);
                let span = self.close("`(forall`")?;
                Ok(ExprAst::Forall {
                    vars,
                    premise,
                    consequence,
                    span,
                })
            }
            Tok::Reserved(Reserved::Assign) => {
                self.bump();
                let var = self.var("the variable to assign")?;
                let value = self.term("the value to assign")?;
                let span = self.close("`(assign`")?;
                Ok(ExprAst::Assign { var, value, span })
            }
            Tok::Colon(ColonWord::First | ColonWord::SortBy) => self.unexpected_with_help(
                "a logical expression",
                "`:first` and `:sort-by` are allowed only as a whole precondition",
            ),
            _ => self.unexpected(
                "a predicate name or `and`, `or`, `not`, `imply`, `forall`, \
                                  `assign`, `call`",
            ),
        }
    }

    /// `( VARID* )` or `nil`: the declared variables of a `forall`.
    fn forall_vars(&mut self) -> PResult<Vec<Var>> {
        self.nil_or_list(
            "the variable list `(?x ...)` or `nil`",
            "the variable list",
            |p| p.var("a variable or `)`"),
        )
    }

    /// `nil` or `(ITEM...)`, each item read by `item`; `expected` describes the whole for an
    /// error, `closing` the list for a missing `)`.
    pub(super) fn nil_or_list<T>(
        &mut self,
        expected: &str,
        closing: &str,
        mut item: impl FnMut(&mut Self) -> PResult<T>,
    ) -> PResult<Vec<T>> {
        let mut items = Vec::new();
        self.nil_or_each(expected, closing, |p| {
            items.push(item(p)?);
            Ok(())
        })?;
        Ok(items)
    }

    /// [`Parser::nil_or_list`] keeping nothing: `item` reads each item and does what it wants
    /// with it.
    pub(super) fn nil_or_each(
        &mut self,
        expected: &str,
        closing: &str,
        mut item: impl FnMut(&mut Self) -> PResult<()>,
    ) -> PResult<()> {
        match self.peek().tok {
            Tok::Reserved(Reserved::Nil) => {
                self.bump();
                Ok(())
            }
            Tok::LParen => {
                self.open()?;
                while self.more() {
                    item(self)?;
                }
                self.close(closing)?;
                Ok(())
            }
            _ => self.unexpected(expected),
        }
    }

    /// `la`: `(PRED ARGS...)` or a variable.
    pub(super) fn atom(&mut self, what: &str) -> PResult<Atom> {
        match self.peek().tok {
            Tok::Var => self.var(what).map(Atom::Var),
            Tok::LParen => self.pred_atom().map(Atom::Pred),
            _ => self.unexpected(what),
        }
    }

    fn pred_atom(&mut self) -> PResult<PredAtom> {
        self.open()?;
        let pred = self.id("a predicate name")?;
        let args = self.terms()?;
        let span = self.close("the atom")?;
        Ok(PredAtom { pred, args, span })
    }

    /// `terml`: terms up to the closing `)` (not consumed).
    pub(super) fn terms(&mut self) -> PResult<Vec<TermAst>> {
        let mut args = Vec::new();
        while self.more() {
            args.push(self.term("a term or `)`")?);
        }
        Ok(args)
    }

    pub(super) fn term(&mut self, what: &str) -> PResult<TermAst> {
        let t = self.peek();
        match t.tok {
            Tok::Var => self.var(what).map(TermAst::Var),
            Tok::Id => {
                self.bump();
                Ok(TermAst::Const(self.name_of(t)))
            }
            Tok::Num(value) => {
                self.bump();
                Ok(TermAst::Num {
                    value,
                    span: t.span,
                })
            }
            Tok::Reserved(Reserved::Nil) => {
                self.bump();
                Ok(TermAst::Nil(t.span))
            }
            Tok::LParen if self.peek2().tok == Tok::Reserved(Reserved::Call) => {
                self.call().map(TermAst::Call)
            }
            Tok::LParen => self.list_term(),
            _ => self.unexpected(what),
        }
    }

    /// `( T... [. TAIL] )`; `()` is `nil`.
    fn list_term(&mut self) -> PResult<TermAst> {
        self.open()?;
        let mut items = Vec::new();
        while !matches!(self.peek().tok, Tok::RParen | Tok::Dot | Tok::Eof) {
            items.push(self.term("a term, `.` or `)`")?);
        }
        let mut tail = None;
        if self.at(Tok::Dot) {
            if items.is_empty() {
                return self.unexpected_with_help(
                    "a term before the `.`",
                    "a dotted list is (HEAD... . TAIL) with at least one head",
                );
            }
            self.bump();
            tail = Some(Box::new(self.term("the tail of the dotted list")?));
        }
        let span = self.close("the list")?;
        if items.is_empty() {
            return Ok(TermAst::Nil(span));
        }
        Ok(TermAst::List { items, tail, span })
    }

    /// `(call F ARGS...)`
    fn call(&mut self) -> PResult<Call> {
        self.open()?;
        self.bump(); // call
        let fun = self.fun()?;
        let args = self.terms()?;
        let span = self.close("the call")?;
        Ok(Call { fun, args, span })
    }

    /// `fid`: a built-in operator, `member`, or a user function (its case kept).
    fn fun(&mut self) -> PResult<FunName> {
        let t = self.peek();
        let f = match t.tok {
            Tok::Op(op) => FunName::Builtin { op, span: t.span },
            Tok::Reserved(Reserved::Member) => FunName::Builtin {
                op: Builtin::Member,
                span: t.span,
            },
            Tok::Id => FunName::User {
                name: self.text(t.span).to_string(),
                span: t.span,
            },
            _ => {
                return self.unexpected_with_help(
                    "a function name",
                    "functions are + - * / ^ < <= > >= = != member or a user function name",
                );
            }
        };
        self.bump();
        Ok(f)
    }

    /// `da`: a delete or add list.
    pub(super) fn effects(&mut self, what: &str, form: &str) -> PResult<Effects> {
        let t = self.peek();
        match t.tok {
            Tok::RParen => self.missing(what, form),
            Tok::Reserved(Reserved::Nil) => {
                self.bump();
                Ok(Effects::Nil(t.span))
            }
            Tok::Var => self.var(what).map(Effects::Var),
            Tok::LParen => {
                self.open()?;
                let mut items = Vec::new();
                while self.more() {
                    items.push(self.effect()?);
                }
                let span = self.close(what)?;
                Ok(Effects::List { items, span })
            }
            _ => self.unexpected(&format!("{what} (`(...)`, `nil` or a variable)")),
        }
    }

    /// `dae`: an atom, `(:protection ATOM)` or `(forall VARS COND ATOMS)`.
    fn effect(&mut self) -> PResult<Effect> {
        if !self.at(Tok::LParen) {
            return self
                .atom("an atom, `(:protection ...)` or `(forall ...)`")
                .map(Effect::Atom);
        }
        match self.peek2().tok {
            Tok::Colon(ColonWord::Protection) => {
                self.open()?;
                self.bump();
                let atom = self.atom("the protected atom")?;
                let span = self.close("`(:protection`")?;
                Ok(Effect::Protection { atom, span })
            }
            Tok::Reserved(Reserved::Forall) => {
                self.open()?;
                self.bump();
                let vars = self.forall_vars()?;
                let condition = self.expr()?;
                let atoms = self.forall_atoms()?;
                let span = self.close("`(forall`")?;
                Ok(Effect::Forall {
                    vars,
                    condition,
                    atoms,
                    span,
                })
            }
            _ => self.atom("an atom").map(Effect::Atom),
        }
    }

    /// The atoms of a `forall` effect: `nil` or `(ATOM...)`, plain atoms only.
    fn forall_atoms(&mut self) -> PResult<Vec<Atom>> {
        self.nil_or_list("the atoms `(ATOM...)` or `nil`", "the effect list", |p| {
            if p.at(Tok::LParen) && p.peek2().tok == Tok::Colon(ColonWord::Protection) {
                return p.unexpected_with_help(
                    "an atom",
                    "JSHOP2 allows only plain atoms in a forall effect, no :protection",
                );
            }
            p.atom("an atom or `)`")
        })
    }

    /// `tasklist`: `nil` or `([:unordered] ITEM...)`.
    pub(super) fn task_list(&mut self, what: &str, form: &str) -> PResult<TaskList> {
        let t = self.peek();
        match t.tok {
            Tok::RParen => self.missing(what, form),
            Tok::Reserved(Reserved::Nil) => {
                self.bump();
                Ok(TaskList::Nil(t.span))
            }
            Tok::LParen => {
                self.open()?;
                let unordered = self.at(Tok::Colon(ColonWord::Unordered));
                if unordered {
                    self.bump();
                }
                let mut items = Vec::new();
                while self.more() {
                    items.push(self.task_item()?);
                }
                let span = self.close("the task list")?;
                Ok(TaskList::List {
                    unordered,
                    items,
                    span,
                })
            }
            _ => self.unexpected(&format!("{what} (`(...)` or `nil`)")),
        }
    }

    fn task_item(&mut self) -> PResult<TaskItem> {
        let t = self.peek();
        match t.tok {
            Tok::Reserved(Reserved::Nil) => {
                self.bump();
                return Ok(TaskItem::List(TaskList::Nil(t.span)));
            }
            Tok::Id | Tok::OpId => {
                let name = self.text(t.span);
                let d = Diagnostic::error(
                    "aerie::syntax::bare_task_atom",
                    format!("expected a task `(NAME ARGS...)` in this task list, found `{name}`"),
                )
                .with_label(t.span, "a task name directly inside a task list")
                .with_help(format!(
                    "a task list holds tasks, each in its own parentheses: write `(({name} ...))` \
                     for a list of one task, not `({name} ...)`"
                ));
                return Err(self.error(d));
            }
            Tok::LParen => {}
            _ => return self.unexpected("a task `(NAME ARGS...)`, a nested task list or `)`"),
        }
        match self.peek2().tok {
            Tok::LParen
            | Tok::RParen
            | Tok::Reserved(Reserved::Nil)
            | Tok::Colon(ColonWord::Unordered) => {
                self.task_list("a task list", "").map(TaskItem::List)
            }
            _ => self.task_atom().map(TaskItem::Task),
        }
    }

    /// `([:immediate] NAME ARGS...)`
    fn task_atom(&mut self) -> PResult<TaskAtom> {
        self.open()?;
        let immediate = self.at(Tok::Colon(ColonWord::Immediate));
        if immediate {
            self.bump();
        }
        let t = self.peek();
        let name = match t.tok {
            Tok::Id | Tok::OpId => {
                self.bump();
                self.name_of(t)
            }
            _ => return self.unexpected("a task name"),
        };
        let args = self.terms()?;
        let span = self.close("the task")?;
        Ok(TaskAtom {
            immediate,
            name,
            args,
            span,
        })
    }
}

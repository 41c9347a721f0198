//! Domains, their elements (operators, methods, axioms) and problems.

use super::{PResult, Parser};
use crate::syntax::ast::*;
use crate::syntax::lexer::{ColonWord, Reserved, Tok};

const OPERATOR_FORM: &str = "an operator is (:operator (!NAME ARGS...) PRECONDITION DELETE-LIST \
                             ADD-LIST [COST]); the precondition is mandatory, write `()` for none";
const METHOD_FORM: &str = "a method is (:method (NAME ARGS...) [LABEL] PRECONDITION TASK-LIST ...)";
const AXIOM_FORM: &str = "an axiom is (:- (PRED ARGS...) [LABEL] PRECONDITION ...)";
const PROBLEM_FORM: &str = "a problem is (defproblem NAME DOMAIN STATE TASK-LIST), where STATE is \
                            `((pred args...) ...)` or `nil`";

impl Parser<'_> {
    /// After `(defdomain`: `NAME (ELEMENT+))`.
    pub(super) fn domain(&mut self) -> PResult<DomainAst> {
        let start = self.bump().span; // defdomain
        let name = self.id("the domain name")?;
        if !self.at(Tok::LParen) {
            return self.unexpected_with_help(
                "`(` starting the list of operators, methods and axioms",
                "a domain is (defdomain NAME ((:operator ...) (:method ...) ...))",
            );
        }
        self.open()?;
        self.element_depth = Some(self.opens.len());
        let mut elements = Vec::new();
        let mut failed = false;
        while self.more() {
            match self.recovering(Self::element)? {
                Some(e) => elements.push(e),
                None => failed = true,
            }
        }
        if elements.is_empty() && !failed {
            return self.missing(
                "an operator, method or axiom",
                "a domain needs at least one element",
            );
        }
        self.element_depth = None;
        self.close("the element list")?;
        let span = self.close("the defdomain")?;
        Ok(DomainAst {
            name,
            elements,
            span: span.to(start),
        })
    }

    fn element(&mut self) -> PResult<Element> {
        if !self.at(Tok::LParen) {
            return self.unexpected_with_help(
                "`(:operator`, `(:method` or `(:-`",
                "each element of a domain is an operator, a method or an axiom in parentheses",
            );
        }
        self.forget_suspect();
        let start = self.open()?;
        let kind = match self.peek().tok {
            Tok::Colon(ColonWord::Operator) => "operator",
            Tok::Colon(ColonWord::Method) => "method",
            _ => "axiom",
        };
        self.start_element(start, kind);
        match self.peek().tok {
            Tok::Colon(ColonWord::Operator) => self.operator().map(Element::Operator),
            Tok::Colon(ColonWord::Method) => self.method().map(Element::Method),
            Tok::Colon(ColonWord::Axiom) => self.axiom().map(Element::Axiom),
            _ => self.unexpected("`:operator`, `:method` or `:-`"),
        }
    }

    pub(super) fn unexpected_with_help<T>(&mut self, expected: &str, help: &str) -> PResult<T> {
        Err(self.unexpected_with(expected, Some(help)))
    }

    /// `(NAME ARGS...)`: an operator head (`!name`) or a method head (`name`).
    fn head(&mut self, operator: bool) -> PResult<Head> {
        if !self.at(Tok::LParen) {
            let what = if operator { "operator" } else { "method" };
            return self.unexpected(&format!("`(` starting the {what} head"));
        }
        self.open()?;
        let t = self.peek();
        let name = match (t.tok, operator) {
            (Tok::OpId, true) | (Tok::Id, false) => {
                self.bump();
                self.name_of(t)
            }
            (Tok::Id, true) => {
                return self.unexpected_with_help(
                    "an operator name starting with `!`",
                    "operators are primitive tasks: their names start with `!` (`!pickup`)",
                );
            }
            (Tok::OpId, false) => {
                return self.unexpected_with_help(
                    "a method name",
                    "names starting with `!` are primitive tasks, done by operators",
                );
            }
            (Tok::Colon(ColonWord::Immediate), false) => {
                return self.unexpected_with_help(
                    "a method name",
                    "`:immediate` belongs to tasks in task lists, not to method heads",
                );
            }
            (_, true) => return self.unexpected("an operator name starting with `!`"),
            (_, false) => return self.unexpected("a method name"),
        };
        let args = self.terms()?;
        let span = self.close("the head")?;
        Ok(Head { name, args, span })
    }

    fn operator(&mut self) -> PResult<Operator> {
        self.bump(); // :operator
        let head = self.head(true)?;
        let precondition = self.precondition("the operator's precondition", OPERATOR_FORM)?;
        let delete = self.effects("the delete list", OPERATOR_FORM)?;
        let add = self.effects("the add list", OPERATOR_FORM)?;
        // `(:method` and the like here mean the operator lacks its `)`: let `close` say so.
        let next_element = self.at(Tok::LParen) && matches!(self.peek2().tok, Tok::Colon(_));
        let cost = if self.at(Tok::RParen) || next_element {
            None
        } else {
            Some(self.term("the cost or `)`")?)
        };
        let span = self.close("the operator")?;
        Ok(Operator {
            head,
            precondition,
            delete,
            add,
            cost,
            span,
        })
    }

    /// An optional branch label: an `ID` where a precondition would start.
    fn label(&mut self) -> Option<Name> {
        let t = self.peek();
        (t.tok == Tok::Id).then(|| {
            self.bump();
            self.name_of(t)
        })
    }

    /// One or more branches, each an optional label and what `branch` reads (given the label
    /// and where the branch starts), up to the closing `)`.
    fn branches<B>(
        &mut self,
        mut branch: impl FnMut(&mut Self, Option<Name>, Span) -> PResult<B>,
    ) -> PResult<Vec<B>> {
        let mut branches = Vec::new();
        loop {
            let start = self.peek().span;
            let label = self.label();
            if label.is_none() && self.at(Tok::RParen) && !branches.is_empty() {
                return Ok(branches);
            }
            branches.push(branch(self, label, start)?);
        }
    }

    fn method(&mut self) -> PResult<Method> {
        self.bump(); // :method
        let head = self.head(false)?;
        let branches = self.branches(|p, label, start| {
            let precondition = p.precondition("a precondition", METHOD_FORM)?;
            let tasks = p.task_list("the task list of this branch", METHOD_FORM)?;
            Ok(MethodBranch {
                label,
                precondition,
                span: start.to(tasks.span()),
                tasks,
            })
        })?;
        let span = self.close("the method")?;
        Ok(Method {
            head,
            branches,
            span,
        })
    }

    fn axiom(&mut self) -> PResult<Axiom> {
        self.bump(); // :-
        let head = self.atom("the axiom head `(PRED ARGS...)`")?;
        let branches = self.branches(|p, label, start| {
            let precondition = p.precondition("a precondition", AXIOM_FORM)?;
            Ok(AxiomBranch {
                label,
                span: start.to(precondition.span()),
                precondition,
            })
        })?;
        let span = self.close("the axiom")?;
        Ok(Axiom {
            head,
            branches,
            span,
        })
    }

    /// After `(defproblem`: `NAME DOMAIN (STATE TASKLIST)+)`.
    pub(super) fn problem(&mut self) -> PResult<ProblemAst> {
        self.bump(); // defproblem
        let name = self.id("the problem name")?;
        let domain = self.id("the domain name")?;
        let mut pairs = Vec::new();
        let mut failed = false;
        loop {
            if self.at(Tok::RParen) && (failed || !pairs.is_empty()) {
                break;
            }
            self.forget_suspect();
            let start = self.peek().span;
            let state = self.recovering(Self::state)?;
            if state.is_none() && self.at(Tok::RParen) {
                failed = true;
                continue;
            }
            let tasks =
                self.recovering(|p| p.task_list("the problem's task list", PROBLEM_FORM))?;
            match (state, tasks) {
                (Some(state), Some(tasks)) => {
                    let span = start.to(tasks.span());
                    pairs.push(ProblemPair { state, tasks, span });
                }
                _ => failed = true,
            }
        }
        let span = self.close("the defproblem")?;
        Ok(ProblemAst {
            name,
            domain,
            pairs,
            span,
        })
    }

    /// `nil` or `(ATOM...)`; a broken atom is reported and left out (the file then has no
    /// tree), and the next one read.
    fn state(&mut self) -> PResult<Vec<Atom>> {
        const EXPECTED: &str = "the initial state `(ATOM...)` or `nil`";
        match self.peek().tok {
            Tok::RParen => return self.missing("the initial state", PROBLEM_FORM),
            Tok::LParen | Tok::Reserved(Reserved::Nil) => {}
            _ => return self.unexpected_with_help(EXPECTED, PROBLEM_FORM),
        }
        let part = self.states;
        self.states += 1;
        let mut atoms = Vec::new();
        self.nil_or_each(EXPECTED, "the initial state", |p| {
            let atom = p.recovering(|p| p.atom("an atom `(PRED ARGS...)`"))?;
            match (atom, p.facts.as_deref_mut()) {
                (Some(a), Some(fact)) => fact(part, a),
                (Some(a), None) => atoms.push(a),
                (None, _) => {}
            }
            Ok(())
        })?;
        Ok(atoms)
    }
}

//! Domains, their elements (operators, methods, axioms) and problems.

use super::{PResult, Parser};
use crate::syntax::ast::*;
use crate::syntax::lexer::{ColonWord, Tok};

const OPERATOR_FORM: &str = "an operator is (:operator (!NAME ARGS...) PRECONDITION DELETE-LIST \
                             ADD-LIST [COST]); the precondition is mandatory, write `()` for none";
const METHOD_FORM: &str = "a method is (:method (NAME ARGS...) [LABEL] PRECONDITION TASK-LIST ...)";
const AXIOM_FORM: &str = "an axiom is (:- (PRED ARGS...) [LABEL] PRECONDITION ...)";
const PROBLEM_FORM: &str = "a problem is (defproblem NAME DOMAIN STATE TASK-LIST), where STATE is \
                            `((pred args...) ...)` or `nil`";

impl Parser<'_> {
    /// After `(defdomain`: `NAME (ELEMENT+))`.
    pub(super) fn domain(&mut self) -> PResult<Domain> {
        let start = self.bump().span; // defdomain
        let name = self.id("the domain name")?;
        if !self.at(Tok::LParen) {
            return self.unexpected_with_help(
                "`(` starting the list of operators, methods and axioms",
                "a domain is (defdomain NAME ((:operator ...) (:method ...) ...))",
            );
        }
        self.open()?;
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
        self.close("the element list")?;
        let span = self.close("the defdomain")?;
        Ok(Domain {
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
        self.open()?;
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

    fn method(&mut self) -> PResult<Method> {
        self.bump(); // :method
        let head = self.head(false)?;
        let mut branches = Vec::new();
        loop {
            let start = self.peek().span;
            let label = self.label();
            if label.is_none() && self.at(Tok::RParen) && !branches.is_empty() {
                break;
            }
            let precondition = self.precondition("a precondition", METHOD_FORM)?;
            let tasks = self.task_list("the task list of this branch", METHOD_FORM)?;
            let span = start.to(tasks.span());
            branches.push(MethodBranch {
                label,
                precondition,
                tasks,
                span,
            });
        }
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
        let mut branches = Vec::new();
        loop {
            let start = self.peek().span;
            let label = self.label();
            if label.is_none() && self.at(Tok::RParen) && !branches.is_empty() {
                break;
            }
            let precondition = self.precondition("a precondition", AXIOM_FORM)?;
            let span = start.to(precondition.span());
            branches.push(AxiomBranch {
                label,
                precondition,
                span,
            });
        }
        let span = self.close("the axiom")?;
        Ok(Axiom {
            head,
            branches,
            span,
        })
    }

    /// After `(defproblem`: `NAME DOMAIN (STATE TASKLIST)+)`.
    pub(super) fn problem(&mut self) -> PResult<Problem> {
        self.bump(); // defproblem
        let name = self.id("the problem name")?;
        let domain = self.id("the domain name")?;
        let mut pairs = Vec::new();
        let mut failed = false;
        loop {
            if self.at(Tok::RParen) && (failed || !pairs.is_empty()) {
                break;
            }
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
        Ok(Problem {
            name,
            domain,
            pairs,
            span,
        })
    }

    /// `nil` or `(ATOM...)`; a broken atom is reported and skipped.
    fn state(&mut self) -> PResult<Vec<Atom>> {
        let t = self.peek();
        match t.tok {
            Tok::Reserved(crate::syntax::lexer::Reserved::Nil) => {
                self.bump();
                Ok(Vec::new())
            }
            Tok::LParen => {
                self.open()?;
                let mut atoms = Vec::new();
                while self.more() {
                    // A broken atom is reported and left out; the file then has no tree.
                    if let Some(a) = self.recovering(|p| p.atom("an atom `(PRED ARGS...)`"))? {
                        atoms.push(a);
                    }
                }
                self.close("the initial state")?;
                Ok(atoms)
            }
            Tok::RParen => self.missing("the initial state", PROBLEM_FORM),
            _ => self.unexpected_with_help("the initial state `(ATOM...)` or `nil`", PROBLEM_FORM),
        }
    }
}

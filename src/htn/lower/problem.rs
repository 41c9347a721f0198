//! Lowering a problem: its initial states atom by atom, as the reader gives them
//! ([`crate::syntax::parse_problem_with`]), so that a state of millions of atoms is never a
//! syntax tree; then its task lists.

use super::Lowerer;
use crate::htn::domain::{Domain, Fact, Problem, ProblemPart, TaskTree};
use crate::htn::error::{PlanError, PlanErrorKind};
use crate::htn::term::{Span, Symbols, Term};
use crate::syntax::{Source, ast};

/// A problem being lowered against a domain: [`ProblemReader::fact`] for each atom of its
/// initial states, in order, then [`ProblemReader::finish`] with the rest of its tree.
pub struct ProblemReader<'d> {
    domain: &'d Domain,
    symbols: Symbols,
    functions: Vec<String>,
    comparators: Vec<String>,
    /// The initial state of each part read so far.
    states: Vec<Vec<Fact>>,
    /// The first atom that could not be lowered, with its part: reported by `finish` where
    /// the whole tree's lowering would have met it (after the errors of earlier parts).
    error: Option<(usize, PlanError)>,
}

impl<'d> ProblemReader<'d> {
    pub fn new(domain: &'d Domain) -> Self {
        ProblemReader {
            domain,
            symbols: domain.symbols.clone(),
            functions: domain.functions.clone(),
            comparators: domain.comparators.clone(),
            states: Vec::new(),
            error: None,
        }
    }

    /// Lowers one atom of the initial state of part `part`: it must be ground; an atom whose
    /// predicate the domain never mentions is dropped, as JSHOP2 drops it.
    pub fn fact(&mut self, part: usize, a: &ast::Atom) {
        if self.error.is_some() {
            return;
        }
        if self.states.len() <= part {
            self.states.resize_with(part + 1, Vec::new);
        }
        match self.lower(a) {
            Ok(Some(atom)) => self.states[part].push(atom),
            Ok(None) => {}
            Err(e) => self.error = Some((part, e)),
        }
    }

    fn lower(&mut self, a: &ast::Atom) -> Result<Option<Fact>, PlanError> {
        let pa = match a {
            ast::Atom::Pred(pa) => pa,
            ast::Atom::Var(v) => return Err(non_ground(None, v.span)),
        };
        let mut lw = Lowerer::new(
            &mut self.symbols,
            &mut self.functions,
            &mut self.comparators,
            true,
        );
        let args = lw.terms(&pa.args).map_err(PlanError::in_problem)?;
        if !lw.scope.names.is_empty() || !args.iter().all(Term::is_ground) {
            return Err(non_ground(Some(&pa.pred.name), pa.span));
        }
        Ok(match self.symbols.get(&pa.pred.name) {
            Some(s) if (s.0 as usize) < self.domain.domain_symbols => Some((s, args.into())),
            _ => None, // a predicate the domain never mentions: dropped, as JSHOP2
        })
    }

    /// The problem: `p` is its tree (its states, if the reader kept them, are not read again:
    /// they went through [`ProblemReader::fact`]).
    pub fn finish(mut self, p: &ast::ProblemAst) -> Result<Problem, PlanError> {
        let d = self.domain;
        if p.domain.name != d.name {
            return Err(PlanError::new(PlanErrorKind::WrongDomain {
                problem: p.name.name.clone(),
                wants: p.domain.name.clone(),
                domain: d.name.clone(),
            })
            .at(p.domain.span)
            .in_problem());
        }
        self.states.resize_with(p.pairs.len(), Vec::new);
        let mut parts = Vec::new();
        for (i, (pair, state)) in p.pairs.iter().zip(self.states).enumerate() {
            if let Some((_, e)) = self.error.take_if(|(at, _)| *at == i) {
                return Err(e);
            }
            let mut lw = Lowerer::new(
                &mut self.symbols,
                &mut self.functions,
                &mut self.comparators,
                true,
            );
            let tasks = lw.tasks(&pair.tasks).map_err(PlanError::in_problem)?;
            check_tasks(&tasks, d, lw.symbols)?;
            parts.push(ProblemPart {
                state,
                tasks,
                vars: lw.scope.names.len(),
            });
        }
        Ok(Problem {
            name: p.name.name.clone(),
            domain: p.domain.name.clone(),
            symbols: self.symbols,
            functions: self.functions,
            domain_name: d.name.clone(),
            parts,
            source: Source::new(p.name.name.clone(), String::new()),
        })
    }
}

/// Lowers a parsed problem against a domain. Errors point into the problem file.
pub fn problem(p: &ast::ProblemAst, d: &Domain) -> Result<Problem, PlanError> {
    let mut r = ProblemReader::new(d);
    for (i, pair) in p.pairs.iter().enumerate() {
        pair.state.iter().for_each(|a| r.fact(i, a));
    }
    r.finish(p)
}

fn non_ground(predicate: Option<&str>, span: Span) -> PlanError {
    PlanError::new(PlanErrorKind::NonGroundInitialAtom {
        predicate: predicate.map(str::to_string),
    })
    .at(span)
    .in_problem()
}

fn check_tasks(t: &TaskTree, d: &Domain, symbols: &Symbols) -> Result<(), PlanError> {
    match t {
        TaskTree::Task(p) => {
            if !d.task_names.contains(&p.name) {
                return Err(PlanError::new(PlanErrorKind::UnknownTask {
                    task: symbols.name(p.name).to_string(),
                    domain: d.name.clone(),
                })
                .at(p.span)
                .in_problem());
            }
            Ok(())
        }
        TaskTree::List { items, .. } => items.iter().try_for_each(|i| check_tasks(i, d, symbols)),
    }
}

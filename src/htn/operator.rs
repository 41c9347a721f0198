//! Applying an operator instance (`tests/domains/protection`, `forall_effects`): the delete list in order (a protected atom makes
//! the operator inapplicable), then the add list; `forall` effects iterate the live state while
//! they change it, as JSHOP2 does, or collect their satisfiers first ([`ForallMode`]).

use super::domain::{AtomPat, Effect, Effects, Operator};
use super::error::{PlanError, PlanErrorKind};
use super::prover::{Ctx, atom_of_value, make, unbound_atom};
use super::search::ForallMode;
use super::state::State;
use super::term::{Sym, Term};
use super::unify::{Bindings, instantiate, instantiate_all};
use crate::syntax::MAX_TERM_DEPTH;
use smallvec::SmallVec;

/// The arguments of effect atoms, instantiated one atom at a time on the stack: the state
/// copies them only if it adds the atom.
type Args = SmallVec<[Term; 8]>;

/// Instantiates an effect atom into `buf`.
fn resolve(a: &AtomPat, b: &Bindings, cx: &Ctx<'_>, buf: &mut Args) -> Result<Sym, PlanError> {
    buf.clear();
    Ok(match a {
        AtomPat::Pred { pred, args, .. } => {
            for t in args.iter() {
                // instantiate's common cases inline: 1% fewer instructions on the MTP bench
                buf.push(match t {
                    Term::Var(v) => b.get(*v).unwrap_or(t).clone(),
                    Term::Sym(_) | Term::Num(_) | Term::Nil => t.clone(),
                    _ => instantiate(t, b, cx.fns)?,
                });
            }
            *pred
        }
        AtomPat::Var { var, span } => {
            let (p, args) = atom_of_value(b.get(*var), *span)?;
            buf.extend(args);
            p
        }
    })
}

#[derive(Clone, Copy, PartialEq)]
enum Phase {
    Delete,
    Add,
}

/// One atom of a delete or add list; `false` when a protected atom blocks a deletion.
fn one(phase: Phase, pred: Sym, args: &[Term], protection: bool, state: &mut State) -> bool {
    match (phase, protection) {
        (Phase::Delete, false) => {
            if state.is_protected(pred, args) {
                return false;
            }
            state.del(pred, args);
        }
        (Phase::Delete, true) => {
            state.del_protection(pred, args);
        }
        (Phase::Add, false) => {
            state.add(pred, args);
        }
        (Phase::Add, true) => state.add_protection(pred, args),
    }
    true
}

fn effects<'d>(
    phase: Phase,
    list: &'d Effects,
    b: &mut Bindings,
    cx: &Ctx<'d>,
    state: &mut State,
    mode: ForallMode,
) -> Result<bool, PlanError> {
    let items = match list {
        Effects::Var { var, span } => {
            let atoms = match b.get(*var) {
                Some(Term::Nil) => Vec::new(),
                Some(Term::List(l)) => l.items().to_vec(),
                None | Some(Term::Var(_)) => return Err(unbound_atom(*span)),
                Some(other) => {
                    return Err(PlanError::new(PlanErrorKind::NotAnAtomList {
                        got: other.clone(),
                    })
                    .at(*span));
                }
            };
            for a in atoms {
                let (p, args) = atom_of_value(Some(&a), *span)?;
                if !one(phase, p, &args, false, state) {
                    return Ok(false);
                }
            }
            return Ok(true);
        }
        Effects::List(items) => items,
    };
    let mut args = Args::new();
    for e in items.iter() {
        match e {
            Effect::Atom(a) => {
                let p = resolve(a, b, cx, &mut args)?;
                if !one(phase, p, &args, false, state) {
                    return Ok(false);
                }
            }
            Effect::Protection(a) => {
                let p = resolve(a, b, cx, &mut args)?;
                one(phase, p, &args, true, state);
            }
            Effect::Forall { condition, atoms } => {
                let mark = b.mark();
                let mut it = make(condition, cx, state, b)?;
                let mut collected = Vec::new();
                while it.next(cx, state, b)? {
                    for a in atoms.iter() {
                        let p = resolve(a, b, cx, &mut args)?;
                        if mode == ForallMode::Snapshot {
                            collected.push((p, args.to_vec()));
                        } else if !one(phase, p, &args, false, state) {
                            b.undo(mark);
                            return Ok(false);
                        }
                    }
                }
                for (p, args) in collected {
                    if !one(phase, p, &args, false, state) {
                        return Ok(false);
                    }
                }
            }
        }
    }
    Ok(true)
}

/// Applies the operator under binding `b` (head and precondition already matched). On `false`
/// the caller undoes the partial changes with the state's undo log.
pub fn apply<'d>(
    op: &'d Operator,
    b: &mut Bindings,
    cx: &Ctx<'d>,
    state: &mut State,
    mode: ForallMode,
) -> Result<bool, PlanError> {
    Ok(effects(Phase::Delete, &op.del, b, cx, state, mode)?
        && effects(Phase::Add, &op.add, b, cx, state, mode)?)
}

/// The cost of the instance: the cost term must evaluate to a number.
pub fn cost(op: &Operator, b: &Bindings, cx: &Ctx<'_>) -> Result<f64, PlanError> {
    match instantiate(&op.cost, b, cx.fns)? {
        Term::Num(n) => Ok(n),
        got => Err(PlanError::new(PlanErrorKind::CostNotANumber { got })
            .in_scope(&op.vars)
            .at(op.span)),
    }
}

/// The arguments of the instance's plan step. An error if they nest lists deeper than a plan
/// file can hold ([`MAX_TERM_DEPTH`]): Aerie reads back every plan it writes.
pub fn step_args(op: &Operator, b: &Bindings, cx: &Ctx<'_>) -> Result<Vec<Term>, PlanError> {
    let args = instantiate_all(&op.params, b, cx.fns)?;
    if args.iter().any(|a| a.deeper_than(MAX_TERM_DEPTH)) {
        return Err(PlanError::new(PlanErrorKind::StepTooDeep {
            operator: cx.dom.symbols.name(op.name).to_string(),
            max: MAX_TERM_DEPTH,
        })
        .at(op.span));
    }
    Ok(args)
}

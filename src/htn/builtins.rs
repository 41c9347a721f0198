//! The built-in functions of JSHOP2's `StdLib` (`tests/domains/builtins`), n-ary and on doubles, and the table
//! of user functions registered from Rust.

use super::error::{PlanError, PlanErrorKind};
use super::term::{Builtin, CallTerm, Fun, Term};
use smallvec::SmallVec;
use std::rc::Rc;

/// A user function: the arguments are ground terms; an `Err` message aborts planning.
pub type UserFn = Rc<dyn Fn(&[Term]) -> Result<Term, String>>;

/// The user functions of one domain, by the index the domain gave each name.
#[derive(Clone, Default)]
pub struct Functions {
    pub(crate) table: Vec<UserFn>,
    pub(crate) names: Vec<String>,
}

fn truth(b: bool) -> Term {
    if b { Term::Num(1.0) } else { Term::Nil }
}

fn num(c: &CallTerm, t: &Term) -> Result<f64, PlanError> {
    t.as_num().ok_or_else(|| {
        PlanError::new(PlanErrorKind::NotANumber {
            fun: c.fun,
            got: t.clone(),
        })
        .at(c.span)
    })
}

fn arity(c: &CallTerm, builtin: Builtin, given: usize) -> PlanError {
    PlanError::new(PlanErrorKind::TooFewArguments { builtin, given }).at(c.span)
}

/// `Math.pow` as JSHOP2 gets it from Java: for the exponent 0.5 (how JSHOP2 domains write a
/// square root) the correctly rounded square root, which the C library's `pow` is not always
/// (`(call ^ 480.56560199999996 0.5)` is 21.921806540520333 in JSHOP2, one unit in the last
/// place above glibc's result; tests/domains/square_root).
fn java_pow(a: f64, b: f64) -> f64 {
    if b == 0.5 && a > 0.0 {
        a.sqrt()
    } else {
        a.powf(b)
    }
}

/// A built-in other than `member` on numbers (times, costs, comparisons): the arithmetic of
/// [`eval_call`], and the instantiation-free path for calls on numbers. `None` for `member`
/// and for too few arguments.
pub fn eval_numeric(b: Builtin, x: &[f64]) -> Option<Term> {
    let fold = |init: Option<f64>, op: fn(f64, f64) -> f64| -> Option<Term> {
        let (acc, rest) = match init {
            Some(i) => (i, x),
            None => (*x.first()?, &x[1..]),
        };
        Some(Term::Num(rest.iter().fold(acc, |a, &v| op(a, v))))
    };
    let chain = |test: fn(f64, f64) -> bool| Some(truth(x.windows(2).all(|w| test(w[0], w[1]))));
    match b {
        Builtin::Plus => fold(Some(0.0), |a, v| a + v),
        Builtin::Mul => fold(Some(1.0), |a, v| a * v),
        Builtin::Minus => fold(None, |a, v| a - v),
        Builtin::Div => fold(None, |a, v| a / v),
        Builtin::Pow => fold(None, java_pow),
        Builtin::Less => chain(|a, v| a < v),
        Builtin::LessEq => chain(|a, v| a <= v),
        Builtin::More => chain(|a, v| a > v),
        Builtin::MoreEq => chain(|a, v| a >= v),
        Builtin::Equal => chain(|a, v| a == v),
        Builtin::NotEqual => chain(|a, v| a != v),
        Builtin::Member => None,
    }
}

/// Evaluates a call whose arguments (already instantiated) are all ground.
pub fn eval_call(c: &CallTerm, args: &[Term], f: &Functions) -> Result<Term, PlanError> {
    match c.fun {
        Fun::Builtin(b) => eval_builtin(c, b, args),
        Fun::User(u) => {
            let name = &f.names[u as usize];
            // `Planner::tables` refused a domain whose functions are not all registered.
            let fun = &f.table[u as usize];
            fun(args).map_err(|m| {
                PlanError::new(PlanErrorKind::UserFunction {
                    name: name.clone(),
                    message: m,
                })
                .at(c.span)
            })
        }
    }
}

fn eval_builtin(c: &CallTerm, b: Builtin, args: &[Term]) -> Result<Term, PlanError> {
    match b {
        Builtin::Equal => Ok(truth(args.windows(2).all(|w| w[0] == w[1]))),
        Builtin::NotEqual => Ok(truth(args.windows(2).all(|w| w[0] != w[1]))),
        Builtin::Member => {
            let (Some(x), Some(list)) = (args.first(), args.get(1)) else {
                return Err(arity(c, b, args.len()));
            };
            match list {
                Term::Nil => Ok(Term::Nil),
                Term::List(l) => Ok(truth(l.items().iter().any(|t| t == x))),
                other => {
                    Err(PlanError::new(PlanErrorKind::NotAList { got: other.clone() }).at(c.span))
                }
            }
        }
        // Arithmetic and comparisons: every argument must be a number.
        _ => {
            let x = args
                .iter()
                .map(|t| num(c, t))
                .collect::<Result<SmallVec<[f64; 4]>, _>>()?;
            eval_numeric(b, &x).ok_or_else(|| arity(c, b, x.len()))
        }
    }
}

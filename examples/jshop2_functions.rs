//! `aerie plan` with the user code of JSHOP2's examples registered through the public API:
//! the functions `MyFunc` and `CheckNull` and the comparator `MyComparator`
//! (`../shared/conformance/README.md`). Run as `jshop2_functions plan DOMAIN PROBLEM ...`.

use aerie::htn::{Planner, Term};
use std::cmp::Ordering;
use std::process::ExitCode;

/// `MyFunc`: the sum of its arguments, all numbers.
fn my_func(args: &[Term]) -> Result<Term, String> {
    args.iter()
        .map(|a| a.as_num().ok_or_else(|| "expects numbers".to_string()))
        .sum::<Result<f64, _>>()
        .map(Term::Num)
}

/// `CheckNull a b`: `b` when `a` is NIL, else 0.
fn check_null(args: &[Term]) -> Result<Term, String> {
    match args {
        [Term::Nil, b, ..] => Ok(b.clone()),
        [_, _, ..] => Ok(Term::Num(0.0)),
        _ => Err("expects two arguments".into()),
    }
}

/// `MyComparator`: on the sort variable truncated to an integer, "smaller" when the first is
/// odd, else "larger" when the second is odd, else "equal" (deliberately inconsistent).
fn my_comparator(a: &Term, b: &Term) -> Ordering {
    let odd = |t: &Term| t.as_num().is_some_and(|x| (x as i64) % 2 != 0);
    if odd(a) {
        Ordering::Less
    } else if odd(b) {
        Ordering::Greater
    } else {
        Ordering::Equal
    }
}

fn register(p: &mut Planner<'_>) {
    p.register_function("MyFunc", my_func)
        .register_function("CheckNull", check_null)
        .register_comparator("MyComparator", my_comparator);
}

fn main() -> ExitCode {
    aerie::htn::cli::main_with(register)
}

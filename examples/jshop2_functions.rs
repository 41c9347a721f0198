//! Planning with the user code of JSHOP2's examples registered through the public API: the
//! functions `MyFunc` and `CheckNull` and the comparator `MyComparator`
//! (`../shared/conformance/README.md`). Run as
//! `jshop2_functions plan DOMAIN PROBLEM [--plans N|all] [--format jshop2|text]`: the subset of
//! `aerie plan` the conformance runner uses, built on the library as a user's program would.

use aerie::htn::{Domain, PlanCount, Planner, Problem, Term};
use aerie::syntax::{Diagnostics, Source};
use clap::{Parser, Subcommand, ValueEnum};
use std::cmp::Ordering;
use std::path::PathBuf;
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

#[derive(Parser)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plan a problem with a domain, the user functions registered.
    Plan {
        domain: PathBuf,
        problem: PathBuf,
        /// A positive number or `all`.
        #[arg(long, default_value = "1")]
        plans: String,
        #[arg(long, value_enum, default_value = "jshop2")]
        format: Format,
    },
}

#[derive(ValueEnum, Clone, Copy, PartialEq)]
enum Format {
    /// As JSHOP2 prints plans.
    Jshop2,
    /// As `aerie plan` prints them.
    Text,
}

fn main() -> ExitCode {
    let Command::Plan {
        domain,
        problem,
        plans,
        format,
    } = Cli::parse().command;
    let count = match plans.as_str() {
        "all" => PlanCount::All,
        n => match n.parse() {
            Ok(n) if n > 0 => PlanCount::First(n),
            _ => {
                eprintln!("error: `--plans {n}`: a positive number or `all`");
                return ExitCode::from(2);
            }
        },
    };
    // Deeply recursive axioms need a deep stack, as in `aerie plan`.
    aerie::htn::on_deep_stack(aerie::htn::DeepThread::Planner, move || {
        plan(&domain, &problem, count, format)
    })
    .unwrap_or(Err(()))
    .map_or(ExitCode::FAILURE, |()| ExitCode::SUCCESS)
}

fn plan(domain: &PathBuf, problem: &PathBuf, count: PlanCount, format: Format) -> Result<(), ()> {
    let shown = |d: Diagnostics| eprint!("{}", d.render());
    let read = |p: &PathBuf| {
        Source::read(p).map_err(|d| {
            shown(Diagnostics::new(
                Source::new(p.display().to_string(), ""),
                vec![d],
            ))
        })
    };
    let domain = Domain::parse(&read(domain)?).map_err(shown)?;
    let problem = Problem::parse(&read(problem)?, &domain).map_err(shown)?;
    let mut planner = Planner::new(&domain);
    register(&mut planner);
    planner.plans(count);
    let solution = planner
        .solve(&problem)
        .map_err(|e| shown(e.diagnostics(&domain, Some(&problem))))?;
    let text: String = match format {
        Format::Jshop2 => solution
            .plans
            .iter()
            .map(|p| p.jshop2(problem.names()))
            .collect(),
        Format::Text => solution.text(&domain, &problem),
    };
    print!("{text}");
    Ok(())
}

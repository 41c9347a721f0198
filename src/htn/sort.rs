//! `:sort-by` (`tests/domains/sort_by`): a stable sort on the sort variable's number for `<` and `>`, and for
//! user comparators Java's `Arrays.sort` step by step, because they need not be consistent.

use super::domain::Order;
use super::error::{PlanError, PlanErrorKind};
use super::prover::Ctx;
use super::term::{Span, Term};
use std::cmp::Ordering;

pub fn sort(
    sols: &mut [Vec<Option<Term>>],
    var: u32,
    order: Order,
    span: Span,
    cx: &Ctx<'_>,
) -> Result<(), PlanError> {
    let value = |s: &Vec<Option<Term>>| s[var as usize].clone();
    match order {
        Order::Less | Order::More => {
            let mut keyed = Vec::with_capacity(sols.len());
            for s in sols.iter() {
                match value(s) {
                    Some(Term::Num(n)) => keyed.push(n),
                    other => {
                        let kind = match other {
                            Some(got) => PlanErrorKind::SortByNotANumber { got },
                            None => PlanErrorKind::SortByUnbound {
                                var: Term::Var(var),
                            },
                        };
                        return Err(PlanError::new(kind).at(span));
                    }
                }
            }
            let mut idx: Vec<usize> = (0..sols.len()).collect();
            let less = matches!(order, Order::Less);
            idx.sort_by(|&x, &y| {
                let (a, c) = if less {
                    (keyed[x], keyed[y])
                } else {
                    (keyed[y], keyed[x])
                };
                a.partial_cmp(&c).unwrap_or(Ordering::Equal)
            });
            // Moved into their places, not copied.
            let mut taken: Vec<_> = sols.iter_mut().map(std::mem::take).collect();
            for (place, &i) in sols.iter_mut().zip(&idx) {
                *place = std::mem::take(&mut taken[i]);
            }
            Ok(())
        }
        Order::User(u) => {
            // `Planner::tables` refused a domain whose comparators are not all registered.
            let cmp = &cx.cmps[u as usize];
            let nil = Term::Nil;
            java_sort(sols, |a, b| {
                cmp(
                    a[var as usize].as_ref().unwrap_or(&nil),
                    b[var as usize].as_ref().unwrap_or(&nil),
                )
            });
            Ok(())
        }
    }
}

/// Java's `Arrays.sort(T[], Comparator)` for arrays shorter than 32 (TimSort's
/// `countRunAndMakeAscending` then `binarySort`), reproduced step by step because user
/// comparators need not be consistent. Longer arrays use the same binary insertion
/// sort: stable, and identical to Java's for every consistent comparator.
pub fn java_sort<T>(a: &mut [T], c: impl Fn(&T, &T) -> Ordering) {
    let n = a.len();
    if n < 2 {
        return;
    }
    let mut run = 2;
    if c(&a[1], &a[0]) == Ordering::Less {
        while run < n && c(&a[run], &a[run - 1]) == Ordering::Less {
            run += 1;
        }
        a[..run].reverse();
    } else {
        while run < n && c(&a[run], &a[run - 1]) != Ordering::Less {
            run += 1;
        }
    }
    for start in run..n {
        let (mut left, mut right) = (0, start);
        while left < right {
            let mid = (left + right) / 2;
            if c(&a[start], &a[mid]) == Ordering::Less {
                right = mid;
            } else {
                left = mid + 1;
            }
        }
        a[left..=start].rotate_right(1);
    }
}

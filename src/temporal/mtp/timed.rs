//! Whether a domain already times its steps as SHOP2's hand-timed domains do (grammar/mtp.md,
//! "Already timed"): MTP would give every step a second start and duration.

use super::*;

/// `Err` ([`ALREADY_TIMED`]) when every timed operator computes its own end: the last two
/// arguments of its head, its start `S` and duration `D` in SHOP2's convention, are added by a
/// `(call + ...)` that has both among its arguments, in its precondition or in the
/// precondition of a method branch that calls it with `S` and `D` as its last two arguments.
/// That is how the IPC-2002 SimpleTime domains and `domains/airlift.jshop` keep time; a clean
/// domain's operators take their duration from their cost.
pub(super) fn shop2(domain: &DomainAst, ops: &[&Operator]) -> Result<(), MtpError> {
    let Some(first) = ops.first() else {
        return Ok(());
    };
    let mut computed: HashSet<&str> = HashSet::new();
    for op in ops {
        if let [.., s, d] = op.head.args.as_slice()
            && adds(expr_of(&op.precondition), s, d)
        {
            computed.insert(&op.head.name.name);
        }
    }
    for e in &domain.elements {
        let Element::Method(m) = e else { continue };
        for b in &m.branches {
            let pre = expr_of(&b.precondition);
            calls(&b.tasks, &mut |t| {
                if let [.., s, d] = t.args.as_slice()
                    && adds(pre, s, d)
                {
                    computed.insert(&t.name.name);
                }
            });
        }
    }
    let all = ops
        .iter()
        .all(|o| o.head.args.len() >= 2 && computed.contains(o.head.name.name.as_str()));
    if !all {
        return Ok(());
    }
    Err(MtpError {
        problem: MtpProblem::Shop2Timed {
            operator: first.head.name.name.clone(),
        },
        span: first.head.span,
    })
}

/// Every task atom of a task list.
fn calls<'a>(list: &'a TaskList, f: &mut impl FnMut(&'a TaskAtom)) {
    let TaskList::List { items, .. } = list else {
        return;
    };
    for item in items {
        match item {
            TaskItem::List(l) => calls(l, f),
            TaskItem::Task(t) => f(t),
        }
    }
}

/// Whether `e` holds a `(call + ...)` with both `s` and `d` among its arguments.
fn adds(e: &ExprAst, s: &TermAst, d: &TermAst) -> bool {
    let term = |t: &TermAst| term_adds(t, s, d);
    match e {
        ExprAst::And { items, .. } | ExprAst::Or { items, .. } => {
            items.iter().any(|i| adds(i, s, d))
        }
        ExprAst::Not { expr, .. } => adds(expr, s, d),
        ExprAst::Imply {
            premise,
            consequence,
            ..
        }
        | ExprAst::Forall {
            premise,
            consequence,
            ..
        } => adds(premise, s, d) || adds(consequence, s, d),
        ExprAst::Assign { value, .. } => term(value),
        ExprAst::Call(c) => call_adds(c, s, d),
        ExprAst::Atom(Atom::Pred(p)) => p.args.iter().any(term),
        ExprAst::Atom(Atom::Var(_)) | ExprAst::Nil(_) => false,
    }
}

fn term_adds(t: &TermAst, s: &TermAst, d: &TermAst) -> bool {
    match t {
        TermAst::Call(c) => call_adds(c, s, d),
        TermAst::List { items, tail, .. } => {
            items.iter().any(|i| term_adds(i, s, d))
                || tail.as_deref().is_some_and(|t| term_adds(t, s, d))
        }
        TermAst::Var(_) | TermAst::Const(_) | TermAst::Num { .. } | TermAst::Nil(_) => false,
    }
}

fn call_adds(c: &Call, s: &TermAst, d: &TermAst) -> bool {
    let same = |a: &TermAst, b: &TermAst| a.to_string() == b.to_string();
    let plus = matches!(
        c.fun,
        FunName::Builtin {
            op: Builtin::Plus,
            ..
        }
    );
    (plus && c.args.iter().any(|a| same(a, s)) && c.args.iter().any(|a| same(a, d)))
        || c.args.iter().any(|a| term_adds(a, s, d))
}

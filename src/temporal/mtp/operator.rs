//! The stamping of one timed operator, and the axioms the stamped operators query.

use super::*;

/// `(mtp-wt-P KEY... ?v)` / `(mtp-rt-P KEY... ?v)`: a time of a timeline, 0 if never touched.
fn time_query(which: &str, t: &Touch, v: &str) -> Expr {
    let mut args = t.key.to_vec();
    args.push(tvar(v));
    Expr::Atom(atom(&format!("mtp-{which}-{}", t.pred), args))
}

/// `(mtp-wtime-P KEY... T)` / `(mtp-rtime-P KEY... T)`: a stored time.
fn stored(which: &str, t: &Touch, time: &str) -> Effect {
    let mut args = t.key.to_vec();
    args.push(tvar(time));
    Effect::Atom(atom(&format!("mtp-{which}-{}", t.pred), args))
}

fn max(a: Term, b: &str, out: &str) -> Expr {
    Expr::Atom(atom("mtp-max", vec![a, tvar(b), tvar(out)]))
}

fn with_effects(effects: &Effects, extra: Vec<Effect>) -> Effects {
    let mut items = match effects {
        Effects::List { items, .. } => items.clone(),
        Effects::Nil(_) | Effects::Var(_) => vec![],
    };
    items.extend(extra);
    Effects::List {
        items,
        span: Span::default(),
    }
}

/// The stamped operator and the timelines (predicate, key length) it uses.
pub(super) fn operator(
    op: &Operator,
    timelines: &Timelines,
    through_axioms: &HashSet<String>,
    prefix: &str,
    warnings: &mut Vec<Warning>,
) -> Result<(Operator, Vec<(String, usize)>), Error> {
    let opname = &op.head.name.name;
    for (which, eff) in [("delete", &op.delete), ("add", &op.add)] {
        if let Effects::Var(v) = eff {
            return Err(Error {
                message: format!(
                    "timed operator `{opname}` has a variable {which} list `{}`: MTP cannot see what it changes (make it an internal `!!` operator, or list its atoms)",
                    v.name
                ),
                span: v.span,
            });
        }
    }
    let pre = expr_of(&op.precondition);
    let mut bound = HashSet::new();
    op.head.args.iter().for_each(|a| term_vars(a, &mut bound));
    bound_vars(pre, &mut bound);
    let (mut read_atoms, mut hidden) = (vec![], vec![]);
    precondition_atoms(pre, true, &mut read_atoms, &mut hidden);
    let mut warned = HashSet::new();
    for a in &hidden {
        if timelines.keys.contains_key(&a.pred.name) && warned.insert(&a.pred.name) {
            warnings.push(Warning {
                message: format!(
                    "`{opname}`: the read of `{}` under or/not/imply/forall is not stamped",
                    a.pred.name
                ),
                span: a.span,
            });
        }
    }
    for a in read_atoms.iter().chain(&hidden) {
        if through_axioms.contains(&a.pred.name) && warned.insert(&a.pred.name) {
            warnings.push(Warning {
                message: format!(
                    "`{opname}`: `{}` is an axiom over timeline predicates; what it reads is not stamped",
                    a.pred.name
                ),
                span: a.span,
            });
        }
    }
    let mut writes = Vec::new();
    for (a, in_forall) in effect_atoms(&op.delete).chain(effect_atoms(&op.add)) {
        let Some(key) = timelines.key(a) else {
            continue;
        };
        let mut key_vars = HashSet::new();
        key.iter().for_each(|t| term_vars(t, &mut key_vars));
        if key_vars.iter().all(|v| bound.contains(v)) {
            push_unique(
                &mut writes,
                Touch {
                    pred: &a.pred.name,
                    key,
                },
            );
        } else {
            let why = if in_forall {
                "its key is bound by the forall only"
            } else {
                "its key is bound neither by the head nor by the precondition"
            };
            warnings.push(Warning {
                message: format!(
                    "`{opname}`: the effect on `{}` is not stamped: {why}",
                    a.pred.name
                ),
                span: a.span,
            });
        }
    }
    let mut reads = Vec::new();
    for a in read_atoms {
        if let Some(key) = timelines.key(a) {
            let t = Touch {
                pred: &a.pred.name,
                key,
            };
            if !writes.contains(&t) {
                push_unique(&mut reads, t);
            }
        }
    }

    let v = |s: &str| format!("{prefix}{s}");
    let (dur, start, end, m, m2) = (v("duration"), v("start"), v("end"), v("m"), v("m2"));
    let cost = op.cost.clone().unwrap_or_else(|| num(1.0));
    // Head variables are bound when a plan is replayed: `assign` would keep a wrong value, so
    // the duration and a start that is not an `mtp-max` result are also compared.
    let same = |v: &str, t: Term| Expr::Call(call(Builtin::Equal, vec![tvar(v), t]));
    let mut pre_items = vec![assign(&dur, cost.clone()), same(&dur, cost)];
    let (mut times, mut after, mut del, mut add, mut used) =
        (vec![], vec![], vec![], vec![], vec![]);
    for (i, t) in reads.iter().enumerate() {
        let (w, r, rn) = (
            v(&format!("rw{i}")),
            v(&format!("rr{i}")),
            v(&format!("rn{i}")),
        );
        pre_items.push(time_query("wt", t, &w));
        pre_items.push(time_query("rt", t, &r));
        times.push(w);
        after.push(max(tvar(&r), &end, &rn));
        del.push(stored("rtime", t, &r));
        add.push(stored("rtime", t, &rn));
        used.push((t.pred.to_string(), t.key.len()));
    }
    for (i, t) in writes.iter().enumerate() {
        let (w, r) = (v(&format!("ww{i}")), v(&format!("wr{i}")));
        pre_items.push(time_query("wt", t, &w));
        pre_items.push(time_query("rt", t, &r));
        del.push(stored("wtime", t, &w));
        del.push(stored("rtime", t, &r));
        add.push(stored("wtime", t, &end));
        add.push(stored("rtime", t, &end));
        times.push(w);
        times.push(r);
        used.push((t.pred.to_string(), t.key.len()));
    }
    // start = max(times), folded left through mtp-max
    match times.as_slice() {
        [] => pre_items.extend([assign(&start, num(0.0)), same(&start, num(0.0))]),
        [only] => pre_items.extend([assign(&start, tvar(only)), same(&start, tvar(only))]),
        [first, rest @ ..] => {
            let mut prev = first.clone();
            for (k, t) in rest.iter().enumerate() {
                let out = if k + 1 == rest.len() {
                    start.clone()
                } else {
                    v(&format!("t{k}"))
                };
                pre_items.push(max(tvar(&prev), t, &out));
                prev = out;
            }
        }
    }
    pre_items.push(assign(
        &end,
        Term::Call(call(Builtin::Plus, vec![tvar(&start), tvar(&dur)])),
    ));
    pre_items.extend(after);
    pre_items.push(Expr::Atom(atom("mtp-ms", vec![tvar(&m)])));
    pre_items.push(max(tvar(&m), &end, &m2));
    del.push(Effect::Atom(atom("mtp-makespan", vec![tvar(&m)])));
    add.push(Effect::Atom(atom("mtp-makespan", vec![tvar(&m2)])));

    let expr = match pre {
        Expr::Nil(_) => conj(pre_items),
        Expr::And { items, .. } => conj(items.iter().cloned().chain(pre_items).collect()),
        other => conj(std::iter::once(other.clone()).chain(pre_items).collect()),
    };
    let precondition = match &op.precondition {
        Precondition::Plain(_) => Precondition::Plain(expr),
        Precondition::First { span, .. } => Precondition::First { expr, span: *span },
        Precondition::SortBy { var, cmp, span, .. } => Precondition::SortBy {
            var: var.clone(),
            cmp: cmp.clone(),
            expr,
            span: *span,
        },
    };
    let mut head = op.head.clone();
    head.args.push(tvar(&start));
    head.args.push(tvar(&dur));
    let out = Operator {
        head,
        precondition,
        delete: with_effects(&op.delete, del),
        add: with_effects(&op.add, add),
        cost: Some(Term::Call(call(Builtin::Minus, vec![tvar(&m2), tvar(&m)]))),
        span: op.span,
    };
    Ok((out, used))
}

fn axiom(head: Atom, branches: Vec<Vec<Expr>>) -> Element {
    Element::Axiom(Axiom {
        head,
        branches: branches
            .into_iter()
            .map(|items| AxiomBranch {
                label: None,
                precondition: Precondition::Plain(conj(items)),
                span: Span::default(),
            })
            .collect(),
        span: Span::default(),
    })
}

/// `(:- (Q ARGS... ?t) ((STORED ARGS... ?t)) ((assign ?t 0)))`: a stored time, or 0.
fn default_time(query: &str, stored: &str, k: usize) -> Element {
    let mut args: Vec<Term> = (1..=k).map(|i| tvar(&format!("?k{i}"))).collect();
    args.push(tvar("?t"));
    axiom(
        atom(query, args.clone()),
        vec![
            vec![Expr::Atom(atom(stored, args))],
            vec![assign("?t", num(0.0))],
        ],
    )
}

/// `mtp-max` (SPEC §16.2's `max2`), the makespan and one pair of time axioms per timeline kind.
pub(super) fn support_axioms(used: &BTreeSet<(String, usize)>) -> Vec<Element> {
    let (a, b) = (tvar("?a"), tvar("?b"));
    let cmp = |op| Expr::Call(call(op, vec![tvar("?a"), tvar("?b")]));
    let mut out = vec![
        axiom(
            atom("mtp-max", vec![a.clone(), b.clone(), a.clone()]),
            vec![vec![cmp(Builtin::MoreEq)]],
        ),
        axiom(
            atom("mtp-max", vec![a, b.clone(), b]),
            vec![vec![cmp(Builtin::Less)]],
        ),
        default_time("mtp-ms", "mtp-makespan", 0),
    ];
    for (pred, k) in used {
        out.push(default_time(
            &format!("mtp-wt-{pred}"),
            &format!("mtp-wtime-{pred}"),
            *k,
        ));
        out.push(default_time(
            &format!("mtp-rt-{pred}"),
            &format!("mtp-rtime-{pred}"),
            *k,
        ));
    }
    out
}

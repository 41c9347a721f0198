//! The stamping of one timed operator.

use super::*;

/// The write and read times of a timeline, 0 0 for one never touched:
/// `(or (mtp-time-P KEY... ?w ?r) ((not (mtp-time-P KEY... ?w ?r)) (assign ?w 0) (assign ?r 0)))`.
/// Exactly one disjunct holds (a timeline has at most one time atom), and the stored atom is
/// found with one indexed lookup; no guard atoms, no axiom.
fn time_query(t: &Touch, w: &str, r: &str) -> ExprAst {
    let mut args = t.key.to_vec();
    args.extend([tvar(w), tvar(r)]);
    let stored = ExprAst::Atom(atom(&format!("mtp-time-{}", t.pred), args));
    let untouched = conj(vec![
        ExprAst::Not {
            expr: Box::new(stored.clone()),
            span: Span::default(),
        },
        assign(w, num(0.0)),
        assign(r, num(0.0)),
    ]);
    ExprAst::Or {
        items: vec![stored, untouched],
        span: Span::default(),
    }
}

/// The end of the last step that occupied an exclusive resource, 0 for one never occupied:
/// `(or (mtp-busy C ?e) ((not (mtp-busy C ?e)) (assign ?e 0)))`. A resource is only ever
/// written, so one time is all it needs. A term that is no resource never gets a `mtp-busy`
/// atom, so it reads 0 and delays nothing.
fn busy_query(c: &TermAst, e: &str) -> ExprAst {
    let stored = ExprAst::Atom(atom(BUSY, vec![c.clone(), tvar(e)]));
    let untouched = conj(vec![
        ExprAst::Not {
            expr: Box::new(stored.clone()),
            span: Span::default(),
        },
        assign(e, num(0.0)),
    ]);
    ExprAst::Or {
        items: vec![stored, untouched],
        span: Span::default(),
    }
}

/// `(forall nil (or (TYPE C)...) ((mtp-busy C T)))`: the busy atom of `C`, changed only when `C`
/// is of an exclusive type (known only when the step is applied: the effect list is
/// conditional through `forall`, which binds nothing here).
fn busy_effect(c: &TermAst, t: &str, types: &[String]) -> Effect {
    let mut tests: Vec<ExprAst> = types
        .iter()
        .map(|ty| ExprAst::Atom(atom(ty, vec![c.clone()])))
        .collect();
    let condition = if tests.len() == 1 {
        tests.pop().expect("one type")
    } else {
        ExprAst::Or {
            items: tests,
            span: Span::default(),
        }
    };
    Effect::Forall {
        vars: vec![],
        condition,
        atoms: vec![atom(BUSY, vec![c.clone(), tvar(t)])],
        span: Span::default(),
    }
}

/// `(mtp-time-P KEY... W R)`: the stored times of a timeline.
fn stored(t: &Touch, w: &str, r: &str) -> Effect {
    let mut args = t.key.to_vec();
    args.extend([tvar(w), tvar(r)]);
    Effect::Atom(atom(&format!("mtp-time-{}", t.pred), args))
}

/// `?out` = max(a, b), inline (JSHOP2 has no max, and an axiom costs more): exactly one of
/// `(or (and (call >= A B) (assign ?out A)) (and (call < A B) (assign ?out B)))` holds.
fn max(a: TermAst, b: TermAst, out: &str) -> ExprAst {
    let branch = |op, pick: &TermAst| {
        conj(vec![
            ExprAst::Call(call(op, vec![a.clone(), b.clone()])),
            assign(out, pick.clone()),
        ])
    };
    ExprAst::Or {
        items: vec![branch(Builtin::MoreEq, &a), branch(Builtin::Less, &b)],
        span: Span::default(),
    }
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

/// A term of the head, equal to another when written the same.
struct Named<'a>(&'a TermAst);

impl PartialEq for Named<'_> {
    fn eq(&self, other: &Self) -> bool {
        self.0.to_string() == other.0.to_string()
    }
}

/// The stamped operator.
pub(super) fn operator(
    op: &Operator,
    timelines: &Timelines,
    through_axioms: &HashSet<String>,
    exclusive: &[String],
    prefix: &str,
    warnings: &mut Vec<Warning>,
) -> Result<Operator, MtpError> {
    let opname = &op.head.name.name;
    for (list, eff) in [(EffectList::Delete, &op.delete), (EffectList::Add, &op.add)] {
        if let Effects::Var(v) = eff {
            return Err(MtpError {
                problem: MtpProblem::VariableEffects {
                    operator: opname.clone(),
                    list,
                    var: v.name.clone(),
                },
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
                unstamped: Unstamped::HiddenRead {
                    operator: opname.clone(),
                    predicate: a.pred.name.clone(),
                },
                span: a.span,
            });
        }
    }
    for a in read_atoms.iter().chain(&hidden) {
        if through_axioms.contains(&a.pred.name) && warned.insert(&a.pred.name) {
            warnings.push(Warning {
                unstamped: Unstamped::AxiomRead {
                    operator: opname.clone(),
                    axiom: a.pred.name.clone(),
                },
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
            writes.push(Touch {
                pred: &a.pred.name,
                key,
            });
        } else {
            warnings.push(Warning {
                unstamped: Unstamped::UnboundKey {
                    operator: opname.clone(),
                    predicate: a.pred.name.clone(),
                    in_forall,
                },
                span: a.span,
            });
        }
    }
    let reads = read_atoms.iter().filter_map(|a| {
        Some(Touch {
            pred: &a.pred.name,
            key: timelines.key(a)?,
        })
    });
    let (reads, writes) = touches(reads, writes);
    // every constant or variable argument of the head may name an exclusive resource, which the
    // step then writes (a resource's timeline is its own, apart from the predicates' timelines)
    let busy: Vec<&TermAst> = if exclusive.is_empty() {
        vec![]
    } else {
        let named = op
            .head
            .args
            .iter()
            .filter(|a| matches!(a, TermAst::Var(_) | TermAst::Const(_)));
        touches(std::iter::empty(), named.map(Named)).1
    }
    .into_iter()
    .map(|n| n.0)
    .collect();

    let v = |s: &str| format!("{prefix}{s}");
    let (dur, start, end) = (v("duration"), v("start"), v("end"));
    let cost = op.cost.clone().unwrap_or_else(|| num(1.0));
    // The duration argument is the cost itself when that is a number or a variable the head or
    // the precondition binds: a replayed plan's duration is then checked by matching the head
    // or the precondition. Otherwise a variable assigned the cost and compared with it.
    let plain_cost = match &cost {
        TermAst::Num { .. } => true,
        TermAst::Var(x) => bound.contains(x.name.as_str()),
        _ => false,
    };
    let duration = if plain_cost { cost.clone() } else { tvar(&dur) };
    let mut pre_items = Vec::new();
    if !plain_cost {
        pre_items.push(assign(&dur, cost.clone()));
    }
    let (mut times, mut after, mut del, mut add) = (vec![], vec![], vec![], vec![]);
    // One atom per timeline holds its write and read times; a read time is never below the
    // write time, so a writer waits for the read time and a reader for the write time.
    for (i, t) in reads.iter().enumerate() {
        let (w, r, rn) = (
            v(&format!("w{i}")),
            v(&format!("r{i}")),
            v(&format!("rn{i}")),
        );
        pre_items.push(time_query(t, &w, &r));
        times.push(tvar(&w));
        after.push(max(tvar(&r), tvar(&end), &rn));
        del.push(stored(t, &w, &r));
        add.push(stored(t, &w, &rn));
    }
    for (i, t) in writes.iter().enumerate() {
        let (w, r) = (v(&format!("ww{i}")), v(&format!("wr{i}")));
        pre_items.push(time_query(t, &w, &r));
        times.push(tvar(&r));
        del.push(stored(t, &w, &r));
        add.push(stored(t, &end, &end));
    }
    for (i, c) in busy.iter().enumerate() {
        let e = v(&format!("b{i}"));
        pre_items.push(busy_query(c, &e));
        times.push(tvar(&e));
        del.push(busy_effect(c, &e, exclusive));
        add.push(busy_effect(c, &end, exclusive));
    }
    // start = max(times...), folded left (every time is >= 0), then compared: a replayed plan
    // binds the start in the head, where `assign` would keep a wrong value
    let mut prev = times.first().cloned().unwrap_or_else(|| num(0.0));
    for (k, t) in times.iter().enumerate().skip(1) {
        let out = v(&format!("t{k}"));
        pre_items.push(max(prev, t.clone(), &out));
        prev = tvar(&out);
    }
    // a replayed plan binds the start (and a computed duration) in the head, where `assign`
    // keeps a wrong value: compare them with what they should be
    pre_items.push(assign(&start, prev.clone()));
    pre_items.push(ExprAst::Call(call(
        Builtin::Equal,
        vec![tvar(&start), prev],
    )));
    if !plain_cost {
        pre_items.push(ExprAst::Call(call(
            Builtin::Equal,
            vec![tvar(&dur), cost.clone()],
        )));
    }
    pre_items.push(assign(
        &end,
        TermAst::Call(call(Builtin::Plus, vec![tvar(&start), duration.clone()])),
    ));
    pre_items.extend(after);

    let expr = match pre {
        ExprAst::Nil(_) => conj(pre_items),
        ExprAst::And { items, .. } => conj(items.iter().cloned().chain(pre_items).collect()),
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
    head.args.push(duration.clone());
    let out = Operator {
        head,
        precondition,
        delete: with_effects(&op.delete, del),
        add: with_effects(&op.add, add),
        cost: Some(duration),
        span: op.span,
    };
    Ok(out)
}

//! Properties of the planner on random small domains (issue 16): every plan it finds is one the
//! verifier accepts (`Planner::verify` follows the plan through the domain and proves it), and on
//! totally ordered networks `--plans all` gives exactly the plans, in the order and with the
//! duplicates, of a slow reference enumeration of JSHOP2's semantics written here from scratch.
//!
//! The domains are layered (a method of task `tK` calls only `tJ` with J > K), so every search
//! is finite; constants `c0..c2`, unary predicates `p0..p2`.

use aerie::htn::{Domain, Expected, Ordered, PlanCount, Planner, Problem, Verification};
use aerie::syntax::Source;
use proptest::prelude::*;
use std::collections::BTreeSet;

const PREDS: usize = 3;
const CONSTS: usize = 3;
const TASKS: usize = 3;

/// An argument: the head's `?x`, the precondition-bound `?y`, or a constant.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Arg {
    X,
    Y,
    C(usize),
}

#[derive(Clone, Debug)]
struct Lit {
    neg: bool,
    pred: usize,
    arg: Arg,
}

#[derive(Clone, Debug)]
enum Sub {
    Prim(usize, Arg),
    /// Compound task `t{J}`, with J above the calling method's task.
    Comp(usize, Arg),
}

#[derive(Clone, Debug)]
struct Op {
    name: usize,
    pre: Vec<Lit>,
    del: Vec<(usize, Arg)>,
    add: Vec<(usize, Arg)>,
}

#[derive(Clone, Debug)]
struct Branch {
    pre: Vec<Lit>,
    unordered: bool,
    subs: Vec<Sub>,
}

#[derive(Clone, Debug)]
struct Method {
    task: usize,
    branches: Vec<Branch>,
}

#[derive(Clone, Debug)]
struct Model {
    ops: Vec<Op>,
    methods: Vec<Method>,
    state: BTreeSet<(usize, usize)>,
    tasks: Vec<Sub>,
}

fn show(a: Arg) -> String {
    match a {
        Arg::X => "?x".into(),
        Arg::Y => "?y".into(),
        Arg::C(k) => format!("c{k}"),
    }
}

fn lits(ls: &[Lit]) -> String {
    let each: Vec<String> = ls
        .iter()
        .map(|l| {
            let atom = format!("(p{} {})", l.pred, show(l.arg));
            if l.neg { format!("(not {atom})") } else { atom }
        })
        .collect();
    format!("({})", each.join(" "))
}

fn atoms(ats: &[(usize, Arg)]) -> String {
    let each: Vec<String> = ats
        .iter()
        .map(|&(p, a)| format!("(p{p} {})", show(a)))
        .collect();
    format!("({})", each.join(" "))
}

fn sub(s: &Sub) -> String {
    match *s {
        Sub::Prim(o, a) => format!("(!o{o} {})", show(a)),
        Sub::Comp(t, a) => format!("(t{t} {})", show(a)),
    }
}

impl Model {
    fn domain(&self) -> String {
        let mut d = String::from("(defdomain r (\n");
        for o in &self.ops {
            d += &format!(
                "  (:operator (!o{} ?x) {} {} {})\n",
                o.name,
                lits(&o.pre),
                atoms(&o.del),
                atoms(&o.add)
            );
        }
        for m in &self.methods {
            d += &format!("  (:method (t{} ?x)", m.task);
            for b in &m.branches {
                let subs: Vec<String> = b.subs.iter().map(sub).collect();
                let order = if b.unordered { ":unordered " } else { "" };
                d += &format!(" {} ({order}{})", lits(&b.pre), subs.join(" "));
            }
            d += ")\n";
        }
        d + "))"
    }

    fn problem(&self) -> String {
        let state: Vec<String> = self
            .state
            .iter()
            .map(|(p, c)| format!("(p{p} c{c})"))
            .collect();
        let tasks: Vec<String> = self.tasks.iter().map(sub).collect();
        format!(
            "(defproblem p r ({}) ({}))",
            state.join(" "),
            tasks.join(" ")
        )
    }
}

fn arg(vars: &'static [Arg]) -> impl Strategy<Value = Arg> {
    prop_oneof![proptest::sample::select(vars), (0..CONSTS).prop_map(Arg::C)]
}

fn lit(vars: &'static [Arg]) -> impl Strategy<Value = Lit> {
    // One literal in four negated: most preconditions can hold.
    (proptest::bool::weighted(0.25), 0..PREDS, arg(vars)).prop_map(|(neg, pred, arg)| Lit {
        neg,
        pred,
        arg,
    })
}

/// A task called by a method of task `above`, its argument from `vars`.
fn sub_of(above: usize, vars: &'static [Arg]) -> BoxedStrategy<Sub> {
    let prim = (0..TASKS, arg(vars)).prop_map(|(o, a)| Sub::Prim(o, a));
    let first = above + 1;
    if first >= TASKS {
        return prim.boxed();
    }
    prop_oneof![
        prim,
        (first..TASKS, arg(vars)).prop_map(|(t, a)| Sub::Comp(t, a))
    ]
    .boxed()
}

/// A domain and problem. `rich`: preconditions may bind `?y` (several satisfiers, `?y` used
/// below), networks may be `:unordered`; otherwise only `?x` and constants, totally ordered.
fn model(rich: bool) -> impl Strategy<Value = Model> {
    let vars: &'static [Arg] = if rich { &[Arg::X, Arg::Y] } else { &[Arg::X] };
    let pre_vars: &'static [Arg] = if rich { &[Arg::X, Arg::Y] } else { &[Arg::X] };
    let op = (
        0..TASKS,
        proptest::collection::vec(lit(&[Arg::X]), 0..3),
        proptest::collection::vec((0..PREDS, arg(&[Arg::X])), 0..2),
        proptest::collection::vec((0..PREDS, arg(&[Arg::X])), 0..3),
    )
        .prop_map(|(name, pre, del, add)| Op {
            name,
            pre,
            del,
            add,
        });
    let method = move |task: usize| {
        let branch = (
            proptest::collection::vec(lit(pre_vars), 0..3),
            any::<bool>(),
            proptest::collection::vec(sub_of(task, vars), 0..4),
        )
            .prop_map(move |(mut pre, unordered, subs)| {
                // `?y` is bound by a positive literal before any use.
                if rich {
                    pre.insert(
                        0,
                        Lit {
                            neg: false,
                            pred: task % PREDS,
                            arg: Arg::Y,
                        },
                    );
                }
                Branch {
                    pre,
                    unordered: rich && unordered,
                    subs,
                }
            });
        proptest::collection::vec(branch, 1..3).prop_map(move |branches| Method { task, branches })
    };
    // Every task name has an operator or method (one each first, then a few more, so that
    // several operators and methods of one name meet).
    let ops = proptest::collection::vec(op, TASKS..TASKS + 3).prop_map(|mut ops| {
        for (k, o) in ops.iter_mut().take(TASKS).enumerate() {
            o.name = k;
        }
        ops
    });
    let methods = (0..TASKS)
        .map(|k| proptest::collection::vec(method(k), 1..3))
        .collect::<Vec<_>>()
        .prop_map(|per_task| per_task.into_iter().flatten().collect());
    let task = prop_oneof![
        (0..TASKS, 0..CONSTS).prop_map(|(o, c)| Sub::Prim(o, Arg::C(c))),
        (0..TASKS, 0..CONSTS).prop_map(|(t, c)| Sub::Comp(t, Arg::C(c))),
    ];
    (
        ops,
        methods,
        proptest::collection::btree_set((0..PREDS, 0..CONSTS), 2..9),
        proptest::collection::vec(task, 1..4),
    )
        .prop_map(|(ops, methods, state, tasks)| Model {
            ops,
            methods,
            state,
            tasks,
        })
}

/// The reference: JSHOP2's depth-first enumeration for a totally ordered network of ground
/// tasks. A primitive task tries each operator of its name in domain order (a ground
/// precondition has one satisfier or none; deletions, then additions); a compound task each
/// method of its name in order, and of a method only the first branch whose precondition holds.
fn reference(
    m: &Model,
    state: &BTreeSet<(usize, usize)>,
    tasks: &[(bool, usize, usize)],
    plan: &mut Vec<String>,
    out: &mut Vec<Vec<String>>,
) {
    let Some((&(prim, name, c), rest)) = tasks.split_first() else {
        out.push(plan.clone());
        return;
    };
    let ground = |a: Arg| match a {
        Arg::X => c,
        Arg::C(k) => k,
        Arg::Y => unreachable!("no ?y in ordered models"),
    };
    let holds = |pre: &[Lit]| {
        pre.iter()
            .all(|l| state.contains(&(l.pred, ground(l.arg))) != l.neg)
    };
    if prim {
        for o in m.ops.iter().filter(|o| o.name == name && holds(&o.pre)) {
            let mut next = state.clone();
            for &(p, a) in &o.del {
                next.remove(&(p, ground(a)));
            }
            for &(p, a) in &o.add {
                next.insert((p, ground(a)));
            }
            plan.push(format!("(!o{name} c{c})"));
            reference(m, &next, rest, plan, out);
            plan.pop();
        }
    } else {
        for meth in m.methods.iter().filter(|x| x.task == name) {
            let Some(b) = meth.branches.iter().find(|b| holds(&b.pre)) else {
                continue;
            };
            let mut next: Vec<(bool, usize, usize)> = b
                .subs
                .iter()
                .map(|s| match *s {
                    Sub::Prim(o, a) => (true, o, ground(a)),
                    Sub::Comp(t, a) => (false, t, ground(a)),
                })
                .collect();
            next.extend_from_slice(rest);
            reference(m, state, &next, plan, out);
        }
    }
}

fn parse(m: &Model) -> (Domain, Problem) {
    let d = Domain::parse(&Source::new("r.jshop", m.domain())).expect("a domain");
    let p = Problem::parse(&Source::new("p.jshop", m.problem()), &d).expect("a problem");
    (d, p)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    #[test]
    fn every_plan_found_is_verified(m in model(true)) {
        let (d, p) = parse(&m);
        let mut planner = Planner::new(&d);
        planner.plans(PlanCount::First(20)).max_nodes(20_000);
        let sol = planner.solve(&p).expect("plans");
        for plan in &sol.plans {
            let steps = plan
                .steps
                .iter()
                .map(|s| Expected { name: s.name, args: s.args.clone(), free: None })
                .collect();
            let (verdict, _) = planner.verify(&p, 0, &mut Ordered::new(steps)).expect("a verdict");
            prop_assert!(
                matches!(verdict, Verification::Proved(_)),
                "not verified: {}\n{}\n{}",
                plan.jshop2(p.names()),
                m.domain(),
                m.problem()
            );
        }
    }

    #[test]
    fn all_plans_are_the_reference_enumeration(m in model(false)) {
        let (d, p) = parse(&m);
        let sol = Planner::new(&d).plans(PlanCount::All).solve(&p).expect("plans");
        let got: Vec<Vec<String>> = sol
            .plans
            .iter()
            .map(|plan| (0..plan.steps.len()).map(|i| plan.step(i, p.names())).collect())
            .collect();
        let tasks: Vec<(bool, usize, usize)> = m
            .tasks
            .iter()
            .map(|s| match *s {
                Sub::Prim(o, Arg::C(c)) => (true, o, c),
                Sub::Comp(t, Arg::C(c)) => (false, t, c),
                _ => unreachable!("a problem's tasks are ground"),
            })
            .collect();
        let mut want = Vec::new();
        reference(&m, &m.state, &tasks, &mut Vec::new(), &mut want);
        prop_assert_eq!(got, want, "\n{}\n{}", m.domain(), m.problem());
    }
}

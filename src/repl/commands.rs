//! The `:commands` of the REPL.

use super::error::ReplError;
use super::input;
use super::session::{
    Done, Failed, Last, Session, Stepping, Undo, World, atom_text, contents, entry_error, say,
};
use crate::htn::{
    Limit, Names, PlanCount, Planner, Show, Tried, ground_terms, head_text, java_double, query,
    task_text,
};
use crate::output::count;
use crate::syntax::{ast, print};
use std::path::Path;
use std::sync::atomic::Ordering;

/// Every command with its one-line help (`:help`).
pub const COMMANDS: &[(&str, &str)] = &[
    (":help", "list the commands"),
    (":load FILE", "read a domain or a problem file"),
    (
        ":reload",
        "read the domain and problem files again (edits and state changes are lost)",
    ),
    (
        ":domain",
        "summarise the domain: operators, methods, axioms",
    ),
    (
        ":problem",
        "summarise the problem: its parts, tasks and state",
    ),
    (
        ":plan [N|all] [--optimal] [--max-nodes N] [--time-limit SECS]",
        "plan from the current state (Ctrl-C stops the search)",
    ),
    (
        ":tree [K]",
        "the decomposition tree of plan K of the last :plan",
    ),
    (
        ":state [PRED]",
        "the atoms of the current state (of one predicate)",
    ),
    (
        "?- EXPR...",
        "prove a conjunction against the state and print every binding",
    ),
    (
        ":apply (!op args)",
        "apply an operator instance to the state by hand",
    ),
    (
        ":undo",
        "revert the last change of the state (atoms, :apply, :step)",
    ),
    (
        ":step [K|stop]",
        "steer the decomposition by hand: list the reductions, take the K-th",
    ),
    (
        ":trace on|off",
        "print the operators, methods and axioms tried while planning",
    ),
    (
        ":why",
        "after a failed :plan: the deepest task not reduced and the conjuncts that failed",
    ),
    (
        ":mtp [show]",
        "apply Multi-Timeline Preprocessing to the domain and problem (or print the domain it makes)",
    ),
    (
        ":timed [K]",
        "plan K of the last :plan (or plan now) as a PDDL 2.1 timed plan",
    ),
    (
        ":gantt FILE [--rows TYPE]",
        "write the Gantt chart (SVG) of the first plan's schedule, a row per constant of TYPE",
    ),
    (":save FILE", "write the domain as edited"),
    (":quit", "leave (also Ctrl-D)"),
];

const MAX_ANSWERS: usize = 1000;

/// The usage of `:plan` (as `:help` shows it).
const PLAN_USAGE: &str = ":plan [N|all] [--optimal] [--max-nodes N] [--time-limit SECS]";

/// The file name of `:load FILE` or `:save FILE`.
fn path_arg<'a>(rest: &'a str, command: &'static str) -> Result<&'a Path, Failed> {
    if rest.is_empty() {
        let usage = if command == ":load" {
            ":load FILE"
        } else {
            ":save FILE"
        };
        return Err(ReplError::MissingArgument {
            command,
            what: "a file name",
            usage,
        }
        .into());
    }
    Ok(Path::new(rest))
}

/// The 1-based plan number `K` of `:tree K` or `:timed K` (1 when none is given).
pub(super) fn plan_number(
    rest: &str,
    command: &'static str,
    usage: &'static str,
) -> Result<usize, Failed> {
    if rest.is_empty() {
        return Ok(1);
    }
    rest.parse::<usize>().map_err(|_| {
        ReplError::BadArgument {
            command,
            given: input::excerpt(rest).into_owned(),
            usage,
        }
        .into()
    })
}

impl Session {
    pub fn command(&mut self, cmd: &str, rest: &str, name: &str) -> Done {
        match cmd {
            ":help" | ":h" => {
                for (c, h) in COMMANDS {
                    if c.len() > 24 {
                        say!("  {c}\n  {:<24} {h}", "");
                    } else {
                        say!("  {c:<24} {h}");
                    }
                }
                say!(
                    "  {:<24} {}",
                    "(:operator ...) ...",
                    "add to the domain (replacing one with the same head)"
                );
                say!(
                    "  {:<24} {}",
                    "(defdomain ...)",
                    "make a domain, or a (defproblem ...) a problem, current"
                );
                say!(
                    "  {:<24} {}",
                    "(pred args) ...",
                    "add atoms to the current state"
                );
                Ok(())
            }
            ":load" => self.load(path_arg(rest, ":load")?),
            ":reload" => self.reload(),
            ":save" => self.save(path_arg(rest, ":save")?),
            ":domain" => self.show_domain(),
            ":problem" => self.show_problem(),
            ":plan" => self.plan(rest),
            ":tree" => self.tree(rest),
            ":state" => self.show_state(rest),
            "?-" => self.query(name, rest),
            ":apply" => self.apply(name, rest),
            ":undo" => self.undo_last(),
            ":step" => self.step(rest),
            ":trace" => match rest {
                "on" => {
                    self.trace = true;
                    say!("trace on");
                    Ok(())
                }
                "off" => {
                    self.trace = false;
                    say!("trace off");
                    Ok(())
                }
                "" => Err(ReplError::MissingArgument {
                    command: ":trace",
                    what: "`on` or `off`",
                    usage: ":trace on|off",
                }
                .into()),
                given => Err(ReplError::BadArgument {
                    command: ":trace",
                    given: input::excerpt(given).into_owned(),
                    usage: ":trace on|off",
                }
                .into()),
            },
            ":why" => self.why(),
            ":mtp" => self.mtp(rest),
            ":timed" => self.timed(rest),
            ":gantt" => self.gantt(rest),
            _ => Err(ReplError::UnknownCommand {
                command: input::excerpt(cmd).into_owned(),
            }
            .into()),
        }
    }

    fn show_domain(&self) -> Done {
        let w = self.world()?;
        let d = &w.domain;
        let from = match (&w.domain_path, w.edited) {
            (Some(p), true) => format!("{}, edited", p.display()),
            (Some(p), false) => p.display().to_string(),
            (None, _) => "typed".into(),
        };
        say!("domain {} ({from}): {}", d.name, contents(d));
        for e in &w.ast.elements {
            match e {
                ast::Element::Operator(o) => say!("  operator {}", head_text(&o.head)),
                ast::Element::Method(m) => say!(
                    "  method   {} ({})",
                    head_text(&m.head),
                    count(m.branches.len(), "branch")
                ),
                ast::Element::Axiom(a) => say!("  axiom    {}", print::atom(&a.head)),
            }
        }
        Ok(())
    }

    fn show_problem(&self) -> Done {
        let w = self.world()?;
        let Some((src, path)) = &w.problem_src else {
            return Err(ReplError::NoProblem.into());
        };
        let p = &w.problem;
        let from = path
            .as_ref()
            .map_or("typed".into(), |p| p.display().to_string());
        say!(
            "problem {} for {} ({from}): {}",
            p.name,
            p.domain,
            count(p.parts.len(), "part")
        );
        if let Ok(ast) = crate::syntax::parse_problem(src) {
            for (i, pair) in ast.pairs.iter().enumerate() {
                say!(
                    "  part {}: {} initially, tasks {}",
                    i + 1,
                    count(pair.state.len(), "atom"),
                    print::task_list(&pair.tasks)
                );
            }
        }
        say!(
            "  current state: {}; {} to undo{}",
            count(w.state.len(), "atom"),
            count(self.undo.len(), "change"),
            if self.stepping.is_some() {
                "; stepping"
            } else {
                ""
            }
        );
        Ok(())
    }

    fn show_state(&self, rest: &str) -> Done {
        let w = self.world()?;
        let names = w.problem.names();
        let mut n = 0;
        for (p, args) in w.state.atoms() {
            let pred = names.symbols.name(p);
            if rest.is_empty() || pred.eq_ignore_ascii_case(rest) {
                say!("  {}", atom_text(pred, args, names));
                n += 1;
            }
        }
        say!("{}", count(n, "atom"));
        Ok(())
    }

    pub(super) fn plan(&mut self, rest: &str) -> Done {
        let mut want = PlanCount::First(1);
        let mut optimal = false;
        let (mut nodes, mut time) = (None, None);
        let mut words = rest.split_whitespace();
        let missing = |command, what| ReplError::MissingArgument {
            command,
            what,
            usage: PLAN_USAGE,
        };
        let bad = |command, given: &str| ReplError::BadArgument {
            command,
            given: input::excerpt(given).into_owned(),
            usage: PLAN_USAGE,
        };
        while let Some(word) = words.next() {
            match word {
                "all" => want = PlanCount::All,
                "--optimal" => optimal = true,
                "--max-nodes" => {
                    let n = words
                        .next()
                        .ok_or(missing(":plan --max-nodes", "a number of nodes"))?;
                    let n = n.parse::<u64>().map_err(|_| bad(":plan --max-nodes", n))?;
                    nodes = Some(n);
                }
                "--time-limit" => {
                    let t = words
                        .next()
                        .ok_or(missing(":plan --time-limit", "a number of seconds"))?;
                    let t = crate::input::parse_seconds(t).map_err(|_| ReplError::BadArgument {
                        command: ":plan --time-limit",
                        given: input::excerpt(t).into_owned(),
                        usage: ":plan --time-limit SECS, SECS from 0 to 1e9 (about 31 years), \
                                such as 2.5 or 1e3",
                    })?;
                    time = Some(t);
                }
                n => match n.parse::<usize>() {
                    Ok(k) if k > 0 => want = PlanCount::First(k),
                    _ => return Err(bad(":plan", n).into()),
                },
            }
        }
        let w = self.world()?;
        if w.problem.parts.is_empty() {
            return Err(ReplError::NoProblem.into());
        }
        let problem = w.problem.with_state(&w.state);
        let mut planner = Planner::new(&w.domain);
        planner.plans(want).optimal(optimal).tree(true).why(true);
        planner.cancel_on(self.cancel.clone());
        if let Some(n) = nodes {
            planner.max_nodes(n);
        }
        if let Some(t) = time {
            planner.time_limit(t);
        }
        if self.trace {
            tracer(&mut planner, w);
        }
        self.cancel.store(false, Ordering::Relaxed);
        let result = planner.solve(&problem);
        let mut sol = result.map_err(|e| e.diagnostics(&w.domain, Some(&problem)))?;
        let trees: Vec<_> = sol.plans.iter_mut().map(|p| p.tree.take()).collect();
        let _ = std::io::Write::write_all(
            &mut std::io::stdout(),
            sol.text(&w.domain, &problem).as_bytes(),
        );
        for (p, t) in sol.plans.iter_mut().zip(trees) {
            p.tree = t;
        }
        let s = &sol.stats;
        let ms = s.time.as_secs_f64() * 1e3;
        match sol.limit {
            Some(l) => say!(
                "search stopped by {} after {} nodes, {ms:.1} ms ({} found)",
                match l {
                    Limit::Interrupted => "Ctrl-C".to_string(),
                    l => l.to_string(),
                },
                s.nodes,
                count(sol.plans.len(), "plan")
            ),
            None if sol.plans.is_empty() => {
                say!(
                    "no plan ({}, {ms:.1} ms): `:why` tells where it failed",
                    count(s.nodes, "node")
                )
            }
            None => say!(
                "({}, {ms:.1} ms; `:tree` shows the decomposition)",
                count(s.nodes, "node")
            ),
        }
        self.last = Some(Last {
            solution: sol,
            problem,
        });
        Ok(())
    }

    fn tree(&self, rest: &str) -> Done {
        let w = self.world()?;
        let k = plan_number(rest, ":tree", ":tree [K]")?;
        let (last, i) = self.last_plan(k)?;
        let sol = &last.solution;
        let text = sol.plans[i].tree_text(&w.domain, last.problem.names());
        say!("{}", text.unwrap_or_default().trim_end());
        Ok(())
    }

    /// The last `:plan` and the index of its plan `k` (1-based).
    pub(super) fn last_plan(&self, k: usize) -> Result<(&Last, usize), Failed> {
        let last = self.last.as_ref().ok_or(ReplError::NoPlanYet)?;
        let n = last.solution.plans.len();
        if k == 0 || k > n {
            return Err(ReplError::NoSuchPlan { asked: k, found: n }.into());
        }
        Ok((last, k - 1))
    }

    fn query(&mut self, name: &str, rest: &str) -> Done {
        let pre = match input::query(name, rest) {
            Ok(p) => p,
            Err(d) => {
                self.diagnostics(&d);
                return Ok(());
            }
        };
        let trace = self.trace;
        let w = self.world_mut()?;
        let p = &mut w.problem;
        let (pre, vars) = query(&pre, &mut p.symbols, &p.functions)
            .map_err(|e| entry_error(&e, w.problem.names(), name, rest))?;
        let mut planner = Planner::new(&w.domain);
        if trace {
            tracer(&mut planner, w);
        }
        let answers = planner
            .query(&w.state, &pre, vars.len(), MAX_ANSWERS)
            .map_err(|e| entry_error(&e, w.problem.names(), name, rest))?;
        let names = w.problem.names();
        for a in &answers {
            let shown: Vec<String> = vars
                .iter()
                .zip(a)
                .filter_map(|(v, t)| t.as_ref().map(|t| format!("{v} = {}", Show(t, names))))
                .collect();
            say!(
                "  {}",
                if shown.is_empty() {
                    "true".into()
                } else {
                    shown.join(", ")
                }
            );
        }
        match answers.len() {
            0 => say!("no"),
            MAX_ANSWERS => say!("(the first {MAX_ANSWERS} answers)"),
            n => say!("{}", count(n, "answer")),
        }
        Ok(())
    }

    fn apply(&mut self, name: &str, rest: &str) -> Done {
        let w = self.world_mut()?;
        let task = match input::task(name, rest, &w.domain.name) {
            Ok(Some(t)) if t.name.name.starts_with('!') => t,
            Ok(_) if rest.is_empty() => {
                return Err(ReplError::MissingArgument {
                    command: ":apply",
                    what: "an operator instance",
                    usage: ":apply (!operator args...)",
                }
                .into());
            }
            Ok(_) => {
                return Err(ReplError::BadArgument {
                    command: ":apply",
                    given: input::excerpt(rest).into_owned(),
                    usage: ":apply (!operator args...), one primitive task",
                }
                .into());
            }
            Err(d) => {
                self.diagnostics(&d);
                return Ok(());
            }
        };
        let sym = w.domain.symbols.get(&task.name.name);
        let Some(sym) = sym.filter(|s| !w.domain.operators_for(*s).is_empty()) else {
            let name = input::excerpt(&task.name.name).into_owned();
            return Err(ReplError::UnknownOperator { name }.into());
        };
        let args = ground_terms(&task.args, &mut w.problem, task.span)
            .map_err(|e| entry_error(&e, w.problem.names(), name, rest))?;
        let text = atom_text(&task.name.name, &args, w.problem.names());
        let shown = input::excerpt(&text);
        let takes = w.domain.operator_arities(sym);
        if !takes.contains(&args.len()) {
            say!(
                "{shown} does not apply: `{}` takes {}, not {}",
                input::excerpt(&task.name.name),
                crate::output::either(&takes, "argument"),
                args.len()
            );
            return Ok(());
        }
        let mark = w.state.mark();
        let step = Planner::new(&w.domain)
            .apply_by_hand(&mut w.state, sym, args)
            .map_err(|e| entry_error(&e, w.problem.names(), name, rest))?;
        match step {
            Some(s) => {
                say!(
                    "applied {shown} (cost {}); the state has {} atoms",
                    java_double(s.cost),
                    w.state.len()
                );
                self.undo.push(Undo::State {
                    mark,
                    what: format!("applied {shown}"),
                });
            }
            None => say!(
                "{shown} does not apply: no instance's precondition holds in the current state"
            ),
        }
        Ok(())
    }

    fn undo_last(&mut self) -> Done {
        let last = self.undo.pop().ok_or(ReplError::NothingToUndo)?;
        let w = self.world_mut()?;
        match last {
            Undo::State { mark, what } => {
                w.state.undo(mark);
                say!("undone: {what}");
            }
            Undo::Step {
                mark,
                net,
                steps,
                what,
            } => {
                w.state.undo(mark);
                match &mut self.stepping {
                    Some(s) => {
                        s.net = net;
                        s.steps.truncate(steps);
                    }
                    None => {
                        self.stepping = Some(Stepping {
                            net,
                            steps: Vec::new(),
                        })
                    }
                }
                say!("undone: {what}");
            }
        }
        Ok(())
    }
}

/// Prints what the search tries, indented by depth.
fn tracer(planner: &mut Planner<'_>, w: &World) {
    let symbols = w.problem.symbols.clone();
    let functions = w.problem.functions.clone();
    let dname = w.domain.name.clone();
    let methods: Vec<(String, Vec<String>)> = w
        .domain
        .methods
        .iter()
        .map(|m| {
            (
                w.domain.symbols.name(m.name).to_string(),
                m.branches.iter().map(|b| b.label.clone()).collect(),
            )
        })
        .collect();
    planner.trace_with(move |t, ok, depth| {
        let names = Names {
            symbols: &symbols,
            functions: &functions,
            domain: &dname,
        };
        let pad = "  ".repeat(depth.min(30));
        match t {
            Tried::Operator { task, .. } if ok => say!("{pad}apply {}", task_text(task, names)),
            Tried::Operator { task, .. } => {
                say!("{pad}try operator for {}", task_text(task, names))
            }
            Tried::Method {
                task,
                method,
                branch: Some(b),
            } => {
                say!(
                    "{pad}reduce {} by {} branch {}",
                    task_text(task, names),
                    methods[*method].0,
                    methods[*method].1[*b]
                )
            }
            Tried::Method { task, method, .. } => say!(
                "{pad}try method {} on {}",
                methods[*method].0,
                task_text(task, names)
            ),
            Tried::Axiom { axiom, query } => {
                say!(
                    "{pad}  axiom {} for {}",
                    symbols.name(axiom.pred),
                    atom_text(symbols.name(axiom.pred), query, names)
                )
            }
        }
    });
}

//! The time commands, on the library's own functions: `:mtp` (Multi-Timeline Preprocessing of
//! the session's domain and problem, as `aerie plan --mtp`), `:timed` (the PDDL 2.1 timed plan,
//! as `aerie plan --format timed`) and `:gantt FILE` (the chart `aerie gantt` draws).

use super::error::ReplError;
use super::session::{Done, Failed, Session, World, contents, empty_problem, say};
use crate::htn::{State, java_double};
use crate::output::count;
use crate::report::gantt;
use crate::syntax::{Diagnostics, print};
use crate::temporal::read::schedule;
use crate::temporal::{Layout, Schedule, ScheduleError, mtp};

impl Session {
    /// `:mtp` applies MTP to the domain and problem (the state is kept); `:mtp show` prints the
    /// domain it generates (or generated).
    pub(super) fn mtp(&mut self, rest: &str) -> Done {
        match rest {
            "" => self.apply_mtp(),
            "show" => {
                let w = self.world()?;
                let text = match &w.mtp {
                    Some(_) => print::domain(&w.ast),
                    None => match mtp::domain_source(&w.domain.source) {
                        Ok((out, warnings)) => {
                            if !warnings.items.is_empty() {
                                self.diagnostics(&warnings);
                            }
                            print::domain(&out.domain)
                        }
                        Err(d) => {
                            self.diagnostics(&d);
                            return Ok(());
                        }
                    },
                };
                say!("{}", text.trim_end());
                Ok(())
            }
            given => Err(ReplError::BadArgument {
                command: ":mtp",
                given: super::input::excerpt(given).into_owned(),
                usage: ":mtp [show]",
            }
            .into()),
        }
    }

    fn apply_mtp(&mut self) -> Done {
        let w = self.world()?;
        if w.mtp.is_some() {
            return Err(ReplError::MtpApplied.into());
        }
        let (domain, m) = match crate::temporal::read::domain(&w.domain.source, true) {
            Ok((d, Some(m))) => (d, m),
            Ok((_, None)) => unreachable!("`read::domain` with MTP returns what MTP made"),
            Err(d) => {
                self.diagnostics(&d);
                return Ok(());
            }
        };
        if !m.warnings.is_empty() {
            let warnings = m.warnings.iter().map(mtp::Warning::diagnostic).collect();
            self.diagnostics(&Diagnostics::new(w.domain.source.clone(), warnings));
        }
        let Some(old) = self.world.take() else {
            return Err(ReplError::NoDomain.into());
        };
        let timed: Vec<&str> = m.timed.iter().map(String::as_str).collect();
        say!(
            "applied Multi-Timeline Preprocessing: the last two arguments of the timed operators ({}) are now their start and duration; the domain: {}",
            timed.join(" "),
            contents(&domain)
        );
        let mut w = World {
            ast: m.domain.clone(),
            problem: empty_problem(&domain),
            domain,
            domain_path: old.domain_path.clone(),
            edited: true,
            problem_src: old.problem_src.clone(),
            state: State::new(),
            mtp: Some(m),
        };
        self.relower_problem(&mut w, &old);
        self.world = Some(w);
        self.reset_history();
        say!("the state is kept; `:plan` then `:timed` or `:gantt FILE` show the schedule");
        Ok(())
    }

    /// The schedule of plan `k` (1-based) of the last `:plan`, planning now if there is none:
    /// as `aerie plan --format timed` and `aerie gantt`, a layout's type that names no constant
    /// fails ([`Layout::check`]), and so does a plan without a timed step.
    fn schedule(&mut self, k: usize, layout: &Layout) -> Result<Schedule, Failed> {
        if self.last.is_none() {
            self.plan("")?;
        }
        let (last, i) = self.last_plan(k)?;
        layout.check(&last.problem).map_err(crate::Error::from)?;
        let sol = &last.solution;
        let s = schedule(&sol.plans[i], &last.problem, sol.part_of[i], layout);
        if s.steps.is_empty() {
            let untimed = ScheduleError::Untimed {
                name: last.problem.source.name.clone(),
                plan: k,
            };
            return Err(crate::Error::from(untimed).into());
        }
        s.check(&last.problem.source.name, k)
            .map_err(crate::Error::from)?;
        Ok(s)
    }

    /// `:timed [K]`: plan K (default 1) as `START: (action args) [DURATION]` lines.
    pub(super) fn timed(&mut self, rest: &str) -> Done {
        let k = super::commands::plan_number(rest, ":timed", ":timed [K]")?;
        let s = self.schedule(k, &Layout::default())?;
        say!("{}", s.timed_plan().trim_end());
        say!(
            "makespan {} ({})",
            java_double(s.makespan),
            count(s.steps.len(), "timed step")
        );
        Ok(())
    }

    /// `:gantt FILE [--rows TYPE]`: the Gantt chart (SVG) of the first plan's schedule.
    pub(super) fn gantt(&mut self, rest: &str) -> Done {
        let usage = ":gantt FILE [--rows TYPE]";
        let mut words = rest.split_whitespace();
        let mut file = None;
        let mut layout = Layout::default();
        while let Some(word) = words.next() {
            match word {
                "--rows" => {
                    let rows = words.next().ok_or(ReplError::MissingArgument {
                        command: ":gantt --rows",
                        what: "a type",
                        usage,
                    })?;
                    layout.rows = Some(rows.to_string());
                }
                f if file.is_none() && !f.starts_with("--") => file = Some(f),
                given => {
                    return Err(ReplError::BadArgument {
                        command: ":gantt",
                        given: super::input::excerpt(given).into_owned(),
                        usage,
                    }
                    .into());
                }
            }
        }
        let file = file.ok_or(ReplError::MissingArgument {
            command: ":gantt",
            what: "a file name",
            usage,
        })?;
        let s = self.schedule(1, &layout)?;
        let svg = gantt::svg(&s, &gantt::GanttOptions::default());
        let inputs = self.world()?.files();
        crate::output::write_atomic(file.as_ref(), svg.as_bytes(), &inputs)
            .map_err(crate::Error::from)?;
        say!(
            "wrote the Gantt chart of plan 1 to {file}: {} on {}, makespan {}",
            count(s.steps.len(), "timed step"),
            count(s.rows.len(), "row"),
            java_double(s.makespan)
        );
        Ok(())
    }
}

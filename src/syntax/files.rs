//! Reading and checking several files together, as `aerie check` does: domains and problems are
//! told apart by their first form, a problem is checked against its domain when that domain is
//! among the files, and a domain with the problems given for it.

use super::ast::{DomainAst, File, ProblemAst};
use super::check::{DomainContext, ProblemDomain, Registered, check_domain, check_problem};
use super::diagnostic::{Diagnostic, Severity};
use super::render::render;
use super::source::Source;
use super::{Parsed, parse};
use std::path::Path;
use std::sync::Arc;

/// One file with everything found in it.
#[derive(Debug)]
pub struct Checked {
    pub source: Arc<Source>,
    pub file: Option<File>,
    pub diagnostics: Vec<Diagnostic>,
}

impl Checked {
    fn count(&self, severity: Severity) -> usize {
        self.diagnostics
            .iter()
            .filter(|d| d.severity == severity)
            .count()
    }
    pub fn errors(&self) -> usize {
        self.count(Severity::Error)
    }
    pub fn warnings(&self) -> usize {
        self.count(Severity::Warning)
    }
    /// Notes: findings that are no fault (facts JSHOP2 drops that no precondition reads).
    pub fn notes(&self) -> usize {
        self.count(Severity::Advice)
    }
    pub fn render(&self, color: bool) -> String {
        render(&self.source, &self.diagnostics, color)
    }
}

/// Reads, parses and checks every file, as `aerie check` does (no user functions registered).
/// A file that cannot be read gives one error.
pub fn check_files(paths: &[impl AsRef<Path>]) -> Vec<Checked> {
    check_files_with(paths, &Registered::default())
}

/// [`check_files`] for a program that registers the user functions and comparators `registered`.
pub fn check_files_with(paths: &[impl AsRef<Path>], registered: &Registered) -> Vec<Checked> {
    let mut checked: Vec<Checked> = paths
        .iter()
        .map(|path| match Source::read(path) {
            Ok(source) => {
                let Parsed { file, diagnostics } = parse(&source);
                Checked {
                    source: Arc::new(source),
                    file,
                    diagnostics,
                }
            }
            Err(d) => Checked {
                source: Arc::new(Source::new(path.as_ref().display().to_string(), "")),
                file: None,
                diagnostics: vec![d],
            },
        })
        .collect();
    let domains: Vec<(usize, &DomainAst)> = checked
        .iter()
        .enumerate()
        .filter_map(|(i, c)| match &c.file {
            Some(File::Domain(d)) => Some((i, d)),
            _ => None,
        })
        .collect();
    // Each problem's domain: its own by name; failing that, the only domain given.
    let domain_of = |p: &ProblemAst| {
        domains
            .iter()
            .find(|(_, d)| d.name.name == p.domain.name)
            .or(if domains.len() == 1 {
                domains.first()
            } else {
                None
            })
            .map(|&(i, _)| i)
    };
    let problems: Vec<(usize, &ProblemAst, Option<usize>)> = checked
        .iter()
        .enumerate()
        .filter_map(|(i, c)| match &c.file {
            Some(File::Problem(p)) => Some((i, p, domain_of(p))),
            _ => None,
        })
        .collect();
    let mut found: Vec<Vec<Diagnostic>> = vec![Vec::new(); checked.len()];
    for &(i, d) in &domains {
        let mine: Vec<&ProblemAst> = problems
            .iter()
            .filter(|(_, _, of)| *of == Some(i))
            .map(|(_, p, _)| *p)
            .collect();
        let cx = DomainContext {
            problems: &mine,
            registered: Some(registered),
        };
        found[i] = check_domain(d, cx);
    }
    for &(i, p, of) in &problems {
        let domain = of.map(|j| {
            let Some(File::Domain(d)) = &checked[j].file else {
                unreachable!("indices of domains")
            };
            ProblemDomain {
                domain: d,
                source: &checked[j].source,
                registered: Some(registered),
            }
        });
        found[i] = check_problem(p, domain);
    }
    for (c, more) in checked.iter_mut().zip(found) {
        c.diagnostics.extend(more);
    }
    checked
}

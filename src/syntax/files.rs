//! Reading and checking several files together, as `aerie check` does: domains and problems are
//! told apart by their first form, and a problem is checked against its domain when that domain
//! is among the files.

use super::ast::{Domain, File};
use super::check::{check_domain, check_problem};
use super::diagnostic::{Diagnostic, render};
use super::source::Source;
use super::{Parsed, parse};
use std::path::Path;

/// One file with everything found in it.
#[derive(Debug)]
pub struct Checked {
    pub source: Source,
    pub file: Option<File>,
    pub diagnostics: Vec<Diagnostic>,
}

impl Checked {
    pub fn errors(&self) -> usize {
        self.diagnostics.iter().filter(|d| d.is_error()).count()
    }
    pub fn warnings(&self) -> usize {
        self.diagnostics.len() - self.errors()
    }
    pub fn render(&self, color: bool) -> String {
        render(&self.source, &self.diagnostics, color)
    }
}

/// Reads, parses and checks every file. A file that cannot be read gives one error.
pub fn check_files(paths: &[impl AsRef<Path>]) -> Vec<Checked> {
    let mut checked: Vec<Checked> = paths
        .iter()
        .map(|path| match Source::read(path) {
            Ok(source) => {
                let Parsed { file, diagnostics } = parse(&source);
                Checked {
                    source,
                    file,
                    diagnostics,
                }
            }
            Err(d) => Checked {
                source: Source::new(path.as_ref().display().to_string(), ""),
                file: None,
                diagnostics: vec![d],
            },
        })
        .collect();
    let domains: Vec<&Domain> = checked
        .iter()
        .filter_map(|c| match &c.file {
            Some(File::Domain(d)) => Some(d),
            _ => None,
        })
        .collect();
    let found: Vec<Vec<Diagnostic>> = checked
        .iter()
        .map(|c| match &c.file {
            Some(File::Domain(d)) => check_domain(d),
            Some(File::Problem(p)) => {
                // Its own domain by name; failing that, the only domain given.
                let domain = domains.iter().find(|d| d.name.name == p.domain.name).or(
                    if domains.len() == 1 {
                        domains.first()
                    } else {
                        None
                    },
                );
                check_problem(p, domain.copied())
            }
            None => Vec::new(),
        })
        .collect();
    for (c, more) in checked.iter_mut().zip(found) {
        c.diagnostics.extend(more);
    }
    checked
}

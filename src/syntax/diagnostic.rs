//! Diagnostics with spans into a [`Source`]; [`render`](super::render()) draws them
//! (file:line:col, the source lines with carets under every labelled span).
//!
//! Every stage builds its diagnostics the same way:
//!
//! ```
//! use aerie::syntax::{Diagnostic, Diagnostics, Source, ast::Span};
//! let src = Source::new("input.jshop", "(foo)");
//! let d = Diagnostic::error("aerie::htn::unknown_task", "no method or operator for `foo`")
//!     .with_label(Span::new(1, 4), "this task")
//!     .with_help("define a method for it");
//! let text = Diagnostics::new(src, vec![d]).render();
//! assert!(text.contains("input.jshop:1:2"));
//! ```

use super::ast::Span;
use super::render::render;
use super::source::Source;
use std::fmt;
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    Error,
    Warning,
    Advice,
}

/// A span with the text shown beside its caret. The span points into the source the diagnostic
/// is rendered against, or into `source` when it is set (a problem's error that shows the
/// operator head in the domain file).
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    pub span: Span,
    pub message: String,
    pub source: Option<Arc<Source>>,
}

/// One finding: a stable code (`aerie::syntax::unclosed_list`), a severity, a one-line message,
/// labelled spans (the first is the primary one) and optional help.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    pub code: &'static str,
    pub severity: Severity,
    pub message: String,
    pub labels: Vec<Label>,
    pub help: Option<String>,
}

impl Diagnostic {
    pub fn new(code: &'static str, severity: Severity, message: impl Into<String>) -> Self {
        Diagnostic {
            code,
            severity,
            message: message.into(),
            labels: Vec::new(),
            help: None,
        }
    }
    pub fn error(code: &'static str, message: impl Into<String>) -> Self {
        Self::new(code, Severity::Error, message)
    }
    pub fn warning(code: &'static str, message: impl Into<String>) -> Self {
        Self::new(code, Severity::Warning, message)
    }
    pub fn advice(code: &'static str, message: impl Into<String>) -> Self {
        Self::new(code, Severity::Advice, message)
    }
    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Self {
        self.labels.push(Label {
            span,
            message: message.into(),
            source: None,
        });
        self
    }
    /// A label in another file than the one the diagnostic is rendered against.
    pub fn with_label_in(
        mut self,
        source: &Arc<Source>,
        span: Span,
        message: impl Into<String>,
    ) -> Self {
        self.labels.push(Label {
            span,
            message: message.into(),
            source: Some(source.clone()),
        });
        self
    }
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
    /// The primary span (the first label's), if any.
    pub fn span(&self) -> Option<Span> {
        self.labels.first().map(|l| l.span)
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Diagnostic {}

/// All diagnostics of one source, as an error value. Print it with [`Diagnostics::render`]
/// (never through a generic error printer: the renderer is what keeps long lines and many
/// errors readable).
#[derive(Clone, Debug)]
pub struct Diagnostics {
    pub source: Source,
    pub items: Vec<Diagnostic>,
}

impl Diagnostics {
    pub fn new(source: Source, items: Vec<Diagnostic>) -> Self {
        Diagnostics { source, items }
    }

    pub fn has_errors(&self) -> bool {
        self.items.iter().any(Diagnostic::is_error)
    }

    /// Every diagnostic rendered without colour, one after another.
    pub fn render(&self) -> String {
        render(&self.source, &self.items, false)
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let errors = self.items.iter().filter(|d| d.is_error()).count();
        let warnings = self.items.len() - errors;
        write!(
            f,
            "{}: {}, {}",
            self.source.name,
            crate::output::count(errors, "error"),
            crate::output::count(warnings, "warning")
        )?;
        if let Some(first) = self.items.first() {
            let (line, col) = first
                .span()
                .map_or((1, 1), |s| self.source.line_col(s.start));
            write!(f, "; first at {line}:{col}: {}", first.message)?;
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostics {}

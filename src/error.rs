//! The crate's error model: [`Error`], which every stage's error converts into, and
//! [`InputError`], the spanned error of the non-JSHOP2 text inputs (scene TOML, plan XML).
//!
//! Each stage keeps its own error enum (one variant per failure, a stable code
//! `aerie::STAGE::WHAT`, spans where the input had them, help): [`crate::syntax::Diagnostics`]
//! for JSHOP2 text and the planner, [`ReadError`] and [`OutputError`] for files,
//! [`SceneError`], [`AssemblyError`], [`AllocationError`], [`ScheduleError`], [`MissionError`],
//! [`ReportError`], [`ReplError`]; [`ThreadError`] when the deep-stack thread fails, [`UsageError`] for
//! options that contradict each other.
//!
//! JSHOP2 diagnostics are carried one way: a stage whose failure is a JSHOP2 text's (a domain
//! or problem that does not read, MTP rejecting a domain, the planner's error against its file)
//! has one variant `Jshop2(Diagnostics)`, and converting it into [`Error`] lifts them into
//! [`Error::Jshop2`], so that [`Error::render`] draws them with [`crate::syntax::render`].

use crate::allocation::AllocationError;
use crate::assembly::AssemblyError;
use crate::htn::ThreadError;
use crate::input::ReadError;
use crate::mission::MissionError;
use crate::output::OutputError;
use crate::repl::ReplError;
use crate::report::ReportError;
use crate::scene::SceneError;
use crate::syntax::{Diagnostics, Lines};
use crate::temporal::ScheduleError;
use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, NamedSource, SourceCode};
use std::fmt;

/// A malformed or inconsistent input file at a known place: its file, line and column, the
/// message, and the source text for miette to show the line with a caret.
#[derive(Debug)]
pub struct InputError {
    /// A stable code such as `aerie::scene::input`.
    pub code: &'static str,
    pub file: String,
    pub line: usize,
    pub column: usize,
    pub message: String,
    src: NamedSource<String>,
    span: miette::SourceSpan,
}

impl InputError {
    /// An error at a byte range of `text` (clamped to the text and to character boundaries).
    pub fn new(
        code: &'static str,
        file: &str,
        text: &str,
        span: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> InputError {
        // lines and columns as the JSHOP2 reader counts them (LF, CR LF or a lone CR; a byte
        // order mark is not a column)
        let lines = Lines::new(text);
        let start = lines.clamp(span.start);
        let end = lines.clamp(span.end.max(start + 1)).max(start);
        let (line, column) = lines.line_col(start);
        let (src, span) = shown_source(file, text, start..end);
        InputError {
            code,
            file: file.to_string(),
            line,
            column,
            message: message.into(),
            src,
            span,
        }
    }
}

/// The source miette draws for an error at bytes `span` of `text`, and the span in it: the text with its control characters escaped as
/// [`crate::syntax::visible`] shows them, the span moved past the escapes before it (the
/// header's line and column, which miette counts in this text, are the caller's to compute
/// from the file itself).
pub(crate) fn shown_source(
    file: &str,
    text: &str,
    span: std::ops::Range<usize>,
) -> (NamedSource<String>, miette::SourceSpan) {
    let shown = crate::syntax::visible(text);
    let moved = |mut at: usize| {
        at = at.min(text.len());
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        crate::syntax::visible(&text[..at]).len()
    };
    let (start, end) = match shown {
        std::borrow::Cow::Borrowed(_) => (span.start, span.end),
        std::borrow::Cow::Owned(_) => (moved(span.start), moved(span.end)),
    };
    (
        NamedSource::new(file, shown.into_owned()),
        (start, end - start).into(),
    )
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}",
            self.file, self.line, self.column, self.message
        )
    }
}

impl std::error::Error for InputError {}

impl miette::Diagnostic for InputError {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(self.code))
    }
    fn source_code(&self) -> Option<&dyn SourceCode> {
        Some(&self.src)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        Some(Box::new(std::iter::once(
            LabeledSpan::new_primary_with_span(Some("here".into()), self.span),
        )))
    }
}

/// Any failure of the library, by the stage it came from: what every stage's error converts
/// into (`?` works on each of them), for a caller that runs several stages.
///
/// Each variant has a stable code ([`Error::code`]), its spans where the input had them and its
/// help. [`Error::render`] draws it: JSHOP2 diagnostics (domains, problems, plans, MTP and the
/// planner's errors, all against their file) with [`crate::syntax::render`], every other error
/// with miette's graphical handler. (Never give a [`Diagnostics`] to miette itself: miette draws
/// whole lines and panics past column 65,535 of a minified domain.)
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum Error {
    /// A JSHOP2 domain, problem or plan file does not read, MTP rejects a domain, or the
    /// planner failed (a [`crate::htn::PlanError`] drawn against its file with
    /// [`crate::htn::PlanError::diagnostics`]); also the `Jshop2` variant of a stage's error,
    /// lifted here by the conversion.
    #[error(transparent)]
    Jshop2(Diagnostics),

    /// An input file cannot be read (missing, not a regular file, too large, not UTF-8).
    #[error(transparent)]
    #[diagnostic(transparent)]
    Read(#[from] ReadError),

    /// An output cannot be written, or would overwrite an input.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Output(#[from] OutputError),

    #[error(transparent)]
    #[diagnostic(transparent)]
    Scene(#[from] SceneError),

    #[error(transparent)]
    #[diagnostic(transparent)]
    Assembly(#[from] AssemblyError),

    #[error(transparent)]
    #[diagnostic(transparent)]
    Allocation(#[from] AllocationError),

    #[error(transparent)]
    #[diagnostic(transparent)]
    Schedule(#[from] ScheduleError),

    #[error(transparent)]
    #[diagnostic(transparent)]
    Mission(MissionError),

    #[error(transparent)]
    #[diagnostic(transparent)]
    Report(ReportError),

    /// The thread with a deep stack that plans (or validates, or runs the REPL) could not
    /// start or panicked.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Thread(#[from] ThreadError),

    /// A REPL command used wrongly or one the session is not ready for, a script that cannot
    /// be read.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Repl(#[from] ReplError),

    /// Options of one request that contradict each other, whatever the input.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Usage(#[from] UsageError),
}

/// A request whose options contradict each other, whatever its input: the caller's mistake (a
/// bad command line), not the input's ([`ErrorKind::Usage`]).
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum UsageError {
    /// Branch and bound gives one plan, the cheapest, and several were asked for.
    #[error(
        "`--optimal` gives one plan, the cheapest: it cannot be combined with `--plans {plans}`"
    )]
    #[diagnostic(
        code(aerie::usage::optimal_plans),
        help(
            "drop `--plans` for the cheapest plan, or drop `--optimal` for the first plans in JSHOP2's order"
        )
    )]
    OptimalPlans {
        /// The number of plans asked for, as given (`2`, `all`).
        plans: String,
    },

    /// `--domain-order` keeps the domain's order of the parts, a choice only the makespan
    /// objective makes (`aerie mission`, `aerie allocate`).
    #[error(
        "`--domain-order` keeps the domain's order of the parts, which only the makespan objective searches: it cannot be combined with `--objective travel-balance`"
    )]
    #[diagnostic(
        code(aerie::usage::domain_order),
        help(
            "give `--objective makespan` to search the allocation in the domain's order of the parts, or drop `--domain-order`"
        )
    )]
    DomainOrder,
}

/// What kind of failure an error is, for a caller that reports outcomes (the CLI's exit codes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// Unreadable or invalid input, an output that cannot be written, an error while planning.
    Failed,
    /// The input is valid but has no answer: no assembly sequence, a fleet that cannot fly the
    /// mission, no plan.
    NoResult,
    /// A search limit stopped the search before it found an answer.
    Limit,
    /// The request's options contradict each other ([`UsageError`]): no input could answer it.
    Usage,
}

impl From<Diagnostics> for Error {
    fn from(d: Diagnostics) -> Error {
        Error::Jshop2(d)
    }
}

impl From<MissionError> for Error {
    fn from(e: MissionError) -> Error {
        match e {
            MissionError::Jshop2(d) => Error::Jshop2(d),
            e => Error::Mission(e),
        }
    }
}

impl From<ReportError> for Error {
    fn from(e: ReportError) -> Error {
        match e {
            ReportError::Jshop2(d) => Error::Jshop2(d),
            e => Error::Report(e),
        }
    }
}

impl Error {
    /// The JSHOP2 diagnostics this error carries, if it is one.
    pub fn diagnostics(&self) -> Option<&Diagnostics> {
        match self {
            Error::Jshop2(d) => Some(d),
            _ => None,
        }
    }

    /// Whether the input had no answer, a limit stopped the search, or the run failed.
    pub fn kind(&self) -> ErrorKind {
        use crate::allocation::AllocationError::{NeedsPair, TimeLimitInSetup, TooHeavy};
        match self {
            Error::Assembly(e) | Error::Mission(MissionError::Assembly(e)) => match e {
                AssemblyError::NoSequence { .. } => ErrorKind::NoResult,
                AssemblyError::Limit { .. } => ErrorKind::Limit,
                _ => ErrorKind::Failed,
            },
            Error::Allocation(TooHeavy { .. } | NeedsPair { .. })
            | Error::Mission(
                MissionError::Allocation(TooHeavy { .. } | NeedsPair { .. })
                | MissionError::NoPlan { .. }
                | MissionError::BatteryTooSmall { .. },
            ) => ErrorKind::NoResult,
            Error::Mission(MissionError::PlanLimit { .. })
            | Error::Allocation(TimeLimitInSetup { .. })
            | Error::Mission(MissionError::Allocation(TimeLimitInSetup { .. }))
            | Error::Scene(SceneError::Limit(_))
            | Error::Mission(MissionError::Scene(SceneError::Limit(_)))
            | Error::Report(ReportError::Limit { .. }) => ErrorKind::Limit,
            Error::Usage(_) => ErrorKind::Usage,
            _ => ErrorKind::Failed,
        }
    }

    /// The stable code, such as `aerie::scene::no_parts` (of the first error diagnostic for
    /// JSHOP2 diagnostics).
    pub fn code(&self) -> String {
        if let Some(d) = self.diagnostics() {
            let first = d.items.iter().find(|i| i.is_error()).or(d.items.first());
            return first.map_or("aerie::syntax", |i| i.code).to_string();
        }
        miette::Diagnostic::code(self).map_or_else(String::new, |c| c.to_string())
    }

    /// The error drawn for a terminal (`color`: ANSI colours) or a log, 80 columns wide as
    /// miette's own report: code, message, the input's lines under a caret where it has a
    /// place, help.
    pub fn render(&self, color: bool) -> String {
        if let Some(d) = self.diagnostics() {
            return crate::syntax::render(&d.source, &d.items, color);
        }
        let theme = if color {
            GraphicalTheme::unicode()
        } else {
            GraphicalTheme::unicode_nocolor()
        };
        let mut out = String::new();
        let drawn = GraphicalReportHandler::new_themed(theme)
            .with_width(80)
            .render_report(&mut out, &Visible(self));
        if drawn.is_err() {
            // The handler writes into a String, which cannot fail; keep the message regardless.
            out = format!("error: {}\n", crate::syntax::visible(&self.to_string()));
        }
        out
    }
}

/// An error as [`Error::render`] shows it: its message, help and labels with their control
/// characters escaped ([`crate::syntax::visible`]: a name read from a file may hold a NUL or an
/// escape sequence); its source is escaped where it is built ([`shown_source`]).
struct Visible<'a>(&'a Error);

impl fmt::Debug for Visible<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}
impl fmt::Display for Visible<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&crate::syntax::visible(&self.0.to_string()))
    }
}
// No cause chain: every variant is transparent over a stage error, whose message already says
// what its `#[source]` (an OS error) says.
impl std::error::Error for Visible<'_> {}

/// The longest line (bytes) drawn under an error: miette draws whole lines, and panics on a
/// column past 65,535 (a minified JSON file). The message keeps the file, line and column.
const MAX_DRAWN_LINE: usize = 1000;

impl Visible<'_> {
    /// Whether every line miette would draw for the labels of the error (each label's lines
    /// and one either side) is at most [`MAX_DRAWN_LINE`] long.
    fn drawable(&self, src: &dyn SourceCode) -> bool {
        let Some(mut labels) = miette::Diagnostic::labels(self.0) else {
            return true;
        };
        labels.all(|l| {
            src.read_span(l.inner(), 1, 1).is_ok_and(|c| {
                c.data()
                    .split(|b| *b == b'\n')
                    .all(|line| line.len() <= MAX_DRAWN_LINE)
            })
        })
    }
}

impl miette::Diagnostic for Visible<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        miette::Diagnostic::code(self.0)
    }
    fn severity(&self) -> Option<miette::Severity> {
        self.0.severity()
    }
    fn help<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        let help = self.0.help()?.to_string();
        Some(Box::new(crate::syntax::visible(&help).into_owned()))
    }
    fn url<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        self.0.url()
    }
    fn source_code(&self) -> Option<&dyn SourceCode> {
        self.0.source_code().filter(|src| self.drawable(*src))
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        if !self.drawable(self.0.source_code()?) {
            return None;
        }
        let labels = self.0.labels()?.map(|l| {
            let text = l.label().map(|t| crate::syntax::visible(t).into_owned());
            if l.primary() {
                LabeledSpan::new_primary_with_span(text, *l.inner())
            } else {
                LabeledSpan::new_with_span(text, *l.inner())
            }
        });
        Some(Box::new(labels.collect::<Vec<_>>().into_iter()))
    }
}

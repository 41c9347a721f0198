//! Drawing diagnostics: miette's graphical style (`name:line:col`, the source lines with carets
//! under each label, help text), fed an *excerpt* of each file instead of the file itself.
//!
//! The excerpt holds only the lines a diagnostic's labels touch, with one line of context each
//! side; a line longer than [`WINDOW`] bytes is cut to a window of that width around its labels
//! (`…` marks the cut), so a label at column 200,000 of a generated one-line problem is drawn
//! like any other, and the output of one diagnostic is bounded whatever the input. Labels may
//! point into other files than the one rendered against ([`Label::source`]): each file's lines
//! come under their own `name:line:col` header. Control characters (and the invisible
//! characters that reorder or hide text) in source lines, messages, labels and help are drawn
//! as escapes (`\0`, `\r`, `\u{1b}`: [`visible`]), so a file cannot send escape sequences to
//! the terminal and a NUL is not mistaken for a space; columns and carets still count the
//! file's characters. At most [`MAX_SHOWN`] diagnostics are drawn per call (errors first); one
//! line counts the rest.

use super::diagnostic::{Diagnostic, Label, Severity};
use super::source::{Lines, Source};
use crate::input::invisible;
use miette::{
    GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteError, MietteSpanContents,
    SourceCode, SourceSpan, SpanContents,
};
use std::borrow::Cow;
use std::fmt;
use std::sync::Arc;

/// The most diagnostics drawn by one [`render`] call; the rest are counted.
pub const MAX_SHOWN: usize = 20;
/// Source lines longer than this (in bytes) are drawn as a window of this width around the
/// labels.
pub const WINDOW: usize = 100;
const MAX_MESSAGE: usize = 400;
const MAX_LABEL: usize = 160;
const MAX_HELP: usize = 800;

/// Renders diagnostics against their source: at most [`MAX_SHOWN`] of them (errors first, then
/// warnings, each group in source order), then one line `… and N more not shown: E errors,
/// W warnings` (`1 error` for one). `color` selects ANSI colours.
pub fn render(source: &Source, diagnostics: &[Diagnostic], color: bool) -> String {
    let theme = if color {
        GraphicalTheme::unicode()
    } else {
        GraphicalTheme::unicode_nocolor()
    };
    let handler = GraphicalReportHandler::new_themed(theme).with_width(100);
    let lines = Lines::new(&source.text);
    let shown = select(diagnostics);
    let mut out = String::new();
    for &i in &shown {
        let drawn = Drawn::new(source, &lines, &diagnostics[i]);
        // Writing into a String cannot fail, and the excerpt holds every label.
        let _ = handler.render_report(&mut out, &drawn);
    }
    let hidden: Vec<&Diagnostic> = (0..diagnostics.len())
        .filter(|i| shown.binary_search(i).is_err())
        .map(|i| &diagnostics[i])
        .collect();
    if !hidden.is_empty() {
        let count = |s: Severity| hidden.iter().filter(|d| d.severity == s).count();
        let kinds = [
            (Severity::Error, "error"),
            (Severity::Warning, "warning"),
            (Severity::Advice, "note"),
        ];
        let parts: Vec<String> = kinds
            .iter()
            .filter(|(s, _)| count(*s) > 0)
            .map(|(s, what)| crate::output::count(count(*s), what))
            .collect();
        out.push_str(&format!(
            "… and {} more not shown: {}\n",
            hidden.len(),
            parts.join(", ")
        ));
    }
    out
}

/// The indices of the diagnostics to draw, in order: all of them, or the first errors and then
/// the first others up to [`MAX_SHOWN`].
fn select(ds: &[Diagnostic]) -> Vec<usize> {
    if ds.len() <= MAX_SHOWN {
        return (0..ds.len()).collect();
    }
    let mut picked: Vec<usize> = (0..ds.len())
        .filter(|&i| ds[i].is_error())
        .take(MAX_SHOWN)
        .collect();
    let room = MAX_SHOWN - picked.len();
    picked.extend((0..ds.len()).filter(|&i| !ds[i].is_error()).take(room));
    picked.sort_unstable();
    picked
}

/// Whether `c` is drawn as an escape: a control character other than a line break or a tab,
/// or an invisible one that reorders or hides the text around it ([`crate::input::invisible`]).
pub fn hidden(c: char) -> bool {
    (c.is_control() && c != '\n' && c != '\t') || invisible(c)
}

/// `s` with every [`hidden`] character written as Rust writes it in a string literal (`\0`,
/// `\r`, `\u{1b}`, `\u{202e}`): the way a user's text is shown in a diagnostic, visibly and
/// without sending anything to the terminal. Line breaks and tabs stay.
pub fn visible(s: &str) -> Cow<'_, str> {
    if !s.chars().any(hidden) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        push_visible(&mut out, c);
    }
    Cow::Owned(out)
}

/// Appends `c` to `out`, escaped if [`hidden`]; returns the number of characters written.
fn push_visible(out: &mut String, c: char) -> usize {
    if !hidden(c) {
        out.push(c);
        return 1;
    }
    let before = out.len();
    out.extend(c.escape_debug());
    out.len() - before // an escape is ASCII: bytes are characters
}

/// `s`, cut to at most `max` bytes (at a character boundary) with `…` when cut.
fn clip(s: &str, max: usize) -> String {
    if s.len() <= max {
        return s.to_string();
    }
    let mut end = max;
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}…", &s[..end])
}

/// One diagnostic ready for miette: its texts clipped, its labels moved into its excerpt.
struct Drawn<'a> {
    diag: &'a Diagnostic,
    message: String,
    help: Option<String>,
    labels: Vec<(SourceSpan, Option<String>)>,
    excerpt: Excerpt,
}

impl<'a> Drawn<'a> {
    fn new(source: &Source, lines: &Lines<'_>, diag: &'a Diagnostic) -> Self {
        let (excerpt, spans) = Excerpt::build(source, lines, &diag.labels);
        let labels = diag
            .labels
            .iter()
            .zip(spans)
            .map(|(l, span)| {
                let text =
                    (!l.message.is_empty()).then(|| visible(&clip(&l.message, MAX_LABEL)).into());
                (span, text)
            })
            .collect();
        // Without a label nothing would say which file it is about.
        let message = if diag.labels.is_empty() && !diag.message.contains(&source.name) {
            format!("{}: {}", source.name, diag.message)
        } else {
            diag.message.clone()
        };
        Drawn {
            diag,
            message: visible(&clip(&message, MAX_MESSAGE)).into(),
            help: diag
                .help
                .as_deref()
                .map(|h| visible(&clip(h, MAX_HELP)).into()),
            labels,
            excerpt,
        }
    }
}

impl fmt::Debug for Drawn<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}
impl fmt::Display for Drawn<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}
impl std::error::Error for Drawn<'_> {}

impl miette::Diagnostic for Drawn<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        Some(Box::new(self.diag.code))
    }
    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.diag.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
            Severity::Advice => miette::Severity::Advice,
        })
    }
    fn help<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        if self.labels.is_empty() {
            return None;
        }
        Some(Box::new(self.labels.iter().enumerate().map(
            |(i, (span, text))| {
                if i == 0 {
                    LabeledSpan::new_primary_with_span(text.clone(), *span)
                } else {
                    LabeledSpan::new_with_span(text.clone(), *span)
                }
            },
        )))
    }
    fn source_code(&self) -> Option<&dyn SourceCode> {
        Some(&self.excerpt)
    }
}

/// The lines of one or more files a diagnostic shows, as one text, in groups of consecutive
/// lines of one file drawn with the same window.
#[derive(Default)]
struct Excerpt {
    text: String,
    groups: Vec<Group>,
}

struct Group {
    name: String,
    rows: Vec<Row>,
}

/// One drawn line: `text[start..end]` (ending in `\n`), line `line` (0-based) of its file,
/// showing that line from character column `col0` (0-based) at offset `text_start` (after a
/// `…` when the window cuts the line's start). `escapes` lists, for each character drawn as an
/// escape, its offset in `text` and the characters the escape adds, so that a column counts
/// the file's characters.
struct Row {
    start: usize,
    end: usize,
    line: usize,
    col0: usize,
    text_start: usize,
    escapes: Vec<(usize, usize)>,
}

/// A label placed in its file: line, byte columns within the line (clipped to the line).
#[derive(Clone, Copy)]
struct Placed {
    label: usize,
    line: usize,
    b0: usize,
    b1: usize,
}

impl Excerpt {
    /// The excerpt for `labels` and the excerpt span of each label.
    fn build(source: &Source, lines: &Lines<'_>, labels: &[Label]) -> (Excerpt, Vec<SourceSpan>) {
        let mut ex = Excerpt::default();
        let mut spans = vec![SourceSpan::from(0..0); labels.len()];
        // The files in order of first appearance, the rendered one first.
        let mut files: Vec<Option<&Arc<Source>>> = vec![None];
        for l in labels {
            let key = l.source.as_ref().filter(|s| !same(s, source));
            if !files.iter().any(|f| same_key(*f, key)) {
                files.push(key);
            }
        }
        for file in files {
            let mine: Vec<usize> = (0..labels.len())
                .filter(|&i| same_key(labels[i].source.as_ref().filter(|s| !same(s, source)), file))
                .collect();
            if mine.is_empty() {
                continue;
            }
            let (src, other_lines) = match file {
                None => (source, None),
                Some(s) => (&**s, Some(Lines::new(&s.text))),
            };
            let lines = other_lines.as_ref().unwrap_or(lines);
            let placed: Vec<Placed> = mine
                .iter()
                .map(|&i| {
                    let span = labels[i].span;
                    let start = lines.clamp(span.start);
                    let line = lines.line_of(start);
                    let line_start = lines.start(line);
                    let len = lines.line(line).len();
                    let b0 = start.saturating_sub(line_start).min(len);
                    let end = lines.clamp(span.end.max(start));
                    let b1 = end.saturating_sub(line_start).clamp(b0, len);
                    Placed {
                        label: i,
                        line,
                        b0,
                        b1,
                    }
                })
                .collect();
            ex.add_file(&src.name, lines, placed, &mut spans);
        }
        (ex, spans)
    }

    fn add_file(
        &mut self,
        name: &str,
        lines: &Lines<'_>,
        mut placed: Vec<Placed>,
        spans: &mut [SourceSpan],
    ) {
        placed.sort_by_key(|p| (p.line, p.b0));
        // Runs of consecutive lines: each label's line with one line of context each side.
        // The empty "line" after a final line break is context for no one.
        let mut last = lines.count() - 1;
        if last > 0 && lines.line(last).is_empty() {
            last -= 1;
        }
        let mut runs: Vec<(usize, usize, Vec<Placed>)> = Vec::new();
        for p in placed {
            let (lo, hi) = (p.line.saturating_sub(1), (p.line + 1).min(last).max(p.line));
            match runs.last_mut() {
                // A gap of one line is drawn rather than cut.
                Some(run) if lo <= run.1 + 2 => {
                    run.1 = run.1.max(hi);
                    run.2.push(p);
                }
                _ => runs.push((lo, hi, vec![p])),
            }
        }
        for (lo, hi, labels) in runs {
            let long = (lo..=hi).any(|l| lines.line(l).len() > WINDOW);
            if !long {
                self.add_group(name, lines, lo..=hi, (0, usize::MAX), &labels, spans);
                continue;
            }
            let mut labels = labels;
            labels.sort_by_key(|p| p.b0);
            for cluster in clusters(&labels) {
                let from = cluster.iter().map(|p| p.b0).min().unwrap_or(0);
                let to = cluster.iter().map(|p| p.b1).max().unwrap_or(0);
                let margin = WINDOW.saturating_sub(to - from) / 2;
                let w0 = from.saturating_sub(margin.max(10));
                self.add_group(name, lines, lo..=hi, (w0, w0 + WINDOW), cluster, spans);
            }
        }
    }

    /// One group: lines `range` of the file, each cut to bytes `window` of its line.
    fn add_group(
        &mut self,
        name: &str,
        lines: &Lines<'_>,
        range: std::ops::RangeInclusive<usize>,
        window: (usize, usize),
        labels: &[Placed],
        spans: &mut [SourceSpan],
    ) {
        let mut rows = Vec::new();
        for line in range {
            let text = lines.line(line);
            let w0 = floor_boundary(text, window.0);
            let w1 = floor_boundary(text, window.1.min(text.len())).max(w0);
            let start = self.text.len();
            if w0 > 0 {
                self.text.push('…');
            }
            let text_start = self.text.len();
            let here: Vec<&Placed> = labels.iter().filter(|p| p.line == line).collect();
            let mut marks: Vec<(usize, usize, usize)> = Vec::new(); // (label, b0, b1) in window
            for p in &here {
                let b0 = p.b0.clamp(w0, w1);
                marks.push((p.label, b0, p.b1.clamp(b0, w1)));
            }
            let mut placed = vec![(0usize, 0usize); marks.len()];
            let mut escapes = Vec::new();
            for (i, c) in text[w0..w1].char_indices() {
                let at = w0 + i;
                for (k, m) in marks.iter().enumerate() {
                    if m.1 == at {
                        placed[k].0 = self.text.len();
                    }
                    if m.2 == at {
                        placed[k].1 = self.text.len();
                    }
                }
                let at = self.text.len();
                let drawn = push_visible(&mut self.text, c);
                if drawn > 1 {
                    escapes.push((at, drawn - 1));
                }
            }
            for (k, m) in marks.iter().enumerate() {
                if m.1 == w1 {
                    placed[k].0 = self.text.len();
                }
                if m.2 == w1 {
                    placed[k].1 = self.text.len();
                }
                spans[m.0] = SourceSpan::from(placed[k].0..placed[k].1);
            }
            if w1 < text.len() {
                self.text.push('…');
            }
            self.text.push('\n');
            rows.push(Row {
                start,
                end: self.text.len(),
                line,
                col0: text[..w0].chars().count(),
                text_start,
                escapes,
            });
        }
        self.groups.push(Group {
            name: name.to_string(),
            rows,
        });
    }
}

/// Labels (sorted by start) in clusters that fit one window.
fn clusters(labels: &[Placed]) -> Vec<&[Placed]> {
    let mut out = Vec::new();
    let mut first = 0;
    for i in 1..=labels.len() {
        let ends = i == labels.len() || labels[i].b1 > labels[first].b0 + WINDOW * 3 / 4;
        if ends {
            out.push(&labels[first..i]);
            first = i;
        }
    }
    out
}

fn floor_boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn same(a: &Arc<Source>, b: &Source) -> bool {
    std::ptr::eq(&**a, b) || (a.name == b.name && a.text.len() == b.text.len() && a.text == b.text)
}

fn same_key(a: Option<&Arc<Source>>, b: Option<&Arc<Source>>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => Arc::ptr_eq(a, b) || (a.name == b.name && a.text == b.text),
        _ => false,
    }
}

impl SourceCode for Excerpt {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        before: usize,
        after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let (off, end) = (span.offset(), span.offset() + span.len());
        let group = self
            .groups
            .iter()
            .find(|g| g.rows[0].start <= off && end <= g.rows[g.rows.len() - 1].end)
            .ok_or(MietteError::OutOfBounds)?;
        let rows = &group.rows;
        let row_of = |at: usize| rows.iter().rposition(|r| r.start <= at).unwrap_or(0);
        let i = row_of(off);
        let j = row_of(end.saturating_sub(1).max(off));
        let (lo, hi) = (i.saturating_sub(before), (j + after).min(rows.len() - 1));
        let column = if before == 0 {
            let r = &rows[i];
            let drawn = self.text[r.text_start.min(off)..off].chars().count();
            let added: usize = r.escapes.iter().filter(|e| e.0 < off).map(|e| e.1).sum();
            r.col0 + drawn - added
        } else {
            0
        };
        let (from, to) = (rows[lo].start, rows[hi].end);
        Ok(Box::new(MietteSpanContents::new_named(
            group.name.clone(),
            &self.text.as_bytes()[from..to],
            SourceSpan::from(from..to),
            rows[lo].line,
            column,
            // miette merges two labels' contexts when this count reaches the second one's
            // line: every context of one group is merged, contexts of two groups never are
            // (the merged span would cross groups, which `read_span` refuses).
            rows.len() - lo,
        )))
    }
}

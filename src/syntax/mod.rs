//! The JSHOP2 reader: lexer and parser (nom), syntax tree, diagnostics, pretty-printer.
//!
//! ```
//! use aerie::syntax::{Source, parse_domain};
//! let src = Source::new("d.jshop", "(defdomain d ((:operator (!a ?x) () () ((done ?x)))))");
//! let domain = parse_domain(&src).unwrap();
//! assert_eq!(domain.name.name, "d");
//! ```

pub mod ast;
pub mod check;
mod diagnostic;
pub mod files;
pub mod lexer;
mod parser;
pub mod print;
mod render;
mod source;

pub use diagnostic::{Diagnostic, Diagnostics, Label, Severity};
pub use parser::{MAX_DEPTH, MAX_TERM_DEPTH};
pub use render::{MAX_SHOWN, WINDOW, hidden, render, visible};
pub use source::{Lines, Source};

/// The result of reading one file: the tree (when there is no error) and every diagnostic,
/// errors and warnings, in source order.
#[derive(Clone, Debug)]
pub struct Parsed {
    pub file: Option<ast::File>,
    pub diagnostics: Vec<Diagnostic>,
}

impl Parsed {
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// Reads a domain or problem file: the first `defdomain` or `defproblem` form in it.
pub fn parse(source: &Source) -> Parsed {
    let (file, diagnostics) = parser::parse_file(&source.text);
    Parsed { file, diagnostics }
}

/// Reads a domain; any error (or a problem file) gives every diagnostic. Warnings of a
/// successful read are dropped: use [`parse`] to see them.
pub fn parse_domain(source: &Source) -> Result<ast::DomainAst, Diagnostics> {
    match read(source)? {
        (ast::File::Domain(d), _) => Ok(d),
        (ast::File::Problem(p), diags) => Err(wrong_kind(source, diags, p.span, "domain")),
    }
}

/// Reads a problem; see [`parse_domain`].
pub fn parse_problem(source: &Source) -> Result<ast::ProblemAst, Diagnostics> {
    match read(source)? {
        (ast::File::Problem(p), _) => Ok(p),
        (ast::File::Domain(d), diags) => Err(wrong_kind(source, diags, d.span, "problem")),
    }
}

/// Reads a problem as [`parse_problem`] does, but gives every atom of an initial state to
/// `fact` (with the index of its problem part) as soon as it is read instead of keeping it: the
/// returned tree's states are empty. The tree of an atom takes many times the memory of its
/// text, so a reader that turns a state of millions of atoms into its own form (the planner's
/// `Problem::parse`) keeps one at a time. After an error, the atoms given so far mean nothing.
pub fn parse_problem_with(
    source: &Source,
    fact: &mut dyn FnMut(usize, ast::Atom),
) -> Result<ast::ProblemAst, Diagnostics> {
    let (file, diagnostics) = parser::parse_file_with(&source.text, Some(fact));
    match checked(source, Parsed { file, diagnostics })? {
        (ast::File::Problem(p), _) => Ok(p),
        (ast::File::Domain(d), diags) => Err(wrong_kind(source, diags, d.span, "problem")),
    }
}

fn read(source: &Source) -> Result<(ast::File, Vec<Diagnostic>), Diagnostics> {
    checked(source, parse(source))
}

fn checked(source: &Source, parsed: Parsed) -> Result<(ast::File, Vec<Diagnostic>), Diagnostics> {
    let Parsed { file, diagnostics } = parsed;
    file.map(|f| (f, diagnostics.clone()))
        .ok_or_else(|| Diagnostics::new(source.clone(), diagnostics))
}

fn wrong_kind(
    source: &Source,
    mut diags: Vec<Diagnostic>,
    span: ast::Span,
    want: &str,
) -> Diagnostics {
    let found = if want == "domain" {
        "problem"
    } else {
        "domain"
    };
    diags.insert(
        0,
        Diagnostic::error(
            "aerie::syntax::wrong_file_kind",
            format!("expected a {want} file, found a {found}"),
        )
        .with_label(
            ast::Span::new(span.start, span.start + 1),
            format!("this {found} starts here"),
        ),
    );
    Diagnostics::new(source.clone(), diags)
}

//! A session: the domain as edited, the problem, the current state with its undo stack, the
//! last search (for `:tree` and `:why`) and a decomposition being stepped by hand. Reading
//! and editing live here; the commands are in [`super::commands`].

use super::error::ReplError;
use super::input;
use crate::htn::{
    Domain, Names, Net, PlanError, Planner, Problem, Show, Solution, State, Step, Symbols, Term,
    ground_terms,
};
use crate::output::count;
use crate::syntax::lexer::{Lexer, Tok};
use crate::syntax::{self, Diagnostics, Source, ast, print};
use crate::temporal::mtp::Mtp;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Prints a line on standard output (a closed pipe is not an error of the session), its
/// control characters escaped (`\0`, `\u{1b}`: [`crate::syntax::visible`]): what the session
/// prints quotes what was typed or read, which must neither reach the terminal as control codes
/// nor look like a space.
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let line = format!($($t)*);
        let _ = writeln!(std::io::stdout(), "{}", $crate::syntax::visible(&line));
    }};
}
pub(crate) use say;

/// The loaded domain and problem and the current state.
pub struct World {
    pub ast: ast::DomainAst,
    pub domain: Domain,
    pub domain_path: Option<PathBuf>,
    pub edited: bool,
    /// The problem's text and file (`None`: no problem yet).
    pub problem_src: Option<(Source, Option<PathBuf>)>,
    /// The problem lowered against the domain; without one, an empty problem whose symbols
    /// name the atoms typed into the state.
    pub problem: Problem,
    pub state: State,
    /// Multi-Timeline Preprocessing applied by `:mtp` (problems are transformed as they are read).
    pub mtp: Option<Mtp>,
}

impl World {
    /// The files the session read (outputs never go over them).
    pub fn files(&self) -> Vec<&Path> {
        let problem = self.problem_src.as_ref().and_then(|(_, p)| p.as_deref());
        self.domain_path
            .as_deref()
            .into_iter()
            .chain(problem)
            .collect()
    }
}

/// One change of the state that `:undo` reverts.
pub enum Undo {
    /// Atoms typed or an operator applied by hand: the state's mark before.
    State { mark: usize, what: String },
    /// A step of `:step`: the mark, the network and the number of plan steps before.
    Step {
        mark: usize,
        net: Net,
        steps: usize,
        what: String,
    },
}

/// A decomposition being steered by hand (`:step`).
pub struct Stepping {
    pub net: Net,
    pub steps: Vec<Step>,
}

/// What `:plan` left behind.
pub struct Last {
    pub solution: Solution,
    /// The problem as planned (from the state of that moment).
    pub problem: Problem,
}

pub enum Flow {
    Continue,
    Quit,
}

pub struct Session {
    pub world: Option<World>,
    pub undo: Vec<Undo>,
    pub stepping: Option<Stepping>,
    pub last: Option<Last>,
    pub trace: bool,
    /// Set by Ctrl-C while a search runs.
    pub cancel: Arc<AtomicBool>,
    /// Entries read so far (names the sources of typed text: `input:3`).
    pub inputs: usize,
    /// Whether any entry failed (the exit code of a script).
    pub failed: bool,
}

impl Default for Session {
    fn default() -> Self {
        Self::new()
    }
}

/// Why an entry failed: the REPL's own refusal ([`ReplError`]: a command used wrongly, or one
/// the session is not ready for) or a stage's error, drawn with its code and help as `aerie`
/// draws it ([`crate::Error::render`]).
#[derive(Debug)]
pub struct Failed(pub Box<crate::Error>);

impl<E: Into<crate::Error>> From<E> for Failed {
    fn from(e: E) -> Self {
        Failed(Box::new(e.into()))
    }
}

pub type Done = Result<(), Failed>;

pub(super) fn empty_problem(d: &Domain) -> Problem {
    Problem {
        name: "(none)".into(),
        domain: d.name.clone(),
        symbols: d.symbols.clone(),
        functions: d.functions.clone(),
        domain_name: d.name.clone(),
        parts: Vec::new(),
        source: Source::new("(none)", ""),
    }
}

/// The key two domain elements share when one replaces the other: kind and printed head.
fn head_key(e: &ast::Element) -> String {
    let (kind, name, args) = match e {
        ast::Element::Operator(o) => ("operator", &o.head.name.name, &o.head.args),
        ast::Element::Method(m) => ("method", &m.head.name.name, &m.head.args),
        ast::Element::Axiom(a) => return format!("axiom {}", print::atom(&a.head)),
    };
    let args: Vec<String> = args.iter().map(print::term).collect();
    format!(
        "{kind} ({name}{}{})",
        if args.is_empty() { "" } else { " " },
        args.join(" ")
    )
}

/// Copies `old`'s atoms into a state over `to`'s symbols (names are kept, numbers change).
fn remap_state(old: &State, from: &Symbols, to: &mut Symbols) -> State {
    fn term(t: &Term, from: &Symbols, to: &mut Symbols) -> Term {
        match t {
            Term::Sym(s) => Term::Sym(to.intern(from.name(*s))),
            Term::List(l) => Term::list(
                l.items().iter().map(|x| term(x, from, to)).collect(),
                term(&l.tail, from, to),
            ),
            other => other.clone(),
        }
    }
    let mut s = State::new();
    for (p, args) in old.atoms() {
        let args: Vec<Term> = args.iter().map(|a| term(a, from, to)).collect();
        s.add(to.intern(from.name(p)), &args);
    }
    s.commit();
    s
}

/// A planner error about an entry typed as `text` (a query, atoms, an operator instance),
/// drawn against the entry, labelled whole: the error's span is in the text the entry was
/// read in ([`input`] wraps it), or in the domain when an axiom failed, not in the entry.
pub(super) fn entry_error(e: &PlanError, names: Names<'_>, name: &str, text: &str) -> Failed {
    let mut d = e.diagnostic(Some(names), "here");
    d.labels.clear();
    let d = d.with_label(ast::Span::new(0, text.len()), "in this input");
    Diagnostics::new(Source::new(name, text), vec![d]).into()
}

/// `2 operators, 1 method, 0 axioms`.
pub fn contents(d: &Domain) -> String {
    format!(
        "{}, {}, {}",
        count(d.operators.len(), "operator"),
        count(d.methods.len(), "method"),
        count(d.axioms.len(), "axiom")
    )
}

/// `(pred args...)` of a stored atom.
pub fn atom_text(pred: &str, args: &[Term], names: Names<'_>) -> String {
    let mut s = format!("({pred}");
    for a in args {
        s.push(' ');
        s.push_str(&Show(a, names).to_string());
    }
    s.push(')');
    s
}

/// Whether `text` starts with `(defproblem` (comments and blanks aside).
fn starts_as_problem(text: &str) -> bool {
    let mut lexer = Lexer::new(text);
    lexer.next_token().tok == Tok::LParen
        && lexer.next_token().tok == Tok::Reserved(syntax::lexer::Reserved::Defproblem)
}

impl Session {
    pub fn new() -> Self {
        Session {
            world: None,
            undo: Vec::new(),
            stepping: None,
            last: None,
            trace: false,
            cancel: Arc::new(AtomicBool::new(false)),
            inputs: 0,
            failed: false,
        }
    }

    pub fn world(&self) -> Result<&World, Failed> {
        self.world.as_ref().ok_or(ReplError::NoDomain.into())
    }

    pub fn world_mut(&mut self) -> Result<&mut World, Failed> {
        self.world.as_mut().ok_or(ReplError::NoDomain.into())
    }

    /// Prints diagnostics and marks the entry as failed.
    pub fn diagnostics(&mut self, d: &Diagnostics) {
        say!("{}", d.render().trim_end());
        if d.has_errors() {
            self.failed = true;
        }
    }

    /// Evaluates one complete entry.
    pub fn eval(&mut self, entry: &str) -> Flow {
        self.inputs += 1;
        let name = format!("input#{}", self.inputs);
        let text = entry.trim();
        let result = if let Some(n) = input::command_word(text) {
            let (cmd, rest) = text.split_at(n);
            if matches!(cmd.trim(), ":quit" | ":q" | ":exit") {
                return Flow::Quit;
            }
            self.command(cmd, rest.trim(), &name)
        } else if text.starts_with('(') {
            self.form(&name, text)
        } else {
            Err(ReplError::NotAnEntry {
                entry: input::excerpt(text.lines().next().unwrap_or("")).into_owned(),
            }
            .into())
        };
        if let Err(failed) = result {
            self.fail(failed);
        }
        Flow::Continue
    }

    /// Prints why an entry failed and marks it as failed.
    pub fn fail(&mut self, failed: Failed) {
        say!("{}", failed.0.render(false).trim_end());
        self.failed = true;
    }

    /// A typed form: a domain, a problem, domain elements or atoms for the state.
    fn form(&mut self, name: &str, text: &str) -> Done {
        let mut lexer = Lexer::new(text);
        lexer.next_token();
        let src = Source::new(name, text);
        match lexer.next_token().tok {
            Tok::Reserved(syntax::lexer::Reserved::Defdomain) => self.read_domain(&src, None),
            Tok::Reserved(syntax::lexer::Reserved::Defproblem) => self.read_problem(&src, None),
            Tok::Colon(_) | Tok::Error(syntax::lexer::LexError::ColonWord) => {
                match input::elements(name, text) {
                    Ok(els) => self.add_elements(els),
                    Err(d) => {
                        self.diagnostics(&d);
                        Ok(())
                    }
                }
            }
            _ => self.add_atoms(name, text),
        }
    }

    /// Reads a domain (a file or typed text) and makes it current.
    pub fn read_domain(&mut self, src: &Source, path: Option<&Path>) -> Done {
        let parsed = syntax::parse_domain(src).and_then(|a| Ok((Domain::parse(src)?, a)));
        let (domain, ast) = match parsed {
            Ok(x) => x,
            Err(d) => {
                self.diagnostics(&d);
                return Ok(());
            }
        };
        say!("domain {}: {}", domain.name, contents(&domain));
        let old = self.world.take();
        let problem = empty_problem(&domain);
        let mut w = World {
            ast,
            domain,
            domain_path: path.map(Path::to_path_buf),
            edited: false,
            problem_src: None,
            problem,
            state: State::new(),
            mtp: None,
        };
        if let Some(old) = old {
            w.problem_src = old.problem_src.clone();
            self.relower_problem(&mut w, &old);
        }
        self.world = Some(w);
        self.reset_history();
        Ok(())
    }

    /// After the domain changed: the problem lowered again, the current state carried over.
    pub(super) fn relower_problem(&mut self, w: &mut World, old: &World) {
        if let Some((src, _)) = &w.problem_src {
            match crate::temporal::read::problem(src, &w.domain, w.mtp.as_ref()) {
                Ok(p) => w.problem = p,
                Err(d) => {
                    self.diagnostics(&d);
                    say!("the problem does not fit the edited domain: it was dropped");
                    w.problem_src = None;
                }
            }
        }
        w.state = remap_state(&old.state, &old.problem.symbols, &mut w.problem.symbols);
    }

    /// Reads a problem against the current domain; its first part's state becomes current.
    pub fn read_problem(&mut self, src: &Source, path: Option<&Path>) -> Done {
        let w = self.world_mut()?;
        match crate::temporal::read::problem(src, &w.domain, w.mtp.as_ref()) {
            Ok(p) => {
                w.state = match p.parts.first() {
                    Some(part) => Planner::initial_state(part),
                    None => State::new(),
                };
                say!(
                    "problem {}: {}, {} in the state",
                    p.name,
                    count(p.parts.len(), "part"),
                    count(w.state.len(), "atom")
                );
                w.problem = p;
                w.problem_src = Some((src.clone(), path.map(Path::to_path_buf)));
                self.reset_history();
            }
            Err(d) => self.diagnostics(&d),
        }
        Ok(())
    }

    pub(super) fn reset_history(&mut self) {
        self.undo.clear();
        self.stepping = None;
        self.last = None;
    }

    /// Adds or replaces operators, methods and axioms; a domain named `repl` is made if none.
    fn add_elements(&mut self, els: Vec<ast::Element>) -> Done {
        let (mut ast, old) = match self.world.take() {
            Some(w) => (w.ast.clone(), Some(w)),
            None => {
                let name = ast::Name {
                    name: "repl".into(),
                    span: ast::Span::new(0, 0),
                };
                let span = ast::Span::new(0, 0);
                let elements = Vec::new();
                (
                    ast::DomainAst {
                        name,
                        elements,
                        span,
                    },
                    None,
                )
            }
        };
        for el in els {
            let key = head_key(&el);
            match ast.elements.iter().position(|e| head_key(e) == key) {
                Some(i) => {
                    ast.elements[i] = el;
                    say!("replaced the {key}");
                }
                None => {
                    ast.elements.push(el);
                    say!("added the {key}");
                }
            }
        }
        let src = Source::new(
            format!("{} (as edited)", ast.name.name),
            print::domain(&ast),
        );
        let domain = match Domain::parse(&src) {
            Ok(d) => d,
            Err(d) => {
                self.world = old;
                self.diagnostics(&d);
                say!("the domain is unchanged");
                return Ok(());
            }
        };
        let mut w = World {
            problem: empty_problem(&domain),
            ast,
            domain,
            domain_path: old.as_ref().and_then(|o| o.domain_path.clone()),
            edited: true,
            problem_src: old.as_ref().and_then(|o| o.problem_src.clone()),
            state: State::new(),
            mtp: old.as_ref().and_then(|o| o.mtp.clone()),
        };
        if let Some(old) = &old {
            self.relower_problem(&mut w, old);
        }
        self.world = Some(w);
        self.reset_history();
        Ok(())
    }

    /// Adds typed atoms to the current state (one undo step).
    fn add_atoms(&mut self, name: &str, text: &str) -> Done {
        let w = self.world_mut()?;
        let atoms = match input::atoms(name, text, &w.domain.name) {
            Ok(a) => a,
            Err(d) => {
                self.diagnostics(&d);
                return Ok(());
            }
        };
        let mark = w.state.mark();
        let mut added = Vec::new();
        for a in &atoms {
            let p = match a {
                ast::Atom::Pred(p) => p,
                ast::Atom::Var(v) => {
                    w.state.undo(mark);
                    let var = input::excerpt(&v.name).into_owned();
                    return Err(ReplError::VariableAtom { var }.into());
                }
            };
            let args = match ground_terms(&p.args, &mut w.problem, p.span) {
                Ok(a) => a,
                Err(e) => {
                    w.state.undo(mark);
                    return Err(entry_error(&e, w.problem.names(), name, text));
                }
            };
            let known = w.domain.symbols.get(&p.pred.name).is_some();
            let pred = w.problem.symbols.intern(&p.pred.name);
            let shown = atom_text(&p.pred.name, &args, w.problem.names());
            if w.state.add(pred, &args) {
                added.push(shown);
                if !known {
                    say!("note: the domain never mentions `{}`", p.pred.name);
                }
            } else {
                say!("{shown} is already in the state");
            }
        }
        if !added.is_empty() {
            let what = format!("added {}", input::excerpt(&added.join(" ")));
            say!("{what}");
            self.undo.push(Undo::State { mark, what });
        }
        Ok(())
    }

    /// `:load FILE`: a domain or a problem, by what the file holds.
    /// Whether `path` starts as a problem (`(defproblem`); `false` for a domain or a file that
    /// does not read (the error comes when it is loaded).
    pub fn is_problem_file(path: &Path) -> bool {
        Source::read(path).is_ok_and(|src| starts_as_problem(&src.text))
    }

    pub fn load(&mut self, path: &Path) -> Done {
        let src = match Source::read(path) {
            Ok(src) => src,
            Err(d) => {
                // drawn as `aerie check` draws a file it cannot read: code and message
                let unread = Source::new(path.display().to_string(), "");
                return Err(crate::Error::from(Diagnostics::new(unread, vec![d])).into());
            }
        };
        let is_problem = matches!(syntax::parse(&src).file, Some(ast::File::Problem(_)));
        if is_problem && self.world.is_none() {
            let file = path.display().to_string();
            return Err(ReplError::ProblemFirst { file }.into());
        }
        if is_problem {
            self.read_problem(&src, Some(path))
        } else {
            self.read_domain(&src, Some(path))
        }
    }

    /// `:reload`: the domain and problem files read again (edits and state changes dropped).
    pub fn reload(&mut self) -> Done {
        let w = self.world()?;
        let dpath = w.domain_path.clone();
        let ppath = w.problem_src.as_ref().and_then(|(_, p)| p.clone());
        let Some(dpath) = dpath else {
            return Err(ReplError::NotFromFile.into());
        };
        self.world = None;
        self.load(&dpath)?;
        if let Some(p) = ppath {
            self.load(&p)?;
        }
        Ok(())
    }

    /// `:save FILE`: the domain as edited, in canonical form (never over a loaded file: the
    /// canonical form has no comments).
    pub fn save(&mut self, path: &Path) -> Done {
        let w = self.world()?;
        let text = print::domain(&w.ast);
        crate::output::write_atomic(path, text.as_bytes(), &w.files())
            .map_err(crate::Error::from)?;
        say!(
            "saved the domain {} ({} elements) to {}",
            w.domain.name,
            w.ast.elements.len(),
            path.display()
        );
        Ok(())
    }

    /// Words for completion: the commands, then task, operator and predicate names.
    pub fn words(&self) -> Vec<String> {
        let mut out: Vec<String> = super::commands::COMMANDS
            .iter()
            .map(|(c, _)| c.split_whitespace().next().unwrap_or(c).to_string())
            .collect();
        if let Some(w) = &self.world {
            let s = &w.problem.symbols;
            out.extend((0..s.len()).map(|i| s.name(crate::htn::Sym(i as u32)).to_string()));
        }
        out.sort();
        out.dedup();
        out
    }
}

//! What JSHOP2 would not compile or would silently ignore: domain and problem names that are
//! not Java identifiers (JSHOP2 makes a Java class of each), the two sharing one name
//! (the problem's class file replaces the domain's), and `:unordered` at the top of a method's
//! task list (JSHOP2 runs those subtasks in order: `tests/domains/unordered`).

use crate::syntax::ast::*;
use crate::syntax::diagnostic::Diagnostic;

/// Java's reserved words and literals (JLS §3.9, §3.10), which no class may be named.
const JAVA_RESERVED: &[&str] = &[
    "abstract",
    "assert",
    "boolean",
    "break",
    "byte",
    "case",
    "catch",
    "char",
    "class",
    "const",
    "continue",
    "default",
    "do",
    "double",
    "else",
    "enum",
    "extends",
    "false",
    "final",
    "finally",
    "float",
    "for",
    "goto",
    "if",
    "implements",
    "import",
    "instanceof",
    "int",
    "interface",
    "long",
    "native",
    "new",
    "null",
    "package",
    "private",
    "protected",
    "public",
    "return",
    "short",
    "static",
    "strictfp",
    "super",
    "switch",
    "synchronized",
    "this",
    "throw",
    "throws",
    "transient",
    "true",
    "try",
    "void",
    "volatile",
    "while",
    "_",
];

/// Whether JSHOP2 can make a Java class of `name` (already lower-cased, as JSHOP2 does).
pub fn is_java_class_name(name: &str) -> bool {
    let mut chars = name.chars();
    let first_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_' || c == '$');
    first_ok
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '$')
        && !JAVA_RESERVED.contains(&name)
}

/// A name JSHOP2 can compile, close to `name`: `-`, `?`, `!` become `_`, a reserved word gets
/// a trailing `_` (a name JSHOP2 compiles is kept as it is).
pub fn java_name_like(name: &str) -> String {
    if is_java_class_name(name) {
        return name.to_string();
    }
    let mut s: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if JAVA_RESERVED.contains(&s.as_str()) {
        s.push('_');
    }
    s
}

/// Warns when the domain or problem `name` (`kind`) is not a Java identifier.
pub fn java_name(name: &Name, kind: &str, out: &mut Vec<Diagnostic>) {
    if is_java_class_name(&name.name) {
        return;
    }
    let why = if JAVA_RESERVED.contains(&name.name.as_str()) {
        "a reserved word of Java"
    } else {
        "not a Java identifier"
    };
    out.push(
        Diagnostic::warning(
            "aerie::check::not_a_java_name",
            format!(
                "JSHOP2 cannot compile a {kind} named `{}`: its compiler makes a Java class of \
                 the name, and this is {why}",
                name.name
            ),
        )
        .with_label(name.span, "not a Java class name")
        .with_help(format!(
            "Aerie reads it, but for JSHOP2 use letters, digits and `_` only, such as `{}`",
            java_name_like(&name.name)
        )),
    );
}

/// Warns when a problem has its domain's name: JSHOP2 writes both as `<name>.java`.
pub fn same_name(p: &ProblemAst, d: &DomainAst, out: &mut Vec<Diagnostic>) {
    if p.name.name == d.name.name {
        out.push(
            Diagnostic::warning(
                "aerie::check::problem_named_as_domain",
                format!(
                    "the problem has its domain's name `{}`: JSHOP2 writes both as `{}.java`, \
                     the problem's over the domain's",
                    p.name.name, p.name.name
                ),
            )
            .with_label(p.name.span, "the domain's name")
            .with_help("give the problem a name of its own"),
        );
    }
}

/// Warns about `(:unordered A B ...)` as the whole task list of a method branch: JSHOP2 keeps
/// the reduced task's `ordered` flag, so the subtasks run in the written order.
pub fn ignored_unordered(m: &Method, out: &mut Vec<Diagnostic>) {
    for b in &m.branches {
        let TaskList::List {
            unordered: true,
            items,
            span,
        } = &b.tasks
        else {
            continue;
        };
        if items.len() < 2 {
            continue;
        }
        out.push(
            Diagnostic::warning(
                "aerie::check::ignored_unordered",
                format!(
                    "JSHOP2 ignores `:unordered` at the top of a method's task list: the {} \
                     subtasks of `{}` run in the written order",
                    items.len(),
                    m.head.name.name
                ),
            )
            .with_label(
                Span::new(span.start, span.start + 1),
                "`(:unordered` here is ignored",
            )
            .with_help(
                "Aerie does as JSHOP2 does; to let them run in any order, nest the list: \
                 `((:unordered (!a) (!b)))`, or drop `:unordered` to say they are ordered",
            ),
        );
    }
}

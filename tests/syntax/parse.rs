//! The reader on small inputs: what it accepts (and the trees it builds), what it rejects (with
//! which diagnostic code), and that hostile inputs end in an error rather than a crash.

use aerie::syntax::{self, Source, ast::*};

fn parse(text: &str) -> syntax::Parsed {
    syntax::parse(&Source::new("test.jshop", text))
}

fn domain(body: &str) -> DomainAst {
    let text = format!("(defdomain d ({body}))");
    match syntax::parse_domain(&Source::new("test.jshop", text)) {
        Ok(d) => d,
        Err(e) => panic!("{}", e.render()),
    }
}

/// The codes of every diagnostic `text` gives, in source order.
#[track_caller]
fn codes(text: &str) -> Vec<&'static str> {
    parse(text).diagnostics.iter().map(|d| d.code).collect()
}

/// `text` is rejected, first with `code`, and has no tree.
#[track_caller]
fn rejects(text: &str, code: &str) {
    let p = parse(text);
    assert!(p.file.is_none(), "accepted: {text}");
    let first = p
        .diagnostics
        .iter()
        .find(|d| d.is_error())
        .expect("an error")
        .code;
    assert_eq!(first, format!("aerie::syntax::{code}"), "for {text}");
}

fn dom(body: &str) -> String {
    format!("(defdomain d ({body}))")
}

#[test]
fn operator_parts() {
    let d = domain("(:operator (!a ?x) ((p ?x)) ((p ?x)) ((q ?x)) 5)");
    let Element::Operator(op) = &d.elements[0] else {
        panic!()
    };
    assert_eq!(op.head.name.name, "!a");
    assert!(matches!(op.cost, Some(TermAst::Num { value, .. }) if value == 5.0));
    assert!(matches!(&op.delete, Effects::List { items, .. } if items.len() == 1));
    let d = domain("(:operator (!b) nil ?d ?a)");
    let Element::Operator(op) = &d.elements[0] else {
        panic!()
    };
    assert!(matches!(
        op.precondition,
        Precondition::Plain(ExprAst::Nil(_))
    ));
    assert!(matches!(&op.delete, Effects::Var(v) if v.name == "?d"));
    assert!(op.cost.is_none());
}

#[test]
fn names_fold_case_but_functions_keep_it() {
    let d = domain(
        "(:method (Go ?X) Lbl ((AT ?X) (assign ?y (call MyFunc ?X)) (call Member ?x (a b))) \
         ((!Move ?X)))",
    );
    let Element::Method(m) = &d.elements[0] else {
        panic!()
    };
    assert_eq!(m.head.name.name, "go");
    assert_eq!(m.branches[0].label.as_ref().unwrap().name, "lbl");
    let Precondition::Plain(ExprAst::And { items, .. }) = &m.branches[0].precondition else {
        panic!()
    };
    let ExprAst::Assign {
        value: TermAst::Call(c),
        ..
    } = &items[1]
    else {
        panic!()
    };
    assert!(matches!(&c.fun, FunName::User { name, .. } if name == "MyFunc"));
    let ExprAst::Call(c) = &items[2] else {
        panic!()
    };
    assert!(matches!(
        c.fun,
        FunName::Builtin {
            op: Builtin::Member,
            ..
        }
    ));
}

#[test]
fn preconditions_and_effects() {
    let d = domain(
        "(:operator (!o) (:sort-by ?c > (and (cost ?c) (or (a) (b)) (not (c)) (imply (d) (e)) \
         (forall (?z) (f ?z) (g ?z)))) \
         ((:protection (p)) (forall nil (q ?x) ((q ?x)))) ())",
    );
    let Element::Operator(op) = &d.elements[0] else {
        panic!()
    };
    let Precondition::SortBy {
        cmp: Some(FunName::Builtin {
            op: Builtin::More, ..
        }),
        ..
    } = &op.precondition
    else {
        panic!("{:?}", op.precondition)
    };
    let Effects::List { items, .. } = &op.delete else {
        panic!()
    };
    assert!(matches!(items[0], Effect::Protection { .. }));
    assert!(matches!(&items[1], Effect::Forall { atoms, .. } if atoms.len() == 1));
    let d = domain("(:- (same ?x ?x) nil) (:- (p ?x) one ((q ?x)) two (:first (r ?x)))");
    let Element::Axiom(ax) = &d.elements[1] else {
        panic!()
    };
    assert_eq!(ax.branches.len(), 2);
    assert!(matches!(
        ax.branches[1].precondition,
        Precondition::First { .. }
    ));
}

#[test]
fn task_lists_and_terms() {
    let d = domain(
        "(:method (m) () (:unordered (!a) ((b ?x) (:immediate !c)) nil) \
         () ((!d (a . ?rest) () nil (1 2 . 3) (call + 1 2) -4.5e1)))",
    );
    let Element::Method(m) = &d.elements[0] else {
        panic!()
    };
    let TaskList::List {
        unordered: true,
        items,
        ..
    } = &m.branches[0].tasks
    else {
        panic!()
    };
    assert_eq!(items.len(), 3);
    let TaskItem::List(TaskList::List { items: inner, .. }) = &items[1] else {
        panic!()
    };
    assert!(matches!(&inner[1], TaskItem::Task(t) if t.immediate && t.is_primitive()));
    let TaskList::List { items, .. } = &m.branches[1].tasks else {
        panic!()
    };
    let TaskItem::Task(t) = &items[0] else {
        panic!()
    };
    assert!(matches!(&t.args[0], TermAst::List { tail: Some(_), .. }));
    assert!(matches!(t.args[1], TermAst::Nil(_)));
    assert!(matches!(t.args[2], TermAst::Nil(_)));
    assert!(matches!(t.args[4], TermAst::Call(_)));
    assert!(matches!(t.args[5], TermAst::Num { value, .. } if value == -45.0));
}

#[test]
fn problems_with_several_pairs() {
    let p = parse("(defproblem p d ((a) (b 1)) ((t)) nil nil) ; trailing comment");
    let Some(File::Problem(p)) = p.file else {
        panic!("{:?}", p.diagnostics)
    };
    assert_eq!((p.name.name.as_str(), p.domain.name.as_str()), ("p", "d"));
    assert_eq!(p.pairs.len(), 2);
    assert_eq!(p.pairs[0].state.len(), 2);
}

#[test]
fn trailing_text_is_a_warning() {
    let p = parse(&format!("{} (junk \"", dom("(:operator (!a) () () ())")));
    assert!(p.file.is_some());
    assert_eq!(
        codes(&format!("{} )", dom("(:operator (!a) () () ())"))),
        ["aerie::syntax::ignored_trailing_content"]
    );
}

#[test]
fn rejections() {
    rejects("", "empty_file");
    rejects("  ; only a comment\n", "empty_file");
    rejects(")", "stray_close");
    rejects("(foo)", "wrong_top_level");
    rejects("foo", "wrong_top_level");
    rejects("(defdomain d (", "unclosed_list");
    rejects("(defdomain d ())", "missing_part");
    rejects(&dom("(:operator (!a) () ())"), "missing_part");
    rejects(&dom("(:method (m) ())"), "missing_part");
    rejects(&dom("(:method (m) () (!a))"), "bare_task_atom");
    rejects(&dom("(:operator (a) () () ())"), "unexpected_token");
    rejects(&dom("(:method (!m) () ())"), "unexpected_token");
    rejects(&dom("(:method (:immediate m) () ())"), "unexpected_token");
    rejects(&dom("(:operator (!a) (or) () ())"), "missing_part");
    rejects(
        &dom("(:operator (!a) (not (a) (b)) () ())"),
        "expected_close",
    );
    rejects(
        &dom("(:operator (!a) (:first (a) (b)) () ())"),
        "expected_close",
    );
    rejects(
        &dom("(:operator (!a) ((foo \"x\")) () ())"),
        "invalid_character",
    );
    rejects(&dom("(:operator (!a) ((foo 1.)) () ())"), "bad_number");
    rejects(&dom("(:operator (!a) ((foo 1else)) () ())"), "bad_number");
    rejects(&dom("(:method (m) () (:ordered (!a)))"), "unknown_keyword");
    rejects(&dom("(:operator (!a) ((call -?x 1)) () ())"), "lone_sign");
    rejects(&dom("(:method (and) () ())"), "reserved_word");
    rejects(&dom("(:operator (!a) ((p member)) () ())"), "reserved_word");
    rejects(
        &dom("(:operator (!a) () () ((forall nil (p) ((:protection (p))))))"),
        "unexpected_token",
    );
    rejects(
        &dom("(:operator (!a) ((p (. x))) () ())"),
        "unexpected_token",
    );
    rejects("(defproblem p d)", "missing_part");
    rejects("(defproblem p d ((a ?x) (b)) ((t))", "unclosed_list");
    rejects("(defproblem p d ((a ?x ((b))) nil)", "reserved_word");
}

#[test]
fn several_errors_per_file() {
    let text = dom(
        "(:operator (!a) ((p 1.)) () ()) (:operator (!b) () () ()) (:method (m) () (!c)) \
         (:operator (c) () () ())",
    );
    assert_eq!(
        codes(&text),
        [
            "aerie::syntax::bad_number",
            "aerie::syntax::bare_task_atom",
            "aerie::syntax::unexpected_token"
        ]
    );
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let text = format!("(defproblem p d ((a {}", "(".repeat(100_000));
    assert_eq!(codes(&text), ["aerie::syntax::nesting_too_deep"]);
    let text = format!("{}{}", "(".repeat(100_000), ")".repeat(100_000));
    rejects(&text, "wrong_top_level");
}

#[test]
fn garbage_is_rejected() {
    let bytes: Vec<u8> = (0..=255u8).cycle().take(4096).collect();
    let text = String::from_utf8_lossy(&bytes);
    assert!(parse(&text).has_errors());
}

#[test]
fn a_problem_where_a_domain_is_wanted_is_an_error() {
    let problem = Source::new("p.jshop", "(defproblem p d nil nil)");
    let err = syntax::parse_domain(&problem).unwrap_err();
    assert_eq!(err.items[0].code, "aerie::syntax::wrong_file_kind");
    assert!(
        err.render()
            .contains("expected a domain file, found a problem")
    );
    let domain = Source::new("d.jshop", "(defdomain d ((:operator (!a) () () ())))");
    let err = syntax::parse_problem(&domain).unwrap_err();
    assert_eq!(err.items[0].code, "aerie::syntax::wrong_file_kind");
}

#[test]
fn an_element_inside_an_element_ends_it_and_is_read() {
    // The first operator lacks its `)`: one error, and the method after it is still read (its
    // bare task atom is the second error).
    let text = dom("(:operator (!a) () () () (:method (m) () (!a)) (:operator (!b) () () ())");
    assert_eq!(
        codes(&text),
        [
            "aerie::syntax::element_not_closed",
            "aerie::syntax::bare_task_atom"
        ]
    );
}

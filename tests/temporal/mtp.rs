//! Multi-Timeline Preprocessing on the AST: what the transformation writes for the worked
//! two-truck example, its declarations and its errors.

use aerie::syntax::{Source, ast::*, parse_domain};
use aerie::temporal::mtp::{self, DeclaredAs, EffectList, Malformation, MtpProblem, Unstamped};

fn read(path: &str) -> DomainAst {
    parse_domain(&Source::read(path).unwrap()).unwrap()
}

fn text(src: &str) -> DomainAst {
    parse_domain(&Source::new("test.jshop", src)).unwrap()
}

fn operator<'a>(d: &'a DomainAst, name: &str) -> &'a Operator {
    d.elements
        .iter()
        .find_map(|e| match e {
            Element::Operator(o) if o.head.name.name == name => Some(o),
            _ => None,
        })
        .unwrap()
}

fn atoms(e: &Effects) -> Vec<String> {
    let Effects::List { items, .. } = e else {
        panic!("{e:?}")
    };
    items
        .iter()
        .map(|i| match i {
            Effect::Atom(Atom::Pred(p)) => p.pred.name.clone(),
            other => panic!("{other:?}"),
        })
        .collect()
}

#[test]
fn delivery_operators_get_stamped() {
    let out = mtp::domain(&read("domains/delivery.jshop")).unwrap();
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
    assert_eq!(
        out.timed.iter().collect::<Vec<_>>(),
        ["!drive", "!load", "!unload"]
    );
    let load = operator(&out.domain, "!load");
    let head: Vec<String> = load.head.args.iter().map(|a| a.to_string()).collect();
    // a constant duration (the cost 2) is written into the head: a replayed plan with another
    // duration does not match it
    assert_eq!(head, ["?p", "?t", "?l", "?mtp-start", "2"]);
    // a duration bound by the precondition (the road's length) is that variable
    let drive = operator(&out.domain, "!drive");
    assert_eq!(drive.head.args.last().unwrap().to_string(), "?d");
    assert_eq!(drive.cost.as_ref().unwrap().to_string(), "?d");
    // load reads the truck's position and writes the package's `at` and `in`
    assert_eq!(
        atoms(&load.delete),
        ["at", "mtp-time-at", "mtp-time-at", "mtp-time-in"]
    );
    assert_eq!(
        atoms(&load.add),
        ["in", "mtp-time-at", "mtp-time-at", "mtp-time-in"]
    );
    // a timeline's times are its stored atom, or 0 0 when it has none (no guard, no axiom)
    assert!(
        load.precondition.to_string().contains(
            "(or (mtp-time-in ?p ?mtp-ww1 ?mtp-wr1) ((not (mtp-time-in ?p ?mtp-ww1 ?mtp-wr1)) (assign ?mtp-ww1 0) (assign ?mtp-wr1 0)))"
        ),
        "{}",
        load.precondition
    );
    // every use of a timed operator in a method gets the two time variables
    let Element::Method(m) = out
        .domain
        .elements
        .iter()
        .find(|e| matches!(e, Element::Method(_)))
        .unwrap()
    else {
        unreachable!()
    };
    let TaskList::List { items, .. } = &m.branches[2].tasks else {
        panic!()
    };
    for item in items {
        let TaskItem::Task(t) = item else { panic!() };
        assert_eq!(t.args.len(), 5, "{t:?}");
    }
    assert!(
        !out.domain
            .elements
            .iter()
            .any(|e| matches!(e, Element::Axiom(_))),
        "MTP adds no axioms"
    );
}

#[test]
fn a_computed_duration_gets_its_own_variable_and_check() {
    let d = text(
        "(defdomain d ((:operator (!fly ?p ?a ?b) ((at ?p ?a) (dist ?a ?b ?k)) ((at ?p ?a)) ((at ?p ?b)) (call * ?k 2))))",
    );
    let out = mtp::domain(&d).unwrap();
    let fly = operator(&out.domain, "!fly");
    assert_eq!(fly.head.args.last().unwrap().to_string(), "?mtp-duration");
    let pre = fly.precondition.to_string();
    assert!(
        pre.contains("(assign ?mtp-duration (call * ?k 2))"),
        "{pre}"
    );
    assert!(
        pre.contains("(call = ?mtp-duration (call * ?k 2))"),
        "{pre}"
    );
}

#[test]
fn declarations_choose_the_timelines() {
    let d = text(
        "(defdomain d ((:- (mtp-timeline at) nil) (:- (mtp-bookkeeping count) nil)
          (:operator (!go ?x ?a ?b) ((at ?x ?a) (count ?n)) ((at ?x ?a) (count ?n) (seen ?a)) ((at ?x ?b)) 3)))",
    );
    let out = mtp::domain(&d).unwrap();
    let go = operator(&out.domain, "!go");
    assert_eq!(atoms(&go.delete), ["at", "count", "seen", "mtp-time-at"]);
    assert!(
        !out.domain.elements.iter().any(|e| matches!(e, Element::Axiom(Axiom { head: Atom::Pred(p), .. }) if p.pred.name.starts_with("mtp-timeline"))),
        "declarations are dropped"
    );
}

#[test]
fn what_cannot_be_stamped_is_said() {
    let d = text(
        "(defdomain d ((:- (near ?a) ((at ?a ?b)))
          (:operator (!go ?x ?b) ((near ?x) (not (at ?x ?b))) ((forall (?y) ((at ?y ?b)) ((at ?y ?b)))) ((at ?x ?b)))))",
    );
    let out = mtp::domain(&d).unwrap();
    let messages: Vec<String> = out.warnings.iter().map(|w| w.to_string()).collect();
    assert_eq!(
        messages,
        [
            "`!go`: the read of `at` under or/not/imply/forall is not stamped",
            "`!go`: `near` is an axiom over timeline predicates; what it reads is not stamped",
            "`!go`: the effect on `at` is not stamped: its key is bound by the forall only",
        ]
    );
}

#[test]
fn errors_name_the_offending_item() {
    let cases = [
        (
            "(defdomain d ((:operator (!a ?d) () ?d nil)))",
            "timed operator `!a` has a variable delete list `?d`",
        ),
        (
            "(defdomain d ((:- (mtp-timeline at 1.5) nil) (:operator (!a) () () ())))",
            "malformed MTP declaration `mtp-timeline`: the number of key arguments must be a whole number 0..64",
        ),
        (
            "(defdomain d ((:- (mtp-timeline at) ((x))) (:operator (!a) () () ())))",
            "malformed MTP declaration `mtp-timeline`: its precondition must be nil",
        ),
        (
            "(defdomain d ((:- (mtp-timeline at) nil) (:- (mtp-bookkeeping at) nil) (:operator (!a) () () ())))",
            "`at` is declared both a timeline and bookkeeping",
        ),
        (
            "(defdomain d ((:- (mtp-timeline nosuchpred) nil) (:operator (!a ?x) ((at ?x)) () ())))",
            "`nosuchpred` is declared a timeline, but no operator, method or axiom of the domain mentions it",
        ),
        (
            "(defdomain d ((:- (mtp-bookkeeping cuont) nil) (:operator (!a) ((count ?n)) () ())))",
            "`cuont` is declared bookkeeping, but no operator, method or axiom of the domain mentions it",
        ),
        (
            "(defdomain d ((:operator (!a) () () ((mtp-wtime-at x 1)))))",
            "the predicate `mtp-wtime-at` uses the prefix `mtp-` that MTP keeps for its own atoms",
        ),
    ];
    for (src, want) in cases {
        let err = mtp::domain(&text(src)).unwrap_err();
        assert!(err.to_string().starts_with(want), "{src}: {err}");
        assert_eq!(err.code(), mtp::CANNOT_TRANSFORM, "{src}");
        assert!(
            !err.span.is_empty(),
            "{src}: the error points into the file"
        );
    }
}

/// `aerie mtp` writes files JSHOP2 compiles: a domain or problem name that is not a Java class
/// name (JSHOP2 makes a class of each) is written as one, and said so; the files then pass
/// `aerie check` without the warning and plan as `aerie plan --mtp` does.
#[test]
fn mtp_writes_java_class_names() {
    use assert_cmd::Command;
    use predicates::prelude::*;
    use predicates::str::contains;
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let clean = std::fs::read_to_string("domains/delivery.jshop")
        .unwrap()
        .replace("(defdomain delivery", "(defdomain my-delivery");
    let problem = std::fs::read_to_string("problems/delivery.jshop")
        .unwrap()
        .replace(
            "(defproblem two_trucks delivery",
            "(defproblem delivery-2 my-delivery",
        );
    let (d, p) = (write("d.jshop", &clean), write("p.jshop", &problem));
    let aerie = |args: &[&str]| Command::cargo_bin("aerie").unwrap().args(args).assert();
    aerie(&["check", &d, &p])
        .stderr(contains(
            "JSHOP2 cannot compile a domain named `my-delivery`",
        ))
        .stderr(contains(
            "JSHOP2 cannot compile a problem named `delivery-2`",
        ));
    let (od, op) = (dir.path().join("md.jshop"), dir.path().join("mp.jshop"));
    let (od, op) = (od.to_str().unwrap(), op.to_str().unwrap());
    aerie(&["mtp", &d, "-o", od, "--problem", &p, "--problem-output", op])
        .success()
        .stderr(contains(
            "note: the domain `my-delivery` is written as `my_delivery`: JSHOP2 makes a Java class of the name",
        ))
        .stderr(contains("note: the problem `delivery-2` is written as `delivery_2`"));
    let emitted = std::fs::read_to_string(op).unwrap();
    assert!(
        emitted.starts_with("(defproblem delivery_2 my_delivery"),
        "{emitted}"
    );
    let domain = std::fs::read_to_string(od).unwrap();
    assert!(domain.contains("(defdomain my_delivery"), "{domain}");
    let check = aerie(&["check", od, op]).success();
    let warnings = String::from_utf8_lossy(&check.get_output().stderr).to_string();
    assert!(!warnings.contains("Java"), "{warnings}");
    let plan = |args: &[&str]| {
        let out = aerie(&[&["plan"], args, &["--format", "jshop2"]].concat()).success();
        String::from_utf8(out.get_output().stdout.clone()).unwrap()
    };
    assert_eq!(plan(&[od, op]), plan(&["--mtp", &d, &p]));
    // names JSHOP2 compiles are kept as they are, without a note
    let (od2, op2) = (dir.path().join("d2.jshop"), dir.path().join("p2.jshop"));
    aerie(&[
        "mtp",
        "domains/uav_assembly.jshop",
        "-o",
        od2.to_str().unwrap(),
        "--problem",
        "tests/fixtures/uav_assembly/arcas11_paper.jshop",
        "--problem-output",
        op2.to_str().unwrap(),
    ])
    .success()
    .stderr(contains("note:").not());
}

/// The "already timed" rule (grammar/mtp.md): the hand-timed domains, whose every timed
/// operator computes its own end from its last two arguments, are refused with their own code;
/// the clean ones (blocks, logistics, Depots STRIPS, JSHOP2's examples, ours) are transformed.
#[test]
fn hand_timed_domains_are_already_timed_and_clean_ones_are_not() {
    let code = |path: &std::path::Path| {
        let d = parse_domain(&Source::read(path).unwrap()).unwrap();
        mtp::domain(&d).err().map(|e| e.code())
    };
    let at = |p: &str| std::path::PathBuf::from(p);
    assert_eq!(code(&at("domains/airlift.jshop")), Some(mtp::ALREADY_TIMED));
    for clean in ["domains/delivery.jshop", "domains/uav_assembly.jshop"] {
        assert_eq!(code(&at(clean)), None, "{clean}");
    }
    let Some(root) = crate::support::shared::require("../shared") else {
        return;
    };
    let ipc = root.join("benchmarks/ipc2002");
    for (folder, timed) in [
        ("blocks", false),
        ("logistic", false),
        ("depots", false),
        ("depots-simpletime", true),
        ("depots-simpletime-dropfix", true),
        ("zenotravel-simpletime", true),
        ("satellite-simpletime", true),
    ] {
        let want = timed.then_some(mtp::ALREADY_TIMED);
        assert_eq!(
            code(&ipc.join(folder).join("domain.jshop")),
            want,
            "{folder}"
        );
    }
    let jshop2 = root.join("conformance/jshop2");
    for case in [
        "basic",
        "blocks",
        "forall",
        "logistics",
        "madrts",
        "oldblocks",
        "propagation",
        "rover",
    ] {
        assert_eq!(code(&jshop2.join(case).join(case)), None, "{case}");
    }
}

#[test]
fn the_new_variables_take_a_prefix_no_variable_of_the_domain_starts_with() {
    let stamped = |src: &str| {
        let out = mtp::domain(&text(src)).unwrap();
        operator(&out.domain, "!go").head.args[1].to_string()
    };
    let go = |vars: &str| {
        format!("(defdomain d ((:operator (!go ?x) ((at ?x) {vars}) ((at ?x)) ((gone ?x)) 3)))")
    };
    assert_eq!(stamped(&go("")), "?mtp-start");
    assert_eq!(stamped(&go("(at ?mtp-x)")), "?mtp1-start");
    // the variable list of a `forall`, which nothing reads, counts too
    assert_eq!(
        stamped(&go("(at ?mtp-x) (forall (?mtp1-y) (at ?x) (at ?x))")),
        "?mtp2-start"
    );
}

/// What MTP refuses or leaves unstamped is data: the problem, the item, where.
#[test]
fn errors_and_warnings_are_typed() {
    let err = |src: &str| mtp::domain(&text(src)).unwrap_err().problem;
    assert_eq!(
        err("(defdomain d ((:operator (!a ?d) () nil ?d)))"),
        MtpProblem::VariableEffects {
            operator: "!a".into(),
            list: EffectList::Add,
            var: "?d".into()
        }
    );
    assert_eq!(
        err("(defdomain d ((:- (mtp-timeline at 1.5) nil) (:operator (!a) () () ())))"),
        MtpProblem::Malformed {
            declaration: "mtp-timeline".into(),
            malformation: Malformation::KeyCount
        }
    );
    assert_eq!(
        err("(defdomain d ((:- (mtp-bookkeeping cuont) nil) (:operator (!a) ((count ?n)) () ())))"),
        MtpProblem::Unmentioned {
            predicate: "cuont".into(),
            declared: DeclaredAs::Bookkeeping
        }
    );
    let e = err(
        "(defdomain d ((:- (mtp-exclusive uav) nil) (:operator (!a ?u) ((uav ?u)) () ((uav ?u)))))",
    );
    assert_eq!(
        e,
        MtpProblem::ExclusiveChanges {
            type_name: "uav".into(),
            operator: Some("!a".into())
        }
    );
    assert!(
        e.to_string().ends_with("but the operator `!a` changes it"),
        "{e}"
    );
    let out = mtp::domain(&text(
        "(defdomain d ((:operator (!go ?x) ((not (at ?x b))) () ((forall (?y) ((at ?y b)) ((at ?y c)))))))",
    ))
    .unwrap();
    let found: Vec<&Unstamped> = out.warnings.iter().map(|w| &w.unstamped).collect();
    assert_eq!(
        found,
        [
            &Unstamped::HiddenRead {
                operator: "!go".into(),
                predicate: "at".into()
            },
            &Unstamped::UnboundKey {
                operator: "!go".into(),
                predicate: "at".into(),
                in_forall: true
            }
        ]
    );
}

/// The timeline rule, written once (`mtp::touches`, `mtp::key`): a timeline both read and
/// written is written, each counts once, a key is the first `k` arguments.
#[test]
fn written_wins_and_each_counts_once() {
    let (r, w) = mtp::touches(["a", "b", "a", "c"], ["c", "d", "c"]);
    assert_eq!((r, w), (vec!["a", "b"], vec!["c", "d"]));
    assert_eq!(mtp::key(1, &[1, 2, 3]), &[1]);
    assert_eq!(mtp::key(5, &[1, 2]), &[1, 2]);
}

//! The run-time and transformation errors of `aerie plan` and `aerie mtp`, each triggered by a
//! real input through the binary: its code, its message and the file:line:column it points at
//! (tests/files/codes.rs checks that every code of `src/` has such a test).

use super::run::{Arg, aerie, fails, write};
use std::process::Output;

/// `aerie plan d.jshop p.jshop` for the domain and a problem of `task`, in a fresh folder.
fn plan(domain: &str, task: &str) -> Output {
    let dir = tempfile::tempdir().unwrap();
    let d = write(dir.path(), "d.jshop", domain);
    let p = write(
        dir.path(),
        "p.jshop",
        format!("(defproblem p d ((w a b) (w c 1)) (({task})))"),
    );
    aerie(&[&"plan", &d, &p])
}

/// A planning error: exit 1, the code, the message and the place (`d.jshop:LINE:COL`).
#[track_caller]
fn error(out: &Output, code: &str, message: &str, at: &str) {
    fails(out, 1, &[code, message, &format!("d.jshop:{at}")]);
}

#[test]
fn member_with_one_argument_is_an_arity_error_at_the_call() {
    let out = plan(
        "(defdomain d ((:operator (!see ?x) () () ())\n\
         (:method (m) ((assign ?y (call member 1))) ((!see ?y)))))",
        "m",
    );
    error(
        &out,
        "aerie::htn::arity",
        "this call needs more arguments: `member` takes at least 2, it has 1",
        "2:26",
    );
}

#[test]
fn member_of_a_number_is_not_a_list_at_the_call() {
    let out = plan(
        "(defdomain d ((:operator (!see ?x) () () ())\n\
         (:method (m) ((assign ?y (call member 1 2))) ((!see ?y)))))",
        "m",
    );
    error(
        &out,
        "aerie::htn::not_a_list",
        "`member` expects a list as its second argument, but got `2.0`",
        "2:26",
    );
}

#[test]
fn sort_by_a_symbol_is_an_error_at_the_sort() {
    let out = plan(
        "(defdomain d ((:operator (!see ?x) () () ())\n\
         (:method (m) (:sort-by ?n ((w ?x ?n))) ((!see ?x)))))",
        "m",
    );
    error(
        &out,
        "aerie::htn::sort_by_not_a_number",
        "the `:sort-by` variable must be bound to a number, not `b`",
        "2:14",
    );
}

#[test]
fn sort_by_a_comparison_that_is_not_an_order_is_refused_before_planning() {
    let out = plan(
        "(defdomain d ((:operator (!see ?x) () () ())\n\
         (:method (m) (:sort-by ?n <= ((w ?x ?n))) ((!see ?x)))))",
        "m",
    );
    error(
        &out,
        "aerie::htn::bad_comparator",
        "`<=` cannot order `:sort-by`",
        "2:27",
    );
}

#[test]
fn a_left_recursive_axiom_stops_at_the_axiom_depth() {
    let out = plan(
        "(defdomain d ((:operator (!see ?x) () () ())\n\
         (:- (loop ?x) ((loop ?x)))\n\
         (:method (m) ((loop ?x)) ((!see ?x)))))",
        "m",
    );
    let stderr = fails(
        &out,
        1,
        &[
            "aerie::htn::axiom_depth",
            "axioms recursed more than 20000 levels deep",
            "d.jshop:2:1",
            "a left-recursive axiom never terminates",
        ],
    );
    assert!(!stderr.contains("overflow"), "{stderr}");
}

#[test]
fn a_delete_list_variable_bound_to_a_number_names_it() {
    let out = plan(
        "(defdomain d ((:operator (!del ?d) () ?d ())\n\
         (:method (m) ((assign ?d 3)) ((!del ?d)))))",
        "m",
    );
    // the operator's delete list `?d`, on line 1
    error(
        &out,
        "aerie::htn::not_an_atom_list",
        "must be bound to a list of atoms, not `3.0`",
        "1:39",
    );
}

/// `aerie mtp d.jshop -o out.jshop`: the output, and whether out.jshop was written.
fn mtp(domain: &str) -> (Output, bool) {
    let dir = tempfile::tempdir().unwrap();
    let d = write(dir.path(), "d.jshop", domain);
    let o = dir.path().join("out.jshop");
    let args: [Arg; 4] = [&"mtp", &d, &"-o", &o];
    let out = aerie(&args);
    (out, o.exists())
}

#[test]
fn mtp_refuses_a_timed_operator_with_a_variable_add_list() {
    let (out, written) = mtp("(defdomain d (\n  (:operator (!set ?l) () () ?l 2)))");
    error(
        &out,
        "aerie::mtp::cannot_transform",
        "timed operator `!set` has a variable add list `?l`",
        "2:30",
    );
    assert!(!written);
}

#[test]
fn mtp_warns_of_a_read_it_cannot_stamp_and_still_writes() {
    let (out, written) = mtp(
        "(defdomain d (\n  (:operator (!fly ?u ?a ?b) ((at ?u ?a) (not (at ?u ?b))) ((at ?u ?a)) ((at ?u ?b)) 3)))",
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    for needle in [
        "aerie::mtp::not_stamped",
        "`!fly`: the read of `at` under or/not/imply/forall is not stamped",
        "d.jshop:2:47",
    ] {
        assert!(stderr.contains(needle), "`{needle}` not in\n{stderr}");
    }
    assert!(written);
}

#[test]
fn a_deep_stack_that_cannot_be_reserved_is_an_error() {
    // Under 600 MiB of address space, the 1 GiB stack of the planning thread cannot be
    // reserved: each command that plans on it says so, with its code and help.
    let (d, p) = (
        super::run::root("domains/delivery.jshop"),
        super::run::root("problems/delivery.jshop"),
    );
    let runs: [&[Arg]; 2] = [&[&"plan", &d, &p], &[&"repl", &d, &p]];
    for args in runs {
        let out = super::run::under(600 * 1024, args).output().unwrap();
        fails(
            &out,
            1,
            &["aerie::htn::thread_spawn", "1 GiB stack", "ulimit -v"],
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let plan = write(dir.path(), "plan.txt", "(!drive-truck t1 a b)\n");
    let out = super::run::under(600 * 1024, &[&"validate", &d, &p, &plan])
        .output()
        .unwrap();
    fails(&out, 1, &["aerie::htn::thread_spawn", "validation thread"]);
}

//! The checker's "did you mean" (`aerie::syntax::check`): a misspelt name is matched to the
//! closest defined one by edit distance (insertions, deletions, substitutions, and a swap of two
//! neighbours as one edit), within a third of the name's length; and a name JSHOP2 cannot compile
//! into a Java class is given one it can.

use aerie::syntax::check::{DomainContext, check_domain, is_java_class_name, java_name_like};
use aerie::syntax::{Source, parse_domain};

/// The help of the check's `aerie::check::undefined_task` diagnostic on each task of the method
/// `m` (in order), in a domain that defines the compound tasks `defined` and the operator
/// `!move`.
fn suggestions(defined: &[&str], tasks: &[&str]) -> Vec<Option<String>> {
    let methods: String = defined
        .iter()
        .map(|d| format!("  (:method ({d}) () ())\n"))
        .collect();
    let subtasks: String = tasks.iter().map(|t| format!("({t}) ")).collect();
    let text = format!(
        "(defdomain d (\n{methods}  (:operator (!move) () () ())\n  (:method (m) () ({subtasks}))))"
    );
    let domain = parse_domain(&Source::new("d.jshop", text.as_str())).unwrap();
    let found = check_domain(&domain, DomainContext::default());
    let undefined: Vec<_> = found
        .iter()
        .filter(|d| d.code == "aerie::check::undefined_task")
        .collect();
    assert_eq!(undefined.len(), tasks.len(), "{found:?}");
    for (d, t) in undefined.iter().zip(tasks) {
        assert!(d.message.contains(&format!("`{t}`")), "{t}: {}", d.message);
    }
    undefined.iter().map(|d| d.help.clone()).collect()
}

fn did_you_mean(name: &str) -> Option<String> {
    Some(format!("did you mean `{name}`?"))
}

#[test]
fn edit_distances() {
    assert_eq!(
        suggestions(&["at", "quadrotor", "quad"], &["quadrotror"]),
        [did_you_mean("quadrotor")]
    );
    // A swap of two neighbours is one edit: within a five-letter name's one.
    assert_eq!(suggestions(&[], &["!mvoe"]), [did_you_mean("!move")]);
    // `kitten` to `sitting` is three edits: two substitutions and an insertion; a nine-letter
    // name may be three edits off, an eight-letter one two.
    assert_eq!(
        suggestions(&["sittingxyz", "sittingxy"], &["kittenxyz", "kittenxy"]),
        [did_you_mean("sittingxyz"), None]
    );
    // Deletions count as much: `abcdef` is three from `abcdefghi`, `pqrst` three from
    // `pqrstuvw`, one too many.
    assert_eq!(
        suggestions(&["abcdef", "pqrst"], &["abcdefghi", "pqrstuvw"]),
        [did_you_mean("abcdef"), None]
    );
    assert_eq!(suggestions(&["xyz"], &["ab"]), [None]);
}

#[test]
fn java_class_names() {
    assert!(is_java_class_name("delivery_2"));
    assert!(is_java_class_name("p01"));
    assert!(is_java_class_name("_x"));
    assert!(!is_java_class_name("delivery-2"));
    assert!(!is_java_class_name("a?b"));
    assert!(!is_java_class_name("class"));
    assert!(!is_java_class_name("_"));
    assert_eq!(java_name_like("delivery-2"), "delivery_2");
    assert_eq!(java_name_like("new"), "new_");
    assert_eq!(java_name_like("a?b!"), "a_b_");
    assert_eq!(java_name_like("uav_assembly"), "uav_assembly");
}

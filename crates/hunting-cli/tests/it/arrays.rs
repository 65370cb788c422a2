//! `hunting arrays list` / `show` snapshots.

use crate::support::{hunting, root};

#[test]
fn arrays_list() {
    let out = hunting(&root(), &["arrays", "list"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    insta::assert_snapshot!(out.stdout);
}

#[test]
fn arrays_show_l49() {
    let out = hunting(&root(), &["arrays", "show", "L49"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    insta::assert_snapshot!(out.stdout);
}

#[test]
fn arrays_show_with_a_design_marks_unused_columns() {
    let out = hunting(
        &root(),
        &["arrays", "show", "L9", "--design", "designs/smoke.json"],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    insta::assert_snapshot!(out.stdout);
}

#[test]
fn arrays_show_unknown() {
    let out = hunting(&root(), &["arrays", "show", "L12"]);
    assert_eq!(out.code, 2);
    insta::assert_snapshot!(out.stderr);
}

//! A panic is reported as a bug in c3c, with the version, and exit code 3: never a raw panic.

#[test]
fn a_panic_is_reported_as_a_bug_with_the_version() {
    let out = assert_cmd::Command::cargo_bin("c3c")
        .unwrap()
        .args(["lint", "domains/minitaur.c3"])
        .env("C3C_INTERNAL_PANIC", "1")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let expected = format!(
        "error: internal error: this is a bug in c3c {}, please report it",
        env!("CARGO_PKG_VERSION")
    );
    assert!(stderr.starts_with(&expected), "{stderr}");
}

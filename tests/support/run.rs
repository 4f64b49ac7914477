//! Running the built `c3c` binary from the integration tests.

use std::time::Duration;

/// Runs `c3c ARGS` (with a 180 s limit) and returns what it printed and its exit status.
pub fn c3c_output(args: &[&str]) -> std::process::Output {
    assert_cmd::Command::cargo_bin("c3c")
        .expect("the c3c binary is built")
        .args(args)
        .timeout(Duration::from_secs(180))
        .output()
        .expect("c3c runs")
}

//! Where a benchmark run comes from: the c3c version and commit it was built from, and the
//! host it ran on (recorded in every row of `runs.csv` and in `summary.json`).

/// The version of c3c (the workspace version).
pub fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The commit c3c was built from (`C3C_COMMIT` at build time, else `git rev-parse`; see the
/// crate's `build.rs`), `unknown` outside a checkout.
pub fn commit() -> &'static str {
    env!("C3C_COMMIT")
}

/// The host's name: the kernel's, else `$HOSTNAME`, else `unknown`; only letters, digits and
/// `.-_` are kept (it goes into CSV cells).
pub fn host() -> String {
    let raw = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| std::fs::read_to_string("/etc/hostname"))
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .or_else(|| std::env::var("COMPUTERNAME").ok())
        .unwrap_or_default();
    let clean: String = raw
        .trim()
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_'))
        .collect();
    if clean.is_empty() {
        "unknown".into()
    } else {
        clean
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn provenance_is_never_empty() {
        assert!(!super::commit().is_empty());
        let h = super::host();
        assert!(!h.is_empty() && !h.contains(','));
    }
}

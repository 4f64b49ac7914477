//! Runs of a sweep in child processes, so that each run's peak memory is measured and its
//! memory limit enforced by the kernel: every planning run of `c3c bench known|doorways` is
//! `c3c bench run-one` (hidden), the problem's text on standard input and its result, one
//! JSON line ([`Report`]), on standard output.
//!
//! The parent sets the child's address-space limit (`setrlimit(RLIMIT_AS)`, between `fork`
//! and `exec`) when `--memory-limit` is given, reaps it with `wait4`, whose resource usage
//! gives the peak resident set size (`ru_maxrss`), and kills it when it outlives its time
//! limit by a grace period. A child that dies without a report is classed from how it died:
//! killed by the parent (timeout), an allocation refused or killed by the kernel under a
//! memory limit (out of memory), anything else (crash).

use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Duration;

/// The result of one planning run, as the child prints it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// `solved`, `unsolved` or `infeasible`.
    pub status: String,
    pub planning_time_s: f64,
    pub node_expansions: u64,
    pub time_per_expansion_s: f64,
    pub samples: u64,
    pub plan_length: usize,
    pub plan_cost: f64,
    /// False if the plan failed re-validation.
    pub valid: bool,
    /// The planner's time limit stopped it.
    pub timed_out: bool,
}

/// How a child process ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Ending {
    /// It printed its report and exited 0.
    Reported(Report),
    /// The parent killed it: it outlived its time limit and the grace period.
    Killed,
    /// It ran out of memory: under a memory limit an allocation was refused, or the kernel
    /// killed it.
    OutOfMemory,
    /// Any other ending (a panic, a signal); the text says which.
    Crashed(String),
}

/// A finished child: how it ended and its peak resident set size, bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct Finished {
    pub ending: Ending,
    pub peak_rss_bytes: Option<u64>,
}

/// Whether runs can be isolated on this system (Unix: `setrlimit`, `wait4`).
pub const SUPPORTED: bool = cfg!(unix);

/// Runs `exe args...` with `input` on its standard input, at most `limit` wall-clock time
/// (then it is killed), with an address-space limit of `memory_limit` bytes when given.
/// An error is a child that could not be started (not a run's failure).
#[cfg(unix)]
pub fn run(
    exe: &Path,
    args: &[String],
    input: &str,
    memory_limit: Option<u64>,
    limit: Duration,
) -> Result<Finished, String> {
    use std::io::{Read, Write};
    use std::os::unix::process::CommandExt;
    use std::process::{Command, Stdio};
    use std::sync::{mpsc, Arc, Mutex};

    let mut cmd = Command::new(exe);
    cmd.args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    if let Some(bytes) = memory_limit {
        let lim = libc::rlimit {
            rlim_cur: bytes as libc::rlim_t,
            rlim_max: bytes as libc::rlim_t,
        };
        // SAFETY: between fork and exec only `setrlimit` is called (async-signal-safe), on a
        // value copied into the closure; nothing is allocated.
        unsafe {
            cmd.pre_exec(move || {
                if libc::setrlimit(libc::RLIMIT_AS, &lim) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
    }
    let mut child = match cmd.spawn() {
        Ok(c) => c,
        // The limit leaves no room even for the program: the run is out of memory.
        Err(e) if memory_limit.is_some() && e.raw_os_error() == Some(libc::ENOMEM) => {
            return Ok(Finished {
                ending: Ending::OutOfMemory,
                peak_rss_bytes: None,
            })
        }
        Err(e) => return Err(format!("cannot start `{}`: {e}", exe.display())),
    };
    let pid = child.id() as libc::pid_t;
    // Standard input and error on their own threads, so that no pipe fills up.
    let stdin = child.stdin.take();
    let text = input.to_string();
    let writer = std::thread::spawn(move || {
        if let Some(mut s) = stdin {
            // A child that dies early closes the pipe: its ending says why.
            let _ = s.write_all(text.as_bytes());
        }
    });
    let stderr = child.stderr.take();
    let err_reader = std::thread::spawn(move || {
        let mut buf = String::new();
        if let Some(mut s) = stderr {
            let _ = s.read_to_string(&mut buf);
        }
        buf
    });
    // The watchdog: kills the child when it outlives `limit`, unless it has been reaped (the
    // flag is set before the pid is released, so it never kills another process).
    let reaped = Arc::new(Mutex::new(false));
    let killed = Arc::new(Mutex::new(false));
    let (done_tx, done_rx) = mpsc::channel::<()>();
    let watchdog = {
        let (reaped, killed) = (Arc::clone(&reaped), Arc::clone(&killed));
        std::thread::spawn(move || {
            if let Err(mpsc::RecvTimeoutError::Timeout) = done_rx.recv_timeout(limit) {
                if let Ok(r) = reaped.lock() {
                    if !*r {
                        // SAFETY: `pid` is our child, not yet reaped (checked under the lock).
                        unsafe {
                            libc::kill(pid, libc::SIGKILL);
                        }
                        if let Ok(mut k) = killed.lock() {
                            *k = true;
                        }
                    }
                }
            }
        })
    };
    let mut out = String::new();
    if let Some(mut s) = child.stdout.take() {
        let _ = s.read_to_string(&mut out);
    }
    // Wait for the exit without reaping, mark the child reaped, then reap it with its usage.
    // SAFETY: plain system calls on our own child's pid with valid out-pointers.
    let (status, usage) = unsafe {
        let mut info: libc::siginfo_t = std::mem::zeroed();
        libc::waitid(
            libc::P_PID,
            pid as libc::id_t,
            &mut info,
            libc::WEXITED | libc::WNOWAIT,
        );
        if let Ok(mut r) = reaped.lock() {
            *r = true;
        }
        let mut status: libc::c_int = 0;
        let mut usage: libc::rusage = std::mem::zeroed();
        let got = libc::wait4(pid, &mut status, 0, &mut usage);
        if got != pid {
            return Err(format!(
                "cannot wait for a benchmark run: {}",
                std::io::Error::last_os_error()
            ));
        }
        (status, usage)
    };
    let _ = done_tx.send(());
    let _ = watchdog.join();
    let _ = writer.join();
    let err = err_reader.join().unwrap_or_default();
    // `ru_maxrss` is in kilobytes on Linux and the BSDs, bytes on macOS.
    let rss = usage.ru_maxrss.max(0) as u64;
    let peak = if cfg!(target_os = "macos") {
        rss
    } else {
        rss * 1024
    };
    let was_killed = killed.lock().map(|k| *k).unwrap_or(false);
    let ending = if libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0 {
        match serde_json::from_str::<Report>(out.trim()) {
            Ok(r) => Ending::Reported(r),
            Err(e) => Ending::Crashed(format!("unreadable report ({e}): {}", out.trim())),
        }
    } else if was_killed {
        Ending::Killed
    } else if out_of_memory(memory_limit.is_some(), status, &err) {
        Ending::OutOfMemory
    } else if libc::WIFSIGNALED(status) {
        Ending::Crashed(format!("signal {}", libc::WTERMSIG(status)))
    } else {
        Ending::Crashed(format!(
            "exit {}: {}",
            libc::WEXITSTATUS(status),
            err.lines().take(3).collect::<Vec<_>>().join(" / ")
        ))
    };
    Ok(Finished {
        ending,
        peak_rss_bytes: Some(peak),
    })
}

/// Whether a child that died without a report (wait status `status`, standard error `err`)
/// ran out of memory: killed by SIGKILL not from us (the kernel's out-of-memory killer, a
/// cgroup limit such as Slurm's `--mem`), or, under an address-space limit, an allocation
/// refused (Rust's "memory allocation of N bytes failed" abort, `ENOMEM`, a thread that cannot
/// get its stack: `EAGAIN`) or a fault at start-up, when not even the program fits.
#[cfg(unix)]
fn out_of_memory(limited: bool, status: libc::c_int, err: &str) -> bool {
    let signal = libc::WIFSIGNALED(status).then(|| libc::WTERMSIG(status));
    if signal == Some(libc::SIGKILL) {
        return true;
    }
    limited
        && (err.contains("memory allocation of")
            || err.contains("os error 12")
            || err.contains("os error 11")
            || matches!(
                signal,
                Some(libc::SIGSEGV) | Some(libc::SIGABRT) | Some(libc::SIGBUS)
            ))
}

/// Runs cannot be isolated here: an error (callers check [`SUPPORTED`] first).
#[cfg(not(unix))]
pub fn run(
    exe: &Path,
    _args: &[String],
    _input: &str,
    _memory_limit: Option<u64>,
    _limit: Duration,
) -> Result<Finished, String> {
    Err(format!(
        "runs in child processes (`{}`) need a Unix system",
        exe.display()
    ))
}

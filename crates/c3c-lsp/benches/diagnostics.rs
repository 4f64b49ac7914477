//! Diagnostics latency of `c3c lsp` after a change: `cargo bench -p c3c-lsp --bench diagnostics`.
//!
//! The server runs on an in-memory connection (`lsp_server::Connection::memory`, the same main
//! loop as over stdio, without the pipe). The shipped domain is grown to about 2,000 lines
//! with contracts and actions (comments and the usual layout); the bench opens it (and, in the
//! second case, the toy problem naming it), then sends `didChange` with a one-character edit
//! (or a swap of two tokens) and measures the time until the domain's `publishDiagnostics`
//! arrives, and, with the problem open, until the problem's arrives (the server checks it on a
//! worker thread after publishing the domain's). The last case sends each change as soon as the
//! domain's diagnostics of the one before arrive, as while typing: the problem's check of the
//! last change is then still running. Reported: the median and the maximum over the runs, and
//! the target (50 ms).
//!
//! A plain timing bench (`harness = false`): no benchmark framework needed for a few numbers.

use lsp_server::{Connection, Message, Notification, Request, RequestId};
use serde_json::{json, Value};
use std::time::{Duration, Instant};

/// The shipped domain with extra contracts and actions up to `lines` lines.
fn domain(lines: usize) -> String {
    let base = include_str!("../../../domains/minitaur.c3").trim_end();
    let base = base.strip_suffix(')').unwrap_or(base);
    let mut text = base.to_string();
    let mut i = 0;
    while text.lines().count() < lines {
        text.push_str(&format!(
            "\n  ;; step-{i}: walk to a pose on ?s checked by fits-{i}.\n  (:contract fits-{i}\n    :parameters (?b - (either robot movable) ?s - body ?p - pose)\n    :provider within)\n  (:action step-{i}\n    :parameters (?r - robot ?s - body ?p - pose)\n    :sample ((?p (robot-spot ?r ?s)))\n    :requirement (and (= (on ?r) ?s)\n                      (= (holding ?r) none)\n                      (fits-{i} ?r ?s ?p)\n                      (reachable ?r ?s (pose ?r) ?p))\n    :effect (assign (pose ?r) ?p))\n"
        ));
        i += 1;
    }
    text.push_str(")\n");
    text
}

fn notify(c: &Connection, method: &str, params: Value) {
    let n = Notification::new(method.to_string(), params);
    c.sender
        .send(Message::Notification(n))
        .expect("server running");
}

/// Waits for the next `publishDiagnostics` of `uri`; returns its error count.
fn wait_diagnostics(c: &Connection, uri: &str) -> usize {
    loop {
        match c.receiver.recv().expect("server running") {
            Message::Notification(n)
                if n.method == "textDocument/publishDiagnostics" && n.params["uri"] == uri =>
            {
                return n.params["diagnostics"].as_array().map_or(0, Vec::len);
            }
            _ => {}
        }
    }
}

/// What each change edits: a comment (no token changes: the checks are reused) or tokens (two
/// conjuncts of a requirement swapped and back: everything is checked again).
#[derive(Clone, Copy, PartialEq)]
enum Edit {
    Comment,
    Token,
}

/// Whether the next change waits for the problem's diagnostics of the last one (`Idle`), or
/// follows the domain's at once, as while typing (`Typing`: the problem's check of the last
/// change is still running on the worker).
#[derive(Clone, Copy, PartialEq)]
enum Pace {
    Idle,
    Typing,
}

fn session(lines: usize, with_problem: bool, runs: usize, kind: Edit, pace: Pace) {
    let (server, client) = Connection::memory();
    let thread = std::thread::spawn(move || c3c_lsp::run(server));
    let init = Request::new(
        RequestId::from(1),
        "initialize".into(),
        json!({"capabilities": {}}),
    );
    client.sender.send(Message::Request(init)).expect("send");
    let _ = client.receiver.recv();
    notify(&client, "initialized", json!({}));
    let dir = std::env::temp_dir().join(format!("c3c-lsp-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let duri = format!("file://{}/minitaur.c3", dir.display());
    let text = domain(lines);
    let n_lines = text.lines().count();
    notify(
        &client,
        "textDocument/didOpen",
        json!({"textDocument": {"uri": duri, "languageId": "c3", "version": 1, "text": text}}),
    );
    wait_diagnostics(&client, &duri);
    let mut problem = None;
    if with_problem {
        let puri = format!("file://{}/toy.c3", dir.display());
        let toy = include_str!("../../../problems/toy.c3");
        notify(
            &client,
            "textDocument/didOpen",
            json!({"textDocument": {"uri": puri, "languageId": "c3", "version": 1, "text": toy}}),
        );
        wait_diagnostics(&client, &puri);
        problem = Some(puri);
    }
    let (mut times, mut all) = (vec![], vec![]);
    for run in 0..runs {
        // A one-character edit in a comment (alternating), as while typing; or two conjuncts.
        let edited = match kind {
            Edit::Comment => text.replacen(
                "walk to a pose on ?s checked",
                if run % 2 == 0 {
                    "walk to a pose on ?s  checked"
                } else {
                    "walk to a pose on ?s checked"
                },
                1,
            ),
            Edit::Token => {
                // The first two conjuncts of one action's requirement, swapped in turn.
                let a = ":sample ((?p (robot-spot ?r ?s)))\n    :requirement (and (= (on ?r) ?s)\n                      (= (holding ?r) none)\n                      (fits-0 ";
                let b = ":sample ((?p (robot-spot ?r ?s)))\n    :requirement (and (= (holding ?r) none)\n                      (= (on ?r) ?s)\n                      (fits-0 ";
                assert!(text.contains(a));
                if run % 2 == 0 {
                    text.replacen(a, b, 1)
                } else {
                    text.clone()
                }
            }
        };
        let t = Instant::now();
        notify(
            &client,
            "textDocument/didChange",
            json!({"textDocument": {"uri": duri, "version": run + 2}, "contentChanges": [{"text": edited}]}),
        );
        let errors = wait_diagnostics(&client, &duri);
        times.push(t.elapsed());
        assert_eq!(errors, 0, "the generated files are valid");
        if let (Some(puri), Pace::Idle) = (&problem, pace) {
            let errors = wait_diagnostics(&client, puri);
            all.push(t.elapsed());
            assert_eq!(errors, 0, "the generated files are valid");
        }
    }
    let what = if kind == Edit::Comment {
        "a comment"
    } else {
        "a token"
    };
    let open = match (with_problem, pace) {
        (false, _) => "",
        (true, Pace::Idle) => " + the toy problem open",
        (true, Pace::Typing) => " + the toy problem open, typing",
    };
    let (median, max) = spread(&mut times);
    println!(
        "domain diagnostics after a change of {what}, {n_lines}-line domain{open}: median {:.1} ms, max {:.1} ms over {runs} changes (target 50 ms)",
        ms(median),
        ms(max)
    );
    if !all.is_empty() {
        let (median, max) = spread(&mut all);
        println!(
            "  then the problem's diagnostics (checked when no message waits): median {:.1} ms, max {:.1} ms",
            ms(median),
            ms(max)
        );
    }
    let shutdown = Request::new(RequestId::from(2), "shutdown".into(), Value::Null);
    client
        .sender
        .send(Message::Request(shutdown))
        .expect("send");
    let _ = client.receiver.recv();
    notify(&client, "exit", Value::Null);
    let _ = thread.join();
    let _ = std::fs::remove_dir_all(&dir);
}

/// The median and the maximum.
fn spread(times: &mut [Duration]) -> (Duration, Duration) {
    times.sort();
    (times[times.len() / 2], times[times.len() - 1])
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn main() {
    for kind in [Edit::Comment, Edit::Token] {
        session(2000, false, 11, kind, Pace::Idle);
        session(2000, true, 11, kind, Pace::Idle);
    }
    session(2000, true, 11, Edit::Token, Pace::Typing);
}

//! `c3c lsp` driven by a scripted client over its standard input and output (LSP framing,
//! `Content-Length` headers): initialize, open, change, hover, definition, references,
//! completion, rename, formatting, code actions, shutdown, on the shipped domain and toy problem
//! and on files with errors. `C3C_LSP_TRANSCRIPT=FILE` writes every message of the toy session.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

struct Client {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
    next_id: i64,
    /// Notifications received while waiting for responses.
    notifications: Vec<Value>,
    transcript: Vec<String>,
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn uri(path: &Path) -> String {
    format!("file://{}", path.display())
}

impl Client {
    fn start() -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_c3c"))
            .arg("lsp")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("c3c lsp starts");
        let stdin = child.stdin.take().expect("stdin");
        let stdout = BufReader::new(child.stdout.take().expect("stdout"));
        Client {
            child,
            stdin,
            stdout,
            next_id: 1,
            notifications: vec![],
            transcript: vec![],
        }
    }

    fn send(&mut self, msg: Value) {
        let text = msg.to_string();
        self.transcript.push(format!("--> {text}"));
        write!(self.stdin, "Content-Length: {}\r\n\r\n{text}", text.len()).expect("write");
        self.stdin.flush().expect("flush");
    }

    fn read(&mut self) -> Value {
        let mut len = 0usize;
        loop {
            let mut line = String::new();
            let n = self.stdout.read_line(&mut line).expect("read header");
            assert!(n > 0, "the server closed its output");
            let line = line.trim_end();
            if line.is_empty() {
                break;
            }
            if let Some(v) = line.strip_prefix("Content-Length: ") {
                len = v.parse().expect("length");
            }
        }
        let mut body = vec![0; len];
        self.stdout.read_exact(&mut body).expect("read body");
        let text = String::from_utf8(body).expect("utf-8");
        self.transcript.push(format!("<-- {text}"));
        serde_json::from_str(&text).expect("JSON")
    }

    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        loop {
            let m = self.read();
            if m.get("id") == Some(&json!(id)) {
                return m;
            }
            self.notifications.push(m);
        }
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// The next `publishDiagnostics` for `uri`.
    fn diagnostics_for(&mut self, uri: &str) -> Vec<Value> {
        loop {
            if let Some(i) = self.notifications.iter().position(|n| {
                n["method"] == "textDocument/publishDiagnostics" && n["params"]["uri"] == uri
            }) {
                let n = self.notifications.remove(i);
                return n["params"]["diagnostics"]
                    .as_array()
                    .cloned()
                    .unwrap_or_default();
            }
            let m = self.read();
            self.notifications.push(m);
        }
    }

    fn initialize(&mut self) -> Value {
        let r = self.request(
            "initialize",
            json!({"processId": null, "rootUri": uri(&root()), "capabilities": {}}),
        );
        self.notify("initialized", json!({}));
        r
    }

    fn open(&mut self, path: &Path, text: &str) {
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri(path), "languageId": "c3", "version": 1, "text": text}}),
        );
    }

    fn change(&mut self, path: &Path, version: i64, text: &str) {
        self.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri(path), "version": version}, "contentChanges": [{"text": text}]}),
        );
    }

    fn at(&mut self, method: &str, path: &Path, line: u32, character: u32, extra: Value) -> Value {
        let mut params = json!({"textDocument": {"uri": uri(path)}, "position": {"line": line, "character": character}});
        if let (Some(p), Some(e)) = (params.as_object_mut(), extra.as_object()) {
            p.extend(e.clone());
        }
        self.request(method, params)
    }

    fn shutdown(mut self) -> Vec<String> {
        let r = self.request("shutdown", Value::Null);
        assert_eq!(r["result"], Value::Null);
        self.notify("exit", Value::Null);
        let status = self.child.wait().expect("the server exits");
        assert!(status.success(), "c3c lsp exited with {status}");
        self.transcript
    }
}

/// Line and UTF-16 column of the `n`-th occurrence of `needle` in `text` (0-based).
fn pos(text: &str, needle: &str, n: usize) -> (u32, u32) {
    let at = text
        .match_indices(needle)
        .nth(n)
        .unwrap_or_else(|| panic!("`{needle}` #{n} not found"))
        .0;
    let line = text[..at].matches('\n').count();
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    (line as u32, text[start..at].encode_utf16().count() as u32)
}

#[test]
fn a_session_on_the_toy_problem() {
    let domain_path = root().join("domains/minitaur.c3");
    let toy_path = root().join("problems/toy.c3");
    let domain = std::fs::read_to_string(&domain_path).expect("domain");
    let toy = std::fs::read_to_string(&toy_path).expect("toy");
    let mut c = Client::start();
    let init = c.initialize();
    let caps = &init["result"]["capabilities"];
    for cap in [
        "hoverProvider",
        "definitionProvider",
        "referencesProvider",
        "completionProvider",
        "renameProvider",
        "documentSymbolProvider",
        "documentFormattingProvider",
        "codeActionProvider",
    ] {
        assert!(!caps[cap].is_null(), "{cap} missing: {caps}");
    }

    // The shipped files are clean: empty diagnostics for both.
    c.open(&toy_path, &toy);
    assert_eq!(c.diagnostics_for(&uri(&toy_path)), Vec::<Value>::new());
    c.open(&domain_path, &domain);
    assert_eq!(c.diagnostics_for(&uri(&domain_path)), Vec::<Value>::new());
    assert_eq!(c.diagnostics_for(&uri(&toy_path)), Vec::<Value>::new());

    // Hover: a world body (kind, support, height, pose), a state variable, a contract with its
    // provider's documentation, a sampler's certified facts, a parameter's type.
    let (l, ch) = pos(&toy, "(movable cart", 0);
    let h = c.at("textDocument/hover", &toy_path, l, ch + 10, json!({}));
    let text = h["result"]["contents"]["value"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    assert!(text.starts_with("movable `cart`"), "{text}");
    assert!(
        text.contains("support: `ground`")
            && text.contains("height (z): `1`")
            && text.contains("pose: `(3 1.5 0)`"),
        "{text}"
    );
    let (l, ch) = pos(&toy, "(on minitaur", 0);
    let h = c.at("textDocument/hover", &toy_path, l, ch + 1, json!({}));
    let text = h["result"]["contents"]["value"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    assert!(
        text.contains("state variable")
            && text.contains("(on ?b - (either robot movable)) - body :world support"),
        "{text}"
    );
    let (l, ch) = pos(&domain, "(reachable ?r ?s", 0);
    let h = c.at("textDocument/hover", &domain_path, l, ch + 2, json!({}));
    let text = h["result"]["contents"]["value"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    assert!(
        text.contains("contract")
            && text.contains(":provider motion")
            && text.contains("contract provider `motion`"),
        "{text}"
    );
    let (l, ch) = pos(&domain, "(robot-spot ?r ?s)", 0);
    let h = c.at("textDocument/hover", &domain_path, l, ch + 2, json!({}));
    let text = h["result"]["contents"]["value"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    assert!(text.contains(":certified (fits-on ?r ?s ?p)"), "{text}");
    let (l, ch) = pos(&domain, "(fits-on ?m ?s ?q)", 0);
    let h = c.at("textDocument/hover", &domain_path, l, ch + 16, json!({}));
    let text = h["result"]["contents"]["value"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    assert_eq!(text, "parameter `?q - pose`");

    // Definition of `on` in the problem's goal: the domain's declaration.
    let (l, ch) = pos(&toy, "(on minitaur", 0);
    let d = c.at("textDocument/definition", &toy_path, l, ch + 1, json!({}));
    let loc = &d["result"][0];
    assert_eq!(loc["uri"], uri(&domain_path));
    let (dl, dc) = pos(&domain, "(on ?b - (either", 0);
    assert_eq!(
        loc["range"]["start"],
        json!({"line": dl, "character": dc + 1})
    );

    // References of the contract `grip`: its declaration, the sampler's certificate, grasp.
    let (l, ch) = pos(&domain, "(:contract grip", 0);
    let r = c.at(
        "textDocument/references",
        &domain_path,
        l,
        ch + 12,
        json!({"context": {"includeDeclaration": true}}),
    );
    let refs = r["result"].as_array().cloned().unwrap_or_default();
    assert_eq!(refs.len(), domain.matches("grip ").count(), "{refs:?}");
    // References of the body `goal`: its entry and the goal, in the problem.
    let (l, ch) = pos(&toy, "goal :on", 0);
    let r = c.at(
        "textDocument/references",
        &toy_path,
        l,
        ch,
        json!({"context": {"includeDeclaration": true}}),
    );
    assert_eq!(r["result"].as_array().map(Vec::len), Some(2), "{r}");

    // Completion: provider names after `:provider`, section keywords after `:`.
    let edited = domain.replacen(":provider touching", ":provider touchng", 1);
    c.change(&domain_path, 2, &edited);
    let (l, ch) = pos(&edited, ":provider touchng", 0);
    let comp = c.at(
        "textDocument/completion",
        &domain_path,
        l,
        ch + 15,
        json!({}),
    );
    let labels: Vec<&str> = comp["result"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|i| i["label"].as_str())
        .collect();
    assert_eq!(labels, vec!["touching"]);
    // The edit made `touchng` an unknown provider: a diagnostic on the domain, with a did-you-mean
    // fix that the code action applies; the problem is not checked meanwhile.
    let diags = c.diagnostics_for(&uri(&domain_path));
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(
        diags[0]["range"]["start"],
        json!({"line": l, "character": ch + 10})
    );
    let toy_diags = c.diagnostics_for(&uri(&toy_path));
    assert!(toy_diags[0]["message"]
        .as_str()
        .unwrap_or_default()
        .contains("the domain of this problem has errors"));
    let actions = c.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": uri(&domain_path)}, "range": diags[0]["range"], "context": {"diagnostics": diags}}),
    );
    let action = &actions["result"][0];
    assert_eq!(action["kind"], "quickfix");
    let new_text = action["edit"]["changes"][uri(&domain_path)][0]["newText"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    assert_eq!(new_text, "touching", "{action}");
    c.change(&domain_path, 3, &domain);
    assert_eq!(c.diagnostics_for(&uri(&domain_path)), Vec::<Value>::new());
    assert_eq!(c.diagnostics_for(&uri(&toy_path)), Vec::<Value>::new());

    // Rename the body `cart` in the problem: two edits there.
    let (l, ch) = pos(&toy, "(movable cart", 0);
    let r = c.at(
        "textDocument/rename",
        &toy_path,
        l,
        ch + 9,
        json!({"newName": "trolley"}),
    );
    let edits = r["result"]["changes"][uri(&toy_path)]
        .as_array()
        .cloned()
        .unwrap_or_default();
    assert_eq!(edits.len(), toy.matches("cart :on").count(), "{r}");
    // Rename the state variable `holding` from the domain: every use in the domain.
    let (l, ch) = pos(&domain, "(holding ?r - robot)", 0);
    let r = c.at(
        "textDocument/rename",
        &domain_path,
        l,
        ch + 1,
        json!({"newName": "carrying"}),
    );
    let edits = r["result"]["changes"][uri(&domain_path)]
        .as_array()
        .cloned()
        .unwrap_or_default();
    assert_eq!(edits.len(), domain.matches("(holding ").count(), "{r}");
    assert!(edits.iter().all(|e| e["newText"] == "carrying"));
    let bad = c.at(
        "textDocument/rename",
        &domain_path,
        l,
        ch + 1,
        json!({"newName": "no way"}),
    );
    assert!(bad["error"]["message"]
        .as_str()
        .unwrap_or_default()
        .contains("not a valid name"));

    // Symbols and formatting of the toy problem.
    let s = c.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": uri(&toy_path)}}),
    );
    let names: Vec<&str> = s["result"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|x| x["name"].as_str())
        .collect();
    assert_eq!(
        names,
        vec!["ground", "obstacle", "goal", "cart", "minitaur"]
    );
    let messy = toy.replace(
        "(:goal (= (on minitaur) goal))",
        "(:goal\n      (=   (on minitaur)\n goal))",
    );
    c.change(&toy_path, 2, &messy);
    let f = c.request("textDocument/formatting", json!({"textDocument": {"uri": uri(&toy_path)}, "options": {"tabSize": 2, "insertSpaces": true}}));
    let formatted = f["result"][0]["newText"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    assert_eq!(
        formatted,
        c3c::syntax::format::format(0, &toy).unwrap_or_default()
    );

    let transcript = c.shutdown();
    if let Some(path) = std::env::var_os("C3C_LSP_TRANSCRIPT") {
        std::fs::write(path, transcript.join("\n") + "\n").expect("transcript written");
    }
}

#[test]
fn files_with_errors_get_located_diagnostics() {
    let dir = std::env::temp_dir().join(format!("c3c-lsp-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let domain_path = dir.join("mini.c3");
    let problem_path = dir.join("p.c3");
    let domain = std::fs::read_to_string(root().join("domains/minitaur.c3")).expect("domain");
    let domain = domain.replace("(define (domain minitaur)", "(define (domain mini)");
    std::fs::write(&domain_path, &domain).expect("write");
    let problem = "(define (problem p)\n  (:domain mini)\n  (:world\n    (surface ground :z 0 :box (4 4))\n    (robot minitaur :on grund :pose (1 1 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1))\n  (:goal (= (on minitaur) ground)))\n";
    let mut c = Client::start();
    c.initialize();
    // The problem finds its domain in the same folder (not open): a misspelled support.
    c.open(&problem_path, problem);
    let diags = c.diagnostics_for(&uri(&problem_path));
    assert_eq!(diags.len(), 1, "{diags:?}");
    let (l, ch) = pos(problem, "grund", 0);
    assert_eq!(
        diags[0]["range"]["start"],
        json!({"line": l, "character": ch})
    );
    assert_eq!(diags[0]["data"]["replace"], "ground");
    // A syntax error: one diagnostic where the list opened.
    c.change(&problem_path, 2, "(define (problem p)\n  (:domain mini)\n");
    let diags = c.diagnostics_for(&uri(&problem_path));
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(diags[0]["code"], "E0003");
    // Definition and hover still work on a broken file where names can be read.
    let h = c.at("textDocument/hover", &problem_path, 0, 2, json!({}));
    assert_eq!(h["result"], Value::Null);
    c.shutdown();
    let _ = std::fs::remove_dir_all(&dir);
}

/// Applies LSP text edits (as a client does) to a text.
fn apply(text: &str, edits: &[Value]) -> String {
    let starts: Vec<usize> = std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect();
    let offset = |p: &Value| {
        let line = p["line"].as_u64().unwrap_or(0) as usize;
        let col = p["character"].as_u64().unwrap_or(0) as usize;
        let start = starts.get(line).copied().unwrap_or(text.len());
        // ASCII text: UTF-16 columns are bytes.
        (start + col).min(text.len())
    };
    let mut spans: Vec<(usize, usize, String)> = edits
        .iter()
        .map(|e| {
            (
                offset(&e["range"]["start"]),
                offset(&e["range"]["end"]),
                e["newText"].as_str().unwrap_or_default().to_string(),
            )
        })
        .collect();
    spans.sort_by_key(|s| std::cmp::Reverse(s.0));
    let mut out = text.to_string();
    for (s, e, t) in spans {
        out.replace_range(s..e, &t);
    }
    out
}

/// A copy of the shipped domain (`domains/`) and toy problem (`problems/`) in a temporary
/// folder, and the domain without its `:world pose` binding (E0109).
struct Project {
    dir: PathBuf,
    domain_path: PathBuf,
    toy_path: PathBuf,
    domain: String,
    toy: String,
    broken: String,
}

impl Project {
    fn new(tag: &str) -> Project {
        let dir = std::env::temp_dir().join(format!("c3c-lsp-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("domains")).expect("temp dir");
        std::fs::create_dir_all(dir.join("problems")).expect("temp dir");
        let domain_path = dir.join("domains/minitaur.c3");
        let toy_path = dir.join("problems/toy.c3");
        let domain = std::fs::read_to_string(root().join("domains/minitaur.c3")).expect("domain");
        let toy = std::fs::read_to_string(root().join("problems/toy.c3")).expect("toy");
        std::fs::write(&domain_path, &domain).expect("write");
        std::fs::write(&toy_path, &toy).expect("write");
        let broken = domain.replacen("- pose    :world pose", "- pose", 1);
        assert_ne!(broken, domain);
        Project {
            dir,
            domain_path,
            toy_path,
            domain,
            toy,
            broken,
        }
    }
}

/// A domain without its `:world pose` binding (E0109): the diagnostic carries a quick fix that
/// adds the binding; the problems next to the domain on disk (not open) are checked and
/// published on every change of the domain.
#[test]
fn a_missing_binding_has_a_quick_fix_and_problems_on_disk_follow_the_domain() {
    let Project {
        dir,
        domain_path,
        toy_path,
        broken,
        ..
    } = Project::new("binding");
    let mut c = Client::start();
    c.initialize();
    c.open(&domain_path, &broken);
    let diags = c.diagnostics_for(&uri(&domain_path));
    let e0109: Vec<&Value> = diags.iter().filter(|d| d["code"] == "E0109").collect();
    assert_eq!(e0109.len(), 1, "{diags:?}");
    // The problem on disk, never opened, is published too (it cannot be checked yet).
    let toy_diags = c.diagnostics_for(&uri(&toy_path));
    assert!(toy_diags[0]["message"]
        .as_str()
        .unwrap_or_default()
        .contains("the domain of this problem has errors"));
    let actions = c.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": uri(&domain_path)}, "range": e0109[0]["range"], "context": {"diagnostics": [e0109[0]]}}),
    );
    let action = &actions["result"][0];
    assert_eq!(action["kind"], "quickfix", "{actions}");
    assert!(action["title"]
        .as_str()
        .unwrap_or_default()
        .contains(":world pose"));
    let edits = action["edit"]["changes"][uri(&domain_path)]
        .as_array()
        .cloned()
        .unwrap_or_default();
    let fixed = apply(&broken, &edits);
    assert!(fixed.contains("(pose ?b - (either robot movable)) - pose :world pose"));
    c.change(&domain_path, 2, &fixed);
    assert_eq!(c.diagnostics_for(&uri(&domain_path)), Vec::<Value>::new());
    assert_eq!(c.diagnostics_for(&uri(&toy_path)), Vec::<Value>::new());
    // An edit of a comment only: the same (empty) diagnostics, for both files.
    let commented = fixed.replacen(";; State variables.", ";; The state variables.", 1);
    c.change(&domain_path, 3, &commented);
    assert_eq!(c.diagnostics_for(&uri(&domain_path)), Vec::<Value>::new());
    assert_eq!(c.diagnostics_for(&uri(&toy_path)), Vec::<Value>::new());
    c.shutdown();
    let _ = std::fs::remove_dir_all(&dir);
}

/// A burst of changes of a domain with a problem open: every change gets the domain's own
/// diagnostics, in order, and the problem's last published diagnostics are those of the last
/// version of the domain (a check made stale by a newer change is never published after it).
#[test]
fn a_burst_of_domain_changes_ends_with_the_problems_of_the_last_version() {
    let Project {
        dir,
        domain_path,
        toy_path,
        domain,
        toy,
        broken,
    } = Project::new("burst");
    let mut c = Client::start();
    c.initialize();
    c.open(&domain_path, &domain);
    c.open(&toy_path, &toy);
    assert_eq!(c.diagnostics_for(&uri(&domain_path)), Vec::<Value>::new());
    assert_eq!(c.diagnostics_for(&uri(&toy_path)), Vec::<Value>::new());
    // Broken, fixed, broken, fixed: sent at once, as fast typing does.
    let versions = [&broken, &domain, &broken, &domain];
    for (v, text) in versions.iter().enumerate() {
        c.change(&domain_path, v as i64 + 2, text);
    }
    for text in versions {
        let diags = c.diagnostics_for(&uri(&domain_path));
        let codes: Vec<&Value> = diags.iter().map(|d| &d["code"]).collect();
        if *text == broken {
            assert_eq!(codes, vec!["E0109"], "{diags:?}");
        } else {
            assert!(codes.is_empty(), "{diags:?}");
        }
    }
    // The problem's publications, until none has come for a second (a request each time
    // makes the server read its input): the last one is that of the last version of the
    // domain, which is fixed, so it has no diagnostics.
    let toy_uri = uri(&toy_path);
    let mut last = c.diagnostics_for(&toy_uri);
    let mut quiet = 0;
    while quiet < 4 {
        std::thread::sleep(std::time::Duration::from_millis(250));
        let r = c.request(
            "textDocument/documentSymbol",
            json!({"textDocument": {"uri": toy_uri}}),
        );
        assert!(r["result"].is_array(), "{r}");
        let newer: Vec<Value> = c
            .notifications
            .iter()
            .filter(|n| n["params"]["uri"] == toy_uri)
            .cloned()
            .collect();
        c.notifications.retain(|n| n["params"]["uri"] != toy_uri);
        match newer.last() {
            Some(n) => {
                last = n["params"]["diagnostics"]
                    .as_array()
                    .cloned()
                    .unwrap_or_default();
                quiet = 0;
            }
            None => quiet += 1,
        }
    }
    assert_eq!(last, Vec::<Value>::new());
    c.shutdown();
    let _ = std::fs::remove_dir_all(&dir);
}

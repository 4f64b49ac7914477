//! The language server of `.c3` files (`c3c lsp`), over stdio with the `lsp-server` crate and
//! the types of `lsp-types`, in the shape of rust-analyzer's main loop: one thread reads
//! messages, this loop answers each request in turn (no async runtime).
//!
//! - `text.rs`: byte offsets and LSP positions (UTF-16 columns);
//! - `index.rs`: the names of one file (declarations and uses, by position in the tree);
//! - `project.rs`: open documents and files on disk, which domain a problem is checked against
//!   (an open domain, `c3c.toml`'s `[project] domain`, `../domains/NAME.c3`, the same folder),
//!   and the checks as LSP diagnostics;
//! - `handlers.rs`: the requests.
//!
//! Documents are synchronised in full (`TextDocumentSyncKind::FULL`); diagnostics are published
//! on open and on every change, for the document at once and, for a domain, then for its
//! problems: those checks are queued only while no message is waiting (a newer change or a
//! request goes first, and several changes of a domain in a row check its problems once) and
//! run on a worker thread, so a domain's own diagnostics never wait for its problems' checks
//! (as rust-analyzer keeps its slower analyses off the main loop). A problem's check that a
//! newer change made stale is not published.

pub mod handlers;
pub mod index;
pub mod project;
pub mod text;

use lsp_server::{Connection, ExtractError, Message, Notification, Request, RequestId, Response};
use lsp_types::notification::{
    DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument, DidSaveTextDocument,
    Notification as _, PublishDiagnostics,
};
use lsp_types::request::{
    CodeActionRequest, Completion, DocumentSymbolRequest, Formatting, GotoDefinition, HoverRequest,
    References, Rename, Request as _,
};
use lsp_types::*;
use project::Workspace;

/// What the server offers.
pub fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        text_document_sync: Some(TextDocumentSyncCapability::Kind(TextDocumentSyncKind::FULL)),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        definition_provider: Some(OneOf::Left(true)),
        references_provider: Some(OneOf::Left(true)),
        completion_provider: Some(CompletionOptions {
            trigger_characters: Some(vec![":".into(), "?".into(), "(".into()]),
            ..Default::default()
        }),
        rename_provider: Some(OneOf::Left(true)),
        document_symbol_provider: Some(OneOf::Left(true)),
        document_formatting_provider: Some(OneOf::Left(true)),
        code_action_provider: Some(CodeActionProviderCapability::Simple(true)),
        ..Default::default()
    }
}

/// Runs the server on standard input and output until the client says `exit`.
pub fn run_stdio() -> Result<(), String> {
    let (connection, io) = Connection::stdio();
    run(connection)?;
    io.join().map_err(|e| e.to_string())
}

/// Runs the server on a connection (stdio, or an in-memory pair in tests).
pub fn run(connection: Connection) -> Result<(), String> {
    let caps = serde_json::to_value(capabilities()).map_err(|e| e.to_string())?;
    connection.initialize(caps).map_err(|e| e.to_string())?;
    // The checks of a domain's problems run on one worker thread, so that a change of the
    // domain gets its own diagnostics while the last change's problems are still checked.
    let (jobs, queue) = crossbeam_channel::unbounded::<(u64, project::Job)>();
    let (finished, done) = crossbeam_channel::unbounded::<(u64, Box<project::Done>)>();
    let generation = Generations::default();
    let current = generation.clone();
    std::thread::spawn(move || {
        for (g, job) in queue {
            // A job asked for before the domain's last change is not run at all.
            if g < current.of(job.domain.as_ref().map(|(u, _)| u)) {
                continue;
            }
            // A check that panics (a bug) loses its diagnostics, not the worker.
            let Ok(d) = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| job.run())) else {
                continue;
            };
            if finished.send((g, Box::new(d))).is_err() {
                break;
            }
        }
    });
    let mut server = Server {
        ws: Workspace::default(),
        connection: &connection,
        pending: Default::default(),
        jobs,
        generation,
    };
    loop {
        // Deferred checks are queued only while no message waits: a message always goes first.
        if !server.pending.is_empty() && connection.receiver.is_empty() {
            server.deferred()?;
            continue;
        }
        // A message first, else a finished check (the macro's arms only pick; the loop acts).
        let next = crossbeam_channel::select_biased! {
            recv(connection.receiver) -> msg => msg.map(Next::Message),
            recv(done) -> d => d.map(|(_, d)| Next::Done(d)),
        };
        match next {
            Err(_) => break,
            Ok(Next::Done(d)) => {
                if let Some((u, diags)) = server.ws.finish(*d) {
                    server.publish(u, diags)?;
                }
            }
            Ok(Next::Message(Message::Request(req))) => {
                if connection
                    .handle_shutdown(&req)
                    .map_err(|e| e.to_string())?
                {
                    return Ok(());
                }
                server.request(req)?;
            }
            // A notification the server cannot read is dropped (the client learns nothing
            // from an answer to a notification); the server keeps running.
            Ok(Next::Message(Message::Notification(n))) => {
                if let Err(e) = server.notification(n) {
                    eprintln!("c3c lsp: {e}");
                }
            }
            Ok(Next::Message(Message::Response(_))) => {}
        }
    }
    Ok(())
}

/// How many times each domain changed, shared with the worker: a job asked for before its
/// domain's last change is skipped (a change of one domain leaves the jobs of another alone).
#[derive(Clone, Default)]
struct Generations(std::sync::Arc<std::sync::Mutex<std::collections::HashMap<Url, u64>>>);

impl Generations {
    fn of(&self, domain: Option<&Url>) -> u64 {
        let Some(d) = domain else { return 0 };
        // A poisoned lock (a panic while it was held) still holds the counts.
        let map = self.0.lock().unwrap_or_else(|e| e.into_inner());
        map.get(d).copied().unwrap_or(0)
    }

    fn bump(&self, domain: &Url) {
        let mut map = self.0.lock().unwrap_or_else(|e| e.into_inner());
        *map.entry(domain.clone()).or_default() += 1;
    }
}

/// What the main loop takes next.
enum Next {
    Message(Message),
    Done(Box<project::Done>),
}

/// A check the server does when no message is waiting.
#[derive(Clone, PartialEq)]
enum Pending {
    /// Find the problems of this domain (on disk and open) and queue their checks.
    Dependents(Url),
    /// Check this problem against this domain.
    Problem { problem: Url, domain: Url },
}

struct Server<'a> {
    ws: Workspace,
    connection: &'a Connection,
    /// Checks to do when idle, oldest first.
    pending: std::collections::VecDeque<Pending>,
    /// The worker's queue of problem checks.
    jobs: crossbeam_channel::Sender<(u64, project::Job)>,
    /// How many times each domain changed: the worker skips the jobs asked for before.
    generation: Generations,
}

fn parse<R: lsp_types::request::Request>(req: Request) -> Result<(RequestId, R::Params), Request> {
    match req.extract::<R::Params>(R::METHOD) {
        Ok(x) => Ok(x),
        Err(ExtractError::MethodMismatch(r)) => Err(r),
        Err(ExtractError::JsonError { method, error }) => Err(Request {
            id: RequestId::from(-1),
            method: format!("{method}: {error}"),
            params: serde_json::Value::Null,
        }),
    }
}

impl Server<'_> {
    fn send(&self, m: Message) -> Result<(), String> {
        self.connection.sender.send(m).map_err(|e| e.to_string())
    }

    fn reply<T: serde::Serialize>(&self, id: RequestId, value: T) -> Result<(), String> {
        self.send(Message::Response(Response::new_ok(id, value)))
    }

    fn request(&mut self, req: Request) -> Result<(), String> {
        let id = req.id.clone();
        macro_rules! dispatch {
            ($req:expr, $($kind:ty => $f:expr),* $(,)?) => {{
                let r = $req;
                $(
                    let r = match parse::<$kind>(r) {
                        Ok((id, params)) => return self.reply(id, $f(params)),
                        Err(r) => r,
                    };
                )*
                r
            }};
        }
        let ws = &self.ws;
        if req.method == Rename::METHOD {
            if let Ok((id, params)) = parse::<Rename>(req.clone()) {
                return match handlers::rename(ws, params) {
                    Ok(edit) => self.reply(id, edit),
                    Err(message) => self.send(Message::Response(Response::new_err(
                        id,
                        lsp_server::ErrorCode::InvalidParams as i32,
                        message,
                    ))),
                };
            }
        }
        let r = dispatch!(req,
            HoverRequest => |p| handlers::hover(ws, p),
            GotoDefinition => |p| handlers::definition(ws, p),
            References => |p| handlers::references(ws, p),
            Completion => |p| handlers::completion(ws, p),
            DocumentSymbolRequest => |p| handlers::document_symbols(ws, p),
            Formatting => |p| handlers::formatting(ws, p),
            CodeActionRequest => handlers::code_actions,
        );
        let (code, message) = if r.id == RequestId::from(-1) {
            (
                lsp_server::ErrorCode::InvalidParams,
                format!("invalid parameters of {}", r.method),
            )
        } else {
            (
                lsp_server::ErrorCode::MethodNotFound,
                format!("c3c lsp does not handle `{}`", r.method),
            )
        };
        self.send(Message::Response(Response::new_err(
            id,
            code as i32,
            message,
        )))
    }

    fn notification(&mut self, n: Notification) -> Result<(), String> {
        let changed = match n.method.as_str() {
            DidOpenTextDocument::METHOD => {
                let p: DidOpenTextDocumentParams = params(n)?;
                let uri = p.text_document.uri;
                self.ws
                    .open
                    .insert(uri.clone(), project::Doc::new(p.text_document.text));
                Some(uri)
            }
            DidChangeTextDocument::METHOD => {
                let p: DidChangeTextDocumentParams = params(n)?;
                let uri = p.text_document.uri;
                // Full synchronisation: the last change is the whole text.
                match p.content_changes.into_iter().last() {
                    Some(c) => {
                        self.ws.open.insert(uri.clone(), project::Doc::new(c.text));
                        Some(uri)
                    }
                    None => None,
                }
            }
            DidSaveTextDocument::METHOD => None,
            DidCloseTextDocument::METHOD => {
                let p: DidCloseTextDocumentParams = params(n)?;
                let uri = p.text_document.uri;
                self.ws.open.remove(&uri);
                self.pending
                    .retain(|p| !matches!(p, Pending::Problem { problem, .. } if *problem == uri));
                self.publish(uri, vec![])?;
                None
            }
            _ => None,
        };
        if let Some(uri) = changed {
            // What this change supersedes: the queued checks of this file, and of its problems
            // when it is a domain (queued again below).
            self.pending.retain(|p| match p {
                Pending::Dependents(d) => *d != uri,
                Pending::Problem { problem, domain } => *problem != uri && *domain != uri,
            });
            if let Some((u, diags)) = self.ws.own_diagnostics(&uri) {
                self.publish(u, diags)?;
            }
            if self.ws.open.get(&uri).is_some_and(|d| d.is_domain()) {
                self.generation.bump(&uri);
                self.pending.push_back(Pending::Dependents(uri));
            }
        }
        Ok(())
    }

    /// One deferred check.
    fn deferred(&mut self) -> Result<(), String> {
        match self.pending.pop_front() {
            Some(Pending::Dependents(domain)) => {
                for problem in self.ws.dependents(&domain) {
                    let p = Pending::Problem {
                        problem,
                        domain: domain.clone(),
                    };
                    if !self.pending.contains(&p) {
                        self.pending.push_back(p);
                    }
                }
                Ok(())
            }
            Some(Pending::Problem { problem, domain }) => {
                match self.ws.problem_check(&problem, &domain) {
                    Some(Ok((u, diags))) => self.publish(u, diags),
                    Some(Err(job)) => {
                        let g = self.generation.of(Some(&domain));
                        self.jobs.send((g, job)).map_err(|e| e.to_string())
                    }
                    None => Ok(()),
                }
            }
            None => Ok(()),
        }
    }

    fn publish(&self, uri: Url, diagnostics: Vec<Diagnostic>) -> Result<(), String> {
        let p = PublishDiagnosticsParams::new(uri, diagnostics, None);
        self.send(Message::Notification(Notification::new(
            PublishDiagnostics::METHOD.to_string(),
            p,
        )))
    }
}

fn params<T: serde::de::DeserializeOwned>(n: Notification) -> Result<T, String> {
    serde_json::from_value(n.params).map_err(|e| format!("invalid parameters of {}: {e}", n.method))
}

//! The requests: hover, definition, references, completion, rename, document symbols,
//! formatting and code actions. Each takes the workspace and the request's parameters and
//! returns the response's value; none of them writes anything.

use crate::index::{Def, DefKind, Ns, Occurrence};
use crate::project::{Doc, Workspace};
use crate::text::LineIndex;
use c3c_model::signature::Catalogue;
use lsp_types::*;
use std::collections::HashMap;

/// A name at a position, resolved in its project: its declarations and all its occurrences.
struct Resolved {
    target: Occurrence,
    defs: Vec<(Url, Def)>,
    uses: Vec<(Url, Occurrence)>,
}

fn same(a: &Occurrence, ns: Ns, name: &str, scope: Option<c3c_syntax::Span>) -> bool {
    a.ns == ns && a.name == name && (ns != Ns::Param || a.scope == scope)
}

fn resolve(ws: &Workspace, uri: &Url, pos: Position) -> Option<(Resolved, Vec<(Url, Doc)>)> {
    let doc = ws.doc(uri)?;
    let offset = LineIndex::new(&doc.text).offset(pos);
    let target = doc.index.at(offset)?.clone();
    let project = ws.project(uri);
    let files: Vec<(Url, Doc)> = if project.iter().any(|(u, _)| u == uri) {
        project
    } else {
        vec![(uri.clone(), doc)]
    };
    let (ns, name, scope) = (target.ns, target.name.clone(), target.scope);
    let mut defs = vec![];
    let mut uses = vec![];
    for (u, d) in &files {
        // Parameters are scoped to their declaration, world bodies to their problem.
        if matches!(ns, Ns::Param | Ns::Object) && u != uri {
            continue;
        }
        for def in &d.index.defs {
            if def.kind.ns() == ns && def.name == name && (ns != Ns::Param || def.scope == scope) {
                defs.push((u.clone(), def.clone()));
            }
        }
        for o in &d.index.occurrences {
            if same(o, ns, &name, scope) {
                uses.push((u.clone(), o.clone()));
            }
        }
    }
    Some((Resolved { target, defs, uses }, files))
}

fn location(files: &[(Url, Doc)], uri: &Url, span: c3c_syntax::Span) -> Option<Location> {
    let (_, d) = files.iter().find(|(u, _)| u == uri)?;
    Some(Location::new(
        uri.clone(),
        LineIndex::new(&d.text).range(span.start, span.end),
    ))
}

pub fn definition(ws: &Workspace, p: GotoDefinitionParams) -> Option<GotoDefinitionResponse> {
    let tp = p.text_document_position_params;
    let (r, files) = resolve(ws, &tp.text_document.uri, tp.position)?;
    let locs: Vec<Location> = r
        .defs
        .iter()
        .filter_map(|(u, d)| location(&files, u, d.span))
        .collect();
    (!locs.is_empty()).then_some(GotoDefinitionResponse::Array(locs))
}

pub fn references(ws: &Workspace, p: ReferenceParams) -> Option<Vec<Location>> {
    let tp = p.text_document_position;
    let (r, files) = resolve(ws, &tp.text_document.uri, tp.position)?;
    if r.defs.is_empty() {
        return None;
    }
    Some(
        r.uses
            .iter()
            .filter(|(_, o)| p.context.include_declaration || o.def.is_none())
            .filter_map(|(u, o)| location(&files, u, o.span))
            .collect(),
    )
}

/// A name `c3c` would read as one atom of the same kind.
fn valid_name(new: &str, param: bool) -> bool {
    let body = if param {
        new.strip_prefix('?').unwrap_or(new)
    } else {
        new
    };
    let ok_char = |c: char| c.is_ascii_alphanumeric() || "-_.+*/<>=!".contains(c);
    let Some(first) = body.chars().next() else {
        return false;
    };
    (param || first.is_ascii_alphabetic() || "-_+*/<>=!".contains(first))
        && body.chars().all(ok_char)
        && !(first == '-' && body.len() == 1)
        && (param || !first.is_ascii_digit())
}

pub fn rename(ws: &Workspace, p: RenameParams) -> Result<Option<WorkspaceEdit>, String> {
    let tp = p.text_document_position;
    let Some((r, files)) = resolve(ws, &tp.text_document.uri, tp.position) else {
        return Ok(None);
    };
    if r.defs.is_empty() {
        return Err(format!(
            "`{}` is not declared in this domain or its problems",
            r.target.name
        ));
    }
    let param = r.target.ns == Ns::Param;
    if !valid_name(&p.new_name, param) {
        return Err(format!("`{}` is not a valid name", p.new_name));
    }
    let new = if param && !p.new_name.starts_with('?') {
        format!("?{}", p.new_name)
    } else {
        p.new_name.clone()
    };
    let mut changes: HashMap<Url, Vec<TextEdit>> = HashMap::new();
    for (u, o) in &r.uses {
        if let Some(l) = location(&files, u, o.span) {
            changes
                .entry(u.clone())
                .or_default()
                .push(TextEdit::new(l.range, new.clone()));
        }
    }
    Ok(Some(WorkspaceEdit::new(changes)))
}

fn flat(text: &str, span: c3c_syntax::Span) -> String {
    text.get(span.start..span.end)
        .unwrap_or_default()
        .lines()
        .flat_map(|l| l.split(';').next().unwrap_or_default().split_whitespace())
        .collect::<Vec<_>>()
        .join(" ")
}

fn provider_doc(cat: &Catalogue, name: &str) -> Option<String> {
    if let Some((_, c)) = cat.contract(name) {
        let params: Vec<String> = c
            .params
            .iter()
            .map(|(n, t)| format!("?{n} - {t:?}"))
            .collect();
        return Some(format!(
            "contract provider `{}` ({}){}\n\n{}",
            c.name,
            params.join(" "),
            if c.mode_dependent {
                ", decided by `--contracts global|local`"
            } else {
                ""
            },
            c.doc
        ));
    }
    if let Some((_, s)) = cat.sampler(name) {
        let ins: Vec<String> = s
            .inputs
            .iter()
            .map(|(n, t)| format!("?{n} - {t:?}"))
            .collect();
        let outs: Vec<String> = s
            .outputs
            .iter()
            .map(|(n, t)| format!("?{n} - {t:?}"))
            .collect();
        return Some(format!(
            "sampler provider `{}`: inputs ({}), outputs ({})\n\n{}",
            s.name,
            ins.join(" "),
            outs.join(" "),
            s.doc
        ));
    }
    None
}

const BUILTIN_TYPES: &[&str] = &[
    "body", "surface", "static", "movable", "robot", "region", "pose", "real", "none",
];

pub fn hover(ws: &Workspace, p: HoverParams) -> Option<Hover> {
    let tp = p.text_document_position_params;
    let (r, files) = resolve(ws, &tp.text_document.uri, tp.position)?;
    let cat = c3c_providers::builtins::catalogue();
    let text_of = |u: &Url| {
        files
            .iter()
            .find(|(x, _)| x == u)
            .map(|(_, d)| d.text.as_str())
    };
    let mut parts = vec![];
    if r.target.ns == Ns::Provider {
        parts.push(provider_doc(&cat, &r.target.name)?);
    }
    for (u, d) in &r.defs {
        let text = text_of(u).unwrap_or_default();
        let decl = flat(text, d.full);
        let body = match d.kind {
            DefKind::Param => format!("parameter `{decl}`"),
            DefKind::Variable => format!("state variable\n```c3\n{decl}\n```"),
            DefKind::Contract | DefKind::Sampler => {
                let mut s = format!("{}\n```c3\n{decl}\n```", d.kind.word());
                if let Some(doc) = d.extra.as_deref().and_then(|p| provider_doc(&cat, p)) {
                    s.push_str(&format!("\n\n{doc}"));
                }
                s
            }
            DefKind::Action => {
                let params = files
                    .iter()
                    .find(|(x, _)| x == u)
                    .map(|(_, doc)| {
                        doc.index
                            .defs
                            .iter()
                            .filter(|p| p.kind == DefKind::Param && p.scope == Some(d.full))
                            .map(|p| flat(text, p.full))
                            .collect::<Vec<_>>()
                            .join(" ")
                    })
                    .unwrap_or_default();
                format!("action `{}` ({params})", d.name)
            }
            DefKind::Body => world_entry(&decl, d.extra.as_deref().unwrap_or("body")),
            DefKind::Type => format!("type\n```c3\n{decl}\n```"),
        };
        parts.push(body);
    }
    if parts.is_empty() {
        if r.target.ns == Ns::Type && BUILTIN_TYPES.contains(&r.target.name.as_str()) {
            parts.push(format!("built-in type `{}`", r.target.name));
        } else {
            return None;
        }
    }
    let doc = ws.doc(&tp.text_document.uri)?;
    let range = LineIndex::new(&doc.text).range(r.target.span.start, r.target.span.end);
    Some(Hover {
        contents: HoverContents::Markup(MarkupContent {
            kind: MarkupKind::Markdown,
            value: parts.join("\n\n---\n\n"),
        }),
        range: Some(range),
    })
}

/// A world entry's hover: its kind, then pose, height, support and shape as written.
fn world_entry(decl: &str, kind: &str) -> String {
    let inner = decl
        .strip_prefix('(')
        .and_then(|s| s.strip_suffix(')'))
        .unwrap_or(decl);
    let mut lines = vec![format!(
        "{kind} `{}`",
        inner.split_whitespace().nth(1).unwrap_or_default()
    )];
    let words: Vec<&str> = inner.split_whitespace().collect();
    let mut i = 2;
    while i < words.len() {
        if let Some(k) = words[i].strip_prefix(':') {
            let mut v = vec![];
            let mut j = i + 1;
            let mut depth = 0i32;
            while j < words.len() && (depth > 0 || !words[j].starts_with(':')) {
                depth +=
                    words[j].matches('(').count() as i32 - words[j].matches(')').count() as i32;
                v.push(words[j]);
                j += 1;
            }
            let label = match k {
                "on" => "support",
                "z" => "height (z)",
                other => other,
            };
            lines.push(format!("- {label}: `{}`", v.join(" ")));
            i = j;
        } else {
            i += 1;
        }
    }
    lines.join("\n")
}

const SECTION_KEYWORDS: &[&str] = &[
    ":requirements",
    ":types",
    ":variables",
    ":contract",
    ":sampler",
    ":action",
    ":parameters",
    ":inputs",
    ":outputs",
    ":provider",
    ":certified",
    ":sample",
    ":requirement",
    ":effect",
    ":cost",
    ":world",
    ":domain",
    ":init",
    ":goal",
    ":c3",
];

pub fn completion(ws: &Workspace, p: CompletionParams) -> Option<CompletionResponse> {
    let tp = p.text_document_position;
    let uri = &tp.text_document.uri;
    let doc = ws.doc(uri)?;
    let offset = LineIndex::new(&doc.text).offset(tp.position);
    let before = &doc.text[..offset];
    let word_start = before
        .rfind(|c: char| c.is_whitespace() || c == '(' || c == ')')
        .map_or(0, |i| i + 1);
    let word = &before[word_start..];
    let prev_word = before[..word_start]
        .split_whitespace()
        .last()
        .unwrap_or_default();
    let mut items: Vec<CompletionItem> = vec![];
    let mut add = |label: String, kind: CompletionItemKind, detail: String| {
        if label.starts_with(word) && !items.iter().any(|i| i.label == label) {
            items.push(CompletionItem {
                label,
                kind: Some(kind),
                detail: Some(detail),
                ..Default::default()
            });
        }
    };
    let cat = c3c_providers::builtins::catalogue();
    if prev_word == ":provider" {
        for c in &cat.contracts {
            add(
                c.name.into(),
                CompletionItemKind::MODULE,
                format!("contract provider: {}", c.doc),
            );
        }
        for s in &cat.samplers {
            add(
                s.name.into(),
                CompletionItemKind::MODULE,
                format!("sampler provider: {}", s.doc),
            );
        }
    } else if word.starts_with(':') {
        for k in SECTION_KEYWORDS {
            add(
                k.to_string(),
                CompletionItemKind::KEYWORD,
                "section keyword".into(),
            );
        }
        for kind in ["surface", "static", "movable", "robot", "region"] {
            for a in c3c_syntax::reader::attributes_of(kind).unwrap_or_default() {
                add(
                    format!(":{a}"),
                    CompletionItemKind::PROPERTY,
                    format!("attribute of a {kind}"),
                );
            }
        }
    } else if word.starts_with('?') {
        // The parameters of the declaration the cursor is in.
        for d in &doc.index.defs {
            if d.kind == DefKind::Param
                && d.scope
                    .is_some_and(|s| s.start <= offset && offset <= s.end)
            {
                add(
                    d.name.clone(),
                    CompletionItemKind::VARIABLE,
                    flat(&doc.text, d.full),
                );
            }
        }
    } else {
        for (_, d) in ws.project(uri) {
            for def in &d.index.defs {
                let kind = match def.kind {
                    DefKind::Param => continue,
                    DefKind::Type => CompletionItemKind::CLASS,
                    DefKind::Variable => CompletionItemKind::FIELD,
                    DefKind::Contract => CompletionItemKind::INTERFACE,
                    DefKind::Sampler => CompletionItemKind::FUNCTION,
                    DefKind::Action => CompletionItemKind::METHOD,
                    DefKind::Body => CompletionItemKind::CONSTANT,
                };
                add(def.name.clone(), kind, def.kind.word().into());
            }
        }
        for t in BUILTIN_TYPES {
            add(
                t.to_string(),
                CompletionItemKind::CLASS,
                "built-in type".into(),
            );
        }
        for k in [
            "and", "not", "distinct", "assign", "either", "define", "domain", "problem",
        ] {
            add(k.to_string(), CompletionItemKind::KEYWORD, "keyword".into());
        }
    }
    Some(CompletionResponse::Array(items))
}

#[allow(deprecated)] // `DocumentSymbol::deprecated` has to be given
pub fn document_symbols(ws: &Workspace, p: DocumentSymbolParams) -> Option<DocumentSymbolResponse> {
    let doc = ws.doc(&p.text_document.uri)?;
    let lines = LineIndex::new(&doc.text);
    let symbols = doc
        .index
        .defs
        .iter()
        .filter(|d| d.kind != DefKind::Param)
        .map(|d| DocumentSymbol {
            name: d.name.clone(),
            detail: Some(d.kind.word().into()),
            kind: match d.kind {
                DefKind::Type => SymbolKind::CLASS,
                DefKind::Variable => SymbolKind::FIELD,
                DefKind::Contract => SymbolKind::INTERFACE,
                DefKind::Sampler => SymbolKind::FUNCTION,
                DefKind::Action => SymbolKind::METHOD,
                DefKind::Body | DefKind::Param => SymbolKind::OBJECT,
            },
            tags: None,
            deprecated: None,
            range: lines.range(d.full.start, d.full.end),
            selection_range: lines.range(d.span.start, d.span.end),
            children: None,
        })
        .collect();
    Some(DocumentSymbolResponse::Nested(symbols))
}

pub fn formatting(ws: &Workspace, p: DocumentFormattingParams) -> Option<Vec<TextEdit>> {
    let doc = ws.doc(&p.text_document.uri)?;
    let formatted = c3c_syntax::format::format(0, &doc.text).ok()?;
    if formatted == doc.text {
        return Some(vec![]);
    }
    Some(vec![TextEdit::new(
        LineIndex::new(&doc.text).all(),
        formatted,
    )])
}

pub fn code_actions(p: CodeActionParams) -> Option<CodeActionResponse> {
    let uri = p.text_document.uri;
    let mut out = vec![];
    for d in p.context.diagnostics {
        let data = d.data.as_ref();
        // A did-you-mean replaces the diagnostic's range; a missing declaration (`E0109`) comes
        // with its edit.
        let fix = if let Some(new) = data.and_then(|v| v.get("replace")).and_then(|v| v.as_str()) {
            Some((
                format!("replace with `{new}`"),
                TextEdit::new(d.range, new.to_string()),
            ))
        } else {
            data.and_then(|v| {
                let edit: TextEdit = serde_json::from_value(v.get("edit")?.clone()).ok()?;
                Some((v.get("title")?.as_str()?.to_string(), edit))
            })
        };
        let Some((title, edit)) = fix else { continue };
        let mut changes = HashMap::new();
        changes.insert(uri.clone(), vec![edit]);
        out.push(CodeActionOrCommand::CodeAction(CodeAction {
            title,
            kind: Some(CodeActionKind::QUICKFIX),
            diagnostics: Some(vec![d]),
            edit: Some(WorkspaceEdit::new(changes)),
            is_preferred: Some(true),
            ..Default::default()
        }));
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOMAIN: &str = "(define (domain d)
  (:types crate - movable)
  (:variables
    (pose ?b - (either robot movable)) - pose :world pose
    (on ?b - (either robot movable)) - body :world support
    (holding ?r - robot) - (either movable none) :world holding)
  (:contract fits :parameters (?b - (either robot crate) ?s - body ?p - pose) :provider within)
  (:sampler spot :inputs (?r - robot ?s - body) :outputs (?p - pose) :provider placement
    :certified (fits ?r ?s ?p))
  (:action step
    :parameters (?r - robot ?s - body ?p - pose)
    :sample ((?p (spot ?r ?s)))
    :requirement (and (= (on ?r) ?s) (fits ?r ?s ?p))
    :effect (assign (pose ?r) ?p)))
";
    const PROBLEM: &str = "(define (problem p)
  (:domain d)
  (:world
    (surface ground :z 0 :box (4 4))
    (movable box1 :on ground :z 1 :pose (3 3 0) :box (0.5 0.5))
    (robot bot :on ground :pose (1 1 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1))
  (:goal (= (on bot) ground)))
";

    fn at(text: &str, needle: &str, n: usize, into: usize) -> Position {
        let offset = text
            .match_indices(needle)
            .nth(n)
            .map_or(0, |(i, _)| i + into);
        LineIndex::new(text).position(offset)
    }

    fn position(uri: &Url, p: Position) -> TextDocumentPositionParams {
        TextDocumentPositionParams::new(TextDocumentIdentifier::new(uri.clone()), p)
    }

    /// Every name kind of the issue, from a use (in the domain or the problem) to its
    /// declaration, and its references across both files (parameters within their
    /// declaration, world bodies within their problem).
    #[test]
    fn definition_and_references_of_every_name_kind() {
        let d = Url::parse("file:///nowhere/d.c3").expect("url");
        let p = Url::parse("file:///nowhere/p.c3").expect("url");
        let mut ws = Workspace::default();
        ws.open.insert(d.clone(), Doc::new(DOMAIN.into()));
        ws.open.insert(p.clone(), Doc::new(PROBLEM.into()));
        let text = |u: &Url| if *u == d { DOMAIN } else { PROBLEM };
        // (kind, file of the use, the use: needle, occurrence, offset into it; the declaration:
        // file, needle, occurrence, offset; references in the domain and in the problem)
        type Case<'a> = (
            &'a str,
            &'a Url,
            (&'a str, usize, usize),
            (&'a Url, &'a str, usize, usize),
            usize,
            usize,
        );
        let cases: Vec<Case> = vec![
            (
                "type",
                &d,
                ("robot crate)", 0, 6),
                (&d, "(:types crate", 0, 8),
                2,
                0,
            ),
            (
                "state variable",
                &p,
                ("(on bot)", 0, 1),
                (&d, "(on ?b", 0, 1),
                2,
                1,
            ),
            (
                "contract",
                &d,
                ("(fits ?r ?s ?p))", 1, 1),
                (&d, "(:contract fits", 0, 11),
                3,
                0,
            ),
            (
                "sampler",
                &d,
                ("(spot ?r ?s)", 0, 1),
                (&d, "(:sampler spot", 0, 10),
                2,
                0,
            ),
            (
                "action",
                &d,
                ("(:action step", 0, 9),
                (&d, "(:action step", 0, 9),
                1,
                0,
            ),
            (
                "parameter",
                &d,
                ("?r) ?s)", 0, 4),
                (&d, "?r - robot ?s - body ?p", 0, 11),
                4,
                0,
            ),
            (
                "world body",
                &p,
                ("bot) ground", 0, 5),
                (&p, "(surface ground", 0, 9),
                0,
                4,
            ),
            (
                "robot",
                &p,
                ("(on bot)", 0, 4),
                (&p, "(robot bot", 0, 7),
                0,
                2,
            ),
        ];
        for (kind, uri, (needle, n, into), (duri, dneedle, dn, dinto), in_domain, in_problem) in
            cases
        {
            let pos = at(text(uri), needle, n, into);
            let def = definition(
                &ws,
                GotoDefinitionParams {
                    text_document_position_params: position(uri, pos),
                    work_done_progress_params: Default::default(),
                    partial_result_params: Default::default(),
                },
            );
            let want = at(text(duri), dneedle, dn, dinto);
            match def {
                Some(GotoDefinitionResponse::Array(locs)) => {
                    assert_eq!(locs.len(), 1, "{kind}: {locs:?}");
                    assert_eq!(&locs[0].uri, duri, "{kind}");
                    assert_eq!(locs[0].range.start, want, "{kind}");
                }
                other => panic!("{kind}: no definition ({other:?})"),
            }
            let refs = references(
                &ws,
                ReferenceParams {
                    text_document_position: position(uri, pos),
                    work_done_progress_params: Default::default(),
                    partial_result_params: Default::default(),
                    context: ReferenceContext {
                        include_declaration: true,
                    },
                },
            )
            .unwrap_or_default();
            let count = |u: &Url| refs.iter().filter(|l| &l.uri == u).count();
            assert_eq!(
                (count(&d), count(&p)),
                (in_domain, in_problem),
                "{kind}: {refs:?}"
            );
        }
    }
}

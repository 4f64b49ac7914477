//! Lint levels: which warnings are allowed (not shown) and which are denied (shown as errors).
//! Three sources, from the most specific: an inline `; c3c: allow(CODE, ...)` comment on a
//! declaration, the command line (`--allow CODE`, `--deny CODE`, `--deny warnings`), and the
//! `[lint]` table of a project file `c3c.toml`. Everything here takes text, not paths: finding
//! and reading `c3c.toml` is the binary's business.
//!
//! A selector is a code (`W0006`), a rule name (`action-never-applicable`) or `warnings` (every
//! warning). Errors cannot be allowed; an unknown selector, or an attempt to allow an error, is
//! an `E0009 bad-lint-setting` diagnostic at the selector (with a did-you-mean).

use c3c_syntax::diagnostics::{codes, did_you_mean, Code, Diagnostic, Label, Severity};
use c3c_syntax::span::{FileId, Span};

/// What a selector names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selector {
    Code(Code),
    /// Every warning.
    Warnings,
}

impl Selector {
    fn matches(self, c: Code) -> bool {
        match self {
            Selector::Code(x) => x == c,
            Selector::Warnings => true,
        }
    }
    fn is_group(self) -> bool {
        self == Selector::Warnings
    }
}

/// A level given to warnings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    Allow,
    Deny,
}

/// Where a setting comes from, by increasing priority.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Origin {
    /// The `[lint]` table of `c3c.toml`.
    ConfigFile,
    /// `--allow` / `--deny`.
    CommandLine,
}

/// One setting: a level for the warnings a selector names.
#[derive(Clone, Copy, Debug)]
pub struct Setting {
    pub selector: Selector,
    pub level: Level,
    pub origin: Origin,
}

/// The settings of the command line and the project file together, and the inline allows of
/// the source files.
#[derive(Clone, Debug, Default)]
pub struct Levels {
    pub settings: Vec<Setting>,
    pub inline: Vec<InlineAllow>,
}

/// An inline `; c3c: allow(...)` comment and the form (declaration) it applies to.
#[derive(Clone, Debug)]
pub struct InlineAllow {
    pub codes: Vec<Code>,
    /// The form it covers: diagnostics whose primary label lies inside it are allowed.
    pub form: Span,
}

/// Reads a selector as written; `Err` is the message and the help of the diagnostic.
pub fn parse_selector(text: &str, level: Level) -> Result<Selector, (String, Option<String>)> {
    let t = text.trim();
    if t == "warnings" {
        return Ok(Selector::Warnings);
    }
    let found = codes::ALL
        .iter()
        .find(|c| c.code.eq_ignore_ascii_case(t) || c.name == t);
    match found {
        Some(c) if c.code.starts_with('E') && level == Level::Allow => Err((
            format!(
                "`{t}` is an error ({} {}): errors cannot be allowed",
                c.code, c.name
            ),
            Some("fix the input instead; only warnings (W codes) can be allowed".to_string()),
        )),
        Some(c) => Ok(Selector::Code(*c)),
        None => {
            let candidates = codes::ALL
                .iter()
                .flat_map(|c| [c.code, c.name])
                .chain(["warnings"]);
            let help = did_you_mean(t, candidates)
                .map(|s| format!("did you mean `{s}`?"))
                .or_else(|| Some("`c3c lint --list` prints every code and name".to_string()));
            Err((format!("unknown lint code or name `{t}`"), help))
        }
    }
}

fn setting_error(message: String, help: Option<String>, at: Option<Span>) -> Diagnostic {
    let d = match at {
        Some(span) => Diagnostic::error(
            codes::BAD_LINT_SETTING,
            message,
            Label::new(span, "not a lint this setting can name"),
        ),
        None => Diagnostic::global(codes::BAD_LINT_SETTING, message),
    };
    match help {
        Some(h) => d.with_help(h),
        None => d,
    }
}

/// The command-line settings (`--allow`, `--deny`), in order. Each bad selector is a
/// diagnostic without a place, naming the flag.
pub fn command_line(allow: &[String], deny: &[String]) -> (Vec<Setting>, Vec<Diagnostic>) {
    let mut out = vec![];
    let mut diags = vec![];
    for (list, level, flag) in [
        (allow, Level::Allow, "--allow"),
        (deny, Level::Deny, "--deny"),
    ] {
        for s in list {
            match parse_selector(s, level) {
                Ok(selector) => out.push(Setting {
                    selector,
                    level,
                    origin: Origin::CommandLine,
                }),
                Err((m, h)) => diags.push(setting_error(format!("`{flag} {s}`: {m}"), h, None)),
            }
        }
    }
    (out, diags)
}

#[derive(serde::Deserialize)]
struct ConfigFile {
    #[serde(default)]
    lint: Option<LintTable>,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct LintTable {
    #[serde(default)]
    allow: Vec<toml::Spanned<String>>,
    #[serde(default)]
    deny: Vec<toml::Spanned<String>>,
}

/// The `[lint]` settings of a `c3c.toml` held in `file` (`allow = [...]`, `deny = [...]`).
/// Other top-level tables are ignored (they belong to other commands); a syntax error, an
/// unknown key of `[lint]` or a bad selector is an `E0009` diagnostic at its place.
pub fn config_file(text: &str, file: FileId) -> (Vec<Setting>, Vec<Diagnostic>) {
    let mut diags = vec![];
    let parsed: ConfigFile = match toml::from_str(text) {
        Ok(c) => c,
        Err(e) => {
            let span = e
                .span()
                .map(|r| Span::new(file, r.start, r.end.max(r.start)));
            let message = format!("`c3c.toml` cannot be read: {}", e.message());
            let d = match span {
                Some(s) => {
                    Diagnostic::error(codes::BAD_LINT_SETTING, message, Label::new(s, "here"))
                }
                None => setting_error(message, None, None),
            };
            diags.push(d.with_help(
                "the project file takes `[lint]` with `allow = [\"W0006\"]` and `deny = [\"warnings\"]`",
            ));
            return (vec![], diags);
        }
    };
    let mut out = vec![];
    let Some(lint) = parsed.lint else {
        return (out, diags);
    };
    for (list, level) in [(&lint.allow, Level::Allow), (&lint.deny, Level::Deny)] {
        for s in list {
            let r = s.span();
            let span = Span::new(file, r.start, r.end);
            match parse_selector(s.get_ref(), level) {
                Ok(selector) => out.push(Setting {
                    selector,
                    level,
                    origin: Origin::ConfigFile,
                }),
                Err((m, h)) => diags.push(setting_error(m, h, Some(span))),
            }
        }
    }
    (out, diags)
}

/// The inline allows of one source file: a comment `; c3c: allow(CODE, ...)` at the end of the
/// first line of a form applies to the outermost form starting on that line; a comment alone
/// on its line applies to the outermost form starting on the next line. Diagnostics whose
/// primary label lies inside that form are allowed. A comment starting `c3c:` that is not a
/// well-formed `allow(...)`, an unknown code and an error code are `E0009` diagnostics.
pub fn inline_allows(text: &str, file: FileId) -> (Vec<InlineAllow>, Vec<Diagnostic>) {
    let mut diags = vec![];
    // Forms: (start, end) byte offsets, outermost first per start line.
    let mut forms: Vec<(usize, usize)> = vec![];
    let mut open: Vec<usize> = vec![];
    // Comments: (line start offset, comment start offset, comment text end, alone on line).
    let mut comments: Vec<(usize, usize, usize, bool)> = vec![];
    let bytes = text.as_bytes();
    let mut i = 0;
    let mut line_start = 0;
    let mut line_has_code = false;
    while i < bytes.len() {
        match bytes[i] {
            b'\n' => {
                line_start = i + 1;
                line_has_code = false;
            }
            b';' => {
                let end = text[i..].find('\n').map_or(text.len(), |n| i + n);
                comments.push((line_start, i, end, !line_has_code));
                i = end;
                continue;
            }
            b'(' => {
                open.push(i);
                line_has_code = true;
            }
            b')' => {
                if let Some(s) = open.pop() {
                    forms.push((s, i + 1));
                }
                line_has_code = true;
            }
            c if !c.is_ascii_whitespace() => line_has_code = true,
            _ => {}
        }
        i += 1;
    }
    let line_end = |from: usize| text[from..].find('\n').map_or(text.len(), |n| from + n);
    let mut out = vec![];
    for (ls, cs, ce, alone) in comments {
        let body = text[cs..ce].trim_start_matches(';').trim_start();
        let Some(rest) = body.strip_prefix("c3c:") else {
            continue;
        };
        let rest_at = ce - rest.len();
        let whole = Span::new(file, cs, ce);
        let r = rest.trim_start();
        let r_at = rest_at + (rest.len() - r.len());
        let list = r
            .strip_prefix("allow(")
            .and_then(|x| x.find(')').map(|n| (&x[..n], r_at + 6)));
        let Some((list, list_at)) = list else {
            diags.push(
                Diagnostic::error(
                    codes::BAD_LINT_SETTING,
                    "a `c3c:` comment must be `c3c: allow(CODE, ...)`",
                    Label::new(whole, "not understood"),
                )
                .with_help("for example `; c3c: allow(W0006)`"),
            );
            continue;
        };
        // The form: the outermost one starting on this line (or, for a comment alone on its
        // line, on the next line).
        let (from, to) = if alone {
            let next = (ce + 1).min(text.len());
            (next, line_end(next))
        } else {
            (ls, cs)
        };
        let form = forms
            .iter()
            .filter(|(s, _)| *s >= from && *s < to.max(from + 1) && *s < text.len())
            .max_by_key(|(s, e)| (e - s, std::cmp::Reverse(*s)))
            .copied();
        let mut codes_here = vec![];
        let mut at = list_at;
        for item in list.split(',') {
            let t = item.trim();
            let t_at = at + (item.len() - item.trim_start().len());
            at += item.len() + 1;
            if t.is_empty() {
                continue;
            }
            let span = Span::new(file, t_at, t_at + t.len());
            match parse_selector(t, Level::Allow) {
                Ok(Selector::Code(c)) => codes_here.push(c),
                Ok(Selector::Warnings) => codes_here.extend(
                    codes::ALL
                        .iter()
                        .filter(|c| c.code.starts_with('W'))
                        .copied(),
                ),
                Err((m, h)) => diags.push(setting_error(m, h, Some(span))),
            }
        }
        match form {
            Some((s, e)) => out.push(InlineAllow {
                codes: codes_here,
                form: Span::new(file, s, e),
            }),
            None => diags.push(
                Diagnostic::error(
                    codes::BAD_LINT_SETTING,
                    "this `c3c: allow(...)` comment is on no declaration",
                    Label::new(whole, "applies to nothing"),
                )
                .with_help(
                    "put it at the end of a declaration's first line, or alone on the line before it",
                ),
            ),
        }
    }
    (out, diags)
}

/// Applies the levels: allowed warnings are dropped; denied ones become errors, with a note
/// saying by what. Errors are never changed. Inline allows come first, then the settings in
/// this order: a code on the command line, a code in the file, `warnings` on the command
/// line, `warnings` in the file.
pub fn apply(diags: Vec<Diagnostic>, levels: &Levels) -> Vec<Diagnostic> {
    let mut out = vec![];
    for mut d in diags {
        if d.severity == Severity::Error {
            out.push(d);
            continue;
        }
        let inline = d.primary.as_ref().is_some_and(|p| {
            levels.inline.iter().any(|a| {
                a.form.file == p.span.file
                    && a.form.start <= p.span.start
                    && p.span.end <= a.form.end
                    && a.codes.contains(&d.code)
            })
        });
        if inline {
            continue;
        }
        let best = levels
            .settings
            .iter()
            .filter(|s| s.selector.matches(d.code))
            .max_by_key(|s| (!s.selector.is_group(), s.origin));
        match best.map(|s| (s.level, s)) {
            Some((Level::Allow, _)) => continue,
            Some((Level::Deny, s)) => {
                let what = match s.selector {
                    Selector::Warnings => "warnings".to_string(),
                    Selector::Code(c) => c.code.to_string(),
                };
                let by = match s.origin {
                    Origin::CommandLine => format!("`--deny {what}`"),
                    Origin::ConfigFile => format!("`deny = [\"{what}\"]` in `c3c.toml`"),
                };
                d.severity = Severity::Error;
                d = d.with_note(format!("a warning made an error by {by}"));
                out.push(d);
            }
            None => out.push(d),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(code: Code, file: FileId, start: usize, end: usize) -> Diagnostic {
        Diagnostic::warning(code, "w", Label::new(Span::new(file, start, end), "x"))
    }

    #[test]
    fn selectors_are_codes_names_or_warnings() {
        assert_eq!(
            parse_selector("W0006", Level::Allow),
            Ok(Selector::Code(codes::NEVER_APPLICABLE))
        );
        assert_eq!(
            parse_selector("action-never-applicable", Level::Allow),
            Ok(Selector::Code(codes::NEVER_APPLICABLE))
        );
        assert_eq!(
            parse_selector("warnings", Level::Deny),
            Ok(Selector::Warnings)
        );
        let (m, h) = parse_selector("W0066", Level::Allow).unwrap_err();
        assert_eq!(m, "unknown lint code or name `W0066`");
        assert_eq!(h.as_deref(), Some("did you mean `W0006`?"));
        let (m, _) = parse_selector("E0300", Level::Allow).unwrap_err();
        assert!(m.contains("errors cannot be allowed"), "{m}");
        assert!(parse_selector("E0300", Level::Deny).is_ok());
    }

    #[test]
    fn inline_comment_covers_the_declaration_on_its_line_or_the_next() {
        let text = "(define (domain d)\n  (:action a ; c3c: allow(W0003)\n    :p x)\n  ; c3c: allow(unused-sampler, W0001)\n  (:sampler s :q y)\n  (:action b :p z))\n";
        let (allows, diags) = inline_allows(text, 0);
        assert!(diags.is_empty(), "{diags:?}");
        assert_eq!(allows.len(), 2);
        let a = text.find("(:action a").unwrap();
        assert_eq!(allows[0].form.start, a);
        assert_eq!(
            &text[a..allows[0].form.end],
            "(:action a ; c3c: allow(W0003)\n    :p x)"
        );
        assert_eq!(allows[0].codes, vec![codes::UNCONSTRAINED_PARAMETER]);
        assert_eq!(allows[1].form.start, text.find("(:sampler").unwrap());
        assert_eq!(
            allows[1].codes,
            vec![codes::UNUSED_SAMPLER, codes::UNCERTIFIED_OUTPUT]
        );
        let b = text.find("(:action b").unwrap();
        let levels = Levels {
            settings: vec![],
            inline: allows,
        };
        let kept = apply(
            vec![
                w(codes::UNCONSTRAINED_PARAMETER, 0, a + 3, a + 5),
                w(codes::UNCONSTRAINED_PARAMETER, 0, b + 3, b + 5),
                w(codes::UNUSED_CONTRACT, 0, a + 3, a + 5),
            ],
            &levels,
        );
        assert_eq!(kept.len(), 2);
        assert_eq!(kept[0].primary.as_ref().map(|l| l.span.start), Some(b + 3));
        assert_eq!(kept[1].code, codes::UNUSED_CONTRACT);
    }

    #[test]
    fn bad_inline_comments_are_diagnostics_at_their_place() {
        let text = "(define (domain d)\n  (:action a ; c3c: allow(W0066, E0100)\n    :p x)\n  (:action b ; c3c: alow(W0003)\n :p y))\n";
        let (_, diags) = inline_allows(text, 0);
        let msgs: Vec<(&str, &str)> = diags
            .iter()
            .map(|d| {
                let s = d.primary.as_ref().map_or(Span::default(), |l| l.span);
                (d.message.as_str(), &text[s.start..s.end])
            })
            .collect();
        assert_eq!(msgs.len(), 3, "{msgs:?}");
        assert_eq!(msgs[0], ("unknown lint code or name `W0066`", "W0066"));
        assert!(msgs[1].0.contains("errors cannot be allowed") && msgs[1].1 == "E0100");
        assert_eq!(
            msgs[2].0,
            "a `c3c:` comment must be `c3c: allow(CODE, ...)`"
        );
    }

    #[test]
    fn config_file_settings_and_priorities() {
        let (s, d) = config_file("[lint]\nallow = [\"W0006\"]\ndeny = [\"warnings\"]\n", 1);
        assert!(d.is_empty());
        let (cl, d2) = command_line(&["W0007".into()], &["W0006".into()]);
        assert!(d2.is_empty());
        let levels = Levels {
            settings: s.into_iter().chain(cl).collect(),
            inline: vec![],
        };
        let out = apply(
            vec![
                w(codes::NEVER_APPLICABLE, 0, 0, 1),
                w(codes::UNUSED_CONTRACT, 0, 0, 1),
                w(codes::UNUSED_SAMPLER, 0, 0, 1),
            ],
            &levels,
        );
        // W0006: the command line's deny beats the file's allow; W0007 allowed on the command
        // line; W0002 denied by the file's `warnings`.
        assert_eq!(out.len(), 2);
        assert_eq!(out[0].code, codes::NEVER_APPLICABLE);
        assert_eq!(out[0].severity, Severity::Error);
        assert!(out[0].notes[0].contains("`--deny W0006`"));
        assert_eq!(out[1].code, codes::UNUSED_SAMPLER);
        assert!(out[1].notes[0].contains("c3c.toml"));
    }

    #[test]
    fn bad_config_files_are_located() {
        let text = "[lint]\nallow = [\"W006\", \"E0202\"]\n";
        let (_, d) = config_file(text, 3);
        assert_eq!(d.len(), 2);
        let s = d[0].primary.as_ref().map(|l| l.span).unwrap_or_default();
        assert_eq!((s.file, &text[s.start..s.end]), (3, "\"W006\""));
        assert_eq!(d[0].help.as_deref(), Some("did you mean `W0006`?"));
        let (_, d) = config_file("[lint]\nalow = []\n", 0);
        assert_eq!(d.len(), 1);
        assert!(d[0].message.contains("alow"), "{}", d[0].message);
        assert!(d[0].primary.is_some());
        let (s, d) = config_file("[other]\nx = 1\n", 0);
        assert!(s.is_empty() && d.is_empty());
    }
}

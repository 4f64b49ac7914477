//! `c3c lint`: check a domain (and a problem) and report errors and lint findings.

use super::{json_text, load_files};
use c3c::diagnostics::{codes, render_human, Diagnostic, Severity};
use c3c::driver;
use c3c::model::lints::suppress::{self, Levels};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The project file's name.
const PROJECT_FILE: &str = "c3c.toml";

#[derive(Clone, Copy, clap::ValueEnum, PartialEq)]
pub enum LintFormat {
    Human,
    Json,
}

#[derive(clap::Args)]
pub struct Args {
    #[arg(required_unless_present = "list")]
    domain: Option<PathBuf>,
    problem: Option<PathBuf>,
    #[arg(long, value_enum, default_value = "human")]
    format: LintFormat,
    /// List every diagnostic code and exit (no file needed).
    #[arg(long)]
    list: bool,
    /// Do not report this warning (a code such as W0006, a name such as
    /// action-never-applicable, or `warnings`); repeatable.
    #[arg(long, value_name = "CODE")]
    allow: Vec<String>,
    /// Report this warning as an error, failing the exit code (`--deny warnings`: every
    /// warning); repeatable.
    #[arg(long, value_name = "CODE")]
    deny: Vec<String>,
    /// Do not read a `c3c.toml` project file.
    #[arg(long)]
    no_config: bool,
}

/// The nearest `c3c.toml`: in the domain file's folder, then in each parent folder.
fn find_project_file(domain: &Path) -> Option<PathBuf> {
    let start = std::path::absolute(domain).ok()?;
    start
        .ancestors()
        .skip(1)
        .map(|d| d.join(PROJECT_FILE))
        .find(|p| p.is_file())
}

pub fn run(a: Args) -> ExitCode {
    if a.list {
        for c in codes::ALL {
            println!("{}  {:<28} {}", c.code, c.name, c.summary);
        }
        return ExitCode::SUCCESS;
    }
    let Some(domain) = a.domain else {
        eprintln!("error: a DOMAIN is required (unless --list)");
        return ExitCode::from(2);
    };
    let mut loaded = load_files(&domain, a.problem.as_deref());
    match loaded.instance() {
        Ok(inst) => loaded.diagnostics.extend(driver::instance_lints(&inst)),
        Err(e) if e.is_internal() => {
            eprintln!("error: {e}");
            return super::internal_error();
        }
        Err(e) => loaded.diagnostics.extend(e.diagnostic().cloned()),
    }
    // Lint levels: the project file, the command line, the inline comments of each file.
    let mut levels = Levels::default();
    let mut setting_diags: Vec<Diagnostic> = vec![];
    let (cli, cli_diags) = suppress::command_line(&a.allow, &a.deny);
    let bad_command_line = !cli_diags.is_empty();
    if !a.no_config {
        if let Some(path) = find_project_file(&domain) {
            match std::fs::read_to_string(&path) {
                Ok(text) => {
                    // Shown relative to the current folder when it is below it.
                    let shown = std::env::current_dir()
                        .ok()
                        .and_then(|cwd| path.strip_prefix(cwd).ok().map(Path::to_path_buf))
                        .unwrap_or_else(|| path.clone());
                    let id = loaded.sources.add(shown.display().to_string(), text);
                    let text = loaded.sources.files[id].text.clone();
                    let (s, d) = suppress::config_file(&text, id);
                    levels.settings.extend(s);
                    setting_diags.extend(d);
                }
                Err(e) => setting_diags.push(Diagnostic::global(
                    codes::IO,
                    format!("cannot read `{}`: {e}", path.display()),
                )),
            }
        }
    }
    levels.settings.extend(cli);
    setting_diags.extend(cli_diags);
    for id in 0..loaded.sources.files.len() {
        if loaded.sources.files[id].name.ends_with(PROJECT_FILE) {
            continue;
        }
        let (allows, d) = suppress::inline_allows(&loaded.sources.files[id].text, id);
        levels.inline.extend(allows);
        setting_diags.extend(d);
    }
    let mut diagnostics = setting_diags;
    diagnostics.extend(suppress::apply(
        std::mem::take(&mut loaded.diagnostics),
        &levels,
    ));
    loaded.diagnostics = diagnostics;
    match a.format {
        LintFormat::Human => {
            let color = std::io::stdout().is_terminal();
            print!(
                "{}",
                render_human(&loaded.diagnostics, &loaded.sources, color)
            );
            if loaded.diagnostics.is_empty() {
                println!("no findings");
            }
        }
        LintFormat::Json => {
            match json_text(&c3c::diagnostics::render_json(
                &loaded.diagnostics,
                &loaded.sources,
            )) {
                Ok(text) => print!("{text}"),
                Err(code) => return code,
            }
        }
    }
    if bad_command_line || loaded.diagnostics.iter().any(|d| d.code == codes::IO) {
        // A file that cannot be read, or a flag naming no lint, is an input error.
        ExitCode::from(2)
    } else if loaded
        .diagnostics
        .iter()
        .any(|d| d.severity == Severity::Error)
    {
        ExitCode::from(1)
    } else {
        // Warnings (not denied) are shown but do not fail: `--deny warnings` to gate on them.
        ExitCode::SUCCESS
    }
}

//! `c3c fmt`: format `.c3` files in place, or check that they are formatted (`--check`: exit 1
//! and a unified diff for every file that would change). The layout rules are in
//! `docs/editors.md`; the formatter is `c3c::syntax::format`.

use super::{read_source, usage_error};
use c3c::diagnostics::render_human;
use c3c::syntax::SourceMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Files to format, or folders to search for `.c3` files (default: the current folder).
    files: Vec<PathBuf>,
    /// Do not write: exit 1 and show a diff when a file is not formatted.
    #[arg(long)]
    check: bool,
}

/// The `.c3` files of `path` (itself when it is a file; every `.c3` below it, sorted, when it is
/// a folder, skipping `target/`, `node_modules/` and hidden folders).
fn c3_files(path: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    if !path.is_dir() {
        out.push(path.to_path_buf());
        return Ok(());
    }
    let mut entries: Vec<PathBuf> = std::fs::read_dir(path)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    for e in entries {
        let name = e.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if e.is_dir() {
            if name.starts_with('.') || name == "target" || name == "node_modules" {
                continue;
            }
            c3_files(&e, out)?;
        } else if name.ends_with(".c3") {
            out.push(e);
        }
    }
    Ok(())
}

pub fn run(a: Args) -> ExitCode {
    let roots = if a.files.is_empty() {
        vec![PathBuf::from(".")]
    } else {
        a.files
    };
    let mut files = Vec::new();
    for r in &roots {
        if let Err(e) = c3_files(r, &mut files) {
            eprintln!("error: cannot read `{}`: {e}", r.display());
            return usage_error();
        }
    }
    let color = std::io::stderr().is_terminal();
    let mut sources = SourceMap::default();
    let (mut failed, mut unformatted) = (false, 0usize);
    for path in &files {
        let id = match read_source(&mut sources, path) {
            Ok(id) => id,
            Err(d) => {
                eprint!("{}", render_human(&[*d], &sources, color));
                failed = true;
                continue;
            }
        };
        let text = sources.file(id).map(|f| f.text.clone()).unwrap_or_default();
        let formatted = match c3c::syntax::format::format(id, &text) {
            Ok(t) => t,
            Err(d) => {
                eprint!("{}", render_human(&[*d], &sources, color));
                failed = true;
                continue;
            }
        };
        if formatted == text {
            continue;
        }
        unformatted += 1;
        if a.check {
            let name = path.display().to_string();
            print!(
                "{}",
                similar::TextDiff::from_lines(&text, &formatted)
                    .unified_diff()
                    .context_radius(3)
                    .header(&name, &format!("{name} (formatted)"))
            );
        } else if let Err(e) = std::fs::write(path, &formatted) {
            eprintln!("error: cannot write `{}`: {e}", path.display());
            failed = true;
        }
    }
    if failed {
        return usage_error();
    }
    if a.check && unformatted > 0 {
        eprintln!(
            "{} of {} files would be reformatted (run `c3c fmt` to format them)",
            unformatted,
            files.len()
        );
        return ExitCode::from(1);
    }
    ExitCode::SUCCESS
}

//! The subcommands of the `c3c` binary, one file each, and what they share: reading files into
//! a source map, writing outputs, reporting diagnostics, exit codes. The library does no IO;
//! everything that touches a file or the terminal is here.

pub mod bench;
pub mod fmt;
pub mod gen;
pub mod lint;
pub mod lsp;
pub mod plan;
pub mod ranges;
pub mod render;
pub mod run;
pub mod validate;
pub mod world;

use c3c::compile::Instance;
use c3c::diagnostics::{codes, render_human, Diagnostic, Label};
use c3c::driver::{self, Input, Loaded};
use c3c::syntax::{SourceMap, Span};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

pub const EXIT_HELP: &str = "\
Exit codes:
  0  success: a plan was found (plan), no errors (lint: warnings do not fail unless denied, `--deny warnings`), output written (world)
  1  no plan (status unsolved or infeasible), or lint errors (invalid files, denied warnings)
  2  usage or input error: bad arguments, unreadable files, invalid files (plan, world, render)
  3  internal error: a bug in c3c";

/// Exit code 2: a usage or input error.
pub fn usage_error() -> ExitCode {
    ExitCode::from(2)
}

/// Exit code 3: an internal error (a plan failed re-validation, or another bug in c3c).
pub fn internal_error() -> ExitCode {
    ExitCode::from(3)
}

/// The contract mode of `motion` and `carry`, as the command line names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Contracts {
    /// Same connected component of the freespace (the paper's global reactive approach).
    Global,
    /// Collision-free straight-line sweep (the paper's local reactive baseline).
    Local,
}

/// What drives Walk and Push-Walk under global contracts, as the command line names it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum ExecutorArg {
    /// The reactive layer on the certified freespace component (a stall is a replan).
    #[default]
    Reactive,
    /// A shortest route of the map's component, followed with straight segments.
    Route,
}

impl From<ExecutorArg> for c3c::execution::executive::Executor {
    fn from(e: ExecutorArg) -> Self {
        match e {
            ExecutorArg::Reactive => c3c::execution::executive::Executor::Reactive,
            ExecutorArg::Route => c3c::execution::executive::Executor::Route,
        }
    }
}

impl From<Contracts> for c3c::contracts::Mode {
    fn from(c: Contracts) -> Self {
        match c {
            Contracts::Global => c3c::contracts::Mode::Global,
            Contracts::Local => c3c::contracts::Mode::Local,
        }
    }
}

/// Writes `text` to `path`, or to standard output without one.
pub fn write_output(path: Option<&Path>, text: &str) -> Result<(), ExitCode> {
    match path {
        Some(p) => std::fs::write(p, text).map_err(|e| {
            eprintln!("error: cannot write `{}`: {e}", p.display());
            usage_error()
        }),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

/// A document as pretty JSON with a final newline; failing to serialize is a bug.
pub fn json_text<T: serde::Serialize>(doc: &T) -> Result<String, ExitCode> {
    c3c::bench::json_text(doc).map_err(|e| {
        eprintln!("error: internal error: {e}");
        internal_error()
    })
}

/// Prints the diagnostics of `loaded` to standard error.
pub fn report(loaded: &Loaded) {
    let color = std::io::stderr().is_terminal();
    eprint!(
        "{}",
        render_human(&loaded.diagnostics, &loaded.sources, color)
    );
}

/// Largest input file accepted (bytes).
pub const MAX_FILE_SIZE: u64 = 256 * 1024 * 1024;

/// Reads `path` into `sources`; a file that cannot be read, is a directory, is too big or is
/// not UTF-8 gives the diagnostic that says so.
pub fn read_source(sources: &mut SourceMap, path: &Path) -> Input {
    let name = path.display().to_string();
    let io_error = |msg: String| Box::new(Diagnostic::global(codes::IO, msg));
    let meta =
        std::fs::metadata(path).map_err(|e| io_error(format!("cannot read `{name}`: {e}")))?;
    if meta.is_dir() {
        return Err(io_error(format!("`{name}` is a directory, not a .c3 file")));
    }
    if meta.len() > MAX_FILE_SIZE {
        return Err(io_error(format!(
            "`{name}` is {} bytes, more than the {MAX_FILE_SIZE} bytes c3c reads",
            meta.len()
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| io_error(format!("cannot read `{name}`: {e}")))?;
    match String::from_utf8(bytes) {
        Ok(text) => Ok(sources.add(name, text)),
        Err(e) => {
            // Keep a lossy copy of the text so that the diagnostic can show where the bad byte is
            // (the prefix before it is valid UTF-8, so its offset is the same in the copy).
            let at = e.utf8_error().valid_up_to();
            let bytes = e.into_bytes();
            let byte = bytes.get(at).copied().unwrap_or(0);
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let end = text[at..]
                .chars()
                .next()
                .map(|c| at + c.len_utf8())
                .unwrap_or(at);
            let id = sources.add(name.clone(), text);
            Err(Box::new(
                Diagnostic::error(
                    codes::IO,
                    format!(
                        "`{name}` is not UTF-8 text: invalid byte 0x{byte:02x} at byte offset {at}"
                    ),
                    Label::new(Span::new(id, at, end), "not UTF-8"),
                )
                .with_help("a .c3 file is plain text; is this a binary file?"),
            ))
        }
    }
}

/// Reads a domain and, if given, a problem from files, and checks them.
pub fn load_files(domain: &Path, problem: Option<&Path>) -> Loaded {
    let mut sources = SourceMap::default();
    let d = read_source(&mut sources, domain);
    let p = problem.map(|p| read_source(&mut sources, p));
    driver::load(sources, d, p)
}

/// Reads, checks and compiles a domain and a problem; on errors, reports them (exit code 2,
/// or 3 when a checked domain fails to compile: a bug in c3c).
pub fn load_instance(domain: &Path, problem: &Path) -> Result<Instance, ExitCode> {
    load_instance_within(domain, problem, c3c::compile::Deadline::none())
}

/// [`load_instance`] within a time budget (`c3c plan --timeout`): grounding stops pruning
/// once `deadline` passes.
pub fn load_instance_within(
    domain: &Path,
    problem: &Path,
    deadline: c3c::compile::Deadline,
) -> Result<Instance, ExitCode> {
    let loaded = load_files(domain, Some(problem));
    loaded
        .instance_within(deadline)
        .map_err(|e| instance_failure(&loaded, &e))
}

/// Reports why `loaded` has no instance and picks the exit code: 3 for an internal error,
/// else 2 with the diagnostics.
pub fn instance_failure(loaded: &Loaded, e: &driver::InstanceError) -> ExitCode {
    if e.is_internal() {
        eprintln!("error: {e}");
        return internal_error();
    }
    report(loaded);
    if let Some(d) = e.diagnostic() {
        let color = std::io::stderr().is_terminal();
        eprint!(
            "{}",
            render_human(std::slice::from_ref(d), &loaded.sources, color)
        );
    }
    usage_error()
}

/// The domain a problem is for: the one given, or the one [`guess_domain`] finds (else an
/// error, exit code 2).
pub fn domain_for(problem: &Path, given: Option<PathBuf>) -> Result<PathBuf, ExitCode> {
    given.or_else(|| guess_domain(problem)).ok_or_else(|| {
        eprintln!(
            "error: cannot tell which domain `{}` is for; pass --domain FILE",
            problem.display()
        );
        usage_error()
    })
}

/// `problems/x.c3` names its domain `(:domain NAME)`: look for `domains/NAME.c3` beside the
/// problem's folder, then in the problem's folder, then in `domains/` of the current directory.
fn guess_domain(problem: &Path) -> Option<PathBuf> {
    let text = std::fs::read_to_string(problem).ok()?;
    let at = text.find("(:domain")?;
    let name: String = text[at + 8..]
        .trim_start()
        .chars()
        .take_while(|c| !c.is_whitespace() && *c != ')')
        .collect();
    let dir = problem.parent()?;
    let candidates = [
        dir.join("..").join("domains").join(format!("{name}.c3")),
        dir.join(format!("{name}.c3")),
        PathBuf::from("domains").join(format!("{name}.c3")),
    ];
    candidates.into_iter().find(|c| c.is_file())
}

/// Writes an SVG, or a PNG rendered from it when `path` ends in `.png`.
pub fn write_picture(path: &Path, svg: &str, scale: f32) -> Result<(), ExitCode> {
    let png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let written = if png {
        match c3c::render::svg_to_png(svg, scale) {
            Ok(bytes) => std::fs::write(path, bytes),
            Err(e) => {
                eprintln!("error: {e}");
                return Err(usage_error());
            }
        }
    } else {
        std::fs::write(path, svg)
    };
    written.map_err(|e| {
        eprintln!("error: cannot write `{}`: {e}", path.display());
        usage_error()
    })
}

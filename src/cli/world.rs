//! `c3c world`: the world of a problem as compiled (`c3c-world/1`).

use super::{domain_for, json_text, load_files, report, usage_error, write_output};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Clone, Copy, clap::ValueEnum, PartialEq)]
pub enum WorldFormat {
    Json,
}

#[derive(clap::Args)]
pub struct Args {
    problem: PathBuf,
    /// The domain the problem is written for (by default `domains/DOMAIN.c3` next to the problem's folder).
    #[arg(long)]
    domain: Option<PathBuf>,
    #[arg(long, value_enum, default_value = "json")]
    format: WorldFormat,
    #[arg(short, long)]
    output: Option<PathBuf>,
}

pub fn run(a: Args) -> ExitCode {
    if let Err(e) = std::fs::metadata(&a.problem) {
        eprintln!("error: cannot read `{}`: {e}", a.problem.display());
        return usage_error();
    }
    let domain = match domain_for(&a.problem, a.domain) {
        Ok(d) => d,
        Err(code) => return code,
    };
    let loaded = load_files(&domain, Some(&a.problem));
    let problem = match &loaded.problem {
        Some(p) if !loaded.has_errors() => p,
        _ => {
            report(&loaded);
            return usage_error();
        }
    };
    let text = match a.format {
        WorldFormat::Json => json_text(&problem.world.to_document(&problem.name)),
    };
    match text.and_then(|t| write_output(a.output.as_deref(), &t)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(code) => code,
    }
}

//! `c3c lint`: check a domain (and a problem) and report errors and lint findings.

use super::{json_text, load_files};
use c3c::diagnostics::{codes, render_human};
use c3c::driver;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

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
    /// List every diagnostic code and exit.
    #[arg(long)]
    list: bool,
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
        Err(_) => {}
    }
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
    if loaded.diagnostics.is_empty() {
        ExitCode::SUCCESS
    } else if loaded.diagnostics.iter().any(|d| d.code == codes::IO) {
        // A file that cannot be read is an input error, not a finding.
        ExitCode::from(2)
    } else {
        ExitCode::from(1)
    }
}

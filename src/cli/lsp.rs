//! `c3c lsp`: the language server over standard input and output (the `c3c-lsp` crate). An
//! editor starts it; it runs until the client sends `shutdown` and `exit`.

use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Accepted for editors that pass it (VS Code's client does); the server always uses stdio.
    #[arg(long)]
    stdio: bool,
}

pub fn run(_a: Args) -> ExitCode {
    match c3c_lsp::run_stdio() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: c3c lsp: {e}");
            super::internal_error()
        }
    }
}

//! `c3c render`: draw the world of a problem from above (and a plan as numbered steps).

use super::{domain_for, load_instance, usage_error, write_output, write_picture, Contracts};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    problem: PathBuf,
    /// The domain the problem is written for (by default `domains/DOMAIN.c3` next to the problem's folder).
    #[arg(long)]
    domain: Option<PathBuf>,
    /// A c3c-plan/1 JSON file (`c3c plan DOMAIN PROBLEM --format json -o PLAN.json`) to draw; of an unsolved plan, its explanation's best partial plan is drawn.
    #[arg(long)]
    plan: Option<PathBuf>,
    /// The contracts' view: global draws the freespace components, local the sweeps of the walks (default: the plan's, else global).
    #[arg(long, value_enum)]
    contracts: Option<Contracts>,
    /// Draw the plan's final state: bodies at their final poses, the initial ones ghosted.
    #[arg(long = "final", requires = "plan")]
    final_state: bool,
    /// Pixels per SVG unit of a PNG output.
    #[arg(long, default_value_t = 1.0)]
    scale: f32,
    /// Write to this file (PNG if it ends in .png, SVG otherwise) instead of SVG on standard output.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

pub fn run(a: Args) -> ExitCode {
    let domain = match domain_for(&a.problem, a.domain) {
        Ok(d) => d,
        Err(code) => return code,
    };
    let inst = match load_instance(&domain, &a.problem) {
        Ok(inst) => inst,
        Err(code) => return code,
    };
    let plan = a.plan.as_deref().map(|path| {
        std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read plan `{}`: {e}", path.display()))
            .and_then(|text| c3c::render::read_plan(&path.display().to_string(), &text))
    });
    let plan = match plan.transpose() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return usage_error();
        }
    };
    let opts = c3c::render::RenderOptions {
        contracts: a.contracts.map(Into::into),
        final_state: a.final_state,
        ..Default::default()
    };
    let svg = match c3c::render::render_svg(&inst, plan.as_ref(), &opts) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return usage_error();
        }
    };
    let written = match &a.output {
        Some(path) => write_picture(path, &svg, a.scale),
        None => write_output(None, &svg),
    };
    match written {
        Ok(()) => ExitCode::SUCCESS,
        Err(code) => code,
    }
}

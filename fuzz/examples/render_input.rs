//! Turns a crash input of the structure-aware targets (`world`, `plan`) into the `.c3` files it
//! stands for, for `fuzz/regressions/` (which `tests/fuzz_regressions.rs` runs as a test):
//! `cargo run --example render-input -- INPUT OUT_DIR` (in `fuzz/`) writes `OUT_DIR/domain.c3` and
//! `OUT_DIR/problem.c3`.
use arbitrary::{Arbitrary, Unstructured};

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let (Some(input), Some(out)) = (args.get(1), args.get(2)) else {
        eprintln!("usage: render-input INPUT OUT_DIR");
        return std::process::ExitCode::from(2);
    };
    let data = match std::fs::read(input) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: cannot read `{input}`: {e}");
            return std::process::ExitCode::from(2);
        }
    };
    let Ok(s) = c3c_fuzz::Scenario::arbitrary_take_rest(Unstructured::new(&data)) else {
        eprintln!("error: the input does not decode to a scenario");
        return std::process::ExitCode::from(1);
    };
    let dir = std::path::Path::new(out);
    let written = std::fs::create_dir_all(dir)
        .and_then(|()| std::fs::write(dir.join("domain.c3"), s.domain()))
        .and_then(|()| std::fs::write(dir.join("problem.c3"), s.problem()));
    if let Err(e) = written {
        eprintln!("error: cannot write to `{out}`: {e}");
        return std::process::ExitCode::from(2);
    }
    std::process::ExitCode::SUCCESS
}

//! The pushed pair by its own shape (`carry-shape`, `domains/minitaur-shape.c3`) against the
//! paper's pair disk (`carry`, `domains/minitaur.c3`) on the problems of `problems/shape/`: a
//! cart against a wall, a cart in a niche, a cart round the bend of an L-shaped room. The shape
//! model solves them (the plan re-validated by the driver; which ones in which mode: `SOLVED`);
//! the disk model proves each infeasible before searching, in both modes, with the reason.

use c3c::contracts::Mode;
use c3c::planning::{Options, Status};
use std::path::PathBuf;

fn read(rel: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

const PROBLEMS: [&str; 3] = [
    "problems/shape/cart-wall.c3",
    "problems/shape/cart-niche.c3",
    "problems/shape/l-bend.c3",
];

/// (problem, mode) the shape model solves within the test's sample budget. Not yet: l-bend in
/// local mode (no straight push passes the bend; several are needed). Cart-wall in global mode
/// needs the aligned goal placements of `region-placement` (the cart fits the bay about once in
/// 160 uniform headings).
const SOLVED: [(&str, Mode); 5] = [
    ("problems/shape/cart-wall.c3", Mode::Global),
    ("problems/shape/cart-wall.c3", Mode::Local),
    ("problems/shape/cart-niche.c3", Mode::Global),
    ("problems/shape/cart-niche.c3", Mode::Local),
    ("problems/shape/l-bend.c3", Mode::Global),
];

fn plan(domain: &str, problem: &str, mode: Mode) -> c3c::planning::Outcome {
    let (dt, pt) = (read(domain), read(problem));
    let loaded = c3c::driver::load_text((domain, &dt), Some((problem, &pt)));
    assert!(!loaded.has_errors(), "{problem}");
    let inst = loaded
        .instance()
        .unwrap_or_else(|e| panic!("{problem}: {e}"));
    let opts = Options {
        mode,
        max_samples: Some(20_000),
        ..Options::default()
    };
    let (outcome, errors) = c3c::driver::plan(&inst, &opts);
    assert!(errors.is_empty(), "{problem}: {errors:?}");
    outcome
}

#[test]
fn the_shape_model_solves_what_the_disk_model_proves_infeasible() {
    for problem in PROBLEMS {
        for mode in [Mode::Global, Mode::Local] {
            let disk = plan("domains/minitaur.c3", problem, mode);
            assert_eq!(
                disk.status,
                Status::Infeasible,
                "{problem} ({mode:?}), disk"
            );
            let reason = disk.reason.unwrap_or_default();
            assert!(reason.contains("cannot be pushed"), "{problem}: {reason}");
        }
    }
    for (problem, mode) in SOLVED {
        let shape = plan("domains/minitaur-shape.c3", problem, mode);
        assert_eq!(
            shape.status,
            Status::Solved,
            "{problem} ({mode:?}), shape: {:?}",
            shape.reason
        );
    }
}

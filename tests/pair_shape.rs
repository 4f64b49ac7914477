//! The pushed pair by its own shape (`carry-shape`, `domains/minitaur-shape.c3`) against the
//! paper's pair disk (`carry`, `domains/minitaur.c3`) on the problems of `problems/shape/`: a
//! cart against a wall, a cart in a niche, a cart round the bend of an L-shaped room. The shape
//! model solves them (the plan re-validated by the driver; which ones in which mode: `SOLVED`);
//! the disk model proves each infeasible before searching, in both modes, with the reason.

mod support;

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

/// Executing the shape model's plans on the simulated Minitaur never collides: the held body's
/// own footprint is checked before every Push-Walk command and along the final turn (the
/// executive's `HeldGuard`). Before that check, the local run of cart-wall dragged the cart
/// 0.34 m through the room's edge (the straight push steers the pair's disk centre, and the
/// unicycle turned the cart into the wall). The Push-Walk of a shape-model push does not yet
/// follow its layered route (issue 12, item 3), so these runs need not reach the goal.
#[test]
fn executing_shape_pushes_never_collides() {
    for mode in ["global", "local"] {
        let dir = std::env::temp_dir().join(format!("c3c-pair-shape-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let trace = dir.join(format!("cart-wall-{mode}.json"));
        let trace_s = trace.to_string_lossy().to_string();
        let o = support::run::c3c_output(&[
            "run",
            "domains/minitaur-shape.c3",
            "problems/shape/cart-wall.c3",
            "--contracts",
            mode,
            "--max-samples",
            "20000",
            "-o",
            &trace_s,
        ]);
        let stdout = String::from_utf8_lossy(&o.stdout);
        let text = std::fs::read_to_string(&trace).expect("the trace is written");
        let v: serde_json::Value = serde_json::from_str(&text).expect("a JSON trace");
        let out = &v["outcome"];
        assert_eq!(out["collisions"], 0, "{mode}: {stdout}");
        // The simulator's clearance includes the held cart.
        assert!(
            out["min_clearance"].as_f64() >= Some(0.0),
            "{mode}: {stdout}"
        );
    }
}

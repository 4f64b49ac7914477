//! A warm `query::World` against a cold plan of the same problem, in process (the Python
//! package's `World.query` adds its thread hop and JSON on top): `cargo bench --bench
//! warm_query`. A plain program (`harness = false`); each case prints medians in microseconds.
//!
//! Cases: the toy problem (its own goal), and a navigation query through a 5-doorway world
//! (`c3c gen doorways --doorways 5 --objects 0`, goal: the robot in `goal-area`), asked again
//! and from varied starts.

use c3c::geometry::Pose;
use c3c::planning::Options;
use c3c::query::{Query, World};
use std::time::Instant;

const DOMAIN: &str = include_str!("../domains/minitaur.c3");
const TOY: &str = include_str!("../problems/toy.c3");

fn median_us(repeat: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..repeat)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() {
    let repeat: usize = std::env::var("REPEAT")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(200);
    let doorways = c3c::scenarios::doorways(5, 0, 0).expect("the 5-doorway world");
    let goal = "(in-region minitaur (pose minitaur) goal-area)".to_string();
    let opts = Options::default();
    println!(
        "{:<26} {:>14} {:>14} {:>8}",
        "query", "cold (us)", "warm (us)", "ratio"
    );
    let cases = [
        ("toy", TOY, None),
        ("doorways-5", doorways.as_str(), Some(goal)),
    ];
    for (name, text, goal) in cases {
        if std::env::var("CASE").is_ok_and(|c| c != name) {
            continue;
        }
        let q = Query {
            start: None,
            goal: goal.clone(),
        };
        // `WARM_ONLY=1`: only the warm queries; `VARIED_ONLY=1`: only the varied starts (for a
        // profiler).
        let warm_only = std::env::var_os("WARM_ONLY").is_some();
        let varied_only = std::env::var_os("VARIED_ONLY").is_some();
        let once = warm_only || varied_only;
        let cold = median_us(if once { 1 } else { repeat.min(50) }, || {
            let mut w = World::new(("minitaur.c3", DOMAIN), (name, text)).expect("compiles");
            let a = w.query(&q, &opts).expect("plans");
            std::hint::black_box(a);
        });
        let mut w = World::new(("minitaur.c3", DOMAIN), (name, text)).expect("compiles");
        let first = w.query(&q, &opts).expect("plans");
        let warm = median_us(if varied_only { 1 } else { repeat }, || {
            let a = w.query(&q, &opts).expect("plans");
            assert_eq!(a.plan.steps, first.plan.steps);
        });
        println!("{name:<26} {cold:>14.1} {warm:>14.1} {:>7.1}x", cold / warm);
        if std::env::var_os("JSON_TOO").is_some() {
            let json = median_us(repeat, || {
                std::hint::black_box(c3c::bench::json_text(&first.plan).expect("JSON"));
            });
            println!(
                "{:<26} {:>14} {json:>14.1}",
                format!("{name}, plan as JSON"),
                ""
            );
        }
        if goal.is_some() && !warm_only {
            // Varied starts: 20 poses of the robot on the ground near its start.
            let s0 = w.instance().problem.world.robot.pose;
            let starts: Vec<Pose> = (0..20)
                .map(|i| {
                    Pose::new(
                        s0.x + 0.05 * (i % 5) as f64,
                        s0.y + 0.05 * (i / 5) as f64,
                        0.0,
                    )
                })
                .collect();
            let mut k = 0;
            let varied = median_us(repeat, || {
                let q = Query {
                    start: Some(starts[k % starts.len()]),
                    goal: goal.clone(),
                };
                k += 1;
                std::hint::black_box(w.query(&q, &opts).expect("plans"));
            });
            println!(
                "{:<26} {:>14} {varied:>14.1} {:>7.1}x",
                format!("{name}, varied starts"),
                "",
                cold / varied
            );
        }
    }
}

//! `c3c bench conditioning`: how well conditioned the reactive layer's diffeomorphism is on
//! every scenario. For each world, each surface and each component of the contracts' freespace
//! of the robot's disk on it (the component the executive builds the controller from), `|Dh|`
//! and `cond(Dh) = σmax / σmin` are sampled on a square grid over the controller's freespace;
//! the table gives their percentiles and maxima per scenario, and how many controllers could
//! not be built.

use super::BenchError;
use c3c_execution::unknown;
use c3c_geometry::{Freespace, Point, Polygon};
use c3c_model::world::World;
use c3c_reactive::conditioning::{samples, Conditioning, Sample};
use c3c_reactive::{Controller, ReactiveParams};
use std::fmt::Write as _;

#[derive(Clone, Debug)]
pub struct ConditioningArgs {
    /// Grid spacing, metres.
    pub step: f64,
    /// Seeds of the generated worlds per complexity.
    pub seeds: u64,
}

/// The shipped problems (`problems/*.c3`).
const SHIPPED: [(&str, &str); 6] = [
    ("toy", include_str!("../../../../problems/toy.c3")),
    ("corridor", include_str!("../../../../problems/corridor.c3")),
    (
        "doorways-3-3",
        include_str!("../../../../problems/doorways-3-3.c3"),
    ),
    (
        "doorways-5-7",
        include_str!("../../../../problems/doorways-5-7.c3"),
    ),
    ("known-20", include_str!("../../../../problems/known-20.c3")),
    (
        "unknown-environment",
        include_str!("../../../../problems/unknown-environment.c3"),
    ),
];

/// One scenario's figures.
#[derive(Clone, Debug)]
pub struct ScenarioConditioning {
    pub name: String,
    /// Controllers built (one per freespace component).
    pub controllers: usize,
    /// Components no controller could be built for, with the first reason.
    pub failed: usize,
    pub first_failure: Option<String>,
    pub summary: Conditioning,
}

/// A point strictly inside a component (to start its controller from).
fn inside(c: &geo::Polygon<f64>) -> Option<Point> {
    use geo::InteriorPoint;
    c.interior_point().map(|p| [p.x(), p.y()])
}

/// The samples of every controller of `world` (robot disk, every surface, every component),
/// with `extra` footprints standing on body `extra_on` as familiar obstacles.
fn world_samples(
    world: &World,
    extra: &[Polygon],
    extra_on: Option<usize>,
    step: f64,
    out: &mut ScenarioConditioning,
    all: &mut Vec<Sample>,
) {
    let r = world.robot.radius;
    for (s, body) in world.bodies.iter().enumerate() {
        if body.on.is_some() {
            continue;
        }
        let foot = body.polygon.transformed(&body.pose);
        let mut obstacles: Vec<Polygon> = world
            .bodies
            .iter()
            .filter(|b| b.on == Some(s))
            .map(|b| b.polygon.transformed(&b.pose))
            .collect();
        if extra_on == Some(s) {
            obstacles.extend_from_slice(extra);
        }
        let free = Freespace::compute(&foot, r, &obstacles);
        for comp in free.components() {
            let Some(start) = inside(comp) else { continue };
            match Controller::from_component(
                &foot,
                comp,
                free.spec(),
                start,
                &ReactiveParams::default(),
            ) {
                Ok(ctl) => {
                    out.controllers += 1;
                    all.extend(samples(ctl.diffeo(), step));
                }
                Err(e) => {
                    out.failed += 1;
                    out.first_failure
                        .get_or_insert_with(|| format!("`{}`: {e}", body.name));
                }
            }
        }
    }
}

fn scenario(
    name: String,
    worlds: &[(World, Vec<Polygon>, Option<usize>)],
    step: f64,
) -> ScenarioConditioning {
    let mut out = ScenarioConditioning {
        name,
        controllers: 0,
        failed: 0,
        first_failure: None,
        summary: Conditioning::of(&[], step),
    };
    let mut all = vec![];
    for (w, extra, on) in worlds {
        world_samples(w, extra, *on, step, &mut out, &mut all);
    }
    out.summary = Conditioning::of(&all, step);
    out
}

fn compile(name: &str, text: &str) -> Result<World, BenchError> {
    crate::bench::compile_generated(name, text)
        .map(|i| i.problem.world.clone())
        .map_err(BenchError::Internal)
}

/// Every scenario's figures: the shipped problems; the unknown environment with the cylinders
/// of each hallway case in the map (as after a replan, grown by the map's 5 cm); the generated
/// known-environment worlds (0-20 obstacles) and doorways worlds (1, 3, 5 doorways).
pub fn conditioning_report(a: &ConditioningArgs) -> Result<Vec<ScenarioConditioning>, BenchError> {
    if !(a.step.is_finite() && a.step >= 0.005) || a.seeds == 0 {
        return Err(BenchError::Usage(
            "--step must be at least 0.005 m and --seeds at least 1".into(),
        ));
    }
    let mut rows = vec![];
    for (name, text) in SHIPPED {
        let w = compile(name, text)?;
        rows.push(scenario(name.to_string(), &[(w, vec![], None)], a.step));
    }
    let grow = c3c_execution::executive::RunOptions::default().grow;
    for case in super::CASES {
        let text = crate::scenarios::unknown_environment();
        let w = compile("unknown-environment", &text)?;
        let ground = w.body_index("ground");
        let mut worlds = vec![];
        for seed in 0..a.seeds {
            let cyl = super::hallway::hallway_for_scenario(case, seed * 3 + case as u64);
            let extra: Vec<Polygon> = cyl.iter().map(|c| unknown::footprint(c, grow)).collect();
            worlds.push((w.clone(), extra, ground));
        }
        rows.push(scenario(
            format!("unknown, {} cylinders mapped", case.name()),
            &worlds,
            a.step,
        ));
    }
    for n in [0, 5, 10, 15, 20] {
        let mut worlds = vec![];
        for seed in 0..a.seeds {
            let text = crate::scenarios::known_environment(n, seed);
            worlds.push((compile("known", &text)?, vec![], None));
        }
        rows.push(scenario(format!("known, {n} obstacles"), &worlds, a.step));
    }
    for d in [1, 3, 5] {
        let mut worlds = vec![];
        for seed in 0..a.seeds {
            for objects in [0, 3, 7] {
                let text =
                    crate::scenarios::doorways(d, objects, seed).map_err(BenchError::Internal)?;
                worlds.push((compile("doorways", &text)?, vec![], None));
            }
        }
        rows.push(scenario(format!("doorways, {d} doorways"), &worlds, a.step));
    }
    Ok(rows)
}

/// The report as a table.
pub fn conditioning_table(rows: &[ScenarioConditioning]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| scenario | controllers | failed | samples | singular | |Dh| p50 | p95 | p99 | max | cond p50 | p95 | p99 | max | worst at |"
    );
    let _ = writeln!(
        s,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in rows {
        let c = &r.summary;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3e} | {:.3} | {:.3} | {:.3} | {:.3e} | ({:.2}, {:.2}) |",
            r.name,
            r.controllers,
            r.failed,
            c.samples,
            c.singular,
            c.norm[0],
            c.norm[1],
            c.norm[2],
            c.norm[3],
            c.cond[0],
            c.cond[1],
            c.cond[2],
            c.cond[3],
            c.worst_at[0],
            c.worst_at[1]
        );
    }
    for r in rows {
        if let Some(f) = &r.first_failure {
            let _ = writeln!(
                s,
                "\n{}: {} controller(s) not built; first: {f}",
                r.name, r.failed
            );
        }
    }
    s
}

/// `c3c bench conditioning`.
pub fn conditioning_main(a: &ConditioningArgs) -> Result<String, BenchError> {
    let rows = conditioning_report(a)?;
    Ok(format!(
        "reactive diffeomorphism, |Dh| and cond(Dh) on a {} m grid over each controller's freespace\n{}",
        a.step,
        conditioning_table(&rows)
    ))
}

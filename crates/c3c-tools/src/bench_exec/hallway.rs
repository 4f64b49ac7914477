//! The hallway cases of the paper's Fig. 6 for the generated unknown-environment scenario
//! (`c3c gen hallway`, `c3c bench unknown`): unknown cylinders scattered in its hallway, or a
//! row that blocks it. A generator of the scenario, so it sits with the tools, above execution.

use c3c_execution::unknown::{Cylinder, RANDOM_RADIUS};
use c3c_geometry::Point;
use rand::{RngExt, SeedableRng};
use serde::Serialize;

/// The unknown-environment scenario's hallway (see `scenarios::unknown_environment`): its
/// lower-left and upper-right corners.
pub const HALLWAY: (Point, Point) = ([12.1, 3.5], [15.0, 11.0]);

/// The cases of the paper's Fig. 6.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum HallwayCase {
    /// No unknown obstacles.
    None,
    /// 2-5 cylinders scattered in the hallway, which stays passable.
    Sparse,
    /// A row of cylinders across the hallway (gaps narrower than the robot), plus 0-2 more.
    Blocked,
}

impl HallwayCase {
    pub fn name(self) -> &'static str {
        match self {
            HallwayCase::None => "none",
            HallwayCase::Sparse => "sparse",
            HallwayCase::Blocked => "blocked",
        }
    }
}

/// Unknown cylinders in the hallway of the unknown-environment scenario, for a case and seed.
/// `robot_radius` sets what "passable" means: sparse cylinders leave gaps of at least
/// `2 robot_radius + 0.3` between each other and the walls, a blocking row gaps below
/// `2 robot_radius - 0.1`.
pub fn hallway(
    case: HallwayCase,
    seed: u64,
    support: usize,
    support_name: &str,
    robot_radius: f64,
) -> Vec<Cylinder> {
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed ^ 0x6861_6c6c_7761_7900);
    let (lo, hi) = HALLWAY;
    let wall = (lo[0] + 0.1, hi[0]); // inner faces: hall-west's east face, the east edge
    let mk = |x: f64, y: f64, r: f64| Cylinder {
        x,
        y,
        radius: r,
        support,
        on: Some(support_name.to_string()),
    };
    let mut out: Vec<Cylinder> = vec![];
    let draw_r = |rng: &mut rand::rngs::ChaCha8Rng| {
        RANDOM_RADIUS.0 + (RANDOM_RADIUS.1 - RANDOM_RADIUS.0) * rng.random::<f64>()
    };
    let pass = 2.0 * robot_radius + 0.3;
    let scatter = |out: &mut Vec<Cylinder>, rng: &mut rand::rngs::ChaCha8Rng, k: usize| {
        let mut tries = 0;
        let mut placed = 0;
        while placed < k && tries < 5000 {
            tries += 1;
            let r = draw_r(rng);
            let x = wall.0 + r + (wall.1 - wall.0 - 2.0 * r) * rng.random::<f64>();
            let y = lo[1] + (hi[1] - lo[1]) * rng.random::<f64>();
            // Passable: a gap of `pass` on one side at least, from the walls and every other.
            let left = x - r - wall.0;
            let right = wall.1 - (x + r);
            if left < pass && right < pass {
                continue;
            }
            if left < pass.min(0.05) || right < pass.min(0.05) {
                continue;
            }
            let near = out
                .iter()
                .any(|c| ((c.x - x).powi(2) + (c.y - y).powi(2)).sqrt() < c.radius + r + pass);
            if near {
                continue;
            }
            out.push(mk(x, y, r));
            placed += 1;
        }
    };
    match case {
        HallwayCase::None => {}
        HallwayCase::Sparse => {
            let k = 2 + (rng.random::<u32>() % 4) as usize;
            scatter(&mut out, &mut rng, k);
        }
        HallwayCase::Blocked => {
            let y = 5.0 + 5.0 * rng.random::<f64>();
            let gap_max = (2.0 * robot_radius - 0.1).max(0.02);
            let mut x = wall.0;
            loop {
                let r = draw_r(&mut rng);
                let gap = gap_max * rng.random::<f64>();
                let cx = x + gap + r;
                if cx - r >= wall.1 - 1e-9 {
                    break;
                }
                out.push(mk(
                    cx.min(wall.1 - 0.01),
                    y + 0.1 * (rng.random::<f64>() - 0.5),
                    r,
                ));
                x = cx + r;
                if wall.1 - x < gap_max {
                    break;
                }
            }
            let k = (rng.random::<u32>() % 3) as usize;
            let row = out.clone();
            let mut extra = vec![];
            let mut tries = 0;
            while extra.len() < k && tries < 1000 {
                tries += 1;
                let mut one = row.clone();
                one.extend(extra.iter().cloned());
                let before = one.len();
                scatter(&mut one, &mut rng, 1);
                if one.len() > before {
                    let c = one.pop().expect("just pushed");
                    if (c.y - y).abs() > 1.0 {
                        extra.push(c);
                    }
                }
            }
            out.extend(extra);
        }
    }
    out
}

/// Robot radius of the generated scenarios (`scenarios::ROBOT_RADIUS`).
pub const SCENARIO_ROBOT_RADIUS: f64 = crate::scenarios::ROBOT_RADIUS;

/// [`hallway`] for the generated unknown-environment scenario (cylinders on `ground`).
pub fn hallway_for_scenario(case: HallwayCase, seed: u64) -> Vec<Cylinder> {
    hallway(case, seed, 0, "ground", SCENARIO_ROBOT_RADIUS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use c3c_execution::replan::{compile, sensed_pieces, Source};

    #[test]
    fn sensed_cylinders_become_static_pieces() {
        let src = Source {
            domain_name: "d".into(),
            domain_text: crate::MINITAUR_DOMAIN.into(),
            problem_name: "p".into(),
            problem_text: crate::scenarios::unknown_environment(),
        };
        let (inst, _) = compile(&src).expect("compiles");
        let cfg = inst.config(&inst.init);
        let ground = inst.problem.world.body_index("ground").expect("ground");
        let cyl = hallway(HallwayCase::Blocked, 2, ground, "ground", 0.3);
        let pieces = sensed_pieces(&inst, &cfg, &cyl, 0.05);
        assert!(!pieces.is_empty(), "{cyl:?}");
    }
}

//! Scenario generators for the paper's experiments (section 5), writing ordinary `.c3`
//! problem files for `domains/minitaur.c3`. Sized after the original Gazebo worlds: 15 m x 15 m,
//! doors about 1 m wide, a robot of radius 0.3 m.
//!
//! Every generator is a pure function of its parameters and seed.

use c3c_geometry::{polygons_overlap, Polygon, Pose};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use std::fmt::Write as _;

/// Side of the square world (metres).
pub const WORLD_SIZE: f64 = 15.0;
/// Radius of the robot (metres).
pub const ROBOT_RADIUS: f64 = 0.3;
/// Width of a doorway (metres).
pub const DOOR_WIDTH: f64 = 1.0;
/// Thickness of a wall (metres).
pub const WALL_THICKNESS: f64 = 0.2;

struct Writer {
    text: String,
}

impl Writer {
    fn new(name: &str, comment: &str) -> Writer {
        let mut text = String::new();
        for line in comment.lines() {
            let _ = writeln!(text, "; {line}");
        }
        let _ = writeln!(
            text,
            "\n(define (problem {name})\n  (:domain minitaur)\n  (:world"
        );
        let _ = writeln!(
            text,
            "    (surface ground :z 0 :polygon ((0 0) ({s} 0) ({s} {s}) (0 {s})))",
            s = WORLD_SIZE
        );
        Writer { text }
    }

    fn polygon(&mut self, kind: &str, name: &str, z: f64, pts: &[[f64; 2]]) {
        let p: Vec<String> = pts
            .iter()
            .map(|q| format!("({} {})", fmt(q[0]), fmt(q[1])))
            .collect();
        let _ = writeln!(
            self.text,
            "    ({kind} {name} :on ground :z {} :polygon ({}))",
            fmt(z),
            p.join(" ")
        );
    }

    fn boxed(&mut self, kind: &str, name: &str, z: f64, pose: Pose, w: f64, h: f64) {
        let _ = writeln!(
            self.text,
            "    ({kind} {name} :on ground :z {} :pose ({} {} {}) :box ({} {}))",
            fmt(z),
            fmt(pose.x),
            fmt(pose.y),
            fmt(pose.theta),
            fmt(w),
            fmt(h)
        );
    }

    fn region(&mut self, name: &str, lo: [f64; 2], hi: [f64; 2]) {
        let _ = writeln!(
            self.text,
            "    (region {name} :on ground :polygon (({} {}) ({} {}) ({} {}) ({} {})))",
            fmt(lo[0]),
            fmt(lo[1]),
            fmt(hi[0]),
            fmt(lo[1]),
            fmt(hi[0]),
            fmt(hi[1]),
            fmt(lo[0]),
            fmt(hi[1])
        );
    }

    fn robot(&mut self, pose: Pose) {
        let _ = writeln!(
            self.text,
            "    (robot minitaur :on ground :pose ({} {} {}) :radius {ROBOT_RADIUS}\n           :max-jump-height 0.5 :max-jump-distance 1.0))",
            fmt(pose.x),
            fmt(pose.y),
            fmt(pose.theta)
        );
    }

    fn goal(mut self, goal: &str) -> String {
        let _ = writeln!(self.text, "  (:goal {goal}))");
        self.text
    }
}

/// Numbers to 4 decimals, without trailing zeros.
fn fmt(x: f64) -> String {
    let s = format!("{:.4}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

fn rect(lo: [f64; 2], hi: [f64; 2]) -> Vec<[f64; 2]> {
    vec![lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]]
}

/// The known-environment scenario: move a block to the goal region in the lower right corner
/// among `obstacles` random known obstacles (too high to jump onto).
///
/// The obstacles are placed uniformly, rejecting overlaps with each other, the robot, the block
/// and the goal region; feasibility is checked separately (see [`known_feasible`]).
pub fn known_environment(obstacles: usize, seed: u64) -> String {
    known_attempt(obstacles, seed, 0)
}

/// One draw of the known-environment world; `attempt` > 0 are redraws of an infeasible world.
pub fn known_attempt(obstacles: usize, seed: u64, attempt: u32) -> String {
    known_draw(obstacles, seed, attempt).0
}

/// Most obstacles of the known-environment scenario (`c3c gen known --obstacles`): the
/// rejection sampler places up to this many in every draw tried (the paper uses 0 to 20).
pub const MAX_KNOWN_OBSTACLES: usize = 30;

/// Placement tries per draw of the known-environment world.
const KNOWN_PLACEMENT_TRIES: usize = 20_000;

/// One draw of the known-environment world and how many obstacles it placed (fewer than
/// asked when the world is too crowded for the rejection sampler).
pub fn known_draw(obstacles: usize, seed: u64, attempt: u32) -> (String, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6b6e_6f77_6e00 ^ (u64::from(attempt) << 40));
    let robot = Pose::new(1.5, 13.5, 0.0);
    let block = Pose::new(3.0, 11.0, 0.0);
    let goal_lo = [12.0, 0.5];
    let goal_hi = [14.5, 3.0];
    let keep_clear: Vec<Polygon> = vec![
        Polygon::circumscribing_disk(robot.xy(), ROBOT_RADIUS + 0.7, 8),
        Polygon::rectangle(2.2, 2.2).transformed(&block),
        Polygon {
            points: rect(
                [goal_lo[0] - 0.5, goal_lo[1] - 0.5],
                [WORLD_SIZE, goal_hi[1] + 0.5],
            ),
        },
    ];
    let mut placed: Vec<(Pose, f64, f64, Polygon)> = vec![];
    let mut attempts = 0;
    while placed.len() < obstacles && attempts < KNOWN_PLACEMENT_TRIES {
        attempts += 1;
        let (w, h) = (rng.random_range(0.4..1.4), rng.random_range(0.4..1.4));
        let pose = Pose::new(
            rng.random_range(1.0..WORLD_SIZE - 1.0),
            rng.random_range(1.0..WORLD_SIZE - 1.0),
            rng.random_range(-1.5..1.5),
        );
        let poly = Polygon::rectangle(w, h).transformed(&pose);
        // Keep 0.1 m between obstacles so the world stays readable.
        let grown = Polygon::rectangle(w + 0.2, h + 0.2).transformed(&pose);
        if keep_clear.iter().any(|k| polygons_overlap(k, &poly))
            || placed
                .iter()
                .any(|(_, _, _, q)| polygons_overlap(q, &grown))
        {
            continue;
        }
        placed.push((pose, w, h, poly));
    }
    let mut out = Writer::new(
        &format!("known-{obstacles}-{seed}"),
        &format!(
            "Known-environment scenario (the paper's section 5.A): move the block to the goal region in the\nlower right corner among {obstacles} random known obstacles. Generated by `c3c gen known --obstacles {obstacles} --seed {seed}`{}.",
            if attempt > 0 { format!(" (draw {}: earlier draws were infeasible)", attempt + 1) } else { String::new() }
        ),
    );
    for (i, (pose, w, h, _)) in placed.iter().enumerate() {
        out.boxed("static", &format!("obstacle-{}", i + 1), 1.5, *pose, *w, *h);
    }
    out.boxed("movable", "block", 0.4, block, 0.6, 0.6);
    out.region("goal-area", goal_lo, goal_hi);
    out.robot(robot);
    let count = placed.len();
    (out.goal("(in-region block (pose block) goal-area)"), count)
}

/// Why [`known_feasible`] returned no world.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenError {
    #[error("no feasible world with {obstacles} obstacles for seed {seed} in {tries} draws")]
    NoFeasibleWorld {
        obstacles: usize,
        seed: u64,
        tries: u32,
    },
    #[error("--obstacles takes 0 to {max}, not {asked}")]
    TooManyObstacles { asked: usize, max: usize },
    #[error(
        "only {placed} of {asked} obstacles fit in the world for seed {seed} (in {tries} draws)"
    )]
    TooCrowded {
        asked: usize,
        placed: usize,
        seed: u64,
        tries: u32,
    },
    /// A generated problem did not compile, or its plan failed re-validation.
    #[error("{0} (this is a bug in c3c)")]
    Internal(String),
}

/// Whether the global planner solves a generated problem within `timeout`; an error when the
/// problem does not compile or the plan found fails re-validation (both bugs of c3c).
pub fn solvable(problem: &str, timeout: std::time::Duration) -> Result<bool, GenError> {
    let loaded = c3c_search::driver::load_text(
        ("domains/minitaur.c3", crate::MINITAUR_DOMAIN),
        Some(("generated.c3", problem)),
    );
    let Ok(inst) = loaded.instance() else {
        return Err(GenError::Internal(format!(
            "a generated problem does not compile:\n{}",
            c3c_syntax::diagnostics::render_human(&loaded.diagnostics, &loaded.sources, false)
        )));
    };
    let opts = c3c_search::planning::Options {
        timeout: Some(timeout),
        ..Default::default()
    };
    let (outcome, errors) = c3c_search::driver::plan(&inst, &opts);
    if !errors.is_empty() {
        return Err(GenError::Internal(format!(
            "the plan of a generated problem failed re-validation: {}",
            errors.join("; ")
        )));
    }
    Ok(outcome.status == c3c_search::planning::Status::Solved)
}

/// A known-environment world that the global contract solves: redrawn until it is (at most
/// `tries` draws). Returns the text and the number of draws.
/// Obstacle counts above [`MAX_KNOWN_OBSTACLES`] are an error, and so is a world in which no
/// draw places all the obstacles asked for.
pub fn known_feasible(obstacles: usize, seed: u64, tries: u32) -> Result<(String, u32), GenError> {
    if obstacles > MAX_KNOWN_OBSTACLES {
        return Err(GenError::TooManyObstacles {
            asked: obstacles,
            max: MAX_KNOWN_OBSTACLES,
        });
    }
    let mut most = None;
    for attempt in 0..tries {
        let (text, placed) = known_draw(obstacles, seed, attempt);
        if placed < obstacles {
            most = Some(most.map_or(placed, |m: usize| m.max(placed)));
            continue;
        }
        if solvable(&text, std::time::Duration::from_secs(20))? {
            return Ok((text, attempt + 1));
        }
    }
    if let Some(placed) = most {
        return Err(GenError::TooCrowded {
            asked: obstacles,
            placed,
            seed,
            tries,
        });
    }
    Err(GenError::NoFeasibleWorld {
        obstacles,
        seed,
        tries,
    })
}

/// The doorways scenario: walls with 1, 3 or 5 doorways and `objects` movable boxes at seven
/// fixed candidate places, blocking the existing doorways first; the robot must reach the goal
/// region in the upper right corner.
///
/// Walls come in the paper's order: the vertical wall with doorway 1, then the horizontal wall
/// with doorways 2 and 3, then the centre walls with doorways 4 and 5.
pub fn doorways(doors: usize, objects: usize, seed: u64) -> Result<String, String> {
    if ![1, 3, 5].contains(&doors) {
        return Err(format!("--doorways takes 1, 3 or 5, not {doors}"));
    }
    if objects > 7 {
        return Err(format!("--objects takes 0 to 7, not {objects}"));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x646f_6f72_7300);
    let t = WALL_THICKNESS / 2.0;
    let d = DOOR_WIDTH / 2.0;
    let s = WORLD_SIZE;
    let mut out = Writer::new(
        &format!("doorways-{doors}-{objects}-{seed}"),
        &format!(
            "Doorways scenario (the paper's section 5.B): {doors} doorway(s), {objects} movable object(s) that block the\ndoorways first. Generated by `c3c gen doorways --doorways {doors} --objects {objects} --seed {seed}`."
        ),
    );
    // Wall 1: vertical at x = 5 with doorway 1 at y = 3.5.
    let (x1, y1) = (5.0, 3.5);
    out.polygon(
        "static",
        "wall-1a",
        2.0,
        &rect([x1 - t, 0.0], [x1 + t, y1 - d]),
    );
    out.polygon(
        "static",
        "wall-1b",
        2.0,
        &rect([x1 - t, y1 + d], [x1 + t, s]),
    );
    // Wall 2: horizontal at y = 7.5 from x = 5 to 15, doorways 2 (x = 8) and 3 (x = 12.5).
    let (y2, x2, x3) = (7.5, 8.0, 12.5);
    // Centre walls: vertical at x = 10, doorway 4 (y = 11.5) above, doorway 5 (y = 3.5) below.
    let (xc, y4, y5) = (10.0, 11.5, 3.5);
    if doors >= 3 {
        out.polygon(
            "static",
            "wall-2a",
            2.0,
            &rect([x1 + t, y2 - t], [x2 - d, y2 + t]),
        );
        out.polygon(
            "static",
            "wall-2b",
            2.0,
            &rect([x2 + d, y2 - t], [x3 - d, y2 + t]),
        );
        out.polygon(
            "static",
            "wall-2c",
            2.0,
            &rect([x3 + d, y2 - t], [s, y2 + t]),
        );
    }
    if doors >= 5 {
        out.polygon(
            "static",
            "wall-4a",
            2.0,
            &rect([xc - t, y2 + t], [xc + t, y4 - d]),
        );
        out.polygon(
            "static",
            "wall-4b",
            2.0,
            &rect([xc - t, y4 + d], [xc + t, s]),
        );
        out.polygon(
            "static",
            "wall-5a",
            2.0,
            &rect([xc - t, 0.0], [xc + t, y5 - d]),
        );
        out.polygon(
            "static",
            "wall-5b",
            2.0,
            &rect([xc - t, y5 + d], [xc + t, y2 - t]),
        );
    }
    // Candidate places: in front of doorways 1-5 on the side the robot comes from (a box wider
    // than the door, closer to the wall than the robot's width), then two in free space.
    let gap = 0.45;
    let (bw, bd) = (1.2, 0.5);
    let front = t + gap + bd / 2.0;
    let places = [
        Pose::new(x1 - front, y1, std::f64::consts::FRAC_PI_2),
        Pose::new(x2, y2 - front, 0.0),
        Pose::new(x3, y2 - front, 0.0),
        Pose::new(xc - front, y4, std::f64::consts::FRAC_PI_2),
        Pose::new(xc - front, y5, std::f64::consts::FRAC_PI_2),
        Pose::new(2.5, 11.0, 0.3),
        Pose::new(12.5, 10.5, -0.4),
    ];
    // Existing doorways first, the rest in a seeded random order.
    let mut order: Vec<usize> = (0..doors).collect();
    let mut rest: Vec<usize> = (doors..places.len()).collect();
    for i in (1..rest.len()).rev() {
        let j = rng.random_range(0..=i);
        rest.swap(i, j);
    }
    order.extend(rest);
    for (k, place) in order.iter().take(objects).enumerate() {
        out.boxed(
            "movable",
            &format!("object-{}", k + 1),
            0.4,
            places[*place],
            bw,
            bd,
        );
    }
    out.region("goal-area", [12.5, 12.5], [14.5, 14.5]);
    out.robot(Pose::new(1.5, 7.5, 0.0));
    Ok(out.goal("(in-region minitaur (pose minitaur) goal-area)"))
}

/// The unknown-environment scenario, its known part: a hallway on the right is the cheap route
/// to the goal at the top right; a costlier route pushes a movable object out of a gap near the
/// top. (The unknown obstacles in the hallway belong to the execution backend.)
pub fn unknown_environment() -> String {
    let s = WORLD_SIZE;
    let t = WALL_THICKNESS / 2.0;
    let mut out = Writer::new(
        "unknown-environment",
        "Unknown-environment scenario (the paper's section 6.B), known part: the hallway on the right\nis the cheap route to the goal region at the top right; the costlier route pushes the movable\nobject out of the gap near the top. Generated by `c3c gen unknown`.",
    );
    // The hallway: between x = 12 and the east edge, from y = 1 up to the goal room.
    out.polygon(
        "static",
        "hall-west",
        2.0,
        &rect([12.0 - t, 1.0], [12.0 + t, 12.0]),
    );
    // The goal room at the top right, open to the hallway below and to the gap on the left.
    out.polygon(
        "static",
        "room-south",
        2.0,
        &rect([7.0 - t, 12.0 - t], [12.0 - t, 12.0 + t]),
    );
    out.polygon(
        "static",
        "room-west-a",
        2.0,
        &rect([7.0 - t, 12.0 + t], [7.0 + t, 13.0]),
    );
    out.polygon(
        "static",
        "room-west-b",
        2.0,
        &rect([7.0 - t, 14.2], [7.0 + t, s]),
    );
    // The object in the gap (1.2 m wide) of the room's west wall.
    out.boxed(
        "movable",
        "crate",
        0.4,
        Pose::new(6.35, 13.6, std::f64::consts::FRAC_PI_2),
        1.5,
        0.5,
    );
    out.region("goal-area", [12.8, 12.8], [14.6, 14.6]);
    out.robot(Pose::new(13.5, 2.0, std::f64::consts::FRAC_PI_2));
    out.goal("(in-region minitaur (pose minitaur) goal-area)")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(fmt(1.0), "1");
        assert_eq!(fmt(-0.00001), "0");
        assert_eq!(fmt(2.25), "2.25");
    }

    #[test]
    fn generators_are_deterministic() {
        assert_eq!(known_environment(10, 3), known_environment(10, 3));
        assert_ne!(known_environment(10, 3), known_environment(10, 4));
        assert_eq!(doorways(5, 7, 1), doorways(5, 7, 1));
        assert!(doorways(2, 0, 0).is_err());
        assert!(doorways(1, 8, 0).is_err());
    }

    #[test]
    fn known_environment_places_the_obstacles_asked_for() {
        let text = known_environment(20, 0);
        assert_eq!(text.matches("(static obstacle-").count(), 20);
        // The cap is placed in every draw the generator tries (seeds 0-2, first draws).
        for seed in 0..3 {
            for attempt in 0..3 {
                let (text, placed) = known_draw(MAX_KNOWN_OBSTACLES, seed, attempt);
                assert_eq!(placed, MAX_KNOWN_OBSTACLES, "seed {seed} draw {attempt}");
                assert_eq!(text.matches("(static obstacle-").count(), placed);
            }
        }
    }

    #[test]
    fn known_obstacle_counts_beyond_the_cap_are_refused() {
        assert_eq!(
            known_feasible(MAX_KNOWN_OBSTACLES + 1, 0, 1),
            Err(GenError::TooManyObstacles {
                asked: MAX_KNOWN_OBSTACLES + 1,
                max: MAX_KNOWN_OBSTACLES
            })
        );
        // A crowded world is reported with the count placed, without planning.
        let (_, placed) = known_draw(1000, 0, 0);
        assert!(placed < 1000);
    }
}

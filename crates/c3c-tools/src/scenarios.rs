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
        Writer::sized(name, comment, WORLD_SIZE)
    }

    /// A problem whose ground is the square of side `size`.
    fn sized(name: &str, comment: &str, size: f64) -> Writer {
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
            s = fmt(size)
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
/// Solvable by construction (see [`known_draw`]); [`known_verified`] also plans it once.
pub fn known_environment(obstacles: usize, seed: u64) -> String {
    known_attempt(obstacles, seed, 0)
}

/// One draw of the known-environment world; `attempt` > 0 are redraws (`c3c bench known`
/// redraws a world its global mode did not solve within the time limit).
pub fn known_attempt(obstacles: usize, seed: u64, attempt: u32) -> String {
    known_draw(obstacles, seed, attempt).0
}

/// Most obstacles of the known-environment scenario (`c3c gen known --obstacles`; the paper
/// uses 0 to 20).
pub const MAX_KNOWN_OBSTACLES: usize = 100;

/// Placement tries per obstacle of the known-environment world.
const KNOWN_TRIES_PER_OBSTACLE: usize = 400;

/// Half the width of the corridor kept free for the block push: the pushed pair (the robot's
/// disk against the 0.6 m block) fits in a disk of radius 0.65 m, turning included; 0.45 m more
/// leaves room for the contracts' margins and for the robot to walk around the block.
pub const KNOWN_CORRIDOR_HALF_WIDTH: f64 = 1.1;

/// Obstacle counts up to this keep the paper's obstacle sizes (sides of 0.4 to 1.4 m); larger
/// counts scale the sides by `sqrt(KNOWN_FULL_SIZE_COUNT / n)` so that the obstacles still fit.
const KNOWN_FULL_SIZE_COUNT: f64 = 40.0;

/// A rectangle of width `2 hw` around the segment `a`-`b`, as a polygon.
fn segment_band(a: [f64; 2], b: [f64; 2], hw: f64) -> Polygon {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = dx.hypot(dy);
    Polygon::rectangle(len, 2.0 * hw).transformed(&Pose::new(
        0.5 * (a[0] + b[0]),
        0.5 * (a[1] + b[1]),
        dy.atan2(dx),
    ))
}

/// One draw of the known-environment world and how many obstacles it placed (fewer than
/// asked only when the world is too crowded for the rejection sampler).
///
/// Solvable by construction: a seeded corridor (robot, block, two random waypoints, the goal
/// region), [`KNOWN_CORRIDOR_HALF_WIDTH`] wide on each side and polygons that contain its
/// disks at the joints, is kept free, and the obstacles are drawn uniformly elsewhere,
/// rejecting overlaps (0.1 m apart). The global contracts can push the block along the
/// corridor; no planning is needed to generate a world.
pub fn known_draw(obstacles: usize, seed: u64, attempt: u32) -> (String, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6b6e_6f77_6e00 ^ (u64::from(attempt) << 40));
    let robot = Pose::new(1.5, 13.5, 0.0);
    let block = Pose::new(3.0, 11.0, 0.0);
    let goal_lo = [12.0, 0.5];
    let goal_hi = [14.5, 3.0];
    let goal_mid = [
        0.5 * (goal_lo[0] + goal_hi[0]),
        0.5 * (goal_lo[1] + goal_hi[1]),
    ];
    // The corridor: robot to block, then two seeded waypoints, then the goal region.
    let w1 = [rng.random_range(4.0..9.0), rng.random_range(6.0..11.0)];
    let w2 = [rng.random_range(7.0..12.0), rng.random_range(2.0..7.0)];
    let route = [robot.xy(), block.xy(), w1, w2, goal_mid];
    let hw = KNOWN_CORRIDOR_HALF_WIDTH;
    let mut keep_clear: Vec<Polygon> = vec![
        Polygon::circumscribing_disk(robot.xy(), ROBOT_RADIUS + 0.7, 8),
        Polygon::rectangle(2.6, 2.6).transformed(&block),
        Polygon {
            points: rect(
                [goal_lo[0] - 0.5, goal_lo[1] - 0.5],
                [WORLD_SIZE, goal_hi[1] + 0.5],
            ),
        },
    ];
    for pair in route.windows(2) {
        keep_clear.push(segment_band(pair[0], pair[1], hw));
        keep_clear.push(Polygon::circumscribing_disk(pair[1], hw, 12));
    }
    let scale = (KNOWN_FULL_SIZE_COUNT / obstacles.max(1) as f64)
        .sqrt()
        .min(1.0);
    let mut placed: Vec<(Pose, f64, f64, Polygon)> = vec![];
    let mut attempts = 0;
    let tries = KNOWN_TRIES_PER_OBSTACLE * obstacles.max(1);
    while placed.len() < obstacles && attempts < tries {
        attempts += 1;
        let (w, h) = (
            rng.random_range(0.4..1.4) * scale,
            rng.random_range(0.4..1.4) * scale,
        );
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
            "Known-environment scenario (the paper's section 5.A): move the block to the goal region in the\nlower right corner among {obstacles} random known obstacles, placed clear of a seeded corridor\n(waypoints ({}, {}) and ({}, {})). Generated by `c3c gen known --obstacles {obstacles} --seed {seed}`{}.",
            fmt(w1[0]), fmt(w1[1]), fmt(w2[0]), fmt(w2[1]),
            if attempt > 0 { format!(" (draw {})", attempt + 1) } else { String::new() }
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

/// Why a generator returned no world.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenError {
    #[error("the global planner did not solve the world with {obstacles} obstacles for seed {seed} within {timeout_s} s")]
    NotSolved {
        obstacles: usize,
        seed: u64,
        timeout_s: f64,
    },
    #[error("--obstacles takes 0 to {max}, not {asked}")]
    TooManyObstacles { asked: usize, max: usize },
    #[error("only {placed} of {asked} obstacles fit in the world for seed {seed}")]
    TooCrowded {
        asked: usize,
        placed: usize,
        seed: u64,
    },
    /// Arguments out of range (the message names them).
    #[error("{0}")]
    Usage(String),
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

/// Redraws of a known-environment world tried when the first one cannot place every obstacle
/// (the sampler places 100 in every draw tested; see the tests).
const KNOWN_DRAWS: u32 = 5;

/// A known-environment world with every obstacle asked for, built without planning (see
/// [`known_draw`]): the first draw that places them all. Obstacle counts above
/// [`MAX_KNOWN_OBSTACLES`] are an error, and so is a world in which no draw places them all.
pub fn known_world(obstacles: usize, seed: u64) -> Result<String, GenError> {
    if obstacles > MAX_KNOWN_OBSTACLES {
        return Err(GenError::TooManyObstacles {
            asked: obstacles,
            max: MAX_KNOWN_OBSTACLES,
        });
    }
    let mut most = 0;
    for attempt in 0..KNOWN_DRAWS {
        let (text, placed) = known_draw(obstacles, seed, attempt);
        if placed == obstacles {
            return Ok(text);
        }
        most = most.max(placed);
    }
    Err(GenError::TooCrowded {
        asked: obstacles,
        placed: most,
        seed,
    })
}

/// [`known_world`], then one run of the global planner (`c3c gen known --verify`): an error
/// when it does not solve the world within `timeout`.
pub fn known_verified(
    obstacles: usize,
    seed: u64,
    timeout: std::time::Duration,
) -> Result<String, GenError> {
    let text = known_world(obstacles, seed)?;
    if solvable(&text, timeout)? {
        Ok(text)
    } else {
        Err(GenError::NotSolved {
            obstacles,
            seed,
            timeout_s: timeout.as_secs_f64(),
        })
    }
}

/// The doorways scenario: walls with 1, 3 or 5 doorways and `objects` movable boxes at seven
/// fixed candidate places, blocking the existing doorways first; the robot must reach the goal
/// region in the upper right corner from the west room. The seed orders the boxes beyond the
/// doorways; when that leaves the world as it is (no more objects than doorways, or all seven),
/// it draws the robot's start instead, so every seed gives another world.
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
    // The robot's start. When the seed already places the boxes (more objects than doorways,
    // fewer than the places), it is the paper's, (1.5, 7.5) facing east, so those worlds stay
    // as they were; otherwise it is what the seed changes, drawn after the boxes' order:
    // anywhere in a 2 m x 3 m patch of the west room clear of every candidate place, facing
    // any way.
    let start = if doors < objects && objects < places.len() {
        Pose::new(1.5, 7.5, 0.0)
    } else {
        Pose::new(
            rng.random_range(1.0..3.0),
            rng.random_range(6.0..9.0),
            rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
        )
    };
    out.robot(start);
    Ok(out.goal("(in-region minitaur (pose minitaur) goal-area)"))
}

/// Most movable boxes of `c3c gen namo`.
pub const MAX_NAMO_MOVABLES: usize = 100;
/// Rooms per side of `c3c gen namo` (`--rooms`), at least and at most.
pub const NAMO_ROOMS: (usize, usize) = (2, 8);
/// The pitch of the room grid of `c3c gen namo`, metres (walls on the grid lines).
pub const NAMO_ROOM_PITCH: f64 = 5.0;
/// Boxes per room that the default room count of `c3c gen namo` allows for.
const NAMO_BOXES_PER_ROOM: usize = 6;
/// Tries per box along the walls.
const NAMO_TRIES_PER_BOX: usize = 500;

/// The rooms per side that `c3c gen namo --movables N` uses without `--rooms`: the fewest
/// (at least 2) that hold [`NAMO_BOXES_PER_ROOM`] boxes per room.
pub fn namo_default_rooms(movables: usize) -> usize {
    let mut n = NAMO_ROOMS.0;
    while n < NAMO_ROOMS.1 && n * n * NAMO_BOXES_PER_ROOM < movables {
        n += 1;
    }
    n
}

/// A door of the office: between cell `a` and the cell `b` east (vertical wall) or north of it
/// (horizontal wall), its centre `at` along the wall.
#[derive(Clone, Copy, Debug)]
struct Door {
    a: (usize, usize),
    b: (usize, usize),
    vertical: bool,
    at: f64,
}

/// Navigation among movable obstacles: an office of `rooms` x `rooms` rooms (5 m apart, walls
/// 0.2 m thick and 2 m high) joined by 1 m doors, with `movables` boxes: first one in front of
/// each door on the shortest door path from the start room (south-west) to the goal room
/// (north-east), then one in front of every other door, then boxes along the walls. The robot
/// must reach the goal region in the middle of the goal room.
///
/// The doors are a seeded random spanning tree of the rooms (a maze: randomised depth-first
/// search) plus each other wall with probability 1/5 (loops, as in an office). A door's box
/// (1.2 m x 0.5 m, wider than the door) stands 0.45 m in front of it on the side the robot comes
/// from (nearer the start in doors), so it cannot squeeze past: it must push or pull the box
/// aside. Wall boxes keep 1.5 m clear of every door along its wall and 0.25 m from each other.
/// `rooms` is `None` for [`namo_default_rooms`].
pub fn namo(rooms: Option<usize>, movables: usize, seed: u64) -> Result<String, GenError> {
    let n = rooms.unwrap_or_else(|| namo_default_rooms(movables));
    if !(NAMO_ROOMS.0..=NAMO_ROOMS.1).contains(&n) {
        return Err(GenError::Usage(format!(
            "--rooms takes {} to {}, not {n}",
            NAMO_ROOMS.0, NAMO_ROOMS.1
        )));
    }
    if movables > MAX_NAMO_MOVABLES {
        return Err(GenError::Usage(format!(
            "--movables takes 0 to {MAX_NAMO_MOVABLES}, not {movables}"
        )));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6e61_6d6f_0000);
    let p = NAMO_ROOM_PITCH;
    let size = p * n as f64;
    let t = WALL_THICKNESS / 2.0;
    let idx = |c: (usize, usize)| c.1 * n + c.0;
    // The maze: randomised depth-first search over the cells.
    let mut open = vec![[false; 4]; n * n]; // east, north, west, south
    let mut seen = vec![false; n * n];
    let mut stack = vec![(0usize, 0usize)];
    seen[0] = true;
    let neighbours = |c: (usize, usize)| {
        let mut v = vec![];
        if c.0 + 1 < n {
            v.push((0, (c.0 + 1, c.1)));
        }
        if c.1 + 1 < n {
            v.push((1, (c.0, c.1 + 1)));
        }
        if c.0 > 0 {
            v.push((2, (c.0 - 1, c.1)));
        }
        if c.1 > 0 {
            v.push((3, (c.0, c.1 - 1)));
        }
        v
    };
    while let Some(&c) = stack.last() {
        let next: Vec<(usize, (usize, usize))> = neighbours(c)
            .into_iter()
            .filter(|(_, d)| !seen[idx(*d)])
            .collect();
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let (dir, d) = next[rng.random_range(0..next.len())];
        open[idx(c)][dir] = true;
        open[idx(d)][(dir + 2) % 4] = true;
        seen[idx(d)] = true;
        stack.push(d);
    }
    // Loops: every other wall gets a door with probability 1/5; then each door's place.
    let mut doors: Vec<Door> = vec![];
    for y in 0..n {
        for x in 0..n {
            for (dir, b) in [(0usize, (x + 1, y)), (1, (x, y + 1))] {
                if b.0 >= n || b.1 >= n {
                    continue;
                }
                let extra = rng.random_range(0.0..1.0) < 0.2;
                if open[idx((x, y))][dir] || extra {
                    open[idx((x, y))][dir] = true;
                    open[idx(b)][dir + 2] = true;
                    doors.push(Door {
                        a: (x, y),
                        b,
                        vertical: dir == 0,
                        at: rng.random_range(1.5..p - 1.5),
                    });
                }
            }
        }
    }
    // Depth of every room in doors from the start room (breadth-first).
    let mut depth = vec![usize::MAX; n * n];
    let mut parent: Vec<Option<usize>> = vec![None; n * n];
    depth[0] = 0;
    let mut queue = std::collections::VecDeque::from([(0usize, 0usize)]);
    while let Some(c) = queue.pop_front() {
        for (dir, d) in neighbours(c) {
            if open[idx(c)][dir] && depth[idx(d)] == usize::MAX {
                depth[idx(d)] = depth[idx(c)] + 1;
                parent[idx(d)] = doors
                    .iter()
                    .position(|door| (door.a == c && door.b == d) || (door.a == d && door.b == c));
                queue.push_back(d);
            }
        }
    }
    // The doors on the shortest path to the goal room first, then the others in seeded order.
    let mut on_path = vec![];
    let mut c = (n - 1, n - 1);
    while let Some(Some(k)) = parent.get(idx(c)) {
        on_path.push(*k);
        let door = doors[*k];
        c = if door.a == c { door.b } else { door.a };
    }
    on_path.reverse();
    let mut rest: Vec<usize> = (0..doors.len()).filter(|k| !on_path.contains(k)).collect();
    for i in (1..rest.len()).rev() {
        let j = rng.random_range(0..=i);
        rest.swap(i, j);
    }
    let order: Vec<usize> = on_path.iter().copied().chain(rest).collect();

    let start = Pose::new(
        0.5 * p,
        0.5 * p,
        rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
    );
    let goal_mid = [size - 0.5 * p, size - 0.5 * p];
    let (goal_lo, goal_hi) = (
        [goal_mid[0] - 0.75, goal_mid[1] - 0.75],
        [goal_mid[0] + 0.75, goal_mid[1] + 0.75],
    );
    let keep_clear = [
        Polygon::circumscribing_disk(start.xy(), ROBOT_RADIUS + 0.7, 8),
        Polygon {
            points: rect(
                [goal_lo[0] - 0.5, goal_lo[1] - 0.5],
                [goal_hi[0] + 0.5, goal_hi[1] + 0.5],
            ),
        },
    ];
    // Boxes: (pose, length, depth); polygons kept for the overlap tests.
    let mut boxes: Vec<(Pose, f64, f64, Polygon)> = vec![];
    let (bw, bd, gap) = (1.2, 0.5, 0.45);
    let front = t + gap + bd / 2.0;
    for &k in order.iter().take(movables) {
        let d = doors[k];
        // On the side of the room nearer the start.
        let sign = if depth[idx(d.a)] <= depth[idx(d.b)] {
            -1.0
        } else {
            1.0
        };
        let pose = if d.vertical {
            let wall = p * (d.a.0 + 1) as f64;
            Pose::new(
                wall + sign * front,
                p * d.a.1 as f64 + d.at,
                std::f64::consts::FRAC_PI_2,
            )
        } else {
            let wall = p * (d.a.1 + 1) as f64;
            Pose::new(p * d.a.0 as f64 + d.at, wall + sign * front, 0.0)
        };
        let poly = Polygon::rectangle(bw, bd).transformed(&pose);
        boxes.push((pose, bw, bd, poly));
    }
    // Along the walls (the world's edge included), clear of the doors.
    let wanted = movables.saturating_sub(boxes.len());
    let mut tries = 0;
    let mut along = 0;
    while along < wanted && tries < NAMO_TRIES_PER_BOX * wanted {
        tries += 1;
        let cell = (rng.random_range(0..n), rng.random_range(0..n));
        let face = rng.random_range(0..4usize); // east, north, west, south
        let (l, dp, off) = (
            rng.random_range(0.5..1.0),
            rng.random_range(0.4..0.7),
            rng.random_range(0.05..0.25),
        );
        let s = rng.random_range(0.8..p - 0.8);
        // The face's wall: its line and whether it is a wall or the world's edge.
        let (x0, y0) = (p * cell.0 as f64, p * cell.1 as f64);
        let inner = match face {
            0 => cell.0 + 1 < n,
            1 => cell.1 + 1 < n,
            2 => cell.0 > 0,
            _ => cell.1 > 0,
        };
        let inset = (if inner { t } else { 0.0 }) + off + dp / 2.0;
        let pose = match face {
            0 => Pose::new(x0 + p - inset, y0 + s, std::f64::consts::FRAC_PI_2),
            1 => Pose::new(x0 + s, y0 + p - inset, 0.0),
            2 => Pose::new(x0 + inset, y0 + s, std::f64::consts::FRAC_PI_2),
            _ => Pose::new(x0 + s, y0 + inset, 0.0),
        };
        // Clear of every door on this wall, on both of its faces.
        let near_door = doors.iter().any(|d| {
            let same_wall = match face {
                0 => d.vertical && d.a == cell,
                1 => !d.vertical && d.a == cell,
                2 => d.vertical && d.b == cell,
                _ => !d.vertical && d.b == cell,
            };
            same_wall && (d.at - s).abs() < l / 2.0 + 1.5
        });
        if near_door {
            continue;
        }
        let poly = Polygon::rectangle(l, dp).transformed(&pose);
        let grown = Polygon::rectangle(l + 0.5, dp + 0.5).transformed(&pose);
        if keep_clear.iter().any(|k| polygons_overlap(k, &poly))
            || boxes.iter().any(|(_, _, _, q)| polygons_overlap(q, &grown))
        {
            continue;
        }
        boxes.push((pose, l, dp, poly));
        along += 1;
    }
    if boxes.len() < movables {
        return Err(GenError::Usage(format!(
            "only {} of {movables} movable boxes fit in {n} x {n} rooms for seed {seed}: ask for more --rooms",
            boxes.len()
        )));
    }

    let mut out = Writer::sized(
        &format!("namo-{n}-{movables}-{seed}"),
        &format!(
            "Navigation among movable obstacles: {n} x {n} rooms joined by {} doors, {movables} movable box(es),\nfirst in front of the doors on the way to the goal room. Generated by `c3c gen namo --rooms {n} --movables {movables} --seed {seed}`.",
            doors.len()
        ),
        size,
    );
    let mut wall = 0;
    let mut piece = |out: &mut Writer, lo: [f64; 2], hi: [f64; 2]| {
        wall += 1;
        out.polygon("static", &format!("wall-{wall}"), 2.0, &rect(lo, hi));
    };
    let door_at = |a: (usize, usize), vertical: bool| {
        doors
            .iter()
            .find(|d| d.a == a && d.vertical == vertical)
            .map(|d| d.at)
    };
    for y in 0..n {
        for x in 0..n {
            let (x0, y0) = (p * x as f64, p * y as f64);
            if x + 1 < n {
                // The vertical wall east of (x, y), full height of the cell.
                let xw = x0 + p;
                match door_at((x, y), true) {
                    Some(at) => {
                        piece(&mut out, [xw - t, y0], [xw + t, y0 + at - 0.5 * DOOR_WIDTH]);
                        piece(
                            &mut out,
                            [xw - t, y0 + at + 0.5 * DOOR_WIDTH],
                            [xw + t, y0 + p],
                        );
                    }
                    None => piece(&mut out, [xw - t, y0], [xw + t, y0 + p]),
                }
            }
            if y + 1 < n {
                // The horizontal wall north of (x, y), between the vertical walls.
                let yw = y0 + p;
                let lo = if x > 0 { x0 + t } else { x0 };
                let hi = if x + 1 < n { x0 + p - t } else { x0 + p };
                match door_at((x, y), false) {
                    Some(at) => {
                        piece(&mut out, [lo, yw - t], [x0 + at - 0.5 * DOOR_WIDTH, yw + t]);
                        piece(&mut out, [x0 + at + 0.5 * DOOR_WIDTH, yw - t], [hi, yw + t]);
                    }
                    None => piece(&mut out, [lo, yw - t], [hi, yw + t]),
                }
            }
        }
    }
    for (i, (pose, l, dp, _)) in boxes.iter().enumerate() {
        out.boxed("movable", &format!("box-{}", i + 1), 0.4, *pose, *l, *dp);
    }
    out.region("goal-area", goal_lo, goal_hi);
    out.robot(start);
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
        assert_eq!(namo(Some(3), 20, 5), namo(Some(3), 20, 5));
    }

    /// The name and the comment name the seed: the worlds must differ past them.
    fn world(text: &str) -> &str {
        text.find("(:world").map_or(text, |i| &text[i..])
    }

    #[test]
    fn every_generator_honours_its_seed() {
        for seed in 0..4u64 {
            let other = seed + 1;
            // (With no obstacles the known world has nothing random: it is the paper's.)
            assert_ne!(
                world(&known_environment(1, seed)),
                world(&known_environment(1, other))
            );
            for (d, o) in [(1, 0), (5, 0), (5, 3), (3, 7)] {
                let (a, b) = (doorways(d, o, seed), doorways(d, o, other));
                assert_ne!(
                    a.as_deref().map(world),
                    b.as_deref().map(world),
                    "doorways {d} {o}"
                );
            }
            for m in [0, 1, 10] {
                let (a, b) = (namo(Some(2), m, seed), namo(Some(2), m, other));
                assert_ne!(a.as_deref().map(world), b.as_deref().map(world), "namo {m}");
            }
        }
    }

    #[test]
    fn known_environment_places_the_obstacles_asked_for() {
        let text = known_environment(20, 0);
        assert_eq!(text.matches("(static obstacle-").count(), 20);
        // The cap is placed in the first draw (seeds 0-4).
        for seed in 0..5 {
            let (text, placed) = known_draw(MAX_KNOWN_OBSTACLES, seed, 0);
            assert_eq!(placed, MAX_KNOWN_OBSTACLES, "seed {seed}");
            assert_eq!(text.matches("(static obstacle-").count(), placed);
            assert!(known_world(MAX_KNOWN_OBSTACLES, seed).is_ok());
        }
    }

    #[test]
    fn known_obstacle_counts_beyond_the_cap_are_refused() {
        assert_eq!(
            known_world(MAX_KNOWN_OBSTACLES + 1, 0),
            Err(GenError::TooManyObstacles {
                asked: MAX_KNOWN_OBSTACLES + 1,
                max: MAX_KNOWN_OBSTACLES
            })
        );
    }

    #[test]
    fn namo_places_the_boxes_asked_for() {
        for (rooms, movables) in [
            (None, 0),
            (None, 50),
            (None, MAX_NAMO_MOVABLES),
            (Some(2), 12),
        ] {
            for seed in 0..3 {
                let text = namo(rooms, movables, seed).expect("a namo world");
                assert_eq!(text.matches("(movable box-").count(), movables);
            }
        }
        assert_eq!(namo_default_rooms(50), 3);
        assert!(namo(Some(1), 0, 0).is_err());
        assert!(namo(Some(2), 101, 0).is_err());
        // 2 x 2 rooms cannot hold 100 boxes: an error that says so, not a panic.
        assert!(namo(Some(2), 100, 0).is_err_and(|e| e.to_string().contains("--rooms")));
    }
}

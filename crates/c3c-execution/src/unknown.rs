//! Unknown obstacles: cylinders the deliberative layer does not know about, which the robot
//! senses during execution. Read from a `c3c-unknown/1` JSON file (`c3c run --unknown FILE`),
//! drawn at random (`--unknown-random N`), or generated for the unknown-environment scenario's
//! hallway (`c3c gen hallway`).
//!
//! ```json
//! {"format": "c3c-unknown/1",
//!  "obstacles": [{"x": 13.2, "y": 6.0, "radius": 0.25, "on": "ground"}]}
//! ```
//! `on` names the body the cylinder stands on (default: the surface the robot starts on).

use c3c_formats::unknown::{UnknownFile, UnknownObstacle};
use c3c_geometry::{Freespace, Point, Polygon};
use c3c_model::world::{Role, World};
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// Radii of random cylinders, metres.
pub const RANDOM_RADIUS: (f64, f64) = (0.1, 0.3);

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cylinder {
    pub x: f64,
    pub y: f64,
    pub radius: f64,
    /// The body it stands on (index into the world's bodies).
    #[serde(skip)]
    pub support: usize,
    /// The body's name, as in the file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub on: Option<String>,
}

impl Cylinder {
    pub fn centre(&self) -> Point {
        [self.x, self.y]
    }
}

pub use c3c_formats::unknown::FORMAT;

/// The surface under the robot at the start (the default support of unknown obstacles).
fn base_surface(world: &World) -> usize {
    let mut s = world.robot.on;
    let mut guard = 0;
    while let Some(up) = world.bodies[s].on {
        s = up;
        guard += 1;
        if guard > world.bodies.len() {
            break;
        }
    }
    s
}

/// Parses a `c3c-unknown/1` document against a world. Errors say which obstacle and why.
pub fn parse(text: &str, world: &World) -> Result<Vec<Cylinder>, String> {
    let f = UnknownFile::from_json(text)?;
    let mut out = vec![];
    for (i, o) in f.obstacles.into_iter().enumerate() {
        let at = format!("obstacle {} (at index {i})", i + 1);
        if !(o.x.is_finite() && o.y.is_finite() && o.x.abs() < 1e6 && o.y.abs() < 1e6) {
            return Err(format!(
                "{at}: the centre must be finite (and within 1e6 m)"
            ));
        }
        if !(o.radius.is_finite() && o.radius > 0.0 && o.radius < 1e3) {
            return Err(format!(
                "{at}: the radius must be positive (and below 1000 m), not {}",
                o.radius
            ));
        }
        let support = match &o.on {
            None => base_surface(world),
            Some(name) => match world.body_index(name) {
                Some(b) => b,
                None => {
                    let names: Vec<&str> = world.bodies.iter().map(|b| b.name.as_str()).collect();
                    return Err(format!(
                        "{at}: no body is named `{name}` (bodies: {})",
                        names.join(", ")
                    ));
                }
            },
        };
        let foot = world.bodies[support]
            .polygon
            .transformed(&world.bodies[support].pose);
        if !foot.contains_point([o.x, o.y]) {
            return Err(format!(
                "{at}: its centre ({}, {}) is not on `{}`",
                o.x, o.y, world.bodies[support].name
            ));
        }
        // A cylinder stands where nothing else does: one overlapping a body on its support (a
        // movable the plan would push into it, a static wall) or the robot at the start is not a
        // world that can exist, and the replanning problem would not compile once it is sensed.
        let c = [o.x, o.y];
        for (b, body) in world.bodies.iter().enumerate() {
            if body.on != Some(support) || b == support {
                continue;
            }
            let fp = body.polygon.transformed(&body.pose);
            if !c3c_geometry::disk_clear_of_polygon(c, o.radius, &fp) {
                return Err(format!(
                    "{at}: the cylinder at ({}, {}) of radius {} overlaps `{}` ({}) at the start; an unknown obstacle must stand clear of the bodies",
                    o.x,
                    o.y,
                    o.radius,
                    body.name,
                    role_name(body.role)
                ));
            }
        }
        let r = &world.robot;
        if r.on == support {
            let d = ((o.x - r.pose.x).powi(2) + (o.y - r.pose.y).powi(2)).sqrt();
            if d < o.radius + r.radius {
                return Err(format!(
                    "{at}: the cylinder at ({}, {}) of radius {} overlaps the robot `{}` at the start",
                    o.x, o.y, o.radius, r.name
                ));
            }
        }
        out.push(Cylinder {
            x: o.x,
            y: o.y,
            radius: o.radius,
            support,
            on: Some(world.bodies[support].name.clone()),
        });
    }
    Ok(out)
}

fn role_name(r: Role) -> &'static str {
    match r {
        Role::Movable => "movable",
        Role::Static => "static",
        Role::Surface => "surface",
    }
}

/// The `c3c-unknown/1` document of a set of cylinders (coordinates rounded to 1e-6 m).
pub fn to_file(cyl: &[Cylinder]) -> UnknownFile {
    UnknownFile::new(
        cyl.iter()
            .map(|c| UnknownObstacle {
                x: round(c.x),
                y: round(c.y),
                radius: round(c.radius),
                on: c.on.clone(),
            })
            .collect(),
    )
}

fn round(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// The footprint polygon standing for a cylinder: the circumscribing 16-gon (conservative).
pub fn footprint(c: &Cylinder, grow: f64) -> Polygon {
    Polygon::circumscribing_disk(c.centre(), c.radius + grow, 16)
}

/// Whether a disk at `p` of radius `r` keeps `gap` from every body standing on `support`,
/// stays `gap` inside the support and out of every region.
fn clear_spot(world: &World, support: usize, p: Point, r: f64, gap: f64) -> bool {
    let foot = world.bodies[support]
        .polygon
        .transformed(&world.bodies[support].pose);
    if !c3c_geometry::disk_inside_polygon(p, r + gap, &foot) {
        return false;
    }
    for (b, body) in world.bodies.iter().enumerate() {
        if body.on == Some(support) && b != support {
            let fp = body.polygon.transformed(&body.pose);
            if !c3c_geometry::disk_clear_of_polygon(p, r + gap, &fp) {
                return false;
            }
        }
    }
    world
        .regions
        .iter()
        .all(|g| !g.polygon.contains_point(p) && g.polygon.distance_to_point(p) >= r + gap)
}

/// `n` random cylinders (radius 0.1-0.3 m) on the surface the robot starts on: clear of the
/// bodies there by 0.05 m, of each other by 0.1 m, out of the goal regions, and at least 1 m
/// from the robot's start. Deterministic in `seed`. Fewer than `n` if the surface is full.
pub fn random(world: &World, n: usize, seed: u64) -> Vec<Cylinder> {
    let support = base_surface(world);
    let foot = world.bodies[support]
        .polygon
        .transformed(&world.bodies[support].pose);
    let (lo, hi) = foot.bounding_box();
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed ^ 0x756e_6b6e_6f77_6e00);
    let start = world.robot.pose.xy();
    let mut out: Vec<Cylinder> = vec![];
    let mut tries = 0;
    while out.len() < n && tries < n.saturating_add(1).saturating_mul(2000) {
        tries += 1;
        let r = RANDOM_RADIUS.0 + (RANDOM_RADIUS.1 - RANDOM_RADIUS.0) * rng.random::<f64>();
        let p = [
            lo[0] + (hi[0] - lo[0]) * rng.random::<f64>(),
            lo[1] + (hi[1] - lo[1]) * rng.random::<f64>(),
        ];
        let d_start = ((p[0] - start[0]).powi(2) + (p[1] - start[1]).powi(2)).sqrt();
        if d_start < 1.0 + r || !clear_spot(world, support, p, r, 0.05) {
            continue;
        }
        if out
            .iter()
            .any(|c| ((c.x - p[0]).powi(2) + (c.y - p[1]).powi(2)).sqrt() < c.radius + r + 0.1)
        {
            continue;
        }
        out.push(Cylinder {
            x: p[0],
            y: p[1],
            radius: r,
            support,
            on: Some(world.bodies[support].name.clone()),
        });
    }
    out
}

/// Whether the robot (radius `r`) at `start` can still reach a point of `goal` on `support`
/// with every body there and the cylinders in place (movable bodies count as obstacles): the
/// "really blocked" test of the hallway cases.
pub fn connected(
    world: &World,
    cylinders: &[Cylinder],
    support: usize,
    start: Point,
    goal: &Polygon,
) -> bool {
    let foot = world.bodies[support]
        .polygon
        .transformed(&world.bodies[support].pose);
    let mut obstacles: Vec<Polygon> = world
        .bodies
        .iter()
        .enumerate()
        .filter(|(b, body)| body.on == Some(support) && *b != support && body.role != Role::Surface)
        .map(|(_, body)| body.polygon.transformed(&body.pose))
        .collect();
    obstacles.extend(
        cylinders
            .iter()
            .filter(|c| c.support == support)
            .map(|c| footprint(c, 0.0)),
    );
    let free = Freespace::compute(&foot, world.robot.radius, &obstacles);
    let Some(a) = free.component_of(start, 1e-6) else {
        return false;
    };
    use geo::Intersects;
    free.components()[a].intersects(&goal.to_geo())
}

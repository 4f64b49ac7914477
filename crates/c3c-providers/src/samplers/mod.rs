//! Sampler providers: where continuous action parameters come from, one provider per file,
//! each implementing [`c3c_task::Sampler`]. The engine that keys, seeds and caches their
//! streams and checks what they certify is [`c3c_task::sampling`]; the registry
//! (`crate::builtins`) lists the providers.

pub mod adjacent_placement;
pub mod contact;
pub mod landing;
pub mod placement;
pub mod region_placement;
pub mod takeoff;

pub use c3c_task::sampling::{SamplerCount, Samplers, ATTEMPTS_PER_SAMPLE};

use c3c_geometry::{Point, Polygon, Pose};
use c3c_model::world::World;
use c3c_task::context::{body_of, footprint};
use c3c_task::provider::Draw;
use c3c_task::{Config, Value};
use rand::rngs::ChaCha8Rng;
use rand::RngExt;
use std::f64::consts::PI;

/// Gap between the robot's disk and an object's edge at a grasp contact. Larger than the
/// contracts' freespace margin ([`c3c_geometry::FreespaceSpec::CONTRACT_MARGIN`]), so that a
/// contact pose lies in the freespace `motion` certifies.
pub const GRIP_STANDOFF: f64 = 0.01;

// A contact pose must stand in the contracts' freespace (see `GRIP_STANDOFF`).
const _: () = assert!(c3c_geometry::FreespaceSpec::CONTRACT_MARGIN < GRIP_STANDOFF);

/// A point chosen uniformly on the boundary of a polygon, with the outward normal there.
fn boundary_point(rng: &mut ChaCha8Rng, poly: &Polygon) -> (Point, Point) {
    let n = poly.points.len();
    let lens: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b) = (poly.points[i], poly.points[(i + 1) % n]);
            ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
        })
        .collect();
    let total: f64 = lens.iter().sum();
    let mut t = rng.random::<f64>() * total;
    for (i, len) in lens.iter().enumerate() {
        if t <= *len || i == n - 1 {
            let (a, b) = (poly.points[i], poly.points[(i + 1) % n]);
            let f = if *len > 0.0 {
                (t / len).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let l = len.max(1e-12);
            // Counter-clockwise ring: the outward normal is the edge direction turned clockwise.
            let normal = [(b[1] - a[1]) / l, -(b[0] - a[0]) / l];
            return ([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])], normal);
        }
        t -= len;
    }
    (poly.points[0], [1.0, 0.0])
}

/// A point uniform in a polygon (rejection in its bounding box, 50 tries).
fn uniform_in(rng: &mut ChaCha8Rng, poly: &Polygon) -> Option<Point> {
    let (lo, hi) = poly.bounding_box();
    for _ in 0..50 {
        let p = [
            lo[0] + rng.random::<f64>() * (hi[0] - lo[0]),
            lo[1] + rng.random::<f64>() * (hi[1] - lo[1]),
        ];
        if poly.contains_point(p) {
            return Some(p);
        }
    }
    None
}

/// A heading uniform in [−π, π).
fn angle(rng: &mut ChaCha8Rng) -> f64 {
    rng.random::<f64>() * 2.0 * PI - PI
}

/// The configuration a world-frame stream near bodies depends on: the poses of the bodies
/// named by `inputs[range]`.
fn poses_context(
    world: &World,
    inputs: &[Value],
    cfg: &Config,
    from: usize,
    to: usize,
) -> Vec<i64> {
    let mut ctx = vec![];
    for v in &inputs[from.min(inputs.len())..to.min(inputs.len())] {
        if let Some(b) = body_of(world, v) {
            ctx.extend(c3c_task::context::pose_key(&cfg.poses[b]));
        }
    }
    ctx
}

/// Which side of a jump a pose is sampled on.
#[derive(Clone, Copy, PartialEq, Eq)]
enum JumpSide {
    Landing,
    Takeoff,
}

/// A robot pose for one side of a jump from `inputs[1]` to `inputs[2]` within `inputs[3]`
/// (reach) of the edge the jump crosses: next to the boundary of the body that stands on the
/// other, or of the one jumped from (landing) or to (take-off) when they stand apart; kept if
/// it lies on the landing (take-off) body.
fn jump_pose(
    world: &World,
    inputs: &[Value],
    cfg: &Config,
    draw: Draw,
    side: JumpSide,
) -> Option<Vec<Value>> {
    let from = body_of(world, inputs.get(1)?)?;
    let to = body_of(world, inputs.get(2)?)?;
    let reach = inputs.get(3)?.as_real()?;
    let rng = draw.rng;
    let on = if side == JumpSide::Landing { to } else { from };
    let near = if cfg.on[to] == Some(from) {
        to
    } else if cfg.on[from] == Some(to) || side == JumpSide::Landing {
        from
    } else {
        to
    };
    let near_poly = footprint(world, cfg, near);
    let (p, _) = boundary_point(rng, &near_poly);
    let u = rng.random::<f64>() * reach;
    let a = angle(rng);
    let c = [p[0] + u * a.cos(), p[1] + u * a.sin()];
    let on_poly = footprint(world, cfg, on);
    on_poly
        .contains_point(c)
        .then(|| vec![Value::Pose(Pose::new(c[0], c[1], angle(rng)))])
}

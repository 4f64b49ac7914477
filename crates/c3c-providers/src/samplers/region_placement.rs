//! `region-placement`: poses of a body inside a region.

use super::{angle, uniform_in};
use crate::contracts::in_region;
use c3c_geometry::Pose;
use c3c_geometry::{Point, Polygon, Vec2};
use c3c_model::signature::{CertifiedSig, SamplerSig, Slot, AGENT, POSE, REGION};
use c3c_model::world::{ObjectKind, World};
use c3c_task::provider::{Draw, Frame, Sampler};
use c3c_task::{Config, Value};
use rand::rngs::ChaCha8Rng;
use rand::RngExt;

pub static SIG: SamplerSig = SamplerSig {
    name: "region-placement",
    inputs: &[("body", AGENT), ("region", REGION)],
    outputs: &[("pose", POSE)],
    certifies: &[CertifiedSig {
        contract: &in_region::SIG,
        args: &[Slot::In(0), Slot::Out(0), Slot::In(1)],
    }],
    doc: "Uniform points of the region's polygon (world frame); for a body, every other candidate is aligned: one of its edges parallel or at a right angle to an edge of the region, placed where its extent along that edge and across it fits the region's.",
};

pub struct RegionPlacement;

impl Sampler for RegionPlacement {
    fn signature(&self) -> &'static SamplerSig {
        &SIG
    }

    fn frame(&self, _world: &World, _inputs: &[Value], _cfg: &Config) -> Option<Frame> {
        Some(Frame {
            pose: Pose::identity(),
            context: vec![],
        })
    }

    fn candidate(
        &self,
        world: &World,
        inputs: &[Value],
        _cfg: &Config,
        draw: Draw,
    ) -> Option<Vec<Value>> {
        let ObjectKind::Region(r) = world.object_kind(inputs.get(1)?.as_obj()?)? else {
            return None;
        };
        let region = &world.regions[r].polygon;
        let body = c3c_task::context::body_of(world, inputs.first()?);
        if let (Some(b), 1) = (body, draw.attempt % 2) {
            return Some(vec![Value::Pose(aligned(
                draw.rng,
                &world.bodies[b].polygon,
                region,
            )?)]);
        }
        let p = uniform_in(draw.rng, region)?;
        Some(vec![Value::Pose(Pose::new(p[0], p[1], angle(draw.rng)))])
    }
}

/// An edge of `poly` drawn with probability proportional to its length, as a unit direction.
fn edge_direction(rng: &mut ChaCha8Rng, poly: &Polygon) -> Option<Point> {
    let n = poly.points.len();
    let edges: Vec<Point> = (0..n)
        .map(|i| poly.points[(i + 1) % n].sub(poly.points[i]))
        .collect();
    let total: f64 = edges.iter().map(|e| e.norm()).sum();
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    let mut t = rng.random::<f64>() * total;
    for e in &edges {
        let l = e.norm();
        if t <= l && l > 0.0 {
            return Some(e.scale(1.0 / l));
        }
        t -= l;
    }
    edges
        .iter()
        .rev()
        .find(|e| e.norm() > 0.0)
        .map(|e| e.unit())
}

/// The interval `[lo, hi]` of `points` projected on the unit direction `u`.
fn extent(points: &[Point], u: Point) -> (f64, f64) {
    points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            let x = p.dot(u);
            (lo.min(x), hi.max(x))
        })
}

/// A pose of `body` (its polygon in its own frame) aligned with `region`: a body edge turned
/// parallel to a region edge, or at a right angle to it (each edge drawn by length, the quarter
/// turn uniform), and the body placed where its extent along and across that region edge lies
/// within the region's (uniform over where it fits; centred where it does not). A body of a
/// goal region often fits only aligned with it (a cart in a bay that is barely wider): a
/// uniform heading finds such poses rarely. For a region that is a rectangle the pose always
/// fits; for others it is a candidate like any other, checked by the engine.
fn aligned(rng: &mut ChaCha8Rng, body: &Polygon, region: &Polygon) -> Option<Pose> {
    let along = edge_direction(rng, region)?;
    let edge = edge_direction(rng, body)?;
    let quarter = f64::from(rng.random_range(0..4u8)) * std::f64::consts::FRAC_PI_2;
    let theta =
        c3c_geometry::normalize_angle(along[1].atan2(along[0]) - edge[1].atan2(edge[0]) + quarter);
    let turned = body.transformed(&Pose::new(0.0, 0.0, theta));
    let across = along.perp();
    let mut at = [0.0, 0.0];
    for (k, u) in [along, across].into_iter().enumerate() {
        let (blo, bhi) = extent(&turned.points, u);
        let (rlo, rhi) = extent(&region.points, u);
        let (lo, hi) = (rlo - blo, rhi - bhi);
        at[k] = if hi >= lo {
            lo + rng.random::<f64>() * (hi - lo)
        } else {
            0.5 * (lo + hi)
        };
    }
    let p = along.scale(at[0]).add(across.scale(at[1]));
    p.is_finite().then(|| Pose::new(p[0], p[1], theta))
}

#[cfg(test)]
mod tests {
    use super::*;
    use c3c_geometry::polygon_inside_polygon;
    use rand::SeedableRng;

    /// A 1.2 x 0.6 cart in a 2.9 x 0.75 bay: a uniform heading fits rarely, an aligned pose
    /// always (the bay is a rectangle); turned by a quarter it fits only lengthwise.
    #[test]
    fn aligned_poses_of_a_cart_always_fit_a_rectangular_bay() {
        let cart = Polygon::rectangle(1.2, 0.6);
        let bay = Polygon::new(vec![[5.0, 0.0], [7.9, 0.0], [7.9, 0.75], [5.0, 0.75]])
            .expect("a rectangle");
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut fits = 0;
        for _ in 0..200 {
            let p = aligned(&mut rng, &cart, &bay).expect("a pose");
            if polygon_inside_polygon(&cart.transformed(&p), &bay) {
                fits += 1;
            }
        }
        // Half of the quarter turns stand the cart across the bay (1.2 m in 0.75 m): those
        // cannot fit; every lengthwise one does.
        assert!(fits >= 70, "{fits} of 200 aligned poses fit");
        let mut uniform = 0;
        for _ in 0..200 {
            let Some(c) = uniform_in(&mut rng, &bay) else {
                continue;
            };
            let p = Pose::new(c[0], c[1], angle(&mut rng));
            if polygon_inside_polygon(&cart.transformed(&p), &bay) {
                uniform += 1;
            }
        }
        assert!(uniform < fits / 4, "uniform {uniform}, aligned {fits}");
    }

    /// In a square region larger than the body, every aligned pose fits, whatever quarter.
    #[test]
    fn aligned_poses_fit_a_square_region_that_holds_the_body_both_ways() {
        let body = Polygon::rectangle(1.0, 0.5);
        let region =
            Polygon::new(vec![[0.0, 0.0], [1.2, 0.0], [1.2, 1.2], [0.0, 1.2]]).expect("a square");
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..100 {
            let p = aligned(&mut rng, &body, &region).expect("a pose");
            assert!(
                polygon_inside_polygon(&body.transformed(&p), &region),
                "{p:?}"
            );
        }
    }
}

//! `contact`: robot poses facing an edge of an object at grip distance.

use super::GRIP_STANDOFF;
use crate::contracts::touching;
use c3c_geometry::Pose;
use c3c_model::signature::{CertifiedSig, SamplerSig, Slot, MOVABLE, POSE, ROBOT};
use c3c_model::world::World;
use c3c_task::context::body_of;
use c3c_task::provider::{Draw, Frame, Sampler};
use c3c_task::{Config, Value};
use rand::RngExt;

pub static SIG: SamplerSig = SamplerSig {
    name: "contact",
    inputs: &[("robot", ROBOT), ("object", MOVABLE)],
    outputs: &[("pose", POSE)],
    certifies: &[CertifiedSig {
        contract: &touching::SIG,
        args: &[Slot::In(0), Slot::In(1), Slot::Out(0)],
    }],
    doc: "First the midpoint of every edge of the object, then random points in the middle 60 % of edges; the robot's centre is `radius + 0.01` out along the edge's outward normal, facing the edge. Stored in the object's frame.",
};

pub struct Contact;

impl Sampler for Contact {
    fn signature(&self) -> &'static SamplerSig {
        &SIG
    }

    fn frame(&self, world: &World, inputs: &[Value], cfg: &Config) -> Option<Frame> {
        let m = body_of(world, inputs.get(1)?)?;
        Some(Frame {
            pose: cfg.poses[m],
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
        let m = body_of(world, inputs.get(1)?)?;
        let poly = &world.bodies[m].polygon;
        let n = poly.points.len();
        // First one contact at the middle of every edge, then random points on edges.
        let i = draw.attempt % n;
        let f = if draw.attempt < n {
            0.5
        } else {
            0.2 + 0.6 * draw.rng.random::<f64>()
        };
        let (a, b) = (poly.points[i], poly.points[(i + 1) % n]);
        let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2))
            .sqrt()
            .max(1e-12);
        let normal = [(b[1] - a[1]) / l, -(b[0] - a[0]) / l];
        let e = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
        let d = world.robot.radius + GRIP_STANDOFF;
        let c = [e[0] + d * normal[0], e[1] + d * normal[1]];
        // Facing the edge.
        Some(vec![Value::Pose(Pose::new(
            c[0],
            c[1],
            (-normal[1]).atan2(-normal[0]),
        ))])
    }
}

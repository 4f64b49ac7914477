//! `adjacent-placement`: poses of a body on a support just beyond another body's edge.

use super::{angle, boundary_point, GRIP_STANDOFF};
use crate::contracts::within;
use c3c_geometry::Pose;
use c3c_model::signature::{CertifiedSig, SamplerSig, Slot, AGENT, BODY, POSE, REAL};
use c3c_model::world::World;
use c3c_task::context::{body_of, footprint, pose_key};
use c3c_task::provider::{Draw, Frame, Sampler};
use c3c_task::{Config, Value};
use rand::RngExt;

pub static SIG: SamplerSig = SamplerSig {
    name: "adjacent-placement",
    inputs: &[("body", AGENT), ("support", BODY), ("gap", REAL)],
    outputs: &[("pose", POSE)],
    certifies: &[CertifiedSig {
        contract: &within::SIG,
        args: &[Slot::In(0), Slot::In(1), Slot::Out(0)],
    }],
    doc: "Picks another body standing on the support, or the support's own edge, then a point uniform on its boundary, and places `body` just beyond it (outside the other body, inside the support edge): its extent along the normal + 0.01 + uniform(0, `gap`). World frame, keyed by the configuration of the support.",
};

pub struct AdjacentPlacement;

impl Sampler for AdjacentPlacement {
    fn signature(&self) -> &'static SamplerSig {
        &SIG
    }

    /// World frame; the candidates depend on the support's pose and on the bodies on it.
    fn frame(&self, world: &World, inputs: &[Value], cfg: &Config) -> Option<Frame> {
        let mut context = vec![];
        if let Some(s) = inputs.get(1).and_then(|v| body_of(world, v)) {
            context.extend(pose_key(&cfg.poses[s]));
            let me = inputs.first().and_then(|v| body_of(world, v));
            for b in 0..world.bodies.len() {
                if cfg.on[b] == Some(s) && Some(b) != me {
                    context.push(b as i64);
                    context.extend(pose_key(&cfg.poses[b]));
                }
            }
        }
        Some(Frame {
            pose: Pose::identity(),
            context,
        })
    }

    fn candidate(
        &self,
        world: &World,
        inputs: &[Value],
        cfg: &Config,
        draw: Draw,
    ) -> Option<Vec<Value>> {
        let rng = draw.rng;
        let me = body_of(world, inputs.first()?);
        let s = body_of(world, inputs.get(1)?)?;
        let gap = inputs.get(2)?.as_real()?.max(0.0);
        let others: Vec<usize> = (0..world.bodies.len())
            .filter(|b| cfg.on[*b] == Some(s) && Some(*b) != me)
            .collect();
        // Next to another body on the support (outside it), or to the support's own edge
        // (inside it).
        let pick = rng.random_range(0..=others.len());
        let (p, dir) = match others.get(pick) {
            Some(o) => boundary_point(rng, &footprint(world, cfg, *o)),
            None => {
                let (p, n) = boundary_point(rng, &footprint(world, cfg, s));
                (p, [-n[0], -n[1]])
            }
        };
        let theta = angle(rng);
        // Offset so that the footprint lies beyond the line through p normal to dir.
        let extent = match me {
            Some(b) => {
                let shape = world.bodies[b]
                    .polygon
                    .transformed(&Pose::new(0.0, 0.0, theta));
                shape
                    .points
                    .iter()
                    .map(|v| -(v[0] * dir[0] + v[1] * dir[1]))
                    .fold(f64::MIN, f64::max)
            }
            None => world.robot.radius,
        };
        let d = extent + GRIP_STANDOFF + rng.random::<f64>() * gap;
        Some(vec![Value::Pose(Pose::new(
            p[0] + d * dir[0],
            p[1] + d * dir[1],
            theta,
        ))])
    }
}

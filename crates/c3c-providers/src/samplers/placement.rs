//! `placement`: poses of a body on a support, uniform, next to edges, and in goal regions.

use super::{adjacent_placement, angle, region_placement, uniform_in};
use crate::contracts::within;
use c3c_geometry::Pose;
use c3c_model::signature::{CertifiedSig, SamplerSig, Slot, AGENT, BODY, POSE};
use c3c_model::world::World;
use c3c_task::context::body_of;
use c3c_task::provider::{Companion, Draw, Frame, Sampler};
use c3c_task::{Config, Value};

pub static SIG: SamplerSig = SamplerSig {
    name: "placement",
    inputs: &[("body", AGENT), ("support", BODY)],
    outputs: &[("pose", POSE)],
    certifies: &[CertifiedSig {
        contract: &within::SIG,
        args: &[Slot::In(0), Slot::In(1), Slot::Out(0)],
    }],
    doc: "Uniform points of the support's polygon, stored in the support's frame (so they move with it), mixed with as many `adjacent-placement` candidates with `gap` = 2 × robot radius, and as many `region-placement` candidates in each region whose `:on` is the support.",
};

pub struct Placement;

impl Sampler for Placement {
    fn signature(&self) -> &'static SamplerSig {
        &SIG
    }

    fn frame(&self, world: &World, inputs: &[Value], cfg: &Config) -> Option<Frame> {
        let s = body_of(world, inputs.get(1)?)?;
        Some(Frame {
            pose: cfg.poses[s],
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
        let s = body_of(world, inputs.get(1)?)?;
        let p = uniform_in(draw.rng, &world.bodies[s].polygon)?;
        Some(vec![Value::Pose(Pose::new(p[0], p[1], angle(draw.rng)))])
    }

    /// Samples next to edges (of the support and of the bodies on it), where take-offs,
    /// contacts and tight placements are, and inside each region of the problem that lies on
    /// the support (goal-directed).
    fn companions(&self, world: &World, inputs: &[Value], _cfg: &Config) -> Vec<Companion> {
        let (Some(body), Some(support)) = (inputs.first(), inputs.get(1)) else {
            return vec![];
        };
        let mut out = vec![Companion {
            variant: 1,
            sampler: &adjacent_placement::AdjacentPlacement,
            inputs: vec![*body, *support, Value::Real(2.0 * world.robot.radius)],
        }];
        if let Some(s) = body_of(world, support) {
            for (ri, region) in world.regions.iter().enumerate() {
                if region.on == Some(s) {
                    out.push(Companion {
                        variant: 2,
                        sampler: &region_placement::RegionPlacement,
                        inputs: vec![*body, Value::Obj(world.object_of_region(ri))],
                    });
                }
            }
        }
        out
    }
}

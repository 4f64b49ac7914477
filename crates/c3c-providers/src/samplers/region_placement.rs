//! `region-placement`: poses of a body inside a region.

use super::{angle, uniform_in};
use crate::contracts::in_region;
use c3c_geometry::Pose;
use c3c_model::signature::{CertifiedSig, SamplerSig, Slot, AGENT, POSE, REGION};
use c3c_model::world::{ObjectKind, World};
use c3c_task::provider::{Draw, Frame, Sampler};
use c3c_task::{Config, Value};

pub static SIG: SamplerSig = SamplerSig {
    name: "region-placement",
    inputs: &[("body", AGENT), ("region", REGION)],
    outputs: &[("pose", POSE)],
    certifies: &[CertifiedSig {
        contract: &in_region::SIG,
        args: &[Slot::In(0), Slot::Out(0), Slot::In(1)],
    }],
    doc: "Uniform points of the region's polygon (world frame).",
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
        let p = uniform_in(draw.rng, &world.regions[r].polygon)?;
        Some(vec![Value::Pose(Pose::new(p[0], p[1], angle(draw.rng)))])
    }
}

//! `takeoff`: robot poses on the body jumped from, near the edge the jump crosses.

use super::{jump_pose, poses_context, JumpSide};
use crate::contracts::within;
use c3c_geometry::Pose;
use c3c_model::signature::{CertifiedSig, SamplerSig, Slot, BODY, POSE, REAL, ROBOT};
use c3c_model::world::World;
use c3c_task::provider::{Draw, Frame, Sampler};
use c3c_task::{Config, Value};

pub static SIG: SamplerSig = SamplerSig {
    name: "takeoff",
    inputs: &[
        ("robot", ROBOT),
        ("from", BODY),
        ("to", BODY),
        ("reach", REAL),
    ],
    outputs: &[("pose", POSE)],
    certifies: &[CertifiedSig {
        contract: &within::SIG,
        args: &[Slot::In(0), Slot::In(1), Slot::Out(0)],
    }],
    doc: "As `landing`, kept if it lies on `from` (boundary of `to` unless `from` stands on `to`).",
};

pub struct Takeoff;

impl Sampler for Takeoff {
    fn signature(&self) -> &'static SamplerSig {
        &SIG
    }

    /// World frame; the candidates depend on the poses of `from` and `to`.
    fn frame(&self, world: &World, inputs: &[Value], cfg: &Config) -> Option<Frame> {
        Some(Frame {
            pose: Pose::identity(),
            context: poses_context(world, inputs, cfg, 1, 3),
        })
    }

    fn candidate(
        &self,
        world: &World,
        inputs: &[Value],
        cfg: &Config,
        draw: Draw,
    ) -> Option<Vec<Value>> {
        jump_pose(world, inputs, cfg, draw, JumpSide::Takeoff)
    }
}

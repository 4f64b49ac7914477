//! `touching`: the robot at a pose is within grip distance of an object.

use super::{footprint, ContractContext};
use c3c_geometry as geometry;
use c3c_model::signature::{ContractSig, Cost, MOVABLE, POSE, ROBOT};
use c3c_task::provider::Contract;
use c3c_task::{Config, Value};

/// Largest gap between the robot's disk and an object it grasps (shared with the problem
/// checker's `:holding` rule).
pub use c3c_model::world::GRIP_DISTANCE;

pub static SIG: ContractSig = ContractSig {
    name: "touching",
    params: &[("robot", ROBOT), ("object", MOVABLE), ("pose", POSE)],
    cost: Cost::Cheap,
    mode_dependent: false,
    goal_test: false,
    doc: "The robot's disk at `pose` is within grip distance of `object`'s current footprint: the gap is between −1e-6 and 0.05 m.",
};

pub struct Touching;

impl Contract for Touching {
    fn signature(&self) -> &'static ContractSig {
        &SIG
    }

    fn decide(&self, cx: &ContractContext, args: &[Value], cfg: &Config) -> Option<bool> {
        let m = cx.body(args.get(1)?)?;
        let p = args.get(2)?.as_pose()?;
        let d = footprint(cx.world, cfg, m).distance_to_point(p.xy()) - cx.world.robot.radius;
        Some((-geometry::TOUCH_TOL..=GRIP_DISTANCE).contains(&d))
    }
}

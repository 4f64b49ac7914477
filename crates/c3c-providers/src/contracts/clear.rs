//! `clear`: a body placed on a support, clear of every other body on it.

use super::{placed_clear, placed_impossible, ContractContext};
use c3c_model::signature::{ContractSig, Cost, AGENT, BODY, POSE};
use c3c_model::world::World;
use c3c_task::provider::Contract;
use c3c_task::{Config, Statics, Value};

pub static SIG: ContractSig = ContractSig {
    name: "clear",
    params: &[("body", AGENT), ("support", BODY), ("pose", POSE)],
    cost: Cost::Cheap,
    mode_dependent: false,
    goal_test: false,
    doc: "`body` at `pose` (the robot: its disk) lies inside `support` and clear of every other body standing on it (for the robot, except the body it holds); for a movable body, also clear of the robot's disk when the robot stands on `support` and does not hold it.",
};

pub struct Clear;

impl Contract for Clear {
    fn signature(&self) -> &'static ContractSig {
        &SIG
    }

    fn decide(&self, cx: &ContractContext, args: &[Value], cfg: &Config) -> Option<bool> {
        placed_clear(cx, args, cfg, false)
    }

    /// The robot cannot stand on a body too small for its disk.
    fn impossible(
        &self,
        args: &[Option<Value>],
        world: &World,
        statics: &Statics,
    ) -> Option<String> {
        placed_impossible(args, world, statics)
    }
}

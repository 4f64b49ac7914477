//! `within`: a body placed on a support, clear of its static bodies.

use super::{placed_clear, placed_impossible, ContractContext};
use c3c_model::signature::{ContractSig, Cost, AGENT, BODY, POSE};
use c3c_model::world::World;
use c3c_task::provider::Contract;
use c3c_task::{Config, Statics, Value};

pub static SIG: ContractSig = ContractSig {
    name: "within",
    params: &[("body", AGENT), ("support", BODY), ("pose", POSE)],
    cost: Cost::Cheap,
    mode_dependent: false,
    goal_test: false,
    doc: "`body` at `pose` lies inside `support` and clear of the **static** bodies standing on it (movable bodies and the robot are ignored).",
};

pub struct Within;

impl Contract for Within {
    fn signature(&self) -> &'static ContractSig {
        &SIG
    }

    fn decide(&self, cx: &ContractContext, args: &[Value], cfg: &Config) -> Option<bool> {
        placed_clear(cx, args, cfg, true)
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

//! `near`: two positions at most a distance apart.

use super::ContractContext;
use c3c_model::signature::{ContractSig, Cost, POSE, REAL};
use c3c_task::provider::Contract;
use c3c_task::{Config, Value};

pub static SIG: ContractSig = ContractSig {
    name: "near",
    params: &[("a", POSE), ("b", POSE), ("distance", REAL)],
    cost: Cost::Cheap,
    mode_dependent: false,
    goal_test: true,
    doc: "The positions of `a` and `b` are at most `distance` apart.",
};

pub struct Near;

impl Contract for Near {
    fn signature(&self) -> &'static ContractSig {
        &SIG
    }

    fn decide(&self, _cx: &ContractContext, args: &[Value], _cfg: &Config) -> Option<bool> {
        let (a, b) = (args.first()?.as_pose()?, args.get(1)?.as_pose()?);
        Some(a.distance_xy(&b) <= args.get(2)?.as_real()? + 1e-9)
    }
}

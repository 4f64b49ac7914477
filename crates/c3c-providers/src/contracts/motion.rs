//! `motion`: the robot can walk on a support from one pose to another.

use super::{static_body, supports_robot, ContractContext, COMPONENT_TOL};
use c3c_geometry::Pose;
use c3c_model::signature::{ContractSig, Cost, BODY, POSE, ROBOT};
use c3c_model::world::World;
use c3c_task::provider::{Contract, Mode, Monitor, Route};
use c3c_task::{Config, Statics, Value};

pub static SIG: ContractSig = ContractSig {
    name: "motion",
    params: &[("robot", ROBOT), ("support", BODY), ("from", POSE), ("to", POSE)],
    cost: Cost::Expensive,
    mode_dependent: true,
    goal_test: false,
    doc: "The robot can walk on `support` from `from` to `to` (headings ignored), every body standing on `support` being an obstacle. **global**: both positions lie in the same connected component of the freespace of the robot's disk (the support eroded by the radius plus the contracts' 5 mm margin, minus the obstacles grown by as much; cached per obstacle configuration); the reactive layer drives inside exactly that component. **local**: the straight-line sweep of the disk from `from` to `to` stays inside the support and misses every obstacle.",
};

pub struct Motion;

impl Contract for Motion {
    fn signature(&self) -> &'static ContractSig {
        &SIG
    }

    fn decide(&self, cx: &ContractContext, args: &[Value], cfg: &Config) -> Option<bool> {
        let s = cx.body(args.get(1)?)?;
        let (from, to) = (args.get(2)?.as_pose()?, args.get(3)?.as_pose()?);
        let r = cx.world.robot.radius;
        Some(match cx.mode {
            Mode::Global => {
                cx.freespace(cfg, s, r, &[])
                    .same_component(from.xy(), to.xy(), COMPONENT_TOL)
            }
            Mode::Local => cx
                .sweep_world(cfg, s, &[])
                .capsule_free(from.xy(), to.xy(), r),
        })
    }

    /// The robot cannot walk on a body too small for its disk.
    fn impossible(
        &self,
        args: &[Option<Value>],
        world: &World,
        statics: &Statics,
    ) -> Option<String> {
        let s = static_body(world, args, 1)?;
        args.first()?.as_ref()?.as_obj()?;
        supports_robot(world, statics, s)
    }

    /// The robot's disk moving from `from` to `to` on `support`.
    fn monitor(&self, cx: &ContractContext, args: &[Value], _cfg: &Config) -> Option<Monitor> {
        Some(Monitor::Disk {
            support: cx.body(args.get(1)?)?,
            radius: cx.world.robot.radius,
            from: args.get(2)?.as_pose()?.xy(),
            to: args.get(3)?.as_pose()?.xy(),
            except: vec![],
        })
    }

    /// Global: a shortest route inside the component; local: the straight sweep. The robot
    /// keeps its heading along the way and turns in place to `to`'s at the end.
    fn route(&self, cx: &ContractContext, args: &[Value], cfg: &Config) -> Option<Route> {
        let s = cx.body(args.get(1)?)?;
        let (from, to) = (args.get(2)?.as_pose()?, args.get(3)?.as_pose()?);
        let points = match cx.mode {
            Mode::Global => cx.freespace(cfg, s, cx.world.robot.radius, &[]).route(
                from.xy(),
                to.xy(),
                COMPONENT_TOL,
            )?,
            Mode::Local => vec![from.xy(), to.xy()],
        };
        let mut robot: Vec<Pose> = points
            .iter()
            .map(|p| Pose::new(p[0], p[1], from.theta))
            .collect();
        robot.push(to);
        Some(Route { robot, disk: None })
    }
}

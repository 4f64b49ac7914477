//! `jump`: heights and horizontal distance of a jump between two bodies.

use super::{static_body, static_real, supports_robot, ContractContext};
use c3c_geometry as geometry;
use c3c_model::signature::{ContractSig, Cost, BODY, POSE, REAL, ROBOT};
use c3c_model::world::{Role, World};
use c3c_model::ObjectId;
use c3c_task::provider::{Contract, GapFn};
use c3c_task::{Config, Statics, Value};

pub static SIG: ContractSig = ContractSig {
    name: "jump",
    params: &[
        ("robot", ROBOT),
        ("from", BODY),
        ("to", BODY),
        ("takeoff", POSE),
        ("landing", POSE),
        ("max-height", REAL),
        ("max-distance", REAL),
    ],
    cost: Cost::Cheap,
    mode_dependent: false,
    goal_test: false,
    doc: "`from ≠ to`, `abs(z(to) − z(from)) ≤ max-height` and the horizontal distance from `takeoff` to `landing` `≤ max-distance`. It does not look at footprints: combine it with `within`/`clear` on the landing pose.",
};

pub struct Jump;

impl Contract for Jump {
    fn signature(&self) -> &'static ContractSig {
        &SIG
    }

    fn decide(&self, cx: &ContractContext, args: &[Value], _cfg: &Config) -> Option<bool> {
        let w = cx.world;
        let (from, to) = (cx.body(args.get(1)?)?, cx.body(args.get(2)?)?);
        let (t, l) = (args.get(3)?.as_pose()?, args.get(4)?.as_pose()?);
        let (h, d) = (args.get(5)?.as_real()?, args.get(6)?.as_real()?);
        Some(
            from != to
                && (w.bodies[to].z - w.bodies[from].z).abs() <= h + 1e-9
                && t.distance_xy(&l) <= d + 1e-9,
        )
    }

    /// Take-off and landing on one body, a height difference above `max-height`, fixed
    /// footprints too far apart, or a landing body too small for the robot.
    fn impossible(
        &self,
        args: &[Option<Value>],
        world: &World,
        statics: &Statics,
    ) -> Option<String> {
        let (from, to) = (static_body(world, args, 1)?, static_body(world, args, 2)?);
        let (fb, tb) = (&world.bodies[from], &world.bodies[to]);
        if from == to {
            return Some(format!("`{}` is both take-off and landing", fb.name));
        }
        if let Some(h) = static_real(args, 5) {
            let dz = (tb.z - fb.z).abs();
            if dz > h + 1e-9 {
                return Some(format!("height difference {dz:.3} between `{}` (z = {}) and `{}` (z = {}) exceeds max-height {h:.3}", fb.name, fb.z, tb.name, tb.z));
            }
        }
        if let Some(d) = static_real(args, 6) {
            if fb.role != Role::Movable && tb.role != Role::Movable {
                // Both disks of the robot (take-off and landing) lie inside the footprints.
                let gap =
                    geometry::polygon_distance(statics.footprint(from), statics.footprint(to));
                let r = world.robot.radius;
                if gap > 0.0 && gap + 2.0 * r > d + 1e-9 {
                    return Some(format!(
                        "`{}` and `{}` are {gap:.3} apart: with the robot's radius {r} the jump spans at least {:.3}, more than max-distance {d:.3}",
                        fb.name,
                        tb.name,
                        gap + 2.0 * r
                    ));
                }
            }
        }
        supports_robot(world, statics, to)
    }

    /// With one of `from` and `to` a static body and `max-distance` known, the other one, if
    /// static, must come within `max-distance − 2r` of it (else [`Jump::impossible`] proves
    /// the jump too long): the static bodies whose boxes do, from the R-tree.
    fn static_partners(
        &self,
        args: &[Option<Value>],
        slot: usize,
        world: &World,
        statics: &Statics,
    ) -> Option<Vec<usize>> {
        let other = match slot {
            1 => 2,
            2 => 1,
            _ => return None,
        };
        let b = static_body(world, args, other)?;
        let d = static_real(args, 6)?;
        if world.bodies[b].role == Role::Movable || !d.is_finite() {
            return None;
        }
        let (lo, hi) = statics.bounding_box(b);
        // A gap of at most d − 2r (or none) keeps the jump; boxes are never farther apart
        // than their footprints.
        Some(statics.fixed_near(lo, hi, d - 2.0 * world.robot.radius + 1e-6))
    }

    fn has_blockers(&self) -> bool {
        true
    }

    /// The robot's disk lies inside both the take-off and the landing body, so the centres
    /// are at least `gap + 2r` apart when the footprints are `gap > 0` apart (then the movable
    /// ones of the two bodies must move), and at least `dist(take-off, landing body) + r` apart
    /// when the take-off is outside the landing body (then the robot must move).
    fn blockers(
        &self,
        args: &[Option<Value>],
        world: &World,
        cfg: &Config,
        gap: GapFn,
    ) -> Option<Vec<ObjectId>> {
        let (from, to) = (static_body(world, args, 1)?, static_body(world, args, 2)?);
        let d = static_real(args, 6)?;
        let r = world.robot.radius;
        let mut movers = vec![];
        let gap = gap(from, to);
        if gap > 0.0 && gap + 2.0 * r > d + 1e-9 {
            movers.extend(
                [from, to]
                    .into_iter()
                    .filter(|b| world.bodies[*b].role == Role::Movable)
                    .map(|b| world.object_of_body(b)),
            );
        }
        if let Some(t) = args
            .get(3)
            .and_then(|v| v.as_ref())
            .and_then(Value::as_pose)
        {
            // Cheap bound first: the distance to the footprint's circumscribed disk.
            let to_pose = cfg.poses[to];
            let local = to_pose.inverse().apply(t.xy());
            let bound = (local[0].powi(2) + local[1].powi(2)).sqrt()
                - world.bodies[to].polygon.circumradius_about([0.0, 0.0]);
            let dt = if bound + r > d + 1e-9 {
                bound
            } else {
                world.bodies[to].polygon.distance_to_point(local)
            };
            if dt > 0.0 && dt + r > d + 1e-9 {
                movers.push(0);
            }
        }
        (!movers.is_empty()).then_some(movers)
    }
}

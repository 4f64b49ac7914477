//! `carry`: the robot can push an object, held rigidly, from one pose to another.

use super::{ContractContext, COMPONENT_TOL};
use c3c_geometry::{Point, Polygon, Pose};
use c3c_model::signature::{ArgType, ContractSig, Cost, BODY, MOVABLE, POSE, ROBOT};
use c3c_model::world::World;
use c3c_task::provider::{Contract, Mode, Monitor, Route};
use c3c_task::{Config, Value};

/// The parameters of a push of a held body (`carry`, and `carry-shape` with the pair's shape).
pub const PUSH_PARAMS: &[(&str, ArgType)] = &[
    ("robot", ROBOT),
    ("support", BODY),
    ("object", MOVABLE),
    ("robot-from", POSE),
    ("object-from", POSE),
    ("object-to", POSE),
];

pub static SIG: ContractSig = ContractSig {
    name: "carry",
    params: PUSH_PARAMS,
    cost: Cost::Expensive,
    mode_dependent: true,
    goal_test: false,
    doc: "The robot can push `object`, held rigidly, from `object-from` to `object-to` on `support`. The pair is the smallest disk enclosing the robot's disk (at `robot-from`) and the object's circumscribed disk (about its centroid, at `object-from`), rigid with the robot; the robot ends at `object-to ∘ object-from⁻¹ ∘ robot-from`. Obstacles: the bodies on `support` except `object`. **global**: the pair disk's start and end centres lie in one component of the freespace for that radius (with the contracts' 5 mm margin, as for `motion`); the reactive layer pushes inside exactly that component. **local**: the straight sweep of the pair disk is clear.",
};

pub struct Carry;

/// Smallest disk containing the robot's disk and the circumscribed disk of the held body,
/// returned as (centre in the robot frame, radius): rigid with the robot.
pub fn pair_disk(world: &World, robot: &Pose, object: &Polygon) -> (Point, f64) {
    let r = world.robot.radius;
    let c_o = object.centroid();
    let r_o = object.circumradius_about(c_o);
    let c_r = robot.xy();
    let d = ((c_o[0] - c_r[0]).powi(2) + (c_o[1] - c_r[1]).powi(2)).sqrt();
    let (center, radius) = if d + r_o <= r {
        (c_r, r)
    } else if d + r <= r_o {
        (c_o, r_o)
    } else {
        let big = (d + r + r_o) / 2.0;
        let t = (big - r) / d.max(1e-12);
        (
            [
                c_r[0] + t * (c_o[0] - c_r[0]),
                c_r[1] + t * (c_o[1] - c_r[1]),
            ],
            big,
        )
    };
    // Expressed in the robot frame, so that it moves rigidly with the robot.
    let local = robot.inverse().apply(center);
    (local, radius)
}

/// The support, the object, and the pair disk's radius and start and end centres.
fn pair_motion(cx: &ContractContext, args: &[Value]) -> Option<(usize, usize, f64, Point, Point)> {
    let w = cx.world;
    let s = cx.body(args.get(1)?)?;
    let m = cx.body(args.get(2)?)?;
    let (rfrom, mfrom, mto) = (
        args.get(3)?.as_pose()?,
        args.get(4)?.as_pose()?,
        args.get(5)?.as_pose()?,
    );
    let object = w.bodies[m].polygon.transformed(&mfrom);
    let (local, radius) = pair_disk(w, &rfrom, &object);
    let rto = mto.compose(&mfrom.relative(&rfrom));
    Some((s, m, radius, rfrom.apply(local), rto.apply(local)))
}

/// Whether the pushed object (`args[2]`, on the support `args[1]`) has the robot or a body
/// standing on it: such bodies would have to travel with it, which no push models, so both
/// pair models refuse the push. `None` when the arguments are not bodies.
pub(super) fn carries_riders(cx: &ContractContext, args: &[Value], cfg: &Config) -> Option<bool> {
    let m = cx.body(args.get(2)?)?;
    cx.body(args.get(1)?)?;
    Some(cfg.robot_on == m || cfg.on.contains(&Some(m)))
}

impl Contract for Carry {
    fn signature(&self) -> &'static ContractSig {
        &SIG
    }

    fn decide(&self, cx: &ContractContext, args: &[Value], cfg: &Config) -> Option<bool> {
        if carries_riders(cx, args, cfg)? {
            return Some(false);
        }
        let (s, m, radius, a, b) = pair_motion(cx, args)?;
        Some(match cx.mode {
            Mode::Global => cx
                .freespace(cfg, s, radius, &[m])
                .same_component(a, b, COMPONENT_TOL),
            Mode::Local => cx.sweep_world(cfg, s, &[m]).capsule_free(a, b, radius),
        })
    }

    /// The pair disk moving from its start to its end centre on `support`, the object not an
    /// obstacle.
    fn monitor(&self, cx: &ContractContext, args: &[Value], _cfg: &Config) -> Option<Monitor> {
        let (support, m, radius, from, to) = pair_motion(cx, args)?;
        Some(Monitor::Disk {
            support,
            radius,
            from,
            to,
            except: vec![m],
        })
    }

    /// The pair disk's centre along a shortest route of its component (global) or straight
    /// (local), the robot rigid with it at its starting heading, then the turn of the pair
    /// about the disk's centre to the heading the push ends at.
    fn route(&self, cx: &ContractContext, args: &[Value], cfg: &Config) -> Option<Route> {
        let (s, m, radius, a, b) = pair_motion(cx, args)?;
        let (rfrom, mfrom, mto) = (
            args.get(3)?.as_pose()?,
            args.get(4)?.as_pose()?,
            args.get(5)?.as_pose()?,
        );
        let object = cx.world.bodies[m].polygon.transformed(&mfrom);
        let (local, _) = pair_disk(cx.world, &rfrom, &object);
        let centres = match cx.mode {
            Mode::Global => cx
                .freespace(cfg, s, radius, &[m])
                .route(a, b, COMPONENT_TOL)?,
            Mode::Local => vec![a, b],
        };
        // The robot's pose with the disk's centre at `c`, the robot at heading `theta`.
        let at = |c: Point, theta: f64| {
            let o = Pose::new(0.0, 0.0, theta).apply(local);
            Pose::new(c[0] - o[0], c[1] - o[1], theta)
        };
        let mut robot: Vec<Pose> = centres.iter().map(|c| at(*c, rfrom.theta)).collect();
        robot.push(mto.compose(&mfrom.relative(&rfrom)));
        Some(Route {
            robot,
            disk: Some((local, radius)),
        })
    }
}

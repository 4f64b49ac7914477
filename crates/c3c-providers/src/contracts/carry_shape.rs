//! `carry-shape`: the robot can push an object, held rigidly, from one pose to another, the
//! pair taken by its own shape (the robot's disk and the object's polygon) in a configuration
//! space layered by heading (`c3c_geometry::layered`).

use super::{footprint, ContractContext, COMPONENT_TOL};
use c3c_geometry::layered::{pair_sweep_free, PairShape, DEFAULT_HEADINGS};
use c3c_geometry::Pose;
use c3c_model::signature::{ContractSig, Cost};
use c3c_task::provider::{Contract, Mode, Monitor, Route};
use c3c_task::{Config, Value};

/// Headings of the layered space (layers 2π/64 apart, from the heading the object starts at).
pub const HEADINGS: usize = DEFAULT_HEADINGS;

pub static SIG: ContractSig = ContractSig {
    name: "carry-shape",
    params: super::carry::PUSH_PARAMS,
    cost: Cost::Expensive,
    mode_dependent: true,
    goal_test: false,
    doc: "As `carry`, with the pair by its own shape: the robot's disk (at `robot-from`) and the object's polygon, rigid in the object's frame (a bridge segment joins them across the grip gap); the robot ends at `object-to ∘ object-from⁻¹ ∘ robot-from`. Obstacles: the bodies on `support` except `object`. **global**: `object-from` and `object-to` lie in one component of the pair's layered freespace: 64 layers, the pair's freespace at the headings `θ(object-from) + 2πk/64` (support eroded by the pair, obstacles grown by the reflected pair, with the contracts' 5 mm margin), joined where the region the pair sweeps turning between neighbouring headings is free; a target between two headings must lie where that turn is free. **local**: the pair moving straight, position and heading interpolated together (the heading the short way round), sweeps nothing outside the support or into an obstacle.",
};

pub struct CarryShape;

/// The support, the object, the pair, and the object's start and end poses.
fn pair_motion(
    cx: &ContractContext,
    args: &[Value],
) -> Option<(usize, usize, PairShape, Pose, Pose)> {
    let w = cx.world;
    let s = cx.body(args.get(1)?)?;
    let m = cx.body(args.get(2)?)?;
    let (rfrom, mfrom, mto) = (
        args.get(3)?.as_pose()?,
        args.get(4)?.as_pose()?,
        args.get(5)?.as_pose()?,
    );
    let pair = PairShape::of(&w.bodies[m].polygon, &mfrom, &rfrom, w.robot.radius);
    Some((s, m, pair, mfrom, mto))
}

impl Contract for CarryShape {
    fn signature(&self) -> &'static ContractSig {
        &SIG
    }

    fn decide(&self, cx: &ContractContext, args: &[Value], cfg: &Config) -> Option<bool> {
        if super::carry::carries_riders(cx, args, cfg)? {
            return Some(false);
        }
        let (s, m, pair, from, to) = pair_motion(cx, args)?;
        Some(match cx.mode {
            Mode::Global => cx
                .layered(cfg, s, &[m], &pair, from.theta, HEADINGS)
                .same_component(&from, &to, COMPONENT_TOL),
            Mode::Local => pair_sweep_free(
                &pair,
                &footprint(cx.world, cfg, s),
                &cx.obstacles(cfg, s, &[m]),
                &from,
                &to,
            ),
        })
    }

    /// The robot's disk moving from its start to its end position on `support`, the object not
    /// an obstacle (the pair's own shape is checked by the executive's safety filter while it
    /// follows its route).
    fn monitor(&self, cx: &ContractContext, args: &[Value], _cfg: &Config) -> Option<Monitor> {
        let (support, m, _, from, to) = pair_motion(cx, args)?;
        let rfrom = args.get(3)?.as_pose()?;
        let rto = to.compose(&from.relative(&rfrom));
        Some(Monitor::Disk {
            support,
            radius: cx.world.robot.radius,
            from: rfrom.xy(),
            to: rto.xy(),
            except: vec![m],
        })
    }

    /// Global: the layered route of the object (translations at a layer's heading, turns about
    /// the object's origin); local: the straight interpolation, in steps of one layer's turn.
    /// The robot rigid with the object.
    fn route(&self, cx: &ContractContext, args: &[Value], cfg: &Config) -> Option<Route> {
        let (s, m, pair, from, to) = pair_motion(cx, args)?;
        let grip = from.relative(&args.get(3)?.as_pose()?);
        let object = match cx.mode {
            Mode::Global => cx
                .layered(cfg, s, &[m], &pair, from.theta, HEADINGS)
                .route(&from, &to, COMPONENT_TOL)?,
            Mode::Local => {
                let turn = c3c_geometry::normalize_angle(to.theta - from.theta);
                let step = std::f64::consts::TAU / HEADINGS as f64;
                let n = ((turn.abs() / step).ceil() as usize).max(1);
                (0..=n)
                    .map(|i| {
                        let t = i as f64 / n as f64;
                        Pose::new(
                            from.x + t * (to.x - from.x),
                            from.y + t * (to.y - from.y),
                            from.theta + t * turn,
                        )
                    })
                    .collect()
            }
        };
        Some(Route {
            robot: object.iter().map(|o| o.compose(&grip)).collect(),
            disk: None,
        })
    }
}

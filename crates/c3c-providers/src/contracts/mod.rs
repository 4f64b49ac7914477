//! Contract providers: the built-in functions that decide action requirements (the paper's
//! g_a) on a configuration, one provider per file, each implementing
//! [`c3c_task::Contract`]. `motion` and `carry` come in two modes, selected at run time:
//!
//! * **global** (the paper's global reactive approach): feasible iff start and target lie in the
//!   same connected component of the freespace of the support; components are cached per
//!   configuration of the obstacles;
//! * **local** (the baseline): feasible iff the straight-line sweep is collision free.
//!
//! Every approximation is conservative: a "feasible" answer is feasible for the exact shapes.
//! The registry (`crate::builtins`) lists the providers.

pub mod carry;
pub mod carry_shape;
pub mod clear;
pub mod flight;
pub mod in_region;
pub mod jump;
pub mod motion;
pub mod near;
pub mod touching;
pub mod within;

pub use c3c_task::context::{
    footprint, pose_key, ContractContext, ContractStats, Count, COMPONENT_TOL,
};
pub use c3c_task::provider::Mode;
pub use carry::pair_disk;
pub use touching::GRIP_DISTANCE;

use c3c_geometry::{self as geometry, Freespace};
use c3c_model::world::{ObjectKind, Role, World};
use c3c_task::{Config, Statics, Value};

/// The body an argument known at grounding time names, if it names one.
fn static_body(world: &World, args: &[Option<Value>], i: usize) -> Option<usize> {
    match world.object_kind(args.get(i)?.as_ref()?.as_obj()?)? {
        ObjectKind::Body(b) => Some(b),
        _ => None,
    }
}

/// A real argument known at grounding time.
fn static_real(args: &[Option<Value>], i: usize) -> Option<f64> {
    args.get(i)?.as_ref()?.as_real()
}

/// Why the robot can never stand on body `s` (its disk does not fit), if it cannot. Proved
/// once per shape of body (the memo of `statics`), however many groundings name it.
fn supports_robot(world: &World, statics: &Statics, s: usize) -> Option<String> {
    let b = &world.bodies[s];
    let fits = statics.shape_fact("robot-fits-on", s, || {
        !Freespace::compute(&b.polygon, world.robot.radius, &[])
            .components()
            .is_empty()
    });
    (!fits).then(|| {
        format!(
            "the robot (radius {}) does not fit on `{}`",
            world.robot.radius, b.name
        )
    })
}

/// `(C ?body ?support ?pose)` for `clear` (every other body on the support is an obstacle)
/// and `within` (`only_static`: only the static bodies are): `body` at `pose` lies inside
/// `support` and clear of those bodies; for the robot, its load travels with it; a movable body
/// must also be clear of the robot's disk (for `clear`) unless the robot holds it.
fn placed_clear(
    cx: &ContractContext,
    args: &[Value],
    cfg: &Config,
    only_static: bool,
) -> Option<bool> {
    let w = cx.world;
    let agent = args.first()?.as_obj()?;
    let s = cx.body(args.get(1)?)?;
    let p = args.get(2)?.as_pose()?;
    let support = footprint(w, cfg, s);
    let me = cx.body(&args[0]);
    let shape = match me {
        Some(b) => Some(w.bodies[b].polygon.transformed(&p)),
        None if agent == 0 => None,
        None => return None,
    };
    let inside = match &shape {
        Some(poly) => geometry::polygon_inside_polygon(poly, &support),
        None => geometry::disk_inside_polygon(p.xy(), w.robot.radius, &support),
    };
    if !inside {
        return Some(false);
    }
    for o in 0..w.bodies.len() {
        if cfg.on[o] != Some(s)
            || Some(o) == me
            || (only_static && w.bodies[o].role == Role::Movable)
        {
            continue;
        }
        // The robot's own load travels with it.
        if me.is_none() && cfg.holding == Some(o) {
            continue;
        }
        let op = footprint(w, cfg, o);
        let clear = match &shape {
            Some(poly) => !geometry::polygons_overlap(poly, &op),
            None => geometry::disk_clear_of_polygon(p.xy(), w.robot.radius, &op),
        };
        if !clear {
            return Some(false);
        }
    }
    if let (Some(poly), false) = (&shape, only_static) {
        if cfg.robot_on == s
            && cfg.holding != me
            && !geometry::disk_clear_of_polygon(cfg.robot.xy(), w.robot.radius, poly)
        {
            return Some(false);
        }
    }
    Some(true)
}

/// Static impossibility of `clear`/`within`: the robot cannot stand on a body too small for its
/// disk.
fn placed_impossible(args: &[Option<Value>], world: &World, statics: &Statics) -> Option<String> {
    let s = static_body(world, args, 1)?;
    let agent_is_robot = args.first()?.as_ref()?.as_obj()? == 0;
    if agent_is_robot {
        return supports_robot(world, statics, s);
    }
    None
}

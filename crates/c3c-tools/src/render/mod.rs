//! `c3c render`: the world of a problem seen from above, as SVG (and PNG through resvg).
//!
//! What is drawn, bottom to top: surfaces shaded by height; the contracts' view, built from
//! the execution monitors of the plan's steps (`c3c_task::monitors::step_monitors`): for each
//! monitored disk, the freespace component it must stay in (global) or its straight sweep
//! (local); without a plan, the freespace components of the robot's support; regions (those a goal names highlighted); static and movable bodies
//! (movables hatched); a plan as numbered steps (walks as arrows, pushes with the object's
//! swept outline, jumps as arcs, grasps and releases as small diamonds); the robot with its
//! radius and heading; labels; a legend with the heights.
//!
//! What a step does is read off the states before and after it (support changed: a jump; a
//! body moved: a push; holding changed: a grasp or release; else a walk), so the steps of any
//! domain are drawn. In global mode a walk follows a shortest route inside its freespace
//! component (the global contract only promises that one exists); in local mode walks are
//! straight, and sweeps that are not clear are marked.
//!
//! Geometry is written in world coordinates inside one group whose transform flips the y
//! axis (the world's y points up); labels are placed in page pixels so that text stays
//! upright. A plan is read from its `c3c-plan/1` JSON (see `docs/formats.md`) and checked
//! against the instance: a plan for another problem, or naming bodies the problem does not
//! have, is an error, never a panic.

mod labels;
mod legend;
pub mod overlay;
mod paths;
mod plan;
mod png;
mod scene;
mod style;

use labels::*;
use legend::*;
use paths::*;
pub use plan::read_plan;
use plan::*;
pub use png::svg_to_png;
use scene::*;
use style::*;

use c3c_geometry::{Point, Polygon, Pose, SweepWorld};
use c3c_model::world::Role;
use c3c_model::{Cond, Term};
use c3c_task::steps::{classify_step, moved_bodies, StepKind};
use c3c_task::{Config, Instance};
use c3c_task::{ContractContext, Mode};
use std::fmt::Write as _;
use svg::node::element::{
    Circle, Definitions, Element, Group, Line, Marker, Path, Pattern, Rectangle,
};
use svg::{Document, Node as _};

/// The font every label uses; [`svg_to_png`] loads only this one (embedded), so that the PNG
/// does not depend on the fonts of the machine.
pub const FONT_FAMILY: &str = "DejaVu Sans";
static FONT: &[u8] = include_bytes!("../../../../assets/DejaVuSans.ttf");

/// Largest coordinate (or angle) accepted in a plan.
pub const MAX_COORDINATE: f64 = 1e6;

/// Largest PNG side, in pixels.
pub const MAX_PNG_SIDE: u32 = 16384;

/// How to render.
#[derive(Clone, Debug)]
pub struct RenderOptions {
    /// The contracts' view: `Global` draws the freespace components of the robot's support,
    /// `Local` the straight-line sweeps of the plan's walks. `None`: the plan's mode, else
    /// global.
    pub contracts: Option<Mode>,
    /// Draw the plan's final state: bodies and robot at their final poses, solid, with the
    /// initial poses ghosted. Without a plan this is the initial state.
    pub final_state: bool,
    /// Width of the world's drawing, in pixels (the legend comes beside it).
    pub width: f64,
    /// An executed run drawn over the world (`c3c run --render`).
    pub overlay: Option<Overlay>,
}

pub use overlay::Overlay;

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            contracts: None,
            final_state: false,
            width: 800.0,
            overlay: None,
        }
    }
}

/// Renders the world of `inst` (and a `c3c-plan/1` plan, if given) as an SVG document.
///
/// Errors (never panics) on a plan that is malformed or does not belong to the instance: another
/// format, problem or domain, an initial state that differs, or names the problem lacks.
pub fn render_svg(
    inst: &Instance,
    plan: Option<&c3c_formats::plan::Plan>,
    opts: &RenderOptions,
) -> Result<String, String> {
    let plan = plan.map(|p| read_plan_view(inst, p)).transpose()?;
    Ok(Scene::new(inst, plan, opts).document())
}

/// The page coordinates, in the document [`render_svg`] draws with the same arguments, of world
/// points `pts` (for drawing over that document, e.g. an animation of a run).
pub fn page_points(
    inst: &Instance,
    plan: Option<&c3c_formats::plan::Plan>,
    opts: &RenderOptions,
    pts: &[Point],
) -> Result<Vec<(f64, f64)>, String> {
    let plan = plan.map(|p| read_plan_view(inst, p)).transpose()?;
    let scene = Scene::new(inst, plan, opts);
    Ok(pts.iter().map(|p| scene.view.px(*p)).collect())
}

/// The page size, in pixels per world metre, of the document [`render_svg`] draws.
pub fn page_scale(
    inst: &Instance,
    plan: Option<&c3c_formats::plan::Plan>,
    opts: &RenderOptions,
) -> Result<f64, String> {
    let plan = plan.map(|p| read_plan_view(inst, p)).transpose()?;
    Ok(Scene::new(inst, plan, opts).view.scale)
}

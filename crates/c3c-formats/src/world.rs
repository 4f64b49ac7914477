//! `c3c-world/1`: the world of a problem as compiled (`c3c world`).

use super::Format;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A point `[x, y]`, metres.
pub type Point = [f64; 2];
/// A pose `[x, y, theta]`: metres and radians.
pub type Pose = [f64; 3];

/// The world of a problem: the robot, the bodies and the regions, in the world frame except
/// for polygons (body and region frames).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct World {
    /// Every body, in declaration order.
    pub bodies: Vec<Body>,
    /// Always `"c3c-world/1"`.
    #[serde(deserialize_with = "super::check_format::<_, World>")]
    #[schemars(extend("const" = "c3c-world/1"))]
    pub format: String,
    /// The problem's name.
    pub problem: String,
    /// Every region, in declaration order.
    pub regions: Vec<Region>,
    pub robot: Robot,
}

impl Format for World {
    const FORMAT: &'static str = "c3c-world/1";
}

/// What a body is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// A support the robot and objects can stand on.
    Surface,
    /// An obstacle that never moves.
    Static,
    /// An object the robot can push or carry.
    Movable,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Body {
    pub name: String,
    /// Its support (`null` for surfaces).
    pub on: Option<String>,
    /// Counter-clockwise vertices in the body frame, not closed.
    pub polygon: Vec<Point>,
    /// The body frame in the world frame.
    pub pose: Pose,
    pub role: Role,
    /// Height of the top face, metres.
    pub z: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Region {
    pub name: String,
    /// The body given with `:on` (`null` without).
    pub on: Option<String>,
    /// Counter-clockwise vertices in the world frame.
    pub polygon: Vec<Point>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Robot {
    /// The movable body it holds at the start.
    pub holding: Option<String>,
    /// Largest distance of a jump across, metres.
    pub max_jump_distance: f64,
    /// Largest height difference of a jump up or down, metres.
    pub max_jump_height: f64,
    pub name: String,
    /// The body it stands on.
    pub on: String,
    pub pose: Pose,
    /// Radius of the robot's disk, metres.
    pub radius: f64,
}

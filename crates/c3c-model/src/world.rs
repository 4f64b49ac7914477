//! The world of a problem: the paper's 2.5D semiplanar model. Bodies are planar polygons (in
//! their own frame) with an SE(2) pose, the height z of their top and the support they stand
//! on; the robot is a disk with jump limits.

use c3c_formats::world as format;
use c3c_geometry::{Polygon, Pose};
use c3c_syntax::Span;
use serde::Serialize;

/// Largest gap between the robot's disk and an object it grasps or holds (metres): the
/// `touching` contract and the problem checker's `:holding` rule use it.
pub const GRIP_DISTANCE: f64 = 0.05;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    Surface,
    Static,
    Movable,
}

#[derive(Clone, Debug)]
pub struct Body {
    pub name: String,
    pub role: Role,
    /// The declared type (a built-in or a user subtype).
    pub ty: usize,
    pub z: f64,
    /// Index of the supporting body; `None` for surfaces.
    pub on: Option<usize>,
    pub pose: Pose,
    /// In the body frame.
    pub polygon: Polygon,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct Robot {
    pub name: String,
    pub radius: f64,
    pub max_jump_height: f64,
    pub max_jump_distance: f64,
    pub pose: Pose,
    pub on: usize,
    pub holding: Option<usize>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct Region {
    pub name: String,
    pub on: Option<usize>,
    /// In the world frame.
    pub polygon: Polygon,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct World {
    pub robot: Robot,
    pub bodies: Vec<Body>,
    pub regions: Vec<Region>,
}

/// What an object of the problem is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ObjectKind {
    Robot,
    Body(usize),
    Region(usize),
}

impl World {
    /// The gap between the robot's disk centred at `robot` and body `b`'s footprint at its pose
    /// in this world (negative when they overlap, down to minus the radius): what `touching`
    /// compares with [`GRIP_DISTANCE`].
    pub fn grip_gap(&self, b: usize, robot: c3c_geometry::Point) -> f64 {
        let body = &self.bodies[b];
        body.polygon
            .transformed(&body.pose)
            .distance_to_point(robot)
            - self.robot.radius
    }

    /// Objects in a fixed order: the robot, the bodies, the regions.
    pub fn objects(&self) -> Vec<ObjectKind> {
        let mut v = vec![ObjectKind::Robot];
        v.extend((0..self.bodies.len()).map(ObjectKind::Body));
        v.extend((0..self.regions.len()).map(ObjectKind::Region));
        v
    }
    pub fn object_of_body(&self, b: usize) -> usize {
        1 + b
    }
    /// The object id of region `r` (objects are the robot, the bodies, then the regions).
    pub fn object_of_region(&self, r: usize) -> usize {
        1 + self.bodies.len() + r
    }
    pub fn object_kind(&self, o: usize) -> Option<ObjectKind> {
        if o == 0 {
            Some(ObjectKind::Robot)
        } else if o <= self.bodies.len() {
            Some(ObjectKind::Body(o - 1))
        } else if o <= self.bodies.len() + self.regions.len() {
            Some(ObjectKind::Region(o - 1 - self.bodies.len()))
        } else {
            None
        }
    }
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// The `c3c-world/1` document of the world of problem `problem` (see `docs/formats.md`).
    pub fn to_document(&self, problem: &str) -> format::World {
        let name_of = |b: usize| self.bodies[b].name.clone();
        let pose = |p: &c3c_geometry::Pose| [p.x, p.y, p.theta];
        let r = &self.robot;
        format::World {
            bodies: self
                .bodies
                .iter()
                .map(|b| format::Body {
                    name: b.name.clone(),
                    on: b.on.map(name_of),
                    polygon: b.polygon.points.clone(),
                    pose: pose(&b.pose),
                    role: match b.role {
                        Role::Surface => format::Role::Surface,
                        Role::Static => format::Role::Static,
                        Role::Movable => format::Role::Movable,
                    },
                    z: b.z,
                })
                .collect(),
            format: <format::World as c3c_formats::Format>::FORMAT.into(),
            problem: problem.into(),
            regions: self
                .regions
                .iter()
                .map(|g| format::Region {
                    name: g.name.clone(),
                    on: g.on.map(name_of),
                    polygon: g.polygon.points.clone(),
                })
                .collect(),
            robot: format::Robot {
                holding: r.holding.map(name_of),
                max_jump_distance: r.max_jump_distance,
                max_jump_height: r.max_jump_height,
                name: r.name.clone(),
                on: name_of(r.on),
                pose: pose(&r.pose),
                radius: r.radius,
            },
        }
    }
}

//! Geometry layer of c3c: a 2.5D world of planar polygons, with a disk-shaped robot.
//!
//! * [`pose`]: planar rigid poses ([`Pose`]) and angle normalisation.
//! * [`polygon`]: validated simple polygons ([`Polygon`]) and tolerant predicates
//!   (all with [`TOUCH_TOL`]: touching is allowed, deeper penetration is not).
//! * [`freespace`]: the global contract, where a disk can stand ([`Freespace`]), conservative
//!   by construction, split into connected components (geo boolean operations).
//! * [`sweep`]: the local contract, collision checks for a disk moving straight
//!   ([`SweepWorld::capsule_free`], parry2d-f64 capsules).
//! * [`route`]: shortest routes inside a freespace component (visibility graph).
//! * [`convex`]: convex decomposition and conservative disk Minkowski sums shared by the two.

pub mod convex;
pub mod freespace;
pub mod polygon;
pub mod pose;
pub mod route;
pub mod sweep;

pub use freespace::Freespace;
pub use polygon::{
    disk_clear_of_polygon, disk_inside_polygon, polygon_distance, polygon_inside_polygon,
    polygons_overlap, Point, Polygon, PolygonError, TOUCH_TOL,
};
pub use pose::{normalize_angle, Pose};
pub use sweep::SweepWorld;

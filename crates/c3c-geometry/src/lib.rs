//! The geometry kernel of c3c: a 2.5D world of planar polygons, with a disk-shaped robot.
//!
//! Layers, each using only the ones above it:
//! * [`vector`]: the one vector type ([`Point`], operations as [`Vec2`] methods).
//! * [`predicates`]: exact orientation, segment intersection, point location (boundary rule
//!   documented there), distances, signed area.
//! * [`hull`]: the convex hull. [`clip`]: the half-plane clip of a convex ring.
//! * [`pose`]: planar rigid poses ([`Pose`]) and angle normalisation.
//! * [`polygon`]: validated simple polygons ([`Polygon`], vertex cap and a broad phase) and
//!   tolerant predicates (all with [`TOUCH_TOL`]: touching is allowed, deeper penetration is
//!   not).
//! * [`offset`]: Minkowski offsets of convex rings by a disk, the arc step a parameter.
//! * [`decompose`]: convex decompositions (Hertel-Mehlhorn; purge-aware cuts in
//!   [`decompose::purge_pieces`]).
//! * [`simplify`]: obstacle preparation (merge, outward simplification, snapping to walls,
//!   spike removal).
//! * [`freespace`]: the global contract, where a disk can stand ([`Freespace`], from a
//!   [`FreespaceSpec`]), conservative by construction, split into connected components.
//! * [`layered`]: the pushed pair by its own shape ([`layered::PairShape`]) in a configuration
//!   space layered by heading ([`layered::LayeredFreespace`]), and its straight sweep.
//! * [`sweep`]: the local contract, collision checks for a disk moving straight
//!   ([`SweepWorld::capsule_free`], parry2d-f64 capsules).
//! * [`route`]: shortest routes inside a freespace component (visibility graph, petgraph).

pub mod clip;
pub mod decompose;
pub mod freespace;
pub mod halfplane;
pub mod hull;
pub mod layered;
pub mod offset;
pub mod polygon;
pub mod pose;
pub mod predicates;
pub mod route;
pub mod simplify;
pub mod sweep;
pub mod vector;

pub use freespace::{Freespace, FreespaceBase, FreespaceSpec};
pub use polygon::{
    disk_clear_of_polygon, disk_inside_polygon, meeting_boxes, polygon_distance,
    polygon_inside_polygon, polygons_overlap, Polygon, PolygonError, TOUCH_TOL,
};
pub use pose::{normalize_angle, Pose};
pub use sweep::SweepWorld;
pub use vector::{Point, Vec2};

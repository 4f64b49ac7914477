//! The diffeomorphism `h` of the reactive layer, from the freespace of a convex workspace with
//! familiar polygonal obstacles onto a model world of disks (Vasilopoulos et al., IJRR 2022).
//! The construction, its guarantees and its known limits are described in `docs/reactive.md`.
//!
//! * here: the parameters, the model world and the map ([`Diffeo`]);
//! * [`rfun`]: R-functions and the switch's exponent;
//! * [`purge`]: purge trees (petgraph);
//! * [`node`]: one purge step, evaluated with its Jacobian, and its construction.
//!
//! Obstacle preparation and the decompositions are general geometry:
//! [`c3c_geometry::simplify`], [`c3c_geometry::decompose`].

mod node;
mod purge;
mod rfun;
#[cfg(test)]
pub(crate) mod tests;

use c3c_geometry::decompose::{convex_pieces, is_reflex, purge_pieces, purge_quality, GOOD_PURGE};
use c3c_geometry::halfplane::HalfPlane;
use c3c_geometry::predicates::signed_area;
use c3c_geometry::simplify::{drop_spikes, merge_obstacles, snap_to_walls, wall_side};
use c3c_geometry::vector::bounding_box as bbox;
use c3c_geometry::{Point, Polygon, Vec2};
use nalgebra::Matrix2;
use node::*;
use purge::*;
use rfun::*;

#[cfg(test)]
pub use purge::plan_tree;

/// Parameters of the construction.
#[derive(Clone, Debug)]
pub struct DiffeoParams {
    /// Width of the collar around each piece (m): `h` is the identity farther than this from
    /// every obstacle.
    pub collar: f64,
    /// Range of the implicit function `β` over which `σβ` falls from 1 to 0 (m).
    pub eps: f64,
    /// Steepness of `σβ`.
    pub mu1: f64,
    /// Steepness of `σγ`.
    pub mu2: f64,
    /// Exponent of the R-functions (at least 2).
    pub p: f64,
    /// Radius of a root's disk over the distance from its centroid to its boundary, in (0, 1).
    pub disk_ratio: f64,
    /// Largest outward displacement of an obstacle's boundary by the simplification (m); 0 keeps
    /// the merged rings as they are.
    pub simplify: f64,
}

impl Default for DiffeoParams {
    fn default() -> Self {
        DiffeoParams {
            collar: 0.4,
            eps: 0.4,
            mu1: 1.0,
            mu2: 0.05,
            p: 20.0,
            disk_ratio: 0.8,
            simplify: 0.02,
        }
    }
}

/// The model world: the workspace with a disk for every obstacle that does not touch its boundary.
#[derive(Clone, Debug)]
pub struct ModelWorld {
    /// The workspace (counter-clockwise, without collinear vertices).
    pub boundary: Vec<Point>,
    /// `(centre, radius)` of each model obstacle.
    pub disks: Vec<(Point, f64)>,
}

/// Why a diffeomorphism could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DiffeoError {
    /// The workspace is empty, degenerate or not convex.
    #[error("bad workspace: {0}")]
    BadWorkspace(String),
    /// An obstacle ring is not a valid simple polygon.
    #[error("bad obstacle {index}: {reason}")]
    BadObstacle {
        /// Index of the obstacle in the input.
        index: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// A parameter is not finite or out of range.
    #[error("bad parameters: {0}")]
    BadParams(String),
    /// The world is valid but outside what this construction handles.
    #[error("unsupported world: {0}")]
    Unsupported(String),
}

/// The map `h` from the freespace to the model world, with its Jacobian.
#[derive(Clone, Debug)]
pub struct Diffeo {
    model: ModelWorld,
    nodes: Vec<Node>,
    workspace: Vec<HalfPlane>,
    pieces: Vec<Piece>,
    obstacles: Vec<Vec<Point>>,
    prm: Prm,
}

impl Diffeo {
    /// Builds `h` for a convex counter-clockwise `workspace` and polygonal `obstacles` (any
    /// orientation, possibly overlapping each other or crossing `∂W`).
    pub fn new(
        workspace: &[Point],
        obstacles: &[Vec<Point>],
        params: &DiffeoParams,
    ) -> Result<Diffeo, DiffeoError> {
        check_params(params)?;
        let w = check_workspace(workspace)?;
        let (wlo, whi) = bbox(&w);
        let scale = (whi[0] - wlo[0]).max(whi[1] - wlo[1]);
        let wplanes = edge_planes(&w, 0.0);
        let mut input = Vec::with_capacity(obstacles.len());
        for (index, ring) in obstacles.iter().enumerate() {
            let poly = Polygon::new(ring.clone()).map_err(|e| DiffeoError::BadObstacle {
                index,
                reason: e.to_string(),
            })?;
            input.push(poly);
        }
        let tol_wall = 1e-7 * scale;
        let merged =
            merge_obstacles(&w, &input, params.simplify).map_err(DiffeoError::Unsupported)?;
        let mut trees = Vec::with_capacity(merged.len());
        let mut shapes = Vec::with_capacity(merged.len());
        for ring in merged {
            let ring = drop_spikes(snap_to_walls(&ring, &wplanes, tol_wall), tol_wall);
            if ring.len() < 3 {
                continue;
            }
            let poly = Polygon::new(ring).map_err(|e| {
                DiffeoError::Unsupported(format!("a merged obstacle is not simple: {e}"))
            })?;
            trees.push(build_tree(&poly, &wplanes, tol_wall, scale)?);
            shapes.push(poly.points);
        }
        let prm = Prm {
            eps: params.eps,
            mu1: params.mu1,
            mu2: params.mu2,
            ex: Exponent::new(params.p),
            inside_tol: 1e-9 * scale,
            tiny: 1e-12 * scale,
        };
        let mut nodes = Vec::new();
        let mut disks = Vec::new();
        for (t, tree) in trees.iter().enumerate() {
            for (pos, &pi) in tree.order.iter().enumerate() {
                let mut forbidden: Vec<&Piece> = Vec::new();
                for (u, other) in trees.iter().enumerate() {
                    if u != t {
                        forbidden.extend(other.pieces.iter());
                    }
                }
                let parent = match tree.roles[pi] {
                    Role::Child { parent, .. } => Some(parent),
                    _ => None,
                };
                for &later in &tree.order[pos + 1..] {
                    if Some(later) != parent {
                        forbidden.push(&tree.pieces[later]);
                    }
                }
                let node = build_node(tree, pi, &forbidden, &w, &wplanes, params, scale)?;
                if let Deform::Disk { radius } = node.deform {
                    disks.push((node.center, radius));
                }
                nodes.push(node);
            }
        }
        let pieces = trees.into_iter().flat_map(|t| t.pieces).collect();
        Ok(Diffeo {
            model: ModelWorld { boundary: w, disks },
            nodes,
            workspace: wplanes,
            pieces,
            obstacles: shapes,
            prm,
        })
    }

    /// The model world `h` maps onto.
    pub fn model(&self) -> &ModelWorld {
        &self.model
    }

    /// `h(x)`.
    pub fn map(&self, x: Point) -> Point {
        self.map_jacobian(x).0
    }

    /// `h(x)` and its Jacobian `Dh(x)` (`[[∂h1/∂x1, ∂h1/∂x2], [∂h2/∂x1, ∂h2/∂x2]]`), in closed
    /// form by the chain rule over the purges. Meaningful on free points; finite elsewhere.
    pub fn map_jacobian(&self, x: Point) -> (Point, Matrix2<f64>) {
        let mut y = x;
        let mut j = [1.0, 0.0, 0.0, 1.0];
        for node in &self.nodes {
            if let Some((h, jn)) = node.apply(y, &self.prm) {
                y = h;
                j = [
                    jn[0] * j[0] + jn[1] * j[2],
                    jn[0] * j[1] + jn[1] * j[3],
                    jn[2] * j[0] + jn[3] * j[2],
                    jn[2] * j[1] + jn[3] * j[3],
                ];
            }
        }
        (y, Matrix2::new(j[0], j[1], j[2], j[3]))
    }

    /// True iff `x` lies in the (closed) workspace and farther than `1e-9 * diam(W)` from every
    /// merged obstacle (so that rounding never counts a point of an obstacle's boundary as free).
    pub fn is_free(&self, x: Point) -> bool {
        if !(x[0].is_finite() && x[1].is_finite())
            || self.workspace.iter().any(|h| h.value(x) < 0.0)
        {
            return false;
        }
        let tol = self.prm.inside_tol;
        !self.pieces.iter().any(|p| {
            x[0] >= p.lo[0] - tol
                && x[0] <= p.hi[0] + tol
                && x[1] >= p.lo[1] - tol
                && x[1] <= p.hi[1] + tol
                && p.planes.iter().all(|h| h.value(x) >= -tol)
        })
    }

    /// Number of purge steps (one per convex piece).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The merged obstacles the map was built for (counter-clockwise, clipped to the workspace,
    /// holes filled, simplified outwards): the complement of the freespace [`Diffeo::is_free`]
    /// tests.
    pub fn obstacles(&self) -> &[Vec<Point>] {
        &self.obstacles
    }
}

// ---------------------------------------------------------------------------------------------
// Construction: inputs.

fn boxes_overlap(a: (Point, Point), b: (Point, Point)) -> bool {
    a.0[0] <= b.1[0] && b.0[0] <= a.1[0] && a.0[1] <= b.1[1] && b.0[1] <= a.1[1]
}

fn check_params(p: &DiffeoParams) -> Result<(), DiffeoError> {
    let fields = [
        ("collar", p.collar),
        ("eps", p.eps),
        ("mu1", p.mu1),
        ("mu2", p.mu2),
        ("p", p.p),
        ("disk_ratio", p.disk_ratio),
        ("simplify", p.simplify),
    ];
    for (name, v) in fields {
        if !v.is_finite() {
            return Err(DiffeoError::BadParams(format!("{name} is not finite")));
        }
    }
    for (name, v) in &fields[..4] {
        if *v <= 0.0 {
            return Err(DiffeoError::BadParams(format!(
                "{name} must be positive, got {v}"
            )));
        }
    }
    if p.p < 2.0 {
        return Err(DiffeoError::BadParams(format!(
            "p must be at least 2, got {}",
            p.p
        )));
    }
    if p.disk_ratio <= 0.0 || p.disk_ratio >= 1.0 {
        return Err(DiffeoError::BadParams(format!(
            "disk_ratio must lie in (0, 1), got {}",
            p.disk_ratio
        )));
    }
    if p.simplify < 0.0 {
        return Err(DiffeoError::BadParams(format!(
            "simplify must not be negative, got {}",
            p.simplify
        )));
    }
    Ok(())
}

/// Drops vertices where a ring goes straight on (relative 1e-12).
fn drop_straight(points: &[Point]) -> Vec<Point> {
    let n = points.len();
    (0..n)
        .filter(|&i| {
            let (a, v, b) = (points[(i + n - 1) % n], points[i], points[(i + 1) % n]);
            let (e1, e2) = (v.sub(a), b.sub(v));
            e1.cross(e2).abs() > 1e-12 * e1.norm() * e2.norm() || e1.dot(e2) < 0.0
        })
        .map(|i| points[i])
        .collect()
}

fn check_workspace(ws: &[Point]) -> Result<Vec<Point>, DiffeoError> {
    let poly = Polygon::new(ws.to_vec()).map_err(|e| DiffeoError::BadWorkspace(e.to_string()))?;
    let pts = drop_straight(&poly.points);
    let n = pts.len();
    let convex = n >= 3
        && (0..n).all(|i| {
            let (a, v, b) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
            v.sub(a).cross(b.sub(v)) > 0.0
        });
    if !convex {
        return Err(DiffeoError::BadWorkspace(
            "the workspace is not convex".to_string(),
        ));
    }
    Ok(pts)
}

/// The half-planes of the edges of a convex CCW ring longer than `min_len`.
pub fn edge_planes(poly: &[Point], min_len: f64) -> Vec<HalfPlane> {
    let n = poly.len();
    (0..n)
        .filter(|&i| poly[i].dist(poly[(i + 1) % n]) > min_len)
        .filter_map(|i| HalfPlane::left_of(poly[i], poly[(i + 1) % n]))
        .collect()
}

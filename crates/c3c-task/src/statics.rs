//! The static facts grounding decides with: the footprints of the bodies where they start, an
//! R-tree (rstar) over the boxes of the bodies that never move, and a memo of per-body facts
//! that providers prove once (such as "the robot's disk fits on this body").
//!
//! The index is what keeps grounding of pairwise relations near O(n log n): a provider that
//! can say which static bodies a parameter may name at all ([`crate::Contract::static_partners`],
//! e.g. `jump`: the bodies within the jump's reach of the take-off body) answers with one
//! R-tree query instead of a test of every body.

use c3c_geometry::{Point, Polygon};
use c3c_model::world::{Role, World};
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{RTree, AABB};
use std::collections::HashMap;
use std::sync::Mutex;

type Indexed = GeomWithData<Rectangle<[f64; 2]>, usize>;

/// Static facts of one world, built once per instance.
pub struct Statics {
    /// Per body: its footprint in the world frame, where it starts.
    footprints: Vec<Polygon>,
    /// Per body: the bounding box of its footprint.
    boxes: Vec<(Point, Point)>,
    /// The boxes of the bodies that never move (not movable).
    fixed: RTree<Indexed>,
    /// Per body: the first body with the same polygon (in its own frame).
    shape: Vec<usize>,
    /// Per (fact, body): facts proved once (see [`Statics::body_fact`]).
    facts: Mutex<HashMap<(&'static str, usize), bool>>,
}

impl Statics {
    pub fn new(world: &World) -> Statics {
        let footprints: Vec<Polygon> = world
            .bodies
            .iter()
            .map(|b| b.polygon.transformed(&b.pose))
            .collect();
        let boxes: Vec<(Point, Point)> = footprints.iter().map(Polygon::bounding_box).collect();
        let fixed = RTree::bulk_load(
            (0..world.bodies.len())
                .filter(|b| world.bodies[*b].role != Role::Movable)
                .filter(|b| {
                    boxes[*b]
                        .0
                        .iter()
                        .chain(&boxes[*b].1)
                        .all(|x| x.is_finite())
                })
                .map(|b| GeomWithData::new(Rectangle::from_corners(boxes[b].0, boxes[b].1), b))
                .collect(),
        );
        let mut first: HashMap<Vec<u64>, usize> = HashMap::new();
        let shape = world
            .bodies
            .iter()
            .enumerate()
            .map(|(b, body)| {
                let key = body
                    .polygon
                    .points
                    .iter()
                    .flat_map(|p| [p[0].to_bits(), p[1].to_bits()])
                    .collect();
                *first.entry(key).or_insert(b)
            })
            .collect();
        Statics {
            footprints,
            boxes,
            fixed,
            shape,
            facts: Mutex::new(HashMap::new()),
        }
    }

    /// The footprint of body `b` in the world frame, where it starts (for a body that never
    /// moves: where it always is).
    pub fn footprint(&self, b: usize) -> &Polygon {
        &self.footprints[b]
    }

    /// The bounding box of [`Statics::footprint`].
    pub fn bounding_box(&self, b: usize) -> (Point, Point) {
        self.boxes[b]
    }

    /// The bodies that never move whose footprint's bounding box comes within `distance` of
    /// the box `lo..hi` (a superset of those whose footprint does), in ascending order.
    /// A box or distance that is not finite gives every such body.
    pub fn fixed_near(&self, lo: Point, hi: Point, distance: f64) -> Vec<usize> {
        let d = distance.max(0.0) + 1e-9;
        let corners = [lo[0] - d, lo[1] - d, hi[0] + d, hi[1] + d];
        let mut out: Vec<usize> = if corners.iter().all(|x| x.is_finite()) {
            let envelope = AABB::from_corners([corners[0], corners[1]], [corners[2], corners[3]]);
            self.fixed
                .locate_in_envelope_intersecting(&envelope)
                .map(|g| g.data)
                .collect()
        } else {
            self.fixed.iter().map(|g| g.data).collect()
        };
        out.sort_unstable();
        out
    }

    /// A fact about the shape of body `b` (its polygon in its own frame) named `fact`, computed
    /// by `prove` the first time it is asked for any body of that shape and remembered (the
    /// fact must depend only on the polygon and the world's constants, such as the robot's
    /// radius: "the robot's disk fits on it").
    pub fn shape_fact(&self, fact: &'static str, b: usize, prove: impl FnOnce() -> bool) -> bool {
        let first = self.shape.get(b).copied().unwrap_or(b);
        self.body_fact(fact, first, prove)
    }

    /// A fact about body `b` named `fact`, computed by `prove` the first time it is asked for
    /// and remembered (the fact must depend only on the world, which never changes here).
    pub fn body_fact(&self, fact: &'static str, b: usize, prove: impl FnOnce() -> bool) -> bool {
        if let Some(known) = self
            .facts
            .lock()
            .ok()
            .and_then(|m| m.get(&(fact, b)).copied())
        {
            return known;
        }
        let value = prove();
        if let Ok(mut m) = self.facts.lock() {
            m.insert((fact, b), value);
        }
        value
    }
}

//! The static facts grounding decides with: the footprints of the bodies where they start, an
//! R-tree (rstar) over the boxes of the bodies that never move, and a memo of per-body facts
//! that providers prove once (such as "the robot's disk fits on this body").
//!
//! The index is what keeps grounding of pairwise relations near O(n log n): a provider that
//! can say which static bodies a parameter may name at all ([`crate::Contract::static_partners`],
//! e.g. `jump`: the bodies within the jump's reach of the take-off body) answers with one
//! R-tree query instead of a test of every body.

use c3c_geometry::{Freespace, Point, Polygon};
use c3c_model::world::{Role, World};
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{RTree, AABB};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

type Indexed = GeomWithData<Rectangle<[f64; 2]>, usize>;

/// A support, a radius (its bits) and the bodies standing on it as obstacles.
type ProofFreespaceKey = (usize, u64, Vec<usize>);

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
    /// The freespaces the proofs of no plan computed, per (support, radius, obstacles): they
    /// read only the bodies where they start (see [`Statics::freespace`]).
    freespaces: Mutex<crate::FastMap<ProofFreespaceKey, Arc<Freespace>>>,
    /// The same for regions: per (region, radius), the freespace of a disk inside the region.
    region_freespaces: Mutex<crate::FastMap<(usize, u64), Arc<Freespace>>>,
    /// What everything above depends on (see [`Statics::serves`]).
    key: Vec<u64>,
}

/// The world as the static facts see it: every body's role, type, height, support, pose and
/// polygon, every region, and the robot's radius and jump limits, bit for bit (names, spans
/// and the robot's start are left out).
fn world_key(w: &World) -> Vec<u64> {
    let mut k = vec![
        w.robot.radius.to_bits(),
        w.robot.max_jump_height.to_bits(),
        w.robot.max_jump_distance.to_bits(),
        w.bodies.len() as u64,
    ];
    let ring = |k: &mut Vec<u64>, p: &Polygon| {
        k.push(p.points.len() as u64);
        k.extend(
            p.points
                .iter()
                .flat_map(|q| [q[0].to_bits(), q[1].to_bits()]),
        );
    };
    for b in &w.bodies {
        k.extend([
            b.role as u64,
            b.ty as u64,
            b.z.to_bits(),
            b.on.map_or(0, |o| o as u64 + 1),
            b.pose.x.to_bits(),
            b.pose.y.to_bits(),
            b.pose.theta.to_bits(),
        ]);
        ring(&mut k, &b.polygon);
    }
    k.push(w.regions.len() as u64);
    for r in &w.regions {
        k.push(r.on.map_or(0, |o| o as u64 + 1));
        ring(&mut k, &r.polygon);
    }
    k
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
            freespaces: Mutex::new(crate::FastMap::default()),
            region_freespaces: Mutex::new(crate::FastMap::default()),
            key: world_key(world),
        }
    }

    /// `shared` when it was built for a world that is the same as `world` for everything static
    /// facts read ([`Statics::serves`]: another start or goal of one world), else new ones.
    pub fn shared_or_new(world: &World, shared: Option<&Arc<Statics>>) -> Arc<Statics> {
        match shared {
            Some(s) if s.serves(world) => s.clone(),
            _ => Arc::new(Statics::new(world)),
        }
    }

    /// Whether these statics hold for `world`: it has the same bodies (role, type, height,
    /// support, pose, polygon), regions and robot radius and jump limits as the world they
    /// were built for.
    pub fn serves(&self, world: &World) -> bool {
        self.key == world_key(world)
    }

    /// The freespace `compute` gives for a disk of radius `radius` on body `support` among the
    /// bodies `obstacles`, all where they start, computed once (the proofs of no plan: a warm
    /// world asks them again for each start and goal).
    pub fn freespace(
        &self,
        support: usize,
        radius: f64,
        obstacles: &[usize],
        compute: impl FnOnce() -> Freespace,
    ) -> Arc<Freespace> {
        memoised(
            &self.freespaces,
            (support, radius.to_bits(), obstacles.to_vec()),
            compute,
        )
    }

    /// The freespace `compute` gives for a disk of radius `radius` inside region `region`,
    /// computed once (as [`Statics::freespace`]).
    pub fn region_freespace(
        &self,
        region: usize,
        radius: f64,
        compute: impl FnOnce() -> Freespace,
    ) -> Arc<Freespace> {
        memoised(&self.region_freespaces, (region, radius.to_bits()), compute)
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

/// The entry of `key` in `map`, computed by `compute` the first time. A panic while computing
/// leaves the map whole (an entry goes in complete).
fn memoised<K: std::hash::Hash + Eq>(
    map: &Mutex<crate::FastMap<K, Arc<Freespace>>>,
    key: K,
    compute: impl FnOnce() -> Freespace,
) -> Arc<Freespace> {
    let known = map
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .get(&key)
        .cloned();
    if let Some(f) = known {
        return f;
    }
    let f = Arc::new(compute());
    map.lock()
        .unwrap_or_else(|e| e.into_inner())
        .insert(key, f.clone());
    f
}

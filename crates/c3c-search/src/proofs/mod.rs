//! Proofs of "no plan" decided before search: an over-approximation of everything the robot and
//! the movable bodies can reach, built from the freespace components of each support, and the
//! goals it cannot contain. See `docs/infeasibility.md`.
//!
//! **The abstraction.** Nodes are the freespace components of each support the robot can stand
//! on, for the robot's disk, with only the static bodies (and the movable bodies proved
//! immovable) as obstacles: removing obstacles only merges components, so a walk or a push
//! (whose robot disk stays inside the pair disk) never leaves a node. Edges are the jumps a
//! `jump` grounding allows between two components (height difference, the distance between the
//! components, and the `flight` contract's tall bodies cutting every straight flight). A
//! movable body the robot could stand on is one node joined with everything a jump's heights
//! allow.
//!
//! **Both modes.** The freespace here is computed for a disk slightly *smaller* than the robot's
//! (`proof_spec`): every position where the exact disk fits, with no margin, lies inside it.
//! It therefore contains both the global contracts' freespace (which adds a 5 mm margin) and
//! every position of a local sweep (the exact disk), so each proof holds in both modes.
//!
//! **Scope.** The geometric proofs apply only when every grounded action that moves the robot
//! or a movable body does so through a contract the abstraction reads ([`actions::classify`]);
//! otherwise only the discrete proofs (the relaxation, `c3c_task::relaxed`) are made.

mod actions;

use actions::Move;
use c3c_formats::plan::{Contracts, Proof, ProofKind};
use c3c_geometry::offset::FREESPACE_ARC_STEP;
use c3c_geometry::{Freespace, FreespaceSpec, Polygon};
use c3c_model::world::{ObjectKind, Role, World};
use c3c_model::{Cond, Term, WorldRole};
use c3c_task::relaxed::Relaxation;
use c3c_task::{ContractContext, Deadline, Instance, Value};
use geo::{BooleanOps, ConvexHull, Distance, Euclidean, Intersects};
use petgraph::graph::{DiGraph, NodeIndex};
use petgraph::visit::Bfs;
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::RTree;
use std::collections::HashMap;
use std::sync::Arc;

/// A proof with the text of its reason.
#[derive(Clone, Debug, PartialEq)]
pub struct Infeasible {
    pub proof: Proof,
    pub reason: String,
}

/// The freespace spec whose components contain every centre where the exact disk of `radius`
/// lies inside `support` and clear of its obstacles, with no margin: the disk is shrunk by the
/// corner overshoot of the circumscribed arcs (`1 / cos(step / 2)`) and by the snapping term of
/// [`FreespaceSpec::grown_radius`], twice over.
pub fn proof_spec(radius: f64, support: &Polygon) -> Option<FreespaceSpec> {
    let (lo, hi) = support.bounding_box();
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]) + 4.0 * radius + 0.01;
    let rho = radius * (FREESPACE_ARC_STEP / 2.0).cos() - 4e-8 * extent - 1e-7;
    (rho.is_finite() && rho > 0.0).then_some(FreespaceSpec {
        radius: rho,
        margin: 0.0,
        arc_step: FREESPACE_ARC_STEP,
    })
}

/// Both contract modes: every geometric proof holds in both.
fn both_modes() -> Vec<Contracts> {
    vec![Contracts::Global, Contracts::Local]
}

fn footprint(w: &World, b: usize) -> Polygon {
    w.bodies[b].polygon.transformed(&w.bodies[b].pose)
}

/// The freespace of a disk of `radius` on body `s` among `obstacles` (bodies), for proofs. A
/// convex support whose grown obstacles stand apart inside it (a box top with nothing on it,
/// a floor of separate boxes) is eroded by half-planes with the obstacles as holes, without
/// boolean operations ([`Freespace::of_convex_support`]: the same set up to their snapping).
/// It reads the bodies where they start only, so the instance's static facts keep it for
/// every instance of the same world (another start or goal: `Statics::freespace`).
fn free_of(inst: &Instance, s: usize, radius: f64, obstacles: &[usize]) -> Arc<Freespace> {
    let w = &inst.problem.world;
    inst.statics().freespace(s, radius, obstacles, || {
        let support = footprint(w, s);
        let Some(spec) = proof_spec(radius, &support) else {
            return Freespace::empty(radius);
        };
        let polys: Vec<Polygon> = obstacles.iter().map(|b| footprint(w, *b)).collect();
        Freespace::of_convex_support(&spec, &support, &polys)
            .unwrap_or_else(|| Freespace::with_spec(&spec, &support, &polys))
    })
}

/// The freespace of a disk of `radius` inside region `ri`, for proofs (kept by the instance's
/// static facts, as [`free_of`]); `None` when the proofs' disk has no spec for it.
fn region_free(inst: &Instance, ri: usize, radius: f64) -> Option<Arc<Freespace>> {
    let region = &inst.problem.world.regions[ri];
    let spec = proof_spec(radius, &region.polygon)?;
    Some(inst.statics().region_freespace(ri, radius, || {
        Freespace::with_spec(&spec, &region.polygon, &[])
    }))
}

/// A node of the abstraction: a component of a static support, or a movable support as a whole.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
enum Place {
    Component(usize, usize),
    OnMovable(usize),
}

struct Abstraction<'i> {
    inst: &'i Instance,
    /// Per static support the robot can stand on: its freespace for the robot's disk.
    free: HashMap<usize, Arc<Freespace>>,
    /// Movable bodies that can never move, with why.
    immovable: Vec<(usize, String)>,
    reached: Vec<Place>,
    /// Jumps that were refused (from where), with why, for the reasons.
    refused: Vec<(Place, String)>,
    /// The movable bodies the refinement proved never to move ([`refine`]), in the order
    /// proved: a subset of `immovable`.
    learned: Vec<usize>,
}

fn comp_name(w: &World, s: usize, i: usize, free: &Freespace) -> String {
    if free.len() == 1 {
        format!("`{}`", w.bodies[s].name)
    } else {
        format!("component {} of `{}`", i + 1, w.bodies[s].name)
    }
}

/// Whether every straight segment from `a` to `b` crosses one of `walls`: `a` and `b` meet no
/// common piece of their convex hull minus the walls. (A segment lies in the hull; one that
/// misses the walls joins its ends inside one piece.)
/// Where the centre of a flight cannot pass over a tall body: within `radius − TOUCH_TOL` of it
/// (the `flight` contract's test), as convex pieces grown with inscribed corners (inside the
/// exact set, shrunk a little more for the boolean operations' snapping).
fn keep_out(body: &Polygon, radius: f64) -> Vec<geo::Polygon<f64>> {
    let g = ((radius - c3c_geometry::TOUCH_TOL) * 0.999 - 1e-7).max(0.0);
    c3c_geometry::decompose::convex_pieces(body)
        .iter()
        .map(|piece| {
            let ring = c3c_geometry::offset::grow_convex_inscribed(piece, g, FREESPACE_ARC_STEP);
            geo::Polygon::new(
                geo::LineString::from(ring.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>()),
                vec![],
            )
        })
        .collect()
}

/// Returns the walls that meet the hull when they cut `a` from `b`, `None` when they do not.
fn cut_apart(
    a: &geo::Polygon<f64>,
    b: &geo::Polygon<f64>,
    walls: &[(usize, Vec<geo::Polygon<f64>>)],
) -> Option<Vec<usize>> {
    if walls.is_empty() {
        return None;
    }
    let both = geo::MultiPolygon(vec![a.clone(), b.clone()]);
    let hull = both.convex_hull();
    let mut rest = geo::MultiPolygon(vec![hull.clone()]);
    let mut met = vec![];
    for (i, pieces) in walls {
        if pieces.iter().any(|g| g.intersects(&hull)) {
            met.push(*i);
            rest = rest.difference(&geo::MultiPolygon(pieces.clone()));
        }
    }
    let joined = rest
        .0
        .iter()
        .any(|piece| piece.intersects(a) && piece.intersects(b));
    (!joined).then_some(met)
}

/// Every vertex of a component (its outline and its holes).
fn vertices(c: &geo::Polygon<f64>) -> impl Iterator<Item = [f64; 2]> + '_ {
    std::iter::once(c.exterior())
        .chain(c.interiors())
        .flat_map(|ring| ring.0.iter().map(|p| [p.x, p.y]))
}

/// The vertices of a component in runs of at most [`RUN`] consecutive ones along a ring, with
/// an R-tree of the runs' boxes: the nearest vertex to a point, exactly, from a tree some
/// [`RUN`] times smaller than one of the vertices (a floor among 1,280 boxes has some 50,000).
struct VertexIndex {
    points: Vec<[f64; 2]>,
    runs: RTree<Run>,
}

/// The box of a run of vertices and its range in [`VertexIndex::points`].
type Run = GeomWithData<Rectangle<[f64; 2]>, (usize, usize)>;

/// Two vertices, one of each component, and their distance.
type VertexPair = ([f64; 2], [f64; 2], f64);

/// Most vertices in one run of a [`VertexIndex`].
const RUN: usize = 16;

impl VertexIndex {
    fn new(c: &geo::Polygon<f64>) -> VertexIndex {
        let mut points = vec![];
        let mut runs = vec![];
        for ring in std::iter::once(c.exterior()).chain(c.interiors()) {
            let start = points.len();
            points.extend(ring.0.iter().map(|p| [p.x, p.y]));
            for lo in (start..points.len()).step_by(RUN) {
                let hi = (lo + RUN).min(points.len());
                let (a, b) = c3c_geometry::vector::bounding_box(&points[lo..hi]);
                runs.push(GeomWithData::new(Rectangle::from_corners(a, b), (lo, hi)));
            }
        }
        VertexIndex {
            points,
            runs: RTree::bulk_load(runs),
        }
    }

    /// The vertex nearest to `p` and its squared distance: the runs in order of the distance
    /// to their boxes, until a box lies farther than the best vertex found.
    fn nearest(&self, p: [f64; 2]) -> Option<([f64; 2], f64)> {
        let mut best: Option<([f64; 2], f64)> = None;
        for (run, d2) in self.runs.nearest_neighbor_iter_with_distance_2(&p) {
            if best.is_some_and(|(_, b)| d2 > b) {
                break;
            }
            let (lo, hi) = run.data;
            for q in &self.points[lo..hi] {
                let e = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
                if best.is_none_or(|(_, b)| e < b) {
                    best = Some((*q, e));
                }
            }
        }
        best
    }
}

/// The closest pair of vertices of `small` and of the component whose vertices are in `big`:
/// `(vertex of small, vertex of big, their distance)`. Their distance bounds the distance
/// between the two components from above, and the segment between them lies in the convex
/// hull of both.
fn nearest_vertices(small: &geo::Polygon<f64>, big: &VertexIndex) -> Option<VertexPair> {
    vertices(small)
        .filter_map(|p| {
            let (q, _) = big.nearest(p)?;
            Some((p, q, ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()))
        })
        .min_by(|x, y| x.2.total_cmp(&y.2))
}

/// Whether the segment `p..q` keeps more than 1e-6 away from every wall.
fn segment_clear(p: [f64; 2], q: [f64; 2], walls: &[&Vec<geo::Polygon<f64>>]) -> bool {
    let line = geo::Line::new(
        geo::coord! { x: p[0], y: p[1] },
        geo::coord! { x: q[0], y: q[1] },
    );
    walls
        .iter()
        .all(|pieces| pieces.iter().all(|g| Euclidean.distance(&line, g) > 1e-6))
}

impl<'i> Abstraction<'i> {
    /// Builds the abstraction, or `None` (with nothing proved) when an action moves things in a
    /// way it does not model or the deadline passed. `suspects` are the movable bodies the
    /// search never took hold of ([`refine`]): each one that the robot provably can never
    /// touch is fixed where it stands, and the abstraction is rebuilt with it as an obstacle
    /// (and as a support like a static one), until nothing more is proved.
    fn build(
        inst: &'i Instance,
        suspects: &[usize],
        deadline: Deadline,
    ) -> Option<Abstraction<'i>> {
        let w = &inst.problem.world;
        if w.bodies.iter().any(|b| {
            b.role != Role::Movable && b.on.is_some_and(|s| w.bodies[s].role == Role::Movable)
        }) {
            return None;
        }
        let mut moves = vec![];
        for ga in &inst.actions {
            moves.push(actions::classify(inst, ga).ok()?);
        }
        let r = w.robot.radius;
        // Supports the robot can stand on: where it starts and where a jump lands.
        let mut supports = vec![w.robot.on];
        for m in &moves {
            if let Move::Jump { from, to, .. } = m {
                for s in [*from, *to] {
                    if !supports.contains(&s) {
                        supports.push(s);
                    }
                }
            }
        }
        // The bodies standing on each body, in order (one pass, not one per support).
        let mut standing_on: Vec<Vec<usize>> = vec![vec![]; w.bodies.len()];
        for (b, body) in w.bodies.iter().enumerate() {
            if let Some(list) = body.on.and_then(|s| standing_on.get_mut(s)) {
                list.push(b);
            }
        }
        let statics_on = |s: usize, extra: &[usize]| -> Vec<usize> {
            standing_on[s]
                .iter()
                .copied()
                .filter(|b| w.bodies[*b].role != Role::Movable || extra.contains(b))
                .collect()
        };
        // A movable body moves only by a push: none of its groundings, or a pair that fits on
        // no support the robot can push on, and it never moves. The pair contains the robot's
        // disk; under the disk model (`carry`) also the body's circumscribed disk about its
        // centroid, which must then fit where the body stands (a push starts there).
        let mut immovable = vec![];
        for b in 0..w.bodies.len() {
            if w.bodies[b].role != Role::Movable {
                continue;
            }
            let models: Vec<bool> = moves
                .iter()
                .filter_map(|m| match m {
                    Move::Push { body, shape } if *body == b => Some(*shape),
                    _ => None,
                })
                .collect();
            if models.is_empty() {
                immovable.push((b, format!("no action can push `{}`", w.bodies[b].name)));
                continue;
            }
            let disk_only = models.iter().all(|shape| !shape);
            let poly = &w.bodies[b].polygon;
            let r_o = poly.circumradius_about(poly.centroid());
            let pair = if disk_only { r.max(r_o) } else { r };
            if deadline.passed() {
                return None;
            }
            let fits = supports
                .iter()
                .any(|s| !free_of(inst, *s, pair, &statics_on(*s, &[])).is_empty());
            // (A movable support keeps its shape wherever it goes, and its statics are none.)
            if !fits {
                let names: Vec<String> = supports
                    .iter()
                    .map(|s| format!("`{}`", w.bodies[*s].name))
                    .collect();
                let what = if disk_only {
                    "the disk enclosing the robot and it"
                } else {
                    "the robot's disk, part of the pair"
                };
                immovable.push((
                    b,
                    format!(
                        "`{}` cannot be pushed anywhere: {what} (radius at least {pair:.3}) fits in no freespace component of {} (contract `carry{}`)",
                        w.bodies[b].name,
                        names.join(", "),
                        if disk_only { "" } else { "-shape" }
                    ),
                ));
                continue;
            }
            if let (true, Some(s)) = (disk_only, w.bodies[b].on) {
                let centre = w.bodies[b].pose.apply(poly.centroid());
                let here = free_of(inst, s, r_o, &statics_on(s, &[]));
                if w.bodies[s].role != Role::Movable && here.component_of(centre, 0.0).is_none() {
                    immovable.push((
                        b,
                        format!(
                            "`{}` cannot be pushed from where it stands: the disk enclosing the robot and it contains its circumscribed disk (radius {r_o:.3} about its centroid), which does not fit there on `{}` (contract `carry`, the disk model; `carry-shape` pushes by the pair's own shape)",
                            w.bodies[b].name, w.bodies[s].name
                        ),
                    ));
                }
            }
        }
        // The suspects that move only when touched, all fixed where they stand at first; any
        // the robot can touch is freed, until none is (a greatest fixed point). Sound: until
        // the first of them is held, all stand where they started, so the abstraction with
        // them fixed covers every place the robot reaches before; from none of those places
        // can it touch one, so none is ever held, and none ever moves.
        let base: Vec<usize> = immovable.iter().map(|(b, _)| *b).collect();
        let mut held_never: Vec<usize> = suspects
            .iter()
            .copied()
            .filter(|m| {
                w.bodies.get(*m).is_some_and(|b| b.role == Role::Movable)
                    && !base.contains(m)
                    && actions::moves_only_when_touched(inst, *m)
            })
            .collect();
        loop {
            let mut fixed = base.clone();
            fixed.extend(held_never.iter().copied());
            let mut free = HashMap::new();
            for s in &supports {
                if deadline.passed() {
                    return None;
                }
                if w.bodies[*s].role != Role::Movable || fixed.contains(s) {
                    free.insert(*s, free_of(inst, *s, r, &statics_on(*s, &fixed)));
                }
            }
            let mut ab = Abstraction {
                inst,
                free,
                immovable: immovable.clone(),
                reached: vec![],
                refused: vec![],
                learned: vec![],
            };
            ab.reach(&moves, &fixed);
            if held_never.is_empty() {
                return Some(ab);
            }
            let whys: Vec<Option<String>> =
                held_never.iter().map(|m| ab.never_touched(*m)).collect();
            if whys.iter().all(Option::is_some) {
                for (m, why) in held_never.iter().zip(whys) {
                    ab.immovable.push((*m, why.unwrap_or_default()));
                }
                ab.learned = held_never;
                return Some(ab);
            }
            // Free the ones the robot may touch (all of them when it may stand on a movable
            // body, whose places are not bounded), and try again.
            let mut k = 0;
            held_never.retain(|_| {
                k += 1;
                whys[k - 1].is_some()
            });
        }
    }

    /// Why the robot can never touch movable body `m` standing where it starts: no place it can
    /// reach comes within grip distance of it (`None` when one may, or when the robot may stand
    /// on a movable body, whose places are not bounded).
    fn never_touched(&self, m: usize) -> Option<String> {
        let w = &self.inst.problem.world;
        if self
            .reached
            .iter()
            .any(|p| matches!(p, Place::OnMovable(_)))
        {
            return None;
        }
        let shape = footprint(w, m).to_geo();
        // The robot's disk touches `m` when its centre is within radius + grip distance of the
        // footprint (the `touching` contract), with a margin for rounding.
        let reach = w.robot.radius + c3c_model::world::GRIP_DISTANCE + 1e-6;
        let near = self.reached.iter().any(|p| match p {
            Place::Component(s, i) => {
                Euclidean.distance(&self.free[s].components()[*i], &shape) <= reach
            }
            Place::OnMovable(_) => true,
        });
        (!near).then(|| {
            format!(
                "the robot can never take hold of `{}`: no place it can reach ({}) comes within {:.3} m of it (its radius plus the grip distance, contract `touching`), and only a held body moves (found during search, which never held it)",
                w.bodies[m].name,
                self.reached_text(),
                reach - 1e-6
            )
        })
    }

    fn places_of(&self, s: usize) -> Vec<Place> {
        match self.free.get(&s) {
            Some(f) => (0..f.len()).map(|i| Place::Component(s, i)).collect(),
            None => vec![Place::OnMovable(s)],
        }
    }

    /// Breadth-first reachability over the components and the jumps (petgraph).
    fn reach(&mut self, moves: &[Move], fixed: &[usize]) {
        let w = &self.inst.problem.world;
        let mut graph: DiGraph<Place, ()> = DiGraph::new();
        let mut index: HashMap<Place, NodeIndex> = HashMap::new();
        let mut supports: Vec<usize> = self.free.keys().copied().collect();
        supports.sort_unstable();
        for m in moves {
            if let Move::Jump { from, to, .. } = m {
                for s in [from, to] {
                    if w.bodies[*s].role == Role::Movable && !supports.contains(s) {
                        supports.push(*s);
                    }
                }
            }
        }
        for s in &supports {
            for p in self.places_of(*s) {
                index.insert(p, graph.add_node(p));
            }
        }
        let mut refused = vec![];
        let statics = self.inst.statics();
        // Built when first needed: the keep-out pieces of each tall body, and an R-tree of the
        // vertices of each component.
        let mut keep_outs: HashMap<usize, Vec<geo::Polygon<f64>>> = HashMap::new();
        let mut vertex_trees: HashMap<Place, VertexIndex> = HashMap::new();
        // The closest pair of vertices of two components, by the unordered pair: a jump and
        // the jump back share it (whichever pair a tie gives, the witness only lets through
        // what the exact tests would).
        let mut closest: HashMap<(Place, Place), Option<VertexPair>> = HashMap::new();
        for m in moves {
            let Move::Jump {
                from,
                to,
                max_height,
                max_distance,
                clearance,
            } = m
            else {
                continue;
            };
            let (zf, zt) = (w.bodies[*from].z, w.bodies[*to].z);
            if max_height.is_some_and(|h| (zt - zf).abs() > h + 1e-9) {
                continue;
            }
            // The bodies under a flight may reach no higher than this (`flight`), if bounded.
            let ceiling = clearance.map(|c| zf.max(zt) + c);
            let tall = |b: usize| {
                ceiling.is_some_and(|top| w.bodies[b].z > top + 1e-9)
                    && (w.bodies[b].role != Role::Movable || fixed.contains(&b))
            };
            for a in self.places_of(*from) {
                for b in self.places_of(*to) {
                    let ok = match (a, b) {
                        (Place::Component(s, i), Place::Component(t, j)) => {
                            let ca = &self.free[&s].components()[i];
                            let cb = &self.free[&t].components()[j];
                            // A witness first: the closest pair of vertices (from an R-tree of
                            // the larger component's vertices) within max-distance, and the
                            // segment between them, which lies in the hull of both, clear of
                            // every tall body near it: then the exact tests below would let the
                            // jump through too (the distance is at most the pair's, and the
                            // segment joins the two in one piece of the hull minus the walls).
                            let pair = (a.min(b), a.max(b));
                            let nearest = *closest.entry(pair).or_insert_with(|| {
                                let count = |c: &geo::Polygon<f64>| {
                                    c.exterior().0.len()
                                        + c.interiors().iter().map(|r| r.0.len()).sum::<usize>()
                                };
                                let (small, big, big_place) = if count(ca) <= count(cb) {
                                    (ca, cb, b)
                                } else {
                                    (cb, ca, a)
                                };
                                let tree = vertex_trees
                                    .entry(big_place)
                                    .or_insert_with(|| VertexIndex::new(big));
                                nearest_vertices(small, tree)
                            });
                            let witness =
                                nearest.filter(|(p, q, d)| {
                                    if max_distance.is_some_and(|md| *d > md + 1e-9) {
                                        return false;
                                    }
                                    if ceiling.is_none() {
                                        return true;
                                    }
                                    let lo = [p[0].min(q[0]), p[1].min(q[1])];
                                    let hi = [p[0].max(q[0]), p[1].max(q[1])];
                                    let mut near: Vec<usize> = statics
                                        .fixed_near(lo, hi, w.robot.radius + 1e-3)
                                        .into_iter()
                                        .filter(|b| tall(*b))
                                        .collect();
                                    near.extend(fixed.iter().copied().filter(|b| {
                                        w.bodies[*b].role == Role::Movable && tall(*b)
                                    }));
                                    for b in &near {
                                        keep_outs.entry(*b).or_insert_with(|| {
                                            keep_out(&footprint(w, *b), w.robot.radius)
                                        });
                                    }
                                    let near: Vec<&Vec<geo::Polygon<f64>>> =
                                        near.iter().filter_map(|b| keep_outs.get(b)).collect();
                                    segment_clear(*p, *q, &near)
                                });
                            if witness.is_some() {
                                true
                            } else {
                                let d = Euclidean.distance(ca, cb);
                                if max_distance.is_some_and(|md| d > md + 1e-9) {
                                    refused.push((a, format!(
                                        "a jump from {} to {} spans at least {d:.3} m, more than max-distance {:.3} (contract `jump`)",
                                        comp_name(w, s, i, &self.free[&s]),
                                        comp_name(w, t, j, &self.free[&t]),
                                        max_distance.unwrap_or(0.0)
                                    )));
                                    false
                                } else {
                                    let walls: Vec<(usize, Vec<geo::Polygon<f64>>)> = (0..w
                                        .bodies
                                        .len())
                                        .filter(|b| tall(*b))
                                        .map(|b| {
                                            let pieces = keep_outs.entry(b).or_insert_with(|| {
                                                keep_out(&footprint(w, b), w.robot.radius)
                                            });
                                            (b, pieces.clone())
                                        })
                                        .collect();
                                    if let Some(met) = cut_apart(ca, cb, &walls) {
                                        let names: Vec<String> = met
                                            .iter()
                                            .map(|b| {
                                                format!(
                                                    "`{}` (top {} m)",
                                                    w.bodies[*b].name, w.bodies[*b].z
                                                )
                                            })
                                            .collect();
                                        refused.push((a, format!(
                                            "every flight from {} to {} passes over {}, higher than {:.3} m (contract `flight`)",
                                            comp_name(w, s, i, &self.free[&s]),
                                            comp_name(w, t, j, &self.free[&t]),
                                            names.join(", "),
                                            zf.max(zt) + clearance.unwrap_or(0.0)
                                        )));
                                        false
                                    } else {
                                        true
                                    }
                                }
                            }
                        }
                        _ => true,
                    };
                    if ok {
                        if let (Some(x), Some(y)) = (index.get(&a), index.get(&b)) {
                            graph.update_edge(*x, *y, ());
                        }
                    }
                }
            }
        }
        // Where the robot starts.
        let r0 = w.robot.pose.xy();
        let start: Vec<Place> = match self.free.get(&w.robot.on) {
            Some(f) => match f.component_of(r0, 1e-6) {
                Some(i) => vec![Place::Component(w.robot.on, i)],
                None => self.places_of(w.robot.on),
            },
            None => vec![Place::OnMovable(w.robot.on)],
        };
        let mut reached = vec![];
        for p in start {
            let Some(n) = index.get(&p) else { continue };
            let mut bfs = Bfs::new(&graph, *n);
            while let Some(x) = bfs.next(&graph) {
                if !reached.contains(&graph[x]) {
                    reached.push(graph[x]);
                }
            }
        }
        self.reached = reached;
        self.refused = refused;
    }

    fn reaches_support(&self, t: usize) -> bool {
        self.reached.iter().any(|p| match p {
            Place::Component(s, _) | Place::OnMovable(s) => *s == t,
        })
    }

    fn reached_text(&self) -> String {
        let w = &self.inst.problem.world;
        let names: Vec<String> = self
            .reached
            .iter()
            .map(|p| match p {
                Place::Component(s, i) => comp_name(w, *s, *i, &self.free[s]),
                Place::OnMovable(s) => format!("`{}`", w.bodies[*s].name),
            })
            .collect();
        names.join(", ")
    }

    fn refused_text(&self) -> String {
        let from_reached: Vec<&str> = self
            .refused
            .iter()
            .filter(|(p, _)| self.reached.contains(p))
            .map(|(_, s)| s.as_str())
            .collect();
        if from_reached.is_empty() {
            String::new()
        } else {
            let shown: Vec<&str> = from_reached.iter().take(3).copied().collect();
            let more = if from_reached.len() > 3 {
                format!(" (and {} more)", from_reached.len() - 3)
            } else {
                String::new()
            };
            format!("; {}{more}", shown.join("; "))
        }
    }
}

fn proof(
    kind: ProofKind,
    goal: &str,
    subject: String,
    contracts: &[&str],
    reason: String,
) -> Infeasible {
    Infeasible {
        proof: Proof {
            contracts: contracts.iter().map(|c| c.to_string()).collect(),
            goal: goal.to_string(),
            kind,
            modes: both_modes(),
            subject,
        },
        reason,
    }
}

fn obj_of(t: &Term) -> Option<usize> {
    match t {
        Term::Object(o) => Some(*o),
        _ => None,
    }
}

/// The geometric proofs: the first goal the abstraction proves unreachable, with the reason.
pub fn prove(inst: &Instance) -> Option<Infeasible> {
    prove_within(inst, &[], Deadline::none())
}

/// [`prove`] with the movable bodies the search never held as suspects ([`Abstraction::build`]),
/// giving up (`None`) once `deadline` passes. A proof that needed a suspect fixed says so.
pub fn prove_within(inst: &Instance, suspects: &[usize], deadline: Deadline) -> Option<Infeasible> {
    if let Some(found) = prove_footprints(inst) {
        return Some(found);
    }
    let ab = Abstraction::build(inst, suspects, deadline)?;
    let mut found = prove_goals(inst, &ab)?;
    let w = &inst.problem.world;
    for m in &ab.learned {
        if let Some((_, why)) = ab.immovable.iter().find(|(b, _)| b == m) {
            if !found.reason.contains(why.as_str()) {
                found
                    .reason
                    .push_str(&format!("; `{}` never moves: {why}", w.bodies[*m].name));
            }
        }
    }
    if !ab.learned.is_empty() && !found.proof.contracts.iter().any(|c| c == "touching") {
        found.proof.contracts.push("touching".into());
    }
    Some(found)
}

/// The footprint proofs: a goal region too small for the body that must lie in it.
fn prove_footprints(inst: &Instance) -> Option<Infeasible> {
    let w = &inst.problem.world;
    let cx = ContractContext::new(w, c3c_task::provider::Mode::Global);
    let holds = inst.goal_holds(&cx, &inst.init);
    let r = w.robot.radius;
    // Footprints first: they need no abstraction.
    for (gi, g) in inst.goal().iter().enumerate() {
        if holds[gi] {
            continue;
        }
        let text = inst.cond_text(&g.cond, &[]);
        if let Some((o, ri)) = in_region_goal(inst, &g.cond) {
            let region = &w.regions[ri];
            if o == 0 {
                let Some(f) = region_free(inst, ri, r) else {
                    continue;
                };
                if f.is_empty() {
                    return Some(proof(
                        ProofKind::Footprint,
                        &text,
                        format!("region `{}`", region.name),
                        &["in-region"],
                        format!("goal `{text}` is unreachable: the robot's disk (radius {r}) does not fit inside region `{}` anywhere (contract `in-region`)", region.name),
                    ));
                }
            } else if let Some(ObjectKind::Body(b)) = w.object_kind(o) {
                let (ab, ar) = (w.bodies[b].polygon.area(), region.polygon.area());
                if ab > ar + 1e-9 {
                    return Some(proof(
                        ProofKind::Footprint,
                        &text,
                        format!("region `{}`", region.name),
                        &["in-region"],
                        format!("goal `{text}` is unreachable: `{}` (area {ab:.3} m²) is larger than region `{}` (area {ar:.3} m²) (contract `in-region`)", w.bodies[b].name, region.name),
                    ));
                }
            }
        }
    }
    None
}

/// The proofs on the abstraction: the first goal it proves unreachable.
fn prove_goals(inst: &Instance, ab: &Abstraction) -> Option<Infeasible> {
    let w = &inst.problem.world;
    let cx = ContractContext::new(w, c3c_task::provider::Mode::Global);
    let holds = inst.goal_holds(&cx, &inst.init);
    let r = w.robot.radius;
    for (gi, g) in inst.goal().iter().enumerate() {
        if holds[gi] {
            continue;
        }
        let text = inst.cond_text(&g.cond, &[]);
        // A goal on a movable body that can never move.
        let mut reads = vec![];
        for t in g.cond.terms() {
            t.visit_vars(&mut |v, args| {
                if matches!(
                    inst.domain.variables[v].world,
                    Some(WorldRole::Pose | WorldRole::Support)
                ) {
                    if let Some(o) = args.first().and_then(obj_of) {
                        reads.push(o);
                    }
                }
            });
        }
        for o in reads.iter().filter(|o| **o != 0) {
            if let Some(ObjectKind::Body(b)) = w.object_kind(*o) {
                if let Some((_, why)) = ab.immovable.iter().find(|(x, _)| *x == b) {
                    return Some(proof(
                        ProofKind::Immovable,
                        &text,
                        format!("`{}`", w.bodies[b].name),
                        &["carry"],
                        format!("goal `{text}` is unreachable: {why}, and the goal does not hold where it stands"),
                    ));
                }
            }
        }
        match &g.cond {
            Cond::Eq(x, y) => {
                let lit = support_goal(inst, x, y).or_else(|| support_goal(inst, y, x));
                if let Some(t) = lit {
                    if !ab.reaches_support(t) {
                        return Some(proof(
                            ProofKind::Component,
                            &text,
                            format!("`{}`", w.bodies[t].name),
                            &["motion", "jump", "flight"],
                            format!(
                                "goal `{text}` is unreachable: from where it starts the robot can walk and jump only to {}, never onto `{}`{}{}",
                                ab.reached_text(),
                                w.bodies[t].name,
                                ab.refused_text(),
                                pruned_onto(inst, ab, t)
                            ),
                        ));
                    }
                }
                let lit = pose_goal(inst, x, y).or_else(|| pose_goal(inst, y, x));
                if let Some(p) = lit {
                    let inside = ab.reached.iter().any(|pl| match pl {
                        Place::Component(s, _) => ab.free[s]
                            .component_of(p, 1e-6)
                            .is_some_and(|i| *pl == Place::Component(*s, i)),
                        Place::OnMovable(_) => true,
                    });
                    if !inside {
                        return Some(proof(
                            ProofKind::Component,
                            &text,
                            format!("({} {})", p[0], p[1]),
                            &["motion", "jump"],
                            format!(
                                "goal `{text}` is unreachable: no freespace component the robot can reach ({}) contains ({}, {}){}",
                                ab.reached_text(),
                                p[0],
                                p[1],
                                ab.refused_text()
                            ),
                        ));
                    }
                }
            }
            Cond::Contract(..) => {
                let Some((0, ri)) = in_region_goal(inst, &g.cond) else {
                    continue;
                };
                let region = &w.regions[ri];
                let Some(fit) = region_free(inst, ri, r) else {
                    continue;
                };
                let meets = ab.reached.iter().any(|pl| match pl {
                    // `in-region` looks at the footprint only, not at the support.
                    Place::Component(s, i) => fit
                        .components()
                        .iter()
                        .any(|c| c.intersects(&ab.free[s].components()[*i])),
                    Place::OnMovable(_) => true,
                });
                if !meets {
                    let on = region
                        .on
                        .map(|s| format!(" on `{}`", w.bodies[s].name))
                        .unwrap_or_default();
                    return Some(proof(
                        ProofKind::Component,
                        &text,
                        format!("region `{}`", region.name),
                        &["motion", "jump", "flight"],
                        format!(
                            "goal `{text}` is unreachable: region `{}`{on} meets no freespace component the robot can reach ({}) with its disk inside the region (contract `motion`: walls and static bodies split the freespace, and no movable body can widen a gap between them){}",
                            region.name,
                            ab.reached_text(),
                            ab.refused_text()
                        ),
                    ));
                }
            }
            Cond::Neq(..) => {}
        }
    }
    None
}

/// The groundings pruned at compile time that would have put the robot on body `t`.
fn pruned_onto(inst: &Instance, ab: &Abstraction, t: usize) -> String {
    let w = &inst.problem.world;
    let target = Value::Obj(w.object_of_body(t));
    // Only jumps from where the robot can be.
    let from_reached = |action: usize, binding: &[Value]| {
        inst.domain.actions[action].requirement.iter().any(|c| match &c.cond {
            Cond::Eq(x, y) => [(x, y), (y, x)].into_iter().any(|(v, s)| {
                matches!(v, Term::Var(var, args) if inst.domain.variables[*var].world == Some(WorldRole::Support)
                    && args.first().and_then(|a| inst.static_value(a, binding)) == Some(Value::Obj(0)))
                    && inst.static_value(s, binding).is_some_and(|b| {
                        matches!(b.as_obj().and_then(|o| w.object_kind(o)), Some(ObjectKind::Body(b)) if ab.reaches_support(b))
                    })
            }),
            _ => false,
        })
    };
    let onto = |action: usize, binding: &[Value]| {
        inst.domain.actions[action].effects.iter().any(|e| {
            inst.domain.variables[e.var].world == Some(WorldRole::Support)
                && e.args.first().and_then(|a| inst.static_value(a, binding)) == Some(Value::Obj(0))
                && inst.static_value(&e.value, binding) == Some(target)
        })
    };
    // The reasons are built only for the three shown (grounding keeps none).
    let lines: Vec<String> = inst
        .pruned_where(3, |action, binding| {
            onto(action, binding) && from_reached(action, binding)
        })
        .into_iter()
        .map(|p| format!("{} is impossible: {}", p.label, p.reason))
        .collect();
    if lines.is_empty() {
        String::new()
    } else {
        format!("; {}", lines.join("; "))
    }
}

/// `(in-region OBJ (pose OBJ) REGION)` with both named: (object, region index).
fn in_region_goal(inst: &Instance, c: &Cond) -> Option<(usize, usize)> {
    let Cond::Contract(k, args) = c else {
        return None;
    };
    if inst.domain.contracts[*k].sig.name != "in-region" || args.len() != 3 {
        return None;
    }
    let o = obj_of(&args[0])?;
    let Term::Var(v, va) = &args[1] else {
        return None;
    };
    if inst.domain.variables[*v].world != Some(WorldRole::Pose)
        || va.first().and_then(obj_of) != Some(o)
    {
        return None;
    }
    match inst.problem.world.object_kind(obj_of(&args[2])?)? {
        ObjectKind::Region(ri) => Some((o, ri)),
        _ => None,
    }
}

/// `(= (on ROBOT) BODY)`: the body.
fn support_goal(inst: &Instance, x: &Term, y: &Term) -> Option<usize> {
    let Term::Var(v, args) = x else { return None };
    if inst.domain.variables[*v].world != Some(WorldRole::Support)
        || args.first().and_then(obj_of) != Some(0)
    {
        return None;
    }
    match inst.problem.world.object_kind(obj_of(y)?)? {
        ObjectKind::Body(b) => Some(b),
        _ => None,
    }
}

/// `(= (pose ROBOT) (x y theta))`: the position.
pub(crate) fn pose_goal(inst: &Instance, x: &Term, y: &Term) -> Option<[f64; 2]> {
    let Term::Var(v, args) = x else { return None };
    if inst.domain.variables[*v].world != Some(WorldRole::Pose)
        || args.first().and_then(obj_of) != Some(0)
    {
        return None;
    }
    match y {
        Term::Pose(p) => Some(p.xy()),
        _ => None,
    }
}

/// The pre-search hook of the pipeline: an `infeasible` outcome when the geometric proofs or
/// the relaxation (discrete reachability, never-set variables included) prove that no plan
/// exists; `None` to search.
pub fn before_search(inst: &Instance) -> Option<crate::planning::Outcome> {
    before_search_within(inst, Deadline::none())
}

/// [`before_search`] within the run's deadline: the proofs give up (nothing proved) once it
/// passes, and the search then answers `unsolved` (timeout) at its first check.
pub fn before_search_within(
    inst: &Instance,
    deadline: Deadline,
) -> Option<crate::planning::Outcome> {
    before_search_relaxed(inst, deadline, &mut None)
}

/// [`before_search_within`] that keeps the relaxation it builds in `relax` (or uses the one
/// there), so that the search's heuristic is handed it rather than building it again.
pub fn before_search_relaxed(
    inst: &Instance,
    deadline: Deadline,
    relax: &mut Option<Relaxation>,
) -> Option<crate::planning::Outcome> {
    let start = std::time::Instant::now();
    let found = prove_within(inst, &[], deadline).or_else(|| {
        if deadline.passed() {
            return None;
        }
        relaxed_proof_with(inst, relax.get_or_insert_with(|| Relaxation::new(inst)))
    })?;
    let stats = crate::planning::Stats {
        planning_time_s: start.elapsed().as_secs_f64(),
        ..Default::default()
    };
    Some(crate::planning::Outcome {
        status: crate::planning::Status::Infeasible,
        steps: vec![],
        reason: Some(found.reason),
        stats,
        proof: Some(found.proof),
        explanation: None,
    })
}

/// The relaxation's proof: every goal it cannot reach from the initial state, explained.
pub fn relaxed_proof(inst: &Instance) -> Option<Infeasible> {
    relaxed_proof_with(inst, &Relaxation::new(inst))
}

/// [`relaxed_proof`] with the relaxation of `inst` given.
pub fn relaxed_proof_with(inst: &Instance, relax: &Relaxation) -> Option<Infeasible> {
    let cx = ContractContext::new(&inst.problem.world, c3c_task::provider::Mode::Global);
    let holds = inst.goal_holds(&cx, &inst.init);
    let why = relax.explain_unreachable(inst, &holds);
    let (first, _) = why.first()?;
    let text = inst.cond_text(&inst.goal()[*first].cond, &[]);
    let mut contracts = vec![];
    for g in &why {
        if let Cond::Contract(k, _) = &inst.goal()[g.0].cond {
            contracts.push(inst.domain.contracts[*k].sig.name);
        }
    }
    let reason = why
        .iter()
        .map(|(_, s)| s.as_str())
        .collect::<Vec<_>>()
        .join("\n");
    Some(proof(
        ProofKind::Relaxed,
        &text,
        text.clone(),
        &contracts,
        reason,
    ))
}

/// The refinement of the proofs during search (`docs/infeasibility.md`, "Refined during
/// search"): the planner hands over what it learned ([`crate::planning::Evidence`]), and the
/// proofs are re-run on the abstraction with it; the first proof found ends the search
/// `infeasible`.
pub struct Refiner;

impl crate::planning::Refine for Refiner {
    fn refine(
        &self,
        inst: &Instance,
        evidence: &crate::planning::Evidence,
        deadline: Deadline,
    ) -> Option<(String, Proof)> {
        if evidence.never_held.is_empty() {
            return None;
        }
        let found = prove_within(inst, &evidence.never_held, deadline)?;
        Some((found.reason, found.proof))
    }
}

//! One control step of the reactive layer ([`Controller`]). The robot's position is mapped to
//! the model world of the diffeomorphism ([`super::diffeo`]), the law computes virtual inputs
//! toward the mapped target from model-space range readings (ray casts against the model disks
//! and the sensed unknown obstacles), and the inputs are pulled back to the robot through `Dh`.
//!
//! Pull-back for the unicycle (Vasilopoulos & Koditschek 2018, eqs. 24-25): with `e` the
//! heading, the model heading is `ξ = ∠(Dh e)`, so `v̂ = |Dh e| v` and
//! `ŵ = v ∂ξ/∂x·e + (det Dh / |Dh e|²) w`. `Dh` is closed form (see [`super::diffeo`]); the directional
//! derivative `∂ξ/∂x·e` (which needs second derivatives of `h`) is a central difference of the
//! closed-form `Dh` along `e`, with a step of [`FD_STEP`].
//!
//! For pushing, the controlled point is the centre of the circumscribed disk of the robot and
//! the held object (the same disk the `carry` contract uses). That point is rigid with the robot
//! and ahead of it, so it is fully actuated: the law's holonomic version gives its model
//! velocity, `Dh⁻¹` pulls it back, and the unicycle inputs follow from the point's offset.
//!
//! Unknown obstacles are convex (cylinders) and are not purged: they enter the model world at
//! `h(centre)` with their radius, which is exact where `h` is the identity (the standing
//! assumption of the construction: unknown obstacles are separated from familiar ones).

use super::diffeo::{Diffeo, DiffeoParams};
use super::law::{self, LawParams, Scratch};
use c3c_geometry::clip::shrink_convex;
use c3c_geometry::hull::convex_hull;
use c3c_geometry::{normalize_angle, Freespace, FreespaceSpec, Point, Polygon};
use nalgebra::{Matrix2, Vector2};

/// How far inside the component's straight sides the workspace's sides lie, in metres.
const WORKSPACE_INSET: f64 = 1e-6;

/// How far from its freespace component the controlled point may start, in metres.
pub const START_REACH: f64 = 0.3;

/// Margins (metres) around the start and goal of a drive of the candidate workspaces of
/// [`Controller::from_component_toward`], besides the full one.
pub const WORKSPACE_MARGINS: &[f64] = &[0.4, 0.75, 1.5, 3.0];

/// About how many grid points [`Controller::from_component_toward`] samples `|Dh|` at per
/// candidate workspace.
pub const CONDITIONING_SAMPLES: f64 = 1200.0;

fn polygon_area(ring: &[Point]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        .abs()
        * 0.5
}

/// Step of the central difference of `Dh` along the heading, in metres.
pub const FD_STEP: f64 = 1e-5;

/// The controller's parameters. There is no margin of its own: the controller drives inside
/// the component the `motion`/`carry` contracts certified, whose [`FreespaceSpec`] already
/// includes the margin it needs ([`FreespaceSpec::CONTRACT_MARGIN`]).
#[derive(Clone, Debug, Default)]
pub struct ReactiveParams {
    pub diffeo: DiffeoParams,
    pub law: LawParams,
}

/// A valid polygon from a closed geo ring (`None` for slivers).
fn ring_polygon(ring: &geo::LineString<f64>) -> Option<Polygon> {
    let mut pts: Vec<Point> = ring.0.iter().map(|c| [c.x, c.y]).collect();
    if pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    Polygon::new(pts).ok().filter(|p| p.area() > 1e-9)
}

/// One support's reactive controller for a disk of a given radius.
pub struct Controller {
    diffeo: Diffeo,
    params: LawParams,
    radius: f64,
    scratch: Scratch,
    ranges: Vec<f64>,
    disks: Vec<(Point, f64)>,
}

fn mat(j: &Matrix2<f64>, v: Point) -> Point {
    let r = j * Vector2::new(v[0], v[1]);
    [r[0], r[1]]
}

impl Controller {
    /// The controller of a disk of `radius` on `support` among the familiar `obstacles` (world
    /// footprints): the freespace of the contracts' spec ([`FreespaceSpec::contract`]) is
    /// computed, and the controller is built for its component that contains `start` (or the
    /// nearest one within [`START_REACH`]) by [`Controller::from_component`], exactly as the
    /// `motion` and `carry` contracts certify it.
    pub fn new(
        support: &Polygon,
        obstacles: &[Polygon],
        radius: f64,
        start: Point,
        p: &ReactiveParams,
    ) -> Result<Controller, String> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(format!(
                "the controlled radius must be positive, not {radius}"
            ));
        }
        let spec = FreespaceSpec::contract(radius);
        let free = Freespace::with_spec(&spec, support, obstacles);
        let i = free
            .component_of(start, 1e-6)
            .or_else(|| {
                (0..free.len())
                    .map(|i| (i, free.distance_to_component(i, start)))
                    .filter(|(_, d)| *d <= START_REACH)
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(i, _)| i)
            })
            .ok_or_else(|| "the start is in no freespace component".to_string())?;
        Controller::from_component(support, &free.components()[i], &spec, start, p)
    }

    /// The controller for one certified freespace `component` of `spec` on `support`, as it is:
    /// the workspace is the support's convex hull shrunk by the spec's grown radius (and 1e-6 m,
    /// so that the component meets the workspace's sides where it runs along the support's
    /// edges); the component is clipped to it, the part nearest `start` (within 0.3 m) is kept,
    /// and the diffeomorphism is built for it alone: its holes, and what separates it from the
    /// rest of the workspace (merged into the boundary), are its obstacles.
    pub fn from_component(
        support: &Polygon,
        component: &geo::Polygon<f64>,
        spec: &FreespaceSpec,
        start: Point,
        p: &ReactiveParams,
    ) -> Result<Controller, String> {
        use geo::BooleanOps;
        let radius = spec.radius;
        if !(radius.is_finite() && radius > 0.0) {
            return Err(format!(
                "the controlled radius must be positive, not {radius}"
            ));
        }
        let hull = convex_hull(&support.points);
        let Ok(support) = Polygon::new(support.points.clone()) else {
            return Err("the support is not a valid polygon".into());
        };
        let (lo, hi) = support.bounding_box();
        let inset = spec.grown_radius(lo, hi) + WORKSPACE_INSET;
        let workspace = shrink_convex(&hull, inset);
        if workspace.len() < 3 {
            return Err("the support is too small for the robot".into());
        }
        let w = Polygon::new(workspace.clone())
            .map_err(|e| format!("the workspace is degenerate: {e:?}"))?
            .to_geo();
        // Clipped to the workspace: the component lies in it up to the boolean operations'
        // snapping.
        let clipped = w.intersection(component);
        Controller::for_part_of(&workspace, &w, component, &clipped, radius, start, p)
    }

    /// The controller of [`Controller::from_component`] for one drive from `start` to `goal`,
    /// with its workspace chosen by measured conditioning: the full workspace and boxes around
    /// `start` and `goal` grown by [`WORKSPACE_MARGINS`] (each intersected with the full
    /// workspace, so convex) are candidates; a candidate counts only if its diffeomorphism can
    /// be built and `goal` is in (or within [`START_REACH`] of) the part of the component that
    /// holds `start`. The one with the smallest 99th percentile of `|Dh|` over a grid of its
    /// freespace ([`crate::conditioning`], at most about [`CONDITIONING_SAMPLES`] points) wins,
    /// the full workspace on ties. A smaller workspace cuts long obstacles, which are then
    /// merged into its boundary instead of purged through nested pieces into a small disk
    /// (docs/reactive.md, "Choosing the workspace of a drive"); its freespace is still a part of the
    /// certified component, so the contract's guarantee holds, and the law converges to `goal`
    /// because both lie in one connected part. Returns the controller and the chosen margin
    /// (`None`: the full workspace).
    pub fn from_component_toward(
        support: &Polygon,
        component: &geo::Polygon<f64>,
        spec: &FreespaceSpec,
        start: Point,
        goal: Point,
        p: &ReactiveParams,
    ) -> Result<(Controller, Option<f64>), String> {
        use geo::BooleanOps;
        let full = Controller::from_component(support, component, spec, start, p);
        if !(goal[0].is_finite() && goal[1].is_finite()) {
            return full.map(|c| (c, None));
        }
        let hull = convex_hull(&support.points);
        let (lo, hi) = support.bounding_box();
        let inset = spec.grown_radius(lo, hi) + WORKSPACE_INSET;
        let workspace = shrink_convex(&hull, inset);
        let reaches = |c: &Controller| {
            c.nearest_free(start, 0.2).is_some() && c.nearest_free(goal, START_REACH).is_some()
        };
        // Every candidate is measured on the same grid: the box around `start` and `goal` grown
        // by the smallest margin, where the drive mostly runs.
        let e = WORKSPACE_MARGINS[0];
        let (elo, ehi) = (
            [start[0].min(goal[0]) - e, start[1].min(goal[1]) - e],
            [start[0].max(goal[0]) + e, start[1].max(goal[1]) + e],
        );
        let step = ((ehi[0] - elo[0]) * (ehi[1] - elo[1]) / CONDITIONING_SAMPLES)
            .sqrt()
            .max(0.02);
        let grid: Vec<Point> = {
            let nx = ((ehi[0] - elo[0]) / step).floor() as usize;
            let ny = ((ehi[1] - elo[1]) / step).floor() as usize;
            (0..ny)
                .flat_map(|iy| {
                    (0..nx).map(move |ix| {
                        [
                            elo[0] + (ix as f64 + 0.5) * step,
                            elo[1] + (iy as f64 + 0.5) * step,
                        ]
                    })
                })
                .collect()
        };
        let mut best: Option<(f64, Controller, Option<f64>)> = None;
        let mut consider = |c: Controller, margin: Option<f64>| {
            let samples: Vec<crate::conditioning::Sample> = grid
                .iter()
                .filter(|x| c.is_free(**x))
                .map(|x| {
                    let (_, j) = c.diffeo.map_jacobian(*x);
                    let (hi, lo) = crate::conditioning::singular_values(&j);
                    if hi.is_finite() && j.determinant() > 0.0 && lo > 0.0 {
                        (*x, hi, hi / lo)
                    } else {
                        (*x, f64::INFINITY, f64::INFINITY)
                    }
                })
                .collect();
            let m = crate::conditioning::Conditioning::of(&samples, step);
            if m.singular > 0 || !m.norm[2].is_finite() {
                return;
            }
            let score = m.norm[2];
            if best.as_ref().is_none_or(|(b, _, _)| score < *b) {
                best = Some((score, c, margin));
            }
        };
        let full_err = match full {
            Ok(c) if reaches(&c) => {
                consider(c, None);
                None
            }
            Ok(c) => Some(Ok(c)),
            Err(e) => Some(Err(e)),
        };
        for &m in WORKSPACE_MARGINS {
            let (blo, bhi) = (
                [start[0].min(goal[0]) - m, start[1].min(goal[1]) - m],
                [start[0].max(goal[0]) + m, start[1].max(goal[1]) + m],
            );
            let mut ring = workspace.clone();
            for (a, b) in [
                ([blo[0], blo[1]], [bhi[0], blo[1]]),
                ([bhi[0], blo[1]], [bhi[0], bhi[1]]),
                ([bhi[0], bhi[1]], [blo[0], bhi[1]]),
                ([blo[0], bhi[1]], [blo[0], blo[1]]),
            ] {
                ring = c3c_geometry::clip::clip_half_plane(&ring, a, b, 0.0);
            }
            if ring.len() < 3 || polygon_area(&ring) >= 0.999 * polygon_area(&workspace) {
                continue;
            }
            let Ok(wp) = Polygon::new(ring.clone()) else {
                continue;
            };
            let w = wp.to_geo();
            let clipped = w.intersection(component);
            let built =
                Controller::for_part_of(&ring, &w, component, &clipped, spec.radius, start, p);
            if let Ok(c) = built {
                if reaches(&c) {
                    consider(c, Some(m));
                }
            }
        }
        match (best, full_err) {
            (Some((_, c, m)), _) => Ok((c, m)),
            (None, Some(r)) => r.map(|c| (c, None)),
            (None, None) => Err("no workspace gives a well-defined diffeomorphism".into()),
        }
    }

    /// The controller for the part of `free` (`component` clipped to workspace `w`, the polygon
    /// `workspace`) nearest `start`, within [`START_REACH`]: what lies outside `component` in
    /// the workspace (its holes, and what separates it from the rest of the workspace, merged
    /// into the boundary), and the other parts of `free`, are the diffeomorphism's obstacles.
    ///
    /// The outside is `w − component`, not `w − part`: along the support's edges the component
    /// reaches 1e-6 m beyond the workspace's sides, whereas the clipped part's edges there are
    /// the workspace's sides as the boolean operations snapped them (some 1e-8 m off). `w −
    /// part` can then leave slivers along the sides that join the pieces around the part, a
    /// ring whose outline is the whole workspace.
    #[allow(clippy::too_many_arguments)]
    fn for_part_of(
        workspace: &[Point],
        w: &geo::Polygon<f64>,
        component: &geo::Polygon<f64>,
        free: &geo::MultiPolygon<f64>,
        radius: f64,
        start: Point,
        p: &ReactiveParams,
    ) -> Result<Controller, String> {
        use geo::{BooleanOps, Distance, Euclidean};
        let at = geo::Point::new(start[0], start[1]);
        let chosen = free
            .0
            .iter()
            .enumerate()
            .map(|(i, c)| (i, Euclidean.distance(c, &at)))
            .filter(|(_, d)| *d <= START_REACH)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
            .ok_or_else(|| "the start is in no freespace component".to_string())?;
        let mut parts: Vec<Vec<Point>> = Vec::new();
        for piece in w.difference(component).0 {
            if piece.interiors().iter().any(|r| ring_polygon(r).is_some()) {
                return Err(
                    "the freespace component touches no side of the workspace (obstacles \
                     enclose it), which the diffeomorphism does not support"
                        .into(),
                );
            }
            if let Some(pp) = ring_polygon(piece.exterior()) {
                parts.push(pp.points);
            }
        }
        // The other parts of the clipped component (split off by the clipping, where the
        // component is thinner than the inset).
        for (i, other) in free.0.iter().enumerate() {
            if i != chosen {
                if let Some(pp) = ring_polygon(other.exterior()) {
                    parts.push(pp.points);
                }
            }
        }
        let diffeo = Diffeo::new(workspace, &parts, &p.diffeo).map_err(|e| e.to_string())?;
        Ok(Controller {
            diffeo,
            params: p.law.clone(),
            radius,
            scratch: Scratch::default(),
            ranges: Vec::with_capacity(p.law.rays),
            disks: vec![],
        })
    }

    pub fn radius(&self) -> f64 {
        self.radius
    }

    pub fn diffeo(&self) -> &Diffeo {
        &self.diffeo
    }

    /// Whether the controlled disk's centre may stand at `x` (as the controller sees the world).
    pub fn is_free(&self, x: Point) -> bool {
        self.diffeo.is_free(x)
    }

    /// The free point nearest to `x` within `reach`, searched on rings of 1 cm in 32 directions
    /// (`x` itself if free).
    pub fn nearest_free(&self, x: Point, reach: f64) -> Option<Point> {
        if self.is_free(x) {
            return Some(x);
        }
        let rings = (reach / 0.01).ceil() as usize;
        for k in 1..=rings {
            let d = 0.01 * k as f64;
            for j in 0..32 {
                let a = j as f64 * std::f64::consts::TAU / 32.0;
                let q = [x[0] + d * a.cos(), x[1] + d * a.sin()];
                if self.is_free(q) {
                    return Some(q);
                }
            }
        }
        None
    }

    /// Model-space range readings at the model point `xh`, with the sensed unknown obstacles
    /// `(centre, radius)` in the world, grown by the controlled radius.
    fn readings(&mut self, xh: Point, unknown: &[(Point, f64)]) {
        self.disks.clear();
        self.disks.extend_from_slice(&self.diffeo.model().disks);
        for (c, r) in unknown {
            self.disks.push((self.diffeo.map(*c), r + self.radius));
        }
        law::model_ranges(
            xh,
            &self.diffeo.model().boundary,
            &self.disks,
            &self.params,
            &mut self.ranges,
        );
    }

    /// Unicycle inputs `(v, w)` for a robot at `x` with heading `psi`, toward `target`
    /// (unsaturated: the gait layer bounds them).
    pub fn unicycle(
        &mut self,
        x: Point,
        psi: f64,
        target: Point,
        unknown: &[(Point, f64)],
    ) -> (f64, f64) {
        let (xh, j) = self.diffeo.map_jacobian(x);
        let e = [psi.cos(), psi.sin()];
        let je = mat(&j, e);
        let n2 = je[0] * je[0] + je[1] * je[1];
        let det = j.determinant();
        if !(n2 > 1e-18 && det > 1e-12) {
            return (0.0, 0.0);
        }
        let psih = je[1].atan2(je[0]);
        let gh = self.diffeo.map(target);
        self.readings(xh, unknown);
        let (vh, wh) =
            law::unicycle_command(xh, psih, gh, &self.ranges, &self.params, &mut self.scratch);
        let v = vh / n2.sqrt();
        // ∂ξ/∂x · e by a central difference of the closed-form Jacobian.
        let xi = |p: Point| {
            let (_, jj) = self.diffeo.map_jacobian(p);
            let v = mat(&jj, e);
            v[1].atan2(v[0])
        };
        let d = FD_STEP;
        let ahead = xi([x[0] + d * e[0], x[1] + d * e[1]]);
        let behind = xi([x[0] - d * e[0], x[1] - d * e[1]]);
        let dxi = normalize_angle(ahead - behind) / (2.0 * d);
        let w = (wh - v * dxi) / (det / n2);
        (v, w)
    }

    /// World velocity for a fully actuated point at `c`, toward `target`.
    pub fn holonomic(&mut self, c: Point, target: Point, unknown: &[(Point, f64)]) -> Point {
        let (ch, j) = self.diffeo.map_jacobian(c);
        let Some(inv) = j.try_inverse() else {
            return [0.0, 0.0];
        };
        if j.determinant() <= 1e-12 {
            return [0.0, 0.0];
        }
        let gh = self.diffeo.map(target);
        self.readings(ch, unknown);
        let u = law::holonomic_command(ch, gh, &self.ranges, &self.params, &mut self.scratch);
        mat(&inv, u)
    }
}

/// Unicycle inputs that move a point rigid with the robot, at `offset` in the robot frame
/// (`offset[0] > 0`: ahead), with world velocity `u`: the point moves as
/// `(v - w l) e + w d e⊥` for `offset = (d, l)`.
pub fn point_inputs(psi: f64, offset: Point, u: Point) -> (f64, f64) {
    let (d, l) = (offset[0], offset[1]);
    let e = [psi.cos(), psi.sin()];
    let ep = [-psi.sin(), psi.cos()];
    let along = u[0] * e[0] + u[1] * e[1];
    let across = u[0] * ep[0] + u[1] * ep[1];
    if d.abs() < 1e-6 {
        return (along, 0.0);
    }
    let w = across / d;
    (along + w * l, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 10 x 8 world: boxes, an L-shaped obstacle and a wall from the boundary.
    fn test_world() -> (Polygon, Vec<Polygon>) {
        let ground =
            Polygon::new(vec![[0.0, 0.0], [10.0, 0.0], [10.0, 8.0], [0.0, 8.0]]).expect("ground");
        let boxed = |x: f64, y: f64, w: f64, h: f64| {
            Polygon::new(vec![[x, y], [x + w, y], [x + w, y + h], [x, y + h]]).expect("box")
        };
        let l = Polygon::new(vec![
            [6.0, 1.5],
            [8.0, 1.5],
            [8.0, 2.1],
            [6.6, 2.1],
            [6.6, 4.0],
            [6.0, 4.0],
        ])
        .expect("L");
        (
            ground,
            vec![
                boxed(2.0, 2.0, 0.8, 0.8),
                boxed(3.5, 5.0, 1.2, 0.6),
                boxed(8.5, 5.5, 0.5, 0.5),
                l,
                boxed(0.0, 6.4, 2.5, 0.3), // from the west boundary
            ],
        )
    }

    fn clearance(obstacles: &[Polygon], ground: &Polygon, p: Point, r: f64) -> f64 {
        let mut c = -ground.signed_distance(p) - r;
        for o in obstacles {
            c = c.min(o.signed_distance(p) - r);
        }
        c
    }

    #[test]
    fn closed_loop_robot_converges_without_collision_from_random_starts() {
        use rand::{RngExt, SeedableRng};
        let (ground, obstacles) = test_world();
        let r = 0.3;
        let free = c3c_geometry::Freespace::compute(&ground, r, &obstacles);
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(7);
        let draw = |rng: &mut rand::rngs::ChaCha8Rng| loop {
            let p = [10.0 * rng.random::<f64>(), 8.0 * rng.random::<f64>()];
            // Clear of everything by 0.1 m: goals right on an obstacle are the final approach's.
            if clearance(&obstacles, &ground, p, r) > 0.1 {
                break p;
            }
        };
        let (mut runs, mut arrived) = (0, 0);
        let mut worst = f64::INFINITY;
        while runs < 40 {
            let (start, goal) = (draw(&mut rng), draw(&mut rng));
            if !free.same_component(start, goal, 1e-9) {
                continue;
            }
            runs += 1;
            let mut ctl =
                Controller::new(&ground, &obstacles, r, start, &ReactiveParams::default())
                    .expect("controller");
            let (mut x, mut psi) = (start, std::f64::consts::TAU * rng.random::<f64>());
            let dt = 0.01;
            for _ in 0..8000 {
                if ((x[0] - goal[0]).powi(2) + (x[1] - goal[1]).powi(2)).sqrt() < 0.1 {
                    arrived += 1;
                    break;
                }
                let (v, w) = ctl.unicycle(x, psi, goal, &[]);
                let s = 1.0f64
                    .min(0.5 / v.abs().max(1e-12))
                    .min(1.5 / w.abs().max(1e-12));
                let (v, w) = (v * s, w * s);
                x = [x[0] + v * dt * psi.cos(), x[1] + v * dt * psi.sin()];
                psi += w * dt;
                let c = clearance(&obstacles, &ground, x, r);
                worst = worst.min(c);
                assert!(
                    c > -1e-9,
                    "from {start:?} to {goal:?}: the robot entered an obstacle at {x:?} ({c})"
                );
            }
        }
        assert_eq!(
            arrived, runs,
            "{arrived} of {runs} runs arrived (worst clearance {worst})"
        );
    }

    #[test]
    fn closed_loop_pair_converges_around_unknown_obstacles() {
        let (ground, obstacles) = test_world();
        let r = 0.45; // a robot-object pair's disk
                      // The unknown cylinder stands on the straight way, clear of the familiar obstacles'
                      // collars (the standing assumption: there h is the identity).
        let start = [4.3, 0.6]; // off the axis: the law converges from almost every start
        let goal = [4.4, 3.8];
        let unknown = [([4.4, 2.2], 0.15)];
        let mut ctl = Controller::new(&ground, &obstacles, r, start, &ReactiveParams::default())
            .expect("controller");
        let mut c = start;
        let dt = 0.01;
        let mut arrived = false;
        for _ in 0..20000 {
            if ((c[0] - goal[0]).powi(2) + (c[1] - goal[1]).powi(2)).sqrt() < 0.1 {
                arrived = true;
                break;
            }
            let u = ctl.holonomic(c, goal, &unknown);
            let n = (u[0] * u[0] + u[1] * u[1]).sqrt();
            let s = 1.0f64.min(0.25 / n.max(1e-12));
            c = [c[0] + s * u[0] * dt, c[1] + s * u[1] * dt];
            assert!(
                clearance(&obstacles, &ground, c, r) > -1e-9,
                "entered an obstacle at {c:?}"
            );
            for (uc, ur) in &unknown {
                let d = ((c[0] - uc[0]).powi(2) + (c[1] - uc[1]).powi(2)).sqrt();
                assert!(
                    d > ur + r - 1e-9,
                    "entered an unknown obstacle at {c:?} by {}",
                    ur + r - d
                );
            }
        }
        assert!(arrived, "the pair stopped at {c:?}");
    }

    #[test]
    fn point_inputs_reproduce_the_velocity() {
        let psi: f64 = 0.7;
        let offset = [0.8, 0.2];
        let u = [0.3, -0.1];
        let (v, w) = point_inputs(psi, offset, u);
        let e = [psi.cos(), psi.sin()];
        let ep = [-psi.sin(), psi.cos()];
        let (d, l) = (offset[0], offset[1]);
        let got = [
            (v - w * l) * e[0] + w * d * ep[0],
            (v - w * l) * e[1] + w * d * ep[1],
        ];
        assert!((got[0] - u[0]).abs() < 1e-12 && (got[1] - u[1]).abs() < 1e-12);
    }

    // Closed loops in the world of the blocked hallway (they moved here from the diffeomorphism
    // tests).

    use crate::diffeo::tests::{l_shape, rect, u_shape, world};
    use crate::diffeo::{edge_planes, plan_tree};
    use c3c_geometry::decompose::{convex_pieces, is_reflex, purge_pieces, GOOD_PURGE};
    use c3c_geometry::predicates::signed_area;
    use c3c_geometry::simplify::wall_side;
    use c3c_geometry::vector::bounding_box as bbox;
    use c3c_geometry::Vec2;

    /// The world of `c3c run domains/minitaur.c3 problems/unknown-environment.c3 --unknown
    /// problems/unknown/hallway-blocked.json` after the replan: the walls and the crate of the
    /// problem and the given cylinders `(x, y, r)` as 16-gons of radius `r + 0.05` (the map's
    /// growth of sensed obstacles), on the 15 m ground.
    fn hallway_world(cylinders: &[(f64, f64, f64)]) -> (Polygon, Vec<Polygon>) {
        let ground = Polygon::new(world(15.0)).unwrap();
        let mut obstacles: Vec<Polygon> = [
            rect(11.9, 1.0, 12.1, 12.0), // hall-west
            rect(6.9, 11.9, 11.9, 12.1), // room-south
            rect(6.9, 12.1, 7.1, 13.0),  // room-west-a
            rect(6.9, 14.2, 7.1, 15.0),  // room-west-b
        ]
        .into_iter()
        .map(|r| Polygon::new(r).unwrap())
        .collect();
        #[allow(clippy::approx_constant)] // the problem's 1.5708
        let crate_pose = c3c_geometry::Pose::new(6.35, 13.6, 1.5708);
        obstacles.push(Polygon::rectangle(1.5, 0.5).transformed(&crate_pose));
        for &(x, y, r) in cylinders {
            obstacles.push(Polygon::circumscribing_disk([x, y], r + 0.05, 16));
        }
        (ground, obstacles)
    }

    /// The cylinders of `problems/unknown/hallway-blocked.json`.
    const HALLWAY_BLOCKED: [(f64, f64, f64); 5] = [
        (12.463336, 5.211238, 0.164548),
        (13.385362, 5.187844, 0.28485),
        (14.176654, 5.202654, 0.128771),
        (14.642416, 5.254127, 0.200721),
        (12.954868, 10.256524, 0.202688),
    ];

    /// The four the executive sensed, where its sensor put them (the static bodies `sensed-1`
    /// to `sensed-4` of `plans[1].problem` in the run's trace).
    const HALLWAY_SENSED: [(f64, f64, f64); 4] = [
        (13.387862921369992, 5.208499099752176, 0.28485),
        (14.169607169569872, 5.2200198571503424, 0.128771),
        (12.477903548324084, 5.220156535920576, 0.164548),
        (14.665108965868502, 5.2555440967318585, 0.200721),
    ];

    /// The pre-contact pose of the replanned walk to the crate.
    const CRATE_APPROACH: Point = [5.44, 13.51];

    fn hallway_controller(cylinders: &[(f64, f64, f64)], start: Point) -> Controller {
        let (ground, obstacles) = hallway_world(cylinders);
        Controller::new(&ground, &obstacles, 0.3, start, &ReactiveParams::default()).unwrap()
    }

    struct Drive {
        arrived: bool,
        steps: usize,
        /// Steps where the safety filter held the robot back.
        stops: usize,
        /// Steps that ended in an obstacle.
        entered: usize,
        end: Point,
    }

    /// The executive's closed loop for a Walk: start and goal moved to where the controller
    /// can work (as `reactive_drive` does), `Controller::unicycle`, the safety filter (the step
    /// the command asks for, clamped to 0.5 m/s, must be free, else `v = 0`), the gait layer
    /// (`v >= 0`, `|v| <= 0.5`, `|w| <= 1.5` by common scaling) and the exact unicycle step,
    /// `dt = 0.01`, until within 0.1 m of the goal.
    fn drive(ctl: &mut Controller, start: Point, psi: f64, goal: Point, max_steps: usize) -> Drive {
        let start = ctl.nearest_free(start, 0.2).expect("a free start");
        let goal = ctl.nearest_free(goal, 0.3).expect("a free goal");
        let (mut x, mut psi) = (start, psi);
        let dt = 0.01;
        let (mut stops, mut entered) = (0, 0);
        for step in 0..max_steps {
            if x.dist(goal) < 0.1 {
                return Drive {
                    arrived: true,
                    steps: step,
                    stops,
                    entered,
                    end: x,
                };
            }
            let (mut v, mut w) = ctl.unicycle(x, psi, goal, &[]);
            let vs = v.clamp(-0.5, 0.5);
            if !ctl.is_free([x[0] + vs * dt * psi.cos(), x[1] + vs * dt * psi.sin()]) {
                stops += 1;
                v = 0.0;
                if w.abs() < 1e-9 {
                    w = 0.5;
                }
            }
            let v = if v.is_finite() { v.max(0.0) } else { 0.0 };
            let w = if w.is_finite() { w } else { 0.0 };
            let s = [(v, 0.5), (w.abs(), 1.5)]
                .iter()
                .filter(|(a, m)| a > m)
                .map(|(a, m)| m / a)
                .fold(1.0, f64::min);
            let (v, w) = (v * s, w * s);
            if w.abs() > 1e-9 {
                x = [
                    x[0] + v / w * ((psi + w * dt).sin() - psi.sin()),
                    x[1] - v / w * ((psi + w * dt).cos() - psi.cos()),
                ];
            } else {
                x = [x[0] + v * dt * psi.cos(), x[1] + v * dt * psi.sin()];
            }
            psi += w * dt;
            if !ctl.is_free(x) {
                entered += 1;
            }
        }
        Drive {
            arrived: false,
            steps: max_steps,
            stops,
            entered,
            end: x,
        }
    }

    /// The stall of the replanned walk to the crate (robot against `hall-west` at about
    /// (12.40, 4.68), over 100,000 safety stops): the merged obstacle (everything beyond the
    /// blocked hallway, with the 11 m wall as an arm) was cut by Hertel-Mehlhorn into slivers
    /// fanning out of two vertices, so pieces were purged across long diagonal edges with
    /// angles near π at their ends (173° at (12.4, 4.71), the arm's top corner). There the
    /// collar left a free wedge about 1e-3 m wide, the switch was numerically a step, and free
    /// points next to the obstacle were mapped deep into the model freespace: the law drove
    /// into the wall. Now: around the bottom end of the wall and up to the crate.
    #[test]
    fn hallway_blocked_walk_reaches_the_crate() {
        let runs = [
            (&HALLWAY_BLOCKED[..], [12.5, 4.5], std::f64::consts::PI),
            // from where the replanned walk started, with the sensed cylinders
            (
                &HALLWAY_SENSED[..],
                [13.50064707900223, 2.2999989254661113],
                1.565317835975801,
            ),
        ];
        for (cylinders, start, psi) in runs {
            let mut ctl = hallway_controller(cylinders, start);
            let r = drive(&mut ctl, start, psi, CRATE_APPROACH, 15000);
            assert!(
                r.arrived && r.entered == 0,
                "from {start:?}: arrived {} after {} steps ({} safety stops, {} in obstacles), \
                 at {:?}",
                r.arrived,
                r.steps,
                r.stops,
                r.entered,
                r.end
            );
        }
    }

    /// The walk into the room after the crate is pushed out of the doorway (blocked hallway,
    /// `c3c run ... --unknown problems/unknown/hallway-blocked.json`): hall-west, room-south
    /// and room-west-a form one Γ-shaped obstacle 11 m by 5 m away from the support's sides,
    /// purged into a small disk, and with the full workspace the robot stalls against
    /// room-west-a (issue 9 item 4). The box around start and target cuts the Γ: its arms are
    /// merged into the box's sides, and the walk through the doorway reaches the target.
    #[test]
    fn a_drive_takes_the_better_conditioned_workspace() {
        let (ground, mut obstacles) = hallway_world(&HALLWAY_SENSED);
        // The crate where the replanned push left it, south-west of the doorway.
        obstacles[4] =
            Polygon::rectangle(1.5, 0.5).transformed(&c3c_geometry::Pose::new(6.78, 10.37, 0.339));
        let spec = FreespaceSpec::contract(0.3);
        let free = Freespace::with_spec(&spec, &ground, &obstacles);
        let (start, goal) = ([6.59, 12.41], [14.04, 13.61]);
        let i = free.component_of(start, 1e-6).expect("the start is free");
        let p = ReactiveParams::default();
        let comp = &free.components()[i];
        let (mut chosen, margin) =
            Controller::from_component_toward(&ground, comp, &spec, start, goal, &p).unwrap();
        let mut full = Controller::from_component(&ground, comp, &spec, start, &p).unwrap();
        let a = drive(&mut chosen, start, 1.57, goal, 12000);
        let b = drive(&mut full, start, 1.57, goal, 12000);
        assert!(margin.is_some(), "the full workspace was kept");
        assert!(
            a.arrived && a.entered == 0,
            "chosen workspace: arrived {} after {} steps ({} safety stops) at {:?}",
            a.arrived,
            a.steps,
            a.stops,
            a.end
        );
        // The full workspace's drive stalls where it starts (the reason for the choice).
        assert!(!b.arrived && b.end.dist(start) < 0.1, "full: {:?}", b.end);
    }

    /// The merged obstacle of the blocked hallway: every purge is well conditioned with the cut
    /// decomposition, and was not with Hertel-Mehlhorn (the cause of the stall above).
    ///
    /// Fails since the controller is built from the certified component (5 mm margin, arcs of
    /// π/16) instead of its own freespace (2 cm, π/6): free points 0.3 mm off the wall map about
    /// 3 m into the model freespace. Making the map well conditioned there is issue 9 item 4
    /// (docs/reactive.md, "Known limitations").
    #[test]
    #[ignore = "open: issue 9 item 4, the map is badly conditioned next to the hall-west wall"]
    fn hallway_obstacle_purges_are_well_conditioned() {
        let ctl = hallway_controller(&HALLWAY_BLOCKED, [12.5, 4.5]);
        let d = ctl.diffeo();
        let w = &d.model().boundary;
        let wplanes = edge_planes(w, 0.0);
        let (lo, hi) = bbox(w);
        let scale = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let tol_wall = 1e-7 * scale;
        let big = d
            .obstacles()
            .iter()
            .max_by(|a, b| signed_area(a).total_cmp(&signed_area(b)))
            .unwrap();
        let touches = (0..big.len())
            .any(|i| wall_side(big[i], big[(i + 1) % big.len()], &wplanes, tol_wall).is_some());
        assert!(touches && big.len() > 20, "{}", big.len());
        let cut = purge_pieces(big, &wplanes, tol_wall).expect("cut");
        let (q_cut, tree) = plan_tree(cut, true, &wplanes, tol_wall, scale).expect("tree");
        assert!(q_cut >= GOOD_PURGE, "{q_cut}");
        assert!(tree.piece_count() <= 10, "{}", tree.piece_count());
        let poly = Polygon::new(big.clone()).unwrap();
        let (q_hm, _) = plan_tree(convex_pieces(&poly), true, &wplanes, tol_wall, scale)
            .expect("Hertel-Mehlhorn tree");
        assert!(q_hm < 0.2, "{q_hm}");
        // Free points 3e-4 m off the wall where the robot stalled map near the model boundary,
        // as the wall itself does (with Hertel-Mehlhorn they stayed where they were, 2.26 m
        // from it: the map was numerically discontinuous there).
        let wp = Polygon { points: w.clone() };
        let mut far = vec![];
        for y in [4.3, 4.4, 4.5, 4.6, 4.65] {
            let (mut inside, mut free) = (12.3, 12.5);
            for _ in 0..60 {
                let m = 0.5 * (inside + free);
                if d.is_free([m, y]) {
                    free = m;
                } else {
                    inside = m;
                }
            }
            let x = [inside + 3e-4, y];
            let h = d.map(x);
            if -wp.signed_distance(h) >= 0.3 {
                far.push((x, h));
            }
        }
        assert!(far.is_empty(), "{far:?}");
    }

    /// Cut pieces are convex, tile the obstacle and share whole edges along a tree.
    #[test]
    fn cut_pieces_tile_obstacles_along_a_tree() {
        let w = world(15.0);
        let wplanes = edge_planes(&w, 0.0);
        let comb = vec![
            [2.0, 2.0],
            [8.0, 2.0],
            [8.0, 5.0],
            [7.0, 5.0],
            [7.0, 3.0],
            [6.0, 3.0],
            [6.0, 6.0],
            [5.0, 6.0],
            [5.0, 3.0],
            [4.0, 3.0],
            [4.0, 5.0],
            [3.0, 5.0],
            [3.0, 3.0],
            [2.0, 3.0],
        ];
        let hallway = hallway_controller(&HALLWAY_BLOCKED, [12.5, 4.5])
            .diffeo()
            .obstacles()
            .to_vec();
        let mut rings = vec![l_shape(), u_shape(), comb];
        rings.extend(hallway);
        for ring in rings {
            let poly = Polygon::new(ring.clone()).unwrap();
            let pieces = purge_pieces(&poly.points, &wplanes, 1.5e-6).expect("pieces");
            let area: f64 = pieces.iter().map(|p| signed_area(p)).sum();
            assert!((area - poly.area()).abs() < 1e-9 * poly.area().max(1.0));
            let mut shared = 0;
            for (i, p) in pieces.iter().enumerate() {
                let k = p.len();
                assert!((0..k).all(|j| !is_reflex(p[(j + k - 1) % k], p[j], p[(j + 1) % k])));
                for q in &pieces[i + 1..] {
                    for a in 0..k {
                        let (u, v) = (p[a], p[(a + 1) % k]);
                        shared += (0..q.len())
                            .filter(|&b| u == q[(b + 1) % q.len()] && v == q[b])
                            .count();
                    }
                }
            }
            assert_eq!(shared + 1, pieces.len(), "{ring:?}");
        }
        // the L: one cut from its reflex vertex, both pieces 1 m wide
        let pieces = purge_pieces(&l_shape(), &wplanes, 1.5e-6).unwrap();
        assert_eq!(pieces.len(), 2);
        assert!(pieces
            .iter()
            .all(|p| (signed_area(p) - 3.0).abs() < 1e-9 || (signed_area(p) - 4.0).abs() < 1e-9));
    }

    /// Toy, `--unknown-random 3 --seed 7`, right after the `dismount` by the goal platform: the
    /// robot 1 cm from the cart, in the pocket the cart (touching the south side of the
    /// workspace), the goal platform (touching its east side) and the two sides close. The
    /// pocket's edges along the sides, clipped to the workspace, were snapped some 6e-9 m inside
    /// it, and `workspace − pocket` was a ring around the pocket: "an obstacle covers the whole
    /// workspace".
    #[test]
    fn controller_builds_in_the_pocket_after_a_dismount() {
        let ground =
            Polygon::new(vec![[0.0, 0.0], [10.0, 0.0], [10.0, 6.0], [0.0, 6.0]]).expect("ground");
        let obstacles: Vec<Polygon> = [
            vec![[3.75, 3.2], [5.25, 3.2], [5.25, 4.4], [3.75, 4.4]],
            vec![[7.5, 2.0], [9.5, 2.0], [9.5, 4.0], [7.5, 4.0]],
            // the cart where the push left it
            vec![
                [7.150643292577192, 1.9512015909033205],
                [5.996176650012727, 1.6237771397608778],
                [6.3236011011551705, 0.46931049719641194],
                [7.4780677437196355, 0.7967349483388546],
            ],
        ]
        .into_iter()
        .map(|p| Polygon::new(p).expect("obstacle"))
        .collect();
        let r = 0.25;
        let start = [7.868505705023583, 1.4724706696990864];
        let goal = [7.869081979, 1.560976015]; // the release step's robot pose
        let mut ctl = Controller::new(&ground, &obstacles, r, start, &ReactiveParams::default())
            .unwrap_or_else(|e| panic!("no controller in the pocket: {e}"));
        assert!(ctl.is_free(start) && ctl.is_free(goal));
        // The pocket only: the rest of the ground is beyond the cart.
        assert!(!ctl.is_free([5.0, 1.0]) && !ctl.is_free([2.0, 3.0]));
        assert!(ctl.is_free([9.0, 1.0]));
        // The closed loop reaches the release pose without touching the cart or the platform.
        let (mut x, mut psi) = (start, -2.865);
        let dt = 0.01;
        let mut arrived = false;
        for _ in 0..4000 {
            if ((x[0] - goal[0]).powi(2) + (x[1] - goal[1]).powi(2)).sqrt() < 0.02 {
                arrived = true;
                break;
            }
            let (v, w) = ctl.unicycle(x, psi, goal, &[]);
            let s = 1.0f64
                .min(0.5 / v.abs().max(1e-12))
                .min(1.5 / w.abs().max(1e-12));
            x = [x[0] + v * s * dt * psi.cos(), x[1] + v * s * dt * psi.sin()];
            psi += w * s * dt;
            let c = clearance(&obstacles, &ground, x, r);
            assert!(c > -1e-9, "the robot entered an obstacle at {x:?} ({c})");
        }
        assert!(arrived, "the robot stopped at {x:?}, not at {goal:?}");
    }
}

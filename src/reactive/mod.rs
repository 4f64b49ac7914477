//! The reactive layer: a vector-field controller whose guarantees are the global contracts.
//!
//! * [`diffeo`]: the diffeomorphism `h` from the freespace of a support (familiar obstacles
//!   grown by the controlled disk's radius) onto a convex model world of disks.
//! * [`law`]: the sensor-based law of Arslan & Koditschek in the model world.
//! * [`Controller`] (here): one control step. The robot's position is mapped to the model world,
//!   the law computes virtual inputs toward the mapped target from model-space range readings
//!   (ray casts against the model disks and the sensed unknown obstacles), and the inputs are
//!   pulled back to the robot through `Dh`.
//!
//! Pull-back for the unicycle (Vasilopoulos & Koditschek 2018, eqs. 24-25): with `e` the
//! heading, the model heading is `ξ = ∠(Dh e)`, so `v̂ = |Dh e| v` and
//! `ŵ = v ∂ξ/∂x·e + (det Dh / |Dh e|²) w`. `Dh` is closed form (see [`diffeo`]); the directional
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

pub mod diffeo;
pub mod law;

use crate::geometry::clip::shrink_convex;
use crate::geometry::hull::convex_hull;
use crate::geometry::{normalize_angle, Freespace, FreespaceSpec, Point, Polygon};
use diffeo::{Diffeo, DiffeoParams};
use law::{LawParams, Scratch};
use nalgebra::{Matrix2, Vector2};

/// How far from its freespace component the controlled point may start, in metres.
pub const START_REACH: f64 = 0.3;

/// Step of the central difference of `Dh` along the heading, in metres.
pub const FD_STEP: f64 = 1e-5;

#[derive(Clone, Debug)]
pub struct ReactiveParams {
    /// The certified freespace component is eroded by this much before the diffeomorphism is
    /// built on it, in metres.
    pub clearance: f64,
    pub diffeo: DiffeoParams,
    pub law: LawParams,
}

impl Default for ReactiveParams {
    fn default() -> Self {
        ReactiveParams {
            // 2 cm to spare: the discretised loop and the safety filter then never graze.
            clearance: 0.02,
            diffeo: DiffeoParams::default(),
            law: LawParams::default(),
        }
    }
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
    /// footprints), for the freespace component that contains `start` (or the nearest one
    /// within 0.3 m). The freespace is the contracts' own ([`FreespaceSpec::contract`]), so the
    /// controller drives in the component the `motion` and `carry` contracts certified; see
    /// [`Controller::from_component`].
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
        let component = free
            .component_of(start, START_REACH)
            .and_then(|i| free.components().get(i))
            .ok_or_else(|| "the start is in no freespace component".to_string())?;
        Controller::from_component(support, component, &spec, start, p)
    }

    /// The controller for one certified freespace `component` of `spec` on `support`. The
    /// workspace is the support's convex hull shrunk by the spec's radius and margin (it
    /// contains the component); the component is eroded by [`ReactiveParams::clearance`] (the
    /// part nearest `start`, within 0.3 m, is kept), and the diffeomorphism is built for it
    /// alone: its holes, and what separates it from the rest of the workspace (merged into the
    /// boundary), are its obstacles.
    pub fn from_component(
        support: &Polygon,
        component: &geo::Polygon<f64>,
        spec: &FreespaceSpec,
        start: Point,
        p: &ReactiveParams,
    ) -> Result<Controller, String> {
        use geo::{BooleanOps, Buffer, Distance, Euclidean};
        let radius = spec.radius;
        if !(radius.is_finite() && radius > 0.0) {
            return Err(format!(
                "the controlled radius must be positive, not {radius}"
            ));
        }
        let hull = convex_hull(&support.points);
        let workspace = shrink_convex(&hull, radius + spec.margin.max(0.0));
        if workspace.len() < 3 {
            return Err("the support is too small for the robot".into());
        }
        let w = Polygon::new(workspace.clone())
            .map_err(|e| format!("the workspace is degenerate: {e:?}"))?
            .to_geo();
        let clearance = p.clearance.max(0.0);
        let eroded = if clearance > 0.0 {
            component.buffer(-clearance)
        } else {
            geo::MultiPolygon(vec![component.clone()])
        };
        // Clipped to the workspace: the component lies in it up to the boolean operations'
        // snapping.
        let eroded = w.intersection(&eroded);
        let at = geo::Point::new(start[0], start[1]);
        let component = eroded
            .0
            .iter()
            .map(|c| (c, Euclidean.distance(c, &at)))
            .filter(|(_, d)| *d <= START_REACH)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(c, _)| c)
            .ok_or_else(|| "the start is in no freespace component".to_string())?;
        let mut parts: Vec<Vec<Point>> = component
            .interiors()
            .iter()
            .filter_map(ring_polygon)
            .map(|p| p.points)
            .collect();
        let outside = w.difference(&geo::Polygon::new(component.exterior().clone(), vec![]));
        for piece in outside.0 {
            if let Some(pp) = ring_polygon(piece.exterior()) {
                parts.push(pp.points);
            }
        }
        let diffeo = Diffeo::new(&workspace, &parts, &p.diffeo).map_err(|e| e.to_string())?;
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
        let free = crate::geometry::Freespace::compute(&ground, r, &obstacles);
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
}

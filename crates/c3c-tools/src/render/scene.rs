//! The scene: the drawing's layers, bottom to top (surfaces, contracts' view, regions, bodies,
//! the plan, the run overlay, the robot, labels).

use super::*;
use c3c_geometry::hull::convex_hull;
use c3c_geometry::Vec2;
use c3c_task::provider::Monitor;

/// Label sizes, page pixels.
pub(super) const LABEL_SIZE: f64 = 12.0;
pub(super) const LEGEND_SIZE: f64 = 12.0;
pub(super) const LEGEND_W: f64 = 290.0;
pub(super) const ROW: f64 = 21.0;

/// A disk a step's contract monitors: the configuration before the step, the support, the
/// radius, start and end, and the bodies that are not obstacles.
type MonitoredDisk<'c> = (&'c Config, usize, f64, Point, Point, &'c [usize]);

/// Everything a rendering needs, computed once.
pub(super) struct Scene<'a> {
    pub(super) inst: &'a Instance,
    pub(super) plan: Option<PlanView>,
    pub(super) mode: Mode,
    pub(super) init: Config,
    /// The configuration drawn solid: the initial one, or the plan's last with `final_state`.
    pub(super) shown: Config,
    /// The plan's last configuration, if it has steps.
    pub(super) last: Option<Config>,
    pub(super) is_final: bool,
    pub(super) view: View,
    pub(super) zmin: f64,
    pub(super) zmax: f64,
    pub(super) goal_objs: Vec<usize>,
    pub(super) providers: ContractContext<'a>,
    /// Body indices, lowest top first.
    pub(super) order: Vec<usize>,
    pub(super) overlay: Option<Overlay>,
}

/// A drawn step: where its number goes, the number and the kind.
pub(super) struct Badge {
    pub(super) at: Point,
    pub(super) number: usize,
    pub(super) kind: Kind,
}

impl<'a> Scene<'a> {
    pub(super) fn new(
        inst: &'a Instance,
        plan: Option<PlanView>,
        opts: &RenderOptions,
    ) -> Scene<'a> {
        let w = &inst.problem.world;
        let mode = opts
            .contracts
            .or(plan.as_ref().and_then(|p| p.mode))
            .unwrap_or(Mode::Global);
        let init = inst.config(&inst.init);
        let last = plan
            .as_ref()
            .and_then(|p| p.steps.last())
            .map(|s| s.after.clone());
        let is_final = opts.final_state && last.is_some();
        let shown = match (&last, is_final) {
            (Some(c), true) => c.clone(),
            _ => init.clone(),
        };
        let radius = w.robot.radius;

        // The extent of everything drawn.
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut grow = |p: Point| {
            if p[0].is_finite() && p[1].is_finite() {
                for k in 0..2 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        };
        let mut configs: Vec<&Config> = vec![&init];
        if let Some(p) = &plan {
            configs.extend(p.steps.iter().map(|s| &s.after));
        }
        for c in &configs {
            for b in 0..w.bodies.len() {
                for p in fp(inst, c, b).points {
                    grow(p);
                }
            }
            grow([c.robot.x - radius, c.robot.y - radius]);
            grow([c.robot.x + radius, c.robot.y + radius]);
        }
        for r in &w.regions {
            for p in &r.polygon.points {
                grow(*p);
            }
        }
        if let Some(o) = &opts.overlay {
            for (pts, _) in &o.pieces {
                for p in pts {
                    grow(*p);
                }
            }
            for (c, r, _) in &o.unknown {
                grow([c[0] - r, c[1] - r]);
                grow([c[0] + r, c[1] + r]);
            }
        }
        if !(lo[0].is_finite() && hi[0].is_finite() && lo[1].is_finite() && hi[1].is_finite()) {
            lo = [0.0, 0.0];
            hi = [1.0, 1.0];
        }
        let pad = 0.02 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-3);
        let (bw, bh) = (hi[0] - lo[0] + 2.0 * pad, hi[1] - lo[1] + 2.0 * pad);
        let width = if opts.width.is_finite() && opts.width >= 100.0 {
            opts.width.min(8000.0)
        } else {
            800.0
        };
        let scale = (width / bw).min(1.1 * width / bh);
        let view = View {
            scale,
            x0: lo[0] - pad,
            y1: hi[1] + pad,
            left: 20.0,
            top: 72.0,
            width: bw * scale,
            height: bh * scale,
        };
        let zmin = w.bodies.iter().map(|b| b.z).fold(f64::INFINITY, f64::min);
        let zmax = w
            .bodies
            .iter()
            .map(|b| b.z)
            .fold(f64::NEG_INFINITY, f64::max);
        let mut order: Vec<usize> = (0..w.bodies.len()).collect();
        order.sort_by(|a, b| w.bodies[*a].z.total_cmp(&w.bodies[*b].z));
        Scene {
            inst,
            plan,
            mode,
            init,
            shown,
            last,
            is_final,
            view,
            zmin,
            zmax,
            goal_objs: goal_objects(inst),
            providers: ContractContext::new(w, Mode::Global),
            order,
            overlay: opts.overlay.clone(),
        }
    }

    pub(super) fn world(&self) -> &'a c3c_model::world::World {
        &self.inst.problem.world
    }
    pub(super) fn u(&self, px: f64) -> f64 {
        self.view.u(px)
    }
    pub(super) fn steps(&self) -> &[Step] {
        self.plan
            .as_ref()
            .map(|p| p.steps.as_slice())
            .unwrap_or(&[])
    }
    pub(super) fn z_color(&self, z: f64) -> String {
        height_color(z, self.zmin, self.zmax)
    }
    pub(super) fn goal_body(&self, b: usize) -> bool {
        self.goal_objs.contains(&self.world().object_of_body(b))
    }
    pub(super) fn goal_region(&self, r: usize) -> bool {
        self.goal_objs
            .contains(&(1 + self.world().bodies.len() + r))
    }

    pub(super) fn defs(&self) -> Definitions {
        Definitions::new()
            .add(arrow_marker("arrow-move", C_MOVE))
            .add(arrow_marker("arrow-push", C_PUSH))
            .add(arrow_marker("arrow-jump", C_JUMP))
            .add(arrow_marker("arrow-hand", C_HAND))
            .add(arrow_marker("arrow-other", C_OTHER))
            .add(
                Pattern::new()
                    .set("id", "hatch")
                    .set("patternUnits", "userSpaceOnUse")
                    .set("width", n(self.u(7.0)))
                    .set("height", n(self.u(7.0)))
                    .set("patternTransform", "rotate(45)")
                    .add(
                        Rectangle::new()
                            .set("x", 0)
                            .set("y", 0)
                            .set("width", n(self.u(2.2)))
                            .set("height", n(self.u(7.0)))
                            .set("fill", MOVABLE)
                            .set("fill-opacity", 0.28),
                    ),
            )
    }

    pub(super) fn surfaces(&self, g: &mut Group) {
        let w = self.world();
        for &b in self
            .order
            .iter()
            .filter(|b| w.bodies[**b].role == Role::Surface)
        {
            g.append(
                path(poly_path(&fp(self.inst, &self.shown, b).points))
                    .set("class", "surface")
                    .set("fill", self.z_color(w.bodies[b].z))
                    .set("stroke", INK)
                    .set("stroke-width", n(self.u(1.5))),
            );
        }
    }

    /// The contracts' view, drawn from the execution monitors of the plan's steps
    /// (`c3c_task::monitors::step_monitors`): for each `Monitor::Disk`, global mode draws the
    /// freespace component of its support (for its radius, its `except` bodies not obstacles,
    /// in the configuration before the step) that contains `from`; local mode the swept
    /// capsule from `from` to `to`, marked when it is not clear. Without a plan (or monitors),
    /// global mode draws the components of the robot's support. Returns a note for the legend.
    pub(super) fn contracts_view(&self, g: &mut Group) -> String {
        let w = self.world();
        let disks: Vec<MonitoredDisk> = self
            .steps()
            .iter()
            .flat_map(|s| {
                s.monitors.iter().map(move |m| match m {
                    Monitor::Disk {
                        support,
                        radius,
                        from,
                        to,
                        except,
                    } => (&s.before, *support, *radius, *from, *to, except.as_slice()),
                })
            })
            .collect();
        if self.mode == Mode::Global {
            let mut fg = Group::new().set("class", "freespace");
            let mut drawn: Vec<String> = vec![];
            let mut draw = |fg: &mut Group, c: &geo::Polygon<f64>, own: bool| {
                let mut d = String::new();
                let ext: Vec<Point> = c.exterior().coords().map(|p| [p.x, p.y]).collect();
                ring_path(&ext, &mut d);
                for hole in c.interiors() {
                    let h: Vec<Point> = hole.coords().map(|p| [p.x, p.y]).collect();
                    ring_path(&h, &mut d);
                }
                let d = d.trim_end().to_string();
                if drawn.contains(&d) {
                    return;
                }
                drawn.push(d.clone());
                let color = if own { FREE } else { FREE_OTHER };
                fg.append(
                    path(d)
                        .set("fill", color)
                        .set("fill-opacity", if own { 0.14 } else { 0.07 })
                        .set("fill-rule", "evenodd")
                        .set("stroke", color)
                        .set("stroke-opacity", 0.65)
                        .set("stroke-width", n(self.u(1.0)))
                        .set("stroke-dasharray", dashed(4.0, 3.0, &self.view)),
                );
            };
            let tol = c3c_providers::contracts::COMPONENT_TOL;
            if disks.is_empty() {
                let support = self.shown.robot_on;
                let free = self
                    .providers
                    .freespace(&self.shown, support, w.robot.radius, &[]);
                let comps = free.components();
                let mine = free.component_of(self.shown.robot.xy(), tol);
                for (k, c) in comps.iter().enumerate() {
                    draw(&mut fg, c, Some(k) == mine);
                }
                g.append(fg);
                return format!(
                    "{} component{} on {}",
                    comps.len(),
                    if comps.len() == 1 { "" } else { "s" },
                    w.bodies[support].name
                );
            }
            let mut missing = 0;
            for (cfg, support, radius, from, _, except) in &disks {
                let free = self.providers.freespace(cfg, *support, *radius, except);
                match free.component_of(*from, tol) {
                    Some(k) => draw(&mut fg, &free.components()[k], true),
                    None => missing += 1,
                }
            }
            g.append(fg);
            let mut note = format!(
                "{} monitored component{}",
                drawn.len(),
                if drawn.len() == 1 { "" } else { "s" }
            );
            if missing > 0 {
                let _ = write!(note, ", {missing} start outside the freespace");
            }
            note
        } else {
            let mut sg = Group::new()
                .set("class", "sweeps")
                .set("stroke", FREE)
                .set("stroke-opacity", 0.16)
                .set("stroke-linecap", "round")
                .set("fill", "none");
            let (mut count, mut blocked) = (0, 0);
            for (cfg, support, radius, a, b, except) in &disks {
                if a.dist(*b) <= 1e-6 {
                    continue;
                }
                count += 1;
                let obstacles: Vec<Polygon> = (0..w.bodies.len())
                    .filter(|o| cfg.on[*o] == Some(*support) && !except.contains(o))
                    .map(|o| fp(self.inst, cfg, o))
                    .collect();
                let free = SweepWorld::new(&fp(self.inst, cfg, *support), &obstacles)
                    .capsule_free(*a, *b, *radius);
                let mut p = path(format!("M{} {} L{} {}", n(a[0]), n(a[1]), n(b[0]), n(b[1])))
                    .set("stroke-width", n(2.0 * radius));
                if !free {
                    blocked += 1;
                    p = p.set("stroke", BLOCKED).set("stroke-opacity", 0.22);
                }
                sg.append(p);
            }
            g.append(sg);
            let mut note = format!(
                "{count} straight sweep{}",
                if count == 1 { "" } else { "s" }
            );
            if blocked > 0 {
                let _ = write!(note, ", {blocked} blocked");
            }
            note
        }
    }

    pub(super) fn regions(&self, g: &mut Group) {
        for (r, reg) in self.world().regions.iter().enumerate() {
            let goal = self.goal_region(r);
            let color = if goal { GOAL } else { REGION };
            g.append(
                path(poly_path(&reg.polygon.points))
                    .set("class", "region")
                    .set("fill", color)
                    .set("fill-opacity", if goal { 0.3 } else { 0.12 })
                    .set("stroke", color)
                    .set("stroke-width", n(self.u(if goal { 2.5 } else { 1.5 })))
                    .set("stroke-dasharray", dashed(7.0, 4.0, &self.view)),
            );
        }
    }

    /// Ghosts of the bodies the plan moved: their initial poses (final state) or their final
    /// poses (otherwise).
    pub(super) fn ghosts(&self, g: &mut Group) {
        let Some(end) = &self.last else { return };
        let (ghost_of, solid) = if self.is_final {
            (&self.init, end)
        } else {
            (end, &self.init)
        };
        let w = self.world();
        for b in moved_bodies(solid, ghost_of) {
            g.append(
                path(poly_path(&fp(self.inst, ghost_of, b).points))
                    .set("class", "ghost")
                    .set("fill", self.z_color(w.bodies[b].z))
                    .set("fill-opacity", 0.4)
                    .set("stroke", MOVABLE)
                    .set("stroke-opacity", 0.65)
                    .set("stroke-width", n(self.u(1.2)))
                    .set("stroke-dasharray", dashed(4.0, 3.0, &self.view)),
            );
        }
    }

    /// The bodies that are not surfaces, lowest first; `above` is drawn right after its body.
    pub(super) fn bodies(&self, g: &mut Group, mut above: Option<(usize, Group)>) {
        let w = self.world();
        for &b in self
            .order
            .iter()
            .filter(|b| w.bodies[**b].role != Role::Surface)
        {
            let body = &w.bodies[b];
            let d = poly_path(&fp(self.inst, &self.shown, b).points);
            if self.goal_body(b) {
                g.append(
                    path(d.clone())
                        .set("fill", "none")
                        .set("stroke", GOAL)
                        .set("stroke-opacity", 0.85)
                        .set("stroke-width", n(self.u(7.0))),
                );
            }
            let movable = body.role == Role::Movable;
            g.append(
                path(d.clone())
                    .set("class", if movable { "movable" } else { "static" })
                    .set("fill", self.z_color(body.z))
                    .set("stroke", if movable { MOVABLE } else { INK })
                    .set("stroke-width", n(self.u(if movable { 2.2 } else { 1.3 }))),
            );
            if movable {
                g.append(path(d).set("fill", "url(#hatch)").set("stroke", "none"));
            }
            if above.as_ref().is_some_and(|(on, _)| *on == b) {
                if let Some((_, layer)) = above.take() {
                    g.append(layer);
                }
            }
        }
    }

    /// The route a step's robot is drawn along: the way its contract certifies
    /// (`Contract::route`: in global mode a shortest route inside the certified component, a
    /// push along its pair's route), else the straight segment.
    pub(super) fn step_route(&self, s: &Step) -> Vec<Point> {
        let (a, b) = (s.before.robot.xy(), s.after.robot.xy());
        let Some(route) = s.routes.iter().find(|r| r.robot.len() >= 2) else {
            return vec![a, b];
        };
        let mut pts: Vec<Point> = vec![];
        for p in &route.robot {
            if pts.last().is_none_or(|q: &Point| q.dist(p.xy()) > 1e-9) {
                pts.push(p.xy());
            }
        }
        if pts.len() < 2 {
            return vec![a, b];
        }
        pts
    }

    /// A push along its certified route: the band its pair's disk sweeps (`carry`), or the
    /// region the held body sweeps on each translation and the body where each run of turns
    /// ends (`carry-shape`); `None` when the step has no route.
    fn push_route(&self, s: &Step, body: usize) -> Option<Group> {
        let route = s.routes.iter().find(|r| r.robot.len() >= 2)?;
        let mut g = Group::new().set("class", "push-route");
        match route.disk {
            Some((centre, radius)) => {
                let band: Vec<Point> = route.robot.iter().map(|p| p.apply(centre)).collect();
                g.append(
                    path(polyline_path(&band))
                        .set("fill", "none")
                        .set("stroke", C_PUSH)
                        .set("stroke-opacity", 0.12)
                        .set("stroke-width", n(2.0 * radius))
                        .set("stroke-linecap", "round")
                        .set("stroke-linejoin", "round"),
                );
            }
            None => {
                let grip = s.before.robot.relative(&s.before.poses[body]);
                let shape = &self.world().bodies[body].polygon;
                let turns = |a: &Pose, b: &Pose| {
                    c3c_geometry::normalize_angle(b.theta - a.theta).abs() > 1e-9
                };
                let r = &route.robot;
                for i in 1..r.len() {
                    if !turns(&r[i - 1], &r[i]) {
                        // A translation: the region the body sweeps (the hull of its two ends).
                        let mut all = shape.transformed(&r[i - 1].compose(&grip)).points;
                        all.extend(shape.transformed(&r[i].compose(&grip)).points);
                        g.append(
                            path(poly_path(&convex_hull(&all)))
                                .set("fill", C_PUSH)
                                .set("fill-opacity", 0.08)
                                .set("stroke", "none"),
                        );
                        continue;
                    }
                    // Where a run of turns ends (the next move translates, or the route ends).
                    if r.get(i + 1).is_none_or(|q| !turns(&r[i], q)) {
                        let at = shape.transformed(&r[i].compose(&grip));
                        g.append(
                            path(poly_path(&at.points))
                                .set("fill", C_PUSH)
                                .set("fill-opacity", 0.06)
                                .set("stroke", C_PUSH)
                                .set("stroke-opacity", 0.3)
                                .set("stroke-width", n(self.u(0.6))),
                        );
                    }
                }
            }
        }
        Some(g)
    }

    pub(super) fn diamond(&self, p: Point, filled: bool) -> Path {
        let r = self.u(5.5);
        path(format!(
            "M{} {} L{} {} L{} {} L{} {} Z",
            n(p[0] + r),
            n(p[1]),
            n(p[0]),
            n(p[1] + r),
            n(p[0] - r),
            n(p[1]),
            n(p[0]),
            n(p[1] - r)
        ))
        .set("fill", if filled { C_HAND } else { "white" })
        .set("stroke", C_HAND)
        .set("stroke-width", n(self.u(1.6)))
    }

    /// The plan's steps; returns where their numbers go.
    pub(super) fn plan_layer(&self, g: &mut Group) -> Vec<Badge> {
        let inst = self.inst;
        let radius = self.world().robot.radius;
        let mut badges = vec![];
        let mut swept = Group::new().set("class", "pushes");
        let mut pg = Group::new().set("class", "plan").set("fill", "none");
        for (k, s) in self.steps().iter().enumerate() {
            let kind = kind_of(s);
            if kind == Kind::Push {
                for b in moved_bodies(&s.before, &s.after) {
                    let (p0, p1) = (fp(inst, &s.before, b), fp(inst, &s.after, b));
                    if let Some(r) = self.push_route(s, b) {
                        swept.append(r);
                    } else {
                        // No certified route to draw (a plan without arguments): the region
                        // the body sweeps moving straight, start to end.
                        let mut all = p0.points.clone();
                        all.extend(p1.points.iter().copied());
                        swept.append(
                            path(poly_path(&convex_hull(&all)))
                                .set("fill", C_PUSH)
                                .set("fill-opacity", 0.1)
                                .set("stroke", C_PUSH)
                                .set("stroke-opacity", 0.35)
                                .set("stroke-width", n(self.u(0.8))),
                        );
                    }
                    swept.append(
                        path(poly_path(&p0.points))
                            .set("fill", "none")
                            .set("stroke", C_PUSH)
                            .set("stroke-opacity", 0.75)
                            .set("stroke-width", n(self.u(1.2)))
                            .set("stroke-dasharray", dashed(3.0, 2.5, &self.view)),
                    );
                    swept.append(
                        path(poly_path(&p1.points))
                            .set("fill", "none")
                            .set("stroke", C_PUSH)
                            .set("stroke-opacity", 0.9)
                            .set("stroke-width", n(self.u(1.4))),
                    );
                }
            }
            let (a, b) = (s.before.robot.xy(), s.after.robot.xy());
            let len = a.dist(b);
            // Walks (alone or to grasp or after a release) in the walk colour.
            let line = match kind {
                Kind::Grasp | Kind::Release => Kind::Move,
                k => k,
            };
            let mut mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
            if kind == Kind::Jump {
                // A quadratic arc bulging to the left of the direction of travel.
                let h = (0.45 * len).max(self.u(36.0));
                let (nx, ny) = if len > 1e-9 {
                    (-(b[1] - a[1]) / len, (b[0] - a[0]) / len)
                } else {
                    (0.0, 1.0)
                };
                let c = [mid[0] + nx * h, mid[1] + ny * h];
                mid = [
                    0.25 * a[0] + 0.5 * c[0] + 0.25 * b[0],
                    0.25 * a[1] + 0.5 * c[1] + 0.25 * b[1],
                ];
                pg.append(
                    path(format!(
                        "M{} {} Q{} {} {} {}",
                        n(a[0]),
                        n(a[1]),
                        n(c[0]),
                        n(c[1]),
                        n(b[0]),
                        n(b[1])
                    ))
                    .set("class", "jump")
                    .set("stroke", C_JUMP)
                    .set("stroke-width", n(self.u(2.2)))
                    .set("stroke-dasharray", dashed(6.0, 3.0, &self.view))
                    .set("marker-end", Kind::Jump.marker()),
                );
                pg.append(
                    Circle::new()
                        .set("cx", n(a[0]))
                        .set("cy", n(a[1]))
                        .set("r", n(self.u(2.8)))
                        .set("fill", C_JUMP),
                );
            } else if len > 1e-6 {
                let pts = self.step_route(s);
                mid = halfway(&pts);
                pg.append(
                    path(polyline_path(&pts))
                        .set("class", kind_label(kind))
                        .set("stroke", line.color())
                        .set("stroke-width", n(self.u(2.2)))
                        .set("marker-end", line.marker()),
                );
            }
            match kind {
                Kind::Grasp => {
                    if let Some(m) = s.after.holding {
                        pg.append(self.diamond(contact_point(inst, &s.after, m), true));
                    }
                }
                Kind::Release => {
                    if let Some(m) = s.before.holding {
                        pg.append(self.diamond(contact_point(inst, &s.before, m), false));
                    }
                }
                _ => {}
            }
            // The robot's disk where the step ends, faint.
            pg.append(
                Circle::new()
                    .set("cx", n(b[0]))
                    .set("cy", n(b[1]))
                    .set("r", n(radius))
                    .set("stroke", line.color())
                    .set("stroke-opacity", 0.45)
                    .set("stroke-width", n(self.u(1.0)))
                    .set("stroke-dasharray", dashed(2.0, 2.0, &self.view)),
            );
            badges.push(Badge {
                at: mid,
                number: k + 1,
                kind,
            });
        }
        g.append(swept);
        g.append(pg);
        badges
    }

    pub(super) fn overlay_layer(&self, g: &mut Group) {
        let Some(o) = &self.overlay else { return };
        let mut layer = Group::new().set("class", "run");
        for (c, r, sensed) in &o.unknown {
            let mut disk = Circle::new()
                .set("cx", n(c[0]))
                .set("cy", n(c[1]))
                .set("r", n(*r))
                .set("stroke", INK)
                .set("stroke-width", n(self.u(1.2)));
            disk = if *sensed {
                disk.set("fill", INK).set("fill-opacity", 0.85)
            } else {
                disk.set("fill", "none")
                    .set("stroke-dasharray", dashed(2.0, 2.0, &self.view))
            };
            layer.append(disk);
        }
        for (pts, pushing) in &o.pieces {
            if pts.len() < 2 {
                continue;
            }
            layer.append(
                path(polyline_path(pts))
                    .set("fill", "none")
                    .set("stroke", if *pushing { C_PUSH } else { C_MOVE })
                    .set("stroke-width", n(self.u(2.2)))
                    .set("stroke-linecap", "round")
                    .set("stroke-opacity", 0.9),
            );
        }
        for p in &o.replans {
            let s = self.u(6.0);
            layer.append(
                path(format!(
                    "M{} {} L{} {} M{} {} L{} {}",
                    n(p[0] - s),
                    n(p[1] - s),
                    n(p[0] + s),
                    n(p[1] + s),
                    n(p[0] - s),
                    n(p[1] + s),
                    n(p[0] + s),
                    n(p[1] - s)
                ))
                .set("stroke", C_JUMP)
                .set("stroke-width", n(self.u(2.5))),
            );
        }
        for p in &o.collisions {
            layer.append(
                Circle::new()
                    .set("cx", n(p[0]))
                    .set("cy", n(p[1]))
                    .set("r", n(self.u(7.0)))
                    .set("fill", "none")
                    .set("stroke", "#d62728")
                    .set("stroke-width", n(self.u(2.0))),
            );
        }
        g.append(layer);
    }

    pub(super) fn robot(&self, pose: &Pose, ghost: bool) -> Group {
        let radius = self.world().robot.radius;
        let (x, y) = (pose.x, pose.y);
        let (s, c) = pose.theta.sin_cos();
        let disk = Circle::new()
            .set("cx", n(x))
            .set("cy", n(y))
            .set("r", n(radius))
            .set("fill", ROBOT);
        let g = Group::new().set("class", if ghost { "robot-ghost" } else { "robot" });
        if ghost {
            return g.add(
                disk.set("fill-opacity", 0.12)
                    .set("stroke", ROBOT)
                    .set("stroke-width", n(self.u(1.4)))
                    .set("stroke-dasharray", dashed(3.0, 2.0, &self.view)),
            );
        }
        g.add(
            disk.set("fill-opacity", 0.88)
                .set("stroke", ROBOT_DARK)
                .set("stroke-width", n(self.u(1.6))),
        )
        .add(
            Line::new()
                .set("x1", n(x))
                .set("y1", n(y))
                .set("x2", n(x + c * radius))
                .set("y2", n(y + s * radius))
                .set("stroke", "white")
                .set("stroke-width", n(self.u(2.0)))
                .set("stroke-linecap", "round"),
        )
    }

    pub(super) fn robots(&self, g: &mut Group) {
        if let Some(end) = &self.last {
            let ghost = if self.is_final { &self.init } else { end };
            g.append(self.robot(&ghost.robot, true));
        }
        g.append(self.robot(&self.shown.robot, false));
    }

    /// Step numbers, then names of the robot, regions and bodies, placed to avoid each other.
    pub(super) fn labels(&self, badges: &[Badge]) -> Group {
        let w = self.world();
        let v = &self.view;
        let mut labels = Labels {
            boxes: vec![],
            group: Group::new()
                .set("class", "labels")
                .set("font-family", FONT_FAMILY)
                .set("text-anchor", "middle")
                .set("stroke", "white")
                .set("stroke-width", 3)
                .set("stroke-linejoin", "round")
                .set("paint-order", "stroke"),
            area: [v.left, v.top, v.left + v.width, v.top + v.height],
        };
        let (rx, ry) = v.px(self.shown.robot.xy());
        let rr = w.robot.radius * v.scale;
        labels.reserve(rx, ry, 2.0 * rr + 4.0, 2.0 * rr + 4.0);
        for b in badges {
            let (x, y) = v.px(b.at);
            labels.badge(x, y, b.number, b.kind.color());
        }
        let style = Style {
            fill: ROBOT_DARK,
            bold: true,
            class: "robot-label",
        };
        labels.text(rx, ry + rr + 10.0, &w.robot.name, &style);
        for (r, reg) in w.regions.iter().enumerate() {
            let goal = self.goal_region(r);
            let (x, y) = v.px(reg.polygon.centroid());
            let color = if goal { GOAL_TEXT } else { REGION };
            let style = Style {
                fill: color,
                bold: goal,
                class: "region-label",
            };
            labels.text(x, y, &reg.name, &style);
        }
        for &b in self.order.iter().rev() {
            let body = &w.bodies[b];
            let poly = fp(self.inst, &self.shown, b);
            let goal = self.goal_body(b);
            let color = if goal {
                GOAL_TEXT
            } else if body.role == Role::Movable {
                MOVABLE_TEXT
            } else {
                INK
            };
            let (x, y) = if body.role == Role::Surface {
                // Surfaces are labelled in their top-left corner, out of the way.
                let (plo, phi) = poly.bounding_box();
                let (x, y) = v.px([plo[0], phi[1]]);
                let len = body.name.chars().count() as f64 * 0.62 * LABEL_SIZE;
                (x + 6.0 + len / 2.0, y + 11.0)
            } else {
                v.px(poly.centroid())
            };
            let style = Style {
                fill: color,
                bold: goal,
                class: "body-label",
            };
            labels.text(x, y, &body.name, &style);
        }
        labels.group
    }

    pub(super) fn title(&self, page_w: f64) -> Group {
        let inst = self.inst;
        let goals: Vec<String> = inst
            .goal()
            .iter()
            .map(|g| inst.cond_text(&g.cond, &[]))
            .collect();
        let mut sub = format!("goal: {}", goals.join(" and "));
        if let Some(p) = &self.plan {
            let k = p.steps.len();
            let _ = write!(
                sub,
                "   ·   plan: {k} step{}",
                if k == 1 { "" } else { "s" }
            );
            if let Some(c) = p.cost.filter(|_| k > 0) {
                let _ = write!(sub, ", cost {c:.2}");
            }
            if p.status != "solved" || !p.validated {
                let _ = write!(
                    sub,
                    " ({}{})",
                    p.status,
                    if p.validated || p.status != "solved" {
                        ""
                    } else {
                        ", failed re-validation"
                    }
                );
            }
            if self.is_final {
                sub.push_str("   ·   final state");
            }
        }
        if let Some(o) = &self.overlay {
            let _ = write!(sub, "   ·   {}", o.subtitle);
        }
        Group::new()
            .set("font-family", FONT_FAMILY)
            .set("fill", INK)
            .add(
                text(format!(
                    "{} (domain {})",
                    inst.problem.name, inst.domain.name
                ))
                .set("x", n(self.view.left))
                .set("y", 30)
                .set("font-size", 19)
                .set("font-weight", "bold"),
            )
            .add(
                text(truncate(&sub, ((page_w - 40.0) / 7.5) as usize))
                    .set("x", n(self.view.left))
                    .set("y", 54)
                    .set("font-size", 13),
            )
    }

    pub(super) fn scale_bar(&self) -> Group {
        let v = &self.view;
        let target = 120.0 / v.scale;
        let mag = 10f64.powf(target.log10().floor());
        let bar_m = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|f| f * mag)
            .filter(|l| *l <= target)
            .fold(mag, f64::max);
        let bar_px = bar_m * v.scale;
        let y = v.top + v.height + 18.0;
        Group::new()
            .set("class", "scale-bar")
            .set("font-family", FONT_FAMILY)
            .add(
                path(format!(
                    "M{} {} L{} {} L{} {} L{} {}",
                    n(v.left),
                    n(y - 5.0),
                    n(v.left),
                    n(y),
                    n(v.left + bar_px),
                    n(y),
                    n(v.left + bar_px),
                    n(y - 5.0)
                ))
                .set("fill", "none")
                .set("stroke", INK)
                .set("stroke-width", 1.5),
            )
            .add(
                text(format!("{} m", n(bar_m)))
                    .set("x", n(v.left + bar_px + 6.0))
                    .set("y", n(y + 1.0))
                    .set("font-size", LEGEND_SIZE)
                    .set("fill", INK),
            )
    }

    /// The legend beside the world; returns it and its bottom (page y).
    pub(super) fn legend(&self, note: &str) -> (Group, f64) {
        let w = self.world();
        let v = &self.view;
        let lx = v.left + v.width + 24.0;
        let mut l = Legend {
            x: lx,
            y: v.top + 6.0,
            g: Group::new()
                .set("class", "legend")
                .set("font-family", FONT_FAMILY)
                .set("font-size", LEGEND_SIZE)
                .set("fill", INK),
        };
        l.header("Heights (top of each body)");
        let mut levels: Vec<f64> = w.bodies.iter().map(|b| b.z).collect();
        levels.sort_by(f64::total_cmp);
        levels.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        for z in &levels {
            let names: Vec<&str> = w
                .bodies
                .iter()
                .filter(|b| (b.z - z).abs() < 1e-9)
                .map(|b| b.name.as_str())
                .collect();
            l.swatch(&self.z_color(*z), INK, 0.8, None, 1.0);
            l.entry(&format!("z = {}: {}", n(*z), short_list(&names, 27)));
        }
        l.gap();
        l.header("World");
        l.swatch("#ffffff", INK, 1.3, None, 1.0);
        l.entry("static body");
        l.swatch("#ffffff", MOVABLE, 2.2, None, 1.0);
        l.g.append(
            Rectangle::new()
                .set("x", n(lx))
                .set("y", n(l.y - 7.0))
                .set("width", 22)
                .set("height", 14)
                .set("fill", "url(#legend-hatch)"),
        );
        l.entry("movable body");
        l.g.append(
            Circle::new()
                .set("cx", n(lx + 11.0))
                .set("cy", n(l.y))
                .set("r", 7)
                .set("fill", ROBOT)
                .set("fill-opacity", 0.88)
                .set("stroke", ROBOT_DARK)
                .set("stroke-width", 1.2),
        );
        l.entry(&format!(
            "robot {} (radius {} m)",
            truncate(&w.robot.name, 14),
            n(w.robot.radius)
        ));
        if !w.regions.is_empty() {
            l.swatch(REGION, REGION, 1.3, Some("4 2"), 0.15);
            l.entry("region");
        }
        l.swatch(GOAL, GOAL, 2.5, None, 0.3);
        l.entry("named by the goal");
        if self.mode == Mode::Global {
            l.swatch(FREE, FREE, 1.0, Some("3 2"), 0.16);
            if self.steps().iter().any(|s| !s.monitors.is_empty()) {
                l.entry("freespace component a step's contract monitors");
            } else {
                l.entry("freespace: the robot's component");
                l.swatch(FREE_OTHER, FREE_OTHER, 1.0, Some("3 2"), 0.1);
                l.entry("freespace: other components");
            }
        } else {
            l.swatch(FREE, FREE, 1.0, None, 0.16);
            l.entry("straight sweep of a step (its contract's disk)");
            l.swatch(BLOCKED, BLOCKED, 1.0, None, 0.2);
            l.entry("sweep that is not clear");
        }
        l.y -= 4.0;
        l.note(&format!(
            "{} contracts: {}",
            self.mode.name(),
            truncate(note, 30)
        ));
        let Some(plan) = &self.plan else {
            return (l.g, l.y);
        };
        l.gap();
        l.header("Plan (numbered steps)");
        l.arrow(Kind::Move, false);
        l.entry(if self.mode == Mode::Global {
            "walk (a route in the freespace)"
        } else {
            "walk"
        });
        l.swatch(C_PUSH, C_PUSH, 1.0, None, 0.15);
        l.entry("push: along its certified route");
        l.arrow(Kind::Jump, true);
        l.entry("jump");
        l.diamond(lx + 5.0, true);
        l.diamond(lx + 17.0, false);
        l.entry("grasp, release");
        l.g.append(
            Circle::new()
                .set("cx", n(lx + 11.0))
                .set("cy", n(l.y))
                .set("r", 7)
                .set("fill", "none")
                .set("stroke", ROBOT)
                .set("stroke-dasharray", "2 2"),
        );
        l.entry(if self.is_final {
            "robot and bodies at the start"
        } else {
            "robot and bodies at the end"
        });
        if plan.steps.is_empty() {
            return (l.g, l.y);
        }
        l.gap();
        l.header("Steps");
        l.y -= 2.0;
        let rows = ((v.top + v.height - l.y) / 16.0).max(24.0) as usize;
        for (k, s) in plan.steps.iter().enumerate() {
            if k + 1 == rows && plan.steps.len() > rows {
                l.g.append(
                    text(format!("… {} more", plan.steps.len() - k))
                        .set("x", n(lx + 2.0))
                        .set("y", n(l.y + 4.0))
                        .set("font-size", 11),
                );
                l.y += 16.0;
                break;
            }
            let kind = kind_of(s);
            let name = |b: Option<usize>| b.map(|b| w.bodies[b].name.clone()).unwrap_or_default();
            let what = match kind {
                Kind::Jump => format!("onto {}", w.bodies[s.after.robot_on].name),
                Kind::Push => moved_bodies(&s.before, &s.after)
                    .iter()
                    .map(|b| w.bodies[*b].name.clone())
                    .collect::<Vec<_>>()
                    .join(", "),
                Kind::Grasp => name(s.after.holding),
                Kind::Release => name(s.before.holding),
                _ => String::new(),
            };
            l.g.append(
                Circle::new()
                    .set("cx", n(lx + 8.0))
                    .set("cy", n(l.y))
                    .set("r", 7)
                    .set("fill", kind.color()),
            );
            l.g.append(
                text((k + 1).to_string())
                    .set("x", n(lx + 8.0))
                    .set("y", n(l.y + 3.5))
                    .set("font-size", 9)
                    .set("font-weight", "bold")
                    .set("text-anchor", "middle")
                    .set("fill", "white"),
            );
            l.g.append(
                text(truncate(&format!("{} {what}", s.action), 34))
                    .set("x", n(lx + 22.0))
                    .set("y", n(l.y + 4.0))
                    .set("font-size", 11.5),
            );
            l.y += 16.0;
        }
        (l.g, l.y)
    }

    pub(super) fn document(&self) -> String {
        let mut world = Group::new()
            .set("class", "world")
            .set("transform", self.view.transform())
            .set("stroke-linejoin", "round");
        self.surfaces(&mut world);
        // The contracts' view goes right above the robot's support.
        let on_surface = self.world().bodies[self.shown.robot_on].role == Role::Surface;
        let mut view = Group::new();
        let note = self.contracts_view(&mut view);
        if on_surface {
            world.append(view.clone());
        }
        self.regions(&mut world);
        self.ghosts(&mut world);
        self.bodies(
            &mut world,
            (!on_surface).then_some((self.shown.robot_on, view)),
        );
        let badges = self.plan_layer(&mut world);
        self.overlay_layer(&mut world);
        self.robots(&mut world);
        let labels = self.labels(&badges);
        let (legend, bottom) = self.legend(&note);
        let v = &self.view;
        let page_w = (v.left + v.width + 24.0 + LEGEND_W).ceil();
        let page_h = (v.top + v.height + 36.0).max(bottom + 12.0).ceil();
        let legend_hatch = Pattern::new()
            .set("id", "legend-hatch")
            .set("patternUnits", "userSpaceOnUse")
            .set("width", 7)
            .set("height", 7)
            .set("patternTransform", "rotate(45)")
            .add(
                Rectangle::new()
                    .set("width", 2.2)
                    .set("height", 7)
                    .set("fill", MOVABLE)
                    .set("fill-opacity", 0.35),
            );
        let doc = Document::new()
            .set("width", n(page_w))
            .set("height", n(page_h))
            .set("viewBox", format!("0 0 {} {}", n(page_w), n(page_h)))
            .set("font-family", FONT_FAMILY)
            .add(self.defs().add(legend_hatch))
            .add(
                Rectangle::new()
                    .set("width", "100%")
                    .set("height", "100%")
                    .set("fill", "white"),
            )
            .add(self.title(page_w))
            .add(world)
            .add(labels)
            .add(self.scale_bar())
            .add(legend);
        format!("{doc}\n")
    }
}

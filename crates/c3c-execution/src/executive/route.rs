//! The route executor (`--executor route`): a shortest route of the map's freespace component
//! followed with straight segments. It is a separately selectable executor of the global
//! contracts' Walk and Push-Walk, never a rescue of the reactive one: with
//! [`Executor::Reactive`] (the default) it is not used at all.

use super::{dist, Exec, ReplanCause, Stop};
use crate::Backend;
use c3c_geometry::{Freespace, Point, Pose};
use c3c_task::Instance;

/// What drives Walk and Push-Walk under global contracts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Executor {
    /// The reactive layer ([`c3c_reactive::Controller`]) on the certified component; a stall is
    /// a replan.
    #[default]
    Reactive,
    /// A shortest route of the map's component, followed with straight segments.
    Route,
}

impl Executor {
    pub fn name(self) -> &'static str {
        match self {
            Executor::Reactive => "reactive",
            Executor::Route => "route",
        }
    }
}

impl<'a, B: Backend> Exec<'a, B> {
    /// The route executor: follows a shortest route of the map's freespace component with
    /// straight segments, each monitored against newly sensed obstacles (a blocked segment
    /// recomputes the route, at most 3 times). Each motion it drives is counted in the outcome
    /// as `route_fallbacks` (so 0 with the reactive executor).
    pub(super) fn route_follow(
        &mut self,
        inst: &Instance,
        offset: Option<Point>,
        radius: f64,
        to: Point,
        check: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<(), Stop> {
        self.fallbacks += 1;
        let point = |p: &Pose| super::tracked(p, offset);
        for _attempt in 0..3 {
            let s = self.b.state();
            let here = point(&s.pose);
            let support = s.support;
            // With 2 cm to spare where there is room, so that tracking errors touch nothing.
            let pf = self.b.profile();
            let route = [
                radius + pf.route_margin_wide,
                radius + pf.route_margin_narrow,
                radius,
            ]
            .iter()
            .find_map(|r| {
                let f = self.map_freespace(Some(inst), support, s.holding, *r)?;
                route_in(&f, here, to)
            });
            let Some(route) = route else {
                break;
            };
            self.event(
                "route",
                format!(
                    "following a shortest route of {} segment(s) straight",
                    route.len().saturating_sub(1)
                ),
            );
            let mut blocked = false;
            for k in 1..route.len() {
                let wp = route[k];
                let later: Vec<(Point, Point, f64)> = route[k..]
                    .windows(2)
                    .map(|w| (w[0], w[1], radius))
                    .collect();
                // The rest of the route stays clear of what is sensed on the way.
                let seg_ok = |e: &Self| {
                    let here = point(&e.b.state().pose);
                    let mut segs = vec![(here, wp, radius)];
                    segs.extend_from_slice(&later);
                    e.local_ok(support, &segs) && check(e)
                };
                let r = match offset {
                    Some(o) => self.straight_push(
                        inst,
                        o,
                        wp,
                        &seg_ok,
                        "a sensed obstacle blocks the route",
                    ),
                    None => {
                        self.straight_walk(wp, None, &seg_ok, "a sensed obstacle blocks the route")
                    }
                };
                match r {
                    Ok(()) => {}
                    Err(Stop::Replan(_, m)) if m.contains("blocks the route") && check(self) => {
                        // Still connected: a new route around what was sensed.
                        self.contract_breaks -= 1;
                        blocked = true;
                        break;
                    }
                    Err(e) => return Err(e),
                }
            }
            if !blocked {
                return Ok(());
            }
        }
        let _ = what;
        Err(Stop::Replan(
            ReplanCause::Stall,
            format!(
                "the route executor found no route toward ({:.2}, {:.2})",
                to[0], to[1]
            ),
        ))
    }
}

/// A shortest route from `a` to `b` in the component of `a` (or the nearest one within 0.3 m).
/// An end just outside the component (a robot touching an obstacle) is joined to the closest
/// point of the component; `b` must be in the same component.
pub(super) fn route_in(f: &Freespace, a: Point, b: Point) -> Option<Vec<Point>> {
    use geo::{Closest, ClosestPoint};
    let i = f
        .component_of(a, 1e-6)
        .or_else(|| nearest_component(f, a, 0.3))?;
    let comp = &f.components()[i];
    let snap = |p: Point, within: f64| -> Option<Point> {
        if f.component_of(p, 1e-6) == Some(i) {
            return Some(p);
        }
        match comp.closest_point(&geo::Point::new(p[0], p[1])) {
            Closest::Intersection(q) | Closest::SinglePoint(q)
                if dist(p, [q.x(), q.y()]) <= within =>
            {
                Some([q.x(), q.y()])
            }
            _ => None,
        }
    };
    let (sa, sb) = (snap(a, 0.3)?, snap(b, 0.05)?);
    let mut route = c3c_geometry::route::shortest_route(comp, sa, sb)?;
    if sa != a {
        route.insert(0, a);
    }
    if sb != b {
        route.push(b);
    }
    Some(route)
}

pub(super) fn nearest_component(f: &Freespace, p: Point, within: f64) -> Option<usize> {
    (0..f.len())
        .map(|i| (i, f.distance_to_component(i, p)))
        .filter(|(_, d)| *d <= within)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

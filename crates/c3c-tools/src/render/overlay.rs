//! What `c3c run --render` draws over the world, built from the run's `c3c-run/1` trace: the
//! robot's trajectory in pieces (walking or pushing, one piece per support), the unknown
//! obstacles (sensed ones filled), and where the run replanned.

use c3c_formats::run::{Behaviour, RunTrace};
use c3c_geometry::Point;

/// What `c3c run` draws over the world: the robot's trajectory, the unknown obstacles (sensed
/// ones filled), and where the run replanned.
#[derive(Clone, Debug, Default)]
pub struct Overlay {
    /// Trajectory pieces: points and whether the robot was pushing.
    pub pieces: Vec<(Vec<Point>, bool)>,
    /// Unknown cylinders: centre, radius, sensed.
    pub unknown: Vec<(Point, f64, bool)>,
    /// Replans: where the robot was.
    pub replans: Vec<Point>,
    /// Collisions: where.
    pub collisions: Vec<Point>,
    /// The line under the title.
    pub subtitle: String,
}

/// The overlay of a run, from its trace.
pub fn overlay_of(trace: &RunTrace) -> Overlay {
    let samples = &trace.samples;
    let mut pieces: Vec<(Vec<Point>, bool)> = vec![];
    let mut last_support = String::new();
    for s in samples {
        let pushing = s.behaviour == Behaviour::PushWalk;
        let jump = matches!(s.behaviour, Behaviour::JumpUp | Behaviour::JumpAcross);
        let new_piece = match pieces.last() {
            None => true,
            Some((_, p)) => *p != pushing || s.support != last_support || jump,
        };
        if new_piece {
            let mut pts = vec![];
            if let Some((prev, _)) = pieces.last() {
                if s.support == last_support && !jump {
                    if let Some(q) = prev.last() {
                        pts.push(*q);
                    }
                }
            }
            pieces.push((pts, pushing));
        }
        if let Some((pts, _)) = pieces.last_mut() {
            pts.push([s.x, s.y]);
        }
        last_support = s.support.clone();
    }
    let sensed_near = |x: f64, y: f64, radius: f64| {
        trace
            .sensed
            .iter()
            .any(|s| ((s.x - x).powi(2) + (s.y - y).powi(2)).sqrt() < radius.max(0.05))
    };
    let at = |t: f64| {
        samples
            .iter()
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
            .map(|s| [s.x, s.y])
    };
    let o = &trace.outcome;
    Overlay {
        pieces,
        unknown: trace
            .run
            .unknown
            .iter()
            .map(|c| ([c.x, c.y], c.radius, sensed_near(c.x, c.y, c.radius)))
            .collect(),
        replans: trace
            .events
            .iter()
            .filter(|e| e.kind == "replan")
            .filter_map(|e| at(e.t))
            .collect(),
        collisions: vec![],
        subtitle: format!(
            "run: {}, {} replan{}, {} collision{}, {:.1} s",
            if o.reached_goal {
                "goal reached"
            } else {
                "goal not reached"
            },
            o.replans,
            if o.replans == 1 { "" } else { "s" },
            o.collisions,
            if o.collisions == 1 { "" } else { "s" },
            o.sim_time_s
        ),
    }
}

//! What the fuzz targets share: the exit-code contract as assertions, and a structure-aware
//! generator of problems (and of one extra domain action) from `arbitrary` input.
//!
//! The contract (docs/cli.md, "Exit codes"): bad input is an error with a location (exit 2),
//! never a panic; a checked domain always compiles (`InstanceError::Internal` is a bug, exit 3);
//! a plan the search returns passes the independent validator (a failure is a bug, exit 3).

use arbitrary::{Arbitrary, Result, Unstructured};
use c3c::driver::{self, InstanceError};
use c3c::planning::{Options, Status};
use std::fmt::Write as _;
use std::time::Duration;

/// The shipped domain.
pub const DOMAIN: &str = c3c::MINITAUR_DOMAIN;

/// Reader: any text either reads or gives diagnostics; never panics.
pub fn check_reader(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = c3c::syntax::reader::read_file(0, text);
}

/// Checker and compiler: `problem` against `domain`. An instance that does not compile after
/// a clean check is a bug.
pub fn check_compile(domain: &str, problem: &str) -> Option<c3c::compile::Instance> {
    let loaded = driver::load_text(("domain.c3", domain), Some(("problem.c3", problem)));
    match loaded.instance() {
        Ok(inst) => Some(inst),
        Err(InstanceError::Internal(e)) => panic!("internal error: {e}"),
        Err(_) => None,
    }
}

/// Planner with a small budget: a plan it returns must re-validate.
pub fn check_plan(inst: &c3c::compile::Instance, seed: u64) {
    let opts = Options {
        seed,
        timeout: Some(Duration::from_millis(500)),
        max_samples: Some(400),
        initial_samples: 4,
        ..Options::default()
    };
    let (outcome, validation) = driver::plan(inst, &opts);
    assert!(
        validation.is_empty(),
        "a plan failed re-validation: {validation:?}"
    );
    if outcome.status == Status::Solved {
        let again = c3c::validate::validate_plan(inst, opts.mode, &outcome.steps);
        assert!(again.is_empty(), "the validator rejects a plan: {again:?}");
    }
}

/// A number from the fuzzer: mostly in a sensible range, sometimes an edge value.
#[derive(Debug, Clone, Copy)]
pub struct Num(pub f64);

impl<'a> Arbitrary<'a> for Num {
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        const EDGES: [f64; 14] = [
            0.0, -0.0, 1e-300, 1e-12, 1e-9, -1.0, 1e9, 1e10, 1e18, 1e300, -1e300, 6.3, 3.5e6, 0.5,
        ];
        Ok(Num(if u.ratio(1, 16)? {
            EDGES[usize::from(u.int_in_range(0..=(EDGES.len() as u8 - 1))?)]
        } else {
            f64::from(u.int_in_range(-200i16..=1200)?) / 100.0
        }))
    }
}

#[derive(Debug, Arbitrary)]
pub enum Shape {
    Box(Num, Num),
    Disk(Num),
    Polygon(Vec<(Num, Num)>),
}

#[derive(Debug, Arbitrary, Clone, Copy, PartialEq)]
pub enum Kind {
    Static,
    Movable,
    Surface,
    Region,
}

#[derive(Debug, Arbitrary)]
pub struct Body {
    pub kind: Kind,
    /// Index of the support among the earlier bodies (0: the ground).
    pub on: u8,
    pub z: Num,
    pub pose: Option<(Num, Num, Num)>,
    pub shape: Shape,
}

#[derive(Debug, Arbitrary)]
pub enum Goal {
    RobotOn(u8),
    BodyIn(u8, u8),
    RobotIn(u8),
}

/// Requirement conditions an extra action may have (from the shipped domain's contracts).
#[derive(Debug, Arbitrary, Clone, Copy)]
pub enum Req {
    OnFrom,
    HoldingNone,
    FitsOn,
    FreeOn,
    Reachable,
    Leap,
}

/// Effects an extra action may have.
#[derive(Debug, Arbitrary, Clone, Copy)]
pub enum Eff {
    Support,
    Pose,
    HoldNone,
}

/// An extra action added to the shipped domain: a jump-like step with an arbitrary subset of
/// the requirements and effects (the class of "changes the support with no requirement").
#[derive(Debug, Arbitrary)]
pub struct ExtraAction {
    pub sample: bool,
    pub reqs: Vec<Req>,
    pub effs: Vec<Eff>,
    pub cost: Option<Num>,
}

#[derive(Debug, Arbitrary)]
pub struct Scenario {
    pub ground: (Num, Num),
    pub bodies: Vec<Body>,
    pub robot: (Num, Num, Num),
    pub radius: Num,
    pub jump: (Num, Num),
    pub goal: Goal,
    pub extra: Option<ExtraAction>,
    pub seed: u8,
}

fn n(x: Num) -> String {
    format!("{:?}", x.0)
}

impl Scenario {
    /// The problem's text (`.c3`, for the shipped domain `minitaur`).
    pub fn problem(&self) -> String {
        let mut t = String::from("(define (problem fuzz)\n  (:domain minitaur)\n  (:world\n");
        let (gw, gh) = (self.ground.0 .0.abs().max(0.5), self.ground.1 .0.abs().max(0.5));
        let _ = writeln!(
            t,
            "    (surface ground :z 0 :polygon ((0 0) ({gw:?} 0) ({gw:?} {gh:?}) (0 {gh:?})))"
        );
        let mut names = vec!["ground".to_string()];
        let mut regions = vec![];
        let mut movables = vec![];
        for (i, b) in self.bodies.iter().take(6).enumerate() {
            let name = format!("b{i}");
            let on = &names[usize::from(b.on) % names.len()];
            let kind = match b.kind {
                Kind::Static => "static",
                Kind::Movable => "movable",
                Kind::Surface => "surface",
                Kind::Region => "region",
            };
            let mut e = format!("    ({kind} {name} :on {on}");
            if b.kind != Kind::Region {
                let _ = write!(e, " :z {}", n(b.z));
            }
            if let Some((x, y, th)) = b.pose {
                let _ = write!(e, " :pose ({} {} {})", n(x), n(y), n(th));
            }
            match &b.shape {
                Shape::Box(w, h) => {
                    let _ = write!(e, " :box ({} {})", n(*w), n(*h));
                }
                Shape::Disk(r) => {
                    let _ = write!(e, " :disk {}", n(*r));
                }
                Shape::Polygon(pts) => {
                    let p: Vec<String> = pts
                        .iter()
                        .take(12)
                        .map(|(x, y)| format!("({} {})", n(*x), n(*y)))
                        .collect();
                    let _ = write!(e, " :polygon ({})", p.join(" "));
                }
            }
            e.push_str(")\n");
            t.push_str(&e);
            match b.kind {
                Kind::Region => regions.push(name.clone()),
                Kind::Movable => {
                    movables.push(name.clone());
                    names.push(name.clone());
                }
                _ => names.push(name.clone()),
            }
        }
        let (x, y, th) = self.robot;
        let _ = writeln!(
            t,
            "    (robot r :on ground :pose ({} {} {}) :radius {}\n      :max-jump-height {} :max-jump-distance {}))",
            n(x),
            n(y),
            n(th),
            n(self.radius),
            n(self.jump.0),
            n(self.jump.1)
        );
        let pick = |v: &[String], i: u8| v.get(usize::from(i) % v.len().max(1)).cloned();
        let goal = match self.goal {
            Goal::RobotOn(i) => format!("(= (on r) {})", pick(&names, i).unwrap_or_default()),
            Goal::BodyIn(m, g) => match (pick(&movables, m), pick(&regions, g)) {
                (Some(m), Some(g)) => format!("(in-region {m} (pose {m}) {g})"),
                _ => "(= (on r) ground)".into(),
            },
            Goal::RobotIn(g) => match pick(&regions, g) {
                Some(g) => format!("(in-region r (pose r) {g})"),
                None => "(= (holding r) none)".into(),
            },
        };
        let _ = writeln!(t, "  (:goal {goal}))");
        t
    }

    /// The domain: the shipped one, plus the extra action if any.
    pub fn domain(&self) -> String {
        let Some(x) = &self.extra else {
            return DOMAIN.to_string();
        };
        let body = DOMAIN.trim_end();
        let Some(body) = body.strip_suffix(')') else {
            return DOMAIN.to_string();
        };
        let mut reqs = vec![];
        for r in x.reqs.iter().take(6) {
            reqs.push(match r {
                Req::OnFrom => "(= (on ?r) ?from)",
                Req::HoldingNone => "(= (holding ?r) none)",
                Req::FitsOn => "(fits-on ?r ?to ?p)",
                Req::FreeOn => "(free-on ?r ?to ?p)",
                Req::Reachable => "(reachable ?r ?from (pose ?r) ?p)",
                Req::Leap => "(leap ?r ?from ?to (pose ?r) ?p 1 2)",
            });
        }
        let mut effs = vec![];
        for e in x.effs.iter().take(3) {
            let s = match e {
                Eff::Support => "(assign (on ?r) ?to)",
                Eff::Pose => "(assign (pose ?r) ?p)",
                Eff::HoldNone => "(assign (holding ?r) none)",
            };
            if !effs.contains(&s) {
                effs.push(s);
            }
        }
        if effs.is_empty() {
            effs.push("(assign (on ?r) ?to)");
        }
        let mut a = String::from(
            "\n  (:action extra\n    :parameters (?r - robot ?from - body ?to - body ?p - pose)\n",
        );
        if x.sample {
            a.push_str("    :sample ((?p (robot-spot ?r ?to)))\n");
        }
        if !reqs.is_empty() {
            let _ = writeln!(a, "    :requirement (and {})", reqs.join(" "));
        }
        let _ = write!(a, "    :effect (and {})", effs.join(" "));
        if let Some(c) = x.cost {
            let _ = write!(a, "\n    :cost {}", n(c));
        }
        a.push(')');
        format!("{body}{a})\n")
    }
}

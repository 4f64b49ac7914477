//! A world kept warm across queries: the compiled problem and the contracts' geometric caches
//! (freespace decompositions and sweep worlds, per contract mode), for an embedder that asks
//! many navigation and push queries in one world (the Python package; the CLI could too).
//!
//! Every change goes through the checker, as a replan does: the problem is held as `.c3` text,
//! and a change (a body moved, an entry added or removed) or a query (another start pose of the
//! robot, another goal) is an edit of that text, read and checked against the domain (checked
//! once) and compiled. Only what changed is recomputed: the caches are keyed by the obstacles'
//! poses, so a moved body misses only on the configurations it is part of, and an added body
//! only on its support; the entries of a body whose geometry changed (or whose index moved) are
//! dropped. The planner's contract decisions are remembered too (per contract, arguments and
//! configuration; dropped when any body's geometry changes); the validator keeps only its own
//! geometric caches and decides every contract afresh. Per compiled problem the world also keeps
//! the proofs' answer, the heuristic's relaxation and estimates and the samplers' streams
//! (`driver::Analysis`): asked again, a query replays them. Planning goes through the same
//! planner and the same re-validation as `c3c plan`, so
//! a query gives the plan `c3c plan` gives on the edited problem, only with more cache hits.

use crate::driver::{self, PlanRun};
use crate::planning::Options;
use c3c_formats::diagnostics::Diagnostics as DiagnosticsDoc;
use c3c_formats::plan::Plan as PlanDoc;
use c3c_geometry::Pose;
use c3c_model::problem::check_problem;
use c3c_model::world::Role;
use c3c_model::Domain;
use c3c_syntax::ast::{File, Problem as AstProblem};
use c3c_syntax::diagnostics::{render_human, render_json, Diagnostic};
use c3c_syntax::span::splice;
use c3c_syntax::{reader, SourceMap};
use c3c_task::context::Caches;
use c3c_task::{Instance, Mode};

/// Why a world or a query could not be compiled.
#[derive(Clone, Debug)]
pub enum QueryError {
    /// The inputs (or the edited problem) have errors: the `c3c-diagnostics/1` document and the
    /// same diagnostics rendered as text.
    Invalid {
        diagnostics: DiagnosticsDoc,
        text: String,
    },
    /// A name the world does not have.
    Unknown(String),
    /// A bug in c3c.
    Internal(String),
}

impl std::fmt::Display for QueryError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            QueryError::Invalid { text, .. } => write!(f, "{}", text.trim_end()),
            QueryError::Unknown(m) | QueryError::Internal(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for QueryError {}

fn invalid(diags: &[Diagnostic], sources: &SourceMap) -> QueryError {
    QueryError::Invalid {
        diagnostics: render_json(diags, sources),
        text: render_human(diags, sources, false),
    }
}

/// A query: where the robot starts and what must hold at the end.
#[derive(Clone, Debug, Default)]
pub struct Query {
    /// The robot's start pose on its current support; `None`: the world's.
    pub start: Option<Pose>,
    /// The goal as `.c3` conditions (what `(:goal ...)` holds), e.g.
    /// `(in-region minitaur (pose minitaur) goal-area)`; `None`: the problem's goal.
    pub goal: Option<String>,
}

/// The answer to a query.
pub struct Answer {
    /// The `c3c-plan/1` document, exactly as `c3c plan --format json` writes it.
    pub plan: PlanDoc,
    /// The plan as text, as `c3c plan` prints it.
    pub text: String,
    /// The problem text the query was planned on (the world's text with the query's edits).
    pub problem_text: String,
    /// Re-validation errors of a plan found (empty: valid; otherwise a bug in c3c).
    pub validation: Vec<String>,
}

/// A compiled problem, the text it was compiled from, and what planning it again reuses (the
/// proofs' answer, the heuristic's relaxation and estimates: functions of the instance).
struct Compiled {
    text: String,
    ast: AstProblem,
    inst: Instance,
    analysis: driver::Analysis,
}

/// A world kept warm: the domain checked once, the problem compiled, the caches kept.
pub struct World {
    domain_name: String,
    domain_text: String,
    domain: Domain,
    problem_name: String,
    current: Compiled,
    /// The last query's problem, reused while the query is the same.
    last_query: Option<(String, Compiled)>,
    global: Caches,
    local: Caches,
    /// The validator's own caches (it shares no state with the planner), per mode.
    validator: [Caches; 2],
}

fn fmt_num(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x}")
}

fn pose_text(p: &Pose) -> String {
    format!("({} {} {})", fmt_num(p.x), fmt_num(p.y), fmt_num(p.theta))
}

/// The byte range of the `(:goal ...)` section of a problem text, found after `from`
/// (brackets matched, `;` comments skipped).
fn goal_section(text: &str, from: usize) -> Option<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut i = from;
    let mut depth = 0usize;
    let mut start = None;
    while i < bytes.len() {
        match bytes[i] {
            b';' => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            b'(' => {
                if start.is_none() && text[i..].starts_with("(:goal") {
                    start = Some(i);
                    depth = 0;
                }
                if start.is_some() {
                    depth += 1;
                }
            }
            b')' if start.is_some() => {
                depth -= 1;
                if depth == 0 {
                    return start.map(|s| (s, i + 1));
                }
            }
            _ => {}
        }
        i += 1;
    }
    None
}

impl World {
    /// Reads, checks and compiles a domain and a problem given as `(name, text)`.
    pub fn new(domain: (&str, &str), problem: (&str, &str)) -> Result<World, QueryError> {
        let loaded = driver::load_text(domain, Some(problem));
        let inst = match loaded.instance() {
            Ok(inst) => inst,
            Err(driver::InstanceError::Internal(e)) => {
                return Err(QueryError::Internal(e.to_string()))
            }
            Err(_) if loaded.has_errors() => {
                return Err(invalid(&loaded.diagnostics, &loaded.sources))
            }
            Err(e) => return Err(QueryError::Internal(e.to_string())),
        };
        let (Some(d), Some(ast)) = (loaded.domain, loaded.problem_ast) else {
            return Err(QueryError::Internal(
                "a compiled problem has no model".into(),
            ));
        };
        Ok(World {
            domain_name: domain.0.into(),
            domain_text: domain.1.into(),
            domain: d,
            problem_name: problem.0.into(),
            current: Compiled {
                text: problem.1.into(),
                ast,
                inst,
                analysis: driver::Analysis::default(),
            },
            last_query: None,
            global: Caches::remembering_decisions(),
            local: Caches::remembering_decisions(),
            validator: Default::default(),
        })
    }

    /// The compiled problem.
    pub fn instance(&self) -> &Instance {
        &self.current.inst
    }

    /// The problem's current text (with every change made so far).
    pub fn problem_text(&self) -> &str {
        &self.current.text
    }

    /// The domain's name and text.
    pub fn domain_source(&self) -> (&str, &str) {
        (&self.domain_name, &self.domain_text)
    }

    /// Freespace decompositions and sweep worlds held in the caches (both modes).
    pub fn cached(&self) -> usize {
        self.global.len() + self.local.len()
    }

    /// Reads, checks and compiles a problem text against the checked domain.
    fn compile(&self, text: &str) -> Result<Compiled, QueryError> {
        let mut sources = SourceMap::default();
        let id = sources.add(&self.problem_name, text);
        let ast = match reader::read_file(id, text) {
            Ok(File::Problem(p)) => p,
            Ok(File::Domain(_)) => {
                return Err(QueryError::Unknown(
                    "the edited problem reads as a domain".into(),
                ))
            }
            Err(d) => return Err(invalid(&d.into_vec(), &sources)),
        };
        let (model, diags) = check_problem(&ast, &self.domain);
        let diags = diags.into_vec();
        let Some(model) = model.filter(|_| !diags.iter().any(|d| d.is_error())) else {
            let errors: Vec<Diagnostic> = diags.into_iter().filter(|d| d.is_error()).collect();
            return Err(invalid(&errors, &sources));
        };
        // Another start or goal of the same world shares its static facts (and the proofs'
        // freespaces), which are then not computed again.
        let shared = self.current.inst.shared_statics();
        let inst = c3c_providers::builtins::compile_sharing(self.domain.clone(), model, shared)
            .map_err(|e| {
                QueryError::Internal(format!("a checked problem does not compile: {e}"))
            })?;
        Ok(Compiled {
            text: text.into(),
            ast,
            inst,
            analysis: driver::Analysis::default(),
        })
    }

    /// Makes `next` the world, dropping the cache entries of bodies whose geometry changed.
    fn replace(&mut self, next: Compiled) {
        let old = &self.current.inst.problem.world.bodies;
        let new = &next.inst.problem.world.bodies;
        // A body that is not movable stands at its world pose in every configuration, so the
        // caches' configuration ids leave it out (`c3c_task::context::ConfigIds`): its pose
        // counts as its geometry.
        let changed: Vec<usize> = (0..old.len().max(new.len()))
            .filter(|&i| match (old.get(i), new.get(i)) {
                (Some(a), Some(b)) => {
                    a.name != b.name
                        || a.z != b.z
                        || a.on != b.on
                        || a.polygon != b.polygon
                        || a.role != b.role
                        || (a.role != Role::Movable && a.pose != b.pose)
                }
                _ => true,
            })
            .collect();
        let radius_changed =
            self.current.inst.problem.world.robot.radius != next.inst.problem.world.robot.radius;
        // Decisions name objects by index and read regions: they go when either changes.
        let names = |p: &c3c_model::problem::Problem| -> Vec<String> {
            p.objects.iter().map(|o| o.0.clone()).collect()
        };
        let regions =
            |p: &c3c_model::problem::Problem| -> Vec<(String, Option<usize>, Vec<[f64; 2]>)> {
                p.world
                    .regions
                    .iter()
                    .map(|r| (r.name.clone(), r.on, r.polygon.points.clone()))
                    .collect()
            };
        let (a, b) = (&self.current.inst.problem, &next.inst.problem);
        let objects_changed = names(a) != names(b) || regions(a) != regions(b);
        if radius_changed {
            self.global = Caches::remembering_decisions();
            self.local = Caches::remembering_decisions();
            self.validator = Default::default();
        } else {
            for c in [&mut self.global, &mut self.local]
                .into_iter()
                .chain(self.validator.iter_mut())
            {
                c.forget(&changed);
                if objects_changed {
                    c.forget_decisions();
                }
            }
        }
        self.current = next;
        self.last_query = None;
    }

    fn entry(&self, name: &str) -> Result<&c3c_syntax::ast::WorldEntry, QueryError> {
        self.current
            .ast
            .world
            .iter()
            .find(|e| &*e.name.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self
                    .current
                    .ast
                    .world
                    .iter()
                    .map(|e| e.name.as_str())
                    .collect();
                QueryError::Unknown(format!(
                    "no world entry `{name}` (the world has {})",
                    names.join(", ")
                ))
            })
    }

    /// The problem text with the `:pose` of entry `name` set to `pose`.
    fn with_pose(&self, text: &str, name: &str, pose: &Pose) -> Result<String, QueryError> {
        let e = self.entry(name)?;
        let edit = match e.attrs.iter().find(|a| &*a.key.name == "pose") {
            Some(a) => (
                a.span.start,
                a.span.end,
                format!(":pose {}", pose_text(pose)),
            ),
            None => (
                e.span.end - 1,
                e.span.end - 1,
                format!(" :pose {}", pose_text(pose)),
            ),
        };
        Ok(splice(text, vec![edit]))
    }

    /// Moves a world entry (a movable, a static body, the robot) to `pose`; the change is
    /// checked as any problem is (an initial collision is an error, and the world is unchanged).
    pub fn set_pose(&mut self, name: &str, pose: Pose) -> Result<(), QueryError> {
        let text = self.with_pose(&self.current.text, name, &pose)?;
        let next = self.compile(&text)?;
        self.replace(next);
        Ok(())
    }

    /// Adds a world entry given as `.c3` text, e.g.
    /// `(static crate :on ground :z 1 :pose (5 3 0) :box (1 1))`, after the last entry.
    pub fn add_entry(&mut self, entry: &str) -> Result<(), QueryError> {
        let end = self
            .current
            .ast
            .world
            .iter()
            .map(|e| e.span.end)
            .max()
            .ok_or_else(|| QueryError::Internal("a compiled problem has no world".into()))?;
        let text = splice(
            &self.current.text,
            vec![(end, end, format!("\n    {}", entry.trim()))],
        );
        let next = self.compile(&text)?;
        self.replace(next);
        Ok(())
    }

    /// Removes a world entry (what it supports must go first: the checker says so).
    pub fn remove_entry(&mut self, name: &str) -> Result<(), QueryError> {
        let e = self.entry(name)?;
        let text = splice(
            &self.current.text,
            vec![(e.span.start, e.span.end, String::new())],
        );
        let next = self.compile(&text)?;
        self.replace(next);
        Ok(())
    }

    /// The problem text of a query.
    fn query_text(&self, q: &Query) -> Result<String, QueryError> {
        let mut text = self.current.text.clone();
        if let Some(goal) = &q.goal {
            let from = self.current.ast.name.span.end;
            let (s, e) = goal_section(&text, from)
                .ok_or_else(|| QueryError::Internal("the problem has no `(:goal ...)`".into()))?;
            text = splice(&text, vec![(s, e, format!("(:goal {goal})"))]);
        }
        if let Some(start) = &q.start {
            let robot = self.current.inst.problem.world.robot.name.clone();
            text = self.with_pose(&text, &robot, start)?;
        }
        Ok(text)
    }

    /// Plans a query with the warm caches of its contract mode (`opts.mode`).
    pub fn query(&mut self, q: &Query, opts: &Options) -> Result<Answer, QueryError> {
        let plain = q.start.is_none() && q.goal.is_none();
        let mut compiled = if plain {
            None
        } else {
            let text = self.query_text(q)?;
            match self.last_query.take() {
                Some((t, c)) if t == text => Some(c),
                _ => Some(self.compile(&text)?),
            }
        };
        let caches = std::mem::take(match opts.mode {
            Mode::Global => &mut self.global,
            Mode::Local => &mut self.local,
        });
        let slot = usize::from(opts.mode == Mode::Local);
        let vcaches = std::mem::take(&mut self.validator[slot]);
        let c = compiled.as_mut().unwrap_or(&mut self.current);
        let (outcome, validation, caches, vcaches) =
            driver::plan_analysed(&c.inst, opts, caches, vcaches, &mut c.analysis);
        self.validator[slot] = vcaches;
        let run = PlanRun {
            inst: &c.inst,
            opts,
            outcome: &outcome,
            validation: &validation,
        };
        let answer = Answer {
            plan: driver::plan_document(&run),
            text: driver::plan_text(&run),
            problem_text: c.text.clone(),
            validation,
        };
        *match opts.mode {
            Mode::Global => &mut self.global,
            Mode::Local => &mut self.local,
        } = caches;
        if let Some(c) = compiled {
            self.last_query = Some((c.text.clone(), c));
        }
        Ok(answer)
    }
}

// A warm world moves between threads: the Python package runs each query on its caller's
// thread, the GIL released.
const _: fn() = || {
    fn is_send<T: Send>() {}
    is_send::<World>();
};

#[cfg(test)]
mod tests {
    use super::*;

    const DOMAIN: &str = include_str!("../../../domains/minitaur.c3");
    const TOY: &str = include_str!("../../../problems/toy.c3");
    const DOORWAYS: &str = include_str!("../../../problems/doorways-3-3.c3");

    fn world(problem: &str) -> World {
        World::new(("minitaur.c3", DOMAIN), ("p.c3", problem)).expect("compiles")
    }

    fn opts() -> Options {
        Options {
            max_samples: Some(20_000),
            ..Options::default()
        }
    }

    /// The plan of a warm query is the plan of `c3c plan` on the same problem: same steps, and
    /// the second time without a freespace computation.
    #[test]
    fn a_warm_query_gives_the_cold_plan_with_cache_hits() {
        let mut w = world(TOY);
        let (cold, _) = driver::plan(w.instance(), &opts());
        let first = w.query(&Query::default(), &opts()).expect("plans");
        let second = w.query(&Query::default(), &opts()).expect("plans");
        assert_eq!(first.plan.status, c3c_formats::plan::Status::Solved);
        assert_eq!(first.plan.steps.len(), cold.steps.len());
        assert_eq!(first.plan.steps, second.plan.steps);
        assert_eq!(second.plan.stats.contracts.freespace_computations, 0);
        assert!(w.cached() > 0);
        // The replayed streams and the kept heuristic change nothing a run reports.
        for s in [&first.plan.stats, &second.plan.stats] {
            assert_eq!(s.samples, cold.stats.samples);
            assert_eq!(s.generated, cold.stats.generated);
            assert_eq!(s.node_expansions, cold.stats.node_expansions);
        }
        let third = w
            .query(&Query::default(), &Options { seed: 1, ..opts() })
            .expect("plans");
        let (cold1, _) = driver::plan(w.instance(), &Options { seed: 1, ..opts() });
        assert_eq!(third.plan.stats.samples, cold1.stats.samples);
        assert_eq!(third.plan.steps.len(), cold1.steps.len());
    }

    #[test]
    fn a_query_with_another_start_and_goal_is_checked_and_planned() {
        let mut w = world(DOORWAYS);
        let q = Query {
            start: Some(Pose::new(1.0, 1.0, 0.0)),
            goal: Some("(in-region minitaur (pose minitaur) goal-area)".into()),
        };
        let a = w.query(&q, &opts()).expect("plans");
        assert_eq!(a.plan.status, c3c_formats::plan::Status::Solved);
        assert_eq!(a.plan.initial.robot.pose[0], 1.0);
        assert!(a.problem_text.contains(":pose (1 1 0)"));
        // An unknown name in the goal is a diagnostic, not a panic.
        let bad = Query {
            start: None,
            goal: Some("(in-region minitaur (pose minitaur) nowhere)".into()),
        };
        match w.query(&bad, &opts()) {
            Err(QueryError::Invalid { diagnostics, .. }) => {
                assert!(diagnostics.errors > 0);
                assert!(diagnostics.diagnostics[0].message.contains("nowhere"));
            }
            _ => panic!("an unknown region must be refused"),
        }
    }

    /// A query from another start compiles against the world's static facts (shared, not
    /// recomputed: the same `Statics`) and plans as a cold compile of its problem text does;
    /// a moved body makes new static facts.
    #[test]
    fn another_start_shares_the_static_facts_and_plans_as_a_cold_compile() {
        let mut w = world(DOORWAYS);
        let goal = "(in-region minitaur (pose minitaur) goal-area)";
        for start in [Pose::new(1.0, 1.0, 0.0), Pose::new(1.2, 1.1, 0.5)] {
            let q = Query {
                start: Some(start),
                goal: Some(goal.into()),
            };
            let a = w.query(&q, &opts()).expect("plans");
            let compiled = &w
                .last_query
                .as_ref()
                .expect("the query's problem is kept")
                .1;
            assert!(std::sync::Arc::ptr_eq(
                compiled.inst.shared_statics(),
                w.current.inst.shared_statics()
            ));
            let cold =
                World::new(("minitaur.c3", DOMAIN), ("p.c3", &a.problem_text)).expect("compiles");
            let (outcome, _) = driver::plan(cold.instance(), &opts());
            assert_eq!(outcome.steps.len(), a.plan.steps.len());
            assert_eq!(outcome.stats.node_expansions, a.plan.stats.node_expansions);
            assert_eq!(outcome.stats.samples, a.plan.stats.samples);
            assert_eq!(outcome.stats.generated, a.plan.stats.generated);
        }
        let before = w.current.inst.shared_statics().clone();
        let q = Query {
            start: Some(Pose::new(1.0, 1.0, 0.0)),
            goal: Some(goal.into()),
        };
        w.query(&q, &opts()).expect("plans");
        let body = w
            .instance()
            .problem
            .world
            .bodies
            .iter()
            .find(|b| b.role == Role::Movable);
        if let Some(b) = body.map(|b| (b.name.clone(), b.pose)) {
            w.set_pose(&b.0, Pose::new(b.1.x + 0.05, b.1.y, b.1.theta))
                .expect("a small move is valid");
            assert!(!std::sync::Arc::ptr_eq(
                &before,
                w.current.inst.shared_statics()
            ));
        }
    }

    /// Moving a body drops nothing; adding one keeps the other supports' entries; a move into
    /// an obstacle is refused and leaves the world as it was.
    #[test]
    fn changes_are_checked_and_keep_what_did_not_change() {
        let mut w = world(TOY);
        w.query(&Query::default(), &opts()).expect("plans");
        let held = w.cached();
        w.set_pose("cart", Pose::new(3.0, 1.2, 0.0)).expect("moves");
        assert_eq!(w.cached(), held);
        assert!(w.problem_text().contains(":pose (3 1.2 0)"));
        let before = w.problem_text().to_string();
        assert!(matches!(
            w.set_pose("cart", Pose::new(4.5, 3.8, 0.0)),
            Err(QueryError::Invalid { .. })
        ));
        assert_eq!(w.problem_text(), before);
        assert!(matches!(
            w.set_pose("nothing", Pose::new(1.0, 1.0, 0.0)),
            Err(QueryError::Unknown(_))
        ));
        w.add_entry("(static crate :on ground :z 1 :pose (1 5 0) :box (0.5 0.5))")
            .expect("adds");
        let a = w.query(&Query::default(), &opts()).expect("plans");
        assert_eq!(a.plan.status, c3c_formats::plan::Status::Solved);
        w.remove_entry("crate").expect("removes");
        assert!(!w.problem_text().contains("crate"));
    }

    #[test]
    fn a_cancelled_query_stops_unsolved() {
        let mut w = world(TOY);
        let flag = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
        let o = Options {
            cancel: Some(flag),
            ..opts()
        };
        let a = w.query(&Query::default(), &o).expect("answers");
        assert_eq!(a.plan.status, c3c_formats::plan::Status::Unsolved);
        assert_eq!(a.plan.reason.as_deref(), Some("cancelled"));
    }
}

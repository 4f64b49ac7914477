//! The pipeline, from source text to a re-validated plan: read and check a domain and a
//! problem held in a [`SourceMap`], compile, lint the instance, plan, re-validate; and the plan
//! as a `c3c-plan/1` document or as text.
//!
//! Invariant: no file IO here. The caller (the `c3c` binary, a generator, a test) puts the
//! texts in a [`SourceMap`]; a file it could not read is given as the diagnostic that says why.

pub use crate::document::{state_doc, step_doc};
use crate::planning::{Ff, Heuristic, Options, Outcome, Planner, Stats, Status};
use c3c_formats::plan as format;
use c3c_model::problem::{check_problem, Problem};
use c3c_model::{check::check_domain, Domain};
use c3c_providers::contracts::Mode;
use c3c_syntax::ast::File;
use c3c_syntax::diagnostics::{codes, Diagnostic, Label};
use c3c_syntax::{reader, FileId, SourceMap};
use c3c_task::context::Caches;
use c3c_task::relaxed::Relaxation;
use c3c_task::sampling::{Samplers, Streams};
use c3c_task::ContractContext;
use c3c_task::{Instance, Value};
use std::fmt::Write as _;

/// Everything known after loading and checking a domain and (optionally) a problem.
pub struct Loaded {
    pub sources: SourceMap,
    pub diagnostics: Vec<Diagnostic>,
    pub domain: Option<Domain>,
    pub problem: Option<Problem>,
    /// The problem as read (its AST), when it was read as a problem.
    pub problem_ast: Option<c3c_syntax::ast::Problem>,
}

impl Loaded {
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(|d| d.is_error())
    }

    /// The compiled instance, when the domain and the problem were read and checked without
    /// errors.
    pub fn instance(&self) -> Result<Instance, InstanceError> {
        self.instance_within(c3c_task::Deadline::none())
    }

    /// [`Loaded::instance`] within a time budget: once `deadline` passes, grounding keeps the
    /// remaining groundings without static pruning, and the search stops at its first check.
    pub fn instance_within(&self, deadline: c3c_task::Deadline) -> Result<Instance, InstanceError> {
        if self.has_errors() {
            return Err(InstanceError::Invalid);
        }
        match (&self.domain, &self.problem) {
            (Some(d), Some(p)) => {
                c3c_providers::builtins::compile_within(d.clone(), p.clone(), deadline)
                    .map_err(InstanceError::of_compile)
            }
            _ => Err(InstanceError::NoProblem),
        }
    }
}

/// Why [`Loaded::instance`] has no instance.
#[derive(Clone, Debug, thiserror::Error)]
pub enum InstanceError {
    /// The inputs have errors; they are in [`Loaded::diagnostics`] (an input error).
    #[error("the domain or the problem has errors")]
    Invalid,
    /// Only a domain was loaded.
    #[error("no problem was given")]
    NoProblem,
    /// The domain was checked against the registry's own catalogue, so every provider it
    /// binds should be in the registry: a compile failure is a bug in c3c (exit code 3).
    #[error("internal error: a checked domain does not compile: {0}")]
    Internal(c3c_task::CompileError),
    /// Grounding would examine more than [`c3c_task::MAX_GROUNDINGS`] groundings: the
    /// diagnostic (E0206, at the declaration whose grounding crossed the cap), an input error.
    #[error("{}", .0.message)]
    TooLarge(Box<Diagnostic>),
}

impl PartialEq for InstanceError {
    fn eq(&self, other: &InstanceError) -> bool {
        match (self, other) {
            (InstanceError::Invalid, InstanceError::Invalid)
            | (InstanceError::NoProblem, InstanceError::NoProblem) => true,
            (InstanceError::Internal(a), InstanceError::Internal(b)) => a == b,
            (InstanceError::TooLarge(a), InstanceError::TooLarge(b)) => {
                a.code == b.code
                    && a.message == b.message
                    && a.primary.as_ref().map(|l| l.span) == b.primary.as_ref().map(|l| l.span)
            }
            _ => false,
        }
    }
}

impl InstanceError {
    /// The error of a failed compile: a grounding cap is the inputs' (E0206), anything else a
    /// bug in c3c.
    pub fn of_compile(e: c3c_task::CompileError) -> InstanceError {
        match e {
            c3c_task::CompileError::TooManyGroundings {
                what,
                span,
                groundings,
                limit,
            } => InstanceError::TooLarge(Box::new(
                Diagnostic::error(
                    codes::TOO_MANY_GROUNDINGS,
                    format!(
                        "grounding stops at {what}: the problem needs more than {limit} groundings examined ({what} alone has {} bindings of its parameters before pruning)",
                        if groundings == usize::MAX { "too many".to_string() } else { groundings.to_string() }
                    ),
                    Label::new(span, "too many groundings"),
                )
                .with_help(
                    "give its object parameters narrower types, or fewer objects to the problem; every combination of objects is a grounding unless a requirement rules it out at compile time (`docs/lints.md`, E0206)",
                ),
            )),
            other => InstanceError::Internal(other),
        }
    }

    /// The diagnostic of an error of the inputs that only compiling found (E0206).
    pub fn diagnostic(&self) -> Option<&Diagnostic> {
        match self {
            InstanceError::TooLarge(d) => Some(d),
            _ => None,
        }
    }

    /// A bug in c3c rather than a fault of the inputs.
    pub fn is_internal(&self) -> bool {
        matches!(self, InstanceError::Internal(_))
    }
}

/// A source given to [`load`]: its file in the source map, or the diagnostic saying why it
/// could not be read.
pub type Input = Result<FileId, Box<Diagnostic>>;

fn read_as(
    sources: &SourceMap,
    input: Input,
    want_domain: bool,
    diags: &mut Vec<Diagnostic>,
) -> Option<File> {
    let id = match input {
        Ok(id) => id,
        Err(d) => {
            diags.push(*d);
            return None;
        }
    };
    let file = sources.file(id)?;
    match reader::read_file(id, &file.text) {
        Ok(f) => {
            let is_domain = matches!(f, File::Domain(_));
            if is_domain != want_domain {
                let (span, found) = match &f {
                    File::Domain(d) => (d.name.span, "a domain"),
                    File::Problem(p) => (p.name.span, "a problem"),
                };
                diags.push(
                    Diagnostic::error(
                        codes::MALFORMED,
                        format!(
                            "expected {}, but `{}` defines {found}",
                            if want_domain { "a domain" } else { "a problem" },
                            file.name
                        ),
                        Label::new(span, format!("{found} is defined here")),
                    )
                    .with_help(
                        "c3c takes the domain first, then the problem: `c3c plan DOMAIN PROBLEM`",
                    ),
                );
                return None;
            }
            Some(f)
        }
        Err(d) => {
            diags.extend(d.into_vec());
            None
        }
    }
}

/// Reads and checks a domain and, if given, a problem, both held in `sources`.
pub fn load(sources: SourceMap, domain: Input, problem: Option<Input>) -> Loaded {
    let mut diagnostics = vec![];
    let dom_ast = read_as(&sources, domain, true, &mut diagnostics);
    let prob_ast = problem.and_then(|p| read_as(&sources, p, false, &mut diagnostics));
    let mut domain = None;
    if let Some(File::Domain(d)) = dom_ast {
        let (m, diags) = check_domain(d, &c3c_providers::builtins::catalogue());
        diagnostics.extend(diags.into_vec());
        domain = m;
    }
    let mut problem = None;
    if let (Some(d), Some(File::Problem(p))) = (&domain, &prob_ast) {
        let (m, diags) = check_problem(p, d);
        diagnostics.extend(diags.into_vec());
        // A variable the goal reads is read: the domain alone could not know.
        if let Some(pm) = &m {
            let mut read = vec![];
            for g in &pm.goal {
                for t in g.cond.terms() {
                    t.visit_vars(&mut |v, _| read.push(d.variables[v].span));
                }
            }
            diagnostics.retain(|x| {
                !(x.code == codes::NEVER_READ
                    && x.primary.as_ref().is_some_and(|l| read.contains(&l.span)))
            });
        }
        problem = m;
    }
    let problem_ast = match prob_ast {
        Some(File::Problem(p)) => Some(p),
        _ => None,
    };
    Loaded {
        sources,
        diagnostics,
        domain,
        problem,
        problem_ast,
    }
}

/// [`load`] of texts given with their names (`(name, text)`).
pub fn load_text(domain: (&str, &str), problem: Option<(&str, &str)>) -> Loaded {
    let mut sources = SourceMap::default();
    let d = sources.add(domain.0, domain.1);
    let p = problem.map(|(name, text)| sources.add(name, text));
    load(sources, Ok(d), p.map(Ok))
}

/// W0008: goals `(= (VAR ...) (x y theta))` that ask a pose variable for an exact pose. Poses
/// come from samplers, and a sampled pose equals a given literal with probability zero, so the
/// search can only spend its budget (unless the state already holds it).
fn pose_literal_goals(inst: &Instance) -> Vec<Diagnostic> {
    use c3c_model::{Cond, Term};
    let cx = c3c_task::ContractContext::new(&inst.problem.world, Options::default().mode);
    let holds = inst.goal_holds(&cx, &inst.init);
    let mut out = vec![];
    for (i, g) in inst.goal().iter().enumerate() {
        let Cond::Eq(a, b) = &g.cond else { continue };
        let (var, pose) = match (a, b) {
            (Term::Var(..), Term::Pose(p)) => (a, p),
            (Term::Pose(p), Term::Var(..)) => (b, p),
            _ => continue,
        };
        if holds.get(i).copied().unwrap_or(false) {
            continue;
        }
        let var_text = inst.term_text(var, &[]);
        let body = match var {
            Term::Var(_, args) if !args.is_empty() => inst.term_text(&args[0], &[]),
            _ => "BODY".to_string(),
        };
        let (x, y) = (pose.x, pose.y);
        out.push(
            Diagnostic::warning(
                codes::POSE_LITERAL_GOAL,
                format!(
                    "goal asks `{var_text}` for the exact pose ({x} {y} {}): poses come from samplers, and a sampled pose equals a given one with probability zero, so the search can only spend its budget",
                    pose.theta
                ),
                Label::new(g.span, "an exact pose"),
            )
            .with_help(format!(
                "ask for a place instead: a small region around ({x} {y}), e.g. `(region spot :on SUPPORT :polygon (({} {}) ({} {}) ({} {}) ({} {})))`, and the goal `(in-region {body} {var_text} spot)`; or declare a contract with provider `near` (`docs/language.md`) and ask for `{var_text}` within a distance of ({x} {y} 0)",
                x - 0.5, y - 0.5, x + 0.5, y - 0.5, x + 0.5, y + 0.5, x - 0.5, y + 0.5
            )),
        );
    }
    out
}

/// Lints that need the compiled instance: goals the relaxation cannot reach, goals asking for
/// an exact pose, and actions that can never apply.
pub fn instance_lints(inst: &Instance) -> Vec<Diagnostic> {
    let mut out = vec![];
    let relax = Relaxation::new(inst);
    let cx = c3c_task::ContractContext::new(&inst.problem.world, Options::default().mode);
    let holds = inst.goal_holds(&cx, &inst.init);
    for (i, why) in relax.explain_unreachable(inst, &holds) {
        let g = &inst.goal()[i];
        out.push(Diagnostic::error(codes::UNREACHABLE_GOAL, why, Label::new(g.span, "this goal cannot be reached")).with_note("found by relaxed reachability: discrete requirements and effects, heights and fixed footprints; no plan can exist"));
    }
    out.extend(pose_literal_goals(inst));
    let reachable = relax.reachable_actions(inst);
    let unreachable_pre = relax.unreachable_pre(inst);
    for (ai, a) in inst.domain.actions.iter().enumerate() {
        let groundings: Vec<usize> = (0..inst.actions.len())
            .filter(|g| inst.actions[*g].action == ai)
            .collect();
        if groundings.iter().any(|g| reachable[*g]) {
            continue;
        }
        // An action the world has no place for (no objects of its types, every grounding
        // impossible on static facts, or it needs the robot on or holding a body it can never
        // get to) is true but irrelevant in a general domain: not reported (E0300 says so when
        // the goal needs it). What is reported is a discrete requirement on a variable not bound
        // to the world that nothing can ever make true.
        let world_bound = |g: usize| inst.domain.variables[inst.vars[g].var].world.is_some();
        let logic: Vec<String> = groundings
            .iter()
            .filter_map(|g| {
                let ga = &inst.actions[*g];
                let missing = &unreachable_pre[*g];
                if missing.iter().any(|i| world_bound(ga.pre[*i].0)) {
                    return None;
                }
                let atoms: Vec<String> = missing
                    .iter()
                    .map(|i| {
                        let (v, val) = &ga.pre[*i];
                        format!("(= {} {})", inst.vars[*v].label, inst.value_text(val))
                    })
                    .collect();
                Some(if atoms.is_empty() {
                    ga.label.clone()
                } else {
                    format!("{} needs {}", ga.label, atoms.join(" and "))
                })
            })
            .collect();
        if logic.is_empty() {
            continue;
        }
        let shown: Vec<&str> = logic.iter().take(3).map(String::as_str).collect();
        let more = if logic.len() > 3 {
            format!(" and {} more", logic.len() - 3)
        } else {
            String::new()
        };
        let reason = format!(
            "its discrete requirements are never reachable from the initial state ({}{more})",
            shown.join("; ")
        );
        out.push(Diagnostic::warning(
            codes::NEVER_APPLICABLE,
            format!(
                "action `{}` can never apply in problem `{}`: {reason}",
                a.name, inst.problem.name
            ),
            Label::new(a.span, "never applicable"),
        ));
    }
    out
}

// ------------------------------------------------------------------------------- output

/// A planning run, for writing it.
pub struct PlanRun<'a> {
    pub inst: &'a Instance,
    pub opts: &'a Options,
    pub outcome: &'a Outcome,
    pub validation: &'a [String],
}

/// The contract mode as written in the formats.
pub fn contracts_doc(mode: Mode) -> format::Contracts {
    match mode {
        Mode::Global => format::Contracts::Global,
        Mode::Local => format::Contracts::Local,
    }
}

fn status_doc(status: Status) -> format::Status {
    match status {
        Status::Solved => format::Status::Solved,
        Status::Unsolved => format::Status::Unsolved,
        Status::Infeasible => format::Status::Infeasible,
    }
}

fn stats_doc(s: &Stats, plan_length: usize) -> format::Stats {
    let c = &s.contracts;
    format::Stats {
        contracts: format::ContractStats {
            freespace_cache_hits: c.freespace_cache_hits,
            freespace_computations: c.freespace_computations,
            per_provider: c
                .per_provider
                .iter()
                .map(|(k, n)| {
                    let count = format::Count {
                        calls: n.calls,
                        successes: n.successes,
                    };
                    (k.clone(), count)
                })
                .collect(),
            sweep_worlds: c.sweep_worlds,
        },
        generated: s.generated,
        lazy_rejections: s.lazy_rejections,
        node_expansions: s.node_expansions,
        plan_cost: s.plan_cost,
        plan_length,
        planning_time_s: s.planning_time_s,
        rounds: s.rounds,
        samples: s.samples,
        samples_per_key: s.samples_per_key,
        samplers: s
            .samplers
            .iter()
            .map(|(k, n)| {
                let count = format::SamplerCount {
                    calls: n.calls,
                    drawn: n.drawn,
                    returned: n.returned,
                    successes: n.successes,
                };
                (k.clone(), count)
            })
            .collect(),
        time_per_expansion_s: s.time_per_expansion_s,
    }
}

/// The run as a `c3c-plan/1` document.
pub fn plan_document(run: &PlanRun) -> format::Plan {
    let inst = run.inst;
    let steps = run
        .outcome
        .steps
        .iter()
        .map(|st| step_doc(inst, st))
        .collect();
    format::Plan {
        contracts: contracts_doc(run.opts.mode),
        domain: inst.domain.name.clone(),
        explanation: run
            .outcome
            .explanation
            .as_ref()
            .map(|e| crate::explain::document(inst, e)),
        format: <format::Plan as c3c_formats::Format>::FORMAT.into(),
        initial: state_doc(inst, &inst.init),
        problem: inst.problem.name.clone(),
        proof: run.outcome.proof.clone(),
        reason: run.outcome.reason.clone(),
        seed: run.opts.seed,
        stats: stats_doc(&run.outcome.stats, run.outcome.steps.len()),
        status: status_doc(run.outcome.status),
        steps,
        validated: run.outcome.status == Status::Solved && run.validation.is_empty(),
    }
}

fn fmt_value(inst: &Instance, v: &Value) -> String {
    inst.value_text(v)
}

/// The run as text, with the short summary of the explanation when it is unsolved.
pub fn plan_text(run: &PlanRun) -> String {
    plan_text_explained(run, false)
}

/// The run as text; an unsolved run's explanation in full with `full` (`--explain`), else its
/// short summary.
pub fn plan_text_explained(run: &PlanRun, full: bool) -> String {
    let inst = run.inst;
    let o = run.outcome;
    let mut out = String::new();
    let status = match o.status {
        Status::Solved => "solved",
        Status::Unsolved => "unsolved",
        Status::Infeasible => "infeasible",
    };
    let _ = writeln!(
        out,
        "; problem `{}` (domain `{}`), contracts {}, seed {}: {status}",
        inst.problem.name,
        inst.domain.name,
        run.opts.mode.name(),
        run.opts.seed
    );
    if let Some(r) = &o.reason {
        for line in r.lines() {
            let _ = writeln!(out, "; {line}");
        }
    }
    for st in &o.steps {
        let ga = &inst.actions[st.action];
        let a = &inst.domain.actions[ga.action];
        let args: Vec<String> = st.params.iter().map(|v| fmt_value(inst, v)).collect();
        if args.is_empty() {
            let _ = writeln!(out, "({})", a.name);
        } else {
            let _ = writeln!(out, "({} {})", a.name, args.join(" "));
        }
    }
    if let Some(e) = &o.explanation {
        out.push_str(&if full {
            crate::explain::full_text(inst, e)
        } else {
            crate::explain::summary_text(&crate::explain::document(inst, e))
        });
    }
    let s = &o.stats;
    if o.status == Status::Solved {
        let _ = writeln!(out, "; cost = {:.3} ({} steps)", s.plan_cost, o.steps.len());
    }
    let _ = writeln!(out, "; planning time: {:.3} ms", s.planning_time_s * 1e3);
    let _ = writeln!(out, "; node expansions: {} ({:.3} ms per expansion), {} successors generated, {} dropped by lazy contract checks", s.node_expansions, s.time_per_expansion_s * 1e3, s.generated, s.lazy_rejections);
    let _ = writeln!(
        out,
        "; samples drawn: {} ({} round(s), {} per sampler key at the end)",
        s.samples, s.rounds, s.samples_per_key
    );
    let checks: Vec<String> = s
        .contracts
        .per_provider
        .iter()
        .map(|(k, c)| format!("{k} {} ({} ok)", c.calls, c.successes))
        .collect();
    let _ = writeln!(
        out,
        "; contract checks: {}",
        if checks.is_empty() {
            "none".into()
        } else {
            checks.join(", ")
        }
    );
    let _ = writeln!(
        out,
        "; freespace computations: {} ({} cache hits)",
        s.contracts.freespace_computations, s.contracts.freespace_cache_hits
    );
    let samplers: Vec<String> = s
        .samplers
        .iter()
        .map(|(k, c)| {
            format!(
                "{k} {} calls ({} with samples, {} samples)",
                c.calls, c.successes, c.returned
            )
        })
        .collect();
    let _ = writeln!(
        out,
        "; samplers: {}",
        if samplers.is_empty() {
            "none".into()
        } else {
            samplers.join(", ")
        }
    );
    out
}

/// Compiles, plans and re-validates. Returns the outcome and the validation errors (empty if
/// valid). A plan that fails validation is reported as unsolved, never printed as solved.
pub fn plan(inst: &Instance, opts: &Options) -> (Outcome, Vec<String>) {
    let (outcome, errors, _, _) = plan_in(inst, opts, Caches::default(), Caches::default());
    (outcome, errors)
}

/// What a caller that plans one instance many times keeps besides the geometric caches (a warm
/// `crate::query::World`, per compiled problem): the answer of the proofs of no plan, per
/// contract mode the FF heuristic's relaxation and estimates, and the samplers' candidate
/// streams (replayed, see [`Streams`]). Each is a function of the instance (the mode, the
/// seed) alone, so a run with them plans exactly as a run without, with the same statistics.
#[derive(Default)]
pub struct Analysis {
    proofs: Option<Option<Outcome>>,
    heuristic: [Option<crate::planning::heuristic::FfParts>; 2],
    streams: Streams,
}

/// [`plan`] with the contracts' geometric caches given and returned, the planner's and the
/// validator's apart (a warm `crate::query::World` keeps both across queries; the validator
/// still decides every contract afresh).
pub fn plan_in(
    inst: &Instance,
    opts: &Options,
    caches: Caches,
    validator: Caches,
) -> (Outcome, Vec<String>, Caches, Caches) {
    plan_analysed(inst, opts, caches, validator, &mut Analysis::default())
}

/// [`plan_in`] with the [`Analysis`] of `inst` kept across runs.
pub fn plan_analysed(
    inst: &Instance,
    opts: &Options,
    caches: Caches,
    validator: Caches,
    analysis: &mut Analysis,
) -> (Outcome, Vec<String>, Caches, Caches) {
    // One clock for the proofs, the search and the re-validation: the caller's (the start of
    // the command) or now.
    let opts = &Options {
        clock: Some(opts.clock.unwrap_or_else(std::time::Instant::now)),
        ..opts.clone()
    };
    let deadline = opts.deadline(std::time::Instant::now());
    let complete = !deadline.passed() && inst.ungrounded_at_deadline == 0;
    // The relaxation the proofs build, handed to the heuristic (it is built once).
    let mut relax = None;
    // The proofs of no plan read the whole instance: never on one that grounding cut short.
    if complete {
        let proofs = match &analysis.proofs {
            Some(kept) => kept.clone(),
            None => {
                let found = crate::proofs::before_search_relaxed(inst, deadline, &mut relax);
                // An answer the deadline cut short is not the instance's own: not kept.
                if !deadline.passed() {
                    analysis.proofs = Some(found.clone());
                }
                found
            }
        };
        if let Some(outcome) = proofs {
            return (outcome, vec![], caches, validator);
        }
    }
    let world = &inst.problem.world;
    if complete {
        let slot = usize::from(opts.mode == Mode::Local);
        let ff = match analysis.heuristic[slot].take() {
            Some(parts) => Ff::from_parts(inst, parts),
            None => match relax {
                Some(relax) => Ff::with_relaxation(inst, relax),
                None => Ff::new(inst),
            },
        };
        let mut planner = Planner::with_heuristic(inst, opts, ff);
        // What the search learns refines the proofs (`docs/infeasibility.md`).
        planner.refiner = Some(&crate::proofs::Refiner);
        let streams = std::mem::take(&mut analysis.streams);
        planner.samplers = Samplers::with_streams(world, inst.registry, opts.seed, streams);
        planner.samplers.set_limit(opts.max_samples);
        let (solved, ff, streams) = solve_in(planner, opts, caches, validator);
        analysis.heuristic[slot] = Some(ff.into_parts());
        analysis.streams = streams;
        solved
    } else {
        // Grounding spent the budget (an incomplete instance is never searched): no
        // relaxation is built.
        solve_in(Planner::out_of_time(inst, opts), opts, caches, validator).0
    }
}

/// What [`solve_in`] returns: the outcome, the validation errors and both caches.
type Solved = (Outcome, Vec<String>, Caches, Caches);

/// Runs `planner` with the planner's geometric caches and re-validates its plan in the
/// validator's, within the deadline; returns the outcome, the validation errors and both
/// caches, with the planner's heuristic and its samplers' streams. A plan whose re-validation
/// the deadline cut short is not given: the outcome is `unsolved` (timeout), explained.
fn solve_in<H: Heuristic>(
    mut planner: Planner<'_, H>,
    opts: &Options,
    caches: Caches,
    validator: Caches,
) -> (Solved, H, Streams) {
    let inst = planner.inst;
    let world = planner.providers.world;
    planner.providers = ContractContext::with_caches(world, opts.mode, caches);
    let start = std::time::Instant::now();
    let mut outcome = planner.solve(opts);
    // A validator with nothing of its own yet (a cold run) finds the search's freespaces
    // instead of recomputing them; it still decides every contract afresh.
    let validator = if validator.is_empty() {
        planner.providers.geometry_caches()
    } else {
        validator
    };
    let vcx = ContractContext::with_caches(world, opts.mode, validator);
    let mut errors = vec![];
    if outcome.status == Status::Solved {
        let deadline = opts.deadline(start);
        match crate::validate::validate_plan_within(&vcx, inst, opts.mode, &outcome.steps, deadline)
        {
            Some(found) => errors = found,
            None => {
                let budget = crate::planning::Budget::Timeout {
                    limit_s: opts.timeout.map_or(0.0, |t| t.as_secs_f64()),
                    elapsed_s: opts.clock.unwrap_or(start).elapsed().as_secs_f64(),
                };
                outcome.reason = Some(format!(
                    "{}: a plan of {} step(s) was found, but the deadline passed before it was re-validated, so it is not given",
                    budget.reason(),
                    outcome.steps.len()
                ));
                outcome.steps.clear();
                outcome.status = Status::Unsolved;
                outcome.explanation = Some(planner.explain(vec![budget]));
            }
        }
        if !errors.is_empty() {
            // Never print a plan that failed re-validation.
            outcome.steps.clear();
            outcome.status = Status::Unsolved;
            outcome.reason = Some(format!(
                "the plan found failed re-validation (this is a bug in c3c): {}",
                errors.join("; ")
            ));
        }
    }
    let streams = planner.samplers.take_streams();
    let validator = vcx.into_caches();
    let (providers, heuristic) = planner.into_parts();
    (
        (outcome, errors, providers.into_caches(), validator),
        heuristic,
        streams,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::de::DeserializeOwned;
    use serde::Serialize;

    fn toy() -> Loaded {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../problems/toy.c3");
        let text = std::fs::read_to_string(path).expect("problems/toy.c3 is readable");
        load_text(
            (
                "domains/minitaur.c3",
                include_str!("../../../domains/minitaur.c3"),
            ),
            Some(("problems/toy.c3", &text)),
        )
    }

    /// A document reads back as itself, and it is written with sorted keys (as the formats
    /// always were): declaration order is alphabetical order.
    fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(doc: &T) {
        let text = serde_json::to_string_pretty(doc).expect("serializes");
        let back: T = serde_json::from_str(&text).expect("reads back");
        assert_eq!(&back, doc);
        let sorted = serde_json::to_value(doc).expect("to a value");
        assert_eq!(
            text,
            format!("{sorted:#}"),
            "fields not in alphabetical order"
        );
    }

    #[test]
    fn plan_world_and_diagnostics_documents_read_back() {
        let loaded = toy();
        let inst = loaded.instance().expect("toy compiles");
        let opts = Options {
            max_samples: Some(20_000),
            ..Options::default()
        };
        let (outcome, validation) = plan(&inst, &opts);
        assert_eq!(outcome.status, Status::Solved);
        let doc = plan_document(&PlanRun {
            inst: &inst,
            opts: &opts,
            outcome: &outcome,
            validation: &validation,
        });
        assert!(doc.validated && !doc.steps.is_empty());
        round_trip(&doc);
        let problem = loaded.problem.as_ref().expect("toy is checked");
        round_trip(&problem.world.to_document(&problem.name));

        let broken = load_text(("d.c3", "(define (domain d) (:types x - nothing))"), None);
        let diags = c3c_syntax::diagnostics::render_json(&broken.diagnostics, &broken.sources);
        assert!(diags.errors > 0 && diags.diagnostics[0].location.is_some());
        round_trip(&diags);
    }

    #[test]
    fn a_document_of_another_format_is_refused() {
        let loaded = toy();
        let problem = loaded.problem.as_ref().expect("toy is checked");
        let mut world =
            serde_json::to_value(problem.world.to_document(&problem.name)).expect("to a value");
        world["format"] = "c3c-plan/1".into();
        let err = serde_json::from_value::<c3c_formats::world::World>(world).expect_err("refused");
        assert!(err.to_string().contains("not `c3c-world/1`"), "{err}");
    }

    #[test]
    fn files_are_read_by_the_caller() {
        let mut sources = SourceMap::default();
        let d = sources.add("d.c3", include_str!("../../../domains/minitaur.c3"));
        let unreadable = Box::new(Diagnostic::global(codes::IO, "cannot read `p.c3`"));
        let loaded = load(sources, Ok(d), Some(Err(unreadable)));
        assert!(loaded.domain.is_some() && loaded.problem.is_none());
        assert_eq!(loaded.diagnostics.len(), 1);
        assert_eq!(loaded.diagnostics[0].code, codes::IO);
        assert_eq!(loaded.instance().err(), Some(InstanceError::Invalid));
    }
}

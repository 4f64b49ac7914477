//! Ties the phases together: load files, read, check, compile, lint, plan, and print results.
//! The command line (`main.rs`) only parses arguments and calls into here.

use crate::compile::relaxed::Relaxation;
use crate::compile::{Instance, State, Value};
use crate::diagnostics::{codes, Diagnostic, Label};
use crate::model::problem::{check_problem, Problem};
use crate::model::world::{ObjectKind, Role};
use crate::model::{check::check_domain, Domain};
use crate::planning::{Options, Outcome, Planner, Status};
use crate::syntax::ast::File;
use crate::syntax::{reader, SourceMap, Span};
use serde_json::{json, Map, Value as Json};
use std::fmt::Write as _;
use std::path::Path;

/// Everything known after loading and checking a domain and (optionally) a problem.
pub struct Loaded {
    pub sources: SourceMap,
    pub diagnostics: Vec<Diagnostic>,
    pub domain: Option<Domain>,
    pub problem: Option<Problem>,
}

impl Loaded {
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(|d| d.is_error())
    }
}

/// Largest input file accepted (bytes).
pub const MAX_FILE_SIZE: u64 = 256 * 1024 * 1024;

fn read_source(sources: &mut SourceMap, path: &Path) -> Result<usize, Box<Diagnostic>> {
    let name = path.display().to_string();
    let meta = std::fs::metadata(path).map_err(|e| {
        Box::new(Diagnostic::global(
            codes::IO,
            format!("cannot read `{name}`: {e}"),
        ))
    })?;
    if meta.is_dir() {
        return Err(Box::new(Diagnostic::global(
            codes::IO,
            format!("`{name}` is a directory, not a .c3 file"),
        )));
    }
    if meta.len() > MAX_FILE_SIZE {
        return Err(Box::new(Diagnostic::global(
            codes::IO,
            format!(
                "`{name}` is {} bytes, more than the {MAX_FILE_SIZE} bytes c3c reads",
                meta.len()
            ),
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| {
        Box::new(Diagnostic::global(
            codes::IO,
            format!("cannot read `{name}`: {e}"),
        ))
    })?;
    match String::from_utf8(bytes) {
        Ok(text) => Ok(sources.add(name, text)),
        Err(e) => {
            // Keep a lossy copy of the text so that the diagnostic can show where the bad byte is
            // (the prefix before it is valid UTF-8, so its offset is the same in the copy).
            let at = e.utf8_error().valid_up_to();
            let bytes = e.into_bytes();
            let byte = bytes.get(at).copied().unwrap_or(0);
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let id = sources.add(name.clone(), text);
            let end = sources.files[id].text[at..]
                .chars()
                .next()
                .map(|c| at + c.len_utf8())
                .unwrap_or(at);
            Err(Box::new(
                Diagnostic::error(
                    codes::IO,
                    format!(
                        "`{name}` is not UTF-8 text: invalid byte 0x{byte:02x} at byte offset {at}"
                    ),
                    Label::new(Span::new(id, at, end), "not UTF-8"),
                )
                .with_help("a .c3 file is plain text; is this a binary file?"),
            ))
        }
    }
}

fn read_as(
    sources: &mut SourceMap,
    path: &Path,
    want_domain: bool,
    diags: &mut Vec<Diagnostic>,
) -> Option<File> {
    let id = match read_source(sources, path) {
        Ok(id) => id,
        Err(d) => {
            diags.push(*d);
            return None;
        }
    };
    let text = sources.files[id].text.clone();
    match reader::read_file(id, &text) {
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
                            sources.files[id].name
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

/// Reads and checks a domain and, if given, a problem.
pub fn load(domain_path: &Path, problem_path: Option<&Path>) -> Loaded {
    let mut sources = SourceMap::default();
    let mut diagnostics = vec![];
    let dom_ast = read_as(&mut sources, domain_path, true, &mut diagnostics);
    let prob_ast = problem_path.and_then(|p| read_as(&mut sources, p, false, &mut diagnostics));
    let mut domain = None;
    if let Some(File::Domain(d)) = &dom_ast {
        let (m, diags) = check_domain(d, &crate::builtins::catalogue());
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
    Loaded {
        sources,
        diagnostics,
        domain,
        problem,
    }
}

/// Lints that need the compiled instance: goals the relaxation cannot reach and actions that
/// can never apply.
pub fn instance_lints(inst: &Instance) -> Vec<Diagnostic> {
    let mut out = vec![];
    let relax = Relaxation::new(inst);
    let cx = crate::compile::ContractContext::new(&inst.problem.world, Options::default().mode);
    let holds = inst.goal_holds(&cx, &inst.init);
    for (i, why) in relax.explain_unreachable(inst, &holds) {
        let g = &inst.goal()[i];
        out.push(Diagnostic::error(codes::UNREACHABLE_GOAL, why, Label::new(g.span, "this goal cannot be reached")).with_note("found by relaxed reachability: discrete requirements and effects, heights and fixed footprints; no plan can exist"));
    }
    let reachable = relax.reachable_actions(inst);
    for (ai, a) in inst.domain.actions.iter().enumerate() {
        let groundings: Vec<usize> = (0..inst.actions.len())
            .filter(|g| inst.actions[*g].action == ai)
            .collect();
        if groundings.iter().any(|g| reachable[*g]) {
            continue;
        }
        let reason = if groundings.is_empty() {
            let pruned: Vec<String> = inst
                .pruned
                .iter()
                .filter(|p| p.action == ai)
                .take(3)
                .map(|p| format!("{}: {}", p.label, p.reason))
                .collect();
            if pruned.is_empty() {
                "no objects of the problem fit its parameters".to_string()
            } else {
                format!("every grounding is impossible ({})", pruned.join("; "))
            }
        } else {
            "its discrete requirements are never reachable from the initial state".to_string()
        };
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

fn pose_json(p: &crate::geometry::Pose) -> Json {
    // On the planner's own 1e-9 grid, so that rigid pushes stay rigid to within 1e-9.
    let r = |x: f64| (x * 1e9).round() / 1e9;
    json!([r(p.x), r(p.y), r(p.theta)])
}

fn value_json(inst: &Instance, v: &Value) -> Json {
    match v {
        Value::Unset | Value::None => Json::Null,
        Value::Obj(o) => json!(inst.problem.objects[*o].0),
        Value::Pose(p) => pose_json(p),
        Value::Real(r) => json!(r),
    }
}

/// A state as `{"robot": {...}, "bodies": {...}, "variables": {...}}`.
pub fn state_json(inst: &Instance, s: &State) -> Json {
    let w = &inst.problem.world;
    let cfg = inst.config(s);
    let mut bodies = Map::new();
    for (b, body) in w.bodies.iter().enumerate() {
        if body.role == Role::Movable {
            bodies.insert(body.name.clone(), json!({"pose": pose_json(&cfg.poses[b]), "on": cfg.on[b].map(|x| w.bodies[x].name.clone())}));
        }
    }
    let mut vars = Map::new();
    for (g, gv) in inst.vars.iter().enumerate() {
        if inst.domain.variables[gv.var].world.is_none() {
            vars.insert(gv.label.clone(), value_json(inst, &s.0[g]));
        }
    }
    json!({
        "robot": {"pose": pose_json(&cfg.robot), "on": w.bodies[cfg.robot_on].name, "holding": cfg.holding.map(|h| w.bodies[h].name.clone())},
        "bodies": bodies,
        "variables": vars,
    })
}

pub struct PlanRun<'a> {
    pub inst: &'a Instance,
    pub opts: &'a Options,
    pub outcome: &'a Outcome,
    pub validation: &'a [String],
}

pub fn plan_json(run: &PlanRun) -> Json {
    let inst = run.inst;
    let steps: Vec<Json> = run
        .outcome
        .steps
        .iter()
        .map(|st| {
            let ga = &inst.actions[st.action];
            let a = &inst.domain.actions[ga.action];
            let mut args = Map::new();
            for (p, v) in a.params.iter().zip(&st.params) {
                args.insert(p.name.clone(), value_json(inst, v));
            }
            json!({"action": a.name, "args": args, "cost": st.cost, "state": state_json(inst, &st.state)})
        })
        .collect();
    let mut stats = serde_json::to_value(&run.outcome.stats).unwrap_or(Json::Null);
    if let Some(m) = stats.as_object_mut() {
        m.insert("plan_length".into(), json!(run.outcome.steps.len()));
    }
    json!({
        "format": "c3c-plan/1",
        "status": run.outcome.status,
        "reason": run.outcome.reason,
        "domain": inst.domain.name,
        "problem": inst.problem.name,
        "contracts": run.opts.mode.name(),
        "seed": run.opts.seed,
        "validated": run.outcome.status == Status::Solved && run.validation.is_empty(),
        "stats": stats,
        "initial": state_json(inst, &inst.init),
        "steps": steps,
    })
}

fn fmt_value(inst: &Instance, v: &Value) -> String {
    inst.value_text(v)
}

pub fn plan_text(run: &PlanRun) -> String {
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
    let mut planner = Planner::new(inst, opts);
    let mut outcome = planner.solve(opts);
    let mut errors = vec![];
    if outcome.status == Status::Solved {
        errors = crate::validate::validate_plan(inst, opts.mode, &outcome.steps);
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
    (outcome, errors)
}

/// The world of a problem, as `c3c-world/1`.
pub fn world_json(p: &Problem) -> Json {
    p.world.to_json(&p.name)
}

/// Names of objects by kind, for messages.
pub fn object_kind_name(inst: &Instance, o: usize) -> &'static str {
    match inst.problem.world.object_kind(o) {
        Some(ObjectKind::Robot) => "robot",
        Some(ObjectKind::Body(_)) => "body",
        Some(ObjectKind::Region(_)) => "region",
        None => "?",
    }
}

/// A span-less placeholder for diagnostics about whole runs.
pub fn no_span() -> Span {
    Span::default()
}

//! `c3c._c3c`: the native module of the Python package. The Python side (`python/c3c/`) wraps
//! these functions in typed classes; documents cross as JSON text through the `c3c-formats`
//! serde types, so `Plan.to_json()` is exactly `c3c-plan/1`.
//!
//! Planning and execution run with the GIL released. The module's functions run on a worker
//! thread while the calling thread waits in slices of 50 ms and checks for signals between
//! them, so Ctrl-C (a `KeyboardInterrupt`) sets the planner's cancel flag, waits for the search
//! to stop at its next expansion, and raises. A `World` answers on the caller's own thread (a
//! hand-over to another thread costs about 50 µs, as much as a warm query): the search asks for
//! signals itself, at most every 50 ms (`planning::Options::interrupt`), and a world is guarded
//! by a mutex, so queries from several Python threads take turns.

use c3c::driver::{self, InstanceError};
use c3c::execution::executive::RunOptions;
use c3c::execution::replan::Source;
use c3c::execution::{sensor::RangeSensor, session};
use c3c::geometry::{Point, Pose};
use c3c::planning::Options;
use c3c::query::{Query, QueryError, World as WarmWorld};
use c3c::syntax::diagnostics::{render_human, render_json, Diagnostic};
use c3c::{formats, render, validate};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

create_exception!(
    _c3c,
    DiagnosticError,
    PyException,
    "Errors in a domain or a problem, with the `c3c-diagnostics/1` document (`document`) and its \
     list of diagnostics (`diagnostics`)."
);

/// A document of diagnostics as a Python exception: message the rendered text, `document` and
/// `diagnostics` the `c3c-diagnostics/1` document read back by `json.loads`.
fn diagnostic_error(py: Python<'_>, doc: &formats::diagnostics::Diagnostics, text: &str) -> PyErr {
    let make = || -> PyResult<PyErr> {
        let json = serde_json::to_string(doc)
            .map_err(|e| PyRuntimeError::new_err(format!("internal error: {e}")))?;
        let value = py.import("json")?.call_method1("loads", (json,))?;
        let err = DiagnosticError::new_err(text.trim_end().to_string());
        let exc = err.value(py);
        exc.setattr("document", &value)?;
        exc.setattr("diagnostics", value.get_item("diagnostics")?)?;
        Ok(err)
    };
    make().unwrap_or_else(|e| e)
}

fn query_error(py: Python<'_>, e: QueryError) -> PyErr {
    match e {
        QueryError::Invalid { diagnostics, text } => diagnostic_error(py, &diagnostics, &text),
        QueryError::Unknown(m) => PyValueError::new_err(m),
        QueryError::Internal(m) => PyRuntimeError::new_err(format!("internal error: {m}")),
    }
}

/// Runs `f` on a new thread with the GIL released, checking for signals while it runs; on a
/// `KeyboardInterrupt`, sets `cancel`, waits for `f` to return and raises.
fn blocking<T: Send + 'static>(
    py: Python<'_>,
    cancel: &Arc<AtomicBool>,
    f: impl FnOnce() -> T + Send + 'static,
) -> PyResult<T> {
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name("c3c".into())
        .spawn(move || {
            let _ = tx.send(f());
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start a thread: {e}")))?;
    wait(py, cancel, rx)
}

fn wait<T: Send>(py: Python<'_>, cancel: &Arc<AtomicBool>, rx: mpsc::Receiver<T>) -> PyResult<T> {
    let mut rx = rx;
    loop {
        let (back, got) = py.detach(move || {
            let got = rx.recv_timeout(Duration::from_millis(50));
            (rx, got)
        });
        rx = back;
        match got {
            Ok(v) => return Ok(v),
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Err(e) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    // The search stops at its next expansion; the worker's state stays whole.
                    let _ = py.detach(move || rx.recv());
                    return Err(e);
                }
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "internal error: the planning thread stopped (this is a bug in c3c)",
                ))
            }
        }
    }
}

fn mode(contracts: &str) -> PyResult<c3c::contracts::Mode> {
    match contracts {
        "global" => Ok(c3c::contracts::Mode::Global),
        "local" => Ok(c3c::contracts::Mode::Local),
        other => Err(PyValueError::new_err(format!(
            "contracts must be \"global\" or \"local\", not {other:?}"
        ))),
    }
}

/// Planner options from the Python arguments (checked as `c3c plan` checks its flags).
#[allow(clippy::too_many_arguments)]
fn options(
    contracts: &str,
    seed: u64,
    timeout: Option<f64>,
    max_samples: Option<u64>,
    initial_samples: usize,
    weight: f64,
    cancel: &Arc<AtomicBool>,
) -> PyResult<Options> {
    if let Some(t) = timeout {
        if !(t.is_finite() && t > 0.0) {
            return Err(PyValueError::new_err("timeout must be positive (seconds)"));
        }
    }
    if !(weight.is_finite() && weight >= 0.0) || initial_samples == 0 {
        return Err(PyValueError::new_err(
            "weight must be non-negative and initial_samples at least 1",
        ));
    }
    Ok(Options {
        mode: mode(contracts)?,
        seed,
        timeout: timeout.map(Duration::from_secs_f64),
        max_samples,
        initial_samples,
        weight,
        cancel: Some(cancel.clone()),
        ..Options::default()
    })
}

fn pose(p: (f64, f64, Option<f64>)) -> PyResult<Pose> {
    let (x, y, t) = (p.0, p.1, p.2.unwrap_or(0.0));
    if !(x.is_finite() && y.is_finite() && t.is_finite()) {
        return Err(PyValueError::new_err(
            "a pose is (x, y) or (x, y, theta), finite numbers",
        ));
    }
    Ok(Pose::new(x, y, t))
}

type Text = (String, String);

/// The answer of a plan or a query, made without the GIL: the plan text, the problem text
/// planned on, and the plan document (whose status and steps also cross as Python values, so
/// that a caller reads them without the document; its JSON is written when asked for).
struct Answered {
    text: String,
    problem_text: String,
    plan: formats::plan::Plan,
}

/// A plan's `c3c-plan/1` document, held natively until its JSON is asked for.
#[pyclass(module = "c3c._c3c", name = "PlanDocument", frozen)]
struct PlanDocument {
    doc: formats::plan::Plan,
}

#[pymethods]
impl PlanDocument {
    /// The document as `c3c plan --format json` writes it.
    fn json(&self) -> PyResult<String> {
        c3c::bench::json_text(&self.doc).map_err(|e| {
            PyRuntimeError::new_err(format!("internal error: the plan cannot be written: {e}"))
        })
    }
}

/// An answer as Python sees it: (document, plan text, problem text, status, steps), each step
/// `(action, {parameter: value}, cost)` with values as `Plan.to_json()` gives them read back
/// by `json.loads` (poses as tuples).
type Planned = (
    PlanDocument,
    String,
    String,
    &'static str,
    Vec<(String, Py<PyDict>, f64)>,
);

fn answer(a: c3c::query::Answer) -> Result<Answered, QueryError> {
    if !a.validation.is_empty() {
        return Err(QueryError::Internal(format!(
            "the plan found failed re-validation (this is a bug in c3c): {}",
            a.validation.join("; ")
        )));
    }
    Ok(Answered {
        text: a.text,
        problem_text: a.problem_text,
        plan: a.plan,
    })
}

fn planned(py: Python<'_>, a: Answered) -> PyResult<Planned> {
    use formats::plan::{Status, Value};
    let status = match a.plan.status {
        Status::Solved => "solved",
        Status::Unsolved => "unsolved",
        Status::Infeasible => "infeasible",
    };
    let mut steps = Vec::with_capacity(a.plan.steps.len());
    for st in &a.plan.steps {
        let args = PyDict::new(py);
        for (name, v) in &st.args {
            match v {
                Some(Value::Object(o)) => args.set_item(name, o)?,
                Some(Value::Pose([x, y, t])) => args.set_item(name, (*x, *y, *t))?,
                Some(Value::Real(r)) => args.set_item(name, *r)?,
                None => args.set_item(name, py.None())?,
            }
        }
        steps.push((st.action.clone(), args.unbind(), st.cost));
    }
    let doc = PlanDocument { doc: a.plan };
    Ok((doc, a.text, a.problem_text, status, steps))
}

/// Checks a domain (and a problem): the `c3c-diagnostics/1` JSON of every diagnostic, the
/// instance lints included (what `c3c lint --format json` reports).
#[pyfunction]
#[pyo3(signature = (domain, problem=None))]
fn lint(py: Python<'_>, domain: Text, problem: Option<Text>) -> PyResult<String> {
    let cancel = Arc::new(AtomicBool::new(false));
    let doc = blocking(py, &cancel, move || {
        let mut loaded = driver::load_text(
            (&domain.0, &domain.1),
            problem.as_ref().map(|p| (p.0.as_str(), p.1.as_str())),
        );
        if let Ok(inst) = loaded.instance() {
            let more = driver::instance_lints(&inst);
            loaded.diagnostics.extend(more);
        }
        render_json(&loaded.diagnostics, &loaded.sources)
    })?;
    serde_json::to_string(&doc).map_err(|e| PyRuntimeError::new_err(format!("internal error: {e}")))
}

/// Reads and checks a domain (and a problem); raises `DiagnosticError` on errors.
#[pyfunction]
#[pyo3(signature = (domain, problem=None))]
fn check(py: Python<'_>, domain: Text, problem: Option<Text>) -> PyResult<()> {
    let cancel = Arc::new(AtomicBool::new(false));
    let wants_problem = problem.is_some();
    let errors = blocking(py, &cancel, move || {
        let loaded = driver::load_text(
            (&domain.0, &domain.1),
            problem.as_ref().map(|p| (p.0.as_str(), p.1.as_str())),
        );
        let errs: Vec<Diagnostic> = loaded
            .diagnostics
            .iter()
            .filter(|d| d.is_error())
            .cloned()
            .collect();
        if errs.is_empty() {
            if wants_problem {
                if let Err(InstanceError::Internal(e)) = loaded.instance() {
                    return Err(Err(e.to_string()));
                }
            }
            return Ok(());
        }
        Err(Ok((
            render_json(&errs, &loaded.sources),
            render_human(&errs, &loaded.sources, false),
        )))
    })?;
    match errors {
        Ok(()) => Ok(()),
        Err(Ok((doc, text))) => Err(diagnostic_error(py, &doc, &text)),
        Err(Err(m)) => Err(PyRuntimeError::new_err(format!("internal error: {m}"))),
    }
}

/// Plans a problem (what `c3c plan` does): the plan's JSON and text, and the problem text.
#[pyfunction]
#[pyo3(signature = (domain, problem, contracts="global", seed=0, timeout=None, max_samples=None, initial_samples=16, weight=2.0))]
#[allow(clippy::too_many_arguments)]
fn plan(
    py: Python<'_>,
    domain: Text,
    problem: Text,
    contracts: &str,
    seed: u64,
    timeout: Option<f64>,
    max_samples: Option<u64>,
    initial_samples: usize,
    weight: f64,
) -> PyResult<Planned> {
    let cancel = Arc::new(AtomicBool::new(false));
    let opts = options(
        contracts,
        seed,
        timeout,
        max_samples,
        initial_samples,
        weight,
        &cancel,
    )?;
    let r = blocking(py, &cancel, move || {
        let mut w = WarmWorld::new((&domain.0, &domain.1), (&problem.0, &problem.1))?;
        answer(w.query(&Query::default(), &opts)?)
    })?;
    planned(py, r.map_err(|e| query_error(py, e))?)
}

/// Renders the world (and a `c3c-plan/1` plan) as SVG.
#[pyfunction]
#[pyo3(signature = (domain, problem, plan=None, contracts=None, final_state=false))]
fn render_svg(
    py: Python<'_>,
    domain: Text,
    problem: Text,
    plan: Option<String>,
    contracts: Option<String>,
    final_state: bool,
) -> PyResult<String> {
    let cancel = Arc::new(AtomicBool::new(false));
    let contracts = contracts.as_deref().map(mode).transpose()?;
    let r = blocking(py, &cancel, move || {
        let w = WarmWorld::new((&domain.0, &domain.1), (&problem.0, &problem.1))?;
        let plan = plan
            .map(|t| render::read_plan("plan", &t))
            .transpose()
            .map_err(QueryError::Unknown)?;
        let opts = render::RenderOptions {
            contracts,
            final_state: final_state && plan.is_some(),
            ..Default::default()
        };
        render::render_svg(w.instance(), plan.as_ref(), &opts).map_err(QueryError::Unknown)
    })?;
    r.map_err(|e| query_error(py, e))
}

/// Validates a plan (its `c3c-plan/1` JSON or its text form) against a problem, as
/// `c3c validate` does: (valid, the first failure or the summary, diagnostics JSON).
#[pyfunction]
#[pyo3(signature = (domain, problem, plan, contracts=None))]
fn validate_plan(
    py: Python<'_>,
    domain: Text,
    problem: Text,
    plan: String,
    contracts: Option<String>,
) -> PyResult<(bool, String, String)> {
    let cancel = Arc::new(AtomicBool::new(false));
    let contracts = contracts.as_deref().map(mode).transpose()?;
    let r = blocking(py, &cancel, move || {
        let loaded = driver::load_text((&domain.0, &domain.1), Some((&problem.0, &problem.1)));
        let inst = match loaded.instance() {
            Ok(i) => i,
            Err(InstanceError::Internal(e)) => return Err(QueryError::Internal(e.to_string())),
            Err(_) => {
                let errs: Vec<Diagnostic> = loaded
                    .diagnostics
                    .iter()
                    .filter(|d| d.is_error())
                    .cloned()
                    .collect();
                return Err(QueryError::Invalid {
                    diagnostics: render_json(&errs, &loaded.sources),
                    text: render_human(&errs, &loaded.sources, false),
                });
            }
        };
        let show = |failures: &[validate::Failure]| {
            let diags: Vec<_> = failures
                .iter()
                .filter_map(validate::report::diagnostic)
                .collect();
            serde_json::to_string(&render_json(&diags, &loaded.sources)).unwrap_or_default()
        };
        let read = match validate::read::read_plan(&inst, "plan", &plan) {
            Ok(p) => p,
            Err(validate::read::ReadError::Input(m)) => return Err(QueryError::Unknown(m)),
            Err(validate::read::ReadError::Invalid(f)) => {
                return Ok((false, f.to_string(), show(std::slice::from_ref(&f))))
            }
        };
        let mode = contracts
            .or(read.mode)
            .unwrap_or(c3c::contracts::Mode::Global);
        let recorded = |i: usize, s: &c3c::compile::State| {
            read.recorded
                .get(i)
                .and_then(|doc| validate::read::state_difference(&inst, doc, s))
        };
        let replay = validate::replay(&inst, mode, &read.steps, &recorded);
        if replay.is_valid() {
            let n = read.steps.len();
            return Ok((
                true,
                format!(
                    "valid: {n} step{} replayed with contracts {}",
                    if n == 1 { "" } else { "s" },
                    mode.name()
                ),
                show(&[]),
            ));
        }
        Ok((
            false,
            format!(
                "invalid (contracts {}): {} ({} steps before it valid)",
                mode.name(),
                replay.failures[0],
                replay.steps_ok
            ),
            show(&replay.failures),
        ))
    })?;
    r.map_err(|e| query_error(py, e))
}

/// Plans and executes on the simulated Minitaur (what `c3c run` does): the `c3c-run/1` trace
/// JSON and the run's summary text. `unknown`: none, a number of random cylinders, or a
/// `c3c-unknown/1` document.
#[pyfunction]
#[pyo3(signature = (domain, problem, contracts="global", unknown_random=None, unknown_json=None, seed=0, timeout=60.0, max_samples=None))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    domain: Text,
    problem: Text,
    contracts: &str,
    unknown_random: Option<usize>,
    unknown_json: Option<String>,
    seed: u64,
    timeout: f64,
    max_samples: Option<u64>,
) -> PyResult<(String, String)> {
    if !(timeout.is_finite() && timeout > 0.0) {
        return Err(PyValueError::new_err("timeout must be positive (seconds)"));
    }
    let opts = RunOptions {
        mode: mode(contracts)?,
        seed,
        plan_timeout: Duration::from_secs_f64(timeout),
        plan_max_samples: max_samples,
        ..RunOptions::default()
    };
    let cancel = Arc::new(AtomicBool::new(false));
    let r = blocking(
        py,
        &cancel,
        move || -> Result<(String, String), QueryError> {
            // Checked first, so that errors come as diagnostics.
            WarmWorld::new((&domain.0, &domain.1), (&problem.0, &problem.1))?;
            let prepared = session::prepare(Source {
                domain_name: domain.0,
                domain_text: domain.1,
                problem_name: problem.0,
                problem_text: problem.1,
            })
            .map_err(QueryError::Internal)?;
            let from = match (unknown_json, unknown_random) {
                (Some(text), _) => session::UnknownSource::File {
                    name: "unknown".into(),
                    text,
                },
                (None, Some(n)) => session::UnknownSource::Random(n),
                (None, None) => session::UnknownSource::None,
            };
            let unknown =
                session::unknown_obstacles(&prepared, &from, seed).map_err(QueryError::Unknown)?;
            let sensor = RangeSensor {
                rays: 64,
                range: 3.0,
                noise_sd: 0.01,
            };
            let s = session::run(&prepared, unknown, sensor, &opts);
            let json = s
                .trace
                .to_json()
                .map_err(|e| QueryError::Internal(format!("the trace cannot be written: {e}")))?;
            Ok((json, session::summary_text(&prepared, &s, &opts)))
        },
    )?;
    r.map_err(|e| query_error(py, e))
}

/// What [`trace_frames`] returns.
type Frames = (String, Vec<(f64, f64)>, Vec<f64>, Vec<f64>, f64);

/// A run's picture and what an animation needs: (SVG of the world with the run drawn over it,
/// page positions (x, y) of the samples, their headings, times, the robot's radius in pixels).
#[pyfunction]
fn trace_frames(py: Python<'_>, domain: Text, problem: Text, trace: String) -> PyResult<Frames> {
    let cancel = Arc::new(AtomicBool::new(false));
    let r = blocking(py, &cancel, move || {
        let w = WarmWorld::new((&domain.0, &domain.1), (&problem.0, &problem.1))?;
        let trace = formats::run::RunTrace::from_json(&trace).map_err(QueryError::Unknown)?;
        let opts = render::RenderOptions {
            contracts: Some(mode(&trace.run.contracts).unwrap_or(c3c::contracts::Mode::Global)),
            overlay: Some(render::overlay::overlay_of(&trace)),
            ..Default::default()
        };
        let svg = render::render_svg(w.instance(), None, &opts).map_err(QueryError::Unknown)?;
        let pts: Vec<Point> = trace.samples.iter().map(|s| [s.x, s.y]).collect();
        let page =
            render::page_points(w.instance(), None, &opts, &pts).map_err(QueryError::Unknown)?;
        let scale = render::page_scale(w.instance(), None, &opts).map_err(QueryError::Unknown)?;
        let radius = scale * w.instance().problem.world.robot.radius;
        let headings = trace.samples.iter().map(|s| s.theta).collect();
        let times = trace.samples.iter().map(|s| s.t).collect();
        Ok((svg, page, headings, times, radius))
    })?;
    r.map_err(|e| query_error(py, e))
}

/// A world kept warm (see `c3c_search::query`), answering on its caller's thread.
#[pyclass(module = "c3c._c3c", name = "World")]
struct World {
    world: Mutex<WarmWorld>,
}

impl World {
    /// The world, locked (a query that panicked left it whole: every change goes through the
    /// checker before it replaces the world, so a poisoned lock is still a valid world).
    fn lock(&self) -> MutexGuard<'_, WarmWorld> {
        self.world.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn edit(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut WarmWorld) -> Result<(), QueryError> + Send,
    ) -> PyResult<()> {
        py.detach(|| f(&mut self.lock()))
            .map_err(|e| query_error(py, e))
    }
}

/// An interrupt check for a search run on this thread with the GIL released: at most every
/// 50 ms it takes the GIL and runs Python's signal handlers; a handler's exception (Ctrl-C's
/// `KeyboardInterrupt`) stops the search and is kept in `raised`, to be raised once it stopped.
fn signal_check(raised: &Arc<Mutex<Option<PyErr>>>) -> c3c::planning::Interrupt {
    let raised = raised.clone();
    let last = Mutex::new(Instant::now());
    c3c::planning::Interrupt(Arc::new(move || {
        let mut at = last.lock().unwrap_or_else(|e| e.into_inner());
        if at.elapsed() < Duration::from_millis(50) {
            return false;
        }
        *at = Instant::now();
        Python::attach(|py| match py.check_signals() {
            Ok(()) => false,
            Err(e) => {
                *raised.lock().unwrap_or_else(|e| e.into_inner()) = Some(e);
                true
            }
        })
    }))
}

#[pymethods]
impl World {
    #[new]
    fn new(py: Python<'_>, domain: Text, problem: Text) -> PyResult<World> {
        let w = py
            .detach(|| WarmWorld::new((&domain.0, &domain.1), (&problem.0, &problem.1)))
            .map_err(|e| query_error(py, e))?;
        Ok(World {
            world: Mutex::new(w),
        })
    }

    /// Plans a query with the warm caches: (plan JSON, plan text, problem text).
    #[pyo3(signature = (start=None, goal=None, contracts="global", seed=0, timeout=None, max_samples=None, initial_samples=16, weight=2.0))]
    #[allow(clippy::too_many_arguments)]
    fn query(
        &self,
        py: Python<'_>,
        start: Option<(f64, f64, Option<f64>)>,
        goal: Option<String>,
        contracts: &str,
        seed: u64,
        timeout: Option<f64>,
        max_samples: Option<u64>,
        initial_samples: usize,
        weight: f64,
    ) -> PyResult<Planned> {
        let cancel = Arc::new(AtomicBool::new(false));
        let opts = options(
            contracts,
            seed,
            timeout,
            max_samples,
            initial_samples,
            weight,
            &cancel,
        )?;
        let q = Query {
            start: start.map(pose).transpose()?,
            goal,
        };
        let raised = Arc::new(Mutex::new(None));
        let opts = Options {
            interrupt: Some(signal_check(&raised)),
            ..opts
        };
        let r = py.detach(|| answer(self.lock().query(&q, &opts)?));
        if let Some(e) = raised.lock().unwrap_or_else(|e| e.into_inner()).take() {
            return Err(e);
        }
        planned(py, r.map_err(|e| query_error(py, e))?)
    }

    /// Moves a world entry to a pose (checked; on an error the world is unchanged).
    fn set_pose(
        &self,
        py: Python<'_>,
        name: String,
        pose: (f64, f64, Option<f64>),
    ) -> PyResult<()> {
        let p = self::pose(pose)?;
        self.edit(py, move |w| w.set_pose(&name, p))
    }

    /// Adds a world entry given as `.c3` text.
    fn add_entry(&self, py: Python<'_>, entry: String) -> PyResult<()> {
        self.edit(py, move |w| w.add_entry(&entry))
    }

    /// Removes a world entry.
    fn remove_entry(&self, py: Python<'_>, name: String) -> PyResult<()> {
        self.edit(py, move |w| w.remove_entry(&name))
    }

    /// The problem's current text.
    fn problem_text(&self) -> String {
        self.lock().problem_text().to_string()
    }

    /// Freespace decompositions and sweep worlds held in the caches.
    fn cached(&self) -> usize {
        self.lock().cached()
    }

    /// SVG of the world (its current state).
    #[pyo3(signature = (contracts=None))]
    fn render(&self, py: Python<'_>, contracts: Option<String>) -> PyResult<String> {
        let contracts = contracts.as_deref().map(mode).transpose()?;
        let r = py.detach(|| {
            let opts = render::RenderOptions {
                contracts,
                ..Default::default()
            };
            render::render_svg(self.lock().instance(), None, &opts)
        });
        r.map_err(PyValueError::new_err)
    }
}

#[pymodule]
fn _c3c(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DiagnosticError", m.py().get_type::<DiagnosticError>())?;
    m.add("MINITAUR_DOMAIN", c3c::MINITAUR_DOMAIN)?;
    m.add("PLAN_FORMAT", "c3c-plan/1")?;
    m.add_class::<World>()?;
    m.add_class::<PlanDocument>()?;
    m.add_function(wrap_pyfunction!(lint, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(render_svg, m)?)?;
    m.add_function(wrap_pyfunction!(validate_plan, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(trace_frames, m)?)?;
    Ok(())
}

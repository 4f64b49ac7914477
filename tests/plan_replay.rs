//! End to end: plan every `minitaur` problem of `problems/` with the `c3c` binary, in both
//! contract modes and with several seeds, and replay each plan with the independent validator
//! in the `c3c-replay` crate (`crates/c3c-replay`) against the world printed by `c3c world`.
//!
//! The planner is being tuned, so nothing here depends on a particular plan: only on the plan
//! being solved, valid, reaching the goal and (for the toy problem) having the shape the problem
//! forces: move the cart, then jump twice (ground → cart → goal).

mod support;

use c3c_replay::{self as replay, Pose};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const DOMAIN: &str = "domains/minitaur.c3";
const MODES: [&str; 2] = ["global", "local"];
/// Seeds per problem and mode; `C3C_TEST_SEEDS=0..50` (or `=4,8,15`) runs others.
const SEEDS: [u64; 3] = [0, 1, 2];
/// The sample budget of every plan: deterministic, unlike a time limit. The default seeds draw
/// at most about 20,000 samples (toy, local contracts, seed 2); the planner's default 60 s
/// limit stays only as a guard against a hang.
const MAX_SAMPLES: &str = "100000";
/// (file name in `problems/`, contract mode or `*`) too slow for the default test profile: in
/// the debug profile, local contracts take 4-35 s a seed on doorways-5-7 and often time out
/// on known-20 (global: under 0.5 s). `C3C_TEST_SLOW=1` runs them too.
const SLOW: &[(&str, &str)] = &[("known-20.c3", "local"), ("doorways-5-7.c3", "local")];

fn is_slow(problem: &Path, mode: &str) -> bool {
    let name = problem.file_name().and_then(|n| n.to_str()).unwrap_or("");
    std::env::var_os("C3C_TEST_SLOW").is_none()
        && SLOW
            .iter()
            .any(|(f, m)| *f == name && (*m == mode || *m == "*"))
}
/// Poses in `c3c-plan/1` are printed rounded to 6 decimals, so a body pushed rigidly can appear
/// to shift in the robot frame by a few 1e-6, more than the validator's `TOL` (1e-6). Replays
/// here excuse such "does not move rigidly" reports when the shift is below this; the test
/// `strict_replay_push_rigidity` exposes the mismatch itself.
const ROUNDING_TOL: f64 = 1e-5;

// ------------------------------------------------------------------------------- running c3c

/// Runs `c3c ARGS` and returns (exit code, stdout, stderr).
fn c3c(args: &[&str]) -> (Option<i32>, String, String) {
    let out = support::run::c3c_output(args);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// Plans `problem` with `--format json`; `Err` describes a failed run.
fn plan(problem: &Path, mode: &str, seed: u64) -> Result<Value, String> {
    let seed_s = seed.to_string();
    let args = [
        "plan",
        DOMAIN,
        path_str(problem),
        "--contracts",
        mode,
        "--seed",
        &seed_s,
        "--format",
        "json",
        "--max-samples",
        MAX_SAMPLES,
    ];
    let (code, stdout, stderr) = c3c(&args);
    let what = format!("`c3c {}`", args.join(" "));
    let json: Value = serde_json::from_str(&stdout).map_err(|e| {
        format!("{what}: stdout is not JSON ({e}); exit {code:?}; stderr:\n{stderr}")
    })?;
    if code != Some(0) || json["status"] != "solved" {
        return Err(format!(
            "{what}: exit {code:?}, status {}, reason {}; stderr:\n{stderr}",
            json["status"], json["reason"]
        ));
    }
    Ok(json)
}

/// `c3c world PROBLEM` (the domain found from the problem's `(:domain NAME)`).
fn world(problem: &Path) -> Value {
    let (code, stdout, stderr) = c3c(&["world", path_str(problem)]);
    assert_eq!(
        code,
        Some(0),
        "c3c world {}: stderr:\n{stderr}",
        problem.display()
    );
    serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("world JSON: {e}\n{stdout}"))
}

/// [`SEEDS`], or those given by `C3C_TEST_SEEDS` (`A..B` or a comma-separated list).
fn seeds() -> Vec<u64> {
    let Ok(spec) = std::env::var("C3C_TEST_SEEDS") else {
        return SEEDS.to_vec();
    };
    let num = |x: &str| -> u64 {
        x.trim().parse().unwrap_or_else(|_| {
            panic!("C3C_TEST_SEEDS={spec:?}: expected A..B or a list like 1,2,3")
        })
    };
    match spec.split_once("..") {
        Some((a, b)) => (num(a)..num(b)).collect(),
        None => spec.split(',').map(num).collect(),
    }
}

// ------------------------------------------------------------------------------- problems

/// The name after `(:domain` in a problem file, as `c3c world` reads it.
fn domain_of(text: &str) -> Option<String> {
    let at = text.find("(:domain")?;
    let name: String = text[at + 8..]
        .trim_start()
        .chars()
        .take_while(|c| !c.is_whitespace() && *c != ')')
        .collect();
    Some(name)
}

/// Every `problems/*.c3` written for domain `minitaur`, sorted.
fn minitaur_problems() -> Vec<PathBuf> {
    let mut out = vec![];
    for entry in std::fs::read_dir("problems").expect("problems/ exists") {
        let path = entry.expect("readable problems/").path();
        if path.extension().and_then(|e| e.to_str()) != Some("c3") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("readable problem");
        if domain_of(&text).as_deref() == Some("minitaur") {
            out.push(path);
        }
    }
    out.sort();
    out
}

// A tiny s-expression reader, enough to find a problem's goal.

#[derive(Debug, Clone, PartialEq)]
enum Sexp {
    Atom(String),
    List(Vec<Sexp>),
}

fn tokens(text: &str) -> Vec<String> {
    let mut out = vec![];
    for line in text.lines() {
        let line = line.split(';').next().unwrap_or("");
        let spaced = line.replace('(', " ( ").replace(')', " ) ");
        out.extend(spaced.split_whitespace().map(str::to_string));
    }
    out
}

fn parse(tokens: &[String], at: &mut usize) -> Option<Sexp> {
    let t = tokens.get(*at)?;
    *at += 1;
    match t.as_str() {
        "(" => {
            let mut items = vec![];
            while tokens.get(*at)? != ")" {
                items.push(parse(tokens, at)?);
            }
            *at += 1;
            Some(Sexp::List(items))
        }
        ")" => None,
        _ => Some(Sexp::Atom(t.to_lowercase())),
    }
}

/// The problem's `(:goal ...)` condition.
fn goal_of(text: &str) -> Option<Sexp> {
    let toks = tokens(text);
    let mut at = 0;
    let Sexp::List(define) = parse(&toks, &mut at)? else {
        return None;
    };
    define.into_iter().find_map(|s| match s {
        Sexp::List(mut items) if items.len() == 2 && items[0] == Sexp::Atom(":goal".into()) => {
            items.pop()
        }
        _ => None,
    })
}

/// The contracts of a domain file bound to the `in-region` provider.
fn in_region_contracts(domain_text: &str) -> BTreeSet<String> {
    let toks = tokens(domain_text);
    let mut at = 0;
    let Some(Sexp::List(define)) = parse(&toks, &mut at) else {
        return BTreeSet::new();
    };
    define
        .iter()
        .filter_map(|s| match s {
            Sexp::List(items) if items.first() == Some(&Sexp::Atom(":contract".into())) => {
                let name = match items.get(1) {
                    Some(Sexp::Atom(n)) => n.clone(),
                    _ => return None,
                };
                let provider = items
                    .windows(2)
                    .find(|w| w[0] == Sexp::Atom(":provider".into()))
                    .map(|w| w[1].clone());
                (provider == Some(Sexp::Atom("in-region".into()))).then_some(name)
            }
            _ => None,
        })
        .collect()
}

/// The world-frame polygon of a region of the world.
fn region_polygon(world: &Value, name: &str) -> Option<Vec<[f64; 2]>> {
    let r = world["regions"]
        .as_array()?
        .iter()
        .find(|r| r["name"] == name)?;
    r["polygon"]
        .as_array()?
        .iter()
        .map(|p| Some([p[0].as_f64()?, p[1].as_f64()?]))
        .collect()
}

/// Checks the goal on the plan's final state. Conditions this test cannot read are listed in
/// `unchecked` (the planner's own re-validation still covers them).
fn check_goal(
    goal: &Sexp,
    world: &Value,
    plan: &Value,
    in_region: &BTreeSet<String>,
    unchecked: &mut Vec<String>,
) -> Result<(), String> {
    let state = replay::final_state(plan).ok_or("the final state cannot be read")?;
    let robot = world["robot"]["name"].as_str().unwrap_or("");
    let atom = |s: &Sexp| match s {
        Sexp::Atom(a) => Some(a.clone()),
        _ => None,
    };
    match goal {
        Sexp::List(items) if items.first() == Some(&Sexp::Atom("and".into())) => {
            for g in &items[1..] {
                check_goal(g, world, plan, in_region, unchecked)?;
            }
            Ok(())
        }
        Sexp::List(items) if items.len() == 3 && items[0] == Sexp::Atom("=".into()) => {
            let (Sexp::List(var), Some(want)) = (&items[1], atom(&items[2])) else {
                unchecked.push(format!("{goal:?}"));
                return Ok(());
            };
            let (Some(f), Some(obj)) = (var.first().and_then(atom), var.get(1).and_then(atom))
            else {
                unchecked.push(format!("{goal:?}"));
                return Ok(());
            };
            let have = match (f.as_str(), obj == robot) {
                ("on", true) => Some(state.robot.on.clone()),
                ("holding", true) => {
                    Some(state.robot.holding.clone().unwrap_or_else(|| "none".into()))
                }
                ("on", false) => state.bodies.get(&obj).map(|b| b.on.clone()),
                _ => None,
            };
            match have {
                Some(h) if h == want => Ok(()),
                Some(h) => Err(format!("goal ({f} {obj}) = {want} fails: it is {h}")),
                None => {
                    unchecked.push(format!("{goal:?}"));
                    Ok(())
                }
            }
        }
        // (IN-REGION ?b (pose ?b) ?g) for a contract bound to the `in-region` provider.
        Sexp::List(items)
            if items.len() == 4 && atom(&items[0]).is_some_and(|c| in_region.contains(&c)) =>
        {
            let (Some(b), Sexp::List(p), Some(g)) = (atom(&items[1]), &items[2], atom(&items[3]))
            else {
                unchecked.push(format!("{goal:?}"));
                return Ok(());
            };
            if p.len() != 2
                || atom(&p[0]).as_deref() != Some("pose")
                || atom(&p[1]) != Some(b.clone())
            {
                unchecked.push(format!("{goal:?}"));
                return Ok(());
            }
            let region =
                region_polygon(world, &g).ok_or(format!("no region `{g}` in the world"))?;
            let inside = if b == robot {
                let radius = world["robot"]["radius"].as_f64().unwrap_or(0.0);
                let c = [state.robot.pose.x, state.robot.pose.y];
                replay::disk_excess_outside(c, radius, &replay::Shape::new(region)) <= replay::TOL
            } else {
                replay::body_inside(world, plan, &b, &region)
            };
            if inside {
                Ok(())
            } else {
                Err(format!("goal: `{b}` does not end inside region `{g}`"))
            }
        }
        _ => {
            unchecked.push(format!("{goal:?}"));
            Ok(())
        }
    }
}

// ------------------------------------------------------------------------------- JSON shape

fn is_pose(v: &Value) -> bool {
    v.as_array()
        .is_some_and(|a| a.len() == 3 && a.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)))
}

fn pose(v: &Value) -> Pose {
    assert!(is_pose(v), "not a pose: {v}");
    Pose {
        x: v[0].as_f64().unwrap(),
        y: v[1].as_f64().unwrap(),
        theta: v[2].as_f64().unwrap(),
    }
}

/// Field problems of a `c3c-world/1` document.
fn world_shape(w: &Value) -> Vec<String> {
    let mut errs = vec![];
    if w["format"] != "c3c-world/1" {
        errs.push(format!("world format is {}", w["format"]));
    }
    if !w["problem"].is_string() {
        errs.push("world has no string `problem`".into());
    }
    let r = &w["robot"];
    if !r["name"].is_string() {
        errs.push("`robot.name` is not a string".into());
    }
    for f in ["radius", "max_jump_height", "max_jump_distance"] {
        if !r[f].as_f64().is_some_and(|x| x.is_finite() && x > 0.0) {
            errs.push(format!("`robot.{f}` is not a positive number: {}", r[f]));
        }
    }
    let Some(bodies) = w["bodies"].as_array() else {
        errs.push("`bodies` is not an array".into());
        return errs;
    };
    if bodies.is_empty() {
        errs.push("`bodies` is empty".into());
    }
    for (i, b) in bodies.iter().enumerate() {
        let at = format!("bodies[{i}] ({})", b["name"]);
        if !b["name"].is_string() {
            errs.push(format!("{at}: `name` is not a string"));
        }
        let role = b["role"].as_str().unwrap_or("");
        if !["surface", "static", "movable"].contains(&role) {
            errs.push(format!("{at}: `role` is {}", b["role"]));
        }
        if !b["z"].as_f64().is_some_and(f64::is_finite) {
            errs.push(format!("{at}: `z` is {}", b["z"]));
        }
        match (role, &b["on"]) {
            ("surface", Value::Null) => {}
            ("surface", other) => errs.push(format!("{at}: a surface is on {other}")),
            (_, Value::String(_)) => {}
            (_, other) => errs.push(format!("{at}: `on` is {other}")),
        }
        if !is_pose(&b["pose"]) {
            errs.push(format!("{at}: `pose` is {}", b["pose"]));
        }
        let ok_polygon = b["polygon"].as_array().is_some_and(|ps| {
            ps.len() >= 3
                && ps.iter().all(|p| {
                    p.as_array()
                        .is_some_and(|xy| xy.len() == 2 && xy.iter().all(|c| c.is_number()))
                })
        });
        if !ok_polygon {
            errs.push(format!("{at}: `polygon` is not a list of >= 3 points"));
        }
    }
    match w["regions"].as_array() {
        None => errs.push("`regions` is not an array".into()),
        Some(regions) => {
            for (i, r) in regions.iter().enumerate() {
                let at = format!("regions[{i}] ({})", r["name"]);
                if !r["name"].is_string() {
                    errs.push(format!("{at}: `name` is not a string"));
                }
                if !(r["on"].is_string() || r["on"].is_null()) {
                    errs.push(format!("{at}: `on` is {}", r["on"]));
                }
                if r["polygon"].as_array().is_none_or(|ps| ps.len() < 3) {
                    errs.push(format!("{at}: `polygon` is not a list of >= 3 points"));
                }
            }
        }
    }
    errs
}

/// Field problems of a state (`initial` or `steps[k].state`) for a world.
fn state_shape(s: &Value, at: &str, movable: &[String]) -> Vec<String> {
    let mut errs = vec![];
    let r = &s["robot"];
    if !is_pose(&r["pose"]) {
        errs.push(format!("{at}.robot.pose is {}", r["pose"]));
    }
    if !r["on"].is_string() {
        errs.push(format!("{at}.robot.on is {}", r["on"]));
    }
    if !(r["holding"].is_null() || r["holding"].is_string()) {
        errs.push(format!("{at}.robot.holding is {}", r["holding"]));
    }
    if r.get("holding").is_none() {
        errs.push(format!("{at}.robot.holding is missing"));
    }
    let Some(bodies) = s["bodies"].as_object() else {
        errs.push(format!("{at}.bodies is not an object"));
        return errs;
    };
    for name in movable {
        let b = &bodies.get(name).cloned().unwrap_or(Value::Null);
        if !is_pose(&b["pose"]) {
            errs.push(format!("{at}.bodies.{name}.pose is {}", b["pose"]));
        }
        if !b["on"].is_string() {
            errs.push(format!("{at}.bodies.{name}.on is {}", b["on"]));
        }
    }
    errs
}

/// Field problems of a solved `c3c-plan/1` document.
fn plan_shape(p: &Value, world: &Value, mode: &str, seed: u64) -> Vec<String> {
    let mut errs = vec![];
    let want = [
        ("format", Value::from("c3c-plan/1")),
        ("status", Value::from("solved")),
        ("domain", Value::from("minitaur")),
        ("problem", world["problem"].clone()),
        ("contracts", Value::from(mode)),
        ("seed", Value::from(seed)),
    ];
    for (k, v) in want {
        if p[k] != v {
            errs.push(format!("`{k}` is {}, expected {v}", p[k]));
        }
    }
    let st = &p["stats"];
    for f in ["planning_time_s", "time_per_expansion_s"] {
        if !st[f].as_f64().is_some_and(|x| x.is_finite() && x >= 0.0) {
            errs.push(format!("`stats.{f}` is {}", st[f]));
        }
    }
    for f in ["node_expansions", "samples"] {
        if st[f].as_u64().is_none() {
            errs.push(format!("`stats.{f}` is {}", st[f]));
        }
    }
    if let (Some(t), Some(n), Some(per)) = (
        st["planning_time_s"].as_f64(),
        st["node_expansions"].as_u64(),
        st["time_per_expansion_s"].as_f64(),
    ) {
        if n > 0 && (per * n as f64 - t).abs() > 1e-6 + 1e-6 * t {
            errs.push(format!(
                "time_per_expansion_s {per} is not planning_time_s {t} / node_expansions {n}"
            ));
        }
    }
    let movable: Vec<String> = world["bodies"]
        .as_array()
        .map(|bs| {
            bs.iter()
                .filter(|b| b["role"] == "movable")
                .filter_map(|b| b["name"].as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    errs.extend(state_shape(&p["initial"], "initial", &movable));
    let Some(steps) = p["steps"].as_array() else {
        errs.push("`steps` is not an array".into());
        return errs;
    };
    if let Some(n) = st.get("plan_length") {
        if n.as_u64() != Some(steps.len() as u64) {
            errs.push(format!(
                "`stats.plan_length` is {n}, but there are {} steps",
                steps.len()
            ));
        }
    }
    for (k, s) in steps.iter().enumerate() {
        if !s["action"].is_string() {
            errs.push(format!("steps[{k}].action is {}", s["action"]));
        }
        if !s["args"].is_object() {
            errs.push(format!("steps[{k}].args is {}", s["args"]));
        }
        errs.extend(state_shape(
            &s["state"],
            &format!("steps[{k}].state"),
            &movable,
        ));
    }
    errs
}

// ------------------------------------------------------------------------------- the checks

/// Replays the plan; "does not move rigidly" violations whose shift is within [`ROUNDING_TOL`]
/// (an artefact of the 6-decimal poses) are removed from the report and returned as excused.
fn replay_tolerating_rounding(world: &Value, plan: &Value) -> (replay::Report, Vec<String>) {
    let mut report = replay::validate(world, plan);
    let states: Vec<Option<replay::State>> = std::iter::once(&plan["initial"])
        .chain(
            plan["steps"]
                .as_array()
                .into_iter()
                .flatten()
                .map(|s| &s["state"]),
        )
        .map(|s| replay::State::from_json(s, "state").ok())
        .collect();
    let within_rounding = |step: usize| -> bool {
        let (Some(Some(before)), Some(Some(after))) = (states.get(step - 1), states.get(step))
        else {
            return false;
        };
        let Some(m) = before.robot.holding.as_ref() else {
            return false;
        };
        let (Some(mb), Some(ma)) = (before.bodies.get(m), after.bodies.get(m)) else {
            return false;
        };
        let rb = before.robot.pose.relative(&mb.pose);
        let ra = after.robot.pose.relative(&ma.pose);
        (rb.x - ra.x).abs() <= ROUNDING_TOL
            && (rb.y - ra.y).abs() <= ROUNDING_TOL
            && replay::angle_diff(rb.theta, ra.theta).abs() <= ROUNDING_TOL
    };
    let mut excused = vec![];
    report.violations.retain(|v| {
        let rounding = v.action == "push"
            && v.message.contains("does not move rigidly with the robot")
            && v.step.is_some_and(within_rounding);
        if rounding {
            excused.push(v.message.clone());
        }
        !rounding
    });
    (report, excused)
}

/// Plans, checks the documents, replays and checks the goal; `Err` lists what went wrong.
fn check_run(problem: &Path, world: &Value, mode: &str, seed: u64) -> Result<Value, String> {
    let run = format!("{} --contracts {mode} --seed {seed}", problem.display());
    let plan = plan(problem, mode, seed)?;
    let mut errs = plan_shape(&plan, world, mode, seed);
    if plan["validated"] != true {
        errs.push(format!("`validated` is {}", plan["validated"]));
    }
    let (report, excused) = replay_tolerating_rounding(world, &plan);
    if !excused.is_empty() {
        eprintln!("{run}: excused as 6-decimal rounding: {excused:?}");
    }
    if !report.is_valid() {
        errs.push(format!("replay: {report}"));
    }
    if !report.unchecked_actions.is_empty() {
        errs.push(format!(
            "actions the validator does not know: {:?}",
            report.unchecked_actions
        ));
    }
    let text = std::fs::read_to_string(problem).expect("readable problem");
    match goal_of(&text) {
        None => errs.push("the test cannot find the problem's (:goal ...)".into()),
        Some(goal) => {
            let mut unchecked = vec![];
            let domain = std::fs::read_to_string(DOMAIN).expect("readable domain");
            let in_region = in_region_contracts(&domain);
            if let Err(e) = check_goal(&goal, world, &plan, &in_region, &mut unchecked) {
                errs.push(e);
            }
            if !unchecked.is_empty() {
                eprintln!("{run}: goal conditions not checked by this test: {unchecked:?}");
            }
        }
    }
    if errs.is_empty() {
        Ok(plan)
    } else {
        Err(format!("{run}:\n  {}", errs.join("\n  ")))
    }
}

/// The robot's support after each state, starting with the initial one.
fn supports(plan: &Value) -> Vec<String> {
    std::iter::once(&plan["initial"])
        .chain(
            plan["steps"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| &s["state"]),
        )
        .map(|s| s["robot"]["on"].as_str().unwrap().to_string())
        .collect()
}

/// The toy plan moves the cart, then jumps twice: ground → cart → goal.
fn toy_shape(plan: &Value) -> Result<(), String> {
    let steps = plan["steps"].as_array().unwrap();
    let on = supports(plan);
    let changes: Vec<usize> = (1..on.len()).filter(|k| on[*k] != on[k - 1]).collect();
    let mut path = vec![on[0].clone()];
    path.extend(changes.iter().map(|k| on[*k].clone()));
    let actions: Vec<&str> = steps
        .iter()
        .map(|s| s["action"].as_str().unwrap())
        .collect();
    if path != ["ground", "cart", "goal"] {
        return Err(format!(
            "the robot's supports are {path:?}, not ground → cart → goal; actions {actions:?}"
        ));
    }
    for k in &changes {
        if actions[k - 1] != "jump" {
            return Err(format!(
                "step {k} changes the support with `{}`",
                actions[k - 1]
            ));
        }
    }
    let cart = |s: &Value| pose(&s["bodies"]["cart"]["pose"]);
    let mut before = cart(&plan["initial"]);
    let mut first_move = None;
    for (k, s) in steps.iter().enumerate() {
        let now = cart(&s["state"]);
        if !now.same_as(&before) {
            first_move = Some(k + 1);
            break;
        }
        before = now;
    }
    match first_move {
        None => Err(format!("the cart never moves; actions {actions:?}")),
        Some(k) if k >= changes[0] => Err(format!(
            "the cart first moves at step {k}, not before the first jump (step {}); actions {actions:?}",
            changes[0]
        )),
        Some(_) => Ok(()),
    }
}

fn toy(mode: &str) {
    let problem = Path::new("problems/toy.c3");
    let w = world(problem);
    let mut failures = vec![];
    for seed in seeds() {
        match check_run(problem, &w, mode, seed) {
            Ok(plan) => {
                assert!(replay::robot_on(&plan, "goal"));
                if let Err(e) = toy_shape(&plan) {
                    failures.push(format!("toy --contracts {mode} --seed {seed}: {e}"));
                }
            }
            Err(e) => failures.push(e),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn toy_global() {
    toy("global");
}

#[test]
fn toy_local() {
    toy("local");
}

/// Every other `minitaur` problem in `problems/`, in one mode.
fn other_problems(mode: &str) {
    let problems = minitaur_problems();
    assert!(
        problems.iter().any(|p| p.ends_with("toy.c3")),
        "problems/toy.c3 is not found among {problems:?}"
    );
    let mut failures = vec![];
    let mut ran = BTreeMap::new();
    for problem in problems.iter().filter(|p| !p.ends_with("toy.c3")) {
        if is_slow(problem, mode) {
            eprintln!(
                "skipping {} --contracts {mode} (listed as slow)",
                problem.display()
            );
            continue;
        }
        let w = world(problem);
        for seed in seeds() {
            match check_run(problem, &w, mode, seed) {
                Ok(plan) => {
                    ran.insert(
                        format!("{} seed {seed}", problem.display()),
                        plan["steps"].as_array().unwrap().len(),
                    );
                }
                Err(e) => failures.push(e),
            }
        }
    }
    eprintln!("--contracts {mode}: plan lengths {ran:?}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn other_problems_global() {
    other_problems("global");
}

#[test]
fn other_problems_local() {
    other_problems("local");
}

/// The validator's own tolerance (1e-6) on rigid pushes, without the rounding allowance: the
/// plan JSON's 6-decimal poses must not make a rigid push look non-rigid.
#[test]
fn strict_replay_push_rigidity() {
    let problem = Path::new("problems/toy.c3");
    let w = world(problem);
    let mut failures = vec![];
    for mode in MODES {
        for seed in seeds() {
            let plan = match plan(problem, mode, seed) {
                Ok(p) => p,
                Err(e) => {
                    failures.push(e);
                    continue;
                }
            };
            let report = replay::validate(&w, &plan);
            if !report.is_valid() {
                failures.push(format!(
                    "c3c plan {DOMAIN} {} --contracts {mode} --seed {seed} --format json: {report}",
                    problem.display()
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn world_json_fields() {
    for problem in minitaur_problems() {
        let w = world(&problem);
        let errs = world_shape(&w);
        assert!(errs.is_empty(), "{}: {errs:#?}", problem.display());
        let stem = problem.file_stem().unwrap().to_str().unwrap();
        // The problem name is not necessarily the file name, but it is the one in the file.
        let text = std::fs::read_to_string(&problem).unwrap();
        let name = w["problem"].as_str().unwrap();
        assert!(
            text.contains(&format!("(problem {name})")),
            "{stem}: world names problem `{name}`"
        );
        assert_eq!(w["robot"]["name"], "minitaur", "{stem}");
    }
    let w = world(Path::new("problems/toy.c3"));
    let roles: BTreeMap<&str, &str> = w["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| (b["name"].as_str().unwrap(), b["role"].as_str().unwrap()))
        .collect();
    assert_eq!(
        roles,
        BTreeMap::from([
            ("ground", "surface"),
            ("obstacle", "static"),
            ("goal", "static"),
            ("cart", "movable")
        ])
    );
}

#[test]
fn the_goal_reader_reads_goals() {
    let g = goal_of("; c\n(define (problem p) (:domain minitaur)\n (:goal (and (= (on minitaur) goal) ; x\n (= (holding minitaur) none))))").unwrap();
    let atom = |s: &str| Sexp::Atom(s.into());
    let on = Sexp::List(vec![
        atom("="),
        Sexp::List(vec![atom("on"), atom("minitaur")]),
        atom("goal"),
    ]);
    let holding = Sexp::List(vec![
        atom("="),
        Sexp::List(vec![atom("holding"), atom("minitaur")]),
        atom("none"),
    ]);
    assert_eq!(g, Sexp::List(vec![atom("and"), on, holding]));
    assert_eq!(
        domain_of("(define (problem p)\n  (:domain  minitaur)"),
        Some("minitaur".into())
    );
    let domain = std::fs::read_to_string(DOMAIN).unwrap();
    let contracts = in_region_contracts(&domain);
    assert!(
        contracts.len() <= 1,
        "the minitaur domain binds {contracts:?} to in-region"
    );
}

#[test]
fn the_goal_checker_checks_goals() {
    let world = serde_json::json!({
        "format": "c3c-world/1", "problem": "p",
        "robot": {"name": "minitaur", "radius": 0.25, "max_jump_height": 1.0,
                  "max_jump_distance": 1.0, "pose": [1.0, 1.0, 0.0], "on": "ground",
                  "holding": null},
        "regions": [{"name": "dock", "on": "ground",
                     "polygon": [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]}],
        "bodies": [
            {"name": "ground", "role": "surface", "z": 0.0, "on": null, "pose": [0.0, 0.0, 0.0],
             "polygon": [[0.0, 0.0], [10.0, 0.0], [10.0, 6.0], [0.0, 6.0]]},
            {"name": "cart", "role": "movable", "z": 1.0, "on": "ground", "pose": [1.0, 1.0, 0.0],
             "polygon": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]}
        ]
    });
    let plan = |robot: [f64; 3], cart: [f64; 3]| {
        serde_json::json!({"initial": {
            "robot": {"pose": robot, "on": "ground", "holding": null},
            "bodies": {"cart": {"pose": cart, "on": "ground"}}
        }, "steps": []})
    };
    let in_region = BTreeSet::from(["in-region".to_string()]);
    let goal = |text: &str| goal_of(&format!("(define (problem p) (:goal {text}))")).unwrap();
    let check = |g: &str, p: &Value| {
        let mut unchecked = vec![];
        let r = check_goal(&goal(g), &world, p, &in_region, &mut unchecked);
        (r.is_ok(), unchecked.len())
    };
    let inside = plan([1.0, 1.0, 0.0], [1.0, 1.0, 0.0]);
    let outside = plan([1.9, 1.0, 0.0], [1.6, 1.0, 0.0]);
    for g in [
        "(in-region cart (pose cart) dock)",
        "(in-region minitaur (pose minitaur) dock)",
    ] {
        assert_eq!(check(g, &inside), (true, 0), "{g}");
        assert_eq!(check(g, &outside), (false, 0), "{g}");
    }
    assert_eq!(check("(= (on minitaur) ground)", &inside), (true, 0));
    assert_eq!(check("(= (on minitaur) cart)", &inside), (false, 0));
    assert_eq!(check("(= (on cart) ground)", &inside), (true, 0));
    assert_eq!(check("(= (holding minitaur) none)", &inside), (true, 0));
    assert_eq!(
        check(
            "(and (= (on minitaur) ground) (= (holding minitaur) cart))",
            &inside
        ),
        (false, 0)
    );
    assert_eq!(check("(visited minitaur)", &inside), (true, 1));
}

//! `c3c render`: SVG and PNG of a problem's world, with and without a plan, and the errors for
//! plans that do not belong to the problem.

mod support;
use support::run;

use c3c::compile::Instance;
use c3c::render::{render_svg, svg_to_png, RenderOptions, FONT_FAMILY};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

const DOMAIN: &str = "domains/minitaur.c3";
const TOY: &str = "problems/toy.c3";
const CORRIDOR: &str = "problems/corridor.c3";

struct Run {
    code: Option<i32>,
    stdout: Vec<u8>,
    stderr: String,
}

impl Run {
    fn text(&self) -> String {
        String::from_utf8_lossy(&self.stdout).into_owned()
    }
}

fn c3c(args: &[&str]) -> Run {
    let out = run::c3c_output(args);
    Run {
        code: out.status.code(),
        stdout: out.stdout,
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("render-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// Plans `problem` with the binary and returns the path of its `c3c-plan/1` JSON.
fn plan_file(dir: &Path, problem: &str) -> PathBuf {
    let out = dir.join("plan.json");
    let run = c3c(&["plan", DOMAIN, problem, "--format", "json", "-o", s(&out)]);
    assert_eq!(
        run.code,
        Some(0),
        "planning {problem} failed: {}",
        run.stderr
    );
    out
}

fn read_json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).expect("readable")).expect("JSON")
}

fn toy() -> Instance {
    let text = |p: &str| std::fs::read_to_string(p).expect("readable");
    let loaded = c3c::driver::load_text((DOMAIN, &text(DOMAIN)), Some((TOY, &text(TOY))));
    assert!(!loaded.has_errors());
    c3c::builtins::compile(
        loaded.domain.expect("domain"),
        loaded.problem.expect("problem"),
    )
    .expect("compiles")
}

/// Parses an SVG with usvg (the embedded font only), returning its size.
fn parse_svg(svg: &str) -> (f32, f32) {
    let mut options = resvg::usvg::Options {
        font_family: FONT_FAMILY.to_string(),
        ..Default::default()
    };
    options
        .fontdb_mut()
        .load_font_data(include_bytes!("../assets/DejaVuSans.ttf").to_vec());
    let tree = resvg::usvg::Tree::from_str(svg, &options)
        .unwrap_or_else(|e| panic!("usvg cannot parse the SVG: {e}\n{svg}"));
    (tree.size().width(), tree.size().height())
}

/// The contents of the `<text>` elements of a class.
fn texts(svg: &str, class: &str) -> Vec<String> {
    let mut out = vec![];
    let mut rest = svg;
    while let Some(at) = rest.find("<text") {
        rest = &rest[at..];
        let Some(close) = rest.find('>') else { break };
        let Some(end) = rest.find("</text>") else {
            break;
        };
        if rest[..close].contains(&format!("class=\"{class}\"")) {
            out.push(rest[close + 1..end].trim().to_string());
        }
        rest = &rest[end..];
    }
    out
}

fn assert_labels(svg: &str, inst: &Instance) {
    let w = &inst.problem.world;
    let labels = texts(svg, "body-label");
    for b in &w.bodies {
        assert!(
            labels.contains(&b.name),
            "no label for body `{}` in {labels:?}",
            b.name
        );
    }
    assert_eq!(texts(svg, "robot-label"), vec![w.robot.name.clone()]);
    assert!(svg.contains(&format!("font-family=\"{FONT_FAMILY}\"")));
}

fn png_size(png: &[u8]) -> (u32, u32) {
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "not a PNG signature");
    assert_eq!(&png[12..16], b"IHDR");
    let be = |k: usize| u32::from_be_bytes([png[k], png[k + 1], png[k + 2], png[k + 3]]);
    (be(16), be(20))
}

#[test]
fn toy_without_a_plan_to_stdout() {
    let run = c3c(&["render", TOY]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let svg = run.text();
    assert!(svg.starts_with("<svg"), "{svg}");
    parse_svg(&svg);
    assert_labels(&svg, &toy());
    // The global contract's view, the goal, the legend with the heights; no steps.
    assert!(svg.contains("class=\"freespace\""));
    assert!(svg.contains("z = 2: goal"));
    assert!(svg.contains("goal: (= (on minitaur) goal)"));
    assert!(texts(&svg, "step-label").is_empty());
}

#[test]
fn toy_with_its_plan_svg_and_png() {
    let dir = temp_dir("toy-plan");
    let plan = plan_file(&dir, TOY);
    let steps = read_json(&plan)["steps"].as_array().expect("steps").len();
    assert!(steps > 0);

    let svg_path = dir.join("toy.svg");
    let run = c3c(&["render", TOY, "--plan", s(&plan), "-o", s(&svg_path)]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stdout.is_empty());
    let svg = std::fs::read_to_string(&svg_path).expect("SVG written");
    let (w, h) = parse_svg(&svg);
    assert_labels(&svg, &toy());
    let numbers: Vec<String> = (1..=steps).map(|k| k.to_string()).collect();
    assert_eq!(
        texts(&svg, "step-label"),
        numbers,
        "the steps are numbered 1..{steps}"
    );
    // The toy plan pushes the cart and jumps twice.
    assert!(svg.contains("class=\"pushes\""));
    assert!(svg.contains("class=\"jump\""));

    let png_path = dir.join("toy.png");
    let run = c3c(&["render", TOY, "--plan", s(&plan), "-o", s(&png_path)]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let png = std::fs::read(&png_path).expect("PNG written");
    assert_eq!(png_size(&png), (w.ceil() as u32, h.ceil() as u32));

    let big = dir.join("toy-2x.PNG");
    let run = c3c(&[
        "render",
        TOY,
        "--plan",
        s(&plan),
        "--scale",
        "2",
        "-o",
        s(&big),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let png = std::fs::read(&big).expect("PNG written");
    assert_eq!(
        png_size(&png),
        ((2.0 * w).ceil() as u32, (2.0 * h).ceil() as u32)
    );

    // The final state: the cart solid where it ends, ghosted where it started.
    let run = c3c(&["render", TOY, "--plan", s(&plan), "--final"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let fin = run.text();
    parse_svg(&fin);
    assert!(fin.contains("class=\"ghost\"") && fin.contains("class=\"robot-ghost\""));
    assert!(fin.contains("final state"));
    assert_ne!(fin, svg);

    // Local contracts: sweeps instead of freespace.
    let run = c3c(&["render", TOY, "--plan", s(&plan), "--contracts", "local"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let local = run.text();
    assert!(local.contains("class=\"sweeps\"") && !local.contains("class=\"freespace\""));
}

#[test]
fn a_plan_for_another_problem_is_rejected() {
    let dir = temp_dir("other-problem");
    let plan = plan_file(&dir, CORRIDOR);
    let run = c3c(&["render", TOY, "--plan", s(&plan)]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("the plan is for problem `corridor`, not `toy`"),
        "{}",
        run.stderr
    );
    assert!(run.stdout.is_empty());
    assert!(!run.stderr.contains("bug in c3c"));
}

#[test]
fn broken_plans_are_errors_not_panics() {
    let dir = temp_dir("broken");
    let plan = plan_file(&dir, TOY);
    let good = read_json(&plan);
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).expect("write");
        p
    };
    let renamed = good.to_string().replace("\"cart\"", "\"wagon\"");
    let mut wrong_start = good.clone();
    wrong_start["initial"]["robot"]["pose"] = json!([9.0, 1.0, 0.0]);
    let cases: Vec<(PathBuf, &str)> = vec![
        (write("renamed.json", &renamed), "body `wagon`"),
        (
            write("truncated.json", "{\"format\": \"c3c-plan/1\""),
            "is not JSON",
        ),
        (
            write("world.json", "{\"format\": \"c3c-world/1\"}"),
            "not `c3c-plan/1`",
        ),
        (
            write("start.json", &wrong_start.to_string()),
            "initial state does not match",
        ),
        (dir.join("missing.json"), "cannot read plan"),
    ];
    for (path, message) in cases {
        let run = c3c(&["render", TOY, "--plan", s(&path)]);
        assert_eq!(run.code, Some(2), "{}: {}", path.display(), run.stderr);
        assert!(
            run.stderr.contains(message),
            "{}: expected `{message}` in: {}",
            path.display(),
            run.stderr
        );
        assert!(!run.stderr.contains("bug in c3c"), "{}", run.stderr);
    }
}

#[test]
fn library_rejects_malformed_steps() {
    let inst = toy();
    let opts = RenderOptions::default();
    // A whole `c3c-plan/1` document with these steps (the rest as `c3c plan` writes it).
    let initial = serde_json::to_value(c3c::driver::state_doc(&inst, &inst.init)).expect("value");
    let stats = serde_json::to_value(c3c::formats::plan::Stats::default()).expect("value");
    let doc = |domain: &str, steps: Value| {
        json!({"format": "c3c-plan/1", "problem": "toy", "domain": domain, "contracts": "global",
               "initial": initial, "reason": null, "seed": 0, "stats": stats, "status": "solved",
               "validated": true, "steps": steps})
    };
    let base = |steps: Value| doc("minitaur", steps);
    let robot = |pose: Value, on: Value| json!({"robot": {"pose": pose, "on": on, "holding": null}, "bodies": {}, "variables": {}});
    let step = |action: &str, state: Value| json!({"action": action, "args": {}, "cost": 1.0, "state": state});
    let bad = [
        json!({"format": "c3c-plan/1", "problem": "toy", "domain": "minitaur"}),
        base(json!("no")),
        base(json!([step(
            "fly",
            robot(json!([1, 3, 0]), json!("ground"))
        )])),
        base(json!([step(
            "move",
            robot(json!([1, "x", 0]), json!("ground"))
        )])),
        base(json!([step("move", robot(json!([1, 3]), json!("ground")))])),
        base(json!([step(
            "move",
            robot(json!([1, 3, 0]), json!("moon"))
        )])),
        base(json!([step("move", robot(json!([1, 3, 0]), json!(7)))])),
        base(json!([{"action": "move"}])),
        base(json!([step(
            "move",
            json!({"robot": {"pose": [1, 3, 0], "on": "ground", "holding": null},
                   "bodies": {"obstacle": {"pose": [0, 0, 0], "on": "ground"}}, "variables": {}})
        )])),
        doc("other", json!([])),
        json!([1, 2, 3]),
        base(json!([step(
            "move",
            robot(json!([1e300, 3, 0]), json!("ground"))
        )])),
    ];
    let render = |plan: &Value| {
        serde_json::from_value::<c3c::formats::plan::Plan>(plan.clone())
            .map_err(|e| e.to_string())
            .and_then(|p| render_svg(&inst, Some(&p), &opts))
    };
    for plan in &bad {
        assert!(render(plan).is_err(), "accepted {plan}");
    }
    // A hand-written plan of one walk is fine, and numbered.
    let ok = base(json!([step(
        "move",
        robot(json!([2, 4.5, 1.0]), json!("ground"))
    )]));
    let svg = render(&ok).expect("renders");
    assert_eq!(texts(&svg, "step-label"), vec!["1".to_string()]);
    let png = svg_to_png(&svg, 0.5).expect("PNG");
    png_size(&png);
    assert!(svg_to_png(&svg, 0.0).is_err());
    assert!(svg_to_png("not svg", 1.0).is_err());
}

/// The contracts' view comes from the steps' execution monitors: in local mode, one sweep per
/// monitored disk, the pushes with the robot-object pair's disk (wider than the robot's).
#[test]
fn the_contracts_view_draws_the_monitored_disks() {
    let text = std::fs::read_to_string("tests/validate/plans/toy-local.json").expect("plan");
    let plan = c3c::render::read_plan("toy-local.json", &text).expect("a plan");
    let inst = toy();
    let svg = render_svg(&inst, Some(&plan), &RenderOptions::default()).expect("renders");
    let at = svg.find("class=\"sweeps\"").expect("the sweeps");
    let group = &svg[at..at + svg[at..].find("</g>").expect("closed")];
    let widths: Vec<f64> = group
        .split("stroke-width=\"")
        .skip(1)
        .filter_map(|s| s.split('"').next()?.parse().ok())
        .collect();
    // grasp (walk to the contact), push, push, release (walk away); the jumps monitor nothing.
    let r = inst.problem.world.robot.radius;
    assert_eq!(widths.len(), 4, "{group}");
    assert!((widths[0] - 2.0 * r).abs() < 1e-3 && (widths[3] - 2.0 * r).abs() < 1e-3);
    assert!(
        widths[1] > 2.0 * r + 0.5 && widths[2] > 2.0 * r + 0.5,
        "{widths:?}"
    );
    assert!(svg.contains("4 straight sweeps"));
}

/// The routes the contracts certify (`c3c::compile::monitors::step_routes`, drawn by render):
/// every pose of the toy's global push keeps the pair's disk, as it sweeps along its route, clear
/// of the obstacle and on the ground; every pose of the L-bend's layered push keeps the robot's
/// disk and the cart inside the room.
#[test]
fn pushes_follow_the_routes_their_contracts_certify() {
    use c3c::compile::context::ContractContext;
    use c3c::compile::monitors::step_routes;
    use c3c::contracts::Mode;
    use c3c::geometry::{polygon_inside_polygon, Polygon, Vec2};
    let read = |p: &str| std::fs::read_to_string(p).expect("read");
    let solve = |domain: &str, problem: &str| {
        let (dt, pt) = (read(domain), read(problem));
        let loaded = c3c::driver::load_text((domain, &dt), Some((problem, &pt)));
        let inst = loaded.instance().expect("compiles");
        let opts = c3c::planning::Options {
            max_samples: Some(20_000),
            ..Default::default()
        };
        let (out, errors) = c3c::driver::plan(&inst, &opts);
        assert!(errors.is_empty() && out.status == c3c::planning::Status::Solved);
        (inst, out)
    };
    // Each push step's routes, with the configuration before it.
    let push_routes = |inst: &Instance, out: &c3c::planning::Outcome| {
        let cx = ContractContext::new(&inst.problem.world, Mode::Global);
        let mut state = inst.init.clone();
        let mut found = vec![];
        for s in &out.steps {
            let before = inst.config(&state);
            let after = inst.config(&s.state);
            if before.holding.is_some() && after.holding == before.holding {
                found.push((
                    before.clone(),
                    step_routes(inst, &cx, s.action, &s.params, &before),
                ));
            }
            state = s.state.clone();
        }
        found
    };

    let (inst, out) = solve(DOMAIN, TOY);
    let w = &inst.problem.world;
    let ground = w.bodies[w.body_index("ground").expect("ground")]
        .polygon
        .clone();
    let obstacle = w.body_index("obstacle").expect("obstacle");
    let obstacle = w.bodies[obstacle]
        .polygon
        .transformed(&w.bodies[obstacle].pose);
    let pushes = push_routes(&inst, &out);
    assert_eq!(pushes.len(), 1);
    let (_, routes) = &pushes[0];
    let route = &routes[0];
    let (centre, radius) = route.disk.expect("carry certifies a disk");
    assert!(route.robot.len() >= 2);
    for pair in route.robot.windows(2) {
        let (a, b) = (pair[0].apply(centre), pair[1].apply(centre));
        for k in 0..=20 {
            let c = a.lerp(b, k as f64 / 20.0);
            assert!(
                obstacle.distance_to_point(c) >= radius - 1e-6 && !obstacle.contains_point(c),
                "the pair's disk at {c:?} meets the obstacle"
            );
            assert!(
                ground.signed_distance(c) <= -radius + 1e-6,
                "{c:?} off the ground"
            );
        }
    }

    let (inst, out) = solve("domains/minitaur-shape.c3", "problems/shape/l-bend.c3");
    let w = &inst.problem.world;
    let room = w.bodies[w.body_index("ground").expect("ground")]
        .polygon
        .clone();
    let pushes = push_routes(&inst, &out);
    assert_eq!(pushes.len(), 1);
    let (before, routes) = &pushes[0];
    let route = &routes[0];
    let cart = before.holding.expect("held");
    let grip = before.robot.relative(&before.poses[cart]);
    assert!(
        route.robot.len() > 2,
        "the bend needs more than one straight push"
    );
    for p in &route.robot {
        let disk = Polygon::circumscribing_disk(p.xy(), w.robot.radius, 32);
        let body = w.bodies[cart].polygon.transformed(&p.compose(&grip));
        assert!(
            polygon_inside_polygon(&disk, &room),
            "the robot at {p:?} leaves the room"
        );
        assert!(
            polygon_inside_polygon(&body, &room),
            "the cart at {p:?} leaves the room"
        );
    }
}

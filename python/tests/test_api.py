"""The Python API against the CLI and against the world's physical meaning."""

import json
import math
import threading

import pytest

import c3c
from conftest import ROOT, cli_plan, problem

SHIPPED = ["toy", "corridor", "doorways-3-3", "known-20"]
# known-20 in local mode searches for minutes (its timeout would make the comparison depend on
# the machine's speed): local mode is compared on the others.
CASES = [(n, "global") for n in SHIPPED] + [(n, "local") for n in SHIPPED if n != "known-20"]


def without_timings(doc):
    """A c3c-plan/1 document without the fields that are wall-clock times."""
    doc = json.loads(doc) if isinstance(doc, str) else doc
    for k in ("planning_time_s", "time_per_expansion_s"):
        doc["stats"].pop(k, None)
    return doc


@pytest.mark.parametrize("name,contracts", CASES)
def test_plan_round_trips_against_the_cli(cli, domain, name, contracts):
    """`c3c.plan(...).to_json()` is the document `c3c plan --format json` writes."""
    py = c3c.plan(domain, problem(name), contracts=contracts, seed=0)
    assert without_timings(py.to_json()) == without_timings(cli_plan(cli, name, contracts))
    # The document reads back and has the format tag.
    assert py.document["format"] == "c3c-plan/1"


def test_toy_plan_has_steps_with_pose_tuples_and_is_valid(domain):
    p = problem("toy")
    plan = c3c.plan(domain, p)
    assert plan.solved and len(plan) == len(plan.steps) >= 3
    assert plan.steps[-1].action == "jump"
    poses = [v for s in plan.steps for v in s.args.values() if isinstance(v, tuple)]
    assert poses and all(len(q) == 3 and all(isinstance(x, float) for x in q) for q in poses)
    # The robot ends on the goal platform (z = 2), as the goal says.
    assert plan.document["steps"][-1]["state"]["robot"]["on"] == "goal"
    assert c3c.validate(domain, p, plan).valid
    assert c3c.validate(domain, p, plan.to_text()).valid


def test_plans_are_deterministic(domain):
    a = c3c.plan(domain, problem("doorways-3-3"), seed=1)
    b = c3c.plan(domain, problem("doorways-3-3"), seed=1)
    assert a.steps == b.steps and a.cost == b.cost


def test_a_broken_plan_is_refused_at_its_step(domain):
    p = problem("toy")
    doc = json.loads(c3c.plan(domain, p).to_json())
    # Teleport the robot: the first step's grasp pose moved far from the cart.
    doc["steps"][0]["args"]["c"] = [9.5, 0.5, 0.0]
    v = c3c.validate(domain, p, json.dumps(doc))
    assert not v.valid and not v
    assert "step 1" in v.message or "1" in v.message
    assert v.diagnostics and v.diagnostics[0]["code"].startswith("E04")


def test_diagnostics_raise_with_the_structured_document(domain):
    with pytest.raises(c3c.DiagnosticError) as e:
        c3c.Domain.from_str("(define (domain d)\n  (:types x - nothing))", name="d.c3")
    err = e.value
    assert err.document["format"] == "c3c-diagnostics/1" and err.document["errors"] >= 1
    d = next(x for x in err.diagnostics if x["code"] == "E0100")
    assert d["code"] == "E0100" and d["severity"] == "error"
    assert "unknown type `nothing`" in d["message"]
    assert d["location"]["file"] == "d.c3" and d["location"]["line"] == 2
    assert "unknown type `nothing`" in str(err)

    bad = c3c.Problem.from_str(
        (ROOT / "problems" / "toy.c3").read_text().replace("(on minitaur) goal", "(on minitaur) nowhere")
    )
    with pytest.raises(c3c.DiagnosticError) as e:
        c3c.plan(domain, bad)
    assert "nowhere" in e.value.diagnostics[0]["message"]
    with pytest.raises(c3c.DiagnosticError):
        bad.check(domain)


def test_lint_returns_the_diagnostics_as_a_list(domain):
    assert c3c.lint(domain, problem("toy")) == []
    bad = c3c.Problem.from_str(
        (ROOT / "problems" / "toy.c3").read_text().replace("(on minitaur) goal", "(on minitaur) nowhere"))
    found = c3c.lint(domain, bad)
    assert found and all("code" in d and "message" in d for d in found)
    assert any(d["severity"] == "error" and "nowhere" in d["message"] for d in found)


def test_bad_arguments_are_value_errors(domain):
    with pytest.raises(ValueError, match="contracts"):
        c3c.plan(domain, problem("toy"), contracts="nearby")
    with pytest.raises(ValueError, match="timeout"):
        c3c.plan(domain, problem("toy"), timeout=-1)


def test_render_is_svg_and_objects_show_themselves(domain):
    plan = c3c.plan(domain, problem("toy"))
    svg = plan._repr_svg_()
    assert svg.lstrip().startswith("<svg") and "</svg>" in svg
    w = c3c.World(domain, problem("toy"))
    assert w._repr_svg_().lstrip().startswith("<svg")
    assert w.render(plan) == plan.render()


def test_run_returns_the_trace_and_an_animation(domain):
    trace = c3c.run(domain, problem("toy"))
    assert trace.reached_goal and trace.outcome["collisions"] == 0
    assert trace.document["format"] == "c3c-run/1"
    anim = trace.animation(frames=50)
    assert 2 <= len(anim) <= 50
    html = anim._repr_html_()
    assert '<input type="range"' in html and "<svg" in html and "http" not in html.split("<svg", 1)[0]
    # The frames follow the samples: the first frame is where the robot starts, in page pixels
    # (the robot starts at (1, 3), left of the obstacle at x = 4.5: left of it on the page too).
    first, last = anim.frames[0], anim.frames[-1]
    assert first[3] == 0.0 and last[3] > first[3]


def test_keyboard_interrupt_stops_a_long_plan(domain):
    """A SIGINT during a long plan raises KeyboardInterrupt promptly, and the world still
    answers afterwards."""
    import _thread
    import time

    w = c3c.World(domain, problem("toy"))
    # 1024 samples per key from the first round: thousands of successors per expansion, so
    # the search is still running when the interrupt comes.
    timer = threading.Timer(0.2, _thread.interrupt_main)
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        w.query(contracts="local", initial_samples=1024, timeout=120.0)
    assert time.monotonic() - t0 < 30.0
    timer.cancel()
    assert w.query().solved

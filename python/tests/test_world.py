"""The warm World: queries, changes, caches."""

import pytest

import c3c
from conftest import problem

NAV = "(in-region minitaur (pose minitaur) goal-area)"


def test_warm_queries_give_the_cold_plan_with_cache_hits(domain):
    cold = c3c.plan(domain, problem("doorways-3-3"))
    w = c3c.World(domain, problem("doorways-3-3"))
    first = w.query()
    second = w.query()
    assert first.steps == cold.steps == second.steps
    assert second.stats["contracts"]["freespace_computations"] == 0
    assert w.cached > 0


def test_navigation_queries_from_other_starts(domain):
    w = c3c.World(domain, problem("doorways-3-3"))
    for start in [(1.0, 1.0), (2.0, 4.0, 1.0)]:
        plan = w.query(start=start, goal=NAV)
        assert plan.solved
        robot = plan.document["initial"]["robot"]["pose"]
        assert robot[:2] == list(start[:2])
        assert c3c.validate(domain, plan.problem, plan).valid
    # A start inside a wall is refused by the checker, as in a problem file.
    with pytest.raises(c3c.DiagnosticError):
        w.query(start=(5.0, 5.0), goal=NAV)


def test_push_query(domain):
    w = c3c.World(domain, problem("known-20"))
    plan = w.query(goal="(in-region block (pose block) goal-area)")
    assert plan.solved
    assert any(s.action == "push" for s in plan.steps)


def test_changes_in_place(domain):
    w = c3c.World(domain, problem("toy"))
    before = w.query()
    assert before.solved
    held = w.cached
    w.set_pose("cart", (3.0, 1.2, 0.0))
    assert w.cached == held  # a move drops nothing: poses are part of the keys
    assert ":pose (3 1.2 0)" in w.problem.text
    moved = w.query()
    assert moved.solved
    assert moved.document["initial"]["bodies"]["cart"]["pose"] == [3.0, 1.2, 0.0]
    # A pose in collision is refused and leaves the world as it was.
    text = w.problem.text
    with pytest.raises(c3c.DiagnosticError):
        w.set_pose("cart", (4.5, 3.8))
    assert w.problem.text == text
    with pytest.raises(ValueError, match="no world entry"):
        w.set_pose("nothing", (1, 1))
    # An obstacle added across the robot's way; still solvable, and removed again.
    w.add("(static crate :on ground :z 3 :pose (2 4.5 0) :box (0.6 0.6))")
    assert "crate" in w.problem.text
    assert w.query().solved
    w.remove("crate")
    assert "crate" not in w.problem.text


def test_world_queries_are_deterministic(domain):
    w = c3c.World(domain, problem("doorways-3-3"))
    a = w.query(start=(1.0, 1.0), goal=NAV, seed=2)
    w.query(start=(2.0, 4.0), goal=NAV, seed=1)
    b = w.query(start=(1.0, 1.0), goal=NAV, seed=2)
    assert a.steps == b.steps

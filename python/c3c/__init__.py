"""c3c from Python: a compiler and planner for C3 (continuous constraint contract) domains.

The work is done by the c3c crates, compiled into the native module ``c3c._c3c``; documents
cross as JSON through the crates' serde types, so :meth:`Plan.to_json` is exactly
``c3c-plan/1`` and :meth:`Trace.to_json` exactly ``c3c-run/1``. Planning and execution release
the GIL, and Ctrl-C (``KeyboardInterrupt``) stops a long plan cleanly. See ``docs/python.md``.
"""

from __future__ import annotations

import html
import itertools
import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

from . import _c3c
from ._c3c import DiagnosticError

__all__ = [
    "DiagnosticError",
    "Domain",
    "Problem",
    "Plan",
    "Step",
    "World",
    "Trace",
    "Validation",
    "lint",
    "plan",
    "run",
    "validate",
    "minitaur",
]

#: A pose: ``(x, y)`` or ``(x, y, theta)``, metres and radians.
Pose = Union[Tuple[float, float], Tuple[float, float, float]]
PLAN_FORMAT: str = _c3c.PLAN_FORMAT


def _read(path: Union[str, "os.PathLike[str]"]) -> Tuple[str, str]:
    name = os.fspath(path)
    with open(name, encoding="utf-8") as f:
        return name, f.read()


class Domain:
    """A checked domain (``.c3``). Errors raise :class:`DiagnosticError`."""

    def __init__(self, text: str, name: str = "domain.c3") -> None:
        _c3c.check((name, text))
        self.name = name
        self.text = text

    @classmethod
    def from_file(cls, path: Union[str, "os.PathLike[str]"]) -> "Domain":
        name, text = _read(path)
        return cls(text, name)

    @classmethod
    def from_str(cls, text: str, name: str = "domain.c3") -> "Domain":
        return cls(text, name)

    def _source(self) -> Tuple[str, str]:
        return (self.name, self.text)

    def __repr__(self) -> str:
        return f"Domain({self.name!r})"


def minitaur() -> Domain:
    """The shipped Minitaur domain (``domains/minitaur.c3``)."""
    return Domain(_c3c.MINITAUR_DOMAIN, "domains/minitaur.c3")


class Problem:
    """A problem (``.c3``). It is checked against its domain where it is used (``plan``,
    ``World``, ...); :meth:`check` checks it now."""

    def __init__(self, text: str, name: str = "problem.c3") -> None:
        self.name = name
        self.text = text

    @classmethod
    def from_file(cls, path: Union[str, "os.PathLike[str]"]) -> "Problem":
        name, text = _read(path)
        return cls(text, name)

    @classmethod
    def from_str(cls, text: str, name: str = "problem.c3") -> "Problem":
        return cls(text, name)

    def check(self, domain: Domain) -> "Problem":
        """Raises :class:`DiagnosticError` if the problem has errors against ``domain``."""
        _c3c.check(domain._source(), self._source())
        return self

    def _source(self) -> Tuple[str, str]:
        return (self.name, self.text)

    def __repr__(self) -> str:
        return f"Problem({self.name!r})"


def _value(v: Any) -> Any:
    """A ``c3c-plan/1`` argument value: poses as tuples, objects as names."""
    if isinstance(v, dict):
        if "pose" in v:
            return tuple(v["pose"])
        if "object" in v:
            return v["object"]
        if "real" in v:
            return v["real"]
    if isinstance(v, list):
        return tuple(v)
    return v


@dataclass(frozen=True)
class Step:
    """One step of a plan: the action, its arguments (poses as tuples) and its cost."""

    action: str
    args: Dict[str, Any]
    cost: float

    def __str__(self) -> str:
        args = " ".join(str(a) for a in self.args.values())
        return f"({self.action} {args})" if args else f"({self.action})"


class Plan:
    """A planner's answer: ``status`` (solved, unsolved, infeasible), ``steps``, ``reason``
    (why there is no plan), ``stats``; :meth:`to_json` is the ``c3c-plan/1`` document."""

    def __init__(
        self,
        json_text: Union[str, "_c3c.PlanDocument"],
        text: str,
        domain: Tuple[str, str],
        problem: Tuple[str, str],
        status: Optional[str] = None,
        steps: Optional[List[Tuple[str, Dict[str, Any], float]]] = None,
    ):
        # The JSON text, or the native document that writes it when first asked for.
        self._json: Optional[str] = json_text if isinstance(json_text, str) else None
        self._native = None if isinstance(json_text, str) else json_text
        self._text = text
        self._domain = domain
        self._problem = problem
        self._document: Optional[Dict[str, Any]] = None
        # The native module hands over the status and the steps as Python values; the rest of
        # the document is read from its JSON when first asked for.
        self.status: str = status if status is not None else self.document["status"]
        self.steps: List[Step] = (
            [Step(a, args, c) for a, args, c in steps]
            if steps is not None
            else [
                Step(s["action"], {k: _value(v) for k, v in s["args"].items()}, s["cost"])
                for s in self.document["steps"]
            ]
        )

    @property
    def document(self) -> Dict[str, Any]:
        """The ``c3c-plan/1`` document, as ``json.loads`` reads :meth:`to_json`."""
        if self._document is None:
            self._document = json.loads(self.to_json())
        return self._document

    @property
    def reason(self) -> Optional[str]:
        """Why there is no plan (``None`` when solved)."""
        return self.document.get("reason")

    @property
    def stats(self) -> Dict[str, Any]:
        return self.document["stats"]

    @property
    def contracts(self) -> str:
        return self.document["contracts"]

    @property
    def seed(self) -> int:
        return self.document["seed"]

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    @property
    def cost(self) -> float:
        return float(self.stats["plan_cost"])

    @property
    def problem(self) -> Problem:
        """The problem this plan was planned on (a query's edits included)."""
        return Problem(self._problem[1], self._problem[0])

    def to_json(self) -> str:
        """The ``c3c-plan/1`` document, as ``c3c plan --format json`` writes it."""
        if self._json is None:
            self._json = self._native.json()
        return self._json

    def to_text(self) -> str:
        """The plan as ``c3c plan`` prints it."""
        return self._text

    def render(self, contracts: Optional[str] = None, final: bool = False) -> str:
        """SVG of the world with the plan drawn over it."""
        return _c3c.render_svg(self._domain, self._problem, self.to_json(), contracts, final)

    def _repr_svg_(self) -> str:
        return self.render()

    def __len__(self) -> int:
        return len(self.steps)

    def __str__(self) -> str:
        return self._text

    def __repr__(self) -> str:
        return f"Plan(status={self.status!r}, steps={len(self.steps)}, cost={self.cost:.3f})"


def _planned(r: "_c3c.Planned", domain: Tuple[str, str], name: str) -> Plan:
    json_text, text, problem_text, status, steps = r
    return Plan(json_text, text, domain, (name, problem_text), status, steps)


def plan(
    domain: Domain,
    problem: Problem,
    contracts: str = "global",
    seed: int = 0,
    timeout: Optional[float] = None,
    max_samples: Optional[int] = None,
    initial_samples: int = 16,
    weight: float = 2.0,
) -> Plan:
    """Plans ``problem`` in ``domain`` (``c3c plan``): contracts ``"global"`` (freespace
    components) or ``"local"`` (straight-line sweeps); ``timeout`` in seconds."""
    r = _c3c.plan(
        domain._source(), problem._source(), contracts, seed, timeout, max_samples,
        initial_samples, weight,
    )
    return _planned(r, domain._source(), problem.name)


def lint(domain: Domain, problem: Optional[Problem] = None) -> List[Dict[str, Any]]:
    """Every diagnostic of a domain (and a problem), as the entries of ``c3c-diagnostics/1``
    (code, severity, message, location, labels, help, ...): what ``c3c lint`` reports."""
    doc = json.loads(_c3c.lint(domain._source(), None if problem is None else problem._source()))
    return list(doc["diagnostics"])


@dataclass(frozen=True)
class Validation:
    """The answer of :func:`validate`: whether the plan is valid, the first failure (or the
    summary), and the failures as ``c3c-diagnostics/1`` entries."""

    valid: bool
    message: str
    diagnostics: List[Dict[str, Any]] = field(default_factory=list)

    def __bool__(self) -> bool:
        return self.valid


def validate(domain: Domain, problem: Problem, plan: Union[Plan, str], contracts: Optional[str] = None) -> Validation:
    """Replays a plan (a :class:`Plan`, its ``c3c-plan/1`` JSON or its text form) against the
    problem (``c3c validate``)."""
    text = plan.to_json() if isinstance(plan, Plan) else plan
    ok, message, diags = _c3c.validate_plan(domain._source(), problem._source(), text, contracts)
    return Validation(ok, message, list(json.loads(diags)["diagnostics"]))


_ids = itertools.count()


class Trace:
    """An executed run (``c3c run``): ``outcome`` (reached_goal, collisions, replans, ...),
    ``samples``; :meth:`to_json` is the ``c3c-run/1`` document; :meth:`animation` an HTML
    snippet with the world, the run and a time slider (no network needed)."""

    def __init__(self, json_text: str, summary: str, domain: Tuple[str, str], problem: Tuple[str, str]):
        self._json = json_text
        self.summary = summary
        self._domain = domain
        self._problem = problem
        self.document: Dict[str, Any] = json.loads(json_text)
        self.outcome: Dict[str, Any] = self.document["outcome"]
        self.samples: List[Dict[str, Any]] = self.document["samples"]

    @property
    def reached_goal(self) -> bool:
        return bool(self.outcome["reached_goal"])

    def to_json(self) -> str:
        return self._json

    def render(self) -> str:
        """SVG of the world with the run drawn over it (``c3c run --render``)."""
        return _c3c.trace_frames(self._domain, self._problem, self._json)[0]

    def _repr_svg_(self) -> str:
        return self.render()

    def animation(self, frames: int = 200) -> "Animation":
        """The run as an animation: the SVG, the robot's disk and heading at the time of a
        slider, at most ``frames`` frames (samples evenly spaced in time)."""
        svg, page, headings, times, radius = _c3c.trace_frames(self._domain, self._problem, self._json)
        n = len(times)
        idx = sorted({round(i * (n - 1) / max(frames - 1, 1)) for i in range(frames)}) if n else []
        return Animation(
            svg,
            [(round(page[i][0], 2), round(page[i][1], 2), round(headings[i], 4), round(times[i], 3)) for i in idx],
            radius,
        )

    def __repr__(self) -> str:
        o = self.outcome
        return (
            f"Trace(reached_goal={o['reached_goal']}, collisions={o['collisions']}, "
            f"replans={o['replans']}, sim_time_s={o['sim_time_s']:.2f})"
        )


class Animation:
    """A self-contained HTML snippet: the run's SVG, a marker for the robot and a slider."""

    def __init__(self, svg: str, frames: Sequence[Tuple[float, float, float, float]], radius_px: float):
        self.svg = svg
        self.frames = list(frames)
        self.radius_px = radius_px

    def to_html(self) -> str:
        uid = f"c3c-anim-{next(_ids)}-{os.getpid()}"
        marker = (
            f'<g id="{uid}-robot"><circle r="{self.radius_px:.2f}" fill="#d62728" fill-opacity="0.55" '
            f'stroke="#7f0000"/><line x1="0" y1="0" x2="{self.radius_px:.2f}" y2="0" stroke="#7f0000" '
            'stroke-width="2"/></g>'
        )
        end = self.svg.rfind("</svg>")
        svg = self.svg[:end] + marker + self.svg[end:] if end >= 0 else self.svg
        last = max(len(self.frames) - 1, 0)
        data = json.dumps(self.frames)
        return (
            f'<div id="{uid}" class="c3c-animation">{svg}'
            f'<div><input type="range" min="0" max="{last}" value="0" step="1" style="width:80%" '
            f'id="{uid}-slider"/> <span id="{uid}-time">t = 0.00 s</span></div>'
            "<script>(function(){"
            f"var f={data};var g=document.getElementById('{uid}-robot');"
            f"var s=document.getElementById('{uid}-slider');var t=document.getElementById('{uid}-time');"
            "function show(i){if(!f.length)return;var p=f[i];"
            "g.setAttribute('transform','translate('+p[0]+' '+p[1]+') rotate('+(-p[2]*180/Math.PI)+')');"
            "t.textContent='t = '+p[3].toFixed(2)+' s';}"
            "s.addEventListener('input',function(){show(+s.value);});show(0);})();</script></div>"
        )

    def _repr_html_(self) -> str:
        return self.to_html()

    def __len__(self) -> int:
        return len(self.frames)


def run(
    domain: Domain,
    problem: Problem,
    contracts: str = "global",
    unknown: Union[None, int, str, "os.PathLike[str]"] = None,
    seed: int = 0,
    timeout: float = 60.0,
    max_samples: Optional[int] = None,
) -> Trace:
    """Plans and executes on the simulated Minitaur (``c3c run``). ``unknown``: ``None``, a
    number of random unknown cylinders, or a ``c3c-unknown/1`` file (path, or its JSON text)."""
    random_n: Optional[int] = None
    unknown_json: Optional[str] = None
    if isinstance(unknown, int):
        random_n = unknown
    elif unknown is not None:
        s = os.fspath(unknown)
        unknown_json = s if s.lstrip().startswith("{") else _read(s)[1]
    js, summary = _c3c.run(
        domain._source(), problem._source(), contracts, random_n, unknown_json, seed, timeout, max_samples
    )
    return Trace(js, summary, domain._source(), problem._source())


class World:
    """A compiled problem kept warm across queries: the freespace and sweep caches of each
    contract mode stay, and a change (:meth:`set_pose`, :meth:`add`, :meth:`remove`) recomputes
    only the entries of what changed. Every change and query is checked as any problem is."""

    def __init__(self, domain: Domain, problem: Problem) -> None:
        self._domain = domain._source()
        self._name = problem.name
        self._w = _c3c.World(self._domain, problem._source())

    def query(
        self,
        start: Optional[Pose] = None,
        goal: Optional[str] = None,
        contracts: str = "global",
        seed: int = 0,
        timeout: Optional[float] = None,
        max_samples: Optional[int] = None,
        initial_samples: int = 16,
        weight: float = 2.0,
    ) -> Plan:
        """Plans from the robot at ``start`` (default: the world's pose) to ``goal``, ``.c3``
        goal conditions such as ``"(in-region minitaur (pose minitaur) goal-area)"`` (a
        navigation query) or ``"(in-region block (pose block) goal-area)"`` (a push query);
        default: the problem's goal."""
        s = None if start is None else (float(start[0]), float(start[1]), float(start[2]) if len(start) > 2 else None)  # type: ignore[misc]
        r = self._w.query(s, goal, contracts, seed, timeout, max_samples, initial_samples, weight)
        return _planned(r, self._domain, self._name)

    def set_pose(self, name: str, pose: Pose) -> None:
        """Moves a body (or the robot) to ``pose``; a pose in collision raises
        :class:`DiagnosticError` and leaves the world unchanged."""
        p = (float(pose[0]), float(pose[1]), float(pose[2]) if len(pose) > 2 else None)  # type: ignore[misc]
        self._w.set_pose(name, p)

    def add(self, entry: str) -> None:
        """Adds a world entry given as ``.c3`` text, e.g.
        ``"(static crate :on ground :z 1 :pose (5 3 0) :box (1 1))"``."""
        self._w.add_entry(entry)

    def remove(self, name: str) -> None:
        """Removes a world entry."""
        self._w.remove_entry(name)

    @property
    def problem(self) -> Problem:
        """The problem as it stands now (every change applied)."""
        return Problem(self._w.problem_text(), self._name)

    @property
    def cached(self) -> int:
        """Freespace decompositions and sweep worlds held in the caches."""
        return int(self._w.cached())

    def render(self, plan: Optional[Plan] = None, contracts: Optional[str] = None) -> str:
        """SVG of the world, or of a plan of this world drawn over it."""
        if plan is not None:
            return plan.render(contracts)
        return self._w.render(contracts)

    def _repr_svg_(self) -> str:
        return self.render()

    def __repr__(self) -> str:
        return f"World({self._name!r})"

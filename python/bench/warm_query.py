"""Benchmark: a warm `c3c.World.query` against a fresh `c3c plan` process, for the toy problem
and for a navigation query through a 5-doorway world (`c3c gen doorways --doorways 5`): asked
again, and from varied starts.

    python python/bench/warm_query.py [--c3c target/debug/c3c] [--repeat 50]

Not a test: it prints the figures (median milliseconds) and the ratios. Every timed query is
read as a caller would read it: its status and its steps.
"""

import argparse
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import c3c

ROOT = Path(__file__).resolve().parents[2]


def median_ms(f, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1e3


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--c3c", default=str(ROOT / "target" / "debug" / "c3c"))
    ap.add_argument("--repeat", type=int, default=50)
    a = ap.parse_args()
    domain_path = ROOT / "domains" / "minitaur.c3"
    tmp = Path(tempfile.mkdtemp())
    doorways = tmp / "doorways-5.c3"
    subprocess.run([a.c3c, "gen", "doorways", "--doorways", "5", "--objects", "0", "-o", str(doorways)], check=True)
    nav = "(in-region minitaur (pose minitaur) goal-area)"
    cases = [
        # The toy problem: to the goal platform (a jump onto the cart it pushes first).
        ("toy", ROOT / "problems" / "toy.c3", None),
        # Five doorways: from the start, through the doorways, to the goal area.
        ("doorways-5", doorways, nav),
    ]
    domain = c3c.Domain.from_file(domain_path)
    print(f"{'query':<30} {'c3c plan process (ms)':>22} {'warm World.query (ms)':>22} {'ratio':>8}")
    for name, path, goal in cases:
        problem = c3c.Problem.from_file(path)
        world = c3c.World(domain, problem)
        first = world.query(goal=goal)
        assert first.solved, first.reason
        # The same query as a fresh process: `c3c plan` of the problem with the query's goal.
        text = problem.text
        if goal is not None:
            head = text[: text.index("(:goal")]
            text = f"{head}(:goal {goal}))\n"
        query_file = tmp / f"{name}-query.c3"
        query_file.write_text(text)
        cold = median_ms(lambda: subprocess.run(
            [a.c3c, "plan", str(domain_path), str(query_file)], check=True, capture_output=True), a.repeat)

        def ask(start=None):
            p = world.query(start=start, goal=goal)
            return p.solved and len(p.steps)

        warm = median_ms(ask, a.repeat)
        again = world.query(goal=goal)
        assert again.steps == first.steps
        print(f"{name + ', asked again':<30} {cold:>22.3f} {warm:>22.3f} {cold / warm:>7.1f}x")
        if goal is not None:
            # 20 starts on the ground near the world's: each a new problem for the world.
            m = re.search(r"\(robot \S+ [^()]*:pose \(([-\d.e]+) ([-\d.e]+)", problem.text)
            x0, y0 = float(m.group(1)), float(m.group(2))
            starts = [(x0 + 0.05 * (i % 5), y0 + 0.05 * (i // 5), 0.0) for i in range(20)]
            for s in starts:
                assert world.query(start=s, goal=goal).solved
            k = iter(range(10**9))
            varied = median_ms(lambda: ask(starts[next(k) % len(starts)]), a.repeat)
            print(f"{name + ', varied starts':<30} {cold:>22.3f} {varied:>22.3f} {cold / varied:>7.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())

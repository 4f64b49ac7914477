"""Benchmark: a warm `c3c.World.query` against a fresh `c3c plan` process, for a navigation
query on the toy problem and on a 5-doorway world (`c3c gen doorways --doorways 5`).

    python python/bench/warm_query.py [--c3c target/debug/c3c] [--repeat 50]

Not a test: it prints the figures (median milliseconds) and the ratio.
"""

import argparse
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
    cases = [
        # The toy problem: to the goal platform (a jump onto the cart it pushes first).
        ("toy", ROOT / "problems" / "toy.c3", None),
        # Five doorways: from the start, through the doorways, to the goal area.
        ("doorways-5", doorways, "(in-region minitaur (pose minitaur) goal-area)"),
    ]
    domain = c3c.Domain.from_file(domain_path)
    print(f"{'problem':<12} {'c3c plan process (ms)':>22} {'warm World.query (ms)':>22} {'ratio':>8}")
    for name, path, goal in cases:
        problem = c3c.Problem.from_file(path)
        world = c3c.World(domain, problem)
        first = world.query(goal=goal)
        assert first.solved, first.reason
        cold = median_ms(lambda: subprocess.run(
            [a.c3c, "plan", str(domain_path), str(path)], check=True, capture_output=True), a.repeat)
        warm = median_ms(lambda: world.query(goal=goal), a.repeat)
        again = world.query(goal=goal)
        assert again.steps == first.steps
        print(f"{name:<12} {cold:>22.3f} {warm:>22.3f} {cold / warm:>7.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())

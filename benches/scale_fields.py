"""The four field-* worlds of problems/scale/: run in that directory."""
import math, random

def obstacles(rng, n, keep, z):
    """n boxes in 30x30, clear of the keep-out disks (x, y, r) and of each other."""
    out = []
    tries = 0
    while len(out) < n:
        tries += 1
        w, h = round(rng.uniform(0.5, 1.8), 3), round(rng.uniform(0.5, 1.8), 3)
        x, y = round(rng.uniform(1.5, 28.5), 3), round(rng.uniform(1.5, 28.5), 3)
        th = round(rng.uniform(-1.5, 1.5), 3)
        r = math.hypot(w, h) / 2
        if any(math.hypot(x - kx, y - ky) < r + kr for kx, ky, kr in keep):
            continue
        if any(math.hypot(x - ox, y - oy) < r + orr + 1.0 for ox, oy, orr, *_ in out):
            continue
        out.append((x, y, r, w, h, th))
    return [f"    (static obstacle-{i+1} :on ground :z {z} :pose ({x} {y} {th}) :box ({w} {h}))"
            for i, (x, y, r, w, h, th) in enumerate(out)]

def world(name, comment, seed, keep, z, body, goal):
    rng = random.Random(seed)
    lines = [f"; {l}" for l in comment] + ["", f"(define (problem {name})", "  (:domain minitaur)", "  (:world",
             "    (surface ground :z 0 :polygon ((0 0) (30 0) (30 30) (0 30)))"]
    lines += obstacles(rng, 40, keep, z)
    lines += body
    lines[-1] += ")"
    lines += [f"  (:goal {goal}))", ""]
    return "\n".join(lines)

robot = "    (robot minitaur :on ground :pose (2 2 0) :radius 0.3 :max-jump-height 0.5 :max-jump-distance 1.0)"
gen = "Drawn once by benches/scale_fields.py (a fixed seed); 40 random boxes in a 30 m x 30 m room."
fields = {
 "field-block": (["A 30 m x 30 m world with 40 obstacles and 3 movables: push the block into the",
                  "goal area in the far corner; the two crates are in the way of nothing in particular.", gen], 1,
   [(2, 2, 2), (6, 20, 1.5), (15, 15, 1.5), (22, 6, 1.5), (27, 27, 2.5)], 1.5,
   ["    (movable block :on ground :z 0.4 :pose (6 20 0) :box (0.6 0.6))",
    "    (movable crate-1 :on ground :z 0.4 :pose (15 15 0.3) :box (0.8 0.6))",
    "    (movable crate-2 :on ground :z 0.4 :pose (22 6 -0.4) :box (0.7 0.7))",
    "    (region goal-area :on ground :polygon ((25.5 25.5) (28.5 25.5) (28.5 28.5) (25.5 28.5)))", robot],
   "(in-region block (pose block) goal-area)"),
 "field-climb": (["A 30 m x 30 m world with 40 obstacles and 3 movables: the goal platform (z = 1) is",
                  "too high for one jump from the ground (0.5 at most): push the step (z = 0.5) next to",
                  "it, climb the step, then jump onto the platform. The two crates are distractors.", gen], 2,
   [(2, 2, 2), (10, 22, 1.5), (20, 10, 1.5), (8, 8, 1.5), (26, 26, 3)], 1.5,
   ["    (static platform :on ground :z 1 :pose (26 26 0) :box (2 2))",
    "    (movable step :on ground :z 0.5 :pose (10 22 0) :box (1 1))",
    "    (movable crate-1 :on ground :z 0.5 :pose (20 10 0.5) :box (0.8 0.8))",
    "    (movable crate-2 :on ground :z 0.3 :pose (8 8 0) :box (0.6 1))", robot],
   "(= (on minitaur) platform)"),
 "field-two-blocks": (["A 30 m x 30 m world with 40 obstacles and 3 movables: two blocks each to their own",
                  "goal area (opposite corners); the third movable is a distractor.", gen], 3,
   [(2, 2, 2), (12, 4, 1.5), (4, 14, 1.5), (16, 16, 1.5), (27, 3, 2.5), (3, 27, 2.5)], 1.5,
   ["    (movable block-a :on ground :z 0.4 :pose (12 4 0) :box (0.6 0.6))",
    "    (movable block-b :on ground :z 0.4 :pose (4 14 0) :box (0.6 0.6))",
    "    (movable crate :on ground :z 0.4 :pose (16 16 0.2) :box (0.9 0.7))",
    "    (region area-a :on ground :polygon ((25.5 1) (28.5 1) (28.5 4.5) (25.5 4.5)))",
    "    (region area-b :on ground :polygon ((1 25.5) (4.5 25.5) (4.5 28.5) (1 28.5)))", robot],
   "(and (in-region block-a (pose block-a) area-a) (in-region block-b (pose block-b) area-b))"),
 "field-stairs": (["A 30 m x 30 m world with 40 tall obstacles and 3 movables: the goal platform",
                  "(z = 1.5) needs a staircase of two steps (z = 0.5 and 1) pushed next to it and to",
                  "each other; a crate is a distractor.", gen], 4,
   [(2, 2, 2), (8, 18, 1.5), (18, 8, 1.5), (14, 24, 1.5), (25, 25, 3.5)], 3,
   ["    (static platform :on ground :z 1.5 :pose (26 26 0) :box (2 2))",
    "    (movable low-step :on ground :z 0.5 :pose (8 18 0) :box (1 1))",
    "    (movable high-step :on ground :z 1 :pose (18 8 0) :box (1 1))",
    "    (movable crate :on ground :z 0.4 :pose (14 24 0.6) :box (0.8 0.8))", robot],
   "(= (on minitaur) platform)"),
}
for name, (comment, seed, keep, z, body, goal) in fields.items():
    open(f"{name}.c3", "w").write(world(name, comment, seed, keep, z, body, goal))

//! Timings of the geometry kernel (they moved here from ignored tests that only printed):
//! `cargo bench --bench geometry`. A plain program (`harness = false`): each case runs a few
//! times and the median is printed.

use c3c::geometry::route::shortest_route;
use c3c::geometry::{Freespace, Polygon, SweepWorld};

fn main() {
    freespace_50_worlds();
    capsule_free_100k();
    for n in [1_000, 10_000, 100_000] {
        validate_star(n);
    }
    route_across_60_boxes();
}

/// Runs `f` 5 times and prints the median wall time.
fn time<T>(name: &str, mut f: impl FnMut() -> T) {
    let mut ms: Vec<f64> = (0..5)
        .map(|_| {
            let start = std::time::Instant::now();
            std::hint::black_box(f());
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    println!("{name:<28} {:>10.3} ms", ms[2]);
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
    Polygon {
        points: vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]],
    }
}

/// A 10 m square with `count` 0.5 m boxes at pseudo-random places (xorshift from `seed`).
fn random_world(seed: u64, count: usize) -> (Polygon, Vec<Polygon>) {
    let mut state = seed.max(1);
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let obstacles = (0..count)
        .map(|_| {
            let (x, y) = (9.5 * next(), 9.5 * next());
            rect(x, y, x + 0.5, y + 0.5)
        })
        .collect();
    (rect(0.0, 0.0, 10.0, 10.0), obstacles)
}

/// `Freespace::compute` on 50 worlds of 20 boxes (radius 0.3).
fn freespace_50_worlds() {
    let worlds: Vec<_> = (1..=50u64).map(|s| random_world(s * 104_729, 20)).collect();
    time("freespace, 50 worlds", || {
        worlds
            .iter()
            .map(|(support, obstacles)| Freespace::compute(support, 0.3, obstacles).len())
            .sum::<usize>()
    });
}

/// 100,000 `SweepWorld::capsule_free` tests among 20 boxes.
fn capsule_free_100k() {
    let support = rect(0.0, 0.0, 10.0, 10.0);
    let obstacles: Vec<Polygon> = (0..20)
        .map(|i| {
            let (x, y) = ((i * 37 % 19) as f64 * 0.5, (i * 53 % 17) as f64 * 0.55);
            rect(x, y, x + 0.5, y + 0.5)
        })
        .collect();
    let w = SweepWorld::new(&support, &obstacles);
    time("capsule_free x 100,000", || {
        (0..100_000)
            .filter(|i| {
                let t = *i as f64 * 0.001;
                let a = [5.0 + 4.0 * t.cos(), 5.0 + 4.0 * t.sin()];
                let b = [5.0 + 4.0 * (1.7 * t).sin(), 5.0 + 4.0 * (2.3 * t).cos()];
                w.capsule_free(a, b, 0.3)
            })
            .count()
    });
}

/// `Polygon::new` on a star-shaped ring of `n` vertices (the broad phase keeps it near
/// `n log n`).
fn validate_star(n: usize) {
    let ring: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            let r = if k % 2 == 0 { 10.0 } else { 9.0 };
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    time(&format!("Polygon::new, {n} vertices"), || {
        Polygon::new(ring.clone()).is_ok()
    });
}

/// A shortest route across the freespace of a world of 60 boxes.
fn route_across_60_boxes() {
    let (support, obstacles) = random_world(12_345, 60);
    let free = Freespace::compute(&support, 0.2, &obstacles);
    let (a, b) = ([0.3, 0.3], [9.7, 9.7]);
    let comp = free
        .component_of(a, 1e-6)
        .and_then(|i| free.components().get(i).cloned());
    time("shortest route, 60 boxes", || {
        comp.as_ref().and_then(|c| shortest_route(c, a, b))
    });
}

//! Tests of the figures, by role: tick and legend labels, the points kept of lines and paths,
//! pixel diffs of the drawings against plotters' own, and the two drawings of a figure with the
//! files they write. The streams and paths they share are here.

mod labels;
mod passes;
mod pixels;
mod points;

use super::Path3;

/// A xorshift stream of `n` values in `0..m`.
fn stream(n: usize, m: u64, seed: u64) -> Vec<i32> {
    let mut x = seed;
    (0..n)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % m) as i32
        })
        .collect()
}

/// A descending helix of `n` points, `step` rad apart: a 3-D path for the test figures.
fn helix(n: usize, step: f64) -> Path3 {
    Path3 {
        label: "helix".into(),
        points: (0..n)
            .map(|i| {
                let a = i as f64 * step;
                (a.cos(), a.sin(), -0.05 * a)
            })
            .collect(),
    }
}

//! The sampling plans: LHS strata and permutations, the Sobol net, and cases that do not
//! depend on `samples`.

use super::{normal, uniform};
use crate::dispersion::mixing::splitmix64;
use crate::dispersion::permutation::IndexPermutation;
use crate::dispersion::{DisperseSpec, Dispersion, KeySpec, Sampling};

#[test]
fn lhs_fills_every_stratum_once() {
    for n in [1, 2, 7, 1000, 4097] {
        let specs = [
            uniform("a", 0.0, 1.0),
            DisperseSpec {
                key: KeySpec::Many(vec!["b".into(), "c".into(), "d".into()]),
                ..normal("", 0.0, 1.0)
            },
        ];
        let d = Dispersion::new(&specs, Sampling::Lhs, n, 11).unwrap();
        assert_eq!(d.dimensions(), 4);
        let mut hit = vec![vec![0u32; n]; 4];
        for k in 0..n {
            for (dim, u) in d.uniforms(k).into_iter().enumerate() {
                assert!((0.0..1.0).contains(&u));
                hit[dim][(u * n as f64).floor() as usize] += 1;
            }
        }
        assert!(hit.iter().flatten().all(|&h| h == 1), "n = {n}");
        // The dimensions are not the same permutation.
        if n > 2 {
            let col = |dim: usize| -> Vec<u64> {
                (0..n)
                    .map(|k| (d.uniforms(k)[dim] * n as f64) as u64)
                    .collect()
            };
            assert_ne!(col(0), col(1));
        }
    }
}

#[test]
fn the_index_permutation_is_a_bijection_of_every_size() {
    for n in (1..=300).chain([511, 512, 513, 4097, 65_537]) {
        for key in [0, 1, 0xDEAD_BEEF] {
            let p = IndexPermutation::new(n, key);
            let mut seen = vec![false; n as usize];
            for i in 0..n {
                let j = p.at(i);
                assert!(j < n, "n = {n}: {i} -> {j}");
                assert!(!seen[j as usize], "n = {n}, key {key}: {j} twice");
                seen[j as usize] = true;
            }
        }
    }
    // Other keys, other permutations.
    let image = |key| {
        (0..1000)
            .map(|i| IndexPermutation::new(1000, key).at(i))
            .collect::<Vec<_>>()
    };
    assert_ne!(image(1), image(2));
}

/// Spearman's rank correlation of two permutations of `0..n` given as ranks.
fn rank_correlation(a: &[u64], b: &[u64]) -> f64 {
    let n = a.len() as f64;
    let d2: f64 = a
        .iter()
        .zip(b)
        .map(|(&x, &y)| (x as f64 - y as f64).powi(2))
        .sum();
    1.0 - 6.0 * d2 / (n * (n * n - 1.0))
}

#[test]
fn lhs_dimensions_are_independent_permutations() {
    // Rank correlations between dimensions and with the case index are those of random
    // permutations (sd 1 / sqrt(n - 1)), and every pair of dimensions fills an 8 x 8 grid
    // of cells evenly (chi-square with 63 degrees of freedom below its 0.1 % point, 103.4).
    let n = 6400;
    let specs: Vec<DisperseSpec> = (0..4)
        .map(|i| uniform(&format!("k{i}"), 0.0, 1.0))
        .collect();
    for seed in [0, 5] {
        let d = Dispersion::new(&specs, Sampling::Lhs, n, seed).unwrap();
        let cols: Vec<Vec<u64>> = (0..4)
            .map(|dim| {
                (0..n)
                    .map(|k| (d.uniforms(k)[dim] * n as f64) as u64)
                    .collect()
            })
            .collect();
        let index: Vec<u64> = (0..n as u64).collect();
        let limit = 4.0 / (n as f64 - 1.0).sqrt();
        for a in 0..4 {
            let r = rank_correlation(&cols[a], &index);
            assert!(r.abs() < limit, "seed {seed}: dimension {a} against k: {r}");
            for b in a + 1..4 {
                let r = rank_correlation(&cols[a], &cols[b]);
                assert!(r.abs() < limit, "seed {seed}: dimensions {a}, {b}: {r}");
                let mut cells = [0u32; 64];
                for k in 0..n {
                    cells[(cols[a][k] * 8 / n as u64 * 8 + cols[b][k] * 8 / n as u64) as usize] +=
                        1;
                }
                let e = n as f64 / 64.0;
                let chi2: f64 = cells.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
                assert!(
                    chi2 < 103.4,
                    "seed {seed}: dimensions {a}, {b}: chi2 = {chi2}"
                );
            }
        }
    }
}

#[test]
fn lhs_of_the_most_samples_holds_nothing_per_case() {
    // 2^32 cases of 6 dimensions: a stored permutation would be 96 GiB; the computed one
    // draws any case at once, and distinct cases fall in distinct strata.
    let n = 1usize << 32;
    let specs: Vec<DisperseSpec> = (0..6)
        .map(|i| uniform(&format!("k{i}"), 0.0, 1.0))
        .collect();
    let d = Dispersion::new(&specs, Sampling::Lhs, n, 9).unwrap();
    let cases: Vec<usize> = (0..2000)
        .map(|j| (splitmix64(j) % n as u64) as usize)
        .chain([0, 1, n - 2, n - 1])
        .collect();
    for dim in 0..6 {
        let mut strata: Vec<u64> = cases
            .iter()
            .map(|&k| {
                let u = d.uniforms(k)[dim];
                assert!((0.0..1.0).contains(&u));
                (u * n as f64).floor() as u64
            })
            .collect();
        let mut ks = cases.clone();
        ks.sort_unstable();
        ks.dedup();
        strata.sort_unstable();
        strata.dedup();
        assert_eq!(
            strata.len(),
            ks.len(),
            "two cases share a stratum of dimension {dim}"
        );
    }
    assert!(Dispersion::new(&specs, Sampling::Lhs, n + 1, 9).is_err());
}

#[test]
fn sobol_is_a_net() {
    // Any two-dimensional projection of the first 2^m points of dimensions 0 and 1 puts
    // exactly one point in each elementary box of 2^a x 2^(m-a), for every a.
    let specs = [uniform("a", 0.0, 1.0), uniform("b", 0.0, 1.0)];
    for m in [4u32, 8, 10, 12] {
        let n = 1usize << m;
        let d = Dispersion::new(&specs, Sampling::Sobol, n, 5).unwrap();
        let pts: Vec<Vec<f64>> = (0..n).map(|k| d.uniforms(k)).collect();
        for a in 0..=m {
            let (nx, ny) = (1usize << a, 1usize << (m - a));
            let mut hit = vec![0u32; n];
            for p in &pts {
                let i = (p[0] * nx as f64) as usize;
                let j = (p[1] * ny as f64) as usize;
                hit[i * ny + j] += 1;
            }
            assert!(hit.iter().all(|&h| h == 1), "m = {m}, {nx} x {ny} boxes");
        }
    }
    // Random sampling is not (with overwhelming probability).
    let d = Dispersion::new(&specs, Sampling::Random, 256, 5).unwrap();
    let mut hit = vec![0u32; 256];
    for k in 0..256 {
        let u = d.uniforms(k);
        hit[(u[0] * 16.0) as usize * 16 + (u[1] * 16.0) as usize] += 1;
    }
    assert!(hit.iter().any(|&h| h != 1));
}

#[test]
fn random_and_sobol_cases_do_not_depend_on_samples() {
    let specs = [normal("a", 0.0, 1.0), uniform("b", 0.0, 1.0)];
    for sampling in [Sampling::Random, Sampling::Sobol] {
        let short = Dispersion::new(&specs, sampling, 10, 1).unwrap();
        let long = Dispersion::new(&specs, sampling, 1000, 1).unwrap();
        for k in 0..10 {
            assert_eq!(short.draw(k), long.draw(k));
        }
    }
}

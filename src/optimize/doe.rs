//! Design-of-experiments plans in the unit cube and as designs of a space: full factorial,
//! Latin hypercube with the maximin choice, and Owen-scrambled Sobol points.
//!
//! Every plan is deterministic for its seed. The points of a categorical space are listed
//! pattern by pattern (the order of `space.patterns`), each pattern with its own active
//! variables; the index of a point in the returned list is its index in `results.csv`.
//!
//! References: McKay, Beckman & Conover (1979), Technometrics 21, 239 (Latin hypercube);
//! Johnson, Moore & Ylvisaker (1990), J. Stat. Plan. Inference 26, 131 (maximin distance);
//! Burley (2020), JCGT 9(4) "Practical hash-based Owen scrambling" (the `sobol_burley` crate).

use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{CimtError, Result};
use crate::optimize::plan::{DoeKind, DoeSection};
use crate::optimize::space::{Design, DesignSpace};

/// Largest dimension of the Sobol sequence of `sobol_burley`.
pub const SOBOL_MAX_DIMENSIONS: usize = 256;

/// `levels^d` grid points `k / (levels - 1)` in `[0, 1]^d`, the first coordinate varying
/// slowest.
pub fn full_factorial(d: usize, levels: usize) -> Vec<Vec<f64>> {
    let mut out = vec![Vec::with_capacity(d)];
    for _ in 0..d {
        let mut next = Vec::with_capacity(out.len() * levels);
        for p in &out {
            for k in 0..levels {
                let mut q = p.clone();
                q.push(if levels > 1 {
                    k as f64 / (levels - 1) as f64
                } else {
                    0.5
                });
                next.push(q);
            }
        }
        out = next;
    }
    out
}

/// One random Latin hypercube of `n` points in `[0, 1]^d`: in every dimension each stratum
/// `[j/n, (j+1)/n)` holds exactly one point, placed uniformly inside it.
pub fn latin_hypercube(n: usize, d: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
    let mut pts = vec![vec![0.0; d]; n];
    for k in 0..d {
        let mut perm: Vec<usize> = (0..n).collect();
        perm.shuffle(rng);
        for (i, p) in pts.iter_mut().enumerate() {
            let r: f64 = rng.random();
            p[k] = (perm[i] as f64 + r) / n as f64;
        }
    }
    pts
}

/// Smallest pairwise Euclidean distance of a point set (infinite for fewer than 2 points).
pub fn min_pairwise_distance(pts: &[Vec<f64>]) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..pts.len() {
        for j in i + 1..pts.len() {
            let d2: f64 = pts[i]
                .iter()
                .zip(&pts[j])
                .map(|(a, b)| (a - b).powi(2))
                .sum();
            best = best.min(d2);
        }
    }
    best.sqrt()
}

/// The maximin Latin hypercube: of `candidates` random hypercubes drawn from a ChaCha8 stream
/// seeded with `seed`, the one with the largest smallest pairwise distance (first on ties).
pub fn latin_hypercube_maximin(n: usize, d: usize, candidates: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut best = latin_hypercube(n, d, &mut rng);
    let mut best_d = min_pairwise_distance(&best);
    for _ in 1..candidates {
        let c = latin_hypercube(n, d, &mut rng);
        let dist = min_pairwise_distance(&c);
        if dist > best_d {
            best = c;
            best_d = dist;
        }
    }
    best
}

/// The first `n` points of the Owen-scrambled Sobol sequence in `d <= 256` dimensions with
/// scramble seed `seed` (Burley 2020). For `n = 2^m` each dimension holds exactly one point in
/// every interval `[j/n, (j+1)/n)`.
pub fn sobol(n: usize, d: usize, seed: u32) -> Result<Vec<Vec<f64>>> {
    if d > SOBOL_MAX_DIMENSIONS {
        return Err(CimtError::invalid(
            "space.variables",
            d,
            format!("at most {SOBOL_MAX_DIMENSIONS} variables for a Sobol plan"),
        ));
    }
    if n > u32::MAX as usize {
        return Err(CimtError::invalid("doe.points", n, "at most 2^32 - 1"));
    }
    Ok((0..n as u32)
        .map(|i| {
            (0..d as u32)
                .map(|k| f64::from(sobol_burley::sample(i, k, seed)))
                .collect()
        })
        .collect())
}

/// Seed of the `k`-th pattern's plan (distinct streams per pattern).
fn pattern_seed(seed: u64, k: usize) -> u64 {
    seed.wrapping_add((k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

/// The designs of a DOE section over a space, pattern by pattern.
pub fn designs(space: &DesignSpace, doe: &DoeSection) -> Result<Vec<Design>> {
    let mut out = Vec::new();
    for (k, pattern) in space.pattern_levels().into_iter().enumerate() {
        let d = space.active(pattern.as_deref()).len();
        let seed = pattern_seed(doe.seed, k);
        let pts = match doe.kind {
            DoeKind::FullFactorial => full_factorial(d, doe.levels),
            DoeKind::LatinHypercube => latin_hypercube_maximin(doe.points, d, doe.candidates, seed),
            DoeKind::Sobol => sobol(doe.points, d, (seed ^ (seed >> 32)) as u32)?,
        };
        out.extend(pts.iter().map(|u| space.design(pattern.as_deref(), u)));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_factorial_is_the_grid() {
        let g = full_factorial(2, 3);
        assert_eq!(g.len(), 9);
        assert_eq!(g[0], vec![0.0, 0.0]);
        assert_eq!(g[1], vec![0.0, 0.5]);
        assert_eq!(g[8], vec![1.0, 1.0]);
        assert_eq!(full_factorial(0, 4), vec![Vec::<f64>::new()]);
    }

    #[test]
    fn latin_hypercube_has_one_point_per_stratum_and_maximin_helps() {
        let (n, d) = (20, 4);
        let pts = latin_hypercube_maximin(n, d, 16, 7);
        for k in 0..d {
            let mut strata: Vec<usize> = pts.iter().map(|p| (p[k] * n as f64) as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..n).collect::<Vec<_>>(), "dimension {k}");
        }
        assert_eq!(pts, latin_hypercube_maximin(n, d, 16, 7), "deterministic");
        assert_ne!(pts, latin_hypercube_maximin(n, d, 16, 8), "seed matters");
        // The maximin choice is at least as spread as the first candidate alone.
        let single = latin_hypercube_maximin(n, d, 1, 7);
        assert!(min_pairwise_distance(&pts) >= min_pairwise_distance(&single));
    }

    #[test]
    fn sobol_points_are_balanced_per_dimension() {
        let n = 32;
        let pts = sobol(n, 5, 3).unwrap();
        for k in 0..5 {
            let mut strata: Vec<usize> = pts.iter().map(|p| (p[k] * n as f64) as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..n).collect::<Vec<_>>(), "dimension {k}");
        }
        // Pairs of dimensions form a (0, m, 2)-net in base 2: 4 x 8 boxes hold one point each.
        let mut boxes = vec![0; 32];
        for p in &pts {
            boxes[(p[0] * 4.0) as usize * 8 + (p[1] * 8.0) as usize] += 1;
        }
        assert!(boxes.iter().all(|&c| c == 1), "{boxes:?}");
        assert_ne!(pts, sobol(n, 5, 4).unwrap());
    }
}

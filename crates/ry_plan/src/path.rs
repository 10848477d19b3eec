//! Paths as lists of joint vectors: lengths, RAI's index-linear resampling, densifying,
//! and shortcutting.

use crate::rng::Rng;
use crate::{PlanError, Result};

/// Euclidean distance of two joint vectors.
#[must_use]
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Summed segment lengths.
#[must_use]
pub fn length(path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| distance(&w[0], &w[1])).sum()
}

/// RAI's `path_resampleLinear`: `t` rows, row i at index position i·(K − 1)/(t − 1) of the
/// K given rows, linearly interpolated between neighbours (so evenly spaced in index, not
/// in arc length); the last row is the last given one.
///
/// # Errors
/// An empty path, or `t` = 0.
pub fn resample_linear(path: &[Vec<f64>], t: usize) -> Result<Vec<Vec<f64>>> {
    let Some(last) = path.last() else {
        return Err(PlanError::invalid(
            "get_resampledPath",
            "there is no path (solve first, or it failed)",
        ));
    };
    if t == 0 {
        return Err(PlanError::invalid("get_resampledPath", "needs at least 1 row"));
    }
    if t == 1 {
        return Ok(vec![last.clone()]);
    }
    let k = path.len();
    let mut out = Vec::with_capacity(t);
    for i in 0..t - 1 {
        let s = i as f64 / (t - 1) as f64 * (k - 1) as f64;
        let i0 = (s.floor() as usize).min(k - 1);
        let i1 = (i0 + 1).min(k - 1);
        let a = s - i0 as f64;
        let (p, q) = (&path[i0], &path[i1]);
        out.push(p.iter().zip(q).map(|(x, y)| (1.0 - a) * x + a * y).collect());
    }
    out.push(last.clone());
    Ok(out)
}

/// Inserts evenly spaced points into every segment longer than `max_step`, so that
/// consecutive rows are at most `max_step` apart; existing rows are kept.
#[must_use]
pub fn densify(path: &[Vec<f64>], max_step: f64) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(path.len());
    for (i, q) in path.iter().enumerate() {
        if let Some(prev) = i.checked_sub(1).and_then(|j| path.get(j)) {
            let d = distance(prev, q);
            let pieces = if max_step > 0.0 {
                (d / max_step).ceil().max(1.0) as usize
            } else {
                1
            };
            for k in 1..pieces {
                let s = k as f64 / pieces as f64;
                out.push(prev.iter().zip(q).map(|(a, b)| a + s * (b - a)).collect());
            }
        }
        out.push(q.clone());
    }
    out
}

/// Random shortcutting: `attempts` times, two rows i < j − 1 are drawn and, when the
/// straight edge between them is feasible (`edge_ok`), the rows between are removed. The
/// end rows never change.
///
/// # Errors
/// Whatever `edge_ok` returns.
pub fn shortcut(
    path: &mut Vec<Vec<f64>>,
    rng: &mut Rng,
    attempts: usize,
    mut edge_ok: impl FnMut(&[f64], &[f64]) -> Result<bool>,
) -> Result<()> {
    for _ in 0..attempts {
        let k = path.len();
        if k < 3 {
            break;
        }
        let i = rng.below(k - 2);
        let j = i + 2 + rng.below(k - i - 2);
        if edge_ok(&path[i], &path[j])? {
            path.drain(i + 1..j);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resampling_is_linear_in_index_and_keeps_the_ends() {
        let p = vec![vec![0.0], vec![1.0], vec![3.0]];
        let r = resample_linear(&p, 5).unwrap();
        let flat: Vec<f64> = r.iter().map(|v| v[0]).collect();
        assert_eq!(flat, vec![0.0, 0.5, 1.0, 2.0, 3.0]);
        assert_eq!(resample_linear(&p, 1).unwrap(), vec![vec![3.0]]);
        assert!(resample_linear(&[], 3).is_err());
    }

    #[test]
    fn densify_bounds_the_steps() {
        let p = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 0.05]];
        let d = densify(&p, 0.3);
        assert_eq!(d.len(), 1 + 4 + 1);
        assert!(d.windows(2).all(|w| distance(&w[0], &w[1]) <= 0.3 + 1e-12));
        assert!((length(&d) - length(&p)).abs() < 1e-12);
    }

    #[test]
    fn shortcut_with_free_space_leaves_the_ends() {
        let mut p: Vec<Vec<f64>> = (0..10)
            .map(|i| vec![f64::from(i), (f64::from(i) * 1.3).sin()])
            .collect();
        let mut rng = Rng::new(3);
        shortcut(&mut p, &mut rng, 100, |_, _| Ok(true)).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p[0], vec![0.0, 0.0]);
        assert_eq!(p[1][0], 9.0);
    }
}

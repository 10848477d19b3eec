//! What the integration tests of the workspace share, so each exists once: the paths of
//! the repository's models and fixtures ([`model`], [`fixture`]), seeded geometric draws
//! on the workspace's one generator ([`Rng`], over [`ry_rand::SplitMix64`]), and
//! central-difference Jacobians of any function of a vector
//! ([`central_difference_jacobian`], [`relative_error`]).
//!
//! A dev-dependency only (`publish = false`). It depends on no crate of the workspace but
//! `ry_rand`, so every crate's tests can use it without building a second copy of the
//! crate under test.
//!
//! ```
//! use ry_testutil::{central_difference_jacobian, relative_error, Rng};
//!
//! let mut rng = Rng::new(7);
//! let x0 = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)];
//! let f = |x: &[f64]| vec![x[0] * x[1], x[0].sin()];
//! let fd = central_difference_jacobian(&x0, 1e-6, f);
//! let exact = nalgebra::DMatrix::from_row_slice(2, 2, &[x0[1], x0[0], x0[0].cos(), 0.0]);
//! assert!(relative_error(&exact, &fd) < 1e-8);
//! ```

use nalgebra::{DMatrix, Isometry3, Translation3, UnitQuaternion, Vector3};
use ry_rand::SplitMix64;
use std::path::{Path, PathBuf};

/// The repository's root directory (where `models/` and `tests/` are), without `..` in
/// it, so paths in messages and snapshots read plainly.
#[must_use]
pub fn repository_root() -> PathBuf {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    crate_dir
        .ancestors()
        .nth(2)
        .map_or_else(|| crate_dir.join("../.."), Path::to_path_buf)
}

/// A file or directory under the repository's `models/` (`model("panda/panda.g")`).
#[must_use]
pub fn model(rel: &str) -> PathBuf {
    repository_root().join("models").join(rel)
}

/// A file or directory under the repository's test fixtures, `tests/fixtures/`
/// (`fixture("urdf/all_joints.urdf")`).
#[must_use]
pub fn fixture(rel: &str) -> PathBuf {
    repository_root().join("tests/fixtures").join(rel)
}

/// The workspace's [`SplitMix64`] with the draws geometric tests need: deterministic, so
/// every run checks the same cases.
#[derive(Debug, Clone)]
pub struct Rng(SplitMix64);

impl Rng {
    /// The generator of `seed`.
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self(SplitMix64::new(seed))
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform(lo, hi)
    }

    /// Uniform in `0 … n − 1` (`n ≥ 1`).
    pub fn below(&mut self, n: usize) -> usize {
        self.0.below(n)
    }

    /// A standard normal sample.
    pub fn normal(&mut self) -> f64 {
        self.0.normal()
    }

    /// Each coordinate uniform in `[-half_range, half_range)`.
    pub fn vector(&mut self, half_range: f64) -> Vector3<f64> {
        Vector3::new(
            self.uniform(-half_range, half_range),
            self.uniform(-half_range, half_range),
            self.uniform(-half_range, half_range),
        )
    }

    /// A direction uniform on the unit sphere (a normalized Gaussian vector).
    pub fn unit_vector(&mut self) -> Vector3<f64> {
        loop {
            let v = Vector3::new(self.normal(), self.normal(), self.normal());
            if let Some(v) = v.try_normalize(1e-6) {
                return v;
            }
        }
    }

    /// A rotation from a random quaternion (coordinates uniform in `[-1, 1)`, norm at least
    /// 0.1).
    pub fn rotation(&mut self) -> UnitQuaternion<f64> {
        loop {
            let q = nalgebra::Quaternion::new(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            if q.norm() > 0.1 {
                return UnitQuaternion::from_quaternion(q);
            }
        }
    }

    /// A pose: translation by [`Rng::vector`], rotation by [`Rng::rotation`].
    pub fn pose(&mut self, half_range: f64) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.vector(half_range)), self.rotation())
    }

    /// A vector with coordinate `i` uniform in `[lo[i] + margin, hi[i] - margin)` where
    /// `lo[i] < hi[i]` (a limited coordinate), else in `[-unlimited, unlimited)`.
    pub fn within_limits(&mut self, lo: &[f64], hi: &[f64], margin: f64, unlimited: f64) -> Vec<f64> {
        lo.iter()
            .zip(hi)
            .map(|(&l, &h)| {
                if l < h {
                    self.uniform(l + margin, h - margin)
                } else {
                    self.uniform(-unlimited, unlimited)
                }
            })
            .collect()
    }
}

/// The central-difference Jacobian `(f(x + h e_i) − f(x − h e_i)) / 2h` of `f` at `x0`
/// (rows: the outputs, columns: the coordinates).
///
/// # Panics
/// If the output's length changes under a perturbation (a test failure).
pub fn central_difference_jacobian(
    x0: &[f64],
    h: f64,
    mut f: impl FnMut(&[f64]) -> Vec<f64>,
) -> DMatrix<f64> {
    let mut x = x0.to_vec();
    let mut columns: Vec<Vec<f64>> = Vec::with_capacity(x0.len());
    let mut rows = None;
    for i in 0..x0.len() {
        x[i] = x0[i] + h;
        let plus = f(&x);
        x[i] = x0[i] - h;
        let minus = f(&x);
        x[i] = x0[i];
        let m = *rows.get_or_insert(plus.len());
        assert!(
            plus.len() == m && minus.len() == m,
            "the output's length changed under a perturbation of coordinate {i}: {m}, {}, {}",
            plus.len(),
            minus.len()
        );
        columns.push(
            plus.iter()
                .zip(&minus)
                .map(|(p, q)| (p - q) / (2.0 * h))
                .collect(),
        );
    }
    let m = rows.unwrap_or(0);
    DMatrix::from_fn(m, x0.len(), |r, c| columns[c][r])
}

/// `max |A − B| / max(1, max |A|)`: the error of `fd` relative to the scale of `exact`.
///
/// # Panics
/// If the shapes differ (a test failure).
#[must_use]
pub fn relative_error(exact: &DMatrix<f64>, fd: &DMatrix<f64>) -> f64 {
    assert_eq!(exact.shape(), fd.shape(), "Jacobian shapes differ");
    let scale = exact.amax().max(1.0);
    (exact - fd).amax() / scale
}

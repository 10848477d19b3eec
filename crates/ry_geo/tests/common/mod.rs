//! Helpers shared by the integration tests: a seeded generator and tolerance checks.

#![allow(dead_code)]

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use ry_geo::PairDistance;
use ry_rand::SplitMix64;

/// The workspace's SplitMix64 with the geometric draws these tests need: deterministic
/// and dependency-free, so every run checks the same cases.
pub(crate) struct Rng(SplitMix64);

impl Rng {
    pub(crate) fn new(seed: u64) -> Self {
        Self(SplitMix64::new(seed))
    }

    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in [lo, hi).
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform(lo, hi)
    }

    pub(crate) fn vector(&mut self, half_range: f64) -> Vector3<f64> {
        Vector3::new(
            self.uniform(-half_range, half_range),
            self.uniform(-half_range, half_range),
            self.uniform(-half_range, half_range),
        )
    }

    pub(crate) fn rotation(&mut self) -> UnitQuaternion<f64> {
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

    pub(crate) fn pose(&mut self, half_range: f64) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.vector(half_range)), self.rotation())
    }
}

pub(crate) fn assert_close(actual: f64, expected: f64, tol: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= tol,
        "{what}: got {actual}, expected {expected} (tol {tol})"
    );
}

pub(crate) fn assert_point(actual: &Point3<f64>, expected: [f64; 3], tol: f64, what: &str) {
    let e = Point3::from(expected);
    assert!(
        (actual - e).norm() <= tol,
        "{what}: got {actual:?}, expected {e:?} (tol {tol})"
    );
}

pub(crate) fn assert_vector(actual: &Vector3<f64>, expected: [f64; 3], tol: f64, what: &str) {
    let e = Vector3::from(expected);
    assert!(
        (actual - e).norm() <= tol,
        "{what}: got {actual:?}, expected {e:?} (tol {tol})"
    );
}

/// The invariants every result must satisfy: unit normal, finite values, and
/// `p1 − p2 = distance · normal`.
pub(crate) fn assert_consistent(r: &PairDistance, tol: f64, what: &str) {
    assert!(r.distance.is_finite(), "{what}: distance not finite: {r:?}");
    assert!(
        (r.normal.norm() - 1.0).abs() < 1e-9,
        "{what}: normal not unit: {r:?}"
    );
    let residual = (r.vector() - r.normal * r.distance).norm();
    assert!(
        residual <= tol,
        "{what}: p1 - p2 != d n (residual {residual}): {r:?}"
    );
}

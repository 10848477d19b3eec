//! Helpers shared by the integration tests of ry_geo: the workspace's seeded generator
//! (`ry_testutil::Rng`) and tolerance checks.

#![allow(
    dead_code,
    unused_imports,
    reason = "each test binary uses a different subset"
)]

use nalgebra::{Point3, Vector3};
use ry_geo::PairDistance;

/// The seeded generator with the geometric draws of the workspace's tests.
pub(crate) use ry_testutil::Rng;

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

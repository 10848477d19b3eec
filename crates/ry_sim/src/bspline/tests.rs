//! The spline's unit tests: values, derivatives, basis matrices and edits against recorded
//! robotic 0.4.2 outputs and finite differences; errors instead of panics.

use super::*;

#[test]
fn from_parts_gives_back_the_spline() {
    let mut b = BSpline::new();
    b.set(
        3,
        &[0.0, 1.0, 2.0, 0.5, 3.0, -1.0],
        2,
        &[0.0, 1.0, 3.0],
        None,
        None,
    )
    .unwrap();
    let c = BSpline::from_parts(b.degree(), b.knots().to_vec(), b.ctrl_points().to_vec(), b.dim()).unwrap();
    for t in [-1.0, 0.0, 0.3, 1.7, 3.0, 4.0] {
        assert_eq!(c.eval(t, 1).unwrap(), b.eval(t, 1).unwrap());
    }
    assert!(BSpline::from_parts(3, Vec::new(), Vec::new(), 0).is_ok());
    assert!(BSpline::from_parts(2, vec![0.0, 0.0, 1.0], Vec::new(), 0).is_ok());
    assert!(BSpline::from_parts(3, vec![0.0, 1.0, 0.5], Vec::new(), 0).is_err());
    assert!(BSpline::from_parts(3, b.knots().to_vec(), vec![1.0; 3], 2).is_err());
    assert!(BSpline::from_parts(3, b.knots().to_vec(), vec![f64::NAN; 14], 2).is_err());
}

fn close(a: &[f64], b: &[f64], tol: f64) {
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() <= tol, "{a:?} vs {b:?}");
    }
}

fn spline(degree: usize, points: &[f64], times: &[f64]) -> BSpline {
    let mut b = BSpline::new();
    b.set(degree, points, 1, times, None, None).unwrap();
    b
}

// Values recorded from robotic 0.4.2.
#[test]
fn cubic_matches_robotic() {
    let b = spline(3, &[0.0, 1.0, 2.0], &[0.0, 1.0, 2.0]);
    close(b.knots(), &[0., 0., 0., 0., 1., 2., 2., 2., 2.], 0.0);
    close(b.ctrl_points(), &[0., 0., 1., 2., 2.], 0.0);
    close(
        &b.eval_many(&[0.0, 0.5, 1.0, 1.5, 2.0], 0).unwrap(),
        &[0., 0.3125, 1., 1.6875, 2.],
        1e-12,
    );
    let b = spline(3, &[0.0, 1.0, 3.0, 2.0], &[0.0, 1.0, 2.0, 4.0]);
    close(
        &b.eval_many(&[0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0], 0).unwrap(),
        &[
            0.,
            0.3125,
            1.,
            1.715_277_777_777_777_7,
            2.222_222_222_222_222_3,
            2.277_777_777_777_777_7,
            2.,
        ],
        1e-12,
    );
    close(
        &b.eval_many(&[0.5, 2.0], 1).unwrap(),
        &[1.125, 0.666_666_666_666_666_6],
        1e-12,
    );
    close(&b.eval3(0.5).unwrap(), &[0.3125, 1.125, 1.5], 1e-12);
    // outside: the end points, derivatives 0 (also at t = end)
    close(&b.eval_many(&[-1.0, 5.0], 0).unwrap(), &[0., 2.], 0.0);
    close(&b.eval_many(&[-1.0, 4.0, 5.0], 1).unwrap(), &[0., 0., 0.], 0.0);
    let b = spline(2, &[0.0, 1.0, 3.0, 2.0], &[0.0, 1.0, 2.0, 4.0]);
    close(b.knots(), &[0., 0., 0., 0.5, 1.5, 3., 4., 4., 4.], 0.0);
}

#[test]
fn boundary_velocities_and_single_points() {
    let mut b = BSpline::new();
    b.set(
        3,
        &[0.0, 1.0, 3.0],
        1,
        &[0.0, 1.0, 2.0],
        Some(&[2.0]),
        Some(&[-1.0]),
    )
    .unwrap();
    close(b.ctrl_points(), &[0., 2.0 / 3.0, 1., 10.0 / 3.0, 3.], 1e-12);
    close(&b.eval(0.0, 1).unwrap(), &[2.0], 1e-12);
    close(&b.eval(1.999_999, 1).unwrap(), &[-0.999_991], 1e-5);
    b.set(2, &[0.0, 1.0, 3.0], 1, &[0.0, 1.0, 2.0], Some(&[2.0]), None)
        .unwrap();
    close(b.ctrl_points(), &[0., 0.5, 1., 3., 3.], 1e-12);
    b.set(3, &[1.0, 2.0], 2, &[2.0], None, None).unwrap();
    close(b.knots(), &[2.0; 7], 0.0);
    close(
        &b.eval_many(&[1.0, 2.0, 3.0], 0).unwrap(),
        &[1., 2., 1., 2., 1., 2.],
        0.0,
    );
}

#[test]
fn derivatives_match_finite_differences() {
    let mut b = BSpline::new();
    b.set(
        3,
        &[0.0, 1.0, 1.0, -1.0, 3.0, 0.5, 2.0, 2.0],
        2,
        &[0.0, 1.0, 2.0, 4.0],
        None,
        None,
    )
    .unwrap();
    let h = 1e-6;
    for t in [0.3, 1.4, 2.7, 3.6] {
        let d = b.eval(t, 1).unwrap();
        let (p, m) = (b.eval(t + h, 0).unwrap(), b.eval(t - h, 0).unwrap());
        let fd: Vec<f64> = p.iter().zip(&m).map(|(a, c)| (a - c) / (2.0 * h)).collect();
        close(&d, &fd, 1e-6);
        let a = b.eval(t, 2).unwrap();
        let (p, m) = (b.eval(t + h, 1).unwrap(), b.eval(t - h, 1).unwrap());
        let fd: Vec<f64> = p.iter().zip(&m).map(|(x, c)| (x - c) / (2.0 * h)).collect();
        close(&a, &fd, 1e-5);
    }
}

#[test]
fn bmatrix_matches_robotic() {
    let b = spline(3, &[0.0, 1.0, 3.0, 2.0], &[0.0, 1.0, 2.0, 4.0]);
    let (r, c, m) = b.bmatrix(&[0.0, 0.5], false, false).unwrap();
    assert_eq!((r, c), (2, 6));
    close(
        &m,
        &[1., 0., 0., 0., 0., 0., 0.125, 0.59375, 0.265625, 0.015625, 0., 0.],
        1e-12,
    );
    let (_, c, m) = b.bmatrix(&[0.5, 4.0], true, true).unwrap();
    assert_eq!(c, 4);
    close(&m, &[0.71875, 0.265625, 0.015625, 0., 0., 0., 0., 1.], 1e-12);
}

// Knots and control points recorded from robotic 0.4.2: [0, 1, 1.5] at [0, 1, 1.5],
// then append([3, 2], [1, 2], inside).
#[test]
fn append_matches_robotic() {
    type Case<'a> = (usize, bool, &'a [f64], &'a [f64], &'a [f64]);
    let cases: [Case<'_>; 6] = [
        (
            1,
            false,
            &[0., 0., 1., 1.5, 2.5, 3.5, 3.5],
            &[0., 1., 1.5, 3., 2.],
            &[0.5, 1.2, 1.5],
        ),
        (
            2,
            false,
            &[0., 0., 0., 0.5, 1.25, 1.5, 2., 3., 3.5, 3.5, 3.5],
            &[0., 0., 1., 1.5, 1.5, 3., 2., 2.],
            &[0.4, 1.324, 1.5],
        ),
        (
            2,
            true,
            &[0., 0., 0., 0.5, 1.25, 1.875, 3., 3.5, 3.5, 3.5],
            &[0., 0., 1., 1.5, 3., 2., 2.],
            &[0.4, 1.234_909_09, 1.503_896_1],
        ),
        (
            3,
            false,
            &[0., 0., 0., 0., 1., 1.5, 1.5, 2.5, 3.5, 3.5, 3.5, 3.5],
            &[0., 0., 1., 1.5, 1.5, 3., 2., 2.],
            &[0.388_888_89, 1.344, 1.5],
        ),
        (
            3,
            true,
            &[0., 0., 0., 0., 1., 1.5, 2.5, 3.5, 3.5, 3.5, 3.5],
            &[0., 0., 1., 1.5, 3., 2., 2.],
            &[0.377_777_78, 1.207_466_67, 1.466_666_67],
        ),
        (
            5,
            true,
            &[0., 0., 0., 0., 0., 0., 1., 1.5, 2.5, 3.5, 3.5, 3.5, 3.5, 3.5, 3.5],
            &[0., 0., 0., 1., 1.5, 3., 2., 2., 2.],
            &[0.195_717_31, 1.096_210_39, 1.484_734_69],
        ),
    ];
    for (degree, inside, knots, ctrl, values) in cases {
        let mut b = spline(degree, &[0.0, 1.0, 1.5], &[0.0, 1.0, 1.5]);
        b.append(&[3.0, 2.0], 1, &[1.0, 2.0], inside).unwrap();
        close(b.knots(), knots, 1e-12);
        close(b.ctrl_points(), ctrl, 1e-12);
        close(&b.eval_many(&[0.5, 1.2, 1.5], 0).unwrap(), values, 1e-7);
    }
}

#[test]
fn append_keeps_the_spline_before_the_old_end() {
    let mut b = spline(3, &[0.0, 1.0, 3.0], &[0.0, 1.0, 2.0]);
    let before = b.eval_many(&[0.0, 0.4, 1.3, 1.9, 2.0], 0).unwrap();
    b.append(&[2.0, -1.0], 1, &[0.5, 1.5], false).unwrap();
    close(
        &b.eval_many(&[0.0, 0.4, 1.3, 1.9, 2.0], 0).unwrap(),
        &before,
        1e-12,
    );
    close(&b.eval(2.0, 1).unwrap(), &[0.0], 1e-12);
    assert_eq!(b.end(), 3.5);
}

#[test]
fn overwrite_smooth_matches_robotic() {
    let mut b = spline(3, &[0.0, 1.0, 3.0], &[0.0, 1.0, 2.0]);
    b.overwrite_smooth(&[2.0, 0.0], 1, &[0.5, 1.0], 0.5).unwrap();
    close(b.knots(), &[0.5, 0.5, 0.5, 0.5, 1., 1.5, 1.5, 1.5, 1.5], 0.0);
    close(b.ctrl_points(), &[0.34375, 0.5625, 2., 0., 0.], 1e-12);
    close(&b.eval(0.5, 1).unwrap(), &[1.3125], 1e-12);
    let mut b = spline(3, &[0.0, 1.0], &[0.0, 1.0]);
    b.overwrite_smooth(&[2.0], 1, &[1.0], 3.0).unwrap();
    close(b.knots(), &[3., 3., 3., 3., 4., 4., 4., 4.], 0.0);
    close(b.ctrl_points(), &[1., 1., 2., 2.], 0.0);
}

#[test]
fn errors_instead_of_panics() {
    let b = BSpline::new();
    assert!(b.eval(0.0, 0).is_err());
    let mut b = BSpline::new();
    b.set_knots(3, &[0.0, 1.0, 2.0]).unwrap();
    assert!(b
        .set_ctrl_points(&[0.0, 1.0, 2.0], 1, false, false, None, None)
        .is_err());
    b.set_ctrl_points(&[0.0, 1.0, 2.0], 1, true, true, None, None)
        .unwrap();
    close(&b.eval(1.0, 0).unwrap(), &[1.0], 1e-12);
    assert!(b.set(3, &[0.0, 1.0], 1, &[1.0, 0.0], None, None).is_err());
    assert!(b.set(3, &[0.0, f64::NAN], 1, &[0.0, 1.0], None, None).is_err());
    assert!(b.set(3, &[0.0, 1.0, 2.0], 2, &[0.0], None, None).is_err());
    assert!(b.append(&[1.0, 2.0], 2, &[1.0], false).is_err());
}

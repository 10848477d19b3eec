//! The reference a robot tracks: a cubic B-spline of joint vectors in absolute time.
//!
//! - [`Reference::append`] continues after the current end (the old end is passed at
//!   rest, the motion before it is unchanged: [`BSpline::append`]); when the reference
//!   has already ended it starts anew at the given state, at rest.
//! - [`Reference::overwrite`] replaces the reference from a cut time on, starting with the
//!   position and velocity the reference has there ([`BSpline::overwrite_smooth`]), so the
//!   robot's position and velocity stay continuous (reactive, MPC-style use).
//! - [`Reference::hold`] makes it constant.
//!
//! After its end the reference rests at its last point with zero velocity.

use crate::bspline::BSpline;
use crate::error::{Result, SimError};

/// The spline degree of references (RAI's BotOp uses cubic splines).
pub const REFERENCE_DEGREE: usize = 3;

/// A joint-space reference in absolute time.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    spline: BSpline,
}

impl Reference {
    /// A reference resting at `q` from time `t` on.
    ///
    /// # Errors
    /// An empty or non-finite `q`, a non-finite `t`.
    pub fn new(q: &[f64], t: f64) -> Result<Reference> {
        let mut spline = BSpline::new();
        spline.set(REFERENCE_DEGREE, q, q.len(), &[t], None, None)?;
        Ok(Reference { spline })
    }

    /// The dimension of the joint vectors.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.spline.dim()
    }

    /// The spline.
    #[must_use]
    pub fn spline(&self) -> &BSpline {
        &self.spline
    }

    /// The time the reference ends (rests from then on).
    #[must_use]
    pub fn end_time(&self) -> f64 {
        self.spline.end()
    }

    /// Position and velocity at `t` into `q` and `qdot` (length `dim`).
    ///
    /// # Errors
    /// Buffers of the wrong length.
    pub fn eval_into(&self, t: f64, q: &mut [f64], qdot: &mut [f64]) -> Result<()> {
        self.spline.eval_into(t, 0, q)?;
        self.spline.eval_into(t, 1, qdot)
    }

    /// The position at `t`.
    ///
    /// # Errors
    /// None for a constructed reference (the spline is always set).
    pub fn q(&self, t: f64) -> Result<Vec<f64>> {
        self.spline.eval(t, 0)
    }

    /// The velocity at `t`.
    ///
    /// # Errors
    /// As [`Reference::q`].
    pub fn qdot(&self, t: f64) -> Result<Vec<f64>> {
        self.spline.eval(t, 1)
    }

    /// The last point (where the reference rests after its end).
    #[must_use]
    pub fn last_point(&self) -> Vec<f64> {
        let d = self.dim();
        let c = self.spline.ctrl_points();
        c.get(c.len().saturating_sub(d)..).unwrap_or_default().to_vec()
    }

    /// Waypoints (row-major `K × dim`) at `times_rel` after the current end; if the
    /// reference has ended at `now`, after `now`, starting at rest at `q_now`.
    ///
    /// # Errors
    /// Wrong shapes, non-finite values, times that are not positive and increasing.
    pub fn append(&mut self, path: &[f64], times_rel: &[f64], now: f64, q_now: &[f64]) -> Result<()> {
        self.check(path, times_rel, "append")?;
        if now >= self.end_time() {
            check_q(q_now, self.dim())?;
            let mut points = q_now.to_vec();
            points.extend_from_slice(path);
            let mut times = vec![now];
            times.extend(times_rel.iter().map(|t| now + t));
            return self
                .spline
                .set(REFERENCE_DEGREE, &points, self.dim(), &times, None, None)
                .map(|_| ());
        }
        self.spline.append(path, self.dim(), times_rel, false)
    }

    /// Replaces the reference from `t_cut` on by the waypoints at `t_cut + times_rel`,
    /// continuing its position and velocity at `t_cut`.
    ///
    /// # Errors
    /// As [`Reference::append`].
    pub fn overwrite(&mut self, path: &[f64], times_rel: &[f64], t_cut: f64) -> Result<()> {
        self.check(path, times_rel, "overwrite")?;
        self.spline.overwrite_smooth(path, self.dim(), times_rel, t_cut)
    }

    /// Rests at `q` from `t` on.
    ///
    /// # Errors
    /// A `q` of the wrong length or non-finite.
    pub fn hold(&mut self, q: &[f64], t: f64) -> Result<()> {
        check_q(q, self.dim())?;
        *self = Reference::new(q, t)?;
        Ok(())
    }

    fn check(&self, path: &[f64], times_rel: &[f64], who: &str) -> Result<()> {
        let n = self.dim();
        if path.is_empty() || !path.len().is_multiple_of(n) || path.len() / n != times_rel.len() {
            return Err(SimError::invalid(
                who,
                format!(
                    "{} waypoint values for {} times of dimension {n}",
                    path.len(),
                    times_rel.len()
                ),
            ));
        }
        check_waypoint_times(times_rel, who)
    }
}

fn check_q(q: &[f64], n: usize) -> Result<()> {
    ry_kin::check_vector("joint state", q, n).map_err(SimError::from)
}

/// Times must be finite, positive and increasing.
fn check_waypoint_times(times: &[f64], who: &str) -> Result<()> {
    let ok = times.iter().all(|t| t.is_finite())
        && times.first().is_some_and(|&t| t > 0.0)
        && times.windows(2).all(|w| w[1] > w[0]);
    if ok {
        Ok(())
    } else {
        Err(SimError::invalid(
            who,
            format!("times must be positive and increasing, given {times:?}"),
        ))
    }
}

/// The times of `k` waypoints: `times` as given (one per waypoint), or, for a single
/// total time T and k > 1 waypoints, `T/(k−1)·[1, 2, …, k]` (robotic 0.4.2: the first
/// waypoint T/(k−1) after the start; `move(path, [1.])` lasts 2, 1.5, 1.25 for k = 2, 3, 5).
///
/// # Errors
/// A count that does not fit, times that are not positive and increasing.
pub fn waypoint_times(k: usize, times: &[f64], who: &str) -> Result<Vec<f64>> {
    let t: Vec<f64> = match times {
        [total] if k > 1 => (1..=k).map(|i| total / (k - 1) as f64 * i as f64).collect(),
        _ => times.to_vec(),
    };
    if t.len() != k {
        return Err(SimError::invalid(
            who,
            format!("{k} waypoints but {} times", t.len()),
        ));
    }
    check_waypoint_times(&t, who)?;
    Ok(t)
}

/// The fewest waypoints `moveAutoTimed` accepts (robotic 0.4.2 refuses shorter paths:
/// its timing assumes a fine, smooth path).
pub const AUTO_TIMED_MIN_WAYPOINTS: usize = 16;

/// The times of `moveAutoTimed` for a row-major `K × n` path: equally spaced by
/// `dt = K/(K−1) · max(v/max_vel, sqrt(a/max_acc))`, the first waypoint `dt` after the
/// start, where `v` and `a` are the largest central first and second differences of the
/// path over all joints, `|q[k+1] − q[k−1]|/2` and `|q[k+1] − 2q[k] + q[k−1]|`. So the
/// path's finite-difference velocity and acceleration stay within the bounds; the rule
/// reproduces robotic 0.4.2's durations (tests/reference/botop_steps.json).
///
/// # Errors
/// Bounds that are not positive and finite, a path that is not `K × n` with
/// `K ≥` [`AUTO_TIMED_MIN_WAYPOINTS`], non-finite entries.
pub fn auto_timed_times(path: &[f64], n: usize, max_vel: f64, max_acc: f64) -> Result<Vec<f64>> {
    const WHO: &str = "BotOp.moveAutoTimed";
    if !(max_vel > 0.0 && max_acc > 0.0 && max_vel.is_finite() && max_acc.is_finite()) {
        return Err(SimError::invalid(
            WHO,
            format!("maxVel and maxAcc must be positive and finite, given {max_vel}, {max_acc}"),
        ));
    }
    if n == 0 || path.is_empty() || !path.len().is_multiple_of(n) {
        return Err(SimError::invalid(
            WHO,
            format!("path must be K × {n}, given {} numbers", path.len()),
        ));
    }
    let k = path.len() / n;
    if k < AUTO_TIMED_MIN_WAYPOINTS {
        return Err(SimError::invalid(
            WHO,
            format!(
                "needs a fine path of at least {AUTO_TIMED_MIN_WAYPOINTS} waypoints, given {k} (use move or moveTo for a few waypoints)"
            ),
        ));
    }
    if !path.iter().all(|x| x.is_finite()) {
        return Err(SimError::invalid(WHO, "the path has non-finite entries"));
    }
    let (mut vel, mut acc) = (0.0_f64, 0.0_f64);
    for i in 1..k - 1 {
        for j in 0..n {
            let (a, b, c) = (path[(i - 1) * n + j], path[i * n + j], path[(i + 1) * n + j]);
            vel = vel.max((c - a).abs() / 2.0);
            acc = acc.max((c - 2.0 * b + a).abs());
        }
    }
    // at least 1 ms per waypoint, so that a constant path is a valid (short) motion
    let dt = (k as f64 / (k - 1) as f64) * (vel / max_vel).max((acc / max_acc).sqrt()).max(1e-3);
    Ok((1..=k).map(|i| dt * i as f64).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn append_and_overwrite_keep_position_and_velocity_continuous() {
        let mut r = Reference::new(&[0.0, 1.0], 0.0).unwrap();
        r.append(&[1.0, 1.0], &[1.0], 0.0, &[0.0, 1.0]).unwrap();
        assert_eq!(r.end_time(), 1.0);
        let (q, v) = (r.q(0.3).unwrap(), r.qdot(0.3).unwrap());
        r.overwrite(&[0.5, 2.0], &[0.8], 0.3).unwrap();
        let (q2, v2) = (r.q(0.3).unwrap(), r.qdot(0.3).unwrap());
        for k in 0..2 {
            assert!((q[k] - q2[k]).abs() < 1e-12 && (v[k] - v2[k]).abs() < 1e-12);
        }
        assert!((r.end_time() - 1.1).abs() < 1e-12);
        let before = r.q(0.9).unwrap();
        r.append(&[0.0, 0.0], &[1.0], 0.5, &[9.0, 9.0]).unwrap();
        let after = r.q(0.9).unwrap();
        assert!((after[0] - before[0]).abs() < 1e-12 && (after[1] - before[1]).abs() < 1e-12);
        assert!((r.end_time() - 2.1).abs() < 1e-12);
        assert_eq!(r.q(5.0).unwrap(), vec![0.0, 0.0]);
        assert_eq!(r.qdot(5.0).unwrap(), vec![0.0, 0.0]);
        // ended: starts anew from the given state
        r.append(&[1.0, 1.0], &[2.0], 5.0, &[0.5, 0.5]).unwrap();
        assert_eq!(r.q(5.0).unwrap(), vec![0.5, 0.5]);
        assert_eq!(r.end_time(), 7.0);
        r.hold(&[0.2, 0.2], 6.0).unwrap();
        assert_eq!(r.end_time(), 6.0);
        assert_eq!(r.q(7.0).unwrap(), vec![0.2, 0.2]);
    }

    #[test]
    fn waypoint_times_as_robotic() {
        assert_eq!(waypoint_times(2, &[1.0], "move").unwrap(), vec![1.0, 2.0]);
        assert_eq!(waypoint_times(3, &[1.0], "move").unwrap(), vec![0.5, 1.0, 1.5]);
        assert_eq!(waypoint_times(1, &[1.0], "move").unwrap(), vec![1.0]);
        assert!(waypoint_times(2, &[1.0, 0.5], "move").is_err());
        assert!(waypoint_times(2, &[0.0, 0.5], "move").is_err());
        assert!(waypoint_times(3, &[1.0, 2.0], "move").is_err());
    }

    #[test]
    fn auto_timed_times_bound_velocity_and_acceleration() {
        // q = s² on 20 waypoints: central velocity is largest at the end, the second
        // difference constant
        let k = 20;
        let path: Vec<f64> = (1..=k).map(|i| (i as f64 / k as f64).powi(2)).collect();
        let h = 1.0 / k as f64;
        let (v, a) = (2.0 * (1.0 - h) * h, 2.0 * h * h);
        let t = auto_timed_times(&path, 1, 1.0, 1.0).unwrap();
        let dt = k as f64 / (k - 1) as f64 * v.max(a.sqrt());
        assert_eq!(t.len(), k);
        assert!((t[0] - dt).abs() < 1e-12 && (t[k - 1] - k as f64 * dt).abs() < 1e-12);
        let t = auto_timed_times(&path, 1, 10.0, 1e-4).unwrap();
        let dt = k as f64 / (k - 1) as f64 * (v / 10.0).max((a / 1e-4).sqrt());
        assert!((t[0] - dt).abs() < 1e-12);
        assert!(auto_timed_times(&path[..15], 1, 1.0, 1.0).is_err());
        assert!(auto_timed_times(&path, 1, 0.0, 1.0).is_err());
        assert!(auto_timed_times(&path, 3, 1.0, 1.0).is_err());
        let mut bad = path.clone();
        bad[3] = f64::NAN;
        assert!(auto_timed_times(&bad, 1, 1.0, 1.0).is_err());
        assert_eq!(
            auto_timed_times(&[0.5; 16], 1, 1.0, 1.0).unwrap()[0],
            16.0 / 15.0 * 1e-3
        );
    }
}

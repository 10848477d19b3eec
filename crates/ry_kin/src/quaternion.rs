//! [`Quat`]: RAI's quaternion as a value type (`ry.Quaternion`), for users who convert
//! between rotation representations.
//!
//! Unlike the unit quaternions of the kinematics (`nalgebra::UnitQuaternion`), a `Quat`
//! holds whatever `[w, x, y, z]` it was given and normalizes only when asked, because
//! RAI's class does (`set([1, 1, 0, 0])` prints unnormalized until `normalize()`).
//!
//! Conventions (RAI's, checked against robotic 0.4.2, behaviour.md §K2):
//! - `a * b` is the Hamilton product: rotate by `b`, then by `a`. The negation `-q`
//!   is the *inverse* (the conjugate), not the sign flip; [`Quat::flip_sign`] flips.
//! - An exact identity (`w == ±1`, `x = y = z = 0`) is neutral in products: `a * b`
//!   returns the other factor unchanged (so a `w = -1` identity does not flip signs).
//! - Roll-pitch-yaw are `X(roll)·Y(pitch)·Z(yaw)` appended in that order (or `Z·Y·X`
//!   with `reverse`), and read back as `atan2`/`asin` of the matrix entries; Euler angles
//!   are `Z·X·Z`.
//! - `from_matrix` chooses the branch of the largest of `trace`, `m00`, `m11`, `m22`
//!   (the trace if it is positive; ties go to the later axis) and makes that component
//!   positive.
//! - `log` is the rotation vector of length ≤ π (the sign is flipped for `w < 0`).

use std::ops::{Mul, Neg};

/// A quaternion `w + x i + y j + z k` (not necessarily of unit length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quat {
    /// Scalar part.
    pub w: f64,
    /// `i` component.
    pub x: f64,
    /// `j` component.
    pub y: f64,
    /// `k` component.
    pub z: f64,
}

impl Default for Quat {
    /// All zeros: RAI's uninitialized quaternion, made deterministic.
    fn default() -> Self {
        Quat::new(0.0, 0.0, 0.0, 0.0)
    }
}

impl Quat {
    /// The quaternion `[w, x, y, z]` as given.
    #[must_use]
    pub const fn new(w: f64, x: f64, y: f64, z: f64) -> Self {
        Quat { w, x, y, z }
    }

    /// The identity rotation `[1, 0, 0, 0]`.
    #[must_use]
    pub const fn identity() -> Self {
        Quat::new(1.0, 0.0, 0.0, 0.0)
    }

    /// `[w, x, y, z]`.
    #[must_use]
    pub const fn to_array(self) -> [f64; 4] {
        [self.w, self.x, self.y, self.z]
    }

    /// From `[w, x, y, z]`.
    #[must_use]
    pub const fn from_array(q: [f64; 4]) -> Self {
        Quat::new(q[0], q[1], q[2], q[3])
    }

    /// Whether this is exactly the identity rotation (either sign).
    #[must_use]
    pub fn is_exact_identity(self) -> bool {
        (self.w == 1.0 || self.w == -1.0) && self.x == 0.0 && self.y == 0.0 && self.z == 0.0
    }

    /// `w² + x² + y² + z²`.
    #[must_use]
    pub fn sqr_norm(self) -> f64 {
        self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z
    }

    /// Scaled to unit length; `None` for the zero quaternion or non-finite entries.
    #[must_use]
    pub fn normalized(self) -> Option<Self> {
        let n = self.sqr_norm().sqrt();
        (n > 0.0 && n.is_finite()).then(|| Quat::new(self.w / n, self.x / n, self.y / n, self.z / n))
    }

    /// The inverse rotation of a unit quaternion (the conjugate).
    #[must_use]
    pub fn conjugate(self) -> Self {
        Quat::new(self.w, -self.x, -self.y, -self.z)
    }

    /// `-q` componentwise: the same rotation.
    #[must_use]
    pub fn flip_sign(self) -> Self {
        Quat::new(-self.w, -self.x, -self.y, -self.z)
    }

    /// Rotation by `angle` radians about `axis` (any length); a zero angle or an axis
    /// of squared length below 1e-15 gives the identity.
    #[must_use]
    pub fn from_axis_angle(angle: f64, axis: [f64; 3]) -> Self {
        let l2 = axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2];
        if angle == 0.0 || l2 < 1e-15 {
            return Quat::identity();
        }
        let (s, c) = (0.5 * angle).sin_cos();
        let f = s / l2.sqrt();
        Quat::new(c, axis[0] * f, axis[1] * f, axis[2] * f)
    }

    /// The exponential map: rotation by `|w|` about `w` (identity below 1e-10).
    #[must_use]
    pub fn exp(w: [f64; 3]) -> Self {
        let phi = norm3(w);
        if phi < 1e-10 {
            return Quat::identity();
        }
        let s = (0.5 * phi).sin() / phi;
        Quat::new((0.5 * phi).cos(), s * w[0], s * w[1], s * w[2])
    }

    /// The rotation vector (inverse of [`exp`](Self::exp)), of length at most π.
    #[must_use]
    pub fn log(self) -> [f64; 3] {
        if self.w >= 1.0 || self.w <= -1.0 || (self.x == 0.0 && self.y == 0.0 && self.z == 0.0) {
            return [0.0; 3];
        }
        let (phi, sign) = if self.w >= 0.0 {
            (self.w.acos(), 1.0)
        } else {
            ((-self.w).acos(), -1.0)
        };
        let s = sign * 2.0 * phi / phi.sin();
        [s * self.x, s * self.y, s * self.z]
    }

    /// The rotation angle in [0, 2π] (`2 acos w`).
    #[must_use]
    pub fn angle(self) -> f64 {
        if self.w >= 1.0 || self.w <= -1.0 || (self.x == 0.0 && self.y == 0.0 && self.z == 0.0) {
            return 0.0;
        }
        2.0 * self.w.acos()
    }

    /// The rotation matrix, row-major (columns are the rotated axes); for a non-unit
    /// quaternion the same polynomial (as RAI).
    #[must_use]
    pub fn to_matrix(self) -> [[f64; 3]; 3] {
        let Quat { w, x, y, z } = self;
        let (xx, yy, zz) = (2.0 * x * x, 2.0 * y * y, 2.0 * z * z);
        let (xy, xz, yz) = (2.0 * x * y, 2.0 * x * z, 2.0 * y * z);
        let (wx, wy, wz) = (2.0 * w * x, 2.0 * w * y, 2.0 * w * z);
        [
            [1.0 - yy - zz, xy - wz, xz + wy],
            [xy + wz, 1.0 - xx - zz, yz - wx],
            [xz - wy, yz + wx, 1.0 - xx - yy],
        ]
    }

    /// The unit quaternion of a rotation matrix (row-major), by the branch of the largest
    /// of trace and diagonal (see the module docs); `None` if the result is not finite.
    #[must_use]
    pub fn from_matrix(m: [[f64; 3]; 3]) -> Option<Self> {
        let trace = m[0][0] + m[1][1] + m[2][2];
        let q = if trace > 0.0 {
            let s = 2.0 * (1.0 + trace).sqrt();
            Quat::new(
                0.25 * s,
                (m[2][1] - m[1][2]) / s,
                (m[0][2] - m[2][0]) / s,
                (m[1][0] - m[0][1]) / s,
            )
        } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
            let s = 2.0 * (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt();
            Quat::new(
                (m[2][1] - m[1][2]) / s,
                0.25 * s,
                (m[0][1] + m[1][0]) / s,
                (m[0][2] + m[2][0]) / s,
            )
        } else if m[1][1] > m[2][2] {
            let s = 2.0 * (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt();
            Quat::new(
                (m[0][2] - m[2][0]) / s,
                (m[0][1] + m[1][0]) / s,
                0.25 * s,
                (m[1][2] + m[2][1]) / s,
            )
        } else {
            let s = 2.0 * (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt();
            Quat::new(
                (m[1][0] - m[0][1]) / s,
                (m[0][2] + m[2][0]) / s,
                (m[1][2] + m[2][1]) / s,
                0.25 * s,
            )
        };
        q.normalized()
    }

    /// `self · R_x(angle)` (the rotation about this frame's x axis appended).
    #[must_use]
    fn append_axis(self, axis: usize, angle: f64) -> Self {
        let mut v = [0.0; 3];
        v[axis] = 1.0;
        self * Quat::from_axis_angle(angle, v)
    }

    /// Roll-pitch-yaw `[r, p, y]`: `X(r)·Y(p)·Z(y)`, or `Z(y)·Y(p)·X(r)` with `reverse`.
    #[must_use]
    pub fn from_roll_pitch_yaw(rpy: [f64; 3], reverse: bool) -> Self {
        let q = Quat::identity();
        if reverse {
            q.append_axis(2, rpy[2])
                .append_axis(1, rpy[1])
                .append_axis(0, rpy[0])
        } else {
            q.append_axis(0, rpy[0])
                .append_axis(1, rpy[1])
                .append_axis(2, rpy[2])
        }
    }

    /// Euler angles `[α, β, γ]` in the z-x-z convention: `Z(α)·X(β)·Z(γ)`.
    #[must_use]
    pub fn from_euler_zxz(e: [f64; 3]) -> Self {
        Quat::identity()
            .append_axis(2, e[0])
            .append_axis(0, e[1])
            .append_axis(2, e[2])
    }

    /// `[roll, pitch, yaw]` read from the rotation (the inverse of
    /// [`from_roll_pitch_yaw`](Self::from_roll_pitch_yaw) without `reverse` for pitch in
    /// (−π/2, π/2)).
    #[must_use]
    pub fn roll_pitch_yaw(self) -> [f64; 3] {
        let Quat { w, x, y, z } = self;
        [
            (2.0 * (w * x - y * z)).atan2(1.0 - 2.0 * (x * x + y * y)),
            (2.0 * (w * y + z * x)).clamp(-1.0, 1.0).asin(),
            (2.0 * (w * z - x * y)).atan2(1.0 - 2.0 * (z * z + y * y)),
        ]
    }

    /// The shortest rotation turning direction `from` into direction `to`; for opposite
    /// directions a half turn about an axis orthogonal to `to` (`x × to`, else `y × to`).
    /// `None` if a direction is zero or not finite.
    #[must_use]
    pub fn between(from: [f64; 3], to: [f64; 3]) -> Option<Self> {
        let (la, lb) = (norm3(from), norm3(to));
        if !(la > 0.0 && lb > 0.0 && la.is_finite() && lb.is_finite()) {
            return None;
        }
        // Scaled by the reciprocal (not divided), so that nearly parallel directions give
        // RAI's angle to the last bit: acos amplifies rounding near 1.
        let a = from.map(|v| (1.0 / la) * v);
        let b = to.map(|v| (1.0 / lb) * v);
        let phi = dot3(a, b).clamp(-1.0, 1.0).acos();
        if phi == 0.0 {
            return Some(Quat::identity());
        }
        let mut axis = cross3(a, b);
        if norm3(axis) < 1e-10 {
            axis = cross3([1.0, 0.0, 0.0], b);
            if norm3(axis) < 1e-10 {
                axis = cross3([0.0, 1.0, 0.0], b);
            }
        }
        Some(Quat::from_axis_angle(phi, axis))
    }

    /// Linear interpolation of the 4-vectors (the target's sign aligned), normalized.
    #[must_use]
    pub fn interpolate_embedded(t: f64, from: Quat, to: Quat) -> Option<Self> {
        let sign = if dot4(from, to) < 0.0 { -1.0 } else { 1.0 };
        let lerp = |a: f64, b: f64| a + t * (sign * b - a);
        Quat::new(
            lerp(from.w, to.w),
            lerp(from.x, to.x),
            lerp(from.y, to.y),
            lerp(from.z, to.z),
        )
        .normalized()
    }

    /// Geodesic interpolation: `from · exp(t · log(from⁻¹ · to))`.
    #[must_use]
    pub fn interpolate_geodesic(t: f64, from: Quat, to: Quat) -> Self {
        let step = Quat::exp((-from * to).log().map(|v| t * v));
        from * step
    }

    /// `f` times the rotation (same axis, `f` times the angle), sign made `w ≥ 0` first; a
    /// rotation within 1e-10 of the identity, or `f = 1`, stays as it is.
    #[must_use]
    pub fn scaled_rotation(self, f: f64) -> Self {
        let q = if self.w < 0.0 { self.flip_sign() } else { self };
        if 1.0 - q.w < 1e-10 || f == 1.0 {
            return q;
        }
        let phi = q.w.acos() * f;
        let s = phi.sin() / (q.x * q.x + q.y * q.y + q.z * q.z).sqrt();
        Quat::new(phi.cos(), q.x * s, q.y * s, q.z * s)
    }

    /// The 3 × 4 matrix mapping a quaternion velocity `dq` to the angular velocity
    /// `2 vec(dq · q⁻¹)` (row-major).
    #[must_use]
    pub fn angular_velocity_jacobian(self) -> [[f64; 4]; 3] {
        let inv = -self;
        let mut j = [[0.0; 4]; 3];
        for (i, e) in [
            Quat::new(1.0, 0.0, 0.0, 0.0),
            Quat::new(0.0, 1.0, 0.0, 0.0),
            Quat::new(0.0, 0.0, 1.0, 0.0),
            Quat::new(0.0, 0.0, 0.0, 1.0),
        ]
        .into_iter()
        .enumerate()
        {
            let p = hamilton(e, inv);
            j[0][i] = 2.0 * p.x;
            j[1][i] = 2.0 * p.y;
            j[2][i] = 2.0 * p.z;
        }
        j
    }

    /// The point `p` rotated (by the matrix of this quaternion).
    #[must_use]
    pub fn rotate(self, p: [f64; 3]) -> [f64; 3] {
        let r = self.to_matrix();
        [dot3(r[0], p), dot3(r[1], p), dot3(r[2], p)]
    }

    /// Whether every component is finite.
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}

/// The Hamilton product without the identity shortcut.
fn hamilton(a: Quat, b: Quat) -> Quat {
    Quat::new(
        a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
        a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
        a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
        a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
    )
}

impl Mul for Quat {
    type Output = Quat;
    /// The Hamilton product (rotate by `rhs`, then by `self`); an exact identity factor
    /// returns the other factor.
    fn mul(self, rhs: Quat) -> Quat {
        if rhs.is_exact_identity() {
            return self;
        }
        if self.is_exact_identity() {
            return rhs;
        }
        hamilton(self, rhs)
    }
}

impl Neg for Quat {
    type Output = Quat;
    /// The inverse rotation (conjugate), as RAI's unary minus.
    fn neg(self) -> Quat {
        self.conjugate()
    }
}

fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn dot4(a: Quat, b: Quat) -> f64 {
    a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z
}

fn norm3(a: [f64; 3]) -> f64 {
    dot3(a, a).sqrt()
}

fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 4], b: [f64; 4]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn matrix_round_trip_keeps_the_rotation() {
        for q in [
            [0.5, 0.5, 0.5, 0.5],
            [0.1, 0.9, 0.3, 0.2],
            [-0.9, -0.1, 0.3, 0.2],
            [0.0, 0.0, 0.0, 1.0],
            [0.0, 1.0, -1.0, 0.0],
        ] {
            let a = Quat::from_array(q).normalized().unwrap();
            let b = Quat::from_matrix(a.to_matrix()).unwrap();
            assert!(close(a.to_array(), b.to_array()) || close(a.to_array(), b.flip_sign().to_array()));
        }
    }

    #[test]
    fn exp_inverts_log_and_products_compose_rotations() {
        let q = Quat::new(0.3, -0.5, 0.2, 0.7).normalized().unwrap();
        let r = Quat::exp(q.log());
        assert!(close(q.to_array(), r.to_array()));
        let p = [0.3, -1.0, 2.0];
        let a = Quat::from_axis_angle(0.7, [1.0, 2.0, 0.5]);
        let lhs = (a * q).rotate(p);
        let rhs = a.rotate(q.rotate(p));
        assert!(lhs.iter().zip(rhs).all(|(x, y)| (x - y).abs() < 1e-12));
        assert!(close((q * -q).to_array(), [1.0, 0.0, 0.0, 0.0]));
    }

    #[test]
    fn roll_pitch_yaw_round_trip() {
        let rpy = [0.1, -0.4, 2.5];
        let back = Quat::from_roll_pitch_yaw(rpy, false).roll_pitch_yaw();
        assert!(rpy.iter().zip(back).all(|(x, y)| (x - y).abs() < 1e-12));
    }

    #[test]
    fn angular_velocity_jacobian_matches_finite_differences() {
        let q = Quat::new(0.3, -0.5, 0.2, 0.7).normalized().unwrap();
        let j = q.angular_velocity_jacobian();
        let w = [0.2, -0.1, 0.4];
        let h = 1e-6;
        let dq = Quat::exp(w.map(|v| h * v)) * q;
        let qdot = [
            (dq.w - q.w) / h,
            (dq.x - q.x) / h,
            (dq.y - q.y) / h,
            (dq.z - q.z) / h,
        ];
        for (row, wi) in j.iter().zip(w) {
            let v: f64 = row.iter().zip(qdot).map(|(a, b)| a * b).sum();
            assert!((v - wi).abs() < 1e-5, "{v} vs {wi}");
        }
    }

    #[test]
    fn between_handles_opposite_directions() {
        let q = Quat::between([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]).unwrap();
        let r = q.rotate([1.0, 0.0, 0.0]);
        assert!((r[0] + 1.0).abs() < 1e-12 && r[1].abs() < 1e-12);
        assert!(Quat::between([0.0; 3], [1.0, 0.0, 0.0]).is_none());
    }
}

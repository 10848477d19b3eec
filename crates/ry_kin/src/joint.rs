//! Joint types, their transforms `Q = T_j(q)`, their exact local derivatives, and the
//! inverse map from a relative pose back to joint coordinates.
//!
//! Every joint maps its coordinates q (scaled by `joint_scale`) to the relative pose of its
//! frame in the parent frame. For the Jacobians each type also gives, per coordinate i, the
//! local twist `(v_i, w_i)` in parent coordinates, defined by `∂t/∂q_i = v_i` and
//! `∂R/∂q_i = [w_i]× R`. A point p rigidly attached below the joint then moves with
//! `∂p/∂q_i = R_P v_i + (R_P w_i) × (p − o)` (o the joint frame's world origin, R_P the
//! parent's world rotation); its angular velocity column is `R_P w_i`. This one rule is
//! exact for every type, including `hinge` with a free axis, `transYPhi`, `phiTransXY` and
//! the quaternion joints, where RAI's own Jacobians are not.

use crate::transform::{axis_angle, quat_normalized, Pose};
use nalgebra::{Quaternion, Translation3, UnitQuaternion, Vector3};

/// RAI's joint types (`ry.JT`; values in [`JointType::value`]).
#[derive(Debug, Clone, PartialEq)]
pub enum JointType {
    /// No joint (the frame is rigidly attached).
    None,
    /// Rotation about the local x axis.
    HingeX,
    /// Rotation about the local y axis.
    HingeY,
    /// Rotation about the local z axis.
    HingeZ,
    /// Translation along local x.
    TransX,
    /// Translation along local y.
    TransY,
    /// Translation along local z.
    TransZ,
    /// Rotation about the `axis` attribute (default x).
    Hinge,
    /// Rotation by the normalized quaternion (c, 0, 0, s).
    CircleZ,
    /// Translation (x, y, 0).
    TransXY,
    /// Translation (x, y, z).
    Trans3,
    /// Translation (x, y, 0) then rotation about z.
    TransXYPhi,
    /// Translation (0, y, 0) then rotation about z.
    TransYPhi,
    /// Rotation Rx(a)·Ry(b).
    Universal,
    /// Fixed, no dofs.
    Rigid,
    /// Rotation by a (normalized) quaternion, 4 coordinates.
    QuatBall,
    /// Rotation about z, then translation in the rotated xy plane.
    PhiTransXY,
    /// Translation along x plus a quaternion rotation (5 coordinates).
    XBall,
    /// Translation plus quaternion (7 coordinates).
    Free,
    /// A generic joint given by a code string (`_xyc`): one letter per coordinate.
    Generic(String),
    /// Time step: q = 10·τ, no transform.
    Tau,
}

impl JointType {
    /// Parses a joint type name as written in `.g` files.
    #[must_use]
    pub fn from_name(name: &str) -> Option<JointType> {
        Some(match name {
            "none" => JointType::None,
            "hingeX" => JointType::HingeX,
            "hingeY" => JointType::HingeY,
            "hingeZ" => JointType::HingeZ,
            "transX" => JointType::TransX,
            "transY" => JointType::TransY,
            "transZ" => JointType::TransZ,
            "hinge" => JointType::Hinge,
            "circleZ" => JointType::CircleZ,
            "transXY" => JointType::TransXY,
            "trans3" => JointType::Trans3,
            "transXYPhi" => JointType::TransXYPhi,
            "transYPhi" => JointType::TransYPhi,
            "universal" => JointType::Universal,
            "rigid" => JointType::Rigid,
            "quatBall" => JointType::QuatBall,
            "phiTransXY" => JointType::PhiTransXY,
            "XBall" => JointType::XBall,
            "free" => JointType::Free,
            "tau" => JointType::Tau,
            code if code.starts_with('_') && code.len() > 1 && generic_code_valid(&code[1..]) => {
                JointType::Generic(code[1..].to_string())
            }
            _ => return None,
        })
    }

    /// The name written in `.g` files.
    #[must_use]
    pub fn name(&self) -> String {
        match self {
            JointType::None => "none",
            JointType::HingeX => "hingeX",
            JointType::HingeY => "hingeY",
            JointType::HingeZ => "hingeZ",
            JointType::TransX => "transX",
            JointType::TransY => "transY",
            JointType::TransZ => "transZ",
            JointType::Hinge => "hinge",
            JointType::CircleZ => "circleZ",
            JointType::TransXY => "transXY",
            JointType::Trans3 => "trans3",
            JointType::TransXYPhi => "transXYPhi",
            JointType::TransYPhi => "transYPhi",
            JointType::Universal => "universal",
            JointType::Rigid => "rigid",
            JointType::QuatBall => "quatBall",
            JointType::PhiTransXY => "phiTransXY",
            JointType::XBall => "XBall",
            JointType::Free => "free",
            JointType::Tau => "tau",
            JointType::Generic(code) => return format!("_{code}"),
        }
        .to_string()
    }

    /// The integer of `ry.JT` (circleZ 8 is not exposed by RAI's enum but keeps its C++ value).
    #[must_use]
    pub fn value(&self) -> i32 {
        match self {
            JointType::None => 0,
            JointType::HingeX => 1,
            JointType::HingeY => 2,
            JointType::HingeZ => 3,
            JointType::TransX => 4,
            JointType::TransY => 5,
            JointType::TransZ => 6,
            JointType::Hinge => 7,
            JointType::CircleZ => 8,
            JointType::TransXY => 9,
            JointType::Trans3 => 10,
            JointType::TransXYPhi => 11,
            JointType::TransYPhi => 12,
            JointType::Universal => 13,
            JointType::Rigid => 14,
            JointType::QuatBall => 15,
            JointType::PhiTransXY => 16,
            JointType::XBall => 17,
            JointType::Free => 18,
            JointType::Generic(_) => 19,
            JointType::Tau => 20,
        }
    }

    /// Number of coordinates.
    #[must_use]
    pub fn dim(&self) -> usize {
        match self {
            JointType::None | JointType::Rigid => 0,
            JointType::HingeX
            | JointType::HingeY
            | JointType::HingeZ
            | JointType::TransX
            | JointType::TransY
            | JointType::TransZ
            | JointType::Hinge
            | JointType::Tau => 1,
            JointType::CircleZ | JointType::TransXY | JointType::TransYPhi | JointType::Universal => 2,
            JointType::Trans3 | JointType::TransXYPhi | JointType::PhiTransXY => 3,
            JointType::QuatBall => 4,
            JointType::XBall => 5,
            JointType::Free => 7,
            JointType::Generic(code) => code.len(),
        }
    }

    /// Whether the coordinates hold a quaternion (for `qQuaternionNorms` and random states).
    #[must_use]
    pub fn quaternion_offset(&self) -> Option<usize> {
        match self {
            JointType::QuatBall => Some(0),
            JointType::XBall => Some(1),
            JointType::Free => Some(3),
            JointType::Generic(code) => code.find('w'),
            _ => None,
        }
    }
}

fn generic_code_valid(code: &str) -> bool {
    let ok_letters = code.chars().all(|c| "xyzXYZabcABCwt".contains(c));
    // `w` stands for a quaternion: exactly four trailing letters.
    let w_ok = match code.find('w') {
        None => true,
        Some(p) => code.len() - p == 4 && code[p..].chars().all(|c| c == 'w'),
    };
    ok_letters && w_ok
}

/// The type for an `ry.JT` integer; the value itself when it names none (generic codes
/// cannot be made this way).
impl TryFrom<i32> for JointType {
    type Error = i32;

    fn try_from(v: i32) -> Result<JointType, i32> {
        Ok(match v {
            0 => JointType::None,
            1 => JointType::HingeX,
            2 => JointType::HingeY,
            3 => JointType::HingeZ,
            4 => JointType::TransX,
            5 => JointType::TransY,
            6 => JointType::TransZ,
            7 => JointType::Hinge,
            8 => JointType::CircleZ,
            9 => JointType::TransXY,
            10 => JointType::Trans3,
            11 => JointType::TransXYPhi,
            12 => JointType::TransYPhi,
            13 => JointType::Universal,
            14 => JointType::Rigid,
            15 => JointType::QuatBall,
            16 => JointType::PhiTransXY,
            17 => JointType::XBall,
            18 => JointType::Free,
            20 => JointType::Tau,
            _ => return Err(v),
        })
    }
}

/// RAI's standard deviation of a joint's `setRandom` noise.
pub const DEFAULT_SAMPLE_SDV: f64 = 0.01;

/// A joint on a frame. The coordinates themselves live in the configuration's state.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The type.
    pub kind: JointType,
    /// `joint_scale`: the transform uses `scale·q`.
    pub scale: f64,
    /// Rotation axis of a `hinge` joint (unit).
    pub axis: Vector3<f64>,
    /// `[lo_1..lo_d, hi_1..hi_d]` plus whatever trailing entries the file gave.
    pub limits: Vec<f64>,
    /// The default coordinates (the `q:` of the file, or the value at creation).
    pub q0: Vec<f64>,
    /// `joint_active: false` removes the joint from the joint vector.
    pub active: bool,
    /// The frame whose joint this one copies.
    pub mimic: Option<crate::FrameId>,
    /// `ctrl_H`: weight in control costs.
    pub ctrl_h: f64,
    /// `sampleSdv`: the standard deviation of `setRandom`'s Gaussian noise (RAI's 0.01).
    pub sample_sdv: f64,
}

impl Joint {
    /// Checks the numbers a joint is given: a finite, non-zero scale, a finite axis of
    /// non-zero length, finite limits and coordinates (NaN would propagate into every pose
    /// below the joint, which collision checks then silently ignore).
    ///
    /// # Errors
    /// What is wrong, for a message.
    pub fn check(&self) -> std::result::Result<(), String> {
        if !self.scale.is_finite() || self.scale == 0.0 {
            return Err(format!(
                "the joint scale must be finite and non-zero, given {}",
                self.scale
            ));
        }
        if !self.axis.iter().all(|v| v.is_finite()) || self.axis.norm() == 0.0 {
            return Err(format!(
                "the joint axis must be a finite non-zero vector, given {:?}",
                self.axis.as_slice()
            ));
        }
        if let Some(v) = self.limits.iter().find(|v| v.is_nan()) {
            return Err(format!("the joint limits must be numbers, given {v}"));
        }
        let d = self.dim();
        if !self.limits.is_empty() && self.limits.len() < 2 * d {
            return Err(format!(
                "the joint limits need {} numbers [lo_1..lo_{d}, hi_1..hi_{d}], given {}",
                2 * d,
                self.limits.len()
            ));
        }
        if let Some(v) = self.q0.iter().find(|v| !v.is_finite()) {
            return Err(format!("the joint coordinates must be finite, given {v}"));
        }
        if !(self.sample_sdv.is_finite() && self.sample_sdv >= 0.0) {
            return Err(format!(
                "the sample standard deviation must be finite and >= 0, given {}",
                self.sample_sdv
            ));
        }
        if !self.ctrl_h.is_finite() {
            return Err(format!("ctrl_H must be finite, given {}", self.ctrl_h));
        }
        Ok(())
    }

    /// Sets the rotation axis of a `hinge`, normalized. A zero or non-finite axis is kept
    /// as given, for [`Joint::check`] to refuse.
    pub fn set_axis(&mut self, axis: Vector3<f64>) {
        let n = axis.norm();
        self.axis = if n > 0.0 && n.is_finite() { axis / n } else { axis };
    }

    /// A joint of this type with scale 1, no limits, zero default.
    #[must_use]
    pub fn new(kind: JointType) -> Joint {
        let d = kind.dim();
        let mut q0 = vec![0.0; d];
        if let Some(o) = kind.quaternion_offset() {
            if let Some(w) = q0.get_mut(o) {
                *w = 1.0;
            }
        }
        Joint {
            kind,
            scale: 1.0,
            axis: Vector3::x(),
            limits: Vec::new(),
            q0,
            active: true,
            mimic: None,
            ctrl_h: 1.0,
            sample_sdv: DEFAULT_SAMPLE_SDV,
        }
    }

    /// Number of coordinates.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.kind.dim()
    }

    /// Lower and upper limit of coordinate `i`, or `None` when the joint has none or no
    /// coordinate `i` (RAI then reports lo = 0, hi = −1).
    #[must_use]
    pub fn limit(&self, i: usize) -> Option<(f64, f64)> {
        let d = self.dim();
        if i < d && self.limits.len() >= 2 * d {
            Some((self.limits[i], self.limits[d + i]))
        } else {
            None
        }
    }

    /// The relative pose `T_j(q)`.
    #[inline]
    #[must_use]
    pub fn transform(&self, q: &[f64]) -> Pose {
        self.transform_scaled(q, self.scale)
    }

    /// `T_j(q)` with another joint scale (mimic joints combine theirs with the source's).
    #[inline]
    #[must_use]
    pub fn transform_scaled(&self, q: &[f64], s: f64) -> Pose {
        // Axis hinges (nearly every robot joint) inline; the rest out of line.
        match self.coordinate_hinge_axis() {
            Some(axis) => {
                let (sn, c) = crate::transform::sin_cos(0.5 * q.first().copied().unwrap_or(0.0) * s);
                let mut out = Pose::identity();
                write_axis_rotation(&mut out, axis, sn, c);
                out
            }
            None => self.transform_general(q, s),
        }
    }

    /// For hinges about a coordinate axis: the axis (0, 1, 2 for x, y, z).
    #[inline]
    #[must_use]
    pub fn coordinate_hinge_axis(&self) -> Option<usize> {
        match self.kind {
            JointType::HingeX => Some(0),
            JointType::HingeY => Some(1),
            JointType::HingeZ => Some(2),
            _ => None,
        }
    }

    #[inline(never)]
    fn transform_general(&self, q: &[f64], s: f64) -> Pose {
        let g = |i: usize| q.get(i).copied().unwrap_or(0.0) * s;
        let rot = |axis: Vector3<f64>, a: f64| axis_angle(axis, a);
        let tr = |x: f64, y: f64, z: f64| Translation3::new(x, y, z);
        match &self.kind {
            JointType::None | JointType::Rigid | JointType::Tau => Pose::identity(),
            // (cos θ/2, sin θ/2·e): what from_axis_angle computes, without normalizing e.
            JointType::HingeX | JointType::HingeY | JointType::HingeZ => {
                let (sn, c) = crate::transform::sin_cos(0.5 * g(0));
                let q = match self.kind {
                    JointType::HingeX => Quaternion::new(c, sn, 0.0, 0.0),
                    JointType::HingeY => Quaternion::new(c, 0.0, sn, 0.0),
                    _ => Quaternion::new(c, 0.0, 0.0, sn),
                };
                Pose::from_parts(tr(0., 0., 0.), UnitQuaternion::new_unchecked(q))
            }
            JointType::Hinge => Pose::from_parts(tr(0., 0., 0.), rot(self.axis, g(0))),
            JointType::TransX => Pose::translation(g(0), 0., 0.),
            JointType::TransY => Pose::translation(0., g(0), 0.),
            JointType::TransZ => Pose::translation(0., 0., g(0)),
            JointType::TransXY => Pose::translation(g(0), g(1), 0.),
            JointType::Trans3 => Pose::translation(g(0), g(1), g(2)),
            JointType::TransXYPhi => Pose::from_parts(tr(g(0), g(1), 0.), rot(Vector3::z(), g(2))),
            JointType::TransYPhi => Pose::from_parts(tr(0., g(0), 0.), rot(Vector3::z(), g(1))),
            JointType::PhiTransXY => {
                let r = rot(Vector3::z(), g(0));
                let t = r * Vector3::new(g(1), g(2), 0.);
                Pose::from_parts(tr(t.x, t.y, t.z), r)
            }
            JointType::Universal => {
                Pose::from_parts(tr(0., 0., 0.), rot(Vector3::x(), g(0)) * rot(Vector3::y(), g(1)))
            }
            JointType::CircleZ => Pose::from_parts(tr(0., 0., 0.), quat_normalized(g(0), 0., 0., g(1))),
            JointType::QuatBall => Pose::from_parts(tr(0., 0., 0.), quat_normalized(g(0), g(1), g(2), g(3))),
            JointType::XBall => Pose::from_parts(tr(g(0), 0., 0.), quat_normalized(g(1), g(2), g(3), g(4))),
            JointType::Free => {
                Pose::from_parts(tr(g(0), g(1), g(2)), quat_normalized(g(3), g(4), g(5), g(6)))
            }
            JointType::Generic(code) => generic_transform(code, q, s).0,
        }
    }

    /// Local twists `(v_i, w_i)` in parent coordinates (see the module doc), already
    /// multiplied by the joint scale. Written into `out`, one entry per coordinate.
    pub fn local_twists(&self, q: &[f64], out: &mut Vec<(Vector3<f64>, Vector3<f64>)>) {
        out.clear();
        let s = self.scale;
        let g = |i: usize| q.get(i).copied().unwrap_or(0.0) * s;
        let zero = Vector3::zeros();
        let (ex, ey, ez) = (Vector3::x(), Vector3::y(), Vector3::z());
        match &self.kind {
            JointType::None | JointType::Rigid => {}
            JointType::Tau => out.push((zero, zero)),
            JointType::HingeX => out.push((zero, ex * s)),
            JointType::HingeY => out.push((zero, ey * s)),
            JointType::HingeZ => out.push((zero, ez * s)),
            JointType::Hinge => out.push((zero, self.axis * s)),
            JointType::TransX => out.push((ex * s, zero)),
            JointType::TransY => out.push((ey * s, zero)),
            JointType::TransZ => out.push((ez * s, zero)),
            JointType::TransXY => out.extend([(ex * s, zero), (ey * s, zero)]),
            JointType::Trans3 => out.extend([(ex * s, zero), (ey * s, zero), (ez * s, zero)]),
            JointType::TransXYPhi => out.extend([(ex * s, zero), (ey * s, zero), (zero, ez * s)]),
            JointType::TransYPhi => out.extend([(ey * s, zero), (zero, ez * s)]),
            JointType::PhiTransXY => {
                let r = axis_angle(ez, g(0));
                let t = r * Vector3::new(g(1), g(2), 0.);
                out.extend([(ez.cross(&t) * s, ez * s), (r * ex * s, zero), (r * ey * s, zero)]);
            }
            JointType::Universal => {
                let ry = axis_angle(ex, g(0)) * ey;
                out.extend([(zero, ex * s), (zero, ry * s)]);
            }
            JointType::CircleZ => {
                // R = Rz(θ) with θ = 2·atan2(s, c).
                let (c, sn) = (g(0), g(1));
                let n2 = c * c + sn * sn;
                if n2 > 0.0 {
                    out.extend([(zero, ez * (-2.0 * sn / n2) * s), (zero, ez * (2.0 * c / n2) * s)]);
                } else {
                    out.extend([(zero, zero), (zero, zero)]);
                }
            }
            JointType::QuatBall => quat_twists(&[g(0), g(1), g(2), g(3)], s, out),
            JointType::XBall => {
                out.push((ex * s, zero));
                quat_twists(&[g(1), g(2), g(3), g(4)], s, out);
            }
            JointType::Free => {
                out.extend([(ex * s, zero), (ey * s, zero), (ez * s, zero)]);
                quat_twists(&[g(3), g(4), g(5), g(6)], s, out);
            }
            JointType::Generic(code) => {
                let (_, twists) = generic_transform(code, q, s);
                out.extend(twists);
            }
        }
    }

    /// Joint coordinates that reproduce a relative pose as well as the type allows
    /// (RAI's `calcDofsFromConfig`): hinge angles wrapped to (−π, π], translations copied,
    /// quaternions copied; divided by the joint scale.
    #[must_use]
    pub fn coordinates_from_pose(&self, pose: &Pose, previous: &[f64]) -> Vec<f64> {
        let t = pose.translation.vector;
        let q = pose.rotation.quaternion();
        let angle_about = |axis: Vector3<f64>| -> f64 {
            let v = Vector3::new(q.i, q.j, q.k);
            wrap_angle(2.0 * v.dot(&axis).atan2(q.w))
        };
        let s = if self.scale == 0.0 { 1.0 } else { self.scale };
        let raw: Vec<f64> = match &self.kind {
            JointType::None | JointType::Rigid => Vec::new(),
            JointType::Tau => previous.to_vec(),
            JointType::HingeX => vec![angle_about(Vector3::x())],
            JointType::HingeY => vec![angle_about(Vector3::y())],
            JointType::HingeZ => vec![angle_about(Vector3::z())],
            JointType::Hinge => vec![angle_about(self.axis)],
            JointType::TransX => vec![t.x],
            JointType::TransY => vec![t.y],
            JointType::TransZ => vec![t.z],
            JointType::TransXY => vec![t.x, t.y],
            JointType::Trans3 => vec![t.x, t.y, t.z],
            JointType::TransXYPhi => vec![t.x, t.y, angle_about(Vector3::z())],
            JointType::TransYPhi => vec![t.y, angle_about(Vector3::z())],
            JointType::PhiTransXY => {
                let phi = angle_about(Vector3::z());
                let back = axis_angle(Vector3::z(), -phi) * t;
                vec![phi, back.x, back.y]
            }
            JointType::Universal => {
                let roll = (2.0 * (q.w * q.i - q.j * q.k)).atan2(1.0 - 2.0 * (q.i * q.i + q.j * q.j));
                let pitch = (2.0 * (q.w * q.j + q.k * q.i)).clamp(-1.0, 1.0).asin();
                vec![roll, pitch]
            }
            JointType::CircleZ => vec![q.w, q.k],
            JointType::QuatBall => vec![q.w, q.i, q.j, q.k],
            JointType::XBall => vec![t.x, q.w, q.i, q.j, q.k],
            JointType::Free => vec![t.x, t.y, t.z, q.w, q.i, q.j, q.k],
            // A generic code has no unique inverse; keep the previous coordinates.
            JointType::Generic(_) => return previous.to_vec(),
        };
        raw.into_iter().map(|v| v / s).collect()
    }
}

fn wrap_angle(a: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let mut a = a % (2.0 * pi);
    if a > pi {
        a -= 2.0 * pi;
    } else if a <= -pi {
        a += 2.0 * pi;
    }
    a
}

/// Angular twists of a normalized-quaternion rotation with respect to its 4 raw
/// coordinates: `w_i = 2·vec(e_i ⊗ conj(q̂)) / |q|`.
fn quat_twists(q: &[f64; 4], s: f64, out: &mut Vec<(Vector3<f64>, Vector3<f64>)>) {
    let raw = Quaternion::new(q[0], q[1], q[2], q[3]);
    let n = raw.norm();
    if n <= 0.0 || !n.is_finite() {
        out.extend(std::iter::repeat_n((Vector3::zeros(), Vector3::zeros()), 4));
        return;
    }
    let qhat_conj = (raw / n).conjugate();
    let units = [
        Quaternion::new(1.0, 0.0, 0.0, 0.0),
        Quaternion::new(0.0, 1.0, 0.0, 0.0),
        Quaternion::new(0.0, 0.0, 1.0, 0.0),
        Quaternion::new(0.0, 0.0, 0.0, 1.0),
    ];
    for e in units {
        let p = e * qhat_conj;
        out.push((Vector3::zeros(), Vector3::new(p.i, p.j, p.k) * (2.0 / n) * s));
    }
}

/// A local twist `(linear, angular)` of one coordinate.
type Twist = (Vector3<f64>, Vector3<f64>);

/// The transform of a generic code and its twists: letters apply left to right in the
/// current frame; `x y z` translate, `X Y Z` translate negatively, `a b c` rotate about
/// x/y/z, `A B C` negatively, `wwww` a normalized quaternion, `t` nothing.
fn generic_transform(code: &str, q: &[f64], s: f64) -> (Pose, Vec<Twist>) {
    let mut pose = Pose::identity();
    // For each coordinate: (kind, pose before it, local direction).
    let mut marks: Vec<(u8, Pose, Vector3<f64>)> = Vec::new();
    let letters = code.as_bytes();
    let mut i = 0;
    while i < letters.len() {
        let val = q.get(i).copied().unwrap_or(0.0) * s;
        let c = letters[i];
        let (axis, sign) = match c.to_ascii_lowercase() {
            b'x' | b'a' => (Vector3::x(), 1.0),
            b'y' | b'b' => (Vector3::y(), 1.0),
            _ => (Vector3::z(), 1.0),
        };
        let sign = if c.is_ascii_uppercase() { -sign } else { sign };
        match c {
            b'x' | b'y' | b'z' | b'X' | b'Y' | b'Z' => {
                marks.push((b't', pose, axis * sign));
                pose.translation.vector += pose.rotation * (axis * sign * val);
            }
            b'a' | b'b' | b'c' | b'A' | b'B' | b'C' => {
                marks.push((b'r', pose, axis * sign));
                pose.rotation *= axis_angle(axis * sign, val);
            }
            b'w' => {
                let coord = |k: usize| q.get(i + k).copied().unwrap_or(0.0) * s;
                let qq = [val, coord(1), coord(2), coord(3)];
                let mut tw = Vec::new();
                quat_twists(&qq, s, &mut tw);
                // The twists are in the frame before this rotation and already scaled.
                marks.extend(tw.into_iter().map(|(_, w)| (b'w', pose, w)));
                pose.rotation *= quat_normalized(qq[0], qq[1], qq[2], qq[3]);
                i += 3;
            }
            _ => marks.push((b'0', pose, Vector3::zeros())),
        }
        i += 1;
    }
    let t_end = pose.translation.vector;
    let twists = marks
        .into_iter()
        .map(|(kind, before, dir)| match kind {
            b't' => (before.rotation * dir * s, Vector3::zeros()),
            b'r' => {
                let w = before.rotation * dir * s;
                (w.cross(&(t_end - before.translation.vector)), w)
            }
            b'w' => {
                // `dir` already includes the scale factor and is in the frame before the rotation.
                let w = before.rotation * dir;
                (w.cross(&(t_end - before.translation.vector)), w)
            }
            _ => (Vector3::zeros(), Vector3::zeros()),
        })
        .collect();
    (pose, twists)
}

/// Quaternion of a unit rotation as an `UnitQuaternion` from 4 raw numbers (helper for
/// callers that hold joint coordinates).
#[must_use]
pub fn quat_from_coords(c: &[f64]) -> UnitQuaternion<f64> {
    quat_normalized(
        c.first().copied().unwrap_or(1.0),
        c.get(1).copied().unwrap_or(0.0),
        c.get(2).copied().unwrap_or(0.0),
        c.get(3).copied().unwrap_or(0.0),
    )
}

/// Writes the rotation `(cos θ/2, sin θ/2 · e_axis)` (no translation) into `out`, field by
/// field: building the pose in a temporary and copying it stalls on store forwarding
/// (8-byte stores read back as 16-byte loads), once the largest cost of setting a joint
/// state.
#[inline]
pub(crate) fn write_axis_rotation(out: &mut Pose, axis: usize, sin_half: f64, cos_half: f64) {
    let t = &mut out.translation.vector;
    t.x = 0.0;
    t.y = 0.0;
    t.z = 0.0;
    let r = out.rotation.as_mut_unchecked();
    r.coords.x = if axis == 0 { sin_half } else { 0.0 };
    r.coords.y = if axis == 1 { sin_half } else { 0.0 };
    r.coords.z = if axis == 2 { sin_half } else { 0.0 };
    r.coords.w = cos_half;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all_types() -> Vec<JointType> {
        vec![
            JointType::HingeX,
            JointType::HingeY,
            JointType::HingeZ,
            JointType::Hinge,
            JointType::TransX,
            JointType::TransY,
            JointType::TransZ,
            JointType::TransXY,
            JointType::Trans3,
            JointType::TransXYPhi,
            JointType::TransYPhi,
            JointType::PhiTransXY,
            JointType::Universal,
            JointType::CircleZ,
            JointType::QuatBall,
            JointType::XBall,
            JointType::Free,
            JointType::Generic("xcYaB".into()),
            JointType::Generic("zwwww".into()),
        ]
    }

    /// Finite-difference check of the twist rule on a point attached below the joint.
    #[test]
    fn twists_match_finite_differences() {
        let y_local = Vector3::new(0.3, -0.2, 0.5);
        for kind in all_types() {
            let mut j = Joint::new(kind.clone());
            j.scale = 1.3;
            j.axis = Vector3::new(0.3, -0.5, 0.8).normalize();
            let d = j.dim();
            let q: Vec<f64> = (0..d).map(|i| 0.3 + 0.17 * i as f64).collect();
            let mut tw = Vec::new();
            j.local_twists(&q, &mut tw);
            assert_eq!(tw.len(), d, "{kind:?}");
            let t0 = j.transform(&q);
            for i in 0..d {
                let h = 1e-6;
                let mut qp = q.clone();
                qp[i] += h;
                let mut qm = q.clone();
                qm[i] -= h;
                let pp = j.transform(&qp) * nalgebra::Point3::from(y_local);
                let pm = j.transform(&qm) * nalgebra::Point3::from(y_local);
                let fd = (pp - pm) / (2.0 * h);
                let (v, w) = tw[i];
                let p0 = t0 * nalgebra::Point3::from(y_local);
                let an = v + w.cross(&(p0.coords - t0.translation.vector));
                assert!((fd - an).norm() < 1e-7, "{kind:?} coord {i}: fd {fd:?} an {an:?}");
                // Angular part: R(q+h) R(q-h)^T ≈ exp(2h [w]×)
                let rp = j.transform(&qp).rotation;
                let rm = j.transform(&qm).rotation;
                let dr = (rp * rm.inverse()).scaled_axis() / (2.0 * h);
                assert!(
                    (dr - w).norm() < 1e-6,
                    "{kind:?} coord {i}: angular fd {dr:?} an {w:?}"
                );
            }
        }
    }

    #[test]
    fn coordinates_round_trip() {
        for kind in all_types() {
            if matches!(kind, JointType::Generic(_)) {
                continue;
            }
            let j = Joint::new(kind.clone());
            let d = j.dim();
            let mut q: Vec<f64> = (0..d).map(|i| 0.3 + 0.1 * i as f64).collect();
            if let Some(o) = kind.quaternion_offset() {
                let n: f64 = q[o..o + 4].iter().map(|v| v * v).sum::<f64>().sqrt();
                for v in &mut q[o..o + 4] {
                    *v /= n;
                }
            }
            if kind == JointType::CircleZ {
                let n = (q[0] * q[0] + q[1] * q[1]).sqrt();
                q[0] /= n;
                q[1] /= n;
            }
            let back = j.coordinates_from_pose(&j.transform(&q), &q);
            for (a, b) in q.iter().zip(&back) {
                assert!((a - b).abs() < 1e-12, "{kind:?}: {q:?} -> {back:?}");
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for kind in all_types() {
            assert_eq!(JointType::from_name(&kind.name()), Some(kind.clone()));
        }
        assert_eq!(JointType::from_name("hingeQ"), None);
    }
}

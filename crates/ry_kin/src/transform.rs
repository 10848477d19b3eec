//! Poses: the `Pose` alias, RAI's 7-vector layout, and the transformation-string grammar.
//!
//! A pose is a `nalgebra::Isometry3<f64>`; as a 7-vector it is `[x, y, z, qw, qx, qy, qz]`
//! (scalar first, RAI's order). Composition is the plain Hamilton product without sign
//! canonicalization, so world quaternions match RAI's sign as composed.
//!
//! [`parse_transform`] reads RAI's turtle-style strings: operations apply left to right,
//! each relative to the already transformed frame (`t(x y z)`, `d(deg ax ay az)`,
//! `r(rad ax ay az)`, `q(w x y z)`, `E(roll pitch yaw)`, `p(x y z w qx qy qz)`, the ignored
//! `T`, a bare or bracketed 7-vector; `|` or `>` ends reading).

use crate::{KinError, Result};
use nalgebra::{Isometry3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3};

/// A rigid transform: `world_from_frame` or `parent_from_frame`.
pub type Pose = Isometry3<f64>;

// The constants of `sin_cos`: 2/π; π/2 = PIO2_HI + PIO2_LO, where the high part has 33
// significant bits so that k · PIO2_HI is exact for |k| < 2^20; fdlibm's published
// minimax coefficients of `__kernel_sin` (S) and `__kernel_cos` (C) on [−π/4, π/4]; and
// 1.5 · 2^52, whose addition rounds to an integer held in the low mantissa bits.
const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
#[allow(
    clippy::excessive_precision,
    reason = "the published constant, digit for digit"
)]
const PIO2_HI: f64 = 1.570_796_326_734_125_614_17;
#[allow(
    clippy::excessive_precision,
    reason = "the published constant, digit for digit"
)]
const PIO2_LO: f64 = 6.077_100_506_506_192_249_32e-11;
#[allow(
    clippy::excessive_precision,
    reason = "the published coefficients, digit for digit"
)]
const S: [f64; 6] = [
    -1.666_666_666_666_663_243_48e-1,
    8.333_333_333_322_489_461_24e-3,
    -1.984_126_982_985_794_931_34e-4,
    2.755_731_370_707_006_767_89e-6,
    -2.505_076_025_340_686_341_95e-8,
    1.589_690_995_211_550_102_21e-10,
];
#[allow(
    clippy::excessive_precision,
    reason = "the published coefficients, digit for digit"
)]
const C: [f64; 6] = [
    4.166_666_666_666_660_190_37e-2,
    -1.388_888_888_887_410_957_49e-3,
    2.480_158_728_947_672_941_78e-5,
    -2.755_731_435_139_066_330_35e-7,
    2.087_572_321_298_174_827_90e-9,
    -1.135_964_755_778_819_482_65e-11,
];
const MAGIC: f64 = 6_755_399_441_055_744.0;
/// Beyond this (and for NaN, infinities) `sin_cos` defers to libm.
const FAST_LIMIT: f64 = 1.0e5;

/// `(sin x, cos x)` to within 1.5 ulp of max(|value|, 1) (tested), several times faster
/// than libm's `sincos` (which dominated setting a joint state). Range reduction by the
/// nearest multiple of π/2 with a two-part π/2, then fdlibm's kernel polynomials (in
/// Estrin's form: a third of Horner's dependency chain), then the quadrant by bit
/// selects. Large or non-finite arguments go to libm. [`sin_cos_pair`] computes two at
/// once with bitwise the same results.
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= FAST_LIMIT {
        return x.sin_cos();
    }
    // Rounding by the magic addition: `f64::round` is a libm call on baseline x86-64.
    let kr = x * FRAC_2_PI + MAGIC;
    let k = kr - MAGIC;
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    let sp = (S[0] + z * S[1]) + z2 * (S[2] + z * S[3]) + z4 * (S[4] + z * S[5]);
    let sn = r + r * z * sp;
    let cp = (C[0] + z * C[1]) + z2 * (C[2] + z * C[3]) + z4 * (C[4] + z * C[5]);
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    // fdlibm's compensation: w + ((1 − w) − hz) recovers the rounding error of 1 − hz.
    let cs = w + (((1.0 - w) - hz) + z2 * cp);
    // Quadrant k mod 4 from the low bits of kr: odd swaps sine and cosine, the signs
    // follow bit 1 of k (sine) and of k + 1 (cosine).
    let kb = kr.to_bits();
    let swap = 0_u64.wrapping_sub(kb & 1);
    let (snb, csb) = (sn.to_bits(), cs.to_bits());
    let sb = (snb & !swap) | (csb & swap);
    let cb = (csb & !swap) | (snb & swap);
    (
        f64::from_bits(sb ^ ((kb & 2) << 62)),
        f64::from_bits(cb ^ ((kb.wrapping_add(1) & 2) << 62)),
    )
}

/// `[sin_cos(a), sin_cos(b)]` with both evaluated in the two lanes of an SSE2 register
/// (baseline on x86-64): setting a robot's joint state is bound by these polynomials.
#[cfg(target_arch = "x86_64")]
#[inline]
#[must_use]
#[allow(
    unsafe_code,
    reason = "calling an SSE2 function; SSE2 is part of the x86-64 baseline"
)]
pub fn sin_cos_pair(a: f64, b: f64) -> [(f64, f64); 2] {
    if a.is_nan() || a.abs() >= FAST_LIMIT || b.is_nan() || b.abs() >= FAST_LIMIT {
        return [sin_cos(a), sin_cos(b)];
    }
    // SAFETY: every x86-64 CPU has SSE2 (it is in the baseline target), and the function
    // only computes on its arguments.
    unsafe { sse2::sin_cos_pair(a, b) }
}

#[cfg(target_arch = "x86_64")]
mod sse2 {
    use super::{C, FRAC_2_PI, MAGIC, PIO2_HI, PIO2_LO, S};
    use std::arch::x86_64::{
        __m128d, _mm_add_epi64, _mm_add_pd, _mm_and_si128, _mm_andnot_si128, _mm_castpd_si128,
        _mm_castsi128_pd, _mm_cvtsd_f64, _mm_mul_pd, _mm_or_si128, _mm_set1_epi64x, _mm_set1_pd, _mm_set_pd,
        _mm_setzero_si128, _mm_slli_epi64, _mm_sub_epi64, _mm_sub_pd, _mm_unpackhi_pd, _mm_xor_si128,
    };

    /// `(c0 + z c1) + z² (c2 + z c3) + z⁴ (c4 + z c5)`, lane-wise.
    #[target_feature(enable = "sse2")]
    fn poly(c: &[f64; 6], z: __m128d, z2: __m128d, z4: __m128d) -> __m128d {
        let k = _mm_set1_pd;
        let lo = _mm_add_pd(k(c[0]), _mm_mul_pd(z, k(c[1])));
        let mid = _mm_mul_pd(z2, _mm_add_pd(k(c[2]), _mm_mul_pd(z, k(c[3]))));
        let hi = _mm_mul_pd(z4, _mm_add_pd(k(c[4]), _mm_mul_pd(z, k(c[5]))));
        _mm_add_pd(_mm_add_pd(lo, mid), hi)
    }

    /// The operations of `super::sin_cos`, in the same order, on two lanes.
    #[target_feature(enable = "sse2")]
    pub(super) fn sin_cos_pair(a: f64, b: f64) -> [(f64, f64); 2] {
        let k = _mm_set1_pd;
        let x = _mm_set_pd(b, a);
        let kr = _mm_add_pd(_mm_mul_pd(x, k(FRAC_2_PI)), k(MAGIC));
        let kf = _mm_sub_pd(kr, k(MAGIC));
        let r = _mm_sub_pd(
            _mm_sub_pd(x, _mm_mul_pd(kf, k(PIO2_HI))),
            _mm_mul_pd(kf, k(PIO2_LO)),
        );
        let z = _mm_mul_pd(r, r);
        let z2 = _mm_mul_pd(z, z);
        let z4 = _mm_mul_pd(z2, z2);
        let sn = _mm_add_pd(r, _mm_mul_pd(_mm_mul_pd(r, z), poly(&S, z, z2, z4)));
        let cp = poly(&C, z, z2, z4);
        let hz = _mm_mul_pd(k(0.5), z);
        let w = _mm_sub_pd(k(1.0), hz);
        let cs = _mm_add_pd(
            w,
            _mm_add_pd(_mm_sub_pd(_mm_sub_pd(k(1.0), w), hz), _mm_mul_pd(z2, cp)),
        );
        let kb = _mm_castpd_si128(kr);
        let one = _mm_set1_epi64x(1);
        let two = _mm_set1_epi64x(2);
        let swap = _mm_sub_epi64(_mm_setzero_si128(), _mm_and_si128(kb, one));
        let (snb, csb) = (_mm_castpd_si128(sn), _mm_castpd_si128(cs));
        let sb = _mm_or_si128(_mm_andnot_si128(swap, snb), _mm_and_si128(swap, csb));
        let cb = _mm_or_si128(_mm_andnot_si128(swap, csb), _mm_and_si128(swap, snb));
        let s = _mm_castsi128_pd(_mm_xor_si128(sb, _mm_slli_epi64::<62>(_mm_and_si128(kb, two))));
        let c = _mm_castsi128_pd(_mm_xor_si128(
            cb,
            _mm_slli_epi64::<62>(_mm_and_si128(_mm_add_epi64(kb, one), two)),
        ));
        [
            (_mm_cvtsd_f64(s), _mm_cvtsd_f64(c)),
            (
                _mm_cvtsd_f64(_mm_unpackhi_pd(s, s)),
                _mm_cvtsd_f64(_mm_unpackhi_pd(c, c)),
            ),
        ]
    }
}

/// `[sin_cos(a), sin_cos(b)]` (the scalar fallback off x86-64).
#[cfg(not(target_arch = "x86_64"))]
#[inline]
#[must_use]
pub fn sin_cos_pair(a: f64, b: f64) -> [(f64, f64); 2] {
    [sin_cos(a), sin_cos(b)]
}

/// `a * b` with the work that zeros in `b` make unnecessary skipped: a zero translation
/// is not rotated, and a rotation about a coordinate axis (RAI's joints and the `d(...)`
/// offsets between them: every rotation of the Panda's chain) or none at all needs half
/// or none of the quaternion products. The zero tests follow the chain's fixed pattern,
/// so they predict well. Always inlined: FK loops keep the running pose in registers (see
/// `Config::compute_chain`).
#[inline(always)]
#[must_use]
pub fn compose(a: &Pose, b: &Pose) -> Pose {
    let t = &b.translation.vector;
    let translation = if t.x == 0.0 && t.y == 0.0 && t.z == 0.0 {
        a.translation
    } else {
        Translation3::from(a.translation.vector + a.rotation * t)
    };
    let q = a.rotation.quaternion();
    let r = b.rotation.quaternion();
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let (c, ri, rj, rk) = (r.w, r.i, r.j, r.k);
    let rotation = match (ri == 0.0, rj == 0.0, rk == 0.0) {
        (true, true, true) if c == 1.0 => a.rotation,
        // q · (c + s k), q · (c + s i), q · (c + s j): the Hamilton product with two
        // components of the right factor zero.
        (true, true, _) => UnitQuaternion::new_unchecked(Quaternion::new(
            w * c - z * rk,
            x * c + y * rk,
            y * c - x * rk,
            z * c + w * rk,
        )),
        (_, true, true) => UnitQuaternion::new_unchecked(Quaternion::new(
            w * c - x * ri,
            x * c + w * ri,
            y * c + z * ri,
            z * c - y * ri,
        )),
        (true, _, true) => UnitQuaternion::new_unchecked(Quaternion::new(
            w * c - y * rj,
            x * c - z * rj,
            y * c + w * rj,
            z * c + x * rj,
        )),
        _ => a.rotation * b.rotation,
    };
    Isometry3::from_parts(translation, rotation)
}

/// A pose from `[x, y, z, qw, qx, qy, qz]`; the quaternion is normalized (a zero quaternion
/// becomes the identity rotation).
#[must_use]
pub fn pose_from_7(v: &[f64; 7]) -> Pose {
    Isometry3::from_parts(
        Translation3::new(v[0], v[1], v[2]),
        quat_normalized(v[3], v[4], v[5], v[6]),
    )
}

/// The 7-vector `[x, y, z, qw, qx, qy, qz]` of a pose, quaternion sign as stored.
#[must_use]
pub fn pose_to_7(p: &Pose) -> [f64; 7] {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    [t.x, t.y, t.z, q.w, q.i, q.j, q.k]
}

/// `[qw, qx, qy, qz]` of a rotation, sign as stored.
#[must_use]
pub fn quat_to_4(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let q = q.quaternion();
    [q.w, q.i, q.j, q.k]
}

/// A unit quaternion from (possibly unnormalized) w, x, y, z; zero gives the identity.
#[must_use]
pub fn quat_normalized(w: f64, x: f64, y: f64, z: f64) -> UnitQuaternion<f64> {
    let q = Quaternion::new(w, x, y, z);
    let n = q.norm();
    if n > 0.0 && n.is_finite() {
        UnitQuaternion::new_unchecked(q / n)
    } else {
        UnitQuaternion::identity()
    }
}

/// Rotation by `angle` radians about `axis` (need not be normalized); a zero axis gives the
/// identity.
#[must_use]
pub fn axis_angle(axis: Vector3<f64>, angle: f64) -> UnitQuaternion<f64> {
    match Unit::try_new(axis, 0.0) {
        Some(a) => {
            let (sn, c) = sin_cos(0.5 * angle);
            UnitQuaternion::new_unchecked(Quaternion::from_parts(c, a.into_inner() * sn))
        }
        None => UnitQuaternion::identity(),
    }
}

/// Flips the quaternion sign as RAI's `getFrameState` does: w < 0, or w == 0 and x < 0, or
/// w == x == 0 and y < 0.
#[must_use]
pub fn canonical_sign(q: [f64; 4]) -> [f64; 4] {
    let flip = q[0] < 0.0 || (q[0] == 0.0 && (q[1] < 0.0 || (q[1] == 0.0 && q[2] < 0.0)));
    if flip {
        [-q[0], -q[1], -q[2], -q[3]]
    } else {
        q
    }
}

/// Reads a pose from a `.g` value: a transformation string or 3 (position), 4 (quaternion)
/// or 7 numbers. Quaternions are normalized.
///
/// # Errors
/// A malformed string or an array of another length.
pub fn pose_from_numbers(v: &[f64]) -> Option<Pose> {
    match v.len() {
        3 => Some(Isometry3::translation(v[0], v[1], v[2])),
        4 => Some(Isometry3::from_parts(
            Translation3::identity(),
            quat_normalized(v[0], v[1], v[2], v[3]),
        )),
        7 => {
            let mut a = [0.0; 7];
            a.copy_from_slice(v);
            Some(pose_from_7(&a))
        }
        _ => None,
    }
}

/// Parses a transformation string (see the module doc) into a pose with a normalized
/// rotation.
///
/// # Errors
/// [`KinError::Transform`] for a wrong number of parameters, an unknown operation letter,
/// a missing parenthesis or a malformed number, naming the character position.
pub fn parse_transform(text: &str) -> Result<Pose> {
    let mut pose = Pose::identity();
    let bytes = text.as_bytes();
    let mut i = 0;
    // A leading '<' is the legacy opening of `<T ...>`.
    while i < bytes.len() && bytes[i].is_ascii_whitespace() {
        i += 1;
    }
    if i < bytes.len() && bytes[i] == b'<' {
        i += 1;
    }
    while i < bytes.len() {
        match bytes[i] {
            c if c.is_ascii_whitespace() || c == b',' => i += 1,
            b'|' | b'>' => break,
            b'T' => i += 1,
            b'[' => {
                let end = text[i..]
                    .find(']')
                    .map(|e| e + i)
                    .ok_or_else(|| transform_err(text, i, "missing ']'".into()))?;
                let nums = parse_numbers(&text[i + 1..end]).map_err(|m| transform_err(text, i + 1, m))?;
                if nums.len() != 7 {
                    let m = format!("a bracketed pose needs 7 numbers, given {}", nums.len());
                    return Err(transform_err(text, i, m));
                }
                check_quaternion(&nums[3..]).map_err(|m| transform_err(text, i, m))?;
                apply_p(&mut pose, &nums);
                i = end + 1;
            }
            b'0'..=b'9' | b'.' | b'-' | b'+' => {
                let nums = parse_numbers(&text[i..]).map_err(|m| transform_err(text, i, m))?;
                if nums.len() != 7 {
                    let m = format!("a bare pose needs 7 numbers, given {}", nums.len());
                    return Err(transform_err(text, i, m));
                }
                check_quaternion(&nums[3..]).map_err(|m| transform_err(text, i, m))?;
                apply_p(&mut pose, &nums);
                break;
            }
            tag @ (b't' | b'd' | b'r' | b'q' | b'E' | b'p') => {
                let (nums, next) = tag_arguments(text, i)?;
                apply_tag(&mut pose, tag, &nums);
                i = next;
            }
            other => {
                let m = format!("unknown transformation tag '{}'", other as char);
                return Err(transform_err(text, i, m));
            }
        }
    }
    let q = pose.rotation.into_inner();
    pose.rotation = quat_normalized(q.w, q.i, q.j, q.k);
    let finite = pose
        .translation
        .vector
        .iter()
        .chain(q.coords.iter())
        .all(|v| v.is_finite());
    if !finite {
        return Err(transform_err(
            text,
            text.len(),
            "the pose is not finite (its numbers overflow when combined)".to_owned(),
        ));
    }
    Ok(pose)
}

/// The error at byte `pos` of a transformation string (reported 1-based).
fn transform_err(text: &str, pos: usize, msg: String) -> KinError {
    KinError::Transform {
        text: text.to_string(),
        message: format!("at character {}: {msg}", pos + 1),
    }
}

/// The parenthesized numbers after the tag at byte `i`, checked against the tag's count,
/// and the position after the closing parenthesis.
fn tag_arguments(text: &str, i: usize) -> Result<(Vec<f64>, usize)> {
    let bytes = text.as_bytes();
    let tag = bytes[i];
    let mut j = i + 1;
    while j < bytes.len() && bytes[j].is_ascii_whitespace() {
        j += 1;
    }
    if j >= bytes.len() || bytes[j] != b'(' {
        let m = format!("expected '(' after '{}'", tag as char);
        return Err(transform_err(text, j.min(bytes.len()), m));
    }
    let close = text[j..]
        .find(')')
        .map(|e| e + j)
        .ok_or_else(|| transform_err(text, j, "missing ')'".into()))?;
    let nums = parse_numbers(&text[j + 1..close]).map_err(|m| transform_err(text, j + 1, m))?;
    let want = match tag {
        b't' | b'E' => 3,
        b'd' | b'r' | b'q' => 4,
        _ => 7,
    };
    if nums.len() != want {
        let m = format!(
            "error reading '{}' parameters: expected {want} numbers, given {}",
            tag as char,
            nums.len()
        );
        return Err(transform_err(text, i, m));
    }
    match tag {
        b'q' => check_quaternion(&nums).map_err(|m| transform_err(text, i, m))?,
        b'p' => check_quaternion(&nums[3..]).map_err(|m| transform_err(text, i, m))?,
        b'd' | b'r' if nums[0] != 0.0 && nums[1..].iter().all(|v| *v == 0.0) => {
            let m = format!("the rotation axis of '{}' is zero", tag as char);
            return Err(transform_err(text, i, m));
        }
        _ => {}
    }
    Ok((nums, close + 1))
}

/// Composes one tagged operation onto `pose`, in the frame the previous ones define;
/// `nums` has the count [`tag_arguments`] checked.
fn apply_tag(pose: &mut Pose, tag: u8, nums: &[f64]) {
    match tag {
        b't' => pose.translation.vector += pose.rotation * Vector3::new(nums[0], nums[1], nums[2]),
        b'd' => pose.rotation *= axis_angle(Vector3::new(nums[1], nums[2], nums[3]), nums[0].to_radians()),
        b'r' => pose.rotation *= axis_angle(Vector3::new(nums[1], nums[2], nums[3]), nums[0]),
        b'q' => {
            // Not normalized yet: RAI multiplies the raw quaternion and normalizes at the end.
            let q = pose.rotation.into_inner() * Quaternion::new(nums[0], nums[1], nums[2], nums[3]);
            pose.rotation = UnitQuaternion::new_unchecked(q);
        }
        b'E' => {
            pose.rotation *= axis_angle(Vector3::x(), nums[0])
                * axis_angle(Vector3::y(), nums[1])
                * axis_angle(Vector3::z(), nums[2]);
        }
        _ => apply_p(pose, nums),
    }
}

fn apply_p(pose: &mut Pose, n: &[f64]) {
    pose.translation.vector += pose.rotation * Vector3::new(n[0], n[1], n[2]);
    let q = pose.rotation.into_inner() * Quaternion::new(n[3], n[4], n[5], n[6]);
    pose.rotation = UnitQuaternion::new_unchecked(q);
}

fn parse_numbers(s: &str) -> std::result::Result<Vec<f64>, String> {
    s.split(|c: char| c.is_whitespace() || c == ',')
        .filter(|t| !t.is_empty())
        .map(|t| match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            // `nan` would become the identity rotation, `1e999` an infinite pose.
            Ok(_) => Err(format!("'{t}' is not a finite number")),
            Err(_) => Err(format!("'{t}' is not a number")),
        })
        .collect()
}

/// Rejects the quaternion part of a `q(...)`, `p(...)` or 7-number pose when it is zero
/// (it has no rotation to normalize to).
fn check_quaternion(q: &[f64]) -> std::result::Result<(), String> {
    if q.iter().all(|v| *v == 0.0) {
        return Err("the quaternion (0 0 0 0) has no rotation (zero norm)".to_owned());
    }
    Ok(())
}

/// Writes a pose as the 7-vector text `[x, y, z, qw, qx, qy, qz]` with round-trip precision.
#[must_use]
pub fn pose_to_text(p: &Pose) -> String {
    let v = pose_to_7(p);
    let parts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("[{}]", parts.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compose_equals_the_isometry_product() {
        // Every zero pattern of the right factor: identity, axis rotations, general ones,
        // with and without translation.
        let rots = [
            UnitQuaternion::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.7),
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -1.9),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 2.4),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1),
        ];
        let a = Isometry3::from_parts(
            Translation3::new(0.1, -0.4, 0.9),
            UnitQuaternion::from_euler_angles(-0.5, 0.8, 0.25),
        );
        for r in rots {
            for t in [
                Translation3::new(0.0, 0.0, 0.0),
                Translation3::new(0.3, 0.0, -0.2),
            ] {
                let b = Isometry3::from_parts(t, r);
                let (got, want) = (compose(&a, &b), a * b);
                assert!((got.translation.vector - want.translation.vector).norm() < 1e-15);
                assert!(
                    (got.rotation.coords - want.rotation.coords).norm() < 1e-15,
                    "{r:?}"
                );
            }
        }
    }

    #[test]
    fn sin_cos_pair_is_bitwise_sin_cos() {
        let mut x = -20.0_f64;
        while x < 20.0 {
            let y = -0.37 * x + 1e-7;
            let [p, q] = sin_cos_pair(x, y);
            let (s, c) = (sin_cos(x), sin_cos(y));
            assert_eq!(
                (p.0.to_bits(), p.1.to_bits()),
                (s.0.to_bits(), s.1.to_bits()),
                "{x}"
            );
            assert_eq!(
                (q.0.to_bits(), q.1.to_bits()),
                (c.0.to_bits(), c.1.to_bits()),
                "{y}"
            );
            x += 0.001_234_5;
        }
        let [p, q] = sin_cos_pair(f64::NAN, 2e5);
        assert!(p.0.is_nan() && p.1.is_nan());
        assert_eq!(q, 2e5_f64.sin_cos());
    }

    #[test]
    fn sin_cos_matches_libm_to_an_ulp() {
        // A deterministic sweep: dense near 0 and the quadrant boundaries, and out to the
        // libm fallback; the error is measured against libm in units of the last place of
        // the larger of |value| and 2^-53 (absolute near zeros).
        let mut x = -2.0e5_f64;
        let mut worst = 0.0_f64;
        let mut count = 0;
        while x < 2.0e5 {
            for &v in &[
                x,
                x * 1e-6,
                std::f64::consts::FRAC_PI_2 * (x / 1.0e3).round() + x * 1e-12,
            ] {
                let (s, c) = sin_cos(v);
                let (s0, c0) = v.sin_cos();
                let ulp = |t: f64| (t.abs().max(1.0) * f64::EPSILON).max(f64::EPSILON);
                worst = worst.max((s - s0).abs() / ulp(s0)).max((c - c0).abs() / ulp(c0));
                count += 1;
            }
            x += 0.618_033_988_7;
        }
        assert!(count > 600_000);
        assert!(worst <= 1.5, "worst error {worst} ulp");
        for v in [0.0, -0.0, f64::NAN, f64::INFINITY, 1e300] {
            let (s, c) = sin_cos(v);
            let (s0, c0) = v.sin_cos();
            assert!(
                s.to_bits() == s0.to_bits() || (s.is_nan() && s0.is_nan()) || s == s0,
                "{v}"
            );
            assert!(c.to_bits() == c0.to_bits() || (c.is_nan() && c0.is_nan()), "{v}");
        }
    }

    fn check(s: &str, want: [f64; 7]) {
        let p = pose_to_7(&parse_transform(s).unwrap());
        for k in 0..7 {
            assert!((p[k] - want[k]).abs() < 1e-6, "{s}: {p:?} vs {want:?}");
        }
    }

    #[test]
    fn spec_examples() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        check("t(1 2 3)", [1., 2., 3., 1., 0., 0., 0.]);
        check("d(90 0 0 1)", [0., 0., 0., h, 0., 0., h]);
        check("t(1 0 0) d(90 0 0 1)", [1., 0., 0., h, 0., 0., h]);
        check("d(90 0 0 1) t(1 0 0)", [0., 1., 0., h, 0., 0., h]);
        check("T t(1 0 0) d(90 0 0 1) t(1 0 0)", [1., 1., 0., h, 0., 0., h]);
        check("r(1.5707963 0 0 1)", [0., 0., 0., h, 0., 0., h]);
        check("d(90 1 1 0)", [0., 0., 0., h, 0.5, 0.5, 0.]);
        check("d(180 1 0 0)", [0., 0., 0., 0., 1., 0., 0.]);
        check(
            "E(0.1 0.2 0.3)",
            [0., 0., 0., 0.981856, 0.064071, 0.091158, 0.153439],
        );
        check("E(90 0 0)", [0., 0., 0., 0.525322, 0.850904, 0., 0.]);
        check("1 2 3 1 0 0 0", [1., 2., 3., 1., 0., 0., 0.]);
        check("[1, 2, 3, 0, 1, 0, 0]", [1., 2., 3., 0., 1., 0., 0.]);
        check("t(1 0 0) | d(90 0 0 1)", [1., 0., 0., 1., 0., 0., 0.]);
        check("q(1 0 0 1)", [0., 0., 0., h, 0., 0., h]);
        check("", [0., 0., 0., 1., 0., 0., 0.]);
        check(
            "t(0 0 .5) d(30 1 0 0) t(0 0 .5) d(30 1 0 0)",
            [0., -0.25, 0.9330127, 0.8660254, 0.5, 0., 0.],
        );
    }

    #[test]
    fn errors_name_the_problem() {
        let e = parse_transform("t(1 2)").unwrap_err().to_string();
        assert!(e.contains("expected 3 numbers, given 2"), "{e}");
        let e = parse_transform("t(1 2 3) X(1)").unwrap_err().to_string();
        assert!(
            e.contains("unknown transformation tag 'X'") && e.contains("character 10"),
            "{e}"
        );
        assert!(parse_transform("t(1 2 3").is_err());
        assert!(parse_transform("t(1 a 3)").is_err());
    }
}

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
        Some(a) => UnitQuaternion::from_axis_angle(&a, angle),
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
    let err = |pos: usize, msg: String| KinError::Transform {
        text: text.to_string(),
        message: format!("at character {}: {msg}", pos + 1),
    };
    let mut i = 0;
    // A leading '<' is the legacy opening of `<T ...>`.
    while i < bytes.len() && bytes[i].is_ascii_whitespace() {
        i += 1;
    }
    if i < bytes.len() && bytes[i] == b'<' {
        i += 1;
    }
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() || c == b',' {
            i += 1;
            continue;
        }
        match c {
            b'|' | b'>' => break,
            b'T' => {
                i += 1;
            }
            b'[' => {
                let end = text[i..]
                    .find(']')
                    .map(|e| e + i)
                    .ok_or_else(|| err(i, "missing ']'".into()))?;
                let nums = parse_numbers(&text[i + 1..end]).map_err(|m| err(i + 1, m))?;
                if nums.len() != 7 {
                    return Err(err(
                        i,
                        format!("a bracketed pose needs 7 numbers, given {}", nums.len()),
                    ));
                }
                apply_p(&mut pose, &nums);
                i = end + 1;
            }
            b'0'..=b'9' | b'.' | b'-' | b'+' => {
                let nums = parse_numbers(&text[i..]).map_err(|m| err(i, m))?;
                if nums.len() != 7 {
                    return Err(err(
                        i,
                        format!("a bare pose needs 7 numbers, given {}", nums.len()),
                    ));
                }
                apply_p(&mut pose, &nums);
                break;
            }
            b't' | b'd' | b'r' | b'q' | b'E' | b'p' => {
                let mut j = i + 1;
                while j < bytes.len() && bytes[j].is_ascii_whitespace() {
                    j += 1;
                }
                if j >= bytes.len() || bytes[j] != b'(' {
                    return Err(err(
                        j.min(bytes.len()),
                        format!("expected '(' after '{}'", c as char),
                    ));
                }
                let close = text[j..]
                    .find(')')
                    .map(|e| e + j)
                    .ok_or_else(|| err(j, "missing ')'".into()))?;
                let nums = parse_numbers(&text[j + 1..close]).map_err(|m| err(j + 1, m))?;
                let want = match c {
                    b't' | b'E' => 3,
                    b'd' | b'r' | b'q' => 4,
                    _ => 7,
                };
                if nums.len() != want {
                    return Err(err(
                        i,
                        format!(
                            "error reading '{}' parameters: expected {want} numbers, given {}",
                            c as char,
                            nums.len()
                        ),
                    ));
                }
                match c {
                    b't' => {
                        pose.translation.vector += pose.rotation * Vector3::new(nums[0], nums[1], nums[2])
                    }
                    b'd' => {
                        let r = axis_angle(Vector3::new(nums[1], nums[2], nums[3]), nums[0].to_radians());
                        pose.rotation *= r;
                    }
                    b'r' => {
                        let r = axis_angle(Vector3::new(nums[1], nums[2], nums[3]), nums[0]);
                        pose.rotation *= r;
                    }
                    b'q' => {
                        // Not normalized yet: RAI multiplies the raw quaternion and normalizes at the end.
                        let q =
                            pose.rotation.into_inner() * Quaternion::new(nums[0], nums[1], nums[2], nums[3]);
                        pose.rotation = UnitQuaternion::new_unchecked(q);
                    }
                    b'E' => {
                        let r = axis_angle(Vector3::x(), nums[0])
                            * axis_angle(Vector3::y(), nums[1])
                            * axis_angle(Vector3::z(), nums[2]);
                        pose.rotation *= r;
                    }
                    _ => apply_p(&mut pose, &nums),
                }
                i = close + 1;
            }
            other => {
                return Err(err(i, format!("unknown transformation tag '{}'", other as char)));
            }
        }
    }
    let q = pose.rotation.into_inner();
    pose.rotation = quat_normalized(q.w, q.i, q.j, q.k);
    Ok(pose)
}

fn apply_p(pose: &mut Pose, n: &[f64]) {
    pose.translation.vector += pose.rotation * Vector3::new(n[0], n[1], n[2]);
    let q = pose.rotation.into_inner() * Quaternion::new(n[3], n[4], n[5], n[6]);
    pose.rotation = UnitQuaternion::new_unchecked(q);
}

fn parse_numbers(s: &str) -> std::result::Result<Vec<f64>, String> {
    s.split(|c: char| c.is_whitespace() || c == ',')
        .filter(|t| !t.is_empty())
        .map(|t| t.parse::<f64>().map_err(|_| format!("'{t}' is not a number")))
        .collect()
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

//! Pinhole cameras with RAI's conventions.
//!
//! A camera frame carries `focalLength` (relative to the image height, so
//! `fx = fy = focalLength · height`), `width`, `height` (pixels) and `zRange` (near and far
//! clipping distances in metres). The camera looks along the **+z** axis of its frame, with
//! image columns growing along +x and image rows along +y (checked against `robotic`
//! 0.4.2's `CameraView`: a box at `+z` of an unrotated camera frame is seen, one at `+x`
//! appears right of the centre, one at `+y` below it). The principal point is the image
//! centre, `cx = width / 2`, `cy = height / 2`, in continuous pixel coordinates where pixel
//! `(row v, column u)` covers `[u, u + 1) × [v, v + 1)` and is sampled at its centre.
//!
//! With these conventions a pixel with depth `d` back-projects to the camera-frame point
//! `((u − cx)/fx · d, (v − cy)/fy · d, d)`, RAI's `depthImage2PointCloud`.

use crate::{RenderError, Result};
use nalgebra::{Isometry3, Point3, Vector3};
use ry_graph::Value;
use ry_kin::{Config, FrameId};

/// A pinhole camera: pose and intrinsics.
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// The camera's pose, `world_from_camera`.
    pub world_from_camera: Isometry3<f64>,
    /// Image width in pixels.
    pub width: usize,
    /// Image height in pixels.
    pub height: usize,
    /// Focal length relative to the image height (`fy = focal_length · height`).
    pub focal_length: f64,
    /// Near and far clipping distances along the optical axis, metres.
    pub z_range: [f64; 2],
    /// The frame the camera was read from: its own shape is not drawn (a camera does not
    /// see its body or marker).
    pub frame: Option<FrameId>,
}

/// Intrinsics a camera frame gets for attributes it does not set.
const DEFAULT_WIDTH: usize = 640;
const DEFAULT_HEIGHT: usize = 480;
const DEFAULT_FOCAL_LENGTH: f64 = 1.0;
const DEFAULT_Z_RANGE: [f64; 2] = [0.1, 50.0];

/// Upper bound on either image side, so an attribute typo cannot allocate gigabytes.
pub const MAX_IMAGE_SIDE: usize = 16_384;

impl Camera {
    /// The camera of RAI's viewer window before anything moves it: 600 × 500 pixels,
    /// focal length √3 (a 32° vertical field of view), at (2, 5, 1.7) looking back at the
    /// scene around (0, 0, 0.8), as `robotic` 0.4.2 reports `getCamera_pose()`.
    #[must_use]
    pub fn viewer_default() -> Camera {
        let pose = ry_kin::transform::pose_from_7(&[
            2.0,
            5.0,
            1.7,
            -0.124_803_64,
            0.142_076_41,
            0.737_743_48,
            -0.648_053_16,
        ]);
        Camera {
            world_from_camera: pose,
            width: 600,
            height: 500,
            focal_length: 3f64.sqrt(),
            z_range: [0.1, 100.0],
            frame: None,
        }
    }

    /// A camera with the given intrinsics, checked.
    ///
    /// # Errors
    /// [`RenderError::InvalidCamera`] for a zero or huge image size, a non-positive or
    /// non-finite focal length, or a z range that is not `0 < near < far`.
    pub fn new(
        world_from_camera: Isometry3<f64>,
        width: usize,
        height: usize,
        focal_length: f64,
        z_range: [f64; 2],
    ) -> Result<Camera> {
        let c = Camera {
            world_from_camera,
            width,
            height,
            focal_length,
            z_range,
            frame: None,
        };
        c.check("camera")?;
        Ok(c)
    }

    /// Reads a camera frame: its current world pose (requires
    /// [`Config::ensure_kinematics`]) and the attributes `focalLength`, `width`, `height`,
    /// `zRange`; missing ones default to 1.0, 640, 480 and [0.1, 50].
    ///
    /// # Errors
    /// An out-of-range frame index or attributes that fail [`Camera::new`]'s checks.
    pub fn from_frame(config: &Config, id: FrameId) -> Result<Camera> {
        let frame = config.frame(id)?;
        let attrs = &frame.attributes;
        let number = |key: &str| match attrs.get(key) {
            Some(Value::Number(x)) => Some(*x),
            Some(Value::Numbers(v)) if v.len() == 1 => v.first().copied(),
            _ => None,
        };
        let side = |key: &str, default: usize| -> Result<usize> {
            match number(key) {
                None => Ok(default),
                Some(x) if x.is_finite() && x >= 1.0 && x <= MAX_IMAGE_SIDE as f64 => Ok(x.round() as usize),
                Some(x) => Err(RenderError::InvalidCamera {
                    camera: frame.name.clone(),
                    message: format!("{key} must be a pixel count in [1, {MAX_IMAGE_SIDE}], given {x}"),
                }),
            }
        };
        let z_range = match attrs.get("zRange") {
            Some(Value::Numbers(v)) if v.len() == 2 => [v[0], v[1]],
            None => DEFAULT_Z_RANGE,
            Some(other) => {
                return Err(RenderError::InvalidCamera {
                    camera: frame.name.clone(),
                    message: format!(
                        "zRange must be two numbers [near far], given a {}",
                        other.type_name()
                    ),
                })
            }
        };
        let c = Camera {
            world_from_camera: config.world_cached(id),
            width: side("width", DEFAULT_WIDTH)?,
            height: side("height", DEFAULT_HEIGHT)?,
            focal_length: number("focalLength").unwrap_or(DEFAULT_FOCAL_LENGTH),
            z_range,
            frame: Some(id),
        };
        c.check(&frame.name)?;
        Ok(c)
    }

    fn check(&self, name: &str) -> Result<()> {
        let bad = |message: String| {
            Err(RenderError::InvalidCamera {
                camera: name.to_string(),
                message,
            })
        };
        if self.width == 0 || self.height == 0 || self.width > MAX_IMAGE_SIDE || self.height > MAX_IMAGE_SIDE
        {
            return bad(format!(
                "image size {} × {} is not in [1, {MAX_IMAGE_SIDE}]",
                self.width, self.height
            ));
        }
        if !(self.focal_length.is_finite() && self.focal_length > 0.0) {
            return bad(format!(
                "focalLength must be positive, given {}",
                self.focal_length
            ));
        }
        let [near, far] = self.z_range;
        if !(near.is_finite() && far.is_finite() && near > 0.0 && far > near) {
            return bad(format!(
                "zRange must satisfy 0 < near < far, given [{near}, {far}]"
            ));
        }
        if !self
            .world_from_camera
            .translation
            .vector
            .iter()
            .all(|x| x.is_finite())
        {
            return bad("the camera pose is not finite".to_string());
        }
        Ok(())
    }

    /// `[fx, fy, cx, cy]` in pixels (RAI's `getFxycxy`).
    #[must_use]
    pub fn fxycxy(&self) -> [f64; 4] {
        let f = self.focal_length * self.height as f64;
        [f, f, self.width as f64 / 2.0, self.height as f64 / 2.0]
    }

    /// The continuous pixel coordinates `(u, v)` and depth of a world point, or `None`
    /// behind the camera.
    #[must_use]
    pub fn project(&self, world: &Point3<f64>) -> Option<(f64, f64, f64)> {
        let p = self.world_from_camera.inverse_transform_point(world);
        if p.z <= 0.0 {
            return None;
        }
        let [fx, fy, cx, cy] = self.fxycxy();
        Some((fx * p.x / p.z + cx, fy * p.y / p.z + cy, p.z))
    }

    /// The world point seen at continuous pixel coordinates `(u, v)` with depth `d`.
    #[must_use]
    pub fn unproject(&self, u: f64, v: f64, depth: f64) -> Point3<f64> {
        let [fx, fy, cx, cy] = self.fxycxy();
        let p = Point3::new((u - cx) / fx * depth, (v - cy) / fy * depth, depth);
        self.world_from_camera * p
    }

    /// Places the camera at `eye` looking at `target`, with image rows going "down" as
    /// close to world −z as possible.
    #[must_use]
    pub fn looking_at(mut self, eye: Point3<f64>, target: Point3<f64>) -> Camera {
        let forward = target - eye;
        if forward.norm() > 0.0 {
            let z = forward.normalize();
            let down = Vector3::new(0.0, 0.0, -1.0);
            let x = match down.cross(&z).try_normalize(1e-9) {
                Some(x) => x,
                None => Vector3::x(),
            };
            let y = z.cross(&x);
            let rot = nalgebra::Rotation3::from_basis_unchecked(&[x, y, z]);
            self.world_from_camera = Isometry3::from_parts(
                eye.coords.into(),
                nalgebra::UnitQuaternion::from_rotation_matrix(&rot),
            );
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fxycxy_of_the_panda_top_camera() {
        // pandaSingle's cameraTop: focalLength .895, 640 × 360; robotic 0.4.2 reports
        // getFxycxy() = [322.2, 322.2, 320, 180].
        let c = Camera::new(Isometry3::identity(), 640, 360, 0.895, [0.5, 100.0]).unwrap();
        let f = c.fxycxy();
        assert!((f[0] - 322.2).abs() < 1e-9 && (f[1] - 322.2).abs() < 1e-9);
        assert_eq!((f[2], f[3]), (320.0, 180.0));
    }

    #[test]
    fn project_unproject_round_trip() {
        let c = Camera::viewer_default();
        let p = Point3::new(0.3, -0.2, 0.9);
        let (u, v, d) = c.project(&p).unwrap();
        let back = c.unproject(u, v, d);
        assert!((back - p).norm() < 1e-12);
    }

    #[test]
    fn looking_at_points_the_optical_axis() {
        let c = Camera::viewer_default().looking_at(Point3::new(0.0, -3.0, 2.0), Point3::new(0.0, 0.0, 1.0));
        let (u, v, _) = c.project(&Point3::new(0.0, 0.0, 1.0)).unwrap();
        assert!((u - 300.0).abs() < 1e-9 && (v - 250.0).abs() < 1e-9);
        // A point above the target appears above the image centre (rows grow downwards).
        let (_, v_up, _) = c.project(&Point3::new(0.0, 0.0, 1.5)).unwrap();
        assert!(v_up < 250.0);
    }

    #[test]
    fn rejects_bad_intrinsics() {
        assert!(Camera::new(Isometry3::identity(), 0, 10, 1.0, [0.1, 1.0]).is_err());
        assert!(Camera::new(Isometry3::identity(), 10, 10, -1.0, [0.1, 1.0]).is_err());
        assert!(Camera::new(Isometry3::identity(), 10, 10, 1.0, [1.0, 0.5]).is_err());
    }
}

//! `Frame`: a handle to one frame of a `Config`. It holds the configuration and the
//! frame's uid, so it stays valid when other frames are deleted, and raises when its own
//! frame is gone. Every setter returns the frame so calls chain.

use crate::config::{frame_id, PyConfig};
use crate::conv;
use crate::conv::{
    arr1, arr2, dict_to_graph, graph_to_dict, pose7, quat4, rot3, rot_rows, transform_rows, vec_f64,
    vec_finite, vec_n, Vec1, Vec2,
};
use crate::errors::{guard, CoreError};
use crate::python_types;
use nalgebra::{Translation3, Vector3};
use numpy::PyArrayMethods;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use ry_kin::transform::{parse_transform, pose_to_7, quat_to_4, Pose};
use ry_kin::{FrameId, Joint, JointType, ShapeKind};

/// A frame of a configuration.
#[pyclass(module = "robotic_rs._native", name = "Frame", frozen)]
#[derive(Debug)]
pub struct PyFrame {
    pub(crate) config: Py<PyConfig>,
    pub(crate) uid: u64,
}

type Slf<'py> = PyRef<'py, PyFrame>;

/// Which pose a setter edits.
#[derive(Debug, Clone, Copy)]
enum Space {
    World,
    Parent,
}

impl PyFrame {
    /// Runs `f` on the core configuration and this frame's current index.
    fn with<T>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut ry_kin::Config, FrameId) -> Result<T, CoreError>,
    ) -> PyResult<T> {
        let cfg = self.config.bind(py);
        let mut c = crate::errors::write(cfg, "the Config of this Frame")?;
        let c = &mut c.inner;
        guard(|| {
            let id = c.by_uid(self.uid)?;
            f(c, id)
        })
    }

    /// The world pose (for other bindings).
    pub(crate) fn world_pose(&self, py: Python<'_>) -> PyResult<Pose> {
        self.with(py, |c, id| Ok(c.world(id)?))
    }

    /// The world pose, or the pose relative to another frame when one is given.
    fn pose_in(&self, py: Python<'_>, relative_to: Option<&Bound<'_, PyAny>>) -> PyResult<Pose> {
        let rel = relative_to
            .filter(|o| !o.is_none())
            .map(|o| self.other(py, o))
            .transpose()?;
        self.with(py, |c, id| {
            let x = c.world(id)?;
            Ok(match rel {
                Some(r) => c.world(r)?.inv_mul(&x),
                None => x,
            })
        })
    }

    /// Reads the world (or parent-relative) pose, changes it, writes it back.
    fn edit_pose(&self, py: Python<'_>, space: Space, f: impl FnOnce(&mut Pose)) -> PyResult<()> {
        self.with(py, |c, id| {
            let mut x = match space {
                Space::World => c.world(id)?,
                Space::Parent => c.rel(id)?,
            };
            f(&mut x);
            match space {
                Space::World => Ok(c.set_world(id, x)?),
                Space::Parent => Ok(c.set_rel(id, x)?),
            }
        })
    }

    fn other(&self, py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<FrameId> {
        let cfg = self.config.bind(py);
        let c = crate::errors::read(cfg, "the Config of this Frame")?;
        frame_id(&c.inner, obj)
    }

    fn handle(&self, py: Python<'_>, id: FrameId) -> PyResult<Py<PyFrame>> {
        PyConfig::frame_obj(self.config.bind(py), id)
    }
}

#[pymethods]
impl PyFrame {
    /// The frame's name.
    #[getter]
    fn get_name(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |c, id| Ok(c.frame(id)?.name.clone()))
    }

    #[setter]
    fn set_name(&self, py: Python<'_>, name: String) -> PyResult<()> {
        self.with(py, |c, id| Ok(c.set_frame_name(id, &name)?))
    }

    /// The frame's index in its configuration.
    #[getter]
    fn ID(&self, py: Python<'_>) -> PyResult<usize> {
        self.with(py, |_, id| Ok(id.0))
    }

    // No __repr__: robotic's is Python's default (`<robotic._robotic.Frame object at
    // 0x…>`, which IPython shows as `<robotic._robotic.Frame at 0x…>`), and so is ours.

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyFrame>().is_ok_and(|o| {
            let o = o.get();
            o.uid == self.uid && o.config.is(&self.config)
        })
    }

    fn __hash__(&self) -> u64 {
        self.uid
    }

    // ------------------------------------------------------------- pose setters

    /// Sets the world position.
    fn setPosition<'py>(slf: Slf<'py>, position: &Bound<'_, PyAny>) -> PyResult<Slf<'py>> {
        let p = vec_n(position, "setPosition", 3)?;
        slf.edit_pose(slf.py(), Space::World, |x| {
            x.translation = Translation3::new(p[0], p[1], p[2])
        })?;
        Ok(slf)
    }

    /// Sets the world orientation (w, x, y, z; normalized).
    fn setQuaternion<'py>(slf: Slf<'py>, quaternion: &Bound<'_, PyAny>) -> PyResult<Slf<'py>> {
        let q = quat4(quaternion, "setQuaternion")?;
        slf.edit_pose(slf.py(), Space::World, |x| x.rotation = q)?;
        Ok(slf)
    }

    /// Sets the world pose [x y z qw qx qy qz].
    fn setPose<'py>(slf: Slf<'py>, pose: &Bound<'_, PyAny>) -> PyResult<Slf<'py>> {
        let p = pose7(pose, "setPose")?;
        slf.edit_pose(slf.py(), Space::World, |x| *x = p)?;
        Ok(slf)
    }

    /// Sets the world rotation from a 3 × 3 matrix.
    fn setRotationMatrix<'py>(slf: Slf<'py>, R: &Bound<'_, PyAny>) -> PyResult<Slf<'py>> {
        let q = rot3(R, "setRotationMatrix")?;
        slf.edit_pose(slf.py(), Space::World, |x| x.rotation = q)?;
        Ok(slf)
    }

    /// Sets the world pose from a transformation string (`"t(0 0 1) d(90 0 0 1)"`).
    fn setPoseByText<'py>(slf: Slf<'py>, text: &str) -> PyResult<Slf<'py>> {
        let p = guard(|| Ok(parse_transform(text)?))?;
        slf.edit_pose(slf.py(), Space::World, |x| *x = p)?;
        Ok(slf)
    }

    /// Sets the position relative to the parent.
    fn setRelativePosition<'py>(slf: Slf<'py>, position: &Bound<'_, PyAny>) -> PyResult<Slf<'py>> {
        let p = vec_n(position, "setRelativePosition", 3)?;
        slf.edit_pose(slf.py(), Space::Parent, |x| {
            x.translation = Translation3::new(p[0], p[1], p[2])
        })?;
        Ok(slf)
    }

    /// Sets the orientation relative to the parent (normalized).
    fn setRelativeQuaternion<'py>(slf: Slf<'py>, quaternion: &Bound<'_, PyAny>) -> PyResult<Slf<'py>> {
        let r = quat4(quaternion, "setRelativeQuaternion")?;
        slf.edit_pose(slf.py(), Space::Parent, |x| x.rotation = r)?;
        Ok(slf)
    }

    /// Sets the pose relative to the parent [x y z qw qx qy qz].
    fn setRelativePose<'py>(slf: Slf<'py>, pose: &Bound<'_, PyAny>) -> PyResult<Slf<'py>> {
        let p = pose7(pose, "setRelativePose")?;
        slf.edit_pose(slf.py(), Space::Parent, |x| *x = p)?;
        Ok(slf)
    }

    /// Sets the relative rotation from a 3 × 3 matrix.
    fn setRelativeRotationMatrix<'py>(slf: Slf<'py>, R: &Bound<'_, PyAny>) -> PyResult<Slf<'py>> {
        let r = rot3(R, "setRelativeRotationMatrix")?;
        slf.edit_pose(slf.py(), Space::Parent, |x| x.rotation = r)?;
        Ok(slf)
    }

    /// Sets the relative pose from a transformation string.
    fn setRelativePoseByText<'py>(slf: Slf<'py>, text: &str) -> PyResult<Slf<'py>> {
        let p = guard(|| Ok(parse_transform(text)?))?;
        slf.edit_pose(slf.py(), Space::Parent, |x| *x = p)?;
        Ok(slf)
    }

    // ------------------------------------------------------------- pose getters

    /// World position (or relative to another frame).
    #[pyo3(signature = (relativeTo = None))]
    fn getPosition<'py>(
        &self,
        py: Python<'py>,
        relativeTo: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let p = self.pose_in(py, relativeTo)?.translation.vector;
        Ok(arr1(py, p.as_slice()))
    }

    /// World orientation (w, x, y, z; sign as composed).
    #[pyo3(signature = (relativeTo = None))]
    fn getQuaternion<'py>(
        &self,
        py: Python<'py>,
        relativeTo: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.pose_in(py, relativeTo)?.rotation;
        Ok(arr1(py, &quat_to_4(&q)))
    }

    /// World pose [x y z qw qx qy qz].
    #[pyo3(signature = (relativeTo = None))]
    fn getPose<'py>(
        &self,
        py: Python<'py>,
        relativeTo: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let p = self.pose_in(py, relativeTo)?;
        Ok(arr1(py, &pose_to_7(&p)))
    }

    /// World rotation matrix (columns are the frame's axes).
    fn getRotationMatrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.with(py, |c, id| Ok(c.world(id)?.rotation))?;
        arr2(py, 3, 3, &rot_rows(&q))
    }

    /// World 4 × 4 homogeneous transform.
    #[pyo3(signature = (relativeTo = None))]
    fn getTransform<'py>(
        &self,
        py: Python<'py>,
        relativeTo: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let p = self.pose_in(py, relativeTo)?;
        arr2(py, 4, 4, &transform_rows(&p))
    }

    /// Position relative to the parent.
    fn getRelativePosition<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.with(py, |c, id| Ok(c.rel(id)?))?;
        Ok(arr1(py, q.translation.vector.as_slice()))
    }

    /// Orientation relative to the parent.
    fn getRelativeQuaternion<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.with(py, |c, id| Ok(c.rel(id)?))?;
        Ok(arr1(py, &quat_to_4(&q.rotation)))
    }

    /// Pose relative to the parent.
    fn getRelativePose<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.with(py, |c, id| Ok(c.rel(id)?))?;
        Ok(arr1(py, &pose_to_7(&q)))
    }

    /// Relative 4 × 4 transform.
    fn getRelativeTransform<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.with(py, |c, id| Ok(c.rel(id)?))?;
        arr2(py, 4, 4, &transform_rows(&q))
    }

    /// Relative rotation matrix.
    fn getRelativeRotationMatrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.with(py, |c, id| Ok(c.rel(id)?))?;
        arr2(py, 3, 3, &rot_rows(&q.rotation))
    }

    /// A point in frame coordinates to world coordinates.
    fn trans_rel2world<'py>(
        &self,
        py: Python<'py>,
        point: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let p = vec_n(point, "trans_rel2world", 3)?;
        let w = self.with(py, |c, id| {
            Ok(c.world(id)? * nalgebra::Point3::new(p[0], p[1], p[2]))
        })?;
        Ok(arr1(py, w.coords.as_slice()))
    }

    /// Position Jacobian (3 × n) of the frame origin or of a world point fixed to it.
    #[pyo3(signature = (world_pos = None))]
    fn get_Jacobian_pos<'py>(
        &self,
        py: Python<'py>,
        world_pos: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let point = world_pos
            .map(|w| vec_f64(w, "world_pos"))
            .transpose()?
            .filter(|v| !v.is_empty());
        if let Some(p) = &point {
            ry_kin::check_vector("world_pos", p, 3).map_err(|e| PyErr::from(CoreError::from(e)))?;
        }
        let j = self.with(py, |c, id| {
            let p = match &point {
                Some(p) => Vector3::new(p[0], p[1], p[2]),
                None => c.world(id)?.translation.vector,
            };
            Ok(c.jacobian_pos(id, &p))
        })?;
        let data: Vec<f64> = (0..3)
            .flat_map(|r| (0..j.ncols()).map(move |k| (r, k)))
            .map(|(r, k)| j[(r, k)])
            .collect();
        arr2(py, 3, j.ncols(), &data)
    }

    /// Angular Jacobian (3 × n).
    fn get_Jacobian_angular<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let j = self.with(py, |c, id| Ok(c.jacobian_ang(id)))?;
        let data: Vec<f64> = (0..3)
            .flat_map(|r| (0..j.ncols()).map(move |k| (r, k)))
            .map(|(r, k)| j[(r, k)])
            .collect();
        arr2(py, 3, j.ncols(), &data)
    }

    // ------------------------------------------------------------- shape

    /// Attaches a shape of this type and size.
    #[pyo3(signature = (r#type, size))]
    fn setShape<'py>(slf: Slf<'py>, r#type: i32, size: &Bound<'_, PyAny>) -> PyResult<Slf<'py>> {
        let size = vec_finite(size, "setShape: size")?;
        let kind = ShapeKind::try_from(r#type)
            .map_err(|v| PyValueError::new_err(format!("setShape: unknown shape type {v}")))?;
        slf.with(slf.py(), |c, id| Ok(c.set_shape(id, kind, size)?))?;
        Ok(slf)
    }

    /// The shape type (`ST.none` without a shape).
    fn getShapeType<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = self.with(py, |c, id| {
            Ok(c.frame(id)?.shape.as_ref().map_or(-1, |s| s.kind.value()))
        })?;
        python_types::enum_member(py, "ST", v.into())
    }

    /// The shape's size.
    fn getSize<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let s = self.with(py, |c, id| {
            Ok(c.frame(id)?
                .shape
                .as_ref()
                .map(|s| s.size.clone())
                .unwrap_or_default())
        })?;
        Ok(arr1(py, &s))
    }

    /// Sets the color: 1 to 4 values in [0, 1].
    fn setColor<'py>(slf: Slf<'py>, color: &Bound<'_, PyAny>) -> PyResult<Slf<'py>> {
        let col = vec_f64(color, "setColor")?;
        slf.with(slf.py(), |c, id| Ok(c.set_color(id, col)?))?;
        Ok(slf)
    }

    /// The color as given (empty without one).
    fn getColor<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let s = self.with(py, |c, id| {
            Ok(c.frame(id)?
                .shape
                .as_ref()
                .and_then(|s| s.color.clone())
                .unwrap_or_default())
        })?;
        Ok(arr1(py, &s))
    }

    /// Sets the collision flag (0 off, > 0 on, −k: not with the k nearest ancestor links).
    fn setContact<'py>(slf: Slf<'py>, cont: i32) -> PyResult<Slf<'py>> {
        slf.with(slf.py(), |c, id| Ok(c.set_contact(id, cont)?))?;
        Ok(slf)
    }

    /// The collision flag.
    fn getContact(&self, py: Python<'_>) -> PyResult<i32> {
        self.with(py, |c, id| {
            Ok(c.frame(id)?.shape.as_ref().map_or(0, |s| s.contact))
        })
    }

    /// Sets the mass (and optionally the 3 × 3 inertia matrix).
    #[pyo3(signature = (mass, inertiaMatrix = None))]
    fn setMass<'py>(
        slf: Slf<'py>,
        mass: f64,
        inertiaMatrix: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Slf<'py>> {
        let tensor = inertiaMatrix
            .map(|m| vec_f64(m, "setMass: inertiaMatrix"))
            .transpose()?
            .filter(|v| !v.is_empty())
            .map(|t| match t[..] {
                [a, b, c, d, e, f, g, h, i] => Ok([[a, b, c], [d, e, f], [g, h, i]]),
                _ => Err(PyValueError::new_err(format!(
                    "setMass: inertiaMatrix must be 3 × 3 = 9 values, given {}",
                    t.len()
                ))),
            })
            .transpose()?;
        let from_shape = tensor.is_none() && slf.with(slf.py(), |c, id| Ok(c.frame(id)?.shape.is_some()))?;
        slf.with(slf.py(), |c, id| Ok(c.set_mass(id, mass, tensor)?))?;
        if from_shape {
            // robotic's default inertia queries these parameters (params_print lists them).
            slf.py()
                .import("robotic_rs._params")?
                .call_method0("inertia_defaults")?;
        }
        Ok(slf)
    }

    /// The mass (0 without inertia).
    fn getMass(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |c, id| {
            Ok(c.frame(id)?.inertia.as_ref().map_or(0.0, |m| m.mass))
        })
    }

    /// (mass, com, 3 × 3 inertia tensor).
    fn getInertia<'py>(&self, py: Python<'py>) -> PyResult<(f64, Vec1<'py>, Vec2<'py>)> {
        let m = self.with(py, |c, id| Ok(c.frame(id)?.inertia.clone()))?;
        let m = m.unwrap_or(ry_kin::Inertia {
            mass: 0.0,
            com: [0.0; 3],
            tensor: [[0.0; 3]; 3],
        });
        let t: Vec<f64> = m.tensor.iter().flatten().copied().collect();
        Ok((m.mass, arr1(py, &m.com), arr2(py, 3, 3, &t)?))
    }

    /// Mesh vertices (V × 3) of a mesh-backed shape.
    fn getMeshPoints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let flat = self.with(py, |c, id| Ok(c.mesh_vertex_rows(id)?))?;
        arr2(py, flat.len() / 3, 3, &flat)
    }

    /// robotic's Frame members robotic_rs does not implement: calling one raises
    /// `NotImplementedError` naming it (crate::not_implemented).
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        crate::not_implemented::missing_attr(py, "Frame", name)
    }

    /// Mesh triangles (T × 3 vertex indices); for a `lines` shape its segments (S × 2).
    fn getMeshTriangles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<u32>>> {
        let (cols, flat) = self.with(py, |c, id| Ok(c.mesh_index_rows(id)?))?;
        let rows = flat.len() / cols;
        numpy::PyArray1::from_vec(py, flat).reshape([rows, cols])
    }

    /// Sets a mesh shape from vertices (V × 3) and triangles (T × 3), with colors (bytes:
    /// one color, or one RGB per vertex).
    #[pyo3(signature = (vertices, triangles = None, colors = None, cvxParts = None))]
    fn setMesh<'py>(
        slf: Slf<'py>,
        vertices: &Bound<'_, PyAny>,
        triangles: Option<&Bound<'_, PyAny>>,
        colors: Option<&Bound<'_, PyAny>>,
        cvxParts: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Slf<'py>> {
        let _ = cvxParts;
        let mesh = conv::mesh_arrays(vertices, triangles, "setMesh")?;
        let colors = conv::color_bytes(colors, "setMesh: colors")?;
        slf.with(slf.py(), |c, id| {
            c.set_mesh(id, mesh)?;
            Ok(c.set_mesh_colors(id, &colors)?)
        })?;
        Ok(slf)
    }

    /// Sets a point-cloud shape.
    #[pyo3(signature = (points, colors = None, normals = None))]
    fn setPointCloud<'py>(
        slf: Slf<'py>,
        py: Python<'py>,
        points: &Bound<'_, PyAny>,
        colors: Option<&Bound<'_, PyAny>>,
        normals: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Slf<'py>> {
        let _ = (normals, py);
        let slf = PyFrame::setMesh(slf, points, None, colors, None)?;
        Ok(slf)
    }

    /// Loads a mesh file as the shape.
    #[pyo3(signature = (filename, scale = 1.0))]
    fn setMeshFile<'py>(slf: Slf<'py>, filename: std::path::PathBuf, scale: f64) -> PyResult<Slf<'py>> {
        slf.with(slf.py(), |c, id| Ok(c.set_mesh_file(id, &filename, scale)?))?;
        Ok(slf)
    }

    /// Sets line segments (vertex pairs; with `singleConnectedLine` a polyline).
    #[pyo3(signature = (verts, colors = None, singleConnectedLine = false))]
    fn setLines<'py>(
        slf: Slf<'py>,
        verts: &Bound<'_, PyAny>,
        colors: Option<&Bound<'_, PyAny>>,
        singleConnectedLine: bool,
    ) -> PyResult<Slf<'py>> {
        let v = vec_f64(verts, "setLines: verts")?;
        let col = conv::color_bytes(colors, "setLines: colors")?;
        slf.with(slf.py(), |c, id| {
            Ok(c.set_lines(id, &v, &col, singleConnectedLine)?)
        })?;
        Ok(slf)
    }

    /// Sets the convex hull of the points as the shape (an ssCvx when `radius` > 0).
    #[pyo3(signature = (points, colors = None, radius = 0.0))]
    fn setConvexMesh<'py>(
        slf: Slf<'py>,
        points: &Bound<'_, PyAny>,
        colors: Option<&Bound<'_, PyAny>>,
        radius: f64,
    ) -> PyResult<Slf<'py>> {
        let p = vec_f64(points, "setConvexMesh: points")?;
        let col = conv::color_bytes(colors, "setConvexMesh: colors")?;
        slf.with(slf.py(), |c, id| Ok(c.set_convex_mesh(id, &p, &col, radius)?))?;
        Ok(slf)
    }

    /// Sets a 3-D grid of values as a density shape (`tensor`) over the box `size`.
    fn setTensorShape<'py>(
        slf: Slf<'py>,
        data: &Bound<'_, PyAny>,
        size: &Bound<'_, PyAny>,
    ) -> PyResult<Slf<'py>> {
        let (dims, values) = conv::grid3(data, "setTensorShape: data")?;
        let size = vec_f64(size, "setTensorShape: size")?;
        slf.with(slf.py(), |c, id| Ok(c.set_tensor_shape(id, dims, values, &size)?))?;
        Ok(slf)
    }

    /// Sets the zero level set of a 3-D grid over the box `size` as a mesh, after `blur`
    /// box smoothings (and a resampling to spacing `resample` when > 0).
    #[pyo3(signature = (data, size, blur, resample = -1.0), text_signature = "(self, data, size, blur, resample=-1.0)")]
    fn setImplicitSurface<'py>(
        slf: Slf<'py>,
        data: &Bound<'_, PyAny>,
        size: &Bound<'_, PyAny>,
        blur: usize,
        resample: f64,
    ) -> PyResult<Slf<'py>> {
        let (dims, values) = conv::grid3(data, "setImplicitSurface: data")?;
        let size = vec_f64(size, "setImplicitSurface: size")?;
        slf.with(slf.py(), |c, id| {
            Ok(c.set_implicit_surface(id, dims, values, &size, blur, resample)?)
        })?;
        Ok(slf)
    }

    /// The mesh colors as bytes: one RGB per vertex (V × 3), else the shape's color.
    fn getMeshColors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (rows, bytes) = self.with(py, |c, id| Ok(c.mesh_color_bytes(id)?))?;
        conv::u8_array(py, rows, bytes)
    }

    /// `(vertices V × 3, triangles T × 3, colors as getMeshColors)`: the shape's mesh
    /// (empty for primitives, whose surfaces robotic_rs computes without a mesh).
    fn getMesh<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Vec2<'py>, Bound<'py, numpy::PyArray2<u32>>, Bound<'py, PyAny>)> {
        Ok((
            self.getMeshPoints(py)?,
            self.getMeshTriangles(py)?,
            self.getMeshColors(py)?,
        ))
    }

    /// Replaces a mesh shape by line segments through the flat vertex list (pairs).
    fn setMeshAsLines(&self, py: Python<'_>, arg0: Vec<f64>) -> PyResult<()> {
        self.with(py, |c, id| {
            c.require_mesh(id, "setMeshAsLines")?;
            Ok(c.set_lines(id, &arg0, &[], false)?)
        })
    }

    // ------------------------------------------------------------- mass

    /// Collects the mass of the rigidly attached sub-frames into this frame.
    fn computeCompoundInertia<'py>(slf: Slf<'py>) -> PyResult<Slf<'py>> {
        slf.with(slf.py(), |c, id| Ok(c.compute_compound_inertia(id)?))?;
        Ok(slf)
    }

    /// Moves the frame onto its centre of mass and principal axes; returns the applied
    /// transform as a 7-vector (robotic cannot return it).
    fn transformToDiagInertia<'py>(&self, py: Python<'py>, arg0: bool) -> PyResult<Vec1<'py>> {
        let t = self.with(py, |c, id| Ok(c.transform_to_diag_inertia(id, arg0)?))?;
        Ok(arr1(py, &pose_to_7(&t)))
    }

    // ------------------------------------------------------------- joint

    /// Makes this a joint frame.
    #[pyo3(signature = (jointType, limits = None, axis = None, scale = 1.0, mimic = None))]
    fn setJoint<'py>(
        slf: Slf<'py>,
        jointType: i32,
        limits: Option<&Bound<'_, PyAny>>,
        axis: Option<&Bound<'_, PyAny>>,
        scale: f64,
        mimic: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Slf<'py>> {
        let limits = limits
            .map(|l| vec_finite(l, "setJoint: limits"))
            .transpose()?
            .unwrap_or_default();
        let axis = axis
            .map(|a| vec_finite(a, "setJoint: axis"))
            .transpose()?
            .filter(|a| !a.is_empty());
        let mimic = mimic
            .filter(|m| !m.is_none())
            .map(|m| slf.other(slf.py(), m))
            .transpose()?;
        let kind = JointType::try_from(jointType)
            .map_err(|v| PyValueError::new_err(format!("setJoint: unknown joint type {v}")))?;
        let axis = match axis.as_deref() {
            None => None,
            Some(&[x, y, z]) => Some(Vector3::new(x, y, z)),
            Some(a) => {
                return Err(PyValueError::new_err(format!(
                    "setJoint: axis must be a non-zero 3-vector, given {} values",
                    a.len()
                )))
            }
        };
        slf.with(slf.py(), |c, id| {
            if kind == JointType::None {
                return Ok(c.set_joint(id, None, false)?);
            }
            let mut j = Joint::new(kind);
            j.scale = scale;
            j.limits = limits;
            if let Some(a) = axis {
                j.set_axis(a);
            }
            j.mimic = mimic;
            Ok(c.set_joint(id, Some(j), true)?)
        })?;
        Ok(slf)
    }

    /// The joint type (`JT.none` without a joint).
    fn getJointType<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = self.with(py, |c, id| {
            Ok(c.frame(id)?.joint.as_ref().map_or(0, |j| j.kind.value()))
        })?;
        python_types::enum_member(py, "JT", v.into())
    }

    /// This joint's coordinates.
    fn getJointState<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.with(py, |c, id| Ok(c.frame_joint_state(id)))?;
        Ok(arr1(py, &q))
    }

    /// Sets this joint's coordinates.
    fn setJointState<'py>(slf: Slf<'py>, q: &Bound<'_, PyAny>) -> PyResult<Slf<'py>> {
        let q = vec_finite(q, "Frame.setJointState")?;
        slf.with(slf.py(), |c, id| Ok(c.set_joint_state_of(&q, &[id])?))?;
        Ok(slf)
    }

    /// Index of this joint's first coordinate in q (or in the inactive vector).
    fn getJointQIndex(&self, py: Python<'_>) -> PyResult<Option<usize>> {
        self.with(py, |c, id| {
            Ok(c.layout()
                .q_index
                .get(id.0)
                .copied()
                .flatten()
                .or_else(|| c.layout().inactive_index.get(id.0).copied().flatten()))
        })
    }

    /// Sets the standard deviation of `Config.setRandom`'s noise on this joint.
    fn setJointSampleStdDev<'py>(slf: Slf<'py>, arg0: f64) -> PyResult<Slf<'py>> {
        slf.with(slf.py(), |c, id| Ok(c.set_joint_sample_sdv(id, arg0)?))?;
        Ok(slf)
    }

    // ------------------------------------------------------------- tree

    /// Re-parents the frame (keeping its relative pose, or its world pose with the flag).
    #[pyo3(signature = (parent, keepAbsolutePose_and_adaptRelativePose = false, checkForLoop = false))]
    fn setParent<'py>(
        slf: Slf<'py>,
        parent: &Bound<'_, PyAny>,
        keepAbsolutePose_and_adaptRelativePose: bool,
        checkForLoop: bool,
    ) -> PyResult<Slf<'py>> {
        let _ = checkForLoop;
        let p = slf.other(slf.py(), parent)?;
        slf.with(slf.py(), |c, id| {
            Ok(c.set_parent(id, Some(p), keepAbsolutePose_and_adaptRelativePose)?)
        })?;
        Ok(slf)
    }

    /// Makes the frame a root, keeping its world pose.
    fn unLink<'py>(slf: Slf<'py>) -> PyResult<Slf<'py>> {
        slf.with(slf.py(), |c, id| Ok(c.set_parent(id, None, true)?))?;
        Ok(slf)
    }

    /// Makes this frame the root of its tree (up to the next part break with
    /// `untilPartBreak`), keeping every world pose.
    fn makeRoot(&self, py: Python<'_>, untilPartBreak: bool) -> PyResult<()> {
        self.with(py, |c, id| Ok(c.make_root(id, untilPartBreak)?))
    }

    /// The parent frame (None for a root).
    fn getParent(&self, py: Python<'_>) -> PyResult<Option<Py<PyFrame>>> {
        let p = self.with(py, |c, id| Ok(c.frame(id)?.parent))?;
        p.map(|p| self.handle(py, p)).transpose()
    }

    /// The children, in ID order.
    fn getChildren(&self, py: Python<'_>) -> PyResult<Vec<Py<PyFrame>>> {
        let ch = self.with(py, |c, id| {
            Ok(c.layout().children.get(id.0).cloned().unwrap_or_default())
        })?;
        ch.into_iter().map(|i| self.handle(py, FrameId(i))).collect()
    }

    /// This frame and all frames below it.
    fn getSubtree(&self, py: Python<'_>) -> PyResult<Vec<Py<PyFrame>>> {
        // Depth first, children in ID order (the reference's order).
        let ids = self.with(py, |c, id| {
            let mut out = Vec::new();
            let mut stack = vec![id.0];
            while let Some(i) = stack.pop() {
                out.push(i);
                if let Some(ch) = c.layout().children.get(i) {
                    stack.extend(ch.iter().rev());
                }
            }
            Ok(out)
        })?;
        ids.into_iter().map(|i| self.handle(py, FrameId(i))).collect()
    }

    // ------------------------------------------------------------- attributes

    /// Adds or overwrites attributes (interpreted ones such as `shape`, `Q` take effect).
    fn setAttributes<'py>(slf: Slf<'py>, dict: &Bound<'_, PyDict>) -> PyResult<Slf<'py>> {
        let g = dict_to_graph(dict)?;
        slf.with(slf.py(), |c, id| Ok(c.set_frame_attributes(id, &g)?))?;
        Ok(slf)
    }

    /// Adds one attribute.
    fn addAttributes<'py>(slf: Slf<'py>, dict: &Bound<'_, PyDict>) -> PyResult<Slf<'py>> {
        PyFrame::setAttributes(slf, dict)
    }

    /// The attributes as read or set.
    fn getAttributes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let g = self.with(py, |c, id| Ok(c.frame(id)?.attributes.clone()))?;
        graph_to_dict(py, &g)
    }

    /// All attributes including derived ones (pose, joint, q, shape), as `write()` emits.
    fn asDict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let g = self.with(py, |c, id| Ok(c.frame_graph(id.0)))?;
        crate::conv::frame_dict(py, &g)
    }

    /// The frame's `.g` line.
    fn write(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |c, id| {
            let g = c.to_graph();
            let node = g
                .nodes
                .into_iter()
                .nth(id.0)
                .ok_or_else(|| CoreError::Runtime("frame vanished".into()))?;
            Ok(ry_graph::write_graph(&ry_graph::Graph {
                nodes: vec![node],
                warnings: Vec::new(),
            }))
        })
    }
}

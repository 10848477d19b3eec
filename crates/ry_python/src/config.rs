//! `Config`: the Python face of `ry_kin::Config`. No algorithms here; each method checks
//! its arguments, calls the core and converts the result.

use crate::conv::{arr1, arr2, arr2_with, scale_arg, target_arg, vec_f64, vec_n};
use crate::errors::{guard, read, write, CoreError};
use crate::frame::PyFrame;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use ry_kin::features;
use ry_kin::transform::pose_from_7;
use ry_kin::FrameId;
use std::path::PathBuf;

/// A configuration: a tree of frames with joints and shapes (RAI's `Config`).
#[pyclass(module = "robotic_rs._native", name = "Config", subclass)]
#[derive(Debug, Default)]
pub struct PyConfig {
    pub(crate) inner: ry_kin::Config,
}

/// A frame given by name or as a `Frame` object.
pub(crate) fn frame_id(c: &ry_kin::Config, obj: &Bound<'_, PyAny>) -> PyResult<FrameId> {
    if let Ok(f) = obj.cast::<PyFrame>() {
        let uid = f.get().uid;
        return c.by_uid(uid).map_err(|_| {
            crate::errors::RyError::new_err(format!(
                "the Frame (uid {uid}) is not in this configuration: it was deleted or belongs to another Config"
            ))
        });
    }
    let Ok(name) = obj.cast::<pyo3::types::PyString>() else {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "expected a frame name or Frame, given {}",
            crate::conv::type_name(obj)
        )));
    };
    let name = name.to_str()?;
    guard(|| Ok(c.get(name)?))
}

pub(crate) fn frame_ids(c: &ry_kin::Config, obj: &Bound<'_, PyAny>) -> PyResult<Vec<FrameId>> {
    if obj.is_none() {
        return Ok(Vec::new());
    }
    if obj.is_instance_of::<pyo3::types::PyString>() || obj.is_instance_of::<PyFrame>() {
        return Ok(vec![frame_id(c, obj)?]);
    }
    // Lists (the common case) without the generic iterator protocol.
    if let Ok(list) = obj.cast::<PyList>() {
        return list.iter().map(|o| frame_id(c, &o)).collect();
    }
    obj.try_iter()?.map(|o| frame_id(c, &o?)).collect()
}

impl PyConfig {
    pub(crate) fn frame_obj(slf: &Bound<'_, PyConfig>, id: FrameId) -> PyResult<Py<PyFrame>> {
        let uid = {
            let c = read(slf, "the Config")?;
            guard(|| Ok(c.inner.frame(id)?.uid))?
        };
        Py::new(
            slf.py(),
            PyFrame {
                config: slf.clone().unbind(),
                uid,
            },
        )
    }

    fn print_warnings(&mut self, py: Python<'_>) {
        for w in self.inner.warnings.drain(..) {
            crate::errors::warn(py, &w);
        }
    }
}

#[pymethods]
impl PyConfig {
    /// An empty configuration.
    #[new]
    fn new() -> PyConfig {
        PyConfig::default()
    }

    /// Adds a frame (child of `parent` with identity relative pose; `args` is `.g`
    /// attribute text). An existing name returns the existing frame.
    #[pyo3(signature = (name, parent = "", args = ""))]
    fn addFrame(slf: &Bound<'_, PyConfig>, name: &str, parent: &str, args: &str) -> PyResult<Py<PyFrame>> {
        let id = {
            let mut c = write(slf, "the Config")?;
            if let Some(id) = c.inner.find(name) {
                crate::errors::warn(slf.py(), &format!("frame '{name}' already exists; returning it"));
                id
            } else {
                let parent_id = if parent.is_empty() {
                    None
                } else {
                    match c.inner.find(parent) {
                        Some(p) => Some(p),
                        None => {
                            return Err(crate::errors::FrameNotFoundError::new_err(format!(
                                "addFrame('{name}'): parent frame '{parent}' doesn't exist"
                            )))
                        }
                    }
                };
                let id = guard(|| Ok(c.inner.add_frame(name, parent_id)?))?;
                if !args.is_empty() {
                    let r = guard(|| Ok(c.inner.set_frame_attributes_text(id, args)?));
                    if let Err(e) = r {
                        let _ = c.inner.delete_frame(id);
                        return Err(e);
                    }
                }
                id
            }
        };
        PyConfig::frame_obj(slf, id)
    }

    /// Loads a `.g` file (a leading `$RAI_PATH` names the model directory); `namePrefix`
    /// is prepended to every frame name. Returns the first added frame (None if the file
    /// has none).
    #[pyo3(signature = (filename, namePrefix = None))]
    fn addFile(
        slf: &Bound<'_, PyConfig>,
        filename: PathBuf,
        namePrefix: Option<&str>,
    ) -> PyResult<Option<Py<PyFrame>>> {
        let filename = ry_graph::expand_rai_path(&filename.to_string_lossy());
        let first = {
            let mut c = write(slf, "the Config")?;
            let r = guard(|| Ok(c.inner.add_file(&filename, namePrefix.unwrap_or(""))?));
            c.print_warnings(slf.py());
            r?
        };
        first.map(|id| PyConfig::frame_obj(slf, id)).transpose()
    }

    /// Appends a copy of another configuration, every name prefixed. Returns its first frame.
    #[pyo3(signature = (config, prefix = "", tau = 1.0))]
    fn addConfigurationCopy(
        slf: &Bound<'_, PyConfig>,
        config: &Bound<'_, PyConfig>,
        prefix: &str,
        tau: f64,
    ) -> PyResult<Option<Py<PyFrame>>> {
        let _ = tau;
        let (graph, q_other) = {
            let other = read(config, "the Config to copy")?;
            (other.inner.to_graph(), other.inner.clone())
        };
        let first = {
            let mut c = write(slf, "the Config")?;
            let before = c.inner.frame_count();
            let r = guard(|| Ok(ry_kin::add_graph(&mut c.inner, &graph, prefix)?));
            c.print_warnings(slf.py());
            let first = r?;
            // Copy the exact relative poses (the written text is exact, this also keeps
            // poses set directly on joint frames).
            for i in 0..q_other.frame_count() {
                if let Ok(p) = q_other.rel(FrameId(i)) {
                    if q_other.frames()[i].parent.is_some() {
                        let _ = c.inner.set_rel(FrameId(before + i), p);
                    }
                }
            }
            first
        };
        first.map(|id| PyConfig::frame_obj(slf, id)).transpose()
    }

    /// Evaluates a feature: `(y, J)` with J = ∂y/∂q (d × n), after `target` and `scale`.
    #[pyo3(signature = (featureSymbol, frames = None, scale = None, target = None, order = -1))]
    fn eval<'py>(
        &mut self,
        py: Python<'py>,
        featureSymbol: i32,
        frames: Option<&Bound<'_, PyAny>>,
        scale: Option<&Bound<'_, PyAny>>,
        target: Option<&Bound<'_, PyAny>>,
        order: i32,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let ids = match frames {
            Some(f) => frame_ids(&self.inner, f)?,
            None => Vec::new(),
        };
        let scale = scale_arg(py, scale)?;
        let target = target_arg(py, target)?;
        let ev = guard(|| {
            let symbol = features::FeatureSymbol::try_from(featureSymbol)
                .map_err(|v| CoreError::Runtime(format!("unknown feature symbol {v}")))?;
            let f = features::make_feature(symbol, ids)?;
            if order > 0 || f.min_order() > 0 {
                return Err(CoreError::Runtime(format!(
                "{}: order {} needs several configurations (use it in KOMO); Config.eval evaluates order 0 only",
                f.name(&self.inner),
                order.max(i32::try_from(f.min_order()).unwrap_or(1))
            )));
            }
            Ok(features::eval(&mut self.inner, f.as_ref(), &target, &scale)?)
        })?;
        // J is d × n also when d or n is 0 (robotic returns shape (0,) then, which breaks
        // code that stacks Jacobians).
        let (d, n) = (ev.y.len(), ev.j.ncols());
        // nalgebra is column-major; numpy wants rows.
        let j = arr2_with(py, d, n, |out| {
            for (k, col) in ev.j.column_iter().enumerate() {
                for (r, v) in col.iter().enumerate() {
                    out[r * n + k] = *v;
                }
            }
        })?;
        Ok((arr1(py, &ev.y).into_any(), j.into_any()))
    }

    /// Runs the collision check on the current state (fills the proxies).
    fn computeCollisions(&mut self) -> PyResult<()> {
        guard(|| Ok(self.inner.compute_proxies(0.0)?))
    }

    /// Pairs closer than `belowMargin`: list of (name1, name2, signed distance).
    #[pyo3(signature = (belowMargin = 0.0))]
    fn getCollisions(&mut self, belowMargin: f64) -> PyResult<Vec<(String, String, f64)>> {
        guard(|| {
            self.inner.compute_proxies(belowMargin.max(0.0))?;
            let names = self.inner.frames();
            Ok(self
                .inner
                .proxies()
                .iter()
                .filter(|p| p.distance <= belowMargin)
                .map(|p| (names[p.a.0].name.clone(), names[p.b.0].name.clone(), p.distance))
                .collect())
        })
    }

    /// Sum (or maximum) of penetration depths over all collidable pairs.
    #[pyo3(signature = (return_maximal = false))]
    fn coll_totalViolation(&mut self, return_maximal: bool) -> PyResult<f64> {
        guard(|| Ok(self.inner.total_violation(return_maximal)?))
    }

    /// Flat list [A1, B1, A2, B2, ...] of the pairs the contact flags allow.
    fn getCollidablePairs(&mut self) -> PyResult<Vec<String>> {
        guard(|| {
            let pairs = self.inner.collidable_pairs();
            let f = self.inner.frames();
            Ok(pairs
                .into_iter()
                .flat_map(|(a, b)| [f[a.0].name.clone(), f[b.0].name.clone()])
                .collect())
        })
    }

    /// Removes all frames.
    fn clear(&mut self) {
        self.inner.clear();
    }

    /// Deletes a frame (by name or Frame).
    fn delFrame(&mut self, frame: &Bound<'_, PyAny>) -> PyResult<()> {
        let id = frame_id(&self.inner, frame)?;
        guard(|| Ok(self.inner.delete_frame(id)?))
    }

    /// Makes `frame2` a rigid child of `frame1`, keeping its world pose.
    fn attach(&mut self, frame1: &Bound<'_, PyAny>, frame2: &Bound<'_, PyAny>) -> PyResult<()> {
        let a = frame_id(&self.inner, frame1)?;
        let b = frame_id(&self.inner, frame2)?;
        guard(|| Ok(self.inner.attach(a, b)?))
    }

    /// The frame of this name (None with a warning if it does not exist).
    #[pyo3(signature = (frameName, warnIfNotExist = true))]
    fn getFrame(
        slf: &Bound<'_, PyConfig>,
        frameName: &str,
        warnIfNotExist: bool,
    ) -> PyResult<Option<Py<PyFrame>>> {
        let id = read(slf, "the Config")?.inner.find(frameName);
        match id {
            Some(id) => Ok(Some(PyConfig::frame_obj(slf, id)?)),
            None => {
                if warnIfNotExist {
                    crate::errors::warn(slf.py(), &format!("frame '{frameName}' doesn't exist"));
                }
                Ok(None)
            }
        }
    }

    /// The frame with this ID.
    fn frame(slf: &Bound<'_, PyConfig>, frameID: usize) -> PyResult<Py<PyFrame>> {
        let n = read(slf, "the Config")?.inner.frame_count();
        if frameID >= n {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "frame ID {frameID} out of range: the configuration has {n} frames"
            )));
        }
        PyConfig::frame_obj(slf, FrameId(frameID))
    }

    /// All frames in ID order.
    fn getFrames(slf: &Bound<'_, PyConfig>) -> PyResult<Vec<Py<PyFrame>>> {
        let n = read(slf, "the Config")?.inner.frame_count();
        (0..n).map(|i| PyConfig::frame_obj(slf, FrameId(i))).collect()
    }

    /// Frame names in ID order.
    fn getFrameNames(&self) -> Vec<String> {
        self.inner.frame_names()
    }

    /// Number of frames.
    fn getFrameDimension(&self) -> usize {
        self.inner.frame_count()
    }

    /// Length of the joint vector.
    fn getJointDimension(&self) -> usize {
        self.inner.joint_dim()
    }

    /// The joint vector q.
    fn getJointState<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.inner.joint_state())
    }

    /// Sets q (all active dofs), or only the listed joints.
    #[pyo3(signature = (q, joints = None))]
    fn setJointState(&mut self, q: &Bound<'_, PyAny>, joints: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let joints = match joints {
            Some(j) => frame_ids(&self.inner, j)?,
            None => Vec::new(),
        };
        if joints.is_empty() {
            let q = vec_n(q, "setJointState: q", self.inner.joint_dim())?;
            guard(|| Ok(self.inner.set_joint_state(&q)?))
        } else {
            let q = vec_f64(q, "setJointState: q")?;
            guard(|| Ok(self.inner.set_joint_state_of(&q, &joints)?))
        }
    }

    /// Names of the active joints (incl. mimics; multi-dof expanded to `name:i`).
    fn getJointNames(&self) -> Vec<String> {
        self.inner.joint_names()
    }

    /// Frame IDs of the active joint frames (incl. mimics).
    fn getJointIDs(&self) -> Vec<usize> {
        self.inner.layout().active_with_mimics.clone()
    }

    /// Active joint frames (incl. mimics).
    fn getJoints(slf: &Bound<'_, PyConfig>) -> PyResult<Vec<Py<PyFrame>>> {
        let ids = read(slf, "the Config")?.inner.layout().active_with_mimics.clone();
        ids.into_iter()
            .map(|i| PyConfig::frame_obj(slf, FrameId(i)))
            .collect()
    }

    /// Limits as a 2 × n array: row 0 lower, row 1 upper ([0, −1] = none).
    fn getJointLimits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (mut lo, hi) = self.inner.joint_limits();
        let n = lo.len();
        lo.extend(hi);
        arr2(py, 2, n, &lo)
    }

    /// The `setRandom` standard deviation of each entry of q (for `setRandom`).
    fn _jointSampleStdDevs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.inner.joint_sample_sdvs())
    }

    /// Redefines the active joints (exactly these, or with `notThose` all others).
    #[pyo3(signature = (jointNames, notThose = false))]
    fn selectJoints(&mut self, jointNames: Vec<String>, notThose: bool) -> PyResult<()> {
        guard(|| Ok(self.inner.select_joints(&jointNames, notThose)?))
    }

    /// World poses of all frames (N × 7, quaternion sign canonical).
    fn getFrameState<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x = self.inner.frame_state();
        let flat: Vec<f64> = x.iter().flatten().copied().collect();
        arr2(py, x.len(), 7, &flat)
    }

    /// Sets world poses (reshaped to ×7) of all frames or of the listed ones.
    #[pyo3(signature = (X, frames = None))]
    fn setFrameState(&mut self, X: &Bound<'_, PyAny>, frames: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let ids = match frames {
            Some(f) => frame_ids(&self.inner, f)?,
            None => Vec::new(),
        };
        let v = vec_f64(X, "setFrameState: X")?;
        let rows = if ids.is_empty() {
            self.inner.frame_count()
        } else {
            ids.len()
        };
        if v.len() != rows * 7 {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "setFrameState: expected {rows} × 7 = {} numbers, given {}",
                rows * 7,
                v.len()
            )));
        }
        ry_kin::check_vector("setFrameState: X", &v, v.len()).map_err(|e| PyErr::from(CoreError::from(e)))?;
        let poses: Vec<_> = v
            .chunks_exact(7)
            .map(|c| pose_from_7(&[c[0], c[1], c[2], c[3], c[4], c[5], c[6]]))
            .collect();
        guard(|| Ok(self.inner.set_frame_state(&poses, &ids)?))
    }

    /// `{ 'name(parent)': attributes }` of every frame, reflecting the current state.
    fn asDict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let g = self.inner.to_graph();
        for n in &g.nodes {
            let key = match n.parents.first() {
                Some(p) => format!("{}({p})", n.key),
                None => n.key.clone(),
            };
            if let ry_graph::Value::Graph(attrs) = &n.value {
                d.set_item(key, crate::conv::frame_dict(py, attrs)?)?;
            }
        }
        Ok(d)
    }

    /// The configuration as `.g` text; `addFile`/`addFrame` of it gives the same scene.
    fn write(&self) -> String {
        self.inner.write()
    }

    /// Writes the `.g` text to a file.
    fn writeFile(&self, filename: PathBuf) -> PyResult<()> {
        std::fs::write(&filename, self.inner.write()).map_err(|e| {
            crate::errors::RyError::new_err(format!("could not write '{}': {e}", filename.display()))
        })
    }

    /// Simplifies the tree, keeping every world pose (see `ry_kin::StructureOptions`).
    #[pyo3(signature = (pruneRigidJoints = false, reconnectToLinks = true, pruneNonContactShapes = false, pruneTransparent = false))]
    fn processStructure(
        &mut self,
        pruneRigidJoints: bool,
        reconnectToLinks: bool,
        pruneNonContactShapes: bool,
        pruneTransparent: bool,
    ) -> PyResult<()> {
        let options = ry_kin::StructureOptions {
            prune_rigid_joints: pruneRigidJoints,
            reconnect_to_links: reconnectToLinks,
            prune_non_contact_shapes: pruneNonContactShapes,
            prune_transparent: pruneTransparent,
        };
        guard(|| Ok(self.inner.process_structure(options)?))
    }

    /// Collects each link's mass onto its link frame (re-estimated from the shapes at
    /// 5 kg/m² with `recomputeInertias`; link frames moved onto their principal axes with
    /// `transformToDiagInertia`).
    #[pyo3(signature = (recomputeInertias = true, transformToDiagInertia = false))]
    fn processInertias(&mut self, recomputeInertias: bool, transformToDiagInertia: bool) -> PyResult<()> {
        guard(|| {
            Ok(self
                .inner
                .process_inertias(recomputeInertias, transformToDiagInertia)?)
        })
    }

    /// The configuration as URDF text (the URDF import gives the same link poses).
    fn writeURDF(&mut self) -> PyResult<String> {
        guard(|| Ok(self.inner.write_urdf("myrobot")?))
    }

    /// Writes all shapes' surfaces in world coordinates as one binary PLY file.
    fn writeMesh(&mut self, filename: PathBuf) -> PyResult<()> {
        guard(|| Ok(ry_render::write_world_ply(&mut self.inner, &filename)?))
    }

    /// Writes every mesh read from a file as `<pathPrefix><name>.ply` and points its
    /// frames there (`copyTextures` has no effect: textures are not loaded).
    #[pyo3(signature = (pathPrefix, copyTextures = true, enumerateAssets = false))]
    fn writeMeshes(&mut self, pathPrefix: &str, copyTextures: bool, enumerateAssets: bool) -> PyResult<()> {
        let _ = copyTextures;
        guard(|| {
            self.inner.write_meshes(pathPrefix, enumerateAssets)?;
            Ok(())
        })
    }

    /// One summary line.
    fn report(&self) -> String {
        self.inner.report()
    }

    /// Frames without a parent.
    fn getRoots(slf: &Bound<'_, PyConfig>) -> PyResult<Vec<Py<PyFrame>>> {
        let ids: Vec<usize> = read(slf, "the Config")?
            .inner
            .frames()
            .iter()
            .enumerate()
            .filter(|(_, f)| f.parent.is_none())
            .map(|(i, _)| i)
            .collect();
        ids.into_iter()
            .map(|i| PyConfig::frame_obj(slf, FrameId(i)))
            .collect()
    }

    /// Frames that have a shape.
    #[pyo3(signature = (shared_only_once = true))]
    fn getShapes(slf: &Bound<'_, PyConfig>, shared_only_once: bool) -> PyResult<Vec<Py<PyFrame>>> {
        let _ = shared_only_once;
        let ids: Vec<usize> = read(slf, "the Config")?
            .inner
            .frames()
            .iter()
            .enumerate()
            .filter(|(_, f)| f.shape.is_some())
            .map(|(i, _)| i)
            .collect();
        ids.into_iter()
            .map(|i| PyConfig::frame_obj(slf, FrameId(i)))
            .collect()
    }

    /// Pickling: `(type(self), (), state)` with the `.g` text, the exact state and the
    /// meshes set from arrays (see `pickle`).
    fn __reduce__<'py>(slf: &Bound<'py, PyConfig>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let state = crate::pickle::config_state(slf.py(), &read(slf, "the Config")?.inner)?;
        crate::pickle::reduce(slf.as_any(), state.into_any())
    }

    /// Replaces the whole configuration by the one of a `__reduce__` state.
    fn __setstate__(&mut self, state: &Bound<'_, PyAny>) -> PyResult<()> {
        self.inner = crate::pickle::config_from_state(state)?;
        Ok(())
    }

    fn __repr__(&self) -> String {
        format!(
            "<robotic_rs.Config with {} frames, {} dofs>",
            self.inner.frame_count(),
            self.inner.joint_dim()
        )
    }

    /// The frame names (so that `list(C.getFrameNames())` and `len` style checks work).
    fn __len__(&self) -> usize {
        self.inner.frame_count()
    }

    /// Frames as a Python list of their names (helper used by the pure-Python layer).
    fn _frame_names_list<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, self.inner.frame_names())
    }

    /// Raises a deliberate internal panic inside the guard (tests that no panic escapes).
    fn _debug_panic(&self) -> PyResult<()> {
        guard(|| -> Result<(), CoreError> {
            let v: Vec<u8> = Vec::new();
            #[expect(clippy::indexing_slicing, reason = "a deliberate panic to test the guard")]
            let x = v[usize::from(v.is_empty())];
            Err(CoreError::Runtime(format!("{x}")))
        })
    }
}

//! `KOMO`, `NLP`, `NLP_Factory`, `NLP_Solver`, `SolverReturn`: the Python face of
//! `ry_komo` and `ry_optim`. Solving a KOMO problem releases the GIL.

use crate::config::Config;
use crate::conv::{arr1, arr2, vec_f64, Vec1, Vec2};
use crate::errors::{guard, CoreError, SolverError};
use crate::features::{scale_arg, target_arg};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use ry_komo::KomoNlp;
use ry_optim::{Method, Nlp, ObjectiveType, OptimError, SolverOptions, SparseJacobian};

fn komo_err(e: ry_komo::KomoError) -> CoreError {
    match e {
        ry_komo::KomoError::Kin(k) => CoreError::Kin(k),
        other => CoreError::Runtime(other.to_string()),
    }
}

fn optim_err(e: OptimError) -> PyErr {
    SolverError::new_err(e.to_string())
}

/// A KOMO path optimization problem over a copy of a configuration.
#[pyclass(module = "robotic_rs._native", name = "KOMO")]
#[derive(Debug, Default)]
pub struct Komo {
    pub(crate) inner: Option<ry_komo::Komo>,
    timing: Option<(f64, usize, f64, usize)>,
}

impl Komo {
    fn get(&mut self) -> PyResult<&mut ry_komo::Komo> {
        self.inner.as_mut().ok_or_else(|| {
            crate::errors::RyError::new_err(
                "KOMO has no configuration yet: call setTiming(...) and then setConfig(C, enableCollisions)",
            )
        })
    }
}

fn floats(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Vec<f64>> {
    match obj {
        None => Ok(Vec::new()),
        Some(o) if o.is_none() => Ok(Vec::new()),
        Some(o) => vec_f64(o, what),
    }
}

/// The floats of a flat Python list or tuple of numbers, without numpy and without the
/// exceptions the general conversions raise and swallow on the way (the common
/// `addObjective` arguments: `[]`, `[1e1]`, `[0.1, 0.2, 0.3]`); `None` for anything else.
fn flat_floats(obj: &Bound<'_, PyAny>) -> Option<Vec<f64>> {
    use pyo3::types::{PyFloat, PyInt, PyTuple};
    let number = |x: &Bound<'_, PyAny>| -> Option<f64> {
        if x.is_instance_of::<PyFloat>() || x.is_instance_of::<PyInt>() {
            x.extract::<f64>().ok()
        } else {
            None
        }
    };
    if let Ok(l) = obj.cast::<PyList>() {
        return l.iter().map(|x| number(&x)).collect();
    }
    if let Ok(t) = obj.cast::<PyTuple>() {
        return t.iter().map(|x| number(&x)).collect();
    }
    None
}

/// A 1-D float64 numpy array's values (the usual `target`), else `None`.
fn array_floats(obj: &Bound<'_, PyAny>) -> Option<Vec<f64>> {
    obj.cast::<PyArray1<f64>>().ok().and_then(|a| a.to_vec().ok())
}

fn rows_2d<'py>(py: Python<'py>, rows: &[Vec<f64>], cols: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    arr2(py, rows.len(), cols, &flat)
}

fn ot_name(t: ObjectiveType) -> &'static str {
    t.name()
}

#[pymethods]
impl Komo {
    /// `KOMO(config, phases, slicesPerPhase, kOrder, enableCollisions)`, or `KOMO()`
    /// followed by `setTiming` and `setConfig` (deprecated form).
    #[new]
    #[pyo3(signature = (config = None, phases = None, slicesPerPhase = None, kOrder = None, enableCollisions = None))]
    fn new(
        config: Option<&Bound<'_, Config>>,
        phases: Option<f64>,
        slicesPerPhase: Option<usize>,
        kOrder: Option<usize>,
        enableCollisions: Option<bool>,
    ) -> PyResult<Komo> {
        match (config, phases, slicesPerPhase, kOrder, enableCollisions) {
            (None, None, None, None, None) => Ok(Komo::default()),
            (Some(c), Some(p), Some(s), Some(k), Some(e)) => {
                let c = c.borrow();
                let inner = guard(|| ry_komo::Komo::new(&c.inner, p, s, k, e, 1.0).map_err(komo_err))?;
                Ok(Komo { inner: Some(inner), timing: None })
            }
            _ => Err(pyo3::exceptions::PyTypeError::new_err("KOMO(config, phases, slicesPerPhase, kOrder, enableCollisions): give all five arguments (or none, then setTiming and setConfig)")),
        }
    }

    /// Sets the timing (deprecated construction; call before `setConfig`).
    #[pyo3(signature = (phases = 1.0, slicesPerPhase = 30, durationPerPhase = 5.0, kOrder = 2))]
    fn setTiming(&mut self, phases: f64, slicesPerPhase: usize, durationPerPhase: f64, kOrder: usize) {
        self.timing = Some((phases, slicesPerPhase, durationPerPhase, kOrder));
    }

    /// Sets the configuration (deprecated construction; after `setTiming`).
    #[pyo3(signature = (config, enableCollisions = true))]
    fn setConfig(&mut self, config: &Bound<'_, Config>, enableCollisions: bool) -> PyResult<()> {
        let Some((p, s, d, k)) = self.timing else {
            return Err(crate::errors::RyError::new_err(
                "you need to call setTiming before setConfig",
            ));
        };
        let c = config.borrow();
        self.inner = Some(guard(|| {
            ry_komo::Komo::new(&c.inner, p, s, k, enableCollisions, d).map_err(komo_err)
        })?);
        Ok(())
    }

    /// Adds an objective: `feature` on `frames` over `times`, of type `type`.
    #[pyo3(signature = (times, feature, frames, r#type, scale = None, target = None, order = -1))]
    #[allow(clippy::too_many_arguments, reason = "RAI's signature")]
    fn addObjective(
        &mut self,
        py: Python<'_>,
        times: &Bound<'_, PyAny>,
        feature: i32,
        frames: Vec<String>,
        r#type: i64,
        scale: Option<&Bound<'_, PyAny>>,
        target: Option<&Bound<'_, PyAny>>,
        order: i32,
    ) -> PyResult<()> {
        let times = match flat_floats(times) {
            Some(t) => t,
            None => vec_f64(times, "addObjective: times")?,
        };
        // Flat lists and float vectors directly; everything else (matrices, bare numbers,
        // nested lists) through the general conversions.
        let scale = match scale.filter(|s| !s.is_none()).and_then(flat_floats) {
            Some(v) if v.is_empty() => ry_kin::Scale::None,
            Some(v) if v.iter().all(|x| x.is_finite()) => ry_kin::Scale::Vector(v),
            _ => scale_arg(py, scale)?,
        };
        let target = match target
            .filter(|t| !t.is_none())
            .and_then(|t| flat_floats(t).or_else(|| array_floats(t)))
        {
            Some(v) if v.iter().all(|x| x.is_finite()) => v,
            _ => target_arg(py, target)?,
        };
        let ot = ObjectiveType::from_value(r#type).ok_or_else(|| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "addObjective: unknown objective type {}",
                r#type
            ))
        })?;
        let k = self.get()?;
        guard(|| {
            k.add_objective(&times, feature, &frames, ot, scale, target, order)
                .map_err(komo_err)
        })?;
        for w in k.warnings.drain(..) {
            eprintln!("-- robotic_rs warning: {w}");
        }
        Ok(())
    }

    /// Adds a control cost (sos) of the given order on the joint vector.
    #[pyo3(signature = (times, order, scale = 1.0, target = None, deltaFromSlice = 0, deltaToSlice = 0))]
    fn addControlObjective(
        &mut self,
        times: &Bound<'_, PyAny>,
        order: usize,
        scale: f64,
        target: Option<&Bound<'_, PyAny>>,
        deltaFromSlice: i64,
        deltaToSlice: i64,
    ) -> PyResult<()> {
        let times = match flat_floats(times) {
            Some(t) => t,
            None => vec_f64(times, "addControlObjective: times")?,
        };
        let target = floats(target, "addControlObjective: target")?;
        let k = self.get()?;
        guard(|| {
            k.add_control_objective(&times, order, scale, target, deltaFromSlice, deltaToSlice)
                .map_err(komo_err)
        })?;
        Ok(())
    }

    /// `qQuaternionNorms` on all frames (eq, or sos with `hard=False`).
    #[pyo3(signature = (times = None, scale = 3.0, hard = true))]
    fn addQuaternionNorms(
        &mut self,
        times: Option<&Bound<'_, PyAny>>,
        scale: f64,
        hard: bool,
    ) -> PyResult<()> {
        let times = floats(times, "times")?;
        let k = self.get()?;
        let ot = if hard {
            ObjectiveType::Eq
        } else {
            ObjectiveType::Sos
        };
        guard(|| {
            k.add_objective(
                &times,
                48,
                &[],
                ot,
                ry_kin::Scale::Vector(vec![scale]),
                Vec::new(),
                0,
            )
            .map_err(komo_err)
        })?;
        Ok(())
    }

    /// A mode switch: from `times[0]` on, `frames[1]` hangs below `frames[0]` through the
    /// joint of `newMode` (`SY.stable`: free, `SY.stableOn`: on the support's top surface,
    /// `SY.stableZero`: rigid), until the object's next switch (`times[1]`, −1: the end).
    /// `firstSwitch`: the object was at rest before (no jump at the switch).
    #[pyo3(signature = (times, newMode, frames, firstSwitch = true))]
    fn addModeSwitch(
        &mut self,
        times: &Bound<'_, PyAny>,
        newMode: i32,
        frames: Vec<String>,
        firstSwitch: bool,
    ) -> PyResult<()> {
        let times = vec_f64(times, "addModeSwitch: times")?;
        let k = self.get()?;
        guard(|| {
            let mode = ry_komo::SwitchMode::from_sy(newMode).map_err(komo_err)?;
            k.add_mode_switch(&times, mode, &frames, firstSwitch)
                .map_err(komo_err)
        })?;
        for w in k.warnings.drain(..) {
            eprintln!("-- robotic_rs warning: {w}");
        }
        Ok(())
    }

    /// A rigid switch: from `times` (one phase time) on, `frames[1]` is rigidly attached to
    /// `frames[0]` with zero relative pose; `noJumpStart` adds the no-jump objectives.
    #[pyo3(signature = (times, frames, noJumpStart = true))]
    fn addRigidSwitch(&mut self, times: f64, frames: Vec<String>, noJumpStart: bool) -> PyResult<()> {
        let k = self.get()?;
        guard(|| k.add_rigid_switch(times, &frames, noJumpStart).map_err(komo_err))?;
        for w in k.warnings.drain(..) {
            eprintln!("-- robotic_rs warning: {w}");
        }
        Ok(())
    }

    /// Removes all objectives.
    fn clearObjectives(&mut self) -> PyResult<()> {
        self.get()?.clear_objectives();
        Ok(())
    }

    /// The NLP view of this problem.
    fn nlp(slf: &Bound<'_, Komo>) -> PyResult<Nlpy> {
        slf.borrow_mut().get()?;
        Ok(Nlpy {
            source: NlpSource::Komo(slf.clone().unbind()),
        })
    }

    /// Number of optimized slices T.
    fn getT(&mut self) -> PyResult<usize> {
        Ok(self.get()?.t())
    }

    /// The path (T × n), or only the columns of the given joint frame IDs.
    #[pyo3(signature = (dofIndices = None))]
    fn getPath<'py>(
        &mut self,
        py: Python<'py>,
        dofIndices: Option<Vec<usize>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let k = self.get()?;
        let path = k.path();
        let n = k.n();
        match dofIndices.filter(|d| !d.is_empty()) {
            None => rows_2d(py, &path, n),
            Some(ids) => {
                // Columns of the configuration as given (a switch may change a slice's joints).
                let base = k.original();
                let mut cols = Vec::new();
                for id in ids {
                    let qi = base.layout().q_index.get(id).copied().flatten().ok_or_else(|| {
                        pyo3::exceptions::PyValueError::new_err(format!(
                            "getPath: frame ID {id} is not an active joint"
                        ))
                    })?;
                    let d = base
                        .frames()
                        .get(id)
                        .and_then(|f| f.joint.as_ref())
                        .map_or(0, ry_kin::Joint::dim);
                    cols.extend(qi..qi + d);
                }
                let sub: Vec<Vec<f64>> = path
                    .iter()
                    .map(|q| cols.iter().map(|&c| q[c]).collect())
                    .collect();
                rows_2d(py, &sub, cols.len())
            }
        }
    }

    /// World poses of every frame of the configuration in every slice (T × frames × 7).
    fn getPathFrames<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let k = self.get()?;
        let t = k.t();
        let mut flat = Vec::new();
        let mut nf = 0;
        // The frames of the configuration as given (a switch may append frames to slices).
        let n_orig = k.frame_count();
        for s in 0..t {
            let c = guard(|| k.slice_mut(s as i64).map_err(komo_err))?;
            let x = c.frame_state();
            nf = x.len().min(n_orig);
            flat.extend(x.iter().take(nf).flatten().copied());
        }
        Ok(PyArray1::from_vec(py, flat).reshape([t, nf, 7])?.into_any())
    }

    /// World poses (frames × 7) of slice t (negative: prefix).
    fn getFrameState<'py>(&mut self, py: Python<'py>, t: i64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let k = self.get()?;
        let n_orig = k.frame_count();
        let c = guard(|| k.slice_mut(t).map_err(komo_err))?;
        let x = c.frame_state();
        let nf = x.len().min(n_orig);
        let flat: Vec<f64> = x.iter().take(nf).flatten().copied().collect();
        arr2(py, nf, 7, &flat)
    }

    /// The decision variables of every slice (object array of T vectors): its joints, and
    /// after a mode switch the coordinates of the switch joint in the mode's first slice.
    fn getPath_qAll<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let k = self.get()?;
        let rows: Vec<Bound<'py, PyArray1<f64>>> = k.path_all().iter().map(|q| arr1(py, q)).collect();
        let kwargs = PyDict::new(py);
        kwargs.set_item("dtype", "object")?;
        let out = py
            .import("numpy")?
            .call_method("empty", (rows.len(),), Some(&kwargs))?;
        for (i, r) in rows.into_iter().enumerate() {
            out.set_item(i, r)?;
        }
        Ok(out)
    }

    /// The time step of every slice.
    fn getPathTau<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let k = self.get()?;
        Ok(arr1(py, &vec![k.tau(); k.t()]))
    }

    /// One name per φ entry.
    fn getFeatureNames(&mut self) -> PyResult<Vec<String>> {
        Ok(self.get()?.feature_names())
    }

    /// Objective names, in order of addition.
    fn info_objectiveNames(&mut self) -> PyResult<Vec<String>> {
        Ok(self.get()?.objectives().iter().map(|o| o.name.clone()).collect())
    }

    /// Per-slice errors of every objective (T × O).
    fn info_objectiveErrorTraces<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let k = self.get()?;
        let o = k.objectives().len();
        let tr = guard(|| k.error_traces().map_err(komo_err))?;
        rows_2d(py, &tr, o)
    }

    /// Sets every slice to q.
    fn initWithConstant(&mut self, q: &Bound<'_, PyAny>) -> PyResult<()> {
        let q = vec_f64(q, "initWithConstant")?;
        let k = self.get()?;
        guard(|| k.init_with_constant(&q).map_err(komo_err))
    }

    /// Sets the slices from a T × n path.
    fn initWithPath(&mut self, q: &Bound<'_, PyAny>) -> PyResult<()> {
        let rows: Vec<Vec<f64>> = q
            .try_iter()?
            .map(|r| vec_f64(&r?, "initWithPath"))
            .collect::<PyResult<_>>()?;
        let k = self.get()?;
        guard(|| k.init_with_path(&rows).map_err(komo_err))
    }

    /// Sets the slices from waypoints (one per phase / waypointSlicesPerPhase).
    #[pyo3(signature = (waypoints, waypointSlicesPerPhase = 1, interpolate = false, qHomeInterpolate = 0.0, verbose = -1))]
    fn initWithWaypoints(
        &mut self,
        waypoints: &Bound<'_, PyAny>,
        waypointSlicesPerPhase: usize,
        interpolate: bool,
        qHomeInterpolate: f64,
        verbose: i32,
    ) -> PyResult<()> {
        let _ = (qHomeInterpolate, verbose);
        let rows: Vec<Vec<f64>> = waypoints
            .try_iter()?
            .map(|r| vec_f64(&r?, "initWithWaypoints"))
            .collect::<PyResult<_>>()?;
        let k = self.get()?;
        guard(|| {
            k.init_with_waypoints(&rows, waypointSlicesPerPhase, interpolate)
                .map_err(komo_err)
        })
    }

    /// Copies the poses of C's root objects (and what hangs rigidly on them) into every slice.
    fn updateRootObjects(&mut self, config: &Bound<'_, Config>) -> PyResult<()> {
        let mut c = config.borrow_mut();
        let k = self.get()?;
        guard(|| k.update_root_objects(&mut c.inner).map_err(komo_err))
    }

    /// A report dict: one entry `o<i>` per objective and the totals (and the specs).
    #[pyo3(signature = (specs = false, listObjectives = true, plotOverTime = false, sortByError = true))]
    fn report<'py>(
        &mut self,
        py: Python<'py>,
        specs: bool,
        listObjectives: bool,
        plotOverTime: bool,
        sortByError: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let _ = plotOverTime;
        let k = self.get()?;
        let mut rep = guard(|| k.report().map_err(komo_err))?;
        let d = PyDict::new(py);
        if specs {
            let s = PyDict::new(py);
            s.set_item("x_dim", k.x_dim())?;
            s.set_item("T", k.t())?;
            s.set_item("k", k.k_order())?;
            s.set_item("phases", k.phases())?;
            s.set_item("slicesPerPhase", k.slices_per_phase())?;
            s.set_item("enableCollisions", k.collisions_enabled())?;
            s.set_item("tau", k.tau())?;
            s.set_item("#slices", k.t() + k.k_order())?;
            // RAI counts the decision dofs (the prefix is not optimized) and the frames of all slices.
            s.set_item("#totalDOF", k.x_dim())?;
            let kk = k.k_order() as i64;
            let total_frames: usize = (-kk..k.t() as i64)
                .filter_map(|t| k.slice(t).ok())
                .map(ry_kin::Config::frame_count)
                .sum();
            s.set_item("#frames", total_frames)?;
            d.set_item("specs", s)?;
        }
        let mut totals = [0.0; 4];
        let mut indexed: Vec<(usize, ry_komo::ObjectiveReport)> = rep.drain(..).enumerate().collect();
        for (_, r) in &indexed {
            match r.ot {
                ObjectiveType::Sos => totals[0] += r.err,
                ObjectiveType::Ineq | ObjectiveType::IneqB | ObjectiveType::IneqP => totals[1] += r.err,
                ObjectiveType::Eq => totals[2] += r.err,
                ObjectiveType::F => totals[3] += r.err,
                ObjectiveType::None => {}
            }
        }
        if sortByError {
            indexed.sort_by(|a, b| a.1.err.total_cmp(&b.1.err));
        }
        if listObjectives {
            for (i, r) in indexed {
                let o = PyDict::new(py);
                // RAI reports the feature's name without order suffix and frames.
                o.set_item("name", r.name.split(['/', '[']).next().unwrap_or(&r.name))?;
                o.set_item("frames", PyList::new(py, &r.frames)?)?;
                o.set_item("err", r.err)?;
                o.set_item("order", r.order as f64)?;
                o.set_item("type", ot_name(r.ot))?;
                o.set_item("scale", PyList::new(py, &r.scale)?)?;
                if !r.target.is_empty() {
                    o.set_item("target", PyList::new(py, &r.target)?)?;
                }
                o.set_item("times", PyList::new(py, &r.times)?)?;
                o.set_item("slices", PyList::new(py, r.slices.map(|s| s as f64))?)?;
                d.set_item(format!("o{i}"), o)?;
            }
        }
        let t = PyDict::new(py);
        t.set_item("sos", totals[0])?;
        t.set_item("ineq", totals[1])?;
        t.set_item("eq", totals[2])?;
        t.set_item("f", totals[3])?;
        d.set_item("totals", t)?;
        Ok(d)
    }

    /// A copy of slice t's configuration (0 = first optimized slice).
    #[pyo3(signature = (t = 0))]
    fn getConfig(&mut self, py: Python<'_>, t: i64) -> PyResult<Py<PyAny>> {
        let k = self.get()?;
        let c = guard(|| k.slice(t).map_err(komo_err))?.clone();
        // An instance of the Python subclass, so that view() & co. are there.
        let obj = py.import("robotic_rs")?.getattr("Config")?.call0()?;
        obj.cast::<Config>()?.borrow_mut().inner = c;
        Ok(obj.unbind())
    }

    /// Display (headless: returns 0 at once).
    #[pyo3(signature = (pause = false, txt = None))]
    fn view(slf: &Bound<'_, Komo>, pause: bool, txt: Option<&str>) -> PyResult<i32> {
        // The viewer lives in Python (robotic_rs._viewer); it never raises for lack of one.
        slf.py()
            .import("robotic_rs._viewer")?
            .getattr("komo_view")?
            .call1((slf, pause, txt))?
            .extract()
    }

    /// Display one slice (headless: returns 0).
    #[pyo3(signature = (t, pause = false))]
    fn view_slice(&self, t: i64, pause: bool) -> i32 {
        let _ = (t, pause);
        0
    }

    /// Play the path slice by slice (headless or without a watching client: returns 0).
    #[pyo3(signature = (pause = false, txt = None, delay = 0.1, saveVideoPath = None))]
    fn view_play(
        slf: &Bound<'_, Komo>,
        pause: bool,
        txt: Option<&str>,
        delay: f64,
        saveVideoPath: Option<&str>,
    ) -> PyResult<i32> {
        let _ = saveVideoPath;
        slf.py()
            .import("robotic_rs._viewer")?
            .getattr("komo_view_play")?
            .call1((slf, pause, delay, txt))?
            .extract()
    }

    /// Close the display (nothing to close headless).
    fn view_close(&self) {}
}

/// Where an NLP comes from.
#[derive(Debug)]
pub(crate) enum NlpSource {
    Komo(Py<Komo>),
    Python(Py<PyAny>),
}

impl Clone for NlpSource {
    fn clone(&self) -> Self {
        Python::attach(|py| match self {
            NlpSource::Komo(k) => NlpSource::Komo(k.clone_ref(py)),
            NlpSource::Python(p) => NlpSource::Python(p.clone_ref(py)),
        })
    }
}

/// A nonlinear program (`komo.nlp()` or a Python-defined one).
#[pyclass(module = "robotic_rs._native", name = "NLP")]
#[derive(Debug)]
pub struct Nlpy {
    pub(crate) source: NlpSource,
}

/// An NLP written in Python: `dimension`, `bounds`, `types` and `evaluate(x) -> (phi, J)`.
#[derive(Debug)]
struct PyProblem {
    obj: Py<PyAny>,
    dim: usize,
    bounds: (Vec<f64>, Vec<f64>),
    types: Vec<ObjectiveType>,
}

impl PyProblem {
    fn from_obj(py: Python<'_>, obj: &Py<PyAny>) -> PyResult<PyProblem> {
        let o = obj.bind(py);
        let get = |name: &str| -> PyResult<Bound<'_, PyAny>> {
            let a = o.getattr(name)?;
            if a.is_callable() {
                a.call0()
            } else {
                Ok(a)
            }
        };
        let dim: usize = get(if o.hasattr("getDimension")? {
            "getDimension"
        } else {
            "dimension"
        })?
        .extract()?;
        let b = get(if o.hasattr("getBounds")? {
            "getBounds"
        } else {
            "bounds"
        })?;
        let bv = vec_f64(&b, "bounds")?;
        let bounds = if bv.len() == 2 * dim {
            (bv[..dim].to_vec(), bv[dim..].to_vec())
        } else {
            (vec![0.0; dim], vec![-1.0; dim])
        };
        let types_obj = get(if o.hasattr("getTypes")? {
            "getTypes"
        } else {
            "types"
        })?;
        let types = types_obj
            .try_iter()?
            .map(|t| {
                let v: i64 = t?.extract()?;
                ObjectiveType::from_value(v).ok_or_else(|| {
                    pyo3::exceptions::PyValueError::new_err(format!("unknown objective type {v}"))
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        Ok(PyProblem {
            obj: obj.clone_ref(py),
            dim,
            bounds,
            types,
        })
    }
}

impl Nlp for PyProblem {
    fn dimension(&self) -> usize {
        self.dim
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.bounds.clone()
    }
    fn feature_types(&self) -> Vec<ObjectiveType> {
        self.types.clone()
    }
    fn evaluate(
        &mut self,
        x: &[f64],
        phi: &mut Vec<f64>,
        jac: &mut SparseJacobian,
    ) -> Result<(), OptimError> {
        Python::attach(|py| {
            let r = (|| -> PyResult<()> {
                let res = self.obj.bind(py).call_method1("evaluate", (arr1(py, x),))?;
                let (p, j): (Bound<'_, PyAny>, Bound<'_, PyAny>) = res.extract()?;
                *phi = vec_f64(&p, "evaluate: phi")?;
                let m = phi.len();
                let (rows, cols, data) = crate::conv::mat_f64(&j, "evaluate: J")?;
                jac.reset(m, self.dim);
                if cols == 3 && rows != m {
                    for t in data.chunks_exact(3) {
                        jac.push(t[0] as usize, t[1] as usize, t[2]);
                    }
                } else if rows == m && cols == self.dim {
                    jac.push_dense_block(0, 0, cols, &data);
                } else {
                    return Err(pyo3::exceptions::PyValueError::new_err(format!(
                        "evaluate: J must be {m} × {} (or triplets), given {rows} × {cols}",
                        self.dim
                    )));
                }
                Ok(())
            })();
            r.map_err(|e| OptimError::Evaluation {
                message: e.to_string(),
            })
        })
    }
    fn initialization(&mut self) -> Vec<f64> {
        Python::attach(|py| {
            let o = self.obj.bind(py);
            if o.hasattr("getInitializationSample").unwrap_or(false) {
                if let Ok(v) = o
                    .call_method0("getInitializationSample")
                    .and_then(|v| vec_f64(&v, "init"))
                {
                    if v.len() == self.dim {
                        return v;
                    }
                }
            }
            (0..self.dim)
                .map(|i| {
                    if self.bounds.0[i] <= self.bounds.1[i] {
                        0.5 * (self.bounds.0[i] + self.bounds.1[i])
                    } else {
                        0.0
                    }
                })
                .collect()
        })
    }
}

fn with_nlp<T>(py: Python<'_>, src: &NlpSource, f: impl FnOnce(&mut dyn Nlp) -> PyResult<T>) -> PyResult<T> {
    match src {
        NlpSource::Komo(k) => {
            let mut k = k.bind(py).borrow_mut();
            let komo = k.get()?;
            let mut nlp = KomoNlp::new(komo);
            f(&mut nlp)
        }
        NlpSource::Python(obj) => {
            let mut p = PyProblem::from_obj(py, obj)?;
            f(&mut p)
        }
    }
}

#[pymethods]
impl Nlpy {
    /// Dimension of x.
    fn getDimension(&self, py: Python<'_>) -> PyResult<usize> {
        with_nlp(py, &self.source, |n| Ok(n.dimension()))
    }
    /// Dimension of x.
    #[getter]
    fn dimension(&self, py: Python<'_>) -> PyResult<usize> {
        self.getDimension(py)
    }
    /// Bounds as 2 × n (row 0 lower, row 1 upper).
    fn getBounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (mut lo, hi) = with_nlp(py, &self.source, |n| Ok(n.bounds()))?;
        let d = lo.len();
        lo.extend(hi);
        arr2(py, 2, d, &lo)
    }
    /// Bounds as 2 × n.
    #[getter]
    fn bounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.getBounds(py)
    }
    /// The type of every φ entry (as `ry.OT` integers).
    fn getTypes(&self, py: Python<'_>) -> PyResult<Vec<Py<PyAny>>> {
        let types = with_nlp(py, &self.source, |n| Ok(n.feature_types()))?;
        let ot = py.import("robotic_rs._enums")?.getattr("OT")?;
        types
            .into_iter()
            .map(|t| Ok(ot.call1((t.value(),))?.unbind()))
            .collect()
    }
    /// The types.
    #[getter]
    fn types(&self, py: Python<'_>) -> PyResult<Vec<Py<PyAny>>> {
        self.getTypes(py)
    }
    /// `(phi, J)`; J as (nnz × 3) triplets (row, col, value), as robotic returns it.
    fn evaluate<'py>(&self, py: Python<'py>, x: &Bound<'_, PyAny>) -> PyResult<(Vec1<'py>, Vec2<'py>)> {
        let x = vec_f64(x, "evaluate: x")?;
        let (phi, jac) = with_nlp(py, &self.source, |n| {
            if x.len() != n.dimension() {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "evaluate: x must have {} entries, given {}",
                    n.dimension(),
                    x.len()
                )));
            }
            let mut phi = Vec::new();
            let mut jac = SparseJacobian::default();
            n.evaluate(&x, &mut phi, &mut jac).map_err(optim_err)?;
            Ok((phi, jac))
        })?;
        let flat: Vec<f64> = jac
            .triplets
            .iter()
            .flat_map(|&(r, c, v)| [r as f64, c as f64, v])
            .collect();
        Ok((arr1(py, &phi), arr2(py, jac.triplets.len(), 3, &flat)?))
    }
    /// The dense Jacobian at x (m × n), for checks.
    fn evaluateDense<'py>(&self, py: Python<'py>, x: &Bound<'_, PyAny>) -> PyResult<(Vec1<'py>, Vec2<'py>)> {
        let x = vec_f64(x, "evaluate: x")?;
        let (phi, dense, m, n) = with_nlp(py, &self.source, |nlp| {
            let mut phi = Vec::new();
            let mut jac = SparseJacobian::default();
            nlp.evaluate(&x, &mut phi, &mut jac).map_err(optim_err)?;
            let d = jac.to_dense().map_err(optim_err)?;
            Ok((phi, d, jac.rows, jac.cols))
        })?;
        Ok((arr1(py, &phi), arr2(py, m, n, &dense)?))
    }
    /// The start point with initialization noise.
    fn getInitializationSample<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = with_nlp(py, &self.source, |n| Ok(n.initialization()))?;
        Ok(arr1(py, &x))
    }
    /// [f, sos, ineq, eq] of a φ vector.
    fn summarizeErrors<'py>(
        &self,
        py: Python<'py>,
        phi: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let phi = vec_f64(phi, "phi")?;
        let types = with_nlp(py, &self.source, |n| Ok(n.feature_types()))?;
        Ok(arr1(py, &ry_optim::summarize_errors(&types, &phi)))
    }
    /// Max finite-difference error of the Jacobian at x.
    #[pyo3(signature = (x, tolerance = 1e-4, featureNames = None))]
    fn checkJacobian(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        tolerance: f64,
        featureNames: Option<Vec<String>>,
    ) -> PyResult<bool> {
        let _ = featureNames;
        let x = vec_f64(x, "x")?;
        with_nlp(py, &self.source, |n| {
            let r = ry_optim::check_jacobian(n, &x, tolerance).map_err(optim_err)?;
            Ok(r.max_error <= tolerance)
        })
    }
}

/// Builds an NLP from Python callbacks.
#[pyclass(module = "robotic_rs._native", name = "NLP_Factory")]
#[derive(Debug, Default)]
pub struct NlpFactory {
    dim: usize,
    lo: Vec<f64>,
    hi: Vec<f64>,
    types: Vec<i64>,
    callback: Option<Py<PyAny>>,
}

#[pymethods]
impl NlpFactory {
    #[new]
    fn new() -> Self {
        NlpFactory::default()
    }
    /// Sets the dimension of x.
    fn setDimension(&mut self, dim: usize) {
        self.dim = dim;
    }
    /// Sets the box bounds.
    fn setBounds(&mut self, bounds_lo: &Bound<'_, PyAny>, bounds_up: &Bound<'_, PyAny>) -> PyResult<()> {
        self.lo = vec_f64(bounds_lo, "setBounds: lo")?;
        self.hi = vec_f64(bounds_up, "setBounds: up")?;
        Ok(())
    }
    /// Sets the φ entry types.
    fn setFeatureTypes(&mut self, types: Vec<i64>) {
        self.types = types;
    }
    /// Sets the φ entry types.
    fn setTypes(&mut self, types: Vec<i64>) {
        self.types = types;
    }
    /// Sets `f(x) -> (phi, J)`.
    fn setEvalCallback(&mut self, callback: Py<PyAny>) {
        self.callback = Some(callback);
    }
    /// Calls the callback once.
    fn testCallingEvalCallback<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let cb = self
            .callback
            .as_ref()
            .ok_or_else(|| crate::errors::RyError::new_err("no eval callback set"))?;
        cb.bind(py).call1((x,))
    }
    #[getter]
    fn dimension(&self) -> usize {
        self.dim
    }
    #[getter]
    fn bounds(&self) -> Vec<f64> {
        let mut b = self.lo.clone();
        b.extend(&self.hi);
        b
    }
    #[getter]
    fn types(&self) -> Vec<i64> {
        self.types.clone()
    }
    /// Evaluates the callback.
    fn evaluate<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.testCallingEvalCallback(py, x)
    }
}

/// Results of a solve.
#[pyclass(module = "robotic_rs._native", name = "SolverReturn", skip_from_py_object)]
#[derive(Debug, Clone)]
pub struct PySolverReturn {
    inner: ry_optim::SolverReturn,
}

#[pymethods]
impl PySolverReturn {
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.inner.x)
    }
    #[getter]
    fn dual<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.inner.dual)
    }
    #[getter]
    fn f(&self) -> f64 {
        self.inner.f
    }
    #[getter]
    fn sos(&self) -> f64 {
        self.inner.sos
    }
    #[getter]
    fn eq(&self) -> f64 {
        self.inner.eq
    }
    #[getter]
    fn ineq(&self) -> f64 {
        self.inner.ineq
    }
    #[getter]
    fn feasible(&self) -> bool {
        self.inner.feasible
    }
    #[getter]
    fn done(&self) -> bool {
        self.inner.done
    }
    #[getter]
    fn evals(&self) -> usize {
        self.inner.evals
    }
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time_secs
    }
    /// `{evals, time, done, feasible, f, sos, ineq, eq}`.
    fn dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("evals", self.inner.evals)?;
        d.set_item("time", self.inner.time_secs)?;
        d.set_item("done", self.inner.done)?;
        d.set_item("feasible", self.inner.feasible)?;
        d.set_item("f", self.inner.f)?;
        d.set_item("sos", self.inner.sos)?;
        d.set_item("ineq", self.inner.ineq)?;
        d.set_item("eq", self.inner.eq)?;
        Ok(d)
    }
    fn __str__(&self) -> String {
        self.inner.to_string()
    }
}

/// Option names of `setOptions`, in RAI's spelling, mapped onto the Rust options.
fn set_option(o: &mut SolverOptions, key: &str, v: &Bound<'_, PyAny>) -> PyResult<()> {
    let f = || -> PyResult<f64> { v.extract::<f64>() };
    let u = || -> PyResult<usize> { v.extract::<f64>().map(|x| x.max(0.0) as usize) };
    match key {
        "verbose" => o.verbose = v.extract()?,
        "stopTolerance" => o.stop_tolerance = f()?,
        "stopFTolerance" => o.stop_f_tolerance = f()?,
        "stopGTolerance" => o.stop_g_tolerance = f()?,
        "stopEvals" => o.stop_evals = u()?,
        "stopInners" => o.stop_inners = u()?,
        "stopOuters" => o.stop_outers = u()?,
        "stopLineSteps" => o.stop_line_steps = u()?,
        "stopTinySteps" => o.stop_tiny_steps = u()?,
        "stepInit" => o.step_init = f()?,
        "stepMin" => o.step_min = f()?,
        "stepMax" => o.step_max = f()?,
        "stepInc" => o.step_inc = f()?,
        "stepDec" => o.step_dec = f()?,
        "damping" => o.damping = f()?,
        "wolfe" => o.wolfe = f()?,
        "muInit" => o.mu_init = f()?,
        "muInc" => o.mu_inc = f()?,
        "muMax" => o.mu_max = f()?,
        "muLBInit" => o.mu_lb_init = f()?,
        "muLBDec" => o.mu_lb_dec = f()?,
        "lambdaMax" => o.lambda_max = f()?,
        "interiorPadding" => o.interior_padding = f()?,
        "boundedNewton" => o.bounded_newton = v.extract()?,
        "finiteDifference" => o.finite_difference = f()?,
        "constraintTolerance" => o.constraint_tolerance = f()?,
        "restarts" => o.restarts = u()?,
        "method" => {
            let m: i64 = v.extract()?;
            o.method = Method::from_value(m)
                .ok_or_else(|| pyo3::exceptions::PyValueError::new_err(format!("unknown method {m}")))?;
        }
        other => {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "setOptions: unknown option '{other}'"
            )))
        }
    }
    Ok(())
}

/// The default options of `NLP_Solver`: RAI's values, with our SQP method, which reaches
/// constraint errors ≤ 1e-3 (RAI's augmented Lagrangian stops near 1e-2).
fn default_options(verbose: i32) -> SolverOptions {
    let mut o = SolverOptions::with_method(Method::Sqp);
    o.verbose = verbose;
    o
}

/// The problem behind an `NLP` (KOMO or Python) or an `NLP_Factory` (which RAI derives from
/// `NLP`: its `dimension`, `bounds`, `types` and `evaluate` make it a Python problem).
fn nlp_source(problem: &Bound<'_, PyAny>) -> PyResult<NlpSource> {
    if let Ok(n) = problem.cast::<Nlpy>() {
        return Ok(n.borrow().source.clone());
    }
    if problem.cast::<NlpFactory>().is_ok() {
        return Ok(NlpSource::Python(problem.clone().unbind()));
    }
    Err(pyo3::exceptions::PyTypeError::new_err("NLP_Solver: the problem must be an NLP (komo.nlp()) or an NLP_Factory; use setPyProblem for other Python objects"))
}

/// Solves an NLP.
#[pyclass(module = "robotic_rs._native", name = "NLP_Solver")]
#[derive(Debug)]
pub struct NlpSolver {
    problem: Option<NlpSource>,
    solver: ry_optim::Solver,
    x: Option<Vec<f64>>,
    dual: Vec<f64>,
}

#[pymethods]
impl NlpSolver {
    #[new]
    #[pyo3(signature = (problem = None, verbose = None))]
    fn new(problem: Option<&Bound<'_, PyAny>>, verbose: Option<i32>) -> PyResult<Self> {
        let verbose = verbose.unwrap_or(if problem.is_some() { 0 } else { 1 });
        let problem = problem.map(nlp_source).transpose()?;
        Ok(NlpSolver {
            problem,
            solver: ry_optim::Solver::new(default_options(verbose)),
            x: None,
            dual: Vec::new(),
        })
    }

    /// Sets the problem (`komo.nlp()` or an `NLP_Factory`; chainable).
    fn setProblem<'py>(
        mut slf: PyRefMut<'py, Self>,
        problem: &Bound<'_, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        slf.problem = Some(nlp_source(problem)?);
        Ok(slf)
    }

    /// A Python object with `dimension`, `bounds`, `types`, `evaluate(x)` as the problem.
    fn setPyProblem<'py>(mut slf: PyRefMut<'py, Self>, problem: Py<PyAny>) -> PyRefMut<'py, Self> {
        slf.problem = Some(NlpSource::Python(problem));
        slf
    }

    /// Sets all options: the given ones, the others back to their defaults (as RAI).
    #[pyo3(signature = (**kwargs))]
    fn setOptions<'py>(
        mut slf: PyRefMut<'py, Self>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let mut o = default_options(1);
        if let Some(k) = kwargs {
            for (key, v) in k.iter() {
                set_option(&mut o, key.extract::<&str>()?, &v)?;
            }
        }
        slf.solver.set_options(o);
        Ok(slf)
    }

    /// Chooses the method (`ry.OptMethod`).
    fn setSolver<'py>(mut slf: PyRefMut<'py, Self>, solverID: i64) -> PyResult<PyRefMut<'py, Self>> {
        slf.solver.options_mut().method = Method::from_value(solverID)
            .ok_or_else(|| pyo3::exceptions::PyValueError::new_err(format!("unknown method {solverID}")))?;
        Ok(slf)
    }

    /// The start point of the next solve.
    fn setInitialization<'py>(
        mut slf: PyRefMut<'py, Self>,
        x: &Bound<'_, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        slf.x = Some(vec_f64(x, "setInitialization")?);
        Ok(slf)
    }

    /// The options as an `NLP_SolverOptions` object (`.dict()`, `set_<name>(v)`).
    fn getOptions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = options_dict(self.solver.options(), py)?;
        py.import("robotic_rs._options")?
            .getattr("NLP_SolverOptions")?
            .call1((d,))
    }

    /// Runs the solver. The start point is the initialization sample (with noise) when
    /// `resampleInitialization == 1` or no x is set yet, else the last solution.
    #[pyo3(signature = (resampleInitialization = -1, verbose = -100))]
    fn solve(
        &mut self,
        py: Python<'_>,
        resampleInitialization: i32,
        verbose: i32,
    ) -> PyResult<PySolverReturn> {
        let src = self.problem.clone().ok_or_else(|| {
            crate::errors::RyError::new_err("NLP_Solver has no problem: call setProblem(komo.nlp())")
        })?;
        let saved = self.solver.options().verbose;
        if verbose > -100 {
            self.solver.options_mut().verbose = verbose;
        }
        let resample = resampleInitialization == 1 || self.x.is_none();
        let x0 = self.x.clone();
        let solver = &mut self.solver;
        let result = match &src {
            NlpSource::Komo(k) => {
                let mut kb = k.bind(py).borrow_mut();
                let komo = kb.get()?;
                // Pure Rust from here on: release the GIL.
                py.detach(|| {
                    let mut nlp = KomoNlp::new(komo);
                    let start = if resample {
                        nlp.initialization()
                    } else {
                        x0.unwrap_or_default()
                    };
                    let r = solver.solve(&mut nlp, Some(&start));
                    if let Ok(ret) = &r {
                        // Leave the path at the solution (getPath reads it).
                        let _ = nlp.komo.set_x(&ret.x);
                    }
                    r
                })
            }
            NlpSource::Python(obj) => {
                let mut p = PyProblem::from_obj(py, obj)?;
                let start = if resample {
                    p.initialization()
                } else {
                    x0.unwrap_or_default()
                };
                solver.solve(&mut p, Some(&start))
            }
        };
        self.solver.options_mut().verbose = saved;
        let ret = result.map_err(optim_err)?;
        self.x = Some(ret.x.clone());
        self.dual.clone_from(&ret.dual);
        Ok(PySolverReturn { inner: ret })
    }

    /// The current primal point.
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, self.x.as_deref().unwrap_or(&[]))
    }

    /// The Lagrange multipliers of the last solve.
    #[getter]
    fn dual<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.dual)
    }

    /// Every evaluated x (evals × n).
    fn getTrace_x<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let t = self.solver.trace_x();
        let n = t.first().map_or(0, Vec::len);
        rows_2d(py, t, n)
    }

    /// [f, sos, ineq, eq] per evaluation.
    fn getTrace_errs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let t: Vec<Vec<f64>> = self.solver.trace_errs().iter().map(|r| r.to_vec()).collect();
        rows_2d(py, &t, 4)
    }

    /// Empties the traces.
    fn clearTracing(&mut self) {
        self.solver.clear_tracing();
    }

    /// Turns tracing on or off.
    #[pyo3(signature = (trace_x = true, trace_errs = true, trace_phi = false, trace_J = false))]
    fn setTracing(&mut self, trace_x: bool, trace_errs: bool, trace_phi: bool, trace_J: bool) {
        let _ = (trace_phi, trace_J);
        self.solver.set_tracing(trace_x, trace_errs);
    }
}

/// RAI's option names and values.
fn options_dict<'py>(o: &SolverOptions, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("verbose", o.verbose)?;
    d.set_item("stopTolerance", o.stop_tolerance)?;
    d.set_item("stopFTolerance", o.stop_f_tolerance)?;
    d.set_item("stopGTolerance", o.stop_g_tolerance)?;
    d.set_item("stopEvals", o.stop_evals)?;
    d.set_item("stopInners", o.stop_inners)?;
    d.set_item("stopOuters", o.stop_outers)?;
    d.set_item("stepMax", o.step_max)?;
    d.set_item("damping", o.damping)?;
    d.set_item("stepInc", o.step_inc)?;
    d.set_item("stepDec", o.step_dec)?;
    d.set_item("wolfe", o.wolfe)?;
    d.set_item("muInit", o.mu_init)?;
    d.set_item("muInc", o.mu_inc)?;
    d.set_item("muMax", o.mu_max)?;
    d.set_item("muLBInit", o.mu_lb_init)?;
    d.set_item("muLBDec", o.mu_lb_dec)?;
    d.set_item("lambdaMax", o.lambda_max)?;
    d.set_item("method", o.method.value())?;
    Ok(d)
}

/// Reseeds the random source of initializations.
#[pyfunction]
pub(crate) fn rnd_seed(s: u64) {
    ry_komo::rng::seed(s);
}

/// Seeds the random source from the clock.
#[pyfunction]
pub(crate) fn rnd_seed_random() {
    ry_komo::rng::seed_random();
}

/// Solves many KOMO problems at once on `threads` threads (0: one per core) with the GIL
/// released, each from its initialization sample with the default solver; every problem
/// is left at its solution (`getPath`). Returns the results in input order. Use it for
/// batches of IK problems (many targets).
#[pyfunction]
#[pyo3(signature = (komos, threads = 0, stopTolerance = None))]
pub(crate) fn solveKOMOsParallel(
    py: Python<'_>,
    komos: Vec<Bound<'_, Komo>>,
    threads: usize,
    stopTolerance: Option<f64>,
) -> PyResult<Vec<PySolverReturn>> {
    let mut guards: Vec<PyRefMut<'_, Komo>> = komos
        .iter()
        .map(|k| {
            k.try_borrow_mut().map_err(|e| {
                crate::errors::RyError::new_err(format!("solveKOMOsParallel: {e} (the same KOMO twice?)"))
            })
        })
        .collect::<PyResult<_>>()?;
    let mut problems: Vec<&mut ry_komo::Komo> = Vec::with_capacity(guards.len());
    for g in &mut guards {
        problems.push(g.get()?);
    }
    // The initialization noise comes from the process-wide generator: draw it in input
    // order before going parallel, so results do not depend on thread scheduling.
    let starts: Vec<Vec<f64>> = problems
        .iter_mut()
        .map(|k| KomoNlp::new(k).initialization())
        .collect();
    let threads = if threads == 0 {
        std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
    } else {
        threads
    };
    let mut options = default_options(0);
    if let Some(t) = stopTolerance {
        options.stop_tolerance = t;
    }
    let results: Vec<Result<ry_optim::SolverReturn, OptimError>> = py.detach(|| {
        let chunk = problems.len().div_ceil(threads.max(1)).max(1);
        let mut out: Vec<Option<Result<ry_optim::SolverReturn, OptimError>>> =
            (0..problems.len()).map(|_| None).collect();
        std::thread::scope(|s| {
            for ((ps, xs), os) in problems
                .chunks_mut(chunk)
                .zip(starts.chunks(chunk))
                .zip(out.chunks_mut(chunk))
            {
                let options = options.clone();
                s.spawn(move || {
                    let mut solver = ry_optim::Solver::new(options);
                    solver.set_tracing(false, false);
                    for ((k, x0), o) in ps.iter_mut().zip(xs).zip(os.iter_mut()) {
                        let mut nlp = KomoNlp::new(k);
                        let r = solver.solve(&mut nlp, Some(x0));
                        if let Ok(ret) = &r {
                            let _ = nlp.komo.set_x(&ret.x);
                        }
                        *o = Some(r);
                    }
                });
            }
        });
        out.into_iter()
            .map(|o| {
                o.unwrap_or_else(|| {
                    Err(OptimError::Evaluation {
                        message: "worker thread did not run".into(),
                    })
                })
            })
            .collect()
    });
    results
        .into_iter()
        .map(|r| r.map(|inner| PySolverReturn { inner }).map_err(optim_err))
        .collect()
}

//! `KOMO`: the Python face of `ry_komo::Komo`. Solving a KOMO problem releases the GIL.
//! Its display calls (`view`, `view_slice`, `view_play`, ...) are those of the Python
//! subclass `robotic_rs.KOMO` (python/robotic_rs/_komo.py).

use crate::config::PyConfig;
use crate::conv::{
    arr1, arr2, array_floats, flat_floats, floats, ot_name, rows_2d, scale_arg, target_arg, vec_f64,
};
use crate::errors::{guard, read, write, CoreError};
use crate::frame::PyFrame;
use crate::nlp::{NlpSource, PyNlp};
use crate::pickle::{KomoBuild, KomoCall};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use ry_optim::ObjectiveType;

/// A KOMO path optimization problem over a copy of a configuration.
#[pyclass(module = "robotic_rs._native", name = "KOMO", subclass)]
#[derive(Debug, Default)]
pub struct PyKomo {
    pub(crate) inner: Option<ry_komo::Komo>,
    timing: Option<(f64, usize, f64, usize)>,
    /// While a solve runs with the GIL released, the problem is taken out (see
    /// [`PyKomo::take_for`]) and this names the solve, for the error other calls get.
    busy: Option<&'static str>,
    /// A configuration given before the timing (`setConfig` then `setTiming`, the order
    /// of the ext_rrt tutorial): the problem is built when the timing arrives.
    pending: Option<(ry_kin::Config, bool)>,
    /// How the problem was built, from which configuration, and the calls that shaped it
    /// since, in order: what a pickled KOMO is rebuilt from (see `pickle`). The
    /// configuration is `None` while the problem's own copy of it ([`ry_komo::Komo::original`])
    /// is still the one given, i.e. until the first frame dof adds frames to it: copying
    /// it at construction would cost a third of building a one-slice KOMO.
    build: Option<(KomoBuild, Option<ry_kin::Config>)>,
    calls: Vec<KomoCall>,
}

impl PyKomo {
    /// Fails while a solve has the problem taken out (see [`PyKomo::take_for`]).
    fn check_idle(&self) -> PyResult<()> {
        match self.busy {
            Some(activity) => Err(crate::errors::RyError::new_err(format!(
                "this KOMO is being solved by another thread ({activity}); its methods work again when that solve has returned"
            ))),
            None => Ok(()),
        }
    }

    pub(crate) fn get(&mut self) -> PyResult<&mut ry_komo::Komo> {
        self.check_idle()?;
        self.inner.as_mut().ok_or_else(|| {
            crate::errors::RyError::new_err(
                "KOMO has no configuration yet: call setTiming(...) and setConfig(C, enableCollisions)",
            )
        })
    }

    /// Takes the problem out for a long solve named `activity`, so that the Python object
    /// is not borrowed meanwhile: every other call then raises a `RyError` naming the
    /// solve instead of waiting or failing to borrow. [`PyKomo::restore`] puts it back.
    pub(crate) fn take_for(&mut self, activity: &'static str) -> PyResult<ry_komo::Komo> {
        self.get()?;
        let komo = self
            .inner
            .take()
            .ok_or_else(|| crate::errors::RyError::new_err("KOMO has no configuration yet"))?;
        self.busy = Some(activity);
        Ok(komo)
    }

    /// Makes a call on the problem and records it for pickling (only once it succeeded:
    /// a failed call leaves the problem as it was).
    fn apply(&mut self, py: Python<'_>, call: KomoCall) -> PyResult<()> {
        if matches!(call, KomoCall::FrameDof { .. }) {
            self.keep_given_config();
        }
        let k = self.get()?;
        guard(|| crate::pickle::apply_call(k, &call))?;
        for w in k.warnings.drain(..) {
            crate::errors::warn(py, &w);
        }
        self.calls.push(call);
        Ok(())
    }

    /// Copies the configuration the problem was built from before a frame dof adds
    /// frames to the problem's own copy (see `build`).
    fn keep_given_config(&mut self) {
        if let (Some((_, given @ None)), Some(k)) = (self.build.as_mut(), self.inner.as_ref()) {
            *given = Some(k.original().clone());
        }
    }

    /// Puts back what [`PyKomo::take_for`] took.
    pub(crate) fn restore(&mut self, komo: ry_komo::Komo) {
        self.inner = Some(komo);
        self.busy = None;
    }
}

/// Puts a taken KOMO back into its Python object once the GIL is held again. At that
/// point no other call holds the object (calls borrow it only while they run with the
/// GIL, and a solve takes the problem out instead of borrowing), so the borrow succeeds.
pub(crate) fn restore_komo(komo: &Bound<'_, PyKomo>, inner: ry_komo::Komo) -> PyResult<()> {
    crate::errors::write(komo, "the KOMO")?.restore(inner);
    Ok(())
}

#[pymethods]
impl PyKomo {
    /// `KOMO(config, phases, slicesPerPhase, kOrder, enableCollisions)`, or `KOMO()`
    /// followed by `setTiming` and `setConfig` (deprecated form).
    #[new]
    #[pyo3(signature = (config = None, phases = None, slicesPerPhase = None, kOrder = None, enableCollisions = None))]
    fn new(
        config: Option<&Bound<'_, PyConfig>>,
        phases: Option<f64>,
        slicesPerPhase: Option<usize>,
        kOrder: Option<usize>,
        enableCollisions: Option<bool>,
    ) -> PyResult<PyKomo> {
        match (config, phases, slicesPerPhase, kOrder, enableCollisions) {
            (None, None, None, None, None) => Ok(PyKomo::default()),
            (Some(c), Some(p), Some(s), Some(k), Some(e)) => {
                let c = read(c, "the Config")?;
                let inner = guard(|| ry_komo::Komo::new(&c.inner, p, s, k, e, 1.0).map_err(CoreError::from))?;
                Ok(PyKomo {
                    inner: Some(inner),
                    build: Some(((p, s, 1.0, k, e), None)),
                    ..PyKomo::default()
                })
            }
            _ => Err(pyo3::exceptions::PyTypeError::new_err("KOMO(config, phases, slicesPerPhase, kOrder, enableCollisions): give all five arguments (or none, then setTiming and setConfig)")),
        }
    }

    /// Sets the timing (deprecated construction; call before `setConfig`).
    #[pyo3(signature = (phases = 1.0, slicesPerPhase = 30, durationPerPhase = 5.0, kOrder = 2))]
    fn setTiming(
        &mut self,
        phases: f64,
        slicesPerPhase: usize,
        durationPerPhase: f64,
        kOrder: usize,
    ) -> PyResult<()> {
        self.check_idle()?;
        self.timing = Some((phases, slicesPerPhase, durationPerPhase, kOrder));
        if let Some((c, e)) = self.pending.take() {
            self.inner = Some(guard(|| {
                ry_komo::Komo::new(&c, phases, slicesPerPhase, kOrder, e, durationPerPhase)
                    .map_err(CoreError::from)
            })?);
            self.build = Some(((phases, slicesPerPhase, durationPerPhase, kOrder, e), None));
            self.calls.clear();
        }
        Ok(())
    }

    /// Sets the configuration (deprecated construction; before or after `setTiming`:
    /// robotic 0.4.2 needs the timing first, its tutorial calls them the other way round).
    #[pyo3(signature = (config, enableCollisions = true))]
    fn setConfig(&mut self, config: &Bound<'_, PyConfig>, enableCollisions: bool) -> PyResult<()> {
        self.check_idle()?;
        let c = read(config, "the Config")?;
        let Some((p, s, d, k)) = self.timing else {
            self.pending = Some((c.inner.clone(), enableCollisions));
            self.inner = None;
            self.build = None;
            self.calls.clear();
            return Ok(());
        };
        self.inner = Some(guard(|| {
            ry_komo::Komo::new(&c.inner, p, s, k, enableCollisions, d).map_err(CoreError::from)
        })?);
        self.build = Some(((p, s, d, k, enableCollisions), None));
        self.calls.clear();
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
        let ot = ObjectiveType::try_from(r#type).map_err(|_| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "addObjective: unknown objective type {}",
                r#type
            ))
        })?;
        let call = KomoCall::Objective {
            times,
            feature,
            frames,
            ot,
            scale,
            target,
            order,
        };
        self.apply(py, call)
    }

    /// Adds a control cost (sos) of the given order on the joint vector.
    #[pyo3(signature = (times, order, scale = 1.0, target = None, deltaFromSlice = 0, deltaToSlice = 0))]
    #[allow(clippy::too_many_arguments, reason = "RAI's signature")]
    fn addControlObjective(
        &mut self,
        py: Python<'_>,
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
        self.apply(
            py,
            KomoCall::Control {
                times,
                order,
                scale,
                target,
                delta_from: deltaFromSlice,
                delta_to: deltaToSlice,
            },
        )
    }

    /// `qQuaternionNorms` on all frames (eq, or sos with `hard=False`).
    #[pyo3(signature = (times = None, scale = 3.0, hard = true))]
    fn addQuaternionNorms(
        &mut self,
        py: Python<'_>,
        times: Option<&Bound<'_, PyAny>>,
        scale: f64,
        hard: bool,
    ) -> PyResult<()> {
        let times = floats(times, "times")?;
        let ot = if hard {
            ObjectiveType::Eq
        } else {
            ObjectiveType::Sos
        };
        self.apply(
            py,
            KomoCall::Objective {
                times,
                feature: 48,
                frames: Vec::new(),
                ot,
                scale: ry_kin::Scale::Vector(vec![scale]),
                target: Vec::new(),
                order: 0,
            },
        )
    }

    /// A mode switch: from `times[0]` on, `frames[1]` hangs below `frames[0]` through the
    /// joint of `newMode` (`SY.stable`: free, `SY.stableOn`: on the support's top surface,
    /// `SY.stableZero`: rigid), until the object's next switch (`times[1]`, −1: the end).
    /// `firstSwitch`: the object was at rest before (no jump at the switch).
    #[pyo3(signature = (times, newMode, frames, firstSwitch = true))]
    fn addModeSwitch(
        &mut self,
        py: Python<'_>,
        times: &Bound<'_, PyAny>,
        newMode: i32,
        frames: Vec<String>,
        firstSwitch: bool,
    ) -> PyResult<()> {
        let times = vec_f64(times, "addModeSwitch: times")?;
        self.apply(
            py,
            KomoCall::ModeSwitch {
                times,
                mode: newMode,
                frames,
                first_switch: firstSwitch,
            },
        )
    }

    /// A rigid switch: from `times` (one phase time) on, `frames[1]` is rigidly attached to
    /// `frames[0]` with zero relative pose; `noJumpStart` adds the no-jump objectives.
    #[pyo3(signature = (times, frames, noJumpStart = true))]
    fn addRigidSwitch(
        &mut self,
        py: Python<'_>,
        times: f64,
        frames: Vec<String>,
        noJumpStart: bool,
    ) -> PyResult<()> {
        self.apply(
            py,
            KomoCall::RigidSwitch {
                time: times,
                frames,
                no_jump_start: noJumpStart,
            },
        )
    }

    /// Removes all objectives.
    fn clearObjectives(&mut self, py: Python<'_>) -> PyResult<()> {
        self.apply(py, KomoCall::Clear)
    }

    /// The NLP view of this problem.
    fn nlp(slf: &Bound<'_, PyKomo>) -> PyResult<PyNlp> {
        write(slf, "the KOMO")?.get()?;
        Ok(PyNlp {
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
            let c = guard(|| k.slice_mut(s as i64).map_err(CoreError::from))?;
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
        let c = guard(|| k.slice_mut(t).map_err(CoreError::from))?;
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
        let tr = guard(|| k.error_traces().map_err(CoreError::from))?;
        rows_2d(py, &tr, o)
    }

    /// Sets every slice to q.
    fn initWithConstant(&mut self, q: &Bound<'_, PyAny>) -> PyResult<()> {
        let q = vec_f64(q, "initWithConstant")?;
        let k = self.get()?;
        guard(|| k.init_with_constant(&q).map_err(CoreError::from))
    }

    /// Sets the slices from a T × n path.
    fn initWithPath(&mut self, q: &Bound<'_, PyAny>) -> PyResult<()> {
        let rows: Vec<Vec<f64>> = q
            .try_iter()?
            .map(|r| vec_f64(&r?, "initWithPath"))
            .collect::<PyResult<_>>()?;
        let k = self.get()?;
        guard(|| k.init_with_path(&rows).map_err(CoreError::from))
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
                .map_err(CoreError::from)
        })
    }

    /// Copies the poses of C's root objects (and what hangs rigidly on them) into every slice.
    fn updateRootObjects(&mut self, config: &Bound<'_, PyConfig>) -> PyResult<()> {
        let mut c = write(config, "the Config")?;
        let k = self.get()?;
        guard(|| k.update_root_objects(&mut c.inner).map_err(CoreError::from))?;
        self.calls
            .push(KomoCall::UpdateRootObjects(Box::new(c.inner.clone())));
        Ok(())
    }

    /// A report dict: one entry `o<i>` per objective and the totals (and the specs). As
    /// RAI's, before the problem was evaluated (solved) it lists the objectives in order,
    /// without errors or totals.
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
        let evaluated = k.nlp_evaluated();
        let mut rep = guard(|| k.report().map_err(CoreError::from))?;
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
        if sortByError && evaluated {
            indexed.sort_by(|a, b| a.1.err.total_cmp(&b.1.err));
        }
        if listObjectives {
            for (i, r) in indexed {
                let o = PyDict::new(py);
                // RAI reports the feature's name without order suffix and frames.
                o.set_item("name", r.name.split(['/', '[']).next().unwrap_or(&r.name))?;
                o.set_item("frames", PyList::new(py, &r.frames)?)?;
                if evaluated {
                    o.set_item("err", r.err)?;
                }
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
        if evaluated {
            let t = PyDict::new(py);
            t.set_item("sos", totals[0])?;
            t.set_item("ineq", totals[1])?;
            t.set_item("eq", totals[2])?;
            t.set_item("f", totals[3])?;
            d.set_item("totals", t)?;
        }
        Ok(d)
    }

    /// Pickling: `(type(self), (), state)`; the state holds the construction, the recorded
    /// calls, the decision vector and the draw count (see `pickle`).
    fn __reduce__<'py>(slf: &Bound<'py, PyKomo>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let py = slf.py();
        let me = read(slf, "the KOMO")?;
        me.check_idle()?;
        let pending = me.pending.as_ref().map(|(c, e)| (c, *e));
        let state = match (&me.build, me.inner.as_ref()) {
            (Some((build, config)), Some(k)) => {
                let config = config.as_ref().unwrap_or_else(|| k.original());
                crate::pickle::komo_state(py, me.timing, pending, Some((*build, config, k, &me.calls)))?
            }
            _ => crate::pickle::komo_state(py, me.timing, pending, None)?,
        };
        drop(me);
        crate::pickle::reduce(slf.as_any(), state.into_any())
    }

    /// Rebuilds the problem from the state of `__reduce__`.
    fn __setstate__(&mut self, state: &Bound<'_, PyAny>) -> PyResult<()> {
        self.check_idle()?;
        let parts = crate::pickle::komo_parts(state)?;
        self.timing = parts.pending_timing;
        self.pending = parts.pending_config;
        match parts.problem {
            Some(problem) => {
                self.inner = Some(crate::pickle::rebuild_komo(&problem)?);
                self.build = Some((problem.build, Some(problem.config)));
                self.calls = problem.calls;
            }
            None => {
                self.inner = None;
                self.build = None;
                self.calls.clear();
            }
        }
        Ok(())
    }

    /// A copy of slice t's configuration (0 = first optimized slice).
    #[pyo3(signature = (t = 0))]
    fn getConfig(&mut self, py: Python<'_>, t: i64) -> PyResult<Py<PyAny>> {
        let k = self.get()?;
        let c = guard(|| k.slice(t).map_err(CoreError::from))?.clone();
        Ok(crate::python_types::new_config(py, c)?.into_any().unbind())
    }

    // ---- manipulation extensions: frames with their own dofs, sub-problems, slice frames

    /// A frame in every slice below `parent` ('' or None: a root) with a joint of
    /// `jointType` (`JT.none`: none); `stable`: one coordinate set for the whole path,
    /// else one per slice. It starts at the pose of `originFrameName` (in the initial
    /// state) or of the Frame `originFrame` (any configuration's, e.g. `getFrame(name,
    /// t)`); without either at its parent. Returns the frame of a copy of slice 0.
    #[pyo3(signature = (name, parent, jointType, stable, originFrameName = None, originFrame = None))]
    #[allow(clippy::too_many_arguments, reason = "RAI's signature")]
    fn addFrameDof(
        &mut self,
        py: Python<'_>,
        name: &str,
        parent: Option<&str>,
        jointType: i32,
        stable: bool,
        originFrameName: Option<&str>,
        originFrame: Option<&Bound<'_, PyFrame>>,
    ) -> PyResult<Py<PyFrame>> {
        let kind = ry_kin::JointType::try_from(jointType).map_err(|_| {
            pyo3::exceptions::PyValueError::new_err(format!("addFrameDof: unknown joint type {jointType}"))
        })?;
        let origin = match (originFrameName.filter(|n| !n.is_empty()), originFrame) {
            (Some(_), Some(_)) => {
                return Err(pyo3::exceptions::PyValueError::new_err(
                    "addFrameDof: give originFrameName or originFrame, not both",
                ))
            }
            (None, Some(f)) => Some(read(f, "the Frame")?.world_pose(py)?),
            (Some(n), None) => {
                let k = self.get()?;
                Some(guard(|| {
                    // RAI reads it in the first slice (the prefix's when kOrder > 0).
                    let mut c = k.slice(-(k.k_order() as i64))?.clone();
                    let id = c.get(n)?;
                    Ok(c.world(id)?)
                })?)
            }
            (None, None) => None,
        };
        self.keep_given_config();
        let k = self.get()?;
        let id = guard(|| {
            k.add_frame_dof(name, parent, Some(kind), stable, origin)
                .map_err(CoreError::from)
        })?;
        let c = guard(|| k.slice(0).map_err(CoreError::from))?.clone();
        self.calls.push(KomoCall::FrameDof {
            name: name.to_string(),
            parent: parent.map(str::to_string),
            joint_type: jointType,
            stable,
            origin: origin.as_ref().map(ry_kin::transform::pose_to_7),
        });
        PyConfig::frame_obj(&crate::python_types::new_config(py, c)?, id)
    }

    /// `(C, q0, q1)` of one phase of a waypoint problem (one slice per phase): the
    /// configuration before the phase with the joints that move between the waypoints
    /// active, and their values at the two waypoints.
    fn getSubProblem(&mut self, py: Python<'_>, phase: usize) -> PyResult<(Py<PyAny>, Py<PyAny>, Py<PyAny>)> {
        let k = self.get()?;
        let (c, q0, q1) = guard(|| k.sub_problem(phase).map_err(CoreError::from))?;
        Ok((
            crate::python_types::new_config(py, c)?.into_any().unbind(),
            arr1(py, &q0).into_any().unbind(),
            arr1(py, &q1).into_any().unbind(),
        ))
    }

    /// The frame `frameName` in the slice of phase time `phaseTime` (0: the slice before
    /// the first, the initial state), as a frame of a copy of that slice.
    fn getFrame(&mut self, py: Python<'_>, frameName: &str, phaseTime: f64) -> PyResult<Py<PyFrame>> {
        let k = self.get()?;
        let (c, id) = guard(|| {
            let t = k.slice_at_time(phaseTime)?;
            let c = k.slice(t)?.clone();
            let id = c.get(frameName)?;
            Ok((c, id))
        })?;
        PyConfig::frame_obj(&crate::python_types::new_config(py, c)?, id)
    }
}

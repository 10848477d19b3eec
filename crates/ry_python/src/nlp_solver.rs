//! `NLP_Solver`: solves an `NLP`, with RAI's option names.

use crate::conv::{arr1, rows_2d, vec_f64};
use crate::errors::{guard, read, write, CoreError};
use crate::komo::restore_komo;
use crate::nlp::NlpSource;
use crate::nlp::{nlp_source, PyProblem};
use crate::signals::SignalWatch;
use crate::solver_return::PySolverReturn;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use ry_komo::KomoNlp;
use ry_optim::analysis::Traced;
use ry_optim::{Method, Nlp, SolverOptions, SparseJacobian};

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
            o.method = Method::try_from(m)
                .map_err(|_| pyo3::exceptions::PyValueError::new_err(format!("unknown method {m}")))?;
        }
        other => {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "setOptions: unknown option '{other}'"
            )))
        }
    }
    Ok(())
}

/// The default options of `NLP_Solver`: RAI's values, with RAI's augmented Lagrangian
/// finished by SQP where it stops short of the constraint tolerance.
pub(crate) fn default_options(verbose: i32) -> SolverOptions {
    let mut o = SolverOptions::with_method(Method::AugmentedLagSqp);
    o.verbose = verbose;
    o
}

/// [`default_options`] with the global `opt/...` parameters the user set (`ry.params_add`,
/// `rai.cfg`) applied, as RAI's solver reads them when it is created; registers the
/// defaults in the parameter list (`ry.params_print`). An explicit `verbose` wins.
fn options_from_params(py: Python<'_>, verbose: i32, explicit_verbose: bool) -> PyResult<SolverOptions> {
    let mut o = default_options(verbose);
    let user = py.import("robotic_rs._params")?.call_method0("solver_params")?;
    for (key, v) in user.cast::<PyDict>()?.iter() {
        let key: String = key.extract()?;
        set_option(&mut o, &key, &v)
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("parameter opt/{key}: {e}")))?;
    }
    if explicit_verbose {
        o.verbose = verbose;
    }
    Ok(o)
}

/// Solves an NLP.
#[pyclass(module = "robotic_rs._native", name = "NLP_Solver")]
#[derive(Debug)]
pub struct PyNlpSolver {
    problem: Option<NlpSource>,
    solver: ry_optim::Solver,
    x: Option<Vec<f64>>,
    dual: Vec<f64>,
    /// `setTracing`'s trace_phi and trace_J (x and the errors are traced in the solver).
    tracing: (bool, bool),
    trace_phi: Vec<Vec<f64>>,
    trace_jac: Vec<SparseJacobian>,
}

#[pymethods]
impl PyNlpSolver {
    #[new]
    #[pyo3(signature = (problem = None, verbose = None))]
    fn new(py: Python<'_>, problem: Option<&Bound<'_, PyAny>>, verbose: Option<i32>) -> PyResult<Self> {
        let explicit = verbose.is_some();
        let verbose = verbose.unwrap_or(if problem.is_some() { 0 } else { 1 });
        let problem = problem.map(nlp_source).transpose()?;
        Ok(PyNlpSolver {
            problem,
            solver: ry_optim::Solver::new(options_from_params(py, verbose, explicit)?),
            x: None,
            dual: Vec::new(),
            tracing: (false, false),
            trace_phi: Vec::new(),
            trace_jac: Vec::new(),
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
        let mut o = options_from_params(slf.py(), 1, false)?;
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
        slf.solver.options_mut().method = Method::try_from(solverID)
            .map_err(|_| pyo3::exceptions::PyValueError::new_err(format!("unknown method {solverID}")))?;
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
        match crate::python_types::get(py, "NLP_SolverOptions")? {
            Some(cls) => cls.call1((d,)),
            None => Ok(d.into_any()),
        }
    }

    /// Runs the solver. The start point is the initialization sample (with noise) when
    /// `resampleInitialization == 1` or no x is set yet, else the last solution.
    ///
    /// A KOMO problem is solved with the GIL released; meanwhile the KOMO raises a
    /// `RyError` naming this solve on every call. Ctrl-C stops the solve within about
    /// 50 ms and raises `KeyboardInterrupt`; an exception raised by a Python problem's
    /// `evaluate` comes out unchanged.
    #[pyo3(signature = (resampleInitialization = -1, verbose = -100))]
    fn solve(slf: &Bound<'_, Self>, resampleInitialization: i32, verbose: i32) -> PyResult<PySolverReturn> {
        let py = slf.py();
        // The solve works on a copy of the solver, so this object is not borrowed while
        // it runs (its getters keep working; a second solve runs on its own copy).
        let (src, mut solver, x0) = {
            let me = read(slf, "the NLP_Solver")?;
            let src = me.problem.clone().ok_or_else(|| {
                crate::errors::RyError::new_err("NLP_Solver has no problem: call setProblem(komo.nlp())")
            })?;
            let resample = resampleInitialization == 1 || me.x.is_none();
            (
                src,
                me.solver.clone(),
                (!resample).then(|| me.x.clone()).flatten(),
            )
        };
        let (trace_phi, trace_jac) = read(slf, "the NLP_Solver")?.tracing;
        let mut traces = (Vec::new(), Vec::new());
        let saved_verbose = solver.options().verbose;
        if verbose > -100 {
            solver.options_mut().verbose = verbose;
        }
        let signals = SignalWatch::new();
        solver.set_interrupt(Some(signals.interrupt()));
        let result = match &src {
            NlpSource::Komo(k) => {
                let mut komo = write(k.bind(py), "the KOMO of this problem")?.take_for("NLP_Solver.solve")?;
                // Pure Rust from here on: release the GIL.
                let result = py.detach(|| {
                    guard(|| {
                        let mut nlp = KomoNlp::new(&mut komo);
                        let start = match x0 {
                            Some(x) => x,
                            None => nlp.initialization(),
                        };
                        let mut traced = Traced::new(&mut nlp, trace_phi, trace_jac);
                        let r = solver.solve(&mut traced, Some(&start));
                        traces = (traced.phi, traced.jac);
                        if let Ok(ret) = &r {
                            // Leave the path at the solution (getPath reads it).
                            let _ = nlp.komo.set_x(&ret.x);
                        }
                        Ok(r)
                    })
                });
                restore_komo(k.bind(py), komo)?;
                result?
            }
            NlpSource::Python(obj) => {
                let mut p = PyProblem::from_obj(py, obj)?;
                let result = guard(|| {
                    let start = match x0 {
                        Some(x) => x,
                        None => p.initialization(),
                    };
                    let mut traced = Traced::new(&mut p, trace_phi, trace_jac);
                    let r = solver.solve(&mut traced, Some(&start));
                    traces = (traced.phi, traced.jac);
                    Ok(r)
                })?;
                // The exception of the Python code itself (a KeyboardInterrupt in
                // `evaluate`, an error of the user's), rather than a SolverError about it.
                if let Some(e) = p.take_error() {
                    return Err(e);
                }
                result
            }
        };
        if let Some(e) = signals.take() {
            return Err(e);
        }
        let ret = result.map_err(CoreError::from)?;
        solver.options_mut().verbose = saved_verbose;
        solver.set_interrupt(None);
        let mut me = write(slf, "the NLP_Solver")?;
        me.solver = solver;
        me.x = Some(ret.x.clone());
        me.dual.clone_from(&ret.dual);
        me.trace_phi.extend(traces.0);
        me.trace_jac.extend(traces.1);
        Ok(PySolverReturn::new(ret))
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

    /// φ of every evaluation (evals × m; empty unless `setTracing(trace_phi=True)`).
    fn getTrace_phi<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let m = self.trace_phi.first().map_or(0, Vec::len);
        if self.trace_phi.is_empty() {
            return Ok(arr1(py, &[]).into_any());
        }
        Ok(rows_2d(py, &self.trace_phi, m)?.into_any())
    }

    /// The Jacobian of every evaluation (evals × m × n, dense; empty unless
    /// `setTracing(trace_J=True)`).
    fn getTrace_J<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let Some(first) = self.trace_jac.first() else {
            return Ok(arr1(py, &[]).into_any());
        };
        let (m, n) = (first.rows, first.cols);
        let mut flat = Vec::with_capacity(self.trace_jac.len() * m * n);
        for j in &self.trace_jac {
            flat.extend(j.to_dense().map_err(CoreError::from)?);
        }
        let a = numpy::PyArray1::from_vec(py, flat);
        Ok(a.reshape([self.trace_jac.len(), m, n])?.into_any())
    }

    /// The running best of f + sos + ineq + eq per evaluation (evals × 1).
    fn getTrace_best<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut best = f64::INFINITY;
        let rows: Vec<Vec<f64>> = self
            .solver
            .trace_errs()
            .iter()
            .map(|e| {
                best = best.min(e.iter().sum());
                vec![best]
            })
            .collect();
        rows_2d(py, &rows, 1)
    }

    /// The problem being solved: the `NLP` (for `komo.nlp()` and Python objects) or the
    /// `NLP_Factory` given.
    fn getProblem(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let src = self.problem.clone().ok_or_else(|| {
            crate::errors::RyError::new_err("NLP_Solver has no problem: call setProblem(komo.nlp())")
        })?;
        if let NlpSource::Python(obj) = &src {
            if obj.bind(py).cast::<crate::nlp_factory::PyNlpFactory>().is_ok() {
                return Ok(obj.clone_ref(py));
            }
        }
        Ok(Py::new(py, crate::nlp::PyNlp { source: src })?.into_any())
    }

    /// Per objective (entries grouped by `featureNames`, e.g. `komo.getFeatureNames()`;
    /// without them `phi<i>_<type>` per entry): `{'err', 'grad', 'type'}` at the last
    /// solution, where `grad` = Σ ‖wᵢ ∇φᵢ‖ over its entries with wᵢ = 2φᵢ (sos), the
    /// multiplier (eq, ineq) or 1 (f); largest first.
    #[pyo3(signature = (featureNames = Vec::new()))]
    fn reportLagrangeGradients<'py>(
        &self,
        py: Python<'py>,
        featureNames: Vec<String>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let src = self.problem.as_ref().ok_or_else(|| {
            crate::errors::RyError::new_err("NLP_Solver has no problem: call setProblem(komo.nlp())")
        })?;
        let x = self.x.as_deref().unwrap_or(&[]);
        crate::nlp_tools::lagrange_gradients(py, src, x, &self.dual, featureNames)
    }

    /// Empties the traces.
    fn clearTracing(mut slf: PyRefMut<'_, Self>) -> PyRefMut<'_, Self> {
        slf.solver.clear_tracing();
        slf.trace_phi.clear();
        slf.trace_jac.clear();
        slf
    }

    /// Turns tracing on or off.
    #[pyo3(signature = (trace_x = true, trace_errs = true, trace_phi = false, trace_J = false))]
    fn setTracing(
        mut slf: PyRefMut<'_, Self>,
        trace_x: bool,
        trace_errs: bool,
        trace_phi: bool,
        trace_J: bool,
    ) -> PyRefMut<'_, Self> {
        slf.solver.set_tracing(trace_x, trace_errs);
        slf.tracing = (trace_phi, trace_J);
        slf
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

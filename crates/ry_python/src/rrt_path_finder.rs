//! `RRT_PathFinder`: the Python face of `ry_plan` (bidirectional RRT-connect). Solving
//! releases the GIL.

use crate::config::PyConfig;
use crate::conv::{arr2, mat_f64};
use crate::errors::{guard, read, CoreError, RyError};
use crate::solver_return::PySolverReturn;
use numpy::PyArray2;
use pyo3::prelude::*;
use ry_plan::{PathProblem, RrtOptions};

/// Sample-based path finding between two joint vectors of a configuration.
#[pyclass(module = "robotic_rs._native", name = "RRT_PathFinder")]
#[derive(Debug)]
pub struct PyRrtPathFinder {
    opt: RrtOptions,
    problem: Option<PathProblem>,
    /// The configuration given to `setProblem` (what `view` shows).
    config: Option<Py<PyAny>>,
    start: Option<Vec<f64>>,
    goal: Option<Vec<f64>>,
    path: Vec<Vec<f64>>,
    solves: u64,
}

/// RAI's `rrt/...` parameter, if `params_add` set one.
fn param<'py>(py: Python<'py>, key: &str) -> Option<Bound<'py, PyAny>> {
    let get = crate::python_types::get(py, "params_get").ok()??;
    get.call1((key,)).ok().filter(|v| !v.is_none())
}

/// One joint vector from `[q]`, `q` or a 1 × n array.
fn one_row(obj: &Bound<'_, PyAny>, n: usize, what: &str) -> PyResult<Vec<f64>> {
    let (rows, cols, data) = mat_f64(obj, what)?;
    if rows != 1 || cols != n {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: expected one joint vector of {n} (shape (1, {n}) or ({n},)), given shape ({rows}, {cols})"
        )));
    }
    if let Some(bad) = data.iter().find(|v| !v.is_finite()) {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: non-finite entry {bad}"
        )));
    }
    Ok(data)
}

impl PyRrtPathFinder {
    fn problem(&mut self, what: &str) -> PyResult<&mut PathProblem> {
        self.problem
            .as_mut()
            .ok_or_else(|| RyError::new_err(format!("RRT_PathFinder.{what}: call setProblem(C) first")))
    }

    /// RAI prints the contacts of an infeasible start or goal; so do we, as a warning.
    fn warn_if_infeasible(&mut self, py: Python<'_>, what: &str, q: &[f64]) -> PyResult<()> {
        let p = self.problem(what)?;
        let contacts = guard(|| p.contacts(q).map_err(CoreError::from))?;
        let pen: f64 = contacts.iter().map(|c| -c.2).sum();
        if pen >= self.opt.collision_tolerance {
            let list: Vec<String> = contacts
                .iter()
                .map(|(a, b, d)| format!("{a}-{b} d={d:.6}"))
                .collect();
            let message = format!(
                "RRT_PathFinder.setStartGoal: the {what} is infeasible (penetration {pen:.6}): {}",
                list.join(", ")
            );
            crate::errors::warn(py, &message);
        }
        Ok(())
    }
}

#[pymethods]
impl PyRrtPathFinder {
    /// A path finder with RAI's default options, or those set by `params_add({'rrt/...'})`.
    #[new]
    fn new(py: Python<'_>) -> Self {
        let mut opt = RrtOptions::default();
        if let Some(v) = param(py, "rrt/verbose").and_then(|v| v.extract::<i32>().ok()) {
            opt.verbose = v;
        }
        if let Some(v) = param(py, "rrt/stepsize").and_then(|v| v.extract::<f64>().ok()) {
            opt.stepsize = v;
        }
        if let Some(v) = param(py, "rrt/subsamples").and_then(|v| v.extract::<usize>().ok()) {
            opt.subsamples = v;
        }
        if let Some(v) = param(py, "rrt/maxIters").and_then(|v| v.extract::<usize>().ok()) {
            opt.max_iters = v;
        }
        if let Some(v) = param(py, "rrt/p_connect").and_then(|v| v.extract::<f64>().ok()) {
            opt.p_connect = v;
        }
        if let Some(v) = param(py, "rrt/collisionTolerance").and_then(|v| v.extract::<f64>().ok()) {
            opt.collision_tolerance = v;
        }
        if let Some(v) = param(py, "rrt/useBroadCollisions").and_then(|v| v.extract::<bool>().ok()) {
            opt.use_broad_collisions = v;
        }
        PyRrtPathFinder {
            opt,
            problem: None,
            config: None,
            start: None,
            goal: None,
            path: Vec::new(),
            solves: 0,
        }
    }

    /// The problem: a copy of the configuration (its active joints are the path's
    /// coordinates; later changes to `Configuration` are not seen).
    fn setProblem(&mut self, Configuration: &Bound<'_, PyConfig>) -> PyResult<()> {
        let c = read(Configuration, "the Config")?;
        let tol = self.opt.collision_tolerance;
        self.problem = Some(guard(|| {
            PathProblem::new(&c.inner, tol).map_err(CoreError::from)
        })?);
        self.config = Some(Configuration.clone().into_any().unbind());
        self.start = None;
        self.goal = None;
        self.path.clear();
        Ok(())
    }

    /// Start and goal joint vectors (`[q0]`, `[qT]` as in the tutorial, or plain vectors).
    fn setStartGoal(
        &mut self,
        py: Python<'_>,
        starts: &Bound<'_, PyAny>,
        goals: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        let n = self.problem("setStartGoal")?.dim();
        let q0 = one_row(starts, n, "setStartGoal: starts")?;
        let qt = one_row(goals, n, "setStartGoal: goals")?;
        self.warn_if_infeasible(py, "start", &q0)?;
        self.warn_if_infeasible(py, "goal", &qt)?;
        self.start = Some(q0);
        self.goal = Some(qt);
        Ok(())
    }

    /// Check only these frame pairs (a flat list, two names per pair) instead of every
    /// pair the contact flags allow; only after `setProblem`.
    fn setExplicitCollisionPairs(&mut self, collisionPairs: Vec<String>) -> PyResult<()> {
        let p = self.problem("setExplicitCollisionPairs")?;
        guard(|| p.set_explicit_pairs(&collisionPairs).map_err(CoreError::from))
    }

    /// Sets every option (those not given return to RAI's defaults). Edges are checked at
    /// `stepsize / max(10, subsamples)`.
    #[pyo3(signature = (verbose = 0, stepsize = 0.1, subsamples = 4, maxIters = 5000, p_connect = 0.5, collisionTolerance = 0.0001, useBroadCollisions = true))]
    #[allow(clippy::too_many_arguments, reason = "RAI's signature")]
    fn setOptions<'py>(
        mut slf: PyRefMut<'py, Self>,
        verbose: i32,
        stepsize: f64,
        subsamples: usize,
        maxIters: usize,
        p_connect: f64,
        collisionTolerance: f64,
        useBroadCollisions: bool,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let opt = RrtOptions {
            verbose,
            stepsize,
            subsamples,
            max_iters: maxIters,
            p_connect,
            collision_tolerance: collisionTolerance,
            use_broad_collisions: useBroadCollisions,
            ..RrtOptions::default()
        };
        if !(stepsize.is_finite() && stepsize > 0.0) {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "setOptions: stepsize must be > 0, given {stepsize}"
            )));
        }
        if !(0.0..=1.0).contains(&p_connect) {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "setOptions: p_connect must be in [0, 1], given {p_connect}"
            )));
        }
        if !(collisionTolerance.is_finite() && collisionTolerance > 0.0) {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "setOptions: collisionTolerance must be > 0, given {collisionTolerance}"
            )));
        }
        if let Some(p) = slf.problem.as_mut() {
            p.set_tolerance(collisionTolerance);
        }
        slf.opt = opt;
        Ok(slf)
    }

    /// Finds a path; the result's `x` is the path (K × n, start to goal), empty and
    /// `feasible == False` when none was found within `maxIters`. Random choices come
    /// from a stream of `rnd_seed`'s seed and this problem, so a seed fixes the path.
    #[pyo3(signature = (verbose = 1))]
    fn solve(&mut self, py: Python<'_>, verbose: i32) -> PyResult<PySolverReturn> {
        let (Some(q0), Some(qt)) = (self.start.clone(), self.goal.clone()) else {
            return Err(RyError::new_err(
                "RRT_PathFinder.solve: call setProblem(C) and setStartGoal([q0], [qT]) first",
            ));
        };
        let opt = self.opt.clone();
        let key = ry_komo::rng::key_of(
            q0.iter()
                .chain(&qt)
                .map(|v| v.to_bits())
                .chain([self.solves, opt.stepsize.to_bits()]),
        );
        let u = ry_komo::rng::stream(key).uniform(2);
        let seed =
            ((u[0] * 9_007_199_254_740_992.0) as u64) ^ (((u[1] * 9_007_199_254_740_992.0) as u64) << 11);
        self.solves += 1;
        let p = self.problem("solve")?;
        let t0 = std::time::Instant::now();
        let sol = py.detach(|| guard(|| ry_plan::solve(p, &q0, &qt, &opt, seed).map_err(CoreError::from)))?;
        let time = t0.elapsed().as_secs_f64();
        if opt.verbose > 0 {
            println!(
                "  -- rrt {}: iterations {}, queries {}, tree sizes {} {}, tree path {} rows, path {} rows",
                if sol.path.is_empty() { "failed" } else { "success" },
                sol.iterations,
                sol.queries,
                sol.tree_sizes.0,
                sol.tree_sizes.1,
                sol.tree_path_rows,
                sol.path.len()
            );
        }
        self.path = sol.path;
        let n = q0.len();
        let found = !self.path.is_empty();
        let ret = ry_optim::SolverReturn {
            x: self.path.iter().flatten().copied().collect(),
            dual: Vec::new(),
            f: 0.0,
            sos: 0.0,
            eq: 0.0,
            ineq: 0.0,
            feasible: found,
            done: true,
            evals: sol.iterations,
            time_secs: time,
            iterations: sol.iterations,
            stop_reason: if found {
                ry_optim::StopReason::Converged
            } else {
                ry_optim::StopReason::MaxIterations
            },
        };
        if verbose > 0 {
            self.view(py, verbose > 1, Some("RRT solution"), false)?;
        }
        Ok(PySolverReturn::with_rows(ret, self.path.len(), n))
    }

    /// The path resampled to `T` rows, evenly in index (RAI's `path_resampleLinear`).
    fn get_resampledPath<'py>(&self, py: Python<'py>, T: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let r = guard(|| ry_plan::path::resample_linear(&self.path, T).map_err(CoreError::from))?;
        let n = r.first().map_or(0, Vec::len);
        let flat: Vec<f64> = r.into_iter().flatten().collect();
        arr2(py, T, n, &flat)
    }

    /// Shows the configuration and the path (headless: returns at once).
    #[pyo3(signature = (pause, message = None, play = false))]
    fn view(&self, py: Python<'_>, pause: bool, message: Option<&str>, play: bool) -> PyResult<()> {
        let Some(c) = &self.config else { return Ok(()) };
        let n = self.path.first().map_or(0, Vec::len);
        let flat: Vec<f64> = self.path.iter().flatten().copied().collect();
        let path = arr2(py, self.path.len(), n, &flat)?;
        if let Some(path_view) = crate::python_types::get(py, "path_view")? {
            path_view.call1((c.bind(py), path, pause, message, play))?;
        }
        Ok(())
    }
}

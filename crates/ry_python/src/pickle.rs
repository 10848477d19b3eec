//! Pickling: the states that `__reduce__` hands to pickle and `__setstate__` rebuilds
//! from, for `Config`, `KOMO`, `SolverReturn` and `BSpline` (so they cross process
//! boundaries: multiprocessing, Ray, caches on disk).
//!
//! - A `Config` travels as its `.g` text (the writer keeps names, tree, joints, shapes and
//!   every attribute) plus its exact state: each frame's relative pose and joint
//!   coordinates bit for bit (the text's poses are normalized again when read), and the
//!   meshes set from arrays (a loaded mesh travels as the path of its file, which must
//!   exist where the configuration is unpickled).
//! - A `KOMO` travels as its construction (timing, collisions, the configuration as
//!   given), the calls that shaped the problem in their order ([`KomoCall`], recorded
//!   when they were made), its decision vector and its count of noise draws: the
//!   rebuilt problem evaluates to the same numbers and solves to the same path.
//! - `SolverReturn` and `BSpline` as their fields.
//!
//! States are dicts of plain Python values (str, float, int, bool, lists) with a
//! `format` number; a state of another format, or one that does not fit, raises a
//! `RyError` that says what is wrong, never a panic.

use crate::errors::{guard, CoreError, RyError};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use ry_kin::transform::{pose_to_7, Pose};
use ry_kin::Scale;
use ry_optim::{ObjectiveType, StopReason};

/// The version of the state dicts; bumped when their meaning changes.
const FORMAT: u32 = 1;

/// One call that changed a KOMO problem's objectives or slices, with its arguments as
/// the core took them.
#[derive(Debug, Clone)]
pub(crate) enum KomoCall {
    /// `addObjective` (and `addQuaternionNorms`, which is one).
    Objective {
        times: Vec<f64>,
        feature: i32,
        frames: Vec<String>,
        ot: ObjectiveType,
        scale: Scale,
        target: Vec<f64>,
        order: i32,
    },
    /// `addControlObjective`.
    Control {
        times: Vec<f64>,
        order: usize,
        scale: f64,
        target: Vec<f64>,
        delta_from: i64,
        delta_to: i64,
    },
    /// `addModeSwitch` (the mode as its `SY` value).
    ModeSwitch {
        times: Vec<f64>,
        mode: i32,
        frames: Vec<String>,
        first_switch: bool,
    },
    /// `addRigidSwitch`.
    RigidSwitch {
        time: f64,
        frames: Vec<String>,
        no_jump_start: bool,
    },
    /// `addFrameDof` (the origin resolved to a world pose when the call was made).
    FrameDof {
        name: String,
        parent: Option<String>,
        joint_type: i32,
        stable: bool,
        origin: Option<[f64; 7]>,
    },
    /// `clearObjectives`.
    Clear,
    /// `updateRootObjects(C)`, with the configuration as it was then.
    UpdateRootObjects(Box<ry_kin::Config>),
}

/// How a KOMO problem was built: `(phases, slicesPerPhase, durationPerPhase, kOrder,
/// enableCollisions)`.
pub(crate) type KomoBuild = (f64, usize, f64, usize, bool);

fn bad_state(what: &str, message: impl std::fmt::Display) -> PyErr {
    RyError::new_err(format!("cannot unpickle {what}: {message}"))
}

fn field<'py>(state: &Bound<'py, PyAny>, key: &str, what: &str) -> PyResult<Bound<'py, PyAny>> {
    let dict = state.cast::<PyDict>().map_err(|_| {
        bad_state(
            what,
            format!("the state is a {}, not a dict", crate::conv::type_name(state)),
        )
    })?;
    dict.get_item(key)?
        .ok_or_else(|| bad_state(what, format!("the state has no '{key}'")))
}

fn extract<'py, T>(state: &Bound<'py, PyAny>, key: &str, what: &str) -> PyResult<T>
where
    T: for<'a> FromPyObject<'a, 'py>,
{
    field(state, key, what)?
        .extract::<T>()
        .map_err(|_| bad_state(what, format!("'{key}' has the wrong type")))
}

fn check_format(state: &Bound<'_, PyAny>, what: &str) -> PyResult<()> {
    let format: u32 = extract(state, "format", what)?;
    if format != FORMAT {
        return Err(bad_state(
            what,
            format!("state format {format}, this robotic_rs reads format {FORMAT}"),
        ));
    }
    Ok(())
}

fn new_state<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("format", FORMAT)?;
    Ok(d)
}

/// `(cls, (), state)`: pickle calls `cls()` and then `__setstate__(state)` (the class of
/// the object, so the Python subclasses `robotic_rs.Config` and `robotic_rs.KOMO` come
/// back as themselves).
pub(crate) fn reduce<'py>(
    obj: &Bound<'py, PyAny>,
    state: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyTuple>> {
    PyTuple::new(
        obj.py(),
        [
            obj.get_type().into_any(),
            PyTuple::empty(obj.py()).into_any(),
            state,
        ],
    )
}

// ---------------------------------------------------------------- Config

/// The state of a configuration (see the module doc).
pub(crate) fn config_state<'py>(py: Python<'py>, c: &ry_kin::Config) -> PyResult<Bound<'py, PyDict>> {
    let d = new_state(py)?;
    d.set_item("g", c.write())?;
    d.set_item("names", c.frame_names())?;
    let state = c.state();
    let rel: Vec<f64> = state.rel.iter().flat_map(pose_to_7).collect();
    d.set_item("rel", rel)?;
    d.set_item("q", state.q.clone())?;
    // The joints' default coordinates (the targets of control costs): the text's `q` is
    // the current state, which becomes the default of a configuration read from it.
    let q0: Vec<Vec<f64>> = c
        .frames()
        .iter()
        .map(|f| f.joint.as_ref().map(|j| j.q0.clone()).unwrap_or_default())
        .collect();
    d.set_item("q0", q0)?;
    let meshes = PyList::empty(py);
    for (i, f) in c.frames().iter().enumerate() {
        let Some(s) = &f.shape else { continue };
        let (Some(m), None) = (&s.mesh, &s.mesh_file) else {
            continue;
        };
        let v: Vec<f64> = m.vertices.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
        let t: Vec<u32> = m.triangles.iter().flatten().copied().collect();
        let colors: Option<Vec<f32>> = m.colors.as_ref().map(|c| c.iter().flatten().copied().collect());
        meshes.append((i, v, t, colors))?;
    }
    d.set_item("meshes", meshes)?;
    Ok(d)
}

/// A mesh set from arrays: `(frame index, vertices V·3, triangles T·3, colors V·3)`.
type PickledMesh = (usize, Vec<f64>, Vec<u32>, Option<Vec<f32>>);

fn pose_exact(v: &[f64]) -> Pose {
    // The stored unit quaternion as it was: normalizing again could move its last bits.
    Isometry3::from_parts(
        Translation3::new(v[0], v[1], v[2]),
        UnitQuaternion::new_unchecked(Quaternion::new(v[3], v[4], v[5], v[6])),
    )
}

/// Rebuilds a configuration from [`config_state`].
pub(crate) fn config_from_state(state: &Bound<'_, PyAny>) -> PyResult<ry_kin::Config> {
    const WHAT: &str = "Config";
    check_format(state, WHAT)?;
    let text: String = extract(state, "g", WHAT)?;
    let names: Vec<String> = extract(state, "names", WHAT)?;
    let rel: Vec<f64> = extract(state, "rel", WHAT)?;
    let q: Vec<Vec<f64>> = extract(state, "q", WHAT)?;
    let q0: Vec<Vec<f64>> = extract(state, "q0", WHAT)?;
    let meshes: Vec<PickledMesh> = extract(state, "meshes", WHAT)?;
    let mut c = ry_kin::Config::new();
    guard(|| Ok(c.add_str(&text, None, "")?))?;
    c.warnings.clear();
    if c.frame_names() != names {
        return Err(bad_state(
            WHAT,
            format!(
                "its .g text gives {} frames that differ from the {} frames pickled",
                c.frame_count(),
                names.len()
            ),
        ));
    }
    if rel.len() != 7 * names.len() {
        return Err(bad_state(
            WHAT,
            format!("'rel' has {} numbers for {} frames", rel.len(), names.len()),
        ));
    }
    let poses: Vec<Pose> = rel.chunks_exact(7).map(pose_exact).collect();
    guard(|| Ok(c.restore_state(&poses, &q)?))?;
    if q0.len() != names.len() {
        return Err(bad_state(
            WHAT,
            format!("'q0' has {} entries for {} frames", q0.len(), names.len()),
        ));
    }
    for (i, q0) in q0.into_iter().enumerate() {
        let frame = guard(|| Ok(c.frame_mut(ry_kin::FrameId(i))?))?;
        match frame.joint.as_mut() {
            Some(j) if j.q0.len() == q0.len() && q0.iter().all(|v| v.is_finite()) => j.q0 = q0,
            None if q0.is_empty() => {}
            _ => {
                return Err(bad_state(
                    WHAT,
                    format!("the default coordinates of frame {i} do not fit its joint"),
                ))
            }
        }
    }
    for (i, v, t, colors) in meshes {
        let nv = v.len() / 3;
        if v.len() % 3 != 0 || t.len() % 3 != 0 || t.iter().any(|&k| k as usize >= nv) {
            return Err(bad_state(
                WHAT,
                format!("the mesh of frame {i} has inconsistent arrays"),
            ));
        }
        let mesh = ry_kin::MeshData {
            vertices: v
                .chunks_exact(3)
                .map(|p| nalgebra::Point3::new(p[0], p[1], p[2]))
                .collect(),
            triangles: t.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect(),
            colors: colors.map(|c| c.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect()),
        };
        let frame = guard(|| Ok(c.frame_mut(ry_kin::FrameId(i))?))?;
        let Some(shape) = frame.shape.as_mut() else {
            return Err(bad_state(WHAT, format!("frame {i} has a mesh but no shape")));
        };
        shape.mesh = Some(std::sync::Arc::new(mesh));
    }
    c.state_changed();
    Ok(c)
}

// ---------------------------------------------------------------- KOMO

fn scale_state<'py>(py: Python<'py>, s: &Scale) -> PyResult<Bound<'py, PyAny>> {
    Ok(match s {
        Scale::None => ("none",).into_pyobject(py)?.into_any(),
        Scale::Scalar(v) => ("scalar", *v).into_pyobject(py)?.into_any(),
        Scale::Vector(v) => ("vector", v.clone()).into_pyobject(py)?.into_any(),
        Scale::Matrix { rows, data } => ("matrix", *rows, data.clone()).into_pyobject(py)?.into_any(),
    })
}

fn scale_from_state(s: &Bound<'_, PyAny>) -> PyResult<Scale> {
    let bad = || {
        bad_state(
            "KOMO",
            "an objective's scale is not one of none, scalar, vector, matrix",
        )
    };
    let kind: String = s.get_item(0).and_then(|k| k.extract()).map_err(|_| bad())?;
    Ok(match kind.as_str() {
        "none" => Scale::None,
        "scalar" => Scale::Scalar(s.get_item(1)?.extract().map_err(|_| bad())?),
        "vector" => Scale::Vector(s.get_item(1)?.extract().map_err(|_| bad())?),
        "matrix" => Scale::Matrix {
            rows: s.get_item(1)?.extract().map_err(|_| bad())?,
            data: s.get_item(2)?.extract().map_err(|_| bad())?,
        },
        _ => return Err(bad()),
    })
}

fn call_state<'py>(py: Python<'py>, call: &KomoCall) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    match call {
        KomoCall::Objective {
            times,
            feature,
            frames,
            ot,
            scale,
            target,
            order,
        } => {
            d.set_item("call", "addObjective")?;
            d.set_item("times", times.clone())?;
            d.set_item("feature", *feature)?;
            d.set_item("frames", frames.clone())?;
            d.set_item("type", ot.value())?;
            d.set_item("scale", scale_state(py, scale)?)?;
            d.set_item("target", target.clone())?;
            d.set_item("order", *order)?;
        }
        KomoCall::Control {
            times,
            order,
            scale,
            target,
            delta_from,
            delta_to,
        } => {
            d.set_item("call", "addControlObjective")?;
            d.set_item("times", times.clone())?;
            d.set_item("order", *order)?;
            d.set_item("scale", *scale)?;
            d.set_item("target", target.clone())?;
            d.set_item("deltaFromSlice", *delta_from)?;
            d.set_item("deltaToSlice", *delta_to)?;
        }
        KomoCall::ModeSwitch {
            times,
            mode,
            frames,
            first_switch,
        } => {
            d.set_item("call", "addModeSwitch")?;
            d.set_item("times", times.clone())?;
            d.set_item("newMode", *mode)?;
            d.set_item("frames", frames.clone())?;
            d.set_item("firstSwitch", *first_switch)?;
        }
        KomoCall::RigidSwitch {
            time,
            frames,
            no_jump_start,
        } => {
            d.set_item("call", "addRigidSwitch")?;
            d.set_item("times", *time)?;
            d.set_item("frames", frames.clone())?;
            d.set_item("noJumpStart", *no_jump_start)?;
        }
        KomoCall::FrameDof {
            name,
            parent,
            joint_type,
            stable,
            origin,
        } => {
            d.set_item("call", "addFrameDof")?;
            d.set_item("name", name)?;
            d.set_item("parent", parent.clone())?;
            d.set_item("jointType", *joint_type)?;
            d.set_item("stable", *stable)?;
            d.set_item("origin", origin.map(|o| o.to_vec()))?;
        }
        KomoCall::Clear => d.set_item("call", "clearObjectives")?,
        KomoCall::UpdateRootObjects(c) => {
            d.set_item("call", "updateRootObjects")?;
            d.set_item("config", config_state(py, c)?)?;
        }
    }
    Ok(d)
}

fn call_from_state(d: &Bound<'_, PyAny>) -> PyResult<KomoCall> {
    const WHAT: &str = "KOMO";
    let name: String = extract(d, "call", WHAT)?;
    Ok(match name.as_str() {
        "addObjective" => {
            let value: i64 = extract(d, "type", WHAT)?;
            KomoCall::Objective {
                times: extract(d, "times", WHAT)?,
                feature: extract(d, "feature", WHAT)?,
                frames: extract(d, "frames", WHAT)?,
                ot: ObjectiveType::try_from(value)
                    .map_err(|v| bad_state(WHAT, format!("unknown objective type {v}")))?,
                scale: scale_from_state(&field(d, "scale", WHAT)?)?,
                target: extract(d, "target", WHAT)?,
                order: extract(d, "order", WHAT)?,
            }
        }
        "addControlObjective" => KomoCall::Control {
            times: extract(d, "times", WHAT)?,
            order: extract(d, "order", WHAT)?,
            scale: extract(d, "scale", WHAT)?,
            target: extract(d, "target", WHAT)?,
            delta_from: extract(d, "deltaFromSlice", WHAT)?,
            delta_to: extract(d, "deltaToSlice", WHAT)?,
        },
        "addModeSwitch" => KomoCall::ModeSwitch {
            times: extract(d, "times", WHAT)?,
            mode: extract(d, "newMode", WHAT)?,
            frames: extract(d, "frames", WHAT)?,
            first_switch: extract(d, "firstSwitch", WHAT)?,
        },
        "addRigidSwitch" => KomoCall::RigidSwitch {
            time: extract(d, "times", WHAT)?,
            frames: extract(d, "frames", WHAT)?,
            no_jump_start: extract(d, "noJumpStart", WHAT)?,
        },
        "addFrameDof" => {
            let origin: Option<Vec<f64>> = extract(d, "origin", WHAT)?;
            let origin = match origin {
                None => None,
                Some(o) => Some(
                    <[f64; 7]>::try_from(o.as_slice())
                        .map_err(|_| bad_state(WHAT, "an addFrameDof origin is not 7 numbers"))?,
                ),
            };
            KomoCall::FrameDof {
                name: extract(d, "name", WHAT)?,
                parent: extract(d, "parent", WHAT)?,
                joint_type: extract(d, "jointType", WHAT)?,
                stable: extract(d, "stable", WHAT)?,
                origin,
            }
        }
        "clearObjectives" => KomoCall::Clear,
        "updateRootObjects" => {
            KomoCall::UpdateRootObjects(Box::new(config_from_state(&field(d, "config", WHAT)?)?))
        }
        other => return Err(bad_state(WHAT, format!("unknown recorded call '{other}'"))),
    })
}

/// Replays one recorded call on a problem (what the binding's method did).
pub(crate) fn apply_call(k: &mut ry_komo::Komo, call: &KomoCall) -> Result<(), CoreError> {
    match call {
        KomoCall::Objective {
            times,
            feature,
            frames,
            ot,
            scale,
            target,
            order,
        } => {
            let symbol = ry_kin::FeatureSymbol::try_from(*feature)
                .map_err(|v| CoreError::Runtime(format!("unknown feature symbol {v}")))?;
            // A negative order is robotic's "the feature's own".
            let order = usize::try_from(*order).ok();
            k.add_objective(times, symbol, frames, *ot, scale.clone(), target.clone(), order)?;
        }
        KomoCall::Control {
            times,
            order,
            scale,
            target,
            delta_from,
            delta_to,
        } => {
            k.add_control_objective(times, *order, *scale, target.clone(), *delta_from, *delta_to)?;
        }
        KomoCall::ModeSwitch {
            times,
            mode,
            frames,
            first_switch,
        } => {
            let mode = ry_komo::SwitchMode::try_from(*mode)?;
            k.add_mode_switch(times, mode, frames, *first_switch)?;
        }
        KomoCall::RigidSwitch {
            time,
            frames,
            no_jump_start,
        } => {
            k.add_rigid_switch(*time, frames, *no_jump_start)?;
        }
        KomoCall::FrameDof {
            name,
            parent,
            joint_type,
            stable,
            origin,
        } => {
            let kind = ry_kin::JointType::try_from(*joint_type)
                .map_err(|v| CoreError::Runtime(format!("addFrameDof: unknown joint type {v}")))?;
            let origin = origin.as_ref().map(|o| pose_exact(o));
            k.add_frame_dof(name, parent.as_deref(), Some(kind), *stable, origin)?;
        }
        KomoCall::Clear => k.clear_objectives(),
        KomoCall::UpdateRootObjects(c) => {
            let mut c = (**c).clone();
            k.update_root_objects(&mut c)?;
        }
    }
    Ok(())
}

/// A rebuildable KOMO problem.
pub(crate) struct KomoProblem {
    pub(crate) build: KomoBuild,
    /// The configuration as given to the constructor.
    pub(crate) config: ry_kin::Config,
    pub(crate) calls: Vec<KomoCall>,
    /// The decision vector.
    pub(crate) x: Vec<f64>,
    /// The count of initialization noise draws.
    pub(crate) draws: u64,
    /// Whether the problem had been evaluated (its report then lists the errors).
    pub(crate) evaluated: bool,
}

/// What a KOMO is made of, for [`komo_state`] and back.
pub(crate) struct KomoParts {
    /// Timing given by `setTiming` (kept for a later `setConfig`).
    pub(crate) pending_timing: Option<(f64, usize, f64, usize)>,
    /// A configuration given by `setConfig` before any timing, and its collision flag.
    pub(crate) pending_config: Option<(ry_kin::Config, bool)>,
    pub(crate) problem: Option<KomoProblem>,
}

/// The state of a KOMO (see the module doc).
pub(crate) fn komo_state<'py>(
    py: Python<'py>,
    pending_timing: Option<(f64, usize, f64, usize)>,
    pending_config: Option<(&ry_kin::Config, bool)>,
    problem: Option<(KomoBuild, &ry_kin::Config, &ry_komo::Komo, &[KomoCall])>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = new_state(py)?;
    d.set_item("setTiming", pending_timing)?;
    match pending_config {
        Some((c, collisions)) => d.set_item("setConfig", (config_state(py, c)?, collisions))?,
        None => d.set_item("setConfig", py.None())?,
    }
    if let Some((build, config, k, calls)) = problem {
        d.set_item("build", build)?;
        d.set_item("config", config_state(py, config)?)?;
        let list = PyList::empty(py);
        for c in calls {
            list.append(call_state(py, c)?)?;
        }
        d.set_item("calls", list)?;
        d.set_item("x", k.x())?;
        d.set_item("initDraws", k.init_draws())?;
        d.set_item("evaluated", k.nlp_evaluated())?;
    } else {
        d.set_item("build", py.None())?;
    }
    Ok(d)
}

/// Reads [`komo_state`] back.
pub(crate) fn komo_parts(state: &Bound<'_, PyAny>) -> PyResult<KomoParts> {
    const WHAT: &str = "KOMO";
    check_format(state, WHAT)?;
    let pending_timing: Option<(f64, usize, f64, usize)> = extract(state, "setTiming", WHAT)?;
    let pending = field(state, "setConfig", WHAT)?;
    let pending_config = if pending.is_none() {
        None
    } else {
        let collisions: bool = pending
            .get_item(1)
            .and_then(|c| c.extract())
            .map_err(|_| bad_state(WHAT, "'setConfig' is not (config, enableCollisions)"))?;
        Some((config_from_state(&pending.get_item(0)?)?, collisions))
    };
    let build: Option<KomoBuild> = extract(state, "build", WHAT)?;
    let Some(build) = build else {
        return Ok(KomoParts {
            pending_timing,
            pending_config,
            problem: None,
        });
    };
    let config = config_from_state(&field(state, "config", WHAT)?)?;
    let calls = field(state, "calls", WHAT)?
        .try_iter()?
        .map(|c| call_from_state(&c?))
        .collect::<PyResult<Vec<_>>>()?;
    let x: Vec<f64> = extract(state, "x", WHAT)?;
    let draws: u64 = extract(state, "initDraws", WHAT)?;
    let evaluated: bool = extract(state, "evaluated", WHAT)?;
    Ok(KomoParts {
        pending_timing,
        pending_config,
        problem: Some(KomoProblem {
            build,
            config,
            calls,
            x,
            draws,
            evaluated,
        }),
    })
}

/// Builds a [`KomoProblem`]: construction, the calls in order, then the decision vector
/// and the draw count.
pub(crate) fn rebuild_komo(p: &KomoProblem) -> PyResult<ry_komo::Komo> {
    let (phases, slices, duration, k_order, collisions) = p.build;
    guard(|| {
        let mut k = ry_komo::Komo::new(&p.config, phases, slices, k_order, collisions, duration)?;
        for c in &p.calls {
            apply_call(&mut k, c)?;
        }
        k.warnings.clear();
        k.set_x(&p.x)?;
        k.set_init_draws(p.draws);
        k.set_nlp_evaluated(p.evaluated);
        Ok(k)
    })
    .map_err(|e| bad_state("KOMO", e))
}

// ---------------------------------------------------------------- SolverReturn, BSpline

/// Every stop reason, for its name in a pickled `SolverReturn`.
const STOP_REASONS: [StopReason; 11] = [
    StopReason::Converged,
    StopReason::TinySteps,
    StopReason::SmallImprovement,
    StopReason::LineSearchFailed,
    StopReason::LocallyInfeasible,
    StopReason::Stalled,
    StopReason::MaxEvals,
    StopReason::MaxIterations,
    StopReason::MaxOuters,
    StopReason::QpFailed,
    StopReason::Trivial,
];

/// The state of a solver result.
pub(crate) fn solver_return_state<'py>(
    py: Python<'py>,
    r: &ry_optim::SolverReturn,
    shape: Option<(usize, usize)>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = new_state(py)?;
    d.set_item("x", r.x.clone())?;
    // `x` as rows × cols (a path finder's path) or a vector.
    d.set_item("shape", shape)?;
    d.set_item("dual", r.dual.clone())?;
    d.set_item("f", r.f)?;
    d.set_item("sos", r.sos)?;
    d.set_item("eq", r.eq)?;
    d.set_item("ineq", r.ineq)?;
    d.set_item("feasible", r.feasible)?;
    d.set_item("done", r.done)?;
    d.set_item("evals", r.evals)?;
    d.set_item("time", r.time_secs)?;
    d.set_item("iterations", r.iterations)?;
    d.set_item("stopReason", format!("{:?}", r.stop_reason))?;
    Ok(d)
}

/// Rebuilds a solver result and the shape of its `x` from [`solver_return_state`].
pub(crate) fn solver_return_from_state(
    state: &Bound<'_, PyAny>,
) -> PyResult<(ry_optim::SolverReturn, Option<(usize, usize)>)> {
    const WHAT: &str = "SolverReturn";
    check_format(state, WHAT)?;
    let reason: String = extract(state, "stopReason", WHAT)?;
    let stop_reason = STOP_REASONS
        .into_iter()
        .find(|r| format!("{r:?}") == reason)
        .ok_or_else(|| bad_state(WHAT, format!("unknown stop reason '{reason}'")))?;
    let x: Vec<f64> = extract(state, "x", WHAT)?;
    let shape: Option<(usize, usize)> = extract(state, "shape", WHAT)?;
    if let Some((r, c)) = shape {
        if r.checked_mul(c) != Some(x.len()) {
            return Err(bad_state(
                WHAT,
                format!("x has {} numbers, not {r} × {c}", x.len()),
            ));
        }
    }
    let inner = ry_optim::SolverReturn {
        x,
        dual: extract(state, "dual", WHAT)?,
        f: extract(state, "f", WHAT)?,
        sos: extract(state, "sos", WHAT)?,
        eq: extract(state, "eq", WHAT)?,
        ineq: extract(state, "ineq", WHAT)?,
        feasible: extract(state, "feasible", WHAT)?,
        done: extract(state, "done", WHAT)?,
        evals: extract(state, "evals", WHAT)?,
        time_secs: extract(state, "time", WHAT)?,
        iterations: extract(state, "iterations", WHAT)?,
        stop_reason,
    };
    Ok((inner, shape))
}

/// The state of a spline.
pub(crate) fn bspline_state<'py>(py: Python<'py>, b: &ry_sim::BSpline) -> PyResult<Bound<'py, PyDict>> {
    let d = new_state(py)?;
    d.set_item("degree", b.degree())?;
    d.set_item("knots", b.knots().to_vec())?;
    d.set_item("ctrlPoints", b.ctrl_points().to_vec())?;
    d.set_item("dim", b.dim())?;
    Ok(d)
}

/// Rebuilds a spline from [`bspline_state`].
pub(crate) fn bspline_from_state(state: &Bound<'_, PyAny>) -> PyResult<ry_sim::BSpline> {
    const WHAT: &str = "BSpline";
    check_format(state, WHAT)?;
    ry_sim::BSpline::from_parts(
        extract(state, "degree", WHAT)?,
        extract(state, "knots", WHAT)?,
        extract(state, "ctrlPoints", WHAT)?,
        extract(state, "dim", WHAT)?,
    )
    .map_err(|e| bad_state(WHAT, e))
}

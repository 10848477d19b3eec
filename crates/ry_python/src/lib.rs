//! `robotic_rs._native`: the PyO3 binding of robotic-rs.
//!
//! A thin layer, one file per Python class or function (pinocchio's `expose-*.cpp`
//! layout), plus the conversions (`conv`) and the exception tree with the map of every
//! core error onto it and the one way warnings go out (`errors`). The classes of the
//! Python package that calls return are handed over by the package (`python_types`): the
//! native module never imports the package. Algorithms live in the core crates.
//!
//! | Python name | file |
//! |---|---|
//! | `Config` | `config.rs` |
//! | `Frame` | `frame.rs` |
//! | `KOMO` | `komo.rs` |
//! | `NLP` | `nlp.rs` |
//! | `NLP_Factory` | `nlp_factory.rs` |
//! | `NLP_Solver` | `nlp_solver.rs` |
//! | the calls `NLP` and `NLP_Factory` share (`report`, `eval_scalar`, ...) | `nlp_tools.rs` |
//! | `NotImplementedError` for robotic's members not implemented (`Frame.__getattr__`) | `not_implemented.rs` |
//! | `SolverReturn` | `solver_return.rs` |
//! | `Quaternion` | `quaternion.rs` |
//! | `_read_params_file` | `params.rs` |
//! | `_set_rai_path` | `rai_path.rs` |
//! | `rnd_seed`, `rnd_seed_random` | `rnd_seed.rs` |
//! | `RRT_PathFinder` | `rrt_path_finder.rs` |
//! | `solveKOMOsParallel` | `solve_komos_parallel.rs` |
//! | `CameraView` | `camera_view.rs` |
//! | `_Renderer` | `renderer.rs` |
//! | `_view_signature`, `_view_frames`, `_view_rel_poses`, `_view_mesh` | `view.rs` |
//! | `BSpline` | `bspline.rs` |
//! | `SimulationState` | `simulation_state.rs` |
//! | `_Simulation` | `simulation.rs` |
//! | `_BotSim` | `bot_sim.rs` |
//! | pickling of `Config`, `KOMO`, `SolverReturn`, `BSpline` (`__reduce__` states) | `pickle.rs` |
//! | `RyError`, `FrameNotFoundError`, `ParseError`, `SolverError` | `errors.rs` |
//! | `_register_python_types` | `python_types.rs` |
//! | `_enum_tables` (the members of `ST`, `JT`, `FS`, `OT`, `OptMethod`, `SY`, `ControlMode`) | `enums.rs` |

#![allow(non_snake_case, reason = "Python names are robotic's camelCase exactly")]

mod bot_sim;
mod bspline;
mod camera_view;
mod config;
mod conv;
mod enums;
mod errors;
mod frame;
mod komo;
mod nlp;
mod nlp_factory;
mod nlp_solver;
mod nlp_tools;
mod not_implemented;
mod params;
mod pickle;
mod python_types;
mod quaternion;
mod rai_path;
mod renderer;
mod rnd_seed;
mod rrt_path_finder;
mod signals;
mod simulation;
mod simulation_state;
mod solve_komos_parallel;
mod solver_return;
mod view;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<config::PyConfig>()?;
    m.add_class::<frame::PyFrame>()?;
    m.add_class::<komo::PyKomo>()?;
    m.add_class::<nlp::PyNlp>()?;
    m.add_class::<nlp_factory::PyNlpFactory>()?;
    m.add_class::<nlp_solver::PyNlpSolver>()?;
    m.add_class::<solver_return::PySolverReturn>()?;
    m.add_class::<quaternion::PyQuaternion>()?;
    m.add_function(wrap_pyfunction!(params::_read_params_file, m)?)?;
    m.add_function(wrap_pyfunction!(rai_path::_set_rai_path, m)?)?;
    m.add_function(wrap_pyfunction!(rnd_seed::rnd_seed, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::_describe_physics, m)?)?;
    m.add_function(wrap_pyfunction!(solve_komos_parallel::solveKOMOsParallel, m)?)?;
    m.add_function(wrap_pyfunction!(rnd_seed::rnd_seed_random, m)?)?;
    m.add_class::<camera_view::PyCameraView>()?;
    m.add_class::<renderer::PyRenderer>()?;
    m.add_function(wrap_pyfunction!(view::_view_signature, m)?)?;
    m.add_function(wrap_pyfunction!(view::_view_frames, m)?)?;
    m.add_function(wrap_pyfunction!(view::_view_rel_poses, m)?)?;
    m.add_function(wrap_pyfunction!(view::_view_mesh, m)?)?;
    m.add("_SEGMENTATION_BACKGROUND", view::SEGMENTATION_BACKGROUND)?;
    m.add_class::<bspline::PyBSpline>()?;
    m.add_class::<simulation_state::PySimulationState>()?;
    m.add_class::<simulation::PySimulation>()?;
    m.add_class::<bot_sim::PyBotSim>()?;
    m.add_class::<rrt_path_finder::PyRrtPathFinder>()?;
    m.add_function(wrap_pyfunction!(python_types::_register_python_types, m)?)?;
    m.add_function(wrap_pyfunction!(enums::_enum_tables, m)?)?;
    errors::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

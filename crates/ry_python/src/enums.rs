//! `_enum_tables`: the member names and values of `ry.ST`, `JT`, `FS`, `OT`, `OptMethod`,
//! `SY` and `ControlMode`, taken from the core crates' enums, from which
//! `robotic_rs._enums` builds the Python enums (so the values exist once, in Rust).
//! `ArgWord` and `SimulationEngine` have no counterpart in the core: they are defined in
//! `_enums.py` alone.

use pyo3::prelude::*;
use ry_geo::ShapeKind;
use ry_kin::features::FS_NAMES;
use ry_kin::JointType;
use ry_optim::{Method, ObjectiveType};

/// One enum's members as `(name, value)` in definition order; a value listed twice is an
/// alias of its first name.
type Members = Vec<(String, i64)>;

/// `[(enum name, members)]` for every enum the core defines (see the module doc).
#[pyfunction]
pub(crate) fn _enum_tables() -> Vec<(&'static str, Members)> {
    vec![
        ("ST", shape_types()),
        ("JT", joint_types()),
        (
            "FS",
            FS_NAMES
                .iter()
                .map(|&(name, symbol)| (name.to_owned(), symbol as i64))
                .collect(),
        ),
        (
            "OT",
            ObjectiveType::ALL
                .iter()
                .map(|t| (t.name().to_owned(), t.value()))
                .collect(),
        ),
        ("OptMethod", methods()),
        (
            "SY",
            ry_komo::SY_NAMES
                .iter()
                .map(|&(value, name)| (name.to_owned(), i64::from(value)))
                .collect(),
        ),
        (
            "ControlMode",
            ry_sim::ControlMode::ALL
                .iter()
                .map(|m| (m.name().to_owned(), i64::from(m.value())))
                .collect(),
        ),
    ]
}

/// `ST`: `none` (−1, a frame without a shape) and every [`ShapeKind`] but `tensor` (14)
/// and `lines` (15), which robotic's `ST` does not name (`getShapeType` returns those as
/// integers, as robotic's prints them as `ST.???`).
fn shape_types() -> Members {
    std::iter::once(("none".to_owned(), -1))
        .chain(
            ShapeKind::ALL
                .iter()
                .filter(|k| !matches!(k, ShapeKind::Tensor | ShapeKind::Lines))
                .map(|k| (k.name().to_owned(), i64::from(k.value()))),
        )
        .collect()
}

/// `JT`: the joint types, `generic` for 19 (a generic joint's own name is its code),
/// without `circleZ` (8), which robotic's Python API does not name; in robotic's
/// `__members__` order (by value, but `hinge` right after `hingeZ`).
fn joint_types() -> Members {
    const ROBOTIC_ORDER: [i32; 21] = [
        0, 1, 2, 3, 7, 4, 5, 6, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
    ];
    ROBOTIC_ORDER
        .into_iter()
        .filter_map(|v| match JointType::try_from(v) {
            Ok(JointType::CircleZ) => None,
            Ok(t) => Some((t.name(), i64::from(v))),
            Err(19) => Some(("generic".to_owned(), 19)),
            Err(_) => None,
        })
        .collect()
}

/// `OptMethod`: RAI's methods (robotic-rs's own SQP variants are options, not members).
fn methods() -> Members {
    Method::ALL
        .iter()
        .filter(|m| !matches!(m, Method::Sqp | Method::AugmentedLagSqp))
        .map(|m| (m.name().to_owned(), m.value()))
        .collect()
}

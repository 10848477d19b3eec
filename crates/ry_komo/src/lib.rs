//! `ry_komo`: KOMO path optimization (being written).

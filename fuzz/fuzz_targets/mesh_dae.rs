//! Any bytes as a Dae mesh: a mesh that validates, or a parse error; never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(mesh) = ry_geo::parse_mesh(data, ry_geo::MeshFormat::Dae) {
        assert!(mesh.validate().is_ok());
    }
});

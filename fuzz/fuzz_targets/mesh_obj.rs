//! Any bytes as a Obj mesh: a mesh that validates, or a parse error; never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(mesh) = ry_geo::parse_mesh(data, ry_geo::MeshFormat::Obj) {
        assert!(mesh.validate().is_ok());
    }
});

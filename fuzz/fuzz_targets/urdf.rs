//! Any text as URDF: a graph that loads into a configuration, or an error; never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(graph) = ry_kin::urdf::read_urdf_str(text, None, &ry_kin::urdf::UrdfOptions::default()) {
        let mut config = ry_kin::Config::new();
        let _ = ry_kin::add_graph(&mut config, &graph, "");
    }
});

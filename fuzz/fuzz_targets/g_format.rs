//! Any text as a `.g` file: parsed and read (directives, includes relative to the working
//! directory); what parses must write back to text that parses again.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(graph) = ry_graph::parse_str(text, None) {
        let written = ry_graph::write_graph(&graph);
        assert!(ry_graph::parse_str(&written, None).is_ok(), "{written}");
    }
    if let Ok(graph) = ry_graph::read_str(text, None) {
        let mut config = ry_kin::Config::new();
        let _ = ry_kin::add_graph(&mut config, &graph, "");
    }
});

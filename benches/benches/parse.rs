//! Parsing `models/scenarios/pandaSingle.g`: the `.g` graph alone, and the full load into
//! a configuration (`Config::add_file`, RAI's `C.addFile`).

#![allow(
    clippy::expect_used,
    reason = "a benchmark whose fixed set-up fails cannot run"
)]

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;

fn parse(c: &mut Criterion) {
    let path = ry_bench::panda_single_path();
    let mut g = c.benchmark_group("parse");
    g.bench_function("read_file pandaSingle.g", |b| {
        b.iter(|| ry_graph::read_file(black_box(&path)).expect("pandaSingle.g parses"));
    });
    g.bench_function("Config::add_file pandaSingle.g", |b| {
        b.iter(|| {
            let mut cfg = ry_kin::Config::new();
            cfg.add_file(black_box(&path), "").expect("pandaSingle.g loads");
            cfg
        });
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(500));
    targets = parse
}
criterion_main!(benches);

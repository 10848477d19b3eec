//! The CPU renderer: a 640 × 360 RGB-D image of pandaSingle from `cameraTop` (target
//! under 20 ms on 2 cores), with every core and with one thread, and the same after a
//! joint change (tessellations cached, poses new).

#![allow(
    clippy::expect_used,
    reason = "a benchmark whose fixed set-up fails cannot run"
)]

use criterion::{criterion_group, criterion_main, Criterion};
use ry_render::{Camera, RenderOptions, Renderer};
use std::hint::black_box;

fn render(c: &mut Criterion) {
    let mut cfg = ry_bench::panda_single().expect("pandaSingle.g loads");
    cfg.ensure_kinematics();
    let cam_id = cfg.find("cameraTop").expect("cameraTop frame");
    let camera = Camera::from_frame(&cfg, cam_id).expect("cameraTop intrinsics");
    assert_eq!((camera.width, camera.height), (640, 360));
    let mut g = c.benchmark_group("render pandaSingle cameraTop 640x360");
    let mut renderer = Renderer::new();
    for (name, threads) in [("all cores", 0), ("1 thread", 1)] {
        let options = RenderOptions {
            threads,
            ..RenderOptions::camera(true)
        };
        g.bench_function(format!("rgb + depth + segmentation, {name}"), |b| {
            b.iter(|| black_box(renderer.render(black_box(&cfg), &camera, &options)));
        });
    }
    let qs = ry_bench::random_panda_qs(50, 3);
    let mut k = 0;
    let options = RenderOptions::camera(true);
    g.bench_function("set_joint_state + FK + render, all cores", |b| {
        b.iter(|| {
            k = (k + 1) % qs.len();
            cfg.set_joint_state(&qs[k]).expect("7 joints");
            cfg.ensure_kinematics();
            black_box(renderer.render(&cfg, &camera, &options))
        });
    });
    g.bench_function("viewer image (transparent blended, markers), all cores", |b| {
        let options = RenderOptions::viewer();
        b.iter(|| black_box(renderer.render(&cfg, &camera, &options)));
    });
    g.finish();
}

criterion_group!(benches, render);
criterion_main!(benches);

//! Full collision evaluations: `compute_proxies(0.0)` followed by the accumulatedCollisions
//! feature (FS 27, value and Jacobian), on pandaSingle and on pandaSingle with 200 free
//! objects. Each iteration first sets the next of a cycle of seeded arm states, so the
//! kinematics and the proxies are recomputed every time.

#![allow(
    clippy::expect_used,
    reason = "a benchmark whose fixed set-up fails cannot run"
)]

use criterion::{criterion_group, criterion_main, Criterion};
use ry_kin::features::{eval, make_feature};
use ry_kin::{Config, FeatureSymbol, Scale};
use std::hint::black_box;
use std::time::Duration;

/// Full joint vectors: the scene's own state with the 7 arm joints from the cycle.
fn states(cfg: &Config, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let home = cfg.joint_state();
    ry_bench::random_panda_qs(count, seed)
        .into_iter()
        .map(|arm| {
            let mut q = home.clone();
            q[..7].copy_from_slice(&arm);
            q
        })
        .collect()
}

fn bench_scene(c: &mut Criterion, name: &str, mut cfg: Config, with_home: bool) {
    let acc = make_feature(FeatureSymbol::AccumulatedCollisions, Vec::new()).expect("accumulatedCollisions");
    let mut g = c.benchmark_group(name);
    if with_home {
        // At home: the state never changes, so only the narrow phase and the feature run.
        g.bench_function("home: compute_proxies + accumulatedCollisions", |b| {
            b.iter(|| {
                cfg.compute_proxies(black_box(0.0)).expect("proxies");
                eval(&mut cfg, acc.as_ref(), &[], &Scale::None).expect("accumulatedCollisions evaluates")
            });
        });
    }
    let qs = states(&cfg, 200, 4);
    let mut k = 0;
    let mut total = 0.0;
    let mut proxies = 0;
    for q in &qs {
        cfg.set_joint_state(q).expect("state");
        cfg.compute_proxies(0.0).expect("proxies");
        proxies += cfg.proxies().len();
        total += eval(&mut cfg, acc.as_ref(), &[], &Scale::None)
            .expect("feature")
            .y[0];
    }
    eprintln!(
        "{name}: {} frames, joint dim {}, {} collidable shapes; over the 200 states: mean proxies {:.1}, mean accumulatedCollisions {:.4}",
        cfg.frame_count(),
        cfg.joint_dim(),
        cfg.frames().iter().filter(|f| f.shape.as_ref().is_some_and(|s| s.contact != 0)).count(),
        proxies as f64 / qs.len() as f64,
        total / qs.len() as f64
    );
    g.bench_function("random q: FK + compute_proxies + accumulatedCollisions", |b| {
        b.iter(|| {
            k = (k + 1) % qs.len();
            cfg.set_joint_state(black_box(&qs[k])).expect("state");
            cfg.compute_proxies(black_box(0.0)).expect("proxies");
            eval(&mut cfg, acc.as_ref(), &[], &Scale::None).expect("accumulatedCollisions evaluates")
        });
    });
    g.finish();
}

fn collisions(c: &mut Criterion) {
    bench_scene(
        c,
        "pandaSingle",
        ry_bench::panda_single().expect("pandaSingle.g loads"),
        true,
    );
    bench_scene(
        c,
        "pandaSingle + 200 free objects",
        ry_bench::with_free_objects(200, 7).expect("scene"),
        true,
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(500));
    targets = collisions
}
criterion_main!(benches);

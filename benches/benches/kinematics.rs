//! Forward kinematics, Jacobians and features of the Panda, over a fixed cycle of 200
//! seeded random joint vectors (each iteration sets the next one, so nothing is cached).

#![allow(
    clippy::expect_used,
    reason = "a benchmark whose fixed set-up fails cannot run"
)]

use criterion::{criterion_group, criterion_main, Criterion};
use ry_kin::features::{eval, make_feature};
use ry_kin::{Config, FeatureSymbol, FrameId, Scale};
use std::hint::black_box;
use std::time::Duration;

struct Cycle {
    qs: Vec<Vec<f64>>,
    k: usize,
}

impl Cycle {
    fn new(seed: u64) -> Cycle {
        Cycle {
            qs: ry_bench::random_panda_qs(200, seed),
            k: 0,
        }
    }
    fn next(&mut self) -> &[f64] {
        self.k = (self.k + 1) % self.qs.len();
        &self.qs[self.k]
    }
}

fn set(c: &mut Config, q: &[f64]) {
    c.set_joint_state(black_box(q)).expect("7 arm joints");
}

fn panda_fk(c: &mut Criterion) {
    let mut cfg = ry_bench::panda().expect("panda.g loads");
    assert_eq!(cfg.joint_dim(), 7, "panda.g has 7 active joints");
    let gripper: FrameId = cfg.find("gripper").expect("gripper frame");
    let mut g = c.benchmark_group("panda");

    let mut cy = Cycle::new(2);
    g.bench_function("set_joint_state + ensure_kinematics", |b| {
        b.iter(|| {
            set(&mut cfg, cy.next());
            cfg.ensure_kinematics();
            black_box(cfg.world_cached(gripper).translation.vector)
        });
    });

    let position = make_feature(FeatureSymbol::Position, vec![gripper]).expect("position feature");
    g.bench_function("FK + eval(position, gripper) [y, J]", |b| {
        b.iter(|| {
            set(&mut cfg, cy.next());
            eval(&mut cfg, position.as_ref(), &[], &Scale::None).expect("position evaluates")
        });
    });

    g.bench_function("FK + jacobian_pos(gripper)", |b| {
        b.iter(|| {
            set(&mut cfg, cy.next());
            cfg.ensure_kinematics();
            let p = cfg.world_cached(gripper).translation.vector;
            black_box(cfg.jacobian_pos(gripper, &p))
        });
    });

    // What an embedding Rust user writes for IK: FK of the gripper's chain only and the
    // position Jacobian into a buffer that is reused (no allocation per call).
    let mut jp = nalgebra::DMatrix::zeros(3, cfg.joint_dim());
    g.bench_function("FK (gripper chain) + position Jacobian into a buffer", |b| {
        b.iter(|| {
            set(&mut cfg, cy.next());
            cfg.ensure_frames(&[gripper]);
            let p = cfg.world_cached(gripper).translation.vector;
            jp.fill(0.0);
            cfg.jacobian_into(gripper, &p, Some(&mut jp), None);
            black_box((p, jp[(0, 0)]))
        });
    });
    g.finish();
}

fn table_features(c: &mut Criterion) {
    let mut cfg = ry_bench::panda_single().expect("pandaSingle.g loads");
    assert_eq!(cfg.joint_dim(), 7, "pandaSingle has 7 active joints");
    let features = ry_bench::table_features(&cfg).expect("feature table");
    let mut cy = Cycle::new(3);

    let mut g = c.benchmark_group("pandaSingle features");
    g.bench_function(format!("FK + all {} table features", features.len()), |b| {
        b.iter(|| {
            set(&mut cfg, cy.next());
            for (_, f) in &features {
                black_box(eval(&mut cfg, f.as_ref(), &[], &Scale::None).expect("feature evaluates"));
            }
        });
    });
    g.finish();

    let mut g = c.benchmark_group("pandaSingle FK + feature");
    g.sample_size(20)
        .measurement_time(Duration::from_millis(600))
        .warm_up_time(Duration::from_millis(200));
    for (name, f) in &features {
        g.bench_function(*name, |b| {
            b.iter(|| {
                set(&mut cfg, cy.next());
                eval(&mut cfg, f.as_ref(), &[], &Scale::None).expect("feature evaluates")
            });
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(500));
    targets = panda_fk, table_features
}
criterion_main!(benches);

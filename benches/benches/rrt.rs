//! RRT-connect (`ry_plan::solve`) on the ext_rrt tutorial's two scenes: the 3-dof bar
//! passing a bar obstacle, and the two Pandas reaching across the table (a goal where the
//! straight interpolation makes the arms collide). Each iteration solves from scratch with
//! the next seed of a fixed cycle, shortcutting included; the set-up prints the success
//! rate and the mean number of configurations checked over that cycle.

#![allow(
    clippy::expect_used,
    reason = "a benchmark whose fixed set-up fails cannot run"
)]

use criterion::{criterion_group, criterion_main, Criterion};
use ry_kin::Config;
use ry_plan::{solve, PathProblem, RrtOptions};
use std::hint::black_box;
use std::time::Duration;

fn toy() -> Config {
    let mut c = Config::new();
    c.add_str(
        "base: { X: [0, 0, .5] }
         ego(base): { joint: transXYPhi, limits: [-1, -1, -3, 1, 1, 3],
                      shape: ssBox, size: [.05, .3, .05, .01], contact: 1 }
         obstacle: { X: [0, 0, .5], shape: ssBox, size: [.05, .3, .05, .01], contact: 1 }",
        None,
        "",
    )
    .expect("toy scene");
    c
}

fn pandas_table() -> Config {
    let mut c = Config::new();
    c.add_file(&ry_bench::models_dir().join("scenarios/pandasTable.g"), "")
        .expect("pandasTable.g");
    c
}

/// The cross-reach goal of the two-Panda scene (both grippers over the table centre).
pub const PANDAS_GOAL: [f64; 14] = [
    -0.4, 0.9, -0.6, -1.66, -0.15, 2.15, -0.5, 1.16, 0.72, 0.01, -1.76, -0.61, 2.25, -0.5,
];

fn bench_scene(c: &mut Criterion, name: &str, cfg: &Config, q0: &[f64], qt: &[f64]) {
    let opt = RrtOptions::default();
    let mut problem = PathProblem::new(cfg, opt.collision_tolerance).expect("problem");
    let seeds = 32;
    let (mut ok, mut queries) = (0, 0);
    for seed in 0..seeds {
        let s = solve(&mut problem, q0, qt, &opt, seed).expect("solve");
        ok += usize::from(!s.path.is_empty());
        queries += s.queries;
    }
    eprintln!(
        "{name}: success {ok}/{seeds}, mean configurations checked {:.0}",
        queries as f64 / seeds as f64
    );
    let mut seed = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            seed = (seed + 1) % seeds;
            black_box(solve(&mut problem, q0, qt, &opt, seed).expect("solve"))
        });
    });
}

fn rrt(c: &mut Criterion) {
    bench_scene(
        c,
        "rrt toy bar (3 dof)",
        &toy(),
        &[-0.2, 0.0, 0.0],
        &[0.2, 0.0, 0.0],
    );
    let cfg = pandas_table();
    let q0 = cfg.joint_state();
    bench_scene(c, "rrt pandasTable cross reach (14 dof)", &cfg, &q0, &PANDAS_GOAL);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(Duration::from_secs(5));
    targets = rrt
}
criterion_main!(benches);

//! KOMO problems solved with SQP, exactly as `NLP_Solver(komo.nlp()).solve()` runs them:
//! the seed tutorial's IK on pandaSingle (a cycle of 50 seeded reachable targets), KOMO
//! paths of 20 and 40 slices (order 2, collisions on), and the IK on hinge chains of
//! 7/20/50/100 links. Each timed iteration builds the problem and solves it. Before each
//! bench, one pass over all targets prints the success rate and the median evaluations.

#![allow(
    clippy::expect_used,
    reason = "a benchmark whose fixed set-up fails cannot run"
)]

use criterion::{criterion_group, criterion_main, Criterion};
use ry_kin::Config;
use std::hint::black_box;
use std::time::{Duration, Instant};

const TOLERANCE: f64 = 5e-3;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// One IK solve from `home` towards `p`; returns (success, evals).
fn ik_once(cfg: &mut Config, gripper: &str, home: &[f64], p: [f64; 3], collisions: bool) -> (bool, usize) {
    cfg.set_joint_state(home).expect("home");
    ry_bench::set_position(cfg, "target", p).expect("target");
    let (q, ret) = ry_bench::tutorial_ik(cfg, gripper, "target", home, collisions).expect("IK solves");
    cfg.set_joint_state(&q).expect("solution");
    let g = cfg.find(gripper).expect("gripper");
    let x = cfg.world(g).expect("pose").translation.vector;
    let err = ((x.x - p[0]).powi(2) + (x.y - p[1]).powi(2) + (x.z - p[2]).powi(2)).sqrt();
    (ret.feasible && err < TOLERANCE, ret.evals)
}

fn report_ik(
    name: &str,
    cfg: &mut Config,
    gripper: &str,
    home: &[f64],
    targets: &[[f64; 3]],
    collisions: bool,
) {
    let (mut ok, mut evals, mut times) = (0, Vec::new(), Vec::new());
    for &p in targets {
        let t0 = Instant::now();
        let (s, e) = ik_once(cfg, gripper, home, p, collisions);
        times.push(t0.elapsed().as_secs_f64());
        ok += usize::from(s);
        evals.push(e as f64);
    }
    cfg.set_joint_state(home).expect("home");
    eprintln!(
        "{name}: {} targets, success {}/{} ({:.0}%), median evals {}, median time {:.3} ms",
        targets.len(),
        ok,
        targets.len(),
        100.0 * ok as f64 / targets.len() as f64,
        median(evals),
        1e3 * median(times)
    );
}

fn tutorial(c: &mut Criterion) {
    ry_komo::rng::seed(0);
    let mut cfg = ry_bench::panda_single_with_target().expect("scene");
    let home = cfg.joint_state();
    let targets = ry_bench::panda_targets(&mut cfg, "l_gripper", 50, 0).expect("targets");
    report_ik(
        "tutorial IK pandaSingle",
        &mut cfg,
        "l_gripper",
        &home,
        &targets,
        true,
    );
    let mut k = 0;
    c.bench_function("komo/tutorial IK pandaSingle (50 targets cycled)", |b| {
        b.iter(|| {
            k = (k + 1) % targets.len();
            black_box(ik_once(&mut cfg, "l_gripper", &home, targets[k], true))
        });
    });
}

fn paths(c: &mut Criterion) {
    ry_komo::rng::seed(0);
    let cfg = ry_bench::panda_single_with_goal().expect("scene");
    for slices in [20, 40] {
        let mut komo = ry_bench::komo_path(&cfg, slices).expect("KOMO");
        let t0 = Instant::now();
        let ret = ry_bench::solve(&mut komo).expect("solves");
        let dt = t0.elapsed();
        let mut last = cfg.clone();
        last.set_joint_state(komo.path().last().expect("a path"))
            .expect("state");
        let g = last.find("l_gripper").expect("l_gripper");
        let x = last.world(g).expect("pose").translation.vector;
        let goal = ry_bench::KOMO_GOAL;
        let err = ((x.x - goal[0]).powi(2) + (x.y - goal[1]).powi(2) + (x.z - goal[2]).powi(2)).sqrt();
        eprintln!(
            "KOMO {slices} slices: feasible {}, evals {}, eq {:.3e}, sos {:.4}, final gripper error {err:.2e}, one solve {:.2} ms",
            ret.feasible,
            ret.evals,
            ret.eq,
            ret.sos,
            dt.as_secs_f64() * 1e3
        );
        c.bench_function(&format!("komo/path {slices} slices order 2 collisions"), |b| {
            b.iter(|| {
                let mut komo = ry_bench::komo_path(black_box(&cfg), slices).expect("KOMO");
                ry_bench::solve(&mut komo).expect("solves")
            });
        });
    }
}

fn chains(c: &mut Criterion) {
    ry_komo::rng::seed(0);
    for n in [7, 20, 50, 100] {
        let mut cfg = ry_bench::hinge_chain(n).expect("chain");
        let home = vec![0.2; n];
        cfg.set_joint_state(&home).expect("home");
        let targets = ry_bench::chain_targets(&mut cfg, 10, n as u64).expect("targets");
        report_ik(
            &format!("chain IK {n} hinges"),
            &mut cfg,
            "ee",
            &home,
            &targets,
            false,
        );
        let mut k = 0;
        c.bench_function(&format!("komo/chain IK {n} hinges (10 targets cycled)"), |b| {
            b.iter(|| {
                k = (k + 1) % targets.len();
                black_box(ik_once(&mut cfg, "ee", &home, targets[k], false))
            });
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(300));
    targets = tutorial, paths, chains
}
criterion_main!(benches);

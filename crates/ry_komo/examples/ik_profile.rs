//! Development harness: the IK cases of `benches/bench_python.py` (the tutorial IK with
//! collisions on pandaSingle from qHome, IK on hinge chains) on the very targets the
//! Python bench uses, solved exactly as `NLP_Solver(komo.nlp()).solve()` does, with success
//! rate, evaluations and times; and the bench's KOMO paths (`komo` filter).
//!
//! ```text
//! cargo run --release -p ry_komo --example ik_profile -- TARGETS [FILTER] [REPS] [VERBOSE]
//! ```
//!
//! `TARGETS` holds lines `panda 7 x y z` or `chain N x y z`, written by
//!
//! ```text
//! import sys, numpy as np; sys.path.insert(0, "benches"); import bench_python as B, robotic_rs as ry
//! C = B.load_panda_single(ry); C.addFrame("target", "table")
//! lines = ["panda 7 %.17g %.17g %.17g" % tuple(p) for p in B.panda_targets(ry, np, C, 50)]
//! for n in (7, 20, 50, 100):
//!     C = B.build_chain(ry, n); rng = np.random.default_rng(n)
//!     for _ in range(10):
//!         C.setJointState(rng.uniform(-1, 1, n))
//!         lines.append("chain %d %.17g %.17g %.17g" % ((n,) + tuple(C.getFrame("ee").getPosition())))
//! open("targets.txt", "w").write("\n".join(lines) + "\n")
//! ```
//!
//! `FILTER` selects the lines whose first two fields start with it (`chain 50`, `panda`,
//! `all`; `komo` runs the 20- and 40-slice paths instead). Environment: `IK_LIST=1` prints
//! every solve of the first repetition, `IK_ONLY=i` restricts `VERBOSE` to target `i`,
//! `IK_METHOD=auglag` and `IK_CTOL=…` pick RAI's method and the constraint tolerance.

#![allow(clippy::expect_used, clippy::unwrap_used, reason = "a development harness")]

use ry_kin::{Config, FeatureSymbol, Scale};
use ry_komo::{Komo, KomoNlp};
use ry_optim::{Method, Nlp, ObjectiveType, Solver, SolverOptions};
use std::fmt::Write as _;
use std::time::Instant;

fn hinge_chain(n: usize) -> Config {
    let mut text = String::from("base: {}\n");
    let length = 1.0 / n as f64;
    let mut parent = String::from("base");
    for i in 0..n {
        let axis = if i % 2 == 0 { "hingeX" } else { "hingeY" };
        let _ = writeln!(text, "j{i} ({parent}): {{ joint: {axis}, limits: [-2 2] }}");
        let _ = writeln!(text, "l{i} (j{i}): {{ Q: \"t(0 0 {length})\" }}");
        parent = format!("l{i}");
    }
    let _ = writeln!(text, "ee ({parent}): {{ shape: marker, size: [.05] }}");
    text.push_str("target (base): { shape: marker, size: [.05] }\n");
    let mut c = Config::new();
    c.add_str(&text, None, "").expect("chain");
    c
}

fn panda() -> Config {
    let mut c = Config::new();
    let p = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/scenarios/pandaSingle.g");
    c.add_file(&p, "").expect("pandaSingle");
    c.add_str("target (table): { shape: marker, size: [.1] }", None, "")
        .expect("target");
    c.ensure_kinematics();
    c
}

fn set_position(c: &mut Config, name: &str, p: [f64; 3]) {
    let id = c.find(name).expect("frame");
    let mut pose = c.world(id).expect("pose");
    pose.translation.vector = nalgebra::Vector3::new(p[0], p[1], p[2]);
    c.set_world(id, pose).expect("set");
}

struct Run {
    ok: bool,
    evals: usize,
    solve: f64,
    total: f64,
    eq: f64,
    sos: f64,
    stop: String,
}

fn ik(c: &mut Config, gripper: &str, home: &[f64], p: [f64; 3], coll: bool, verbose: i32) -> Run {
    c.set_joint_state(home).expect("home");
    set_position(c, "target", p);
    let t0 = Instant::now();
    let q0 = c.joint_state();
    let mut komo = Komo::new(c, 1.0, 1, 0, coll, 1.0).expect("komo");
    if coll {
        komo.add_objective(
            &[],
            FeatureSymbol::AccumulatedCollisions as i32,
            &[],
            ObjectiveType::Eq,
            Scale::None,
            Vec::new(),
            -1,
        )
        .expect("obj");
    }
    let js = FeatureSymbol::QItself as i32;
    komo.add_objective(
        &[],
        js,
        &[],
        ObjectiveType::Sos,
        Scale::Vector(vec![1e-1]),
        q0,
        -1,
    )
    .expect("obj");
    komo.add_objective(
        &[],
        js,
        &[],
        ObjectiveType::Sos,
        Scale::Vector(vec![1e-1]),
        home.to_vec(),
        -1,
    )
    .expect("obj");
    let frames = [gripper.to_string(), "target".to_string()];
    komo.add_objective(
        &[],
        FeatureSymbol::PositionDiff as i32,
        &frames,
        ObjectiveType::Eq,
        Scale::Vector(vec![1e1]),
        Vec::new(),
        -1,
    )
    .expect("obj");
    let mut nlp = KomoNlp::new(&mut komo);
    let start = nlp.initialization();
    let method = match std::env::var("IK_METHOD").as_deref() {
        Ok("auglag") => Method::AugmentedLag,
        _ => Method::Sqp,
    };
    let mut o = SolverOptions::with_method(method);
    if let Ok(t) = std::env::var("IK_CTOL") {
        o.constraint_tolerance = t.parse().expect("ctol");
    }
    o.verbose = verbose;
    let t1 = Instant::now();
    let ret = Solver::new(o).solve(&mut nlp, Some(&start)).expect("solve");
    let solve = t1.elapsed().as_secs_f64();
    nlp.komo.set_x(&ret.x).expect("x");
    let q = komo.path().into_iter().next().expect("q");
    if verbose > 0 {
        for r in komo.report().expect("report") {
            println!("   report {} err {:.4e}", r.name, r.err);
        }
        println!("   q {:?}", q);
    }
    let total = t0.elapsed().as_secs_f64();
    c.set_joint_state(&q).expect("q");
    let g = c.find(gripper).expect("g");
    let x = c.world(g).expect("pose").translation.vector;
    let err = ((x.x - p[0]).powi(2) + (x.y - p[1]).powi(2) + (x.z - p[2]).powi(2)).sqrt();
    Run {
        ok: ret.feasible && err < 5e-3,
        evals: ret.evals,
        solve,
        total,
        eq: ret.eq,
        sos: ret.sos,
        stop: format!("{:?}", ret.stop_reason),
    }
}

/// The KOMO path problem of `bench_python.py` (`komo_path`), solved once.
fn komo_path(slices: usize, verbose: i32) -> (bool, usize, f64, f64, f64) {
    let mut c = panda();
    c.add_str("goal: { shape: marker, size: [.1] }", None, "")
        .expect("goal");
    set_position(&mut c, "goal", [0.4, 0.0, 0.9]);
    let t0 = Instant::now();
    let mut komo = Komo::new(&c, 1.0, slices, 2, true, 1.0).expect("komo");
    komo.add_control_objective(&[], 0, 1e-1, Vec::new(), 0, 0)
        .expect("ctrl");
    komo.add_control_objective(&[], 2, 1.0, Vec::new(), 0, 0)
        .expect("ctrl");
    komo.add_objective(
        &[],
        FeatureSymbol::AccumulatedCollisions as i32,
        &[],
        ObjectiveType::Eq,
        Scale::None,
        Vec::new(),
        -1,
    )
    .expect("coll");
    let fr = ["l_gripper".to_string(), "goal".to_string()];
    komo.add_objective(
        &[1.0],
        FeatureSymbol::PositionDiff as i32,
        &fr,
        ObjectiveType::Eq,
        Scale::Vector(vec![1e1]),
        Vec::new(),
        -1,
    )
    .expect("pos");
    komo.add_objective(
        &[1.0],
        FeatureSymbol::QItself as i32,
        &[],
        ObjectiveType::Eq,
        Scale::Vector(vec![1e1]),
        Vec::new(),
        1,
    )
    .expect("vel");
    let mut nlp = KomoNlp::new(&mut komo);
    let start = nlp.initialization();
    let mut o = SolverOptions::with_method(Method::Sqp);
    o.verbose = verbose;
    let ret = Solver::new(o).solve(&mut nlp, Some(&start)).expect("solve");
    (
        ret.feasible,
        ret.evals,
        t0.elapsed().as_secs_f64(),
        ret.eq,
        ret.sos,
    )
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&args[1]).expect("targets");
    let filter = args.get(2).cloned().unwrap_or_else(|| "all".into());
    let reps: usize = args.get(3).map_or(1, |s| s.parse().expect("reps"));
    let verbose: i32 = args.get(4).map_or(0, |s| s.parse().expect("verbose"));
    let mut groups: Vec<(String, usize, Vec<[f64; 3]>)> = Vec::new();
    for line in text.lines() {
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() != 5 {
            continue;
        }
        let key = format!("{} {}", f[0], f[1]);
        if filter != "all" && !key.starts_with(&filter) {
            continue;
        }
        let p = [
            f[2].parse().expect("x"),
            f[3].parse().expect("y"),
            f[4].parse().expect("z"),
        ];
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.2.push(p),
            None => groups.push((key, f[1].parse().expect("n"), vec![p])),
        }
    }
    if filter.starts_with("komo") {
        for slices in [20, 40] {
            ry_komo::rng::seed(0);
            let mut times = Vec::new();
            for _ in 0..reps {
                let (ok, evals, t, eq, sos) = komo_path(slices, verbose);
                times.push(t);
                println!(
                    "komo {slices}: feasible {ok} evals {evals} eq {eq:.2e} sos {sos:.4} time {:.2} ms",
                    1e3 * t
                );
            }
            println!("komo {slices}: median {:.2} ms", 1e3 * median(times));
        }
        return;
    }
    for (key, n, targets) in groups {
        ry_komo::rng::seed(0);
        let panda_case = key.starts_with("panda");
        let mut c = if panda_case { panda() } else { hinge_chain(n) };
        let home = if panda_case { c.joint_state() } else { vec![0.2; n] };
        let gripper = if panda_case { "l_gripper" } else { "ee" };
        let (mut ok, mut evals, mut solve, mut total) = (0, Vec::new(), Vec::new(), Vec::new());
        let mut fails = Vec::new();
        for r in 0..reps {
            for (i, &p) in targets.iter().enumerate() {
                let only: Option<usize> = std::env::var("IK_ONLY").ok().and_then(|v| v.parse().ok());
                let v = match only {
                    Some(o) if o != i || r > 0 => 0,
                    _ => verbose,
                };
                let run = ik(&mut c, gripper, &home, p, panda_case, v);
                ok += usize::from(run.ok);
                if !run.ok && r == 0 {
                    fails.push(format!("#{i} eq {:.3e}", run.eq));
                }
                evals.push(run.evals as f64);
                solve.push(run.solve);
                total.push(run.total);
                if std::env::var("IK_LIST").is_ok() && r == 0 {
                    println!(
                        "  {key} #{i}: evals {:4} ok {} eq {:.2e} sos {:.5} {}",
                        run.evals, run.ok, run.eq, run.sos, run.stop
                    );
                }
                if verbose > 0 {
                    println!("{key} #{i}: evals {} ok {} eq {:.2e}", run.evals, run.ok, run.eq);
                }
            }
        }
        let cnt = evals.len();
        let mean_evals = evals.iter().sum::<f64>() / cnt as f64;
        println!(
            "{key:10} success {:5.1}%  evals median {:5.1} mean {:5.1} max {:3}  solve {:8.1} us  total {:8.1} us  per eval {:6.1} us  {}",
            100.0 * ok as f64 / cnt as f64,
            median(evals.clone()),
            mean_evals,
            evals.iter().copied().fold(0.0, f64::max),
            1e6 * median(solve.clone()),
            1e6 * median(total),
            1e6 * solve.iter().sum::<f64>() / evals.iter().sum::<f64>(),
            fails.join(", ")
        );
    }
}

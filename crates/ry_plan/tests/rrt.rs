//! RRT-connect and its collision checker on the ext_rrt tutorial's toy scene (a bar on a
//! planar joint passing a bar obstacle), on the two-Panda table and on small scenes built
//! for one property each: paths are feasible when re-checked ten times denser than they
//! were planned, deterministic per seed, start at the start and end at the goal.

#![expect(
    clippy::unwrap_used,
    clippy::panic,
    reason = "test helpers outside #[test] fns"
)]

use ry_kin::Config;
use ry_plan::path::{distance, length};
use ry_plan::{solve, PathProblem, RrtOptions};

fn load(text: &str) -> Config {
    let mut c = Config::new();
    c.add_str(text, None, "")
        .unwrap_or_else(|e| panic!("{e}\n{text}"));
    c
}

/// The ext_rrt tutorial's first scene.
fn toy() -> Config {
    load(
        "base: { X: [0, 0, .5] }
         ego(base): { joint: transXYPhi, limits: [-1, -1, -3, 1, 1, 3],
                      shape: ssBox, size: [.05, .3, .05, .01], contact: 1 }
         obstacle: { X: [0, 0, .5], shape: ssBox, size: [.05, .3, .05, .01], contact: 1 }",
    )
}

fn pandas_table() -> Config {
    let mut c = Config::new();
    let p = ry_testutil::model("scenarios/pandasTable.g");
    c.add_file(&p, "").unwrap();
    c
}

/// Every row and every point of every segment at `resolution` is feasible.
fn assert_path_feasible(problem: &mut PathProblem, path: &[Vec<f64>], resolution: f64) {
    for (t, w) in path.windows(2).enumerate() {
        assert!(
            problem.edge_is_feasible(&w[0], &w[1], resolution).unwrap(),
            "segment {t} collides when re-checked at {resolution}: {:?}",
            problem.contacts(&w[0]).unwrap()
        );
    }
}

fn assert_well_formed(path: &[Vec<f64>], start: &[f64], goal: &[f64], stepsize: f64) {
    assert!(path.len() >= 2);
    assert_eq!(path[0], start);
    assert_eq!(path.last().unwrap(), goal);
    for w in path.windows(2) {
        assert!(distance(&w[0], &w[1]) <= stepsize + 1e-12);
    }
}

#[test]
fn toy_bar_passes_the_obstacle() {
    let mut p = PathProblem::new(&toy(), 1e-4).unwrap();
    let (q0, qt) = (vec![-0.2, 0.0, 0.0], vec![0.2, 0.0, 0.0]);
    assert!(p.is_feasible(&q0).unwrap() && p.is_feasible(&qt).unwrap());
    // The straight line goes through the obstacle.
    assert!(!p.edge_is_feasible(&q0, &qt, 0.001).unwrap());
    let opt = RrtOptions::default();
    for seed in 0..10 {
        let sol = solve(&mut p, &q0, &qt, &opt, seed).unwrap();
        assert_well_formed(&sol.path, &q0, &qt, opt.stepsize);
        assert_path_feasible(&mut p, &sol.path, opt.resolution() / 10.0);
        assert!(sol.iterations > 0 && sol.iterations < opt.max_iters);
        // Around a 0.3 m bar from 0.2 m on one side to the other: far longer than 0.4.
        assert!(length(&sol.path) > 0.4);
    }
}

#[test]
fn same_seed_same_path_other_seed_other_path() {
    let mut p = PathProblem::new(&toy(), 1e-4).unwrap();
    let (q0, qt) = (vec![-0.2, 0.0, 0.0], vec![0.2, 0.0, 0.0]);
    let opt = RrtOptions::default();
    let a = solve(&mut p, &q0, &qt, &opt, 5).unwrap();
    let mut fresh = PathProblem::new(&toy(), 1e-4).unwrap();
    let b = solve(&mut fresh, &q0, &qt, &opt, 5).unwrap();
    assert_eq!(a, b);
    let c = solve(&mut p, &q0, &qt, &opt, 6).unwrap();
    assert_ne!(a.path, c.path);
}

#[test]
fn shortcutting_shortens_and_keeps_feasibility() {
    let mut p = PathProblem::new(&toy(), 1e-4).unwrap();
    let (q0, qt) = (vec![-0.2, 0.0, 0.0], vec![0.2, 0.0, 0.0]);
    let raw = RrtOptions {
        shortcut_attempts: 0,
        ..RrtOptions::default()
    };
    let short = RrtOptions::default();
    let (mut l_raw, mut l_short) = (0.0, 0.0);
    for seed in 0..8 {
        let a = solve(&mut p, &q0, &qt, &raw, seed).unwrap();
        let b = solve(&mut p, &q0, &qt, &short, seed).unwrap();
        assert_path_feasible(&mut p, &b.path, short.resolution() / 10.0);
        l_raw += length(&a.path);
        l_short += length(&b.path);
    }
    assert!(l_short < 0.8 * l_raw, "shortcut {l_short} vs raw {l_raw}");
}

#[test]
fn open_space_is_one_straight_edge() {
    let mut p = PathProblem::new(&toy(), 1e-4).unwrap();
    let (q0, qt) = (vec![0.3, 0.0, 0.0], vec![0.6, 0.4, 1.0]);
    let sol = solve(&mut p, &q0, &qt, &RrtOptions::default(), 0).unwrap();
    assert_eq!(sol.iterations, 0);
    assert_well_formed(&sol.path, &q0, &qt, 0.1);
    let d = distance(&q0, &qt);
    assert!((length(&sol.path) - d).abs() < 1e-9);
}

#[test]
fn an_enclosed_goal_fails_after_max_iters() {
    // The ego box inside a closed cage of four walls; the goal is outside.
    let c = load(
        "base: { X: [0, 0, .5] }
         ego(base): { joint: transXY, limits: [-1, -1, 1, 1], shape: sphere, size: [.05], contact: 1 }
         w1: { X: [.2, 0, .5], shape: ssBox, size: [.02, .44, .2, .005], contact: 1 }
         w2: { X: [-.2, 0, .5], shape: ssBox, size: [.02, .44, .2, .005], contact: 1 }
         w3: { X: [0, .2, .5], shape: ssBox, size: [.44, .02, .2, .005], contact: 1 }
         w4: { X: [0, -.2, .5], shape: ssBox, size: [.44, .02, .2, .005], contact: 1 }",
    );
    let mut p = PathProblem::new(&c, 1e-4).unwrap();
    let opt = RrtOptions {
        max_iters: 300,
        ..RrtOptions::default()
    };
    let sol = solve(&mut p, &[0.0, 0.0], &[0.6, 0.6], &opt, 1).unwrap();
    assert!(sol.path.is_empty());
    assert_eq!(sol.iterations, 300);
}

#[test]
fn a_touching_start_grows_out_of_its_contact() {
    // The start overlaps the obstacle by 5 mm; RAI's rule lets the tree leave it.
    let mut p = PathProblem::new(&toy(), 1e-4).unwrap();
    let q0 = vec![-0.045, 0.0, 0.0];
    let pen = p.penetration(&q0).unwrap();
    assert!(pen > 1e-3, "{pen}");
    let qt = vec![0.2, 0.0, 0.0];
    let sol = solve(&mut p, &q0, &qt, &RrtOptions::default(), 2).unwrap();
    assert_well_formed(&sol.path, &q0, &qt, 0.1);
    // Never deeper than at the start.
    for w in sol.path.windows(2) {
        for k in 0..=20 {
            let s = f64::from(k) / 20.0;
            let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)).collect();
            assert!(p.penetration(&q).unwrap() <= pen + 1e-6 + 1e-9);
        }
    }
}

#[test]
fn explicit_pairs_ignore_everything_else() {
    let mut c = toy();
    c.add_str("far: { X: [3, 0, .5] }", None, "").unwrap();
    let mut p = PathProblem::new(&c, 1e-4).unwrap();
    let blocked = vec![0.0, 0.0, 0.0];
    assert!(!p.is_feasible(&blocked).unwrap());
    // Only the ego box against a far point: the obstacle is ignored.
    p.set_explicit_pairs(&["ego".into(), "far".into()]).unwrap();
    assert!(p.is_feasible(&blocked).unwrap());
    let sol = solve(
        &mut p,
        &[-0.2, 0.0, 0.0],
        &[0.2, 0.0, 0.0],
        &RrtOptions::default(),
        0,
    )
    .unwrap();
    assert_eq!(
        sol.iterations, 0,
        "a straight edge when the obstacle does not count"
    );
    p.set_explicit_pairs(&["ego".into(), "obstacle".into()]).unwrap();
    assert!(!p.is_feasible(&blocked).unwrap());
    assert!(p.set_explicit_pairs(&["ego".into()]).is_err());
    assert!(p.set_explicit_pairs(&["ego".into(), "nope".into()]).is_err());
}

#[test]
fn penetration_matches_the_configuration_proxies() {
    let mut c = pandas_table();
    let mut p = PathProblem::new(&c, 1e-4).unwrap();
    let (lo, hi) = c.joint_limits();
    let mut rng = ry_plan::Rng::new(11);
    let mut colliding = 0;
    for _ in 0..200 {
        let q: Vec<f64> = lo
            .iter()
            .zip(&hi)
            .map(|(l, h)| l + rng.uniform() * (h - l))
            .collect();
        c.set_joint_state(&q).unwrap();
        let want = c.total_violation(false).unwrap();
        let got = p.penetration(&q).unwrap();
        assert!((want - got).abs() < 1e-9, "{want} vs {got}");
        // With a budget the query may stop early, but never below the budget.
        let budget = 1e-4;
        let early = p.penetration_up_to(&q, budget).unwrap();
        assert!(if want >= budget {
            early >= budget
        } else {
            (early - want).abs() < 1e-9
        });
        colliding += usize::from(want > 0.0);
    }
    assert!(colliding > 20 && colliding < 200, "{colliding}");
}

#[test]
fn two_pandas_reach_across() {
    let c = pandas_table();
    let mut p = PathProblem::new(&c, 1e-4).unwrap();
    let q0 = c.joint_state();
    // Both grippers low over the table, left arm reaching to the right arm's side: the
    // straight interpolation collides (arms cross), an RRT path exists.
    let qt = vec![
        -0.4, 0.9, -0.6, -1.66, -0.15, 2.15, -0.5, 1.16, 0.72, 0.01, -1.76, -0.61, 2.25, -0.5,
    ];
    assert!(p.is_feasible(&q0).unwrap());
    assert!(p.is_feasible(&qt).unwrap(), "{:?}", p.contacts(&qt).unwrap());
    let opt = RrtOptions::default();
    for seed in 0..4 {
        let sol = solve(&mut p, &q0, &qt, &opt, seed).unwrap();
        assert_well_formed(&sol.path, &q0, &qt, opt.stepsize);
        assert_path_feasible(&mut p, &sol.path, opt.resolution() / 10.0);
    }
}

#[test]
fn bad_input_is_an_error() {
    let mut p = PathProblem::new(&toy(), 1e-4).unwrap();
    let opt = RrtOptions::default();
    assert!(solve(&mut p, &[0.0, 0.0], &[0.2, 0.0, 0.0], &opt, 0).is_err());
    assert!(solve(&mut p, &[f64::NAN, 0.0, 0.0], &[0.2, 0.0, 0.0], &opt, 0).is_err());
    let bad = RrtOptions {
        stepsize: 0.0,
        ..RrtOptions::default()
    };
    assert!(solve(&mut p, &[-0.2, 0.0, 0.0], &[0.2, 0.0, 0.0], &bad, 0).is_err());
    // A joint without limits cannot be sampled.
    let c = load(
        "base: {}
         ego(base): { joint: transX, shape: sphere, size: [.05], contact: 1 }
         wall: { X: [.5, 0, 0], shape: box, size: [.1, 1, 1], contact: 1 }",
    );
    let mut p = PathProblem::new(&c, 1e-4).unwrap();
    let e = solve(&mut p, &[0.0], &[1.0], &opt, 0).unwrap_err().to_string();
    assert!(e.contains("ego") && e.contains("limits"), "{e}");
}

//! Robotics-shaped problems (no robotics crate involved): IK on a 7-joint chain with the
//! seed tutorial's objective structure, and a 40-slice KOMO-like path.

mod common;

use common::*;
use ry_optim::{Method, Nlp, QpBackend, Solver, SolverOptions, SolverReturn, StopReason};

fn opts(method: Method) -> SolverOptions {
    SolverOptions {
        verbose: 0,
        method,
        ..SolverOptions::default()
    }
}

#[expect(clippy::expect_used, reason = "test helper: a solver error fails the test")]
fn solve(nlp: &mut dyn Nlp, o: SolverOptions) -> SolverReturn {
    Solver::new(o).solve(nlp, None).expect("solve")
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

const OFFSET: [f64; 7] = [0.5, 0.4, -0.3, 0.6, 0.2, -0.4, 0.1];

#[test]
fn ik_reachable_target() {
    let target = Arm::target(&OFFSET);
    for qp in [QpBackend::Auto, QpBackend::Dense, QpBackend::Clarabel] {
        let mut ik = ArmIk::new(target);
        let r = solve(
            &mut ik,
            SolverOptions {
                qp_backend: qp,
                ..opts(Method::Sqp)
            },
        );
        assert!(
            r.feasible && r.done && r.stop_reason == StopReason::Converged,
            "{qp:?} {r}"
        );
        assert!(r.eq <= 1e-3, "{r}");
        assert!(dist(Arm::fk(&r.x).0, target) < 1e-5, "{:?}", Arm::fk(&r.x).0);
        assert!(r.evals <= 10, "{qp:?} {r}");
        // Optimality: Σ_sos ∇ + λ ∇h = 0 → the reported multipliers make the Lagrangian
        // gradient vanish (checked through a finite difference of the cost along the
        // constraint manifold would be weaker; this uses the returned duals directly).
        let mut phi = Vec::new();
        let mut jac = ry_optim::SparseJacobian::new(18, 7);
        ik.evaluate(&r.x, &mut phi, &mut jac).unwrap();
        let mut g = [0.0; 7];
        for &(row, col, v) in &jac.triplets {
            let c = if row < 14 { 2.0 * phi[row] } else { r.dual[row] };
            g[col] += c * v;
        }
        assert!(g.iter().all(|v| v.abs() < 1e-5), "Lagrangian gradient {g:?}");
    }
    // RAI's augmented Lagrangian, by RAI's stopping rules, ends within the default
    // feasibility tolerance (1e-2) and a millimetre of the target.
    let r = solve(&mut ArmIk::new(target), opts(Method::AugmentedLag));
    assert!(r.feasible && r.eq <= 1e-2, "{r}");
    assert!(dist(Arm::fk(&r.x).0, target) < 1e-3);
}

#[test]
fn ik_backends_agree() {
    let target = Arm::target(&OFFSET);
    let a = solve(
        &mut ArmIk::new(target),
        SolverOptions {
            qp_backend: QpBackend::Dense,
            ..opts(Method::Sqp)
        },
    );
    let b = solve(
        &mut ArmIk::new(target),
        SolverOptions {
            qp_backend: QpBackend::Clarabel,
            ..opts(Method::Sqp)
        },
    );
    // Same optimum (x agrees to the stopping precision; the cost is nearly flat along
    // the chain's redundant z-rotations).
    for (x, y) in a.x.iter().zip(&b.x) {
        assert!((x - y).abs() < 5e-4, "{:?} vs {:?}", a.x, b.x);
    }
    assert!(
        (a.sos - b.sos).abs() < 1e-8 && a.eq <= 1e-5 && b.eq <= 1e-5,
        "{a}\n{b}"
    );
}

#[test]
fn ik_with_active_inequality() {
    // q[1] <= -0.3 is violated by the unconstrained IK solution (q[1] ≈ -0.197).
    for qp in [QpBackend::Dense, QpBackend::Clarabel] {
        let mut ik = ArmIk {
            q1_max: Some(-0.3),
            ..ArmIk::new(Arm::target(&OFFSET))
        };
        let r = solve(
            &mut ik,
            SolverOptions {
                qp_backend: qp,
                ..opts(Method::Sqp)
            },
        );
        assert!(r.feasible && r.ineq <= 1e-6 && r.eq <= 1e-3, "{r}");
        assert!((r.x[1] + 0.3).abs() < 1e-6, "{:?}", r.x);
        assert!(
            r.dual[18] > 0.0,
            "active inequality has a positive multiplier: {:?}",
            r.dual
        );
    }
}

#[test]
fn ik_unreachable_target_is_infeasible_and_terminates() {
    let start = Arm::fk(&Arm::home()).0;
    let target = [3.0, 0.0, 1.0];
    for m in [Method::Sqp, Method::AugmentedLag] {
        let r = solve(&mut ArmIk::new(target), opts(m));
        assert!(!r.feasible, "{m:?} {r}");
        assert!(r.evals <= 1000, "{r}");
        // The arm got closer to the target than it started.
        let end = Arm::fk(&r.x).0;
        assert!(dist(end, target) < dist(start, target) - 0.5, "{m:?} {end:?}");
    }
    let r = solve(&mut ArmIk::new(target), opts(Method::Sqp));
    assert!(r.done && r.evals < 200, "{r}");
    // Fully stretched towards the target: the chain reaches out ~2.1 m from its base.
    assert!(
        dist(Arm::fk(&r.x).0, [0.0, 0.0, 0.2]) > 1.9,
        "{:?}",
        Arm::fk(&r.x).0
    );
}

#[test]
fn ik_target_inside_obstacle_is_infeasible() {
    // The collision-like equality (penetration = 0) contradicts reaching the target.
    let t = Arm::target(&OFFSET);
    let mut ik = ArmIk {
        obstacle: [t[0] + 0.05, t[1], t[2]],
        ..ArmIk::new(t)
    };
    let r = solve(&mut ik, opts(Method::Sqp));
    assert!(!r.feasible && r.done, "{r}");
    // Nearly all of the violation goes, the rest looks like a local trap: the solve is
    // restarted (`restarts`, 5) and each run ends infeasible quickly.
    assert!(r.evals < 100 * (1 + SolverOptions::default().restarts), "{r}");
    let once = solve(
        &mut ik,
        SolverOptions {
            restarts: 0,
            ..opts(Method::Sqp)
        },
    );
    assert!(!once.feasible && once.done, "{once}");
    assert!(once.evals < 100, "{once}");
}

#[test]
fn komo_like_path() {
    let mut path = ArmPath::new(40);
    let r = solve(&mut path, opts(Method::Sqp));
    assert!(r.feasible && r.done, "{r}");
    assert!(r.eq <= 1e-3, "{r}");
    assert!(r.evals <= 80, "{r}");
    let slices = [9, 19, 29, 39];
    for (w, &s) in path.waypoints.iter().zip(&slices) {
        let p = Arm::fk(&r.x[s * 7..(s + 1) * 7]).0;
        assert!(dist(p, *w) < 1e-4, "slice {s}: {p:?} vs {w:?}");
    }
    // The augmented Lagrangian reaches the same local optimum, to the accuracy of RAI's
    // stopping rule (steps below stop_tolerance = 0.01).
    let al = solve(&mut ArmPath::new(40), opts(Method::AugmentedLag));
    assert!(al.feasible, "{al}");
    assert!((al.sos - r.sos).abs() < 2e-2 * r.sos, "{} vs {}", al.sos, r.sos);
}

#[test]
fn warm_start_converges_immediately() {
    let mut ik = ArmIk::new(Arm::target(&OFFSET));
    let mut s = Solver::new(opts(Method::Sqp));
    let first = s.solve(&mut ik, None).unwrap();
    let again = s
        .solve_with_dual(&mut ik, Some(&first.x), Some(&first.dual))
        .unwrap();
    assert!(again.feasible && again.evals <= 2, "{again}");
    // The first solve stops once its step is below 0.01 · stop_tolerance; the cost is
    // nearly flat along the chain's redundant z-rotations.
    for (a, b) in again.x.iter().zip(&first.x) {
        assert!((a - b).abs() < 5e-4, "{:?} vs {:?}", first.x, again.x);
    }
    assert!((again.sos - first.sos).abs() < 1e-8);
}

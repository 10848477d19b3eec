//! Textbook NLPs with known optima, solved by every available method.

mod common;

use common::*;
use ry_optim::{
    check_jacobian, summarize_errors, Method, ObjectiveType, OptimError, QpBackend, Solver, SolverOptions,
    SolverReturn, StopReason,
};

fn opts(method: Method) -> SolverOptions {
    SolverOptions {
        verbose: 0,
        method,
        ..SolverOptions::default()
    }
}

#[expect(clippy::expect_used, reason = "test helper: a solver error fails the test")]
fn solve(nlp: &mut Boxed, o: SolverOptions) -> SolverReturn {
    let mut s = Solver::new(o);
    s.solve(nlp.as_mut(), None).expect("solve")
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

const ALL_QP: [QpBackend; 2] = [QpBackend::Dense, QpBackend::Clarabel];

#[test]
fn textbook_sqp_exact() {
    for qp in ALL_QP {
        let r = solve(
            &mut textbook(),
            SolverOptions {
                qp_backend: qp,
                ..opts(Method::Sqp)
            },
        );
        assert!(r.feasible && r.done, "{r} {qp:?}");
        assert!(r.eq <= 1e-3 && r.ineq <= 1e-3, "{r}");
        assert!(close(&r.x, &[0.6, 0.4], 1e-3), "{:?}", r.x);
        // Multipliers: 2(x−1) + λi + λe = 0, 2(y−1) + λi − λe = 0 → λi = 1, λe = −0.2.
        assert!(close(&r.dual, &[0.0, 0.0, 1.0, -0.2], 1e-3), "{:?}", r.dual);
        assert!((r.sos - 0.52).abs() < 2e-3);
        assert!(r.evals <= 6, "{r}");
    }
}

#[test]
fn textbook_augmented_lagrangian_reproduces_rai() {
    let r = solve(&mut textbook(), opts(Method::AugmentedLag));
    // RAI 0.4.2: x = [0.600326, 0.400476], 9 evals, eq 1.5e-4, ineq 8.0e-4,
    // sos 0.519167, dual [0, 0, 1.014641, −0.20278].
    assert!(close(&r.x, &[0.600326, 0.400476], 2e-4), "{:?} {r}", r.x);
    assert_eq!(r.evals, 9, "{r}");
    assert!(
        (r.eq - 1.5e-4).abs() < 5e-5 && (r.ineq - 8.0e-4).abs() < 5e-5,
        "{r}"
    );
    assert!((r.sos - 0.519167).abs() < 1e-4, "{r}");
    assert!(
        close(&r.dual, &[0.0, 0.0, 1.014641, -0.20278], 1e-3),
        "{:?}",
        r.dual
    );
    assert!(r.feasible && r.eq <= 1e-3 && r.ineq <= 1e-3);
    assert!(close(&r.x, &[0.6, 0.4], 1e-3));
}

#[test]
fn textbook_penalty_variants() {
    // RAI: LogBarrier → [0.595146, 0.403947] (18 evals); SquaredPenalty → [0.601607, 0.40241]
    // (10 evals). Both stop by RAI's rules, whatever the feasibility tolerance.
    for tol in [1e-2, -1.0] {
        let sp = solve(
            &mut textbook(),
            SolverOptions {
                constraint_tolerance: tol,
                ..opts(Method::SquaredPenalty)
            },
        );
        assert!(close(&sp.x, &[0.601607, 0.40241], 3e-4), "{:?} {sp}", sp.x);
        assert_eq!(sp.evals, 10);
        assert!(sp.feasible && sp.eq <= 1e-2 && sp.ineq <= 1e-2, "{sp}");
        let lb = solve(
            &mut textbook(),
            SolverOptions {
                constraint_tolerance: tol,
                ..opts(Method::LogBarrier)
            },
        );
        assert!(close(&lb.x, &[0.595146, 0.403947], 3e-4), "{:?} {lb}", lb.x);
        assert_eq!(lb.evals, 18);
        assert!(lb.ineq == 0.0, "log barrier stays strictly feasible: {lb}");
        assert!(lb.feasible, "{lb}");
    }
}

#[test]
fn bound_active() {
    for m in [Method::Sqp, Method::AugmentedLag, Method::Newton] {
        let r = solve(&mut common::bound_active(), opts(m));
        assert!(close(&r.x, &[1.0, 0.0], 1e-6), "{m:?} {:?}", r.x);
        assert!((r.sos - 5.0).abs() < 1e-5);
        assert!(r.feasible);
    }
}

#[test]
fn equality_only() {
    for m in [
        Method::Sqp,
        Method::AugmentedLag,
        Method::AugmentedLagSqp,
        Method::SquaredPenalty,
    ] {
        let r = solve(&mut common::equality_only(), opts(m));
        // The penalty methods stop by RAI's rules (steps below 0.01), Sqp converges.
        let eq_tol = if m == Method::Sqp { 1e-3 } else { 1e-2 };
        assert!(r.eq <= eq_tol && r.feasible, "{m:?} {r}");
        let tol = if m == Method::Sqp { 1e-4 } else { 2e-3 };
        assert!(close(&r.x, &[0.2, 0.4], tol), "{m:?} {:?}", r.x);
    }
    let r = solve(&mut common::equality_only(), opts(Method::Sqp));
    // λ: 2x + λ = 0 → λ = −0.4.
    assert!((r.dual[2] + 0.4).abs() < 1e-4, "{:?}", r.dual);
}

#[test]
fn hs071() {
    let x_star = [1.0, 4.74299963, 3.82114998, 1.37940829];
    for qp in ALL_QP {
        let r = solve(
            &mut common::hs071(),
            SolverOptions {
                qp_backend: qp,
                ..opts(Method::Sqp)
            },
        );
        assert!(r.feasible && r.eq <= 1e-3 && r.ineq <= 1e-3, "{r}");
        assert!(close(&r.x, &x_star, 5e-3), "{:?} {r}", r.x);
        assert!((r.f - 17.0140173).abs() < 1e-2, "{r}");
    }
    let r = solve(&mut common::hs071(), opts(Method::AugmentedLag));
    assert!(r.feasible, "{r}");
    assert!(close(&r.x, &x_star, 3e-2), "{:?} {r}", r.x);
}

#[test]
fn rosenbrock() {
    for m in [Method::Sqp, Method::Newton, Method::AugmentedLag] {
        let r = solve(&mut common::rosenbrock(), opts(m));
        // RAI's Newton stops at |Δ| < stop_tolerance = 0.01 (its precision).
        let tol = if m == Method::Sqp { 1e-4 } else { 3e-2 };
        assert!(close(&r.x, &[1.0, 1.0], tol), "{m:?} {:?} {r}", r.x);
        assert!(r.feasible);
    }
}

#[test]
fn infeasible_terminates_with_feasible_false() {
    for m in [
        Method::Sqp,
        Method::AugmentedLag,
        Method::AugmentedLagSqp,
        Method::SquaredPenalty,
    ] {
        let r = solve(&mut infeasible(), opts(m));
        assert!(!r.feasible, "{m:?} {r}");
        assert!(r.evals < 1000, "{m:?} {r}");
        // Every point of [0, 1] has the least violation (1); the solution stays there.
        assert!(r.x[0] >= -1e-3 && r.x[0] <= 1.0 + 1e-3, "{m:?} {:?}", r.x);
        assert!((r.ineq - 1.0).abs() < 1e-2, "{m:?} {r}");
    }
}

#[test]
fn nonsmooth_collision_equality() {
    let s = 1.5 / 2f64.sqrt();
    let x_star = [1.0 + s, 1.0 + s];
    for m in [Method::Sqp, Method::AugmentedLag] {
        let r = solve(&mut nonsmooth_collision(), opts(m));
        assert!(r.feasible && r.eq <= 1e-3, "{m:?} {r}");
        let tol = if m == Method::Sqp { 2e-3 } else { 1e-2 };
        assert!(close(&r.x, &x_star, tol), "{m:?} {:?} {r}", r.x);
    }
}

#[test]
fn one_d_komo_like() {
    let r = solve(&mut one_d(), opts(Method::Sqp));
    assert!((r.x[0] - 1.0).abs() < 1e-4, "{:?}", r.x);
    // RAI (AugmentedLag, i.e. one damped Newton run): 0.999167.
    let r = solve(&mut one_d(), opts(Method::AugmentedLag));
    assert!((r.x[0] - 0.999167).abs() < 1e-4, "{:?}", r.x);
}

#[test]
fn deterministic() {
    for m in [Method::Sqp, Method::AugmentedLag] {
        for mk in [textbook as fn() -> Boxed, common::hs071, nonsmooth_collision] {
            let a = solve(&mut mk(), opts(m));
            let b = solve(&mut mk(), opts(m));
            assert_eq!(
                a.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                b.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            );
            assert_eq!(a.evals, b.evals);
            assert_eq!(a.dual, b.dual);
        }
    }
}

#[test]
fn newton_rejects_constraints() {
    let mut s = Solver::new(opts(Method::Newton));
    let e = s.solve(textbook().as_mut(), None).unwrap_err();
    assert!(matches!(e, OptimError::NotUnconstrained { count: 2 }), "{e}");
    assert!(e.to_string().contains("this must be an unconstrained problem!"));
    let mut s = Solver::new(opts(Method::Ipopt));
    assert!(matches!(
        s.solve(textbook().as_mut(), None),
        Err(OptimError::MethodNotAvailable { .. })
    ));
}

#[test]
fn display_matches_rai() {
    let r = SolverReturn {
        x: vec![0.0; 7],
        dual: vec![],
        f: 0.0,
        sos: 0.00675523,
        eq: 0.00180398,
        ineq: 0.0,
        feasible: true,
        done: true,
        evals: 6,
        time_secs: 0.000824,
        iterations: 2,
        stop_reason: StopReason::Converged,
    };
    assert_eq!(
        r.to_string(),
        "{ time: 0.000824, evals: 6, done: 1, feasible: 1, eq: 0.00180398, ineq: 0, sos: 0.00675523, f: 0, x-dim: [7] }"
    );
}

#[test]
fn traces_and_summaries() {
    let mut s = Solver::new(opts(Method::AugmentedLag));
    let r = s.solve(textbook().as_mut(), None).unwrap();
    assert_eq!(s.trace_x().len(), r.evals);
    assert_eq!(s.trace_errs().len(), r.evals);
    assert_eq!(s.trace_x()[0], vec![0.0, 0.0]);
    // At (0, 0): sos 2, ineq max(0, −1) = 0, eq |−0.2|.
    assert_eq!(s.trace_errs()[0], [0.0, 2.0, 0.0, 0.2]);
    use ObjectiveType as T;
    let e = summarize_errors(
        &[T::F, T::Sos, T::Ineq, T::Eq, T::IneqB, T::None, T::Ineq],
        &[2.0, 3.0, 0.5, -0.25, 1.0, 7.0, -4.0],
    );
    assert_eq!(e, [2.0, 9.0, 1.5, 0.25]);
    s.clear_tracing();
    assert!(s.trace_x().is_empty());
}

#[test]
fn jacobians_check() {
    let c = check_jacobian(common::hs071().as_mut(), &[1.5, 4.0, 3.5, 1.2], 1e-5).unwrap();
    assert!(c.passed, "{c:?}");
    let mut arm = ArmIk {
        obstacle: [0.1, 0.0, 0.5],
        ..ArmIk::new([0.3, 0.2, 0.8])
    };
    let c = check_jacobian(&mut arm, &Arm::home(), 1e-5).unwrap();
    assert!(c.passed, "{c:?}");
    let mut path = ArmPath::new(8);
    let x: Vec<f64> = (0..56).map(|i| 0.1 * (i as f64).sin() - 0.3).collect();
    let c = check_jacobian(&mut path, &x, 1e-5).unwrap();
    assert!(c.passed, "{c:?}");
    // A wrong Jacobian is caught.
    let mut wrong = Closure {
        n: 1,
        lo: vec![],
        hi: vec![],
        types: vec![ObjectiveType::Sos],
        x0: vec![0.0],
        eval: |x: &[f64]| (vec![x[0] * x[0]], vec![x[0]]),
        hess: None,
    };
    let c = check_jacobian(&mut wrong, &[1.0], 1e-4).unwrap();
    assert!(!c.passed && (c.max_error - 1.0).abs() < 1e-6);
}

#[test]
fn nan_evaluations_are_rejected_not_fatal() {
    // sqrt(x) − 1 as sos with NaN for x < 0; from x = 4 a full Newton step overshoots
    // into x < 0 and must be rejected by the line search.
    let mk = || Closure {
        n: 1,
        lo: vec![],
        hi: vec![],
        types: vec![ObjectiveType::Sos],
        x0: vec![4.0],
        eval: |x: &[f64]| {
            let v = if x[0] >= 0.0 { x[0].sqrt() - 1.0 } else { f64::NAN };
            (vec![v], vec![0.5 / x[0].sqrt()])
        },
        hess: None,
    };
    for m in [Method::Sqp, Method::AugmentedLag] {
        let mut p = mk();
        let mut o = opts(m);
        o.step_max = 100.0;
        o.damping = 1e-6;
        let r = Solver::new(o).solve(&mut p, Some(&[0.05])).unwrap();
        assert!((r.x[0] - 1.0).abs() < 1e-2, "{m:?} {:?}", r.x);
    }
    let mut p = mk();
    let e = Solver::new(opts(Method::Sqp))
        .solve(&mut p, Some(&[-1.0]))
        .unwrap_err();
    assert!(matches!(e, OptimError::NonFinite { what: "phi", .. }));
}

#[test]
fn malformed_problems_are_errors() {
    let mut p = Closure {
        n: 2,
        lo: vec![],
        hi: vec![],
        types: vec![ObjectiveType::Sos; 3],
        x0: vec![0.0, 0.0],
        eval: |x: &[f64]| (vec![x[0], x[1]], vec![1.0, 0.0, 0.0, 1.0]),
        hess: None,
    };
    let e = Solver::new(opts(Method::Sqp)).solve(&mut p, None).unwrap_err();
    assert!(
        matches!(
            e,
            OptimError::DimensionMismatch {
                what: "phi",
                expected: 3,
                got: 2
            }
        ),
        "{e}"
    );
    let e = Solver::new(opts(Method::Sqp))
        .solve(textbook().as_mut(), Some(&[1.0]))
        .unwrap_err();
    assert!(matches!(
        e,
        OptimError::DimensionMismatch {
            what: "start point",
            ..
        }
    ));
}

#[test]
fn solver_and_problem_are_send() {
    fn is_send<T: Send>() {}
    is_send::<Solver>();
    is_send::<SolverReturn>();
    is_send::<ArmIk>();
    // Solve in parallel threads.
    let handles: Vec<_> = (0..4)
        .map(|k| {
            std::thread::spawn(move || {
                let off = [0.3, 0.2 * k as f64, -0.2, 0.3, 0.1, -0.2, 0.0];
                let mut ik = ArmIk::new(Arm::target(&off));
                Solver::new(opts(Method::Sqp))
                    .solve(&mut ik, None)
                    .map(|r| r.feasible)
            })
        })
        .collect();
    for h in handles {
        assert!(h.join().unwrap().unwrap());
    }
}

#[test]
fn finite_difference_jacobians() {
    // A problem whose analytic Jacobian is wrong (zero) still solves with
    // finite_difference > 0.
    let mk = || Closure {
        n: 2,
        lo: vec![-2.0; 2],
        hi: vec![2.0; 2],
        types: vec![
            ObjectiveType::Sos,
            ObjectiveType::Sos,
            ObjectiveType::Ineq,
            ObjectiveType::Eq,
        ],
        x0: vec![0.0, 0.0],
        eval: |x: &[f64]| {
            (
                vec![x[0] - 1.0, x[1] - 1.0, x[0] + x[1] - 1.0, x[0] - x[1] - 0.2],
                vec![0.0; 8],
            )
        },
        hess: None,
    };
    for m in [Method::Sqp, Method::AugmentedLag] {
        let mut p = mk();
        let r = Solver::new(SolverOptions {
            finite_difference: 1e-7,
            ..opts(m)
        })
        .solve(&mut p, None)
        .unwrap();
        assert!(close(&r.x, &[0.6, 0.4], 2e-3), "{m:?} {:?}", r.x);
    }
}

#[test]
fn log_barrier_needs_strictly_feasible_start() {
    let e = Solver::new(opts(Method::LogBarrier))
        .solve(textbook().as_mut(), Some(&[1.0, 1.0]))
        .unwrap_err();
    assert!(matches!(e, OptimError::InfeasibleStart { index: 2, .. }), "{e}");
}

#[test]
fn verbose_output_and_zero_dimension() {
    for m in [Method::Sqp, Method::AugmentedLag] {
        let r = solve(
            &mut textbook(),
            SolverOptions {
                verbose: 3,
                ..opts(m)
            },
        );
        assert!(r.feasible);
    }
    let mut empty = Closure {
        n: 0,
        lo: vec![],
        hi: vec![],
        types: vec![ObjectiveType::F],
        x0: vec![],
        eval: |_: &[f64]| (vec![3.0], vec![]),
        hess: None,
    };
    let r = Solver::new(opts(Method::Sqp)).solve(&mut empty, None).unwrap();
    assert_eq!((r.f, r.evals, r.stop_reason), (3.0, 1, StopReason::Trivial));
    assert!(r.to_string().ends_with("f: 3, x-dim: [0] }"), "{r}");
}

#[test]
fn augmented_lag_sqp_is_the_augmented_lagrangian_where_that_meets_the_tolerance() {
    // At the default tolerance (1e-2) RAI's iterates are feasible: the combined method
    // returns them unchanged, in the same 9 evaluations.
    let al = solve(&mut textbook(), opts(Method::AugmentedLag));
    let both = solve(&mut textbook(), opts(Method::AugmentedLagSqp));
    assert_eq!(both.x, al.x);
    assert_eq!(both.evals, al.evals);
    assert!(both.feasible);
}

#[test]
fn augmented_lag_sqp_finishes_where_the_augmented_lagrangian_stops_short() {
    // At tolerance 1e-4 RAI's point (eq 1.5e-4, ineq 8e-4) misses: SQP steps from it and
    // its multipliers reach the exact optimum in a few more evaluations.
    let tight = |m| SolverOptions {
        constraint_tolerance: 1e-4,
        ..opts(m)
    };
    let al = solve(&mut textbook(), tight(Method::AugmentedLag));
    assert!(!al.feasible, "{al}");
    let both = solve(&mut textbook(), tight(Method::AugmentedLagSqp));
    assert!(both.feasible && both.done, "{both}");
    assert!(both.eq <= 1e-6 && both.ineq <= 1e-6, "{both}");
    assert!(close(&both.x, &[0.6, 0.4], 1e-6), "{:?}", both.x);
    assert!(close(&both.dual, &[0.0, 0.0, 1.0, -0.2], 1e-6), "{:?}", both.dual);
    // The finish spends at most 0.9 times the augmented Lagrangian's evaluations.
    assert!(
        both.evals > al.evals && both.evals <= al.evals + (0.9 * al.evals as f64) as usize,
        "{both} {al}"
    );
}

//! Same seed → bit-identical solve: `rnd_seed` reseeds; each problem draws its
//! initialization noise from a stream of its own, keyed by its content and its earlier
//! draws, so neither the order of problems nor thread timing changes a result. The seed
//! is process-wide, so this file holds a single test: parallel tests of the same binary
//! would reseed under each other.

#![allow(
    clippy::expect_used,
    clippy::panic,
    reason = "test helpers outside #[test] fns: a failed expect is a failed test"
)]

use ry_kin::features::{FeatureSymbol as FS, Scale};
use ry_kin::Config;
use ry_komo::{rng, Komo, KomoNlp};
use ry_optim::{Method, Nlp, ObjectiveType as OT, Solver, SolverOptions, SolverReturn};

fn problem() -> Komo {
    let mut c = Config::new();
    c.add_file(&ry_testutil::model("panda/panda.g"), "")
        .expect("panda");
    let mut k = Komo::new(&c, 1.0, 4, 2, false, 1.0).expect("komo");
    k.add_control_objective(&[], 2, 1.0, vec![], 0, 0).expect("acc");
    k.add_objective(
        &[1.0],
        FS::Position,
        &["gripper".to_string()],
        OT::Eq,
        Scale::Vector(vec![10.0]),
        vec![0.3, 0.3, 0.6],
        None,
    )
    .expect("target");
    k
}

fn solve(seed: u64, method: Method) -> (Vec<f64>, SolverReturn) {
    rng::seed(seed);
    let mut k = problem();
    let mut nlp = KomoNlp::new(&mut k);
    let x0 = nlp.initialization();
    let mut solver = Solver::new(SolverOptions {
        verbose: 0,
        ..SolverOptions::with_method(method)
    });
    let ret = solver.solve(&mut nlp, Some(&x0)).expect("solves");
    (x0, ret)
}

fn problem_to(target: [f64; 3]) -> Komo {
    let mut k = problem();
    k.add_objective(
        &[1.0],
        FS::Position,
        &["gripper".to_string()],
        OT::Sos,
        Scale::Vector(vec![1.0]),
        target.to_vec(),
        None,
    )
    .expect("second target");
    k
}

fn init_of(k: &mut Komo) -> Vec<f64> {
    KomoNlp::new(k).initialization()
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn same_seed_gives_bit_identical_solves() {
    for method in [Method::Sqp, Method::AugmentedLag] {
        let (x0a, a) = solve(7, method);
        let (x0b, b) = solve(7, method);
        assert_eq!(bits(&x0a), bits(&x0b), "{method:?}: initialization");
        assert_eq!(bits(&a.x), bits(&b.x), "{method:?}: solution");
        assert_eq!(
            (a.evals, a.eq.to_bits(), a.sos.to_bits()),
            (b.evals, b.eq.to_bits(), b.sos.to_bits()),
            "{method:?}"
        );
        assert!(a.feasible, "{method:?}: {a}");
        // Another seed draws other noise (σ = 0.01 around the home pose).
        let (x0c, _) = solve(8, method);
        assert_ne!(
            bits(&x0a),
            bits(&x0c),
            "{method:?}: seeds 7 and 8 give the same noise"
        );
        let home = problem().x();
        let dev = x0a
            .iter()
            .zip(&home)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f64, f64::max);
        assert!(
            dev > 0.0 && dev < 0.06,
            "{method:?}: noise amplitude {dev} (σ = 0.01)"
        );
    }
    // The noise is standard normal: mean ≈ 0, variance ≈ 1 over many samples.
    rng::seed(1);
    let g = rng::gaussian(20_000);
    let mean = g.iter().sum::<f64>() / g.len() as f64;
    let var = g.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / g.len() as f64;
    assert!(
        mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
        "mean {mean}, variance {var}"
    );
    let u = rng::uniform(10_000);
    assert!(u.iter().all(|v| (0.0..1.0).contains(v)));
    let um = u.iter().sum::<f64>() / u.len() as f64;
    assert!((um - 0.5).abs() < 0.02, "uniform mean {um}");
    // Reseeding restarts the sequence.
    rng::seed(1);
    assert_eq!(bits(&rng::gaussian(5)), bits(&g[..5]));

    // Per-problem streams: the order of two problems does not change either's noise;
    // a second initialization of the same problem draws new noise.
    let (ta, tb) = ([0.3, 0.3, 0.6], [0.2, -0.3, 0.7]);
    rng::seed(7);
    let (mut a, mut b) = (problem_to(ta), problem_to(tb));
    let (a1, b1, a2) = (init_of(&mut a), init_of(&mut b), init_of(&mut a));
    rng::seed(7);
    let (mut a, mut b) = (problem_to(ta), problem_to(tb));
    let (b1r, a1r) = (init_of(&mut b), init_of(&mut a));
    assert_eq!(bits(&a1), bits(&a1r), "problem order changed a's noise");
    assert_eq!(bits(&b1), bits(&b1r), "problem order changed b's noise");
    assert_ne!(bits(&a1), bits(&a2), "a second draw repeats the first");

    // Solves on threads give, problem by problem, the serial results bit for bit.
    rng::seed(3);
    let serial: Vec<(Vec<u64>, Vec<u64>)> = (0..4)
        .map(|i| {
            let mut k = problem_to([0.3, 0.1 * f64::from(i), 0.6]);
            let x0 = init_of(&mut k);
            let r = Solver::new(SolverOptions {
                verbose: 0,
                ..SolverOptions::with_method(Method::Sqp)
            })
            .solve(&mut KomoNlp::new(&mut k), Some(&x0))
            .expect("solves");
            (bits(&x0), bits(&r.x))
        })
        .collect();
    rng::seed(3);
    let threaded: Vec<(Vec<u64>, Vec<u64>)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4)
            .rev()
            .map(|i| {
                s.spawn(move || {
                    let mut k = problem_to([0.3, 0.1 * f64::from(i), 0.6]);
                    let x0 = init_of(&mut k);
                    let r = Solver::new(SolverOptions {
                        verbose: 0,
                        ..SolverOptions::with_method(Method::Sqp)
                    })
                    .solve(&mut KomoNlp::new(&mut k), Some(&x0))
                    .expect("solves");
                    (bits(&x0), bits(&r.x))
                })
            })
            .collect();
        let mut out: Vec<_> = handles.into_iter().map(|h| h.join().expect("thread")).collect();
        out.reverse();
        out
    });
    assert_eq!(serial, threaded, "thread timing changed a result");
}

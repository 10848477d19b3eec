//! Same seed → bit-identical solve (komo.md §4 "Randomness": the initialization noise comes
//! from one process-wide generator, `rnd_seed` reseeds it). The generator is global, so this
//! file holds a single test: parallel tests of the same binary would interleave draws.

#![allow(
    clippy::expect_used,
    clippy::panic,
    reason = "test helpers outside #[test] fns: a failed expect is a failed test"
)]

use ry_kin::features::{FeatureSymbol as FS, Scale};
use ry_kin::Config;
use ry_komo::{rng, Komo, KomoNlp};
use ry_optim::{Method, Nlp, ObjectiveType as OT, Solver, SolverOptions, SolverReturn};
use std::path::PathBuf;

fn problem() -> Komo {
    let mut c = Config::new();
    c.add_file(
        &PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/panda/panda.g"),
        "",
    )
    .expect("panda");
    let mut k = Komo::new(&c, 1.0, 4, 2, false, 1.0).expect("komo");
    k.add_control_objective(&[], 2, 1.0, vec![], 0, 0).expect("acc");
    k.add_objective(
        &[1.0],
        FS::Position as i32,
        &["gripper".to_string()],
        OT::Eq,
        Scale::Vector(vec![10.0]),
        vec![0.3, 0.3, 0.6],
        -1,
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
}

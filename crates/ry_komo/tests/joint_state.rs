//! `qItself` on all joints is evaluated by KOMO directly (coordinates minus target, times
//! the scale; the Jacobian a selection of columns) rather than through the generic
//! feature machinery: its values and Jacobian must equal the generic feature's, for every
//! kind of scale and target, on a configuration with 1-dof, multi-dof and mimic joints,
//! and on a path (several slices, prefix included).

#![allow(
    clippy::expect_used,
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a failed expect is a failed test"
)]

use ry_kin::features::{apply_target_scale, make_feature, FeatureSymbol as FS, Scale};
use ry_kin::{Config, FrameId};
use ry_komo::{Komo, KomoNlp};
use ry_optim::{check_jacobian, Nlp, ObjectiveType as OT, SparseJacobian};

/// A hinge, a scaled prism with a mimic, a quatBall and a free joint.
const CHAIN: &str = "
base: {}
j1 (base): { joint: hingeY, limits: [-2, 2] }
l1 (j1): { Q: [0, 0, .3] }
j2 (l1): { joint: transX, limits: [-.5, .5], joint_scale: 2 }
j2m (l1): { joint: transX, mimic: j2, joint_scale: -1 }
j3 (j2): { joint: quatBall }
l3 (j3): { Q: [.1, 0, .25] }
obj (base): { joint: free }
";

fn chain() -> Config {
    let mut c = Config::new();
    c.add_str(CHAIN, None, "").expect("chain parses");
    c
}

/// φ rows and the dense Jacobian of the only objective of `komo` at `x`.
fn komo_eval(komo: &mut Komo, x: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut nlp = KomoNlp::new(komo);
    let n = nlp.dimension();
    let m = nlp.feature_types().len();
    let mut phi = Vec::new();
    let mut jac = SparseJacobian::new(m, n);
    nlp.evaluate(x, &mut phi, &mut jac).expect("evaluates");
    jac.rows = m;
    jac.cols = n;
    (phi, jac.to_dense().expect("dense"))
}

fn x_of(n: usize) -> Vec<f64> {
    (0..n).map(|i| 0.3 * ((i as f64) * 1.3 + 0.2).sin()).collect()
}

#[test]
fn order_0_equals_the_generic_feature() {
    let scales = [
        Scale::None,
        Scale::Scalar(0.5),
        Scale::Vector(vec![0.1]),
        Scale::Vector((0..14).map(|i| 1.0 + f64::from(i) * 0.1).collect()),
    ];
    for scale in scales {
        for target in [vec![], vec![0.3], (0..14).map(|i| 0.01 * f64::from(i)).collect()] {
            let c = chain();
            let mut komo = Komo::new(&c, 1.0, 1, 0, false, 1.0).expect("komo");
            komo.add_objective(
                &[],
                FS::QItself,
                &[],
                OT::Sos,
                scale.clone(),
                target.clone(),
                Some(0),
            )
            .expect("qItself");
            let x = x_of(komo.x_dim());
            let (phi, jac) = komo_eval(&mut komo, &x);
            // The generic feature on the slice (RAI grounds qItself on the joints of the
            // configuration as given, mimics included).
            let s = komo.slice(0).expect("slice");
            let joints: Vec<FrameId> = s
                .layout()
                .active_with_mimics
                .iter()
                .map(|&i| FrameId(i))
                .collect();
            let f = make_feature(FS::QItself, joints).expect("feature");
            let d = f.dim(s);
            let mut y = vec![0.0; d];
            let mut j = nalgebra::DMatrix::zeros(d, s.joint_dim());
            f.eval(s, &mut y, &mut j).expect("eval");
            let ev = apply_target_scale(f.as_ref(), y, j, &target, &scale).expect("scaled");
            assert_eq!(phi.len(), ev.y.len(), "{scale:?} {target:?}");
            let n = komo.x_dim();
            for (r, (a, b)) in phi.iter().zip(&ev.y).enumerate() {
                assert!(
                    (a - b).abs() < 1e-14,
                    "row {r}: {a} vs {b} ({scale:?}, {target:?})"
                );
                for col in 0..n {
                    let (ja, jb) = (jac[r * n + col], ev.j[(r, col)]);
                    assert!(
                        (ja - jb).abs() < 1e-14,
                        "J[{r},{col}]: {ja} vs {jb} ({scale:?}, {target:?})"
                    );
                }
            }
        }
    }
}

#[test]
fn on_a_path_the_jacobian_matches_finite_differences() {
    let c = chain();
    let mut komo = Komo::new(&c, 1.0, 4, 2, false, 1.0).expect("komo");
    komo.add_objective(
        &[],
        FS::QItself,
        &[],
        OT::Sos,
        Scale::Vector(vec![2.0]),
        vec![0.1],
        Some(0),
    )
    .expect("order 0");
    komo.add_objective(
        &[0.5, 1.0],
        FS::QItself,
        &[],
        OT::Eq,
        Scale::None,
        vec![],
        Some(1),
    )
    .expect("order 1");
    let x = x_of(komo.x_dim());
    let mut nlp = KomoNlp::new(&mut komo);
    let check = check_jacobian(&mut nlp, &x, 1e-6).expect("check");
    assert!(check.passed, "{check:?}");
}

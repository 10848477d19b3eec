//! Collision pairs and proxies (behaviour.md §F2.3, §F3): the `contact` flag rules, proxies of
//! penetrating pairs only (margin 0), `total_violation`, freshness of proxies after state
//! changes, the collidable-marker error, and the recorded pair values.

#![expect(
    clippy::unwrap_used,
    clippy::panic,
    reason = "test helpers outside #[test] fns: a failure is a test failure"
)]

use nalgebra::{Translation3, UnitQuaternion, Vector3};
use ry_kin::features::{eval, make_feature, Evaluation, FeatureSymbol, Scale};
use ry_kin::{Config, FrameId, KinError, Pose};
use ry_testutil::model;
use std::collections::BTreeSet;

fn load(text: &str) -> Config {
    let mut c = Config::new();
    c.add_str(text, None, "")
        .unwrap_or_else(|e| panic!("{e}\n{text}"));
    c
}

fn pair_names(c: &Config, pairs: &[(FrameId, FrameId)]) -> BTreeSet<(String, String)> {
    let name = |f: FrameId| c.frames()[f.0].name.clone();
    pairs
        .iter()
        .map(|&(a, b)| {
            let (x, y) = (name(a), name(b));
            if x < y {
                (x, y)
            } else {
                (y, x)
            }
        })
        .collect()
}

fn set_of(pairs: &[(&str, &str)]) -> BTreeSet<(String, String)> {
    pairs
        .iter()
        .map(|(a, b)| {
            if a < b {
                ((*a).to_string(), (*b).to_string())
            } else {
                ((*b).to_string(), (*a).to_string())
            }
        })
        .collect()
}

fn feature(c: &mut Config, sym: FeatureSymbol, frames: &[&str]) -> Evaluation {
    let ids: Vec<FrameId> = frames.iter().map(|n| c.get(n).unwrap()).collect();
    let f = make_feature(sym, ids).unwrap();
    eval(c, f.as_ref(), &[], &Scale::None).unwrap()
}

fn proxy_set(c: &Config) -> BTreeSet<(String, String)> {
    let pairs: Vec<(FrameId, FrameId)> = c.proxies().iter().map(|p| (p.a, p.b)).collect();
    pair_names(c, &pairs)
}

/// The chain of behaviour.md §F3: base(shape) – j1 – s1 – j2 – s2 – j3 – s3, hinge joints,
/// spheres on base, s1, s2, s3 (1 m apart: the flags alone decide).
fn chain(flags: [i32; 4]) -> Config {
    let [b, f1, f2, f3] = flags;
    load(&format!(
        r#"
base: {{ shape: sphere, size: [.1], contact: {b} }}
j1 (base): {{ joint: hingeX }}
s1 (j1): {{ Q: "t(0 0 1)", shape: sphere, size: [.1], contact: {f1} }}
j2 (s1): {{ joint: hingeX }}
s2 (j2): {{ Q: "t(0 0 1)", shape: sphere, size: [.1], contact: {f2} }}
j3 (s2): {{ joint: hingeX }}
s3 (j3): {{ Q: "t(0 0 1)", shape: sphere, size: [.1], contact: {f3} }}
"#
    ))
}

#[test]
fn contact_flag_table() {
    let all = [
        ("base", "s1"),
        ("base", "s2"),
        ("base", "s3"),
        ("s1", "s2"),
        ("s1", "s3"),
        ("s2", "s3"),
    ];
    let except = |x: (&str, &str)| all.iter().copied().filter(|p| *p != x).collect::<Vec<_>>();
    type Row<'a> = ([i32; 4], Vec<(&'a str, &'a str)>);
    let rows: Vec<Row<'_>> = vec![
        ([1, 1, 1, 1], all.to_vec()),
        ([-1, -1, -1, -1], vec![("base", "s3"), ("s1", "s3")]),
        ([-2, -2, -2, -2], vec![]),
        ([-3, -3, -3, -3], vec![]),
        ([1, -1, 1, 1], except(("base", "s1"))),
        (
            [1, 1, -1, 1],
            vec![("base", "s1"), ("base", "s3"), ("s1", "s3"), ("s2", "s3")],
        ),
        ([1, 1, 1, -2], vec![("base", "s1"), ("base", "s2"), ("s1", "s2")]),
        ([1, 1, 1, -1], except(("s2", "s3"))),
        ([-2, 1, 1, 1], all.to_vec()),
        ([2, 1, 1, 1], all.to_vec()),
        ([0, 1, 1, 1], vec![("s1", "s2"), ("s1", "s3"), ("s2", "s3")]),
    ];
    for (flags, expected) in rows {
        let c = chain(flags);
        let pairs = c.collidable_pairs();
        assert_eq!(pair_names(&c, &pairs), set_of(&expected), "flags {flags:?}");
        for (a, b) in &pairs {
            assert!(a < b, "lower ID first");
            assert!(c.can_collide(a.0, b.0) && c.can_collide(b.0, a.0), "symmetric");
        }
    }
}

/// Shapes rigidly attached to one link never collide, however much they overlap.
#[test]
fn same_link_never_collides() {
    let mut c = load(
        r#"
world: {}
a (world): { shape: sphere, size: [.1], contact: 1 }
b (world): { Q: "t(.05 0 0)", shape: box, size: [.2 .2 .2], contact: 1 }
j (world): { joint: hingeZ }
c (j): { Q: "t(.1 0 0)", shape: sphere, size: [.1], contact: 1 }
"#,
    );
    assert_eq!(
        pair_names(&c, &c.collidable_pairs()),
        set_of(&[("a", "c"), ("b", "c")])
    );
    c.compute_proxies(0.0).unwrap();
    assert_eq!(proxy_set(&c), set_of(&[("a", "c"), ("b", "c")]));
}

fn two_spheres(gap: f64) -> Config {
    load(&format!(
        "A: {{ shape: sphere, size: [.1], contact: 1 }}\nB: {{ X: \"t({} 0 0)\", shape: sphere, size: [.1], contact: 1 }}\n",
        0.2 + gap
    ))
}

#[test]
fn proxies_only_for_penetrating_pairs_at_margin_zero() {
    // A 0.5 mm gap: no proxy at margin 0, one at a 1 mm margin.
    let mut c = two_spheres(0.0005);
    c.compute_proxies(0.0).unwrap();
    assert!(c.proxies().is_empty(), "{:?}", c.proxies());
    assert_eq!(c.total_violation(false).unwrap(), 0.0);
    c.compute_proxies(0.001).unwrap();
    assert_eq!(c.proxies().len(), 1);
    assert!((c.proxies()[0].distance - 0.0005).abs() < 1e-12);

    // 1 cm overlap: distance −0.01, normal from B to A, witness points on the surfaces.
    let mut c = two_spheres(-0.01);
    c.compute_proxies(0.0).unwrap();
    let p = &c.proxies()[0];
    assert_eq!(
        (c.frames()[p.a.0].name.as_str(), c.frames()[p.b.0].name.as_str()),
        ("A", "B")
    );
    assert!((p.distance + 0.01).abs() < 1e-12);
    assert!((p.normal - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-12);
    assert!((p.p1.coords - Vector3::new(0.1, 0.0, 0.0)).norm() < 1e-12);
    assert!((p.p2.coords - Vector3::new(0.09, 0.0, 0.0)).norm() < 1e-12);
    assert!((c.total_violation(false).unwrap() - 0.01).abs() < 1e-12);
}

/// Σ max(0, −d) and its maximum; excluded pairs do not count however deep they are.
#[test]
fn total_violation_sums_penetrations() {
    let mut c = load(
        r#"
A: { shape: sphere, size: [.1], contact: 1 }
B: { X: "t(.19 0 0)", shape: sphere, size: [.1], contact: 1 }
C: { X: "t(0 .17 0)", shape: sphere, size: [.1], contact: 1 }
D: { X: "t(0 0 -.5)", shape: sphere, size: [.1], contact: 0 }
E: { X: "t(0 0 -.45)", shape: sphere, size: [.1], contact: 1 }
"#,
    );
    // A–B 0.01, A–C 0.03, B–C apart (0.255 > 0.2); D–E overlap but D has contact 0.
    assert!((c.total_violation(false).unwrap() - 0.04).abs() < 1e-12);
    assert!((c.total_violation(true).unwrap() - 0.03).abs() < 1e-12);
    assert_eq!(proxy_set(&c), set_of(&[("A", "B"), ("A", "C")]));
    let acc = feature(&mut c, FeatureSymbol::AccumulatedCollisions, &[]);
    assert!((acc.y[0] - 0.04).abs() < 1e-12);

    // Pairs excluded by negative flags are not proxies, even in deep penetration.
    let mut c = load(
        r#"
base: { shape: sphere, size: [.1], contact: -1 }
j1 (base): { joint: hingeX }
s1 (j1): { Q: "t(0 0 .05)", shape: sphere, size: [.1], contact: -1 }
"#,
    );
    assert_eq!(c.total_violation(false).unwrap(), 0.0);
    assert!(c.proxies().is_empty());
}

/// A sphere on a transX joint against a root sphere: proxies always describe the current
/// geometry, after `set_joint_state` and after moving a frame with `set_world` (RAI keeps
/// stale proxies after pose changes, behaviour.md §F3).
#[test]
fn proxies_follow_state_changes() {
    let mut c = load(
        r#"
A: { shape: sphere, size: [.1], contact: 1 }
rail: {}
jb (rail): { joint: transX, q: .5 }
B (jb): { shape: sphere, size: [.1], contact: 1 }
"#,
    );
    let acc = |c: &mut Config| feature(c, FeatureSymbol::AccumulatedCollisions, &[]);
    c.compute_proxies(0.0).unwrap();
    assert!(c.proxies().is_empty());
    assert_eq!(acc(&mut c).y, vec![0.0]);

    // Into penetration by joint state: depth 0.2 − 0.15 = 0.05; moving B out (+x) reduces it.
    c.set_joint_state(&[0.15]).unwrap();
    let e = acc(&mut c);
    assert!((e.y[0] - 0.05).abs() < 1e-12, "{e:?}");
    assert!((e.j[(0, 0)] + 1.0).abs() < 1e-12, "{e:?}");
    c.ensure_proxies().unwrap();
    assert_eq!(c.proxies().len(), 1);
    assert!((c.total_violation(false).unwrap() - 0.05).abs() < 1e-12);

    // Out again.
    c.set_joint_state(&[0.5]).unwrap();
    assert_eq!(acc(&mut c).y, vec![0.0]);
    c.ensure_proxies().unwrap();
    assert!(c.proxies().is_empty());

    // Move the root sphere A next to B with set_world: depth 0.2 − 0.05 = 0.15.
    c.compute_proxies(0.0).unwrap();
    let a = c.get("A").unwrap();
    c.set_world(a, Pose::translation(0.45, 0.0, 0.0)).unwrap();
    assert!((acc(&mut c).y[0] - 0.15).abs() < 1e-12);
    c.compute_proxies(0.0).unwrap();
    assert_eq!(c.proxies().len(), 1);
    assert!((c.proxies()[0].distance + 0.15).abs() < 1e-12);
    assert!((c.total_violation(false).unwrap() - 0.15).abs() < 1e-12);

    // And back with set_world: the explicit computation sees it too.
    c.set_world(a, Pose::translation(-1.0, 0.0, 0.0)).unwrap();
    c.compute_proxies(0.0).unwrap();
    assert!(c.proxies().is_empty());
    assert_eq!(c.total_violation(false).unwrap(), 0.0);
}

#[test]
fn collidable_marker_is_an_error() {
    let mut c =
        load("A: { shape: sphere, size: [.1], contact: 1 }\nM: { shape: marker, size: [.1], contact: 1 }\n");
    for r in [
        c.compute_proxies(0.0),
        c.total_violation(false).map(|_| ()),
        c.ensure_proxies(),
    ] {
        match r {
            Err(e @ KinError::Invalid { .. }) => assert!(e.to_string().contains("marker"), "{e}"),
            other => panic!("expected the marker error, got {other:?}"),
        }
    }
    // A marker without contact is a point for pair features and fine.
    let mut c = load(
        "A: { shape: sphere, size: [.1], contact: 1 }\nM: { X: \"t(.3 0 0)\", shape: marker, size: [.1] }\n",
    );
    c.compute_proxies(0.0).unwrap();
    let d = feature(&mut c, FeatureSymbol::NegDistance, &["M", "A"]);
    assert!((d.y[0] + 0.2).abs() < 1e-12);
}

/// behaviour.md §F2.3 values: a sphere (r = 0.05) on a trans3 joint against an ssBox
/// [.4, .2, .1, .02], a capsule [.4, .05] and a cylinder [.4, .05] at the origin.
#[test]
fn pair_values_sphere_against_box_capsule_cylinder() {
    let mut c = load(
        r#"
world: {}
j (world): { joint: trans3 }
s (j): { shape: sphere, size: [.05] }
box: { shape: ssBox, size: [.4 .2 .1 .02] }
cap: { shape: capsule, size: [.4 .05] }
cyl: { shape: cylinder, size: [.4 .05] }
"#,
    );
    let close = |a: &[f64], e: &[f64], what: &str| {
        assert_eq!(a.len(), e.len(), "{what}");
        assert!(
            a.iter().zip(e).all(|(x, y)| (x - y).abs() < 1e-9),
            "{what}: {a:?} vs {e:?}"
        );
    };
    let sb = ["s", "box"];
    c.set_joint_state(&[0.3, 0.0, 0.0]).unwrap();
    close(
        &feature(&mut c, FeatureSymbol::NegDistance, &sb).y,
        &[-0.05],
        "negDistance",
    );
    close(
        &feature(&mut c, FeatureSymbol::PairCollisionNegScalar, &sb).y,
        &[-0.05],
        "negScalar",
    );
    close(
        &feature(&mut c, FeatureSymbol::PairCollisionVector, &sb).y,
        &[0.05, 0.0, 0.0],
        "vector",
    );
    close(
        &feature(&mut c, FeatureSymbol::PairCollisionNormal, &sb).y,
        &[1.0, 0.0, 0.0],
        "normal",
    );
    close(
        &feature(&mut c, FeatureSymbol::PairCollisionP1, &sb).y,
        &[0.25, 0.0, 0.0],
        "p1",
    );
    close(
        &feature(&mut c, FeatureSymbol::PairCollisionP2, &sb).y,
        &[0.2, 0.0, 0.0],
        "p2",
    );
    // Separated: the J of negDistance is −nᵀ J_p(s) = −e_xᵀ.
    close(
        feature(&mut c, FeatureSymbol::NegDistance, &sb).j.as_slice(),
        &[-1.0, 0.0, 0.0],
        "J",
    );
    let q = c
        .pair_distance(c.get("s").unwrap(), c.get("box").unwrap())
        .unwrap();
    assert!((q.distance - 0.05).abs() < 1e-12);

    c.set_joint_state(&[0.0, 0.0, 0.3]).unwrap();
    close(
        &feature(&mut c, FeatureSymbol::NegDistance, &sb).y,
        &[-0.2],
        "above",
    );

    c.set_joint_state(&[0.05, 0.02, 0.01]).unwrap();
    close(
        &feature(&mut c, FeatureSymbol::InsideBox, &sb).y,
        &[-0.14, -0.07, -0.03, -0.24, -0.11, -0.05],
        "insideBox",
    );
    close(
        &feature(&mut c, FeatureSymbol::AboveBox, &sb).y,
        &[-0.13, -0.06, -0.23, -0.1],
        "aboveBox",
    );

    c.set_joint_state(&[0.5, 0.0, 0.0]).unwrap();
    close(
        &feature(&mut c, FeatureSymbol::NegDistance, &["s", "cap"]).y,
        &[-0.4],
        "capsule",
    );
    close(
        &feature(&mut c, FeatureSymbol::NegDistance, &["s", "cyl"]).y,
        &[-0.4],
        "cylinder",
    );

    // insideBox / aboveBox need an ssBox as the second frame.
    let f = make_feature(
        FeatureSymbol::InsideBox,
        vec![c.get("s").unwrap(), c.get("cap").unwrap()],
    )
    .unwrap();
    assert!(matches!(
        eval(&mut c, f.as_ref(), &[], &Scale::None),
        Err(KinError::Invalid { .. })
    ));
}

/// A capsule with itself: the full penetration through it, 2r (behaviour.md §F2.3: 0.14 for
/// the Panda's panda_coll7, r = 0.07).
#[test]
fn capsule_with_itself() {
    let mut c = Config::new();
    c.add_file(&model("panda/panda.g"), "").unwrap();
    let e = feature(
        &mut c,
        FeatureSymbol::NegDistance,
        &["panda_coll7", "panda_coll7"],
    );
    assert!((e.y[0] - 0.14).abs() < 1e-12, "{e:?}");
}

/// behaviour.md §F2.3's tutorial values on two Pandas (second base at y = 0.5); the full
/// recorded lists are compared in tests/python/test_collisions.py (two_pandas.json).
#[test]
fn two_pandas_tutorial_values() {
    let mut c = Config::new();
    c.add_file(&model("panda/panda.g"), "").unwrap();
    c.add_file(&model("panda/panda.g"), "r_").unwrap();
    let base = c.get("r_panda_base").unwrap();
    c.set_world(
        base,
        Pose::from_parts(Translation3::new(0.0, 0.5, 0.0), UnitQuaternion::identity()),
    )
    .unwrap();
    let joints: Vec<FrameId> = ["panda_joint1", "panda_joint2", "r_panda_joint1", "r_panda_joint2"]
        .iter()
        .map(|n| c.get(n).unwrap())
        .collect();
    c.set_joint_state_of(&[1.0, -0.8, -1.0, -0.8], &joints).unwrap();
    for (pair, expected) in [
        (["palm", "r_palm"], 0.13987),
        (["panda_coll7", "r_panda_coll7"], 0.08287),
        (["panda_coll6", "r_panda_coll6"], -0.05097),
    ] {
        let y = feature(&mut c, FeatureSymbol::NegDistance, &pair).y[0];
        assert!((y - expected).abs() < 1e-5, "{pair:?}: {y}");
    }
    c.compute_proxies(0.0).unwrap();
    let total = c.total_violation(false).unwrap();
    let acc = feature(&mut c, FeatureSymbol::AccumulatedCollisions, &[]).y[0];
    assert!((total - 0.49158).abs() < 1e-5, "{total}");
    assert!((acc - total).abs() < 1e-12);
    assert_eq!(c.proxies().len(), 7);
}

//! URDF import: the fixture `tests/fixtures/urdf/all_joints.urdf` (every joint type, mimic
//! joints, every geometry, each mesh format) against forward kinematics composed here
//! directly from the URDF's origins and axes; shapes, colors and inertias against the
//! file's numbers; package paths; errors; the round trip URDF → `.g` → Config.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a failed unwrap is a failed test"
)]

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use ry_kin::urdf::{read_urdf_str, resolve_uri, urdf_to_g, UrdfOptions};
use ry_kin::{Config, FrameId, JointType, ShapeKind};
use ry_rand::SplitMix64;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

fn fixtures() -> PathBuf {
    ry_testutil::fixture("urdf")
}

fn all_joints() -> PathBuf {
    fixtures().join("all_joints.urdf")
}

fn load() -> Config {
    let mut c = Config::new();
    c.add_file(&all_joints(), "").unwrap();
    c
}

fn id(c: &Config, name: &str) -> FrameId {
    c.get(name).unwrap()
}

/// The URDF joint motion for coordinates `v` (1 value; planar x y phi; floating x y z qw qx qy qz).
fn motion(joint: &urdf_rs::Joint, v: &[f64]) -> Isometry3<f64> {
    let axis = Unit::new_normalize(Vector3::from(joint.axis.xyz.0));
    match joint.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&axis, v[0]),
        ),
        urdf_rs::JointType::Prismatic => Isometry3::from_parts(
            Translation3::from(axis.into_inner() * v[0]),
            UnitQuaternion::identity(),
        ),
        urdf_rs::JointType::Planar => {
            assert_eq!(
                joint.axis.xyz.0,
                [0.0, 0.0, 1.0],
                "the fixture's planar joint moves in its xy plane"
            );
            Isometry3::from_parts(
                Translation3::new(v[0], v[1], 0.0),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), v[2]),
            )
        }
        urdf_rs::JointType::Floating => Isometry3::from_parts(
            Translation3::new(v[0], v[1], v[2]),
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(v[3], v[4], v[5], v[6])),
        ),
        _ => Isometry3::identity(),
    }
}

fn origin(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [r, pi, y] = p.rpy.0;
    Isometry3::from_parts(
        Translation3::from(Vector3::from(p.xyz.0)),
        UnitQuaternion::from_euler_angles(r, pi, y),
    )
}

/// World poses of every link, composed from the URDF with joint values `values` (mimic
/// joints computed from their source here, not taken from `values`).
fn urdf_fk(robot: &urdf_rs::Robot, values: &HashMap<String, Vec<f64>>) -> HashMap<String, Isometry3<f64>> {
    let mut world: HashMap<String, Isometry3<f64>> = HashMap::new();
    let children: Vec<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    for l in &robot.links {
        if !children.contains(&l.name.as_str()) {
            world.insert(l.name.clone(), Isometry3::identity());
        }
    }
    while world.len() < robot.links.len() {
        for j in &robot.joints {
            if world.contains_key(&j.child.link) {
                continue;
            }
            let Some(parent) = world.get(&j.parent.link).copied() else {
                continue;
            };
            let v = match &j.mimic {
                Some(m) => vec![m.multiplier.unwrap_or(1.0) * values[&m.joint][0] + m.offset.unwrap_or(0.0)],
                None => values.get(&j.name).cloned().unwrap_or_default(),
            };
            world.insert(j.child.link.clone(), parent * origin(&j.origin) * motion(j, &v));
        }
    }
    world
}

fn assert_pose_close(a: &Isometry3<f64>, b: &Isometry3<f64>, tol: f64, what: &str) {
    let dt = (a.translation.vector - b.translation.vector).norm();
    let dr = (a.rotation.to_rotation_matrix().matrix() - b.rotation.to_rotation_matrix().matrix())
        .abs()
        .max();
    assert!(
        dt < tol && dr < tol,
        "{what}: translation off by {dt:e}, rotation by {dr:e}\n{a}\n{b}"
    );
}

#[test]
fn frames_are_links_and_joints_in_depth_first_order() {
    let c = load();
    let names = c.frame_names();
    let pos = |n: &str| {
        names
            .iter()
            .position(|m| m == n)
            .unwrap_or_else(|| panic!("no frame {n}: {names:?}"))
    };
    // Every link and joint is a frame with its URDF name; movable joints have an _origin frame.
    for n in [
        "base_link",
        "l_rev",
        "l_cont",
        "l_pri",
        "l_pri_skew",
        "l_rev_skew",
        "l_fixed",
        "l_mimic",
        "l_mimic_pri",
        "l_planar",
        "l_float",
    ] {
        pos(n);
    }
    for n in [
        "j_rev",
        "j_cont",
        "j_pri",
        "j_pri_skew",
        "j_rev_skew",
        "j_mimic",
        "j_mimic_pri",
        "j_planar",
        "j_float",
    ] {
        assert!(pos(&format!("{n}_origin")) < pos(n));
        assert!(pos(n) < pos(&format!("l{}", &n[1..])));
    }
    assert!(c.find("j_fixed_origin").is_none(), "a fixed joint is one frame");
    assert!(pos("j_fixed") < pos("l_fixed"));
    // Depth first: the whole j_rev chain comes before the base's next child.
    assert!(pos("l_mimic") < pos("j_mimic_pri"));
    assert_eq!(
        c.joint_names(),
        [
            "j_rev",
            "j_cont",
            "j_pri",
            "j_pri_skew",
            "j_rev_skew",
            "j_mimic",
            "j_mimic_pri",
            "j_planar:0",
            "j_planar:1",
            "j_planar:2",
            "j_float:0",
            "j_float:1",
            "j_float:2",
            "j_float:3",
            "j_float:4",
            "j_float:5",
            "j_float:6"
        ]
    );
    // Mimics are not coordinates: 5 one-dof joints + planar 3 + floating 7.
    assert_eq!(c.joint_dim(), 15);
}

#[test]
fn joint_types_axes_and_limits() {
    let c = load();
    let joint = |n: &str| c.frame(id(&c, n)).unwrap().joint.clone().unwrap();
    assert_eq!(joint("j_rev").kind, JointType::HingeZ);
    assert_eq!(joint("j_rev").limits, vec![-1.5, 1.5]);
    // axis 0 -1 0: hingeY run backwards; continuous: no limits.
    let cont = joint("j_cont");
    assert_eq!(
        (cont.kind, cont.scale, cont.limits.len()),
        (JointType::HingeY, -1.0, 0)
    );
    assert_eq!(joint("j_pri").kind, JointType::TransX);
    assert_eq!(joint("j_pri").limits, vec![0.0, 0.3]);
    // A skew prismatic axis: transX in a turned frame.
    assert_eq!(joint("j_pri_skew").kind, JointType::TransX);
    assert_eq!(joint("j_pri_skew").limits, vec![-0.1, 0.2]);
    let skew = joint("j_rev_skew");
    assert_eq!(skew.kind, JointType::Hinge);
    assert!((skew.axis - Vector3::new(1.0, 1.0, 0.0).normalize()).norm() < 1e-15);
    assert_eq!(joint("j_planar").kind, JointType::TransXYPhi);
    assert_eq!(joint("j_float").kind, JointType::Free);
    assert!(c.frame(id(&c, "j_fixed")).unwrap().joint.is_none());
    // Mimics point at their source, with its type and the multiplier as scale.
    let m = joint("j_mimic");
    assert_eq!(
        (m.kind, m.scale, m.mimic),
        (JointType::HingeZ, -2.0, Some(id(&c, "j_rev")))
    );
    let mp = joint("j_mimic_pri");
    assert_eq!(
        (mp.kind, mp.scale, mp.mimic),
        (JointType::TransX, 0.5, Some(id(&c, "j_pri")))
    );
    let (lo, hi) = c.joint_limits();
    assert_eq!(&lo[..5], &[-1.5, 0.0, 0.0, -0.1, -2.0]);
    assert_eq!(&hi[..5], &[1.5, -1.0, 0.3, 0.2, 2.0]);
}

#[test]
fn forward_kinematics_matches_the_urdf() {
    let robot = urdf_rs::read_file(all_joints()).unwrap();
    let mut c = load();
    let mut rng = SplitMix64::new(0x9e37_79b9_7f4a_7c15);
    for sample in 0..50 {
        let mut values: HashMap<String, Vec<f64>> = HashMap::new();
        let mut q = Vec::new();
        for &i in &c.layout().active.clone() {
            let f = &c.frames()[i];
            let d = f.joint.as_ref().unwrap().dim();
            let v: Vec<f64> = if d == 7 {
                let qu = UnitQuaternion::from_euler_angles(
                    rng.uniform(-3.0, 3.0),
                    rng.uniform(-1.5, 1.5),
                    rng.uniform(-3.0, 3.0),
                );
                let t = [
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                ];
                vec![t[0], t[1], t[2], qu.w, qu.i, qu.j, qu.k]
            } else {
                (0..d).map(|_| rng.uniform(-1.2, 1.2)).collect()
            };
            q.extend_from_slice(&v);
            values.insert(f.name.clone(), v);
        }
        c.set_joint_state(&q).unwrap();
        let expected = urdf_fk(&robot, &values);
        for (link, x) in &expected {
            let got = c.world(id(&c, link)).unwrap();
            assert_pose_close(&got, x, 1e-12, &format!("sample {sample}: link {link}"));
        }
        // Joint frames coincide with their child links, up to the turn of skew axes.
        let j = c.world(id(&c, "j_rev")).unwrap();
        assert_pose_close(&j, &expected["l_rev"], 1e-12, "frame j_rev");
    }
}

#[test]
fn geometry_materials_and_inertia() {
    let c = load();
    let shape = |n: &str| {
        c.frame(id(&c, n))
            .unwrap()
            .shape
            .clone()
            .unwrap_or_else(|| panic!("{n} has no shape"))
    };
    let base = shape("base_link_vis0");
    assert_eq!(
        (base.kind, base.size.clone(), base.color.clone()),
        (
            ShapeKind::Box,
            vec![0.3, 0.2, 0.1],
            Some(vec![0.0, 0.0, 1.0, 1.0])
        )
    );
    assert_eq!(base.contact, 0);
    let coll = shape("base_link_coll0");
    assert_eq!(
        (coll.kind, coll.contact, coll.color.clone()),
        (ShapeKind::Box, -1, Some(vec![1.0, 1.0, 1.0, 0.1]))
    );
    let cyl = shape("l_rev_vis0");
    assert_eq!(
        (cyl.kind, cyl.size.clone(), cyl.color.clone()),
        (
            ShapeKind::Cylinder,
            vec![0.4, 0.04],
            Some(vec![1.0, 0.5, 0.0, 0.8])
        )
    );
    let q = c.rel(id(&c, "l_rev_vis0")).unwrap();
    assert!((q.translation.vector - Vector3::new(0.0, 0.0, 0.2)).norm() < 1e-15);
    assert!((q.rotation.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert_eq!(shape("l_rev_coll0").size, vec![0.3, 0.05]);
    assert_eq!(shape("l_rev_coll0").kind, ShapeKind::Capsule);
    assert_eq!(shape("l_cont_vis0").size, vec![0.06]);
    assert_eq!(shape("l_planar_coll0").kind, ShapeKind::Sphere);

    let inertia = c.frame(id(&c, "base_link")).unwrap().inertia.clone().unwrap();
    assert_eq!(inertia.mass, 2.5);
    assert_eq!(inertia.com, [0.01, 0.02, 0.03]);
    // The inertial frame is turned 90° about z: R I Rᵀ swaps xx/yy and negates xy.
    let expected = Matrix3::new(0.2, -0.01, 0.0, -0.01, 0.1, 0.0, 0.0, 0.0, 0.3);
    let got = Matrix3::from_fn(|r, k| inertia.tensor[r][k]);
    assert!((got - expected).abs().max() < 1e-15, "{got}");
    assert!(c.frame(id(&c, "l_mimic_pri")).unwrap().inertia.is_none());
}

#[test]
fn mesh_formats_scales_and_colors() {
    let c = load();
    // (frame, scale, color of the file, bounding box center): every file is the unit cube;
    // the DAE one is in centimeters and lifted by a node translation of 50 cm.
    type Case = (&'static str, [f64; 3], Option<[f32; 3]>, [f64; 3]);
    let cases: [Case; 5] = [
        ("l_pri_vis0", [0.1, 0.2, 0.3], None, [0.0; 3]),
        ("l_pri_skew_vis0", [0.05; 3], None, [0.0; 3]),
        ("l_rev_skew_vis0", [0.1; 3], None, [0.0; 3]),
        ("l_fixed_vis0", [0.02; 3], Some([1.0, 0.0, 0.0]), [0.0; 3]),
        ("l_mimic_vis0", [0.1; 3], Some([0.0, 1.0, 0.0]), [0.0, 0.0, 0.05]),
    ];
    for (frame, s, color, center) in cases {
        let shape = c.frame(id(&c, frame)).unwrap().shape.clone().unwrap();
        assert_eq!(shape.kind, ShapeKind::Mesh, "{frame}");
        let mesh = shape.mesh.clone().unwrap();
        assert_eq!((mesh.vertices.len(), mesh.triangles.len()), (8, 12), "{frame}");
        let (lo, hi) = mesh.bounding_box().unwrap();
        let size = hi - lo;
        let mid = (lo.coords + hi.coords) / 2.0;
        for k in 0..3 {
            assert!((size[k] - s[k]).abs() < 1e-7, "{frame}: size {size}");
            assert!((mid[k] - center[k]).abs() < 1e-7, "{frame}: center {mid}");
        }
        let volume: f64 = mesh
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| mesh.vertices[i as usize].coords);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum();
        assert!(
            (volume - s[0] * s[1] * s[2]).abs() < 1e-9,
            "{frame}: outward volume {volume}"
        );
        assert_eq!(mesh.colors.as_ref().map(|c| c[0]), color, "{frame}");
        let (file, scale) = shape.mesh_file.clone().unwrap();
        assert!(file.is_file(), "{}", file.display());
        assert_eq!(scale, s);
    }
}

#[test]
fn package_paths_resolve() {
    let base = fixtures();
    let opts = UrdfOptions {
        use_environment: false,
        ..UrdfOptions::default()
    };
    // From the URDF's ancestors: tests/fixtures/urdf holds fixture_pkg.
    let p = resolve_uri("package://fixture_pkg/meshes/cube.obj", &base, &opts).unwrap();
    assert!(p.ends_with("fixture_pkg/meshes/cube.obj") && p.is_file());
    // A user search path wins, also when the directory is the package itself.
    let elsewhere = Path::new("/nonexistent-dir");
    let opts2 = UrdfOptions {
        package_path: vec![base.join("fixture_pkg")],
        use_environment: false,
        ..UrdfOptions::default()
    };
    let p2 = resolve_uri("package://fixture_pkg/meshes/cube.obj", elsewhere, &opts2).unwrap();
    assert_eq!(p2, base.join("fixture_pkg").join("meshes/cube.obj"));
    let missing = resolve_uri("package://nope/x.stl", &base, &opts).unwrap_err();
    assert!(missing.contains("package 'nope' not found"), "{missing}");
    assert_eq!(
        resolve_uri("file:///abs/x.stl", &base, &opts).unwrap(),
        PathBuf::from("/abs/x.stl")
    );
    assert_eq!(
        resolve_uri("meshes/x.stl", &base, &opts).unwrap(),
        base.join("meshes/x.stl")
    );
    assert!(resolve_uri("https://example.org/x.stl", &base, &opts).is_err());
}

#[test]
fn prefix_and_options() {
    let mut c = Config::new();
    c.add_file(&all_joints(), "r_").unwrap();
    assert!(c.find("r_base_link").is_some() && c.find("r_j_mimic").is_some());
    let m = c.frame(id(&c, "r_j_mimic")).unwrap().joint.clone().unwrap();
    assert_eq!(m.mimic, Some(id(&c, "r_j_rev")));
    let mut bare = Config::new();
    let opts = UrdfOptions {
        visuals: false,
        collisions: false,
        ..UrdfOptions::default()
    };
    bare.add_urdf_file(&all_joints(), "", &opts).unwrap();
    assert!(bare.frames().iter().all(|f| f.shape.is_none()));
    assert_eq!(bare.joint_dim(), 15);
}

fn err_of(text: &str) -> String {
    let label = fixtures().join("inline.urdf");
    read_urdf_str(text, Some(&label), &UrdfOptions::default())
        .map(|_| ())
        .unwrap_err()
        .to_string()
}

#[test]
fn errors_name_file_line_and_element() {
    let two_links = |joint: &str| {
        format!("<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n{joint}\n</robot>")
    };
    let e = err_of(&two_links(
        "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"zz\"/></joint>",
    ));
    assert!(
        e.contains("inline.urdf:4") && e.contains("<joint name=\"j\">") && e.contains("child link 'zz'"),
        "{e}"
    );
    let e = err_of(&two_links(
        "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n<joint name=\"k\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>",
    ));
    assert!(e.contains("cycle"), "{e}");
    let e = err_of("<robot name=\"r\"><link name=\"a\">");
    assert!(e.contains("inline.urdf") && e.contains("not a valid URDF"), "{e}");
    let e = err_of(
        "<robot name=\"r\">\n<link name=\"a\">\n<visual><geometry><box size=\"1 1 1\"/></geometry></visual>\n<visual>\n<geometry><mesh filename=\"package://no_such_pkg/m.stl\"/></geometry>\n</visual>\n</link>\n</robot>",
    );
    assert!(
        e.contains("inline.urdf:4")
            && e.contains("<link name=\"a\"> <visual> 1")
            && e.contains("no_such_pkg"),
        "{e}"
    );
    // A mesh that resolves but cannot be read: the loader's error, at the URDF's line.
    let mut c = Config::new();
    let bad = std::env::temp_dir().join("ry_kin_urdf_missing_mesh.urdf");
    std::fs::write(&bad, "<robot name=\"r\">\n<link name=\"a\">\n<visual><geometry><mesh filename=\"gone.stl\"/></geometry></visual>\n</link>\n</robot>\n").unwrap();
    let e = c.add_file(&bad, "").unwrap_err().to_string();
    assert!(
        e.contains("ry_kin_urdf_missing_mesh.urdf:3") && e.contains("gone.stl"),
        "{e}"
    );
    assert_eq!(
        c.frame_count(),
        0,
        "a failed load leaves the configuration unchanged"
    );
    let e = err_of("<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<joint name=\"m\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><mimic joint=\"ghost\"/></joint>\n</robot>");
    assert!(e.contains("mimic: no joint named 'ghost'"), "{e}");
}

#[test]
fn round_trip_urdf_to_g_to_config() {
    let text = urdf_to_g(&all_joints(), &UrdfOptions::default()).unwrap();
    let mut from_g = Config::new();
    from_g.add_str(&text, None, "").unwrap();
    let mut from_urdf = load();
    assert_eq!(from_g.frame_names(), from_urdf.frame_names());
    assert_eq!(from_g.joint_names(), from_urdf.joint_names());
    assert_eq!(from_g.joint_limits(), from_urdf.joint_limits());
    let mut rng = SplitMix64::new(7);
    let n = from_urdf.joint_dim();
    let q: Vec<f64> = (0..n).map(|_| rng.uniform(-0.5, 0.5)).collect();
    from_g.set_joint_state(&q).unwrap();
    from_urdf.set_joint_state(&q).unwrap();
    for k in 0..from_urdf.frame_count() {
        let (a, b) = (
            from_g.world(FrameId(k)).unwrap(),
            from_urdf.world(FrameId(k)).unwrap(),
        );
        assert_pose_close(&a, &b, 1e-12, &from_urdf.frames()[k].name);
        let (sa, sb) = (&from_g.frames()[k].shape, &from_urdf.frames()[k].shape);
        assert_eq!(
            sa.as_ref()
                .map(|s| (s.kind, s.size.clone(), s.color.clone(), s.contact)),
            sb.as_ref()
                .map(|s| (s.kind, s.size.clone(), s.color.clone(), s.contact))
        );
        assert_eq!(
            sa.as_ref().and_then(|s| s.mesh.clone()),
            sb.as_ref().and_then(|s| s.mesh.clone())
        );
        let (ia, ib) = (&from_g.frames()[k].inertia, &from_urdf.frames()[k].inertia);
        assert_eq!(ia, ib, "{}", from_urdf.frames()[k].name);
    }
    // Collision geometry: the URDF's collision box is a collider of the right extent.
    let coll = id(&from_urdf, "base_link_coll0");
    let probe = from_urdf.add_frame("probe", None).unwrap();
    from_urdf
        .set_world(probe, Isometry3::translation(1.0, 0.0, 0.05))
        .unwrap();
    from_urdf.set_joint_state(&vec![0.0; n]).unwrap();
    let d = from_urdf.pair_distance(coll, probe).unwrap();
    assert!(
        (d.distance - 0.85).abs() < 1e-9,
        "box half-width .15 from x = 1: {}",
        d.distance
    );
    let _ = Point3::<f64>::origin();
}

/// Mimic joints whose source turns about a negative axis (a `.g` joint with
/// `joint_scale: -1`): every sign combination of source axis, mimic axis and multiplier,
/// for hinges and slides, against the URDF composed directly.
#[test]
fn mimics_of_negative_axis_sources_follow_the_urdf() {
    let mut joints = String::new();
    let mut links = String::from("<link name=\"base\"/>");
    let mut k = 0;
    for kind in ["revolute", "prismatic"] {
        for src_axis in ["0 1 0", "0 -1 0"] {
            links += &format!("<link name=\"s{k}\"/>");
            joints += &format!(
                "<joint name=\"src{k}\" type=\"{kind}\"><parent link=\"base\"/><child link=\"s{k}\"/>\
                 <origin xyz=\"{k} 0 0\"/><axis xyz=\"{src_axis}\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"
            );
            for (m, (own_axis, multiplier, offset)) in [
                ("0 1 0", 1.0, 0.0),
                ("0 -1 0", -1.0, 0.1),
                ("0 0 -1", 0.5, 0.0),
                ("1 0 1", -1.0, 0.0),
            ]
            .into_iter()
            .enumerate()
            {
                links += &format!("<link name=\"m{k}_{m}\"/>");
                joints += &format!(
                    "<joint name=\"mim{k}_{m}\" type=\"{kind}\"><parent link=\"s{k}\"/><child link=\"m{k}_{m}\"/>\
                     <origin xyz=\"0 {m} 0.2\" rpy=\"0.1 0 0.3\"/><axis xyz=\"{own_axis}\"/>\
                     <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\
                     <mimic joint=\"src{k}\" multiplier=\"{multiplier}\" offset=\"{offset}\"/></joint>"
                );
            }
            k += 1;
        }
    }
    let text = format!("<robot name=\"mimics\">{links}{joints}</robot>");
    let robot = urdf_rs::read_from_string(&text).unwrap();
    let graph = read_urdf_str(&text, None, &UrdfOptions::default()).unwrap();
    let mut c = Config::new();
    c.add_str(&ry_graph::write_graph(&graph), None, "").unwrap();
    let names: Vec<String> = c
        .layout()
        .active
        .iter()
        .map(|&i| c.frames()[i].name.clone())
        .collect();
    assert_eq!(
        names,
        ["src0", "src1", "src2", "src3"],
        "only the sources are dofs"
    );
    for q in [
        [0.0, 0.0, 0.0, 0.0],
        [0.3, -0.7, 0.5, 0.9],
        [-1.0, 1.0, -0.4, 0.2],
    ] {
        c.set_joint_state(&q).unwrap();
        let values: HashMap<String, Vec<f64>> =
            names.iter().cloned().zip(q.iter().map(|&v| vec![v])).collect();
        for (link, x) in &urdf_fk(&robot, &values) {
            assert_pose_close(
                &c.world(id(&c, link)).unwrap(),
                x,
                1e-12,
                &format!("q {q:?}: link {link}"),
            );
        }
    }
}

#[test]
fn planar_joint_with_a_tilted_normal_moves_in_its_plane() {
    let text = "<robot name=\"p\"><link name=\"a\"/><link name=\"b\"/>\
        <joint name=\"j\" type=\"planar\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"0.1 0.2 0.3\"/><axis xyz=\"1 0 1\"/></joint></robot>";
    let graph = read_urdf_str(text, None, &UrdfOptions::default()).unwrap();
    let mut c = Config::new();
    c.add_str(&ry_graph::write_graph(&graph), None, "").unwrap();
    let n = Vector3::new(1.0, 0.0, 1.0).normalize();
    let b = id(&c, "b");
    assert_pose_close(
        &c.world(b).unwrap(),
        &Isometry3::translation(0.1, 0.2, 0.3),
        1e-15,
        "q = 0: the URDF origin",
    );
    c.set_joint_state(&[0.3, -0.2, 0.7]).unwrap();
    let x = c.world(b).unwrap();
    let moved = x.translation.vector - Vector3::new(0.1, 0.2, 0.3);
    assert!(moved.dot(&n).abs() < 1e-15, "moves within the plane: {moved}");
    assert!((moved.norm() - (0.09f64 + 0.04).sqrt()).abs() < 1e-15);
    let axis = x.rotation.axis().unwrap().into_inner();
    assert!(
        (axis - n).norm() < 1e-12 && (x.rotation.angle() - 0.7).abs() < 1e-12,
        "turns about the normal"
    );
}

#[test]
fn shipped_panda_meshes_have_vertex_colors() {
    let mut c = Config::new();
    c.add_file(&ry_testutil::model("panda/panda.g"), "").unwrap();
    let meshes: Vec<_> = c
        .frames()
        .iter()
        .filter_map(|f| {
            f.shape
                .as_ref()
                .and_then(|s| s.mesh.clone())
                .map(|m| (f.name.clone(), m))
        })
        .collect();
    assert_eq!(meshes.len(), 11);
    let mut triangles = 0;
    for (name, m) in &meshes {
        let colors = m
            .colors
            .as_ref()
            .unwrap_or_else(|| panic!("{name}: no vertex colors"));
        assert_eq!(colors.len(), m.vertices.len());
        assert!(colors.iter().all(|c| c.iter().all(|x| (0.0..=1.0).contains(x))));
        triangles += m.triangles.len();
    }
    // Franka's white links with dark joint rings (gray 0.25).
    let link5 = &meshes.iter().find(|(n, _)| n == "panda_joint5").unwrap().1;
    assert!(link5.colors.as_ref().unwrap().iter().any(|c| c[0] < 0.3));
    assert!(triangles > 20_000 && triangles < 100_000, "{triangles} triangles");
    let shape = c.frame(id(&c, "panda_joint1")).unwrap().shape.clone().unwrap();
    assert_eq!((shape.contact, shape.color), (0, Some(vec![1.0, 1.0, 1.0, 1.0])));
}
